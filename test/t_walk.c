/*
** t_walk.c — the octree walk and intersections against Radiance: hand-made
** trees whose counts follow from the spec by hand, and every reference
** ray file in fixtures/rays (cells, fullcells, tests exact; dist 1e-4).
*/
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "test/tst.h"
#include "trace/trace.h"

/* ---- pure math ---------------------------------------------------------- */

TEST(trace_quadratic)
{
    double r[2];
    CHECK_EQ_INT(trc_quadratic(r, 1, -3, 2), 2);     /* (t-1)(t-2) */
    CHECK(r[0] == 1.0 && r[1] == 2.0);
    CHECK_EQ_INT(trc_quadratic(r, -1, 3, -2), 2);    /* same, a < 0: still ascending */
    CHECK(r[0] == 1.0 && r[1] == 2.0);
    CHECK_EQ_INT(trc_quadratic(r, 0, 2, -4), 1);     /* linear: -c/b, b unhalved */
    CHECK(r[0] == 2.0);
    CHECK_EQ_INT(trc_quadratic(r, 0, 1e-7, 1), 0);
    CHECK_EQ_INT(trc_quadratic(r, 1, 0, 1), 0);      /* t^2 + 1 */
    CHECK_EQ_INT(trc_quadratic(r, 1, -2, 1), 1);     /* double root */
    CHECK(r[0] == 1.0);
}

TEST(trace_ray_init_normalizes)
{
    TrcRay r;
    double o[3] = {1, 2, 3}, d[3] = {0, 3, 4};
    CHECK(trc_ray_init(&r, o, d) == 5.0);
    CHECK(fabs(r.dir[1] - 0.6) < 1e-15 && fabs(r.dir[2] - 0.8) < 1e-15);
    CHECK(r.rot == RC_FHUGE && r.ro.oct == NULL && r.robj == -1 && r.rod == 1.0);
    double z[3] = {0, 0, 0};
    CHECK(trc_ray_init(&r, o, z) == 0.0);
}

/* ---- the walk on hand-made trees ---------------------------------------- */

/* A set test that "hits" object ids at fixed distances along the ray. */
typedef struct Fake {
    double dist[4];             /* per object id, 0 = never hit */
    int    tried[8], ntried;
} Fake;

static void fake_setfn(void *ctx, TrcRay *r, const int32_t *ids, int n, TrcCount *c)
{
    Fake *f = ctx;
    (void)c;
    for (int i = n - 1; i >= 0; i--) {
        if (f->ntried < 8)
            f->tried[f->ntried++] = ids[i];
        double t = f->dist[ids[i]];
        if (t > 0 && t < r->rot) {
            r->rot = t;
            for (int k = 0; k < 3; k++)
                r->rop[k] = r->org[k] + r->dir[k] * t;
            r->robj = ids[i];
        }
    }
}

/* Root cube [0,2)^3 split once; children 0 and 1 (x low / x high at y, z
** low) get the given sets, the rest are empty. */
static void make_tree(OctNode node[9], int32_t *set, const int32_t *s0, int n0,
                      const int32_t *s1, int n1)
{
    int k = 0;
    node[0] = OCT_MAKE(OCT_TREE, 1);
    for (int i = 1; i < 9; i++)
        node[i] = OCT_MAKE(OCT_EMPTY, 0);
    if (n0) {
        node[1] = OCT_MAKE(OCT_FULL, k);
        set[k++] = n0;
        for (int i = 0; i < n0; i++) set[k++] = s0[i];
    }
    if (n1) {
        node[2] = OCT_MAKE(OCT_FULL, k);
        set[k++] = n1;
        for (int i = 0; i < n1; i++) set[k++] = s1[i];
    }
}

static int walk(const OctNode *node, const int32_t *set, Fake *f, TrcCount *c,
                double rot[1])
{
    TrcTree t = { node, set, {0, 0, 0}, 2.0 };
    TrcRay r;
    double o[3] = {-1, 0.5, 0.5}, d[3] = {1, 0, 0};
    trc_ray_init(&r, o, d);
    int hit = trc_localhit(&t, &r, fake_setfn, f, c);
    *rot = r.rot;
    return hit;
}

TEST(trace_walk_counts_and_checked_set)
{
    OctNode node[9];
    int32_t set[16], a[2] = {0, 2}, b[2] = {1, 2};
    TrcCount c = { 0 };
    Fake f;
    double rot;
    memset(&f, 0, sizeof f);
    make_tree(node, set, a, 2, b, 2);
    /* Through child 0 (full {0,2}) and child 1 (full {1,2}); object 2 was
    ** checked already: 2 cells, 2 full, 2 + 1 tests, highest id first. */
    CHECK(!walk(node, set, &f, &c, &rot));
    CHECK_EQ_INT(c.cells, 2);
    CHECK_EQ_INT(c.fullcells, 2);
    CHECK_EQ_INT(c.tests, 3);
    CHECK_EQ_INT(f.ntried, 3);
    CHECK(f.tried[0] == 2 && f.tried[1] == 0 && f.tried[2] == 1);
}

TEST(trace_walk_confirms_in_own_cell)
{
    OctNode node[9];
    int32_t set[16], a[1] = {0};
    TrcCount c = { 0 };
    Fake f;
    double rot;
    /* Object 0 is in children 0 and 1.  Hit point in child 0 (x = 0.5):
    ** confirmed at once, one cell. */
    memset(&f, 0, sizeof f);
    f.dist[0] = 1.5;
    make_tree(node, set, a, 1, a, 1);
    CHECK(walk(node, set, &f, &c, &rot));
    CHECK(rot == 1.5);
    CHECK(c.cells == 1 && c.fullcells == 1 && c.tests == 1);
    /* Hit point in child 1 (x = 1.5): confirmed there although child 1
    ** tests nothing (object 0 already checked). */
    memset(&f, 0, sizeof f);
    memset(&c, 0, sizeof c);
    f.dist[0] = 2.5;
    CHECK(walk(node, set, &f, &c, &rot));
    CHECK(c.cells == 2 && c.fullcells == 2 && c.tests == 1);
    /* Hit beyond the cube: never confirmed, still returned at the exit. */
    memset(&f, 0, sizeof f);
    memset(&c, 0, sizeof c);
    f.dist[0] = 9.0;
    CHECK(walk(node, set, &f, &c, &rot));
    CHECK(rot == 9.0);
    CHECK(c.cells == 2 && c.fullcells == 2 && c.tests == 1);
}

TEST(trace_walk_misses_cube)
{
    OctNode node[1] = { OCT_MAKE(OCT_EMPTY, 0) };
    TrcTree tr = { node, NULL, {0, 0, 0}, 1.0 };
    TrcRay r;
    TrcCount c = { 0 };
    double o[3] = {-1, 2, 0.5}, d[3] = {1, 0, 0};
    trc_ray_init(&r, o, d);
    CHECK(!trc_localhit(&tr, &r, fake_setfn, NULL, &c));
    CHECK(c.cells == 0 && c.fullcells == 0 && c.tests == 0);
    double o2[3] = {0.5, 0.5, 0.5};
    trc_ray_init(&r, o2, d);
    CHECK(!trc_localhit(&tr, &r, fake_setfn, NULL, &c));
    CHECK_EQ_INT(c.cells, 1);
}

/* ---- conformance with the reference ray files ---------------------------- */

typedef struct RefRay {
    double in[6], dist;
    long cells, full, tests;
} RefRay;

/* Parse a .ref file (header line, then 10 columns).  Returns count or -1. */
static long read_ref(const char *path, RefRay **out)
{
    size_t len;
    char *text = tst_slurp(path, &len), *p, *nl;
    long n = 0, cap = 0;
    RefRay *v = NULL;
    if (!text)
        return -1;
    p = strchr(text, '\n');
    for (p = p ? p + 1 : text + len; *p; p = nl + 1) {
        RefRay r;
        nl = strchr(p, '\n');
        if (!nl)
            nl = p + strlen(p) - 1;
        if (sscanf(p, "%lf %lf %lf %lf %lf %lf %lf %ld %ld %ld", &r.in[0], &r.in[1],
                   &r.in[2], &r.in[3], &r.in[4], &r.in[5], &r.dist, &r.cells,
                   &r.full, &r.tests) != 10)
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 4096;
            v = realloc(v, (size_t)cap * sizeof *v);
        }
        v[n++] = r;
        if (!nl[1])
            break;
    }
    free(text);
    *out = v;
    return n;
}

/* Write the six input columns exactly as the reference prints them. */
static int write_input(const char *refpath, const char *inpath)
{
    FILE *in = fopen(refpath, "r"), *out = fopen(inpath, "w");
    char line[1024];
    int first = 1;
    if (!in || !out) {
        if (in) fclose(in);
        if (out) fclose(out);
        return -1;
    }
    while (fgets(line, sizeof line, in)) {
        if (first) { first = 0; continue; }
        char *p = line;
        for (int k = 0; k < 6 && p; k++) {
            p = strchr(p, ' ');
            if (p) p++;
        }
        if (p) p[-1] = '\0';
        fprintf(out, "%s\n", line);
    }
    fclose(in);
    return fclose(out);
}

static int dist_agrees(double ref, double got)
{
    int rmiss = ref >= 1e10, gmiss = got >= 1e10;
    if (rmiss || gmiss)
        return rmiss == gmiss;
    return fabs(ref - got) <= 1e-4 * fabs(ref);
}

/* Returns 1 if the file was checked, 0 if its fixtures are absent. */
static int check_file(Tst *t, const char *name, const char *kind, int nthr)
{
    char rel[256], cmd[4 * PATH_MAX + 256], inpath[1024], octrel[256];
    char octabs[PATH_MAX], scenes[PATH_MAX];
    const char *p;
    RefRay *ref = NULL;
    char *out = NULL, *err = NULL;
    size_t outlen;

    snprintf(rel, sizeof rel, "rays/%s.%s.ref", name, kind);
    snprintf(octrel, sizeof octrel, "octrees/%s.oct", name);
    if (!(p = tst_fixture(rel))) {
        tst_note(t, "%s: not present, skipped", rel);
        return 0;
    }
    long n = read_ref(p, &ref);
    snprintf(inpath, sizeof inpath, "%s/%s.%s.in", tst_tmpdir(), name, kind);
    if (n <= 0 || write_input(p, inpath) < 0) {
        FAILF("%s: cannot read it", rel);
        free(ref);
        return 1;
    }
    if (!(p = tst_fixture(octrel)) || !realpath(p, octabs)) {
        tst_note(t, "%s: not present, skipped", octrel);
        free(ref);
        return 0;
    }
    /* instance octrees (chair.oct) are named relative to scenes/ */
    p = tst_fixture_dir("scenes");
    if (!p || !realpath(p, scenes))
        strcpy(scenes, ".");
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' rays -t %d '%s' < '%s'", scenes,
             tst_raycost(), nthr, octabs, inpath);
    int st = tst_run(cmd, &out, &outlen, &err);
    if (st != 0) {
        FAILF("%s: raycost rays exited %d: %.300s", rel, st, err ? err : "");
        goto done;
    }
    long ok_counts = 0, ok_dist = 0, i = 0, listed = 0;
    char *q = out;
    for (i = 0; i < n && q && *q; i++) {
        double d;
        long c, f, k;
        if (sscanf(q, "%lf %ld %ld %ld", &d, &c, &f, &k) != 4)
            break;
        int okc = c == ref[i].cells && f == ref[i].full && k == ref[i].tests;
        int okd = dist_agrees(ref[i].dist, d);
        ok_counts += okc;
        ok_dist += okd;
        if ((!okc || !okd) && listed++ < 10)
            tst_note(t, "  %s.%s ray %ld: ref %e %ld %ld %ld, got %e %ld %ld %ld",
                     name, kind, i + 1, ref[i].dist, ref[i].cells, ref[i].full,
                     ref[i].tests, d, c, f, k);
        q = strchr(q, '\n');
        if (q) q++;
    }
    if (i != n)
        FAILF("%s: %ld output lines for %ld rays", rel, i, n);
    double pc = 100.0 * ok_counts / n, pd = 100.0 * ok_dist / n;
    tst_note(t, "%s.%s: %ld rays, counts agree %.2f %%, dist agrees %.2f %%",
             name, kind, n, pc, pd);
    if (pc < 99.9 || pd < 99.9)
        FAILF("%s: below 99.9 %% (counts %.2f %%, dist %.2f %%)", rel, pc, pd);
done:
    free(out);
    free(err);
    free(ref);
    return 1;
}

static int have_rays(Tst *t)
{
    char cmd[PATH_MAX + 64];
    snprintf(cmd, sizeof cmd, "'%s' rays -h", tst_raycost());
    if (tst_run(cmd, NULL, NULL, NULL) != 0) {
        tst_skip(t, "raycost rays is not built yet");
        return 0;
    }
    return 1;
}

static void check_scene(Tst *t, const char *name)
{
    if (!have_rays(t))
        return;
    int n = check_file(t, name, "random", 0);       /* 0 = all cores */
    n += check_file(t, name, "view", 0);
    if (n == 0)
        tst_skip(t, "rays/%s.*.ref or octrees/%s.oct not present", name, name);
}

TEST(trace_rays_prims)   { check_scene(t, "prims"); }
TEST(trace_rays_chair)   { check_scene(t, "chair"); }
TEST(trace_rays_cmds)    { check_scene(t, "cmds"); }
TEST(trace_rays_inst)    { check_scene(t, "inst"); }
TEST(trace_rays_balls)   { check_scene(t, "balls"); }
TEST(trace_rays_office)  { check_scene(t, "office"); }
TEST(trace_rays_terrain) { check_scene(t, "terrain"); }

/* Uneven thread splits and several batches must keep the input order. */
TEST(trace_rays_thread_order)
{
    if (have_rays(t) && !check_file(t, "prims", "view", 7))
        tst_skip(t, "rays/prims.view.ref or octrees/prims.oct not present");
}

/* -on adds the object hit, '*' for a miss; a ray's line is otherwise
** unchanged.  (No reference names exist: only the form is checked.) */
TEST(trace_rays_object_names)
{
    char cmd[2 * PATH_MAX + 128], *out = NULL;
    size_t len;
    const char *oct = tst_fixture("octrees/prims.oct");
    if (!oct) {
        tst_skip(t, "octrees/prims.oct not present");
        return;
    }
    /* straight down from above the scene, and straight up out of it */
    snprintf(cmd, sizeof cmd, "printf '0 0 4.9 0 0 -1\\n0 0 4.9 0 0 1\\n' | '%s' rays -on '%s'",
             tst_raycost(), oct);
    CHECK_EQ_INT(tst_run(cmd, &out, &len, NULL), 0);
    char name[256];
    double d;
    long c, f, k;
    char *nl = out ? strchr(out, '\n') : NULL;
    CHECK(out && sscanf(out, "%lf %ld %ld %ld %255s", &d, &c, &f, &k, name) == 5);
    CHECK(nl && sscanf(nl + 1, "%lf %ld %ld %ld %255s", &d, &c, &f, &k, name) == 5
          && d == 1e10 && !strcmp(name, "*"));
    free(out);
}

TEST(trace_rays_cli_errors)
{
    char cmd[2048], *out = NULL, *err = NULL;
    size_t len;
    const char *oct = tst_fixture("octrees/prims.oct");
    snprintf(cmd, sizeof cmd, "'%s' rays -h", tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, &out, &len, &err), 0);
    CHECK(out && strstr(out, "usage"));
    free(out); free(err); out = err = NULL;
    if (!oct) {
        tst_skip(t, "octrees/prims.oct not present");
        return;
    }
    snprintf(cmd, sizeof cmd, "printf '0 0 0 1 0 0\\n1 2 x 0 0 1\\n' | '%s' rays '%s'",
             tst_raycost(), oct);
    CHECK(tst_run(cmd, &out, &len, &err) != 0);
    CHECK(err && strstr(err, "stdin:2:"));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "'%s' rays /nonexistent/x.oct < /dev/null", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) != 0);
    CHECK(err && strstr(err, "x.oct"));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "'%s' rays -t x '%s' < /dev/null", tst_raycost(), oct);
    CHECK(tst_run(cmd, &out, &len, &err) != 0);
    free(out); free(err);
}

/* Every test is of one object kind: on prims (every primitive, no mesh),
** over its 4,000 reference rays, the kinds add up to the tests and each
** primitive family is tested. */
TEST(trace_walk_tests_by_object_kind)
{
    char p[PATH_MAX], rp[PATH_MAX];         /* tst_fixture's answer is overwritten */
    const char *f1 = tst_fixture("octrees/prims.oct");
    snprintf(p, sizeof p, "%s", f1 ? f1 : "");
    const char *f2 = tst_fixture("rays/prims.random.ref");
    snprintf(rp, sizeof rp, "%s", f2 ? f2 : "");
    OctTree *oct = NULL;
    TrcScene *ts = NULL;
    RefRay *ref = NULL;
    RcErr err = { 0 };
    TrcCount c = { 0 };
    if (!f1 || !f2) {
        tst_skip(t, "octrees/prims.oct or rays/prims.random.ref not present");
        return;
    }
    long n = read_ref(rp, &ref);
    if (n <= 0 || oct_read(&oct, p, 2, NULL, &err) < 0 || !(ts = trc_scene_new(oct, &err))) {
        FAILF("prims: %s", err.msg);
    } else {
        for (long i = 0; i < n; i++) {
            TrcRay r;
            trc_ray_init(&r, ref[i].in, ref[i].in + 3);
            trc_trace(ts, &r, &c);
        }
        long sum = 0;
        for (int k = 0; k < TRC_NOTESTS; k++)
            sum += c.otests[k];
        CHECK_EQ_INT(sum, c.tests);
        CHECK(c.otests[TRC_OT_FACE] > 0 && c.otests[TRC_OT_SPHERE] > 0);
        CHECK(c.otests[TRC_OT_CONE] > 0 && c.otests[TRC_OT_RING] > 0);
        CHECK_EQ_INT(c.otests[TRC_OT_INSTANCE], 0);
    }
    trc_scene_free(ts);
    oct_free(oct);
    free(ref);
}
