/*
** light.c — the light sources of the mini tracer: which objects are
** sources (top-level spheres, polygons, rings and distant `source`s with a
** light, illum, glow of radius > 0, or spotlight material), and a random
** point of a source as seen from a surface point.
*/
#include "trace/light.h"

#include <math.h>
#include <string.h>

#define PI TRC_PI
#define MAXDEPTH TRC_MAXDEPTH

static void vsub(double a[3], const double b[3], const double c[3])
{ a[0] = b[0]-c[0]; a[1] = b[1]-c[1]; a[2] = b[2]-c[2]; }
static void vcross(double a[3], const double b[3], const double c[3])
{
    a[0] = b[1]*c[2] - b[2]*c[1];
    a[1] = b[2]*c[0] - b[0]*c[2];
    a[2] = b[0]*c[1] - b[1]*c[0];
}

void trc_basis(const double w[3], double u[3], double v[3])
{
    double a[3] = { 0, 0, 0 };
    if (fabs(w[0]) < 0.6) a[0] = 1;
    else if (fabs(w[1]) < 0.6) a[1] = 1;
    else a[2] = 1;
    vcross(u, a, w);
    rc_normalize(u);
    vcross(v, w, u);
}

/* ---- light sources ------------------------------------------------------ */

/* The fan triangles' cumulative areas, for sampling a polygon source. */
static int poly_source(TrcSource *s, const RadFace *f)
{
    double a[3], b[3], x[3], sum = 0;
    s->cdf = rc_alloc(sizeof(double) * (size_t)(f->nv - 2));
    if (!s->cdf)
        return -1;
    for (int k = 1; k + 1 < f->nv; k++) {
        vsub(a, f->v + 3*k, f->v);
        vsub(b, f->v + 3*(k+1), f->v);
        vcross(x, a, b);
        sum += 0.5 * sqrt(rc_dot(x, x));
        s->cdf[k-1] = sum;
    }
    s->face = f;
    s->shape = TRC_SRC_POLY;
    return 1;
}

/* Fill s for object i if it is a light source (rad_emitter decides, as
** for the ray model); 1 = a source, 0 = not, -1 = out of memory. */
static int make_source(TrcSource *s, const RadScene *sc, int32_t i, int *warned)
{
    const RadObj *o = &sc->obj[i], *m;
    RadEmitter e;
    memset(s, 0, sizeof *s);
    if (!rad_emitter(sc, i, &e)) {
        if (o->type != RAD_SPHERE && o->type != RAD_POLYGON && o->type != RAD_RING &&
            o->type != RAD_SOURCE && o->type >= 0 && o->type < RAD_NTYPES &&
            !warned[o->type]++)
            rc_warn(o->file, o->line, "%s '%s' has a light material but a %s is not a "
                    "light source here: it glows but casts no light (warned once per type)",
                    rad_type_name(o->type), o->id, rad_type_name(o->type));
        return 0;
    }
    m = &sc->obj[e.mat];
    s->obj = i;
    s->mtype = e.mtype;
    s->col[0] = trc_farg(m, 0, 0);
    s->col[1] = trc_farg(m, 1, 0);
    s->col[2] = trc_farg(m, 2, 0);
    s->maxrad = e.maxrad;
    s->spotcos = e.spotcos;
    memcpy(s->spotdir, e.spotdir, sizeof s->spotdir);
    switch (e.shape) {
    case RAD_EM_SPHERE:
        memcpy(s->c, e.c, sizeof s->c);
        s->r = e.r;
        s->shape = TRC_SRC_SPHERE;
        return 1;
    case RAD_EM_FACE:
        return poly_source(s, e.face);
    case RAD_EM_RING:
        memcpy(s->c, e.c, sizeof s->c);
        memcpy(s->n, e.n, sizeof s->n);
        trc_basis(s->n, s->u, s->v);
        s->r0 = e.cone->r0;
        s->r1 = e.cone->r1;
        s->shape = TRC_SRC_RING;
        return 1;
    default:                    /* RAD_EM_DISTANT */
        memcpy(s->dir, e.n, sizeof s->dir);
        s->cosmax = e.cosmax;
        s->omega = 2.0 * PI * (1.0 - s->cosmax);
        s->shape = TRC_SRC_DISTANT;
        return 1;
    }
}

static int is_shaded_type(int type)
{
    switch (type) {
    case RAD_PLASTIC: case RAD_METAL: case RAD_GLASS: case RAD_TRANS:
    case RAD_DIELECTRIC: case RAD_MIRROR: case RAD_LIGHT: case RAD_ILLUM:
    case RAD_GLOW: case RAD_SPOTLIGHT: case RAD_ANTIMATTER: case RAD_MIST:
    case RAD_INTERFACE:
        return 1;
    }
    return 0;
}

static int find_sources(TrcStage *st, RcErr *err)
{
    const RadScene *sc = trc_oct_scene(st->root);
    size_t cap = 0;
    int warned[RAD_NTYPES] = { 0 }, shape_warned[RAD_NTYPES] = { 0 };
    st->nroot = sc->nobj;
    st->srcof = rc_alloc(sizeof(int32_t) * (size_t)(sc->nobj ? sc->nobj : 1));
    if (!st->srcof)
        return rc_fail(err, NULL, 0, "memory limit reached (light sources)");
    for (int32_t i = 0; i < sc->nobj; i++) {
        const RadObj *o = &sc->obj[i];
        int32_t m;
        st->srcof[i] = -1;
        if (rad_is_modifier(o->type)) {
            if (rad_type_class(o->type) == RAD_C_MATERIAL && !is_shaded_type(o->type) &&
                !warned[o->type]++)
                rc_warn(o->file, o->line, "material type %s is shaded as grey "
                        "diffuse by raycost trace", rad_type_name(o->type));
            continue;
        }
        if ((m = rad_material(sc, i)) == RAD_VOID || !rad_is_emitter_type(sc->obj[m].type))
            continue;
        if (rc_grow((void **)&st->src, &cap, (size_t)st->nsrc + 1, sizeof *st->src) < 0)
            return rc_fail(err, NULL, 0, "memory limit reached (light sources)");
        int k = make_source(&st->src[st->nsrc], sc, i, shape_warned);
        if (k < 0)
            return rc_fail(err, NULL, 0, "memory limit reached (light sources)");
        if (k > 0)
            st->srcof[i] = st->nsrc++;
    }
    return 0;
}

TrcStage *trc_stage_new(const TrcScene *ts, const TrcShadeParams *p, RcErr *err)
{
    TrcStage *st = rc_calloc(1, sizeof *st);
    if (!st) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    st->ts = ts;
    st->root = trc_scene_root(ts);
    st->p = *p;
    if (st->p.lr <= 0 || st->p.lr > MAXDEPTH)
        st->p.lr = MAXDEPTH;
    if (st->p.ad < 1)
        st->p.ad = 1;
    if (find_sources(st, err) < 0) {
        trc_stage_free(st);
        return NULL;
    }
    return st;
}

void trc_stage_free(TrcStage *st)
{
    if (!st)
        return;
    for (int i = 0; i < st->nsrc; i++)
        rc_free(st->src[i].cdf);
    rc_free(st->src);
    rc_free(st->srcof);
    rc_free(st);
}

int trc_stage_nsources(const TrcStage *st)
{
    return st->nsrc;
}

void trc_stage_set_dt(TrcStage *st, double dt)
{
    st->dt = dt > 0 ? dt : 0;
}

int trc_light_sample(TrcRng *g, const TrcSource *s, const double p[3],
                     double l[3], double *dist, double *omega)
{
    double q[3], u1 = trc_rng_uniform(g), u2 = trc_rng_uniform(g), phi = 2*PI*u2;
    double cs = 1.0, area = 0.0;
    int i;
    switch (s->shape) {
    case TRC_SRC_DISTANT: {
        double u[3], v[3], ct = 1.0 - u1*(1.0 - s->cosmax), st = sqrt(1.0 - ct*ct);
        trc_basis(s->dir, u, v);
        for (i = 0; i < 3; i++)
            l[i] = ct*s->dir[i] + st*(cos(phi)*u[i] + sin(phi)*v[i]);
        rc_normalize(l);
        *dist = RC_FHUGE;
        *omega = s->omega;
        return 1;
    }
    case TRC_SRC_SPHERE: {
        double w[3], u[3], v[3], dc, rr = s->r * sqrt(u1), x;
        vsub(w, s->c, p);
        dc = rc_normalize(w);
        if (dc <= s->r * (1 + 1e-9))
            return 0;
        trc_basis(w, u, v);
        for (i = 0; i < 3; i++)
            q[i] = s->c[i] + rr*(cos(phi)*u[i] + sin(phi)*v[i]);
        x = s->r / dc;
        *omega = 2*PI*(1.0 - sqrt(1.0 - x*x));
        break;
    }
    case TRC_SRC_POLY: {
        const RadFace *f = s->face;
        int nt = f->nv - 2, k = 0, tries;
        for (tries = 0; tries < 4; tries++) {
            double pick = trc_rng_uniform(g) * s->cdf[nt - 1], a, b, sa;
            for (k = 0; k < nt - 1 && s->cdf[k] < pick; k++)
                ;
            a = trc_rng_uniform(g);
            b = trc_rng_uniform(g);
            sa = sqrt(a);
            for (i = 0; i < 3; i++)
                q[i] = (1 - sa)*f->v[i] + sa*(1 - b)*f->v[3*(k+1) + i] + sa*b*f->v[3*(k+2) + i];
            if (f->nv == 3 || rad_inside_face(f, q))
                break;
        }
        if (tries == 4)
            return 0;
        area = f->area;
        break;
    }
    default: {                                  /* ring */
        double rr = sqrt(s->r0*s->r0 + u1*(s->r1*s->r1 - s->r0*s->r0));
        for (i = 0; i < 3; i++)
            q[i] = s->c[i] + rr*(cos(phi)*s->u[i] + sin(phi)*s->v[i]);
        area = PI * (s->r1*s->r1 - s->r0*s->r0);
        break;
    }
    }
    vsub(l, q, p);
    *dist = rc_normalize(l);
    if (*dist <= RC_FTINY)
        return 0;
    if (s->shape != TRC_SRC_SPHERE) {
        const double *n = s->shape == TRC_SRC_POLY ? s->face->norm : s->n;
        cs = -rc_dot(l, n);
        if (cs <= 0)
            return 0;               /* light is emitted from the front only */
        *omega = area * cs / (*dist * *dist);
        if (*omega > 2*PI)
            *omega = 2*PI;
    }
    return 1;
}

int trc_light_reaches(const TrcSource *s, const double l[3], double dist)
{
    if (s->mtype == RAD_GLOW && dist > s->maxrad)
        return 0;
    if (s->mtype == RAD_SPOTLIGHT && -rc_dot(l, s->spotdir) < s->spotcos)
        return 0;
    return 1;
}

