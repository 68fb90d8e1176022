/*
** ambhemi.c — one hemisphere of ambient samples as Radiance's samp_hemi
** takes it (spec rpict.md §5.2): N x N stratified cells, cosine-weighted
** through the concentric square-to-disk map about the oriented normal,
** then, when every cell was traced, N >= 8 and S = int(as*wt + .5) >= 4N,
** S super-samples given out in proportion to an estimate of each cell's
** variance.  The count of rays is what matters here; the directions only
** need the same statistics as Radiance's quasi-random ones.
*/
#include "trace/ambint.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Shirley and Chiu's concentric map of [0,1]^2 onto the unit disk: it
** keeps strata compact, so cells stay cells on the hemisphere. */
static void square_to_disk(double ds[2], double sx, double sy)
{
    double a = 2*sx - 1, b = 2*sy - 1, r, phi;
    if (a > -b) {
        if (a > b) { r = a;  phi = (PI/4) * (b/a); }
        else       { r = b;  phi = (PI/4) * (2 - a/b); }
    } else {
        if (a < b) { r = -a; phi = (PI/4) * (4 + b/a); }
        else       { r = -b; phi = b != 0 ? (PI/4) * (6 - a/b) : 0; }
    }
    r *= 0.9999999999999;       /* keeps the point strictly inside */
    ds[0] = r * cos(phi);
    ds[1] = r * sin(phi);
}

/* A unit vector perpendicular to unit n, randomly turned about it (as
** Radiance does, so the cells' orientation is not tied to the axes). */
static void random_perpendicular(double out[3], const double n[3], TrcRng *rng)
{
    static const int order[6][3] = { {0,1,2}, {0,2,1}, {1,0,2},
                                     {1,2,0}, {2,0,1}, {2,1,0} };
    double v[3];
    for (int k = 0; k < 3; k++)
        v[k] = 0.5 - trc_rng_uniform(rng);
    int o = (int)(6 * trc_rng_uniform(rng));
    if (o > 5) o = 5;
    int i;
    for (i = 2; i >= 0; i--)    /* an axis the normal is not close to */
        if (n[order[o][i]] > -0.6 && n[order[o][i]] < 0.6)
            break;
    v[order[o][i < 0 ? 0 : i]] = 1.0;
    amb_cross(out, v, n);
    if (rc_normalize(out) == 0) {          /* cannot happen for unit n */
        double w[3] = { 1, 0, 0 };
        if (fabs(n[0]) > 0.6) { w[0] = 0; w[1] = 1; }
        amb_cross(out, w, n);
        rc_normalize(out);
    }
}

/* Does disk point spt of cell (i, j) fall too close to the direction of
** a neighbour cell's sample already taken? */
static int collides(const AmbHemi *h, int i, int j, const double spt[2])
{
    for (int ii = i - 1; ii <= i + 1; ii++) {
        if (ii < 0 || ii >= h->ns)
            continue;
        for (int jj = j - 1; jj <= j + 1; jj++) {
            if (jj < 0 || jj >= h->ns || (ii == i && jj == j))
                continue;
            const AmbSamp *s = &h->sa[ii*h->ns + jj];
            if (s->d <= 0.5/RC_FHUGE)
                continue;                   /* not sampled yet */
            double v[3] = { s->p[0] - h->org[0], s->p[1] - h->org[1],
                            s->p[2] - h->org[2] };
            rc_normalize(v);
            double dx = rc_dot(v, h->ux) - spt[0], dy = rc_dot(v, h->uy) - spt[1];
            if ((dx*dx + dy*dy) * (h->ns*h->ns) < PI*AMB_MINSDIST*AMB_MINSDIST)
                return 1;
        }
    }
    return 0;
}

/* The direction of a sample in cell (i, j); the n-th of the cell (n > 0:
** super-samples) takes no care of collisions. */
static void sample_dir(AmbHemi *h, int i, int j, int n, double dir[3])
{
    double ss[2], spt[2];
    int tries = (n == 0 && h->ns >= 4) ? 21 : 0;
    amb_cell_position(h->a, h->rng, h->key, i*h->ns + j, n, ss);
    square_to_disk(spt, (j + ss[1]) / h->ns, (i + ss[0]) / h->ns);
    while (tries-- && collides(h, i, j, spt)) {
        if (tries) {
            amb_trade_position(h->a, ss);
        } else {                /* last try: away from the cell's edges */
            ss[0] = AMB_MINSDIST + (1 - 2*AMB_MINSDIST)*trc_rng_uniform(h->rng);
            ss[1] = AMB_MINSDIST + (1 - 2*AMB_MINSDIST)*trc_rng_uniform(h->rng);
        }
        square_to_disk(spt, (j + ss[1]) / h->ns, (i + ss[0]) / h->ns);
    }
    double zd = 1 - spt[0]*spt[0] - spt[1]*spt[1];
    zd = zd > 0 ? sqrt(zd) : 0;
    for (int k = 0; k < 3; k++)
        dir[k] = spt[0]*h->ux[k] + spt[1]*h->uy[k] + zd*h->onrm[k];
    rc_normalize(dir);
}

/* Radiance's ambsample: trace the n-th sample of cell (i, j) and fold
** it into the cell's value.  0 if the ray was refused (or came back with
** no distance), else 1. */
static int take_sample(AmbHemi *h, int i, int j, int n)
{
    static const double half[3] = { AMB_AVGREFL, AMB_AVGREFL, AMB_AVGREFL };
    AmbSamp *s = &h->sa[i*h->ns + j];
    double dir[3], col[3], dist = RC_FHUGE;
    sample_dir(h, i, j, n, dir);
    h->a->st.samples++;
    if (n > 0)
        h->a->st.supersamples++;
    if (!h->fn(h->ctx, h->org, dir, h->cached ? half : h->acoef, h->back, col, &dist))
        return 0;
    if (dist <= RC_FTINY)
        return 0;
    for (int k = 0; k < 3; k++)
        col[k] *= h->acoef[k];
    if (dist * s->d < 1.0)
        s->d = 1.0 / dist;
    if (n == 0) {
        double far = 10.0*h->a->cube_size + 1000.;   /* misses: on a far sphere */
        double zd = dist > far ? far : dist;
        for (int k = 0; k < 3; k++) {
            s->p[k] = h->org[k] + dir[k]*zd;
            s->v[k] = col[k];
        }
    } else {                    /* running mean of the cell's samples */
        double f = 1.0 / (n + 1);
        for (int k = 0; k < 3; k++) {
            h->acol[k] -= s->v[k];
            s->v[k] = s->v[k] * (f*n) + col[k] * f;
        }
    }
    for (int k = 0; k < 3; k++)
        h->acol[k] += s->v[k];
    return 1;
}

/* Squared-difference contribution of a neighbour pair (Radiance's
** getambdiffs), normalised by the cell coefficient's luminance. */
static double pair_diff(double b, double b1, double normf)
{
    double d2 = b - b1;
    return d2 * (d2*normf / (b + b1 + RC_FTINY));
}

/* Per-cell variance estimate: neighbour differences (left, up and the
** up-left diagonal, both ways), corrected for cells with fewer
** neighbours, then blurred.  Floats, as Radiance's: the allocation below
** depends on their rounding only at the last cell.  NULL on OOM. */
static float *variance_map(const AmbHemi *h)
{
    int ns = h->ns;
    float *earr = rc_calloc(2 * (size_t)ns * ns, sizeof(float));
    if (!earr)
        return NULL;
    float *e = earr + (size_t)ns*ns;        /* raw sums, then blurred into earr */
    const double normf = 1.0 / (amb_lum(h->acoef) + RC_FTINY);
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < ns; j++) {
            int c = i*ns + j;
            double b = amb_lum(h->sa[c].v), d2;
            if (i) {
                d2 = pair_diff(b, amb_lum(h->sa[c - ns].v), normf);
                e[c] += d2;  e[c - ns] += d2;
            }
            if (!j)
                continue;
            d2 = pair_diff(b, amb_lum(h->sa[c - 1].v), normf);
            e[c] += d2;  e[c - 1] += d2;
            if (!i)
                continue;
            d2 = pair_diff(b, amb_lum(h->sa[c - ns - 1].v), normf);
            e[c] += d2;  e[c - ns - 1] += d2;
        }
    e[0] *= 6./3.;  e[ns-1] *= 6./3.;
    e[(ns-1)*ns] *= 6./3.;  e[(ns-1)*ns + ns-1] *= 6./3.;
    for (int i = 1; i < ns-1; i++) {
        e[i*ns] *= 6./5.;  e[i*ns + ns-1] *= 6./5.;
        e[i] *= 6./5.;     e[(ns-1)*ns + i] *= 6./5.;
    }
    /* The blur visits all but the last row and column, so those get only
    ** their neighbours' eighths (spec §5.2). */
    for (int i = 0; i < ns-1; i++)
        for (int j = 0; j < ns-1; j++) {
            int c = i*ns + j;
            earr[c] += .5*e[c] + .125*(e[c + 1] + e[c + ns]);
            earr[c + 1] += .125*e[c];
            earr[c + ns] += .125*e[c];
        }
    return earr;
}

/* Hand out cnt super-samples cell by cell in row order, each cell
** int(share*remaining + uniform) of them, its share of the variance left. */
static void super_sample(AmbHemi *h, int cnt)
{
    float *earr = variance_map(h);
    int ns = h->ns;
    if (!earr) {
        h->a->oom = 1;
        return;
    }
    double e2rem = 0;
    for (size_t c = (size_t)ns*ns; c > 0; c--)
        e2rem += earr[c - 1];
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < ns; j++) {
            if (e2rem <= RC_FTINY)
                goto done;
            double ec = earr[i*ns + j];
            int nss = (int)(ec/e2rem*cnt + trc_rng_uniform(h->rng));
            for (int n = 1; n <= nss && take_sample(h, i, j, n); n++)
                if (!--cnt)
                    goto done;
            e2rem -= ec;
        }
done:
    rc_free(earr);
}

void amb_hemi_free(AmbHemi *h)
{
    rc_free(h->sa);
    h->sa = NULL;
}

/* Divisions for weight wt: cached hemispheres never go below 7 a side. */
int trc_amb_divisions(int ad, double wt, int cached)
{
    int n = (int)(sqrt(ad * wt) + 0.5);
    int least = cached ? AMB_MINADIV : 1;
    return n < least ? least : n;
}

int trc_amb_supersamples(int as, int ndiv, double wt)
{
    if (ndiv*ndiv <= AMB_MINADIV*AMB_MINADIV)
        return 0;
    int n = (int)(as*wt + 0.5);
    return n >= 4*ndiv ? n : 0;
}

int amb_hemi_sample(AmbHemi *h, const double c[3], double wt)
{
    TrcAmb *a = h->a;
    h->sa = NULL;
    double d = amb_smax(c);
    if (d <= RC_FTINY)
        return 0;
    if (!h->cached) {           /* keep the children above -lw */
        d *= 0.8 * h->rweight / (a->ad * a->lw + 1e-20);
        if (wt > d)
            wt = d;
    }
    int ns = trc_amb_divisions(a->ad, wt, h->cached);
    h->sa = rc_calloc((size_t)ns * ns, sizeof *h->sa);
    if (!h->sa) {
        a->oom = 1;
        return 0;
    }
    h->ns = ns;
    h->sampok = 0;
    for (int k = 0; k < 3; k++) {
        h->acol[k] = 0;
        h->acoef[k] = c[k] / (ns*ns);
    }
    random_perpendicular(h->ux, h->onrm, h->rng);
    amb_cross(h->uy, h->onrm, h->ux);
    h->key = amb_jitter_key(a, h->rng);
    a->st.hemispheres++;
    for (int i = ns; i--; )     /* Radiance's order: last cell first */
        for (int j = ns; j--; )
            h->sampok += take_sample(h, i, j, 0);
    if (!h->sampok) {
        amb_hemi_free(h);
        return 0;
    }
    if (h->sampok < ns*ns) {
        h->sampok = -h->sampok;         /* a value, but not a record */
        return 1;
    }
    int nsuper = trc_amb_supersamples(a->as, ns, wt);
    if (nsuper > 0)
        super_sample(h, nsuper);
    return 1;
}
