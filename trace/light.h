/*
** light.h — private to the mini tracer (shade.c, light.c): light sources
** and the stage (the walk's scene plus its sources).
*/
#ifndef TRACE_LIGHT_H
#define TRACE_LIGHT_H

#include "trace/trace.h"

#define TRC_PI       3.14159265358979323846
#define TRC_MAXDEPTH 64     /* hard ray depth limit when -lr 0 (none) is asked */

enum { TRC_SRC_SPHERE, TRC_SRC_POLY, TRC_SRC_RING, TRC_SRC_DISTANT };

typedef struct TrcSource {
    int32_t obj;            /* object index in the root octree */
    int     shape;          /* SRC_* */
    int     mtype;          /* RAD_LIGHT, RAD_ILLUM, RAD_GLOW, RAD_SPOTLIGHT */
    double  col[3];         /* emitted radiance */
    double  maxrad;         /* glow: a source only within this distance */
    double  spotcos, spotdir[3];    /* spotlight cone (cos of half angle) */
    /* shape */
    double  c[3], r;        /* sphere */
    const RadFace *face;    /* polygon */
    double *cdf;            /* polygon: fan triangle areas, cumulative */
    double  n[3], u[3], v[3], r0, r1;   /* ring */
    double  dir[3], cosmax, omega;      /* distant */
} TrcSource;

struct TrcStage {
    const TrcScene *ts;
    const TrcOct   *root;
    TrcShadeParams  p;
    double          dt;     /* -dt, 0 = off */
    TrcSource         *src;
    int             nsrc;
    int32_t        *srcof;  /* root object -> source index, -1 */
    int32_t         nroot;
};

/* A real argument of a material or surface, or dflt if missing. */
static inline double trc_farg(const RadObj *o, int i, double dflt)
{
    return i < o->nfargs ? o->fargs[i] : dflt;
}

/* u, v completing the unit vector w to an orthonormal basis. */
void trc_basis(const double w[3], double u[3], double v[3]);

/* A random point of source s seen from p: unit direction l, distance
** (FHUGE for a distant source), solid angle.  0 if s cannot light p. */
int  trc_light_sample(TrcRng *g, const TrcSource *s, const double p[3],
                      double l[3], double *dist, double *omega);
/* Does light of s reach along -l at that distance (glow radius, spot cone)? */
int  trc_light_reaches(const TrcSource *s, const double l[3], double dist);

#endif
