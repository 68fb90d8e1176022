/*
** rtpredict.c — an rtrace job (a sensor grid, a ray list) predicted from
** a sample of its input rays traced with the same ray policy.  What the
** job traces splits three ways, as for rpict (rpredict.c):
**
**   start-up      shadow-cache seeds and the virtual-source pretest: the
**                 same for any number of rays, taken as measured;
**   per ray       each input ray's tree (its direct calculation, specular
**                 and transmitted rays, cache lookups): proportional to
**                 the rays;
**   per record    the hemispheres of new ambient records and their
**                 subtrees.  One process shares one cache over all its
**                 points, so records grow slower than points once the
**                 cache covers what the points see (-aa, -ar).
**
** The sample is NBLOCKS runs of consecutive input rays, the runs spread
** evenly through the input, traced in input order with one cache.  Sensor
** grids list neighbours next to each other, so a run keeps the grid's
** density and its cache fills as the job's does, while the runs together
** visit the whole grid.  (Every k-th point instead, a sparser grid over
** the same area, makes a record nearly every point: it overestimated the
** fixture cmds grid's rays 2x.)  Records at the input rays' own hits then
** grow at the rate the runs' last quarter shows.  Deeper records (at the
** hits of those records' hemisphere rays) grow with the first-level
** records at the rate a second sample shows, a prefix of the input as
** long as the runs together: a patch of the grid, two-dimensional as the
** job is, where the short runs are not (deeper()).
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <string.h>

#define MINPASS   256           /* the larger sample: at least this many rays */
#define PASSFRAC  64            /* ... or 1/64 of the rays */
#define NBLOCKS   16            /* runs of consecutive rays a sample is made of */

static double growth(double x1, double y1, double x2, double y2, double lo, double hi)
{
    double b = hi;
    if (y1 > 0 && y2 > 0 && x2 > x1)
        b = log(y2 / y1) / log(x2 / x1);
    return b < lo ? lo : b > hi ? hi : b;
}

/* What a sample shows of the cache: records made at the input rays'
** own hits (first level) and below (deeper bounces), and the walks a
** record of each costs, fitted per input ray: the cached walks of ray i
** = w1 [it made a first-level record] + w2 (its deeper records). */
typedef struct Levels {
    double r1, r2;                      /* records: first level, deeper */
    double s11, s12, s22, c1, c2;       /* the fit's sums */
    double l1, l2, lnorec;              /* the same for ambient lookups; and the
                                        ** lookups of rays that made no record */
} Levels;

static double walks(const TrcCounts *c)
{
    double w = 0;
    for (int k = 0; k < TRC_NKINDS; k++)
        w += (double)c->k[k].rays;
    return w;
}

static void observe(Levels *lv, const TrcRPResult *before, const TrcRPResult *after)
{
    double drec = (double)(after->amb_records - before->amb_records);
    double dw = walks(&after->cached) - walks(&before->cached);
    double dl = (double)(after->amb_lookups - before->amb_lookups);
    if (drec < 1) {
        lv->lnorec += dl;               /* looked up, or no ambient at all */
        return;
    }
    double x2 = drec - 1;
    lv->r1 += 1;
    lv->r2 += x2;
    lv->s11 += 1;
    lv->s12 += x2;
    lv->s22 += x2 * x2;
    lv->c1 += dw;
    lv->c2 += x2 * dw;
    lv->l1 += dl;
    lv->l2 += x2 * dl;
}

/* Trace m of the n rays (6 numbers each): nblocks runs of consecutive
** rays spread evenly through the input (1: the first m rays).  The runs are traced a quarter
** at a time (the first quarter of every run, then the second...), so
** that after quarter q the rays traced are a sample of (q+1)m/4 rays of
** the same layout: res[q] and lv[q] are the counts then. */
static int sample(const TrcScene *ts, const TrcROpts *full, const TrcRTOpts *rt,
                  const double *rays, long n, long m, long nblocks, TrcRPResult res[4],
                  Levels lv[4], RcErr *err)
{
    TrcROpts o = *full;
    TrcRT *run;
    TrcRPResult before, after;
    Levels acc;
    long nb = m >= n || m < nblocks ? 1 : nblocks, len = m / nb;   /* all: in order */
    memset(&acc, 0, sizeof acc);
    o.af[0] = '\0';                     /* never write the user's ambient file */
    if (!(run = trc_rt_new(ts, &o, rt, err)))
        return -1;
    trc_rt_result(run, &before);
    for (int q = 0; q < 4; q++) {
        for (long b = 0; b < nb; b++) {
            long start = (long)((double)b * (double)n / (double)nb);
            long j1 = q == 3 ? len : (q + 1) * len / 4;
            for (long j = q * len / 4; j < j1 && start + j < n; j++) {
                trc_rt_ray(run, rays + 6 * (start + j), rays + 6 * (start + j) + 3);
                trc_rt_result(run, &after);
                observe(&acc, &before, &after);
                before = after;
            }
        }
        res[q] = before;
        lv[q] = acc;
    }
    return trc_rt_free(run, err);
}

/* R at `octaves` doublings beyond m rays, from R at m/4, m/2 and m: the
** growth exponent of the last octave, falling each further octave by as
** much as it fell from the first octave to the last (a cache that
** saturates), never below 0 nor above 1. */
static double extrapolate(double rq, double rh, double rm, double octaves, double *b)
{
    double s1 = growth(1.0, rq, 2.0, rh, 0.0, 1.0), s2 = growth(1.0, rh, 2.0, rm, 0.0, 1.0);
    double d = s2 - s1 < 0 ? s2 - s1 : 0.0, lg = 0.0;
    *b = s2;
    if (rm <= 0)
        return 0.0;
    for (double x = 0.0; x < octaves; x += 0.25) {      /* the slope, integrated */
        double step = octaves - x < 0.25 ? octaves - x : 0.25;
        double sl = s2 + d * (x + 0.5 * step);
        lg += step * (sl > 0 ? sl : 0);
    }
    return rm * pow(2.0, lg);
}

/* Deeper records from the runs alone, as if their cache saturated over
** the scene: between a power law with the exponent falling as measured
** (extrapolate; it never saturates) and a single-scale coverage process,
** R = Rmax (1 - q^k) through R(m/2) and R(m) (it saturates as fast as one
** record size allows), their geometric mean.  A floor only (deeper()): it
** found 60 % of the deeper records of the fixture balls and office grids. */
static double deeper_runs(const Levels lv[4], double octaves, double *b)
{
    double up = extrapolate(lv[0].r2, lv[1].r2, lv[3].r2, octaves, b), lo = up;
    double h = lv[1].r2, f = lv[3].r2;
    if (h > 0 && f > h && f < 2 * h) {
        double q = f / h - 1, rmax = h / (1 - q);
        lo = rmax * (1 - pow(q, 2 * pow(2.0, octaves)));
    }
    return lo < up ? sqrt(lo * up) : up;
}

/* Deeper records (made below the input rays' own hits) at r1 first-level
** records, from a prefix of the input traced alone (pre).  They grow with
** the first-level records whose hemispheres find them, at the rate the
** prefix's second half shows, and go on growing at it: a prefix of a grid
** is a patch of it, whose cache fills as the job's does in two dimensions
** (each new point's hemisphere sees much of what the rows before it saw),
** while the runs are one-dimensional and make 1.5-2.5 times its rate.
** Laws that saturate over the scene from the runs' counts found 60 % of the
** deeper records of the fixture balls and office grids; the prefix's
** rate, within 16 % of all four fixture grids' (balls +7 %, office -3 %,
** terrain +16 %, cmds +13 %). */
static double deeper_prefix(const Levels pre[4], double r1, double *b)
{
    const Levels *h = &pre[1], *f = &pre[3];
    double d1 = f->r1 - h->r1, rate = d1 > 0 ? (f->r2 - h->r2) / d1 : 0;
    if (rate < 0)
        rate = 0;
    *b = f->r2 > 0 && f->r1 > 0 ? rate * f->r1 / f->r2 : 0;
    if (*b > 1)
        *b = 1;
    return f->r2 + (r1 > f->r1 ? (r1 - f->r1) * rate : 0);
}

/* The prefix's law, but never fewer than the runs' (which saturate): a
** prefix may see only a corner of the input, say a view's top rows of sky. */
static double deeper(const Levels lv[4], const Levels pre[4], double r1, double octaves,
                     double *b)
{
    double bp, br, rp = deeper_prefix(pre, r1, &bp), rr = deeper_runs(lv, octaves, &br);
    *b = rp >= rr ? bp : br;
    return rp >= rr ? rp : rr;
}

/* y_i = a [ray i made a first-level record] + b (its deeper records),
** least squares from the sums (c1 = sum y, c2 = sum x2 y). */
static void split(const Levels *l, double c1, double c2, double *a, double *b)
{
    double det = l->s11 * l->s22 - l->s12 * l->s12;
    if (l->r2 > 0 && det > 1e-9 * l->s11 * l->s22) {
        *a = (c1 * l->s22 - c2 * l->s12) / det;
        *b = (l->s11 * c2 - l->s12 * c1) / det;
    } else {
        *a = l->s11 > 0 ? c1 / l->s11 : 0;
        *b = 0;
    }
}

/* The cached walks of the whole job over those of the sample: each
** level's records extrapolated, each record costing the walks the fit
** gives its level. */
static double cache_factor(const Levels lv[4], const Levels pre[4], double m, double scale,
                           CalRpictPred *p)
{
    const Levels *l = &lv[3];
    double w1, w2, b1, b2;
    /* first level: the runs keep the grid's density, so their last
    ** quarter makes records at the job's steady rate */
    double rate = (l->r1 - lv[2].r1) / (0.25 * m);
    double r1 = l->r1 + (scale - 1.0) * m * (rate > 0 ? rate : 0);
    b1 = l->r1 > 0 ? rate * m / l->r1 : 0;
    double r2 = deeper(lv, pre, r1, log2(scale), &b2);
    split(l, l->c1, l->c2, &w1, &w2);
    if (w1 < 0 || w2 < 0)               /* no sense in the split: one cost */
        w1 = w2 = 1;
    double k1, k2;                      /* lookups a record of each level brings */
    split(l, l->l1, l->l2, &k1, &k2);
    if (k1 < 0 || k2 < 0)
        k1 = k2 = l->r1 + l->r2 > 0 ? l->l1 / (l->r1 + l->r2) : 0;
    p->lookups = l->lnorec * scale + k1 * r1 + k2 * r2;
    p->records = r1 + r2;
    p->record_growth = l->r1 + l->r2 > 0 ? (b1 * l->r1 + b2 * l->r2) / (l->r1 + l->r2) : 0;
    double den = w1 * l->r1 + w2 * l->r2;
    return den > 0 ? (w1 * r1 + w2 * r2) / den : scale;     /* walks without records */
}

/* Source samples direct() evaluates: those of the input rays' own trees
** scale with the rays, those of new records as the records' walks. */
static void potentials(CalRpictPred *p, const TrcRPResult *r, double scale, double cache)
{
    double cached = (double)r->potentials_cached;
    p->potentials = ((double)r->potentials - cached) * scale + cached * cache;
}

double cal_scene_words(const RadScene *sc)
{
    double w = 0;
    for (int32_t i = 0; i < sc->nobj; i++)
        w += 1.0 + sc->obj[i].nsargs + sc->obj[i].nfargs;
    return w;
}

int cal_rtrace_trace(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt,
                     const double *rays, long n, CalRpictPred *p, RcErr *err)
{
    double t0 = rc_now();
    TrcRPResult r[4];
    Levels lv[4];
    memset(p, 0, sizeof *p);
    if (sample(ts, o, rt, rays, n, n, 1, r, lv, err) < 0)
        return -1;
    cal_pred_add(p, &r[3].cnt, 1.0);
    p->records = (double)r[3].amb_records;
    p->lookups = (double)r[3].amb_lookups;
    potentials(p, &r[3], 1.0, 1.0);
    p->exact = 1;
    p->samples = (double)n;
    cal_pred_finish(p, ts, &r[3], t0);
    return 0;
}

int cal_rtrace_predict(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt,
                       const double *rays, long n, CalRpictPred *p, RcErr *err)
{
    double t0 = rc_now();
    long m = n / PASSFRAC > MINPASS ? n / PASSFRAC : MINPASS;
    TrcRPResult r[4], rp[4];
    Levels lv[4], pre[4];
    TrcCounts per;
    if (3 * m >= 2 * n)                 /* small enough: trace it all */
        return cal_rtrace_trace(ts, o, rt, rays, n, p, err);
    memset(p, 0, sizeof *p);
    memset(pre, 0, sizeof pre);         /* no prefix: the runs' law alone */
    if (sample(ts, o, rt, rays, n, m, NBLOCKS, r, lv, err) < 0)
        return -1;
    /* the prefix is for the records hemisphere rays make, from -ab 2 on
    ** (at -ab 1 deeper records come through specular paths only) */
    if (o->ab >= 2 && sample(ts, o, rt, rays, n, m, 1, rp, pre, err) < 0)
        return -1;
    per = r[3].cnt;
    trc_counts_sub(&per, &r[3].startup);
    trc_counts_sub(&per, &r[3].cached);
    double scale = (double)n / (double)r[3].samples;
    double cache = cache_factor(lv, pre, (double)r[3].samples, scale, p);
    cal_pred_add(p, &r[3].startup, 1.0);
    cal_pred_add(p, &per, scale);
    cal_pred_add(p, &r[3].cached, cache);
    potentials(p, &r[3], scale, cache);
    p->pass_pixels[0] = (double)r[1].samples;
    p->pass_pixels[1] = (double)r[3].samples;
    p->samples = (double)n;
    cal_pred_finish(p, ts, &r[3], t0);
    return 0;
}
