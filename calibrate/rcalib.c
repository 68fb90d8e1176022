/*
** rcalib.c — the machinery of `raycost calibrate --rpict` and `--rtrace`:
** time the user's own renderer (CPU seconds of the child, from wait4) on
** the built-in models or take timed jobs from a file, count what each run
** traced with the ray policy (stock Radiance has no counters), and fit
** this machine's constants by non-negative least squares, weighted for
** relative error, with the leave-one-model-out error.  The renderer's
** table (rpcalib.c, rtcalib.c) says how it runs a model and reads a job.
*/
#include "calibrate/rcalib.h"
#include "models/models.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- finding and running the renderer ---------------------------------------- */

static int find_program(const RcalRenderer *R, const char *name, char *out, size_t n,
                        RcErr *err)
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
    return rc_fail(err, NULL, 0, "'%s' not found on PATH (give its path: --%s /path/to/%s)",
                   name, R->name, R->name);
}

/* The first line of what the child wrote on stderr (file descriptor fd). */
static void first_line(int fd, char *line, size_t n)
{
    FILE *fp = fdopen(fd, "r");
    line[0] = '\0';
    if (!fp) {
        close(fd);
        return;
    }
    rewind(fp);
    if (!fgets(line, (int)n, fp))
        line[0] = '\0';
    line[strcspn(line, "\n")] = '\0';
    fclose(fp);
}

double rcal_run_child(char *const *argv, const char *in, RcErr *err)
{
    char errpath[] = "/tmp/raycost-calib-err-XXXXXX", line[512];
    int efd = mkstemp(errpath), status;
    struct rusage ru;
    pid_t pid;
    if (efd < 0)
        return rc_fail(err, NULL, 0, "cannot make a temporary file: %s", strerror(errno));
    pid = fork();
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR), ifd = in ? open(in, O_RDONLY) : nul;
        if (ifd < 0)
            _exit(126);
        dup2(ifd, 0);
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
    first_line(efd, line, sizeof line);
    unlink(errpath);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return rc_fail(err, NULL, 0, "%s failed (%s)%s%s", argv[0],
                       WIFEXITED(status) ? "non-zero exit" : "killed", *line ? ": " : "", line);
    return (double)ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
}

/* What else runs on the machine only ever adds to a run's CPU seconds
** (shared caches, the host's other threads: seen at 1.4-1.7 times the
** quiet figure), so a cheap run is timed three times and the least kept. */
#define RCAL_REPEAT_BELOW 2.0   /* CPU seconds */

double rcal_time_child(char *const *argv, const char *in, RcErr *err)
{
    double best = rcal_run_child(argv, in, err);
    for (int k = 1; k < 3 && best >= 0 && best < RCAL_REPEAT_BELOW; k++) {
        double s = rcal_run_child(argv, in, err);
        if (s < 0)
            return s;
        if (s < best)
            best = s;
    }
    return best;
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

int rcal_split_words(char *s, char **w, int max)
{
    int n = 0;
    for (char *save = NULL, *t = strtok_r(s, " \t", &save); t && n < max;
         t = strtok_r(NULL, " \t", &save))
        w[n++] = t;
    return n;
}

void rcal_set_counts(RcalRun *r, const CalRpictPred *p)
{
    cal_rpict_terms(p, r->x);
    r->rays = p->total;
    r->estimate_seconds = p->estimate_seconds;
}

void rcal_progress(const RcalJob *j, const char *fmt, ...)
{
    va_list ap;
    if (j->json)
        return;
    fputs("raycost calibrate: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputs(" ...\n", stderr);
}

/* ---- the built-in models ------------------------------------------------------ */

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

static int wanted(const RcalJob *j, const char *model)
{
    int want = j->nmodels == 0;
    for (int k = 0; k < j->nmodels; k++)
        want |= !strcmp(j->models[k], model);
    return want;
}

/* One model: its octree written to the scratch directory, then the
** renderer's runs of it. */
static int measure_model(const RcalRenderer *R, const RcalJob *j, const char *model,
                         RcalRun *runs, int *n, RcErr *err)
{
    char oct[1200], view[512];
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    int rc = -1;
    if (model_octree(j->dir, model, oct, sizeof oct, view, sizeof view, err) == 0 &&
        oct_read(&t, oct, 2, NULL, err) == 0 && (ts = trc_scene_new(t, err)))
        rc = R->model_runs(j, model, oct, view, t, ts, runs, n, err);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

static int measure(const RcalRenderer *R, RcalJob *j, RcalRun *runs, int *nruns, RcErr *err)
{
    const char *const *names = mdl_names();
    int rc = 0;
    snprintf(j->dir, sizeof j->dir, "%s", j->keep ? j->keep : "/tmp/raycost-calib-XXXXXX");
    if (j->keep ? mkdir(j->dir, 0755) < 0 && errno != EEXIST : !mkdtemp(j->dir))
        return rc_fail(err, j->dir, 0, "cannot make the directory: %s", strerror(errno));
    *nruns = 0;
    for (int m = 0; names[m] && *nruns < RCAL_MAXRUNS && rc == 0; m++)
        if (wanted(j, names[m]))
            rc = measure_model(R, j, names[m], runs, nruns, err);
    if (!j->keep) {
        char cmd[600];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", j->dir);
        if (system(cmd) != 0)
            rc_warn(NULL, 0, "could not remove %s", j->dir);
    }
    return rc;
}

/* ---- timed jobs: --runs FILE -------------------------------------------------- */

/* Each line: CPU seconds, then the whole command line (output redirections
** ignored).  '#' starts a comment.  The renderer counts each job. */
static int read_runs(const RcalRenderer *R, const char *path, RcalRun *runs, int *nruns,
                     RcErr *err)
{
    RcBuf b = { 0 };
    char *save = NULL, *line;
    int n = 0, lineno = 0, rc = 0;
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    for (line = strtok_r(b.s, "\n", &save); line && rc == 0; line = strtok_r(NULL, "\n", &save)) {
        char *w[RCAL_MAXWORDS + 1], *end;
        int nw;
        lineno++;
        line[strcspn(line, "#>")] = '\0';
        if ((nw = rcal_split_words(line, w, RCAL_MAXWORDS)) == 0)
            continue;
        if (n >= RCAL_MAXRUNS) {
            rc = rc_fail(err, path, lineno, "more than %d runs", RCAL_MAXRUNS);
            break;
        }
        RcalRun *r = &runs[n];
        memset(r, 0, sizeof *r);
        r->seconds = strtod(w[0], &end);
        if (*end || !(r->seconds > 0) || nw < 3) {
            rc = rc_fail(err, path, lineno, "want: %s", R->runs_form);
        } else if ((rc = R->line_run(w + 1, nw - 1, r, err)) < 0) {
            if (!err->line) {
                snprintf(err->file, sizeof err->file, "%s", path);
                err->line = lineno;
            }
        } else {
            snprintf(r->opts, sizeof r->opts, "line %d", lineno);
            n++;
        }
    }
    rc_buf_free(&b);
    *nruns = n;
    if (rc < 0)
        return -1;
    return n > 0 ? 0 : rc_fail(err, path, 0, "no runs in the file");
}

/* ---- the fit ------------------------------------------------------------------ */

/* Fit on the runs whose model is not `skip` (NULL: all); weights 1/y^2
** so that every run counts by its relative error. */
static int fit_without(const RcalRun *runs, int n, int p, const char *skip, double *x)
{
    static double A[RCAL_MAXRUNS * RCAL_NPARAM], y[RCAL_MAXRUNS], w[RCAL_MAXRUNS];
    int m = 0;
    memset(x, 0, RCAL_NPARAM * sizeof *x);
    for (int i = 0; i < n; i++) {
        if (skip && !strcmp(runs[i].model, skip))
            continue;
        memcpy(A + m * p, runs[i].x, (size_t)p * sizeof *runs[i].x);
        y[m] = runs[i].seconds;
        w[m] = 1.0 / (runs[i].seconds * runs[i].seconds);
        m++;
    }
    return m > 0 ? cal_nnls(A, y, w, m, p, x) : -1;
}

static double eval(const double *c, const double *x)
{
    double s = 0;
    for (int j = 0; j < RCAL_NPARAM; j++)
        s += c[j] * x[j];
    return s;
}

static int fit(RcalRun *runs, int n, int p, CalRpictFit *f)
{
    double c[RCAL_NPARAM], sum = 0;
    if (fit_without(runs, n, p, NULL, c) < 0)
        return -1;
    cal_fit_from_vector(f, c);
    f->nruns = n;
    for (int i = 0; i < n; i++) {
        double cl[RCAL_NPARAM];
        if (fit_without(runs, n, p, runs[i].model, cl) < 0)
            runs[i].pred = eval(c, runs[i].x);      /* one model only: in sample */
        else
            runs[i].pred = eval(cl, runs[i].x);
        sum += fabs(runs[i].pred - runs[i].seconds) / runs[i].seconds;
    }
    f->loo_mape = n ? sum / n : 0;
    f->ok = 1;
    return 0;
}

/* ---- printing ----------------------------------------------------------------- */

static void json_run(const RcalRenderer *R, const RcalRun *r)
{
    printf("\n  {\"model\": ");
    rc_json_fquote(stdout, r->model);
    printf(", \"options\": ");
    rc_json_fquote(stdout, r->opts);
    if (R->picture) {
        printf(", \"xres\": %d, \"yres\": %d", r->xres, r->yres);
    } else {
        printf(", \"input\": ");
        rc_json_fquote(stdout, r->input);
        printf(", \"input_rays\": %d", r->xres);
    }
    printf(", \"rays\": %.6g, \"records\": %.6g, \"cpu_seconds\": %.6g, "
           "\"predicted_seconds\": %.6g, \"estimate_seconds\": %.6g, \"x\": [", r->rays,
           r->x[7], r->seconds, r->pred, r->estimate_seconds);
    for (int k = 0; k < R->nterms; k++)         /* what the fit saw: CPU s = c . x */
        printf("%s%.6g", k ? ", " : "", r->x[k]);
    printf("], \"tests_by_object\": {");
    static const char *const kind[TRC_NOTESTS] = { "instance", "polygon", "sphere", "cone",
                                                    "ring" };
    for (int o = 0; o < TRC_NOTESTS; o++)
        /* x's order (cal_rpict_terms): instances entered at 12, the other
        ** kinds from 15 on */
        printf("%s\"%s\": %.6g", o ? ", " : "", kind[o], r->x[o ? 14 + o : 12]);
    printf("}}");
}

/* rpict's "renderer" is what `rpict -version` said (as it always was);
** the others name the renderer and give the version beside it. */
static void print_json(const RcalRenderer *R, const RcalRun *r, int n, const CalRpictFit *f,
                       const char *saved)
{
    printf("{\"renderer\": ");
    rc_json_fquote(stdout, R->picture ? f->renderer : R->name);
    if (!R->picture) {
        printf(", \"version\": ");
        rc_json_fquote(stdout, f->renderer);
    }
    printf(", \"machine\": ");
    rc_json_fquote(stdout, f->machine);
    printf(", \"c0\": %.6g, ", f->c0);
    for (int k = 0; k < 4; k++)
        printf("\"c_%s\": %.6g, ", cal_rpict_kind[k], f->c_kind[k]);
    printf("\"c_cell\": %.6g, \"c_test\": %.6g, \"c_record\": %.6g, \"c_potential\": %.6g, "
           "\"loo_mape\": %.4f, ", f->c_cell, f->c_test, f->c_record, f->c_potential,
           f->loo_mape);
    if (R->nterms > 9)
        printf("\"c_word\": %.6g, \"c_input\": %.6g, \"c_lookup\": %.6g, ", f->c_word,
               f->c_input, f->c_lookup);
    if (R->nterms > 12)
        printf("\"c_instance\": %.6g, \"c_pixel\": %.6g, \"c_record_ray\": %.6g, ",
               f->c_instance, f->c_pixel, f->c_record_ray);
    printf("\"saved\": ");
    if (saved)
        rc_json_fquote(stdout, saved);
    else
        printf("null");
    printf(",\n \"runs\": [");
    for (int i = 0; i < n; i++) {
        if (i)
            putchar(',');
        json_run(R, &r[i]);
    }
    printf("]}\n");
}

static void print_text(const RcalRenderer *R, const RcalRun *r, int n, const CalRpictFit *f,
                       const char *saved)
{
    printf("%s calibration: %s on %s, %d runs\n", R->name, f->renderer, f->machine, n);
    printf("  CPU s = %.4g + %.4g/primary + %.4g/shadow + %.4g/diffuse + %.4g/other ray\n"
           "          + %.4g/cell + %.4g/test + %.4g/record + %.4g/potential\n", f->c0,
           f->c_kind[0], f->c_kind[1], f->c_kind[2], f->c_kind[3], f->c_cell, f->c_test,
           f->c_record, f->c_potential);
    if (R->nterms > 9)
        printf("          + %.4g/scene word + %.4g/%s + %.4g/lookup\n", f->c_word,
               f->c_input, R->picture ? "pixel sample" : "input ray", f->c_lookup);
    if (R->nterms > 12)
        printf("          + %.4g/instance entered + %.4g/pixel + %.4g/record's hemisphere ray\n",
               f->c_instance, f->c_pixel, f->c_record_ray);
    printf("  %-10s %-34s %9s %12s %9s %9s %7s\n", "model", "options",
           R->picture ? "size" : "input", "rays", "cpu s", "loo s", "error");
    for (int i = 0; i < n; i++) {
        char size[40];
        if (R->picture)
            snprintf(size, sizeof size, "%4dx%-4d", r[i].xres, r[i].yres);
        else
            snprintf(size, sizeof size, "%.4s %d", r[i].input, r[i].xres);
        printf("  %-10s %-34s %9s %12.0f %9.3f %9.3f %+6.1f%%\n", r[i].model, r[i].opts, size,
               r[i].rays, r[i].seconds, r[i].pred,
               100 * (r[i].pred - r[i].seconds) / r[i].seconds);
    }
    printf("  leave-one-model-out mean error %.1f %%\n", 100 * f->loo_mape);
    if (saved)
        printf("  saved in %s\n", saved);
}

/* ---- the command -------------------------------------------------------------- */

static int parse(const RcalRenderer *R, RcalJob *j, int argc, char **argv, RcErr *err)
{
    char own[40];
    snprintf(own, sizeof own, "--%s", R->name);
    memset(j, 0, sizeof *j);
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, own) || !strcmp(s, "-o") || !strcmp(s, "--runs") || !strcmp(s, "--keep")) {
            if (i + 1 >= argc)
                return rc_fail(err, NULL, 0, "%s needs a value", s);
            *(!strcmp(s, "-o") ? &j->out : !strcmp(s, own) ? &j->program :
              !strcmp(s, "--keep") ? &j->keep : &j->runs) = argv[++i];
        } else if (!strcmp(s, "--inputs") && i + 1 < argc) {
            j->keep = argv[++i];
            j->inputs_only = 1;
        } else if (!strcmp(s, "--json")) {
            j->json = 1;
        } else if (!strcmp(s, "--quick")) {
            j->quick = 1;
        } else if (s[0] != '-' && j->nmodels < 16) {
            if (!mdl_summary(s))
                return rc_fail(err, NULL, 0, "unknown model '%s' (raycost model -l lists them)", s);
            j->models[j->nmodels++] = s;
        } else {
            return rc_fail(err, NULL, 0, "unknown option '%s' with %s", s, own);
        }
    }
    return 0;
}

/* The runs, measured or read, with f->renderer saying whose. */
static int gather(const RcalRenderer *R, RcalJob *j, RcalRun *runs, int *n, CalRpictFit *f,
                  RcErr *err)
{
    if (j->runs) {
        snprintf(f->renderer, sizeof f->renderer, "%s (runs from %s)", R->name, j->runs);
        if (j->program && find_program(R, j->program, j->prog, sizeof j->prog, err) == 0)
            version_of(j->prog, f->renderer, sizeof f->renderer);
        return read_runs(R, j->runs, runs, n, err);
    }
    if (find_program(R, j->program, j->prog, sizeof j->prog, err) < 0)
        return -1;
    version_of(j->prog, f->renderer, sizeof f->renderer);
    return measure(R, j, runs, n, err);
}

int rcal_main(const RcalRenderer *R, int argc, char **argv)
{
    static RcalRun runs[RCAL_MAXRUNS];
    RcalJob j;
    CalRpictFit f;
    RcErr err = { 0 };
    char path[1024], msg[2048];
    int n = 0;
    const char *saved;
    memset(&f, 0, sizeof f);
    if (parse(R, &j, argc, argv, &err) < 0)
        goto fail;
    if (j.inputs_only) {                /* the models' octrees and inputs, for studies */
        if (measure(R, &j, runs, &n, &err) < 0)
            goto fail;
        printf("%s\n", j.dir);
        return 0;
    }
    if (gather(R, &j, runs, &n, &f, &err) < 0)
        goto fail;
    if (n < 2) {
        rc_fail(&err, NULL, 0, "%d run%s: too few to fit", n, n == 1 ? "" : "s");
        goto fail;
    }
    gethostname(f.machine, sizeof f.machine - 1);
    if (fit(runs, n, R->nterms, &f) < 0) {
        rc_fail(&err, NULL, 0, "the fit failed (runs too alike)");
        goto fail;
    }
    saved = j.out ? j.out : cal_default_path(path, sizeof path);
    if (cal_renderer_save(saved, R->name, &f, &err) < 0)
        goto fail;
    if (j.json)
        print_json(R, runs, n, &f, saved);
    else
        print_text(R, runs, n, &f, saved);
    return 0;
fail:
    fprintf(stderr, "raycost calibrate: %s\n", rc_err_text(&err, msg, sizeof msg));
    return 1;
}
