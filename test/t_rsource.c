/*
** t_rsource.c — Radiance's light sources (trace/rsource.h) against the
** real rpict and rtrace: start-up walks of the shadow caches and the
** virtual-source pretest (spec rpict.md §4.3, §4.4, §10.1, measured with
** the counting build), partition counts per source shape (test/ref/
** rsource.tsv, made by test/ref/rsource.sh with the counting rtrace), and
** the value of a lamp along a sample against its analytic value.
*/
#include "test/tst.h"
#include "trace/rsource.h"
#include "rad/rad.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Fix {
    OctTree  *oct;
    TrcScene *ts;
} Fix;

static void fix_free(Fix *f)
{
    trc_scene_free(f->ts);
    oct_free(f->oct);
    memset(f, 0, sizeof *f);
}

static int fix_load(Tst *t, Fix *f, const char *name)
{
    char rel[256];
    RcErr err = { 0 };
    memset(f, 0, sizeof *f);
    snprintf(rel, sizeof rel, "octrees/%s.oct", name);
    const char *p = tst_fixture(rel);
    if (!p) {
        tst_skip(t, "%s not present", rel);
        return -1;
    }
    if (oct_read(&f->oct, p, 2, NULL, &err) < 0 || !(f->ts = trc_scene_new(f->oct, &err))) {
        FAILF("%s: %s", rel, err.msg);
        fix_free(f);
        return -1;
    }
    return 0;
}

static int fix_text(Tst *t, Fix *f, const char *name, const char *text)
{
    RcErr err = { 0 };
    OctParams op;
    memset(f, 0, sizeof *f);
    oct_params_default(&op);
    RadScene *sc = rad_scene_new(NULL);
    if (!sc || rad_read_text(sc, name, ".", text, strlen(text), &err) < 0 ||
        oct_build(&f->oct, sc, &op, &err) < 0 || !(f->ts = trc_scene_new(f->oct, &err))) {
        FAILF("%s: %s", name, err.msg);
        fix_free(f);
        return -1;
    }
    return 0;
}

/* rpict's defaults for what the source list reads. */
static void opts(TrcROpts *o, double ds, int dr, int dp)
{
    memset(o, 0, sizeof *o);
    o->renderer = TRC_RPICT;
    o->ds = ds;
    o->dc = 0.5;
    o->dt = 0.05;
    o->dr = dr;
    o->dp = dp;
    o->lw = 1e-4;
    o->lr = 7;
}

/* The pretest's shadow ray, simply: one walk, continued through
** transparent surfaces; visible if it escapes or meets the object it is
** aimed at (the relay, for an image), with the source's full value. */
typedef struct Shadow {
    const TrcScene *ts;
    TrcRSources *L;
    long calls, walks;
} Shadow;

static int shadow_fn(void *ctx, int src, const double org[3], const double dir[3],
                     double col[3])
{
    Shadow *sh = ctx;
    const TrcRSource *s = trc_rsrc_get(sh->L, src);
    int32_t target = (s->flags & TRC_RSF_VIRTUAL) ? s->relay : s->obj;
    TrcRSample smp = { src, { dir[0], dir[1], dir[2] }, 0, 0, 1 };
    TrcRay r;
    double o[3] = { org[0], org[1], org[2] };
    sh->calls++;
    for (int k = 0; k < 100; k++) {
        TrcCount c = { 0 };
        trc_ray_init(&r, o, dir);
        sh->walks++;
        if (!trc_trace(sh->ts, &r, &c) || (r.ro.oct == trc_scene_root(sh->ts) &&
                                           r.ro.idx == target))
            return trc_rsrc_value(sh->L, &smp, org, col);
        const RadScene *sc = trc_oct_scene(r.ro.oct);
        int32_t m = rad_material(sc, r.ro.idx);
        if (m != RAD_VOID && !rad_is_transparent(sc, m))
            return 0;
        for (int i = 0; i < 3; i++)
            o[i] = r.rop[i] + 1e-5 * r.dir[i];
    }
    return 0;
}

/* Start-up of a fixture: seed walks and pretest shadow rays. */
static int startup(Tst *t, const char *name, int dr, int dp, long *walks, long *pretest,
                   int *nsrc)
{
    Fix f;
    TrcROpts o;
    TrcCounts c;
    RcErr err = { 0 };
    if (fix_load(t, &f, name) < 0)
        return -1;
    opts(&o, 0.25, dr, dp);
    memset(&c, 0, sizeof c);
    Shadow sh = { f.ts, NULL, 0, 0 };
    int rc = -1;
    if (!(sh.L = trc_rsrc_make(f.ts, &o, &err)) ||
        trc_rsrc_start(sh.L, &o, &c, shadow_fn, &sh, &err) < 0) {
        FAILF("%s: %s", name, err.msg);
    } else {
        *walks = (long)c.k[TRC_K_PRIMARY].rays;
        *pretest = sh.calls;
        *nsrc = trc_rsrc_count(sh.L);
        CHECK(c.k[TRC_K_PRIMARY].cells >= c.k[TRC_K_PRIMARY].rays);
        rc = 0;
    }
    trc_rsrc_free(sh.L);
    fix_free(&f);
    return rc;
}

/* §10.1 measured: office 48 lamps -> 59 232 walks, balls 3 spheres ->
** 7 200, terrain one sphere -> 2 400 (no relays: no pretest). */
TEST(rsource_startup_fixtures)
{
    static const struct { const char *name; long walks; } want[] = {
        { "office", 59232 }, { "balls", 7200 }, { "terrain", 2400 },
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        long w = 0, p = 0;
        int n = 0;
        if (startup(t, want[i].name, 1, 512, &w, &p, &n) < 0)
            return;
        if (w != want[i].walks)
            FAILF("%s: %ld start-up walks, counting rpict %ld", want[i].name, w, want[i].walks);
        CHECK_EQ_INT(p, 0);
    }
}

/* prims: ring + illum + sun seeded = 4 000 seeds, 5 231 walks; the mirror's
** pretest 89 + 25 = 114 at -dp 512, and the -dp series of §4.4. */
TEST(rsource_startup_prims)
{
    static const struct { int dr, dp; long pre; } want[] = {
        { 1, 512, 114 }, { 1, 16, 32 }, { 1, 128, 38 }, { 1, 256, 61 },
        { 1, 1024, 229 }, { 1, 4096, 916 }, { 0, 512, 0 }, { 2, 512, 114 },
        { 3, 512, 114 },
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        long w = 0, p = 0;
        int n = 0;
        if (startup(t, "prims", want[i].dr, want[i].dp, &w, &p, &n) < 0)
            return;
        tst_note(t, "prims dr %d dp %d: walks %ld pretest %ld sources %d", want[i].dr, want[i].dp, w, p, n);
        if (w != 5231)
            FAILF("prims: %ld start-up walks, counting rpict 5231", w);
        if (p != want[i].pre)
            FAILF("prims -dr %d -dp %d: %ld pretest rays, counting rpict %ld",
                  want[i].dr, want[i].dp, p, want[i].pre);
    }
}

/* ---- partitions against the counting rtrace (test/ref/rsource.tsv) ------ */

/* Samples of source 0 from floor point (x, y, 0) that reach it: the
** shadow rays rtrace -dt 0 sends when nothing is in the way. */
static int reaching(const TrcRSources *L, double x, double y, int *nsamp)
{
    TrcRSample smp[64];
    double p[3] = { x, y, 0.0 }, col[3];
    int n = trc_rsrc_samples(L, 0, p, 1.0, NULL, smp, 64), k = 0;
    for (int i = 0; i < n; i++)
        k += smp[i].dir[2] > 0.0 && trc_rsrc_value(L, &smp[i], p, col);
    *nsamp = n;
    return k;
}

static char *read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *buf = NULL;
    long len = -1;
    if (fseek(fp, 0, SEEK_END) == 0 && (len = ftell(fp)) >= 0 && fseek(fp, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)len + 1)) && fread(buf, 1, (size_t)len, fp) == (size_t)len)
        buf[len] = 0;
    else
        free(buf), buf = NULL;
    fclose(fp);
    return buf;
}

typedef struct Lamp {
    char   shape[16];
    Fix    f;
    TrcRSources *L[5];
    double ds[5];
    int    nds;
} Lamp;

static TrcRSources *lamp_list(Tst *t, Lamp *lp, const char *shape, double ds)
{
    if (strcmp(lp->shape, shape)) {
        for (int i = 0; i < lp->nds; i++)
            trc_rsrc_free(lp->L[i]);
        fix_free(&lp->f);
        memset(lp, 0, sizeof *lp);
        char path[256];
        snprintf(path, sizeof path, "test/ref/rsource/%s.rad", shape);
        char *text = read_text(path);
        if (!text) {
            FAILF("%s: cannot read", path);
            return NULL;
        }
        int rc = fix_text(t, &lp->f, path, text);
        free(text);
        if (rc < 0)
            return NULL;
        snprintf(lp->shape, sizeof lp->shape, "%s", shape);
    }
    for (int i = 0; i < lp->nds; i++)
        if (lp->ds[i] == ds)
            return lp->L[i];
    if (lp->nds == 5)
        return NULL;
    TrcROpts o;
    RcErr err = { 0 };
    opts(&o, ds, 0, 0);
    TrcRSources *L = trc_rsrc_make(lp->f.ts, &o, &err);
    if (!L || trc_rsrc_count(L) != 1) {
        FAILF("%s: %s (%d sources)", shape, L ? "" : err.msg, trc_rsrc_count(L));
        trc_rsrc_free(L);
        return NULL;
    }
    lp->ds[lp->nds] = ds;
    return lp->L[lp->nds++] = L;
}

/* Every shape, 12 points, -ds .5 .25 .1 .05 .02: the count of reaching
** samples equals the counting rtrace's shadow rays (no off-by-one at
** polygon edges was found: all 420 rows agree). */
TEST(rsource_partitions_rtrace)
{
    char *tab = read_text("test/ref/rsource.tsv");
    if (!tab) {
        tst_skip(t, "test/ref/rsource.tsv not found (run from the source tree)");
        return;
    }
    Lamp lp;
    memset(&lp, 0, sizeof lp);
    int rows = 0, same = 0;
    char *save = NULL;
    for (char *line = strtok_r(tab, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char shape[16];
        double ds, x, y;
        int want, nsamp;
        if (sscanf(line, "%15s %lf %lf %lf %d", shape, &ds, &x, &y, &want) != 5)
            continue;                               /* the header */
        const TrcRSources *L = lamp_list(t, &lp, shape, ds);
        if (!L)
            break;
        int got = reaching(L, x, y, &nsamp);
        rows++;
        same += got == want;
        if (got != want)
            FAILF("%s -ds %g at (%g, %g): %d samples reach the lamp (of %d), rtrace %d",
                  shape, ds, x, y, got, nsamp, want);
    }
    tst_note(t, "%d of %d rows equal", same, rows);
    CHECK(rows == 7 * 12 * 5);
    for (int i = 0; i < lp.nds; i++)
        trc_rsrc_free(lp.L[i]);
    fix_free(&lp.f);
    free(tab);
}

/* ---- trc_rsrc_value ----------------------------------------------------- */

/* Irradiance at a point under the corner of a w x h rectangle of unit
** radiance, parallel, at height z (the differential form factor times pi). */
static double corner_irradiance(double w, double h, double z)
{
    double x = w / z, y = h / z, ax = sqrt(1 + x * x), ay = sqrt(1 + y * y);
    return 0.5 * (x / ax * atan(y / ax) + y / ay * atan(x / ay));
}

/* A 1 x 1 lamp of radiance 10 at height 1.5: the samples' value times
** cosine times solid angle sum to the analytic irradiance; a sample aimed
** beside the lamp gets nothing. */
TEST(rsource_value_square)
{
    static const char text[] =
        "void light lm 0 0 3 10 10 10\n"
        "lm polygon sq 0 0 12 -0.5 -0.5 1.5 -0.5 0.5 1.5 0.5 0.5 1.5 0.5 -0.5 1.5\n"
        "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
        "grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";
    Fix f;
    TrcROpts o;
    RcErr err = { 0 };
    if (fix_text(t, &f, "square.rad", text) < 0)
        return;
    opts(&o, 0.02, 0, 0);
    TrcRSources *L = trc_rsrc_make(f.ts, &o, &err);
    if (!L || trc_rsrc_count(L) != 1) {
        FAILF("square.rad: %s", err.msg);
    } else {
        static const double pts[][2] = { { 0, 0 }, { 0.5, 0 }, { 1.2, -0.7 } };
        for (int k = 0; k < 3; k++) {
            double x = pts[k][0], y = pts[k][1], p[3] = { x, y, 0 }, col[3], e = 0;
            TrcRSample smp[64];
            int n = trc_rsrc_samples(L, 0, p, 1.0, NULL, smp, 64);
            for (int i = 0; i < n; i++)
                if (trc_rsrc_value(L, &smp[i], p, col))
                    e += col[1] * smp[i].dir[2] * smp[i].dom;
            /* the lamp as signed corner rectangles seen from (x, y) */
            double x0 = -0.5 - x, x1 = 0.5 - x, y0 = -0.5 - y, y1 = 0.5 - y, want = 0;
            double xs[2] = { x0, x1 }, ys[2] = { y0, y1 };
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) {
                    double s = (a ? 1 : -1) * (b ? 1 : -1) * (xs[a] < 0 ? -1 : 1) * (ys[b] < 0 ? -1 : 1);
                    if (xs[a] != 0 && ys[b] != 0)
                        want += s *
                                corner_irradiance(fabs(xs[a]), fabs(ys[b]), 1.5);
                }
            want *= 10.0;
            if (!(fabs(e - want) <= 0.01 * want))
                FAILF("at (%g, %g): irradiance %.5g, analytic %.5g", x, y, e, want);
        }
        TrcRSample miss = { 0, { 0.8, 0, 0.6 }, 1, 0.01, 1 };
        double p[3] = { 0, 0, 0 }, col[3] = { 1, 1, 1 };
        CHECK(trc_rsrc_value(L, &miss, p, col) == 0 && col[0] == 0);
        TrcRSample up = { 0, { 0, 0, 1 }, 1.5, 0.01, 1 };
        CHECK(trc_rsrc_value(L, &up, p, col) == 1 && col[0] == 10 && col[2] == 10);
        double above[3] = { 0, 0, 2 };     /* behind the lamp: its back is black */
        TrcRSample down = { 0, { 0, 0, -1 }, 0.5, 0.01, 1 };
        CHECK(trc_rsrc_value(L, &down, above, col) == 0);
    }
    trc_rsrc_free(L);
    fix_free(&f);
}

/* A spotlight's value is its colour inside the cone, nothing outside; a
** mirror's image of a sphere lamp is worth the lamp times the mirror. */
TEST(rsource_value_spot_mirror)
{
    static const char text[] =
        "void spotlight sp 0 0 7 5 5 5 60 0 0 -1\n"
        "sp sphere bulb 0 0 4 0 0 3 0.1\n"
        "void light lm 0 0 3 8 8 8\n"
        "lm sphere ball 0 0 4 4 0 2 0.1\n"
        "void mirror mir 0 0 3 .5 .6 .7\n"
        "mir polygon wall 0 0 12 6 -3 0 6 -3 4 6 3 4 6 3 0\n"
        "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
        "grey polygon floor 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n";
    Fix f;
    TrcROpts o;
    TrcCounts c;
    RcErr err = { 0 };
    if (fix_text(t, &f, "spot.rad", text) < 0)
        return;
    opts(&o, 0.2, 1, 0);                    /* -dp 0: images made without a pretest */
    memset(&c, 0, sizeof c);
    TrcRSources *L = trc_rsrc_new(f.ts, &o, &c, NULL, NULL, &err);
    if (!L) {
        FAILF("spot.rad: %s", err.msg);
        fix_free(&f);
        return;
    }
    double col[3], p[3] = { 0, 0, 0 };
    TrcRSample in = { 0, { 0, 0, 1 }, 3, 0.001, 1 };
    CHECK(trc_rsrc_value(L, &in, p, col) == 1 && col[0] == 5);
    double q[3] = { 3, 0, 1.5 }, d[3] = { -3, 0, 1.5 };  /* 63 degrees off its axis */
    rc_normalize(d);
    TrcRSample out = { 0, { d[0], d[1], d[2] }, 3, 0.001, 1 };
    CHECK(trc_rsrc_value(L, &out, q, col) == 0);
    CHECK(trc_rsrc_count(L) >= 3);
    int v = -1;
    for (int i = 0; i < trc_rsrc_count(L); i++)
        if ((trc_rsrc_get(L, i)->flags & TRC_RSF_VIRTUAL) && trc_rsrc_get(L, i)->parent == 1)
            v = i;
    CHECK(v >= 0);
    if (v >= 0) {
        const TrcRSource *s = trc_rsrc_get(L, v);
        CHECK_NEAR(s->loc[0], 8.0, 1e-9);   /* the ball mirrored in x = 6 */
        double from[3] = { 4, 0, 0.5 }, w[3];
        for (int i = 0; i < 3; i++)
            w[i] = s->loc[i] - from[i];
        rc_normalize(w);
        TrcRSample img = { v, { w[0], w[1], w[2] }, 4, 0.001, 1 };
        CHECK(trc_rsrc_value(L, &img, from, col) == 1);
        CHECK_NEAR(col[0], 8 * .5, 1e-12);
        CHECK_NEAR(col[2], 8 * .7, 1e-12);
    }
    trc_rsrc_free(L);
    fix_free(&f);
}

/* ---- seeds in a closed room (spec §4.3, checked with the counting rtrace) */

/* Start-up walks of a closed 6 x 5 x 3 plastic room with a 1 x 1 downward
** lamp of material `lamp` (defined in `mats`), optionally boxed in a
** 2 x 2 x 0.95 box of material `box`. */
static long room_walks(Tst *t, const char *mats, const char *lamp, const char *box)
{
    char text[4096];
    int n = snprintf(text, sizeof text,
        "void plastic wall 0 0 5 .6 .6 .55 0 0\n!genbox wall room 6 5 3 -i\n%s\n"
        "%s polygon lamp 0 0 12 2.5 2 2.99 2.5 3 2.99 3.5 3 2.99 3.5 2 2.99\n",
        mats, lamp);
    if (box)
        snprintf(text + n, sizeof text - n,
                 "!genbox %s box 2 2 .95 | xform -t 2 1.5 2.045\n", box);
    Fix f;
    TrcROpts o;
    TrcCounts c;
    RcErr err = { 0 };
    if (fix_text(t, &f, "room.rad", text) < 0)
        return -1;
    opts(&o, 0.25, 0, 0);
    memset(&c, 0, sizeof c);
    TrcRSources *L = trc_rsrc_new(f.ts, &o, &c, NULL, NULL, &err);
    if (!L)
        FAILF("room.rad: %s", err.msg);
    trc_rsrc_free(L);
    fix_free(&f);
    return L ? (long)c.k[TRC_K_PRIMARY].rays : -1;
}

TEST(rsource_startup_room)
{
    static const char mats[] =
        "void light li 0 0 3 10 10 10\n"
        "void illum il 0 0 3 10 10 10\n"
        "void spotlight sp 0 0 7 10 10 10 60 0 0 -1\n"
        "void glow g2 0 0 4 10 10 10 2\n"
        "void glow g0 0 0 4 10 10 10 0\n"
        "void light black 0 0 3 0 0 0\n"
        "void glass gl 0 0 3 .9 .9 .9\n"
        "void mirror mi 0 0 3 .9 .9 .9\n"
        "void trans tr 0 0 7 .5 .5 .5 0 0 .5 .5\n"
        "void dielectric di 0 0 5 .9 .9 .9 1.5 0\n"
        "void mist mt 0 0 0\n"
        "void metal me 0 0 5 .5 .5 .5 .9 0\n"
        "void BRTDfunc bt 10 0 0 0 .5 .5 .5 0 0 0 . 0 9 0 0 0 0 0 0 0 0 0\n"
        "void BRTDfunc bz 10 0 0 0 0 0 0 0 0 0 . 0 9 .1 .1 .1 0 0 0 0 0 0\n";
    static const struct { const char *lamp, *box; long want; } cases[] = {
        { "li", NULL, 1200 }, { "il", NULL, 1200 }, { "sp", NULL, 0 }, { "g2", NULL, 0 },
        { "g0", NULL, 0 }, { "black", NULL, 0 },
        { "li", "gl", 2400 }, { "li", "mi", 2400 }, { "li", "tr", 2400 },
        { "li", "di", 2400 }, { "li", "mt", 2400 }, { "li", "bt", 2400 },
        { "li", "wall", 1200 }, { "li", "me", 1200 }, { "li", "bz", 1200 },
        { "li", "il", 9600 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        long w = room_walks(t, mats, cases[i].lamp, cases[i].box);
        if (w < 0)
            return;
        if (w != cases[i].want)
            FAILF("%s lamp, %s box: %ld start-up walks, counting rtrace %ld", cases[i].lamp,
                  cases[i].box ? cases[i].box : "no", w, cases[i].want);
    }
}

/* 210 lamps: only the first 200 are seeded, 200 x 1 200. */
TEST(rsource_startup_limit)
{
    RcBuf b = { 0 };
    rc_buf_puts(&b, "void plastic wall 0 0 5 .6 .6 .55 0 0\n!genbox wall room 6 5 3 -i\n"
                    "void light li 0 0 3 10 10 10\n");
    for (int k = 0; k < 210; k++) {
        double x = 0.2 + 0.4 * (k % 14), y = 0.2 + 0.3 * (k / 14);
        rc_buf_printf(&b, "li polygon l%d 0 0 12 %g %g 2.99 %g %g 2.99 %g %g 2.99 %g %g 2.99\n",
                      k, x, y, x, y + 0.2, x + 0.2, y + 0.2, x + 0.2, y);
    }
    Fix f;
    TrcROpts o;
    TrcCounts c;
    RcErr err = { 0 };
    int ok = b.s && !b.oom && fix_text(t, &f, "lamps.rad", b.s) == 0;
    rc_buf_free(&b);
    if (!ok)
        return;
    opts(&o, 0.25, 0, 0);
    memset(&c, 0, sizeof c);
    TrcRSources *L = trc_rsrc_new(f.ts, &o, &c, NULL, NULL, &err);
    if (!L) {
        FAILF("lamps.rad: %s", err.msg);
    } else {
        CHECK_EQ_INT(trc_rsrc_count(L), 210);
        CHECK_EQ_INT(c.k[TRC_K_PRIMARY].rays, 240000);
    }
    trc_rsrc_free(L);
    fix_free(&f);
}

/* ---- the virtual-source pretest against the counting rtrace ------------- */

typedef struct PreCount {
    Shadow sh;
    long   bysrc[8];
} PreCount;

static int count_fn(void *ctx, int src, const double org[3], const double dir[3],
                    double col[3])
{
    PreCount *pc = ctx;
    if (src >= 0 && src < 8)
        pc->bysrc[src]++;
    return shadow_fn(&pc->sh, src, org, dir, col);
}

/* Pretest rays of a reference scene at -dr 1 -dp dp, per target source. */
static int pretest_run(Tst *t, const char *scene, int dp, PreCount *pc, int *follow)
{
    char path[256];
    snprintf(path, sizeof path, "test/ref/rsource/%s.rad", scene);
    char *text = read_text(path);
    Fix f;
    if (!text) {
        FAILF("%s: cannot read", path);
        return -1;
    }
    int rc = fix_text(t, &f, path, text);
    free(text);
    if (rc < 0)
        return -1;
    TrcROpts o;
    TrcCounts c;
    RcErr err = { 0 };
    opts(&o, 0.2, 1, dp);
    memset(&c, 0, sizeof c);
    memset(pc, 0, sizeof *pc);
    pc->sh.ts = f.ts;
    if (!(pc->sh.L = trc_rsrc_make(f.ts, &o, &err)) ||
        trc_rsrc_start(pc->sh.L, &o, &c, count_fn, pc, &err) < 0) {
        FAILF("%s: %s", path, err.msg);
        rc = -1;
    } else {
        *follow = 0;                /* which real sources' images must be followed */
        for (int i = 0; i < trc_rsrc_count(pc->sh.L); i++) {
            const TrcRSource *s = trc_rsrc_get(pc->sh.L, i);
            if ((s->flags & TRC_RSF_VIRTUAL) && (s->flags & TRC_RSF_FOLLOW))
                *follow |= 1 << s->parent;
        }
        rc = trc_rsrc_count(pc->sh.L);
    }
    trc_rsrc_free(pc->sh.L);
    fix_free(&f);
    return rc;
}

/* mirror: every ray of lamp, bulb and sun gets through, so the counts are
** the formula's (the spec's checked 48 ... 5 300); mirror-shade: the lamps
** shade part of the mirror from the sun, the sun's pretest stops at the
** first partial occlusion (rtrace: after 4 rays; ours is random, so only
** "early") and its image is kept as one to follow. */
TEST(rsource_pretest_rtrace)
{
    char *tab = read_text("test/ref/rsource-pretest.tsv");
    if (!tab) {
        tst_skip(t, "test/ref/rsource-pretest.tsv not found (run from the source tree)");
        return;
    }
    long full[8192] = { 0 }, sunfull[8192] = { 0 };
    int rows = 0;
    char *save = NULL;
    for (char *line = strtok_r(tab, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char scene[32];
        int dp, want, follow = 0;
        long n;
        PreCount pc;
        if (sscanf(line, "%31s %d %d", scene, &dp, &want) != 3 || dp <= 0 || dp >= 8192)
            continue;
        int nsrc = pretest_run(t, scene, dp, &pc, &follow);
        if (nsrc < 0)
            break;
        rows++;
        n = pc.sh.calls;
        long sun = pc.bysrc[2];         /* sources: lamp 0, bulb 1, sun 2 */
        if (!strcmp(scene, "mirror")) {
            full[dp] = n, sunfull[dp] = sun;
            if (n != want)
                FAILF("mirror -dp %d: %ld pretest rays, rtrace %d", dp, n, want);
            CHECK_EQ_INT(nsrc, 6);      /* three real, three images */
            CHECK_EQ_INT(follow, 0);
        } else {
            if (n - sun != full[dp] - sunfull[dp])
                FAILF("%s -dp %d: %ld rays to the lamps, %ld in mirror", scene, dp, n - sun,
                      full[dp] - sunfull[dp]);
            if (dp >= 64 && !(sun >= 2 && sun < sunfull[dp]))
                FAILF("%s -dp %d: the sun's pretest took %ld rays of %ld", scene, dp, sun,
                      sunfull[dp]);
            CHECK_EQ_INT(follow, 1 << 2);
            tst_note(t, "%s -dp %d: %ld pretest rays (rtrace %d)", scene, dp, n, want);
        }
    }
    CHECK(rows == 12);
    free(tab);
}

/* ---- the shadow cache while rendering ----------------------------------- */

/* Lamp 0 (seeded at start-up) and lamp 200 (past the seeding limit, its
** cache empty) each hang 3 above a plastic shade at 1.5, with a glass
** pane at 1 under the second one; 199 tiny lamps far away fill the list. */
TEST(rsource_cache_runtime)
{
    RcBuf b = { 0 };
    rc_buf_puts(&b, "void light li 0 0 3 10 10 10\nvoid plastic pl 0 0 5 .5 .5 .5 0 0\n"
                    "void glass gl 0 0 3 .9 .9 .9\n"
                    "li polygon seeded 0 0 12 19.5 -.5 3 19.5 .5 3 20.5 .5 3 20.5 -.5 3\n"
                    "pl polygon shade0 0 0 12 19.8 -.2 1.5 20.2 -.2 1.5 20.2 .2 1.5 19.8 .2 1.5\n");
    for (int k = 1; k < 200; k++) {
        double x = -30 + 0.3 * (k % 200);
        rc_buf_printf(&b, "li polygon l%d 0 0 12 %g 30 5 %g 30.1 5 %g 30.1 5 %g 30 5\n", k,
                      x, x, x + 0.1, x + 0.1);
    }
    rc_buf_puts(&b, "li polygon late 0 0 12 -.5 -.5 3 -.5 .5 3 .5 .5 3 .5 -.5 3\n"
                    "pl polygon shade 0 0 12 -.2 -.2 1.5 .2 -.2 1.5 .2 .2 1.5 -.2 .2 1.5\n"
                    "gl polygon pane 0 0 12 -.1 -.1 1 .1 -.1 1 .1 .1 1 -.1 .1 1\n");
    Fix f;
    TrcROpts o;
    TrcCounts c;
    RcErr err = { 0 };
    int ok = b.s && !b.oom && fix_text(t, &f, "cache.rad", b.s) == 0;
    rc_buf_free(&b);
    if (!ok)
        return;
    opts(&o, 0.0, 0, 0);                        /* -ds 0: one sample per lamp */
    memset(&c, 0, sizeof c);
    TrcRSources *L = trc_rsrc_new(f.ts, &o, &c, NULL, NULL, &err);
    if (!L || trc_rsrc_count(L) != 201) {
        FAILF("cache.rad: %s (%d sources)", err.msg, trc_rsrc_count(L));
        trc_rsrc_free(L);
        fix_free(&f);
        return;
    }
    TrcRSample s;
    const RadScene *sc = trc_oct_scene(trc_scene_root(f.ts));
    int32_t shade = -1, pane = -1, late = -1;
    for (int32_t i = 0; i < sc->nobj; i++) {
        if (!strcmp(sc->obj[i].id, "shade")) shade = i;
        if (!strcmp(sc->obj[i].id, "pane")) pane = i;
        if (!strcmp(sc->obj[i].id, "late")) late = i;
    }
    CHECK(trc_rsrc_of_object(L, late) == 200);
    double p0[3] = { 20, 0, 0 }, p[3] = { 0, 0, 0 };
    /* seeded: the seed straight down met shade0 */
    CHECK(trc_rsrc_samples(L, 0, p0, 1.0, NULL, &s, 1) == 1);
    CHECK(trc_rsrc_cached_blocked(L, &s, p0) == 1);
    CHECK_EQ_INT(s.np, 1);
    double beside[3] = { 20, 3, 0 };        /* its ray passes the shade */
    CHECK(trc_rsrc_samples(L, 0, beside, 1.0, NULL, &s, 1) == 1);
    CHECK(trc_rsrc_cached_blocked(L, &s, beside) == 0);
    /* past the limit: nothing until a shadow ray records its blocker */
    CHECK(trc_rsrc_samples(L, 200, p, 1.0, NULL, &s, 1) == 1);
    CHECK(trc_rsrc_cached_blocked(L, &s, p) == 0);
    TrcObj o_pane = { trc_scene_root(f.ts), pane }, o_shade = { trc_scene_root(f.ts), shade };
    TrcObj o_late = { trc_scene_root(f.ts), late };
    trc_rsrc_note_blocker(L, 200, p, s.dir, o_pane);    /* glass: not a reliable blocker */
    CHECK(trc_rsrc_cached_blocked(L, &s, p) == 0);
    trc_rsrc_note_blocker(L, 200, p, s.dir, o_late);    /* the source itself */
    CHECK(trc_rsrc_cached_blocked(L, &s, p) == 0);
    trc_rsrc_note_blocker(L, 200, p, s.dir, o_shade);
    CHECK(trc_rsrc_cached_blocked(L, &s, p) == 1);
    double above[3] = { 0, 0, 2 };          /* above the shade: not in the way */
    CHECK(trc_rsrc_samples(L, 200, above, 1.0, NULL, &s, 1) == 1);
    CHECK(trc_rsrc_cached_blocked(L, &s, above) == 0);
    trc_rsrc_free(L);
    fix_free(&f);
}

/* Mean reaching samples per run with -dj, over 64 random streams (-u+:
** 5+-gons turn their square at random too). */
static double jitter_mean(const Fix *f, double dj, double x, double y)
{
    TrcROpts o;
    RcErr err = { 0 };
    long tot = 0;
    opts(&o, 0.05, 0, 0);
    o.dj = dj;
    o.urand = 1;
    for (int run = 0; run < 64; run++) {
        o.seed = (uint64_t)run;
        TrcRSources *L = trc_rsrc_make(f->ts, &o, &err);
        TrcRng g;
        TrcRSample smp[64];
        double p[3] = { x, y, 0 }, col[3];
        if (!L)
            return -1;
        trc_rng_seed(&g, (uint64_t)run, 7);
        int n = trc_rsrc_samples(L, 0, p, 1.0, &g, smp, 64);
        for (int i = 0; i < n; i++)
            tot += smp[i].dir[2] > 0 && trc_rsrc_value(L, &smp[i], p, col);
        trc_rsrc_free(L);
    }
    return tot / 64.0;
}

/* -dj .5/.9/1 at -ds .05: jittered samples that miss their source (or turn
** grazing) are dropped as rtrace drops them, on average: within 5 % of the
** counting rtrace's mean over 16 runs (its own spread on the pentagon). */
TEST(rsource_jitter_rtrace)
{
    char *tab = read_text("test/ref/rsource-jitter.tsv");
    if (!tab) {
        tst_skip(t, "test/ref/rsource-jitter.tsv not found (run from the source tree)");
        return;
    }
    Fix f = { 0 };
    char cur[16] = "";
    int rows = 0;
    char *save = NULL;
    for (char *line = strtok_r(tab, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char shape[16];
        double dj, x, y;
        int runs, sum;
        if (sscanf(line, "%15s %lf %lf %lf %d %d", shape, &dj, &x, &y, &runs, &sum) != 6 ||
            runs <= 0)
            continue;
        if (strcmp(cur, shape)) {
            char path[256];
            fix_free(&f);
            snprintf(path, sizeof path, "test/ref/rsource/%s.rad", shape);
            char *text = read_text(path);
            int rc = text ? fix_text(t, &f, path, text) : -1;
            free(text);
            if (rc < 0) {
                FAILF("%s: cannot load", path);
                break;
            }
            snprintf(cur, sizeof cur, "%s", shape);
        }
        double want = (double)sum / runs, got = jitter_mean(&f, dj, x, y);
        rows++;
        if (!(fabs(got - want) <= 0.05 * want + 0.1))
            FAILF("%s -dj %g at (%g, %g): %.2f samples reach it on average, rtrace %.2f",
                  shape, dj, x, y, got, want);
    }
    CHECK(rows == 45);
    fix_free(&f);
    free(tab);
}

/* rpict's fatal source errors come back as file:line messages. */
TEST(rsource_errors)
{
    static const struct { const char *text, *msg; } cases[] = {
        { "void light lm 0 0 2 1 1\nlm sphere s 0 0 4 0 0 1 .1\n", "bad # arguments" },
        { "void light lm 0 0 3 1 1 1\nlm cone c 0 0 8 0 0 0 0 0 1 .2 .1\n", "cannot be a light source" },
        { "void spotlight sp 0 0 7 1 1 1 0 0 0 -1\nsp sphere s 0 0 4 0 0 1 .1\n", "zero angle" },
        { "void light lm 0 0 3 1 1 1\nlm ring r 0 0 8 0 0 1 0 0 -1 .1 .2\n", "ring with a hole" },
        { "void light lm 0 0 3 1 1 1\nlm polygon u 0 0 18 0 0 1 2 0 1 2 2 1 1.9 2 1 1.9 .1 1 0 .1 1\n",
          "centre is outside" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        Fix f;
        TrcROpts o;
        RcErr err = { 0 };
        if (fix_text(t, &f, "bad.rad", cases[i].text) < 0)
            return;
        opts(&o, 0.2, 1, 512);
        TrcRSources *L = trc_rsrc_make(f.ts, &o, &err);
        if (L)
            FAILF("case %zu: no error", i);
        else if (!strstr(err.msg, cases[i].msg) || strcmp(err.file, "bad.rad") || err.line < 1)
            FAILF("case %zu: %s:%d: %s", i, err.file, err.line, err.msg);
        trc_rsrc_free(L);
        fix_free(&f);
    }
}
