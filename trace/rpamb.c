/*
** rpamb.c — the ray policy's side of the ambient calculation: Radiance's
** multambient call for one side of a hit, with the ambient rays and the
** leak tests that the ambient module asks for traced as the policy's
** rays (RAMBIENT or TAMBIENT children, SHADOW leak tests).
*/
#include "trace/rpolicy.h"

#include <string.h>

typedef struct AmbCtx {
    TrcRP *rp;
    RpRay *parent;
} AmbCtx;

static int ambient_ray(void *ctx, const double org[3], const double dir[3],
                       const double coef[3], int back, double col[3], double *dist)
{
    AmbCtx *a = ctx;
    RpRay c;
    if (!rp_origin(a->rp, &c, back ? RP_TAMBIENT : RP_RAMBIENT, a->parent, coef)) {
        *dist = RC_FHUGE;
        return 0;
    }
    memcpy(c.w.org, org, sizeof c.w.org);
    memcpy(c.w.dir, dir, sizeof c.w.dir);
    rp_trace(a->rp, &c);
    memcpy(col, c.col, sizeof c.col);
    *dist = rp_distance(&c);    /* through glass: what lies beyond */
    return 1;
}

/* A leak test: blocked by the first surface unless it is transparent
** (then it goes on, one more walk), at most maxdist from org. */
static int leak_ray(void *ctx, const double org[3], const double dir[3], double maxdist)
{
    AmbCtx *a = ctx;
    RpRay s;
    double o[3];
    memcpy(o, org, sizeof o);
    for (int pass = 0; pass < 16 && maxdist > RC_FTINY; pass++) {
        int32_t m;
        rp_origin(a->rp, &s, RP_RSHADOW, NULL, NULL);
        memcpy(s.w.org, o, sizeof o);
        memcpy(s.w.dir, dir, sizeof s.w.dir);
        s.w.rmax = maxdist;
        if (!rp_walk(a->rp, &s))
            return 0;
        m = rad_material(trc_oct_scene(s.w.ro.oct), s.w.ro.idx);
        if (m != RAD_VOID && !rad_is_transparent(trc_oct_scene(s.w.ro.oct), m))
            return 1;
        memcpy(o, s.w.rop, sizeof o);
        maxdist -= s.w.rot;
    }
    return 0;
}

/* The -ai/-ae list's verdict on r's hit, tested as rpict tests it: on
** the modifier the hit record names (for an instance with a modifier,
** the instance's), if the list knows it (ambnotify.c). */
static int computes_ambient(const TrcRP *rp, const RpRay *r)
{
    int mode = rp->o.amblist.mode;
    if (mode == TRC_AMB_ALL || !r->w.ro.oct)
        return 1;
    int32_t m = trc_oct_scene(r->w.ro.oct)->obj[r->w.ro.idx].mod;
    return rp_amb_listed(rp, r->w.ro.oct, m) == (mode == TRC_AMB_INCLUDE);
}

void rp_ambient(TrcRP *rp, RpRay *r, const double coef[3], const double n[3], int back)
{
    AmbCtx a = { rp, r };
    if (!rp->amb)
        return;
    if (!computes_ambient(rp, r)) {     /* -av, no lookup, no record */
        trc_amb_constant(rp->amb, coef, r->col);
        return;
    }
    trc_amb_multambient_side(rp->amb, &rp->rng, coef, r->w.rop, n, back, r->rweight,
                             ambient_ray, leak_ray, &a, r->col);
}
