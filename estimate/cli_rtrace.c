/*
** cli_rtrace.c — `raycost estimate --rtrace [rtrace options] scene.oct
** [--points FILE | < rays]`: the rays by kind, ambient records, cells and
** tests per ray of the rtrace job those options and rays make, predicted
** from two samples of the rays (calibrate/rtpredict.c), and its CPU time
** from this machine's rtrace calibration (raycost calibrate --rtrace).
** Without one, the rpict calibration stands in, with a warning: rtrace and
** rpict share the ray code, so a walk, a cell, a test and a record cost
** about the same in both, but rtrace's own start-up and input are not in it.
*/
#include "estimate/render.h"

#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
"usage: raycost estimate --rtrace [rtrace options] [-c calib.json] [--json] [-q]\n"
"                        [-s seed] [--points FILE] scene.oct|scene.rad [< rays]\n"
"\n"
"Predicts the rays (by kind), ambient records, cells and tests per ray of\n"
"`rtrace [options] scene.oct < rays` (one process: one ambient cache for all\n"
"the rays), from two evenly spread samples of the rays traced with\n"
"rtrace's ray policy; and its CPU seconds when the calibration file has\n"
"rtrace constants (raycost calibrate --rtrace rtrace), or else rpict's\n"
"(raycost calibrate --rpict rpict; with a warning).  rtrace's options as\n"
"for `raycost trace --rtrace -h`; -I for sensor grids.\n";

/* The time constants used and whose they are. */
typedef struct Calib {
    CalRpictFit f;
    const char *from;           /* "rtrace", or "rpict" standing in */
    char path[1024];
} Calib;

typedef struct Args {
    TrcROpts    o;
    TrcRTOpts   rt;
    const char *scene, *points, *calib;
    int         json;
} Args;

static int own_option(Args *a, int argc, char **argv, int *i, RcErr *err)
{
    const char *s = argv[*i];
    int k = trc_common_option(argc, argv, i, &a->json, &a->o.seed, err);
    if (k != 0)
        return k;
    if (!strcmp(s, "--rtrace")) {
        /* the mode */
    } else if (!strcmp(s, "--points") || !strcmp(s, "-c")) {
        if (*i + 1 >= argc)
            return rc_fail(err, NULL, 0, "%s needs a file name", s);
        *(!strcmp(s, "-c") ? &a->calib : &a->points) = argv[++*i];
    } else {
        return 0;
    }
    return 1;
}

static int own_cb(void *ctx, int argc, char **argv, int *i, RcErr *err)
{
    return own_option(ctx, argc, argv, i, err);
}

static int parse(Args *a, int argc, char **argv, RcErr *err)
{
    memset(a, 0, sizeof *a);
    return trc_rtrace_args(&a->o, &a->rt, &a->scene, argc, argv, own_cb, a, err);
}

static double per(double a, double n) { return n > 0 ? a / n : 0.0; }

static void report_json(FILE *fp, const Args *a, const CalRpictPred *p, const Calib *c,
                        double cpu, const double range[2])
{
    const CalRpictFit *f = &c->f;
    fprintf(fp, "{\"scene\": ");
    rc_json_fquote(fp, a->scene);
    fprintf(fp, ",\n  \"render\": {\"renderer\": \"rtrace\", \"mode\": \"%s\", \"input_rays\": %.0f, "
            "\"sources\": %d, \"rays\": %.6g, \"rays_by_kind\": {",
            a->rt.castonly ? "cast" : a->o.irrad_point ? "irradiance" : "radiance",
            p->samples, p->nsources, p->total);
    for (int k = 0; k < TRC_NKINDS; k++)
        fprintf(fp, "%s\"%s\": %.6g", k ? ", " : "", trc_kind_name[k], p->rays[k]);
    fprintf(fp, "}, \"startup_rays\": %.6g, \"ambient_records\": %.6g, \"record_growth\": %.4g, "
            "\"samples\": [%.0f, %.0f], \"cells_per_ray\": %.6g, \"tests_per_ray\": %.6g, "
            "\"exact\": %s, \"estimate_seconds\": %.6g, \"calibrated\": %s",
            p->startup, p->records, p->record_growth, p->pass_pixels[0], p->pass_pixels[1],
            per(p->cells, p->total), per(p->tests, p->total), p->exact ? "true" : "false",
            p->estimate_seconds, f->ok ? "true" : "false");
    if (f->ok) {
        fprintf(fp, ", \"cpu_seconds\": %.6g, \"cpu_seconds_range\": [%.6g, %.6g], "
                "\"core_hours\": %.6g, \"calibration\": {\"renderer\": ", cpu, range[0], range[1],
                cpu / 3600);
        rc_json_fquote(fp, f->renderer);
        fprintf(fp, ", \"machine\": ");
        rc_json_fquote(fp, f->machine);
        fprintf(fp, ", \"from\": \"%s\", \"loo_mape\": %.4g", c->from, f->loo_mape);
        if (strcmp(c->from, "rtrace"))
            fprintf(fp, ", \"warning\": \"no rtrace calibration: rpict's constants used\"");
        fprintf(fp, "}");
    }
    fprintf(fp, "}\n}\n");
}

static void report_text(FILE *fp, const Args *a, const CalRpictPred *p, const Calib *c,
                        double cpu, const double range[2])
{
    const CalRpictFit *f = &c->f;
    fprintf(fp, "render prediction: rtrace over %.0f input rays of %s (%s; -ab %d -aa %g "
            "-ad %d -as %d -dt %g -ds %g)\n", p->samples, a->scene,
            a->rt.castonly ? "cast only" : a->o.irrad_point ? "irradiance, -I" : "radiance",
            a->o.ab, a->o.aa, a->o.ad, a->o.as, a->o.dt, a->o.ds);
    fprintf(fp, "  light sources      %d (virtual ones included)\n", p->nsources);
    for (int k = 0; k < TRC_NKINDS; k++)
        fprintf(fp, "  %-18s %14.0f\n", trc_kind_name[k], p->rays[k]);
    fprintf(fp, "  %-18s %14.0f  (%.0f start-up)\n", "all rays", p->total, p->startup);
    fprintf(fp, "  per ray            %.3f cells, %.3f tests\n", per(p->cells, p->total),
            per(p->tests, p->total));
    fprintf(fp, "  ambient records    %.0f", p->records);
    if (!p->exact && a->o.ab > 0 && a->o.aa > 1e-6)
        fprintf(fp, " (records ~ rays^%.2f, from samples of %.0f and %.0f rays)",
                p->record_growth, p->pass_pixels[0], p->pass_pixels[1]);
    fprintf(fp, "%s\n", p->exact ? " (all rays traced: exact for raycost)" : "");
    if (f->ok)
        fprintf(fp, "  time               %.4g s CPU (range %.3g..%.3g s), from the %s "
                "calibration of %s (%s)\n", cpu, range[0], range[1], c->from, f->renderer,
                f->machine);
    else
        fprintf(fp, "  time               unknown: no rtrace calibration in %s (run "
                "'raycost calibrate --rtrace rtrace')\n", c->path);
    if (f->ok && strcmp(c->from, "rtrace"))
        fprintf(fp, "                     (no rtrace calibration in %s: rpict's constants "
                "stand in; run 'raycost calibrate --rtrace rtrace')\n", c->path);
    fprintf(fp, "  this estimate took %.3g s\n", p->estimate_seconds);
}

/* rtrace's constants, else rpict's standing in (with a warning). */
static int load_calib(const Args *a, Calib *c, RcErr *err)
{
    int k;
    memset(c, 0, sizeof *c);
    if (a->calib)
        snprintf(c->path, sizeof c->path, "%s", a->calib);
    else
        cal_default_path(c->path, sizeof c->path);
    c->from = "rtrace";
    if ((k = cal_renderer_load(c->path, "rtrace", &c->f, err)) != 0)
        return k;
    c->from = "rpict";
    if ((k = cal_rpict_load(c->path, &c->f, err)) > 0)
        rc_warn(c->path, 0, "no rtrace calibration: the time is from rpict's constants "
                "(run 'raycost calibrate --rtrace rtrace')");
    return k;
}

static int run(const Args *a, RcErr *err)
{
    FILE *fp = stdin;
    double *rays = NULL, cpu = 0, range[2] = { 0, 0 };
    long n;
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    CalRpictPred p;
    Calib c;
    int rc = -1;
    if (load_calib(a, &c, err) < 0)
        return -1;
    if (a->points && !(fp = fopen(a->points, a->rt.inform == 'a' ? "r" : "rb")))
        return rc_fail(err, a->points, 0, "cannot open the points");
    n = cal_rtrace_read_rays(fp, &a->rt, a->points ? a->points : "<stdin>", &rays, err);
    if (fp != stdin)
        fclose(fp);
    if (n < 0)
        return -1;
    if ((t = trc_load_octree(a->scene, err)) && (ts = trc_scene_new(t, err)) &&
        cal_rtrace_predict(ts, &a->o, &a->rt, rays, n, &p, err) == 0) {
        if (c.f.ok)
            cal_rpict_seconds(&c.f, &p, &cpu, range);
        if (a->json)
            report_json(stdout, a, &p, &c, cpu, range);
        else
            report_text(stdout, a, &p, &c, cpu, range);
        rc = 0;
    }
    rc_free(rays);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

int est_rtrace_main(int argc, char **argv)
{
    Args a;
    RcErr err = { 0 };
    if (trc_usage_shown(argc, argv, usage_text))
        return 0;
    if (parse(&a, argc, argv, &err) < 0 || run(&a, &err) < 0)
        return trc_command_failed("raycost estimate", &err);
    return 0;
}
