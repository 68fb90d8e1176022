/* t_refdata.c — the rpict reference tables in test/data/ref/ (made by
** test/ref/make-ref.sh with a real Radiance build) parse, have every
** column, and cover every scene x option set x resolution: each run is
** either in its table or logged as skipped (with its estimated cost) in
** rpict-runs.tsv.  The tests that compare raycost with these numbers
** live with the code they test; this file checks only the data. */
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REF_MAXROWS 512
#define REF_MAXCOLS 16

static const char *ref_models[] = { "office", "conference", "crate", "balls", "teapot" };
static const char *ref_fixtures[] = { "prims", "office", "balls", "cmds", "chair", "inst",
                                      "terrain" };
static const char ref_sets[] = "abcde";

/* A tab-separated table: its text, cut in place into cells. */
typedef struct RefTable {
    char *text;
    int nrow;                       /* data rows, header not counted */
    int ncol[REF_MAXROWS];
    char *cell[REF_MAXROWS][REF_MAXCOLS];
    char header[512];
} RefTable;

/* Cuts one line into cells; returns the cell count (REF_MAXCOLS+1 if more). */
static int ref_split(char *line, char **cells)
{
    int n = 0;
    for (;;) {
        if (n == REF_MAXCOLS)
            return REF_MAXCOLS + 1;
        cells[n++] = line;
        char *tab = strchr(line, '\t');
        if (!tab)
            return n;
        *tab = '\0';
        line = tab + 1;
    }
}

/* Loads test/data/ref/NAME (or, with a "/" in it, the fixture NAME);
** 0, or -1 after skipping or failing. */
static int ref_load(Tst *t, const char *name, RefTable *tb)
{
    char rel[128];
    snprintf(rel, sizeof rel, "%s%s", strchr(name, '/') ? "" : "ref/", name);
    const char *path = tst_fixture(rel);
    memset(tb, 0, sizeof *tb);
    if (!path) {
        tst_skip(t, "no test/data/%s", rel);
        return -1;
    }
    if ((tb->text = tst_slurp(path, NULL)) == NULL) {
        FAILF("%s: unreadable", path);
        return -1;
    }
    char *line = tb->text, *nl;
    int first = 1;
    for (; *line; line = nl + 1) {
        if ((nl = strchr(line, '\n')) == NULL) {
            FAILF("%s: last line has no newline", name);
            return -1;
        }
        *nl = '\0';
        if (first) {
            snprintf(tb->header, sizeof tb->header, "%s", line);
            first = 0;
            continue;
        }
        if (tb->nrow == REF_MAXROWS) {
            FAILF("%s: more than %d rows", name, REF_MAXROWS);
            return -1;
        }
        tb->ncol[tb->nrow] = ref_split(line, tb->cell[tb->nrow]);
        tb->nrow++;
    }
    return 0;
}

static void ref_free(RefTable *tb)
{
    free(tb->text);
    tb->text = NULL;
}

/* A non-negative integer in decimal digits, as the counts are. */
static int ref_is_count(const char *s, long long *v)
{
    char *end;
    if (*s < '0' || *s > '9')
        return 0;
    *v = strtoll(s, &end, 10);
    return *end == '\0';
}

static int ref_is_seconds(const char *s, double *v)
{
    char *end;
    if (*s < '0' || *s > '9')
        return 0;
    *v = strtod(s, &end);
    return *end == '\0';
}

/* Row of the table for scene, set and res; -1 if none. */
static int ref_find(const RefTable *tb, const char *scene, char set, const char *res)
{
    for (int i = 0; i < tb->nrow; i++)
        if (tb->ncol[i] >= 3 && strcmp(tb->cell[i][0], scene) == 0
            && tb->cell[i][1][0] == set && tb->cell[i][1][1] == '\0'
            && strcmp(tb->cell[i][2], res) == 0)
            return i;
    return -1;
}

/* Last row of the run log for a run (a resumed script logs a run again);
** -1 if none. */
static int ref_find_run(const RefTable *runs, const char *source, const char *scene,
                        char set, const char *res, const char *build)
{
    for (int i = runs->nrow - 1; i >= 0; i--) {
        char *const *c = runs->cell[i];
        if (runs->ncol[i] == 10 && strcmp(c[0], source) == 0 && strcmp(c[1], scene) == 0
            && c[2][0] == set && c[2][1] == '\0' && strcmp(c[3], res) == 0
            && strcmp(c[4], build) == 0)
            return i;
    }
    return -1;
}

/* Every scene x set x res is a row of tb, or a run logged as skipped,
** killed or not run (out of session time), with its estimated CPU
** seconds (a number, or ">N"). */
static void ref_complete(Tst *t, const RefTable *tb, const RefTable *runs, const char *source,
                         const char *build, const char **scenes, int nscene,
                         const char **res, int nres)
{
    for (int s = 0; s < nscene; s++)
        for (int o = 0; ref_sets[o]; o++)
            for (int r = 0; r < nres; r++) {
                if (ref_find(tb, scenes[s], ref_sets[o], res[r]) >= 0)
                    continue;
                int i = ref_find_run(runs, source, scenes[s], ref_sets[o], res[r], build);
                const char *st = i >= 0 ? runs->cell[i][5] : "";
                const char *est = i >= 0 ? runs->cell[i][7] : "";
                double e;
                if (i >= 0 && strcmp(st, "notrun") == 0)
                    tst_note(t, "%s %s %c %s (%s): not run, estimate %s s", source,
                             scenes[s], ref_sets[o], res[r], build, est);
                if (i < 0 || !(strcmp(st, "skipped") == 0 || strcmp(st, "killed") == 0
                               || strcmp(st, "notrun") == 0))
                    FAILF("%s %s %c %s (%s): neither in the table nor skipped", source,
                          scenes[s], ref_sets[o], res[r], build);
                else if (!(est[0] == '>' || (ref_is_seconds(est, &e) && e >= 0)))
                    FAILF("%s %s %c %s: skipped without an estimate", source, scenes[s],
                          ref_sets[o], res[r]);
            }
}

#define COUNT_HEADER "scene\tset\tres\tcalls\tcells\tfullcells\ttests\tprimary\tshadow" \
    "\tambient\tspecular\ttrans\tother\txres\tyres"

/* A run's asked resolution: "N" (N x N) or "WxH". */
static int ref_res(const char *s, long long *w, long long *h)
{
    char buf[64];
    const char *x = strchr(s, 'x');
    if (!x)
        return ref_is_count(s, w) && ref_is_count(s, h);
    if ((size_t)(x - s) >= sizeof buf)
        return 0;
    memcpy(buf, s, (size_t)(x - s));
    buf[x - s] = '\0';
    return ref_is_count(buf, w) && ref_is_count(x + 1, h);
}

/* The final resolution: one axis as asked, the other no larger (rpict
** shrinks one axis to the view's aspect). */
static void ref_check_res(Tst *t, const char *name, char *const *c, int cres, int cx, int cy)
{
    long long w, h, x, y;
    if (!ref_res(c[cres], &w, &h) || !ref_is_count(c[cx], &x) || !ref_is_count(c[cy], &y)
        || x > w || y > h || (x != w && y != h) || x == 0 || y == 0)
        FAILF("%s: %s %s %s: resolution %s x %s", name, c[0], c[1], c[cres], c[cx], c[cy]);
}

/* Each row: 15 counts; calls = the sum of the kinds; cells >= fullcells. */
static void ref_check_counts(Tst *t, const char *name, const RefTable *tb)
{
    if (strcmp(tb->header, COUNT_HEADER) != 0)
        FAILF("%s: header is \"%s\"", name, tb->header);
    for (int i = 0; i < tb->nrow; i++) {
        char *const *c = tb->cell[i];
        long long v[15], kinds = 0, w, h;
        int ok = tb->ncol[i] == 15 && strchr(ref_sets, c[1][0]) && c[1][0] && !c[1][1];
        ok = ok && ref_res(c[2], &w, &h);
        for (int k = 3; ok && k < 15; k++)
            ok = ref_is_count(c[k], &v[k]);
        if (!ok) {
            FAILF("%s: row %d: not 15 counts", name, i + 2);
            continue;
        }
        for (int k = 7; k <= 12; k++)
            kinds += v[k];
        if (kinds != v[3] || v[4] < v[5] || v[7] == 0)
            FAILF("%s: %s %s %s: calls %lld, kinds %lld, cells %lld, fullcells %lld", name,
                  c[0], c[1], c[2], v[3], kinds, v[4], v[5]);
        ref_check_res(t, name, c, 2, 13, 14);
    }
}

#define CPU_HEADER "scene\tset\tres\txres\tyres\tuser_s\tsys_s\tcpu_s\twall_s"

/* Each row: the resolution and CPU seconds; cpu_s = user_s + sys_s. */
static void ref_check_cpu(Tst *t, const char *name, const RefTable *tb)
{
    if (strcmp(tb->header, CPU_HEADER) != 0)
        FAILF("%s: header is \"%s\"", name, tb->header);
    for (int i = 0; i < tb->nrow; i++) {
        char *const *c = tb->cell[i];
        double u, s, cpu, wall;
        if (tb->ncol[i] != 9 || !ref_is_seconds(c[5], &u) || !ref_is_seconds(c[6], &s)
            || !ref_is_seconds(c[7], &cpu) || !ref_is_seconds(c[8], &wall)) {
            FAILF("%s: row %d: not 9 fields of counts and seconds", name, i + 2);
            continue;
        }
        if (cpu <= 0 || cpu < u + s - 2e-6 || cpu > u + s + 2e-6)
            FAILF("%s: %s %s %s: cpu_s %s is not user_s + sys_s", name, c[0], c[1], c[2], c[7]);
        ref_check_res(t, name, c, 2, 3, 4);
    }
}

static const char *res_models[] = { "128", "256" };
static const char *res_fixtures[] = { "256" };

TEST(refdata_counts)
{
    RefTable *m = calloc(3, sizeof *m);
    if (!m) {
        FAILF("out of memory");
        return;
    }
    if (ref_load(t, "rpict-runs.tsv", &m[0]) == 0
        && ref_load(t, "rpict-counts-models.tsv", &m[1]) == 0
        && ref_load(t, "rpict-counts-fixtures.tsv", &m[2]) == 0) {
        ref_check_counts(t, "rpict-counts-models.tsv", &m[1]);
        ref_check_counts(t, "rpict-counts-fixtures.tsv", &m[2]);
        ref_complete(t, &m[1], &m[0], "model", "count", ref_models, 5, res_models, 2);
        ref_complete(t, &m[2], &m[0], "fixture", "count", ref_fixtures, 7, res_fixtures, 1);
    }
    for (int i = 0; i < 3; i++)
        ref_free(&m[i]);
    free(m);
}

TEST(refdata_cpu)
{
    RefTable *m = calloc(3, sizeof *m);
    if (!m) {
        FAILF("out of memory");
        return;
    }
    if (ref_load(t, "rpict-runs.tsv", &m[0]) == 0
        && ref_load(t, "rpict-cpu-models.tsv", &m[1]) == 0
        && ref_load(t, "rpict-cpu-fixtures.tsv", &m[2]) == 0) {
        ref_check_cpu(t, "rpict-cpu-models.tsv", &m[1]);
        ref_check_cpu(t, "rpict-cpu-fixtures.tsv", &m[2]);
        ref_complete(t, &m[1], &m[0], "model", "stock", ref_models, 5, res_models, 2);
        ref_complete(t, &m[2], &m[0], "fixture", "stock", ref_fixtures, 7, res_models, 2);
    }
    for (int i = 0; i < 3; i++)
        ref_free(&m[i]);
    free(m);
}

/* The run log: every row has its ten fields and a known status. */
TEST(refdata_runs)
{
    RefTable *runs = calloc(1, sizeof *runs);
    if (!runs) {
        FAILF("out of memory");
        return;
    }
    if (ref_load(t, "rpict-runs.tsv", runs) == 0)
        for (int i = 0; i < runs->nrow; i++) {
            char *const *c = runs->cell[i];
            if (runs->ncol[i] != 10) {
                FAILF("rpict-runs.tsv: row %d: %d fields", i + 2, runs->ncol[i]);
                continue;
            }
            if (strcmp(c[5], "done") && strcmp(c[5], "skipped") && strcmp(c[5], "killed")
                && strcmp(c[5], "notrun"))
                FAILF("rpict-runs.tsv: row %d: status %s", i + 2, c[5]);
            if (strncmp(c[9], "rpict -v", 8) != 0)
                FAILF("rpict-runs.tsv: row %d: command %s", i + 2, c[9]);
        }
    ref_free(runs);
    free(runs);
}

/* Our counting build traced exactly what the fixture's did where both
** ran the same command: the tables come from the same Radiance. */
TEST(refdata_fixture_agree)
{
    RefTable *m = calloc(2, sizeof *m);
    int same = 0;
    if (!m) {
        FAILF("out of memory");
        return;
    }
    if (ref_load(t, "rpict-counts-fixtures.tsv", &m[0]) == 0
        && ref_load(t, "./rpict-counts.tsv", &m[1]) == 0) {
        for (int i = 0; i < m[1].nrow; i++) {
            char *const *f = m[1].cell[i];
            int j = m[1].ncol[i] == 13 ? ref_find(&m[0], f[0], f[1][0], f[2]) : -1;
            if (j < 0)
                continue;
            for (int k = 3; k < 13; k++)
                if (strcmp(f[k], m[0].cell[j][k]) != 0)
                    FAILF("%s %s %s: column %d is %s, fixture %s", f[0], f[1], f[2], k + 1,
                          m[0].cell[j][k], f[k]);
            same++;
        }
        tst_note(t, "%d runs compared with ../shared/fixtures/rpict-counts.tsv", same);
        CHECK(same >= 20);
    }
    for (int i = 0; i < 2; i++)
        ref_free(&m[i]);
    free(m);
}

/* Value of a "key<TAB>value" line of a small text file, or NULL. */
static const char *ref_value(const RefTable *tb, const char *header_key, const char *key)
{
    if (strncmp(tb->header, header_key, strlen(header_key)) == 0 && tb->header[strlen(key)] == '\t')
        return tb->header + strlen(key) + 1;
    for (int i = 0; i < tb->nrow; i++)
        if (tb->ncol[i] == 2 && strcmp(tb->cell[i][0], key) == 0 && tb->cell[i][1][0])
            return tb->cell[i][1];
    return NULL;
}

TEST(refdata_machine)
{
    RefTable *m = calloc(2, sizeof *m);
    static const char *keys[] = { "nproc", "cpu", "memory_kb" };
    if (!m) {
        FAILF("out of memory");
        return;
    }
    if (ref_load(t, "machine.txt", &m[0]) == 0 && ref_load(t, "radiance.txt", &m[1]) == 0) {
        /* ref_load takes the first line as a header; look there too. */
        for (int k = 0; k < 3; k++)
            if (!ref_value(&m[0], keys[k], keys[k]))
                FAILF("machine.txt: no %s", keys[k]);
        const char *v = ref_value(&m[1], "rpict -version", "rpict -version");
        const char *c = ref_value(&m[1], "commit", "commit");
        if (!v || !strstr(v, "RADIANCE"))
            FAILF("radiance.txt: no rpict -version");
        if (!c || strspn(c, "0123456789abcdef") != 40)
            FAILF("radiance.txt: no 40-digit commit");
    }
    for (int i = 0; i < 2; i++)
        ref_free(&m[i]);
    free(m);
}

/* The model tables hold for the models raycost makes now: each scene text
** hashes as when the tables were made (else remake them with
** test/ref/make-ref.sh), and raycost's oconv matched real oconv's. */
TEST(refdata_models)
{
    RefTable *m = calloc(1, sizeof *m);
    if (!m) {
        FAILF("out of memory");
        return;
    }
    if (ref_load(t, "models.tsv", m) == 0) {
        CHECK_EQ_INT(m->nrow, 5);
        for (int i = 0; i < m->nrow; i++) {
            char *const *c = m->cell[i];
            char cmd[512], *out = NULL;
            if (m->ncol[i] != 6 || strlen(c[1]) != 64 || strcmp(c[4], "yes") != 0) {
                FAILF("models.tsv: row %d: %d fields, oconv same: %s", i + 2, m->ncol[i],
                      m->ncol[i] > 4 ? c[4] : "?");
                continue;
            }
            snprintf(cmd, sizeof cmd, "'%s' model '%s' | sha256sum | cut -c1-64", tst_raycost(),
                     c[0]);
            if (tst_run(cmd, &out, NULL, NULL) != 0 || !out || strncmp(out, c[1], 64) != 0)
                FAILF("model %s: text changed since test/data/ref was made (sha256 %.64s)",
                      c[0], out ? out : "?");
            free(out);
        }
    }
    ref_free(m);
    free(m);
}
