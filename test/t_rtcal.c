/*
** t_rtcal.c — `raycost calibrate --rtrace` with stand-in programs (shell
** scripts that burn a little CPU and answer -version, or fail), the
** calibration file keeping the rpict, rtrace and mini tracer keys side by
** side, `--runs` job lines, and `raycost estimate --rtrace` taking its
** seconds from the rtrace constants.  No Radiance needed.
*/
#include "test/tst.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* tmpdir/name with text, mode 0755 if exec; its path (8 kept). */
static const char *put(const char *name, const char *text, int exec)
{
    static char path[8][1024];
    static int k;
    char *p = path[k++ & 7];
    FILE *fp;
    snprintf(p, 1024, "%s/%s", tst_tmpdir(), name);
    if (!(fp = fopen(p, "w")))
        return NULL;
    fputs(text, fp);
    fclose(fp);
    if (exec)
        chmod(p, 0755);
    return p;
}

/* A stand-in renderer: answers -version, reads its input, burns CPU. */
static const char fake[] =
    "#!/bin/sh\n"
    "[ \"$1\" = -version ] && { echo \"RADIANCE fake 1.0 (test %s)\"; exit 0; }\n"
    "cat > /dev/null\n"
    "i=0; while [ $i -lt 2000 ]; do i=$((i+1)); done\n";

static const char *fake_program(const char *name)
{
    char text[512], file[64];
    snprintf(text, sizeof text, fake, name);
    snprintf(file, sizeof file, "fake-%s", name);
    return put(file, text, 1);
}

/* A calibration file with the mini tracer's keys only. */
static const char mini_file[] =
    "{\n  \"machine\": \"test-box\",\n  \"alpha\": 2.5e-07,\n  \"beta\": 1.5e-07,\n"
    "  \"loo_mape\": 0.1,\n  \"runs\": 3\n}\n";

static double json_num(const char *s, const char *key)
{
    const char *p = s ? strstr(s, key) : NULL;
    return p ? atof(p + strlen(key)) : NAN;
}

static int count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; p && (p = strstr(p, what)); p += strlen(what))
        n++;
    return n;
}

static int calibrate(const char *renderer, const char *prog, const char *file, char **out,
                     char **err)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' calibrate --%s '%s' teapot crate --quick --json -o '%s'",
             tst_raycost(), renderer, prog, file);
    return tst_run(cmd, out, NULL, err);
}

/* The fit from a fake rtrace: JSON keys, every run timed and counted, the
** constants saved beside the file's other keys, and rpict's and the mini
** tracer's calibrations leaving them in place. */
TEST(rtcal_fake_rtrace_calibration)
{
    const char *prog = fake_program("rtrace"), *file = put("rtcal-both.json", mini_file, 0);
    char *out = NULL, *text;
    CHECK(prog && file);
    CHECK(calibrate("rtrace", prog, file, &out, NULL) == 0);
    CHECK(out && strstr(out, "{\"renderer\": \"rtrace\""));
    CHECK(out && strstr(out, "\"version\": \"RADIANCE fake 1.0 (test rtrace)\""));
    CHECK(json_num(out, "\"loo_mape\": ") >= 0);
    CHECK_EQ_INT(count(out, "\"model\": "), 6);     /* 2 models x (2 grid + 1 view) */
    CHECK_EQ_INT(count(out, "\"input\": \"grid\""), 4);
    CHECK(json_num(out, "\"input_rays\": ") > 100);
    CHECK(json_num(out, "\"cpu_seconds\": ") > 0);
    CHECK(json_num(out, "\"rays\": ") > 0);
    free(out);
    text = tst_slurp(file, NULL);
    CHECK(text && strstr(text, "\"rtrace_c0\": ") && strstr(text, "\"rtrace_runs\": 6"));
    CHECK(text && strstr(text, "\"rtrace_c_word\": ") && strstr(text, "\"rtrace_c_lookup\": "));
    CHECK(text && strstr(text, "\"rtrace_renderer\": \"RADIANCE fake 1.0 (test rtrace)\""));
    CHECK(text && strstr(text, "\"alpha\": 2.5e-07") && strstr(text, "\"beta\": 1.5e-07"));
    free(text);
    /* rpict's calibration next: rtrace's keys and the mini tracer's stay */
    CHECK(calibrate("rpict", fake_program("rpict"), file, NULL, NULL) == 0);
    text = tst_slurp(file, NULL);
    CHECK(text && strstr(text, "\"rtrace_c0\": ") && strstr(text, "\"rpict_c0\": "));
    CHECK(text && strstr(text, "\"rpict_renderer\": \"RADIANCE fake 1.0 (test rpict)\""));
    CHECK(text && strstr(text, "\"alpha\": 2.5e-07"));
    CHECK(text && count(text, "\"rtrace_c0\"") == 1 && count(text, "\"rpict_c0\"") == 1);
    CHECK(text && count(text, "\"rpict_c_instance\": ") == 1);
    free(text);
}

/* A program that fails, one that does not exist, one not on PATH: a clear
** message, exit 1, and the calibration file as it was. */
TEST(rtcal_failing_program)
{
    static const char failing[] = "#!/bin/sh\n[ \"$1\" = -version ] && exit 0\n"
                                  "echo 'rtrace: fatal - cannot load octree' >&2\nexit 1\n";
    const char *prog = put("failing-rtrace", failing, 1), *file = put("rtcal-fail.json", mini_file, 0);
    char *err = NULL, *text, cmd[4096];
    CHECK(calibrate("rtrace", prog, file, NULL, &err) == 1);
    CHECK(err && strstr(err, "raycost calibrate: ") && strstr(err, "failed (non-zero exit): "
                                                                   "rtrace: fatal - cannot load"));
    free(err);
    text = tst_slurp(file, NULL);
    CHECK(text && !strcmp(text, mini_file));
    free(text);
    err = NULL;
    CHECK(calibrate("rtrace", "/nonexistent/rtrace", file, NULL, &err) == 1);
    CHECK(err && strstr(err, "/nonexistent/rtrace") && strstr(err, "cannot run the renderer"));
    free(err);
    err = NULL;
    snprintf(cmd, sizeof cmd, "PATH=/nonexistent '%s' calibrate --rtrace rtrace -o '%s/rtcal-none.json'",
             tst_raycost(), tst_tmpdir());
    CHECK(tst_run(cmd, NULL, NULL, &err) == 1);
    CHECK(err && strstr(err, "'rtrace' not found on PATH (give its path: --rtrace"));
    free(err);
    snprintf(cmd, sizeof cmd, "%s/rtcal-none.json", tst_tmpdir());
    text = tst_slurp(cmd, NULL);
    CHECK(text == NULL);                            /* nothing written */
    free(text);
    text = tst_slurp(file, NULL);
    CHECK(text && !strcmp(text, mini_file));
    free(text);
}

/* A small scene (a built-in model at a tenth of its size) and a grid. */
static const char *small_scene(void)
{
    static char oct[1024];
    char cmd[4096];
    snprintf(oct, sizeof oct, "%s/rtcal-crate.oct", tst_tmpdir());
    snprintf(cmd, sizeof cmd, "'%s' model crate -s 0.1 -o '%s/rtcal-crate.rad' && '%s' oconv -f "
             "'%s/rtcal-crate.rad' > '%s'", tst_raycost(), tst_tmpdir(), tst_raycost(),
             tst_tmpdir(), oct);
    return tst_run(cmd, NULL, NULL, NULL) == 0 ? oct : NULL;
}

static const char grid[] =
    "0 0 0.5 0 0 1\n0.5 0 0.5 0 0 1\n1 0 0.5 0 0 1\n0 0.5 0.5 0 0 1\n0.5 0.5 0.5 0 0 1\n"
    "1 0.5 0.5 0 0 1\n0 1 0.5 0 0 1\n0.5 1 0.5 0 0 1\n1 1 0.5 0 0 1\n";

/* --runs: lines of timed jobs, counted from their points; a bad line is
** named by file and line. */
TEST(rtcal_runs_file)
{
    const char *oct = small_scene(), *pts = put("rtcal-grid.pts", grid, 0), *runs, *bad;
    char text[4096], cmd[4096], *out = NULL, *err = NULL;
    if (!oct) {
        FAILF("could not make the test scene");
        return;
    }
    snprintf(text, sizeof text, "# CPU seconds, then the command\n"
             "0.5 rtrace -h -I -ab 1 -ad 64 -as 16 %s < %s\n"
             "0.2 rtrace -h -I -ab 0 %s <%s > out.dat\n"
             "0.9 rtrace -h -I -ab 2 -ad 64 -as 16 %s < %s\n", oct, pts, oct, pts, oct, pts);
    runs = put("rtcal-runs.txt", text, 0);
    snprintf(cmd, sizeof cmd, "'%s' calibrate --rtrace rtrace --runs '%s' --json -o '%s/rtcal-runs.json'",
             tst_raycost(), runs, tst_tmpdir());
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0);
    CHECK_EQ_INT(count(out, "\"input\": \"rtcal-grid.pts\""), 3);
    CHECK_EQ_INT(count(out, "\"input_rays\": 9"), 3);
    CHECK(json_num(out, "\"cpu_seconds\": ") == 0.5);
    CHECK(json_num(out, "\"rays\": ") > 0);
    free(out);
    snprintf(text, sizeof text, "0.5 rtrace -I %s < %s\n0.2 rtrace -I -ab 0 %s\n", oct, pts, oct);
    bad = put("rtcal-bad.txt", text, 0);
    snprintf(cmd, sizeof cmd, "'%s' calibrate --rtrace rtrace --runs '%s' -o '%s/rtcal-bad.json'",
             tst_raycost(), bad, tst_tmpdir());
    CHECK(tst_run(cmd, NULL, NULL, &err) == 1);
    CHECK(err && strstr(err, "rtcal-bad.txt:2: want: CPU-seconds rtrace [options] octree < points"));
    free(err);
}

/* estimate --rtrace takes rtrace's constants when the file has them, and
** says so; with rpict's only, it says they stand in. */
TEST(rtcal_estimate_uses_rtrace_constants)
{
    static const char both[] =
        "{\n  \"rpict_renderer\": \"RADIANCE (rpict)\",\n  \"rpict_machine\": \"box-p\",\n"
        "  \"rpict_c0\": 5,\n  \"rpict_c_primary\": 1,\n  \"rpict_c_shadow\": 1,\n"
        "  \"rpict_c_diffuse\": 1,\n  \"rpict_c_other\": 1,\n  \"rpict_c_cell\": 0,\n"
        "  \"rpict_c_test\": 0,\n  \"rpict_c_record\": 0,\n"
        "  \"rtrace_renderer\": \"RADIANCE (rtrace)\",\n  \"rtrace_machine\": \"box-t\",\n"
        "  \"rtrace_c0\": 0.02,\n  \"rtrace_c_primary\": 2e-06,\n  \"rtrace_c_shadow\": 2e-06,\n"
        "  \"rtrace_c_diffuse\": 2e-06,\n  \"rtrace_c_other\": 2e-06,\n  \"rtrace_c_cell\": 0,\n"
        "  \"rtrace_c_test\": 0,\n  \"rtrace_c_record\": 0,\n  \"rtrace_c_potential\": 0,\n"
        "  \"rtrace_loo_mape\": 0.12,\n  \"rtrace_runs\": 25\n}\n";
    const char *oct = small_scene(), *pts = put("rtcal-est.pts", grid, 0);
    const char *cal = put("rtcal-est.json", both, 0);
    char cmd[4096], *out = NULL, *err = NULL;
    if (!oct) {
        FAILF("could not make the test scene");
        return;
    }
    snprintf(cmd, sizeof cmd, "'%s' estimate --rtrace -I -ab 1 -ad 64 -as 16 -c '%s' '%s' "
             "--points '%s' --json", tst_raycost(), cal, oct, pts);
    CHECK(tst_run(cmd, &out, NULL, &err) == 0);
    double rays = json_num(out, "\"rays\": "), cpu = json_num(out, "\"cpu_seconds\": ");
    CHECK(rays > 0);
    CHECK(fabs(cpu - (0.02 + 2e-6 * rays)) < 1e-6 * (1 + cpu));
    CHECK(out && strstr(out, "\"from\": \"rtrace\"") && strstr(out, "\"machine\": \"box-t\""));
    CHECK(out && !strstr(out, "\"warning\""));
    CHECK(err && !strstr(err, "warning"));
    free(out);
    free(err);
    out = err = NULL;
    snprintf(cmd, sizeof cmd, "'%s' estimate --rtrace -I -ab 1 -ad 64 -as 16 -c '%s' '%s' "
             "--points '%s'", tst_raycost(), cal, oct, pts);
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0);
    CHECK(out && strstr(out, "from the rtrace calibration of RADIANCE (rtrace) (box-t)"));
    free(out);
    out = NULL;
    /* rpict's only: they stand in, and both outputs say so */
    cal = put("rtcal-rpict.json", "{\n  \"rpict_c0\": 5,\n  \"rpict_c_primary\": 1,\n"
              "  \"rpict_c_shadow\": 1,\n  \"rpict_c_diffuse\": 1,\n  \"rpict_c_other\": 1,\n"
              "  \"rpict_c_cell\": 0,\n  \"rpict_c_test\": 0,\n  \"rpict_c_record\": 0\n}\n", 0);
    snprintf(cmd, sizeof cmd, "'%s' estimate --rtrace -I -ab 1 -ad 64 -as 16 -c '%s' '%s' "
             "--points '%s' --json", tst_raycost(), cal, oct, pts);
    CHECK(tst_run(cmd, &out, NULL, &err) == 0);
    CHECK(out && strstr(out, "\"from\": \"rpict\"") && strstr(out, "\"warning\": "));
    CHECK(fabs(json_num(out, "\"cpu_seconds\": ") - (5 + json_num(out, "\"rays\": "))) < 1e-3);
    CHECK(err && strstr(err, "no rtrace calibration"));
    free(out);
    free(err);
}

/* The mini tracer's calibration keeps both renderers' keys. */
TEST(rtcal_mini_keeps_renderer_keys)
{
    static const char both[] =
        "{\n  \"rpict_c0\": 5,\n  \"rpict_c_primary\": 1,\n  \"rtrace_c0\": 0.02,\n"
        "  \"rtrace_c_lookup\": 1e-05,\n  \"alpha\": 9,\n  \"runs\": 1\n}\n";
    const char *oct = small_scene(), *file = put("rtcal-mini.json", both, 0), *csv;
    char cmd[4096], *text;
    if (!oct) {
        FAILF("could not make the test scene");
        return;
    }
    csv = put("rtcal-mini.csv", "octree,seconds,rays,ab\nrtcal-crate.oct,1.5,100000,0\n"
              "rtcal-crate.oct,3.1,200000,1\n", 0);
    snprintf(cmd, sizeof cmd, "'%s' calibrate --runs '%s' -o '%s'", tst_raycost(), csv, file);
    CHECK(tst_run(cmd, NULL, NULL, NULL) == 0);
    text = tst_slurp(file, NULL);
    CHECK(text && strstr(text, "\"rpict_c0\": 5") && strstr(text, "\"rpict_c_primary\": 1"));
    CHECK(text && strstr(text, "\"rtrace_c0\": 0.02") && strstr(text, "\"rtrace_c_lookup\": 1e-05"));
    CHECK(text && !strstr(text, "\"alpha\": 9"));       /* the mini tracer's own: refitted */
    free(text);
}
