/*
** t_ambient.c — the ambient calculation (trace/ambient.h) against the
** figures real Radiance gave (spec rpict.md §5, numbers marked measured
** or checked there, each obtained with a counting rtrace): the hemisphere
** table, single-point ray totals in a closed room, record counts along a
** line under a uniform sky, the level/weight reuse rule; plus the radius
** bounds, -av/-aw, leak tests, the depth counter and determinism.
**
** The scene is simulated by the ray callback: it plays rayorigin's -lw
** acceptance and returns radiance and distance, so no octree is needed.
*/
#include "test/tst.h"
#include "trace/ambient.h"
#include "rad/rc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a scene in a callback -------------------------------------------- */

enum { ROOM, SKY, WALL };

typedef struct Scene {
    int     kind;
    double  rweight;        /* weight of the ray whose hit is shaded */
    double  lw;             /* -lw for the simulated rayorigin */
    long    traced, refused;
    /* nesting: the callback shades its own hit with another multambient */
    TrcAmb *amb;
    TrcRng *rng;
    int     nest;
    double  nestcoef;
    int     blockleaks;     /* WALL: the leak callback sees the wall */
    int     refuse_east;    /* refuse every ray going +x (a -lr stand-in) */
    long    nback;          /* rays asked for as back-side (TAMBIENT) */
    long    ndown;          /* rays asked for going down (-z) */
} Scene;

/* Distance to the inside of the room [0,6]x[0,5]x[0,3] from org along dir. */
static double room_dist(const double o[3], const double d[3], int *face)
{
    static const double lo[3] = { 0, 0, 0 }, hi[3] = { 6, 5, 3 };
    double best = RC_FHUGE;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0)
            continue;
        double t = ((d[k] > 0 ? hi[k] : lo[k]) - o[k]) / d[k];
        if (t > 1e-9 && t < best) {
            best = t;
            *face = 2*k + (d[k] > 0);
        }
    }
    return best;
}

static int ray_fn(void *ctx, const double org[3], const double dir[3],
                  const double coef[3], int back, double col[3], double *dist)
{
    Scene *s = ctx;
    s->nback += back != 0;
    s->ndown += dir[2] < 0;
    double w = coef[0] > coef[1] ? coef[0] : coef[1];
    w = w > coef[2] ? w : coef[2];
    w = s->rweight * (w < 1 ? w : 1);
    if (w < s->lw || (s->refuse_east && dir[0] > 0)) {
        s->refused++;
        return 0;
    }
    s->traced++;
    double v = 1;
    *dist = RC_FHUGE;
    if (s->kind == ROOM) {
        int face = -1;
        *dist = room_dist(org, dir, &face);
        double p[3] = { org[0] + dir[0]**dist, org[1] + dir[1]**dist,
                        org[2] + dir[2]**dist };
        v = face == 5 ? 0.5 : 0.3;                  /* ceiling, walls */
        if (face == 5 && p[0] > 2.5 && p[0] < 3.5 && p[1] > 2 && p[1] < 3)
            v = 10;                                 /* the lamp */
    } else if (s->kind == WALL && dir[0] != 0) {    /* x = 0.5, 0.1 high */
        double t = (0.5 - org[0]) / dir[0];
        if (t > 1e-9 && org[2] + t*dir[2] < 0.1) {
            *dist = t;
            v = 0.2;
        }
    }
    col[0] = col[1] = col[2] = v;
    if (s->nest) {              /* shade the hit: the next bounce */
        double save = s->rweight, c[3] = { s->nestcoef, s->nestcoef, s->nestcoef };
        double hp[3] = { org[0] + dir[0]**dist, org[1] + dir[1]**dist,
                         org[2] + dir[2]**dist }, hn[3] = { 0, 0, 1 }, a[3] = { 0, 0, 0 };
        s->rweight = w;
        trc_amb_multambient(s->amb, s->rng, c, hp, hn, w, ray_fn, NULL, s, a);
        s->rweight = save;
        for (int k = 0; k < 3; k++)
            col[k] += a[k];
    }
    return 1;
}

static int leak_fn(void *ctx, const double org[3], const double dir[3], double maxdist)
{
    const Scene *s = ctx;
    if (!s->blockleaks || dir[0] == 0)
        return 0;
    double t = (0.5 - org[0]) / dir[0];
    return t > 1e-9 && t < maxdist && org[2] + t*dir[2] < 0.1;
}

/* ---- helpers ------------------------------------------------------------ */

/* Options as rtrace -h -ov would have them for these experiments. */
static void opts(TrcROpts *o, int ab, double aa, int ar, int ad, int as, double lw)
{
    memset(o, 0, sizeof *o);
    o->renderer = TRC_RTRACE;
    o->ab = ab;  o->aa = aa;  o->ar = ar;  o->ad = ad;  o->as = as;
    o->lw = lw;
    o->lr = 8;
}

static TrcAmb *new_amb(Tst *t, const TrcROpts *o, double cube)
{
    RcErr err = { 0 };
    double org[3] = { -cube/2, -cube/2, -cube/2 };
    TrcAmb *a = trc_amb_new(o, org, cube, &err);
    if (!a)
        FAILF("trc_amb_new: %s", err.msg);
    return a;
}

/* Rays traced for one floor point of the room, seen by a ray of weight
** rweight, with options o; coefficient: plastic .6 (its diffuse part). */
static long point_rays(Tst *t, const TrcROpts *o, double rweight, int kind)
{
    TrcAmb *a = new_amb(t, o, 20);
    if (!a)
        return -1;
    TrcRng rng;
    trc_rng_seed(&rng, 7, 1);
    Scene s = { .kind = kind, .rweight = rweight, .lw = o->lw };
    double p[3] = { 1, 1, 0 }, n[3] = { 0, 0, 1 }, c[3] = { .6, .6, .6 }, acol[3] = { 0 };
    trc_amb_multambient(a, &rng, c, p, n, rweight, ray_fn, leak_fn, &s, acol);
    TrcAmbStats st;
    trc_amb_stats(a, &st);
    if (st.samples != s.traced + s.refused)
        FAILF("stats: %lld samples, callback saw %ld", (long long)st.samples,
              s.traced + s.refused);
    trc_amb_free(a);
    return s.traced;
}

/* ---- §5.2 ---------------------------------------------------------------- */

/* The hemisphere cost table of spec §5.2 (all samples traced, variance). */
TEST(ambient_hemisphere_table)
{
    static const struct { int ad, as; double wt; int cached, n, ss; } rows[] = {
        { 512, 128, 1,      1, 23, 128 }, { 512, 128, .5,     1, 16, 64 },
        { 512, 128, .25,    1, 11, 0 },   { 512, 128, .125,   1, 8, 0 },
        { 512, 128, .0625,  1, 7, 0 },
        { 1024, 512, 1,     1, 32, 512 }, { 1024, 512, .5,    1, 23, 256 },
        { 1024, 512, .25,   1, 16, 128 }, { 1024, 512, .125,  1, 11, 64 },
        { 1024, 512, .0625, 1, 8, 32 },   { 1024, 512, .03125, 1, 7, 0 },
        { 64, 0, 1,         0, 8, 0 },    { 64, 0, .5,        0, 6, 0 },
        { 64, 0, .5,        1, 7, 0 },    { 64, 0, .25,       0, 4, 0 },
        { 64, 0, .125,      0, 3, 0 },    { 64, 0, .125,      1, 7, 0 },
        { 64, 0, .001,      0, 1, 0 },
        { 100, 40, 1,       1, 10, 40 },  { 100, 39, 1,       1, 10, 0 },
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        int n = trc_amb_divisions(rows[i].ad, rows[i].wt, rows[i].cached);
        int ss = trc_amb_supersamples(rows[i].as, n, rows[i].wt);
        if (n != rows[i].n || ss != rows[i].ss)
            FAILF("-ad %d -as %d wt %g%s: N %d S %d, want %d %d", rows[i].ad,
                  rows[i].as, rows[i].wt, rows[i].cached ? " cached" : "",
                  n, ss, rows[i].n, rows[i].ss);
    }
    CHECK_EQ_INT(trc_amb_supersamples(512, 7, 1), 0);   /* N = 7: never */
}

/* Single floor point of a closed room at -ab 1, the totals rtrace
** counted (spec §5.2, measured and checked). */
TEST(ambient_single_point_totals)
{
    static const struct { double aa; int ad, as; double lw, rw; long want; } rows[] = {
        { .2, 512, 128, 1e-4, 1, 657 },  { .2, 512, 91, 1e-4, 1, 529 },
        { .2, 512, 92, 1e-4, 1, 621 },   { .2, 30, 128, 1e-4, 1, 49 },
        { .2, 1024, 512, 1e-4, 1, 1536 }, { .2, 256, 64, 1e-4, 1, 320 },
        { .2, 100, 40, 1e-4, 1, 140 },   { .2, 100, 39, 1e-4, 1, 100 },
        { 0, 64, 0, 1e-4, 1, 64 },       { 0, 64, 512, 1e-4, 1, 576 },
        { 0, 50, 512, 1e-4, 1, 49 },     { 0, 64, 512, .01, 1, 49 },
        { 0, 200, 512, .01, 1, 49 },
        /* a ray of weight .05 (after a .05 mirror) reaching the floor */
        { .2, 512, 128, 1e-4, .05, 49 }, { .2, 4096, 128, 1e-4, .05, 256 },
        { 0, 512, 128, 1e-4, .05, 25 },
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        TrcROpts o;
        opts(&o, 1, rows[i].aa, 64, rows[i].ad, rows[i].as, rows[i].lw);
        long n = point_rays(t, &o, rows[i].rw, ROOM);
        if (n != rows[i].want)
            FAILF("-aa %g -ad %d -as %d -lw %g, ray weight %g: %ld rays, Radiance %ld",
                  rows[i].aa, rows[i].ad, rows[i].as, rows[i].lw, rows[i].rw,
                  n, rows[i].want);
    }
    /* under a uniform sky no cell differs: no super-samples */
    TrcROpts o;
    opts(&o, 1, .2, 64, 512, 128, 1e-4);
    CHECK_EQ_INT(point_rays(t, &o, 1, SKY), 529);
}

/* -ab 0, -ad 0: no rays, the constant; -ab 2 uncached: a second bounce
** per first-bounce ray, with its weight-derived divisions, then no more. */
TEST(ambient_bounce_counter)
{
    TrcROpts o;
    opts(&o, 0, .2, 64, 512, 128, 1e-4);
    o.av[0] = o.av[1] = o.av[2] = .25;
    TrcAmb *a = new_amb(t, &o, 20);
    if (!a)
        return;
    TrcRng rng;
    trc_rng_seed(&rng, 1, 1);
    Scene s = { .kind = ROOM, .rweight = 1, .lw = 1e-4 };
    double p[3] = { 1, 1, 0 }, n[3] = { 0, 0, 1 }, c[3] = { .6, .4, .2 }, acol[3] = { 0 };
    trc_amb_multambient(a, &rng, c, p, n, 1, ray_fn, leak_fn, &s, acol);
    CHECK_EQ_INT(s.traced, 0);
    CHECK_NEAR(acol[0], .15, 1e-12);
    CHECK_NEAR(acol[2], .05, 1e-12);
    trc_amb_free(a);

    opts(&o, 2, 0, 64, 16, 0, 1e-4);
    a = new_amb(t, &o, 20);
    if (!a)
        return;
    Scene s2 = { .kind = ROOM, .rweight = 1, .lw = 1e-4, .amb = a, .rng = &rng,
                 .nest = 1, .nestcoef = .5 };
    double c2[3] = { .5, .5, .5 };
    trc_amb_multambient(a, &rng, c2, p, n, 1, ray_fn, leak_fn, &s2, acol);
    /* 4x4 = 16 first-bounce rays of weight .5/16, each of whose hits gets
    ** int(sqrt(16 * .03125) + .5) = 1 division: 16 more, then -av */
    CHECK_EQ_INT(s2.traced, 32);
    CHECK_EQ_INT(trc_amb_depth(a), 0);
    CHECK_EQ_INT(s2.nback, 0);
    trc_amb_free(a);

    /* the back side of a translucent floor: its rays say so, and go
    ** into the hemisphere below */
    opts(&o, 1, 0, 64, 16, 0, 1e-4);
    a = new_amb(t, &o, 20);
    if (!a)
        return;
    Scene s3 = { .kind = SKY, .rweight = 1, .lw = 1e-4 };
    double down[3] = { 0, 0, -1 }, a3[3] = { 0 };
    trc_amb_multambient_side(a, &rng, c2, p, down, 1, 1, ray_fn, leak_fn, &s3, a3);
    CHECK_EQ_INT(s3.traced, 16);
    CHECK_EQ_INT(s3.nback, 16);
    CHECK_EQ_INT(s3.ndown, 16);
    trc_amb_free(a);
}

/* ---- §5.3 ---------------------------------------------------------------- */

TEST(ambient_radius_bounds)
{
    static const struct { int ar; double cube, lo, hi; } rows[] = {
        { 16, 200, 12.5, 40 },        { 64, 200, 3.125, 40 },
        { 256, 200, .78125, 40 },     { 1024, 200, .1953125, 12.5 },
        { 4096, 200, .048828125, 3.125 }, { 0, 200, 1e-5, 40 },
        { -3, 10, 1e-5, 2 },          { 4, 200, 50, 3200 },
        { 512, 1, 1./512, 1./8 },
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        double lo, hi;
        trc_amb_radius_bounds(rows[i].ar, rows[i].cube, &lo, &hi);
        if (fabs(lo - rows[i].lo) > 1e-12*rows[i].lo || fabs(hi - rows[i].hi) > 1e-12*rows[i].hi)
            FAILF("-ar %d cube %g: minarad %.9g maxarad %.9g, want %.9g %.9g",
                  rows[i].ar, rows[i].cube, lo, hi, rows[i].lo, rows[i].hi);
    }
}

/* 101 floor points 0.5 apart on a line under a uniform glow sky, cube
** 200: the records Radiance made (spec §5.3, checked). */
TEST(ambient_glow_sky_line)
{
    static const struct { int ar; int rec2, rec1; } rows[] = {
        { 16, 7, 13 }, { 64, 7, 13 }, { 256, 7, 13 }, { 1024, 21, 34 }, { 4096, 51, 101 },
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        for (int k = 0; k < 2; k++) {
            TrcROpts o;
            opts(&o, 1, k ? .1 : .2, rows[i].ar, 512, 128, 1e-4);
            TrcAmb *a = new_amb(t, &o, 200);
            if (!a)
                return;
            TrcRng rng;
            trc_rng_seed(&rng, 3, 1);
            Scene s = { .kind = SKY, .rweight = 1, .lw = 1e-4 };
            for (int j = 0; j <= 100; j++) {
                double p[3] = { 0.5*j, 0, 0 }, n[3] = { 0, 0, 1 }, c[3] = { .5, .5, .5 },
                       acol[3] = { 0 };
                trc_amb_multambient(a, &rng, c, p, n, 1, ray_fn, leak_fn, &s, acol);
                if (fabs(acol[0] - .5) > 1e-3)      /* gradients move it a little */
                    FAILF("-ar %d point %d: value %g, want .5", rows[i].ar, j, acol[0]);
            }
            TrcAmbStats st;
            trc_amb_stats(a, &st);
            int want = k ? rows[i].rec1 : rows[i].rec2;
            if (st.records != want)
                FAILF("-aa %g -ar %d: %lld records, Radiance %d", o.aa, rows[i].ar,
                      (long long)st.records, want);
            CHECK_EQ_INT(s.traced, 529 * st.records);
            CHECK_EQ_INT(st.hits, 101 - st.records);
            trc_amb_free(a);
        }
}

/* ---- §5.4 ---------------------------------------------------------------- */

/* Weak ray first, then a primary ray at the same point: the primary
** makes its own record; a weak ray after that reuses it.  Primary first,
** then the weak ray: no new rays (spec §5.4, checked). */
TEST(ambient_level_weight_rule)
{
    TrcROpts o;
    opts(&o, 1, .2, 64, 512, 128, 1e-4);
    for (int order = 0; order < 2; order++) {
        TrcAmb *a = new_amb(t, &o, 20);
        if (!a)
            return;
        TrcRng rng;
        trc_rng_seed(&rng, 5, 1);
        Scene s = { .kind = ROOM, .lw = 1e-4 };
        static const double seq[2][3] = { { .05, 1, .05 }, { 1, .05, 0 } };
        static const long want[2][3] = { { 49, 657, 0 }, { 657, 0, 0 } };
        for (int k = 0; k < 3 && seq[order][k] > 0; k++) {
            double p[3] = { 1, 1, 0 }, n[3] = { 0, 0, 1 }, c[3] = { .6, .6, .6 },
                   acol[3] = { 0 };
            long before = s.traced;
            s.rweight = seq[order][k];
            trc_amb_multambient(a, &rng, c, p, n, s.rweight, ray_fn, leak_fn, &s, acol);
            if (s.traced - before != want[order][k])
                FAILF("order %d, ray %d (weight %g): %ld rays, Radiance %ld", order, k,
                      s.rweight, s.traced - before, want[order][k]);
        }
        trc_amb_free(a);
    }
}

/* A record whose hemisphere saw a low wall close by marks the wall's
** directions; lookups from just beyond the wall then cast leak-test
** rays, and the blocked ones make their points take records of their
** own. */
TEST(ambient_leak_test)
{
    long recs[2], tests[2];
    for (int block = 0; block < 2; block++) {
        TrcROpts o;
        opts(&o, 1, .2, 256, 512, 128, 1e-4);
        TrcAmb *a = new_amb(t, &o, 200);
        if (!a)
            return;
        TrcRng rng;
        trc_rng_seed(&rng, 11, 1);
        Scene s = { .kind = WALL, .rweight = 1, .lw = 1e-4, .blockleaks = block };
        double c[3] = { .5, .5, .5 }, n[3] = { 0, 0, 1 }, acol[3] = { 0 };
        double pa[3] = { 0, 0, 0 };
        trc_amb_multambient(a, &rng, c, pa, n, 1, ray_fn, leak_fn, &s, acol);
        for (int k = 0; k < 9; k++) {
            double pb[3] = { 0.6, -0.2 + 0.05*k, 0 };
            trc_amb_multambient(a, &rng, c, pb, n, 1, ray_fn, leak_fn, &s, acol);
        }
        TrcAmbStats st;
        trc_amb_stats(a, &st);
        recs[block] = st.records;
        tests[block] = st.leaktests;
        trc_amb_free(a);
    }
    CHECK(tests[0] >= 1 && tests[1] >= 1);
    CHECK_EQ_INT(recs[0], 1);
    CHECK(recs[1] > recs[0]);
    tst_note(t, "leak tests %ld / %ld, records %ld / %ld (open / blocked)",
             tests[0], tests[1], recs[0], recs[1]);
}

/* ---- the counting rtrace's room (test/ref/ambient.txt) ------------------ */

/* The room of test/ref/ambient.sh: 6 x 5 x 3 with a glowing ceiling
** (radiance 1) and a 1 x 1 x 1 block at (2..3, 2..3); every other
** surface is grey plastic, which an -ab 1 sample sees as black. */
static const double room_lo[3] = { 0, 0, 0 }, room_hi[3] = { 6, 5, 3 };
static const double block_lo[3] = { 2, 2, 0 }, block_hi[3] = { 3, 3, 1 };

/* Slab test: the exit distance (inside = 1) or the entry distance
** (> 1e-9) of a box along a ray; face = 2*axis + (high side). */
static double box_hit(const double o[3], const double d[3], const double lo[3],
                      const double hi[3], int inside, int *face)
{
    double t0 = -RC_FHUGE, t1 = RC_FHUGE;
    int f0 = -1, f1 = -1;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k])
                return RC_FHUGE;
            continue;
        }
        double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
        int fa = 2*k, fb = 2*k + 1;
        if (a > b) {
            double x = a; a = b; b = x;
            int y = fa; fa = fb; fb = y;
        }
        if (a > t0) { t0 = a; f0 = fa; }
        if (b < t1) { t1 = b; f1 = fb; }
    }
    if (t0 > t1)
        return RC_FHUGE;
    if (inside) {
        *face = f1;
        return t1;
    }
    *face = f0;
    return t0 > 1e-9 ? t0 : RC_FHUGE;
}

/* Distance to the first surface; its outward-from-the-surface normal
** facing the ray; 1 if it is the glowing ceiling. */
static double block_room_dist(const double o[3], const double d[3], double n[3], int *glow)
{
    int f = -1, fb = -1;
    double t = box_hit(o, d, room_lo, room_hi, 1, &f);
    double tb = box_hit(o, d, block_lo, block_hi, 0, &fb);
    int block = tb < t;
    if (block) {
        t = tb;
        f = fb;
    }
    n[0] = n[1] = n[2] = 0;
    if (f >= 0)     /* room walls face in, the block's faces out */
        n[f/2] = (block ? 1 : -1) * ((f & 1) ? 1 : -1);
    *glow = !block && f == 5;
    return t;
}

typedef struct RoomCtx {
    TrcAmb *amb;
    TrcRng *rng;
    double  rweight;        /* of the ray whose hit is being shaded */
    long    traced;
} RoomCtx;

static int block_room_leak(void *ctx, const double org[3], const double dir[3],
                           double maxdist)
{
    double n[3];
    int glow;
    (void)ctx;
    return block_room_dist(org, dir, n, &glow) < maxdist;
}

/* One ambient ray: the ceiling gives 1; any other surface is grey
** plastic (.5) with no light source, so its radiance is .5 times its own
** ambient value (the next bounce, or 0 past -ab). */
static int block_room_fn(void *ctx, const double org[3], const double dir[3],
                         const double coef[3], int back, double col[3], double *dist)
{
    RoomCtx *c = ctx;
    double n[3];
    int glow;
    (void)back;
    *dist = block_room_dist(org, dir, n, &glow);
    c->traced++;
    col[0] = col[1] = col[2] = glow ? 1 : 0;
    if (glow || *dist >= RC_FHUGE)
        return 1;
    double w = c->rweight * (coef[0] < 1 ? coef[0] : 1), save = c->rweight;
    double p[3] = { org[0] + dir[0]**dist, org[1] + dir[1]**dist, org[2] + dir[2]**dist };
    double grey[3] = { .5, .5, .5 };
    c->rweight = w;
    trc_amb_multambient(c->amb, c->rng, grey, p, n, w, block_room_fn, block_room_leak, c, col);
    c->rweight = save;
    return 1;
}

/* All the points of a set through cache a: rays traced. */
static long room_run(TrcAmb *a, uint64_t seed, const double (*pts)[3], int np)
{
    TrcRng rng;
    trc_rng_seed(&rng, seed, 2);
    RoomCtx c = { a, &rng, 1, 0 };
    for (int i = 0; i < np; i++) {
        double n[3] = { 0, 0, 1 }, grey[3] = { .5, .5, .5 }, acol[3] = { 0 };
        c.rweight = 1;
        trc_amb_multambient(a, &rng, grey, pts[i], n, 1, block_room_fn, block_room_leak,
                            &c, acol);
    }
    return c.traced;
}

/* The points of one set, in rtrace's input order; the block's top for
** those above it. */
static int ref_points(const char *set, double pts[][3], int max)
{
    int n = 0, nx = 30, ny = !strcmp(set, "grid") ? 25 : !strcmp(set, "near30") ? 1 : 12;
    double x0 = !strcmp(set, "grid") ? 0.1 : 1.05, step = !strcmp(set, "grid") ? 0.2 : 0.1;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx && n < max; i++, n++) {
            pts[n][0] = x0 + step*i;
            pts[n][1] = x0 + step*j;
            pts[n][2] = (pts[n][0] > 2 && pts[n][0] < 3 && pts[n][1] > 2 &&
                         pts[n][1] < 3) ? 1 : 0;
        }
    return n;
}

/* Mean of the numbers after the n-th '|' of a table line. */
static double field_mean(const char *line, int nbar, double *lo, double *hi)
{
    const char *s = line;
    for (int k = 0; k < nbar && s; k++)
        if ((s = strchr(s, '|')))
            s++;
    double sum = 0, v;
    int n = 0, used;
    *lo = RC_FHUGE;
    *hi = 0;
    while (s && sscanf(s, "%lf%n", &v, &used) == 1) {
        sum += v;
        n++;
        if (v < *lo) *lo = v;
        if (v > *hi) *hi = v;
        s += used;
    }
    return n ? sum / n : -1;
}

/* Ambient rays and leak tests over whole sets of points, against what
** the counting rtrace traced (means of its random runs): the radii,
** the lookup and the super-sampling together. */
TEST(ambient_room_reference)
{
    size_t len;
    char *txt = tst_slurp("test/ref/ambient.txt", &len);
    if (!txt) {
        tst_skip(t, "test/ref/ambient.txt not present");
        return;
    }
    static double pts[1000][3];
    double cube_org[3] = { 0 }, cube = 0;
    int rows = 0;
    for (char *line = strtok(txt, "\n"); line; line = strtok(NULL, "\n")) {
        if (!strncmp(line, "# cube:", 7)) {
            if (sscanf(line + 7, "%lf %lf %lf %lf", &cube_org[0], &cube_org[1],
                       &cube_org[2], &cube) != 4)
                FAILF("bad cube line: %s", line);
            continue;
        }
        char set[16];
        double aa;
        int ab, ar, ad, as;
        if (line[0] == '#' || sscanf(line, "%15s %d %lf %d %d %d", set, &ab, &aa, &ar,
                                     &ad, &as) != 6)
            continue;
        double amb_lo, amb_hi, leak_lo, leak_hi;
        double amb = field_mean(line, 1, &amb_lo, &amb_hi);
        double leaks = field_mean(line, 2, &leak_lo, &leak_hi);
        int np = ref_points(set, pts, 1000);
        TrcROpts o;
        opts(&o, ab, aa, ar, ad, as, 1e-4);
        double ours = 0, our_leaks = 0;
        const int nseed = 2;
        for (int seed = 1; seed <= nseed; seed++) {
            RcErr err = { 0 };
            TrcAmb *a = trc_amb_new(&o, cube_org, cube, &err);
            if (!a) {
                FAILF("trc_amb_new: %s", err.msg);
                break;
            }
            ours += (double)room_run(a, seed, (const double (*)[3])pts, np) / nseed;
            TrcAmbStats st;
            trc_amb_stats(a, &st);
            our_leaks += (double)st.leaktests / nseed;
            trc_amb_free(a);
        }
        rows++;
        /* a few records more or less is chance: allow Radiance's own
        ** spread between runs twice over, plus 3 % */
        double tol = 0.03*amb + 1.5*(amb_hi - amb_lo);
        if (fabs(ours - amb) > tol)
            FAILF("%s -ab %d -aa %g -ar %d -ad %d -as %d: %.0f ambient rays, rtrace %.0f (%.0f..%.0f)",
                  set, ab, aa, ar, ad, as, ours, amb, amb_lo, amb_hi);
        if (our_leaks > 3*leak_hi + 5 || our_leaks < leak_lo/3 - 5)
            FAILF("%s -ab %d -aa %g -ar %d: %.1f leak tests, rtrace %.1f (%.0f..%.0f)",
                  set, ab, aa, ar, our_leaks, leaks, leak_lo, leak_hi);
        tst_note(t, "%s -ab %d -aa %g -ar %d -ad %d -as %d: ambient %+.1f %%, leak tests %.1f vs %.1f",
                 set, ab, aa, ar, ad, as, 100*(ours - amb)/amb, our_leaks, leaks);
    }
    CHECK(rows >= 13);
    free(txt);
}

/* ---- the rest ------------------------------------------------------------ */

/* Refused samples (spec §5.3): some refused -> the value is used but no
** record is kept, so the same point samples again; all refused -> -av. */
TEST(ambient_refused_samples)
{
    TrcROpts o;
    opts(&o, 1, .2, 64, 512, 128, 1e-4);
    o.av[0] = o.av[1] = o.av[2] = .125;
    TrcAmb *a = new_amb(t, &o, 20);
    if (!a)
        return;
    TrcRng rng;
    trc_rng_seed(&rng, 2, 1);
    Scene s = { .kind = SKY, .rweight = 1, .lw = 1e-4, .refuse_east = 1 };
    double p[3] = { 1, 1, 0 }, n[3] = { 0, 0, 1 }, c[3] = { .5, .5, .5 };
    for (int k = 0; k < 2; k++) {
        double acol[3] = { 0 };
        trc_amb_multambient(a, &rng, c, p, n, 1, ray_fn, leak_fn, &s, acol);
        CHECK(acol[0] > .1 && acol[0] < .4);    /* about half the sky's .5 */
    }
    TrcAmbStats st;
    trc_amb_stats(a, &st);
    CHECK_EQ_INT(st.records, 0);
    CHECK_EQ_INT(st.hemispheres, 2);
    CHECK_EQ_INT(s.traced + s.refused, 2*529);  /* no super-samples either */
    /* a ray too weak for any sample: .5 * 1e-4 < -lw */
    double acol[3] = { 0 };
    s.refuse_east = 0;
    s.rweight = 1e-4;
    trc_amb_multambient(a, &rng, c, p, n, s.rweight, ray_fn, leak_fn, &s, acol);
    CHECK_NEAR(acol[0], .5*.125, 1e-12);
    trc_amb_free(a);
}

/* -aw 1 with -av .1: once a record (of value 1.1) exists, the constant is
** the log-average of .1 and the record's value reflected at 0.5. */
TEST(ambient_av_averaging)
{
    TrcROpts o;
    opts(&o, 1, .2, 64, 64, 0, 1e-4);
    o.av[0] = o.av[1] = o.av[2] = .1;
    o.aw = 1;
    TrcAmb *a = new_amb(t, &o, 20);
    if (!a)
        return;
    TrcRng rng;
    trc_rng_seed(&rng, 1, 1);
    Scene s = { .kind = SKY, .rweight = 1, .lw = 1e-4, .amb = a, .rng = &rng,
                .nest = 1, .nestcoef = 1 };
    double p[3] = { 0, 0, 0 }, n[3] = { 0, 0, 1 }, c[3] = { 1, 1, 1 }, acol[3] = { 0 };
    trc_amb_multambient(a, &rng, c, p, n, 1, ray_fn, NULL, &s, acol);
    /* each sample saw 1 + .1 (sky plus the constant for its hit): the record is 1.1 */
    CHECK_NEAR(acol[0], 1.1, 1e-9);
    s.nest = 0;
    TrcAmbStats st;
    trc_amb_stats(a, &st);
    CHECK_EQ_INT(st.records, 1);
    /* at depth >= -ab the constant is now averaged with the record */
    TrcROpts o0 = o;
    (void)o0;
    double b[3] = { 0 };
    s.nest = 1;
    double far[3] = { 5, 5, 0 };
    trc_amb_multambient(a, &rng, c, far, n, 1, ray_fn, NULL, &s, b);
    double want = 1 + exp((log(.1) + log(1.1) + log(.5)) / 2);
    CHECK_NEAR(b[0], want, 1e-6);
    trc_amb_free(a);
}

/* The same seed and call order give the same cache; -ad has a limit. */
TEST(ambient_deterministic_and_af)
{
    long rays[2], recs[2];
    for (int run = 0; run < 2; run++) {
        TrcROpts o;
        opts(&o, 1, .1, 256, 256, 64, 1e-4);
        TrcAmb *a = new_amb(t, &o, 20);
        if (!a)
            return;
        TrcRng rng;
        trc_rng_seed(&rng, 42, 9);
        Scene s = { .kind = ROOM, .rweight = 1, .lw = 1e-4 };
        for (int j = 0; j < 60; j++) {
            double p[3] = { 0.1 + 0.097*j, 0.3 + 0.071*j, 0 }, n[3] = { 0, 0, 1 },
                   c[3] = { .5, .5, .5 }, acol[3] = { 0 };
            trc_amb_multambient(a, &rng, c, p, n, 1, ray_fn, leak_fn, &s, acol);
        }
        TrcAmbStats st;
        trc_amb_stats(a, &st);
        rays[run] = s.traced;
        recs[run] = st.records;
        trc_amb_free(a);
    }
    CHECK_EQ_INT(rays[0], rays[1]);
    CHECK_EQ_INT(recs[0], recs[1]);
    CHECK(recs[0] > 1 && recs[0] < 60);
    tst_note(t, "room floor, 60 points: %ld records, %ld rays", recs[0], rays[0]);

    TrcROpts o;
    RcErr err = { 0 };
    double org[3] = { 0, 0, 0 };
    opts(&o, 1, .1, 256, 256, 64, 1e-4);
    o.ad = 1 << 30;
    CHECK(trc_amb_new(&o, org, 10, &err) == NULL);
}

/* ---- ambient files ------------------------------------------------------- */

/* Runs the first 30 "near" points of the room through cache a: rays traced. */
static long near30(TrcAmb *a, uint64_t seed)
{
    static double pts[30][3];
    int np = ref_points("near30", pts, 30);
    return room_run(a, seed, (const double (*)[3])pts, np);
}

/* The -af experiment of test/ref/ambient.sh: a file Radiance wrote loads
** whole, and the points that made it then need no new rays, as in
** rtrace's second run. */
TEST(ambient_file_from_radiance)
{
    size_t len;
    char *txt = tst_slurp("test/ref/ambient.txt", &len);
    long first = -1, second = -1, size = -1;
    for (char *l = txt ? strtok(txt, "\n") : NULL; l; l = strtok(NULL, "\n"))
        if (!strncmp(l, "ambfile |", 9))
            sscanf(l + 9, "%ld | %ld | %ld", &first, &second, &size);
    free(txt);
    char *amb = tst_slurp("test/ref/ambient.amb", &len);
    free(amb);
    if (first < 0 || !amb) {
        tst_skip(t, "test/ref/ambient.txt or ambient.amb not present");
        return;
    }
    CHECK_EQ_INT((long)len, size);
    TrcROpts o;
    opts(&o, 1, .2, 16, 256, 0, 1e-4);
    strcpy(o.af, "test/ref/ambient.amb");
    double cube_org[3] = { -9.99999999962e-06, -0.50001, -1.50001 };
    RcErr err = { 0 };
    TrcAmb *a = trc_amb_new(&o, cube_org, 6.00002, &err);
    if (!a) {
        FAILF("%s: %s", err.file, err.msg);
        return;
    }
    TrcAmbStats st;
    trc_amb_stats(a, &st);
    CHECK_EQ_INT(st.loaded, first / 256);       /* 16 x 16 rays a record */
    CHECK_EQ_INT(near30(a, 1), second);
    CHECK_EQ_INT(trc_amb_close(a, &err), 0);
    trc_amb_free(a);
    /* without the file the same points cost what rtrace's first run did */
    o.af[0] = 0;
    a = trc_amb_new(&o, cube_org, 6.00002, &err);
    long fresh = a ? near30(a, 1) : -1;
    CHECK(fabs((double)fresh - first) <= 0.2*first);
    tst_note(t, "first run %ld rays (rtrace %ld), %lld records loaded", fresh, first,
             (long long)st.loaded);
    trc_amb_free(a);
}

/* Our own file read back gives the same cache; bad files fail with the
** file's name, a torn last record is dropped with a warning. */
TEST(ambient_file_roundtrip_and_errors)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/room.amb", tst_tmpdir());
    remove(path);
    TrcROpts o;
    opts(&o, 1, .2, 16, 256, 0, 1e-4);
    snprintf(o.af, sizeof o.af, "%s", path);
    double cube_org[3] = { -9.99999999962e-06, -0.50001, -1.50001 };
    RcErr err = { 0 };
    TrcAmb *a = trc_amb_new(&o, cube_org, 6.00002, &err);
    if (!a) {
        FAILF("%s", err.msg);
        return;
    }
    trc_amb_append_file(a, 1);
    CHECK(near30(a, 4) > 0);
    TrcAmbStats st;
    trc_amb_stats(a, &st);
    CHECK_EQ_INT(trc_amb_close(a, &err), 0);
    trc_amb_free(a);
    a = trc_amb_new(&o, cube_org, 6.00002, &err);
    if (!a) {
        FAILF("reading our own file: %s", err.msg);
        return;
    }
    TrcAmbStats st2;
    trc_amb_stats(a, &st2);
    CHECK_EQ_INT(st2.loaded, st.records);
    CHECK_EQ_INT(near30(a, 5), 0);
    trc_amb_free(a);

    /* a torn last record */
    size_t len;
    char *bytes = tst_slurp(path, &len);
    if (!bytes) {
        FAILF("cannot read %s back", path);
        return;
    }
    FILE *fp = fopen(path, "wb");
    fwrite(bytes, 1, len - 10, fp);
    fclose(fp);
    long nw = rc_nwarnings;
    rc_set_warnings(0);
    a = trc_amb_new(&o, cube_org, 6.00002, &err);
    rc_set_warnings(1);
    CHECK(a != NULL && rc_nwarnings == nw + 1);
    if (a) {
        trc_amb_stats(a, &st2);
        CHECK_EQ_INT(st2.loaded, st.records - 1);
        trc_amb_free(a);
    }
    /* not an ambient file, no magic number, other colour channels */
    static const char *bad[] = {
        "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n\002\061",
        "#?RADIANCE\nFORMAT=Radiance_ambval\n\n",
        "#?RADIANCE\nNCOMP=6\nFORMAT=Radiance_ambval\n\n\002\061",
        "#?RADIANCE\nno end of header",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fp = fopen(path, "wb");
        fputs(bad[i], fp);
        fclose(fp);
        a = trc_amb_new(&o, cube_org, 6.00002, &err);
        if (a || !strstr(err.file, "room.amb"))
            FAILF("bad file %zu accepted (or no file name in the error)", i);
        trc_amb_free(a);
    }
    /* -aa 0: the file is not used (Radiance warns) */
    o.aa = 0;
    rc_set_warnings(0);
    a = trc_amb_new(&o, cube_org, 6.00002, &err);
    rc_set_warnings(1);
    CHECK(a != NULL);
    trc_amb_free(a);
    free(bytes);
}

/* Damaged copies of a Radiance ambient file (bytes changed, cut short)
** load or fail cleanly: never a crash, never a record that breaks the
** cache (the points are looked up afterwards). */
TEST(ambient_file_damaged)
{
    size_t len;
    unsigned char *orig = (unsigned char *)tst_slurp("test/ref/ambient.amb", &len);
    if (!orig) {
        tst_skip(t, "test/ref/ambient.amb not present");
        return;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/damaged.amb", tst_tmpdir());
    uint64_t x = 88172645463325252ull;
    TrcROpts o;
    opts(&o, 1, .2, 16, 256, 0, 1e-4);
    snprintf(o.af, sizeof o.af, "%s", path);
    double cube_org[3] = { -9.99999999962e-06, -0.50001, -1.50001 };
    int loaded = 0, refused = 0;
    rc_set_warnings(0);
    for (int k = 0; k < 300; k++) {
        unsigned char *b = malloc(len);
        memcpy(b, orig, len);
        size_t n = len;
        int nflip = 1 + (int)(rc_rand_uniform(&x) * 4);
        for (int f = 0; f < nflip; f++)
            b[(size_t)(rc_rand_uniform(&x) * len)] = (unsigned char)(rc_rand_uniform(&x) * 256);
        if (k % 5 == 4)
            n = (size_t)(rc_rand_uniform(&x) * len);
        FILE *fp = fopen(path, "wb");
        fwrite(b, 1, n, fp);
        fclose(fp);
        free(b);
        RcErr err = { 0 };
        TrcAmb *a = trc_amb_new(&o, cube_org, 6.00002, &err);
        if (!a) {
            refused++;
            CHECK(err.msg[0] != 0);
            continue;
        }
        loaded++;
        near30(a, (uint64_t)k);
        trc_amb_free(a);
    }
    rc_set_warnings(1);
    free(orig);
    CHECK(loaded > 0);
    tst_note(t, "%d damaged files loaded, %d refused", loaded, refused);
}
