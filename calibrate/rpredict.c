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
#include "trace/pixsamp.h"

#include <math.h>
#include <string.h>

#define PASS_PIXELS 16384       /* the larger pass: about 128 x 128 */

static void flat_pixel(void *ctx, int x, int y, float col[3], float *z)
{
    (void)ctx; (void)x; (void)y;
    col[0] = col[1] = col[2] = 1.0f;
    if (z)
        *z = 1.0f;
}

/* Pixel samples rpict traces on a uniform image: the content-free part. */
static double min_samples(int xres, int yres, int ps)
{
    TrcPixParams p = { xres, yres, ps, 0.05, 0 };
    float *img = rc_alloc(sizeof(float) * 3 * (size_t)xres * (size_t)yres);
    long n;
    if (!img)
        return (double)xres * yres;
    n = trc_pixsamp_frame(&p, img, flat_pixel, NULL, NULL);
    rc_free(img);
    return n < 0 ? (double)xres * yres : (double)n;
}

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

static void sub(TrcCounts *a, const TrcCounts *b)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        a->k[k].rays -= b->k[k].rays;
        a->k[k].cells -= b->k[k].cells;
        a->k[k].fullcells -= b->k[k].fullcells;
        a->k[k].tests -= b->k[k].tests;
    }
}

/* Exponent of y ~ x^b through two points, clamped to [lo, hi]. */
static double growth(double x1, double y1, double x2, double y2, double lo, double hi)
{
    double b = hi;
    if (y1 > 0 && y2 > 0 && x2 > x1)
        b = log(y2 / y1) / log(x2 / x1);
    return b < lo ? lo : b > hi ? hi : b;
}

static double samples_at(const TrcROpts *o, int x, int y)
{
    return o->ps <= 1 ? (double)x * y + (double)(y / 2) : min_samples(x, y, o->ps);
}

/* The three parts of pass res (the per-sample part = all - start-up - cached). */
static void split(const TrcRPResult *r, TrcCounts *persample)
{
    *persample = r->cnt;
    sub(persample, &r->startup);
    sub(persample, &r->cached);
}

static void add_scaled(CalRpictPred *p, const TrcCounts *c, double f)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        p->rays[k] += f * (double)c->k[k].rays;
        p->cells += f * (double)c->k[k].cells;
        p->tests += f * (double)c->k[k].tests;
    }
}

int cal_rpict_predict(const TrcScene *ts, const TrcROpts *o, CalRpictPred *p, RcErr *err)
{
    double t0 = rc_now(), pixels = (double)o->xres * o->yres;
    double s2 = sqrt(PASS_PIXELS / pixels);
    TrcROpts o1, o2;
    TrcRPResult r1, r2;
    TrcCounts ps1, ps2;
    memset(p, 0, sizeof *p);
    if (s2 >= 1.0) {                    /* small enough: render it */
        if (pass(ts, o, 1.0, &o2, &r2, err) < 0)
            return -1;
        add_scaled(p, &r2.cnt, 1.0);
        p->records = (double)r2.amb_records;
        p->samples = (double)r2.samples;
        p->exact = 1;
    } else {
        if (pass(ts, o, 0.5 * s2, &o1, &r1, err) < 0 || pass(ts, o, s2, &o2, &r2, err) < 0)
            return -1;
        split(&r1, &ps1);
        split(&r2, &ps2);
        double px1 = (double)o1.xres * o1.yres, px2 = (double)o2.xres * o2.yres;
        /* samples: the uniform minimum plus an edge term growing as measured */
        double m1 = samples_at(o, o1.xres, o1.yres), m2 = samples_at(o, o2.xres, o2.yres);
        double mf = samples_at(o, o->xres, o->yres);
        double e1 = (double)r1.samples - m1, e2 = (double)r2.samples - m2;
        double ce = growth(px1, e1, px2, e2, 0.5, 1.0);
        double sf = mf + (e2 > 0 ? e2 * pow(pixels / px2, ce) : 0);
        /* records: R ~ pixels^b, b between 0 (saturated) and 1 */
        double b = growth(px1, (double)r1.amb_records, px2, (double)r2.amb_records, 0.0, 1.0);
        double rf = (double)r2.amb_records * pow(pixels / px2, b);
        add_scaled(p, &r2.startup, 1.0);
        add_scaled(p, &ps2, r2.samples > 0 ? sf / (double)r2.samples : 0.0);
        add_scaled(p, &r2.cached, r2.amb_records > 0 ? rf / (double)r2.amb_records : 0.0);
        p->records = rf;
        p->samples = sf;
        p->record_growth = b;
        p->pass_pixels[0] = px1;
        p->pass_pixels[1] = px2;
    }
    for (int k = 0; k < TRC_NKINDS; k++)
        p->total += p->rays[k];
    p->startup = 0;
    for (int k = 0; k < TRC_NKINDS; k++)
        p->startup += (double)r2.startup.k[k].rays;
    p->nsources = r2.nsources;
    p->estimate_seconds = rc_now() - t0;
    return 0;
}
