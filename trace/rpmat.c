/*
** rpmat.c — what each Radiance material spawns when a ray hits it (spec
** rpict.md §7, §4.7, §5.1): plastic, metal and trans with their pure and
** rough specular rays, -st thresholds and -ss samples, the ambient of each
** side and the direct calculation; glass, dielectric, mirror (with its
** virtual-source relays), light-source materials, and what passes
** straight on.  Values follow Radiance's formulas closely enough for its
** value-driven choices (-pt, -dt, -as); patterns and textures are ignored.
*/
#include "trace/rpolicy.h"

#include <math.h>
#include <string.h>

#define PI          3.14159265358979323846
#define FRESTHRESH  0.017999
#define MAXTRIES    10          /* direction tries per rough-specular sample */

enum { SP_REFL = 1, SP_TRAN = 2, SP_PURE = 4, SP_FLAT = 8, SP_RBLT = 16, SP_TBLT = 32 };

static double fresne(double ci) { return exp(-5.85 * ci) - 0.00287989916; }

static double arg(const RadObj *m, int i) { return i < m->nfargs ? m->fargs[i] : 0.0; }

static void perpendicular(double u[3], const double n[3])
{
    double a[3] = { 0, 0, 0 };
    int k = fabs(n[0]) < 0.6 ? 0 : fabs(n[1]) < 0.6 ? 1 : 2;
    a[k] = 1;
    u[0] = a[1]*n[2] - a[2]*n[1];
    u[1] = a[2]*n[0] - a[0]*n[2];
    u[2] = a[0]*n[1] - a[1]*n[0];
    rc_normalize(u);
}

static void cross(double c[3], const double a[3], const double b[3])
{
    c[0] = a[1]*b[2] - a[2]*b[1];
    c[1] = a[2]*b[0] - a[0]*b[2];
    c[2] = a[0]*b[1] - a[1]*b[0];
}

/* A child ray c of r from its hit point along dir: traced, its value
** times its coefficient added to r->col.  0 if rayorigin refused it. */
static int spawn(TrcRP *rp, RpRay *r, RpRay *c, int type, const double coef[3],
                 const double dir[3], int rsrc)
{
    if (rp->price || !rp_origin(rp, c, type, r, coef))
        return 0;
    memcpy(c->w.dir, dir, sizeof c->w.dir);
    rc_normalize(c->w.dir);
    if (rsrc >= 0)
        c->rsrc = rsrc;
    rp_trace(rp, c);
    for (int i = 0; i < 3; i++)
        r->col[i] += c->col[i] * c->coef[i];
    return 1;
}

/* spawn, for a child that travels another medium than r's (cext). */
static int spawn_in(TrcRP *rp, RpRay *r, RpRay *c, int type, const double coef[3],
                    const double dir[3], const double cext[3])
{
    if (rp->price || !rp_origin(rp, c, type, r, coef))
        return 0;
    memcpy(c->cext, cext, sizeof c->cext);
    memcpy(c->w.dir, dir, sizeof c->w.dir);
    rc_normalize(c->w.dir);
    rp_trace(rp, c);
    for (int i = 0; i < 3; i++)
        r->col[i] += c->col[i] * c->coef[i];
    return 1;
}

/* r's mirror part is the reflected child c (traced): its value, and r's
** mirrored length, which continues along c when `along` (a flat mirror). */
static void mirrored(RpRay *r, const RpRay *c, int along)
{
    for (int i = 0; i < 3; i++)
        r->mcol[i] = c->col[i] * c->coef[i];
    r->rmt = r->w.rot + (along ? rp_distance(c) : 0.0);
}

/* Polygons and rings: Radiance's flat surfaces. */
static int hit_flat(const RpRay *r)
{
    const RadObj *o = trc_obj(r->w.ro);
    return o && (o->type == RAD_POLYGON || o->type == RAD_RING);
}

static void flip(RpRay *r)
{
    for (int i = 0; i < 3; i++)
        r->w.ron[i] = -r->w.ron[i];
    r->w.rod = -r->w.rod;
}

/* ---- plastic, metal, trans (Radiance's m_normal) ------------------------ */

typedef struct Norm {
    RpRay  *r;
    int     specfl;
    double  mcolor[3], scolor[3], pnorm[3], pdot, prdir[3];
    double  rspec, rdiff, trans, tspec, tdiff, alpha2;
    double  dstrsrc;            /* -dj: a flat source's size joins the lobe */
} Norm;

/* The coefficient of light arriving along l from solid angle dom. */
static void norm_coef(void *ctx, const double l[3], double dom, double out[3])
{
    const Norm *nd = ctx;
    double ldot = rc_dot(nd->pnorm, l), lrdiff = nd->rdiff, ltdiff = nd->tdiff, d;
    out[0] = out[1] = out[2] = 0;
    if (ldot < 0.0 ? nd->trans <= RC_FTINY : nd->trans >= 1.0 - RC_FTINY)
        return;
    if ((nd->specfl & SP_PURE) && nd->rspec >= FRESTHRESH && (lrdiff > RC_FTINY || ltdiff > RC_FTINY)) {
        d = 1.0 - fresne(fabs(ldot));
        lrdiff *= d;
        ltdiff *= d;
    }
    if (ldot > RC_FTINY && lrdiff > RC_FTINY)
        for (int i = 0; i < 3; i++)
            out[i] += nd->mcolor[i] * ldot * dom * lrdiff / PI;
    if (ldot < -RC_FTINY && ltdiff > RC_FTINY)
        for (int i = 0; i < 3; i++)
            out[i] += nd->mcolor[i] * -ldot * dom * ltdiff / PI;
    if (ldot > RC_FTINY && (nd->specfl & (SP_REFL | SP_PURE)) == SP_REFL) {
        double a2 = nd->alpha2, h[3], d2, d3, d4;
        if (nd->specfl & SP_FLAT)
            a2 += (1.0 - nd->dstrsrc) * dom * (0.25 / PI);
        for (int i = 0; i < 3; i++)
            h[i] = l[i] - nd->r->w.dir[i];
        d2 = rc_dot(h, nd->pnorm);
        d2 *= d2;
        d3 = rc_dot(h, h);
        d4 = (d3 - d2) / d2;
        d = exp(-d4 / a2) * d3 / (PI * d2 * d2 * a2);
        if (d > RC_FTINY)
            for (int i = 0; i < 3; i++)
                out[i] += nd->scolor[i] * d * ldot * dom;
    }
    if (ldot < -RC_FTINY && (nd->specfl & (SP_TRAN | SP_PURE)) == SP_TRAN) {
        double a2 = nd->alpha2 + dom / PI;
        d = exp((2.0 * rc_dot(nd->prdir, l) - 2.0) / a2) / (PI * a2);
        if (d > RC_FTINY)
            for (int i = 0; i < 3; i++)
                out[i] += nd->mcolor[i] * d * nd->tspec * dom * sqrt(-ldot / nd->pdot);
    }
}

/* Rough-specular samples about axis (pnorm for reflection, prdir for
** transmission), -ss of them for a bright enough ray (gaussamp). */
static void rough_samples(TrcRP *rp, Norm *nd, int type, const double coef[3])
{
    RpRay *r = nd->r;
    RpRay probe;
    double u[3], v[3], c[3];
    int target = 1, taken = 0, tries;
    if (rp->price || !rp_origin(rp, &probe, type, r, coef))
        return;
    memcpy(c, probe.coef, sizeof c);
    if (rp->o.ss > 1.5) {
        target = (int)(rp->o.ss * r->rweight + 0.5);
        if (probe.rweight <= rp->o.lw * target)
            target = (int)(probe.rweight / rp->o.lw);
        if (target > 1)
            for (int i = 0; i < 3; i++)
                c[i] /= target;
        else
            target = 1;
    }
    perpendicular(u, nd->pnorm);
    cross(v, nd->pnorm, u);
    for (tries = 0; taken < target && tries < MAXTRIES * target; tries++) {
        double a = 2.0 * PI * trc_rng_uniform(&rp->rng), x = trc_rng_uniform(&rp->rng);
        double d = x <= RC_FTINY ? 1.0 : sqrt(nd->alpha2 * -log(x)), dir[3], h[3];
        for (int i = 0; i < 3; i++)
            h[i] = (type == RP_RSPECULAR ? nd->pnorm[i] : nd->prdir[i])
                 + d * (cos(a) * u[i] + sin(a) * v[i]);
        if (type == RP_RSPECULAR) {
            double k = -2.0 * rc_dot(h, r->w.dir) / (1.0 + d * d);
            for (int i = 0; i < 3; i++)
                dir[i] = r->w.dir[i] + k * h[i];
            if (rc_dot(dir, r->w.ron) <= RC_FTINY)
                continue;
        } else {
            memcpy(dir, h, sizeof dir);
            if (rc_dot(dir, r->w.ron) >= -RC_FTINY)
                continue;
        }
        RpRay s = probe;
        double before[3];
        memcpy(before, r->col, sizeof before);
        memcpy(s.w.dir, dir, sizeof s.w.dir);
        rc_normalize(s.w.dir);
        memset(s.col, 0, sizeof s.col);
        rp_trace(rp, &s);
        for (int i = 0; i < 3; i++)
            r->col[i] = before[i] + s.col[i] * c[i];
        taken++;
    }
}

static void norm_setup(TrcRP *rp, Norm *nd, RpRay *r, const RadObj *m)
{
    int trans = m->type == RAD_TRANS;
    const RadObj *o = trc_obj(r->w.ro);
    memset(nd, 0, sizeof *nd);
    nd->r = r;
    nd->dstrsrc = rp->o.dj;
    for (int i = 0; i < 3; i++)
        nd->mcolor[i] = arg(m, i);
    nd->alpha2 = arg(m, 4) * arg(m, 4);
    if (nd->alpha2 <= RC_FTINY)
        nd->specfl |= SP_PURE;
    memcpy(nd->pnorm, r->w.ron, sizeof nd->pnorm);
    nd->pdot = r->w.rod < 0.001 ? 0.001 : r->w.rod;
    if (o && (o->type == RAD_POLYGON || o->type == RAD_RING))
        nd->specfl |= SP_FLAT;
    nd->rspec = arg(m, 3);
    double fest = 0;
    if ((nd->specfl & SP_PURE) && nd->rspec >= FRESTHRESH) {
        fest = fresne(nd->pdot);
        nd->rspec += fest * (1.0 - nd->rspec);
    }
    if (trans) {
        nd->trans = arg(m, 5) * (1.0 - nd->rspec);
        nd->tspec = nd->trans * arg(m, 6);
        nd->tdiff = nd->trans - nd->tspec;
        if (nd->tspec > RC_FTINY) {
            nd->specfl |= SP_TRAN;
            if (!(nd->specfl & SP_PURE) && rp->o.st >= nd->tspec - RC_FTINY)
                nd->specfl |= SP_TBLT;
            memcpy(nd->prdir, r->w.dir, sizeof nd->prdir);
        }
    }
    nd->rdiff = 1.0 - nd->trans - nd->rspec;
    if (nd->rspec > RC_FTINY) {
        nd->specfl |= SP_REFL;
        for (int i = 0; i < 3; i++)
            nd->scolor[i] = m->type != RAD_METAL ? nd->rspec
                          : fest > RC_FTINY ? fest + nd->mcolor[i] * arg(m, 3) * (1.0 - fest)
                          : nd->mcolor[i] * nd->rspec;
        if (!(nd->specfl & SP_PURE) && rp->o.st >= nd->rspec - RC_FTINY)
            nd->specfl |= SP_RBLT;
    }
}

static void m_normal(TrcRP *rp, RpRay *r, const RadObj *m)
{
    Norm nd;
    RpRay ch;
    double c[3];
    if ((r->crtype & RP_SHADOW) && m->type != RAD_TRANS)
        return;                             /* opaque to shadow rays */
    if (r->w.rod < 0.0) {
        if (!rp->o.bv) {
            rp_pass(rp, r);
            return;
        }
        flip(r);
    }
    norm_setup(rp, &nd, r, m);
    if ((nd.specfl & (SP_TRAN | SP_PURE | SP_TBLT)) == (SP_TRAN | SP_PURE)) {
        for (int i = 0; i < 3; i++)
            c[i] = nd.mcolor[i] * nd.tspec;
        if (spawn(rp, r, &ch, RP_TRANS, c, nd.prdir, -1)) {
            if (nd.tspec >= 1.0 - RC_FTINY) {       /* wholly transparent */
                for (int i = 0; i < 3; i++)
                    r->mcol[i] = ch.mcol[i] * ch.coef[i];
                r->rmt = r->w.rot + ch.rmt;
                r->rxt = r->w.rot + ch.rxt;
            } else if (nd.tspec > nd.tdiff + nd.rdiff) {
                r->rxt = r->w.rot + rp_distance(&ch);
            }
        }
    }
    if (r->crtype & RP_SHADOW)
        return;
    if ((nd.specfl & (SP_REFL | SP_PURE | SP_RBLT)) == (SP_REFL | SP_PURE)) {
        double d[3];
        for (int i = 0; i < 3; i++)
            d[i] = r->w.dir[i] + 2.0 * nd.pdot * nd.pnorm[i];
        if (spawn(rp, r, &ch, RP_REFLECTED, nd.scolor, d, -1))
            mirrored(r, &ch, (nd.specfl & SP_FLAT) && (r->crtype & RP_AMBIENT));
    }
    if ((nd.specfl & SP_PURE) && nd.rdiff <= RC_FTINY && nd.tdiff <= RC_FTINY)
        return;
    if (!(nd.specfl & SP_PURE)) {
        if ((nd.specfl & (SP_REFL | SP_RBLT)) == SP_REFL)
            rough_samples(rp, &nd, RP_RSPECULAR, nd.scolor);
        if ((nd.specfl & (SP_TRAN | SP_TBLT)) == SP_TRAN) {
            for (int i = 0; i < 3; i++)
                c[i] = nd.mcolor[i] * nd.tspec;
            rough_samples(rp, &nd, RP_TSPECULAR, c);
        }
    }
    if (nd.rdiff > RC_FTINY) {
        for (int i = 0; i < 3; i++)
            c[i] = nd.mcolor[i] * nd.rdiff + ((nd.specfl & SP_RBLT) ? nd.scolor[i] : 0);
        rp_ambient(rp, r, c, nd.pnorm, 0);
    }
    if (nd.tdiff > RC_FTINY) {
        double bn[3] = { -nd.pnorm[0], -nd.pnorm[1], -nd.pnorm[2] };
        for (int i = 0; i < 3; i++)
            c[i] = nd.mcolor[i] * ((nd.specfl & SP_TBLT) ? nd.trans : nd.tdiff);
        rp_ambient(rp, r, c, bn, 1);
    }
    rp_direct(rp, r, norm_coef, &nd);
}

/* Functions and data materials (plasfunc, metfunc, transfunc, *data,
** BRTDfunc, anisotropic ones without sampling): the diffuse part only. */
static void m_diffuse(TrcRP *rp, RpRay *r, const RadObj *m, double trans)
{
    RadObj fake = *m;
    double a[7] = { arg(m, 0), arg(m, 1), arg(m, 2), 0, 0, trans, 0 };
    fake.type = trans > 0 ? RAD_TRANS : RAD_PLASTIC;
    fake.fargs = a;
    fake.nfargs = trans > 0 ? 7 : 5;
    m_normal(rp, r, &fake);
}

/* plastic2, metal2, trans2: sampled as isotropic with the mean roughness. */
static void m_aniso(TrcRP *rp, RpRay *r, const RadObj *m)
{
    RadObj fake = *m;
    int nu = m->nfargs >= 7;        /* first args are the orientation vector (strings) */
    double a[7];
    if (r->crtype & RP_SHADOW)
        return;
    a[0] = arg(m, 0); a[1] = arg(m, 1); a[2] = arg(m, 2); a[3] = arg(m, 3);
    a[4] = sqrt(fabs(arg(m, 4) * arg(m, 5)));
    a[5] = m->type == RAD_TRANS2 ? arg(m, 6) : 0;
    a[6] = m->type == RAD_TRANS2 ? arg(m, 7) : 0;
    (void)nu;
    fake.type = m->type == RAD_TRANS2 ? RAD_TRANS : m->type == RAD_METAL2 ? RAD_METAL : RAD_PLASTIC;
    fake.fargs = a;
    fake.nfargs = fake.type == RAD_TRANS ? 7 : 5;
    m_normal(rp, r, &fake);
}

/* ---- glass, dielectric, mirror -------------------------------------------- */

static void m_glass(TrcRP *rp, RpRay *r, const RadObj *m)
{
    double n = m->nfargs >= 4 ? m->fargs[3] : 1.52, mc[3], c[3], d, r1e, r1m, cos2;
    int hastrans;
    RpRay ch;
    if (!rp->o.bv && r->w.rod <= 0.0) {
        rp_pass(rp, r);
        return;
    }
    for (int i = 0; i < 3; i++)
        mc[i] = arg(m, i);
    hastrans = rp_smax(mc) > 1e-15;
    if (hastrans) {
        for (int i = 0; i < 3; i++)
            if (mc[i] < 1e-15)
                mc[i] = 1e-15;
    } else if (r->crtype & RP_SHADOW) {
        return;
    }
    if (r->w.rod < 0.0)
        flip(r);
    double pdot = r->w.rod;
    cos2 = sqrt((1.0 - 1.0 / (n * n)) + pdot * pdot / (n * n));
    if (hastrans)
        for (int i = 0; i < 3; i++)
            mc[i] = pow(mc[i], 1.0 / cos2);
    r1e = (pdot - n * cos2) / (pdot + n * cos2);
    r1e *= r1e;
    r1m = (1.0 / pdot - n / cos2) / (1.0 / pdot + n / cos2);
    r1m *= r1m;
    if (hastrans) {
        for (int i = 0; i < 3; i++) {
            d = mc[i];
            c[i] = 0.5 * (1 - r1e) * (1 - r1e) * d / (1 - r1e * r1e * d * d)
                 + 0.5 * (1 - r1m) * (1 - r1m) * d / (1 - r1m * r1m * d * d);
        }
        if (spawn(rp, r, &ch, RP_TRANS, c, r->w.dir, -1))
            r->rxt = r->w.rot + rp_distance(&ch);   /* no textures here */
    }
    if (r->crtype & RP_SHADOW)
        return;
    for (int i = 0; i < 3; i++) {
        d = mc[i] * mc[i];
        c[i] = 0.5 * r1e * (1 + (1 - 2 * r1e) * d) / (1 - r1e * r1e * d)
             + 0.5 * r1m * (1 + (1 - 2 * r1m) * d) / (1 - r1m * r1m * d);
    }
    double dir[3];
    for (int i = 0; i < 3; i++)
        dir[i] = r->w.dir[i] + 2.0 * pdot * r->w.ron[i];
    if (spawn(rp, r, &ch, RP_REFLECTED, c, dir, -1))
        mirrored(r, &ch, hit_flat(r));
}

/* The extinction coefficient of a medium that lets t through per unit
** length (Radiance's: none at t >= 1, a cap for t near 0). */
static double extinction(double t)
{
    return t < 1e-40 ? 100.0 : t >= 1.0 ? 0.0 : -log(t);
}

static void medium_of(double cext[3], const RadObj *m, int first)
{
    for (int i = 0; i < 3; i++)
        cext[i] = extinction(arg(m, first + i));
}

/* dielectric, interface: one refracted ray unless totally reflected, one
** reflected ray for rays that are not shadow rays.  The material's colour
** is a transmission per unit length, so it is not a coefficient: it makes
** the medium inside, which a ray arriving from inside has travelled (its
** own medium becomes that one, so its value, and the weight of what it
** spawns, lose what that length absorbed) and a refracted ray going in
** travels next.  The refracted ray's coefficient holds the change of
** solid angle, eta^2, which can pass 1 (the weight stops at 1). */
static void m_dielectric(TrcRP *rp, RpRay *r, const RadObj *m)
{
    int iface = m->type == RAD_INTERFACE && m->nfargs >= 8;
    double n = iface ? arg(m, 3) / (arg(m, 7) > 0 ? arg(m, 7) : 1) : arg(m, 3) + arg(m, 4) / 500.0;
    double c[3], dir[3], next[3];           /* next: the refracted ray's medium */
    RpRay ch;
    int back = r->w.rod < 0;                /* arriving from inside */
    if (n <= 0)
        n = 1.0;
    if (back) {
        flip(r);
        medium_of(r->cext, m, 0);
        if (iface)
            medium_of(next, m, 4);
        else
            memcpy(next, rp->o.me, sizeof next);
    } else {
        medium_of(next, m, 0);
        if (iface)
            medium_of(r->cext, m, 4);
    }
    double cosi = r->w.rod, refl;
    double eta = back ? n : 1.0 / n;        /* n_incident / n_transmitted */
    double cost2 = 1.0 - eta * eta * (1.0 - cosi * cosi);
    if (cost2 > RC_FTINY) {
        double ct = sqrt(cost2);
        double rs = (eta * cosi - ct) / (eta * cosi + ct), rpl = (cosi - eta * ct) / (cosi + eta * ct);
        refl = 0.5 * (rs * rs + rpl * rpl);
        for (int i = 0; i < 3; i++) {
            c[i] = (1.0 - refl) * eta * eta;
            dir[i] = eta * r->w.dir[i] + (eta * cosi - ct) * r->w.ron[i];
        }
        /* a flat surface or no bend: the length goes on through it */
        if (spawn_in(rp, r, &ch, RP_REFRACTED, c, dir, next) && (hit_flat(r) || fabs(eta - 1.0) <= RC_FTINY))
            r->rxt = r->w.rot + rp_distance(&ch);
    } else {
        refl = 1.0;
    }
    if (r->crtype & RP_SHADOW)
        return;
    for (int i = 0; i < 3; i++) {
        c[i] = refl;
        dir[i] = r->w.dir[i] + 2.0 * cosi * r->w.ron[i];
    }
    if (spawn(rp, r, &ch, RP_REFLECTED, c, dir, -1))
        mirrored(r, &ch, hit_flat(r));
}

/* The object a source's rays stop at: the relay of a virtual one. */
static int32_t source_object(const TrcRP *rp, int si)
{
    const TrcRSource *s = trc_rsrc_get(rp->src, si);
    return (s->flags & TRC_RSF_VIRTUAL) ? s->relay : s->obj;
}

static int hit_is(const TrcRP *rp, const RpRay *r, int32_t obj)
{
    return r->w.ro.oct == rp->root && r->w.ro.idx == obj;
}

static void m_mirror(TrcRP *rp, RpRay *r, const RadObj *m, int32_t midx)
{
    double c[3], dir[3];
    RpRay ch;
    int relay = r->rsrc >= 0 && hit_is(rp, r, source_object(rp, r->rsrc));
    if (m->nsargs > 0 && !relay) {
        int pass_ok = r->w.rod < 0.0 || !(r->crtype & (RP_AMBIENT | RP_SPECULAR));
        if (strcmp(m->sargs[0], "void")) {
            int32_t alt = rad_lookup_before(rp->sc, m->sargs[0], midx);
            int32_t am = alt >= 0 ? rad_material(rp->sc, alt) : RAD_VOID;
            if (pass_ok || (am != RAD_VOID && rad_is_transparent(rp->sc, am))) {
                if (am == RAD_VOID)
                    rp_pass(rp, r);
                else
                    rp_shade(rp, r, &rp->sc->obj[am], am);
                return;
            }
            if (am == RAD_VOID)
                return;
        } else if (pass_ok) {
            rp_pass(rp, r);
            return;
        }
    }
    if (r->rsrc >= 0 && !relay)
        return;                             /* a shadow ray for another source */
    if (r->w.rod < 0.0) {
        if (!rp->o.bv)
            rp_pass(rp, r);
        return;
    }
    for (int i = 0; i < 3; i++) {
        c[i] = arg(m, i);
        dir[i] = r->w.dir[i] + 2.0 * r->w.rod * r->w.ron[i];
    }
    if (spawn(rp, r, &ch, RP_REFLECTED, c, dir, relay ? trc_rsrc_get(rp->src, r->rsrc)->parent : -1))
        mirrored(r, &ch, hit_flat(r));
}

/* ---- light sources when hit (§4.7) ----------------------------------------- */

void rp_light(TrcRP *rp, RpRay *r, const RadObj *m, int32_t midx)
{
    int shadow = (r->crtype & RP_SHADOW) != 0;
    int aimed_other = r->rsrc >= 0 && !hit_is(rp, r, source_object(rp, r->rsrc));
    double glowrad = m->type == RAD_GLOW ? arg(m, 3) : -1;
    int virt = r->rsrc >= 0 && (trc_rsrc_get(rp->src, r->rsrc)->flags & TRC_RSF_VIRTUAL);
    /* ambient or rough-specular rays: direct() counts this light */
    if (!shadow && (r->crtype & (RP_AMBIENT | RP_SPECULAR)) && r->w.rod > 0.0 &&
        !(m->type == RAD_GLOW && glowrad >= 0 && r->w.rot > glowrad))
        return;
    if (m->type == RAD_ILLUM && (r->rsrc < 0 || aimed_other || virt)) {
        int32_t alt = m->nsargs && strcmp(m->sargs[0], "void")
                    ? rad_lookup_before(rp->sc, m->sargs[0], midx) : -1;
        int32_t am = alt >= 0 ? rad_material(rp->sc, alt) : RAD_VOID;
        if (am != RAD_VOID)
            rp_shade(rp, r, &rp->sc->obj[am], am);
        else
            rp_pass(rp, r);
        return;
    }
    if (aimed_other)
        return;                             /* blocks a shadow ray for another source */
    if (!rp->o.dv && !shadow && !(m->type == RAD_GLOW && glowrad >= 0 && r->w.rot > glowrad))
        return;
    if (r->w.rod < 0.0) {
        if (!rp->o.bv)
            rp_pass(rp, r);
        return;
    }
    for (int i = 0; i < 3; i++)
        r->col[i] = arg(m, i);
}

/* ---- dispatch ------------------------------------------------------------- */

static const RadObj lambertian = { RAD_PLASTIC, RAD_VOID, "Lambertian", 0, NULL, 5,
                                   (double[]){ PI, PI, PI, 0, 0 }, "", 0, NULL };

static int is_light(int t)
{
    return t == RAD_LIGHT || t == RAD_ILLUM || t == RAD_GLOW || t == RAD_SPOTLIGHT;
}

void rp_shade(TrcRP *rp, RpRay *r, const RadObj *m, int32_t midx)
{
    r->rxt = r->w.rot;          /* the effective length, until a material says more */
    if (rp->o.irrad && !(r->crtype & ~(RP_PRIMARY | RP_TRANS)) && !is_light(m->type) &&
        m->type != RAD_ANTIMATTER) {
        if (rad_is_transparent(rp->sc, midx) || m->type == RAD_MIST) {
            rp_pass(rp, r);
            return;
        }
        m = &lambertian;
    }
    switch (m->type) {
    case RAD_PLASTIC: case RAD_METAL: case RAD_TRANS:
        m_normal(rp, r, m);
        return;
    case RAD_PLASTIC2: case RAD_METAL2: case RAD_TRANS2: case RAD_ASHIK2:
        m_aniso(rp, r, m);
        return;
    case RAD_PLASFUNC: case RAD_METFUNC: case RAD_PLASDATA: case RAD_METDATA:
        if (!(r->crtype & RP_SHADOW))
            m_diffuse(rp, r, m, 0);
        return;
    case RAD_TRANSFUNC: case RAD_TRANSDATA: case RAD_BRTDFUNC: case RAD_WGMDFUNC:
        if (!(r->crtype & RP_SHADOW))
            m_diffuse(rp, r, m, 0.5);
        return;
    case RAD_GLASS:
        m_glass(rp, r, m);
        return;
    case RAD_DIELECTRIC: case RAD_INTERFACE:
        m_dielectric(rp, r, m);
        return;
    case RAD_MIRROR:
        m_mirror(rp, r, m, midx);
        return;
    case RAD_LIGHT: case RAD_ILLUM: case RAD_GLOW: case RAD_SPOTLIGHT:
        rp_light(rp, r, m, midx);
        return;
    default:            /* antimatter, mist, prisms, BSDFs, unknown: straight on */
        rp_pass(rp, r);
        return;
    }
}
