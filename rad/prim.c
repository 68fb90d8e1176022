/*
** prim.c — the geometric argument rules of spec §1.8, applied lazily.
**
** Radiance checks a surface's arguments the first time oconv (or the
** tracer) needs its geometry, and some of these checks rewrite the object:
** a sphere with a negative radius becomes a bubble, a cone with equal radii
** becomes a cylinder with 7 reals, negative cone radii become absolute.  A
** frozen octree stores the rewritten objects, so the rewrite must happen
** exactly as Radiance does it.  The derived record (polygon face, cone
** roles) is computed once and kept in RadObj.geom, in the scene arena.
*/
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "rad/rad.h"

/* What rad_prepare found out, cached per object. */
enum { GEOM_OTHER, GEOM_FACE, GEOM_CONE, GEOM_SPHERE };

typedef struct RadGeom {
    int kind;
    int ok;                     /* rad_prepare's answer (0 or 1) */
    union {
        RadFace f;
        RadCone c;
    } u;
} RadGeom;

/* A face record takes a third of a cone's and a sphere needs none:
** allocate only the member used (a big scene is mostly faces or spheres,
** and oconv touches each one). */
static RadGeom *geom_new(RadScene *sc, RadObj *o, int kind, RcErr *err)
{
    size_t n = kind == GEOM_FACE ? offsetof(RadGeom, u) + sizeof(RadFace)
             : kind == GEOM_SPHERE ? offsetof(RadGeom, u) : sizeof(RadGeom);
    RadGeom *g = rc_arena_alloc(sc->arena, n);
    if (g == NULL) {
        rc_fail(err, o->file, o->line, "memory limit reached");
        return NULL;
    }
    memset(g, 0, n);
    g->kind = kind;
    o->geom = g;
    return g;
}

static const char *oname(const RadObj *o)
{
    return o->id ? o->id : "";
}

static int bad_args(RadObj *o, RcErr *err)
{
    return rc_fail(err, o->file, o->line, "bad # arguments for %s \"%s\"",
                   rad_type_name(o->type), oname(o));
}

static void warn_obj(const RadObj *o, const char *what)
{
    rc_warn(o->file, o->line, "%s for %s \"%s\"", what,
            rad_type_name(o->type), oname(o));
}

/* ---- polygon ------------------------------------------------------------ */

/* The stock build (gcc -O3 -mfma) fuses multiply-adds in Radiance's face
** set-up: a dot product is fma(a2,b2, fma(a0,b0, a1*b1)), a cross product
** component fma(a1,b2, -(a2*b1)), and normalize's shortcut fma(0.5,q,0.5).
** The octree depends on the last bit of the normal and offset (a tooth
** side of the SPD gears lands in or out of a cell by it), so we do the
** same: rc_fdot, rc_fnormalize. */

static int prep_face(RadScene *sc, RadObj *o, RcErr *err)
{
    RadGeom *g;
    RadFace *f;
    const double *v;
    double e1[3], e2[3], n[3] = { 0, 0, 0 }, len, d[3];
    int nv, i;

    if (o->nfargs < 9 || o->nfargs % 3 != 0)
        return bad_args(o, err);
    g = geom_new(sc, o, GEOM_FACE, err);
    if (g == NULL)
        return -1;
    f = &g->u.f;
    v = o->fargs;
    nv = o->nfargs / 3;
    if (nv > 3) {               /* closed by repeating the first vertex? */
        const double *last = v + 3 * (nv - 1);
        d[0] = last[0] - v[0]; d[1] = last[1] - v[1]; d[2] = last[2] - v[2];
        if (rc_fdot(d, d) <= RC_FTINY * RC_FTINY)
            nv--;
    }
    f->nv = nv;
    f->v = o->fargs;
    for (i = 0; i < 3; i++)
        e1[i] = v[3 + i] - v[i];
    for (int k = 2; k < nv; k++) {
        const double *p = v + 3 * k;
        for (i = 0; i < 3; i++)
            e2[i] = p[i] - v[i];
        n[0] += fma(e1[1], e2[2], -(e1[2] * e2[1]));
        n[1] += fma(e1[2], e2[0], -(e1[0] * e2[2]));
        n[2] += fma(e1[0], e2[1], -(e1[1] * e2[0]));
        memcpy(e1, e2, sizeof e1);
    }
    len = rc_fnormalize(n);
    memcpy(f->norm, n, sizeof n);
    f->area = len * 0.5;
    if (len == 0.0) {
        warn_obj(o, "zero area");
        f->offset = 0.0;
        f->ax = 0;
        g->ok = 0;
        return 0;
    }
    f->offset = rc_fdot(n, v);
    for (int k = 1; k < nv; k++)
        f->offset += rc_fdot(n, v + 3 * k);
    f->offset /= nv;
    f->ax = fabs(n[1]) > fabs(n[0]) ? 1 : 0;
    if (fabs(n[2]) > fabs(n[f->ax]))
        f->ax = 2;
    /* Only a warning: the face is used as it is. */
    double tol = 1e-3 * sqrt(f->area);
    for (int k = 0; k < nv; k++) {
        double dev = rc_dot(n, v + 3 * k) - f->offset;
        if (dev > tol || dev < -tol) {
            warn_obj(o, "non-planar vertex");
            break;
        }
    }
    g->ok = 1;
    return 1;
}

/* ---- sphere / bubble ---------------------------------------------------- */

static int prep_sphere(RadScene *sc, RadObj *o, RcErr *err)
{
    RadGeom *g;
    if (o->nfargs != 4)
        return bad_args(o, err);
    g = geom_new(sc, o, GEOM_SPHERE, err);
    if (g == NULL)
        return -1;
    if (o->fargs[3] < -RC_FTINY) {
        warn_obj(o, "negative radius");
        o->type = o->type == RAD_SPHERE ? RAD_BUBBLE : RAD_SPHERE;
        o->fargs[3] = -o->fargs[3];
    } else if (o->fargs[3] <= RC_FTINY) {
        warn_obj(o, "zero radius");
        return g->ok = 0;
    }
    return g->ok = 1;
}

/* ---- cone family ---------------------------------------------------------- */

static int sgn_tiny(double x)
{
    return x > RC_FTINY ? 1 : x < -RC_FTINY ? -1 : 0;
}

static int flip_cone_type(int type)
{
    switch (type) {
    case RAD_CONE:     return RAD_CUP;
    case RAD_CUP:      return RAD_CONE;
    case RAD_CYLINDER: return RAD_TUBE;
    case RAD_TUBE:     return RAD_CYLINDER;
    }
    return type;
}

static void mat_mul(double c[4][4], double a[4][4], double b[4][4])
{
    double r[4][4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r[i][j] = ((a[i][0] * b[0][j] + a[i][1] * b[1][j]) + a[i][2] * b[2][j])
                      + a[i][3] * b[3][j];
    memcpy(c, r, sizeof r);
}

static void mat_ident(double m[4][4])
{
    memset(m, 0, 16 * sizeof(double));
    m[0][0] = m[1][1] = m[2][2] = m[3][3] = 1.0;
}

/* The transform to canonical position of spec §6.4: T x Q (x Z). */
static void cone_matrix(RadCone *c, int type)
{
    double t[4][4], q[4][4];
    const double *ad = c->ad;
    double delta = 0.0;
    int cone = type == RAD_CONE || type == RAD_CUP || type == RAD_RING;

    if (cone)
        delta = c->r0 / (c->r1 - c->r0);
    mat_ident(t);
    for (int i = 0; i < 3; i++)
        t[3][i] = delta * (c->p1[i] - c->p0[i]) - c->p0[i];
    mat_ident(q);
    if (ad[1] * ad[1] + ad[2] * ad[2] <= RC_FTINY * RC_FTINY) {
        q[0][0] = 0.0;
        q[0][2] = ad[0];
        q[2][0] = -ad[0];
        q[2][2] = 0.0;
    } else {
        double w = sqrt(ad[1] * ad[1] + ad[2] * ad[2]);
        q[0][0] = w;
        q[1][0] = -ad[0] * ad[1] / w;
        q[2][0] = -ad[0] * ad[2] / w;
        q[1][1] = ad[2] / w;
        q[2][1] = -ad[1] / w;
        q[0][2] = ad[0];
        q[1][2] = ad[1];
        q[2][2] = ad[2];
    }
    mat_mul(c->tm, t, q);
    if (type == RAD_CONE || type == RAD_CUP) {
        double z[4][4];
        mat_ident(z);
        z[2][2] = (c->r1 - c->r0) / c->al;
        mat_mul(c->tm, c->tm, z);
    }
    c->have_tm = 1;
}

/* Radii rules; returns 0 if the radii are illegal.  May rewrite o. */
static int cone_radii(RadObj *o, RadCone *c, int *swap)
{
    double *a = o->fargs;
    *swap = 0;
    if (o->type == RAD_CYLINDER || o->type == RAD_TUBE) {
        if (a[6] < -RC_FTINY) {
            warn_obj(o, "negative radius");
            o->type = flip_cone_type(o->type);
            a[6] = -a[6];
        } else if (a[6] <= RC_FTINY)
            return 0;
        c->r0 = c->r1 = a[6];
        return 1;
    }
    int s0 = sgn_tiny(a[6]), s1 = sgn_tiny(a[7]);
    if (s0 + s1 == 0)
        return 0;
    if (s0 < 0 || s1 < 0) {
        if (o->type == RAD_RING)
            return 0;
        warn_obj(o, "negative radii");
        o->type = flip_cone_type(o->type);
    }
    a[6] *= s0;
    a[7] *= s1;
    if (a[7] - a[6] > RC_FTINY) {
        c->r0 = a[6]; c->r1 = a[7];
    } else if (a[6] - a[7] > RC_FTINY) {
        c->r0 = a[7]; c->r1 = a[6];
        *swap = 1;
    } else {
        if (o->type == RAD_RING)
            return 0;
        o->type = o->type == RAD_CONE ? RAD_CYLINDER : RAD_TUBE;
        o->nfargs = 7;
        c->r0 = c->r1 = a[6];
    }
    return 1;
}

static int prep_cone(RadScene *sc, RadObj *o, RcErr *err)
{
    RadGeom *g;
    RadCone *c;
    const double *a = o->fargs;
    int want = (o->type == RAD_CYLINDER || o->type == RAD_TUBE) ? 7 : 8;
    int swap;

    if (o->nfargs != want)
        return bad_args(o, err);
    g = geom_new(sc, o, GEOM_CONE, err);
    if (g == NULL)
        return -1;
    c = &g->u.c;
    if (!cone_radii(o, c, &swap)) {
        warn_obj(o, "illegal radii");
        return g->ok = 0;
    }
    if (o->type == RAD_RING) {
        memcpy(c->p0, a, sizeof c->p0);
        memcpy(c->p1, a, sizeof c->p1);
        memcpy(c->ad, a + 3, sizeof c->ad);
        if (rc_normalize(c->ad) == 0.0) {
            warn_obj(o, "unknown orientation");
            return g->ok = 0;
        }
        c->al = 0.0;
        c->sl = c->r1 - c->r0;
    } else {
        memcpy(c->p0, a + (swap ? 3 : 0), sizeof c->p0);
        memcpy(c->p1, a + (swap ? 0 : 3), sizeof c->p1);
        for (int i = 0; i < 3; i++)
            c->ad[i] = c->p1[i] - c->p0[i];
        c->al = rc_normalize(c->ad);
        if (c->al == 0.0) {
            warn_obj(o, "unknown orientation");
            return g->ok = 0;
        }
        if (o->type == RAD_CONE || o->type == RAD_CUP) {
            c->sl = c->r1 - c->r0;
            c->sl = sqrt(c->sl * c->sl + c->al * c->al);
        } else
            c->sl = c->al;
    }
    cone_matrix(c, o->type);
    return g->ok = 1;
}

/* ---- public ----------------------------------------------------------- */

int rad_prepare(RadScene *sc, int32_t i, RcErr *err)
{
    RadObj *o;
    if (i < 0 || i >= sc->nobj)
        return rc_fail(err, NULL, 0, "object index %ld out of range", (long)i);
    o = &sc->obj[i];
    if (o->geom != NULL)
        return ((RadGeom *)o->geom)->ok;
    switch (o->type) {
    case RAD_POLYGON:
        return prep_face(sc, o, err);
    case RAD_SPHERE: case RAD_BUBBLE:
        return prep_sphere(sc, o, err);
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING:
        return prep_cone(sc, o, err);
    case RAD_INSTANCE: case RAD_MESH:
        if (o->nsargs < 1)
            return bad_args(o, err);
        return 1;
    }
    return 0;
}

const RadFace *rad_face(const RadScene *sc, int32_t i)
{
    const RadGeom *g;
    if (i < 0 || i >= sc->nobj || (g = sc->obj[i].geom) == NULL || g->kind != GEOM_FACE)
        return NULL;
    return &g->u.f;
}

const RadCone *rad_cone(const RadScene *sc, int32_t i)
{
    const RadGeom *g;
    if (i < 0 || i >= sc->nobj || (g = sc->obj[i].geom) == NULL || g->kind != GEOM_CONE
        || !g->ok)
        return NULL;
    return &g->u.c;
}

static int near(double a, double b)
{
    double d = a - b;
    return d <= RC_FTINY && d >= -RC_FTINY;
}

int rad_inside_face(const RadFace *f, const double p[3])
{
    int xi = (f->ax + 1) % 3, yi = (xi + 1) % 3, c = 0;
    double x = p[xi], y = p[yi];
    const double *a = f->v + 3 * (f->nv - 1);

    for (int i = 0; i < f->nv; a = f->v + 3 * i, i++) {
        const double *b = f->v + 3 * i;
        double ax = a[xi], ay = a[yi], bx = b[xi], by = b[yi];
        int ar = ax > x, br = bx > x;
        if (near(ay, y) && near(by, y) && (ar ^ br))
            return 1;
        if ((ay > y) ^ (by > y)) {
            if (ar && br)
                c++;
            else if (ar ^ br) {
                double al = (ay - y) * (bx - x), be = (ax - x) * (by - y);
                if (near(al, be))
                    return 1;
                c += (by > ay) ^ (al > be);
            } else if (near(ax, x) && near(bx, x))
                return 1;
        }
    }
    return c & 1;
}
