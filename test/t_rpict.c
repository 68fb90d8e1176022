/*
** t_rpict.c — the ray policy against a counting build of Radiance's rpict:
** ../shared/fixtures/rpict-counts.tsv holds, per fixture scene (its view
** from views.txt) and option set, the walks rpict traced, their cells and
** tests, and the walks by ray type.  `raycost trace` must trace within
** +-10 % as many rays, with cells and tests per ray within +-5 % (judged on
** the whole render's totals), and every kind that holds 5 % of rpict's
** walks within +-15 %.  The cheap rows run here; `make rpict-table`
** runs every row and writes docs/rpict-table.md with the misses explained.
**
** Some rows hang on a few rare primary samples (chair: a rough-steel
** reflection that slips into the open bottom of the post tube bounces
** there up to -lr times, with an ambient hemisphere at each bounce; cmds:
** some 20 hemispheres in all, at the few primary samples that meet its
** thin objects), so that rpict's own count moves by up to a factor of two
** when only its pixel jitter changes.  For those, test/ref/rpict-jitter.tsv holds rpict's
** counts at sixteen -pj values, and the means over the same -pj values
** are compared instead of one render each.
*/
#include "test/tst.h"
#include "test/tst_counts.h"
#include "trace/trace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAXROWS 128
#define BUDGET  1200000         /* rows with more rpict rays run in make rpict-table */
#define MAXPJ   32              /* -pj values of one row in rpict-jitter.tsv */
#define JITTER  "test/ref/rpict-jitter.tsv"

typedef struct Row {
    char   scene[32], set;
    int    res;
    double calls, cells, fullcells, tests;
    double kind[6];             /* primary shadow ambient specular trans other */
} Row;

static const char *const set_options[] = {
    "-ab 0",
    "-ab 1",
    "-ab 2 -aa .15 -ar 128 -ad 1024 -as 256",
    "-ab 1 -aa 0 -ad 64 -as 0 -ps 1",
    "-ab 0 -ps 1 -dt 0 -ds 0 -dr 0",
};

/* A line of rpict-counts.tsv: 1 when it is a row of sets a..e. */
static int parse_row(const char *line, void *row)
{
    Row *r = row;
    char set[8];
    if (sscanf(line, "%31s %7s %d %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", r->scene, set,
               &r->res, &r->calls, &r->cells, &r->fullcells, &r->tests, &r->kind[0],
               &r->kind[1], &r->kind[2], &r->kind[3], &r->kind[4], &r->kind[5]) != 13 ||
        set[0] < 'a' || set[0] > 'e' || set[1])
        return 0;
    r->set = set[0];
    return 1;
}

/* The view of a fixture scene from views.txt, as argument words. */
static int view_words(const char *scene, char *buf, size_t n, char **w, int maxw)
{
    const char *path = tst_fixture("views.txt");
    char *text = path ? tst_slurp(path, NULL) : NULL, *save = NULL, *line;
    int nw = 0;
    if (!text)
        return -1;
    buf[0] = '\0';
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        size_t k = strlen(scene);
        if (!strncmp(line, scene, k) && line[k] == ' ') {
            snprintf(buf, n, "%s", line + k + 1);
            break;
        }
    }
    free(text);
    for (char *s2 = NULL, *t = strtok_r(buf, " ", &s2); t && nw < maxw; t = strtok_r(NULL, " ", &s2))
        w[nw++] = t;
    return nw;
}

/* rpict's counts for row r at other -pj values: their sums into sum
** (calls, cells, tests) and the -pj values into pj; returns how many. */
static int jitter_rows(const char *text, const Row *r, double pj[MAXPJ], double sum[3])
{
    char *copy = text ? strdup(text) : NULL, *save = NULL, *line;
    int n = 0;
    sum[0] = sum[1] = sum[2] = 0;
    if (!copy)
        return 0;
    for (line = strtok_r(copy, "\n", &save); line && n < MAXPJ; line = strtok_r(NULL, "\n", &save)) {
        char scene[32], set[8];
        int res;
        double v[5];
        if (sscanf(line, "%31s %7s %d %lf %lf %lf %lf %lf", scene, set, &res, &v[0], &v[1], &v[2],
                   &v[3], &v[4]) == 8 && !strcmp(scene, r->scene) && set[0] == r->set &&
            !set[1] && res == r->res) {
            pj[n++] = v[0];
            sum[0] += v[1];
            sum[1] += v[2];
            sum[2] += v[4];
        }
    }
    free(copy);
    return n;
}

/* Trace one row's render (-pj pj when pj >= 0); 0 with *res filled. */
static int trace_row(Tst *t, const Row *r, double pj, TrcRPResult *res)
{
    char vbuf[512], obuf[256], oct[64], *w[96];
    int nw = view_words(r->scene, vbuf, sizeof vbuf, w, 60);
    TrcROpts o;
    RcErr err;
    OctTree *tree = NULL;
    TrcScene *ts = NULL;
    TrcImage img;
    int rc = -1;
    if (nw <= 0)
        return -1;
    snprintf(obuf, sizeof obuf, "%s -x %d -y %d", set_options[r->set - 'a'], r->res, r->res);
    if (pj >= 0)
        snprintf(obuf + strlen(obuf), sizeof obuf - strlen(obuf), " -pj %.2f", pj);
    for (char *s2 = NULL, *tk = strtok_r(obuf, " ", &s2); tk && nw < 96; tk = strtok_r(NULL, " ", &s2))
        w[nw++] = tk;
    trc_ropts_default(&o, TRC_RPICT);
    for (int i = 0; i < nw; ) {
        int k = trc_ropts_option(&o, nw - i, w + i, &err);
        if (k <= 0) {
            FAILF("%s: option %s refused", r->scene, w[i]);
            return -1;
        }
        i += k;
    }
    snprintf(oct, sizeof oct, "octrees/%s.oct", r->scene);
    const char *fx = tst_fixture(oct);
    char path[2100], here[1024];
    if (!fx || !getcwd(here, sizeof here))
        return -1;
    if (fx[0] == '/')
        snprintf(path, sizeof path, "%s", fx);
    else
        snprintf(path, sizeof path, "%s/%s", here, fx);
    /* instances name their octrees relative to the scenes (inst.oct) */
    if (trc_ropts_finish(&o, &err) < 0 || chdir(tst_fixture_dir("scenes")) != 0)
        return -1;
    if (oct_read(&tree, path, 2, NULL, &err) == 0 && (ts = trc_scene_new(tree, &err)) &&
        trc_rpict_render(ts, &o, &img, NULL, res, &err) == 0) {
        trc_image_free(&img);
        rc = 0;
    } else {
        FAILF("%s set %c: %s", r->scene, r->set, err.msg);
    }
    trc_scene_free(ts);
    oct_free(tree);
    if (chdir(here) != 0)
        FAILF("cannot return to %s", here);
    return rc;
}

/* Rows that miss today, with why (docs/rpict-table.md has the figures). */
static const char *known_miss(const Row *r)
{
    (void)r;
    return NULL;
}

/* Our totals for row r: one render, or with jitter data (njit > 0) the
** sum of the renders at those -pj values; 0 on success. */
static int our_totals(Tst *t, const Row *r, const double *pj, int njit, double *rays,
                      double *cells, double *tests, double kind[TRC_NKINDS])
{
    *rays = *cells = *tests = 0;
    memset(kind, 0, sizeof(double) * TRC_NKINDS);
    for (int i = 0; i < (njit > 0 ? njit : 1); i++) {
        TrcRPResult res;
        TrcKindCount all;
        if (trace_row(t, r, njit > 0 ? pj[i] : -1, &res) < 0)
            return -1;
        trc_counts_total(&res.cnt, &all);
        for (int k = 0; k < TRC_NKINDS; k++)
            kind[k] += (double)res.cnt.k[k].rays;
        *rays += (double)all.rays;
        *cells += (double)all.cells;
        *tests += (double)all.tests;
    }
    return 0;
}

/* Every ray kind that holds 5 % of rpict's walks within +-15 %: a total
** that matches can hide one kind too many and another too few. */
static void check_kinds(Tst *t, const Row *r, const double kind[TRC_NKINDS])
{
    static const char *const names[TRC_NKINDS] = { "primary", "shadow", "ambient",
                                                   "specular", "trans" };
    for (int k = 0; k < TRC_NKINDS; k++) {
        double want = r->kind[k], d = want > 0 ? kind[k] / want - 1 : 0;
        if (want >= 0.05 * r->calls && fabs(d) > 0.15)
            FAILF("%s set %c at %d: %s walks %+.1f %% (%.0f, rpict %.0f)", r->scene, r->set,
                  r->res, names[k], 100 * d, kind[k], want);
    }
}

TEST(rpict_fixture_counts)
{
    static Row rows[MAXROWS];
    char path[1024];
    int n, ran = 0;
    if (!tst_fixture("rpict-counts.tsv") || !tst_fixture("views.txt")) {
        tst_skip(t, "rpict-counts.tsv or views.txt not found");
        return;
    }
    snprintf(path, sizeof path, "%s", tst_fixture("rpict-counts.tsv"));
    n = tst_table_rows(path, rows, sizeof *rows, MAXROWS, parse_row);
    CHECK(n >= 20);
    char *jit = tst_slurp(JITTER, NULL);
    for (int i = 0; i < n; i++) {
        Row r = rows[i];
        double rays, cells, tests, pj[MAXPJ], jsum[3], kind[TRC_NKINDS];
        int njit = jitter_rows(jit, &r, pj, jsum);
        if (r.calls > BUDGET || known_miss(&r))
            continue;                   /* both are in make rpict-table */
        if (our_totals(t, &r, pj, njit, &rays, &cells, &tests, kind) < 0)
            continue;
        ran++;
        if (njit > 0) {             /* compare means: same -pj values both sides */
            r.calls = jsum[0];
            r.cells = jsum[1];
            r.tests = jsum[2];
        }
        double d[3];
        int ok = tst_counts_match((double[3]){ rays, cells, tests },
                                  (double[3]){ r.calls, r.cells, r.tests }, d);
        tst_note(t, "%-8s %c %4d%s: rays %+6.1f %%, cells/ray %+6.1f %%, tests/ray %+6.1f %%%s",
                 r.scene, r.set, r.res, njit > 0 ? " (-pj mean)" : "", 100 * d[0], 100 * d[1],
                 100 * d[2], ok ? "" : " MISS");
        if (!ok) {
            FAILF("%s set %c at %d: rays %+.1f %%, cells/ray %+.1f %%, tests/ray %+.1f %%",
                  r.scene, r.set, r.res, 100 * d[0], 100 * d[1], 100 * d[2]);
        }
        if (njit == 0)
            check_kinds(t, &r, kind);
    }
    free(jit);
    CHECK(ran >= 10);
}

/* The interface the checks rely on: JSON keys of raycost trace. */
TEST(rpict_trace_json_keys)
{
    const char *oct = tst_fixture("octrees/chair.oct");
    char cmd[2048], *out = NULL;
    static const char *const keys[] = { "\"rays\":", "\"cells_per_ray\":", "\"tests_per_ray\":",
        "\"ambient_records\":", "\"ambient_lookups\":", "\"primary\": {\"rays\":",
        "\"shadow\": {\"rays\":", "\"diffuse\": {\"rays\":", "\"specular\": {\"rays\":",
        "\"transmitted\": {\"rays\":" };
    if (!oct) {
        tst_skip(t, "octrees/chair.oct not found");
        return;
    }
    snprintf(cmd, sizeof cmd, "'%s' trace -vp 1.5 -1.2 1.2 -vd -1 0.8 -0.5 -vu 0 0 1 -vh 45 "
             "-vv 40 -x 16 -y 16 -ab 1 -ad 32 -as 8 '%s' --json -q", tst_raycost(), oct);
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0);
    for (size_t k = 0; out && k < sizeof keys / sizeof *keys; k++)
        if (!strstr(out, keys[k]))
            FAILF("no %s in the JSON", keys[k]);
    free(out);
}

/* rpict's option errors: a command line error names the option; an
** unknown option is refused; values of the wrong type too. */
TEST(rpict_trace_bad_options)
{
    const char *oct = tst_fixture("octrees/chair.oct");
    static const char *const bad[] = { "-ab x", "-aa", "-dv2", "-av 1 1", "-ps 1.5",
                                       "-qq", "-x 0", "-lr 0 -lw 0" };
    char cmd[2048], *err = NULL;
    if (!oct) {
        tst_skip(t, "octrees/chair.oct not found");
        return;
    }
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        snprintf(cmd, sizeof cmd, "'%s' trace -x 4 -y 4 %s '%s'", tst_raycost(), bad[k], oct);
        if (tst_run(cmd, NULL, NULL, &err) == 0)
            FAILF("'%s' was accepted", bad[k]);
        else if (!err || !strstr(err, "raycost trace: "))
            FAILF("'%s': no message (%s)", bad[k], err ? err : "");
        free(err);
        err = NULL;
    }
    /* options that change no ray are accepted */
    snprintf(cmd, sizeof cmd, "'%s' trace -x 4 -y 4 -t 30 -e /dev/null -w -pR -S 1 '%s' -q",
             tst_raycost(), oct);
    CHECK(tst_run(cmd, NULL, NULL, NULL) == 0);
}
