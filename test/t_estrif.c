/*
** t_estrif.c — `raycost estimate scene.rif`: one prediction per rpict run
** rad would make, in rad's order (the ambient file's overtures included),
** each with the options rad passes (checked against `raycost rif`, itself
** checked against rad -n in t_rif.c), and the total of their seconds.
*/
#include "test/tst.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double num_after(const char *s, const char *key)
{
    const char *p = s ? strstr(s, key) : NULL;
    return p ? atof(p + strlen(key)) : -1;
}

TEST(estrif_runs_and_total)
{
    char cmd[4096], *out = NULL, *rif = NULL;
    snprintf(cmd, sizeof cmd, "cd %s && cp test/data/rif/prims.rad test/data/estrif/ov.rif "
             "test/data/estrif/cal.json %s/", "$(pwd)", tst_tmpdir());
    if (tst_run(cmd, NULL, NULL, NULL) != 0) {
        tst_skip(t, "test/data/estrif or test/data/rif/prims.rad not found");
        return;
    }
    snprintf(cmd, sizeof cmd, "cd %s && '%s' estimate -c cal.json ov.rif --json", tst_tmpdir(),
             tst_raycost());
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0);
    snprintf(cmd, sizeof cmd, "cd %s && '%s' rif ov.rif", tst_tmpdir(), tst_raycost());
    CHECK(tst_run(cmd, &rif, NULL, NULL) == 0);
    if (!out || !rif)
        goto done;
    /* four runs: overture, X, overture, front, in rad's order */
    const char *names[] = { "\"name\": \"overture\"", "\"name\": \"X\"",
                            "\"name\": \"overture\"", "\"name\": \"front\"" };
    const char *p = out;
    double sum = 0;
    for (int i = 0; i < 4; i++) {
        p = strstr(p, names[i]);
        if (!p) {
            FAILF("run %d (%s) missing or out of order", i, names[i]);
            goto done;
        }
        double c = num_after(strstr(p, "\"render\""), "\"cpu_seconds\": ");
        double rays = num_after(strstr(p, "\"render\""), "\"rays\": ");
        CHECK(c > 0 && rays > 0);
        sum += c;
        p++;
    }
    double total = num_after(out, "\"total_cpu_seconds\": ");
    if (!(fabs(total - sum) <= 1e-4 * sum))
        FAILF("total %.6g, runs add to %.6g", total, sum);
    /* the options are rad's: the overture's -x 64 -y 64 -ps 1 come last */
    CHECK(strstr(out, "\"-x\", \"64\", \"-y\", \"64\", \"-ps\", \"1\"]") != NULL);
    CHECK(strstr(rif, "-x 64 -y 64 -ps 1 ov.oct > /dev/null") != NULL);
    CHECK(strstr(out, "\"step\": \"pfilt\"") != NULL);
done:
    free(out);
    free(rif);
}

TEST(estrif_bad_input)
{
    char cmd[2048], *err = NULL;
    snprintf(cmd, sizeof cmd, "cd %s && printf 'scene= nosuch.rad\\nview= X\\n' > bad.rif && "
             "'%s' estimate bad.rif", tst_tmpdir(), tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, &err) != 0);
    CHECK(err && strstr(err, "raycost estimate: ") && strstr(err, "nosuch.rad"));
    free(err);
}
