/*
** hit.c — ray-surface intersections and the first-hit rules (spec
** radiance.md §6).  Each routine leaves the ray alone or makes itself the
** new best hit and returns 1.
*/
#include <math.h>
#include "trace/trcint.h"

/* The geometry record behind ro (the aft plane: no material, void modifier). */
static const TrcGeom aftgeom = { -1, TRC_MAT_NONE, RAD_VOID, { NULL } };

static const TrcGeom *geom_of(TrcObj o)
{
    return o.oct ? &o.oct->g[o.idx] : &aftgeom;
}

int trc_quadratic(double root[2], double a, double b, double c)
{
    int first;
    if (a < -RC_FTINY)
        first = 1;
    else if (a > RC_FTINY)
        first = 0;
    else if (fabs(b) > RC_FTINY) {
        root[0] = -c / b;
        return 1;
    } else
        return 0;
    b *= 0.5;
    double disc = b * b - a * c;
    if (disc < -RC_FTINY * RC_FTINY)
        return 0;
    if (disc <= RC_FTINY * RC_FTINY) {
        root[0] = -b / a;
        return 1;
    }
    double d = sqrt(disc);
    root[first] = (-b - d) / a;
    root[!first] = (-b + d) / a;
    return 2;
}

int trc_reject(const TrcRay *r, TrcObj x, double t, double rodx)
{
    if (t <= RC_FTINY || t > r->rot + RC_FTINY)
        return 1;
    if (t < r->rot - RC_FTINY)
        return 0;
    if (r->ro.oct == x.oct && r->ro.idx == x.idx)
        return 1;
    if (r->ro.oct == NULL && !r->aft)
        return 0;
    const TrcGeom *gx = geom_of(x), *gc = geom_of(r->ro);
    if (gx->mat == TRC_MAT_NONE) {
        if (gc->mat != TRC_MAT_NONE)
            return 1;
    } else if (gc->mat == TRC_MAT_NONE) {
        return 0;
    } else if (gx->mat != gc->mat) {
        return gx->mat == TRC_MAT_TRANSP;
    }
    if (rodx <= 0.0 && r->rod > 0.0)
        return 1;
    if (rodx > 0.0 && r->rod <= 0.0)
        return 0;
    return !(gx->gmod > gc->gmod);
}

/* Record a new best hit of a surface of octree o. */
static void take(TrcRay *r, const TrcOct *o, int32_t idx, double t,
                 const double p[3], const double n[3], double rod)
{
    r->ro.oct = o;
    r->ro.idx = idx;
    r->surf = r->ro;
    r->aft = 0;
    r->rot = t;
    for (int i = 0; i < 3; i++) {
        r->rop[i] = p[i];
        r->ron[i] = n[i];
    }
    r->rod = rod;
}

/* The fused dot product of the stock binaries (spec §9). */
static double fdot(const double a[3], const double b[3])
{
    return fma(a[2], b[2], fma(a[0], b[0], a[1] * b[1]));
}

static int hit_face(const TrcOct *o, int32_t idx, const RadFace *f, TrcRay *r)
{
    double rdot = -fdot(r->dir, f->norm), p[3];
    if (rdot <= RC_FTINY && rdot >= -RC_FTINY)
        return 0;
    double t = (fdot(r->org, f->norm) - f->offset) / rdot;
    TrcObj x = { o, idx };
    if (trc_reject(r, x, t, rdot))
        return 0;
    for (int i = 0; i < 3; i++)
        p[i] = fma(r->dir[i], t, r->org[i]);
    if (!rad_inside_face(f, p))
        return 0;
    take(r, o, idx, t, p, f->norm, rdot);
    return 1;
}

static int hit_sphere(const TrcOct *o, int32_t idx, const TrcGeom *g, TrcRay *r)
{
    const double *c = g->u.sph.c;
    double a = 0.0, b = 0.0, cc = 0.0, root[2], p[3], n[3];
    int bubble = g->kind == RAD_BUBBLE, i;
    for (i = 0; i < 3; i++) {
        double w = r->org[i] - c[i];
        a += r->dir[i] * r->dir[i];
        b += 2.0 * r->dir[i] * w;
        cc += w * w;
    }
    cc -= g->u.sph.r * g->u.sph.r;
    int nr = trc_quadratic(root, a, b, cc);
    for (i = 0; i < nr; i++)
        if (root[i] > RC_FTINY)
            break;
    if (i >= nr)
        return 0;
    double t = root[i];
    TrcObj x = { o, idx };
    if (trc_reject(r, x, t, ((i == 0) ^ bubble) ? 1.0 : -1.0))
        return 0;
    double rr = bubble ? -g->u.sph.r : g->u.sph.r;
    for (i = 0; i < 3; i++) {
        p[i] = r->org[i] + r->dir[i] * t;
        n[i] = (p[i] - c[i]) / rr;
    }
    take(r, o, idx, t, p, n, -rc_dot(r->dir, n));
    return 1;
}

/* Cone-family normal at height h (spec §6.4 step 5). */
static void cone_normal(const RadCone *c, int kind, const double w[3], double h,
                        double n[3])
{
    double q, g = 0.0;
    int i, conic = kind == RAD_CONE || kind == RAD_CUP;
    if (conic) {
        g = c->r1 - c->r0;
        q = c->r0 + h * g / c->al;
        if (kind == RAD_CUP) {
            g = -g;
            q = -q;
        }
    } else {
        q = kind == RAD_TUBE ? -c->r0 : c->r0;
    }
    for (i = 0; i < 3; i++)
        n[i] = (w[i] - h * c->ad[i]) / q;
    if (conic)
        for (i = 0; i < 3; i++)
            n[i] = (c->al * n[i] - g * c->ad[i]) / c->sl;
    double nn = rc_dot(n, n);
    if (nn < 1.0 - RC_FTINY || nn > 1.0 + RC_FTINY) {
        double s = 1.0 / (0.5 + 0.5 * nn);
        for (i = 0; i < 3; i++)
            n[i] *= s;
    }
}

static int hit_cone(const TrcOct *o, int32_t idx, const TrcGeom *g, TrcRay *r)
{
    const TrcCone *k = g->u.cone;
    const RadCone *c = k->c;
    double u[3], v[3], a, b, cc, root[2];
    int kind = g->kind, inside = kind == RAD_CUP || kind == RAD_TUBE;
    trc_mult_point(k->tm, r->org, u);
    trc_mult_vector(k->tm, r->dir, v);
    if (kind == RAD_CONE || kind == RAD_CUP) {
        a = v[0] * v[0] + v[1] * v[1] - v[2] * v[2];
        b = 2.0 * (v[0] * u[0] + v[1] * u[1] - v[2] * u[2]);
        cc = u[0] * u[0] + u[1] * u[1] - u[2] * u[2];
    } else {
        a = v[0] * v[0] + v[1] * v[1];
        b = 2.0 * (v[0] * u[0] + v[1] * u[1]);
        cc = u[0] * u[0] + u[1] * u[1] - c->r0 * c->r0;
    }
    int nr = trc_quadratic(root, a, b, cc);
    for (int kk = 0; kk < nr; kk++) {
        double t = root[kk], x[3], w[3], n[3];
        if (t <= RC_FTINY)
            continue;
        if (t > r->rot + RC_FTINY)
            return 0;
        for (int i = 0; i < 3; i++) {
            x[i] = r->org[i] + r->dir[i] * t;
            w[i] = x[i] - c->p0[i];
        }
        double h = rc_dot(w, c->ad);
        if (h < 0.0 || h > c->al)
            continue;
        TrcObj xo = { o, idx };
        if (trc_reject(r, xo, t, 1.0 - 2.0 * ((kk > 0) ^ inside)))
            return 0;
        cone_normal(c, kind, w, h, n);
        take(r, o, idx, t, x, n, -rc_dot(r->dir, n));
        return 1;
    }
    return 0;
}

static int hit_ring(const TrcOct *o, int32_t idx, const TrcGeom *g, TrcRay *r)
{
    const TrcCone *k = g->u.cone;
    const RadCone *c = k->c;
    double u[3], v[3], p[3];
    trc_mult_point(k->tm, r->org, u);
    trc_mult_vector(k->tm, r->dir, v);
    if (v[2] <= RC_FTINY && v[2] >= -RC_FTINY)
        return 0;
    double t = -u[2] / v[2];
    TrcObj xo = { o, idx };
    if (trc_reject(r, xo, t, -v[2]))
        return 0;
    double x = t * v[0] + u[0], y = t * v[1] + u[1], q = x * x + y * y;
    if (q > c->r1 * c->r1 || q < c->r0 * c->r0)
        return 0;
    for (int i = 0; i < 3; i++)
        p[i] = r->org[i] + r->dir[i] * t;
    take(r, o, idx, t, p, c->ad, -v[2]);
    return 1;
}

int trc_hit_object(const TrcOct *o, int32_t idx, TrcRay *r, TrcCount *cnt)
{
    if (idx < 0 || idx >= o->nobj)
        return 0;
    const TrcGeom *g = &o->g[idx];
    switch (g->kind) {
    case RAD_POLYGON:
        cnt->otests[TRC_OT_FACE]++;
        return hit_face(o, idx, g->u.face, r);
    case RAD_SPHERE: case RAD_BUBBLE:
        cnt->otests[TRC_OT_SPHERE]++;
        return hit_sphere(o, idx, g, r);
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE:
        cnt->otests[TRC_OT_CONE]++;
        return hit_cone(o, idx, g, r);
    case RAD_RING:
        cnt->otests[TRC_OT_RING]++;
        return hit_ring(o, idx, g, r);
    case RAD_INSTANCE:
        cnt->otests[TRC_OT_INSTANCE]++;
        return trc_hit_instance(o, idx, r, cnt);
    case RAD_MESH:
        cnt->otests[TRC_OT_INSTANCE]++;
        return trc_mesh_hit(o, idx, g->u.in.inst, r, cnt);
    default:
        return 0;
    }
}
