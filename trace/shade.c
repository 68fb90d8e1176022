/*
** shade.c — the mini tracer's shading: light sources, materials, shadow
** rays, diffuse inter-reflection, specular reflection and transmission.
**
** This is a small honest ray tracer, not Radiance's: it spawns the same
** kinds of rays for the same reasons (a shadow ray per source, -ad diffuse
** samples per diffuse hit for -ab bounces, a reflected ray for mirrors and
** shiny surfaces, transmitted rays for glass), so the walk's counts per
** ray kind are those of a real render.  Every ray goes through trc_trace().
**
** Simplifications (see docs/trace.md): patterns, textures and mixtures are
** ignored (surfaces take the colour of their material); light sources are
** the top-level sphere, polygon, ring and `source` objects whose material
** is light, illum, glow (maxrad > 0) or spotlight — other shapes glow when
** seen but cast no light, and sources inside instances are not sources
** (as in Radiance); one shadow ray per source per hit unless -dt asks for
** Radiance-like culling; no source subdivision (-ds), no virtual sources
** (-dr), no ambient cache.
*/
#include "trace/light.h"

#include <math.h>
#include <string.h>

#define PI       TRC_PI
#define MAXPASS  16         /* transparent surfaces a shadow ray crosses */
#define SPECTHRESH 0.15     /* Radiance's -st: sample rough specular above */

/* ---- small vector helpers ----------------------------------------------- */

static double cmax(const double c[3])
{ return c[0] > c[1] ? (c[0] > c[2] ? c[0] : c[2]) : (c[1] > c[2] ? c[1] : c[2]); }
static void cset(double c[3], double r, double g, double b)
{ c[0] = r; c[1] = g; c[2] = b; }
static void cscale(double c[3], const double a[3], double s)
{ c[0] = a[0]*s; c[1] = a[1]*s; c[2] = a[2]*s; }
static void caddmul(double c[3], const double a[3], const double b[3], double s)
{ c[0] += a[0]*b[0]*s; c[1] += a[1]*b[1]*s; c[2] += a[2]*b[2]*s; }

static void reflect(double out[3], const double d[3], const double n[3])
{
    double k = 2.0 * rc_dot(d, n);
    for (int i = 0; i < 3; i++)
        out[i] = d[i] - k*n[i];
    rc_normalize(out);
}

/* Unpolarised Fresnel reflectance; eta = n_incident / n_transmitted. */
static double fresnel(double ci, double ct, double eta)
{
    double rs = (eta*ci - ct) / (eta*ci + ct);
    double rp = (ci - eta*ct) / (ci + eta*ct);
    return 0.5 * (rs*rs + rp*rp);
}

/* ---- tracing one ray ---------------------------------------------------- */

/* Where a ray is in its path: what it may still spawn. */
typedef struct Path {
    int    depth;           /* rays above this one */
    int    adepth;          /* diffuse bounces above this one */
    int    amb;             /* a diffuse sample's path: sources are already
                            ** counted by the direct calculation */
    double weight;          /* product of the coefficients so far */
    double dweight;         /* the same with diffuse samples shared by -ad:
                            ** Radiance's ray weight, for -dt culling */
} Path;

static int trace(TrcShader *sh, int kind, const double org[3], const double dir[3],
                 TrcRay *r)
{
    TrcCount c = { 0 };
    TrcKindCount *k = &sh->cnt.k[kind];
    trc_ray_init(r, org, dir);
    int hit = trc_trace(sh->st->ts, r, &c);
    trc_kind_add_walk(k, &c);
    return hit;
}

static const RadObj *hit_material(const TrcRay *r, const RadScene **scp)
{
    const RadScene *sc = trc_oct_scene(r->ro.oct);
    int32_t m = rad_material(sc, r->ro.idx);
    *scp = sc;
    return m == RAD_VOID ? NULL : &sc->obj[m];
}

/* mesh.md §4.3: a void mesh shades each triangle with the material
** embedded for it, and the normal is interpolated from the vertex normals
** (trace/mesh.c).  Returns 1 if r hit a mesh (*m, *scp, r->ron updated). */
static int mesh_material(const TrcShader *sh, TrcRay *r, const RadObj **m,
                         const RadScene **scp)
{
    TrcMeshSurf ms;
    if (!trc_obj(r->surf) || trc_obj(r->surf)->type != RAD_MESH)
        return 0;
    if (trc_mesh_surface(sh->st->ts, r, &ms)) {
        if (!*m && ms.mat) {
            *m = ms.mat;
            *scp = ms.matscene;
        }
        memcpy(r->ron, ms.normal, sizeof r->ron);
    }
    return 1;
}

/* Thin glass pane transmission (per channel) at incidence cosine ci. */
static void glass_coefs(const RadObj *m, double ci, double tr[3], double *refl)
{
    double n = trc_farg(m, 3, 1.52), ct, R, R0;
    if (n <= 1.0)
        n = 1.52;
    ct = sqrt(1.0 - (1.0 - ci*ci) / (n*n));
    R = fresnel(ci, ct, 1.0 / n);
    R0 = (n - 1) / (n + 1);
    R0 *= R0;
    for (int i = 0; i < 3; i++)
        tr[i] = trc_farg(m, i, 0) * ((1.0 - R) / (1.0 + R)) / ((1.0 - R0) / (1.0 + R0));
    *refl = 2.0 * R / (1.0 + R);
}

/* Transmission of a shadow ray from org along dir until it reaches
** source object `target` (-1: a distant source, reached by missing all). */
static void shadow(TrcShader *sh, const double org[3], const double dir[3],
                   int32_t target, double T[3])
{
    const TrcStage *st = sh->st;
    double o[3];
    TrcRay r;
    memcpy(o, org, sizeof o);
    cset(T, 1, 1, 1);
    for (int pass = 0; pass < MAXPASS; pass++) {
        const RadScene *sc;
        const RadObj *m;
        double tr[3], refl;
        if (!trace(sh, TRC_K_SHADOW, o, dir, &r)) {
            if (target >= 0)
                cset(T, 0, 0, 0);
            return;
        }
        if (target >= 0 && r.surf.oct == st->root && r.surf.idx == target)
            return;
        m = hit_material(&r, &sc);
        mesh_material(sh, &r, &m, &sc);     /* a void triangle: passed, below */
        switch (m ? m->type : RAD_ANTIMATTER) {
        case RAD_GLASS:
            glass_coefs(m, fabs(r.rod), tr, &refl);
            break;
        case RAD_DIELECTRIC: case RAD_INTERFACE:
            cset(tr, trc_farg(m, 0, 0), trc_farg(m, 1, 0), trc_farg(m, 2, 0));
            break;
        case RAD_TRANS: {
            double spec = trc_farg(m, 3, 0), t = trc_farg(m, 5, 0), ts = trc_farg(m, 6, 0);
            double k = (1.0 - spec) * t * ts;
            cset(tr, trc_farg(m, 0, 0)*k, trc_farg(m, 1, 0)*k, trc_farg(m, 2, 0)*k);
            break;
        }
        case RAD_ILLUM: case RAD_ANTIMATTER: case RAD_MIST:
            cset(tr, 1, 1, 1);  /* invisible to shadow rays */
            break;
        default:
            cset(T, 0, 0, 0);
            return;
        }
        for (int i = 0; i < 3; i++)
            T[i] *= tr[i];
        if (cmax(T) < 1e-6) {
            cset(T, 0, 0, 0);
            return;
        }
        memcpy(o, r.rop, sizeof o);
    }
    cset(T, 0, 0, 0);
}

static void trace_path(TrcShader *sh, int kind, const double org[3], const double dir[3],
                       const Path *pa, double col[3]);

/* Reflection coefficients of a non-emitting surface at a hit. */
typedef struct Surf {
    double rd[3];           /* diffuse reflectance */
    double td[3];           /* diffuse transmittance (trans) */
    double rs[3];           /* specular reflectance */
    double ts[3];           /* specular transmittance (straight through) */
    double rough;
} Surf;

/* Ward's isotropic highlight (as Radiance's plastic/metal) for light l. */
static double ward(const double n[3], const double v[3], const double l[3],
                   double ci, double rough)
{
    double h[3], cr = rc_dot(v, n), a2 = rough*rough, cd, t2;
    if (cr <= 0 || rough <= RC_FTINY)
        return 0;
    for (int i = 0; i < 3; i++)
        h[i] = l[i] + v[i];
    if (rc_normalize(h) == 0)
        return 0;
    cd = rc_dot(h, n);
    if (cd <= 0)
        return 0;
    t2 = (1.0 - cd*cd) / (cd*cd);
    return exp(-t2 / a2) / (4*PI*a2*sqrt(ci*cr));
}

/* One light source sample as the direct calculation sees it. */
typedef struct Cand {
    const TrcSource *src;
    double l[3], ci, omega, f[3];
    double pot;             /* brightness of its unshadowed contribution */
    double rest;            /* pot of this and all dimmer ones (-dt) */
} Cand;

#define MAXCAND 128         /* sources sorted together for -dt */

static double bright(const double c[3])
{
    return 0.265*c[0] + 0.670*c[1] + 0.065*c[2];
}

static void add_source(TrcShader *sh, const TrcRay *r, const Cand *c, double col[3],
                       double *got)
{
    double T[3], add[3];
    shadow(sh, r->rop, c->l, c->src->shape == TRC_SRC_DISTANT ? -1 : c->src->obj, T);
    for (int i = 0; i < 3; i++) {
        add[i] = c->src->col[i] * T[i] * c->omega * c->ci * c->f[i];
        col[i] += add[i];
    }
    *got = bright(add);
}

/* Sources k0..k1-1: sample each, then test them all (one shadow ray each),
** or with -dt as Radiance does: brightest first, until the potential of the
** next sqrt(n) (Radiance's look-ahead with -dc 0.5) is below dt/weight of
** what was found; the untested ones count with the visibility ratio of the
** tested ones. */
static void direct_block(TrcShader *sh, const TrcRay *r, const double n[3], const Surf *s,
                         const Path *pa, int k0, int k1, double col[3])
{
    const TrcStage *st = sh->st;
    double v[3] = { -r->dir[0], -r->dir[1], -r->dir[2] }, got, acc = 0, pot = 0;
    int back = cmax(s->td) > 0, nc = 0, i;
    Cand c[MAXCAND];
    for (int k = k0; k < k1; k++) {
        Cand *x = &c[nc];
        double dist = 0, p[3];
        x->src = &st->src[k];
        if (!trc_light_sample(&sh->rng, x->src, r->rop, x->l, &dist, &x->omega) ||
            !trc_light_reaches(x->src, x->l, dist))
            continue;
        x->ci = rc_dot(x->l, n);
        if (x->ci > 0) {
            double w = ward(n, v, x->l, x->ci, s->rough);
            for (i = 0; i < 3; i++)
                x->f[i] = s->rd[i] / PI + s->rs[i] * w;
        } else if (back && x->ci < 0) {
            x->ci = -x->ci;
            cscale(x->f, s->td, 1.0 / PI);
        } else {
            continue;
        }
        if (cmax(x->f) <= 0)
            continue;
        for (i = 0; i < 3; i++)
            p[i] = x->src->col[i] * x->omega * x->ci * x->f[i];
        x->pot = bright(p);
        nc++;
    }
    if (st->dt <= 0) {
        for (i = 0; i < nc; i++)
            add_source(sh, r, &c[i], col, &got);
        return;
    }
    for (i = 1; i < nc; i++) {                  /* brightest first */
        Cand x = c[i];
        int j = i;
        for (; j > 0 && c[j-1].pot < x.pot; j--)
            c[j] = c[j-1];
        c[j] = x;
    }
    /* Radiance's test looks ahead nc^dc sources (-dc 0.5, its default) */
    double thresh = st->dt / (pa->dweight > 0 ? pa->dweight : 1.0);
    int ahead = (int)(sqrt((double)nc) + 0.5);
    if (nc > 0)
        c[nc-1].rest = c[nc-1].pot;
    for (i = nc - 2; i >= 0; i--)
        c[i].rest = c[i].pot + c[i+1].rest;
    for (i = 0; i < nc; i++) {
        double next = c[i].rest - (i + ahead < nc ? c[i + ahead].rest : 0);
        if (i > 0 && next < thresh * acc)
            break;
        add_source(sh, r, &c[i], col, &got);
        acc += got;
        pot += c[i].pot;
    }
    for (double ratio = pot > 0 ? acc / pot : 0; i < nc; i++)
        for (int j = 0; j < 3; j++)
            col[j] += c[i].src->col[j] * c[i].omega * c[i].ci * c[i].f[j] * ratio;
}

static void direct(TrcShader *sh, const TrcRay *r, const double n[3], const Surf *s,
                   const Path *pa, double col[3])
{
    for (int k0 = 0; k0 < sh->st->nsrc; k0 += MAXCAND)
        direct_block(sh, r, n, s, pa, k0, k0 + MAXCAND < sh->st->nsrc ?
                     k0 + MAXCAND : sh->st->nsrc, col);
}

/* -ad cosine-weighted samples about n, stratified in the first variable. */
static void ambient(TrcShader *sh, const TrcRay *r, const double n[3], const double c[3],
                    const Path *pa, double col[3])
{
    const TrcStage *st = sh->st;
    double u[3], v[3], sum[3] = { 0, 0, 0 }, d[3], s[3];
    int nd = st->p.ad;
    Path ch = { pa->depth + 1, pa->adepth + 1, 1, pa->weight * cmax(c),
                pa->dweight * cmax(c) / nd };
    if (ch.weight < st->p.lw || ch.depth > st->p.lr)
        return;
    trc_basis(n, u, v);
    for (int j = 0; j < nd; j++) {
        double u1 = (j + trc_rng_uniform(&sh->rng)) / nd, phi = 2*PI*trc_rng_uniform(&sh->rng);
        double sr = sqrt(u1), cz = sqrt(1.0 - u1);
        for (int i = 0; i < 3; i++)
            d[i] = cz*n[i] + sr*(cos(phi)*u[i] + sin(phi)*v[i]);
        rc_normalize(d);
        trace_path(sh, TRC_K_DIFFUSE, r->rop, d, &ch, s);
        for (int i = 0; i < 3; i++)
            sum[i] += s[i];
    }
    caddmul(col, c, sum, 1.0 / nd);
}

/* A specular or transmitted child ray of weight coefficient c. */
static void child(TrcShader *sh, int kind, const TrcRay *r, const double d[3],
                  const double c[3], const Path *pa, int amb, double col[3])
{
    double s[3];
    Path ch = { pa->depth + 1, pa->adepth, amb, pa->weight * cmax(c),
                pa->dweight * cmax(c) };
    if (cmax(c) <= 0 || ch.weight < sh->st->p.lw || ch.depth > sh->st->p.lr)
        return;
    trace_path(sh, kind, r->rop, d, &ch, s);
    caddmul(col, c, s, 1.0);
}

/* Sample a rough specular direction about the mirror direction (Ward). */
static void rough_dir(TrcShader *sh, const double d[3], const double n[3], double rough,
                      double out[3])
{
    double u[3], v[3], h[3];
    trc_basis(n, u, v);
    for (int tries = 0; tries < 8; tries++) {
        double x = trc_rng_uniform(&sh->rng), phi = 2*PI*trc_rng_uniform(&sh->rng);
        double tn = rough * sqrt(-log(1.0 - x));
        for (int i = 0; i < 3; i++)
            h[i] = n[i] + tn*(cos(phi)*u[i] + sin(phi)*v[i]);
        rc_normalize(h);
        reflect(out, d, h);
        if (rc_dot(out, n) > 0)
            return;
    }
    reflect(out, d, n);
}

static void surface(TrcShader *sh, const TrcRay *r, const double n[3], const Surf *s,
                    const Path *pa, double col[3])
{
    const TrcStage *st = sh->st;
    double d[3], mn[3] = { -n[0], -n[1], -n[2] };
    direct(sh, r, n, s, pa, col);
    if (pa->adepth < st->p.ab) {
        if (cmax(s->rd) > 0)
            ambient(sh, r, n, s->rd, pa, col);
        if (cmax(s->td) > 0)
            ambient(sh, r, mn, s->td, pa, col);
    }
    if (cmax(s->rs) > 0) {
        if (s->rough <= RC_FTINY) {
            reflect(d, r->dir, n);
            child(sh, TRC_K_SPECULAR, r, d, s->rs, pa, pa->amb, col);
        } else if (cmax(s->rs) >= SPECTHRESH) {
            rough_dir(sh, r->dir, n, s->rough, d);
            child(sh, TRC_K_SPECULAR, r, d, s->rs, pa, 1, col);
        }
    }
    if (cmax(s->ts) > 0)
        child(sh, TRC_K_TRANSMITTED, r, r->dir, s->ts, pa, pa->amb, col);
}

static void plastic_metal(const RadObj *m, Surf *s)
{
    double spec = trc_farg(m, 3, 0);
    memset(s, 0, sizeof *s);
    for (int i = 0; i < 3; i++) {
        double c = trc_farg(m, i, 0.5);
        s->rd[i] = c * (1.0 - spec);
        s->rs[i] = m->type == RAD_METAL ? c * spec : spec;
    }
    s->rough = trc_farg(m, 4, 0);
}

static void trans_surf(const RadObj *m, Surf *s)
{
    double spec = trc_farg(m, 3, 0), t = trc_farg(m, 5, 0), tsp = trc_farg(m, 6, 0);
    memset(s, 0, sizeof *s);
    for (int i = 0; i < 3; i++) {
        double c = trc_farg(m, i, 0.5);
        s->rd[i] = c * (1.0 - spec) * (1.0 - t);
        s->td[i] = c * (1.0 - spec) * t * (1.0 - tsp);
        s->ts[i] = c * (1.0 - spec) * t * tsp;
        s->rs[i] = spec;
    }
    s->rough = trc_farg(m, 4, 0);
}

static void dielectric(TrcShader *sh, const TrcRay *r, const RadObj *m, const Path *pa,
                       double col[3])
{
    double n = m->type == RAD_INTERFACE ? trc_farg(m, 7, 1) / trc_farg(m, 3, 1) : trc_farg(m, 3, 1.33);
    double nn[3], eta, ci, k, ct, R, d[3], c[3];
    int entering = r->rod > 0;
    if (!(n > 0))
        n = 1.0;
    eta = entering ? 1.0 / n : n;
    for (int i = 0; i < 3; i++)
        nn[i] = entering ? r->ron[i] : -r->ron[i];
    ci = fabs(r->rod);
    k = 1.0 - eta*eta*(1.0 - ci*ci);
    reflect(d, r->dir, nn);
    if (k <= 0) {                               /* total internal reflection */
        cset(c, 1, 1, 1);
        child(sh, TRC_K_SPECULAR, r, d, c, pa, pa->amb, col);
        return;
    }
    ct = sqrt(k);
    R = fresnel(ci, ct, eta);
    cset(c, R, R, R);
    child(sh, TRC_K_SPECULAR, r, d, c, pa, pa->amb, col);
    for (int i = 0; i < 3; i++) {
        d[i] = eta*r->dir[i] + (eta*ci - ct)*nn[i];
        c[i] = trc_farg(m, i, 1) * (1.0 - R);
    }
    rc_normalize(d);
    child(sh, TRC_K_TRANSMITTED, r, d, c, pa, pa->amb, col);
}

/* An emitting material seen by a non-shadow ray. */
static void emission(const TrcShader *sh, const TrcRay *r, const RadObj *m,
                     const Path *pa, double col[3])
{
    const TrcStage *st = sh->st;
    int32_t src = -1;
    if (r->rod <= 0)
        return;                                 /* the back of a light is dark */
    if (r->surf.oct == st->root && r->surf.idx >= 0 && r->surf.idx < st->nroot)
        src = st->srcof[r->surf.idx];
    if (pa->amb) {
        if (m->type == RAD_GLOW && trc_farg(m, 3, 0) < -RC_FTINY)
            return;
        if (src >= 0 && !(m->type == RAD_GLOW && r->rot > st->src[src].maxrad))
            return;                             /* counted by the direct part */
    }
    if (m->type == RAD_SPOTLIGHT) {
        double d[3] = { trc_farg(m, 4, 0), trc_farg(m, 5, 0), trc_farg(m, 6, -1) };
        if (rc_normalize(d) > 0 && -rc_dot(r->dir, d) < cos(trc_farg(m, 3, 180) * (PI / 360.0)))
            return;
    }
    col[0] += trc_farg(m, 0, 0);
    col[1] += trc_farg(m, 1, 0);
    col[2] += trc_farg(m, 2, 0);
}

/* Rays that see no surface see the distant sources in their direction. */
static void sky(const TrcShader *sh, const double dir[3], const Path *pa, double col[3])
{
    const TrcStage *st = sh->st;
    if (pa->amb)
        return;
    for (int k = 0; k < st->nsrc; k++) {
        const TrcSource *s = &st->src[k];
        if (s->shape == TRC_SRC_DISTANT && rc_dot(dir, s->dir) >= s->cosmax)
            for (int i = 0; i < 3; i++)
                col[i] += s->col[i];
    }
}

static void shade_material(TrcShader *sh, int kind, const TrcRay *r, const RadObj *m,
                           const RadScene *sc, const Path *pa, double col[3], int alt)
{
    double n[3];
    Surf s;
    int flip = r->rod < 0;
    for (int i = 0; i < 3; i++)
        n[i] = flip ? -r->ron[i] : r->ron[i];
    switch (m ? m->type : RAD_ANTIMATTER) {
    case RAD_LIGHT: case RAD_GLOW: case RAD_SPOTLIGHT:
        emission(sh, r, m, pa, col);
        return;
    case RAD_ILLUM:
        /* seen by other rays, an illum is its alternate material */
        if (alt < 2 && m->nsargs > 0 && strcmp(m->sargs[0], "void")) {
            int32_t a = rad_lookup(sc, m->sargs[0]);
            if (a != RAD_VOID) {
                int32_t am = rad_material(sc, a);
                shade_material(sh, kind, r, am == RAD_VOID ? NULL : &sc->obj[am], sc,
                               pa, col, alt + 1);
                return;
            }
        }
        /* a void alternate: invisible */
        /* FALLTHROUGH */
    case RAD_ANTIMATTER: case RAD_MIST: {
        double c[3] = { 1, 1, 1 };
        child(sh, kind == TRC_K_PRIMARY ? TRC_K_TRANSMITTED : kind, r, r->dir, c, pa,
              pa->amb, col);
        return;
    }
    case RAD_MIRROR: {
        double d[3], c[3] = { trc_farg(m, 0, 0), trc_farg(m, 1, 0), trc_farg(m, 2, 0) };
        reflect(d, r->dir, n);
        child(sh, TRC_K_SPECULAR, r, d, c, pa, pa->amb, col);
        return;
    }
    case RAD_GLASS: {
        double tr[3], refl, d[3], c[3];
        glass_coefs(m, fabs(r->rod), tr, &refl);
        reflect(d, r->dir, n);
        cset(c, refl, refl, refl);
        child(sh, TRC_K_SPECULAR, r, d, c, pa, pa->amb, col);
        child(sh, TRC_K_TRANSMITTED, r, r->dir, tr, pa, pa->amb, col);
        return;
    }
    case RAD_DIELECTRIC: case RAD_INTERFACE:
        dielectric(sh, r, m, pa, col);
        return;
    case RAD_PLASTIC: case RAD_METAL:
        plastic_metal(m, &s);
        break;
    case RAD_TRANS:
        trans_surf(m, &s);
        break;
    default:                                    /* unsupported: grey diffuse */
        memset(&s, 0, sizeof s);
        cset(s.rd, 0.5, 0.5, 0.5);
        break;
    }
    surface(sh, r, n, &s, pa, col);
}

static void trace_path(TrcShader *sh, int kind, const double org[3], const double dir[3],
                       const Path *pa, double col[3])
{
    TrcRay r;
    const RadScene *sc;
    const RadObj *m;
    cset(col, 0, 0, 0);
    if (!trace(sh, kind, org, dir, &r)) {
        sky(sh, r.dir, pa, col);
        return;
    }
    m = hit_material(&r, &sc);
    /* A surface without material, void mesh triangles included, is passed
    ** through (Radiance's raytrans when rayshade finds no material): rtrace
    ** -ov then gives what is behind, 0 0 0 if nothing is.  Radiance's own
    ** render counts of meshes.oct (88,718 rays at -ab 1, its obj2mesh
    ** meshes having only void triangles) agree with this within 3 %;
    ** stopping the rays there gives 17,116. */
    mesh_material(sh, &r, &m, &sc);
    shade_material(sh, kind, &r, m, sc, pa, col, 0);
}

void trc_shade_primary(TrcShader *sh, const double org[3], const double dir[3],
                       double col[3])
{
    Path pa = { 0, 0, 0, 1.0, 1.0 };
    trace_path(sh, TRC_K_PRIMARY, org, dir, &pa, col);
}
