/*
** study_row.c — one point of figure 3: a scene built at one -n, its
** estimate (every variant), and what it costs when traced: a small
** render at -ab 1 and random rays, plus real Radiance's figures for the
** fixture octrees when render-counts.txt has them.
*/
#include "calibrate/study.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

void study_random_rays(const TrcScene *ts, const OctTree *t, int nrays, double *cells,
                       double *tests, double *hit)
{
    TrcRng g;
    TrcCount c = { 0 };
    long hits = 0;
    int i, k;
    trc_rng_seed(&g, 12345, 0);
    for (i = 0; i < nrays; i++) {
        double o[3], d[3], z, phi, s;
        TrcRay r;
        for (k = 0; k < 3; k++)
            o[k] = t->org[k] + trc_rng_uniform(&g) * t->size;
        z = 2 * trc_rng_uniform(&g) - 1;
        phi = 2 * PI * trc_rng_uniform(&g);
        s = sqrt(fmax(0, 1 - z * z));
        d[0] = s * cos(phi);
        d[1] = s * sin(phi);
        d[2] = z;
        trc_ray_init(&r, o, d);
        hits += trc_trace(ts, &r, &c) != 0;
    }
    *cells = nrays ? (double)c.cells / nrays : 0;
    *tests = nrays ? (double)c.tests / nrays : 0;
    *hit = nrays ? (double)hits / nrays : 0;
}

void study_radiance_counts(const StudySrc *s, int n, double *cells, double *tests)
{
    char path[2048], want[96], line[256], oct[96];
    FILE *fp;
    *cells = *tests = -1;
    if (s->is_model)
        return;
    /* s->file is NAME.rad: the octrees are NAME.oct (-n 6) and NAME.nK.oct */
    if (n == 6)
        snprintf(want, sizeof want, "%.*s.oct", (int)strlen(s->file) - 4, s->file);
    else
        snprintf(want, sizeof want, "%.*s.n%d.oct", (int)strlen(s->file) - 4, s->file, n);
    snprintf(path, sizeof path, "%s/../render-counts.txt", s->dir);
    if (!(fp = fopen(path, "r")))
        return;
    while (fgets(line, sizeof line, fp)) {
        int ab;
        double c, t;
        if (sscanf(line, "%95s %d %lf %lf", oct, &ab, &c, &t) == 4 && ab == 1 &&
            !strcmp(oct, want)) {
            *cells = c;
            *tests = t;
        }
    }
    fclose(fp);
}

/* m̄ weighted by leaf surface, 4^-h: the weight eq 4 gives a leaf, which
** is how often a uniformly spread ray enters it. */
typedef struct M4 {
    double w, nw, wf, nwf;
} M4;

static int m4_leaf(void *ctx, int depth, const double org[3], double size, const int32_t *set,
                   int n)
{
    M4 *a = ctx;
    double w = ldexp(1.0, -2 * depth);
    (void)org, (void)size, (void)set;
    a->w += w;
    a->nw += n * w;
    if (n > 0) {
        a->wf += w;
        a->nwf += n * w;
    }
    return 0;
}

static void fill_m4(StudyRow *row, const OctTree *t)
{
    M4 a = { 0, 0, 0, 0 };
    oct_leaves(t, m4_leaf, &a);
    row->m4_all = a.w > 0 ? a.nw / a.w : 0;
    row->m4_full = a.wf > 0 ? a.nwf / a.wf : 0;
}

static void fill_estimate(StudyRow *row, const EstResult *er)
{
    const EstVariant *b = &er->var[EST_M_BOX], *a = &er->var[EST_M_SURFACE];
    row->objects = er->objects;
    row->leaves = er->leaves;
    row->full = er->full;
    row->dbar = er->dbar;
    row->p8_box = b->p8;
    row->p4_box = b->p4;
    row->ct8_box = b->ct8.ct;
    row->ct4_box = b->ct4.ct;
    row->p8_area = a->have ? a->p8 : NAN;
    row->p4_area = a->have ? a->p4 : NAN;
    row->ct8_area = a->have ? a->ct8.ct : NAN;
    row->ct4_area = a->have ? a->ct4.ct : NAN;
    row->m_all = er->m_all;
    row->m_full = er->m_full;
    row->est_cpu = er->cpu_seconds;
}

static void fill_render(StudyRow *row, const TrcRenderResult *res)
{
    const TrcKindCount *p = &res->cnt.k[TRC_K_PRIMARY];
    double rays = 0, cells = 0, tests = 0;
    int k;
    for (k = 0; k < TRC_NKINDS; k++) {
        rays += (double)res->cnt.k[k].rays;
        cells += (double)res->cnt.k[k].cells;
        tests += (double)res->cnt.k[k].tests;
    }
    row->tr_rays = rays;
    row->tr_cells = rays > 0 ? cells / rays : 0;
    row->tr_tests = rays > 0 ? tests / rays : 0;
    row->tr_pcells = p->rays ? (double)p->cells / (double)p->rays : 0;
    row->tr_ptests = p->rays ? (double)p->tests / (double)p->rays : 0;
    row->tr_cpu = res->cpu;
}

int study_row(const StudyCfg *c, const StudySrc *s, int n, StudyRow *row, RcErr *err)
{
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    EstOptions eo;
    EstResult er = { 0 };    /* est_run reads er.machine */
    TrcRenderResult res;
    int rc = -1;
    memset(row, 0, sizeof *row);
    row->kind = s->is_model ? "model" : "scene";
    snprintf(row->name, sizeof row->name, "%s", s->name);
    row->n = n;
    if (study_enter(c, s, err) < 0)
        return -1;
    if (study_build(s, n, &t, err) < 0)
        goto done;
    est_options_default(&eo);
    if (est_run(t, &eo, &er, err) < 0)
        goto done;
    fill_estimate(row, &er);
    fill_m4(row, t);
    if (!(ts = trc_scene_new(t, err)))
        goto done;
    if (study_render(t, ts, s->view, c->tr_res, 1, c->tr_ad, c->nthreads, &res, err) < 0)
        goto done;
    fill_render(row, &res);
    study_random_rays(ts, t, c->nrandom, &row->rnd_cells, &row->rnd_tests, &row->rnd_hit);
    study_radiance_counts(s, n, &row->rp_cells, &row->rp_tests);
    rc = 0;
done:
    trc_scene_free(ts);
    oct_free(t);
    study_leave(c);
    if (rc < 0)
        rc_err_wrap(err, s->name, 0, "-n %d", n);
    return rc;
}
