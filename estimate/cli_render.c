/*
** cli_render.c — `raycost estimate ... -x X -y Y -ab N ...`: how many rays
** that render spawns and how long it takes here (issue 7).  See
** docs/calibration.md for the model.
*/
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "estimate/render.h"
#include "models/models.h"

static const char *const kind_name[EST_NKINDS] = {
    "primary", "shadow", "diffuse", "specular", "transmitted"
};

void est_render_default(EstRenderOpts *o)
{
    memset(o, 0, sizeof *o);
    o->p.xres = o->p.yres = 512;        /* raycost trace's defaults */
    o->p.ab = 0;
    o->p.ad = 512;
    o->p.lr = 7;
    o->p.lw = 2e-3;
    trc_view_default(&o->view);
    trc_ropts_default(&o->ro, TRC_RPICT);
}

/* rpict's options, for the default prediction. */
static int rpict_parse(EstRenderOpts *o, int argc, char **argv, int i)
{
    RcErr err;
    char msg[1200];
    int k = trc_ropts_option(&o->ro, argc - i, argv + i, &err);
    if (k < 0) {
        fprintf(stderr, "raycost estimate: %s\n", rc_err_text(&err, msg, sizeof msg));
        return -1;
    }
    if (k > 0) {
        o->on = 1;
        if (argv[i][1] == 'v')
            o->have_view = 1;
    }
    return k;
}

int est_render_parse(EstRenderOpts *o, int argc, char **argv, int i)
{
    const char *s = argv[i];
    if (!strcmp(s, "--mini"))
        return 1;
    if (!o->mini)
        return rpict_parse(o, argc, argv, i);
    int *iv = NULL, lo = 0, hi = 0;
    if (!strcmp(s, "-x")) iv = &o->p.xres, lo = 1, hi = 65536;
    else if (!strcmp(s, "-y")) iv = &o->p.yres, lo = 1, hi = 65536;
    else if (!strcmp(s, "-ab")) iv = &o->p.ab, lo = 0, hi = 100;
    else if (!strcmp(s, "-ad")) iv = &o->p.ad, lo = 1, hi = 1 << 20;
    else if (!strcmp(s, "-lr")) iv = &o->p.lr, lo = 0, hi = 64;
    else if (!strcmp(s, "-t")) iv = &o->nthreads, lo = 0, hi = 4096;
    if (iv) {
        RcErr err;
        if (rc_int_option(s, i + 1 < argc ? argv[i + 1] : NULL, lo, hi, iv, &err) < 0) {
            fprintf(stderr, "raycost estimate: %s\n", err.msg);
            return -1;
        }
        o->on = 1;
        return 2;
    }
    if (!strcmp(s, "-lw")) {
        char *end;
        if (i + 1 >= argc || (o->p.lw = strtod(argv[i + 1], &end), *end) || !(o->p.lw >= 0)) {
            fprintf(stderr, "raycost estimate: -lw needs a number >= 0\n");
            return -1;
        }
        o->on = 1;
        return 2;
    }
    if (s[0] == '-' && s[1] == 'v' && s[2]) {
        RcErr err;
        char msg[1200];
        int k = trc_view_option(&o->view, argc - i, argv + i, &err);
        if (k < 0) {
            fprintf(stderr, "raycost estimate: %s\n", rc_err_text(&err, msg, sizeof msg));
            return -1;
        }
        if (k > 0) {
            o->on = o->have_view = 1;
            return k;
        }
    }
    return 0;
}

static int model_view(EstRenderOpts *o, const char *model, RcErr *err)
{
    MdlStats ms;
    if (mdl_stats(model, 1.0, 1, &ms, err) < 0)
        return -1;
    if (cal_view_parse(&o->view, ms.view, err) < 0)
        return -1;
    o->have_view = 1;
    return 0;
}

static int mini_predict(EstRenderOpts *o, OctTree *t, const EstResult *r,
                        const char *model, const char *calib, RcErr *err)
{
    TrcScene *ts = NULL;
    int threads = o->nthreads, got, rc;
    if (!o->have_view && model && model_view(o, model, err) < 0)
        return -1;
    if (o->have_view) {
        if (trc_view_setup(&o->view, err) < 0)
            return -1;
        trc_view_resolution(&o->view, &o->p.xres, &o->p.yres);
        if ((ts = trc_scene_new(t, err)) == NULL)
            return -1;
    }
    if (calib)
        snprintf(o->fitpath, sizeof o->fitpath, "%s", calib);
    else
        cal_default_path(o->fitpath, sizeof o->fitpath);
    got = cal_load(o->fitpath, &o->fit, err);
    if (got < 0) {
        trc_scene_free(ts);
        return -1;
    }
    o->have_fit = got > 0;
    rc = cal_predict(t, r, &o->p, ts, o->have_view ? &o->view : NULL,
                     o->have_fit ? &o->fit : NULL, &o->pred, err);
    trc_scene_free(ts);
    if (rc < 0)
        return -1;
    if (threads <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        threads = nc > 0 ? (int)nc : 1;
    }
    o->nthreads = threads;
    /* The counts form with the probe's measured counts predicts best
    ** (docs/study/prediction.md); eq 8 when there is no probe. */
    if (o->pred.cpu_seconds_counts > 0) {
        o->cpu_seconds = o->pred.cpu_seconds_counts;
        o->form = "counts form: c + a*cells + b*tests with the probe's counts";
    } else {
        o->cpu_seconds = o->pred.cpu_seconds;
        o->form = "eq 8: alpha*Ct + beta*mCt";
    }
    o->wall_seconds = o->cpu_seconds / threads;
    return 0;
}

static void mini_text(FILE *fp, const EstRenderOpts *o, const EstResult *r)
{
    const EstRayPred *q = &o->pred.rays;
    const CalPrediction *p = &o->pred;
    int k;
    fprintf(fp, "\nrender prediction: raycost trace -x %d -y %d -ab %d -ad %d -lr %d -lw %g\n",
            o->p.xres, o->p.yres, o->p.ab, o->p.ad, o->p.lr, o->p.lw);
    fprintf(fp, "  light sources      %d; %.2f shadow rays per hit\n", q->nsources,
            q->shadow_per_hit);
    fprintf(fp, "  materials by area  diffuse %.1f %%, specular %.1f %%, transmitting %.1f %%, "
            "light %.1f %%\n", 100 * q->frac[EST_RC_DIFFUSE], 100 * q->frac[EST_RC_SPECULAR],
            100 * q->frac[EST_RC_TRANSMIT], 100 * q->frac[EST_RC_LIGHT]);
    fprintf(fp, "  hit probability    primary %.3f, secondary %.3f (%s)\n", q->phit_primary,
            q->phit, q->probed ? "measured by a probe of the view" : "the paper's miss term, no view");
    fprintf(fp, "  rays               %-12s %14s", "kind", "predicted");
    if (q->probed)
        fprintf(fp, " %10s %10s", "cells/ray", "tests/ray");
    fprintf(fp, "\n");
    for (k = 0; k < EST_NKINDS; k++) {
        fprintf(fp, "                     %-12s %14.0f", kind_name[k], q->rays[k]);
        if (q->probed)
            fprintf(fp, " %10.3f %10.3f", p->cells[k], p->tests[k]);
        fprintf(fp, "\n");
    }
    fprintf(fp, "                     %-12s %14.0f", "all", q->total);
    if (q->probed)
        fprintf(fp, " %10.3f %10.3f", p->probe_cells, p->probe_tests);
    fprintf(fp, "   (estimate: Ct %.3f, mCt %.3f)\n", r->ct.ct, r->mct);
    if (!o->have_fit) {
        fprintf(fp, "  time               unknown: no calibration at %s (run 'raycost "
                "calibrate')\n", o->fitpath);
        return;
    }
    fprintf(fp, "  time               %.4g s CPU = %.4g s on %d thread%s = %.4g core-hours, "
            "range %.3g..%.3g s (+-%.0f %%)\n", o->cpu_seconds, o->wall_seconds, o->nthreads,
            o->nthreads == 1 ? "" : "s", o->cpu_seconds / 3600, o->wall_seconds * (1 - p->rel_err),
            o->wall_seconds * (1 + p->rel_err), 100 * p->rel_err);
    fprintf(fp, "                     (%s; eq 8 alone: %.4g s CPU)\n", o->form, p->cpu_seconds);
}

static void mini_json(RcBuf *b, const EstRenderOpts *o)
{
    const EstRayPred *q = &o->pred.rays;
    int k;
    while (b->len > 0 && (b->s[b->len - 1] == '\n' || b->s[b->len - 1] == ' '))
        b->len--;
    if (b->len > 0 && b->s[b->len - 1] == '}')
        b->len--;
    rc_buf_printf(b, ",\n  \"render\": {\"xres\": %d, \"yres\": %d, \"ab\": %d, \"ad\": %d, "
                  "\"lr\": %d, \"lw\": %g, \"threads\": %d, \"probed\": %s, "
                  "\"hit_primary\": %.6g, \"hit_secondary\": %.6g, \"sources\": %d, "
                  "\"rays\": %.6g, \"rays_by_kind\": {", o->p.xres, o->p.yres, o->p.ab, o->p.ad,
                  o->p.lr, o->p.lw, o->nthreads, q->probed ? "true" : "false", q->phit_primary,
                  q->phit, q->nsources, q->total);
    for (k = 0; k < EST_NKINDS; k++)
        rc_buf_printf(b, "%s\"%s\": %.6g", k ? ", " : "", kind_name[k], q->rays[k]);
    rc_buf_printf(b, "}, \"calibrated\": %s", o->have_fit ? "true" : "false");
    if (o->have_fit)
        rc_buf_printf(b, ", \"cpu_seconds\": %.6g, \"seconds\": %.6g, \"core_hours\": %.6g, "
                      "\"seconds_low\": %.6g, \"seconds_high\": %.6g, \"seconds_eq8\": %.6g",
                      o->cpu_seconds, o->wall_seconds, o->cpu_seconds / 3600,
                      o->wall_seconds * (1 - o->pred.rel_err),
                      o->wall_seconds * (1 + o->pred.rel_err), o->pred.cpu_seconds);
    rc_buf_puts(b, "}\n}\n");
}

/* ---- the prediction asked for: rpict's (default) or the mini tracer's ---- */

int est_render_predict(EstRenderOpts *o, OctTree *t, const EstResult *r,
                       const char *model, const char *calib, RcErr *err)
{
    if (o->mini)
        return mini_predict(o, t, r, model, calib, err);
    if (!o->have_view && model) {
        if (model_view(o, model, err) < 0)
            return -1;
        o->ro.view = o->view;
    }
    return est_rpict_predict(o, t, calib, err);
}

void est_render_text(FILE *fp, const EstRenderOpts *o, const EstResult *r)
{
    if (o->mini)
        mini_text(fp, o, r);
    else
        est_rpict_text(fp, o);
}

void est_render_json(RcBuf *b, const EstRenderOpts *o)
{
    if (o->mini)
        mini_json(b, o);
    else
        est_rpict_json(b, o);
}
