/*
** cli.c — `raycost estimate`: build (or read) the octree, estimate, report.
**
**   raycost estimate [-n N] [-r N] [-b x y z s] [-f] [-w] [--json]
**                    [--blocking=box|area|paper] [--no-surface]
**                    [--allow-commands] [-c calib.json] scene.rad ...
**   raycost estimate [options] scene.oct
**   raycost estimate [options] --model NAME [--scale S] [--seed N]
*/
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "estimate/estimate.h"
#include "estimate/costmap.h"    /* --cost-map, --partition (issue 11) */
#include "estimate/render.h"     /* -x -y -ab ... : the render prediction (issue 7) */

/* The models engineer's generator; weak so estimate links without it. */
#if defined(__has_include)
#if __has_include("models/models.h")
#include "models/models.h"
#define HAVE_MODELS_H 1
#endif
#endif
#ifndef HAVE_MODELS_H
int mdl_generate(const char *name, double scale, unsigned seed, RcBuf *out, RcErr *err);
#endif
#pragma weak mdl_generate

typedef struct Args {
    OctParams   op;
    RadOptions  ro;
    EstOptions  eo;
    int         json;
    const char *calib;
    const char *model;
    double      scale;
    unsigned    seed;
    char      **inputs;
    int         ninputs;
    EstCostOpts cost;       /* issue 11: costcli.c */
    EstRenderOpts render;   /* issue 7: render.c */
} Args;

static int usage(FILE *fp)
{
    fprintf(fp,
"usage: raycost estimate [options] scene.rad ... | scene.oct | --model NAME\n"
"\n"
"Predicts, from the octree alone, the cells a ray crosses (Ct) and the\n"
"intersection tests it makes (mCt): Reinhard, Kok & Jansen 1996, eqs 4-8.\n"
"Scene files are built into an octree in memory as oconv would; nothing is\n"
"written.\n"
"\n"
"  -n N -r N -b x y z s -f   oconv's options (objects per leaf, resolution, cube)\n"
"  -w                        no warnings\n"
"  --json                    one JSON object instead of the text report\n"
"  --blocking=box            p from the union of bounding-box projections (default)\n"
"  --blocking=area           p from the objects' true surface area\n"
"  --blocking=paper          p by the paper's overlap-list algorithm (slow, guarded)\n"
"  --no-surface              skip the surface-area reading in the report\n"
"  --allow-commands          run !commands other than xform and genbox\n"
"  -c FILE                   calibration file for alpha, beta (default: calibrate's)\n"
"  --model NAME              estimate a built-in model (--scale S, --seed N)\n"
"  --cost-map FILE           per-cell predicted share of the work (.json or CSV)\n"
"  --cost-depth D            cost map rows are the subtrees at depth D\n"
"  --partition P             print a balanced split of the octree into P parts\n"
"  --cost-model blocked|area rays stopped by blocking (default) or plain 4^-h\n"
"  --cost-rays N             sample rays of the blocked model (default 4096)\n"
"\n"
"Render prediction (issue 7): with any of these, also predict the rays of a\n"
"`raycost trace` render by kind and its time on this machine:\n"
"  -x X -y Y -ab N -ad N -lr N -lw W   the render's options (trace's defaults)\n"
"  -vp -vd -vu -vh -vv -vt -vf ...     its view (a built-in model has its own);\n"
"                                      with a view, a probe of a few hundred of its\n"
"                                      rays measures what they hit\n"
"  -t N                                threads the render will use (default: all)\n");
    return fp == stdout ? 0 : 2;
}

static int want(int argc, int i, int n, const char *opt)
{
    if (i + n < argc)
        return 1;
    fprintf(stderr, "raycost estimate: %s needs %d argument%s\n", opt, n, n > 1 ? "s" : "");
    return 0;
}

static int number(const char *s, double *v, const char *opt)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || *end || errno) {
        fprintf(stderr, "raycost estimate: %s: '%s' is not a number\n", opt, s);
        return 0;
    }
    return 1;
}

static int parse(Args *a, int argc, char **argv)
{
    double v;
    int i, k;
    for (i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (s[0] != '-' || !s[1]) {
            a->inputs[a->ninputs++] = argv[i];
            continue;
        }
        if (!strcmp(s, "-h") || !strcmp(s, "--help"))
            return usage(stdout), 1;
        else if (!strcmp(s, "-n") || !strcmp(s, "-r")) {
            if (!want(argc, i, 1, s) || !number(argv[i + 1], &v, s))
                return 2;
            if (v < 0 || v > 1e9) {
                fprintf(stderr, "raycost estimate: %s %s is out of range\n", s, argv[i + 1]);
                return 2;
            }
            *(s[1] == 'n' ? &a->op.objlim : &a->op.resolu) = (int)v;
            i++;
        } else if (!strcmp(s, "-b")) {
            if (!want(argc, i, 4, s))
                return 2;
            for (int k = 0; k < 4; k++)
                if (!number(argv[i + 1 + k], &a->op.bcube[k], s))
                    return 2;
            a->op.have_cube = 1;
            i += 4;
        } else if (!strcmp(s, "-f"))
            a->op.frozen = 1;
        else if (!strcmp(s, "-w"))
            rc_set_warnings(0);
        else if (!strcmp(s, "--json"))
            a->json = 1;
        else if (!strcmp(s, "--blocking=box"))
            a->eo.blocking = EST_BLOCK_BOX;
        else if (!strcmp(s, "--blocking=area"))
            a->eo.blocking = EST_BLOCK_AREA;
        else if (!strcmp(s, "--blocking=paper"))
            a->eo.blocking = EST_BLOCK_PAPER;
        else if (!strcmp(s, "--no-surface"))
            a->eo.surface = 0;
        else if (!strcmp(s, "--allow-commands"))
            a->ro.allow_commands = 1;
        else if (!strcmp(s, "-c") || !strcmp(s, "--model")) {
            if (!want(argc, i, 1, s))
                return 2;
            *(s[1] == 'c' ? &a->calib : &a->model) = argv[++i];
        } else if (!strcmp(s, "--scale") || !strcmp(s, "--seed")) {
            if (!want(argc, i, 1, s) || !number(argv[i + 1], &v, s))
                return 2;
            if (s[3] == 'c')
                a->scale = v;
            else if (v < 0 || v > 4294967295.0) {
                fprintf(stderr, "raycost estimate: --seed %s is out of range\n", argv[i + 1]);
                return 2;
            } else
                a->seed = (unsigned)v;
            i++;
        } else if ((k = est_render_parse(&a->render, argc, argv, i)) != 0) {
            if (k < 0)
                return 2;
            i += k - 1;
        } else if ((k = est_costopts_parse(&a->cost, argc, argv, i)) != 0) {
            if (k < 0)
                return 2;
            i += k - 1;
        } else {
            fprintf(stderr, "raycost estimate: unknown option '%s' (see -h)\n", s);
            return 2;
        }
    }
    if ((a->ninputs == 0) == (a->model == NULL)) {
        fprintf(stderr, "raycost estimate: give scene files, one octree, or --model NAME\n");
        return 2;
    }
    return 0;
}

/* Is this file an octree?  Its header says FORMAT=Radiance_octree. */
static int is_octree(const char *path)
{
    char buf[8192];
    size_t n;
    FILE *fp;
    if (!strcmp(path, "-") || path[0] == '!' || (fp = fopen(path, "rb")) == NULL)
        return 0;
    n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    return n > 10 && !memcmp(buf, "#?RADIANCE", 10)
           && memmem(buf, n, "FORMAT=Radiance_octree", 22) != NULL;
}

static int load_model(Args *a, RadScene *sc, RcErr *err)
{
    RcBuf text = { 0 };
    int rc;
    if (!mdl_generate)
        return rc_fail(err, NULL, 0, "--model: the models module is not built in");
    if (mdl_generate(a->model, a->scale, a->seed, &text, err) < 0) {
        rc_buf_free(&text);
        return -1;
    }
    rc = rad_read_text(sc, a->model, ".", text.s ? text.s : "", text.len, err);
    rc_buf_free(&text);
    return rc;
}

/* Build or read the tree.  Returns NULL with err. */
static OctTree *get_tree(Args *a, EstResult *r, RcErr *err)
{
    OctTree *t = NULL;
    RadScene *sc;
    size_t off = 0;

    if (a->ninputs == 1 && is_octree(a->inputs[0])) {
        snprintf(r->source, sizeof r->source, "%s", a->inputs[0]);
        return oct_read(&t, a->inputs[0], 2, &a->ro, err) < 0 ? NULL : t;
    }
    for (int i = 0; i < a->ninputs; i++)
        if (is_octree(a->inputs[i])) {
            rc_fail(err, a->inputs[i], 0, "an octree must be the only input");
            return NULL;
        }
    if ((sc = rad_scene_new(&a->ro)) == NULL) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    if (a->model) {
        r->model = a->model;
        snprintf(r->source, sizeof r->source, "model %s (scale %g, seed %u)",
                 a->model, a->scale, a->seed);
        if (load_model(a, sc, err) < 0)
            goto fail;
    }
    for (int i = 0; i < a->ninputs; i++) {
        if (off < sizeof r->source)
            off += snprintf(r->source + off, sizeof r->source - off, "%s%s",
                            off ? " " : "", a->inputs[i]);
        if (rad_read_input(sc, a->inputs[i], err) < 0)
            goto fail;
    }
    return oct_build(&t, sc, &a->op, err) < 0 ? NULL : t;   /* sc is the tree's now */
fail:
    rad_scene_free(sc);
    return NULL;
}

int cmd_estimate_main(int argc, char **argv)
{
    Args a;
    EstResult r;
    OctTree *t;
    RcErr err;
    char msg[2048];
    double t0;
    int rc;

    memset(&a, 0, sizeof a);
    memset(&r, 0, sizeof r);
    memset(&err, 0, sizeof err);
    oct_params_default(&a.op);
    est_options_default(&a.eo);
    est_costopts_default(&a.cost);
    est_render_default(&a.render);
    a.scale = 1.0;
    a.seed = 1;
    a.inputs = rc_alloc((size_t)(argc > 0 ? argc : 1) * sizeof *a.inputs);
    if (a.inputs == NULL) {
        fprintf(stderr, "raycost estimate: memory limit reached\n");
        return 1;
    }
    for (int i = 1; i < argc; i++)         /* an rtrace job: its own command */
        if (!strcmp(argv[i], "--rtrace")) {
            rc_free(a.inputs);
            return est_rtrace_main(argc, argv);
        }
    for (int i = 1; i < argc; i++)         /* before parsing: it changes the options */
        if (!strcmp(argv[i], "--mini"))
            a.render.mini = 1;
    if ((rc = parse(&a, argc, argv)) != 0) {
        rc_free(a.inputs);
        return rc == 1 ? 0 : rc;
    }
    if (a.ninputs == 1 && strlen(a.inputs[0]) > 4 &&
        !strcmp(a.inputs[0] + strlen(a.inputs[0]) - 4, ".rif")) {
        rc = est_rif_estimate(a.inputs[0], a.json, a.calib, &err);
        rc_free(a.inputs);
        if (rc < 0) {
            fprintf(stderr, "raycost estimate: %s\n", rc_err_text(&err, msg, sizeof msg));
            return 1;
        }
        return fflush(stdout) == 0 ? 0 : 1;
    }
    if (est_load_calibration(a.calib, &r.machine, &err) < 0)
        goto fail;
    t0 = rc_now();
    if ((t = get_tree(&a, &r, &err)) == NULL)
        goto fail;
    r.read_seconds = rc_now() - t0;
    rc = est_run(t, &a.eo, &r, &err);
    if (rc == 0 && a.render.on)
        rc = est_render_predict(&a.render, t, &r, a.model, a.calib, &err);
    if (rc == 0 && (a.cost.map || a.cost.parts))
        rc = est_costmap_run(&a.cost, t, a.json, &err) < 0 ? -1 : 0;
    oct_free(t);
    if (rc < 0)
        goto fail;
    if (a.json) {
        RcBuf b = { 0 };
        est_report_json(&b, &r);
        if (a.render.on)
            est_render_json(&b, &a.render);
        if (b.oom) {
            rc_buf_free(&b);
            rc_fail(&err, NULL, 0, "memory limit reached (report)");
            goto fail;
        }
        fwrite(b.s, 1, b.len, stdout);
        rc_buf_free(&b);
    } else {
        est_report_text(stdout, &r);
        if (a.render.on)
            est_render_text(stdout, &a.render, &r);
    }
    rc_free(a.inputs);
    return fflush(stdout) == 0 ? 0 : 1;
fail:
    fprintf(stderr, "raycost estimate: %s\n", rc_err_text(&err, msg, sizeof msg));
    rc_free(a.inputs);
    return 1;
}
