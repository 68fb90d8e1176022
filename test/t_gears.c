/* t_gears.c — octrees of many-vertex concave polygons (the Standard
** Procedural Databases' gears) against real oconv's, by the sha256 of the
** bytes after the header (test/data/gears/SHA256, from test/ref/gears.sh).
** gears_cut.rad is a three-polygon cut of the gears on which a face set-up
** without the stock build's fused multiply-adds put a tooth side out of a
** cell that oconv lists.  The full scene (1.6 MB) is not shipped; set
** RAYCOST_GEARS to a copy made as gears.sh says to check it too. */
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Build `scene` at -n n and compare with the SHA256 line "hash size name". */
static void check_octree(Tst *t, const char *scene, const char *name, int n,
                         const char *want)
{
    char oct[600], cmd[2400], *out = NULL, *err = NULL;
    int st;
    /* in the scene's directory: !commands run there, as oconv runs them */
    snprintf(oct, sizeof oct, "%s/%s.n%d.oct", tst_tmpdir(), name, n);
    snprintf(cmd, sizeof cmd, "cd \"$(dirname '%s')\" && '%s' oconv -f -n %d '%s' > '%s' && "
             "tail -c +$(( $(grep -abm1 '^$' '%s' | cut -d: -f1) + 2 )) '%s' | sha256sum",
             scene, tst_raycost(), n, scene, oct, oct, oct);
    st = tst_run(cmd, &out, NULL, &err);
    if (st != 0 || !out || strlen(out) < 64)
        FAILF("%s -n %d: oconv failed (%d): %s", name, n, st, err ? err : "");
    else if (strncmp(out, want, 64) != 0)
        FAILF("%s -n %d: octree differs from oconv's (sha256 %.16s..., want %.16s...)",
              name, n, out, want);
    remove(oct);
    free(out);
    free(err);
}

/* Every SHA256 line for `name` (lines "hash size name.nN"); returns how many. */
static int check_all(Tst *t, const char *scene, const char *name)
{
    const char *p = tst_fixture("gears/SHA256");
    char *text, *line, *save;
    int count = 0;
    if (!p || (text = tst_slurp(p, NULL)) == NULL) {
        FAILF("fixture gears/SHA256 missing");
        return 0;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char hash[65], oname[200];
        long size;
        int n;
        if (line[0] == '#' || sscanf(line, "%64s %ld %199s", hash, &size, oname) != 3)
            continue;
        char *dot = strrchr(oname, '.');
        if (!dot || sscanf(dot, ".n%d", &n) != 1)
            continue;
        *dot = '\0';
        if (strcmp(oname, name) == 0) {
            check_octree(t, scene, name, n, hash);
            count++;
        }
    }
    free(text);
    return count;
}

TEST(gears_cut_octrees)
{
    const char *p = tst_fixture("gears/gears_cut.rad");
    char scene[4096];
    if (!p) {
        tst_skip(t, "fixture gears/gears_cut.rad not found");
        return;
    }
    snprintf(scene, sizeof scene, "%s", p);
    CHECK_EQ_INT(check_all(t, scene, "gears_cut"), 5);     /* -n 2 4 6 10 16 */
}

TEST(gears_full_octrees)
{
    const char *scene = getenv("RAYCOST_GEARS");
    if (!scene || !*scene) {
        tst_skip(t, "RAYCOST_GEARS not set (the full SPD gears scene is not shipped)");
        return;
    }
    CHECK_EQ_INT(check_all(t, scene, "gears"), 5);
}

/* Gears of the same kind made by !genprism | xform lines: the built-in
** generators and the face set-up together. */
TEST(gears_prism_octrees)
{
    const char *p = tst_fixture("gears/prismgears.rad");
    char scene[4096];
    if (!p) {
        tst_skip(t, "fixture gears/prismgears.rad not found");
        return;
    }
    snprintf(scene, sizeof scene, "%s", p);
    CHECK_EQ_INT(check_all(t, scene, "prismgears"), 5);
}
