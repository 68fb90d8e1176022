/*
** rpdirect.c — Radiance's direct calculation at a hit (spec rpict.md
** §4.2, §4.5): every sample of every source with its coefficient and
** potential (no walks), sorted brightest first; shadow rays for the
** samples that -dt and -dc say are worth testing, at least two; the
** untested rest added by each source's running hit rate.
*/
#include "trace/rpolicy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXPART 64              /* partitions of one source (§4.2) */
#define MINTESTED 2             /* samples always tested (MINSHADCNT) */

typedef struct Cand {
    TrcRSample s;
    double coef[3];             /* the material's, times dom */
    double val[3];              /* potential: source value times coef */
    double brt;                 /* lum(val); then the tail sum */
    int    single;              /* its source gave one sample */
} Cand;

/* Per render: the candidate buffer and the sources' hit statistics. */
struct RpDirState {
    Cand   *cand;
    int     cap;
    double *nhits, *ntests;
    int     nsrc;
};
typedef struct RpDirState DirState;

int rp_direct_init(TrcRP *rp)
{
    int n = trc_rsrc_count(rp->src);
    DirState *ds = rc_alloc(sizeof *ds);
    if (!ds)
        return -1;
    memset(ds, 0, sizeof *ds);
    ds->nsrc = n;
    ds->nhits = rc_alloc(sizeof(double) * (size_t)(n ? n : 1));
    ds->ntests = rc_alloc(sizeof(double) * (size_t)(n ? n : 1));
    rp->dstate = ds;
    if (!ds->nhits || !ds->ntests)
        return -1;
    for (int i = 0; i < n; i++) {
        ds->nhits[i] = 1;
        ds->ntests[i] = 2;
    }
    return 0;
}

void rp_direct_free(TrcRP *rp)
{
    DirState *ds = rp->dstate;
    if (!ds)
        return;
    rc_free(ds->cand);
    rc_free(ds->nhits);
    rc_free(ds->ntests);
    rc_free(ds);
    rp->dstate = NULL;
}

static int grow(DirState *ds, int need)
{
    if (need <= ds->cap)
        return 0;
    int cap = ds->cap ? ds->cap : 256;
    while (cap < need)
        cap *= 2;
    Cand *c = rc_realloc(ds->cand, sizeof(Cand) * (size_t)cap);
    if (!c)
        return -1;
    ds->cand = c;
    ds->cap = cap;
    return 0;
}

static int by_brightness(const void *a, const void *b)
{
    double x = ((const Cand *)a)->brt, y = ((const Cand *)b)->brt;
    return x < y ? 1 : x > y ? -1 : 0;
}

/* Is direction v on the far side of the surface r hit (TSHADOW)? */
static int through(const RpRay *r, const double v[3])
{
    double d = rc_dot(v, r->w.ron);
    return r->w.rod > 0 ? d < -RC_FTINY : d > RC_FTINY;
}

/* The samples of all sources with a positive potential into ds->cand. */
static int gather(TrcRP *rp, DirState *ds, RpRay *r, RpCoefFn coef, void *ctx)
{
    TrcRSample tmp[MAXPART];
    int n = 0;
    for (int si = 0; si < ds->nsrc; si++) {
        int k = trc_rsrc_samples(rp->src, si, r->w.rop, r->rweight, &rp->rng, tmp, MAXPART);
        rp->npot += k;
        if (rp->amb && rp->o.aa > 1e-6 && trc_amb_depth(rp->amb) > 0)
            rp->npot_amb += k;
        if (grow(ds, n + k) < 0)
            return n;
        for (int j = 0; j < k; j++) {
            Cand *c = &ds->cand[n];
            if (tmp[j].np == 1 && trc_rsrc_cached_blocked(rp->src, &tmp[j], r->w.rop)) {
                ds->ntests[si]++;           /* counted as a test, no ray */
                continue;
            }
            c->s = tmp[j];
            c->single = k == 1;
            coef(ctx, c->s.dir, c->s.dom, c->coef);
            if (rp_smax(c->coef) <= 0)
                continue;
            if (!trc_rsrc_value(rp->src, &c->s, r->w.rop, c->val))
                continue;
            double f[3];            /* the medium's share on the way */
            rp_absorb(r->cext, c->s.dist, f);
            for (int i = 0; i < 3; i++)
                c->val[i] *= c->coef[i] * f[i];
            c->brt = rp_lum(c->val);
            if (c->brt > 0)
                n++;
        }
    }
    return n;
}

void rp_direct(TrcRP *rp, RpRay *r, RpCoefFn coef, void *ctx)
{
    DirState *ds = rp->dstate;
    if (!ds || ds->nsrc <= 0)
        return;
    int n = gather(rp, ds, r, coef, ctx), sn, nhits = 0;
    if (n == 0)
        return;
    if (rp->price) {            /* a pricing pass: unshadowed, no rays */
        for (sn = 0; sn < n; sn++)
            for (int i = 0; i < 3; i++)
                r->col[i] += ds->cand[sn].val[i];
        return;
    }
    Cand *c = ds->cand;
    qsort(c, (size_t)n, sizeof *c, by_brightness);
    double *tail = rc_alloc(sizeof(double) * (size_t)n), hwt = 0;
    if (!tail)
        return;
    tail[n - 1] = c[n - 1].brt;
    for (sn = n - 1; sn > 0; sn--)
        tail[sn - 1] = tail[sn] + c[sn - 1].brt;
    int ncheck = (int)(pow((double)n, rp->o.dc) + 0.5);
    double thresh = rp->o.dt / r->rweight;
    for (sn = 0; sn < n; sn++) {
        int si = c[sn].s.src;
        if (sn >= MINTESTED &&
            (sn + ncheck >= n ? tail[sn] : tail[sn] - tail[sn + ncheck]) < thresh * rp_lum(r->col))
            break;
        double col[3];
        TrcObj blk;
        ds->ntests[si]++;
        int got = rp_shadow(rp, r, r->w.rop, through(r, c[sn].s.dir) ? RP_TSHADOW : RP_RSHADOW,
                            si, c[sn].s.dir, col, &blk);
        hwt += ds->nhits[si] / ds->ntests[si];
        if (!got) {
            if (c[sn].single && blk.oct)
                trc_rsrc_note_blocker(rp->src, si, r->w.rop, c[sn].s.dir, blk);
            continue;
        }
        if (got == 1)
            for (int i = 0; i < 3; i++)
                c[sn].val[i] = col[i] * c[sn].coef[i];
        for (int i = 0; i < 3; i++)
            r->col[i] += c[sn].val[i];
        nhits++;
        ds->nhits[si]++;
    }
    hwt = hwt > RC_FTINY ? nhits / hwt : 0.5;
    for (; sn < n; sn++) {                  /* the untested rest, no rays */
        int si = c[sn].s.src;
        double prob = hwt * ds->nhits[si] / ds->ntests[si];
        for (int i = 0; i < 3; i++)
            r->col[i] += prob < 1.0 ? c[sn].val[i] * prob : c[sn].val[i];
    }
    rc_free(tail);
}
