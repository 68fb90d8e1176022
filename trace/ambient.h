/*
** ambient.h — Radiance's indirect (ambient) calculation as rpict and
** rtrace do it (spec rpict.md §5): the -ab bounce counter, uncached
** hemispheres (-aa 0), the ambient cache (lookups with the accuracy test,
** new records with -ad divisions and -as super-samples, the record radii
** and their bounds from -ar and the scene cube, leak tests), and the
** constant -av beyond -ab.  Private to trace/.
**
** The cache is the state of one render: not shared between threads.
*/
#ifndef TRACE_AMBIENT_H
#define TRACE_AMBIENT_H

#include "trace/trace.h"

typedef struct TrcAmb TrcAmb;

typedef struct TrcAmbStats {
    int64_t lookups;        /* cache lookups (multambient calls that looked) */
    int64_t hits;           /* lookups answered by the cache */
    int64_t records;        /* records stored */
    int64_t hemispheres;    /* hemispheres sampled (cached or not) */
    int64_t samples;        /* ambient rays asked for (traced or refused) */
    int64_t supersamples;   /* of those, super-samples */
    int64_t leaktests;      /* leak-test rays */
    int64_t loaded;         /* records read from the ambient file */
} TrcAmbStats;

/* Trace one ambient sample: a ray from org along unit dir, child of the
** ray being shaded, with rayorigin coefficient coef (Radiance's: 0.5 grey
** for cached records, c/N^2 uncached); back != 0 for the back side
** (TAMBIENT, else RAMBIENT).  The callee applies rayorigin's -lw/-lr
** acceptance: returns 0 if the ray was refused (not traced), else 1 with
** col = the ray's radiance (not multiplied by coef) and *dist = its hit
** distance (RC_FHUGE on a miss).  The callee's shading may call
** trc_amb_multambient again (the next bounce). */
typedef int (*TrcAmbRayFn)(void *ctx, const double org[3], const double dir[3],
                           const double coef[3], int back, double col[3],
                           double *dist);
/* A leak-test ray (SHADOW kind) from org along unit dir, at most maxdist
** long: 1 if an opaque surface blocks it. */
typedef int (*TrcAmbLeakFn)(void *ctx, const double org[3], const double dir[3],
                            double maxdist);

/* The cache for a scene whose octree cube is (org, size), with the
** options' -ab -aa -ar -ad -as -av -aw -lw.  With o->af set (and -aa >
** 0), the records of that file, in Radiance's ambient file format, are
** loaded first (a missing file counts as empty); a bad file fails the
** call with a message saying why.  New records stay in memory unless
** trc_amb_append_file() asks for them to be written. */
TrcAmb *trc_amb_new(const TrcROpts *o, const double cube_org[3], double cube_size,
                    RcErr *err);
/* on != 0: trc_amb_close appends the new records to the -af file.  Off
** by default, since the values are only as good as the caller's shading
** and a Radiance render reusing the file would show them. */
void    trc_amb_append_file(TrcAmb *a, int on);
/* Reports running out of memory during the render (records then went
** unstored) and appends to the ambient file if asked; 0 or -1 with err. */
int     trc_amb_close(TrcAmb *a, RcErr *err);
void    trc_amb_free(TrcAmb *a);

/* Radiance's multambient (§5.1): add to acol the indirect light arriving
** at p for reflection coefficient coef (the material's diffuse colour
** times the side's diffuse fraction), with n the oriented unperturbed
** normal of the side sampled (pointing into the hemisphere), for a ray of
** weight rweight (Radiance's rweight) and reflection level rlvl.  Traces
** through fn/leak as needed; rng gives the sample positions. */
void trc_amb_multambient(TrcAmb *a, TrcRng *rng, const double coef[3],
                         const double p[3], const double n[3], double rweight,
                         TrcAmbRayFn fn, TrcAmbLeakFn leak, void *ctx,
                         double acol[3]);

/* The same for either side: back != 0 samples the back side (diffuse
** transmission; n then points away from the incident ray), so the
** samples are TAMBIENT rays, which do not raise rlvl.
** trc_amb_multambient is this with back = 0. */
void trc_amb_multambient_side(TrcAmb *a, TrcRng *rng, const double coef[3],
                              const double p[3], const double n[3], int back,
                              double rweight, TrcAmbRayFn fn, TrcAmbLeakFn leak,
                              void *ctx, double acol[3]);

/* The value multambient gives when it traces nothing: coef times -av,
** or with -aw the log-average with the records' values.  For callers
** that exclude a modifier (-ai/-ae lists, spec §5.1 rule 1). */
void trc_amb_constant(const TrcAmb *a, const double coef[3], double acol[3]);

/* Pricing (ambprice.c): from now on new records sample no hemisphere but
** copy the shape and value of model's nearest record (model must outlive
** a).  Lookups, their decisions and the record count stay as they are. */
void trc_amb_price_from(TrcAmb *a, const TrcAmb *model);

/* The hemisphere calculation in progress, if any: 0 at the top level;
** the ray policy uses it to tell ambient descendants (not needed for
** counting, kept for -i). */
int  trc_amb_depth(const TrcAmb *a);
void trc_amb_stats(const TrcAmb *a, TrcAmbStats *s);

/* Pieces exposed for the tests (spec §5.2, §5.3). */
/* Divisions per axis for a hemisphere of weight wt at -ad ad; cached
** hemispheres have at least 7. */
int  trc_amb_divisions(int ad, double wt, int cached);
/* Super-samples for a hemisphere of N divisions and weight wt at -as as
** (0 when Radiance would not super-sample). */
int  trc_amb_supersamples(int as, int ndiv, double wt);
/* minarad and maxarad from -ar and the cube size. */
void trc_amb_radius_bounds(int ar, double cube_size, double *minarad, double *maxarad);

#endif
