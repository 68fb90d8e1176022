/*
** rsrcint.h — the insides of the light-source list (rsource.c, rsrcpart.c,
** rsrcobst.c, rsrcvirt.c).  Not for the rest of trace/: they use
** trace/rsource.h.
**
** Radiance keeps some source values in single precision (srad, ss2, the
** spot's size and focal length); we round them to float where it does,
** since the seed origins and partition decisions depend on them.
*/
#ifndef TRACE_RSRCINT_H
#define TRACE_RSRCINT_H

#include "trace/rsource.h"
#include "trace/trcint.h"

#define RS_MAXSPART   64        /* partitions per source, and the split budget */
#define RS_SHADCACHE  20        /* shadow cache resolution */
#define RS_MAX2SHADE  200       /* sources whose caches are seeded at start-up */
#define RS_MAXSOURCES 1000000   /* real plus virtual */
#define RS_MAXRELAUNCH 100000   /* re-launches of one seed ray (a safety net) */
#define RS_MAXLEVELS  64        /* -dr levels followed (recursion bound) */
#define RS_PI 3.14159265358979323846

/* A spotlight cone (Radiance's SPOT). */
typedef struct RsSpot {
    double aim[3];          /* unit aim direction; distant virtual: disk centre */
    double siz;             /* cone solid angle (distant virtual: beam area) */
    double flen;            /* focal length; < 0 for a beam */
} RsSpot;

/* The shadow (obstruction) cache of one source. */
typedef struct RsCache {
    double  u[3], v[3];     /* flat: unit frame in the source plane */
    double  o[3];           /* distant: grid origin on the cube face */
    double  e1, e2;         /* distant: 1/extent of the grid */
    int     ax;             /* distant: the major axis */
    int     len;            /* cells */
    int32_t *obs;           /* root object per cell, -1 = none */
} RsCache;

/* One partition of a source: Radiance's integer centre and size, in
** 1/RS_MAXSPART of the half-size vectors. */
typedef struct RsPart {
    int cent[3], size[3];
} RsPart;

struct TrcRSources {
    const TrcScene *ts;
    const TrcOct   *root;
    TrcRSource *src;
    RsSpot     *spot;       /* per source, valid with TRC_RSF_SPOT */
    RsCache    *cache;      /* per source, obs NULL = no cache */
    int         n, cap;
    int         nactive;    /* sources not SKIP (Radiance's maxcntr) */
    int32_t    *srcof;      /* root object -> real source, -1 */
    int32_t     nroot;
    uint8_t    *clipmod;    /* root object -> listed by an antimatter */
    double      ds, dj;     /* -ds, -dj */
    TrcRng      rng;        /* start-up draws (-u+ perpendiculars, pretest points) */
    int         urand;      /* -u+ */
    int         started;    /* trc_rsrc_start done */
    int         nprism;     /* prism relays seen and left out (no .cal evaluator) */
};

/* ---- rsource.c ---------------------------------------------------------- */
/* Append a source record (zeroed, parent -1); -1 with err at the limit. */
int  rs_new_source(TrcRSources *L, RcErr *err);
/* Radiance's getperpendicular: a unit vector normal to unit v (random
** orientation when L->urand). */
void rs_perpendicular(TrcRSources *L, double out[3], const double v[3]);
/* Is root object obj's material opaque by Radiance's isopaque rule? */
int  rs_opaque(const TrcRSources *L, int32_t obj);
/* The object whose intersection Radiance's srcvalue tests: the relay of
** a virtual source, else the emitter. */
int32_t rs_object(const TrcRSource *s);
/* Does ray r (origin, unit direction set) hit root object obj?  On a hit
** r holds it.  No walk, nothing counted. */
int  rs_hit(const TrcRSources *L, int32_t obj, TrcRay *r);
/* Spotlight test of Radiance's spotout: 1 if dir from org is outside. */
int  rs_spotout(const RsSpot *s, const double org[3], const double dir[3]);

/* The material a relay object relays with (Radiance's vsmaterial: an
** illum's alternate material, if it names one), NULL if none. */
const RadObj *rs_relay_material(const TrcRSources *L, int32_t obj);

/* ---- rsrcpart.c --------------------------------------------------------- */
/* The partitions of source si seen from p by a ray of weight w (§4.2 step
** 2), in Radiance's order.  Returns how many (0..RS_MAXSPART). */
int  rs_partition(const TrcRSources *L, int si, const double p[3], double w,
                  RsPart part[RS_MAXSPART]);
/* The sample of partition pt of source si from p (§4.2 steps 3–4),
** np = partitions of this call.  0 if dropped. */
int  rs_sample(const TrcRSources *L, int si, const RsPart *pt, int np,
               const double p[3], TrcRng *rng, TrcRSample *out);

/* ---- rsrcobst.c --------------------------------------------------------- */
/* Allocate the caches of all sources and seed the first RS_MAX2SHADE as
** rpict does; walks counted into *k. */
int  rs_cache_init(TrcRSources *L, TrcKindCount *k, RcErr *err);
void rs_cache_free(TrcRSources *L);

/* ---- rsrcvirt.c --------------------------------------------------------- */
/* Make the virtual sources of -dr levels through mirror relays, pretested
** with fn at -dp. */
int  rs_virtuals(TrcRSources *L, const TrcROpts *o, TrcRShadowFn fn, void *ctx,
                 RcErr *err);

#endif
