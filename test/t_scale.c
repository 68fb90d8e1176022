/*
** t_scale.c — scale-out (issue 11): the cost map and the split of
** `raycost estimate --cost-map/--partition`, the per-leaf work counter
** against Radiance's reference rays, predicted against measured loads
** per part, and `raycost trace` under `mpirun -np 2` against one process.
*/
#include "test/tst.h"
#include "estimate/costmap.h"
#include "trace/scale.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- helpers -------------------------------------------------------------- */

/* Read a fixture octree with its objects, from the fixture scenes/
** directory (instances are named relative to it).  NULL = absent. */
static OctTree *load_oct(Tst *t, const char *name, char *scenes, size_t cap)
{
    char rel[256], abs[PATH_MAX], cwd[PATH_MAX];
    const char *p, *d;
    OctTree *o = NULL;
    RcErr err = { 0 };
    char buf[1024];
    snprintf(rel, sizeof rel, "octrees/%s.oct", name);
    if (!(p = tst_fixture(rel)) || !realpath(p, abs))
        return NULL;
    d = tst_fixture_dir("scenes");
    if (!d || !realpath(d, scenes) || strlen(scenes) >= cap || !getcwd(cwd, sizeof cwd))
        return NULL;
    if (chdir(scenes) == 0) {
        if (oct_read(&o, abs, 2, NULL, &err) < 0) {
            FAILF("%s: %s", rel, rc_err_text(&err, buf, sizeof buf));
            o = NULL;
        }
        if (chdir(cwd) != 0)
            FAILF("cannot go back to %s", cwd);
    }
    return o;
}

typedef struct Leaf {
    double sum4, load;
    long   n;
} Leaf;

static int leaf_fn(void *ctx, int depth, const double org[3], double size,
                   const int32_t *set, int n)
{
    Leaf *l = ctx;
    double p = pow(4.0, -depth);
    (void)org; (void)size; (void)set;
    l->n++;
    l->sum4 += p;
    l->load += p * (1.0 + n);
    return 0;
}

/* ---- the map ---------------------------------------------------------------- */

static const char *const small[] = { "prims", "chair", "cmds", "inst", "office", "balls",
                                     "terrain" };

static void check_map(Tst *t, const char *name, OctTree *o)
{
    Leaf ref = { 0, 0, 0 };
    RcErr err = { 0 };
    oct_leaves(o, leaf_fn, &ref);
    for (int depth = -1; depth <= 3; depth++) {
        EstCostMap m;
        double share = 0, load = 0;
        long next = 0;
        if (est_costmap_build(o, depth, &m, &err) < 0) {
            FAILF("%s: cost map failed", name);
            return;
        }
        CHECK_EQ_INT(m.nleaves, ref.n);
        for (long i = 0; i < m.ncell; i++) {
            const EstCell *c = &m.cell[i];
            if (c->leaf0 != next || c->leaf1 <= c->leaf0)
                FAILF("%s depth %d: row %ld covers leaves %ld..%ld after %ld", name, depth,
                      i, c->leaf0, c->leaf1, next);
            if (depth >= 0 && c->depth > depth)
                FAILF("%s: row %ld at depth %d below the cut %d", name, i, c->depth, depth);
            next = c->leaf1;
            share += c->load / m.load;
            load += c->load;
        }
        CHECK_EQ_INT(next, ref.n);
        CHECK_NEAR(share, 1.0, 1e-9);
        CHECK_NEAR(load, ref.load, 1e-9 * ref.load);
        CHECK_NEAR(m.enter, ref.sum4, 1e-9 * ref.sum4);
        if (depth == 0)
            CHECK_EQ_INT(m.ncell, 1);
        if (depth < 0)
            CHECK_EQ_INT(m.ncell, ref.n);
        est_costmap_free(&m);
    }
}

/* The blocked map: rows keep their leaves, shares sum to 1, no negative
** load, no leaf gets more than a ray's worth of visits, and the same map
** twice (a fixed sample). */
static void check_blocked(Tst *t, const char *name, OctTree *o)
{
    RcErr err = { 0 };
    for (int depth = -1; depth <= 2; depth += 3) {
        EstCostMap a, b;
        double share = 0;
        int bad = 0;
        if (est_costmap_build(o, depth, &a, &err) < 0 || est_costmap_blocked(o, &a, 512, &err) < 0
            || est_costmap_build(o, depth, &b, &err) < 0 || est_costmap_blocked(o, &b, 512, &err) < 0) {
            FAILF("%s: blocked map failed", name);
            return;
        }
        CHECK(a.blocked == 512);
        for (long i = 0; i < a.ncell; i++) {
            share += a.cell[i].load / a.load;
            bad += a.cell[i].load < 0 || a.cell[i].enter > (a.cell[i].leaf1 - a.cell[i].leaf0)
                   || a.cell[i].load != b.cell[i].load;
        }
        CHECK_EQ_INT(bad, 0);
        CHECK_NEAR(share, 1.0, 1e-9);
        est_costmap_free(&a);
        est_costmap_free(&b);
    }
}

TEST(scale_costmap_shares)
{
    int done = 0;
    for (size_t k = 0; k < sizeof small / sizeof small[0]; k++) {
        char scenes[PATH_MAX];
        OctTree *o = load_oct(t, small[k], scenes, sizeof scenes);
        if (!o)
            continue;
        check_map(t, small[k], o);
        check_blocked(t, small[k], o);
        oct_free(o);
        done++;
    }
    if (!done)
        tst_skip(t, "octrees/prims.oct (and the other fixture octrees) not present");
}

/* Parts contiguous, non-empty, covering every row; each part off the mean
** by less than the largest row (the cuts fall on row boundaries). */
static void check_split(Tst *t, const char *name, const EstCostMap *m, int np)
{
    EstPart *p = calloc((size_t)np, sizeof *p);
    RcErr err = { 0 };
    double maxrow = 0, sum = 0;
    if (est_partition(m, np, p, &err) < 0) {
        FAILF("%s: partition %d failed", name, np);
        free(p);
        return;
    }
    for (long i = 0; i < m->ncell; i++)
        if (m->cell[i].load > maxrow)
            maxrow = m->cell[i].load;
    for (int k = 0; k < np; k++) {
        CHECK(p[k].row1 > p[k].row0);
        CHECK_EQ_INT(p[k].row0, k ? p[k - 1].row1 : 0);
        sum += p[k].load;
        if (fabs(p[k].load - m->load / np) > maxrow * (1 + 1e-9))
            FAILF("%s P=%d: part %d load %g, mean %g, largest row %g", name, np, k,
                  p[k].load, m->load / np, maxrow);
    }
    CHECK_EQ_INT(p[np - 1].row1, m->ncell);
    CHECK_NEAR(sum, m->load, 1e-9 * m->load);
    free(p);
}

TEST(scale_partition_balanced)
{
    int done = 0;
    RcErr err = { 0 };
    for (size_t k = 0; k < sizeof small / sizeof small[0]; k++) {
        char scenes[PATH_MAX];
        EstCostMap m;
        OctTree *o = load_oct(t, small[k], scenes, sizeof scenes);
        if (!o)
            continue;
        if (est_costmap_build(o, -1, &m, &err) == 0) {
            for (int np = 1; np <= 16 && np <= m.ncell; np *= 2)
                check_split(t, small[k], &m, np);
            EstPart p[2];       /* more parts than rows: refused before any is written */
            if (m.ncell < EST_CM_MAXPARTS)
                CHECK(est_partition(&m, (int)m.ncell + 1, p, &err) < 0);
            est_costmap_free(&m);
        }
        oct_free(o);
        done++;
    }
    if (!done)
        tst_skip(t, "octrees/prims.oct (and the other fixture octrees) not present");
}

/* ---- CSV and JSON, as written by the CLI ---------------------------------------- */

/* A small JSON checker: value := object | array | string | number | literal. */
static const char *js_value(const char *s, int depth);
static const char *js_ws(const char *s)
{
    while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r')
        s++;
    return s;
}
static const char *js_string(const char *s)
{
    if (*s++ != '"')
        return NULL;
    for (; *s && *s != '"'; s++)
        if ((unsigned char)*s < 0x20 || (*s == '\\' && !*++s))
            return NULL;
    return *s == '"' ? s + 1 : NULL;
}
static const char *js_seq(const char *s, int depth, char close, int keyed)
{
    s = js_ws(s + 1);
    if (*s == close)
        return s + 1;
    for (;;) {
        if (keyed) {
            if (!(s = js_string(js_ws(s))) || *(s = js_ws(s)) != ':')
                return NULL;
            s++;
        }
        if (!(s = js_value(s, depth + 1)))
            return NULL;
        s = js_ws(s);
        if (*s == close)
            return s + 1;
        if (*s++ != ',')
            return NULL;
    }
}
static const char *js_value(const char *s, int depth)
{
    char *end;
    s = js_ws(s);
    if (depth > 64)
        return NULL;
    if (*s == '{')
        return js_seq(s, depth, '}', 1);
    if (*s == '[')
        return js_seq(s, depth, ']', 0);
    if (*s == '"')
        return js_string(s);
    if (!strncmp(s, "true", 4) || !strncmp(s, "null", 4))
        return s + 4;
    if (!strncmp(s, "false", 5))
        return s + 5;
    strtod(s, &end);
    return end > s && (isdigit((unsigned char)s[0]) || s[0] == '-') ? end : NULL;
}
static int json_ok(const char *s)
{
    const char *e = js_value(s, 0);
    return e && !*js_ws(e);
}

static int count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, what)); p += strlen(what))
        n++;
    return n;
}

TEST(scale_costmap_cli)
{
    char cmd[4 * PATH_MAX], csv[PATH_MAX], js[PATH_MAX];
    char *out = NULL, *txt;
    const char *oct = tst_fixture("octrees/prims.oct");
    size_t len;
    if (!oct) {
        tst_skip(t, "octrees/prims.oct not present");
        return;
    }
    snprintf(csv, sizeof csv, "%s/prims.map.csv", tst_tmpdir());
    snprintf(js, sizeof js, "%s/prims.map.json", tst_tmpdir());
    snprintf(cmd, sizeof cmd, "'%s' estimate --cost-map '%s' --partition 3 '%s'",
             tst_raycost(), csv, oct);
    if (tst_run(cmd, &out, &len, NULL) != 0) {
        FAILF("%s failed", cmd);
        free(out);
        return;
    }
    CHECK(strstr(out, "partition into 3 parts") != NULL);
    free(out);
    if ((txt = tst_slurp(csv, &len))) {
        /* header, then rows of 18 numeric-or-path fields; shares sum to 1 */
        double share = 0;
        int rows = 0, bad = 0;
        char *line = strtok(txt, "\n");
        CHECK(line && !strncmp(line, "cell,leaf0,leaf1,depth,path,", 28));
        CHECK(line && count(line, ",") == 17);
        while ((line = strtok(NULL, "\n"))) {
            double v[18];
            char path[80];
            if (count(line, ",") != 17 || sscanf(line, "%lf,%lf,%lf,%lf,%79[^,],%lf,%lf,%lf,"
                       "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3],
                       path, &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12], &v[13],
                       &v[14], &v[15], &v[16], &v[17]) != 18 || path[0] != 'r'
                || v[17] < 0 || v[17] > 2)
                bad++;
            share += v[14];
            rows++;
        }
        CHECK_EQ_INT(bad, 0);
        CHECK(rows > 0);
        CHECK_NEAR(share, 1.0, 1e-6);
        free(txt);
    } else
        FAILF("no %s", csv);
    snprintf(cmd, sizeof cmd, "'%s' estimate --cost-map '%s' --cost-depth 1 --partition 2 "
             "--json '%s'", tst_raycost(), js, oct);
    if (tst_run(cmd, &out, &len, NULL) != 0) {
        FAILF("%s failed", cmd);
        free(out);
        return;
    }
    /* stdout: two JSON lines, the partition and the estimate */
    char *nl = strchr(out, '\n');
    if (nl) {
        *nl = '\0';
        CHECK(json_ok(out));
        CHECK(json_ok(nl + 1));
        CHECK(strstr(out, "\"partition\"") != NULL);
    } else
        FAILF("one line of JSON only");
    free(out);
    if ((txt = tst_slurp(js, &len))) {
        CHECK(json_ok(txt));
        CHECK(count(txt, "\"share\":") == count(txt, "\"cell\":") + 2);
        CHECK(count(txt, "\"depth\": 1,") >= 1 && count(txt, "\"depth\": 2,") == 0);
        free(txt);
    } else
        FAILF("no %s", js);
    /* errors: clear messages, non-zero */
    snprintf(cmd, sizeof cmd, "'%s' estimate --partition 0 '%s'", tst_raycost(), oct);
    CHECK(tst_run(cmd, NULL, NULL, NULL) != 0);
    snprintf(cmd, sizeof cmd, "'%s' estimate --cost-depth 0 --partition 2 '%s'",
             tst_raycost(), oct);
    CHECK(tst_run(cmd, NULL, NULL, NULL) != 0);
}

/* ---- per-leaf work against the reference rays ------------------------------------- */

typedef struct Ray {
    double in[6], dist;
    long cells, full, tests;
} Ray;

static long read_rays(const char *path, Ray **out)
{
    size_t len;
    char *text = tst_slurp(path, &len), *line;
    long n = 0, cap = 0;
    Ray *v = NULL;
    if (!text)
        return -1;
    for (line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        Ray r;
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %ld %ld %ld", &r.in[0], &r.in[1],
                   &r.in[2], &r.in[3], &r.in[4], &r.in[5], &r.dist, &r.cells, &r.full,
                   &r.tests) != 10)
            continue;
        if (n == cap && !(v = realloc(v, (size_t)(cap = cap ? 2 * cap : 4096) * sizeof *v)))
            break;
        v[n++] = r;
    }
    free(text);
    *out = v;
    return v ? n : -1;
}

/* Per-part shares: predicted by the cost map, measured by the rays. */
typedef struct Cmp {
    double worst;           /* largest |measured/predicted - 1| over parts */
    int    nparts;
} Cmp;

static void compare_parts(Tst *t, const char *what, const EstCostMap *m,
                          const TrcLeafTally *ty, int np, Cmp *c)
{
    EstPart p[16];
    RcErr err = { 0 };
    double total = 0, worst = 0;
    char line[512];
    int off;
    c->nparts = 0;
    if (np > m->ncell || est_partition(m, np, p, &err) < 0)
        return;
    for (long i = 0; i < m->nleaves; i++)
        total += (double)(ty->cells[i] + ty->tests[i]);
    off = snprintf(line, sizeof line, "%s P=%d predicted/measured %%:", what, np);
    for (int k = 0; k < np; k++) {
        double meas = 0;
        for (long i = p[k].leaf0; i < p[k].leaf1; i++)
            meas += (double)(ty->cells[i] + ty->tests[i]);
        meas /= total;
        double e = fabs(meas / p[k].share - 1);
        if (e > worst)
            worst = e;
        if (off < (int)sizeof line - 40)
            off += snprintf(line + off, sizeof line - (size_t)off, " %.1f/%.1f",
                            100 * p[k].share, 100 * meas);
    }
    snprintf(line + off, sizeof line - (size_t)off, "  worst %.1f %%", 100 * worst);
    tst_note(t, "%s", line);
    c->worst = worst;
    c->nparts = np;
}

/* Trace the reference rays of one scene through the leaf counter: each
** ray's counts must be Radiance's, and every cell and test must land in
** a leaf.  Then the split's predicted loads against the measured ones.
** Returns 1 if the scene was there. */
static int measure_scene(Tst *t, const char *name, const char *kind, double worst[4])
{
    char rel[256], scenes[PATH_MAX], buf[1024];
    const char *p;
    Ray *ray = NULL;
    long n, agree = 0;
    OctTree *o;
    TrcScene *s = NULL;
    TrcLeafWork *lw = NULL;
    TrcLeafTally ty = { 0 };
    EstCostMap m;
    RcErr err = { 0 };
    TrcCount sum = { 0 };
    snprintf(rel, sizeof rel, "rays/%s.%s.ref", name, kind);
    if (!(p = tst_fixture(rel)) || (n = read_rays(p, &ray)) <= 0)
        return 0;
    if (!(o = load_oct(t, name, scenes, sizeof scenes))) {
        free(ray);
        return 0;
    }
    if (!(s = trc_scene_new(o, &err)) || !(lw = trc_leafwork_new(s, &err))
        || trc_leaftally_init(&ty, lw, &err) < 0) {
        FAILF("%s: %s", name, rc_err_text(&err, buf, sizeof buf));
        goto done;
    }
    for (long i = 0; i < n; i++) {
        TrcRay r, r2;
        TrcCount c = { 0 }, c2 = { 0 };
        trc_ray_init(&r, ray[i].in, ray[i].in + 3);
        r2 = r;
        int hit = trc_leafwork_trace(lw, &r, &c, &ty);
        int hit2 = trc_trace(s, &r2, &c2);
        agree += c.cells == ray[i].cells && c.fullcells == ray[i].full
                 && c.tests == ray[i].tests;
        if (hit != hit2 || c.cells != c2.cells || c.fullcells != c2.fullcells
            || c.tests != c2.tests || r.rot != r2.rot || r.robj != r2.robj)
            FAILF("%s ray %ld: leaf counter %d %ld %ld %ld, walk %d %ld %ld %ld", rel, i + 1,
                  hit, c.cells, c.fullcells, c.tests, hit2, c2.cells, c2.fullcells, c2.tests);
        sum.cells += c.cells;
        sum.tests += c.tests;
    }
    int64_t in_leaves = 0;
    for (long i = 0; i < trc_leafwork_nleaves(lw); i++)
        in_leaves += ty.cells[i] + ty.tests[i];
    CHECK_EQ_INT(ty.lost, 0);
    CHECK_EQ_INT(in_leaves, sum.cells + sum.tests);
    if (agree < n * 0.999)
        FAILF("%s: counts agree with Radiance on %ld of %ld rays", rel, agree, n);
    for (int model = 0; model < 2; model++) {
        Cmp c;
        if (est_costmap_build(o, -1, &m, &err) < 0
            || (model == 1 && est_costmap_blocked(o, &m, 4096, &err) < 0)) {
            FAILF("%s: cost map: %s", name, rc_err_text(&err, buf, sizeof buf));
            break;
        }
        CHECK_EQ_INT(m.nleaves, trc_leafwork_nleaves(lw));
        for (int np = 2; np <= 4; np *= 2) {
            char what[128];
            snprintf(what, sizeof what, "%s.%s %s", name, kind, model ? "blocked" : "area");
            compare_parts(t, what, &m, &ty, np, &c);
            double *w = worst + 2 * model + (np == 4);
            if (c.nparts && c.worst > *w)
                *w = c.worst;
        }
        est_costmap_free(&m);
    }
done:
    trc_leaftally_free(&ty);
    trc_leafwork_free(lw);
    trc_scene_free(s);
    oct_free(o);
    free(ray);
    return 1;
}

/* The bar, 25 %, is checked where the model's assumption holds:
** the random rays (origins and directions uniform, the rays the blocked
** map samples — its own sample, not these), split in 2 and 4 parts, with
** the blocked model.  The plain 4^-h map and the view's rays are measured
** and reported (docs/scale-out.md), not held to it: a view sends its rays
** into a corner of the scene that no view-independent map can know. */
static void measure(Tst *t, const char *name)
{
    double r[4] = { 0, 0, 0, 0 }, v[4] = { 0, 0, 0, 0 };     /* area P2 P4, blocked P2 P4 */
    int n = measure_scene(t, name, "random", r);
    n += measure_scene(t, name, "view", v);
    if (!n) {
        tst_skip(t, "rays/%s.*.ref or octrees/%s.oct not present", name, name);
        return;
    }
    if (r[2] > 0.25 || r[3] > 0.25)
        FAILF("%s: random rays, blocked map: a part's measured load is %.1f %% off its "
              "predicted load (> 25 %%)", name, 100 * (r[2] > r[3] ? r[2] : r[3]));
    tst_note(t, "%s: worst part off, random P=2/P=4: area %.1f/%.1f %%, blocked %.1f/%.1f %%; "
             "view: area %.1f/%.1f %%, blocked %.1f/%.1f %%", name, 100 * r[0], 100 * r[1],
             100 * r[2], 100 * r[3], 100 * v[0], 100 * v[1], 100 * v[2], 100 * v[3]);
}

TEST(scale_leafwork_prims)   { measure(t, "prims"); }
TEST(scale_leafwork_chair)   { measure(t, "chair"); }
TEST(scale_leafwork_cmds)    { measure(t, "cmds"); }
TEST(scale_leafwork_inst)    { measure(t, "inst"); }
TEST(scale_leafwork_office)  { measure(t, "office"); }
TEST(scale_leafwork_balls)   { measure(t, "balls"); }
TEST(scale_leafwork_terrain) { measure(t, "terrain"); }

/* ---- raycost trace under mpirun ---------------------------------------------------- */

/* The MPI build: $RAYCOST_MPI, else build-mpi/raycost.  NULL if absent. */
static const char *mpi_binary(void)
{
    static char path[PATH_MAX];
    const char *e = getenv("RAYCOST_MPI");
    if (!e || !*e)
        e = "build-mpi/raycost";
    if (access(e, X_OK) != 0 || !realpath(e, path))
        return NULL;
    return path;
}

/* The counts of a --json trace report: from "rays" to "seconds", and
** "by_kind" to the end (times and thread counts left out). */
static int same_counts(const char *a, const char *b)
{
    const char *ka[2] = { "\"rays\":", "\"by_kind\":" }, *ke[2] = { "\"seconds\":", NULL };
    for (int k = 0; k < 2; k++) {
        const char *pa = strstr(a, ka[k]), *pb = strstr(b, ka[k]);
        if (!pa || !pb)
            return 0;
        size_t la = ke[k] ? (size_t)(strstr(pa, ke[k]) - pa) : strlen(pa);
        size_t lb = ke[k] ? (size_t)(strstr(pb, ke[k]) - pb) : strlen(pb);
        if (la != lb || memcmp(pa, pb, la))
            return 0;
    }
    return 1;
}

/* Pixels of a Radiance picture: everything after the header's blank line. */
static char *pixels(const char *path, size_t *len)
{
    size_t n;
    char *s = tst_slurp(path, &n), *p;
    if (!s || !(p = strstr(s, "\n\n"))) {
        free(s);
        return NULL;
    }
    p += 2;
    *len = n - (size_t)(p - s);
    memmove(s, p, *len);
    return s;
}

static void mpi_case(Tst *t, const char *mpi, const char *oct, const char *view, int np,
                     const char *tag)
{
    char cmd[6 * PATH_MAX], one[PATH_MAX], many[PATH_MAX];
    char *o1 = NULL, *o2 = NULL, *e2 = NULL, *p1, *p2;
    size_t l1 = 0, l2 = 0;
    const char *opts = "--mini -x 40 -y 40 -ab 1 -ad 8 -s 7 -q --json";
    snprintf(one, sizeof one, "%s/%s.one.hdr", tst_tmpdir(), tag);
    snprintf(many, sizeof many, "%s/%s.np%d.hdr", tst_tmpdir(), tag, np);
    snprintf(cmd, sizeof cmd, "'%s' trace %s %s -t 2 -o '%s' '%s'", tst_raycost(), view, opts,
             one, oct);
    if (tst_run(cmd, &o1, NULL, NULL) != 0) {
        FAILF("%s failed", cmd);
        goto done;
    }
    snprintf(cmd, sizeof cmd, "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
             "mpirun --oversubscribe -np %d '%s' trace %s %s -o '%s' '%s'", np, mpi, view,
             opts, many, oct);
    if (tst_run(cmd, &o2, NULL, &e2) != 0) {
        FAILF("%s failed: %.400s", cmd, e2 ? e2 : "");
        goto done;
    }
    if (!same_counts(o1, o2))
        FAILF("%s: counts differ under mpirun -np %d:\n%s\n%s", tag, np, o1, o2);
    CHECK(strstr(o2, "\"threads\": ") != NULL);
    p1 = pixels(one, &l1);
    p2 = pixels(many, &l2);
    if (!p1 || !p2 || l1 != l2 || memcmp(p1, p2, l1))
        FAILF("%s: image differs under mpirun -np %d (%zu vs %zu bytes)", tag, np, l1, l2);
    free(p1);
    free(p2);
done:
    free(o1);
    free(o2);
    free(e2);
}

TEST(scale_mpi_same_output)
{
    const char *mpi = mpi_binary(), *p;
    char prims[PATH_MAX], chair[PATH_MAX];
    if (tst_run("command -v mpirun", NULL, NULL, NULL) != 0) {
        tst_skip(t, "mpirun not installed");
        return;
    }
    if (!mpi) {
        tst_skip(t, "no MPI build (make MPI=1 BUILD=build-mpi build-mpi/raycost, "
                 "or set RAYCOST_MPI)");
        return;
    }
    if (!(p = tst_fixture("octrees/prims.oct")) || !realpath(p, prims)
        || !(p = tst_fixture("octrees/chair.oct")) || !realpath(p, chair)) {
        tst_skip(t, "octrees/prims.oct or octrees/chair.oct not present");
        return;
    }
    mpi_case(t, mpi, prims, "-vp 8 -7 4 -vd -1 1 -0.45 -vu 0 0 1 -vh 50 -vv 40", 2, "prims");
    mpi_case(t, mpi, chair, "-vp 1.5 -1.2 1.2 -vd -1 0.8 -0.5 -vu 0 0 1 -vh 45 -vv 40", 2,
             "chair");
    mpi_case(t, mpi, prims, "-vp 8 -7 4 -vd -1 1 -0.45 -vu 0 0 1 -vh 50 -vv 40", 3, "prims3");
}
