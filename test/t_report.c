/*
** t_report.c — the cost image and the quote (`raycost report`).
**
** The cost image must agree with the counts: its pixels sum to the cells
** and tests the trace counted, and its colours read back (through the
** palette) to about that sum.  The quote is opened in a real headless
** browser (Debian's chromium; skipped by name when it is absent): no
** console message at all (the page's content security policy makes any
** request for something from elsewhere one), every number in the
** rendered DOM equal to its JSON twin and its text a rounding of it, and a
** screenshot that is not one colour.  The commands the quote lists give
** its numbers again.
*/
#include "test/tst.h"
#include "test/t_report_png.h"
#include "calibrate/calibrate.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A room (genbox, inward), a ball, a lamp, a mirror, a glass pane, and a
** degenerate polygon the check warns about. */
static const char room_rad[] =
    "void light lamp 0 0 3 60 60 60\n"
    "lamp sphere bulb 0 0 4 1.5 1.5 1.8 0.1\n"
    "void plastic grey 0 0 5 .6 .6 .6 0 0\n"
    "void plastic red 0 0 5 .7 .1 .1 0 0\n"
    "void mirror glossy 0 0 3 .8 .8 .8\n"
    "void glass pane 0 0 3 .9 .9 .9\n"
    "!genbox grey room 3 3 2 -i\n"
    "red sphere ball 0 0 4 1.2 1.6 0.4 0.4\n"
    "red sphere ball2 0 0 4 2.2 2.0 0.3 0.3\n"
    "glossy polygon wallmirror 0 0 12 0.01 0.5 0.3 0.01 2.5 0.3 0.01 2.5 1.5 0.01 0.5 1.5\n"
    "pane polygon window 0 0 12 1 0.6 0.2 2 0.6 0.2 2 0.6 1.0 1 0.6 1.0\n"
    "grey polygon flat 0 0 9 0 0 0 1 1 1 2 2 2\n";

static const char room_view[] = "-vp 2.8 0.2 1.2 -vd -1 1 -0.25 -vu 0 0 1 -vh 60 -vv 45";

/* A calibration file of made-up constants (the page shows them as given). */
static const char calib_json[] =
    "{\n  \"machine\": \"test-box\",\n  \"created\": 0,\n  \"alpha\": 2e-07,\n"
    "  \"beta\": 3e-07,\n  \"r2\": 0.95,\n  \"loo_mape\": 12.5,\n  \"a_cells\": 1e-07,\n"
    "  \"b_tests\": 2e-07,\n  \"c_ray\": 1e-06,\n  \"loo_mape_counts\": 8.25,\n"
    "  \"r2_counts\": 0.97,\n  \"runs\": 10,\n"
    "  \"rpict_renderer\": \"RADIANCE 5.4a (test)\",\n  \"rpict_machine\": \"test-box\",\n"
    "  \"rpict_c0\": 0.01,\n  \"rpict_c_primary\": 1e-06,\n  \"rpict_c_shadow\": 1e-06,\n"
    "  \"rpict_c_diffuse\": 1e-06,\n  \"rpict_c_other\": 1e-06,\n  \"rpict_c_cell\": 1e-07,\n"
    "  \"rpict_c_test\": 2e-07,\n  \"rpict_c_record\": 1e-05,\n  \"rpict_loo_mape\": 0.07,\n"
    "  \"rpict_runs\": 9\n}\n";

static const char *tmp_file(const char *name, const char *text)
{
    static char path[8][600];
    static int k;
    char *p = path[k++ % 8];
    snprintf(p, 600, "%s/%s", tst_tmpdir(), name);
    if (text) {
        FILE *fp = fopen(p, "w");
        if (fp) {
            fputs(text, fp);
            fclose(fp);
        }
    }
    return p;
}

static double json_num(const char *json, const char *key)
{
    double v = NAN;
    if (!json || !rc_json_number(json, key, &v))
        return NAN;
    return v;
}

/* ---- the per-pixel cost of the render loop ------------------------------- */

static int render_room_quietly(int nthreads, float *cost, TrcRenderResult *res, RcErr *err)
{
    RadScene *sc = rad_scene_new(NULL);
    OctTree *t = NULL;
    OctParams op;
    TrcScene *ts = NULL;
    TrcStage *st = NULL;
    TrcShadeParams sp = { 1, 16, 7, 2e-3 };
    TrcRenderParams rp;
    TrcImage img = { 0, 0, NULL };
    int rc = -1;
    oct_params_default(&op);
    if (!sc || rad_read_text(sc, "room.rad", ".", room_rad, sizeof room_rad - 1, err) < 0) {
        rad_scene_free(sc);
        return -1;
    }
    if (oct_build(&t, sc, &op, err) < 0)
        return -1;
    memset(&rp, 0, sizeof rp);
    if (cal_view_parse(&rp.view, room_view, err) < 0)
        goto done;
    rp.xres = 40;
    rp.yres = 30;
    rp.seed = 7;
    rp.nthreads = nthreads;
    rp.quiet = 1;
    rp.cost = cost;
    if ((ts = trc_scene_new(t, err)) && (st = trc_stage_new(ts, &sp, err)))
        rc = trc_render(st, &rp, &img, res, err);
done:
    trc_image_free(&img);
    trc_stage_free(st);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

/* The degenerate polygon's warning is meant. */
static int render_room(int nthreads, float *cost, TrcRenderResult *res, RcErr *err)
{
    int rc;
    rc_set_warnings(0);
    rc = render_room_quietly(nthreads, cost, res, err);
    rc_set_warnings(1);
    return rc;
}

/* Each pixel's cost is the cells + tests of its rays: the image sums to
** the counters' totals, whatever the thread count, pixel for pixel. */
TEST(report_cost_pixels_sum_to_counts)
{
    enum { N = 40 * 30 };
    static float c1[N], c2[N];
    TrcRenderResult r1, r2;
    RcErr err = { 0 };
    double s1 = 0, total = 0;
    long diffuse = 0, same = 0;
    if (render_room(1, c1, &r1, &err) < 0 || render_room(2, c2, &r2, &err) < 0) {
        FAILF("render: %s", err.msg);
        return;
    }
    for (int k = 0; k < TRC_NKINDS; k++)
        total += (double)(r1.cnt.k[k].cells + r1.cnt.k[k].tests);
    diffuse = (long)r1.cnt.k[TRC_K_DIFFUSE].rays;
    for (int i = 0; i < N; i++) {
        s1 += c1[i];
        same += c1[i] == c2[i];
    }
    CHECK(diffuse > 0);                 /* all kinds are in: -ab 1 */
    CHECK(r1.cnt.k[TRC_K_SHADOW].rays > 0 && r1.cnt.k[TRC_K_SPECULAR].rays > 0);
    CHECK_EQ_INT((long long)s1, (long long)total);
    CHECK_EQ_INT(same, N);
    tst_note(t, "%.0f cells + tests over %d pixels", total, N);
}

/* The same for raycost trace's rpict policy: each traced pixel gets the
** walks it started; the start-up's walks are in no pixel. */
TEST(report_cost_pixels_rpict)
{
    static const char *const view[] = { "-vp", "2.8", "0.2", "1.2", "-vd", "-1", "1", "-0.25",
                                        "-vh", "60", "-vv", "45", "-ab", "1", "-ad", "16" };
    RadScene *sc = rad_scene_new(NULL);
    OctTree *tree = NULL;
    OctParams op;
    TrcScene *ts = NULL;
    TrcROpts o;
    TrcImage img = { 0, 0, NULL };
    TrcRPResult res;
    RcErr err = { 0 };
    float *cost = NULL;
    double sum = 0, total = 0;
    oct_params_default(&op);
    trc_ropts_default(&o, TRC_RPICT);
    for (int i = 0, n = (int)(sizeof view / sizeof view[0]), k; i < n; i += k > 0 ? k : 1)
        CHECK((k = trc_ropts_option(&o, n - i, (char **)view + i, &err)) > 0);
    o.xres = 40;
    o.yres = 30;
    rc_set_warnings(0);
    if (!sc || rad_read_text(sc, "room.rad", ".", room_rad, sizeof room_rad - 1, &err) < 0
        || oct_build(&tree, sc, &op, &err) < 0 || trc_ropts_finish(&o, &err) < 0
        || !(ts = trc_scene_new(tree, &err))
        || !(cost = calloc((size_t)o.xres * o.yres, sizeof *cost))
        || trc_rpict_render(ts, &o, &img, cost, &res, &err) < 0) {
        FAILF("rpict pass: %s", err.msg);
    } else {
        for (int k = 0; k < TRC_NKINDS; k++)
            total += (double)(res.cnt.k[k].cells + res.cnt.k[k].tests
                              - res.startup.k[k].cells - res.startup.k[k].tests);
        for (int i = 0; i < o.xres * o.yres; i++)
            sum += cost[i];
        CHECK(total > 0);
        CHECK_EQ_INT((long long)sum, (long long)total);
        tst_note(t, "%.0f cells + tests in the pixels of %d x %d", sum, o.xres, o.yres);
    }
    rc_set_warnings(1);
    free(cost);
    trc_image_free(&img);
    trc_scene_free(ts);
    oct_free(tree);
}

/* ---- raycost trace --cost-image ------------------------------------------ */

static int palette_index(const unsigned char *c, const unsigned char pal[][3], int n)
{
    int best = -1;
    long bestd = 1L << 30;
    for (int i = 0; i < n; i++) {
        long d = 0;
        for (int k = 0; k < 3; k++)
            d += (long)(c[k] - pal[i][k]) * (c[k] - pal[i][k]);
        if (d < bestd) {
            bestd = d;
            best = i;
        }
    }
    return bestd <= 12 ? best : -1;
}

/* The PNG read back through the palette: each image pixel's cost to
** within the palette's steps, so the colours sum to the counts (3 %):
** all cells and tests (mini tracer), or those in pixels (rpict: its
** start-up walks are in none, and the scale's sum must say less). */
static void check_cost_png(Tst *t, const char *png, const char *json, int rpict)
{
    enum { NPAL = 2048 };
    static unsigned char pal[NPAL][3];
    double lo = json_num(json, "lo"), hi = json_num(json, "hi"), sum = 0;
    double cells = json_num(json, "cells"), tests = json_num(json, "tests");
    int m = (int)json_num(json, "magnify"), leg = (int)json_num(json, "legend_width");
    int xres = (int)json_num(json, "xres"), yres = (int)json_num(json, "yres");
    int w, h, unread = 0;
    size_t n;
    unsigned char *bytes = (unsigned char *)tst_slurp(png, &n), *rgb = NULL;
    if (rpict) {
        CHECK(json_num(json, "sum") > 0 && json_num(json, "sum") < cells + tests);
        cells = json_num(json, "sum");
        tests = 0;
    } else
        CHECK_EQ_INT((long long)json_num(json, "sum"), (long long)(cells + tests));
    if (!bytes || tp_png_read(bytes, n, &rgb, &w, &h) < 0) {
        FAILF("%s: not a PNG we can read", png);
        free(bytes);
        return;
    }
    CHECK_EQ_INT(w, (int)json_num(json, "width"));
    CHECK_EQ_INT(h, (int)json_num(json, "height"));
    CHECK_EQ_INT(w, leg + xres * m);
    for (int i = 0; i < NPAL; i++)
        trc_cost_palette((double)i / (NPAL - 1), pal[i]);
    for (int y = 0; y < yres; y++)
        for (int x = 0; x < xres; x++) {
            const unsigned char *c = rgb + 3 * ((size_t)(y * m) * w + leg + x * m);
            int i;
            if (!c[0] && !c[1] && !c[2])
                continue;               /* black: cost 0 */
            if ((i = palette_index(c, pal, NPAL)) < 0) {
                unread++;
                continue;
            }
            sum += lo * pow(hi / lo, (double)i / (NPAL - 1));
        }
    CHECK_EQ_INT(unread, 0);
    if (!(fabs(sum - (cells + tests)) <= 0.03 * (cells + tests)))
        FAILF("colours sum to %.0f, the trace counted %.0f cells + tests", sum, cells + tests);
    /* the legend: its bar runs from the top colour down to the bottom one */
    {
        int bx = 8;
        const unsigned char *top = rgb + 3 * ((size_t)25 * w + bx);
        const unsigned char *bot = rgb + 3 * ((size_t)(h - 10) * w + bx);
        CHECK(palette_index(top, pal, NPAL) > NPAL * 9 / 10);
        CHECK(palette_index(bot, pal, NPAL) >= 0 && palette_index(bot, pal, NPAL) < NPAL / 10);
    }
    tst_note(t, "colours sum to %.0f, counts %.0f", sum, cells + tests);
    free(rgb);
    free(bytes);
}

TEST(report_trace_cost_image)
{
    const char *scene = tmp_file("room.rad", room_rad), *png = tmp_file("cost.png", NULL);
    const char *hdr = tmp_file("cost.hdr", NULL);
    char cmd[4096], *out = NULL, *err = NULL, *txt;
    size_t n;
    snprintf(cmd, sizeof cmd, "%s trace --mini %s -x 48 -y 36 -ab 1 -ad 8 -q --no-predict "
             "--cost-image '%s' --json '%s'", tst_raycost(), room_view, png, scene);
    if (tst_run(cmd, &out, NULL, &err) != 0) {
        FAILF("%s: %s", cmd, err ? err : "");
    } else {
        CHECK(strstr(out, "\"cost_image\": {") != NULL);
        check_cost_png(t, png, out, 0);
    }
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s trace --mini %s -x 48 -y 36 -q --no-predict --cost-image '%s' "
             "--json '%s'", tst_raycost(), room_view, hdr, scene);
    if (tst_run(cmd, &out, NULL, NULL) == 0) {
        char res[64];
        snprintf(res, sizeof res, "\n-Y %d +X %d\n", (int)json_num(out, "height"),
                 (int)json_num(out, "width"));
        txt = tst_slurp(hdr, &n);
        CHECK(txt && n > 10 && !memcmp(txt, "#?RADIANCE", 10) && strstr(txt, res));
        free(txt);
    } else
        FAILF("%s failed", cmd);
    free(out);
    /* raycost trace's rpict policy */
    snprintf(cmd, sizeof cmd, "%s trace %s -x 48 -y 36 -q --cost-image '%s' --json '%s'",
             tst_raycost(), room_view, png, scene);
    if (tst_run(cmd, &out, NULL, &err) != 0)
        FAILF("%s: %s", cmd, err ? err : "");
    else
        check_cost_png(t, png, out, 1);
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s trace --mini %s -q --cost-image x.jpg '%s'", tst_raycost(), room_view,
             scene);
    CHECK(tst_run(cmd, NULL, NULL, &err) == 1 && err && strstr(err, "--cost-image"));
    free(err);
}

/* ---- the quote -------------------------------------------------------------- */

/* Run raycost report on the room: page and twin.  Returns the JSON or NULL. */
static char *make_quote(Tst *t, const char *input, const char *html, const char *extra)
{
    const char *calib = tmp_file("quote-calib.json", calib_json);
    char cmd[4096], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && %s report -c '%s' %s %s -x 320 -y 240 -ab 1 -ad 16 "
             "--pass-x 48 '%s' -o '%s' --json", tst_tmpdir(), tst_raycost(), calib, extra,
             room_view, input, html);
    if (tst_run(cmd, &out, NULL, &err) != 0) {
        FAILF("%s: %s", cmd, err ? err : "");
        free(out);
        out = NULL;
    }
    free(err);
    return out;
}

/* The number a text like "14 M", "2.3 h", "0.42", "8.3 %" stands for, and
** half a step of its last digit (what rounding may have taken off). */
static int read_human(const char *s, double *v, double *half)
{
    static const struct { const char *u; double f; } units[] = {
        { " k", 1e3 }, { " M", 1e6 }, { " G", 1e9 }, { " T", 1e12 }, { " s", 1 },
        { " min", 60 }, { " h", 3600 }, { " d", 86400 }, { " %", 1 }, { "", 1 }
    };
    char *end;
    const char *dot;
    int dec = 0;
    *v = strtod(s, &end);
    if (end == s)
        return 0;
    if ((dot = memchr(s, '.', (size_t)(end - s))))
        dec = (int)(end - dot - 1);
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (!strcmp(end, units[i].u)) {
            *v *= units[i].f;
            *half = 0.5 * pow(10, -dec) * units[i].f;
            return 1;
        }
    return 0;
}

/* Every <span ... data-key="K" data-value="V">TEXT</span> of the DOM:
** V equals the twin's figures.K, TEXT reads as V rounded.  Returns how
** many there were; keys seen go into seen (comma separated). */
static int check_dom_numbers(Tst *t, const char *dom, const char *json, char *seen, size_t nseen)
{
    const char *p = dom, *fig = json ? strstr(json, "\"figures\"") : NULL;
    int n = 0;
    snprintf(seen, nseen, ",");
    while ((p = strstr(p, "data-key=\""))) {
        char key[64], text[64];
        double v, jv, hv, half;
        const char *q = p + 10, *e = strchr(q, '"'), *dv, *gt, *lt;
        p = q;
        if (!e || (size_t)(e - q) >= sizeof key)
            break;
        snprintf(key, sizeof key, "%.*s", (int)(e - q), q);
        if (!(dv = strstr(e, "data-value=\"")) || !(gt = strchr(e, '>')) || dv > gt
            || !(lt = strchr(gt, '<'))) {
            FAILF("%s: no data-value or text", key);
            continue;
        }
        v = strtod(dv + 12, NULL);
        snprintf(text, sizeof text, "%.*s", (int)(lt - gt - 1), gt + 1);
        jv = fig ? json_num(fig, key) : NAN;
        if (!(v == jv || fabs(v - jv) <= 1e-12 * fabs(jv)))
            FAILF("%s: page %.17g, JSON %.17g", key, v, jv);
        if (!read_human(text, &hv, &half))
            FAILF("%s: text '%s' is not a number with a unit", key, text);
        else if (!(fabs(hv - v) <= half * (1 + 1e-9) + 1e-12 * fabs(v)))
            FAILF("%s: text '%s' is not %.17g rounded", key, text, v);
        if (strlen(seen) + strlen(key) + 2 < nseen) {
            strcat(seen, key);
            strcat(seen, ",");
        }
        n++;
    }
    return n;
}

/* chromium, if installed: the path, else NULL. */
static const char *chromium(void)
{
    static const char *const names[] = { "/usr/bin/chromium", "/usr/bin/chromium-browser" };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (access(names[i], X_OK) == 0)
            return names[i];
    return NULL;
}

static const char browser_flags[] = "--headless --no-sandbox --disable-gpu --hide-scrollbars "
    "--no-first-run --disable-extensions --user-data-dir=";

/* Distinct colours of a PNG (counted up to `cap`); -1 if unreadable. */
static int png_colours(const char *path, int cap, int *w, int *h)
{
    size_t n;
    unsigned char *d = (unsigned char *)tst_slurp(path, &n), *rgb = NULL;
    int found = 0;
    static unsigned seen[4096];
    if (!d || tp_png_read(d, n, &rgb, w, h) < 0) {
        free(d);
        return -1;
    }
    for (size_t i = 0; i < (size_t)*w * *h && found < cap && found < 4096; i++) {
        unsigned c = (unsigned)rgb[3 * i] << 16 | (unsigned)rgb[3 * i + 1] << 8 | rgb[3 * i + 2];
        int k;
        for (k = 0; k < found && seen[k] != c; k++)
            ;
        if (k == found)
            seen[found++] = c;
    }
    free(rgb);
    free(d);
    return found;
}

/* The page of one quote in chromium: no console message, the numbers of
** the DOM those of the twin, the keys expected there, and a screenshot
** (into shot) of many colours. */
static void check_in_browser(Tst *t, const char *br, const char *html, const char *json,
                             const char *shot)
{
    static const char *const keys[] = {
        "cpu_seconds", "core_hours", "cpu_seconds_low", "cpu_seconds_high", "loo_error_percent",
        "rays", "rays_shadow", "rays_diffuse", "Ct", "tests_per_ray", "depth_avg", "pass_rays",
        "cost_image_sum", "pass_cost", "region_1_share", "check_warnings"
    };
    char cmd[4096], seen[2048], *dom = NULL, *log = NULL;
    int n, w = 0, h = 0, colours;
    /* one run of the browser: the DOM it built, and a screenshot */
    snprintf(cmd, sizeof cmd, "%s %s'%s/chr' --enable-logging=stderr --v=0 "
             "--window-size=1000,1600 --screenshot='%s' --dump-dom 'file://%s'",
             br, browser_flags, tst_tmpdir(), shot, html);
    if (tst_run(cmd, &dom, NULL, &log) != 0 || !dom || !strstr(dom, "</html>")) {
        FAILF("%s: no DOM", cmd);
        goto done;
    }
    /* a console line would be a script error or a blocked request */
    if (log && strstr(log, ":CONSOLE"))
        FAILF("console messages: %s", strstr(log, ":CONSOLE"));
    n = check_dom_numbers(t, dom, json, seen, sizeof seen);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        char k[80];
        snprintf(k, sizeof k, ",%s,", keys[i]);
        if (!strstr(seen, k))
            FAILF("no %s in the page", keys[i]);
    }
    CHECK(strstr(dom, "flat") != NULL);         /* the check's warning is listed */
    CHECK(strstr(dom, "test-box") != NULL);     /* the calibration's machine */
    CHECK(strstr(dom, "data:image/png;base64,") != NULL);
    colours = png_colours(shot, 200, &w, &h);
    CHECK_EQ_INT(w, 1000);
    CHECK(colours >= 200);              /* text, charts, the two pictures */
    tst_note(t, "%d numbers checked in the DOM; screenshot %d x %d, %s%d colours", n, w, h,
             colours >= 200 ? ">= " : "", colours);
done:
    free(dom);
    free(log);
}

/* The cost image agrees with the counts: it sums to the pass's cells and
** tests but those of rpict's start-up, which belong to no pixel. */
static void check_cost_sums(Tst *t, const char *json)
{
    double sum = json_num(json, "cost_image_sum"), cost = json_num(json, "pass_cost");
    double startup = json_num(json, "pass_startup_cost");
    CHECK(sum > 0);
    if (!(sum == cost - startup))
        FAILF("cost image sums to %.17g, the pass counted %.17g - %.17g", sum, cost, startup);
    CHECK(json_num(json, "check_warnings") >= 1);
}

/* The default quote: an rpict render. */
TEST(report_page_in_browser)
{
    const char *br = chromium(), *scene = tmp_file("room.rad", room_rad);
    const char *html = tmp_file("quote.html", NULL), *shot = tmp_file("quote-shot.png", NULL);
    char *json;
    if (!br) {
        tst_skip(t, "chromium not installed (apt-get install chromium)");
        return;
    }
    if (!(json = make_quote(t, scene, html, "")))
        return;
    CHECK(strstr(json, "\"renderer\": \"rpict\"") != NULL);
    check_cost_sums(t, json);
    check_in_browser(t, br, html, json, shot);
    free(json);
}

/* The quote of a raycost trace --mini render. */
TEST(report_page_in_browser_mini)
{
    const char *br = chromium(), *scene = tmp_file("room.rad", room_rad);
    const char *html = tmp_file("quote-mini.html", NULL);
    const char *shot = tmp_file("quote-mini.png", NULL);
    char *json;
    if (!br) {
        tst_skip(t, "chromium not installed (apt-get install chromium)");
        return;
    }
    if (!(json = make_quote(t, scene, html, "--mini")))
        return;
    CHECK(strstr(json, "\"renderer\": \"raycost trace --mini\"") != NULL);
    check_cost_sums(t, json);
    CHECK(json_num(json, "pass_startup_cost") == 0);
    check_in_browser(t, br, html, json, shot);
    free(json);
}

/* ---- the commands the quote lists give its numbers again ------------------- */

/* The command of the twin's list whose "what" starts with `what`, with
** the program's path for "raycost"; NULL if none. */
static char *listed_command(const char *json, const char *what, char *buf, size_t n)
{
    char pat[128];
    const char *p, *q, *e;
    snprintf(pat, sizeof pat, "{\"what\": \"%s", what);
    if (!(p = strstr(json, pat)) || !(q = strstr(p, "\"command\": \"raycost ")))
        return NULL;
    q += strlen("\"command\": \"raycost");
    if (!(e = strstr(q, "\"}")))
        return NULL;
    snprintf(buf, n, "cd '%s' && %s%.*s", tst_tmpdir(), tst_raycost(), (int)(e - q), q);
    return buf;
}

static void check_reproduced(Tst *t, const char *json)
{
    char cmd[4096], *out = NULL;
    /* the octree figures */
    if (!listed_command(json, "the octree figures", cmd, sizeof cmd)
        || tst_run(cmd, &out, NULL, NULL) != 0) {
        FAILF("octree figures: no command, or it failed");
    } else {
        CHECK_EQ_INT((long long)json_num(out, "leaves"), (long long)json_num(json, "leaves"));
        /* raycost estimate prints twelve significant digits */
        CHECK_NEAR(json_num(out, "Ct"), json_num(json, "Ct"), 1e-9 * json_num(json, "Ct"));
        CHECK_NEAR(json_num(out, "tests_per_ray"), json_num(json, "tests_per_ray"),
                   1e-9 * json_num(json, "tests_per_ray"));
    }
    free(out);
    out = NULL;
    /* rays by kind and the time: raycost estimate's "render" (six digits) */
    if (!listed_command(json, "rays by kind", cmd, sizeof cmd)
        || tst_run(cmd, &out, NULL, NULL) != 0 || !strstr(out, "\"render\": {")) {
        FAILF("rays by kind: no command, or it failed");
    } else {
        const char *rd = strstr(out, "\"render\": {");
        CHECK_NEAR(json_num(rd, "rays"), json_num(json, "rays"), 1e-5 * json_num(json, "rays"));
        CHECK_NEAR(json_num(rd, "cpu_seconds"), json_num(json, "cpu_seconds"),
                   1e-5 * json_num(json, "cpu_seconds"));
    }
    free(out);
    out = NULL;
    /* the pass: the same counts */
    if (!listed_command(json, "the low-resolution pass", cmd, sizeof cmd)
        || tst_run(cmd, &out, NULL, NULL) != 0) {
        FAILF("pass: no command, or it failed");
    } else {
        double cells = json_num(out, "cells"), tests = json_num(out, "tests");
        CHECK(cells + tests == json_num(json, "pass_cost"));
        CHECK(json_num(out, "rays") == json_num(json, "pass_rays"));
    }
    free(out);
}

TEST(report_commands_reproduce)
{
    const char *scene = tmp_file("room.rad", room_rad);
    char *json;
    if ((json = make_quote(t, scene, tmp_file("quote-r.html", NULL), "")))
        check_reproduced(t, json);
    free(json);
    if ((json = make_quote(t, scene, tmp_file("quote-rm.html", NULL), "--mini")))
        check_reproduced(t, json);
    free(json);
}

/* An octree gives the quote of the scene it was built from. */
TEST(report_octree_input)
{
    const char *scene = tmp_file("room.rad", room_rad), *oct = tmp_file("room.oct", NULL);
    char cmd[2048], *a, *b;
    snprintf(cmd, sizeof cmd, "%s oconv -w '%s' > '%s'", tst_raycost(), scene, oct);
    if (tst_run(cmd, NULL, NULL, NULL) != 0) {
        FAILF("%s failed", cmd);
        return;
    }
    a = make_quote(t, scene, tmp_file("quote-a.html", NULL), "--mini");
    b = make_quote(t, oct, tmp_file("quote-b.html", NULL), "--mini");
    if (a && b) {
        static const char *const same[] = { "objects", "leaves", "Ct", "tests_per_ray", "rays",
                                            "pass_cost", "cost_image_sum", "region_1_share" };
        for (size_t i = 0; i < sizeof same / sizeof same[0]; i++)
            if (json_num(a, same[i]) != json_num(b, same[i]))
                FAILF("%s: %.17g from the scene, %.17g from its octree", same[i],
                      json_num(a, same[i]), json_num(b, same[i]));
        CHECK(strstr(b, "raycost check") == NULL);   /* no scene files to check */
    }
    free(a);
    free(b);
}

TEST(report_usage_and_errors)
{
    char cmd[2048], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s report -h", tst_raycost());
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0 && out && strstr(out, "usage: raycost report"));
    free(out);
    snprintf(cmd, sizeof cmd, "%s report -o x.html", tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, &err) == 2 && err && strstr(err, "no scene"));
    free(err);
    snprintf(cmd, sizeof cmd, "%s report '%s'", tst_raycost(), tmp_file("room.rad", room_rad));
    CHECK(tst_run(cmd, NULL, NULL, &err) == 2 && err && strstr(err, "-o"));
    free(err);
    snprintf(cmd, sizeof cmd, "%s report /nonexistent/scene.rad -o '%s'", tst_raycost(),
             tmp_file("never.html", NULL));
    CHECK(tst_run(cmd, NULL, NULL, &err) == 1 && err && strstr(err, "/nonexistent/scene.rad"));
    CHECK(access(tmp_file("never.html", NULL), F_OK) != 0);
    free(err);
    snprintf(cmd, sizeof cmd, "%s report --pass-x 2 -o x.html '%s'", tst_raycost(),
             tmp_file("room.rad", room_rad));
    CHECK(tst_run(cmd, NULL, NULL, &err) == 2 && err && strstr(err, "--pass-x"));
    free(err);
}

/* ---- a control file with two views -------------------------------------- */

static const char room_rif[] =
    "# two views of the room\n"
    "scene= room.rad\n"
    "OCTREE= rifroom.oct\n"
    "ZONE= I 0 3 0 3 0 2\n"
    "RESOLUTION= 64 48\n"
    "QUALITY= low\n"
    "view= corner -vp 2.8 0.2 1.2 -vd -1 1 -0.25 -vu 0 0 1 -vh 60 -vv 45\n"
    "view= side -vp 1.5 0.2 1.0 -vd 0 1 0 -vu 0 0 1 -vh 70 -vv 50\n";

/* Each view quoted with rad's rpict options for it; the cards add them
** up; each view's cost image agrees with its pass; in the browser the
** page's numbers are the twin's. */
TEST(report_rif_views_in_browser)
{
    const char *br = chromium(), *html = tmp_file("quote-rif.html", NULL);
    const char *shot = tmp_file("quote-rif.png", NULL);
    char cmd[4096], *json = NULL, *err = NULL;
    double rays = 0, cpu = 0;
    tmp_file("room.rad", room_rad);
    tmp_file("rifroom.rif", room_rif);
    tmp_file("quote-calib.json", calib_json);
    snprintf(cmd, sizeof cmd, "cd '%s' && %s oconv -w room.rad > rifroom.oct && %s report "
             "-c quote-calib.json rifroom.rif -o '%s' --json", tst_tmpdir(), tst_raycost(),
             tst_raycost(), html);
    if (tst_run(cmd, &json, NULL, &err) != 0 || !json) {
        FAILF("%s: %s", cmd, err ? err : "");
        goto done;
    }
    CHECK(strstr(json, "\"name\": \"corner\"") && strstr(json, "\"name\": \"side\""));
    CHECK(strstr(json, "\"figure_prefix\": \"view3_\"") == NULL);
    for (int v = 1; v <= 2; v++) {
        char k[64];
        double sum, cost, startup;
        snprintf(k, sizeof k, "view%d_rays", v);
        rays += json_num(json, k);
        snprintf(k, sizeof k, "view%d_cpu_seconds", v);
        cpu += json_num(json, k);
        snprintf(k, sizeof k, "view%d_cost_image_sum", v);
        sum = json_num(json, k);
        snprintf(k, sizeof k, "view%d_pass_cost", v);
        cost = json_num(json, k);
        snprintf(k, sizeof k, "view%d_pass_startup_cost", v);
        startup = json_num(json, k);
        if (!(sum > 0 && sum == cost - startup))
            FAILF("view %d: cost image %.17g, pass %.17g - %.17g", v, sum, cost, startup);
    }
    CHECK(rays > 0 && json_num(json, "rays") == rays);
    CHECK_NEAR(json_num(json, "cpu_seconds"), cpu, 1e-12 * cpu);
    CHECK(strstr(json, "raycost rif --json rifroom.rif") != NULL);
    if (!br)
        tst_skip(t, "chromium not installed (apt-get install chromium)");
    else {
        char seen[4096], *dom = NULL, *log = NULL;
        static const char *const keys[] = { "rays", "cpu_seconds", "view1_cpu_seconds",
            "view2_cpu_seconds", "view1_cost_image_sum", "view2_cost_image_sum",
            "view2_rays_primary", "region_1_share" };
        snprintf(cmd, sizeof cmd, "%s %s'%s/chr' --enable-logging=stderr --v=0 "
                 "--window-size=1000,1600 --screenshot='%s' --dump-dom 'file://%s'", br,
                 browser_flags, tst_tmpdir(), shot, html);
        if (tst_run(cmd, &dom, NULL, &log) != 0 || !dom || !strstr(dom, "</html>"))
            FAILF("%s: no DOM", cmd);
        else {
            int n = check_dom_numbers(t, dom, json, seen, sizeof seen);
            if (log && strstr(log, ":CONSOLE"))
                FAILF("console messages: %s", strstr(log, ":CONSOLE"));
            for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
                char k[80];
                snprintf(k, sizeof k, ",%s,", keys[i]);
                if (!strstr(seen, k))
                    FAILF("no %s in the page", keys[i]);
            }
            CHECK(strstr(dom, "View corner") && strstr(dom, "View side"));
            tst_note(t, "%d numbers checked in the DOM of two views", n);
        }
        free(dom);
        free(log);
    }
done:
    free(json);
    free(err);
}
