/*
** models.h — the paper's five test models (computer room, conference
** room, crate, balls, teapot), generated as Radiance scene text.
**
** Each model is made of real Radiance materials and surfaces; at scale 1
** its SURFACE count (the objects that enter an octree) lands within 2 %
** of the object count the paper gives.  The text starts with comment
** lines naming the counts and a default view:
**     # raycost model office: 10929 surfaces, 10950 objects
**     # view: -vp 1 1 1.6 -vd 1 0.75 -0.1 -vu 0 0 1 -vh 70 -vv 55
** The same (name, scale, seed) always gives the same bytes.
*/
#ifndef MODELS_H
#define MODELS_H

#include "rad/rc.h"

#define MDL_MIN_SCALE 0.01
#define MDL_MAX_SCALE 50.0

/* The models' names, NULL-terminated, in the paper's order. */
const char *const *mdl_names(void);
/* The object count the paper gives for the model; -1 if unknown name. */
long mdl_paper_count(const char *name);
/* One line saying what the model shows; NULL if unknown name. */
const char *mdl_summary(const char *name);

/* Append the model's scene text to out.  scale multiplies the detail
** (object count roughly proportional); seed picks the random variation
** (office, conference, crate; balls and teapot have none).  Returns 0,
** or -1 with err (unknown name, scale out of range, out of memory). */
int mdl_generate(const char *name, double scale, unsigned seed, RcBuf *out, RcErr *err);

/* What a generation produced, without keeping the text: surface and
** total record counts and the default view (Radiance view options). */
typedef struct MdlStats {
    long nsurf;             /* surfaces: objects that enter the octree */
    long nobj;              /* every record, materials included */
    char view[160];
} MdlStats;
int mdl_stats(const char *name, double scale, unsigned seed, MdlStats *st, RcErr *err);

#endif
