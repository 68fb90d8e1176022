/*
** cli_trace.c — `raycost trace`: render a scene at low resolution with the
** mini tracer, every ray through the Radiance-exact walk, and report the
** cells, full cells and tests per ray, by ray kind and overall.
*/
#include "trace/trace.h"
#include "trace/scale.h"     /* trc_mpi_render: make MPI=1 (issue 11) */
#include "calibrate/calibrate.h"    /* the prediction printed beside the measurement */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
"usage: raycost trace --mini [view options] [-x X -y Y] [-ab N] [-ad N] [-lr N] [-lw W]\n"
"                     [-s seed] [-t threads] [-q] [-w] [--json] scene.oct|scene.rad\n"
"                     [-o out.hdr|out.ppm|out.png] [--cost-image cost.png|cost.hdr]\n"
"\n"
"The mini tracer (without --mini, raycost trace follows rpict; see\n"
"raycost trace -h).  Renders one ray per pixel (pixel centres) with a small\n"
"ray tracer whose every\n"
"ray -- primary, shadow, diffuse, specular, transmitted -- goes through the\n"
"Radiance-exact octree walk, and reports cells, full cells and tests per ray.\n"
"\n"
"view:  -vtv (perspective, default) | -vtl (parallel), -vp x y z, -vd x y z,\n"
"       -vu x y z, -vh deg, -vv deg, -vs s, -vl l, -vo fore, -va aft, -vf file\n"
"       (a view file: VIEW= line or rpict/rview command line)\n"
"-x -y  maximum resolution (default 512 512); one axis shrinks so pixels are\n"
"       square, as rpict does with -pa 1\n"
"-ab N  diffuse bounces (default 0)      -ad N  rays per diffuse hit (default 512)\n"
"-lr N  ray depth limit (default 7; 0 = none, capped at 64)\n"
"-lw W  do not spawn rays of weight below W (default 0.002)\n"
"-dt F  cull light sources as Radiance's -dt does (brightest first, stop when\n"
"       the rest is below F/weight; 0.05 is rpict's default); default 0: one\n"
"       shadow ray to every source at every hit\n"
"-s N   random seed (default 1): the same seed gives the same image and\n"
"       counts for any thread count\n"
"-t N   threads (default: all cores)     -q  no progress line\n"
"-w     no warnings                      --json  report as one JSON object\n"
"--no-predict  skip the prediction (rays, seconds) printed beside the measured\n"
"-o F   write the image: .hdr/.pic (Radiance RGBE, run-length), .unf (flat\n"
"       RGBE), .ppm (tone-mapped P6), .png (tone-mapped)\n"
"--cost-image F  write what each pixel's rays cost the walk (cells + tests, all\n"
"       kinds), false-coloured on a log scale with a legend: .png or .hdr\n"
"A .rad input is built in memory as oconv would (default -n 6 -r 16384).\n"
"Patterns and textures are ignored; see docs/trace.md for what is shaded how.\n";

typedef struct Opts {
    TrcView view;
    int    xres, yres, ab, ad, lr, nthreads, quiet, json;
    double lw, dt;
    uint64_t seed;
    const char *scene, *out;
    int    no_predict;              /* --no-predict */
    const struct CalTracePrediction *predicted;    /* made before rendering */
    const char *cost_image;         /* --cost-image FILE */
    const TrcCostScale *cost_scale; /* its scale, once written */
} Opts;

/* argv[i]'s integer value, from argv[i + 1]. */
static int int_arg(int argc, char **argv, int i, int lo, int hi, int *v, RcErr *err)
{
    if (rc_int_option(argv[i], i + 1 < argc ? argv[i + 1] : NULL, lo, hi, v, err) < 0) {
        rc_err_wrap(err, NULL, 0, "trace");
        return -1;
    }
    return 0;
}

static int parse(Opts *o, int argc, char **argv, RcErr *err)
{
    int i, k, t;
    memset(o, 0, sizeof *o);
    trc_view_default(&o->view);
    o->xres = o->yres = 512;
    o->ad = 512;
    o->lr = 7;
    o->lw = 2e-3;
    o->seed = 1;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-' || !a[1]) {
            if (o->scene)
                return rc_fail(err, NULL, 0, "trace: more than one scene ('%s', '%s')",
                               o->scene, a);
            o->scene = a;
            continue;
        }
        if ((k = trc_view_option(&o->view, argc - i, argv + i, err)) < 0)
            return -1;
        if (k > 0) {
            i += k - 1;
            continue;
        }
        if (!strcmp(a, "-x") || !strcmp(a, "-y")) {
            if (int_arg(argc, argv, i, 1, 16384, a[1] == 'x' ? &o->xres : &o->yres, err) < 0)
                return -1;
            i++;
        } else if (!strcmp(a, "-ab")) {
            if (int_arg(argc, argv, i, 0, 16, &o->ab, err) < 0)
                return -1;
            i++;
        } else if (!strcmp(a, "-ad")) {
            if (int_arg(argc, argv, i, 1, 1 << 20, &o->ad, err) < 0)
                return -1;
            i++;
        } else if (!strcmp(a, "-lr")) {
            if (int_arg(argc, argv, i, 0, 64, &o->lr, err) < 0)
                return -1;
            i++;
        } else if (!strcmp(a, "-t")) {
            if (int_arg(argc, argv, i, 1, 256, &o->nthreads, err) < 0)
                return -1;
            i++;
        } else if (!strcmp(a, "-s")) {
            if (int_arg(argc, argv, i, 0, 2147483647, &t, err) < 0)
                return -1;
            o->seed = (uint64_t)t;
            i++;
        } else if (!strcmp(a, "-lw")) {
            char *end;
            if (i + 1 >= argc)
                return rc_fail(err, NULL, 0, "trace: -lw needs a number");
            o->lw = strtod(argv[++i], &end);
            if (*end || !(o->lw >= 0 && o->lw < 1))
                return rc_fail(err, NULL, 0, "trace: -lw %s: want a number in [0, 1)", argv[i]);
        } else if (!strcmp(a, "-dt")) {
            char *end;
            if (i + 1 >= argc)
                return rc_fail(err, NULL, 0, "trace: -dt needs a number");
            o->dt = strtod(argv[++i], &end);
            if (*end || !(o->dt >= 0 && o->dt <= 1))
                return rc_fail(err, NULL, 0, "trace: -dt %s: want a number in [0, 1]", argv[i]);
        } else if (!strcmp(a, "-o")) {
            if (i + 1 >= argc)
                return rc_fail(err, NULL, 0, "trace: -o needs a file name");
            o->out = argv[++i];
        } else if (!strcmp(a, "--cost-image")) {
            if (i + 1 >= argc || !trc_cost_image_type_known(argv[i + 1]))
                return rc_fail(err, NULL, 0, "trace: --cost-image needs a .png or .hdr file");
            if (trc_mpi_render)     /* rows travel without their costs */
                return rc_fail(err, NULL, 0, "trace: --cost-image: not in the MPI build");
            o->cost_image = argv[++i];
        } else if (!strcmp(a, "--mini")) {
            continue;
        } else if (!strcmp(a, "--no-predict")) {
            o->no_predict = 1;
        } else if (!strcmp(a, "-q")) {
            o->quiet = 1;
        } else if (!strcmp(a, "-w")) {
            rc_set_warnings(0);
        } else if (!strcmp(a, "--json")) {
            o->json = 1;
        } else {
            return rc_fail(err, NULL, 0, "trace: unknown option %s (try -h)", a);
        }
    }
    if (!o->scene)
        return rc_fail(err, NULL, 0, "trace: no scene given (try -h)");
    if (o->out && !trc_image_type_known(o->out))
        return rc_fail(err, o->out, 0, "unknown image type (use .hdr, .pic, .unf, .ppm or .png)");
    return 0;
}

static int ends_with(const char *s, const char *e)
{
    size_t n = strlen(s), k = strlen(e);
    return n >= k && !strcmp(s + n - k, e);
}

/* The octree of the scene: read a .oct, or build one from scene text. */
OctTree *trc_load_octree(const char *path, RcErr *err)
{
    OctTree *t = NULL;
    if (!ends_with(path, ".oct")) {
        OctParams p;
        RadScene *sc = rad_scene_new(NULL);
        if (!sc) {
            rc_fail(err, NULL, 0, "memory limit reached");
            return NULL;
        }
        if (rad_read_input(sc, path, err) < 0) {
            rad_scene_free(sc);
            return NULL;
        }
        oct_params_default(&p);
        if (oct_build(&t, sc, &p, err) < 0)
            return NULL;
        return t;
    }
    if (oct_read(&t, path, 2, NULL, err) < 0)
        return NULL;
    return t;
}


static double per(int64_t a, int64_t n)
{
    return n ? (double)a / (double)n : 0.0;
}

static void json_kind(FILE *fp, const TrcKindCount *k)
{
    fprintf(fp, "{\"rays\": %lld, \"cells\": %lld, \"fullcells\": %lld, \"tests\": %lld, "
            "\"cells_per_ray\": %.6f, \"fullcells_per_ray\": %.6f, \"tests_per_ray\": %.6f}",
            (long long)k->rays, (long long)k->cells, (long long)k->fullcells,
            (long long)k->tests, per(k->cells, k->rays), per(k->fullcells, k->rays),
            per(k->tests, k->rays));
}

/* The prediction made before rendering, next to what was measured. */
static void predicted_text(FILE *fp, const CalTracePrediction *p, const TrcRenderResult *res,
                           const TrcKindCount *all)
{
    double rays = p->pred.rays.total;
    fprintf(fp, "  predicted before rendering: %.0f rays (measured %lld, %+.1f %%)", rays,
            (long long)all->rays, all->rays ? 100 * (rays - all->rays) / all->rays : 0.0);
    if (p->calibrated)
        fprintf(fp, ", %.3f s cpu (measured %.3f, %+.1f %%)\n", p->cpu_seconds, res->cpu,
                res->cpu > 0 ? 100 * (p->cpu_seconds - res->cpu) / res->cpu : 0.0);
    else
        fprintf(fp, "; no calibration for seconds (run 'raycost calibrate')\n");
}

static void report_json(FILE *fp, const Opts *o, const TrcRenderParams *rp,
                        const TrcRenderResult *res, int nsrc)
{
    TrcKindCount all;
    trc_counts_total(&res->cnt, &all);
    fprintf(fp, "{\"scene\": ");
    rc_json_fquote(fp, o->scene);
    fprintf(fp, ", \"xres\": %d, \"yres\": %d, \"ab\": %d, \"ad\": %d, \"lr\": %d, "
            "\"seed\": %llu, \"threads\": %d, \"sources\": %d,\n",
            rp->xres, rp->yres, o->ab, o->ad, o->lr, (unsigned long long)o->seed,
            res->nthreads, nsrc);
    fprintf(fp, " \"rays\": %lld, \"cells\": %lld, \"fullcells\": %lld, \"tests\": %lld,\n"
            " \"cells_per_ray\": %.6f, \"fullcells_per_ray\": %.6f, \"tests_per_ray\": %.6f,\n"
            " \"seconds\": %.6f, \"cpu_seconds\": %.6f, \"rays_per_second\": %.1f,\n"
            " \"by_kind\": {",
            (long long)all.rays, (long long)all.cells, (long long)all.fullcells,
            (long long)all.tests, per(all.cells, all.rays), per(all.fullcells, all.rays),
            per(all.tests, all.rays), res->wall, res->cpu,
            res->wall > 0 ? all.rays / res->wall : 0.0);
    for (int k = 0; k < TRC_NKINDS; k++) {
        fprintf(fp, "%s\n  \"%s\": ", k ? "," : "", trc_kind_name[k]);
        json_kind(fp, &res->cnt.k[k]);
    }
    fprintf(fp, "}");
    if (o->predicted)
        fprintf(fp, ",\n \"predicted\": {\"rays\": %.0f, \"calibrated\": %s, \"cpu_seconds\": %.6g}",
                o->predicted->pred.rays.total, o->predicted->calibrated ? "true" : "false",
                o->predicted->calibrated ? o->predicted->cpu_seconds : 0.0);
    if (o->cost_scale) {
        RcBuf b = { 0 };
        trc_cost_scale_json(&b, o->cost_scale);
        fprintf(fp, ",\n \"cost_image\": %s", b.s ? b.s : "null");
        rc_buf_free(&b);
    }
    fprintf(fp, "}\n");
}

static void text_row(FILE *fp, const char *name, const TrcKindCount *k)
{
    fprintf(fp, "  %-12s %12lld %10.4f %14.4f %10.4f\n", name, (long long)k->rays,
            per(k->cells, k->rays), per(k->fullcells, k->rays), per(k->tests, k->rays));
}

static void report_text(FILE *fp, const Opts *o, const TrcRenderParams *rp,
                        const TrcRenderResult *res, int nsrc)
{
    TrcKindCount all;
    trc_counts_total(&res->cnt, &all);
    fprintf(fp, "raycost trace: %s, %d x %d pixels, -ab %d -ad %d -lr %d -s %llu, "
            "%d light source%s, %d thread%s\n", o->scene, rp->xres, rp->yres, o->ab, o->ad,
            o->lr, (unsigned long long)o->seed, nsrc, nsrc == 1 ? "" : "s",
            res->nthreads, res->nthreads == 1 ? "" : "s");
    fprintf(fp, "  %-12s %12s %10s %14s %10s\n", "rays", "count", "cells/ray",
            "fullcells/ray", "tests/ray");
    for (int k = 0; k < TRC_NKINDS; k++)
        text_row(fp, trc_kind_name[k], &res->cnt.k[k]);
    text_row(fp, "all", &all);
    fprintf(fp, "  %.3f s wall, %.3f s cpu, %.0f rays/s\n", res->wall, res->cpu,
            res->wall > 0 ? all.rays / res->wall : 0.0);
    if (o->predicted)
        predicted_text(fp, o->predicted, res, &all);
    if (o->cost_scale)
        fprintf(fp, "  cost image: %s, cells + tests per pixel, log scale %g..%g, sum %.0f\n",
                o->cost_image, o->cost_scale->lo, o->cost_scale->hi, o->cost_scale->sum);
}

void trc_command_line(RcBuf *b, int argc, char **argv)
{
    rc_buf_puts(b, "raycost");
    for (int i = 0; i < argc; i++) {
        rc_buf_putc(b, ' ');
        rad_quote_word(b, argv[i]);
    }
}

static int run(const Opts *o, int argc, char **argv, RcErr *err)
{
    TrcShadeParams sp = { o->ab, o->ad, o->lr, o->lw };
    TrcRenderParams rp;
    TrcRenderResult res;
    TrcImage img = { 0, 0, NULL };
    static TrcCostScale cost_scale;
    TrcScene *ts = NULL;
    TrcStage *st = NULL;
    OctTree *t;
    int rc = -1;
    memset(&rp, 0, sizeof rp);
    rp.view = o->view;
    if (trc_view_setup(&rp.view, err) < 0)
        return -1;
    rp.xres = o->xres;
    rp.yres = o->yres;
    trc_view_resolution(&rp.view, &rp.xres, &rp.yres);
    rp.seed = o->seed;
    rp.nthreads = o->nthreads;
    rp.quiet = o->quiet;
    if (!(t = trc_load_octree(o->scene, err)))
        return -1;
    if (!(ts = trc_scene_new(t, err)) || !(st = trc_stage_new(ts, &sp, err)))
        goto done;
    trc_stage_set_dt(st, o->dt);
    if (!o->no_predict) {           /* before the render: the probe is not timed */
        static CalTracePrediction pred;
        if (cal_predict_trace(t, ts, &rp.view, rp.xres, rp.yres, o->ab, o->ad, o->lr, o->lw,
                              &pred, err) < 0)
            goto done;
        ((Opts *)o)->predicted = &pred;
    }
    if (trc_mpi_render) {           /* the MPI build; rank 0 alone reports */
        int root;
        if (trc_mpi_render(st, &rp, &img, &res, &root, err) < 0)
            goto done;
        if (!root) {
            rc = 0;
            goto done;
        }
    } else {
        if (o->cost_image
            && !(rp.cost = rc_calloc((size_t)rp.xres * rp.yres, sizeof *rp.cost))) {
            rc_fail(err, NULL, 0, "memory limit reached (cost image)");
            goto done;
        }
        if (trc_render(st, &rp, &img, &res, err) < 0)
            goto done;
    }
    if (o->out) {
        RcBuf cmd = { 0 };
        trc_command_line(&cmd, argc, argv);
        rc = trc_image_write(&img, o->out, &rp.view, cmd.s, 0, err);
        rc_buf_free(&cmd);
        if (rc < 0)
            goto done;
    }
    if (o->cost_image) {
        if (trc_cost_image_write(rp.cost, rp.xres, rp.yres, o->cost_image, NULL,
                                 &cost_scale, err) < 0)
            goto done;
        ((Opts *)o)->cost_scale = &cost_scale;
    }
    if (o->json)
        report_json(stdout, o, &rp, &res, trc_stage_nsources(st));
    else
        report_text(stdout, o, &rp, &res, trc_stage_nsources(st));
    rc = 0;
done:
    rc_free(rp.cost);
    trc_image_free(&img);
    trc_stage_free(st);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

/* `raycost trace --mini ...`: the mini tracer (cli_rpict.c hands over). */
int trc_mini_main(int argc, char **argv)
{
    Opts o;
    RcErr err = { 0 };
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            fputs(usage_text, stdout);
            return 0;
        }
    if (parse(&o, argc, argv, &err) < 0 || run(&o, argc, argv, &err) < 0)
        return trc_command_failed("raycost", &err);
    return 0;
}
