/*
** walk.c — the octree walk of Radiance's localhit/raymove/checkhit
** (spec radiance.md §5.2–5.4), counting cells, full cells and tests.
**
** Bit-exactness notes: the position updates use fma() as the stock
** binaries do (spec §9); every other expression is evaluated as written.
*/
#include <math.h>
#include <string.h>
#include "trace/trcint.h"

#define RAYHIT (-1)

/* Direction flags: bit i = positive on axis i, bit i+3 = negative. */
typedef struct Walk {
    TrcRay        *r;
    const TrcTree *t;
    TrcSetFn       fn;
    void          *ctx;
    TrcCount      *cnt;
    int            dirf;
    double         pos[3];
    int32_t        cs[TRC_MAXCSET + 1];     /* checked set, cs[0] = count */
} Walk;

/* Half-open cube membership: org <= p < org + size on every axis. */
static int incube(const double org[3], double size, const double p[3])
{
    for (int i = 0; i < 3; i++)
        if (p[i] < org[i] || p[i] >= org[i] + size)
            return 0;
    return 1;
}

/* S' = S \ CS into os (returned count); CS := sorted(CS u S) truncated to
** the TRC_MAXCSET smallest, but only if S' is non-empty (Radiance's
** checkset). */
static int checkset(int32_t *cs, const int32_t *s, int ns, int32_t *os)
{
    int32_t merged[TRC_MAXCSET + OCT_MAXSET + 1];
    int nm = 0, k = 0, j = 1, ncs = cs[0];
    for (int i = 0; i < ns; i++) {
        while (j <= ncs && cs[j] < s[i])
            merged[nm++] = cs[j++];
        merged[nm++] = s[i];
        if (j > ncs || s[i] != cs[j])
            os[k++] = s[i];
        else
            j++;
    }
    if (k == 0)
        return 0;
    while (j <= ncs)
        merged[nm++] = cs[j++];
    if (nm > TRC_MAXCSET)
        nm = TRC_MAXCSET;
    memcpy(cs + 1, merged, (size_t)nm * sizeof *merged);
    cs[0] = nm;
    return k;
}

/* A FULL leaf: filter, count, test, confirm (spec §5.4). */
static int checkhit(Walk *w, OctNode n, const double org[3], double size)
{
    const int32_t *set = w->t->set + OCT_REF(n);
    int32_t os[OCT_MAXSET + 1];
    int ns = set[0];
    if (ns > OCT_MAXSET)        /* readers refuse these; stay safe anyway */
        ns = OCT_MAXSET;
    int k = checkset(w->cs, set + 1, ns, os);
    w->cnt->tests += k;
    if (k > 0)
        w->fn(w->ctx, w->r, os, k, w->cnt);
    if (w->r->robj < 0)
        return 0;
    return incube(org, size, w->r->rop);
}

/* Leave a leaf through its nearest exit face; returns the axis. */
static int advance(Walk *w, const double org[3], double size)
{
    const double *d = w->r->dir;
    double t = RC_FHUGE, dt;
    int ax = 0;
    if (w->dirf & 1)
        t = (org[0] + size - w->pos[0]) / d[0];
    else if (w->dirf & 8)
        t = (org[0] - w->pos[0]) / d[0];
    for (int i = 1; i < 3; i++) {
        if (w->dirf & (1 << i))
            dt = (org[i] + size - w->pos[i]) / d[i];
        else if (w->dirf & (8 << i))
            dt = (org[i] - w->pos[i]) / d[i];
        else
            continue;
        if (dt < t) {
            t = dt;
            ax = i;
        }
    }
    for (int i = 0; i < 3; i++)
        w->pos[i] = fma(d[i], t, w->pos[i]);
    return ax;
}

static int raymove(Walk *w, OctNode n, const double org[3], double size)
{
    if (OCT_KIND(n) == OCT_TREE) {
        const OctNode *kids = w->t->node + OCT_REF(n);
        double h = size * 0.5, ko[3];
        int br = 0;
        for (int i = 0; i < 3; i++) {
            ko[i] = org[i];
            if (w->pos[i] >= org[i] + h) {
                ko[i] += h;
                br |= 1 << i;
            }
        }
        for (;;) {
            int ax = raymove(w, kids[br], ko, h);
            if (ax == RAYHIT)
                return RAYHIT;
            int sgn = 1 << ax;
            if (w->dirf & sgn) {
                if (br & sgn)
                    return ax;
                ko[ax] += h;
                br += sgn;
            } else {
                if (!(br & sgn))
                    return ax;
                ko[ax] -= h;
                br -= sgn;
            }
        }
    }
    w->cnt->cells++;
    if (OCT_KIND(n) == OCT_FULL) {
        w->cnt->fullcells++;
        if (checkhit(w, n, org, size))
            return RAYHIT;
    } else if (w->r->aft && incube(org, size, w->r->rop)) {
        return RAYHIT;
    }
    return advance(w, org, size);
}

int trc_localhit(const TrcTree *t, TrcRay *r, TrcSetFn fn, void *ctx, TrcCount *cnt)
{
    Walk w;
    int i;
    w.r = r; w.t = t; w.fn = fn; w.ctx = ctx; w.cnt = cnt;
    w.dirf = 0;
    for (i = 0; i < 3; i++) {
        if (r->dir[i] > 1e-7)
            w.dirf |= 1 << i;
        else if (r->dir[i] < -1e-7)
            w.dirf |= 8 << i;
    }
    if (!w.dirf)
        return 0;           /* zero direction: callers warn */
    if (r->rmax > RC_FTINY) {
        r->aft = 1;
        r->ro.oct = NULL;
        r->rot = r->rmax;
        for (i = 0; i < 3; i++)
            r->rop[i] = r->org[i] + r->dir[i] * r->rmax;
    }
    memcpy(w.pos, r->org, sizeof w.pos);
    if (!incube(t->org, t->size, w.pos)) {
        double tt = 0.0, ti;
        for (i = 0; i < 3; i++) {
            if (w.dirf & (1 << i))
                ti = (t->org[i] - r->org[i]) / r->dir[i];
            else if (w.dirf & (8 << i))
                ti = (t->org[i] + t->size - r->org[i]) / r->dir[i];
            else
                continue;
            if (ti > tt)
                tt = ti;
        }
        tt += RC_FTINY;
        if (tt >= r->rot)
            return 0;
        for (i = 0; i < 3; i++)
            w.pos[i] = fma(r->dir[i], tt, r->org[i]);
        if (!incube(t->org, t->size, w.pos))
            return 0;
    }
    w.cs[0] = 0;
    raymove(&w, t->node[0], t->org, t->size);
    return !r->aft && (r->ro.oct != NULL || r->robj >= 0);
}

void trc_oct_setfn(void *ctx, TrcRay *r, const int32_t *ids, int n, TrcCount *cnt)
{
    const TrcOct *o = ctx;
    for (int i = n - 1; i >= 0; i--)
        if (trc_hit_object(o, ids[i], r, cnt))
            r->robj = ids[i];
}

double trc_ray_init(TrcRay *r, const double org[3], const double dir[3])
{
    memset(r, 0, sizeof *r);
    memcpy(r->org, org, sizeof r->org);
    memcpy(r->dir, dir, sizeof r->dir);
    double len = rc_normalize(r->dir);
    r->ro.oct = NULL;
    r->ro.idx = -1;
    r->surf = r->ro;
    r->rot = RC_FHUGE;
    memcpy(r->rop, org, sizeof r->rop);
    r->rod = 1.0;
    r->robj = -1;
    return len;
}
