/*
** rsource.h — Radiance's light sources as rpict and rtrace sample them
** (spec rpict.md §4.1–4.4): the source list, per-hit partitions (-ds) with
** jitter (-dj), the source value along a sample (no walk), the shadow
** (obstruction) cache with its start-up seeding, and virtual sources
** through mirrors and prisms (-dr, -dp pretest).  Private to trace/.
**
** The selection of samples by -dt/-dc and the shadow rays themselves are
** the ray policy's (rpolicy.c); this module says what the samples are.
*/
#ifndef TRACE_RSOURCE_H
#define TRACE_RSOURCE_H

#include "trace/trace.h"

enum { TRC_RS_FLAT, TRC_RS_SPHERE, TRC_RS_CYLINDER, TRC_RS_DISTANT };

enum {                              /* Radiance's source flags */
    TRC_RSF_SPOT = 1,               /* spotlight: cone, focal length */
    TRC_RSF_PROX = 2,               /* glow: lights only within `prox` */
    TRC_RSF_SKIP = 4,               /* never sampled */
    TRC_RSF_VIRTUAL = 8,            /* an image through a relay */
    TRC_RSF_FOLLOW = 16,            /* shadow rays follow the relay chain */
    TRC_RSF_CIRC = 32               /* circular (sphere, ring, distant) */
};

typedef struct TrcRSource {
    int32_t obj;            /* the emitting object in the root octree */
    int32_t mat;            /* its material, an index of the root scene */
    int     mtype;          /* RAD_LIGHT, RAD_ILLUM, RAD_GLOW, RAD_SPOTLIGHT */
    int     shape;          /* TRC_RS_* */
    int     flags;          /* TRC_RSF_* */
    double  col[3];         /* emitted radiance (the material's colour) */
    double  loc[3];         /* centre; distant: unit direction toward it */
    double  ss[3][3];       /* Radiance's half-size vectors U, V, W */
    double  ss2;            /* flat: area; distant: solid angle */
    double  srad;           /* radius */
    double  prox;           /* TRC_RSF_PROX: the glow radius */
    int     parent;         /* virtual: the source it is an image of; else -1 */
    int32_t relay;          /* virtual: the relay object (root octree); else -1 */
} TrcRSource;
/* A virtual source copies its parent's obj, mat, mtype, col, shape and
** radii (obj is then the real emitter at the end of the relay chain); the
** object a shadow ray must hit to see it is `relay` (Radiance's so), the
** real source's `obj`.  Flat sources keep the unit normal in ss[2]. */

typedef struct TrcRSources TrcRSources;

/* Trace the shadow ray of a direct() sample, continuations through
** transparent surfaces and relays included, from org along unit dir aimed
** at source src.  Returns 1 if the source is reached, with col = what
** arrives (the source's value times the transmission on the way), else 0.
** Supplied by the ray policy: the start-up pretest of virtual sources
** traces its rays with it (counted there as shadow rays). */
typedef int (*TrcRShadowFn)(void *ctx, int src, const double org[3], const double dir[3],
                            double col[3]);

/* The sources of the scene under the options' -ds -dj -dr -dp (-u for the
** sampling of 5+-gons): the list (real sources first, in object order,
** then virtual ones), the shadow caches seeded as rpict does at start-up
** (the seed walks are counted into startup->k[TRC_K_PRIMARY], as the
** counting rpict counts them), virtual sources made and pretested through
** fn.  NULL with err on failure.  No sources is not an error. */
TrcRSources *trc_rsrc_new(const TrcScene *ts, const TrcROpts *o, TrcCounts *startup,
                          TrcRShadowFn fn, void *ctx, RcErr *err);
void trc_rsrc_free(TrcRSources *L);

/* trc_rsrc_new in two steps, for a shadow function whose context needs
** the list itself (the source records, trc_rsrc_value): make builds the
** real sources only (no rays); start seeds the caches and makes the
** virtual sources, as trc_rsrc_new does.  During start the list grows
** (fn may be called for source indices up to trc_rsrc_count()-1; do not
** keep record pointers across calls).  start returns 0, or -1 with err. */
TrcRSources *trc_rsrc_make(const TrcScene *ts, const TrcROpts *o, RcErr *err);
int          trc_rsrc_start(TrcRSources *L, const TrcROpts *o, TrcCounts *startup,
                            TrcRShadowFn fn, void *ctx, RcErr *err);

int               trc_rsrc_count(const TrcRSources *L);
const TrcRSource *trc_rsrc_get(const TrcRSources *L, int i);
/* The real source whose emitting object is root object obj, or -1. */
int               trc_rsrc_of_object(const TrcRSources *L, int32_t obj);

/* One sample of a source seen from a hit point (§4.2 steps 1–4). */
typedef struct TrcRSample {
    int    src;             /* source index */
    double dir[3];          /* unit, from the hit point */
    double dist;            /* to the sample point; RC_FHUGE if distant */
    double dom;             /* solid angle it stands for (spotlights: after
                            ** the focal-length adjustment) */
    int    np;              /* partitions of its source in this call
                            ** (Radiance's si.np, before drops): the shadow
                            ** cache of step 5 is consulted when it is 1 */
} TrcRSample;

/* The samples of source si seen from p by a ray of weight rweight:
** partitions by -ds, jittered by -dj, with the drops of steps 1–4.
** Returns how many were written (at most max; 64 always suffice).  rng
** may be NULL when -dj is 0.  The jitter positions are random, not
** Radiance's quasi-random sequence (counts agree on average). */
int trc_rsrc_samples(const TrcRSources *L, int si, const double p[3], double rweight,
                     TrcRng *rng, TrcRSample *out, int max);

/* Step 7: the radiance of the source along sample s from p, found by
** intersecting the source (or the relay chain of a virtual source) only:
** no walk, nothing counted.  0 on an aiming failure (col black). */
int trc_rsrc_value(const TrcRSources *L, const TrcRSample *s, const double p[3],
                   double col[3]);

/* The shadow cache (Radiance's obstruction cache) is mutable state of one
** render: not for concurrent use.  Sources that are SKIP, PROX, SPOT or
** virtual have none (both calls below then do nothing). */
/* Step 5, for a sample with np == 1: does the cached blocker of this
** direction stop the ray from p?  (An intersection, not a walk.)  Radiance
** records blockers (trc_rsrc_note_blocker) when the source gave exactly
** one sample in the call, which is not always the same test. */
int  trc_rsrc_cached_blocked(const TrcRSources *L, const TrcRSample *s, const double p[3]);
/* A shadow ray of one-sample source si from org along dir was blocked by
** `blocker` (the first surface it hit, Radiance's sr.ro): remember it if
** it can be recorded (a plain root-octree surface, not the source, not
** listed by an antimatter, opaque material: §4.3). */
void trc_rsrc_note_blocker(TrcRSources *L, int si, const double org[3],
                           const double dir[3], TrcObj blocker);

#endif
