/* t_calibrate.c — least squares and the calibration file. */
#include "test/tst.h"
#include "calibrate/calibrate.h"
#include <math.h>
#include <stdio.h>
#include <math.h>
#include <string.h>
#include <stdlib.h>

/* Exact data y = 2·x1 + 3·x2 must give back a = 2, b = 3. */
TEST(calibrate_lsq_exact)
{
    double x1[] = { 1, 2, 3, 4 }, x2[] = { 1, 0, 2, 5 }, y[4], a, b;
    int i;
    for (i = 0; i < 4; i++)
        y[i] = 2 * x1[i] + 3 * x2[i];
    CHECK(cal_lsq2(x1, x2, y, NULL, 4, &a, &b) == 0);
    CHECK_NEAR(a, 2, 1e-12);
    CHECK_NEAR(b, 3, 1e-12);
}

/* Eight runs of four models ("m0".."m3"), with figures that are not
** collinear; times to be filled in by the caller. */
static void make_runs(CalRun r[8])
{
    memset(r, 0, 8 * sizeof *r);
    for (int i = 0; i < 8; i++) {
        snprintf(r[i].model, sizeof r[i].model, "m%d", i / 2);
        r[i].ct = 3 + i;
        r[i].mct = 10.0 / (1 + i);
        r[i].cells = 5 + i;
        r[i].tests = 3 + (i * 3) % 7;
        r[i].rays = 1000 * (i + 1);
    }
}

/* Runs made from known α = 1e-7, β = 4e-7 by four models: the fit recovers
** them, R² is 1, and leaving a model out predicts it without error. */
TEST(calibrate_fit_recovers_constants)
{
    CalRun r[8];
    CalFit f;
    RcErr e;
    int i;
    make_runs(r);
    for (i = 0; i < 8; i++)
        r[i].seconds = r[i].rays * (1e-7 * r[i].ct + 4e-7 * r[i].mct);
    CHECK(cal_fit(r, 8, &f, &e) == 0);
    CHECK_NEAR(f.alpha, 1e-7, 1e-15);
    CHECK_NEAR(f.beta, 4e-7, 1e-15);
    CHECK_NEAR(f.r2, 1, 1e-9);
    CHECK(f.loo_mape < 1e-6);
}

TEST(calibrate_file_roundtrip)
{
    char path[600];
    CalFit f = { 0 }, g;
    RcErr e;
    FILE *fp;
    f.alpha = 1.25e-7;
    f.beta = 3.5e-8;
    f.r2 = 0.9;
    snprintf(path, sizeof path, "%s/sub/calib.json", tst_tmpdir());
    CHECK(cal_save(path, &f, "test", &e) == 0);
    CHECK(cal_load(path, &g, &e) == 1);
    CHECK_NEAR(g.alpha, f.alpha, 1e-16);
    CHECK_NEAR(g.beta, f.beta, 1e-16);
    snprintf(path, sizeof path, "%s/none.json", tst_tmpdir());
    CHECK(cal_load(path, &g, &e) == 0);
    snprintf(path, sizeof path, "%s/bad.json", tst_tmpdir());
    fp = fopen(path, "w");
    fputs("{ \"alpha\": \"x\" }", fp);
    fclose(fp);
    CHECK(cal_load(path, &g, &e) == -1);
}

/* The fixtures' render-counts.txt is a runs file (space separated). */
TEST(calibrate_reads_render_counts)
{
    const char *p = tst_fixture("render-counts.txt");
    CalRun *runs = NULL;
    int n = 0;
    RcErr e;
    if (!p) {
        tst_skip(t, "render-counts.txt not found");
        return;
    }
    if (cal_read_runs_csv(p, &runs, &n, &e) < 0) {
        FAILF("%s:%d: %s", e.file, e.line, e.msg);
        return;
    }
    CHECK(n > 10);
    CHECK(strcmp(runs[0].path, "prims.n2.oct") == 0);
    CHECK(strcmp(runs[0].model, "prims") == 0);
    CHECK(runs[0].rays == 10341);
    CHECK(runs[1].ab == 1);
    rc_free(runs);
}

static int count(const char *s, const char *pat)
{
    int n = 0;
    for (s = strstr(s, pat); s; s = strstr(s + 1, pat))
        n++;
    return n;
}

/* A plot of two series has one dot per point plus one per legend entry,
** a line per series, and the figures in the legend. */
TEST(calibrate_svg_scatter)
{
    double x1[] = { 1, 2, 3 }, y1[] = { 1.1, 2.1, 2.9 }, x2[] = { 5, 6 }, y2[] = { 4, 7 };
    CalSeries s[2] = { { "office", x1, y1, 3 }, { "balls", x2, y2, 2 } };
    char path[600];
    char *svg;
    RcErr e;
    snprintf(path, sizeof path, "%s/p.svg", tst_tmpdir());
    CHECK(cal_svg_scatter(path, "Estimated vs actual", "estimate", "measured", s, 2, 1, &e) == 0);
    svg = tst_slurp(path, NULL);
    CHECK(svg != NULL);
    if (!svg)
        return;
    CHECK(strncmp(svg, "<svg ", 5) == 0);
    CHECK(strstr(svg, "</svg>") != NULL);
    CHECK_EQ_INT(count(svg, "<circle"), 3 + 2 + 2);
    CHECK(strstr(svg, "office") && strstr(svg, "MAPE="));
    free(svg);
}

/* Number after "key": in a JSON text (first occurrence after `from`). */
static double json_num(const char *s, const char *key)
{
    char pat[64];
    const char *p;
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    p = s ? strstr(s, pat) : NULL;
    return p ? atof(p + strlen(pat)) : -1;
}

/* The ray-count model against the tracer it models: the rays `raycost
** estimate -x -y -ab -ad` predicts for a model's view and what `raycost
** trace` then spawns on the same octree must agree within the issue's
** 15 %.  (Both come from our code, but the prediction never runs the
** render: it is the model being checked, not a copy of the count.) */
TEST(calibrate_ray_model_predicts_trace)
{
    static const char *const models[] = { "office", "balls", "crate", "teapot" };
    char cmd[4096], *out = NULL, *view = NULL, *p;
    size_t k;
    for (k = 0; k < sizeof models / sizeof models[0]; k++) {
        double pred, meas;
        int ab;
        snprintf(cmd, sizeof cmd, "%s model %s -s 0.25 --view", tst_raycost(), models[k]);
        if (tst_run(cmd, &view, NULL, NULL) != 0 || !view) {
            FAILF("%s: no view", models[k]);
            free(view);
            continue;
        }
        if ((p = strchr(view, '\n')))
            *p = '\0';
        snprintf(cmd, sizeof cmd, "cd %s && %s model %s -s 0.25 > m.rad && %s oconv -f m.rad > m.oct",
                 tst_tmpdir(), tst_raycost(), models[k], tst_raycost());
        CHECK(tst_run(cmd, NULL, NULL, NULL) == 0);
        for (ab = 0; ab <= 1; ab++) {
            snprintf(cmd, sizeof cmd, "cd %s && RAYCOST_CALIB=none.json %s estimate --mini m.oct %s -x 40 -y 40 -ab %d -ad 8 "
                     "--json", tst_tmpdir(), tst_raycost(), view, ab);
            if (tst_run(cmd, &out, NULL, NULL) != 0) {
                FAILF("%s: %s failed", models[k], cmd);
                free(out);
                continue;
            }
            pred = json_num(strstr(out, "\"render\""), "rays");
            free(out);
            snprintf(cmd, sizeof cmd, "cd %s && %s trace --mini m.oct %s -x 40 -y 40 -ab %d -ad 8 "
                     "--json -q -t 1", tst_tmpdir(), tst_raycost(), view, ab);
            if (tst_run(cmd, &out, NULL, NULL) != 0) {
                FAILF("%s: %s failed", models[k], cmd);
                free(out);
                continue;
            }
            meas = json_num(out, "rays");
            free(out);
            tst_note(t, "%s -ab %d: predicted %.0f rays, traced %.0f (%+.1f %%)", models[k], ab,
                     pred, meas, 100 * (pred - meas) / meas);
            if (!(meas > 0 && fabs(pred - meas) <= 0.15 * meas))
                FAILF("%s -ab %d: predicted %.0f rays, traced %.0f", models[k], ab, pred, meas);
        }
        free(view);
    }
}

/* The counts form from exact data y = c + a·cells + b·tests: the
** non-negative fit recovers all three; with a negative "true" intercept
** (not a cost) it keeps c at 0 and the others non-negative. */
TEST(calibrate_counts_form_exact)
{
    CalRun r[8];
    CalFit f;
    RcErr e;
    int i;
    make_runs(r);
    for (i = 0; i < 8; i++)
        r[i].seconds = r[i].rays * (2e-7 + 3e-8 * r[i].cells + 5e-8 * r[i].tests);
    CHECK(cal_fit(r, 8, &f, &e) == 0);
    CHECK_NEAR(f.c_ray, 2e-7, 1e-15);
    CHECK_NEAR(f.a_cells, 3e-8, 1e-15);
    CHECK_NEAR(f.b_tests, 5e-8, 1e-15);
    CHECK(f.loo_mape_counts < 1e-6);
    for (i = 0; i < 8; i++)
        r[i].seconds = r[i].rays * (-1e-7 + 3e-8 * r[i].cells + 5e-8 * r[i].tests);
    CHECK(cal_fit(r, 8, &f, &e) == 0);
    CHECK(f.c_ray >= 0 && f.a_cells >= 0 && f.b_tests >= 0);
    CHECK(f.c_ray == 0);
}
