/*
** t_estimate.c — the paper's cost estimate (estimate/): each formula on
** octrees built by hand, with the expected figures worked out in the
** comments; the sweep against the paper's list algorithm; the CLI on the
** fixtures.
*/
#include "test/tst.h"
#include "estimate/estimate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- hand-built trees --------------------------------------------------- */

typedef struct Hand {
    OctTree t;
    OctNode node[64];
    int32_t set[64];
} Hand;

static void hand_init(Hand *h)
{
    memset(h, 0, sizeof *h);
    h->t.size = 1.0;                    /* the unit cube at the origin */
    h->t.node = h->node;
    h->t.set = h->set;
    h->t.nnode = 1;                     /* root EMPTY until set */
}

/* A FULL leaf holding objects objs[0..n-1]; returns the node word. */
static OctNode hand_set(Hand *h, const int32_t *objs, int n)
{
    size_t at = h->t.nset;
    h->set[at] = n;
    memcpy(h->set + at + 1, objs, (size_t)n * sizeof *objs);
    h->t.nset += (size_t)n + 1;
    return OCT_MAKE(OCT_FULL, at);
}

/* Make node k a TREE of 8 new EMPTY children; returns the first child. */
static uint32_t hand_split(Hand *h, uint32_t k)
{
    uint32_t c = (uint32_t)h->t.nnode;
    for (int i = 0; i < 8; i++)
        h->node[c + i] = OCT_MAKE(OCT_EMPTY, 0);
    h->t.nnode += 8;
    h->node[k] = OCT_MAKE(OCT_TREE, c);
    return c;
}

static EstBox box(double x0, double y0, double z0, double x1, double y1, double z1)
{
    EstBox b = { { x0, y0, z0 }, { x1, y1, z1 } };
    return b;
}

static int run(Tst *t, Hand *h, const EstBox *b, int nb, EstResult *r)
{
    RcErr err;
    EstOptions o;
    est_options_default(&o);
    memset(r, 0, sizeof *r);
    if (est_run_boxes(&h->t, b, nb, &o, r, &err) < 0) {
        char m[1200];
        FAILF("est_run_boxes: %s", rc_err_text(&err, m, sizeof m));
        return -1;
    }
    return 0;
}

/* One full cell, the root, with a box [.25,.75]^3 in the unit cube.
**   k = 1 leaf at h = 0: D = 0 (eq 4), N = 2^0 = 1.
**   Each projection is a .5 x .5 square: Ax = Ay = Az = .25,
**   p = (.25+.25+.25)/(3·1) = .25 (eq 5), p̄ = .25 with either weight.
**   Eq 7 with N = F = 1: sum = 1·p·(1-p)^0 = .25, mid = 1·0·… = 0,
**   tail = 1·(1-p)^1 = .75, Ct = 1 (one cell, whatever p).
**   m̄ = 1 over all and full leaves, m̄Ct = 1; Cray (α = β = 1) = 2. */
TEST(estimate_single_full_cell)
{
    Hand h;
    EstResult r;
    int32_t o0[] = { 0 };
    EstBox b[] = { box(.25, .25, .25, .75, .75, .75) };
    hand_init(&h);
    h.node[0] = hand_set(&h, o0, 1);
    if (run(t, &h, b, 1, &r) < 0)
        return;
    CHECK_EQ_INT(r.leaves, 1);
    CHECK_EQ_INT(r.full, 1);
    CHECK_EQ_INT(r.empty, 0);
    CHECK(r.dbar == 0.0);
    CHECK_NEAR(r.p8, 0.25, 1e-15);
    CHECK_NEAR(r.p4, 0.25, 1e-15);
    CHECK(r.ct.n == 1.0);
    CHECK_NEAR(r.ct.sum, 0.25, 1e-15);
    CHECK(r.ct.mid == 0.0);
    CHECK_NEAR(r.ct.tail, 0.75, 1e-15);
    CHECK_NEAR(r.ct.ct, 1.0, 1e-15);
    CHECK(r.m_all == 1.0 && r.m_full == 1.0);
    CHECK_NEAR(r.mct, 1.0, 1e-15);
    CHECK_NEAR(r.cray, 2.0, 1e-15);
    CHECK_EQ_INT(r.in_tree, 1);
}

/* A balanced tree: the root split once, children 0..3 each hold one
** object whose box covers the child (p = 1), children 4..7 are empty.
**   All 8 leaves at h = 1: D = (8·1·¼)/(8·¼) = 1, N = 2, F = 2.
**   p̄ = (4·1·⅛)/(8·⅛) = .5 (eq 6), and .5 with 4^-h weights too.
**   Eq 7: sum = 1·.5·1 + 2·.5·.5 = 1, mid = 2·(2-2)·… = 0,
**   tail = 2·.5² = .5, Ct = 1.5.
**   m̄ = 4/8 = .5 (1 per full leaf), m̄Ct = .75. */
TEST(estimate_balanced_tree)
{
    Hand h;
    EstResult r;
    EstBox b[4];
    uint32_t c;
    hand_init(&h);
    c = hand_split(&h, 0);
    for (int k = 0; k < 4; k++) {
        int32_t o = k;
        double x = (k & 1) * .5, y = (k >> 1 & 1) * .5;
        h.node[c + k] = hand_set(&h, &o, 1);
        b[k] = box(x, y, 0, x + .5, y + .5, .5);
    }
    if (run(t, &h, b, 4, &r) < 0)
        return;
    CHECK_EQ_INT(r.leaves, 8);
    CHECK_EQ_INT(r.full, 4);
    CHECK_EQ_INT(r.hist[1], 8);
    CHECK(r.dbar == 1.0);
    CHECK(r.p8 == 0.5 && r.p4 == 0.5);
    CHECK(r.ct.n == 2.0);
    CHECK_NEAR(r.ct.sum, 1.0, 1e-15);
    CHECK(r.ct.mid == 0.0);
    CHECK_NEAR(r.ct.tail, 0.5, 1e-15);
    CHECK_NEAR(r.ct.ct, 1.5, 1e-15);
    CHECK(r.m_all == 0.5 && r.m_full == 1.0);
    CHECK_NEAR(r.mct, 0.75, 1e-15);
}

/* An unbalanced tree: root split, its child 0 split again.  Leaves:
** 7 at h = 1 and 8 at h = 2; one object fills leaf (h = 2, child 0).
**   Σ4^-h = 7/4 + 8/16 = 2.25, Σh4^-h = 7/4 + 16/16 = 2.75,
**   D = 2.75/2.25 = 11/9, N = 2^(11/9) ≈ 2.333, F = 2.
**   Σ8^-h = 7/8 + 8/64 = 1 (the volumes), so p̄ = 1·(1/64)/1 = 1/64;
**   with 4^-h weights p̄ = (1/16)/2.25 = 1/36.
**   Eq 7, p = 1/64: sum = p + 2p(1-p), mid = N(N-2)p(1-p)^(N-2),
**   tail = N(1-p)^N.  m̄ = 1/15, 1 per full leaf.
**   m̄ weighted 4^-h (the study's variant): (1/16)/2.25 = 1/36. */
TEST(estimate_unbalanced_depth)
{
    Hand h;
    EstResult r;
    int32_t o0[] = { 0 };
    EstBox b[] = { box(0, 0, 0, .25, .25, .25) };
    uint32_t c, g;
    double p = 1.0 / 64, n = pow(2.0, 11.0 / 9);
    hand_init(&h);
    c = hand_split(&h, 0);
    g = hand_split(&h, c);
    h.node[g] = hand_set(&h, o0, 1);
    if (run(t, &h, b, 1, &r) < 0)
        return;
    CHECK_EQ_INT(r.leaves, 15);
    CHECK_EQ_INT(r.hist[1], 7);
    CHECK_EQ_INT(r.hist[2], 8);
    CHECK_EQ_INT(r.maxdepth, 2);
    CHECK_NEAR(r.dbar, 11.0 / 9, 1e-15);
    CHECK_NEAR(r.p8, 1.0 / 64, 1e-17);
    CHECK_NEAR(r.p4, 1.0 / 36, 1e-17);
    CHECK_NEAR(r.ct.n, n, 1e-14);
    CHECK_NEAR(r.ct.sum, p + 2 * p * (1 - p), 1e-15);
    CHECK_NEAR(r.ct.mid, n * (n - 2) * p * pow(1 - p, n - 2), 1e-15);
    CHECK_NEAR(r.ct.tail, n * pow(1 - p, n), 1e-14);
    CHECK_NEAR(r.m_all, 1.0 / 15, 1e-16);
    CHECK(r.m_full == 1.0);
    CHECK_NEAR(r.m4, 1.0 / 36, 1e-17);
    CHECK_NEAR(r.mct4, r.m4 * r.var[r.method].ct4.ct, 1e-15);
}

/* Two overlapping boxes in the unit cell, A = [0,.5]^3, B = [.25,.75]^3.
**   On every face: A .25 + B .25 - overlap [.25,.5]² .0625 = .4375,
**   so p = 3·.4375/3 = .4375.  The paper's list algorithm agrees. */
TEST(estimate_two_overlapping_boxes)
{
    EstBox b[] = { box(0, 0, 0, .5, .5, .5), box(.25, .25, .25, .75, .75, .75) };
    double org[3] = { 0, 0, 0 }, p = -1, pp = -1;
    EstScratch s = { 0 };
    RcErr err;
    CHECK(est_block_boxes(b, 2, org, 1.0, 0, &s, &p, &err) == 0);
    CHECK(est_block_boxes(b, 2, org, 1.0, EST_PAPER_MAXLIST, &s, &pp, &err) == 0);
    CHECK_NEAR(p, 0.4375, 1e-15);
    CHECK_NEAR(pp, 0.4375, 1e-15);
    est_scratch_free(&s);
}

/* A box covering the cell: [-5,5]^3 clipped to the unit cell is the cell,
** each face fully covered, p = 1.  A single root leaf: N = 1 and
** Ct = 1·1·1 + 0 + 1·0^1 = 1.  A box sticking out on one side,
** [-1,.5]x[.25,.75]x[0,1], clips to [0,.5]x[.25,.75]x[0,1]:
** yz face .5·1, zx face 1·.5, xy face .5·.5 -> p = 1.25/3. */
TEST(estimate_box_covering_cell)
{
    Hand h;
    EstResult r;
    int32_t o0[] = { 0 };
    EstBox b[] = { box(-5, -5, -5, 5, 5, 5) }, c = box(-1, .25, 0, .5, .75, 1);
    double org[3] = { 0, 0, 0 }, p;
    EstScratch s = { 0 };
    RcErr err;
    hand_init(&h);
    h.node[0] = hand_set(&h, o0, 1);
    if (run(t, &h, b, 1, &r) < 0)
        return;
    CHECK(r.p8 == 1.0);
    CHECK(r.ct.sum == 1.0 && r.ct.mid == 0.0 && r.ct.tail == 0.0);
    CHECK(r.ct.ct == 1.0);
    CHECK(est_block_boxes(&c, 1, org, 1.0, 0, &s, &p, &err) == 0);
    CHECK_NEAR(p, 1.25 / 3, 1e-15);
    /* a box that misses the cell, or no box at all, blocks nothing */
    c = box(2, 2, 2, 3, 3, 3);
    CHECK(est_block_boxes(&c, 1, org, 1.0, 0, &s, &p, &err) == 0 && p == 0.0);
    est_box_empty(&c);
    CHECK(est_block_boxes(&c, 1, org, 1.0, 0, &s, &p, &err) == 0 && p == 0.0);
    est_scratch_free(&s);
}

/* Eq 7 by itself.  p = 0: nothing blocks, Ct = N (all tail): D = 2 gives 4.
** p = 1: the first cell blocks, Ct = 1.  D = 1.5, p = .5: N = 2√2, F = 2,
** sum = .5 + 2·.5·.5 = 1, mid = N(N-2)·.5·.5^(N-2), tail = N·.5^N. */
TEST(estimate_ct_formula)
{
    EstCt c;
    RcErr err;
    double n = 2 * sqrt(2.0);
    CHECK(est_ct(2.0, 0.0, &c, &err) == 0 && c.ct == 4.0 && c.sum == 0 && c.mid == 0);
    CHECK(est_ct(3.0, 1.0, &c, &err) == 0 && c.ct == 1.0);
    CHECK(est_ct(1.5, 0.5, &c, &err) == 0);
    CHECK_NEAR(c.n, n, 1e-15);
    CHECK_NEAR(c.sum, 1.0, 1e-15);
    CHECK_NEAR(c.mid, n * (n - 2) * 0.5 * pow(0.5, n - 2), 1e-15);
    CHECK_NEAR(c.tail, n * pow(0.5, n), 1e-15);
    CHECK_NEAR(c.ct, (c.sum + c.mid) + c.tail, 0);
    CHECK(est_ct(-1, 0.5, &c, &err) < 0);
    CHECK(est_ct(1, 1.5, &c, &err) < 0);
    /* deep trees: 2^40 cells are summed until (1-p)^i underflows */
    CHECK(est_ct(40, 0.5, &c, &err) == 0);
    CHECK_NEAR(c.sum, 2.0, 1e-12);      /* Σ i p q^(i-1) -> 1/p */
    CHECK(est_ct(60, 1e-12, &c, &err) < 0);     /* too many to sum: refused */
}

/* Eqs 4 and 6 accumulators alone. */
TEST(estimate_depth_and_mean)
{
    EstDepth d = { 0, 0 };
    EstMean m = { 0, 0, 0, 0 };
    CHECK(est_depth_avg(&d) == 0.0 && est_mean_avg8(&m) == 0.0);
    est_depth_add(&d, 0);               /* w 1,   hw 0   */
    est_depth_add(&d, 2);               /* w 1/16, hw 1/8 */
    CHECK_NEAR(est_depth_avg(&d), (1.0 / 8) / (17.0 / 16), 1e-16);
    est_mean_add(&m, 0, 0.5);           /* 8^0: 1,  4^0: 1 */
    est_mean_add(&m, 1, 1.0);           /* 8^-1: 1/8, 4^-1: 1/4 */
    CHECK_NEAR(est_mean_avg8(&m), (0.5 + 0.125) / 1.125, 1e-16);
    CHECK_NEAR(est_mean_avg4(&m), (0.5 + 0.25) / 1.25, 1e-16);
}

/* ---- sweep vs the paper's algorithm -------------------------------------- */

static unsigned rng_state = 12345;
static double rnd(void)
{
    rng_state = rng_state * 1103515245u + 12345u;
    return (rng_state >> 8) / 16777216.0;
}

/* Coordinates on a 1/16 grid half the time, so edges coincide often. */
static double coord(void)
{
    double x = rnd();
    return rnd() < 0.5 ? floor(x * 16) / 16 : x;
}

TEST(estimate_sweep_vs_paper)
{
    EstScratch s = { 0 };
    RcErr err;
    int trials = 0;
    for (int trial = 0; trial < 2000; trial++) {
        EstRect r[14];
        int n = 1 + (int)(rnd() * 14);
        double a, b;
        for (int i = 0; i < n; i++) {
            double x0 = coord(), x1 = coord(), y0 = coord(), y1 = coord();
            r[i] = (EstRect){ fmin(x0, x1), fmin(y0, y1), fmax(x0, x1), fmax(y0, y1) };
        }
        double c;
        if (est_union_area(r, n, &s, &a, &err) < 0
            || est_union_area_sweep(r, n, &s, &c, &err) < 0) {
            FAILF("union area failed");
            break;
        }
        if (!(fabs(a - c) <= 1e-12 * (1 + fabs(a)))) {
            FAILF("trial %d, %d rects: slabs %.17g sweep %.17g", trial, n, a, c);
            break;
        }
        if (est_union_area_paper(r, n, EST_PAPER_MAXLIST, &b, &err) < 0)
            continue;           /* too many overlaps for the paper's list */
        trials++;
        if (!(fabs(a - b) <= 1e-12 * (1 + fabs(a)))) {
            FAILF("trial %d, %d rects: sweep %.17g paper %.17g", trial, n, a, b);
            break;
        }
        if (!(a >= 0 && a <= 1 + 1e-12))
            FAILF("union area %g outside [0,1]", a);
    }
    CHECK(trials > 1500);
    /* identical squares: union = one square; the paper's list doubles */
    {
        EstRect q[40];
        double a;
        for (int i = 0; i < 40; i++)
            q[i] = (EstRect){ .1, .2, .6, .4 };
        CHECK(est_union_area(q, 40, &s, &a, &err) == 0);
        CHECK_NEAR(a, .5 * .2, 1e-15);
        CHECK(est_union_area_paper(q, 10, EST_PAPER_MAXLIST, &a, &err) == 0);
        CHECK_NEAR(a, .5 * .2, 1e-12);
        CHECK(est_union_area_paper(q, 40, EST_PAPER_MAXLIST, &a, &err) < 0);
        CHECK(strstr(err.msg, "--blocking=box") != NULL);
    }
    est_scratch_free(&s);
}

/* Many boxes in one cell: the sweep stays exact (a checkerboard of
** disjoint squares and a copy of it on top), and agrees with the slab
** method on random sets of up to 16 (the largest the slabs take). */
TEST(estimate_sweep_many)
{
    EstScratch s = { 0 };
    EstRect r[512];
    RcErr err;
    double a;
    int n = 0;
    for (int i = 0; i < 16; i++)
        for (int j = 0; j < 16; j++)
            if ((i + j) % 2 == 0)
                r[n++] = (EstRect){ i / 16.0, j / 16.0, (i + 1) / 16.0, (j + 1) / 16.0 };
    memcpy(r + n, r, (size_t)n * sizeof *r);
    CHECK(est_union_area(r, 2 * n, &s, &a, &err) == 0);
    CHECK_NEAR(a, 0.5, 1e-15);
    for (int trial = 0; trial < 500; trial++) {
        double b, c;
        n = 3 + (int)(rnd() * 14);
        for (int i = 0; i < n; i++) {
            double x0 = coord(), x1 = coord(), y0 = coord(), y1 = coord();
            r[i] = (EstRect){ fmin(x0, x1), fmin(y0, y1), fmax(x0, x1), fmax(y0, y1) };
        }
        CHECK(est_union_area(r, n, &s, &b, &err) == 0);
        CHECK(est_union_area_sweep(r, n, &s, &c, &err) == 0);
        if (!(fabs(b - c) <= 1e-12)) {
            FAILF("trial %d: slabs %.17g, sweep %.17g", trial, b, c);
            break;
        }
    }
    est_scratch_free(&s);
}

/* Damaged trees give errors, not crashes or loops. */
TEST(estimate_malformed_trees)
{
    Hand h;
    EstResult r;
    EstBox b[] = { box(0, 0, 0, 1, 1, 1) };
    RcErr err;
    int32_t o5[] = { 5 };
    hand_init(&h);
    h.node[0] = OCT_MAKE(OCT_TREE, 0);          /* its own child */
    h.t.nnode = 9;
    CHECK(est_run_boxes(&h.t, b, 1, NULL, &r, &err) < 0);
    hand_init(&h);
    h.node[0] = hand_set(&h, o5, 1);            /* object 5 of 1 */
    CHECK(est_run_boxes(&h.t, b, 1, NULL, &r, &err) < 0);
    hand_init(&h);
    h.node[0] = OCT_MAKE(OCT_FULL, 40);         /* set past the end */
    CHECK(est_run_boxes(&h.t, b, 1, NULL, &r, &err) < 0);
    hand_init(&h);
    h.node[0] = OCT_MAKE(3, 0);
    CHECK(est_run_boxes(&h.t, b, 1, NULL, &r, &err) < 0);
}

/* ---- objects: boxes and the surface reading ----------------------------- */

static int32_t add(RadScene *sc, int type, int nf, const double *f)
{
    RcErr err;
    int32_t i = rad_add_object(sc, type, RAD_VOID, "o", 0, NULL, nf, f, &err);
    return i;
}

/* Each object alone in the unit cell: p by boxes (eq 5) and by surface.
**   square [.25,.75]² at z = .5: box flat, only the xy face, .25/3 = 1/12;
**     surface 2·.25/6 = 1/12 — the two agree for a face-parallel polygon.
**   the same square shifted to x in [-.5,.5]: clipped to [0,.5]x[.25,.75],
**     area .25 either way: 1/12 and 1/12.
**   sphere at the centre, r = .25: box .25; surface 4π·.0625/6 = π/24.
**   cylinder (.5,.5,.25)-(.5,.5,.75), r = .1: box .2·.5 + .5·.2 + .2·.2
**     = .24, /3 = .08; surface 2π·.1·.5/6 = π/60.
**   ring at the centre, normal z, radii .1 and .2: box .4·.4/3 = .16/3;
**     surface 2·π(.04 - .01)/6 = π/100.
**   sphere r = .25 centred on the face x = 0: its box clips to
**     [0,.25]x[.25,.75]², faces .5·.5 + .5·.25 + .25·.5 = .5, p = 1/6;
**     half its surface is inside: π/48 up to the 512-point sampling. */
TEST(estimate_surface_reading)
{
    static const double sq[] = { .25, .25, .5, .75, .25, .5, .75, .75, .5, .25, .75, .5 };
    static const double sq2[] = { -.5, .25, .5, .5, .25, .5, .5, .75, .5, -.5, .75, .5 };
    static const double sph[] = { .5, .5, .5, .25 };
    static const double cyl[] = { .5, .5, .25, .5, .5, .75, .1 };
    static const double ring[] = { .5, .5, .5, 0, 0, 1, .1, .2 };
    static const double half[] = { 0, .5, .5, .25 };
    struct { int type, nf; const double *f; double pbox, psurf, tol; } c[] = {
        { RAD_POLYGON, 12, sq, 1.0 / 12, 1.0 / 12, 1e-15 },
        { RAD_POLYGON, 12, sq2, 1.0 / 12, 1.0 / 12, 1e-15 },
        { RAD_SPHERE, 4, sph, .25, M_PI / 24, 1e-15 },
        { RAD_CYLINDER, 7, cyl, .08, M_PI / 60, 1e-15 },
        { RAD_RING, 8, ring, .16 / 3, M_PI / 100, 1e-15 },
        { RAD_SPHERE, 4, half, 1.0 / 6, M_PI / 48, 0.03 * M_PI / 48 },
    };
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        Hand h;
        EstResult r;
        EstBox b;
        RcErr err;
        int32_t o;
        hand_init(&h);
        h.t.scene = rad_scene_new(NULL);
        o = add(h.t.scene, c[k].type, c[k].nf, c[k].f);
        CHECK(o == 0);
        h.node[0] = hand_set(&h, &o, 1);
        CHECK(est_object_box(&h.t, 0, &b, &err) == 0);
        if (run(t, &h, &b, 1, &r) == 0) {
            if (!(fabs(r.p8 - c[k].pbox) <= 1e-15))
                FAILF("case %zu: box p %.17g, expected %.17g", k, r.p8, c[k].pbox);
            if (!(fabs(r.var[EST_M_SURFACE].p8 - c[k].psurf) <= c[k].tol))
                FAILF("case %zu: surface p %.17g, expected %.17g", k,
                      r.var[EST_M_SURFACE].p8, c[k].psurf);
        }
        rad_scene_free(h.t.scene);
    }
}

/* The bounding boxes of the rules.
**   cone (0,0,0)-(1,0,0), radii .5, .25: axis x, so x in [0,1] exactly
**     and y, z within ±.5 (the larger end disk).
**   cylinder (0,0,0)-(1,1,0), r = 1: unit axis (1,1,0)/√2, the disks reach
**     1·sqrt(1 - ½) = √½ along x and y, 1 along z.
**   ring at (1,2,3), normal z, radii 1, 2: the outer disk, ±2 in x, y, 0 in z.
**   sphere (1,1,1) r = -2 (flipped to a bubble): ±2. */
TEST(estimate_object_boxes)
{
    static const double cone[] = { 0, 0, 0, 1, 0, 0, .5, .25 };
    static const double cyl[] = { 0, 0, 0, 1, 1, 0, 1 };
    static const double ring[] = { 1, 2, 3, 0, 0, 1, 1, 2 };
    static const double sph[] = { 1, 1, 1, -2 };
    double s = sqrt(0.5);
    struct { int type, nf; const double *f; double lo[3], hi[3]; } c[] = {
        { RAD_CONE, 8, cone, { 0, -.5, -.5 }, { 1, .5, .5 } },
        { RAD_CYLINDER, 7, cyl, { -s, -s, -1 }, { 1 + s, 1 + s, 1 } },
        { RAD_RING, 8, ring, { -1, 0, 3 }, { 3, 4, 3 } },
        { RAD_SPHERE, 4, sph, { -1, -1, -1 }, { 3, 3, 3 } },
    };
    OctTree tr;
    memset(&tr, 0, sizeof tr);
    tr.scene = rad_scene_new(NULL);
    rc_set_warnings(0);
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        EstBox b;
        RcErr err;
        int32_t o = add(tr.scene, c[k].type, c[k].nf, c[k].f);
        CHECK(est_object_box(&tr, o, &b, &err) == 0);
        for (int a = 0; a < 3; a++)
            if (!(fabs(b.lo[a] - c[k].lo[a]) <= 1e-12 && fabs(b.hi[a] - c[k].hi[a]) <= 1e-12))
                FAILF("case %zu axis %d: [%g, %g], expected [%g, %g]", k, a,
                      b.lo[a], b.hi[a], c[k].lo[a], c[k].hi[a]);
    }
    rc_set_warnings(1);
    rad_scene_free(tr.scene);
}

/* ---- the CLI on the fixtures -------------------------------------------- */

/* A small JSON checker: is the text one valid value?  Enough grammar for
** what we print (objects, arrays, strings, numbers, true/false/null). */
static const char *jws(const char *p)
{
    while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r')
        p++;
    return p;
}

static const char *jvalue(const char *p, int depth);

static const char *jstring(const char *p)
{
    if (*p++ != '"')
        return NULL;
    while (*p && *p != '"') {
        if ((unsigned char)*p < 0x20)
            return NULL;
        if (*p == '\\') {
            p++;
            if (*p == 'u') {
                for (int i = 1; i <= 4; i++)
                    if (!strchr("0123456789abcdefABCDEF", p[i]) || !p[i])
                        return NULL;
                p += 4;
            } else if (!*p || !strchr("\"\\/bfnrt", *p))
                return NULL;
        }
        p++;
    }
    return *p == '"' ? p + 1 : NULL;
}

static const char *jnumber(const char *p)
{
    const char *s = p;
    if (*p == '-')
        p++;
    if (*p == '0')
        p++;
    else if (*p >= '1' && *p <= '9')
        while (*p >= '0' && *p <= '9')
            p++;
    else
        return NULL;
    if (*p == '.') {
        if (!(*++p >= '0' && *p <= '9'))
            return NULL;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!(*p >= '0' && *p <= '9'))
            return NULL;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    return p > s ? p : NULL;
}

static const char *jvalue(const char *p, int depth)
{
    p = jws(p);
    if (depth > 20)
        return NULL;
    if (*p == '{' || *p == '[') {
        char close = *p == '{' ? '}' : ']';
        int obj = *p == '{';
        p = jws(p + 1);
        if (*p == close)
            return p + 1;
        for (;;) {
            if (obj) {
                if ((p = jstring(jws(p))) == NULL)
                    return NULL;
                p = jws(p);
                if (*p++ != ':')
                    return NULL;
            }
            if ((p = jvalue(p, depth + 1)) == NULL)
                return NULL;
            p = jws(p);
            if (*p == close)
                return p + 1;
            if (*p++ != ',')
                return NULL;
        }
    }
    if (*p == '"')
        return jstring(p);
    if (!strncmp(p, "true", 4) || !strncmp(p, "null", 4))
        return p + 4;
    if (!strncmp(p, "false", 5))
        return p + 5;
    return jnumber(p);
}

static int json_ok(const char *s)
{
    const char *e = jvalue(s, 0);
    return e != NULL && *jws(e) == '\0';
}

/* The number under a top-level key (our output has one key per line). */
static int json_get(const char *s, const char *key, double *v)
{
    char pat[80];
    const char *p;
    char *end;
    snprintf(pat, sizeof pat, "\n  \"%s\": ", key);
    if ((p = strstr(s, pat)) == NULL)
        return 0;
    p += strlen(pat);
    if (jnumber(p) == NULL)
        return 0;
    *v = strtod(p, &end);
    return 1;
}

static const char *const json_keys[] = {
    "objects", "leaves", "full_leaves", "depth_avg", "blocking_avg",
    "blocking_avg_area", "Ct", "objects_per_leaf", "objects_per_full_leaf",
    "tests_per_ray", "Cray", "seconds", NULL
};

/* Run estimate on `what` (in directory dir) as text and as JSON; check the
** interface keys and that the figures hang together.  Fills *js (JSON
** text, malloc'ed) if js != NULL. */
static void cli_case(Tst *t, const char *dir, const char *what, char **js)
{
    char cmd[4096], *out = NULL, *err = NULL;
    double v[16];
    int rc;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate -w %s", dir, tst_raycost(), what);
    rc = tst_run(cmd, &out, NULL, &err);
    if (rc != 0 || out == NULL || !strstr(out, "Ct = ") || !strstr(out, "tests per ray"))
        FAILF("%s: exit %d, text report:\n%s\n%s", what, rc, out ? out : "", err ? err : "");
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate -w --json %s", dir, tst_raycost(), what);
    rc = tst_run(cmd, &out, NULL, &err);
    if (rc != 0 || out == NULL || !json_ok(out)) {
        FAILF("%s: exit %d, not one JSON object:\n%s\n%s", what, rc, out ? out : "",
              err ? err : "");
        free(out);
        free(err);
        return;
    }
    for (int k = 0; json_keys[k]; k++)
        if (!json_get(out, json_keys[k], &v[k]))
            FAILF("%s: JSON key '%s' missing or not a number", what, json_keys[k]);
    /* objects leaves full depth p p4 Ct m mfull mCt Cray seconds */
    if (!(v[2] <= v[1] && v[1] >= 1 && v[3] >= 0 && v[4] >= 0 && v[4] <= 1
          && v[5] >= 0 && v[5] <= 1 && v[6] > 0 && v[7] >= 0 && v[8] >= v[7]
          && fabs(v[9] - v[7] * v[6]) <= 1e-9 * (1 + v[9]) && v[11] >= 0))
        FAILF("%s: figures do not hang together:\n%s", what, out);
    if (js)
        *js = out;
    else
        free(out);
    free(err);
}

static const char *const scenes[] = {
    "prims", "office", "balls", "cmds", "chair", "inst", "terrain", NULL
};

/* The directory of fixture file rel (static storage), NULL if absent. */
static const char *fixture_dir(const char *rel)
{
    static char dir[4096];
    const char *p = tst_fixture(rel);
    if (p == NULL)
        return NULL;
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    return dir;
}

TEST(estimate_cli_scenes)
{
    char name[64];
    const char *dir;
    int ran = 0;
    for (int i = 0; scenes[i]; i++) {
        snprintf(name, sizeof name, "scenes/%s.rad", scenes[i]);
        if ((dir = fixture_dir(name)) == NULL) {
            tst_note(t, "skipped %s (absent)", name);
            continue;
        }
        snprintf(name, sizeof name, "%s.rad", scenes[i]);
        cli_case(t, dir, name, NULL);
        ran++;
    }
    /* meshes.rad needs its .rtm files beside it */
    if ((dir = fixture_dir("meshes/land.rtm")) != NULL) {
        cli_case(t, dir, "meshes.rad", NULL);
        ran++;
    } else
        tst_note(t, "skipped meshes/meshes.rad (meshes/land.rtm absent)");
    if (!ran)
        tst_skip(t, "no fixture scenes");
}

/* Every fixture octree.  Each runs in the directory of its scene: the
** unfrozen ones re-read their scene files, inst's instances name
** chair.oct, both relative to the current directory. */
TEST(estimate_cli_octrees)
{
    static const char *const suffix[] = { "", ".n2", ".n4", ".n10", ".n16", ".unfrozen", NULL };
    char name[128], path[4200], dir[4096];
    const char *p, *d;
    int ran = 0;
    for (int i = 0; scenes[i]; i++)
        for (int j = 0; suffix[j]; j++) {
            snprintf(name, sizeof name, "octrees/%s%s.oct", scenes[i], suffix[j]);
            if ((p = tst_fixture(name)) == NULL)
                continue;
            snprintf(path, sizeof path, "'%s'", p);
            snprintf(name, sizeof name, "scenes/%s.rad", scenes[i]);
            if ((d = fixture_dir(name)) == NULL) {
                tst_note(t, "skipped %s (its scene %s is absent)", path, name);
                continue;
            }
            snprintf(dir, sizeof dir, "%s", d);
            cli_case(t, dir, path, NULL);
            ran++;
        }
    for (int j = 0; suffix[j]; j++) {
        snprintf(name, sizeof name, "meshes/meshes%s.oct", suffix[j]);
        if ((p = tst_fixture(name)) == NULL)
            continue;
        snprintf(path, sizeof path, "'%s'", p);     /* before p is reused */
        if ((d = fixture_dir("meshes/land.rtm")) == NULL) {
            tst_note(t, "skipped %s (meshes/land.rtm absent)", name);
            continue;
        }
        snprintf(dir, sizeof dir, "%s", d);
        cli_case(t, dir, path, NULL);
        ran++;
    }
    if (!ran)
        tst_skip(t, "no fixture octrees");
    else
        tst_note(t, "%d octrees estimated", ran);
}

/* The tree built in memory must give the same estimate as real oconv's
** octree of the same scene (the fixture), figure for figure. */
TEST(estimate_cli_built_matches_fixture)
{
    static const char *const keys[] = { "objects", "leaves", "full_leaves", "depth_avg",
                                        "blocking_avg", "Ct", "tests_per_ray", NULL };
    const char *names[] = { "prims", "chair", "cmds", "inst", NULL };
    char dir[4096], rad[128], oct[4200];
    const char *p;
    int ran = 0;
    for (int i = 0; names[i]; i++) {
        char *a = NULL, *b = NULL, n[128];
        snprintf(n, sizeof n, "octrees/%s.oct", names[i]);
        if ((p = tst_fixture(n)) == NULL)
            continue;
        snprintf(oct, sizeof oct, "'%s'", p);
        snprintf(n, sizeof n, "scenes/%s.rad", names[i]);
        if ((p = tst_fixture(n)) == NULL)
            continue;
        snprintf(dir, sizeof dir, "%s", p);
        *strrchr(dir, '/') = '\0';
        snprintf(rad, sizeof rad, "%s.rad", names[i]);
        cli_case(t, dir, rad, &a);
        cli_case(t, dir, oct, &b);
        if (a && b)
            for (int k = 0; keys[k]; k++) {
                double x = -1, y = -2;
                json_get(a, keys[k], &x);
                json_get(b, keys[k], &y);
                if (!(fabs(x - y) <= 1e-9 * (1 + fabs(y))))
                    FAILF("%s: %s built %.12g, from oconv's octree %.12g",
                          names[i], keys[k], x, y);
            }
        free(a);
        free(b);
        ran++;
    }
    if (!ran)
        tst_skip(t, "no scene with its fixture octree");
}

/* Options: -n changes the tree; --blocking=paper agrees with the sweep;
** bad options and inputs are refused with a message. */
TEST(estimate_cli_options)
{
    const char *p = tst_fixture("scenes/prims.rad");
    char dir[4096], cmd[8192], *a = NULL, *b = NULL, *e = NULL;
    double x, y;
    if (p == NULL) {
        tst_skip(t, "scenes/prims.rad absent");
        return;
    }
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    cli_case(t, dir, "-n 2 prims.rad", &a);
    cli_case(t, dir, "-n 2 --blocking=paper prims.rad", &b);
    if (a && b && json_get(a, "blocking_avg", &x) && json_get(b, "blocking_avg", &y))
        CHECK_NEAR(x, y, 1e-12);
    free(a);
    free(b);
    a = b = NULL;
    cli_case(t, dir, "--blocking=area prims.rad", &a);
    if (a)
        CHECK(strstr(a, "\"blocking\": \"area\"") != NULL);
    free(a);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate -h", dir, tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, NULL) == 0);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate --bogus prims.rad", dir, tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, &e) == 2 && e && strstr(e, "unknown option"));
    free(e);
    e = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate no-such-file.rad", dir, tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, &e) == 1 && e && strstr(e, "no-such-file"));
    free(e);
    e = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' estimate -n", dir, tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, &e) == 2);
    free(e);
}

/* --model NAME: the generated scene is estimated (skipped if models/ is
** not built in). */
TEST(estimate_cli_model)
{
    char cmd[4096], *out = NULL, *err = NULL;
    double v;
    int rc;
    snprintf(cmd, sizeof cmd, "'%s' estimate -w --json --model balls --scale 0.2", tst_raycost());
    rc = tst_run(cmd, &out, NULL, &err);
    if (rc != 0 && err && strstr(err, "not built in")) {
        tst_skip(t, "models/ not built in");
    } else if (rc != 0 || !out || !json_ok(out)) {
        FAILF("--model balls: exit %d\n%s\n%s", rc, out ? out : "", err ? err : "");
    } else {
        CHECK(json_get(out, "objects", &v) && v > 10);
        CHECK(strstr(out, "\"model\": \"balls\"") != NULL);
    }
    free(out);
    free(err);
}

/* The calibration file calibrate/ writes: α and β are read from it and
** Cray = αCt + βm̄Ct; a file without them is refused; no file at the
** default place is "none" and α = β = 1. */
TEST(estimate_calibration)
{
    char path[4096], bad[4096], cmd[8192], *out = NULL;
    const char *p = tst_fixture("scenes/prims.rad");
    EstMachine m;
    RcErr err;
    FILE *fp;
    double ct, mct, cray;
    snprintf(path, sizeof path, "%s/calib.json", tst_tmpdir());
    snprintf(bad, sizeof bad, "%s/bad.json", tst_tmpdir());
    fp = fopen(path, "w");
    fprintf(fp, "{\n  \"machine\": \"x\",\n  \"alpha\": 2.5e-07,\n  \"beta\": 4e-08,\n  \"r2\": 0.9\n}\n");
    fclose(fp);
    fp = fopen(bad, "w");
    fprintf(fp, "{ \"alpha\": 1 }\n");
    fclose(fp);
    CHECK(est_load_calibration(path, &m, &err) == 1 && m.have);
    CHECK(m.alpha == 2.5e-07 && m.beta == 4e-08);
    CHECK(est_load_calibration(bad, &m, &err) < 0 && !m.have);
    snprintf(cmd, sizeof cmd, "%s/none.json", tst_tmpdir());
    CHECK(est_load_calibration(cmd, &m, &err) < 0);     /* named but absent: an error */
    if (p == NULL) {
        tst_skip(t, "scenes/prims.rad absent");
        return;
    }
    snprintf(cmd, sizeof cmd, "'%s' estimate -w --json -c '%s' '%s'", tst_raycost(), path, p);
    if (tst_run(cmd, &out, NULL, NULL) != 0 || out == NULL || !json_ok(out)) {
        FAILF("estimate -c: %s", out ? out : "");
    } else if (json_get(out, "Ct", &ct) && json_get(out, "tests_per_ray", &mct)
               && json_get(out, "Cray", &cray)) {
        CHECK_NEAR(cray, 2.5e-07 * ct + 4e-08 * mct, 1e-12 * cray);
        CHECK(strstr(out, "\"calibrated\": true") != NULL);
    } else
        FAILF("estimate -c: keys missing\n%s", out);
    free(out);
    out = NULL;
    snprintf(cmd, sizeof cmd, "RAYCOST_CALIB='%s/none.json' '%s' estimate -w --json '%s'",
             tst_tmpdir(), tst_raycost(), p);
    if (tst_run(cmd, &out, NULL, NULL) == 0 && out && json_get(out, "Ct", &ct)
        && json_get(out, "tests_per_ray", &mct) && json_get(out, "Cray", &cray)) {
        CHECK_NEAR(cray, ct + mct, 1e-12 * cray);
        CHECK(strstr(out, "\"calibrated\": false") != NULL);
    } else
        FAILF("estimate without calibration failed");
    free(out);
}
