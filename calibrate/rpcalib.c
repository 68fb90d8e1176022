/*
** rpcalib.c — `raycost calibrate --rpict PROGRAM`: time the user's own
** rpict on the built-in models at a few option sets and sizes (CPU seconds
** of the child, from wait4), count each run's rays, cells, tests and
** ambient records with the ray policy (stock rpict has no counters), and
** fit this machine's constants by non-negative least squares, weighted
** for relative error, with the leave-one-model-out error.
**
**   raycost calibrate --rpict PROGRAM [models ...] [-o FILE] [--json] [--quick]
**   raycost calibrate --rpict PROGRAM --runs FILE [-o FILE] [--json]
*/
#include "calibrate/calibrate.h"
#include "models/models.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <math.h>

#define MAXRUNS  512
#define NPARAM   9              /* c0, rays of 4 kinds, cells, tests, records, potentials */

typedef struct RpRun {
    char   model[64];
    char   opts[256];           /* the option set */
    int    xres, yres;
    double seconds;             /* measured CPU seconds */
    double x[NPARAM];           /* 1, rays by kind (4), cells, tests, records, potentials */
    double rays;
    double pred;                /* the fit's seconds (leave-one-out) */
    double estimate_seconds;    /* what predicting its counts took */
} RpRun;

typedef struct RpArgs {
    const char *program, *out, *runs;
    const char *models[16];
    int  nmodels, json, quick;
} RpArgs;

static const char *const option_sets[] = { "-ab 0", "-ab 1", "-ab 1 -aa 0 -ad 64 -as 0 -ps 1" };

/* ---- finding and running rpict ---------------------------------------------- */

static int find_program(const char *name, char *out, size_t n, RcErr *err)
{
    if (strchr(name, '/')) {
        if (access(name, X_OK) != 0)
            return rc_fail(err, name, 0, "cannot run the renderer: %s", strerror(errno));
        snprintf(out, n, "%s", name);
        return 0;
    }
    const char *path = getenv("PATH");
    char dirs[4096], *save = NULL;
    snprintf(dirs, sizeof dirs, "%s", path ? path : "/usr/bin:/bin");
    for (char *d = strtok_r(dirs, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        snprintf(out, n, "%s/%s", *d ? d : ".", name);
        if (access(out, X_OK) == 0)
            return 0;
    }
    return rc_fail(err, NULL, 0, "'%s' not found on PATH (give its path: --rpict /path/to/rpict)",
                   name);
}

/* Run argv with stdout to /dev/null; its CPU seconds, or -1 (err says why,
** with the first line of what it wrote on stderr). */
static double run_child(char *const *argv, RcErr *err)
{
    char errpath[] = "/tmp/raycost-rpict-XXXXXX", line[512] = "";
    int efd = mkstemp(errpath), status;
    struct rusage ru;
    pid_t pid;
    if (efd < 0)
        return rc_fail(err, NULL, 0, "cannot make a temporary file: %s", strerror(errno));
    pid = fork();
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR);
        dup2(nul, 0);
        dup2(nul, 1);
        dup2(efd, 2);
        execv(argv[0], argv);
        _exit(127);
    }
    if (pid < 0 || wait4(pid, &status, 0, &ru) < 0) {
        close(efd);
        unlink(errpath);
        return rc_fail(err, NULL, 0, "cannot run %s: %s", argv[0], strerror(errno));
    }
    FILE *fp = fdopen(efd, "r");
    if (fp) {
        rewind(fp);
        if (!fgets(line, sizeof line, fp))
            line[0] = '\0';
        line[strcspn(line, "\n")] = '\0';
        fclose(fp);
    } else {
        close(efd);
    }
    unlink(errpath);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return rc_fail(err, NULL, 0, "%s failed (%s)%s%s", argv[0],
                       WIFEXITED(status) ? "non-zero exit" : "killed", *line ? ": " : "", line);
    return (double)ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
}

static void version_of(const char *prog, char *out, size_t n)
{
    char cmd[1200];
    FILE *p;
    snprintf(cmd, sizeof cmd, "'%s' -version 2>/dev/null", prog);
    snprintf(out, n, "%s (version unknown)", prog);
    if ((p = popen(cmd, "r"))) {
        if (fgets(out, (int)n, p))
            out[strcspn(out, "\n")] = '\0';
        pclose(p);
    }
}

/* ---- one calibration run ----------------------------------------------------- */

static int split_words(char *s, char **w, int max)
{
    int n = 0;
    for (char *save = NULL, *t = strtok_r(s, " \t", &save); t && n < max;
         t = strtok_r(NULL, " \t", &save))
        w[n++] = t;
    return n;
}

/* Parse "VIEW OPTIONS" words into o (rpict's defaults first). */
static int options_from(TrcROpts *o, char **w, int n, RcErr *err)
{
    trc_ropts_default(o, TRC_RPICT);
    for (int i = 0; i < n; ) {
        int k = trc_ropts_option(o, n - i, w + i, err);
        if (k < 0)
            return -1;
        if (k == 0)
            return rc_fail(err, NULL, 0, "option '%s' is not one of rpict's", w[i]);
        i += k;
    }
    return trc_ropts_finish(o, err);
}

/* The counts of a run: traced with the policy when small, else predicted. */
static int count_run(const TrcScene *ts, const TrcROpts *o, RpRun *r, RcErr *err)
{
    CalRpictPred p;
    if (cal_rpict_predict(ts, o, &p, err) < 0)
        return -1;
    r->x[0] = 1;
    cal_rpict_kind_rays(&p, r->x + 1);
    r->x[5] = p.cells;
    r->x[6] = p.tests;
    r->x[7] = p.records;
    r->x[8] = p.potentials;
    r->rays = p.total;
    r->estimate_seconds = p.estimate_seconds;
    return 0;
}

static int model_octree(const char *dir, const char *model, char *oct, size_t n,
                        char *view, size_t nv, RcErr *err)
{
    RcBuf text = { 0 };
    MdlStats ms;
    RadScene *sc;
    OctTree *t = NULL;
    OctParams op;
    int rc = -1;
    if (mdl_stats(model, 1.0, 1, &ms, err) < 0)
        return -1;
    snprintf(view, nv, "%s", ms.view);
    snprintf(oct, n, "%s/%s.oct", dir, model);
    if (mdl_generate(model, 1.0, 1, &text, err) < 0)
        return -1;
    if (!(sc = rad_scene_new(NULL)))
        goto done;
    if (rad_read_text(sc, model, dir, text.s, text.len, err) < 0)
        goto done;
    oct_params_default(&op);
    op.frozen = 1;
    if (oct_build(&t, sc, &op, err) < 0) {
        sc = NULL;
        goto done;
    }
    sc = NULL;
    FILE *fp = fopen(oct, "wb");
    if (!fp) {
        rc_fail(err, oct, 0, "cannot write: %s", strerror(errno));
        goto done;
    }
    rc = oct_write(t, fp, "raycost calibrate", err);
    if (fclose(fp) != 0 && rc == 0)
        rc = rc_fail(err, oct, 0, "write error");
done:
    rad_scene_free(sc);
    oct_free(t);
    rc_buf_free(&text);
    return rc;
}

static int measure(const RpArgs *a, const char *prog, RpRun *runs, int *nruns, RcErr *err)
{
    char dir[] = "/tmp/raycost-calib-XXXXXX";
    const char *const *names = mdl_names();
    int n = 0, rc = -1;
    if (!mkdtemp(dir))
        return rc_fail(err, NULL, 0, "cannot make a temporary directory: %s", strerror(errno));
    for (int m = 0; names[m] && n < MAXRUNS; m++) {
        char oct[1200], view[512];
        int want = a->nmodels == 0;
        for (int k = 0; k < a->nmodels; k++)
            want |= !strcmp(a->models[k], names[m]);
        if (!want)
            continue;
        if (model_octree(dir, names[m], oct, sizeof oct, view, sizeof view, err) < 0)
            goto done;
        OctTree *t = NULL;
        if (oct_read(&t, oct, 2, NULL, err) < 0)
            goto done;
        TrcScene *ts = trc_scene_new(t, err);
        for (int s = 0; ts && s < (a->quick ? 2 : 3); s++)
            for (int res = 64; res <= (a->quick ? 64 : 128) && n < MAXRUNS; res *= 2) {
                char line[1024], *w[128], xs[16];
                RpRun *r = &runs[n];
                snprintf(xs, sizeof xs, "%d", res);
                snprintf(line, sizeof line, "%s %s -x %d -y %d", view, option_sets[s], res, res);
                int nw = split_words(line, w, 120);
                TrcROpts o;
                if (options_from(&o, w, nw, err) < 0 || count_run(ts, &o, r, err) < 0) {
                    trc_scene_free(ts);
                    oct_free(t);
                    goto done;
                }
                char *argv[132];
                argv[0] = (char *)prog;
                memcpy(argv + 1, w, sizeof(char *) * (size_t)nw);
                argv[nw + 1] = oct;
                argv[nw + 2] = NULL;
                if (!a->json)
                    fprintf(stderr, "raycost calibrate: %s %s at %dx%d ...\n", names[m],
                            option_sets[s], res, res);
                if ((r->seconds = run_child(argv, err)) < 0) {
                    trc_scene_free(ts);
                    oct_free(t);
                    goto done;
                }
                snprintf(r->model, sizeof r->model, "%s", names[m]);
                snprintf(r->opts, sizeof r->opts, "%s", option_sets[s]);
                r->xres = o.xres;
                r->yres = o.yres;
                n++;
            }
        if (!ts) {
            oct_free(t);
            goto done;
        }
        trc_scene_free(ts);
        oct_free(t);
    }
    rc = 0;
done:
    *nruns = n;
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        rc_warn(NULL, 0, "could not remove %s", dir);
    return rc;
}

/* ---- rows of real renders: --runs FILE -------------------------------------- */

/* Each line: CPU seconds, then the whole rpict command line (octree last;
** redirections ignored).  '#' starts a comment.  Counts are predicted. */
static int read_runs(const char *path, RpRun *runs, int *nruns, RcErr *err)
{
    RcBuf b = { 0 };
    char *save = NULL, *line;
    int n = 0, lineno = 0;
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    for (line = strtok_r(b.s, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *w[256], *end;
        int nw, last;
        lineno++;
        line[strcspn(line, "#>")] = '\0';
        if ((nw = split_words(line, w, 250)) == 0)
            continue;
        if (n >= MAXRUNS) {
            rc_buf_free(&b);
            return rc_fail(err, path, lineno, "more than %d runs", MAXRUNS);
        }
        RpRun *r = &runs[n];
        memset(r, 0, sizeof *r);
        r->seconds = strtod(w[0], &end);
        if (*end || !(r->seconds > 0) || nw < 3) {
            rc_buf_free(&b);
            return rc_fail(err, path, lineno, "want: CPU-seconds rpict [options] octree");
        }
        last = nw - 1;
        TrcROpts o;
        OctTree *t = NULL;
        TrcScene *ts = NULL;
        if (options_from(&o, w + 2, last - 2, err) < 0 || oct_read(&t, w[last], 2, NULL, err) < 0 ||
            !(ts = trc_scene_new(t, err)) || count_run(ts, &o, r, err) < 0) {
            trc_scene_free(ts);
            oct_free(t);
            rc_buf_free(&b);
            err->line = err->line ? err->line : lineno;
            return -1;
        }
        trc_scene_free(ts);
        oct_free(t);
        snprintf(r->model, sizeof r->model, "%s", w[last]);
        snprintf(r->opts, sizeof r->opts, "line %d", lineno);
        r->xres = o.xres;
        r->yres = o.yres;
        n++;
    }
    rc_buf_free(&b);
    *nruns = n;
    return n > 0 ? 0 : rc_fail(err, path, 0, "no runs in the file");
}

/* ---- the fit ------------------------------------------------------------------ */

/* Fit on the runs whose model is not `skip` (NULL: all); weights 1/y^2
** so that every run counts by its relative error. */
static int fit_without(const RpRun *runs, int n, const char *skip, double *x)
{
    static double A[MAXRUNS * NPARAM], y[MAXRUNS], w[MAXRUNS];
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (skip && !strcmp(runs[i].model, skip))
            continue;
        memcpy(A + m * NPARAM, runs[i].x, sizeof runs[i].x);
        y[m] = runs[i].seconds;
        w[m] = 1.0 / (runs[i].seconds * runs[i].seconds);
        m++;
    }
    return m > 0 ? cal_nnls(A, y, w, m, NPARAM, x) : -1;
}

static double eval(const double *c, const double *x)
{
    double s = 0;
    for (int j = 0; j < NPARAM; j++)
        s += c[j] * x[j];
    return s;
}

static int fit(RpRun *runs, int n, CalRpictFit *f)
{
    double c[NPARAM], sum = 0;
    int groups = 0;
    if (fit_without(runs, n, NULL, c) < 0)
        return -1;
    f->c0 = c[0];
    for (int k = 0; k < 4; k++)
        f->c_kind[k] = c[1 + k];
    f->c_cell = c[5];
    f->c_test = c[6];
    f->c_record = c[7];
    f->c_potential = c[8];
    f->nruns = n;
    for (int i = 0; i < n; i++) {
        double cl[NPARAM];
        if (fit_without(runs, n, runs[i].model, cl) < 0) {
            runs[i].pred = eval(c, runs[i].x);      /* one model only: in sample */
        } else {
            runs[i].pred = eval(cl, runs[i].x);
        }
        sum += fabs(runs[i].pred - runs[i].seconds) / runs[i].seconds;
        groups++;
    }
    f->loo_mape = groups ? sum / groups : 0;
    f->ok = 1;
    return 0;
}

static void print(const RpArgs *a, const RpRun *r, int n, const CalRpictFit *f, const char *saved)
{
    if (a->json) {
        printf("{\"renderer\": ");
        rc_json_fquote(stdout, f->renderer);
        printf(", \"machine\": ");
        rc_json_fquote(stdout, f->machine);
        printf(", \"c0\": %.6g, ", f->c0);
        for (int k = 0; k < 4; k++)
            printf("\"c_%s\": %.6g, ", cal_rpict_kind[k], f->c_kind[k]);
        printf("\"c_cell\": %.6g, \"c_test\": %.6g, \"c_record\": %.6g, \"c_potential\": %.6g, "
               "\"loo_mape\": %.4f, \"saved\": ", f->c_cell, f->c_test, f->c_record,
               f->c_potential, f->loo_mape);
        if (saved)
            rc_json_fquote(stdout, saved);
        else
            printf("null");
        printf(",\n \"runs\": [");
        for (int i = 0; i < n; i++) {
            printf("%s\n  {\"model\": ", i ? "," : "");
            rc_json_fquote(stdout, r[i].model);
            printf(", \"options\": ");
            rc_json_fquote(stdout, r[i].opts);
            printf(", \"xres\": %d, \"yres\": %d, \"rays\": %.6g, \"records\": %.6g, "
                   "\"cpu_seconds\": %.6g, \"predicted_seconds\": %.6g, \"estimate_seconds\": %.6g, "
                   "\"x\": [", r[i].xres, r[i].yres, r[i].rays, r[i].x[7], r[i].seconds, r[i].pred,
                   r[i].estimate_seconds);
            for (int j = 0; j < NPARAM; j++)
                printf("%s%.6g", j ? ", " : "", r[i].x[j]);
            printf("]}");
        }
        printf("]}\n");
        return;
    }
    printf("rpict calibration: %s on %s, %d runs\n", f->renderer, f->machine, n);
    printf("  CPU s = %.4g + %.4g/primary + %.4g/shadow + %.4g/diffuse + %.4g/other ray\n"
           "          + %.4g/cell + %.4g/test + %.4g/record + %.4g/potential\n", f->c0,
           f->c_kind[0], f->c_kind[1], f->c_kind[2], f->c_kind[3], f->c_cell, f->c_test,
           f->c_record, f->c_potential);
    printf("  %-10s %-34s %9s %12s %9s %9s %7s\n", "model", "options", "size", "rays",
           "cpu s", "loo s", "error");
    for (int i = 0; i < n; i++)
        printf("  %-10s %-34s %4dx%-4d %12.0f %9.3f %9.3f %+6.1f%%\n", r[i].model, r[i].opts,
               r[i].xres, r[i].yres, r[i].rays, r[i].seconds, r[i].pred,
               100 * (r[i].pred - r[i].seconds) / r[i].seconds);
    printf("  leave-one-model-out mean error %.1f %%\n", 100 * f->loo_mape);
    if (saved)
        printf("  saved in %s\n", saved);
}

static int parse(RpArgs *a, int argc, char **argv, RcErr *err)
{
    memset(a, 0, sizeof *a);
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--rpict") || !strcmp(s, "-o") || !strcmp(s, "--runs")) {
            if (i + 1 >= argc)
                return rc_fail(err, NULL, 0, "%s needs a value", s);
            *(s[1] == 'o' ? &a->out : s[2] == 'r' && s[3] == 'p' ? &a->program : &a->runs) = argv[++i];
        } else if (!strcmp(s, "--json")) {
            a->json = 1;
        } else if (!strcmp(s, "--quick")) {
            a->quick = 1;
        } else if (s[0] != '-' && a->nmodels < 16) {
            if (!mdl_summary(s))
                return rc_fail(err, NULL, 0, "unknown model '%s' (raycost model -l lists them)", s);
            a->models[a->nmodels++] = s;
        } else {
            return rc_fail(err, NULL, 0, "unknown option '%s' with --rpict", s);
        }
    }
    return 0;
}

int cal_rpict_main(int argc, char **argv)
{
    static RpRun runs[MAXRUNS];
    RpArgs a;
    CalRpictFit f;
    RcErr err = { 0 };
    char prog[1024], path[1024], msg[2048];
    int n = 0;
    const char *saved;
    memset(&f, 0, sizeof f);
    if (parse(&a, argc, argv, &err) < 0)
        goto fail;
    if (a.runs) {
        snprintf(f.renderer, sizeof f.renderer, "rpict (runs from %s)", a.runs);
        if (a.program && find_program(a.program, prog, sizeof prog, &err) == 0)
            version_of(prog, f.renderer, sizeof f.renderer);
        if (read_runs(a.runs, runs, &n, &err) < 0)
            goto fail;
    } else {
        if (find_program(a.program, prog, sizeof prog, &err) < 0)
            goto fail;
        version_of(prog, f.renderer, sizeof f.renderer);
        if (measure(&a, prog, runs, &n, &err) < 0)
            goto fail;
    }
    if (n < 2) {
        rc_fail(&err, NULL, 0, "%d run%s: too few to fit", n, n == 1 ? "" : "s");
        goto fail;
    }
    gethostname(f.machine, sizeof f.machine - 1);
    if (fit(runs, n, &f) < 0) {
        rc_fail(&err, NULL, 0, "the fit failed (runs too alike)");
        goto fail;
    }
    saved = a.out ? a.out : cal_default_path(path, sizeof path);
    if (cal_rpict_save(saved, &f, &err) < 0)
        goto fail;
    print(&a, runs, n, &f, saved);
    return 0;
fail:
    fprintf(stderr, "raycost calibrate: %s\n", rc_err_text(&err, msg, sizeof msg));
    return 1;
}
