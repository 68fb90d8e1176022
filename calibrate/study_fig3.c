/*
** study_fig3.c — the paper's figure 3 on our scenes: estimated against
** measured traversal cost (cells per ray) and intersection tests per
** ray, the CSV behind it, and a table of how each variant of the
** estimator does: 8^-h or 4^-h weights in p̄, box or area blocking, m̄
** over all leaves or over full leaves only.
*/
#include "calibrate/study.h"

#include <math.h>
#include <string.h>

const char *const study_variant_name[SV_N] = {
    "box, 8^-h, m all", "box, 4^-h, m all", "area, 8^-h, m all", "area, 4^-h, m all",
    "box, 8^-h, m full", "box, 4^-h, m full", "area, 8^-h, m full", "area, 4^-h, m full",
    "box, 8^-h, m4 all", "box, 4^-h, m4 all", "area, 8^-h, m4 all", "area, 4^-h, m4 all",
    "box, 8^-h, m4 full", "box, 4^-h, m4 full", "area, 8^-h, m4 full", "area, 4^-h, m4 full",
};

double study_est_cells(const StudyRow *r, int v)
{
    switch (v % 4) {
    case 0: return r->ct8_box;
    case 1: return r->ct4_box;
    case 2: return r->ct8_area;
    default: return r->ct4_area;
    }
}

double study_est_tests(const StudyRow *r, int v)
{
    double m;
    switch (v / 4) {
    case 0: m = r->m_all; break;
    case 1: m = r->m_full; break;
    case 2: m = r->m4_all; break;
    default: m = r->m4_full; break;
    }
    return m * study_est_cells(r, v);
}

double study_mape(const double *est, const double *meas, int n)
{
    double s = 0;
    int i, m = 0;
    for (i = 0; i < n; i++)
        if (meas[i] > 0 && est[i] == est[i]) {
            s += fabs(est[i] - meas[i]) / meas[i];
            m++;
        }
    return m ? 100 * s / m : NAN;
}

double study_r2_line(const double *x, const double *y, int n, double *a, double *b)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, d, st, sr = 0;
    int i;
    for (i = 0; i < n; i++) {
        sx += x[i]; sy += y[i];
        sxx += x[i] * x[i]; sxy += x[i] * y[i]; syy += y[i] * y[i];
    }
    d = n * sxx - sx * sx;
    *b = d != 0 ? (n * sxy - sx * sy) / d : 0;
    *a = n ? (sy - *b * sx) / n : 0;
    st = syy - sy * sy / (n ? n : 1);
    for (i = 0; i < n; i++) {
        double e = y[i] - (*a + *b * x[i]);
        sr += e * e;
    }
    return st > 0 ? 1 - sr / st : 1;
}

int study_write_file(const StudyCfg *c, const char *name, const RcBuf *b, RcErr *err)
{
    char path[2048];
    FILE *fp;
    snprintf(path, sizeof path, "%s/%s", c->outdir, name);
    if (!(fp = fopen(path, "w")))
        return rc_fail(err, path, 0, "cannot write");
    if (b->len)
        fwrite(b->s, 1, b->len, fp);
    if (fclose(fp) != 0)
        return rc_fail(err, path, 0, "cannot write");
    return 0;
}

static void num(RcBuf *b, double v)
{
    if (v != v || v < -0.5e300)
        rc_buf_puts(b, ",");
    else
        rc_buf_printf(b, ",%.6g", v);
}

int study_write_csv(const StudyCfg *c, const StudyRow *rows, int nrows, RcErr *err)
{
    RcBuf b = { 0 };
    int i, rc;
    rc_buf_puts(&b, "kind,name,n,objects,leaves,full,dbar,p8_box,p4_box,p8_area,p4_area,"
                    "ct8_box,ct4_box,ct8_area,ct4_area,m_all,m_full,mct,est_cpu,"
                    "trace_rays,trace_cells,trace_tests,trace_primary_cells,"
                    "trace_primary_tests,trace_cpu,random_cells,random_tests,random_hit,"
                    "radiance_cells,radiance_tests,m4_all,m4_full\n");
    for (i = 0; i < nrows; i++) {
        const StudyRow *r = &rows[i];
        rc_buf_printf(&b, "%s,%s,%d,%ld,%ld,%ld", r->kind, r->name, r->n, r->objects,
                      r->leaves, r->full);
        num(&b, r->dbar);
        num(&b, r->p8_box); num(&b, r->p4_box); num(&b, r->p8_area); num(&b, r->p4_area);
        num(&b, r->ct8_box); num(&b, r->ct4_box); num(&b, r->ct8_area); num(&b, r->ct4_area);
        num(&b, r->m_all); num(&b, r->m_full); num(&b, r->m_all * r->ct8_box);
        num(&b, r->est_cpu);
        num(&b, r->tr_rays); num(&b, r->tr_cells); num(&b, r->tr_tests);
        num(&b, r->tr_pcells); num(&b, r->tr_ptests); num(&b, r->tr_cpu);
        num(&b, r->rnd_cells); num(&b, r->rnd_tests); num(&b, r->rnd_hit);
        num(&b, r->rp_cells >= 0 ? r->rp_cells : NAN);
        num(&b, r->rp_tests >= 0 ? r->rp_tests : NAN);
        num(&b, r->m4_all);
        num(&b, r->m4_full);
        rc_buf_putc(&b, '\n');
    }
    rc = study_write_file(c, "data.csv", &b, err);
    rc_buf_free(&b);
    return rc;
}

/* What a row is compared against. */
enum { MS_RENDER, MS_PRIMARY, MS_RANDOM, MS_RADIANCE, MS_N };
static const char *const meas_name[MS_N] = {
    "render, all rays", "render, primary rays", "random rays", "Radiance rpict (fixtures)"
};

static double measured(const StudyRow *r, int ms, int tests)
{
    switch (ms) {
    case MS_RENDER: return tests ? r->tr_tests : r->tr_cells;
    case MS_PRIMARY: return tests ? r->tr_ptests : r->tr_pcells;
    case MS_RANDOM: return tests ? r->rnd_tests : r->rnd_cells;
    default: return tests ? r->rp_tests : r->rp_cells;
    }
}

/* One figure: a series per scene, estimate (variant v) against measure ms. */
static int plot(const StudyCfg *c, const StudyRow *rows, int nrows, int tests, int v, int ms,
                const char *file, const char *title, RcErr *err)
{
    double x[512], y[512];
    CalSeries s[STUDY_MAXSRC];
    char path[2048];
    int ns = 0, m = 0, i;
    for (i = 0; i < nrows && m < 512; i++) {
        double e = tests ? study_est_tests(&rows[i], v) : study_est_cells(&rows[i], v);
        double a = measured(&rows[i], ms, tests);
        if (!(a > 0) || e != e)
            continue;
        if (ns == 0 || strcmp(s[ns - 1].name, rows[i].name)) {
            if (ns == STUDY_MAXSRC)
                break;
            s[ns].name = rows[i].name;
            s[ns].x = x + m;
            s[ns].y = y + m;
            s[ns].n = 0;
            ns++;
        }
        x[m] = e;
        y[m] = a;
        s[ns - 1].n++;
        m++;
    }
    snprintf(path, sizeof path, "%s/%s", c->outdir, file);
    return cal_svg_scatter(path, title,
                           tests ? "estimated tests per ray (m̄Ct)" : "estimated cells per ray (Ct)",
                           tests ? "measured tests per ray" : "measured cells per ray",
                           s, ns, 1, err);
}

/* MAPE and pooled r² of variant v against measure ms over all rows. */
static void score(const StudyRow *rows, int nrows, int v, int ms, int tests, double *mape,
                  double *r2, int *npts)
{
    double e[512] = { 0 }, a[512] = { 0 }, lo, sl;
    int i, m = 0;
    for (i = 0; i < nrows && m < 512; i++) {
        double ev = tests ? study_est_tests(&rows[i], v) : study_est_cells(&rows[i], v);
        double av = measured(&rows[i], ms, tests);
        if (!(av > 0) || ev != ev)
            continue;
        e[m] = ev;
        a[m] = av;
        m++;
    }
    *npts = m;
    *mape = study_mape(e, a, m);
    *r2 = m > 2 ? study_r2_line(e, a, m, &lo, &sl) : NAN;
}

static void variant_table(const StudyRow *rows, int nrows, RcBuf *md, int tests)
{
    StudySummary *sum = study_summary();
    int v, ms, np;
    rc_buf_printf(md, "\n| %s variant | ", tests ? "tests/ray (m̄Ct)" : "cells/ray (Ct)");
    for (ms = 0; ms < MS_N; ms++)
        rc_buf_printf(md, "%s: MAPE | r² | ", meas_name[ms]);
    rc_buf_puts(md, "\n|---|");
    for (ms = 0; ms < MS_N; ms++)
        rc_buf_puts(md, "---:|---:|");
    rc_buf_putc(md, '\n');
    for (v = 0; v < (tests ? SV_N : 4); v++) {
        const char *nm = study_variant_name[v];
        rc_buf_printf(md, "| %.*s | ", tests ? (int)strlen(nm) : (int)(strchr(nm, 'm') - nm - 2), nm);
        for (ms = 0; ms < MS_N; ms++) {
            double mape, r2;
            score(rows, nrows, v, ms, tests, &mape, &r2, &np);
            if (ms == MS_RANDOM && !tests) {
                sum->mape_cells_rnd[v] = mape;
                sum->r2_cells_rnd[v] = r2;
            }
            if (ms == MS_RENDER || ms == MS_RADIANCE) {
                double *mp = ms == MS_RENDER ? (tests ? sum->mape_tests : sum->mape_cells)
                                             : (tests ? sum->mape_tests_rp : sum->mape_cells_rp);
                int *best = ms == MS_RENDER ? (tests ? &sum->best_tests : &sum->best_cells)
                                            : (tests ? &sum->best_tests_rp : &sum->best_cells_rp);
                mp[v] = np ? mape : NAN;
                if (ms == MS_RENDER)
                    (tests ? sum->r2_tests : sum->r2_cells)[v] = r2;
                if (np && (v == 0 || !(mp[*best] <= mape)))
                    *best = v;
            }
            if (np == 0)
                rc_buf_puts(md, "– | – | ");
            else
                rc_buf_printf(md, "%.1f %% | %.3f | ", mape, r2);
        }
        rc_buf_putc(md, '\n');
    }
}

/* Per source, the mean signed error of the headline estimate. */
static void source_table(const StudyRow *rows, int nrows, RcBuf *md)
{
    StudySummary *sum = study_summary();
    int i = 0, j;
    rc_buf_puts(md, "\n| scene | mean error, cells/ray | mean error, tests/ray |\n|---|---:|---:|\n");
    sum->nsrc = 0;
    while (i < nrows && sum->nsrc < STUDY_MAXSRC) {
        double ec = 0, et = 0;
        int m = 0;
        for (j = i; j < nrows && !strcmp(rows[j].name, rows[i].name); j++, m++) {
            ec += (rows[j].ct8_box - rows[j].tr_cells) / rows[j].tr_cells;
            et += (rows[j].m_all * rows[j].ct8_box - rows[j].tr_tests) / rows[j].tr_tests;
        }
        snprintf(sum->name[sum->nsrc], sizeof sum->name[0], "%s", rows[i].name);
        sum->err_cells[sum->nsrc] = 100 * ec / m;
        sum->err_tests[sum->nsrc] = 100 * et / m;
        rc_buf_printf(md, "| %s | %+.0f %% | %+.0f %% |\n", rows[i].name, 100 * ec / m,
                      100 * et / m);
        sum->nsrc++;
        i = j;
    }
}

/* Per scene, the headline estimate's error and the measured spread. */
static void scene_table(const StudyRow *rows, int nrows, RcBuf *md)
{
    int i = 0;
    rc_buf_puts(md, "\n| scene | -n | Ct | measured cells | error | m̄Ct | measured tests | error |"
                    " random cells | random tests |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (i = 0; i < nrows; i++) {
        const StudyRow *r = &rows[i];
        double et = r->m_all * r->ct8_box;
        rc_buf_printf(md, "| %s | %d | %.2f | %.2f | %+.0f %% | %.2f | %.2f | %+.0f %% | %.2f | %.2f |\n",
                      r->name, r->n, r->ct8_box, r->tr_cells,
                      r->tr_cells > 0 ? 100 * (r->ct8_box - r->tr_cells) / r->tr_cells : 0, et,
                      r->tr_tests, r->tr_tests > 0 ? 100 * (et - r->tr_tests) / r->tr_tests : 0,
                      r->rnd_cells, r->rnd_tests);
    }
}

int study_fig3(const StudyCfg *c, const StudyRow *rows, int nrows, RcBuf *md, RcErr *err)
{
    if (plot(c, rows, nrows, 0, SV_BOX8_ALL, MS_RENDER, "fig3-traversal.svg",
             "Fig 3 left: traversal cost, estimate vs -ab 1 render", err) < 0 ||
        plot(c, rows, nrows, 1, SV_BOX8_ALL, MS_RENDER, "fig3-tests.svg",
             "Fig 3 right: intersection tests, estimate vs -ab 1 render", err) < 0 ||
        plot(c, rows, nrows, 0, SV_BOX8_ALL, MS_RANDOM, "fig3-traversal-random.svg",
             "Traversal cost, estimate vs random rays", err) < 0 ||
        plot(c, rows, nrows, 1, SV_BOX8_ALL, MS_RANDOM, "fig3-tests-random.svg",
             "Intersection tests, estimate vs random rays", err) < 0 ||
        plot(c, rows, nrows, 0, SV_BOX4_ALL, MS_RENDER, "fig3-traversal-4h.svg",
             "Traversal cost, Ct with p̄ weighted 4^-h, vs render", err) < 0 ||
        plot(c, rows, nrows, 1, SV_BOX4_ALL4, MS_RENDER, "fig3-tests-4h.svg",
             "Tests, m̄ and p̄ weighted 4^-h, vs render", err) < 0)
        return -1;
    rc_buf_puts(md, "\n### Variants of the estimator\n\nMean absolute percentage error of the "
                    "estimate against each measurement over every (scene, -n) point, and r² "
                    "of a least-squares line through all points (how well the estimate "
                    "*ranks* octrees even when its scale is off).\n");
    variant_table(rows, nrows, md, 0);
    variant_table(rows, nrows, md, 1);
    rc_buf_puts(md, "\n### Where it fails: mean signed error per scene over its -n values "
                    "(headline estimate against the render)\n");
    source_table(rows, nrows, md);
    study_summary()->have3 = 1;
    rc_buf_puts(md, "\n### Every point (headline estimate: box blocking, 8^-h, m̄ over all "
                    "leaves; measured: the -ab 1 render, all rays)\n");
    scene_table(rows, nrows, md);
    return 0;
}
