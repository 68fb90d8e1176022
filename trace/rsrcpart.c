/*
** rsrcpart.c — the samples of one source seen from a hit point (spec
** rpict.md §4.2 steps 1–4): Radiance's partitions (flat sources split
** recursively in U or V, cylinders along the axis, at most 64 parts), one
** sample direction per part, jittered by -dj, and the drops (behind the
** source, grazing, proximity, spotlight cone).
**
** A partition is kept as Radiance keeps it: an integer centre and size in
** 1/64 of the half-size vectors.  The split decisions use the geometric
** centres computed on the way down, as Radiance's do.
*/
#include <math.h>
#include <string.h>
#include "trace/rsrcint.h"

typedef struct Split {
    const double *ro;       /* the point */
    RsPart *out;
    int     n;
} Split;

static double dist2(const double a[3], const double b[3])
{
    double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
}

static void leaf(Split *s, const int ct[3], const int sz[3])
{
    RsPart *p = &s->out[s->n++];
    memcpy(p->cent, ct, sizeof p->cent);
    memcpy(p->size, sz, sizeof p->size);
}

/* Halve integer partition (ct, sz) along axis ax: lower half first. */
static void halves(const int ct[3], const int sz[3], int ax, int lo[3], int hi[3], int nsz[3])
{
    memcpy(nsz, sz, 3 * sizeof *sz);
    nsz[ax] >>= 1;
    memcpy(lo, ct, 3 * sizeof *ct);
    memcpy(hi, ct, 3 * sizeof *ct);
    lo[ax] -= nsz[ax];
    hi[ax] += nsz[ax];
}

static void flat_split(Split *s, int mp, const double cent[3], const double u[3],
                       const double v[3], double du2, double dv2, const int ct[3],
                       const int sz[3])
{
    double d2;
    if (mp < 2 || ((d2 = dist2(s->ro, cent)) >= du2 && d2 >= dv2)) {
        leaf(s, ct, sz);
        return;
    }
    double nax[3], nu[3], nv[3], c[3];
    int ax = du2 > dv2 ? 0 : 1, lo[3], hi[3], nsz[3];
    const double *half = ax == 0 ? u : v;
    for (int i = 0; i < 3; i++)
        nax[i] = 0.5 * half[i];
    memcpy(nu, ax == 0 ? nax : u, sizeof nu);
    memcpy(nv, ax == 1 ? nax : v, sizeof nv);
    if (ax == 0)
        du2 *= 0.25;
    else
        dv2 *= 0.25;
    halves(ct, sz, ax, lo, hi, nsz);
    for (int i = 0; i < 3; i++)
        c[i] = cent[i] - nax[i];
    flat_split(s, mp / 2, c, nu, nv, du2, dv2, lo, nsz);
    for (int i = 0; i < 3; i++)
        c[i] = cent[i] + nax[i];
    flat_split(s, mp / 2, c, nu, nv, du2, dv2, hi, nsz);
}

static void cyl_split(Split *s, int mp, const double cent[3], const double axis[3],
                      double d2, const int ct[3], const int sz[3])
{
    if (mp < 2 || dist2(s->ro, cent) >= d2) {
        leaf(s, ct, sz);
        return;
    }
    double nax[3], c[3];
    int lo[3], hi[3], nsz[3];
    for (int i = 0; i < 3; i++)
        nax[i] = 0.5 * axis[i];
    d2 *= 0.25;
    halves(ct, sz, 0, lo, hi, nsz);
    for (int i = 0; i < 3; i++)
        c[i] = cent[i] - nax[i];
    cyl_split(s, mp / 2, c, nax, d2, lo, nsz);
    for (int i = 0; i < 3; i++)
        c[i] = cent[i] + nax[i];
    cyl_split(s, mp / 2, c, nax, d2, hi, nsz);
}

static const int whole_ct[3] = { 0, 0, 0 };
static const int whole_sz[3] = { RS_MAXSPART, RS_MAXSPART, RS_MAXSPART };

static int flat_parts(const TrcRSource *s, const double p[3], double w, double ds,
                      Split *sp)
{
    double v[3];
    for (int i = 0; i < 3; i++)
        v[i] = p[i] - s->loc[i];
    if (rc_dot(v, s->ss[2]) <= 0.0)
        return 0;                               /* behind the source */
    double dv2 = 2.0 * w / ds;
    dv2 *= dv2;
    double du2 = dv2 * rc_dot(s->ss[0], s->ss[0]);
    dv2 *= rc_dot(s->ss[1], s->ss[1]);
    flat_split(sp, RS_MAXSPART, s->loc, s->ss[0], s->ss[1], du2, dv2, whole_ct, whole_sz);
    return sp->n;
}

static int cyl_parts(const TrcRSource *s, const double p[3], double w, double ds,
                     Split *sp)
{
    double v[3];
    double rad2 = 1.365 * rc_dot(s->ss[1], s->ss[1]);
    for (int i = 0; i < 3; i++)
        v[i] = p[i] - s->loc[i];
    double d2 = rc_dot(v, s->ss[0]);
    double safe2 = rc_dot(s->ss[0], s->ss[0]);
    d2 *= d2 / safe2;
    double d2cent = rc_dot(v, v);
    d2 = d2cent - d2;                           /* squared distance to the axis */
    if (d2 <= rad2)
        return 0;                               /* inside the extended cylinder */
    safe2 *= 4.0 * w * w / (ds * ds);
    if (d2 <= 4.0 * rad2 || d2cent >= safe2) {
        leaf(sp, whole_ct, whole_sz);
        return 1;
    }
    cyl_split(sp, RS_MAXSPART, s->loc, s->ss[0], safe2, whole_ct, whole_sz);
    return sp->n;
}

int rs_partition(const TrcRSources *L, int si, const double p[3], double w,
                 RsPart part[RS_MAXSPART])
{
    const TrcRSource *s = &L->src[si];
    Split sp = { p, part, 0 };
    if (s->flags & TRC_RSF_SKIP)
        return 0;
    if ((s->flags & TRC_RSF_PROX) && s->shape != TRC_RS_DISTANT) {
        float r = (float)s->prox + (float)s->srad;     /* single precision, as Radiance */
        if (dist2(p, s->loc) > r * r)
            return 0;
    }
    if (L->ds <= RC_FTINY || s->shape == TRC_RS_SPHERE || s->shape == TRC_RS_DISTANT) {
        leaf(&sp, whole_ct, whole_sz);
        return 1;
    }
    /* a virtual source is cut as its real source's shape, at its own place */
    return s->shape == TRC_RS_FLAT ? flat_parts(s, p, w, L->ds, &sp)
                                   : cyl_parts(s, p, w, L->ds, &sp);
}

/* The -dj offset of a partition, in units of the half-size vectors. */
static void jitter(const TrcRSources *L, const TrcRSource *s, const RsPart *pt,
                   TrcRng *rng, double vpos[3])
{
    for (int i = 0; i < 3; i++) {
        double u = (s->shape == TRC_RS_FLAT && i == 2) ? 0.5 : trc_rng_uniform(rng);
        vpos[i] = L->dj * (1.0 - 2.0 * u) * (double)pt->size[i] * (1.0 / RS_MAXSPART);
    }
}

/* Pull a sample of a circular source back inside the circle or sphere. */
static void trim_circle(const TrcRSource *s, double vpos[3])
{
    double trim[3];
    if (s->shape == TRC_RS_FLAT || s->shape == TRC_RS_DISTANT) {
        double d = 1.12837917;                  /* the square of the same area */
        trim[0] = d * sqrt(1.0 - 0.5 * vpos[1] * vpos[1]);
        trim[1] = d * sqrt(1.0 - 0.5 * vpos[0] * vpos[0]);
        trim[2] = 0.0;
    } else {
        double m = vpos[0] * vpos[0], sum = m, d = vpos[1] * vpos[1];
        if (d > m) m = d;
        sum += d;
        d = vpos[2] * vpos[2];
        if (d > m) m = d;
        sum += d;
        if (sum > RC_FTINY * RC_FTINY)
            trim[0] = trim[1] = trim[2] = (1.0 / 0.7236) * sqrt(m / sum);
        else
            trim[0] = trim[1] = trim[2] = 0.0;
    }
    for (int i = 0; i < 3; i++)
        vpos[i] *= trim[i];
}

/* Radiance's srcray checks after the sample: proximity, spotlight cone,
** and the focal length's change of solid angle.  0 = dropped. */
static int sample_checks(const TrcRSources *L, int si, const double p[3], TrcRSample *o)
{
    const TrcRSource *s = &L->src[si];
    const RsSpot *sp = &L->spot[si];
    if (s->shape == TRC_RS_DISTANT)
        return !((s->flags & TRC_RSF_SPOT) && rs_spotout(sp, p, o->dir));
    if ((s->flags & TRC_RSF_PROX) && o->dist > s->prox)
        return 0;
    if (s->flags & TRC_RSF_SPOT) {
        if (rs_spotout(sp, p, o->dir))
            return 0;
        double d = o->dist;
        o->dom *= d * d;
        d += sp->flen;
        o->dom /= d * d;
    }
    return 1;
}

int rs_sample(const TrcRSources *L, int si, const RsPart *pt, int np, const double p[3],
              TrcRng *rng, TrcRSample *out)
{
    const TrcRSource *s = &L->src[si];
    double vpos[3] = { 0, 0, 0 };
    if (L->dj > RC_FTINY && rng)
        jitter(L, s, pt, rng, vpos);
    for (int i = 0; i < 3; i++)
        vpos[i] += pt->cent[i] * (1.0 / RS_MAXSPART);
    if ((s->flags & TRC_RSF_CIRC) && (np > 1 || L->dj > 0.7))
        trim_circle(s, vpos);
    for (int i = 0; i < 3; i++)
        out->dir[i] = s->loc[i] + vpos[0] * s->ss[0][i] + vpos[1] * s->ss[1][i] +
                      vpos[2] * s->ss[2][i];
    if (s->shape != TRC_RS_DISTANT)
        for (int i = 0; i < 3; i++)
            out->dir[i] -= p[i];
    double d = rc_normalize(out->dir);
    if (d == 0.0)
        return 0;                               /* at the source */
    double dom;
    if (s->shape == TRC_RS_FLAT) {
        dom = -rc_dot(s->ss[2], out->dir);
        dom *= pt->size[0] * pt->size[1] * (1.0 / RS_MAXSPART / RS_MAXSPART);
    } else if (s->shape == TRC_RS_CYLINDER) {
        double d1 = rc_dot(out->dir, s->ss[0]);
        d1 *= d1 / rc_dot(s->ss[0], s->ss[0]);
        dom = sqrt(1.0 - d1) * (pt->size[0] * (1.0 / RS_MAXSPART));
    } else {
        dom = pt->size[0] * pt->size[1] * (double)pt->size[2] *
              (1.0 / RS_MAXSPART / RS_MAXSPART / RS_MAXSPART);
    }
    out->src = si;
    out->np = np;
    if (s->shape == TRC_RS_DISTANT) {
        out->dom = dom * s->ss2;
        out->dist = RC_FHUGE;
    } else {
        if (dom <= 1e-4)
            return 0;                           /* grazing, or behind */
        out->dom = dom * s->ss2 / (d * d);
        out->dist = d;
    }
    return sample_checks(L, si, p, out);
}
