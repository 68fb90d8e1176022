/*
** study_views.c — the paper's view-point test: does the measured cost
** per ray depend on where the camera is?  14 views of the office along a
** walk down its west wall, looking at the middle of the room, and 13 of
** the crate along a half circle round it at the default view's distance
** and height, looking at the crate.  Octrees at the default -n 6;
** renders at -ab 0 (primary and shadow rays).
*/
#include "calibrate/study.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define MAXV 32

typedef struct ViewStats {
    double all[MAXV], prim[MAXV];
    int    n;
    double ct;
} ViewStats;

/* Camera k of n on the model's path. */
static void camera(const char *model, int k, int n, double vp[3], double vd[3])
{
    double t = n > 1 ? (double)k / (n - 1) : 0.5, at[3];
    int i;
    if (!strcmp(model, "office")) {         /* room 18.4 x 17.6 x 3 m */
        vp[0] = 1.0; vp[1] = 1.0 + t * 15.6; vp[2] = 1.6;
        at[0] = 9.2; at[1] = 8.8; at[2] = 1.0;
    } else {                                /* crate at the origin */
        double r = hypot(3, 2.4), a0 = atan2(-2.4, 3), a = a0 + t * PI;
        vp[0] = r * cos(a); vp[1] = r * sin(a); vp[2] = 1.9;
        at[0] = 0; at[1] = 0; at[2] = 0.6;
    }
    for (i = 0; i < 3; i++)
        vd[i] = at[i] - vp[i];
}

static int run(const StudyCfg *c, const StudySrc *s, int nv, ViewStats *vs, RcErr *err)
{
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    EstOptions eo;
    EstResult er = { 0 };    /* est_run reads er.machine */
    int k, rc = -1;
    const char *rest = strstr(s->view, "-vu");
    vs->n = 0;
    if (study_build(s, 6, &t, err) < 0)
        goto done;
    est_options_default(&eo);
    if (est_run(t, &eo, &er, err) < 0 || !(ts = trc_scene_new(t, err)))
        goto done;
    vs->ct = er.ct.ct;
    for (k = 0; k < nv && k < MAXV; k++) {
        double vp[3], vd[3], cells = 0, rays = 0;
        char view[512];
        TrcRenderResult res;
        int j;
        camera(s->name, k, nv, vp, vd);
        study_view_at(view, sizeof view, vp, vd, rest ? rest : "");
        if (study_render(t, ts, view, c->v_res, 0, 1, c->nthreads, &res, err) < 0)
            goto done;
        for (j = 0; j < TRC_NKINDS; j++) {
            cells += (double)res.cnt.k[j].cells;
            rays += (double)res.cnt.k[j].rays;
        }
        vs->all[k] = rays > 0 ? cells / rays : 0;
        vs->prim[k] = res.cnt.k[TRC_K_PRIMARY].rays
                      ? (double)res.cnt.k[TRC_K_PRIMARY].cells / (double)res.cnt.k[TRC_K_PRIMARY].rays
                      : 0;
        vs->n++;
    }
    rc = 0;
done:
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

static void mean_var(const double *x, int n, double *m, double *v)
{
    double s = 0, ss = 0;
    int i;
    for (i = 0; i < n; i++)
        s += x[i];
    *m = n ? s / n : 0;
    for (i = 0; i < n; i++)
        ss += (x[i] - *m) * (x[i] - *m);
    *v = n > 1 ? ss / (n - 1) : 0;
}

int study_views(const StudyCfg *c, const StudySrc *src, int nsrc, RcBuf *md, RcErr *err)
{
    static const char *const names[2] = { "office", "crate" };
    static const double paper_mean[2] = { 12.46, 7.73 }, paper_var[2] = { 0.012, 0.019 };
    ViewStats vs[2];
    int m, i, k;
    for (m = 0; m < 2; m++) {
        const StudySrc *s = NULL;
        for (i = 0; i < nsrc; i++)
            if (src[i].is_model && !strcmp(src[i].name, names[m]))
                s = &src[i];
        if (!s)
            return rc_fail(err, NULL, 0, "study: view test needs the %s model", names[m]);
        if (run(c, s, m ? c->nview_crate : c->nview_office, &vs[m], err) < 0)
            return -1;
    }
    rc_buf_printf(md, "\n| model | views | Ct (estimate) | cells/ray, all rays: mean | variance |"
                      " primary rays: mean | variance | paper: mean | variance |\n"
                      "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (m = 0; m < 2; m++) {
        double ma, va, mp, vpv;
        mean_var(vs[m].all, vs[m].n, &ma, &va);
        mean_var(vs[m].prim, vs[m].n, &mp, &vpv);
        study_summary()->vmean[m] = ma;
        study_summary()->vvar[m] = va;
        study_summary()->havev = 1;
        rc_buf_printf(md, "| %s | %d | %.2f | %.2f | %.3f | %.2f | %.3f | %.2f | %.3f |\n",
                      names[m], vs[m].n, vs[m].ct, ma, va, mp, vpv, paper_mean[m], paper_var[m]);
    }
    rc_buf_puts(md, "\nPer view (cells per ray, all rays / primary rays):\n\n");
    for (m = 0; m < 2; m++) {
        rc_buf_printf(md, "- %s:", names[m]);
        for (k = 0; k < vs[m].n; k++)
            rc_buf_printf(md, " %.2f/%.2f", vs[m].all[k], vs[m].prim[k]);
        rc_buf_putc(md, '\n');
    }
    return 0;
}
