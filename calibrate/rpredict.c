/*
** rpredict.c — an rpict render at full resolution predicted from two
** small passes of the same ray policy (docs/calibration.md, "Predicting
** rpict").  What a render traces splits three ways, each with its own law:
**
**   start-up      shadow-cache seeds and the virtual-source pretest: the
**                 same at every resolution, taken as measured;
**   per sample    each traced pixel sample's tree (primary, direct, specular
**                 and transmitted rays, cache lookups): scales with the
**                 samples, which are known exactly at -ps 1 and otherwise
**                 a uniform-image minimum plus an edge term whose growth
**                 the two passes measure;
**   per record    the hemispheres of new ambient records and their
**                 subtrees: records grow far slower than pixels once the
**                 cache covers what is seen (-aa, -ar), so their growth
**                 law R ~ pixels^b is fitted from the two passes.
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PASS_PIXELS 16384       /* the larger pass: about 128 x 128 */
#define MIN_PASS_PIXELS 8192    /* the least pass of a render without a cache */

/* A pass at a fraction of the resolution (same aspect, same options). */
static int pass(const TrcScene *ts, const TrcROpts *full, double scale, TrcROpts *o,
                TrcRPResult *res, RcErr *err)
{
    TrcImage img;
    *o = *full;
    o->xres = (int)(full->xres * scale + 0.5);
    o->yres = (int)(full->yres * scale + 0.5);
    if (o->xres < 1) o->xres = 1;
    if (o->yres < 1) o->yres = 1;
    o->af[0] = '\0';            /* never write the user's ambient file */
    int rc = trc_rpict_render(ts, o, &img, NULL, res, err);
    trc_image_free(&img);
    return rc;
}

/* The three parts of pass res (the per-sample part = all - start-up - cached). */
static void split(const TrcRPResult *r, TrcCounts *persample)
{
    *persample = r->cnt;
    trc_counts_sub(persample, &r->startup);
    trc_counts_sub(persample, &r->cached);
}

/* A pricing pass at a fraction of o's resolution (1 = full). */
static int price(const TrcScene *ts, const TrcROpts *full, double scale, const TrcAmb *model,
                 TrcRPResult *res, RcErr *err)
{
    TrcROpts o = *full;
    o.xres = (int)(full->xres * scale + 0.5);
    o.yres = (int)(full->yres * scale + 0.5);
    if (o.xres < 1) o.xres = 1;
    if (o.yres < 1) o.yres = 1;
    o.af[0] = '\0';
    return trc_rpict_price(ts, &o, model, res, err);
}

/* Without a cache (-ab 0 or -aa 0) every sample costs alike at any size,
** and at -ps 1 the samples are known without a ray: one pass of about
** 1 % of the pixels is the whole prediction. */
static int fixed_samples(const TrcScene *ts, const TrcROpts *o, double pp, CalRpictPred *p,
                         double t0, RcErr *err)
{
    int64_t n = trc_rpict_samples_fixed(o);
    double pixels = (double)o->xres * o->yres;
    TrcROpts o2;
    TrcRPResult r2;
    TrcCounts ps2;
    if (n < 0)
        return rc_fail(err, NULL, 0, "out of memory");
    if (pass(ts, o, sqrt(pp / pixels), &o2, &r2, err) < 0)
        return -1;
    split(&r2, &ps2);
    double f = r2.samples > 0 ? (double)n / (double)r2.samples : 0;
    cal_pred_add(p, &r2.startup, 1.0);
    cal_pred_add(p, &ps2, f);
    cal_pred_add(p, &r2.cached, f);      /* none: no records */
    p->samples = (double)n;
    p->potentials = (double)r2.potentials * f;
    p->lookups = (double)r2.amb_lookups * f;
    p->pass_pixels[0] = (double)o2.xres * o2.yres;
    p->pass_pixels[1] = pixels;
    cal_pred_finish(p, ts, &r2, t0);
    return 0;
}

static int predict_counts(const TrcScene *ts, const TrcROpts *o, CalRpictPred *p, RcErr *err);

int cal_rpict_predict(const TrcScene *ts, const TrcROpts *o, CalRpictPred *p, RcErr *err)
{
    if (predict_counts(ts, o, p, err) < 0)
        return -1;
    p->pixels = (double)o->xres * o->yres;
    return 0;
}

static int predict_counts(const TrcScene *ts, const TrcROpts *o, CalRpictPred *p, RcErr *err)
{
    double t0 = rc_now(), pixels = (double)o->xres * o->yres;
    const char *env = getenv("RAYCOST_PASS_PIXELS");     /* for experiments */
    double pp = env && atof(env) >= 64 ? atof(env) : PASS_PIXELS;
    int nocache = o->ab <= 0 || !(o->aa > 1e-6);
    if (nocache && o->ps <= 1 && pixels > 4 * MIN_PASS_PIXELS) {
        memset(p, 0, sizeof *p);
        if (!env)
            pp = fmin(PASS_PIXELS, fmax(MIN_PASS_PIXELS, 0.01 * pixels));
        return fixed_samples(ts, o, pp, p, t0, err);
    }
    double s2 = sqrt(pp / pixels);
    TrcROpts o2;
    TrcRPResult r2, q2, qf;
    TrcCounts ps2;
    memset(p, 0, sizeof *p);
    if (s2 >= 1.0) {                    /* small enough: render it */
        if (pass(ts, o, 1.0, &o2, &r2, err) < 0)
            return -1;
        cal_pred_add(p, &r2.cnt, 1.0);
        p->potentials = (double)r2.potentials;
        p->records = (double)r2.amb_records;
        p->samples = (double)r2.samples;
        p->lookups = (double)r2.amb_lookups;
        p->exact = 1;
    } else {
        TrcAmb *model = NULL;
        TrcImage img;
        o2 = *o;
        o2.xres = (int)(o->xres * s2 + 0.5);
        o2.yres = (int)(o->yres * s2 + 0.5);
        o2.af[0] = '\0';
        if (trc_rpict_render_keep(ts, &o2, &img, &r2, &model, err) < 0)
            return -1;
        trc_image_free(&img);
        int rc = price(ts, o, s2, model, &q2, err);
        if (rc == 0)
            rc = price(ts, o, 1.0, model, &qf, err);
        trc_rpict_cache_free(model);
        if (rc < 0)
            return -1;
        split(&r2, &ps2);
        /* what the pricing passes saw, corrected by how the real pass
        ** differed from its own pricing at the same size */
        double sf = q2.samples > 0 ? (double)qf.samples * r2.samples / q2.samples
                                   : (double)r2.samples * pixels / ((double)o2.xres * o2.yres);
        double rf = q2.amb_records > 0 ? (double)qf.amb_records * r2.amb_records / q2.amb_records
                                       : (double)r2.amb_records;
        cal_pred_add(p, &r2.startup, 1.0);
        cal_pred_add(p, &ps2, r2.samples > 0 ? sf / (double)r2.samples : 0.0);
        cal_pred_add(p, &r2.cached, r2.amb_records > 0 ? rf / (double)r2.amb_records : 0.0);
        p->records = rf;
        p->samples = sf;
        p->potentials = (double)(r2.potentials - r2.potentials_cached) *
                        (r2.samples > 0 ? sf / (double)r2.samples : 0.0) +
                        (double)r2.potentials_cached *
                        (r2.amb_records > 0 ? rf / (double)r2.amb_records : 0.0);
        p->record_growth = r2.amb_records > 0 && rf > 0 ?
            log(rf / r2.amb_records) / log(pixels / ((double)o2.xres * o2.yres)) : 0;
        p->pass_pixels[0] = (double)o2.xres * o2.yres;
        p->pass_pixels[1] = pixels;
    }
    cal_pred_finish(p, ts, &r2, t0);
    double passrays = 0;
    for (int k = 0; k < TRC_NKINDS; k++)
        passrays += (double)(r2.cnt.k[k].rays - r2.startup.k[k].rays);
    /* lookups follow the rays (samples at -ab 1, records' subtrees deeper) */
    if (!p->exact)
        p->lookups = passrays > 0 ? (double)r2.amb_lookups * (p->total - p->startup) / passrays : 0;
    return 0;
}
