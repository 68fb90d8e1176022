/*
** cli.c — `raycost calibrate`: measure this machine, fit α and β.
**
**   raycost calibrate [models ...] [-n 4,6,10] [-x X -y Y] [-ab N] [-ad N]
**                     [-t N] [-o calib.json] [--no-save] [--json]
**   raycost calibrate --runs runs.csv [--dir D] [-o calib.json] [--json]
**
** The first form renders each built-in model (default: all five) with
** `raycost trace` at low resolution for each -n and times it; the second
** takes timings measured elsewhere (Radiance's rpict, say) and fits the
** same constants from them.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calibrate/calibrate.h"
#include "models/models.h"

#define MAXRUNS 256

typedef struct Args {
    const char *models[16];
    int    nmodels;
    int    nlist[8], nn;
    int    xres, yres, ab, ad, lr, nthreads;
    double scale;
    const char *out, *runs, *dir;
    int    save, json, quiet;
} Args;

static int usage(FILE *fp)
{
    fprintf(fp,
"usage: raycost calibrate [models ...] [-n 4,6,10] [-x X -y Y] [-ab N] [-ad N]\n"
"                         [-t N] [-s scale] [-o calib.json] [--no-save] [--json]\n"
"       raycost calibrate --runs runs.csv [--dir D] [-o calib.json] [--json]\n"
"       raycost calibrate --rpict PROGRAM [models ...] [--quick] [-o FILE] [--json]\n"
"       raycost calibrate --rpict PROGRAM --runs renders.txt [-o FILE] [--json]\n"
"\n"
"With --rpict: times your rpict (a path, or a name found on PATH) on the\n"
"built-in models at -ab 0, -ab 1 and -ab 1 -aa 0 -ad 64 -as 0 -ps 1, at 64x64\n"
"and 128x128 (--quick: fewer), counts each run's rays with rpict's ray policy\n"
"and fits CPU s = c0 + c_ray*rays + c_cell*cells + c_test*tests +\n"
"c_record*records; --runs takes lines 'CPU-SECONDS rpict OPTIONS OCTREE' of\n"
"renders you timed instead.  raycost estimate then answers in rpict's time.\n"
"\n"
"       raycost calibrate --rtrace PROGRAM [models ...] [--quick] [-o FILE] [--json]\n"
"       raycost calibrate --rtrace PROGRAM --runs jobs.txt [-o FILE] [--json]\n"
"\n"
"With --rtrace: the same for your rtrace, on each model's sensor grid (-I\n"
"-ab 0, 1, 2) and view rays (-ab 0, 1); --runs takes lines\n"
"'CPU-SECONDS rtrace OPTIONS OCTREE < POINTS'.  The constants are kept\n"
"beside rpict's; raycost estimate --rtrace answers in rtrace's time.\n"
"\n"
"Fits this machine's constants of the paper's eq 8, time per ray =\n"
"alpha*Ct + beta*mCt, by least squares (weighted for relative error), and\n"
"the measured-counts form a*cells + b*tests.  The first form renders each\n"
"built-in model (default: all five, at scale 0.5) with raycost trace for\n"
"each -n (default 4,6,10) at -x 64 -y 64 -ab 1 -ad 16 on one thread and\n"
"times the CPU seconds per ray.  The second reads timings measured with\n"
"the renderer you use (columns: octree, seconds, rays; optional ab, n,\n"
"cells_per_ray, tests_per_ray; see docs/calibration.md); octree paths are\n"
"relative to --dir (default: the file's directory).\n"
"Prints alpha, beta, R^2, residuals per run and the leave-one-model-out\n"
"error, and saves the fit (default $RAYCOST_CALIB, else\n"
"~/.config/raycost/calib.json) for estimate and trace to use.\n");
    return fp == stdout ? 0 : 2;
}

static int parse_nlist(Args *a, const char *s)
{
    char buf[128], *tok, *save = NULL;
    snprintf(buf, sizeof buf, "%s", s);
    a->nn = 0;
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *end;
        long v = strtol(tok, &end, 10);
        if (*end || v < 1 || v > 511 || a->nn >= 8)
            return -1;
        a->nlist[a->nn++] = (int)v;
    }
    return a->nn ? 0 : -1;
}

/* argv[*i]'s integer value, from the next word (consumed). */
static int int_opt(int argc, char **argv, int *i, int lo, int hi, int *v, RcErr *err)
{
    const char *opt = argv[*i], *word = *i + 1 < argc ? argv[++*i] : NULL;
    return rc_int_option(opt, word, lo, hi, v, err) < 0;
}

static int parse_args(Args *a, int argc, char **argv)
{
    int i;
    memset(a, 0, sizeof *a);
    a->xres = a->yres = 64;
    a->ab = 1;
    a->ad = 16;
    a->lr = 7;
    a->nthreads = 1;
    a->scale = 0.5;
    a->save = 1;
    a->nlist[0] = 4, a->nlist[1] = 6, a->nlist[2] = 10, a->nn = 3;
    for (i = 1; i < argc; i++) {
        const char *s = argv[i];
        int bad = 0;
        RcErr err = { .msg = "" };
        if (!strcmp(s, "-h") || !strcmp(s, "--help"))
            return 1;
        else if (!strcmp(s, "-n"))
            bad = i + 1 >= argc || parse_nlist(a, argv[++i]) < 0;
        else if (!strcmp(s, "-x"))
            bad = int_opt(argc, argv, &i, 1, 8192, &a->xres, &err);
        else if (!strcmp(s, "-y"))
            bad = int_opt(argc, argv, &i, 1, 8192, &a->yres, &err);
        else if (!strcmp(s, "-ab"))
            bad = int_opt(argc, argv, &i, 0, 8, &a->ab, &err);
        else if (!strcmp(s, "-ad"))
            bad = int_opt(argc, argv, &i, 1, 4096, &a->ad, &err);
        else if (!strcmp(s, "-lr"))
            bad = int_opt(argc, argv, &i, 0, 64, &a->lr, &err);
        else if (!strcmp(s, "-t"))
            bad = int_opt(argc, argv, &i, 1, 256, &a->nthreads, &err);
        else if (!strcmp(s, "-s")) {
            char *end;
            bad = i + 1 >= argc;
            if (!bad) {
                a->scale = strtod(argv[++i], &end);
                bad = *end || a->scale < MDL_MIN_SCALE || a->scale > MDL_MAX_SCALE;
            }
        } else if (!strcmp(s, "-o") || !strcmp(s, "-c")) {
            bad = i + 1 >= argc;
            if (!bad)
                a->out = argv[++i];
        } else if (!strcmp(s, "--runs") || !strcmp(s, "--dir")) {
            bad = i + 1 >= argc;
            if (!bad)
                *(s[2] == 'r' ? &a->runs : &a->dir) = argv[++i];
        } else if (!strcmp(s, "--no-save"))
            a->save = 0;
        else if (!strcmp(s, "--json"))
            a->json = 1;
        else if (!strcmp(s, "-q"))
            a->quiet = 1;
        else if (s[0] == '-') {
            fprintf(stderr, "raycost calibrate: unknown option '%s'\n", s);
            return -1;
        } else if (mdl_paper_count(s) < 0) {
            fprintf(stderr, "raycost calibrate: '%s' is not a built-in model "
                    "(raycost model -l lists them; use --runs for your own timings)\n", s);
            return -1;
        } else if (a->nmodels < 16)
            a->models[a->nmodels++] = s;
        if (bad) {
            if (err.msg[0])
                fprintf(stderr, "raycost calibrate: %s\n", err.msg);
            else
                fprintf(stderr, "raycost calibrate: %s needs a valid value\n", s);
            return -1;
        }
    }
    if (a->nmodels == 0 && a->runs == NULL) {
        const char *const *nm = mdl_names();
        while (*nm && a->nmodels < 16)
            a->models[a->nmodels++] = *nm++;
    }
    return 0;
}

/* --runs: the estimate of each run's octree. */
static int estimate_runs(const Args *a, CalRun *runs, int n, RcErr *err)
{
    char dir[1024], path[2048];
    const char *slash = strrchr(a->runs, '/');
    int i;
    if (a->dir)
        snprintf(dir, sizeof dir, "%s", a->dir);
    else if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - a->runs), a->runs);
    else
        snprintf(dir, sizeof dir, ".");
    for (i = 0; i < n; i++) {
        OctTree *t = NULL;
        EstOptions eo;
        EstResult er = { 0 };    /* est_run reads er.machine */
        if (runs[i].path[0] == '/')
            snprintf(path, sizeof path, "%s", runs[i].path);
        else
            snprintf(path, sizeof path, "%s/%s", dir, runs[i].path);
        if (oct_read(&t, path, 2, NULL, err) < 0) {
            rc_err_wrap(err, a->runs, i + 2, "run %d", i + 1);
            return -1;
        }
        est_options_default(&eo);
        if (est_run(t, &eo, &er, err) < 0) {
            oct_free(t);
            return -1;
        }
        runs[i].ct = er.ct.ct;
        runs[i].mct = er.mct;
        oct_free(t);
    }
    return 0;
}

static void print_text(const CalRun *r, int n, const CalFit *f, const char *saved)
{
    int i;
    printf("  %-12s %3s %3s %8s %8s %9s %9s %12s %12s %7s\n", "model", "n", "ab", "Ct", "mCt",
           "cells/ray", "tests/ray", "s/ray", "predicted", "resid");
    for (i = 0; i < n; i++)
        printf("  %-12s %3d %3d %8.3f %8.3f %9.3f %9.3f %12.4g %12.4g %+6.1f%%\n", r[i].model,
               r[i].n, r[i].ab, r[i].ct, r[i].mct, r[i].cells, r[i].tests, r[i].spr,
               r[i].pred_spr, r[i].spr > 0 ? 100 * (r[i].pred_spr - r[i].spr) / r[i].spr : 0);
    printf("\nalpha = %.4g s per unit Ct, beta = %.4g s per unit mCt (eq 8)\n", f->alpha, f->beta);
    printf("R^2 = %.4f over %d runs; leave-one-model-out error %.1f %%\n", f->r2, f->nruns,
           f->loo_mape);
    if (f->a_cells > 0 || f->b_tests > 0)
        printf("measured-counts form: %.4g s per ray + %.4g s per cell + %.4g s per test "
               "(R^2 = %.4f, leave-one-model-out %.1f %%)\n", f->c_ray,
               f->a_cells, f->b_tests, f->r2_counts, f->loo_mape_counts);
    if (saved)
        printf("saved to %s\n", saved);
}

static void print_json(const CalRun *r, int n, const CalFit *f, const char *saved)
{
    int i;
    printf("{\"alpha\": %.9g, \"beta\": %.9g, \"r2\": %.6f, \"loo_mape\": %.4f, "
           "\"a_cells\": %.9g, \"b_tests\": %.9g, \"c_ray\": %.9g, \"r2_counts\": %.6f, "
           "\"loo_mape_counts\": %.4f, \"saved\": ", f->alpha, f->beta, f->r2,
           f->loo_mape == f->loo_mape ? f->loo_mape : -1, f->a_cells, f->b_tests, f->c_ray,
           f->r2_counts, f->loo_mape_counts == f->loo_mape_counts ? f->loo_mape_counts : -1);
    rc_json_fquote(stdout, saved ? saved : "");
    printf(", \"runs\": [");
    for (i = 0; i < n; i++) {
        printf("%s{\"model\": ", i ? ", " : "");
        rc_json_fquote(stdout, r[i].model);
        printf(", \"n\": %d, \"ab\": %d, \"Ct\": %.6g, \"tests_per_ray\": %.6g, "
               "\"cells_measured\": %.6g, \"tests_measured\": %.6g, \"rays\": %.0f, "
               "\"seconds\": %.6g, \"seconds_per_ray\": %.6g, "
               "\"predicted_seconds_per_ray\": %.6g}", r[i].n, r[i].ab, r[i].ct, r[i].mct,
               r[i].cells, r[i].tests, r[i].rays, r[i].seconds, r[i].spr, r[i].pred_spr);
    }
    printf("]}\n");
}

int cmd_calibrate_main(int argc, char **argv)
{
    Args a;
    CalRun *runs = NULL;
    CalFit fit;
    RcErr err;
    char msg[2048], path[1024];
    const char *saved = NULL;
    int n = 0, i, j, pr;
    for (i = 1; i < argc && strcmp(argv[i], "-h") && strcmp(argv[i], "--help"); i++)
        ;
    if (i < argc)                               /* -h anywhere: the usage */
        return usage(stdout);
    for (j = 1; j < argc; j++)
        if (!strcmp(argv[j], "--rpict") || !strcmp(argv[j], "--rtrace"))
            return argv[j][3] == 'p' ? cal_rpict_main(argc, argv) : cal_rtrace_main(argc, argv);
    pr = parse_args(&a, argc, argv);
    if (pr > 0)
        return usage(stdout);
    if (pr < 0)
        return 2;
    if (a.runs) {
        if (cal_read_runs_csv(a.runs, &runs, &n, &err) < 0 || estimate_runs(&a, runs, n, &err) < 0)
            goto fail;
    } else {
        runs = rc_calloc(MAXRUNS, sizeof *runs);
        if (!runs) {
            rc_fail(&err, NULL, 0, "memory limit reached");
            goto fail;
        }
        CalMeasure mp = { a.scale, a.xres, a.yres, a.ab, a.ad, a.lr, a.nthreads };
        for (i = 0; i < a.nmodels; i++)
            for (j = 0; j < a.nn && n < MAXRUNS; j++) {
                if (!a.quiet)
                    fprintf(stderr, "raycost calibrate: %s -n %d ...\n", a.models[i], a.nlist[j]);
                if (cal_measure_model(&mp, a.models[i], a.nlist[j], &runs[n], &err) < 0)
                    goto fail;
                n++;
            }
    }
    if (cal_fit(runs, n, &fit, &err) < 0)
        goto fail;
    if (a.save) {
        const char *p = a.out ? a.out : cal_default_path(path, sizeof path);
        if (cal_save(p, &fit, NULL, &err) < 0)
            goto fail;
        saved = p;
    }
    if (a.json)
        print_json(runs, n, &fit, saved);
    else
        print_text(runs, n, &fit, saved);
    rc_free(runs);
    return 0;
fail:
    fprintf(stderr, "raycost calibrate: %s\n", rc_err_text(&err, msg, sizeof msg));
    rc_free(runs);
    return 1;
}
