/* t_genmisc.c — the built-in genprism and gensky: every case of
** test/data/gen/CASES.misc byte for byte against Radiance's own output,
** !genprism/!gensky lines in scenes without --allow-commands, and hostile
** arguments (located errors, exit status 1, no output). */
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Run one "name: command" case in dir; 1 if it matched name.rad. */
static int run_case(Tst *t, const char *dir, const char *name, const char *command)
{
    char cmd[8192], rel[300], *out = NULL, *err = NULL, *want;
    const char *p;
    size_t olen = 0, wlen = 0;
    int st, ok = 0;
    snprintf(rel, sizeof rel, "gen/%s.rad", name);
    if ((p = tst_fixture(rel)) == NULL || (want = tst_slurp(p, &wlen)) == NULL) {
        FAILF("%s: reference output %s missing", name, rel);
        return 0;
    }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s", dir, tst_raycost(), command);
    st = tst_run(cmd, &out, &olen, &err);
    if (st != 0)
        FAILF("%s: `%s` exited %d: %s", name, command, st, err ? err : "");
    else if (!out || olen != wlen || memcmp(out, want, wlen) != 0)
        FAILF("%s: `%s`: output differs from Radiance's (%zu bytes, want %zu)",
              name, command, out ? olen : 0, wlen);
    else
        ok = 1;
    free(out);
    free(err);
    free(want);
    return ok;
}

TEST(genmisc_cases)
{
    const char *p = tst_fixture("gen/CASES.misc");
    char dir[4096], *text, *line, *save;
    int nprism = 0, nsky = 0, nother = 0, nok = 0;
    if (!p) {
        tst_skip(t, "fixture gen/CASES.misc not found");
        return;
    }
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    if ((text = tst_slurp(p, NULL)) == NULL) {
        FAILF("cannot read %s", p);
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *colon = strstr(line, ": ");
        if (line[0] == '#' || !colon)
            continue;
        *colon = '\0';
        if (!strncmp(colon + 2, "genprism ", 9))
            nprism++;
        else if (!strncmp(colon + 2, "gensky ", 7))
            nsky++;
        else
            nother++;
        nok += run_case(t, dir, line, colon + 2);
    }
    free(text);
    CHECK(nprism >= 15);
    CHECK(nsky >= 15);
    tst_note(t, "%d of %d cases identical (%d genprism, %d gensky, %d scenes)",
             nok, nprism + nsky + nother, nprism, nsky, nother);
}

/* A scene's !genprism and !gensky lines run in-process: no shell, no
** --allow-commands, and the octree builds. */
TEST(genmisc_scene_no_shell)
{
    const char *p = tst_fixture("gen/genscene.rad");
    char dir[4096], cmd[8192], *out = NULL, *err = NULL;
    int st;
    if (!p) {
        tst_skip(t, "fixture gen/genscene.rad not found");
        return;
    }
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    snprintf(cmd, sizeof cmd, "cd '%s' && PATH=/nonexistent '%s' oconv genscene.rad",
             dir, tst_raycost());
    st = tst_run(cmd, &out, NULL, &err);
    CHECK_EQ_INT(st, 0);
    if (st != 0)
        FAILF("oconv genscene.rad: %s", err ? err : "");
    CHECK(out && !strncmp(out, "#?RADIANCE", 10));
    free(out);
    free(err);
}

typedef struct Hostile {
    const char *args;       /* after "raycost " */
    const char *want;       /* in the error message */
} Hostile;

static const Hostile HOSTILE[] = {
    { "genprism m p", "Usage" },
    { "genprism m p 3 0 0 1 0", "Usage" },
    { "genprism m p 99999999999999999999 0 0", "too many vertices" },
    { "genprism m p 2000 0 0", "too many vertices" },
    { "genprism m p 2 0 0 1 1", "not enough vertices" },
    { "genprism m p 3 0 0 1 x 0 1", "not a number" },
    { "genprism m p 3 0 0 1 0 0 1e999", "out of range" },
    { "genprism m p 3 0 0 1 0 0 1 -l 0 0", "-l needs a number" },
    { "genprism m p 3 0 0 1 0 0 1 -l 1 1 0", "illegal extrusion" },
    { "genprism m p 3 0 0 1 0 0 1 -r", "-r needs a number" },
    { "genprism m p 3 0 0 1 0 0 1 -r 2", "rounding greater than height" },
    { "genprism m p 3 0 0 0 0 0 1 -r 0.1", "degenerate side" },
    { "genprism m p 3 0 0 1 0 -1 0 -r 0.1", "overlapping sides" },
    { "genprism m p 3 0 0 1 0 0 1 -q", "Usage" },
    { "genprism m p no-such-file.txt", "cannot open" },
    { "gensky", "arg count" },
    { "gensky 13 1 12", "bad month" },
    { "gensky 3 0 12", "bad day" },
    { "gensky x 1 12", "not an integer" },
    { "gensky 3 21 12XYZ", "unknown time zone" },
    { "gensky 3 21 +12EST", "bad time format" },
    { "gensky 3 21 12:3.5", "bad time format" },
    { "gensky 3 21 99999999999999:00", "bad time format" },
    { "gensky 3 21 12 -a", "-a needs a number" },
    { "gensky 3 21 12 -t abc", "not a number" },
    { "gensky 3 21 12 -y", "-y needs a value" },
    { "gensky 3 21 12 -y 99999999999", "bad -y" },
    { "gensky 3 21 12 -q", "unknown option" },
    { "gensky 3 21 12 q", "bad option" },
    { "gensky -ang 1e999 0", "out of range" },
};

TEST(genmisc_hostile_args)
{
    size_t i;
    for (i = 0; i < sizeof HOSTILE / sizeof HOSTILE[0]; i++) {
        char cmd[1024], *out = NULL, *err = NULL;
        const char *prog = strncmp(HOSTILE[i].args, "gensky", 6) ? "genprism:" : "gensky:";
        int st;
        snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s", "/tmp", tst_raycost(), HOSTILE[i].args);
        st = tst_run(cmd, &out, NULL, &err);
        if (st != 1 || !err || strncmp(err, prog, strlen(prog)) ||
            !strstr(err, HOSTILE[i].want) || (out && *out))
            FAILF("`raycost %s`: exit %d, stderr \"%s\" (want exit 1, \"%s\", no output)",
                  HOSTILE[i].args, st, err ? err : "", HOSTILE[i].want);
        free(out);
        free(err);
    }
}

/* In a scene, a bad generator line is reported at its file:line. */
TEST(genmisc_hostile_scene)
{
    static const char *lines[] = {
        "!genprism m p 100000 0 0\n",
        "!gensky 3 21 12 -g\n",
        "!genprism m p 3 0 0 1 0 0 1 | gensky 3 21 12XX\n",
    };
    char path[600], cmd[1400], *err = NULL;
    size_t i;
    for (i = 0; i < sizeof lines / sizeof lines[0]; i++) {
        FILE *fp;
        int st;
        snprintf(path, sizeof path, "%s/hostile%zu.rad", tst_tmpdir(), i);
        if ((fp = fopen(path, "w")) == NULL) {
            FAILF("cannot write %s", path);
            return;
        }
        fprintf(fp, "# a comment\n\nvoid plastic m 0 0 5 1 1 1 0 0\n%s", lines[i]);
        fclose(fp);
        snprintf(cmd, sizeof cmd, "'%s' oconv '%s'", tst_raycost(), path);
        st = tst_run(cmd, NULL, NULL, &err);
        if (st == 0 || !err || !strstr(err, "hostile") || !strstr(err, ".rad:4:"))
            FAILF("%s: exit %d, stderr \"%s\" (want an error at line 4)", lines[i], st,
                  err ? err : "");
        free(err);
        err = NULL;
    }
}
