/*
** rsrcval.c — the value of a source along a sample ray (spec rpict.md §4.2
** step 7), as Radiance's srcvalue() finds it: by intersecting the source
** object alone, or for a virtual source the relay mirrors one after the
** other down to the real source.  No octree walk, nothing counted.
*/
#include <math.h>
#include <string.h>
#include "trace/rsrcint.h"

int rs_hit(const TrcRSources *L, int32_t obj, TrcRay *r)
{
    TrcCount none = { 0 };
    if (obj < 0 || obj >= L->nroot)
        return 0;
    return trc_hit_object(L->root, obj, r, &none);
}

int rs_spotout(const RsSpot *s, const double org[3], const double dir[3])
{
    if (s->flen < -RC_FTINY) {                  /* the beam of a distant image */
        double vd[3];
        for (int i = 0; i < 3; i++)
            vd[i] = s->aim[i] - org[i];
        double d = rc_dot(dir, vd);
        d = rc_dot(vd, vd) - d * d;
        return RS_PI * d > s->siz;
    }
    return s->siz < 2.0 * RS_PI * (1.0 + rc_dot(s->aim, dir));
}

/* A ray from org along dir as Radiance sets one up (dir not renormalised). */
static void ray_at(TrcRay *r, const double org[3], const double dir[3])
{
    trc_ray_init(r, org, dir);
    memcpy(r->dir, dir, sizeof r->dir);
}

/* What m_light gives a ray aimed at real source si that reached it. */
static int real_value(const TrcRSources *L, int si, const double org[3],
                      const double dir[3], double col[3])
{
    const TrcRSource *s = &L->src[si];
    if (s->shape == TRC_RS_DISTANT) {
        if (2.0 * RS_PI * (1.0 - rc_dot(s->loc, dir)) > s->ss2)
            return 0;                           /* outside its disk */
    } else {
        TrcRay r;
        ray_at(&r, org, dir);
        if (!rs_hit(L, s->obj, &r) || r.rod < 0.0)
            return 0;                           /* aiming failure, or its back */
    }
    if (s->mtype == RAD_SPOTLIGHT && rs_spotout(&L->spot[si], org, dir))
        return 0;
    memcpy(col, s->col, 3 * sizeof *col);
    return 1;
}

/* Follow the relay chain of source si; depth bounds it (each level of -dr
** adds one relay). */
static int chain_value(const TrcRSources *L, int si, const double org[3],
                       const double dir[3], double col[3], int depth)
{
    const TrcRSource *s = &L->src[si];
    if (!(s->flags & TRC_RSF_VIRTUAL))
        return real_value(L, si, org, dir, col);
    if (depth > L->n)
        return 0;
    TrcRay r;
    ray_at(&r, org, dir);
    if (!rs_hit(L, s->relay, &r) || r.rod < 0.0)
        return 0;                               /* missed the mirror, or its back */
    const RadObj *m = rs_relay_material(L, s->relay);
    if (!m || m->type != RAD_MIRROR || m->nfargs < 3)
        return 0;
    double nd[3];
    for (int i = 0; i < 3; i++)
        nd[i] = dir[i] + 2.0 * r.rod * r.ron[i];
    if (!chain_value(L, s->parent, r.rop, nd, col, depth + 1))
        return 0;
    for (int i = 0; i < 3; i++)
        col[i] *= m->fargs[i];
    return 1;
}

int trc_rsrc_value(const TrcRSources *L, const TrcRSample *s, const double p[3],
                   double col[3])
{
    col[0] = col[1] = col[2] = 0.0;
    if (!L || s->src < 0 || s->src >= L->n)
        return 0;
    if (!chain_value(L, s->src, p, s->dir, col, 0)) {
        col[0] = col[1] = col[2] = 0.0;
        return 0;
    }
    return col[0] > 0.0 || col[1] > 0.0 || col[2] > 0.0;
}
