/*
** trcint.h — trace/ internals shared by walk.c, hit.c, inst.c, scene.c.
** Not for other modules.
*/
#ifndef TRCINT_H
#define TRCINT_H

#include "trace/trace.h"

/* Material class of an object, for rayreject's material rule. */
enum { TRC_MAT_NONE = 0, TRC_MAT_OPAQUE = 1, TRC_MAT_TRANSP = 2 };

/* Cone family record with its canonical transform (spec §6.4). */
typedef struct TrcCone {
    const RadCone *c;
    double tm[4][4];
} TrcCone;

/* What the intersection routines need of one object, fixed at scene
** build time so tracing only reads. */
typedef struct TrcGeom {
    int16_t kind;               /* RAD_* type after rad_prepare, -1 = never hit */
    uint8_t mat;                /* TRC_MAT_* of material(obj) */
    int32_t gmod;               /* modifier as a global index (rule 6) */
    union {
        const RadFace *face;
        struct { double c[3], r; } sph;
        const TrcCone *cone;
        struct { const OctInstance *inst; const TrcOct *sub; } in;
    } u;
} TrcGeom;

struct TrcOct {
    const OctTree *tree;
    TrcTree  walk;
    int32_t  base;              /* global index of object 0 (Radiance appends
                                ** instance objects after the main scene's) */
    int32_t  nobj;
    TrcGeom *g;
    int      building;          /* cycle guard while loading instances */
};

struct TrcScene {
    TrcOct **oct;               /* oct[0] is the main octree */
    int      noct;
    size_t   capoct;
    int32_t  nglobal;           /* next global index */
    RcArena *arena;
};

/* Set test for an octree of objects (the ctx is the TrcOct). */
void trc_oct_setfn(void *ctx, TrcRay *r, const int32_t *ids, int n, TrcCount *cnt);

/* The instance routine (inst.c). */
int trc_hit_instance(const TrcOct *o, int32_t idx, TrcRay *r, TrcCount *cnt);

/* Cone family transform (cone.c). */

/* Point / direction through a 4x4 row-vector matrix, strict sums (spec). */
void trc_mult_point(const double m[4][4], const double p[3], double out[3]);
void trc_mult_vector(const double m[4][4], const double v[3], double out[3]);

#endif
