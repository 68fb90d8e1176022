/*
** rtpredict.c — an rtrace job (a sensor grid, a ray list) predicted from
** two samples of its input rays traced with the same ray policy.  What
** the job traces splits three ways, as for rpict (rpredict.c):
**
**   start-up      shadow-cache seeds and the virtual-source pretest: the
**                 same for any number of rays, taken as measured;
**   per ray       each input ray's tree (its direct calculation, specular
**                 and transmitted rays, cache lookups): proportional to
**                 the rays;
**   per record    the hemispheres of new ambient records and their
**                 subtrees.  One process shares one cache over all its
**                 points, so records grow slower than points once the
**                 cache covers the grid (-aa, -ar): R ~ points^b, b fitted
**                 from two samples of m/2 and m rays.
**
** A sample is NBLOCKS runs of consecutive input rays, the runs spread
** evenly through the input, traced in input order with one cache.  Sensor
** grids list neighbours next to each other, so a run keeps the grid's
** density and its cache fills as the job's does, while the runs together
** visit the whole grid.  (Every k-th point instead, a sparser grid over
** the same area, makes a record nearly every point and overestimates a
** saturating cache by up to 2x: measured on the fixture cmds grid.)  The
** law is exact in the limit: runs of n/NBLOCKS rays are the whole job.
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <string.h>

#define MINPASS   256           /* the larger sample: at least this many rays */
#define PASSFRAC  64            /* ... or 1/64 of the rays */
#define NBLOCKS   16            /* runs of consecutive rays a sample is made of */

static void sub(TrcCounts *a, const TrcCounts *b)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        a->k[k].rays -= b->k[k].rays;
        a->k[k].cells -= b->k[k].cells;
        a->k[k].fullcells -= b->k[k].fullcells;
        a->k[k].tests -= b->k[k].tests;
    }
}

static void add_scaled(CalRpictPred *p, const TrcCounts *c, double f)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        p->rays[k] += f * (double)c->k[k].rays;
        p->cells += f * (double)c->k[k].cells;
        p->tests += f * (double)c->k[k].tests;
    }
}

static double growth(double x1, double y1, double x2, double y2, double lo, double hi)
{
    double b = hi;
    if (y1 > 0 && y2 > 0 && x2 > x1)
        b = log(y2 / y1) / log(x2 / x1);
    return b < lo ? lo : b > hi ? hi : b;
}

/* Trace m of the n rays (6 numbers each), evenly spread, in order. */
static int sample(const TrcScene *ts, const TrcROpts *full, const TrcRTOpts *rt,
                  const double *rays, long n, long m, TrcRPResult *res, RcErr *err)
{
    TrcROpts o = *full;
    TrcRT *run;
    o.af[0] = '\0';                     /* never write the user's ambient file */
    if (!(run = trc_rt_new(ts, &o, rt, err)))
        return -1;
    long nb = m < NBLOCKS ? 1 : NBLOCKS, len = m / nb;
    for (long b = 0; b < nb; b++) {
        long start = (long)((double)b * (double)n / (double)nb);
        for (long j = 0; j < len && start + j < n; j++)
            trc_rt_ray(run, rays + 6 * (start + j), rays + 6 * (start + j) + 3);
    }
    trc_rt_result(run, res);
    return trc_rt_free(run, err);
}

int cal_rtrace_predict(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt,
                       const double *rays, long n, CalRpictPred *p, RcErr *err)
{
    double t0 = rc_now();
    long m2 = n / PASSFRAC > MINPASS ? n / PASSFRAC : MINPASS, m1 = m2 / 2;
    TrcRPResult r1, r2;
    memset(p, 0, sizeof *p);
    if (3 * m2 >= 2 * n) {              /* small enough: trace it all */
        if (sample(ts, o, rt, rays, n, n, &r2, err) < 0)
            return -1;
        add_scaled(p, &r2.cnt, 1.0);
        p->records = (double)r2.amb_records;
        p->exact = 1;
    } else {
        TrcCounts per1, per2;
        if (sample(ts, o, rt, rays, n, m1, &r1, err) < 0 ||
            sample(ts, o, rt, rays, n, m2, &r2, err) < 0)
            return -1;
        per1 = r1.cnt;
        sub(&per1, &r1.startup);
        sub(&per1, &r1.cached);
        per2 = r2.cnt;
        sub(&per2, &r2.startup);
        sub(&per2, &r2.cached);
        (void)per1;
        double b = growth((double)m1, (double)r1.amb_records, (double)m2,
                          (double)r2.amb_records, 0.0, 1.0);
        double rf = (double)r2.amb_records * pow((double)n / (double)m2, b);
        add_scaled(p, &r2.startup, 1.0);
        add_scaled(p, &per2, (double)n / (double)m2);
        add_scaled(p, &r2.cached, r2.amb_records > 0 ? rf / (double)r2.amb_records : 0.0);
        p->records = rf;
        p->record_growth = b;
        p->pass_pixels[0] = (double)m1;
        p->pass_pixels[1] = (double)m2;
    }
    p->samples = (double)n;
    for (int k = 0; k < TRC_NKINDS; k++) {
        p->total += p->rays[k];
        p->startup += (double)r2.startup.k[k].rays;
    }
    p->nsources = r2.nsources;
    p->estimate_seconds = rc_now() - t0;
    return 0;
}
