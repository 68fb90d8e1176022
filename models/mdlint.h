/*
** mdlint.h — private to models/: the emitter every generator writes
** through.  It counts records as they are written (so the header can
** state the counts) and rejects degenerate geometry, so a generator bug
** shows up as an error instead of a scene that Radiance would warn about.
*/
#ifndef MDLINT_H
#define MDLINT_H

#include <stdint.h>
#include "rad/rc.h"

typedef struct MdlOut {
    RcBuf    b;             /* the scene body; the header is added last */
    long     nsurf, nobj;
    uint64_t rng;
    double   scale;         /* the -s value */
    int      dry;           /* count records only, write nothing (layout trials) */
    int      bad;           /* set by the first invalid primitive */
    char     why[256];
    char     view[160];     /* default view, set by the generator */
} MdlOut;

/* ---- random numbers: splitmix64, the same on every machine ---------- */
void   mdl_seed(MdlOut *o, unsigned seed);
double mdl_rand(MdlOut *o);                     /* [0,1) */
double mdl_range(MdlOut *o, double lo, double hi);

/* ---- records ---------------------------------------------------------- */
void mdl_comment(MdlOut *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void mdl_plastic(MdlOut *o, const char *name, double r, double g, double b,
                 double spec, double rough);
void mdl_metal(MdlOut *o, const char *name, double r, double g, double b,
               double spec, double rough);
void mdl_trans(MdlOut *o, const char *name, double r, double g, double b,
               double spec, double rough, double trans, double tspec);
void mdl_glass(MdlOut *o, const char *name, double r, double g, double b);
void mdl_mirror(MdlOut *o, const char *name, double r, double g, double b);
void mdl_light(MdlOut *o, const char *name, double r, double g, double b);

/* Surfaces.  `id` is a prefix: the record gets "<id>.<number>". */
void mdl_polygon(MdlOut *o, const char *mat, const char *id, int n, const double (*v)[3]);
/* The same, vertex order chosen so the normal points along `out`. */
void mdl_polygon_out(MdlOut *o, const char *mat, const char *id, int n,
                     const double (*v)[3], const double out[3]);
void mdl_sphere(MdlOut *o, const char *mat, const char *id, const double c[3], double r);
void mdl_cylinder(MdlOut *o, const char *mat, const char *id,
                  const double p0[3], const double p1[3], double r);
void mdl_cone(MdlOut *o, const char *mat, const char *id,
              const double p0[3], const double p1[3], double r0, double r1);
void mdl_ring(MdlOut *o, const char *mat, const char *id, const double c[3],
              const double n[3], double r0, double r1);

/* ---- compound shapes (6, 26 polygons; see util.c) --------------------- */
void mdl_box(MdlOut *o, const char *mat, const char *id, const double lo[3], const double hi[3]);
/* Box with centre c, unit orthogonal axes ax[0..2] and half sizes h. */
void mdl_obox(MdlOut *o, const char *mat, const char *id, const double c[3],
              const double ax[3][3], const double h[3]);
/* Axis-aligned box with every edge bevelled by `ch` (a sawn plank). */
void mdl_chamfer_box(MdlOut *o, const char *mat, const char *id,
                     const double lo[3], const double hi[3], double ch);

/* A local frame: origin plus rotation about the vertical axis.  Boxes
** given in frame coordinates keep their faces exactly planar in the
** printed numbers (only x and y mix). */
typedef struct MdlFrame { double org[3], c, s; } MdlFrame;
void mdl_frame(MdlFrame *f, double x, double y, double z, double angle_deg);
void mdl_fpoint(const MdlFrame *f, const double p[3], double out[3]);
void mdl_fbox(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
              double x0, double y0, double z0, double x1, double y1, double z1);
void mdl_fcyl(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
              double x0, double y0, double z0, double x1, double y1, double z1, double r);
void mdl_fsphere(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
                 double x, double y, double z, double r);
void mdl_fpoly4(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
                const double (*v)[3], const double out[3]);

/* Set the default view (printf-style Radiance view options). */
void mdl_set_view(MdlOut *o, const double vp[3], const double at[3], double vh, double vv);

/* ---- the generators --------------------------------------------------- */
int mdl_gen_office(MdlOut *o);
int mdl_gen_conference(MdlOut *o);
int mdl_gen_crate(MdlOut *o);
int mdl_gen_balls(MdlOut *o);
int mdl_gen_teapot(MdlOut *o);

/* Round to a count, at least `min`. */
long mdl_count(double x, long min);

#endif
