/*
** cell.c — oconv's cube tests (spec §2.6): does object i touch the cube
** (org, size)?  Strict double arithmetic in the spec's order; the answers
** decide the tree, so every comparison and every sum is as written there.
*/
#include <math.h>
#include <string.h>

#include "octree/octint.h"

#define FTINY RC_FTINY
#define ROOT3 1.732050808

OCT_FMA_CLONES
int oct_clip(const double a0[3], const double b0[3], const double lo[3], const double hi[3])
{
    double pa[3], pb[3], *a = pa, *b = pb, *tp;
    int la, lb, tl, chops = 0;
    memcpy(pa, a0, sizeof pa);
    memcpy(pb, b0, sizeof pb);
    la = oct_loc(a, lo, hi);
    lb = oct_loc(b, lo, hi);
    for (;;) {
        int i;
        double plane, d;
        if (la == 0 && lb == 0)
            return 1;
        if ((la & lb) || chops >= 6)
            return 0;
        if (la == 0) {
            tp = a; a = b; b = tp;
            tl = la; la = lb; lb = tl;
        }
        for (i = 0; i < 3; i++)
            if (la & (3 << (2 * i)))
                break;
        plane = (la & (1 << (2 * i))) ? lo[i] : hi[i];
        d = (plane - a[i]) / (b[i] - a[i]);
        a[i] = plane;
        for (int j = 0; j < 3; j++)
            if (j != i)
                a[j] = fma(b[j] - a[j], d, a[j]);   /* as the stock build fuses it */
        la = oct_loc(a, lo, hi);
        chops++;
    }
}

static double dist2(const double u[3], const double v[3])
{
    double d[3] = { v[0] - u[0], v[1] - u[1], v[2] - u[2] };
    return rc_dot(d, d);
}

double oct_dist2lseg(const double p[3], const double a[3], const double b[3])
{
    double d = dist2(a, b), d1 = dist2(a, p), d2 = dist2(b, p), e;
    if (d2 > d1) {
        if (d2 - d1 > d)
            return d1;
    } else if (d1 - d2 > d)
        return d2;
    e = d + d1 - d2;
    return d1 - 0.25 * e * e / d;
}

/* ---- polygon -------------------------------------------------------------- */

OCT_FMA_CLONES
int oct_cube_face(const RadFace *f, const double org[3], double size)
{
    double lo[3], hi[3], A[3], B[3], P[3], d1, d2;
    int all = ~0, i, j;

    if (f->area == 0.0)
        return OCT_MISS;
    for (j = 0; j < 3; j++) {
        lo[j] = org[j] - FTINY;
        hi[j] = (lo[j] + size) + 2.0 * FTINY;
    }
    for (i = 0; i < f->nv; i++) {
        int c = oct_loc(f->v + 3 * i, lo, hi);
        if (c == 0)
            return OCT_HIT;
        all &= c;
    }
    if (all)
        return OCT_MISS;
    for (i = 0; i < f->nv; i++) {
        const double *a = f->v + 3 * i;
        const double *b = f->v + 3 * (i + 1 < f->nv ? i + 1 : 0);
        if (oct_clip(a, b, lo, hi))
            return OCT_HIT;
    }
    for (j = 0; j < 3; j++) {
        if (f->norm[j] > 0.0) {
            A[j] = lo[j]; B[j] = hi[j];
        } else {
            A[j] = hi[j]; B[j] = lo[j];
        }
    }
    /* fma where the stock build fuses (see rad/prim.c): the polygons of
    ** the SPD gears are in or out of cells by these last bits */
    d1 = fma(A[2], f->norm[2], fma(A[0], f->norm[0], A[1] * f->norm[1])) - f->offset;
    if (d1 > FTINY)
        return OCT_MISS;
    d2 = fma(B[2], f->norm[2], fma(B[0], f->norm[0], B[1] * f->norm[1])) - f->offset;
    if (d2 < -FTINY)
        return OCT_MISS;
    for (j = 0; j < 3; j++)
        P[j] = fma(A[j], d2, -(B[j] * d1)) / (d2 - d1);
    return rad_inside_face(f, P) ? OCT_HIT : OCT_MISS;
}

/* The same answer, after the check against the vertices' bounding box
** (lo, hi in box; see OctObjRef). */
int oct_cube_faceref(const RadFace *f, const double box[6], const double org[3], double size)
{
    for (int j = 0; j < 3; j++) {
        double lo = org[j] - FTINY, hi = (lo + size) + 2.0 * FTINY;
        if (box[3 + j] < lo - FTINY || box[j] > hi + FTINY)
            return OCT_MISS;
    }
    return oct_cube_face(f, org, size);
}

/* ---- sphere ----------------------------------------------------------------- */

OCT_FMA_CLONES
int oct_cube_sphere(const double c[3], double r, const double org[3], double size)
{
    double h = (ROOT3 / 2) * size, v[3], w[3], D, x;
    if (r <= FTINY && r >= -FTINY)
        return OCT_MISS;
    for (int i = 0; i < 3; i++)
        v[i] = (org[i] + size * 0.5) - c[i];
    D = fma(v[2], v[2], fma(v[0], v[0], v[1] * v[1]));    /* fused as the stock build */
    x = r + h + FTINY;
    if (D > x * x)
        return OCT_MISS;
    if (h < r) {
        x = r - h - FTINY;
        if (D < x * x)
            return OCT_MISS;
        x = r + FTINY;
        if (D < x * x)
            return OCT_HIT;
    }
    for (int i = 0; i < 3; i++) {
        if (c[i] < org[i])
            w[i] = org[i] - c[i];
        else if (c[i] > org[i] + size)
            w[i] = c[i] - (org[i] + size);
        else
            w[i] = 0.0;
    }
    x = r + FTINY;
    return fma(w[2], w[2], fma(w[0], w[0], w[1] * w[1])) <= x * x ? OCT_HIT : OCT_MISS;
}

/* ---- cone family -------------------------------------------------------------- */

static int cone_rec(const RadCone *c, const double org[3], double size, double mincusize,
                    int depth)
{
    double half = size * 0.5, p[3], u[3], t, rb = half * ROOT3;
    int i;
    for (i = 0; i < 3; i++)
        p[i] = org[i] + half;
    for (i = 0; i < 3; i++)
        u[i] = p[i] - c->p0[i];
    t = rc_dot(u, c->ad);
    for (i = 0; i < 3; i++)
        u[i] = u[i] - t * c->ad[i];
    if (rc_normalize(u) != 0.0) {
        double e0[3], e1[3], hi[3], x = rb + FTINY;
        for (i = 0; i < 3; i++) {
            e0[i] = c->r0 * u[i] + c->p0[i];
            e1[i] = c->r1 * u[i] + c->p1[i];
        }
        if (oct_dist2lseg(p, e0, e1) > x * x)
            return OCT_MISS;
        for (i = 0; i < 3; i++)
            hi[i] = org[i] + size;
        if (oct_clip(e0, e1, org, hi))
            return OCT_HIT;
    }
    /* Bounded depth only matters when mincusize <= 0 (oconv recurses on). */
    if (half < mincusize || depth >= 4 * OCT_MAXDEPTH)
        return OCT_HIT;
    for (int k = 0; k < 8; k++) {
        double co[3];
        oct_child_org(org, size, k, co);
        if (cone_rec(c, co, half, mincusize, depth + 1) != OCT_MISS)
            return OCT_HIT;
    }
    return OCT_MISS;
}

int oct_cube_cone(const RadCone *c, const double org[3], double size, double mincusize)
{
    return cone_rec(c, org, size, mincusize, 0);
}

/* ---- instance / mesh --------------------------------------------------------- */

static void corner(const double org[3], double s, int k, double out[3])
{
    out[0] = (k & 1) ? org[0] + s : org[0];
    out[1] = (k & 2) ? org[1] + s : org[1];
    out[2] = (k & 4) ? org[2] + s : org[2];
}

int oct_cube_instance(const OctInstance *in, const double org[3], double size)
{
    double ihi[3], hi[3], p[3], q[3], fc[8][3];
    int k, nout = 0, all = ~0, code;
    static const int start[4] = { 0, 3, 5, 6 };

    for (k = 0; k < 3; k++) {
        ihi[k] = in->org[k] + in->size;
        hi[k] = org[k] + size;
    }
    for (k = 0; k < 8; k++) {
        corner(org, size, k, p);
        oct_xf_pt(in->inv.m, p, q);
        code = oct_loc(q, in->org, ihi);
        if (code) {
            nout++;
            all &= code;
        }
    }
    if (nout == 0)
        return OCT_IN;
    if (nout < 8)
        return OCT_HIT;
    if (all)
        return OCT_MISS;
    all = ~0;
    for (k = 0; k < 8; k++) {
        corner(in->org, in->size, k, p);
        oct_xf_pt(in->fwd.m, p, fc[k]);
        code = oct_loc(fc[k], org, hi);
        if (code == 0)
            return OCT_HIT;
        all &= code;
    }
    if (all)
        return OCT_MISS;
    for (int v = 0; v < 4; v++)
        for (int j = 1; j <= 4; j <<= 1)
            if (oct_clip(fc[start[v]], fc[start[v] ^ j], org, hi))
                return OCT_HIT;
    return OCT_MISS;
}

/* ---- the eight children at once ---------------------------------------------
** The insertion tests an object against all 8 children of a cube (a TREE
** node, a split).  For a sphere or a polygon those 8 tests share most of
** their sums: per axis a child's origin is one of two values, so the
** per-axis terms are made twice instead of eight times.  Each child's
** answer is made of the very operations oct_cube_sphere/oct_cube_faceref
** would do on it (same operands, same order), so the bits are the same. */

OCT_FMA_CLONES
unsigned oct_sphere_kids(const double c[3], double r, const double org[3], double size)
{
    double half = size * 0.5, h = (ROOT3 / 2) * half, v[3][2], w[3][2];
    double xo = r + h + FTINY, xi = r - h - FTINY, xh = r + FTINY;
    int inner = h < r;
    unsigned hits = 0;
    if (r <= FTINY && r >= -FTINY)
        return 0;
    for (int i = 0; i < 3; i++)
        for (int s = 0; s < 2; s++) {
            double o = s ? org[i] + half : org[i];      /* oct_child_org's */
            v[i][s] = (o + half * 0.5) - c[i];
            if (c[i] < o)
                w[i][s] = o - c[i];
            else if (c[i] > o + half)
                w[i][s] = c[i] - (o + half);
            else
                w[i][s] = 0.0;
        }
    xo *= xo;
    xi *= xi;
    xh *= xh;
    /* oct_cube_sphere's branches as one expression, both sums always made:
    ** which way a child goes is a coin toss the branch predictor loses */
    for (int k = 0; k < 8; k++) {
        int a = k & 1, b = (k >> 1) & 1, d = k >> 2;
        double D = fma(v[2][d], v[2][d], fma(v[0][a], v[0][a], v[1][b] * v[1][b]));
        double W = fma(w[2][d], w[2][d], fma(w[0][a], w[0][a], w[1][b] * w[1][b]));
        int hit = !(D > xo) & !(inner & (D < xi)) & ((inner & (D < xh)) | (W <= xh));
        hits |= (unsigned)hit << k;
    }
    return hits;
}

static unsigned face_kids(const RadFace *f, const double box[6], const double org[3],
                          double size)
{
    double half = size * 0.5;
    unsigned hits = 0;
    int near[3][2];             /* the box reaches the child's slab on this axis */
    for (int j = 0; j < 3; j++)
        for (int s = 0; s < 2; s++) {
            double lo = (s ? org[j] + half : org[j]) - FTINY, hi = (lo + half) + 2.0 * FTINY;
            near[j][s] = !(box[3 + j] < lo - FTINY || box[j] > hi + FTINY);
        }
    for (int k = 0; k < 8; k++) {
        double co[3];
        if (!near[0][k & 1] || !near[1][(k >> 1) & 1] || !near[2][k >> 2])
            continue;
        oct_child_org(org, size, k, co);
        if (oct_cube_face(f, co, half) == OCT_HIT)
            hits |= 1u << k;
    }
    return hits;
}

int oct_cube_kids(OctCtx *ctx, int32_t i, const double org[3], double size, unsigned *hits)
{
    const OctObjRef *ref;
    if (ctx->refs == NULL)
        return 0;
    ref = &ctx->refs[i];
    if (ref->kind == OCT_REF_SPHERE) {
        const double *c = ref->p;
        *hits = oct_sphere_kids(c, c[3], org, size);
        return 1;
    }
    if (ref->kind == OCT_REF_FACE) {
        *hits = face_kids(ref->p, ctx->boxes[ref->box], org, size);
        return 1;
    }
    return 0;
}

/* ---- dispatch -------------------------------------------------------------- */

int oct_cube_test(OctCtx *ctx, int32_t i, const double org[3], double size)
{
    RadScene *sc = ctx->t->scene;
    RadObj *o = &sc->obj[i];
    int r;

    if (ctx->refs != NULL) {
        OctObjRef *ref = &ctx->refs[i];
        if (ref->kind == OCT_REF_FACE)
            return oct_cube_faceref(ref->p, ctx->boxes[ref->box], org, size);
        if (ref->kind == OCT_REF_SPHERE) {
            const double *c = ref->p;
            return oct_cube_sphere(c, c[3], org, size);
        }
        if ((o->type == RAD_SPHERE || o->type == RAD_BUBBLE)
            && (r = rad_prepare(sc, i, ctx->err)) > 0) {
            ref->kind = OCT_REF_SPHERE;     /* prepared here, at its first test,
                                            ** so its warnings come when oconv's do */
            ref->p = o->fargs;
        }
    }
    switch (o->type) {
    case RAD_POLYGON:
        if ((r = rad_prepare(sc, i, ctx->err)) <= 0)
            return r;
        return oct_cube_face(rad_face(sc, i), org, size);
    case RAD_SPHERE: case RAD_BUBBLE:
        if ((r = rad_prepare(sc, i, ctx->err)) <= 0)
            return r;
        return oct_cube_sphere(o->fargs, o->fargs[3], org, size);
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING:
        if ((r = rad_prepare(sc, i, ctx->err)) <= 0)
            return r;
        return oct_cube_cone(rad_cone(sc, i), org, size, ctx->mincusize);
    case RAD_INSTANCE: case RAD_MESH: {
        const OctInstance *in = oct_instance(ctx->t, i, 0, ctx->err);
        if (in == NULL)
            return -1;
        return oct_cube_instance(in, org, size);
    }
    }
    return OCT_MISS;
}
