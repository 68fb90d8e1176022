/*
** cli_rif.c — `raycost estimate scene.rif`: every rpict run rad would make
** for the control file (the ambient-file overture included), each
** predicted at its own resolution and options as `raycost estimate` does
** one, and the total.  The octree is the one rad names; when it is not
** built yet it is built in memory from the oconv step rad would run.  The
** steps that are not priced (mkillum, pfilt, ...) are listed as such.
*/
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "estimate/render.h"

static const char *const step_name[] = { "oconv", "mkillum", "mkpmap", "rpict", "pfilt", "file" };

/* The oconv step's files and options, read and built in memory. */
static OctTree *build_from_step(const EstRif *r, RcErr *err)
{
    const char *cmd = NULL;
    for (int i = 0; i < r->nstep && !cmd; i++)
        if (r->step[i].kind == EST_RIF_OCONV)
            cmd = r->step[i].command;
    if (!cmd) {
        rc_fail(err, r->octree, 0, "no octree, and rad would not build one");
        return NULL;
    }
    char buf[8192], *save = NULL;
    OctParams p;
    RadScene *sc = rad_scene_new(NULL);
    OctTree *t = NULL;
    if (!sc) {
        rc_fail(err, NULL, 0, "out of memory");
        return NULL;
    }
    oct_params_default(&p);
    snprintf(buf, sizeof buf, "%s", cmd);
    strtok_r(buf, " \t", &save);                        /* "oconv" */
    for (char *w = strtok_r(NULL, " \t", &save); w; w = strtok_r(NULL, " \t", &save)) {
        if (!strcmp(w, ">") || w[0] == '>')
            break;
        if (!strcmp(w, "-f")) {
            p.frozen = 1;
        } else if (!strcmp(w, "-n") || !strcmp(w, "-r")) {
            char *v = strtok_r(NULL, " \t", &save);
            if (v)
                *(w[1] == 'n' ? &p.objlim : &p.resolu) = atoi(v);
        } else if (w[0] == '-') {
            rad_scene_free(sc);
            rc_fail(err, NULL, 0, "oconv option %s in '%s' is not supported here: build the "
                    "octree first", w, cmd);
            return NULL;
        } else if (rad_read_input(sc, w, err) < 0) {
            rad_scene_free(sc);
            return NULL;
        }
    }
    if (oct_build(&t, sc, &p, err) < 0)
        return NULL;
    return t;
}

static int predict_run(const EstRifRun *run, OctTree *t, const char *calib, EstRenderOpts *o,
                       RcErr *err)
{
    est_render_default(o);
    for (int i = 0; i < run->argc; ) {
        int k = trc_ropts_option(&o->ro, run->argc - i, run->argv + i, err);
        if (k < 0)
            return -1;
        if (k == 0)
            return rc_fail(err, NULL, 0, "%s: rpict option %s is not known here", run->name,
                           run->argv[i]);
        i += k;
    }
    o->on = 1;
    return est_rpict_predict(o, t, calib, err);
}

static void json_run(RcBuf *b, const EstRifRun *run, const EstRenderOpts *o)
{
    rc_buf_puts(b, "    {\"name\": ");
    rc_json_quote(b, run->name);
    rc_buf_puts(b, ", \"rpict_options\": [");
    for (int i = 0; i < run->argc; i++) {
        if (i)
            rc_buf_puts(b, ", ");
        rc_json_quote(b, run->argv[i]);
    }
    rc_buf_puts(b, "],\n     \"render\": ");
    est_rpict_render_object(b, o);
    rc_buf_puts(b, "}");
}

static void text_run(const EstRifRun *run, const EstRenderOpts *o)
{
    printf("\n== %s%s: rpict", run->name, run->overture ? " (fills the ambient file)" : "");
    for (int i = 0; i < run->argc; i++)
        printf(" %s", run->argv[i]);
    printf("\n");
    est_rpict_text(stdout, o);
}

int est_rif_estimate(const char *path, int json, const char *calib, RcErr *err)
{
    EstRif r;
    OctTree *t = NULL;
    EstRenderOpts *o = NULL;
    double total = 0;
    int rc = -1, all_timed = 1;
    RcBuf b = { 0 };
    if (est_rif_read(path, NULL, &r, err) < 0)
        return -1;
    if (access(r.octree, F_OK) == 0 ? oct_read(&t, r.octree, 2, NULL, err) < 0
                                    : !(t = build_from_step(&r, err)))
        goto done;
    o = rc_alloc(sizeof *o * (size_t)(r.nrun ? r.nrun : 1));
    if (!o) {
        rc_fail(err, NULL, 0, "out of memory");
        goto done;
    }
    for (int i = 0; i < r.nrun; i++) {
        if (predict_run(&r.run[i], t, calib, &o[i], err) < 0)
            goto done;
        all_timed &= o[i].rfit.ok;
        total += o[i].cpu_seconds;
    }
    if (json) {
        rc_buf_puts(&b, "{\"rif\": ");
        rc_json_quote(&b, path);
        rc_buf_puts(&b, ", \"octree\": ");
        rc_json_quote(&b, r.octree);
        rc_buf_puts(&b, ",\n  \"views\": [\n");
        for (int i = 0; i < r.nrun; i++) {
            json_run(&b, &r.run[i], &o[i]);
            rc_buf_puts(&b, i + 1 < r.nrun ? ",\n" : "\n");
        }
        rc_buf_puts(&b, "  ],\n  \"not_priced\": [");
        for (int i = 0, n = 0; i < r.nstep; i++)
            if (r.step[i].kind != EST_RIF_RPICT && r.step[i].kind != EST_RIF_OCONV) {
                rc_buf_puts(&b, n++ ? ", " : "");
                rc_buf_printf(&b, "{\"step\": \"%s\", \"command\": ", step_name[r.step[i].kind]);
                rc_json_quote(&b, r.step[i].command);
                rc_buf_puts(&b, "}");
            }
        if (all_timed && r.nrun)
            rc_buf_printf(&b, "],\n  \"total_cpu_seconds\": %.6g}\n", total);
        else
            rc_buf_puts(&b, "],\n  \"total_cpu_seconds\": null}\n");
        fwrite(b.s, 1, b.len, stdout);
    } else {
        printf("raycost estimate: %s, %d rpict run%s, octree %s\n", path, r.nrun,
               r.nrun == 1 ? "" : "s", r.octree);
        for (int i = 0; i < r.nrun; i++)
            text_run(&r.run[i], &o[i]);
        for (int i = 0; i < r.nstep; i++)
            if (r.step[i].kind != EST_RIF_RPICT && r.step[i].kind != EST_RIF_OCONV)
                printf("not priced: %s\n", r.step[i].command);
        if (all_timed && r.nrun)
            printf("\ntotal: %.4g s CPU = %.4g core-hours\n", total, total / 3600);
        else
            printf("\ntotal time unknown: no rpict calibration (raycost calibrate --rpict rpict)\n");
    }
    rc = 0;
done:
    rc_buf_free(&b);
    rc_free(o);
    oct_free(t);
    est_rif_free(&r);
    return rc;
}
