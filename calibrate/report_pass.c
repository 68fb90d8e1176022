/*
** report_pass.c — what the quote measures rather than predicts: a
** low-resolution pass of the quoted render (the same options but the
** resolution, rendered by rpict's ray policy or by the mini tracer) with
** each pixel's cost, and the costliest regions of the octree from the
** cost map.
*/
#include <stdlib.h>
#include <string.h>

#include "calibrate/report.h"

#define PASS_MIN_SIDE   8
#define PROBE_SIDE      16      /* rpict's first pass, which prices the others */
#define COST_MAP_RAYS   4096    /* raycost estimate --cost-map's default */

/* The pass's size: the quoted view's aspect, at most pass_max on a side,
** smaller while rpp rays a pixel would take it past the budget (an -ab 2
** render costs thousands of rays a pixel), not below minside. */
static int pass_size(Report *r, TrcROpts *po, double rpp, int minside, RcErr *err)
{
    const EstRenderOpts *o = &r->render;
    int side = r->pass_max;
    for (;;) {
        r->pass_side = r->pass_x = r->pass_y = side;
        if (r->mini)
            trc_view_resolution(&o->view, &r->pass_x, &r->pass_y);
        else {
            *po = o->ro;
            po->xres = po->yres = side;
            if (trc_ropts_finish(po, err) < 0)
                return -1;
            r->pass_x = po->xres;
            r->pass_y = po->yres;
        }
        if ((double)r->pass_x * r->pass_y * rpp <= r->pass_budget || side <= minside)
            return 0;
        side = side * 3 / 4 > minside ? side * 3 / 4 : minside;
    }
}

/* Run write(fp) into a scratch file and append the bytes to b in base64. */
static int to_base64(RcBuf *b, int (*write)(void *ctx, FILE *fp), void *ctx, RcErr *err)
{
    FILE *fp = tmpfile();
    unsigned char *d;
    long n;
    if (!fp)
        return rc_fail(err, NULL, 0, "cannot make a scratch file for the pictures");
    if (write(ctx, fp) < 0 || fflush(fp) != 0 || (n = ftell(fp)) < 0) {
        fclose(fp);
        return rc_fail(err, NULL, 0, "cannot write the pictures");
    }
    rewind(fp);
    if (!(d = rc_alloc((size_t)n + 1))) {
        fclose(fp);
        return rc_fail(err, NULL, 0, "memory limit reached (pictures)");
    }
    if (fread(d, 1, (size_t)n, fp) != (size_t)n) {
        rc_free(d);
        fclose(fp);
        return rc_fail(err, NULL, 0, "cannot read the pictures back");
    }
    fclose(fp);
    rpt_base64(b, d, (size_t)n);
    rc_free(d);
    return 0;
}

typedef struct PassOut {
    const TrcImage *img;
    const float    *cost;
    TrcCostScale   *scale;
    RcErr          *err;
} PassOut;

static int write_picture(void *ctx, FILE *fp)
{
    return trc_png_write(((PassOut *)ctx)->img, fp);
}

static int write_cost(void *ctx, FILE *fp)
{
    PassOut *p = ctx;
    return trc_cost_image_fwrite(p->cost, p->img->xres, p->img->yres, fp, 0, NULL, p->scale,
                                 p->err);
}

/* The pass by the mini tracer (raycost trace --mini's defaults but the size). */
static int pass_mini(Report *r, TrcScene *ts, TrcImage *img, float *cost, RcErr *err)
{
    const EstRender *q = &r->render.p;
    TrcShadeParams sp = { q->ab, q->ad, q->lr, q->lw };
    TrcRenderParams rp;
    TrcRenderResult res;
    TrcStage *st;
    int rc;
    memset(&rp, 0, sizeof rp);
    rp.view = r->render.view;
    rp.xres = r->pass_x;
    rp.yres = r->pass_y;
    rp.seed = 1;                /* raycost trace's default */
    rp.quiet = 1;
    rp.cost = cost;
    if (!(st = trc_stage_new(ts, &sp, err)))
        return -1;
    rc = trc_render(st, &rp, img, &res, err);
    trc_stage_free(st);
    r->pass_cnt = res.cnt;
    r->pass_cpu = res.cpu;
    return rc;
}

/* The pass by rpict's ray policy: its options but the size, and no
** ambient file (the pass must not write, nor read, the render's). */
static int pass_rpict(Report *r, TrcScene *ts, TrcROpts *po, TrcImage *img, float *cost,
                      RcErr *err)
{
    TrcRPResult res;
    po->af[0] = '\0';
    if (trc_rpict_render(ts, po, img, cost, &res, err) < 0)
        return -1;
    r->pass_cnt = res.cnt;
    r->pass_startup = res.startup;
    r->pass_cpu = res.cpu;
    return 0;
}

/* One rpict pass of side s (at most) into *img and *cost (rc_alloc'ed). */
static int rpict_side(Report *r, TrcScene *ts, TrcROpts *po, int s, TrcImage *img,
                      float **cost, RcErr *err)
{
    int pside = r->pass_max;
    r->pass_max = s;
    if (pass_size(r, po, 0, s, err) < 0) {
        r->pass_max = pside;
        return -1;
    }
    r->pass_max = pside;
    if (!(*cost = rc_calloc((size_t)r->pass_x * r->pass_y, sizeof **cost)))
        return rc_fail(err, NULL, 0, "memory limit reached (pass)");
    return pass_rpict(r, ts, po, img, *cost, err);
}

static int64_t pass_rays(const Report *r)
{
    int64_t n = 0;
    for (int k = 0; k < TRC_NKINDS; k++)
        n += r->pass_cnt.k[k].rays;
    return n;
}

/* rpict's pass: its rays a pixel vary with the size (the ambient cache
** holds more records a pixel in a small picture), so a first small pass
** prices the pixel, and the pass is that one unless a larger one fits
** the budget at that price (an upper bound: a pixel costs less in a
** larger picture). */
static int rpict_pass(Report *r, TrcScene *ts, TrcImage *img, float **cost, RcErr *err)
{
    TrcROpts po;
    int probe = r->pass_max < PROBE_SIDE ? r->pass_max : PROBE_SIDE;
    double rpp;
    if (rpict_side(r, ts, &po, probe, img, cost, err) < 0)
        return -1;
    rpp = (double)pass_rays(r) / ((double)r->pass_x * r->pass_y);
    if (r->pass_max <= probe)
        return 0;
    if (pass_size(r, &po, rpp, probe, err) < 0)
        return -1;
    if (r->pass_side <= probe)
        return 0;                   /* the probe is the pass (pass_x, pass_y its size) */
    trc_image_free(img);
    rc_free(*cost);
    *cost = NULL;
    return rpict_side(r, ts, &po, r->pass_side, img, cost, err);
}

int rpt_pass(Report *r, RcErr *err)
{
    TrcImage img = { 0, 0, NULL };
    TrcROpts po;
    TrcScene *ts = NULL;
    float *cost = NULL;
    int rc = -1;
    if (!(ts = trc_scene_new(r->tree, err)))
        goto done;
    if (r->mini) {
        double npix = (double)r->q.xres * r->q.yres;
        if (pass_size(r, &po, npix > 0 && r->q.total > 0 ? r->q.total / npix : 1,
                      PASS_MIN_SIDE, err) < 0)
            goto done;
        if (!(cost = rc_calloc((size_t)r->pass_x * r->pass_y, sizeof *cost))) {
            rc_fail(err, NULL, 0, "memory limit reached (pass)");
            goto done;
        }
        if (pass_mini(r, ts, &img, cost, err) < 0)
            goto done;
    } else if (rpict_pass(r, ts, &img, &cost, err) < 0)
        goto done;
    {
        PassOut out = { &img, cost, &r->cost_scale, err };
        if (to_base64(&r->png_picture, write_picture, &out, err) < 0
            || to_base64(&r->png_cost, write_cost, &out, err) < 0)
            goto done;
    }
    rc = 0;
done:
    trc_image_free(&img);
    rc_free(cost);
    trc_scene_free(ts);
    return rc;
}

/* ---- the costliest regions ------------------------------------------------ */

static int by_load(const void *a, const void *b)
{
    double x = ((const EstCell *)a)->load, y = ((const EstCell *)b)->load;
    return x < y ? 1 : x > y ? -1 : 0;
}

int rpt_regions(Report *r, RcErr *err)
{
    EstCostMap m;
    memset(&m, 0, sizeof m);
    if (est_costmap_build(r->tree, r->region_depth, &m, err) < 0
        || est_costmap_blocked(r->tree, &m, COST_MAP_RAYS, err) < 0) {
        est_costmap_free(&m);
        return -1;
    }
    r->nrows = m.ncell;
    qsort(m.cell, (size_t)m.ncell, sizeof *m.cell, by_load);
    for (long i = 0; i < m.ncell && r->nregion < RPT_MAXREGIONS; i++) {
        RptRegion *g = &r->region[r->nregion];
        if (!(m.cell[i].load > 0))
            break;
        g->cell = m.cell[i];
        g->share = m.load > 0 ? m.cell[i].load / m.load : 0;
        r->nregion++;
    }
    est_costmap_free(&m);
    return 0;
}

void rpt_locate(Report *r)
{
    const TrcView *v = r->mini ? &r->render.view : &r->render.ro.view;
    for (int i = 0; i < r->nregion; i++) {
        RptRegion *g = &r->region[i];
        double c[3];
        for (int k = 0; k < 3; k++)
            c[k] = g->cell.org[k] + 0.5 * g->cell.size;
        g->seen = trc_view_locate(v, c, &g->x, &g->y)
                  && g->x >= 0 && g->x <= 1 && g->y >= 0 && g->y <= 1;
    }
}

/* ---- views: the current one and the others -------------------------------- */

void rpt_view_save(Report *r, int i)
{
    RptView *v = &r->views[i];
    snprintf(v->name, sizeof v->name, "%s", r->view_name);
    v->render = r->render;
    memcpy(v->render_args, r->render_args, sizeof v->render_args);
    v->q = r->q;
    v->pass_side = r->pass_side;
    v->pass_x = r->pass_x;
    v->pass_y = r->pass_y;
    v->pass_cnt = r->pass_cnt;
    v->pass_startup = r->pass_startup;
    v->pass_cpu = r->pass_cpu;
    v->cost_scale = r->cost_scale;
    v->png_cost = r->png_cost;          /* the view owns the pictures now */
    v->png_picture = r->png_picture;
    memset(&r->png_cost, 0, sizeof r->png_cost);
    memset(&r->png_picture, 0, sizeof r->png_picture);
    for (int k = 0; k < r->nregion; k++) {
        v->seen[k] = r->region[k].seen;
        v->rx[k] = r->region[k].x;
        v->ry[k] = r->region[k].y;
    }
}

/* Back into the current fields; the pictures are lent, not given back. */
void rpt_view_load(Report *r, int i)
{
    const RptView *v = &r->views[i];
    snprintf(r->view_name, sizeof r->view_name, "%s", v->name);
    r->render = v->render;
    memcpy(r->render_args, v->render_args, sizeof r->render_args);
    r->q = v->q;
    r->pass_side = v->pass_side;
    r->pass_x = v->pass_x;
    r->pass_y = v->pass_y;
    r->pass_cnt = v->pass_cnt;
    r->pass_startup = v->pass_startup;
    r->pass_cpu = v->pass_cpu;
    r->cost_scale = v->cost_scale;
    r->png_cost = v->png_cost;
    r->png_picture = v->png_picture;
    for (int k = 0; k < r->nregion; k++) {
        r->region[k].seen = v->seen[k];
        r->region[k].x = v->rx[k];
        r->region[k].y = v->ry[k];
    }
    if (r->nview > 1)
        snprintf(r->prefix, sizeof r->prefix, "view%d_", i + 1);
    else
        r->prefix[0] = '\0';
}
