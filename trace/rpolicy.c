/*
** rpolicy.c — the bookkeeping of Radiance's rays (spec rpict.md §2):
** rayorigin's weights, levels and refusals, one counted walk per traced
** ray (counted by kind as the counting rpict counts: primary, shadow,
** ambient, specular, transmitted), distant sources for rays that miss,
** straight continuation, and the shadow test of one source sample (§4.6).
*/
#include "trace/rpolicy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RP_REFL (RP_RSHADOW | RP_REFLECTED | RP_RAMBIENT | RP_RSPECULAR)

/* The counter a walk goes into: the counting build's order of tests. */
static int kind_of(int rtype)
{
    if (rtype & RP_PRIMARY)
        return TRC_K_PRIMARY;
    if (rtype & RP_SHADOW)
        return TRC_K_SHADOW;
    if (rtype & RP_AMBIENT)
        return TRC_K_DIFFUSE;
    if (rtype & (RP_SPECULAR | RP_REFLECTED | RP_REFRACTED))
        return TRC_K_SPECULAR;
    return TRC_K_TRANSMITTED;
}

/* Russian roulette (-lr <= 0): 1 to keep r, perhaps promoted. */
static int roulette(TrcRP *rp, RpRay *r)
{
    double lw = rp->o.lw;
    if (rp->o.lr < 0 && r->rlvl > -rp->o.lr)
        return 0;
    if (r->rweight >= lw)
        return 1;
    if (trc_rng_uniform(&rp->rng) > r->rweight / lw)
        return 0;
    for (int i = 0; i < 3; i++)
        r->coef[i] *= lw / r->rweight;
    r->rweight = lw;
    return 1;
}

int rp_origin(TrcRP *rp, RpRay *r, int type, const RpRay *parent, const double coef[3])
{
    double w = 1.0;
    memset(r, 0, sizeof *r);
    r->rsrc = -1;
    r->w.rot = RC_FHUGE;
    r->rxt = r->rmt = RC_FHUGE;
    if (coef) {
        memcpy(r->coef, coef, sizeof r->coef);
        w = rp_smax(coef) > 1.0 ? 1.0 : rp_smax(coef);
    } else {
        r->coef[0] = r->coef[1] = r->coef[2] = 1.0;
    }
    r->rtype = type;
    r->parent = parent;
    if (!parent) {
        r->crtype = type;
        r->rweight = w;
        memcpy(r->cext, rp->o.me, sizeof r->cext);    /* the global medium */
    } else {
        if (parent->w.rot >= 0.99 * RC_FHUGE)
            return 0;                   /* continuation of a miss */
        r->rlvl = parent->rlvl + ((type & RP_REFL) != 0);
        r->rsrc = (type & RP_REFL) ? -1 : parent->rsrc;
        r->crtype = parent->crtype | type;
        r->rweight = parent->rweight * w;
        memcpy(r->w.org, parent->w.rop, sizeof r->w.org);
        if (!(type & RP_REFL) && parent->w.rmax > RC_FTINY)
            r->w.rmax = parent->w.rmax - parent->w.rot;
        /* the medium goes on; the weight loses what its weakest channel
        ** absorbed on the parent's way (an estimate, as Radiance's) */
        memcpy(r->cext, parent->cext, sizeof r->cext);
        double e = parent->cext[0] < parent->cext[1] ? parent->cext[0] : parent->cext[1];
        if (parent->cext[2] < e)
            e = parent->cext[2];
        e *= parent->w.rot;
        if (e > 0.1)
            r->rweight = e > 92 ? 0.0 : r->rweight * exp(-e);
    }
    if (r->rweight <= 0.0)
        return 0;
    if (r->crtype & RP_SHADOW)
        return 1;                       /* shadow rays always finish */
    if (rp->o.lr <= 0 && coef)
        return roulette(rp, r);
    return r->rweight >= rp->o.lw && r->rlvl <= abs(rp->o.lr);
}

int rp_walk(TrcRP *rp, RpRay *r)
{
    TrcCount c = { 0 };
    TrcKindCount *k = &rp->cnt.k[kind_of(r->rtype)];
    double rmax = r->w.rmax, org[3], dir[3];
    memcpy(org, r->w.org, sizeof org);          /* trc_ray_init resets the ray */
    memcpy(dir, r->w.dir, sizeof dir);
    trc_ray_init(&r->w, org, dir);
    r->w.rmax = rmax;
    int hit = trc_trace(rp->ts, &r->w, &c);
    trc_kind_add_walk(k, &c);
    if (rp->amb && rp->o.aa > 1e-6 && trc_amb_depth(rp->amb) > 0)
        trc_kind_add_walk(&rp->cnt_amb.k[kind_of(r->rtype)], &c);
    rp->ncall++;
    rp->pixcost_acc += (double)(c.cells + c.tests);
    return hit;
}

const RadObj *rp_material(const TrcRP *rp, RpRay *r, int32_t *midx)
{
    const RadScene *sc = trc_oct_scene(r->w.ro.oct);
    int32_t m = rad_material(sc, r->w.ro.idx);
    (void)rp;
    *midx = m;
    return m == RAD_VOID ? NULL : &sc->obj[m];
}

/* A ray that hit nothing may see a distant source (Radiance's sourcehit):
** the first `source` whose disk holds the direction, in list order. */
static void distant(TrcRP *rp, RpRay *r)
{
    int n = trc_rsrc_count(rp->src);
    for (int i = 0; i < n; i++) {
        const TrcRSource *s = trc_rsrc_get(rp->src, i);
        if (s->shape != TRC_RS_DISTANT || (s->flags & TRC_RSF_VIRTUAL))
            continue;
        const RadObj *o = &rp->sc->obj[s->obj];
        double cosmax = cos(0.5 * o->fargs[3] * (3.14159265358979323846 / 180.0));
        if (rc_dot(r->w.dir, s->loc) < cosmax)
            continue;
        r->w.ro.oct = rp->root;
        r->w.ro.idx = s->obj;
        r->w.surf = r->w.ro;
        r->w.rod = 1.0;
        rp_light(rp, r, &rp->sc->obj[s->mat], s->mat);
        return;
    }
}

void rp_absorb(const double cext[3], double len, double f[3])
{
    for (int i = 0; i < 3; i++) {
        double e = len * cext[i];
        f[i] = e <= RC_FTINY ? 1.0 : e > 92 ? 0.0 : exp(-e);
    }
}

/* Radiance applies the absorption after shading, with the medium the
** shading left (a dielectric hit from inside sets it on the ray). */
static void absorb(RpRay *r)
{
    double f[3];
    if (r->cext[0] + r->cext[1] + r->cext[2] <= 0)
        return;
    rp_absorb(r->cext, r->w.rot, f);
    for (int i = 0; i < 3; i++)
        r->col[i] *= f[i];
}

void rp_trace(TrcRP *rp, RpRay *r)
{
    int32_t midx;
    if (rp_walk(rp, r)) {
        const RadObj *m = rp_material(rp, r, &midx);
        if (m)
            rp_shade(rp, r, m, midx);
        else
            rp_pass(rp, r);
    } else if (r->w.aft) {
        r->w.rot = RC_FHUGE;
    } else {
        distant(rp, r);
    }
    absorb(r);
}

double rp_distance(const RpRay *r)
{
    return rp_lum(r->mcol) > 0.5 * rp_lum(r->col) ? r->rmt : r->rxt;
}

void rp_pass(TrcRP *rp, RpRay *r)
{
    RpRay t;
    if (!rp_origin(rp, &t, RP_TRANS, r, NULL) && r->w.rot >= 0.99 * RC_FHUGE)
        return;
    memcpy(t.w.org, r->w.rop, sizeof t.w.org);
    memcpy(t.w.dir, r->w.dir, sizeof t.w.dir);
    rp_trace(rp, &t);
    memcpy(r->col, t.col, sizeof r->col);
    memcpy(r->mcol, t.mcol, sizeof r->mcol);
    r->rmt = r->w.rot + t.rmt;
    r->rxt = r->w.rot + t.rxt;
}

int rp_shadow(TrcRP *rp, const RpRay *parent, const double org[3], int type, int src,
              const double dir[3], double col[3], TrcObj *blocker)
{
    const TrcRSource *s = trc_rsrc_get(rp->src, src);
    RpRay sr;
    int32_t midx;
    rp_origin(rp, &sr, type, parent, NULL);
    if (!parent) {
        sr.crtype = sr.rtype = type;
        sr.rweight = 1.0;
    }
    sr.rsrc = src;
    memcpy(sr.w.org, org, sizeof sr.w.org);
    memcpy(sr.w.dir, dir, sizeof sr.w.dir);
    blocker->oct = NULL;
    if (!rp_walk(rp, &sr))
        return 2;
    /* the object that stands for the source: a virtual source's relay */
    int32_t so = (s->flags & TRC_RSF_VIRTUAL) ? s->relay : s->obj;
    if (sr.w.ro.oct == rp->root && sr.w.ro.idx == so && !(s->flags & TRC_RSF_FOLLOW))
        return 2;
    *blocker = sr.w.surf;
    const RadObj *m = rp_material(rp, &sr, &midx);
    if (m)
        rp_shade(rp, &sr, m, midx);
    else
        rp_pass(rp, &sr);
    int lit = rp_mean(sr.col) > RC_FTINY;   /* judged before the medium */
    absorb(&sr);
    memcpy(col, sr.col, 3 * sizeof *col);
    return lit;
}
