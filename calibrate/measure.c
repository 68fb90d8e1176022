/*
** measure.c — one calibration run: a built-in model generated, built at
** one -n, estimated, rendered by `raycost trace` and timed (CPU seconds,
** so other load on the machine disturbs it less).
*/
#include <stdio.h>
#include <string.h>

#include "calibrate/calibrate.h"
#include "models/models.h"

/* Parse "-vp ... -vh ..." into a view and set it up. */
int cal_view_parse(TrcView *v, const char *s, RcErr *err)
{
    char buf[512], *w[64], *save = NULL, *tok;
    int n = 0, i = 0, k;
    snprintf(buf, sizeof buf, "%s", s);
    for (tok = strtok_r(buf, " \t", &save); tok && n < 64; tok = strtok_r(NULL, " \t", &save))
        w[n++] = tok;
    trc_view_default(v);
    while (i < n) {
        k = trc_view_option(v, n - i, w + i, err);
        if (k <= 0)
            return k < 0 ? -1 : rc_fail(err, NULL, 0, "bad view '%s'", s);
        i += k;
    }
    return trc_view_setup(v, err);
}

int cal_measure_model(const CalMeasure *a, const char *name, int n, CalRun *run, RcErr *err)
{
    RcBuf txt = { 0 };
    MdlStats ms;
    RadScene *sc = NULL;
    OctTree *t = NULL;
    OctParams op;
    EstOptions eo;
    EstResult er = { 0 };    /* est_run reads er.machine */
    TrcScene *ts = NULL;
    TrcStage *st = NULL;
    TrcShadeParams sp;
    TrcRenderParams rp;
    TrcImage img = { 0 };
    TrcRenderResult res;
    int rc = -1, k;
    memset(run, 0, sizeof *run);
    memset(&sp, 0, sizeof sp);
    sp.ab = a->ab;
    sp.ad = a->ad;
    sp.lr = a->lr;
    sp.lw = 2e-3;
    if (mdl_stats(name, a->scale, 1, &ms, err) < 0 || mdl_generate(name, a->scale, 1, &txt, err) < 0)
        goto done;
    if (!(sc = rad_scene_new(NULL)) || rad_read_text(sc, name, ".", txt.s, txt.len, err) < 0)
        goto done;
    oct_params_default(&op);
    op.objlim = n;
    op.frozen = 1;
    if (oct_build(&t, sc, &op, err) < 0) {
        sc = NULL;              /* oct_build owns it even on failure */
        goto done;
    }
    sc = NULL;
    est_options_default(&eo);
    if (est_run(t, &eo, &er, err) < 0)
        goto done;
    memset(&rp, 0, sizeof rp);
    if (cal_view_parse(&rp.view, ms.view, err) < 0)
        goto done;
    rp.xres = a->xres;
    rp.yres = a->yres;
    trc_view_resolution(&rp.view, &rp.xres, &rp.yres);
    rp.seed = 1;
    rp.nthreads = a->nthreads;
    rp.quiet = 1;
    if (!(ts = trc_scene_new(t, err)) || !(st = trc_stage_new(ts, &sp, err)))
        goto done;
    if (trc_render(st, &rp, &img, &res, err) < 0)
        goto done;
    snprintf(run->model, sizeof run->model, "%s", name);
    snprintf(run->path, sizeof run->path, "model %s -s %g", name, a->scale);
    run->n = n;
    run->ab = a->ab;
    run->ct = er.ct.ct;
    run->mct = er.mct;
    for (k = 0; k < TRC_NKINDS; k++) {
        run->rays += (double)res.cnt.k[k].rays;
        run->cells += (double)res.cnt.k[k].cells;
        run->tests += (double)res.cnt.k[k].tests;
    }
    if (run->rays > 0) {
        run->cells /= run->rays;
        run->tests /= run->rays;
    }
    run->seconds = res.cpu;
    rc = 0;
done:
    trc_image_free(&img);
    trc_stage_free(st);
    trc_scene_free(ts);
    oct_free(t);
    rad_scene_free(sc);
    rc_buf_free(&txt);
    return rc;
}

