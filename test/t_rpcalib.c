/*
** t_rpcalib.c — the rpict time fit's instance term: an instance (or mesh)
** entered costs its ray's transform beyond its test, and the estimate adds
** rpict_c_instance for each one the policy counts, on a scene made of
** instances and not on the same objects without them.
*/
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char only_instances[] =
    "{\n  \"alpha\": 1e-07,\n  \"beta\": 1e-07,\n  \"rpict_c0\": 0,\n  \"rpict_c_primary\": 0,\n  \"rpict_c_shadow\": 0,\n"
    "  \"rpict_c_diffuse\": 0,\n  \"rpict_c_other\": 0,\n  \"rpict_c_cell\": 0,\n"
    "  \"rpict_c_test\": 0,\n  \"rpict_c_record\": 0,\n  \"rpict_c_instance\": 1\n}\n";

static double cpu_of(Tst *t, const char *scenes, const char *cal, const char *view,
                     const char *oct)
{
    char cmd[4096], *out = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate -c '%s' %s -x 48 -y 48 -ab 0 "
             "../octrees/%s.oct --json", scenes, tst_raycost(), cal, view, oct);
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
