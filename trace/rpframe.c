/*
** rpframe.c — one picture as rpict renders it: the start-up rays (shadow
** caches, virtual-source pretest), then rpict's adaptive pixel sampling
** with one jittered primary ray per traced sample and the small-source
** touch-up after each bar, all through the ray policy; the counts, the
** ambient statistics and the time.
**
** Single-threaded by design: rpict's pixel order decides what the
** ambient cache and the shadow caches hold when each ray is shaded, so
** the counts would depend on the thread count otherwise (see
** docs/trace.md).
*/
#include "trace/rpolicy.h"
#include "trace/pixsamp.h"

#include <string.h>

/* The pretest's shadow rays (virtual sources, at start-up). */
static int pretest_ray(void *ctx, int src, const double org[3], const double dir[3],
                       double col[3])
{
    TrcRP *rp = ctx;
    TrcObj blk;
    int got = rp_shadow(rp, NULL, org, RP_RSHADOW, src, dir, col, &blk);
    if (got == 2)
        memcpy(col, trc_rsrc_get(rp->src, src)->col, 3 * sizeof *col);
    return got != 0;
}

typedef struct Frame {
    TrcRP       *rp;
    int          xres, yres;
    float       *cost;
    float       *img;
    RpDraw      *draw;          /* the small-source touch-up, or NULL */
} Frame;

static void bar(void *ctx, int ylo, int yhi)
{
    Frame *f = ctx;
    rp_draw_bar(f->draw, f->img, ylo, yhi);
}

/* One pixel sample of rpict: jittered position (-pj), the primary ray. */
static void pixel(void *ctx, int x, int y, float col[3], float *z)
{
    Frame *f = ctx;
    TrcRP *rp = f->rp;
    double pj = rp->o.pj, org[3], dir[3];
    double hx = (x + 0.5 + pj * (0.5 - trc_rng_uniform(&rp->rng))) / f->xres;
    double vy = (y + 0.5 + pj * (0.5 - trc_rng_uniform(&rp->rng))) / f->yres;
    RpRay r;
    col[0] = col[1] = col[2] = 0;
    if (z)
        *z = 0;
    if (!trc_view_ray(&rp->o.view, hx, vy, org, dir))
        return;                             /* outside the view: no ray */
    rp_origin(rp, &r, RP_PRIMARY, NULL, NULL);
    memcpy(r.w.org, org, sizeof org);
    memcpy(r.w.dir, dir, sizeof dir);
    rp->pixcost_acc = 0;
    rp_trace(rp, &r);
    for (int i = 0; i < 3; i++)
        col[i] = (float)r.col[i];
    if (z)
        *z = (float)rp_distance(&r);     /* rpict: the effective length */
    if (f->cost)
        f->cost[(size_t)(f->yres - 1 - y) * f->xres + x] += (float)rp->pixcost_acc;
}

void rp_scene_init(TrcRP *rp, const TrcScene *ts, const TrcROpts *o)
{
    const OctTree *t;
    memset(rp, 0, sizeof *rp);
    rp->ts = ts;
    rp->root = trc_scene_root(ts);
    rp->sc = trc_oct_scene(rp->root);
    rp->o = *o;
    t = trc_oct_tree(rp->root);
    memcpy(rp->cube_org, t->org, sizeof rp->cube_org);
    rp->cube_size = t->size;
    trc_rng_seed(&rp->rng, o->seed, 0);
}

static int setup(TrcRP *rp, const TrcScene *ts, const TrcROpts *o, const TrcAmb *model,
                 RcErr *err)
{
    rp_scene_init(rp, ts, o);
    rp->price = model != NULL;
    rp->src = trc_rsrc_make(ts, o, err);      /* the pretest's rays need the list */
    if (!rp->src || (!rp->price && trc_rsrc_start(rp->src, o, &rp->cnt, pretest_ray, rp, err) < 0))
        return -1;
    if (rp_direct_init(rp) < 0)
        return rc_fail(err, NULL, 0, "out of memory");
    rp->amb = trc_amb_new(o, rp->cube_org, rp->cube_size, err);     /* -av even at -ab 0 */
    if (!rp->amb)
        return -1;
    if (model)
        trc_amb_price_from(rp->amb, model);
    return 0;
}

static void teardown(TrcRP *rp)
{
    rp_direct_free(rp);
    trc_amb_free(rp->amb);
    trc_rsrc_free(rp->src);
}

/* One frame; model != NULL prices it; keep != NULL hands out the cache. */
static int frame(const TrcScene *ts, const TrcROpts *o, TrcImage *img, float *cost,
                 TrcRPResult *res, const TrcAmb *model, TrcAmb **keep, RcErr *err)
{
    TrcRP *rp = rc_alloc(sizeof *rp);
    double w0 = rc_now(), c0 = rc_cpu_now();
    int rc = -1;
    memset(res, 0, sizeof *res);
    memset(img, 0, sizeof *img);
    if (!rp)
        return rc_fail(err, NULL, 0, "out of memory");
    if (setup(rp, ts, o, model, err) < 0)
        goto done;
    res->startup = rp->cnt;
    res->nsources = trc_rsrc_count(rp->src);
    img->xres = o->xres;
    img->yres = o->yres;
    img->pix = rc_alloc(sizeof(float) * 3 * (size_t)o->xres * (size_t)o->yres);
    if (!img->pix) {
        rc_fail(err, NULL, 0, "out of memory for a %dx%d picture", o->xres, o->yres);
        goto done;
    }
    if (cost)
        memset(cost, 0, sizeof(float) * (size_t)o->xres * (size_t)o->yres);
    Frame f = { rp, o->xres, o->yres, cost, img->pix,
                rp->price ? NULL : rp_draw_new(rp, o->xres, o->yres) };   /* pricing: no touch-up */
    TrcPixParams pp = { o->xres, o->yres, o->ps, o->pt, o->zbuf };
    long n = trc_pixsamp_frame(&pp, img->pix, pixel, f.draw ? bar : NULL, &f);
    rp_draw_free(f.draw);
    if (n < 0) {
        rc_fail(err, NULL, 0, "out of memory");
        goto done;
    }
    res->samples = n;
    if (rp->amb) {
        TrcAmbStats as;
        trc_amb_stats(rp->amb, &as);
        res->amb_records = as.records;
        res->amb_lookups = as.lookups;
        if (trc_amb_close(rp->amb, err) < 0)
            goto done;
    }
    res->cnt = rp->cnt;
    res->cached = rp->cnt_amb;
    res->potentials = rp->npot;
    res->potentials_cached = rp->npot_amb;
    if (keep) {
        *keep = rp->amb;
        rp->amb = NULL;
    }
    rc = 0;
done:
    teardown(rp);
    rc_free(rp);
    res->wall = rc_now() - w0;
    res->cpu = rc_cpu_now() - c0;
    if (rc < 0)
        trc_image_free(img);
    return rc;
}

int trc_rpict_render(const TrcScene *ts, const TrcROpts *o, TrcImage *img, float *cost,
                     TrcRPResult *res, RcErr *err)
{
    return frame(ts, o, img, cost, res, NULL, NULL, err);
}

int trc_rpict_render_keep(const TrcScene *ts, const TrcROpts *o, TrcImage *img,
                          TrcRPResult *res, TrcAmb **cache, RcErr *err)
{
    *cache = NULL;
    return frame(ts, o, img, NULL, res, NULL, cache, err);
}

int trc_rpict_price(const TrcScene *ts, const TrcROpts *o, const TrcAmb *model,
                    TrcRPResult *res, RcErr *err)
{
    TrcImage img;
    int rc = frame(ts, o, &img, NULL, res, model, NULL, err);
    trc_image_free(&img);
    return rc;
}

int64_t trc_rpict_samples_fixed(const TrcROpts *o)
{
    if (o->ps > 1 || o->xres <= 0 || o->yres <= 0)
        return -1;
    size_t n = (size_t)o->xres * (size_t)o->yres * 3;
    float *vals = rc_alloc(sizeof(float) * n);
    if (!vals)
        return -1;
    memset(vals, 0, sizeof(float) * n);
    TrcPixParams pp = { o->xres, o->yres, o->ps, o->pt, 0 };
    long count = trc_pixsamp_count(&pp, vals, NULL, 0);
    rc_free(vals);
    return count;
}

void trc_rpict_cache_free(TrcAmb *cache)
{
    trc_amb_free(cache);
}

/* A render's state for a list of rays (rtframe.c): the same start-up. */
int rp_setup(TrcRP *rp, const TrcScene *ts, const TrcROpts *o, RcErr *err)
{
    return setup(rp, ts, o, NULL, err);
}

void rp_teardown(TrcRP *rp)
{
    teardown(rp);
}
