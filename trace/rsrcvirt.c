/*
** rsrcvirt.c — virtual sources (spec rpict.md §4.4): the images of the
** sources in plane mirrors, made at start-up for -dr levels of relays, each
** a spotlight through the relay's bounding disk, pretested at -dp with
** shadow rays (through the ray policy's TrcRShadowFn) to learn whether it
** is never, always or sometimes visible.
**
** prism1 and prism2 relays compute their projections with .cal functions,
** which raycost does not evaluate: they are counted (nprism) and left out.
*/
#include <math.h>
#include <string.h>
#include "trace/rsrcint.h"

#define MINSAMPLES 16           /* pretest rays at the least */
#define STESTMAX   32           /* tries per pretest point on the relay */

typedef double Mat4[4][4];

typedef struct Virt {
    TrcRSources *L;
    const TrcROpts *o;
    TrcRShadowFn fn;
    void *ctx;
    int32_t *relay;             /* relay objects, in object order */
    int nrelay;
    RcErr *err;
} Virt;

static const RadScene *scene(const TrcRSources *L) { return trc_oct_scene(L->root); }

const RadObj *rs_relay_material(const TrcRSources *L, int32_t obj)
{
    const RadScene *sc = scene(L);
    const RadObj *o = &sc->obj[obj];
    int32_t m = rad_material(sc, obj);
    if (m == RAD_VOID)
        return o->mod >= 0 ? &sc->obj[o->mod] : NULL;
    const RadObj *mo = &sc->obj[m];
    if (mo->type != RAD_ILLUM || mo->nsargs < 1 || !strcmp(mo->sargs[0], "void"))
        return mo;
    int32_t alt = rad_lookup_before(sc, mo->sargs[0], m);
    return alt == RAD_VOID ? mo : &sc->obj[alt];
}

/* ---- the relay's plane and disk (Radiance's getplaneq, getmaxdisk) ----- */

static double plane_of(const TrcRSources *L, int32_t obj, double nv[3])
{
    const RadScene *sc = scene(L);
    if (sc->obj[obj].type == RAD_POLYGON) {
        const RadFace *f = rad_face(sc, obj);
        memcpy(nv, f->norm, 3 * sizeof *nv);
        return f->offset;
    }
    const RadCone *c = rad_cone(sc, obj);
    memcpy(nv, c->ad, 3 * sizeof *nv);
    return rc_dot(nv, c->p0);
}

static double disk_of(const TrcRSources *L, int32_t obj, double oc[3])
{
    const RadScene *sc = scene(L);
    if (sc->obj[obj].type == RAD_RING) {
        const RadCone *c = rad_cone(sc, obj);
        memcpy(oc, c->p0, 3 * sizeof *oc);
        return c->r1 * c->r1;
    }
    const RadFace *f = rad_face(sc, obj);
    if (f->area == 0.0)
        return 0.0;
    for (int i = 0; i < 3; i++) {
        oc[i] = 0.0;
        for (int j = 0; j < f->nv; j++)
            oc[i] += f->v[3 * j + i];
        oc[i] /= (double)f->nv;
    }
    double d = rc_dot(oc, f->norm), r2 = 0.0;
    for (int i = 0; i < 3; i++)
        oc[i] += (f->offset - d) * f->norm[i];
    for (int j = 0; j < f->nv; j++) {
        double e0 = f->v[3 * j] - oc[0], e1 = f->v[3 * j + 1] - oc[1], e2 = f->v[3 * j + 2] - oc[2];
        double dd = e0 * e0 + e1 * e1 + e2 * e2;
        if (dd > r2)
            r2 = dd;
    }
    return r2;
}

/* The relay's disk as seen by source sn (Radiance's getdisk): 0 when an
** image of sn cannot relay through it. */
static double visible_disk(const TrcRSources *L, int32_t op, int sn, double oc[3])
{
    const TrcRSource *s = &L->src[sn];
    double rad2 = disk_of(L, op, oc);
    if (!(s->flags & TRC_RSF_VIRTUAL))
        return rad2;
    double rn[3], nrm[3];
    double roffs = plane_of(L, s->relay, rn);
    double rd = rc_dot(rn, s->loc);
    if (s->shape != TRC_RS_DISTANT)
        rd -= roffs;
    double d = rc_dot(rn, oc) - roffs;
    if ((d > 0.0) ^ (rd > 0.0))
        return rad2;
    if (d * d >= rad2)
        return 0.0;
    plane_of(L, op, nrm);
    double rdoto = rc_dot(rn, nrm);
    if (d * d >= rad2 * (1.0 - rdoto * rdoto))
        return 0.0;
    return rad2;
}

/* ---- spot geometry (Radiance's srcsupp.c) ------------------------------- */

static void mult_v3(double o[3], const double v[3], Mat4 m)
{
    double t[3];
    for (int j = 0; j < 3; j++)
        t[j] = v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j];
    memcpy(o, t, sizeof t);
}

static void mult_p3(double o[3], const double p[3], Mat4 m)
{
    mult_v3(o, p, m);
    for (int j = 0; j < 3; j++)
        o[j] += m[3][j];
}

static double intercircle(double cc[3], const double c1[3], const double c2[3],
                          double r1s, double r2s)
{
    double disp[3];
    for (int i = 0; i < 3; i++)
        disp[i] = c2[i] - c1[i];
    double d2 = rc_dot(disp, disp);
    if (r1s < r2s) {
        if (r2s >= r1s + d2) {
            memcpy(cc, c1, 3 * sizeof *cc);
            return r1s;
        }
    } else if (r1s >= r2s + d2) {
        memcpy(cc, c2, 3 * sizeof *cc);
        return r2s;
    }
    double a2 = 0.25 * (2.0 * (r1s + r2s) - d2 - (r2s - r1s) * (r2s - r1s) / d2);
    if (a2 <= 0.0)
        return 0.0;
    double l = sqrt((r1s - a2) / d2);
    for (int i = 0; i < 3; i++)
        cc[i] = c1[i] + l * disp[i];
    return a2;
}

static int commonspot(RsSpot *s1, const RsSpot *s2)
{
    double cent[3];
    double cos1 = 1.0 - s1->siz / (2.0 * RS_PI), cos2 = 1.0 - s2->siz / (2.0 * RS_PI);
    if (s2->siz >= 2.0 * RS_PI - RC_FTINY)
        return rc_dot(s1->aim, s2->aim) >=
               cos1 * cos2 - sqrt((1.0 - cos1 * cos1) * (1.0 - cos2 * cos2));
    double rad2 = intercircle(cent, s1->aim, s2->aim, 1.0 / (cos1 * cos1) - 1.0,
                              1.0 / (cos2 * cos2) - 1.0);
    if (rad2 <= RC_FTINY || rc_normalize(cent) == 0.0)
        return 0;
    memcpy(s1->aim, cent, sizeof cent);
    s1->siz = (float)(2.0 * RS_PI * (1.0 - 1.0 / sqrt(1.0 + rad2)));
    return 1;
}

static int commonbeam(RsSpot *s1, const RsSpot *s2, const double dir[3])
{
    double cent[3], c1[3], c2[3];
    double d = rc_dot(s1->aim, dir);
    for (int i = 0; i < 3; i++)
        c1[i] = s1->aim[i] - d * dir[i];
    d = rc_dot(s2->aim, dir);
    for (int i = 0; i < 3; i++)
        c2[i] = s2->aim[i] - d * dir[i];
    double rad2 = intercircle(cent, c1, c2, s1->siz / RS_PI, s2->siz / RS_PI);
    if (rad2 <= RC_FTINY)
        return 0;
    memcpy(s1->aim, cent, sizeof cent);
    s1->siz = (float)(RS_PI * rad2);
    return 1;
}

static int checkspot(const RsSpot *sp, const double nrm[3])
{
    double d = rc_dot(sp->aim, nrm);
    if (d > RC_FTINY)
        return 1;
    double d1 = 1.0 - sp->siz / (2.0 * RS_PI);
    return 1.0 - RC_FTINY - d * d < d1 * d1;
}

static double spotdisk(const TrcRSources *L, double oc[3], int32_t op, const RsSpot *sp,
                       const double pos[3])
{
    double on[3];
    double offs = plane_of(L, op, on), d = -rc_dot(on, sp->aim);
    if (d >= -RC_FTINY && d <= RC_FTINY)
        return 0.0;
    double dist = (rc_dot(pos, on) - offs) / d;
    if (dist < 0.0)
        return 0.0;
    for (int i = 0; i < 3; i++)
        oc[i] = pos[i] + dist * sp->aim[i];
    return sp->siz * dist * dist / RS_PI / (d * d);
}

static double beamdisk(const TrcRSources *L, double oc[3], int32_t op, const RsSpot *sp,
                       const double dir[3])
{
    double on[3];
    double offs = plane_of(L, op, on), d = -rc_dot(on, dir);
    if (d >= -RC_FTINY && d <= RC_FTINY)
        return 0.0;
    double dist = (rc_dot(sp->aim, on) - offs) / d;
    for (int i = 0; i < 3; i++)
        oc[i] = sp->aim[i] + dist * dir[i];
    return sp->siz / RS_PI / (d * d);
}

/* ---- the mirror projection (Radiance's mir_proj) ------------------------ */

static int mirror_projection(const TrcRSources *L, int32_t op, int sn, Mat4 pm)
{
    const TrcRSource *s = &L->src[sn];
    double nv[3], sc[3], corr = 1.0;
    double od = plane_of(L, op, nv), offs = s->shape == TRC_RS_DISTANT ? 0.0 : od;
    if (s->flags & TRC_RSF_CIRC)
        corr = (s->shape == TRC_RS_FLAT || s->shape == TRC_RS_DISTANT) ? 1.12837917
                                                                       : 1.0 / 0.7236;
    memcpy(sc, s->loc, sizeof sc);
    for (int i = s->shape == TRC_RS_FLAT ? 1 : 2; i >= 0; i--) {
        double f = rc_dot(nv, s->ss[i]) > offs ? corr : -corr;   /* its extreme point */
        for (int j = 0; j < 3; j++)
            sc[j] += f * s->ss[i][j];
    }
    if (rc_dot(sc, nv) <= offs + RC_FTINY)
        return 0;                               /* behind the mirror */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            pm[i][j] = i == j;
    for (int j = 0; j < 3; j++) {
        for (int i = 0; i < 3; i++)
            pm[i][j] -= 2.0 * nv[i] * nv[j];
        pm[3][j] = 2.0 * od * nv[j];
    }
    return 1;
}

static int is_identity(Mat4 m)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            if (fabs(m[i][j] - (i == j)) > RC_FTINY)
                return 0;
    return 1;
}

/* ---- the pretest (Radiance's vstestvis) --------------------------------- */

static double cmean(const double c[3]) { return (c[0] + c[1] + c[2]) / 3.0; }

/* Pretest rays for a relay disk (oc, or2) and target source sn. */
static int pretest_count(const Virt *V, const double oc[3], double or2, int sn)
{
    const TrcRSource *s = &V->L->src[sn];
    double D = V->o->dp, n;
    if (s->shape == TRC_RS_DISTANT) {
        double cs = V->L->root->walk.size;
        n = 32.0 * or2 / (cs * cs) * D + 0.5;
    } else {
        double off[3];
        for (int i = 0; i < 3; i++)
            off[i] = s->loc[i] - oc[i];
        double d = rc_dot(off, off);
        n = d <= RC_FTINY ? 2.0 * RS_PI * D + 0.5
                          : 2.0 * RS_PI * (1.0 - sqrt(1.0 / (1.0 + or2 / d))) * D + 0.5;
    }
    int k = n >= 1e9 ? 1000000000 : (int)n;
    return k < MINSAMPLES ? MINSAMPLES : k;
}

/* The next sample of source sn from a point p on the relay: the next of
** the partitions made at an earlier point, else new partitions from p
** (Radiance's srcray with a kept source index). */
typedef struct PState { RsPart part[RS_MAXSPART]; int np, sp; } PState;

static int next_sample(TrcRSources *L, int sn, PState *ps, const double p[3],
                       TrcRSample *smp)
{
    while (ps->np > 0 && ps->sp < ps->np - 1)
        if (rs_sample(L, sn, &ps->part[++ps->sp], ps->np, p, &L->rng, smp))
            return 1;
    ps->np = rs_partition(L, sn, p, 1.0, ps->part);
    for (ps->sp = 0; ps->sp < ps->np; ps->sp++)
        if (rs_sample(L, sn, &ps->part[ps->sp], ps->np, p, &L->rng, smp))
            return 1;
    ps->np = 0;
    return 0;
}

/* A point of the relay: a random offset in the cube around the disk
** centre, projected along the normal; 0 when it misses the relay itself. */
static int relay_point(TrcRSources *L, int32_t op, const double oc[3], double rad,
                       const double on[3], TrcRay *r)
{
    double off[3], org[3], dir[3];
    TrcRng *g = &L->rng;
    for (int i = 0; i < 3; i++)
        off[i] = rad * (1.0 - 2.0 * trc_rng_uniform(g));
    double d = 1.0 - rc_dot(off, on);
    for (int i = 0; i < 3; i++) {
        org[i] = oc[i] + off[i] + d * on[i];
        dir[i] = -on[i];
    }
    trc_ray_init(r, org, dir);
    memcpy(r->dir, dir, sizeof dir);
    return rs_hit(L, op, r);
}

/* Returns the virtual source's flags after the pretest: TRC_RSF_SKIP set
** when no ray got through (the source is not made), FOLLOW cleared when
** all did. */
static int pretest(Virt *V, int flags, int32_t op, const double oc[3], double or2, int sn)
{
    TrcRSources *L = V->L;
    if (V->o->dp <= 0)
        return flags;
    double on[3];
    plane_of(L, op, on);
    int n = pretest_count(V, oc, or2, sn);
    long lim = (long)n * STESTMAX, ssn = 0;
    int nhit = 0, nok = 0;
    PState ps = { .np = 0, .sp = 0 };
    while (n-- > 0) {
        TrcRay r;
        do {
            if (ssn >= lim)
                return flags;                   /* too small a target */
            ssn++;
        } while (!relay_point(L, op, oc, sqrt(or2), on, &r));
        TrcRSample smp;
        double col[3], got[3] = { 0, 0, 0 };
        if (!next_sample(L, sn, &ps, r.rop, &smp))
            continue;
        if (!trc_rsrc_value(L, &smp, r.rop, col) || cmean(col) <= RC_FTINY)
            continue;
        nok++;
        if (V->fn && V->fn(V->ctx, sn, r.rop, smp.dir, got) && cmean(got) > RC_FTINY) {
            if (cmean(col) - cmean(got) > RC_FTINY)
                return flags;                   /* a partial transmitter on the way */
            nhit++;
        }
        if (nhit > 0 && nhit < nok)
            return flags;                       /* partly occluded: test while rendering */
    }
    if (nhit == 0)
        return flags | TRC_RSF_SKIP;
    return flags & ~TRC_RSF_FOLLOW;
}

/* ---- making a virtual source (Radiance's makevsrc) ---------------------- */

/* The relay disk narrowed to the one of squared radius d2 about v that
** the source's beam or spot leaves: 0 when nothing is left; else the
** narrower of it and (oc, r2) kept in (oc, r2). */
static int narrowed(double d2, const double v[3], double oc[3], double *r2)
{
    if (d2 <= RC_FTINY)
        return 0;
    if (d2 < *r2) {
        *r2 = d2;
        memcpy(oc, v, 3 * sizeof *v);
    }
    return 1;
}

/* The image of a distant source sn: its beam through the relay disk. */
static int distant_image(Virt *V, int sn, int32_t op, Mat4 pm, double oc[3], double *r2,
                         double nsloc[3], RsSpot *ours)
{
    TrcRSources *L = V->L;
    const TrcRSource *s = &L->src[sn];
    if (s->flags & TRC_RSF_PROX)
        return 0;
    mult_v3(nsloc, s->loc, pm);
    rc_normalize(nsloc);
    memcpy(ours->aim, oc, sizeof ours->aim);
    ours->siz = (float)(RS_PI * *r2);
    ours->flen = -1.0;
    if (s->flags & TRC_RSF_SPOT) {
        const RsSpot *sp = &L->spot[sn];
        RsSpot theirs;
        mult_p3(theirs.aim, sp->aim, pm);
        double d = sqrt((ours->aim[0] - theirs.aim[0]) * (ours->aim[0] - theirs.aim[0]) +
                        (ours->aim[1] - theirs.aim[1]) * (ours->aim[1] - theirs.aim[1]) +
                        (ours->aim[2] - theirs.aim[2]) * (ours->aim[2] - theirs.aim[2]));
        d = sqrt(sp->siz / RS_PI) + d * s->srad;
        theirs.siz = (float)(RS_PI * d * d);
        ours->flen = theirs.flen = sp->flen;
        d = ours->siz;
        if (!commonbeam(ours, &theirs, nsloc))
            return 0;
        if (ours->siz < d - RC_FTINY) {
            double v[3], d2 = beamdisk(L, v, op, ours, nsloc);
            if (!narrowed(d2, v, oc, r2))
                return 0;
        }
    }
    return 1;
}

/* The image of a local source sn: a spot from the image through the disk. */
static int local_image(Virt *V, int sn, int32_t op, Mat4 pm, double oc[3], double *r2,
                       double nsloc[3], double nsnorm[3], RsSpot *ours, int *flags)
{
    TrcRSources *L = V->L;
    const TrcRSource *s = &L->src[sn];
    mult_p3(nsloc, s->loc, pm);
    for (int i = 0; i < 3; i++)
        ours->aim[i] = oc[i] - nsloc[i];
    double d = rc_normalize(ours->aim);
    if (d == 0.0)
        return 0;
    if ((s->flags & TRC_RSF_PROX) && d > s->prox)
        return 0;
    ours->flen = 0.0;
    d = (sqrt(*r2) + s->srad) / d;
    if (d < 1.0 - RC_FTINY)
        ours->siz = (float)(2.0 * RS_PI * (1.0 - sqrt(1.0 - d * d)));
    else
        *flags &= ~TRC_RSF_SPOT;
    if (s->flags & TRC_RSF_SPOT) {
        RsSpot theirs = L->spot[sn];
        mult_v3(theirs.aim, L->spot[sn].aim, pm);
        rc_normalize(theirs.aim);
        if (*flags & TRC_RSF_SPOT) {
            ours->flen = theirs.flen;
            d = ours->siz;
            if (!commonspot(ours, &theirs))
                return 0;
        } else {
            *flags |= TRC_RSF_SPOT;
            *ours = theirs;
            d = 2.0 * ours->siz;
        }
        if (ours->siz < d - RC_FTINY) {
            double v[3], d2 = spotdisk(L, v, op, ours, nsloc);
            if (!narrowed(d2, v, oc, r2))
                return 0;
        }
    }
    if (s->shape == TRC_RS_FLAT) {
        mult_v3(nsnorm, s->ss[2], pm);
        rc_normalize(nsnorm);
        if ((*flags & TRC_RSF_SPOT) && !checkspot(ours, nsnorm))
            return 0;                           /* behind the flat source */
    }
    return 1;
}

/* Returns the new source's index, -1 if none was made, -2 on error. */
static int make_virtual(Virt *V, int32_t op, int sn, Mat4 pm)
{
    TrcRSources *L = V->L;
    if (is_identity(pm))
        return -1;
    int flags = L->src[sn].flags | TRC_RSF_VIRTUAL | TRC_RSF_SPOT | TRC_RSF_FOLLOW;
    double oc[3], nsloc[3], nsnorm[3] = { 0, 0, 0 };
    RsSpot ours = { { 0, 0, 0 }, 0, 0 };
    double r2 = visible_disk(L, op, sn, oc);
    if (r2 <= RC_FTINY)
        return -1;
    int ok = L->src[sn].shape == TRC_RS_DISTANT
                 ? distant_image(V, sn, op, pm, oc, &r2, nsloc, &ours)
                 : local_image(V, sn, op, pm, oc, &r2, nsloc, nsnorm, &ours, &flags);
    if (!ok)
        return -1;
    flags = pretest(V, flags, op, oc, r2, sn);
    if (flags & TRC_RSF_SKIP)
        return -1;                              /* never visible */
    int i = rs_new_source(L, V->err);
    if (i < 0)
        return -2;
    TrcRSource *s = &L->src[i], *p = &L->src[sn];
    *s = *p;
    s->flags = flags;
    memcpy(s->loc, nsloc, sizeof nsloc);
    mult_v3(s->ss[0], p->ss[0], pm);
    mult_v3(s->ss[1], p->ss[1], pm);
    if (s->shape == TRC_RS_FLAT)
        memcpy(s->ss[2], nsnorm, sizeof nsnorm);
    else
        mult_v3(s->ss[2], p->ss[2], pm);
    if (flags & TRC_RSF_SPOT)
        L->spot[i] = ours;
    s->parent = sn;
    s->relay = op;
    return i;
}

static int add_virtuals(Virt *V, int sn, int nr);

/* Images of source sn in relay op, and their images in turn. */
static int project(Virt *V, int32_t op, int sn, int nr)
{
    Mat4 pm;
    if (op == rs_object(&V->L->src[sn]))
        return 0;                               /* no image of itself */
    if (!mirror_projection(V->L, op, sn, pm))
        return 0;
    int ns = make_virtual(V, op, sn, pm);
    if (ns == -2)
        return -1;
    return ns >= 0 ? add_virtuals(V, ns, nr) : 0;
}

static int add_virtuals(Virt *V, int sn, int nr)
{
    if (nr <= 0 || (V->L->src[sn].flags & TRC_RSF_SKIP))
        return 0;
    for (int i = 0; i < V->nrelay; i++)
        if (project(V, V->relay[i], sn, nr - 1) < 0)
            return -1;
    return 0;
}

/* The relays: polygons and rings whose (alternate) material is a mirror. */
static int find_relays(Virt *V)
{
    TrcRSources *L = V->L;
    const RadScene *sc = scene(L);
    for (int32_t i = 0; i < L->nroot; i++) {
        const RadObj *o = &sc->obj[i];
        if (!(rad_type_class(o->type) & RAD_C_SURFACE) || o->mod == RAD_VOID)
            continue;
        const RadObj *m = rs_relay_material(L, i);
        if (!m || (m->type != RAD_MIRROR && m->type != RAD_PRISM1 && m->type != RAD_PRISM2))
            continue;
        if (o->type != RAD_POLYGON && o->type != RAD_RING)
            continue;                           /* rpict: secondary sources not supported */
        if (o->type == RAD_POLYGON ? !rad_face(sc, i) : !rad_cone(sc, i))
            continue;                           /* not in the tree */
        if (m->type != RAD_MIRROR) {
            L->nprism++;
            continue;
        }
        V->relay[V->nrelay++] = i;
    }
    return V->nrelay;
}

int rs_virtuals(TrcRSources *L, const TrcROpts *o, TrcRShadowFn fn, void *ctx, RcErr *err)
{
    Virt V = { L, o, fn, ctx, NULL, 0, err };
    if (!(V.relay = rc_alloc(sizeof *V.relay * (size_t)(L->nroot + 1))))
        return rc_fail(err, NULL, 0, "memory limit reached (virtual sources)");
    int levels = o->dr > RS_MAXLEVELS ? RS_MAXLEVELS : o->dr, rc = 0;
    if (find_relays(&V) > 0)
        for (int i = L->n; i-- > 0 && rc == 0; )
            rc = add_virtuals(&V, i, levels);
    rc_free(V.relay);
    return rc;
}
