/*
** t_rtrace.c — rtrace's rays against a counting build of Radiance's rtrace:
** test/data/ref/rtrace-counts.tsv (made by test/ref/rtrace.sh) holds, per
** fixture scene and option set, the walks rtrace traced for a sensor grid
** (-I) or a view's rays (test/data/rtrace/), their cells and tests, and
** the walks by ray type.  `raycost trace --rtrace` must trace within
** +-10 % as many rays, with cells and tests per ray within +-5 %.  Rows
** above BUDGET rtrace rays are left to `RTRACE_ALL=1 build/runtests rtrace`
** (RTRACE_SCENE=NAME: that scene's rows only).
** The conference rows are of the built-in model, whose octree is made here
** (`raycost model conference`, `raycost oconv -f`: byte for byte the real
** oconv's, test/data/ref/models.tsv; test/t_refdata.c checks the text).
*/
#include "test/tst.h"
#include "test/tst_counts.h"
#include "trace/trace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAXROWS 64
#define BUDGET  1500000

typedef struct Row {
    char   name[16], scene[32], opts[256], input[32];
    double calls, cells, fullcells, tests;
    double kind[6];             /* primary shadow ambient specular trans other */
} Row;

/* A line of rtrace-counts.tsv: 1 when it is a row. */
static int parse_row(const char *line, void *row)
{
    Row *r = row;
    return sscanf(line, "%15[^\t]\t%31[^\t]\t%255[^\t]\t%31[^\t]\t%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf",
                  r->name, r->scene, r->opts, r->input, &r->calls, &r->cells, &r->fullcells,
                  &r->tests, &r->kind[0], &r->kind[1], &r->kind[2], &r->kind[3], &r->kind[4],
                  &r->kind[5]) == 14;
}

/* The rows of ref/rtrace-counts.tsv (0 if unreadable), or -1 with the
** test skipped when it or the octree oct is not there. */
static int fixture_rows(Tst *t, const char *oct, Row *rows)
{
    char tsv[2048];
    if (!tst_fixture("ref/rtrace-counts.tsv") || !tst_fixture(oct)) {
        tst_skip(t, "ref/rtrace-counts.tsv or the fixture octrees not found");
        return -1;
    }
    snprintf(tsv, sizeof tsv, "%s", tst_fixture("ref/rtrace-counts.tsv"));
    int n = tst_table_rows(tsv, rows, sizeof *rows, MAXROWS, parse_row);
    return n < 0 ? 0 : n;
}

static int parse_opts(Tst *t, const Row *r, TrcROpts *o, TrcRTOpts *rt)
{
    char buf[256], *w[64], *s2 = NULL;
    int nw = 0;
    RcErr err = { 0 };
    snprintf(buf, sizeof buf, "%s", r->opts);
    for (char *tk = strtok_r(buf, " ", &s2); tk && nw < 64; tk = strtok_r(NULL, " ", &s2))
        w[nw++] = tk;
    trc_ropts_default(o, TRC_RTRACE);
    trc_rtopts_default(rt);
    for (int i = 0; i < nw; ) {
        int k = trc_rtrace_option(o, rt, nw - i, w + i, &err);
        if (k <= 0) {
            FAILF("%s %s: option %s refused", r->scene, r->name, w[i]);
            return -1;
        }
        i += k;
    }
    if (trc_rtopts_finish(rt, o, &err) < 0 || trc_ropts_finish(o, &err) < 0) {
        FAILF("%s %s: %s", r->scene, r->name, err.msg);
        return -1;
    }
    return 0;
}

/* Scenes of the table that are built-in models, not fixtures. */
static int is_model(const char *scene)
{
    return !strcmp(scene, "conference");
}

/* The octree of a built-in model, made once in the temporary folder; NULL
** when it could not be made. */
static const char *model_octree(const char *scene)
{
    static char oct[1024];
    static int made;
    char cmd[4096];
    snprintf(oct, sizeof oct, "%s/rtrace-%s.oct", tst_tmpdir(), scene);
    if (!made) {
        snprintf(cmd, sizeof cmd, "'%s' model %s -o '%s/rtrace-%s.rad' && '%s' oconv -f "
                 "'%s/rtrace-%s.rad' > '%s'", tst_raycost(), scene, tst_tmpdir(), scene,
                 tst_raycost(), tst_tmpdir(), scene, oct);
        made = tst_run(cmd, NULL, NULL, NULL) == 0 ? 1 : -1;
    }
    return made > 0 ? oct : NULL;
}

/* Trace one row's input; 0 with *res filled. */
static int trace_row(Tst *t, const Row *r, TrcRPResult *res)
{
    char oct[64], pts[96];
    TrcROpts o;
    TrcRTOpts rt;
    RcErr err = { 0 };
    OctTree *tree = NULL;
    TrcScene *ts = NULL;
    TrcRT *run = NULL;
    FILE *fp;
    int rc = -1, k;
    long line = 1;
    double org[3], dir[3];
    snprintf(oct, sizeof oct, "octrees/%s.oct", r->scene);
    snprintf(pts, sizeof pts, "rtrace/%s.%s", r->scene, r->input);
    char fo[2048], fp_path[2048];           /* tst_fixture's buffer is reused */
    const char *model = is_model(r->scene) ? model_octree(r->scene) : NULL;
    if (is_model(r->scene) && !model) {
        FAILF("%s %s: could not make the model's octree", r->scene, r->name);
        return -1;
    }
    if ((!model && !tst_fixture(oct)) || !tst_fixture(pts) || parse_opts(t, r, &o, &rt) < 0)
        return -1;
    snprintf(fo, sizeof fo, "%s", model ? model : tst_fixture(oct));
    snprintf(fp_path, sizeof fp_path, "%s", tst_fixture(pts));
    if (!(fp = fopen(fp_path, "r")))
        return -1;
    if (oct_read(&tree, fo, 2, NULL, &err) == 0 && (ts = trc_scene_new(tree, &err)) &&
        (run = trc_rt_new(ts, &o, &rt, &err))) {
        while ((k = trc_rt_read(fp, rt.inform, org, dir, &line, fp_path, &err)) > 0)
            trc_rt_ray(run, org, dir);
        trc_rt_result(run, res);
        if (k == 0 && trc_rt_free(run, &err) == 0)
            rc = 0;
        else if (k != 0)
            trc_rt_free(run, &err);
        run = NULL;
    }
    if (rc < 0)
        FAILF("%s %s: %s", r->scene, r->name, err.msg);
    fclose(fp);
    trc_scene_free(ts);
    oct_free(tree);
    return rc;
}

/* Rows that miss today, with why (docs/rtrace.md has the figures): none
** since ambient samples take the length through glass (office hbl). */
static const char *known_miss(const Row *r)
{
    (void)r;
    return NULL;
}

TEST(rtrace_fixture_counts)
{
    static Row rows[MAXROWS];
    int n = fixture_rows(t, "octrees/office.oct", rows), ran = 0;
    int all = getenv("RTRACE_ALL") != NULL;
    const char *only = getenv("RTRACE_SCENE");     /* one scene's rows, by hand */
    if (n < 0)
        return;
    CHECK(n >= 27);
    for (int i = 0; i < n; i++) {
        const Row *r = &rows[i];
        TrcRPResult res;
        TrcKindCount tot;
        double d[3];
        if ((r->calls > BUDGET && !all) || (only && strcmp(r->scene, only)))
            continue;
        if (trace_row(t, r, &res) < 0)
            continue;
        ran++;
        trc_counts_total(&res.cnt, &tot);
        int ok = tst_counts_match((double[3]){ (double)tot.rays, (double)tot.cells,
                                               (double)tot.tests },
                                  (double[3]){ r->calls, r->cells, r->tests }, d);
        const char *why = known_miss(r);
        tst_note(t, "%-8s %-3s %9.0f rays (ours %9.0f): %+6.1f %%, cells/ray %+6.1f %%, "
                 "tests/ray %+6.1f %%%s%s%s", r->scene, r->name, r->calls, (double)tot.rays,
                 100 * d[0], 100 * d[1], 100 * d[2],
                 ok ? "" : why ? " (known: " : " MISS", ok ? "" : why ? why : "",
                 ok || !why ? "" : ")");
        if (!ok && !why)
            FAILF("%s %s (%s): rays %+.1f %%, cells/ray %+.1f %%, tests/ray %+.1f %%",
                  r->scene, r->name, r->opts, 100 * d[0], 100 * d[1], 100 * d[2]);
    }
    CHECK(ran >= (only ? 1 : 14));
}

/* A run of raycost trace --rtrace on chair (small, no light sources) with
** the rays in file `in`; the JSON output in *out.  Exit status. */
static int run_cli(const char *opts, const char *in, char **out, char **err)
{
    const char *oct = tst_fixture("octrees/chair.oct");
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' trace --rtrace %s '%s' --json -q < '%s'", tst_raycost(), opts,
             oct, in);
    return tst_run(cmd, out, NULL, err);
}

static long json_int(const char *s, const char *key)
{
    const char *p = s ? strstr(s, key) : NULL;
    return p ? atol(p + strlen(key)) : -1;
}

static const char *write_rays(const char *name, const char *text)
{
    static char path[4][1024];
    static int k;
    char *p = path[k++ & 3];
    snprintf(p, 1024, "%s/%s", tst_tmpdir(), name);
    return tst_write_file(p, text) == 0 ? p : NULL;
}

/* The interface the checks rely on, and rtrace's input rules: a zero
** direction is a flush (no ray), -x/-y stop the input, casting outputs
** make one walk a ray and no start-up rays. */
TEST(rtrace_cli_input_rules)
{
    static const char *const keys[] = { "\"rays\":", "\"cells_per_ray\":", "\"tests_per_ray\":",
        "\"ambient_records\":", "\"primary\": {\"rays\":", "\"shadow\": {\"rays\":",
        "\"diffuse\": {\"rays\":", "\"specular\": {\"rays\":", "\"transmitted\": {\"rays\":" };
    const char *in, *in0;
    char *out = NULL;
    if (!tst_fixture("octrees/chair.oct")) {
        tst_skip(t, "octrees/chair.oct not found");
        return;
    }
    in = write_rays("rtrace-r4.txt", "1.5 -1.2 1.2 -1 0.8 -0.5\n1.5 -1.2 1.2 -1 0.8 -0.6\n"
                    "1.5 -1.2 1.2 -1 0.7 -0.5\n1.5 -1.2 1.2 -1 0.9 -0.5\n");
    in0 = write_rays("rtrace-r4z.txt", "1.5 -1.2 1.2 -1 0.8 -0.5\n0 0 0 0 0 0\n1.5 -1.2 1.2 -1 0.8 -0.6\n"
                     "0 0 0 0 0 0\n1.5 -1.2 1.2 -1 0.7 -0.5\n1.5 -1.2 1.2 -1 0.9 -0.5\n");
    CHECK(run_cli("-ab 1 -ad 16 -as 0", in, &out, NULL) == 0);
    for (size_t k = 0; out && k < sizeof keys / sizeof *keys; k++)
        if (!strstr(out, keys[k]))
            FAILF("no %s in the JSON", keys[k]);
    CHECK(json_int(out, "\"primary\": {\"rays\": ") == 4);
    free(out);
    CHECK(run_cli("-ov -ab 0", in0, &out, NULL) == 0);          /* flushes: no ray */
    CHECK(json_int(out, "\"input_rays\": ") == 4);
    free(out);
    CHECK(run_cli("-y 3", in0, &out, NULL) == 0);               /* 3 input lines read */
    CHECK(json_int(out, "\"input_rays\": ") == 2);
    free(out);
    CHECK(run_cli("-oLd -ab 2", in, &out, NULL) == 0);          /* cast only */
    CHECK(json_int(out, "\"rays\": ") == 4);
    CHECK(json_int(out, "\"startup_rays\": ") == 0);
    free(out);
    out = NULL;
}

/* -I: no walk for the input ray; with -ab 0 and no light source nothing
** at all is traced.  Binary input gives the same rays as text. */
TEST(rtrace_cli_irradiance_and_formats)
{
    const char *in;
    char *a = NULL, *b = NULL, path[1024];
    float f[12] = { 0, 0, 0.5f, 0, 0, 1, 0.2f, 0.1f, 0.5f, 0, 0, 1 };
    FILE *fp;
    if (!tst_fixture("octrees/chair.oct")) {
        tst_skip(t, "octrees/chair.oct not found");
        return;
    }
    in = write_rays("rtrace-p2.txt", "0 0 0.5 0 0 1\n0.2 0.1 0.5 0 0 1\n");
    CHECK(run_cli("-I -ab 0", in, &a, NULL) == 0);
    CHECK(json_int(a, "\"rays\": ") == 0);
    free(a);
    a = NULL;
    CHECK(run_cli("-I -ab 1 -ad 64 -as 0 -aa 0", in, &a, NULL) == 0);
    CHECK(json_int(a, "\"primary\": {\"rays\": ") == 0);
    CHECK(json_int(a, "\"diffuse\": {\"rays\": ") > 0);
    snprintf(path, sizeof path, "%s/rtrace-p2.f", tst_tmpdir());
    if ((fp = fopen(path, "wb"))) {
        fwrite(f, sizeof f, 1, fp);
        fclose(fp);
    }
    CHECK(run_cli("-ff -I -ab 1 -ad 64 -as 0 -aa 0", path, &b, NULL) == 0);
    CHECK(a && b && json_int(a, "\"diffuse\": {\"rays\": ") == json_int(b, "\"diffuse\": {\"rays\": "));
    free(a);
    free(b);
}

/* Bad input and options are refused with a message naming the problem. */
TEST(rtrace_cli_errors)
{
    static const char *const bad_opts[] = { "-I -oL", "-fq", "-ok", "-ab x", "-x" };
    const char *in, *bad_in;
    char *err = NULL;
    if (!tst_fixture("octrees/chair.oct")) {
        tst_skip(t, "octrees/chair.oct not found");
        return;
    }
    in = write_rays("rtrace-ok.txt", "0 0 0.5 0 0 1\n");
    for (size_t k = 0; k < sizeof bad_opts / sizeof *bad_opts; k++) {
        if (run_cli(bad_opts[k], in, NULL, &err) == 0)
            FAILF("'%s' was accepted", bad_opts[k]);
        else if (!err || !strstr(err, "raycost trace: "))
            FAILF("'%s': no message (%s)", bad_opts[k], err ? err : "");
        free(err);
        err = NULL;
    }
    bad_in = write_rays("rtrace-bad.txt", "0 0 0.5 0 0 1\n0 0 zero 0 0 1\n");
    CHECK(run_cli("", bad_in, NULL, &err) != 0);
    CHECK(err && strstr(err, ":2: 'zero' is not a number"));
    free(err);
    err = NULL;
    bad_in = write_rays("rtrace-short.txt", "0 0 0.5 0 0 1\n0 0 0.5\n");
    CHECK(run_cli("", bad_in, NULL, &err) != 0);
    CHECK(err && strstr(err, "end of input inside a ray"));
    free(err);
}

/* The prediction from samples of the rays against the counting rtrace:
** within +-15 % on the cheap rows where it samples (not traces all). */
static const char *const estimate_rows[] = { "cmds I1", "cmds I2", "cmds hb", "terrain I1",
                                             "terrain I2" };

static const char *estimate_known_miss(const Row *r)
{
    (void)r;
    return NULL;
}

TEST(rtrace_estimate_counts)
{
    static Row rows[MAXROWS];
    int n = fixture_rows(t, "octrees/cmds.oct", rows), ran = 0;
    if (n < 0)
        return;
    for (int i = 0; i < n; i++) {
        const Row *r = &rows[i];
        char key[64], oct[64], pts[96], cmd[8192], fo[2048], *out = NULL, *p;
        int want = 0;
        snprintf(key, sizeof key, "%s %s", r->scene, r->name);
        for (size_t k = 0; k < sizeof estimate_rows / sizeof *estimate_rows; k++)
            want |= !strcmp(key, estimate_rows[k]);
        snprintf(oct, sizeof oct, "octrees/%s.oct", r->scene);
        snprintf(pts, sizeof pts, "rtrace/%s.%s", r->scene, r->input);
        if (!want || !tst_fixture(oct) || !tst_fixture(pts))
            continue;
        snprintf(fo, sizeof fo, "%s", tst_fixture(oct));
        snprintf(cmd, sizeof cmd, "'%s' estimate --rtrace %s -c /dev/null '%s' --points '%s' "
                 "--json -q", tst_raycost(), r->opts, fo, tst_fixture(pts));
        if (tst_run(cmd, &out, NULL, NULL) != 0 || !out || !(p = strstr(out, "\"rays\": "))) {
            FAILF("%s: %s failed", key, cmd);
            free(out);
            continue;
        }
        double rays = atof(p + 8), d = rays / r->calls - 1;
        int sampled = strstr(out, "\"exact\": false") != NULL, ok = fabs(d) <= 0.15;
        const char *why = estimate_known_miss(r);
        ran++;
        tst_note(t, "%-8s %-3s predicted %9.0f of %9.0f rays: %+6.1f %%%s%s", r->scene, r->name,
                 rays, r->calls, 100 * d, sampled ? "" : " (traced whole)",
                 ok ? "" : why ? " (known miss)" : " MISS");
        CHECK(sampled);
        if (!ok && !why)
            FAILF("%s: predicted %.0f rays, rtrace traced %.0f (%+.1f %%)", key, rays, r->calls,
                  100 * d);
        free(out);
    }
    CHECK(ran >= 3);
}

/* The interface the checks rely on: render.rays, render.rays_by_kind,
** render.cpu_seconds (from the calibration's rpict constants) and
** render.estimate_seconds. */
TEST(rtrace_estimate_json_keys)
{
    static const char calib[] =
        "{\n  \"rpict_renderer\": \"RADIANCE (test)\",\n  \"rpict_machine\": \"test-box\",\n"
        "  \"rpict_c0\": 0.01,\n  \"rpict_c_primary\": 1e-06,\n  \"rpict_c_shadow\": 1e-06,\n"
        "  \"rpict_c_diffuse\": 1e-06,\n  \"rpict_c_other\": 1e-06,\n  \"rpict_c_cell\": 0,\n"
        "  \"rpict_c_test\": 0,\n  \"rpict_c_record\": 0,\n  \"rpict_loo_mape\": 0.07,\n"
        "  \"rpict_runs\": 9\n}\n";
    static const char *const keys[] = { "\"render\": {", "\"rays\": ", "\"rays_by_kind\": {",
        "\"primary\": ", "\"shadow\": ", "\"diffuse\": ", "\"cpu_seconds\": ",
        "\"cpu_seconds_range\": [", "\"estimate_seconds\": " };
    const char *oct = tst_fixture("octrees/chair.oct"), *cal, *in;
    char cmd[4096], fo[2048], *out = NULL, *p;
    if (!oct) {
        tst_skip(t, "octrees/chair.oct not found");
        return;
    }
    snprintf(fo, sizeof fo, "%s", oct);
    cal = write_rays("rtrace-calib.json", calib);
    in = write_rays("rtrace-p3.txt", "0 0 0.5 0 0 1\n0.2 0.1 0.5 0 0 1\n-0.2 0.1 0.5 0 0 1\n");
    snprintf(cmd, sizeof cmd, "'%s' estimate --rtrace -I -ab 1 -ad 32 -as 0 -c '%s' '%s' --json "
             "-q < '%s'", tst_raycost(), cal, fo, in);
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0);
    for (size_t k = 0; out && k < sizeof keys / sizeof *keys; k++)
        if (!strstr(out, keys[k]))
            FAILF("no %s in the JSON", keys[k]);
    if (out && (p = strstr(out, "\"rays\": "))) {
        double rays = atof(p + 8), cpu = atof(strstr(out, "\"cpu_seconds\": ") + 15);
        CHECK(rays > 0);
        CHECK(fabs(cpu - (0.01 + 1e-6 * rays)) < 1e-9 + 1e-6 * cpu);  /* c0 + c_kind * rays */
    }
    free(out);
}
