/*
** raymodel.c — how many rays a `raycost trace` render spawns, predicted
** from the scene alone (issue 7).
**
** The paper found rays linear in the number of light sources and left
** materials open.  We model a render as a branching process over the
** materials, weighted by the surface area that carries each:
**
**   E(d, a, w) = 1 + h · Σ_m f_m · [ S_m + children_m(d, a, w) ]
**
** E is the expected number of rays in the subtree of one ray at depth d,
** after a diffuse bounces, with path weight w; h is the probability that
** a ray hits anything: measured by a small probe of the view when the
** caller has one (calibrate/predict.c), else the paper's own miss term,
** 1 − (1 − p̄)^N with N = 2^D̄ cells crossed; f_m the area fraction of material m; S_m the shadow
** rays a hit on m sends (one per light source that can light the point:
** found by sampling points on the scene's surfaces, no tracing); the
** children follow the tracer's rules (trace/shade.c): -ad diffuse rays
** while a < -ab, one specular ray for mirror-like reflection, one
** transmitted ray through glass and trans, none below weight -lw or past
** depth -lr.  States are memoised on (d, a, log w) so the recursion stays
** small whatever -lr is.
*/
#include "estimate/estimate.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define SPECTHRESH 0.15         /* the tracer samples rough specular above this */
#define NSAMPLE 4000            /* surface points for the shadow-ray count */
#define MAXMAT 4096             /* distinct materials tracked one by one */
#define WBUCKETS 80             /* log10 w in steps of 0.05, down to 1e-4 */
#define MAXLR 64

/* What a hit on one material spawns (weights are the tracer's cmax()). */
typedef struct Spawn {
    int    emitter;             /* light, glow, spotlight: nothing */
    int    direct;              /* sends shadow rays */
    double rd, td;              /* diffuse reflect / transmit weight */
    double rs;                  /* specular weight (0: none spawned) */
    double ts;                  /* transmitted weight */
    int    cls;                 /* EST_RC_* class for the report */
} Spawn;

static double farg(const RadObj *m, int i, double dflt)
{
    return i < m->nfargs ? m->fargs[i] : dflt;
}

static double cmax3(double a, double b, double c)
{
    return a > b ? (a > c ? a : c) : (b > c ? b : c);
}

static void spawn_surface(const RadObj *m, Spawn *s)
{
    double spec = farg(m, 3, 0), rough = farg(m, 4, 0);
    double c = cmax3(farg(m, 0, .5), farg(m, 1, .5), farg(m, 2, .5));
    s->direct = 1;
    if (m->type == RAD_TRANS) {
        double t = farg(m, 5, 0), tsp = farg(m, 6, 0);
        s->rd = c * (1 - spec) * (1 - t);
        s->td = c * (1 - spec) * t * (1 - tsp);
        s->ts = c * (1 - spec) * t * tsp;
        s->rs = spec;
    } else {
        s->rd = c * (1 - spec);
        s->rs = m->type == RAD_METAL ? c * spec : spec;
    }
    if (s->rs > 0 && rough > RC_FTINY && s->rs < SPECTHRESH)
        s->rs = 0;
}

/* The tracer's shading rules, reduced to what they spawn. */
static void material_spawn(const RadScene *sc, int32_t mat, Spawn *s, int depth)
{
    const RadObj *m = mat == RAD_VOID ? NULL : &sc->obj[mat];
    memset(s, 0, sizeof *s);
    s->cls = EST_RC_DIFFUSE;
    switch (m ? m->type : RAD_ANTIMATTER) {
    case RAD_LIGHT: case RAD_GLOW: case RAD_SPOTLIGHT:
        s->emitter = 1;
        s->cls = EST_RC_LIGHT;
        return;
    case RAD_ILLUM:
        if (depth < 4 && m->nsargs > 0 && strcmp(m->sargs[0], "void")) {
            int32_t a = rad_lookup(sc, m->sargs[0]);
            if (a != RAD_VOID) {
                material_spawn(sc, rad_material(sc, a), s, depth + 1);
                return;
            }
        }
        /* a void alternate is invisible */
        /* FALLTHROUGH */
    case RAD_ANTIMATTER: case RAD_MIST:
        s->ts = 1;
        s->cls = EST_RC_TRANSMIT;
        return;
    case RAD_MIRROR:
        s->rs = cmax3(farg(m, 0, 0), farg(m, 1, 0), farg(m, 2, 0));
        s->cls = EST_RC_SPECULAR;
        return;
    case RAD_GLASS:
        s->rs = 0.08;           /* Fresnel reflection near normal incidence */
        s->ts = cmax3(farg(m, 0, 0), farg(m, 1, 0), farg(m, 2, 0));
        s->cls = EST_RC_TRANSMIT;
        return;
    case RAD_DIELECTRIC: case RAD_INTERFACE:
        s->rs = 0.04;
        s->ts = 0.96 * cmax3(farg(m, 0, 1), farg(m, 1, 1), farg(m, 2, 1));
        s->cls = EST_RC_TRANSMIT;
        return;
    case RAD_PLASTIC: case RAD_METAL: case RAD_TRANS:
        spawn_surface(m, s);
        break;
    default:                    /* the tracer shades the rest grey diffuse */
        s->direct = 1;
        s->rd = 0.5;
        break;
    }
    if (s->td > 0 || s->ts > 0)
        s->cls = EST_RC_TRANSMIT;
    else if (s->rs > 0 && s->rs >= s->rd)
        s->cls = EST_RC_SPECULAR;
}

/* ---- surfaces: area, material, sample points ----------------------------- */

typedef struct Surface {
    const RadScene *sc;
    int32_t obj, mat;           /* object in sc, its material (in sc) */
    double  area;
} Surface;

typedef struct Mix {
    Surface *s;
    size_t   n, cap;
    double   total;
} Mix;

static double object_area(const RadScene *sc, int32_t i)
{
    const RadObj *o = &sc->obj[i];
    const RadCone *c;
    const RadFace *f;
    switch (o->type) {
    case RAD_POLYGON:
        f = rad_face(sc, i);
        return f ? f->area : 0;
    case RAD_SPHERE: case RAD_BUBBLE:
        return o->nfargs == 4 ? 4 * PI * o->fargs[3] * o->fargs[3] : 0;
    case RAD_CYLINDER: case RAD_TUBE:
        c = rad_cone(sc, i);
        return c ? 2 * PI * c->r0 * c->al : 0;
    case RAD_CONE: case RAD_CUP:
        c = rad_cone(sc, i);
        return c ? PI * (c->r0 + c->r1) * c->sl : 0;
    case RAD_RING:
        c = rad_cone(sc, i);
        return c ? PI * (c->r1 * c->r1 - c->r0 * c->r0) : 0;
    }
    return 0;
}

static int mix_add(Mix *mx, const RadScene *sc, int32_t obj, int32_t mat, double area)
{
    if (!(area > 0))
        return 0;
    if (rc_grow((void **)&mx->s, &mx->cap, mx->n + 1, sizeof *mx->s) < 0)
        return -1;
    mx->s[mx->n].sc = sc;
    mx->s[mx->n].obj = obj;
    mx->s[mx->n].mat = mat;
    mx->s[mx->n].area = area;
    mx->n++;
    mx->total += area;
    return 0;
}

/* Every surface of t's scene; instances contribute their own scene's
** surfaces scaled by fs² (material overridden by a non-void modifier). */
static int collect(OctTree *t, Mix *mx, double scale2, int32_t override,
                   const RadScene *osc, int depth, RcErr *err)
{
    RadScene *sc = t->scene;
    int32_t i;
    for (i = 0; i < sc->nobj; i++) {
        const RadObj *o = &sc->obj[i];
        int32_t mat;
        if (!rad_in_tree(o->type))
            continue;
        if (o->type == RAD_INSTANCE || o->type == RAD_MESH) {
            const OctInstance *in;
            int32_t ov = override;
            const RadScene *os = osc;
            if (depth >= 8)
                continue;
            if (o->mod != RAD_VOID && override == RAD_VOID) {
                ov = rad_material(sc, i);
                os = sc;
            }
            in = oct_instance(t, i, o->type == RAD_INSTANCE ? 2 : 0, err);
            if (in == NULL)
                return -1;
            if (in->oct && in->oct->scene) {
                if (collect(in->oct, mx, scale2 * in->fwd.sca * in->fwd.sca, ov, os,
                            depth + 1, err) < 0)
                    return -1;
            } else if (mix_add(mx, os ? os : sc, -1, ov != RAD_VOID ? ov : rad_material(sc, i),
                               scale2 * in->fwd.sca * in->fwd.sca * 6 * in->size * in->size) < 0)
                return rc_fail(err, NULL, 0, "memory limit reached");
            continue;
        }
        if (rad_prepare(sc, i, err) <= 0)
            continue;
        mat = override != RAD_VOID ? override : rad_material(sc, i);
        if (mix_add(mx, override != RAD_VOID ? osc : sc, override != RAD_VOID ? -1 : i,
                    mat, object_area(sc, i) * scale2) < 0)
            return rc_fail(err, NULL, 0, "memory limit reached");
    }
    return 0;
}

/* ---- light sources and the shadow rays a surface point sends ----------- */

typedef EstLight Light;     /* estimate.h */

/* The light sources, by the tracer's rule (rad_emitter). */
static int find_lights(const RadScene *sc, Light **out, int *nout)
{
    Light *l = NULL;
    size_t cap = 0;
    int n = 0;
    for (int32_t i = 0; i < sc->nobj; i++) {
        RadEmitter e;
        Light L;
        if (!rad_emitter(sc, i, &e))
            continue;
        memset(&L, 0, sizeof L);
        L.shape = e.shape == RAD_EM_SPHERE ? 0 : e.shape == RAD_EM_DISTANT ? 2 : 1;
        memcpy(L.c, e.c, sizeof L.c);
        memcpy(L.n, e.n, sizeof L.n);
        L.r = e.r;
        L.maxrad = e.maxrad;
        L.spotcos = e.spotcos;
        memcpy(L.spotdir, e.spotdir, sizeof L.spotdir);
        if (rc_grow((void **)&l, &cap, (size_t)n + 1, sizeof *l) < 0) {
            rc_free(l);
            return -1;
        }
        l[n++] = L;
    }
    *out = l;
    *nout = n;
    return 0;
}

/* A random point on surface s and its normal. */
static int sample_point(const Surface *s, uint64_t *g, double p[3], double n[3])
{
    const RadObj *o;
    int j;
    if (s->obj < 0)
        return 0;
    o = &s->sc->obj[s->obj];
    if (o->type == RAD_POLYGON) {
        const RadFace *f = rad_face(s->sc, s->obj);
        int k = 1 + (int)(rc_rand_uniform(g) * (f->nv - 2));
        double a = sqrt(rc_rand_uniform(g)), b = rc_rand_uniform(g);
        if (k > f->nv - 2)
            k = f->nv - 2;
        for (j = 0; j < 3; j++)
            p[j] = (1 - a) * f->v[j] + a * (1 - b) * f->v[3 * k + j] + a * b * f->v[3 * (k + 1) + j];
        memcpy(n, f->norm, 3 * sizeof *n);
        return 1;
    }
    if (o->type == RAD_SPHERE || o->type == RAD_BUBBLE) {
        double z = 2 * rc_rand_uniform(g) - 1, ph = 2 * PI * rc_rand_uniform(g), r = sqrt(1 - z * z);
        n[0] = r * cos(ph); n[1] = r * sin(ph); n[2] = z;
        for (j = 0; j < 3; j++)
            p[j] = o->fargs[j] + fabs(o->fargs[3]) * n[j];
        return 1;
    }
    {   /* cone family and ring: a point on the axis, normal across it */
        const RadCone *c = rad_cone(s->sc, s->obj);
        double t = rc_rand_uniform(g), u[3], v[3], ph = 2 * PI * rc_rand_uniform(g), rr;
        if (!c)
            return 0;
        if (fabs(c->ad[0]) < 0.6) { u[0] = 0; u[1] = c->ad[2]; u[2] = -c->ad[1]; }
        else { u[0] = -c->ad[2]; u[1] = 0; u[2] = c->ad[0]; }
        rc_normalize(u);
        v[0] = c->ad[1] * u[2] - c->ad[2] * u[1];
        v[1] = c->ad[2] * u[0] - c->ad[0] * u[2];
        v[2] = c->ad[0] * u[1] - c->ad[1] * u[0];
        if (o->type == RAD_RING) {
            rr = c->r0 + (c->r1 - c->r0) * sqrt(t);
            for (j = 0; j < 3; j++) {
                p[j] = c->p0[j] + rr * (cos(ph) * u[j] + sin(ph) * v[j]);
                n[j] = c->ad[j];
            }
        } else {
            rr = c->r0 + (c->r1 - c->r0) * t;
            for (j = 0; j < 3; j++) {
                n[j] = cos(ph) * u[j] + sin(ph) * v[j];
                p[j] = c->p0[j] + (c->p1[j] - c->p0[j]) * t + rr * n[j];
            }
        }
        return 1;
    }
}

int est_light_sees(const EstLight *l, const double p[3], const double n[3])
{
    double d[3], dist;
    if (l->shape == 2)
        return rc_dot(l->n, n) > 0;
    d[0] = l->c[0] - p[0]; d[1] = l->c[1] - p[1]; d[2] = l->c[2] - p[2];
    dist = rc_normalize(d);
    if (dist <= RC_FTINY || (l->shape == 0 && dist <= l->r))
        return 0;
    if (l->shape == 1 && -rc_dot(d, l->n) <= 0)
        return 0;               /* behind a flat emitter */
    if (l->maxrad > 0 && dist > l->maxrad)
        return 0;
    if (l->spotcos > -1.5 && -rc_dot(d, l->spotdir) < l->spotcos)
        return 0;
    return rc_dot(d, n) > 0 || (l->shape == 0 && rc_dot(d, n) > -l->r / dist);
}

/* Sources that would get a shadow ray from point p with normal n (front
** side = the side facing `centre`, where a viewer inside the scene is). */
static int lights_seen(const Light *l, int nl, const double p[3], double n[3],
                       const double centre[3])
{
    double tc[3] = { centre[0] - p[0], centre[1] - p[1], centre[2] - p[2] };
    int k, cnt = 0;
    if (rc_dot(tc, n) < 0)
        n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];
    for (k = 0; k < nl; k++)
        cnt += est_light_sees(&l[k], p, n);
    return cnt;
}

/* ---- the branching process ------------------------------------------------- */

typedef struct Class {
    Spawn  sp;
    double f;                   /* area fraction */
    double shadow;              /* shadow rays per hit */
} Class;

typedef struct Model {
    Class  *cls;                /* hits of primary rays (d = 0) */
    int     ncls;
    Class  *cls1;               /* hits of diffuse rays (d > 0) */
    int     ncls1;
    Class  *cls2;               /* hits of specular and transmitted rays */
    int     ncls2;
    double  h;                  /* hit probability of diffuse rays */
    double  h2;                 /* ... of specular and transmitted rays */
    EstRender p;
    double  memo[2][MAXLR + 2][8][WBUCKETS][EST_NKINDS];
    char    have[2][MAXLR + 2][8][WBUCKETS];
} Model;

static int wbucket(double w)
{
    int b = (int)floor(-log10(w) / 0.05);
    return b < 0 ? 0 : b >= WBUCKETS ? WBUCKETS - 1 : b;
}

static void descend(Model *M, int sk, int d, int a, double w, double out[EST_NKINDS]);

/* Add `mult` child rays of one kind, entering state (d, a, w): each is
** one ray, and with probability h it hits and spawns descend()'s rays. */
static void child_rays(Model *M, int kind, int d, int a, double w, double mult,
                       double out[EST_NKINDS])
{
    double sub[EST_NKINDS];
    int k, sk = kind != EST_K_DIFFUSE;
    if (w < M->p.lw || d > M->p.lr)
        return;
    descend(M, sk, d, a, w, sub);
    out[kind] += mult;
    for (k = 0; k < EST_NKINDS; k++)
        out[k] += mult * (sk ? M->h2 : M->h) * sub[k];
}

/* Expected rays spawned, by kind, by a ray of state (d, a, w) that hit;
** sk = 1 for a specular or transmitted ray (they hit other things than
** diffuse rays do: a mirror's reflection, what is behind glass). */
static void descend(Model *M, int sk, int d, int a, double w, double out[EST_NKINDS])
{
    int b = wbucket(w), ai = a < 7 ? a : 7, i, k;
    int nc = d == 0 ? M->ncls : sk ? M->ncls2 : M->ncls1;
    const Class *cl = d == 0 ? M->cls : sk ? M->cls2 : M->cls1;
    memset(out, 0, sizeof(double) * EST_NKINDS);
    if (d <= MAXLR && M->have[sk][d][ai][b]) {
        memcpy(out, M->memo[sk][d][ai][b], sizeof(double) * EST_NKINDS);
        return;
    }
    for (i = 0; i < nc; i++) {
        const Class *c = &cl[i];
        double acc[EST_NKINDS] = { 0 };
        if (c->sp.emitter || c->f <= 0)
            continue;
        if (c->sp.direct)
            acc[EST_K_SHADOW] += c->shadow;
        if (a < M->p.ab) {
            if (c->sp.rd > 0)
                child_rays(M, EST_K_DIFFUSE, d + 1, a + 1, w * c->sp.rd, M->p.ad, acc);
            if (c->sp.td > 0)
                child_rays(M, EST_K_DIFFUSE, d + 1, a + 1, w * c->sp.td, M->p.ad, acc);
        }
        if (c->sp.rs > 0)
            child_rays(M, EST_K_SPECULAR, d + 1, a, w * c->sp.rs, 1, acc);
        if (c->sp.ts > 0)
            child_rays(M, EST_K_TRANSMITTED, d + 1, a, w * c->sp.ts, 1, acc);
        for (k = 0; k < EST_NKINDS; k++)
            out[k] += c->f * acc[k];
    }
    if (d <= MAXLR) {
        memcpy(M->memo[sk][d][ai][b], out, sizeof(double) * EST_NKINDS);
        M->have[sk][d][ai][b] = 1;
    }
}

/* Group surfaces by material, sample shadow-ray counts per material. */
static int build_classes(OctTree *t, Mix *mx, Model *M, EstRayPred *out, RcErr *err)
{
    Light *lights = NULL;
    int nl = 0, i;
    size_t j;
    uint64_t g = 0x9e3779b97f4a7c15ull;
    double centre[3], *cum;
    for (i = 0; i < 3; i++)
        centre[i] = t->org[i] + 0.5 * t->size;
    if (find_lights(t->scene, &lights, &nl) < 0)
        return rc_fail(err, NULL, 0, "memory limit reached");
    out->nsources = nl;
    M->cls = rc_calloc(mx->n ? mx->n : 1, sizeof *M->cls);
    cum = rc_calloc(mx->n ? mx->n : 1, sizeof *cum);
    if (!M->cls || !cum) {
        rc_free(lights);
        rc_free(cum);
        return rc_fail(err, NULL, 0, "memory limit reached");
    }
    /* One class per surface keeps the code short; classes with equal
    ** spawn rules would merge, but the memo makes the cost the same. */
    for (j = 0; j < mx->n; j++) {
        Class *c = &M->cls[j];
        material_spawn(mx->s[j].sc, mx->s[j].mat, &c->sp, 0);
        c->f = mx->s[j].area / mx->total;
        cum[j] = (j ? cum[j - 1] : 0) + c->f;
        out->frac[c->sp.cls] += c->f;
    }
    M->ncls = (int)mx->n;
    /* Shadow rays: per class, the mean over points sampled by area. */
    {
        double *sum = rc_calloc(mx->n ? mx->n : 1, sizeof *sum);
        int *cnt = rc_calloc(mx->n ? mx->n : 1, sizeof *cnt), s;
        double all = 0;
        int nall = 0;
        if (!sum || !cnt) {
            rc_free(sum); rc_free(cnt); rc_free(lights); rc_free(cum);
            return rc_fail(err, NULL, 0, "memory limit reached");
        }
        for (s = 0; s < NSAMPLE && mx->n; s++) {
            double u = rc_rand_uniform(&g), p[3], n[3];
            size_t lo = 0, hi = mx->n - 1;
            while (lo < hi) {           /* first cum >= u */
                size_t mid = (lo + hi) / 2;
                if (cum[mid] < u) lo = mid + 1; else hi = mid;
            }
            if (!sample_point(&mx->s[lo], &g, p, n))
                continue;
            {
                int seen = lights_seen(lights, nl, p, n, centre);
                sum[lo] += seen;
                cnt[lo]++;
                all += seen;
                nall++;
            }
        }
        for (j = 0; j < mx->n; j++)
            M->cls[j].shadow = cnt[j] ? sum[j] / cnt[j] : (nall ? all / nall : nl * 0.5);
        out->shadow_per_hit = nall ? all / nall : nl * 0.5;
        rc_free(sum);
        rc_free(cnt);
    }
    rc_free(lights);
    rc_free(cum);
    return 0;
}

/* Classes from probe hits: each hit is a class of weight 1/n, its
** shadow rays counted at the hit point with the normal it was seen by. */
static int probe_classes(const OctTree *t, const EstProbeHit *hit, int n, Class **out,
                         int *nout, double *shadow, RcErr *err)
{
    Light *lights = NULL;
    int nl = 0, i;
    double centre[3], sum = 0;
    Class *c;
    *out = NULL;
    *nout = 0;
    if (n <= 0)
        return 0;
    if (find_lights(t->scene, &lights, &nl) < 0 || !(c = rc_calloc((size_t)n, sizeof *c))) {
        rc_free(lights);
        return rc_fail(err, NULL, 0, "memory limit reached");
    }
    for (i = 0; i < n; i++) {
        double nn[3], p[3];
        int k;
        for (k = 0; k < 3; k++) {
            nn[k] = hit[i].n[k];
            p[k] = hit[i].p[k];
            centre[k] = p[k] + nn[k];   /* the side it was seen from */
        }
        material_spawn(hit[i].sc, hit[i].mat, &c[i].sp, 0);
        c[i].f = 1.0 / n;
        c[i].shadow = c[i].sp.direct ? lights_seen(lights, nl, p, nn, centre) : 0;
        sum += c[i].shadow;
    }
    rc_free(lights);
    *out = c;
    *nout = n;
    *shadow = sum / n;
    return 0;
}

int est_light_points(const OctTree *t, EstLight **out, int *nout, RcErr *err)
{
    *out = NULL;
    *nout = 0;
    if (t->scene == NULL)
        return 0;
    if (find_lights(t->scene, out, nout) < 0)
        return rc_fail(err, NULL, 0, "memory limit reached");
    return 0;
}

int est_ray_model(OctTree *t, const EstResult *r, const EstRender *p, const EstProbe *probe,
                  EstRayPred *out, RcErr *err)
{
    Mix mx = { 0 };
    Model *M;
    double sub[EST_NKINDS], prim, sh0 = 0, sh1 = 0;
    int k, rc = 0;
    memset(out, 0, sizeof *out);
    if (t->scene == NULL)
        return rc_fail(err, NULL, 0, "the ray-count model needs the scene's objects");
    M = rc_calloc(1, sizeof *M);
    if (M == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    M->p = *p;
    if (M->p.lr <= 0 || M->p.lr > MAXLR)
        M->p.lr = MAXLR;
    if (M->p.ad < 1)
        M->p.ad = 1;
    /* The area-weighted classes: the report's fractions, and the model
    ** itself when there is no probe. */
    if (collect(t, &mx, 1.0, RAD_VOID, NULL, 0, err) < 0 ||
        build_classes(t, &mx, M, out, err) < 0) {
        rc = -1;
        goto done;
    }
    M->cls1 = M->cls2 = M->cls;
    M->ncls1 = M->ncls2 = M->ncls;
    /* The paper's miss term: a ray crossing N = 2^D̄ cells of blocking p̄
    ** misses everything with probability (1 − p̄)^N. */
    M->h = 1.0 - pow(1.0 - r->p8, r->ct.n);
    out->phit_primary = M->h;
    M->h2 = M->h;
    if (probe && probe->nprimary > 0) {
        Class *c0, *c1, *c2;
        int n0, n1, n2;
        double sh2;
        out->phit_primary = (double)probe->nprimary_hit / probe->nprimary;
        if (probe->nsecondary > 0)
            M->h = (double)probe->nsecondary_hit / probe->nsecondary;
        M->h2 = probe->nspecular > 0 ? (double)probe->nspecular_hit / probe->nspecular : M->h;
        if (probe_classes(t, probe->primary, probe->nprimary_hit, &c0, &n0, &sh0, err) < 0 ||
            probe_classes(t, probe->secondary, probe->nsecondary_hit, &c1, &n1, &sh1, err) < 0 ||
            probe_classes(t, probe->specular, probe->nspecular_hit, &c2, &n2, &sh2, err) < 0) {
            rc = -1;
            goto done;
        }
        if (n0 > 0) {
            rc_free(M->cls);
            M->cls = c0;
            M->ncls = n0;
            out->shadow_per_hit = sh0;
        }
        if (n1 > 0) {
            M->cls1 = c1;
            M->ncls1 = n1;
        } else {
            M->cls1 = M->cls;
            M->ncls1 = M->ncls;
        }
        if (n2 > 0) {
            M->cls2 = c2;
            M->ncls2 = n2;
        } else {
            M->cls2 = M->cls1;
            M->ncls2 = M->ncls1;
            M->h2 = M->h;
        }
        out->probed = 1;
    }
    out->phit = M->h;
    prim = (double)p->xres * p->yres;
    descend(M, 0, 0, 0, 1.0, sub);
    out->rays[EST_K_PRIMARY] = prim;
    for (k = 1; k < EST_NKINDS; k++)
        out->rays[k] = prim * out->phit_primary * sub[k];
    for (k = 0; k < EST_NKINDS; k++)
        out->total += out->rays[k];
done:
    rc_free(mx.s);
    if (M->cls2 != M->cls1 && M->cls2 != M->cls)
        rc_free(M->cls2);
    if (M->cls1 != M->cls)
        rc_free(M->cls1);
    rc_free(M->cls);
    rc_free(M);
    return rc;
}
