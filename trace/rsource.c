/*
** rsource.c — the source list as rpict's marksources() makes it (spec
** rpict.md §4.1): one record per surface whose material emits, in object
** order, with Radiance's sampling geometry (centre, half-size vectors U V W,
** area or solid angle, radius); then the shadow caches (rsrcobst.c) and
** the virtual sources (rsrcvirt.c).
*/
#include <math.h>
#include <string.h>
#include "trace/rsrcint.h"

static float fl(double x) { return (float)x; }   /* Radiance's float fields */

int rs_new_source(TrcRSources *L, RcErr *err)
{
    if (L->n >= RS_MAXSOURCES)
        return rc_fail(err, NULL, 0, "too many light sources (limit is %d)", RS_MAXSOURCES);
    if (L->n == L->cap) {
        int cap = L->cap ? 2 * L->cap : 32;
        TrcRSource *s = rc_alloc(sizeof *s * cap);
        RsSpot *sp = rc_alloc(sizeof *sp * cap);
        RsCache *c = rc_alloc(sizeof *c * cap);
        if (!s || !sp || !c) {
            rc_free(s), rc_free(sp), rc_free(c);
            return rc_fail(err, NULL, 0, "memory limit reached (light sources)");
        }
        if (L->n) {
            memcpy(s, L->src, sizeof *s * L->n);
            memcpy(sp, L->spot, sizeof *sp * L->n);
            memcpy(c, L->cache, sizeof *c * L->n);
        }
        rc_free(L->src), rc_free(L->spot), rc_free(L->cache);
        L->src = s, L->spot = sp, L->cache = c, L->cap = cap;
    }
    int i = L->n++;
    memset(&L->src[i], 0, sizeof L->src[i]);
    memset(&L->spot[i], 0, sizeof L->spot[i]);
    memset(&L->cache[i], 0, sizeof L->cache[i]);
    L->src[i].parent = -1;
    L->src[i].relay = -1;
    return i;
}

void rs_perpendicular(TrcRSources *L, double out[3], const double v[3])
{
    static const int orders[6][3] = { {0,1,2}, {0,2,1}, {1,0,2}, {1,2,0}, {2,0,1}, {2,1,0} };
    double v1[3] = { 0, 0, 0 };
    const int *ord = orders[0];
    if (L->urand) {
        for (int k = 0; k < 3; k++)
            v1[k] = 0.5 - trc_rng_uniform(&L->rng);
        ord = orders[(int)(trc_rng_uniform(&L->rng) * 6) % 6];
    }
    int i;
    for (i = 3; i--; )              /* the last axis on which v is small */
        if (-0.6 < v[ord[i]] && v[ord[i]] < 0.6)
            break;
    v1[ord[i < 0 ? 0 : i]] = 1.0;   /* a unit v always has one */
    out[0] = v1[1] * v[2] - v1[2] * v[1];
    out[1] = v1[2] * v[0] - v1[0] * v[2];
    out[2] = v1[0] * v[1] - v1[1] * v[0];
    rc_normalize(out);
}

static void cross(double o[3], const double a[3], const double b[3])
{
    double t[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0] };
    memcpy(o, t, sizeof t);
}

static double dist2(const double a[3], const double b[3])
{
    double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
}

/* Squared distance from p to the line through a and b. */
static double dist2line(const double p[3], const double a[3], const double b[3])
{
    double d = dist2(a, b), d1 = dist2(a, p), d2 = d + d1 - dist2(b, p);
    return d1 - 0.25 * d2 * d2 / d;
}

/* Radiance's setflatss: U a perpendicular of the normal, both of half the
** side of the square of the same area. */
static void set_flat_square(TrcRSources *L, TrcRSource *s)
{
    rs_perpendicular(L, s->ss[0], s->ss[2]);
    double mult = 0.5 * sqrt(s->ss2);
    for (int i = 0; i < 3; i++)
        s->ss[0][i] *= mult;
    cross(s->ss[1], s->ss[2], s->ss[0]);
}

static int set_face(TrcRSources *L, TrcRSource *s, const RadObj *ob, const RadFace *f,
                    RcErr *err)
{
    if (f->area == 0.0)
        return rc_fail(err, ob->file, ob->line, "light source '%s' has zero area", ob->id);
    for (int j = 0; j < 3; j++) {
        s->loc[j] = 0.0;
        for (int i = 0; i < f->nv; i++)
            s->loc[j] += f->v[3 * i + j];
        s->loc[j] /= (double)f->nv;
    }
    if (!rad_inside_face(f, s->loc))
        return rc_fail(err, ob->file, ob->line,
                       "light source '%s': its centre is outside it (rpict: cannot hit source center)",
                       ob->id);
    s->shape = TRC_RS_FLAT;
    memcpy(s->ss[2], f->norm, sizeof s->ss[2]);
    s->ss2 = fl(f->area);
    double r2 = 0.0;
    for (int i = 0; i < f->nv; i++) {
        double d = dist2(f->v + 3 * i, s->loc);
        if (d > r2)
            r2 = fl(d);
    }
    s->srad = fl(sqrt(r2));
    const double *v = f->v;
    if (f->nv == 4) {                       /* any quad: as if a parallelogram */
        for (int j = 0; j < 3; j++) {
            s->ss[0][j] = 0.5 * (v[3 + j] - v[j]);
            s->ss[1][j] = 0.5 * (v[9 + j] - v[j]);
        }
    } else if (f->nv == 3) {                /* U along the edge nearest the centre */
        int near0 = 2;
        double dmin = dist2line(s->loc, v + 6, v);
        for (int i = 0; i < 2; i++) {
            double d2 = dist2line(s->loc, v + 3 * i, v + 3 * (i + 1));
            if (d2 < dmin)
                near0 = i, dmin = d2;
        }
        int i = (near0 + 1) % 3;
        for (int j = 0; j < 3; j++)
            s->ss[0][j] = v[3 * i + j] - v[3 * near0 + j];
        rc_normalize(s->ss[0]);
        dmin = sqrt(dmin);
        for (int j = 0; j < 3; j++)
            s->ss[0][j] *= dmin;
        cross(s->ss[1], f->norm, s->ss[0]);
    } else {
        set_flat_square(L, s);
    }
    return 0;
}

static int set_ring(TrcRSources *L, TrcRSource *s, const RadObj *ob, const RadCone *c,
                    RcErr *err)
{
    if (c->r1 <= RC_FTINY)
        return rc_fail(err, ob->file, ob->line, "light source '%s': illegal source radius", ob->id);
    if (c->r0 > 0.0)
        return rc_fail(err, ob->file, ob->line,
                       "light source '%s' is a ring with a hole (rpict: cannot hit source center)",
                       ob->id);
    memcpy(s->loc, c->p0, sizeof s->loc);
    s->shape = TRC_RS_FLAT;
    s->flags |= TRC_RSF_CIRC;
    memcpy(s->ss[2], c->ad, sizeof s->ss[2]);
    s->srad = fl(c->r1);
    s->ss2 = fl(RS_PI * s->srad * s->srad);
    set_flat_square(L, s);
    return 0;
}

static int set_sphere(TrcRSource *s, const RadObj *ob, RcErr *err)
{
    if (ob->nfargs != 4)
        return rc_fail(err, ob->file, ob->line, "light source '%s': bad # arguments", ob->id);
    if (ob->fargs[3] <= RC_FTINY)
        return rc_fail(err, ob->file, ob->line, "light source '%s': illegal source radius", ob->id);
    s->shape = TRC_RS_SPHERE;
    s->flags |= TRC_RSF_CIRC;
    memcpy(s->loc, ob->fargs, sizeof s->loc);
    s->srad = fl(ob->fargs[3]);
    s->ss2 = fl(RS_PI * s->srad * s->srad);
    for (int i = 0; i < 3; i++)
        s->ss[i][i] = 0.7236 * ob->fargs[3];    /* the box whose samples fill the disk */
    return 0;
}

static int set_cylinder(TrcRSources *L, TrcRSource *s, const RadObj *ob, const RadCone *c,
                        RcErr *err)
{
    if (c->r0 <= RC_FTINY)
        return rc_fail(err, ob->file, ob->line, "light source '%s': illegal source radius", ob->id);
    s->shape = TRC_RS_CYLINDER;
    for (int i = 0; i < 3; i++)
        s->loc[i] = 0.5 * (c->p1[i] + c->p0[i]);
    s->srad = fl(0.5 * c->al);
    s->ss2 = fl(2.0 * c->r0 * c->al);
    for (int i = 0; i < 3; i++)
        s->ss[0][i] = 0.5 * c->al * c->ad[i];
    rs_perpendicular(L, s->ss[2], c->ad);
    for (int i = 0; i < 3; i++)
        s->ss[2][i] *= 0.8559 * c->r0;
    cross(s->ss[1], s->ss[2], c->ad);
    return 0;
}

static int set_distant(TrcRSources *L, TrcRSource *s, const RadObj *ob, RcErr *err)
{
    if (ob->nfargs != 4)
        return rc_fail(err, ob->file, ob->line, "source '%s': bad arguments", ob->id);
    s->shape = TRC_RS_DISTANT;
    s->flags |= TRC_RSF_CIRC;
    memcpy(s->loc, ob->fargs, sizeof s->loc);
    if (rc_normalize(s->loc) == 0.0)
        return rc_fail(err, ob->file, ob->line, "source '%s': zero direction", ob->id);
    double theta = RS_PI / 180.0 / 2.0 * ob->fargs[3];
    if (theta <= RC_FTINY)
        return rc_fail(err, ob->file, ob->line, "source '%s': zero size", ob->id);
    s->ss2 = fl(2.0 * RS_PI * (1.0 - cos(theta)));
    s->srad = fl(sqrt(s->ss2 / RS_PI));
    memcpy(s->ss[2], s->loc, sizeof s->ss[2]);
    set_flat_square(L, s);
    memset(s->ss[2], 0, sizeof s->ss[2]);
    return 0;
}

/* Radiance's makespot and checkspot. */
static int set_spot(TrcRSources *L, int i, const RadObj *m, RcErr *err)
{
    RsSpot *sp = &L->spot[i];
    TrcRSource *s = &L->src[i];
    if (m->fargs[3] <= RC_FTINY)
        return rc_fail(err, m->file, m->line, "spotlight '%s': zero angle", m->id);
    sp->siz = fl(2.0 * RS_PI * (1.0 - cos(RS_PI / 180.0 / 2.0 * m->fargs[3])));
    memcpy(sp->aim, m->fargs + 4, sizeof sp->aim);
    if ((sp->flen = fl(rc_normalize(sp->aim))) == 0.0)
        return rc_fail(err, m->file, m->line, "spotlight '%s': zero focus vector", m->id);
    s->flags |= TRC_RSF_SPOT;
    if (s->shape == TRC_RS_FLAT) {              /* aimed behind its own face? */
        double d = rc_dot(sp->aim, s->ss[2]);
        double d1 = 1.0 - sp->siz / (2.0 * RS_PI);
        if (!(d > RC_FTINY) && !(1.0 - RC_FTINY - d * d < d1 * d1))
            s->flags |= TRC_RSF_SKIP;
    }
    return 0;
}

/* Antimatter: its listed modifiers may be clipped, so they never record
** as blockers (Radiance's markclip). */
static void mark_clip(TrcRSources *L, const RadScene *sc, int32_t m)
{
    const RadObj *am = &sc->obj[m];
    for (int k = 0; k < am->nsargs; k++) {
        if (!strcmp(am->sargs[k], "void"))
            continue;
        int32_t mod = rad_lookup_before(sc, am->sargs[k], m);
        if (mod >= 0 && mod < L->nroot)
            L->clipmod[mod] = 1;
    }
}

/* The shape part of a source from object ob. */
static int set_shape(TrcRSources *L, TrcRSource *s, const RadScene *sc, int32_t i,
                     RcErr *err)
{
    const RadObj *ob = &sc->obj[i];
    switch (ob->type) {
    case RAD_POLYGON: {
        const RadFace *f = rad_face(sc, i);
        return f ? set_face(L, s, ob, f, err) : 1;
    }
    case RAD_RING: {
        const RadCone *c = rad_cone(sc, i);
        return c ? set_ring(L, s, ob, c, err) : 1;
    }
    case RAD_CYLINDER: {
        const RadCone *c = rad_cone(sc, i);
        return c ? set_cylinder(L, s, ob, c, err) : 1;
    }
    case RAD_SPHERE:
        return set_sphere(s, ob, err);
    case RAD_SOURCE:
        return set_distant(L, s, ob, err);
    default:
        return rc_fail(err, ob->file, ob->line,
                       "'%s': a %s cannot be a light source (rpict: illegal material)",
                       ob->id, rad_type_name(ob->type));
    }
}

/* Make the source of root object i if it is one (rpict's rules, §4.1). */
static int add_real(TrcRSources *L, const RadScene *sc, int32_t i, RcErr *err)
{
    const RadObj *ob = &sc->obj[i];
    if (!(rad_type_class(ob->type) & RAD_C_SURFACE) || ob->mod == RAD_VOID)
        return 0;
    int32_t m = rad_material(sc, i);
    if (m == RAD_VOID)
        return 0;
    const RadObj *mo = &sc->obj[m];
    if (mo->type == RAD_ANTIMATTER) {
        mark_clip(L, sc, m);
        return 0;
    }
    if (!rad_is_emitter_type(mo->type))
        return 0;
    int want = mo->type == RAD_GLOW ? 4 : mo->type == RAD_SPOTLIGHT ? 7 : 3;
    if (mo->nfargs != want)
        return rc_fail(err, mo->file, mo->line, "'%s': bad # arguments", mo->id);
    if (mo->fargs[0] <= RC_FTINY && mo->fargs[1] <= RC_FTINY && mo->fargs[2] <= RC_FTINY)
        return 0;                               /* black: not worth a source */
    if (mo->type == RAD_GLOW && ob->type != RAD_SOURCE && mo->fargs[3] <= RC_FTINY)
        return 0;                               /* glow for indirect light only */
    int k = rs_new_source(L, err);
    if (k < 0)
        return -1;
    TrcRSource *s = &L->src[k];
    s->obj = i;
    s->mat = m;
    s->mtype = mo->type;
    for (int j = 0; j < 3; j++)
        s->col[j] = mo->fargs[j];
    int r = set_shape(L, s, sc, i, err);
    if (r != 0) {
        L->n--;                                 /* 1: not prepared, not in the tree */
        return r < 0 ? -1 : 0;
    }
    if (mo->type == RAD_GLOW) {
        s->flags |= TRC_RSF_PROX;
        s->prox = fl(mo->fargs[3]);
        if (s->shape == TRC_RS_DISTANT)
            s->flags |= TRC_RSF_SKIP;           /* sky glows: never sampled */
    } else if (mo->type == RAD_SPOTLIGHT && set_spot(L, k, mo, err) < 0) {
        return -1;
    }
    L->srcof[i] = k;
    L->nactive += !(s->flags & TRC_RSF_SKIP);
    return 0;
}

TrcRSources *trc_rsrc_make(const TrcScene *ts, const TrcROpts *o, RcErr *err)
{
    TrcRSources *L = rc_alloc(sizeof *L);
    if (!L) {
        rc_fail(err, NULL, 0, "memory limit reached (light sources)");
        return NULL;
    }
    memset(L, 0, sizeof *L);
    L->ts = ts;
    L->root = trc_scene_root(ts);
    const RadScene *sc = trc_oct_scene(L->root);
    L->nroot = sc->nobj;
    L->ds = o->ds;
    L->dj = o->dj;
    L->urand = o->urand;
    trc_rng_seed(&L->rng, o->seed, 0x72737263ULL);
    L->srcof = rc_alloc(sizeof *L->srcof * (size_t)(L->nroot + 1));
    L->clipmod = rc_alloc((size_t)L->nroot + 1);
    if (!L->srcof || !L->clipmod) {
        rc_fail(err, NULL, 0, "memory limit reached (light sources)");
        goto fail;
    }
    memset(L->clipmod, 0, (size_t)L->nroot + 1);
    for (int32_t i = 0; i < L->nroot; i++)
        L->srcof[i] = -1;
    for (int32_t i = 0; i < L->nroot; i++)
        if (add_real(L, sc, i, err) < 0)
            goto fail;
    return L;
fail:
    trc_rsrc_free(L);
    return NULL;
}

int trc_rsrc_start(TrcRSources *L, const TrcROpts *o, TrcCounts *startup,
                   TrcRShadowFn fn, void *ctx, RcErr *err)
{
    if (L->started)
        return rc_fail(err, NULL, 0, "light sources started twice");
    L->started = 1;
    if (L->nactive == 0)
        return 0;                   /* rpict: no direct calculation at all */
    TrcKindCount none = { 0 };
    if (rs_cache_init(L, startup ? &startup->k[TRC_K_PRIMARY] : &none, err) < 0)
        return -1;
    if (o->dr > 0 && rs_virtuals(L, o, fn, ctx, err) < 0)
        return -1;
    return 0;
}

TrcRSources *trc_rsrc_new(const TrcScene *ts, const TrcROpts *o, TrcCounts *startup,
                          TrcRShadowFn fn, void *ctx, RcErr *err)
{
    TrcRSources *L = trc_rsrc_make(ts, o, err);
    if (L && trc_rsrc_start(L, o, startup, fn, ctx, err) < 0) {
        trc_rsrc_free(L);
        return NULL;
    }
    return L;
}

void trc_rsrc_free(TrcRSources *L)
{
    if (!L)
        return;
    rs_cache_free(L);
    rc_free(L->src);
    rc_free(L->spot);
    rc_free(L->cache);
    rc_free(L->srcof);
    rc_free(L->clipmod);
    rc_free(L);
}

int trc_rsrc_count(const TrcRSources *L) { return L ? L->n : 0; }

const TrcRSource *trc_rsrc_get(const TrcRSources *L, int i)
{
    return L && i >= 0 && i < L->n ? &L->src[i] : NULL;
}

int trc_rsrc_of_object(const TrcRSources *L, int32_t obj)
{
    return L && obj >= 0 && obj < L->nroot ? L->srcof[obj] : -1;
}

int32_t rs_object(const TrcRSource *s)
{
    return (s->flags & TRC_RSF_VIRTUAL) ? s->relay : s->obj;
}

/* Radiance's isopaque(), on the material of root object obj. */
int rs_opaque(const TrcRSources *L, int32_t obj)
{
    const RadScene *sc = trc_oct_scene(L->root);
    int32_t m = rad_material(sc, obj);
    if (m == RAD_VOID)
        return 0;
    const RadObj *mo = &sc->obj[m];
    switch (mo->type) {
    case RAD_LIGHT: case RAD_SPOTLIGHT: case RAD_GLOW:
    case RAD_PLASTIC: case RAD_METAL: case RAD_PLASTIC2: case RAD_METAL2:
    case RAD_ASHIK2: case RAD_PLASFUNC: case RAD_METFUNC: case RAD_PLASDATA:
    case RAD_METDATA:
        return 1;
    case RAD_WGMDFUNC:
        return mo->nsargs > 5 && !strcmp(mo->sargs[5], "0");
    case RAD_BRTDFUNC:
        return mo->nsargs > 5 && !strcmp(mo->sargs[3], "0") &&
               !strcmp(mo->sargs[4], "0") && !strcmp(mo->sargs[5], "0");
    default:
        return 0;
    }
}

int trc_rsrc_samples(const TrcRSources *L, int si, const double p[3], double rweight,
                     TrcRng *rng, TrcRSample *out, int max)
{
    RsPart part[RS_MAXSPART];
    if (!L || si < 0 || si >= L->n)
        return 0;
    int np = rs_partition(L, si, p, rweight, part), n = 0;
    for (int k = 0; k < np && n < max; k++)
        n += rs_sample(L, si, &part[k], np, p, rng, &out[n]);
    return n;
}
