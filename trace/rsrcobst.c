/*
** rsrcobst.c — the shadow (obstruction) caches of spec rpict.md §4.3.
** Each source that is not SKIP, PROX, SPOT or virtual keeps one blocker
** object per direction cell: a front grid plus side bands for a flat
** source, a cube map for spheres and cylinders, a grid over the scene
** cube's face for a distant source.  At start-up the first 200 sources
** get their caches filled by seed rays cast away from the source, each
** re-launched past surfaces that cannot be recorded; these walks are the
** start-up cost rpict counts as primary rays.  While rendering a blocked
** shadow ray records its blocker, and a one-sample source consults it.
*/
#include <math.h>
#include <string.h>
#include "trace/rsrcint.h"

enum { SC = RS_SHADCACHE };

static int cache_len(const TrcRSource *s)
{
    if (s->shape == TRC_RS_DISTANT)
        return 4 * SC * SC;
    if (s->shape == TRC_RS_FLAT)
        return SC * SC * 3 + (SC & 1) * SC * 4;
    return SC * SC * 6;
}

static int cacheable(const TrcRSource *s)
{
    return !(s->flags & (TRC_RSF_SKIP | TRC_RSF_PROX | TRC_RSF_SPOT | TRC_RSF_VIRTUAL));
}

/* The grid of a distant source: on the face of the scene cube it faces,
** widened for the slant of its direction. */
static void distant_frame(const TrcRSources *L, const TrcRSource *s, RsCache *c)
{
    const TrcTree *w = &L->root->walk;
    double amax = 0.0;
    int ax = 0;
    for (int a = 3; a--; )
        if (fabs(s->loc[a]) > amax)
            amax = fabs(s->loc[a]), ax = a;
    int ax1 = (ax + 1) % 3, ax2 = (ax + 2) % 3;
    c->ax = ax;
    memcpy(c->o, w->org, sizeof c->o);
    if (s->loc[ax] > 0)
        c->o[ax] += w->size;
    if (s->loc[ax1] < 0)
        c->o[ax1] += w->size * s->loc[ax1] / amax;
    if (s->loc[ax2] < 0)
        c->o[ax2] += w->size * s->loc[ax2] / amax;
    c->e1 = 1.0 / (w->size * (1.0 + fabs(s->loc[ax1]) / amax));
    c->e2 = 1.0 / (w->size * (1.0 + fabs(s->loc[ax2]) / amax));
}

/* Radiance's srcobstructp: the cell of a ray from org along dir toward
** source s, or -1 when it falls outside the cache. */
static int cache_index(const TrcRSource *s, const RsCache *c, const double org[3],
                       const double dir[3])
{
    const double h = SC * (0.5 - RC_FTINY);
    if (s->shape == TRC_RS_DISTANT) {
        int ax = c->ax, ax1 = (ax + 1) % 3, ax2 = (ax + 2) % 3;
        double t = (c->o[ax] - org[ax]) / s->loc[ax];
        if (t <= RC_FTINY)
            return -1;
        int k = 2 * SC * (int)(2 * SC * c->e1 * (org[ax1] + t * s->loc[ax1] - c->o[ax1]));
        k += (int)(2 * SC * c->e2 * (org[ax2] + t * s->loc[ax2] - c->o[ax2]));
        return k < 0 || k >= 4 * SC * SC ? -1 : k;
    }
    if (s->shape == TRC_RS_FLAT) {
        double sd[3] = { -rc_dot(dir, c->u), -rc_dot(dir, c->v), -rc_dot(dir, s->ss[2]) };
        if (sd[2] < 0)
            return -1;
        double m0 = fabs(sd[0]), m1 = fabs(sd[1]);
        int k;
        if (sd[2] >= m0 && sd[2] >= m1) {
            k = SC * (int)(h * (1.0 + sd[0] / sd[2]));
            k += (int)(h * (1.0 + sd[1] / sd[2]));
        } else if (m0 >= m1) {
            k = SC * SC;
            if (sd[0] < 0)
                k += ((SC + 1) >> 1) * SC;
            k += SC * (int)(h * (1.0 - sd[2] / m0));
            k += (int)(h * (1.0 + sd[1] / m0));
        } else {
            k = SC * SC + ((SC + 1) >> 1) * SC * 2;
            if (sd[1] < 0)
                k += ((SC + 1) >> 1) * SC;
            k += SC * (int)(h * (1.0 - sd[2] / m1));
            k += (int)(h * (1.0 + sd[0] / m1));
        }
        return k < 0 || k >= cache_len(s) ? -1 : k;
    }
    double amax = 0.0;
    int ax = 0;
    for (int a = 3; a--; )
        if (fabs(dir[a]) > amax)
            amax = fabs(dir[a]), ax = a;
    if (amax == 0.0)
        return -1;
    int ax1 = (ax + 1) % 3, ax2 = (ax + 2) % 3;
    int k = 2 * SC * SC * ax;
    if (dir[ax] < 0)
        k += SC * SC;
    k += SC * (int)(h * (1.0 + dir[ax1] / amax));
    k += (int)(h * (1.0 + dir[ax2] / amax));
    return k < 0 || k >= cache_len(s) ? -1 : k;
}

/* Radiance's srcblocker test: can the surface hit by a shadow ray toward
** source si be trusted to block it?  A plain surface of the scene (not in
** an instance or mesh), not the source, not possibly clipped, opaque. */
static int recordable(const TrcRSources *L, int si, TrcObj hit)
{
    if (hit.oct != L->root || hit.idx < 0 || hit.idx >= L->nroot)
        return 0;
    const RadObj *ob = &trc_oct_scene(L->root)->obj[hit.idx];
    if (ob->type == RAD_INSTANCE || ob->type == RAD_MESH)
        return 0;
    if (rs_object(&L->src[si]) == hit.idx)
        return 0;
    if (ob->mod >= 0 && ob->mod < L->nroot && L->clipmod[ob->mod])
        return 0;
    return rs_opaque(L, hit.idx);
}

/* Reset the best hit of r, keeping its (unit) direction as it is. */
static void ray_restart(TrcRay *r, const double org[3])
{
    double dir[3];
    memcpy(dir, r->dir, sizeof dir);
    trc_ray_init(r, org, dir);
    memcpy(r->dir, dir, sizeof dir);
    r->rmax = 0.0;
}

/* Radiance's castshadow: walk from org along dir until a recordable
** blocker is found (recorded for the reverse direction) or the ray leaves. */
static void cast_seed(TrcRSources *L, int si, const double org[3], const double dir[3],
                      TrcKindCount *k)
{
    RsCache *c = &L->cache[si];
    TrcRay r;
    memset(&r, 0, sizeof r);
    memcpy(r.dir, dir, sizeof r.dir);
    ray_restart(&r, org);
    for (int n = 0; n < RS_MAXRELAUNCH; n++) {
        TrcCount cnt = { 0 };
        int hit = trc_trace(L->ts, &r, &cnt);
        trc_kind_add_walk(k, &cnt);
        if (!hit)
            return;
        if (recordable(L, si, r.ro) && r.ro.idx == r.surf.idx && r.ro.oct == r.surf.oct) {
            double back[3], borg[3];
            for (int i = 0; i < 3; i++) {
                back[i] = -r.dir[i];
                borg[i] = r.rop[i] - r.dir[i];
            }
            int idx = cache_index(&L->src[si], c, borg, back);
            if (idx >= 0)
                c->obs[idx] = r.ro.idx;
            return;
        }
        double next[3];
        for (int i = 0; i < 3; i++)
            next[i] = fma(r.dir[i], 10.0 * RC_FTINY, r.rop[i]);
        ray_restart(&r, next);
    }
}

static void seed_distant(TrcRSources *L, int si, TrcKindCount *k)
{
    const TrcRSource *s = &L->src[si];
    const RsCache *c = &L->cache[si];
    int ax1 = (c->ax + 1) % 3, ax2 = (c->ax + 2) % 3;
    double org[3], dir[3];
    for (int i = 0; i < 3; i++)
        dir[i] = -s->loc[i];
    for (int i = 2 * SC; i--; )
        for (int j = 2 * SC; j--; ) {
            memcpy(org, c->o, sizeof org);
            org[ax1] += (i + 0.5) / (2 * SC * c->e1);
            org[ax2] += (j + 0.5) / (2 * SC * c->e2);
            cast_seed(L, si, org, dir, k);
        }
}

static void vsum(double o[3], const double a[3], const double b[3], double f)
{
    for (int i = 0; i < 3; i++)
        o[i] = fma(f, b[i], a[i]);
}

static void seed_flat(TrcRSources *L, int si, TrcKindCount *k)
{
    const TrcRSource *s = &L->src[si];
    const RsCache *c = &L->cache[si];
    const double *nrm = s->ss[2];
    double org[3], dir[3];
    vsum(org, s->loc, nrm, 0.01 * s->srad);
    for (int i = SC; i--; )                     /* over the front */
        for (int j = SC; j--; ) {
            vsum(dir, nrm, c->u, 2.0 / SC * (i + 0.5) - 1.0);
            vsum(dir, dir, c->v, 2.0 / SC * (j + 0.5) - 1.0);
            rc_normalize(dir);
            cast_seed(L, si, org, dir, k);
        }
    for (int kk = 2; kk--; )                    /* grazing, both sides of each band */
        for (int i = SC; i--; )
            for (int j = SC >> 1; j--; ) {
                double d = 2.0 / SC * (i + 0.5) - 1.0;
                if (kk)
                    vsum(dir, c->u, c->v, d);
                else
                    vsum(dir, c->v, c->u, d);
                vsum(dir, dir, nrm, 1.0 - 2.0 / SC * (j + 0.5));
                rc_normalize(dir);
                cast_seed(L, si, org, dir, k);
                d = 2.0 * rc_dot(dir, nrm);
                for (int a = 0; a < 3; a++)
                    dir[a] = d * nrm[a] - dir[a];
                cast_seed(L, si, org, dir, k);
            }
}

static void seed_round(TrcRSources *L, int si, TrcKindCount *k)
{
    const TrcRSource *s = &L->src[si];
    double org[3], dir[3];
    for (int kk = 6; kk--; ) {
        int ax = kk % 3, ax1 = (kk + 1) % 3, ax2 = (kk + 2) % 3;
        for (int i = SC; i--; )
            for (int j = SC; j--; ) {
                dir[ax] = kk < 3 ? 1.0 : -1.0;
                dir[ax1] = 2.0 / SC * (i + 0.5) - 1.0;
                dir[ax2] = 2.0 / SC * (j + 0.5) - 1.0;
                rc_normalize(dir);
                vsum(org, s->loc, dir, 1.05 * s->srad);
                cast_seed(L, si, org, dir, k);
            }
    }
}

static int cache_make(TrcRSources *L, int si, RcErr *err)
{
    const TrcRSource *s = &L->src[si];
    RsCache *c = &L->cache[si];
    c->len = cache_len(s);
    if (!(c->obs = rc_alloc(sizeof *c->obs * (size_t)c->len)))
        return rc_fail(err, NULL, 0, "memory limit reached (shadow caches)");
    for (int i = 0; i < c->len; i++)
        c->obs[i] = -1;
    if (s->shape == TRC_RS_DISTANT) {
        distant_frame(L, s, c);
    } else if (s->shape == TRC_RS_FLAT) {
        memcpy(c->u, s->ss[0], sizeof c->u);
        rc_normalize(c->u);
        const double *n = s->ss[2];
        c->v[0] = n[1] * c->u[2] - n[2] * c->u[1];
        c->v[1] = n[2] * c->u[0] - n[0] * c->u[2];
        c->v[2] = n[0] * c->u[1] - n[1] * c->u[0];
    }
    return 0;
}

int rs_cache_init(TrcRSources *L, TrcKindCount *k, RcErr *err)
{
    for (int si = 0; si < L->n; si++) {
        const TrcRSource *s = &L->src[si];
        if (!cacheable(s))
            continue;
        if (cache_make(L, si, err) < 0)
            return -1;
        if (si >= RS_MAX2SHADE)
            continue;                   /* filled only while rendering */
        if (s->shape == TRC_RS_DISTANT)
            seed_distant(L, si, k);
        else if (s->shape == TRC_RS_FLAT)
            seed_flat(L, si, k);
        else
            seed_round(L, si, k);
    }
    return 0;
}

void rs_cache_free(TrcRSources *L)
{
    for (int i = 0; i < L->n; i++)
        rc_free(L->cache[i].obs);
}

int trc_rsrc_cached_blocked(const TrcRSources *L, const TrcRSample *s, const double p[3])
{
    if (!L || s->src < 0 || s->src >= L->n || !L->cache[s->src].obs)
        return 0;
    const TrcRSource *src = &L->src[s->src];
    int idx = cache_index(src, &L->cache[s->src], p, s->dir);
    if (idx < 0 || L->cache[s->src].obs[idx] < 0)
        return 0;
    TrcRay r;
    trc_ray_init(&r, p, s->dir);
    memcpy(r.dir, s->dir, sizeof r.dir);
    if (!rs_hit(L, L->cache[s->src].obs[idx], &r))
        return 0;
    if (src->shape == TRC_RS_DISTANT)
        return 1;
    return !rs_hit(L, src->obj, &r);    /* blocked unless the source is nearer */
}

void trc_rsrc_note_blocker(TrcRSources *L, int si, const double org[3],
                           const double dir[3], TrcObj blocker)
{
    if (!L || si < 0 || si >= L->n || !L->cache[si].obs || !recordable(L, si, blocker))
        return;
    int idx = cache_index(&L->src[si], &L->cache[si], org, dir);
    if (idx >= 0)
        L->cache[si].obs[idx] = blocker.idx;
}
