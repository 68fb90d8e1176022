/*
** rtcalib.c — `raycost calibrate --rtrace PROGRAM`: the user's own rtrace
** timed on the built-in models with input rays made by fixed rules, each
** run counted with rtrace's ray policy, the constants fitted by rcalib.c.
**
**   raycost calibrate --rtrace PROGRAM [models ...] [-o FILE] [--json] [--quick]
**   raycost calibrate --rtrace PROGRAM --runs FILE [-o FILE] [--json]
**
** The inputs of a model, as test/ref/rtrace.sh makes them for the fixture
** scenes: a sensor grid (GRID x GRID points facing up over the middle 90 %
** of the scene's plan, at a quarter of its height: desk height in the
** rooms) for -I, and the rays of the model's view (VIEW x VIEW pixels,
** shrunk to its aspect) for plain radiance rays.
**
** The counts of a calibration run come from tracing the whole run with
** the policy (cal_rtrace_trace), not from the sampled prediction: the runs
** are small, and the fit should relate seconds to what was traced, not to
** a prediction's error.  A --runs job may be any size: it is predicted as
** `raycost estimate --rtrace` would (cal_rtrace_predict).
*/
#include "calibrate/rcalib.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#define GRID       32
#define GRID_QUICK 16
#define VIEW       48
#define VIEW_QUICK 32

/* Option sets and the input each is run on; --quick runs the first of each.
** The fourth has Honeybee's direct settings (-dt .5 -dc .25 -ds .5): many
** source samples, few of them tested with a shadow ray.  In the other sets
** the two come in about one ratio, so the fit could not tell their costs
** apart, and left the source samples of the fixture office's Honeybee-like
** job (52.9 M samples, 2.3 M shadow rays; 60 % of its time in direct()
** apart from the shadow rays' walks) priced at a tenth of their cost. */
static const struct { const char *opts, *input; int quick; } option_sets[] = {
    { "-I -ab 0", "grid", 1 },
    { "-I -ab 1", "grid", 1 },
    { "-I -ab 2 -ad 256 -as 64", "grid", 0 },
    { "-I -ab 1 -dt 0.5 -dc 0.25 -ds 0.5", "grid", 0 },
    { "-ab 0", "view", 1 },
    { "-ab 1 -ad 256 -as 64", "view", 0 },
};

/* rtrace's options from words (its defaults first), finished as rtrace would. */
static int options_from(TrcROpts *o, TrcRTOpts *rt, char **w, int n, RcErr *err)
{
    trc_ropts_default(o, TRC_RTRACE);
    trc_rtopts_default(rt);
    for (int i = 0; i < n; ) {
        int k = trc_rtrace_option(o, rt, n - i, w + i, err);
        if (k < 0)
            return -1;
        if (k == 0)
            return rc_fail(err, NULL, 0, "option '%s' is not one of rtrace's", w[i]);
        i += k;
    }
    if (trc_rtopts_finish(rt, o, err) < 0)
        return -1;
    return trc_ropts_finish(o, err);
}

/* The box of every object that has one. */
static int scene_box(OctTree *t, double lo[3], double hi[3], RcErr *err)
{
    int any = 0;
    for (int32_t i = 0; i < t->scene->nobj; i++) {
        double a[3], b[3];
        int k = oct_object_bbox(t, i, a, b, err);
        if (k < 0)
            return -1;
        for (int d = 0; k && d < 3; d++) {
            lo[d] = any && lo[d] < a[d] ? lo[d] : a[d];
            hi[d] = any && hi[d] > b[d] ? hi[d] : b[d];
        }
        any |= k;
    }
    return any ? 0 : rc_fail(err, NULL, 0, "the scene has no surfaces");
}

static int write_grid(const char *path, OctTree *t, int n, RcErr *err)
{
    double lo[3], hi[3];
    FILE *fp;
    if (scene_box(t, lo, hi, err) < 0)
        return -1;
    if (!(fp = fopen(path, "w")))
        return rc_fail(err, path, 0, "cannot write: %s", strerror(errno));
    double x0 = lo[0] + 0.05 * (hi[0] - lo[0]), y0 = lo[1] + 0.05 * (hi[1] - lo[1]);
    double dx = 0.9 * (hi[0] - lo[0]) / n, dy = 0.9 * (hi[1] - lo[1]) / n;
    double z = lo[2] + 0.25 * (hi[2] - lo[2]);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            fprintf(fp, "%.6g %.6g %.6g 0 0 1\n", x0 + (i + 0.5) * dx, y0 + (j + 0.5) * dy, z);
    return fclose(fp) == 0 ? 0 : rc_fail(err, path, 0, "write error");
}

static int write_view(const char *path, const char *view, int res, RcErr *err)
{
    TrcView v;
    FILE *fp;
    int xres = res, yres = res;
    if (cal_view_parse(&v, view, err) < 0)
        return -1;
    trc_view_resolution(&v, &xres, &yres);
    if (!(fp = fopen(path, "w")))
        return rc_fail(err, path, 0, "cannot write: %s", strerror(errno));
    for (int py = 0; py < yres; py++)
        for (int px = 0; px < xres; px++) {
            double org[3], dir[3];
            if (!trc_view_pixel_ray(&v, xres, yres, px, py, org, dir))
                continue;
            fprintf(fp, "%.6g %.6g %.6g %.6g %.6g %.6g\n", org[0], org[1], org[2], dir[0],
                    dir[1], dir[2]);
        }
    return fclose(fp) == 0 ? 0 : rc_fail(err, path, 0, "write error");
}

/* The input rays of a points file, as rtrace reads them. */
static long load_rays(const char *path, const TrcRTOpts *rt, double **rays, RcErr *err)
{
    FILE *fp = fopen(path, rt->inform == 'a' ? "r" : "rb");
    long n;
    if (!fp)
        return rc_fail(err, path, 0, "cannot open the input rays: %s", strerror(errno));
    n = cal_rtrace_read_rays(fp, rt, path, rays, err);
    fclose(fp);
    return n;
}

/* Counts of `rtrace OPTS < pts` on ts: traced whole or predicted. */
static int count_run(const TrcScene *ts, char **w, int nw, const char *pts, int whole,
                     RcalRun *r, RcErr *err)
{
    TrcROpts o;
    TrcRTOpts rt;
    CalRpictPred p;
    double *rays = NULL;
    long n;
    int rc;
    if (options_from(&o, &rt, w, nw, err) < 0 || (n = load_rays(pts, &rt, &rays, err)) < 0)
        return -1;
    rc = whole ? cal_rtrace_trace(ts, &o, &rt, rays, n, &p, err)
               : cal_rtrace_predict(ts, &o, &rt, rays, n, &p, err);
    rc_free(rays);
    if (rc < 0)
        return -1;
    rcal_set_counts(r, &p);
    r->xres = (int)(n < 2000000000L ? n : 2000000000L);
    return 0;
}

/* One run: `rtrace -h SET octree < input`, counted and timed. */
static int one_run(const RcalJob *j, const char *model, const char *oct, const TrcScene *ts,
                   int s, RcalRun *r, RcErr *err)
{
    char line[256], pts[600], *w[64], *argv[70];
    snprintf(line, sizeof line, "-h %s", option_sets[s].opts);
    snprintf(pts, sizeof pts, "%s/%s.%s.pts", j->dir, model, option_sets[s].input);
    int nw = rcal_split_words(line, w, 60);
    if (count_run(ts, w, nw, pts, 1, r, err) < 0)
        return -1;
    argv[0] = (char *)j->prog;
    memcpy(argv + 1, w, sizeof(char *) * (size_t)nw);
    argv[nw + 1] = (char *)oct;
    argv[nw + 2] = NULL;
    rcal_progress(j, "%s %s on the %s's %d rays", model, option_sets[s].opts,
                  option_sets[s].input, r->xres);
    if ((r->seconds = rcal_time_child(argv, pts, err)) < 0)
        return -1;
    snprintf(r->model, sizeof r->model, "%s", model);
    snprintf(r->opts, sizeof r->opts, "%s", option_sets[s].opts);
    snprintf(r->input, sizeof r->input, "%s", option_sets[s].input);
    return 0;
}

static int model_runs(const RcalJob *j, const char *model, const char *oct, const char *view,
                      OctTree *t, const TrcScene *ts, RcalRun *runs, int *n, RcErr *err)
{
    char grid[600], vw[600];
    snprintf(grid, sizeof grid, "%s/%s.grid.pts", j->dir, model);
    snprintf(vw, sizeof vw, "%s/%s.view.pts", j->dir, model);
    if (write_grid(grid, t, j->quick ? GRID_QUICK : GRID, err) < 0 ||
        write_view(vw, view, j->quick ? VIEW_QUICK : VIEW, err) < 0)
        return -1;
    if (j->inputs_only)
        return 0;
    for (size_t s = 0; s < sizeof option_sets / sizeof *option_sets && *n < RCAL_MAXRUNS; s++) {
        if (j->quick && !option_sets[s].quick)
            continue;
        if (one_run(j, model, oct, ts, (int)s, &runs[*n], err) < 0)
            return -1;
        ++*n;
    }
    return 0;
}

/* A --runs line: rtrace [options] octree < points. */
static int line_run(char **w, int nw, RcalRun *r, RcErr *err)
{
    int k = 1, rc = -1;
    const char *pts;
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    while (k < nw && w[k][0] != '<')
        k++;
    pts = k < nw ? (w[k][1] ? w[k] + 1 : k + 1 < nw ? w[k + 1] : NULL) : NULL;
    if (!pts || k < 2)
        return rc_fail(err, NULL, 0, "want: CPU-seconds rtrace [options] octree < points");
    const char *octp = w[k - 1], *base = strrchr(pts, '/');
    if (oct_read(&t, octp, 2, NULL, err) == 0 && (ts = trc_scene_new(t, err)) &&
        count_run(ts, w + 1, k - 2, pts, 0, r, err) == 0)
        rc = 0;
    trc_scene_free(ts);
    oct_free(t);
    snprintf(r->model, sizeof r->model, "%s", octp);
    snprintf(r->input, sizeof r->input, "%s", base ? base + 1 : pts);
    return rc;
}

const RcalRenderer rcal_rtrace = {
    "rtrace", 0, 12, "CPU-seconds rtrace [options] octree < points", model_runs, line_run
};

int cal_rtrace_main(int argc, char **argv)
{
    return rcal_main(&rcal_rtrace, argc, argv);
}
