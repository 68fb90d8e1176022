/* t_study.c — `raycost study --quick`: every file written, the CSV's
** columns and rows, the plots well-formed with a circle per data point. */
#include "test/tst.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *tst_slurp(const char *path, size_t *len);

static const char *const columns =
    "kind,name,n,objects,leaves,full,dbar,p8_box,p4_box,p8_area,p4_area,"
    "ct8_box,ct4_box,ct8_area,ct4_area,m_all,m_full,mct,est_cpu,"
    "trace_rays,trace_cells,trace_tests,trace_primary_cells,"
    "trace_primary_tests,trace_cpu,random_cells,random_tests,random_hit,"
    "radiance_cells,radiance_tests,m4_all,m4_full";

/* --quick's design: these -n values, these fixture scenes (when present). */
static const int quick_n[] = { 2, 6 };
static const char *const models[] = { "office", "conference", "crate", "balls", "teapot" };
static const char *const quick_fixtures[] = { "prims", "chair", "inst", "cmds" };

static int count(const char *s, const char *what)
{
    int n = 0;
    size_t k = strlen(what);
    for (; (s = strstr(s, what)); s += k)
        n++;
    return n;
}

static int fields(const char *line, size_t len)
{
    int n = 1;
    size_t i;
    for (i = 0; i < len; i++)
        n += line[i] == ',';
    return n;
}

/* Rows of the CSV: name and n of each; returns the row count. */
static int csv_rows(Tst *t, const char *csv, char names[][32], int *ns, int max)
{
    const char *p = strchr(csv, '\n'), *e;
    int ncol = fields(columns, strlen(columns)), m = 0;
    while (p && *++p) {
        char kind[16], name[32];
        int n;
        e = strchr(p, '\n');
        if (!e)
            e = p + strlen(p);
        if (fields(p, (size_t)(e - p)) != ncol)
            FAILF("CSV row %d has %d fields, want %d", m + 1, fields(p, (size_t)(e - p)), ncol);
        if (sscanf(p, "%15[^,],%31[^,],%d", kind, name, &n) != 3)
            FAILF("CSV row %d unreadable", m + 1);
        else if (m < max) {
            snprintf(names[m], 32, "%s", name);
            ns[m] = n;
        }
        m++;
        p = *e ? e : NULL;
    }
    return m;
}

static int has_row(char names[][32], const int *ns, int m, const char *name, int n)
{
    int i;
    for (i = 0; i < m; i++)
        if (!strcmp(names[i], name) && ns[i] == n)
            return 1;
    return 0;
}

/* Well-formed, and `points` data circles (r=3.5; legend circles are r=4). */
static void check_svg(Tst *t, const char *dir, const char *file, int points, int series)
{
    char path[1024];
    size_t len;
    char *s;
    snprintf(path, sizeof path, "%s/%s", dir, file);
    s = tst_slurp(path, &len);
    if (!s) {
        FAILF("%s not written", file);
        return;
    }
    if (strncmp(s, "<svg", 4) || len < 7 || strcmp(s + len - (s[len - 1] == '\n' ? 7 : 6),
                                                   s[len - 1] == '\n' ? "</svg>\n" : "</svg>"))
        FAILF("%s: not an <svg> ... </svg> document", file);
    if (count(s, "<circle") != points + series)
        FAILF("%s: %d circles, want %d points + %d legend", file, count(s, "<circle"), points,
              series);
    if (count(s, "r=\"3.5\"") != points)
        FAILF("%s: %d data circles, want %d", file, count(s, "r=\"3.5\""), points);
    free(s);
}

TEST(study_quick_outputs)
{
    char dir[600], cmd[1400], path[1024], names[64][32];
    int ns[64], nrows, want = 0, nfix = 0, i, j, nseries = 0;
    size_t len;
    char *out = NULL, *err = NULL, *csv, *md;
    snprintf(dir, sizeof dir, "%s/study", tst_tmpdir());
    snprintf(cmd, sizeof cmd, "%s study --quick -o '%s'", tst_raycost(), dir);
    if (tst_run(cmd, &out, NULL, &err) != 0) {
        FAILF("study --quick failed: %s", err ? err : "");
        free(out);
        free(err);
        return;
    }
    free(out);
    free(err);
    snprintf(path, sizeof path, "%s/data.csv", dir);
    csv = tst_slurp(path, &len);
    if (!csv) {
        FAILF("data.csv not written");
        return;
    }
    CHECK(strncmp(csv, columns, strlen(columns)) == 0 && csv[strlen(columns)] == '\n');
    nrows = csv_rows(t, csv, names, ns, 64);
    for (i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "scenes/%s.rad", quick_fixtures[i]);
        nfix += tst_fixture(path) != NULL;
    }
    want = (5 + nfix) * 2;
    CHECK_EQ_INT(nrows, want);
    for (i = 0; i < 5; i++)
        for (j = 0; j < 2; j++)
            if (!has_row(names, ns, nrows < 64 ? nrows : 64, models[i], quick_n[j]))
                FAILF("no CSV row for %s -n %d", models[i], quick_n[j]);
    for (i = 0; i < nrows && i < 64; i++)
        nseries += i == 0 || strcmp(names[i], names[i - 1]) != 0;
    free(csv);
    check_svg(t, dir, "fig3-traversal.svg", nrows, nseries);
    check_svg(t, dir, "fig3-tests.svg", nrows, nseries);
    check_svg(t, dir, "fig3-traversal-random.svg", nrows, nseries);
    check_svg(t, dir, "fig3-tests-random.svg", nrows, nseries);
    check_svg(t, dir, "fig3-traversal-4h.svg", nrows, nseries);
    check_svg(t, dir, "fig3-tests-4h.svg", nrows, nseries);
    check_svg(t, dir, "fig4-lights.svg", 8 * 2, 2);         /* 1..8 lights; all, shadow */
    check_svg(t, dir, "fig4-materials.svg", 3 * 2, 2);      /* quick: f = 0, .5, 1 */
    snprintf(path, sizeof path, "%s/README.md", dir);
    md = tst_slurp(path, NULL);
    CHECK(md && strstr(md, "view-point test") && strstr(md, "| office |") &&
          strstr(md, "| crate |"));
    free(md);
    snprintf(path, sizeof path, "%s/prediction.md", dir);
    md = tst_slurp(path, NULL);
    CHECK(md != NULL);
    if (md) {
        for (i = 0; i < 5; i++) {
            char row[64];
            snprintf(row, sizeof row, "\n| %s | ", models[i]);
            if (count(md, row) != 2)
                FAILF("prediction.md: %d rows for %s, want 2", count(md, row), models[i]);
        }
    }
    free(md);
}
