/*
** t_rpcalib.c — the rpict time fit's own terms, each priced alone: an
** instance (or mesh) entered costs its ray's transform beyond its test
** (rpict_c_instance: on a scene made of instances, not on the same objects
** without them); a pixel of the picture (rpict_c_pixel); a record's
** hemisphere ray apart from a diffuse ray without a cache
** (rpict_c_record_ray, and c_diffuse for both in a file without it).
*/
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char only_instances[] =
    "{\n  \"alpha\": 1e-07,\n  \"beta\": 1e-07,\n  \"rpict_c0\": 0,\n  \"rpict_c_primary\": 0,\n  \"rpict_c_shadow\": 0,\n"
    "  \"rpict_c_diffuse\": 0,\n  \"rpict_c_other\": 0,\n  \"rpict_c_cell\": 0,\n"
    "  \"rpict_c_test\": 0,\n  \"rpict_c_record\": 0,\n  \"rpict_c_instance\": 1\n}\n";

static double cpu_opts(Tst *t, const char *scenes, const char *cal, const char *view,
                       const char *opts, const char *oct)
{
    char cmd[16384], *out = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate -c '%s' %s %s ../octrees/%s.oct --json",
             scenes, tst_raycost(), cal, view, opts, oct);
    if (tst_run(cmd, &out, NULL, NULL) != 0) {
        FAILF("%s: estimate failed", oct);
        free(out);
        return -1;
    }
    const char *p = out ? strstr(out, "\"render\"") : NULL;
    p = p ? strstr(p, "\"cpu_seconds\": ") : NULL;
    double v = p ? atof(p + strlen("\"cpu_seconds\": ")) : -1;
    free(out);
    return v;
}

static double cpu_of(Tst *t, const char *scenes, const char *cal, const char *view,
                     const char *oct)
{
    return cpu_opts(t, scenes, cal, view, "-x 48 -y 48 -ab 0", oct);
}

/* A calibration file whose only non-zero constant is `key` = 1; "old": one
** written before c_pixel and c_record_ray, with c_diffuse = 1. */
static int only(const char *path, const char *key)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return -1;
    fprintf(fp, "{\n  \"alpha\": 1e-07,\n  \"beta\": 1e-07,\n  \"rpict_c0\": 0,\n");
    static const char *const keys[] = { "c_primary", "c_shadow", "c_diffuse", "c_other", "c_cell",
                                        "c_test", "c_record", "c_pixel", "c_record_ray" };
    int old = !strcmp(key, "old");      /* before c_pixel, c_record_ray; c_diffuse 1 */
    for (int k = 0; k < (old ? 7 : 9); k++)
        fprintf(fp, "  \"rpict_%s\": %d,\n", keys[k], old ? k == 2 : !strcmp(keys[k], key));
    fprintf(fp, "  \"rpict_runs\": 1\n}\n");
    return fclose(fp);
}

static double rays_of(Tst *t, const char *scenes, const char *opts, const char *kind)
{
    char cmd[10000], *out = NULL, key[64];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate %s ../octrees/chair.oct --json", scenes,
             tst_raycost(), opts);
    if (tst_run(cmd, &out, NULL, NULL) != 0) {
        FAILF("estimate %s failed", opts);
        free(out);
        return -1;
    }
    snprintf(key, sizeof key, "\"%s\": ", kind);
    const char *p = out ? strstr(out, "\"rays_by_kind\"") : NULL;
    p = p ? strstr(p, key) : NULL;
    double v = p ? atof(p + strlen(key)) : -1;
    free(out);
    return v;
}

TEST(rpcalib_pixel_and_record_ray_terms)
{
    const char *d = tst_fixture_dir("scenes");
    static const char view[] = "-vp 1.5 -1.2 1.2 -vd -1 0.8 -0.5 -vu 0 0 1 -vh 45 -vv 40";
    char scenes[4096], cal[4096], opts[4200];
    if (!d) {
        tst_skip(t, "fixture scenes not present");
        return;
    }
    snprintf(scenes, sizeof scenes, "%s", d);
    snprintf(cal, sizeof cal, "%s/rpcalib-one.json", tst_tmpdir());
    /* the pixels: 48 x 48 asked, rpict shrinks one axis to the view (45 x 40 degrees) */
    if (only(cal, "c_pixel") < 0) {
        FAILF("cannot write %s", cal);
        return;
    }
    double px = cpu_opts(t, scenes, cal, view, "-x 48 -y 48 -ab 0", "chair");
    CHECK(px > 40 * 40 && px <= 48 * 48);
    /* with the cache, the diffuse rays are the records' and priced as such */
    snprintf(opts, sizeof opts, "%s -x 48 -y 48 -ab 1", view);
    double diffuse = rays_of(t, scenes, opts, "diffuse");
    CHECK(diffuse > 1000);
    only(cal, "c_record_ray");
    CHECK(cpu_opts(t, scenes, cal, view, "-x 48 -y 48 -ab 1", "chair") == diffuse);
    CHECK(cpu_opts(t, scenes, cal, view, "-x 48 -y 48 -ab 1 -aa 0 -ad 16 -as 0", "chair") == 0);
    only(cal, "c_diffuse");
    CHECK(cpu_opts(t, scenes, cal, view, "-x 48 -y 48 -ab 1", "chair") == 0);
    /* a file from before the term prices the records' rays as diffuse rays */
    only(cal, "old");
    CHECK(cpu_opts(t, scenes, cal, view, "-x 48 -y 48 -ab 1", "chair") == diffuse);
}

TEST(rpcalib_instance_term)
{
    const char *d = tst_fixture_dir("scenes");
    char scenes[4096], cal[4096];
    if (!d) {
        tst_skip(t, "fixture scenes not present");
        return;
    }
    snprintf(scenes, sizeof scenes, "%s", d);
    snprintf(cal, sizeof cal, "%s/rpcalib-inst.json", tst_tmpdir());
    FILE *fp = fopen(cal, "w");
    if (!fp || fputs(only_instances, fp) < 0 || fclose(fp) != 0) {
        FAILF("cannot write %s", cal);
        return;
    }
    /* inst.rad is instances of chair.oct: the rays that reach one enter
    ** it (446 at -ps 4); chair.oct itself has none */
    double inst = cpu_of(t, scenes, cal, "-vp 0.5 0.5 1.6 -vd 1 0.8 -0.2 -vu 0 0 1 -vh 70 "
                         "-vv 55", "inst");
    double chair = cpu_of(t, scenes, cal, "-vp 1.5 -1.2 1.2 -vd -1 0.8 -0.5 -vu 0 0 1 -vh 45 "
                          "-vv 40", "chair");
    if (inst < 100)
        FAILF("inst: %g instances entered for 48x48 pixels", inst);
    CHECK(chair == 0);
}
