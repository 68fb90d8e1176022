/*
** t_ambset.c — the ambient include/exclude lists (-ai -ae -aI -aE):
** how they are read, and the ray policy's counts with them against the
** counting rpict (test/data/ref/rpict-counts-ambset.tsv, made by
** test/ref/rpict-ambset.sh).  Each row is rendered with its options as
** given and must match rpict's picture size, rays within +-10 %, cells
** and tests per ray within +-5 %, and every ray kind holding 5 % of
** rpict's walks within +-10 %.  The table's "base" rows are the same
** renders without the lists; most list rows trace far fewer rays than
** their base in rpict, so a policy that dropped the lists would fail.
**
** The same for rtrace on a sensor grid (rtrace-counts-ambset.tsv).
**
** alias-*: a scene of the reference folder whose walls name their
** material through an alias: the list is tested on the name a surface
** gives (the alias, or the material whose pattern it is), so -ae wall,
** which a test on the material behind the name would make exclude the
** walls, takes only a cube (and -ae dots, a pattern, nothing).
**
** inst-ae-fabric is the odd one: chair.oct's fabric repeats the main
** scene's definition, so rpict's list never hears of it and -ae fabric
** excludes nothing (and -ai fabric includes nothing).
*/
#include "test/tst.h"
#include "trace/trace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define TABLE   "test/data/ref/rpict-counts-ambset.tsv"
#define REFDIR  "test/data/ref"
#define MAXWORD 64
#define MAXROWS 32

typedef struct Row {
    char   name[32], scene[32];
    double calls, cells, tests, kind[6];    /* primary shadow ambient specular trans other */
    int    xres, yres;
    char   options[512];
} Row;

static int parse_row(const char *line, Row *c)
{
    double fullcells;
    int n = 0;
    memset(c, 0, sizeof *c);
    if (sscanf(line, "%31[^\t]\t%31[^\t]\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%d\t%d\t%n",
               c->name, c->scene, &c->calls, &c->cells, &fullcells, &c->tests, &c->kind[0],
               &c->kind[1], &c->kind[2], &c->kind[3], &c->kind[4], &c->kind[5], &c->xres,
               &c->yres, &n) != 14 || n <= 0)
        return 0;
    snprintf(c->options, sizeof c->options, "%s", line + n);
    return c->options[0] != '\0' && c->calls > 0;
}

/* Options in words into o (rpict's defaults first); 0, or -1 with err. */
static int parse_words(TrcROpts *o, int renderer, int nw, char **w, RcErr *err)
{
    trc_ropts_default(o, renderer);
    for (int i = 0; i < nw; ) {
        int k = trc_ropts_option(o, nw - i, w + i, err);
        if (k < 0)
            return -1;
        if (k == 0)
            return rc_fail(err, NULL, 0, "option %s unknown", w[i]);
        i += k;
    }
    return 0;
}

/* Row c's options, read with RAYPATH = ".:<the reference folder>" as the
** script ran rpict (the -aE file is found there). */
static int row_options(Tst *t, const Row *c, TrcROpts *o)
{
    char buf[sizeof c->options], *w[MAXWORD], *save = NULL, here[1024], rp[1100];
    const char *old = getenv("RAYPATH");
    char *keep = old ? strdup(old) : NULL;
    int nw = 0, rc;
    RcErr err;
    if (!getcwd(here, sizeof here))
        return -1;
    snprintf(buf, sizeof buf, "%s", c->options);
    for (char *tk = strtok_r(buf, " ", &save); tk && nw < MAXWORD; tk = strtok_r(NULL, " ", &save))
        w[nw++] = tk;
    snprintf(rp, sizeof rp, ".:%s/%s", here, REFDIR);
    setenv("RAYPATH", rp, 1);
    rc = parse_words(o, TRC_RPICT, nw, w, &err);
    if (keep)
        setenv("RAYPATH", keep, 1);
    else
        unsetenv("RAYPATH");
    free(keep);
    if (rc == 0)
        rc = trc_ropts_finish(o, &err);
    if (rc < 0)
        FAILF("%s: %s", c->name, err.msg);
    return rc;
}

/* Render row c in folder dir (the fixture scenes', where chair.oct is
** named from, or the reference folder for its own scene); 0 with *res and
** the picture's size. */
static int render_row(Tst *t, const Row *c, const char *dir, const char *octpath,
                      TrcRPResult *res, int *xres, int *yres)
{
    TrcROpts o;
    RcErr err;
    OctTree *tree = NULL;
    TrcScene *ts = NULL;
    TrcImage img;
    char here[1024];
    int rc = -1;
    if (row_options(t, c, &o) < 0 || !getcwd(here, sizeof here))
        return -1;
    if (chdir(dir) != 0) {
        FAILF("%s: no folder %s", c->name, dir);
        return -1;
    }
    if ((tree = trc_load_octree(octpath, &err)) && (ts = trc_scene_new(tree, &err)) &&
        trc_rpict_render(ts, &o, &img, NULL, res, &err) == 0) {
        *xres = img.xres;
        *yres = img.yres;
        trc_image_free(&img);
        rc = 0;
    } else {
        FAILF("%s: %s", c->name, err.msg);
    }
    trc_scene_free(ts);
    oct_free(tree);
    if (chdir(here) != 0)
        FAILF("cannot return to %s", here);
    return rc;
}

static double pct(double ours, double theirs) { return 100 * (ours / theirs - 1); }

static void check_row(Tst *t, const Row *c, const TrcRPResult *res, int xres, int yres)
{
    static const char *const names[TRC_NKINDS] = { "primary", "shadow", "ambient",
                                                   "specular", "trans" };
    double rays = 0, cells = 0, tests = 0;
    for (int k = 0; k < TRC_NKINDS; k++) {
        rays += (double)res->cnt.k[k].rays;
        cells += (double)res->cnt.k[k].cells;
        tests += (double)res->cnt.k[k].tests;
    }
    CHECK_EQ_INT(xres, c->xres);
    CHECK_EQ_INT(yres, c->yres);
    double dr = pct(rays, c->calls);
    double dc = pct(cells / rays, c->cells / c->calls), dt = pct(tests / rays, c->tests / c->calls);
    tst_note(t, "%s: rays %.0f (rpict %.0f, %+.1f %%), cells/ray %+.1f %%, tests/ray %+.1f %%",
             c->name, rays, c->calls, dr, dc, dt);
    if (fabs(dr) > 10 || fabs(dc) > 5 || fabs(dt) > 5)
        FAILF("%s: rays %+.1f %% (%.0f, rpict %.0f), cells/ray %+.1f %%, tests/ray %+.1f %%",
              c->name, dr, rays, c->calls, dc, dt);
    for (int k = 0; k < TRC_NKINDS; k++) {
        double ours = (double)res->cnt.k[k].rays, want = c->kind[k];
        if (want >= 0.05 * c->calls && fabs(pct(ours, want)) > 10)
            FAILF("%s: %s walks %+.1f %% (%.0f, rpict %.0f)", c->name, names[k],
                  pct(ours, want), ours, want);
    }
}

/* The rows whose rpict counts stand far (over 30 %) from their scene's
** base row: the ones a policy ignoring the lists would fail. */
static int telling_rows(const Row *rows, int n)
{
    int telling = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (i != j && !strcmp(rows[i].scene, rows[j].scene) && strstr(rows[j].name, "-base")
                && !strstr(rows[i].name, "-base")
                && fabs(pct(rows[i].calls, rows[j].calls)) > 30)
                telling++;
    return telling;
}

TEST(ambset_rpict_counts)
{
    char *text = tst_slurp(TABLE, NULL), *save = NULL, *line;
    static Row rows[MAXROWS];
    int ran = 0, n = 0;
    if (!text) {
        FAILF("%s unreadable", TABLE);
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (strncmp(line, "name\t", 5) && n < MAXROWS && !parse_row(line, &rows[n++]))
            FAILF("%s: bad line: %.60s", TABLE, line);
    }
    free(text);
    CHECK(n >= 13);
    CHECK(telling_rows(rows, n) >= 6);
    for (int i = 0; i < n; i++) {
        char rel[64], octpath[2100], here[1024], dir[1100];
        TrcRPResult res;
        int xres = 0, yres = 0;
        if (!getcwd(here, sizeof here))
            continue;
        snprintf(rel, sizeof rel, "%s/%s.rad", REFDIR, rows[i].scene);
        if (access(rel, R_OK) == 0) {       /* a scene of the reference folder */
            snprintf(dir, sizeof dir, "%s/%s", here, REFDIR);
            snprintf(octpath, sizeof octpath, "%s/%s", here, rel);
        } else {
            snprintf(rel, sizeof rel, "octrees/%s.oct", rows[i].scene);
            const char *fx = tst_fixture(rel);      /* tst_fixture_dir reuses its buffer */
            if (!fx)
                continue;
            snprintf(octpath, sizeof octpath, "%s%s%s", fx[0] == '/' ? "" : here,
                     fx[0] == '/' ? "" : "/", fx);
            snprintf(dir, sizeof dir, "%s", tst_fixture_dir("scenes"));
        }
        if (render_row(t, &rows[i], dir, octpath, &res, &xres, &yres) == 0) {
            check_row(t, &rows[i], &res, xres, yres);
            ran++;
        }
    }
    if (ran == 0 && n > 0)
        tst_skip(t, "fixture octrees not found (octrees/*.oct)");
}

/* ---- rtrace ------------------------------------------------------------- */

#define RTTABLE "test/data/ref/rtrace-counts-ambset.tsv"

/* rtrace-counts-ambset.tsv (test/ref/rtrace-ambset.sh): cmds' sensor grid
** at -I -ab 2, where the lists decide where the first bounce's samples
** compute the second.  Ours through the command, rays +-10 %, cells and
** tests per ray +-5 %; every list row stands over 20 % from the base. */
TEST(ambset_rtrace_counts)
{
    char *text = tst_slurp(RTTABLE, NULL), *save = NULL, *line;
    const char *oct = tst_fixture("octrees/cmds.oct");
    double base = 0;
    int rows = 0;
    if (!text) {
        FAILF("%s unreadable", RTTABLE);
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char name[32], scene[32], opts[256], input[32], cmd[3000], *out = NULL;
        double calls, cells, full, tests, rays = 0, oc = 0, ot = 0;
        if (!strncmp(line, "case\t", 5))
            continue;
        if (sscanf(line, "%31[^\t]\t%31[^\t]\t%255[^\t]\t%31[^\t]\t%lf\t%lf\t%lf\t%lf",
                   name, scene, opts, input, &calls, &cells, &full, &tests) != 8 || calls <= 0) {
            FAILF("%s: bad line: %.60s", RTTABLE, line);
            continue;
        }
        rows++;
        if (!strcmp(name, "base"))
            base = calls;
        else if (base > 0 && fabs(pct(calls, base)) < 20)
            FAILF("%s: rtrace's %s is within 20 %% of its base: a test that cannot fail", RTTABLE, name);
        if (!oct)
            continue;
        snprintf(cmd, sizeof cmd, "'%s' trace --rtrace --json -q %s --points test/data/rtrace/%s.%s '%s'",
                 tst_raycost(), opts, scene, input, oct);
        if (tst_run(cmd, &out, NULL, NULL) != 0 || !out || !rc_json_number(out, "rays", &rays) ||
            !rc_json_number(out, "cells", &oc) || !rc_json_number(out, "tests", &ot) || rays <= 0) {
            FAILF("%s: %s failed", name, cmd);
        } else {
            double dr = pct(rays, calls), dc = pct(oc / rays, cells / calls);
            double dt = pct(ot / rays, tests / calls);
            tst_note(t, "rtrace %s: rays %.0f (rtrace %.0f, %+.1f %%), cells/ray %+.1f %%, "
                     "tests/ray %+.1f %%", name, rays, calls, dr, dc, dt);
            if (fabs(dr) > 10 || fabs(dc) > 5 || fabs(dt) > 5)
                FAILF("rtrace %s: rays %+.1f %%, cells/ray %+.1f %%, tests/ray %+.1f %%",
                      name, dr, dc, dt);
        }
        free(out);
    }
    free(text);
    CHECK(rows >= 4 && base > 0);
    if (!oct)
        tst_skip(t, "octrees/cmds.oct not found");
}

/* ---- reading the options ------------------------------------------------ */

static int parse_line(TrcROpts *o, int renderer, const char *line, RcErr *err)
{
    char buf[4096], *w[MAXWORD], *save = NULL;
    int nw = 0;
    snprintf(buf, sizeof buf, "%s", line);
    for (char *tk = strtok_r(buf, " ", &save); tk && nw < MAXWORD; tk = strtok_r(NULL, " ", &save))
        w[nw++] = tk;
    return parse_words(o, renderer, nw, w, err);
}

TEST(ambset_options)
{
    static TrcROpts o;
    RcErr err;
    CHECK(parse_line(&o, TRC_RPICT, "-ab 1", &err) == 0);
    CHECK_EQ_INT(o.amblist.mode, TRC_AMB_ALL);
    /* the same kind adds up, duplicates once */
    CHECK(parse_line(&o, TRC_RPICT, "-ae wall -ae floor -ae wall", &err) == 0);
    CHECK_EQ_INT(o.amblist.mode, TRC_AMB_EXCLUDE);
    CHECK_EQ_INT(o.amblist.n, 2);
    CHECK(trc_amblist_has(&o.amblist, "wall") && trc_amblist_has(&o.amblist, "floor"));
    CHECK(!trc_amblist_has(&o.amblist, "wal") && !trc_amblist_has(&o.amblist, "wood"));
    /* the other kind starts over */
    CHECK(parse_line(&o, TRC_RTRACE, "-ae wall -ai wood", &err) == 0);
    CHECK_EQ_INT(o.amblist.mode, TRC_AMB_INCLUDE);
    CHECK_EQ_INT(o.amblist.n, 1);
    CHECK(trc_amblist_has(&o.amblist, "wood") && !trc_amblist_has(&o.amblist, "wall"));
    /* missing values */
    CHECK(parse_line(&o, TRC_RPICT, "-ab 1 -ae", &err) < 0);
    CHECK(strstr(err.msg, "-ae needs a modifier name") != NULL);
    CHECK(parse_line(&o, TRC_RPICT, "-aI", &err) < 0);
    CHECK(strstr(err.msg, "-aI needs a file") != NULL);
    /* -aX and -aee are not list options */
    CHECK(parse_line(&o, TRC_RPICT, "-aee wall", &err) < 0);
}

TEST(ambset_files)
{
    static TrcROpts o;
    char path[1200], line[1400], big[200];
    RcErr err;
    snprintf(path, sizeof path, "%s/amb names.txt", tst_tmpdir());
    CHECK(tst_write_file(path, "  wall\n\tfloor wood\r\nwall\n") == 0);
    /* a name with a space is one word to strtok: write the file's name
    ** through the words array instead */
    char *w[] = { "-ae", "black", "-aE", path };
    CHECK(parse_words(&o, TRC_RPICT, 4, w, &err) == 0);
    CHECK_EQ_INT(o.amblist.mode, TRC_AMB_EXCLUDE);
    CHECK_EQ_INT(o.amblist.n, 4);
    CHECK(trc_amblist_has(&o.amblist, "wood") && trc_amblist_has(&o.amblist, "black"));
    /* an empty include file includes nothing */
    snprintf(path, sizeof path, "%s/empty.txt", tst_tmpdir());
    CHECK(tst_write_file(path, " \n") == 0);
    snprintf(line, sizeof line, "-ai wall -aI %s", path);
    CHECK(parse_line(&o, TRC_RPICT, line, &err) == 0);
    CHECK_EQ_INT(o.amblist.mode, TRC_AMB_INCLUDE);
    CHECK_EQ_INT(o.amblist.n, 1);
    /* a missing file, searched along RAYPATH or not */
    snprintf(line, sizeof line, "-aE %s/none.txt", tst_tmpdir());
    CHECK(parse_line(&o, TRC_RPICT, line, &err) < 0);
    CHECK(strstr(err.msg, "cannot open ambient exclude file") != NULL);
    CHECK(parse_line(&o, TRC_RPICT, "-aI no-such-list-file.txt", &err) < 0);
    CHECK(strstr(err.msg, "cannot open ambient include file (searched RAYPATH)") != NULL);
    /* at most TRC_AMBLIST_MAX names */
    RcBuf b = { 0 };
    for (int i = 0; i <= TRC_AMBLIST_MAX; i++)
        rc_buf_printf(&b, "m%d\n", i);
    snprintf(path, sizeof path, "%s/many.txt", tst_tmpdir());
    CHECK(!b.oom && tst_write_file(path, b.s) == 0);
    rc_buf_free(&b);
    snprintf(line, sizeof line, "-aE %s", path);
    CHECK(parse_line(&o, TRC_RPICT, line, &err) < 0);
    CHECK(strstr(err.msg, "more than 512 names") != NULL);
    /* a file that is no list */
    snprintf(path, sizeof path, "%s/nul.bin", tst_tmpdir());
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (fp) {
        fwrite("wall\0floor", 1, 10, fp);
        fclose(fp);
    }
    snprintf(line, sizeof line, "-aE %s", path);
    CHECK(parse_line(&o, TRC_RPICT, line, &err) < 0);
    CHECK(strstr(err.msg, "NUL byte") != NULL);
    memset(big, 'x', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    snprintf(line, sizeof line, "-ai %s", big);
    CHECK(parse_line(&o, TRC_RPICT, line, &err) == 0);     /* long, not too long */
}

/* The commands take the lists; a bad one is reported, not a crash. */
TEST(ambset_cli)
{
    const char *oct = tst_fixture("octrees/inst.oct");
    char cmd[2400], *out = NULL, *errs = NULL;
    if (!oct) {
        tst_skip(t, "octrees/inst.oct not found");
        return;
    }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' trace --json -q -vp 0.5 0.5 1.6 -vd 1 0.8 -0.2 "
             "-x 16 -y 16 -ab 1 -ae wall -ae floor %s", tst_fixture_dir("scenes"), tst_raycost(),
             "../octrees/inst.oct");
    CHECK(tst_run(cmd, &out, NULL, &errs) == 0);
    CHECK(out && strstr(out, "\"rays\""));
    free(out);
    free(errs);
    snprintf(cmd, sizeof cmd, "'%s' trace -x 16 -y 16 -aE /nonexistent/list '%s'",
             tst_raycost(), oct);
    CHECK(tst_run(cmd, &out, NULL, &errs) != 0);
    CHECK(errs && strstr(errs, "-aE /nonexistent/list: cannot open ambient exclude file"));
    free(out);
    free(errs);
    snprintf(cmd, sizeof cmd, "'%s' estimate -x 16 -y 16 -ab 1 -ai '%s'", tst_raycost(), oct);
    CHECK(tst_run(cmd, &out, NULL, &errs) != 0);    /* the octree taken as the name */
    free(out);
    free(errs);
}

/* raycost estimate reads the lists too: rpict's inst-ai-fabric and
** inst-ae-wall rows, predicted (a render this small is priced exactly). */
TEST(ambset_estimate)
{
    char *text = tst_slurp(TABLE, NULL), *save = NULL, *line;
    int done = 0;
    if (!text) {
        FAILF("%s unreadable", TABLE);
        return;
    }
    if (!tst_fixture("octrees/inst.oct")) {
        free(text);
        tst_skip(t, "octrees/inst.oct not found");
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        Row c;
        char cmd[2400], *out = NULL;
        double rays = 0;
        if (!parse_row(line, &c) || (strcmp(c.name, "inst-ai-fabric") && strcmp(c.name, "inst-ae-wall")))
            continue;
        snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate --json %s ../octrees/inst.oct",
                 tst_fixture_dir("scenes"), tst_raycost(), c.options);
        if (tst_run(cmd, &out, NULL, NULL) != 0 || !out || !rc_json_number(out, "rays", &rays)) {
            FAILF("%s: %s failed", c.name, cmd);
        } else {
            tst_note(t, "estimate %s: %.0f rays (rpict %.0f, %+.1f %%)", c.name, rays, c.calls,
                     pct(rays, c.calls));
            if (fabs(pct(rays, c.calls)) > 10)
                FAILF("estimate %s: %.0f rays, rpict %.0f", c.name, rays, c.calls);
        }
        free(out);
        done++;
    }
    free(text);
    CHECK_EQ_INT(done, 2);
}
