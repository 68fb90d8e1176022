/*
** t_pixsamp.c — rpict's adaptive pixel sampling against real rpict counts:
** the content-independent minima of uniform images (spec rpict.md §3.5,
** measured with a counting rpict; §10.2 for the black inst.oct frames),
** P = 1's X*Y + floor(Y/2), and value-driven runs where the sampler is fed
** the pixel-centre values the stock rtrace computed for two fixture views
** and must trace exactly as many samples as the counting rpict did on the
** same views (test/data/pixsamp/, made by test/ref/pixsamp.sh).
*/
#include "test/tst.h"
#include "rad/rc.h"
#include "trace/pixsamp.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- callbacks ------------------------------------------------------------ */

typedef struct Probe {
    int    xres, yres;
    float  col[3];          /* what every traced pixel gets */
    int   *ntraced;         /* per pixel (image order, row 0 = top), or NULL */
    long   nbad;            /* calls outside the frame */
    float *img;             /* the frame being filled, for the bar checks */
    int    nbar, next_top;  /* bars seen, row the next bar must end at */
    long   bar_faults;
} Probe;

static void trace_const(void *ctx, int x, int y, float col[3], float *z)
{
    Probe *p = ctx;
    if (x < 0 || x >= p->xres || y < 0 || y >= p->yres) {
        p->nbad++;
        return;
    }
    if (p->ntraced)
        p->ntraced[(p->yres - 1 - y) * p->xres + x]++;
    memcpy(col, p->col, sizeof p->col);
    if (z)
        *z = 1.f;
}

/* Bars must come top-down, cover rows 0..yres-2 once, and arrive with
** their rows and the line above them filled. */
static void bar_check(void *ctx, int ylo, int yhi)
{
    Probe *p = ctx;
    p->nbar++;
    if (yhi != p->next_top || ylo > yhi || ylo < 0)
        p->bar_faults++;
    p->next_top = ylo - 1;
    for (int y = ylo; y <= yhi + 1 && y < p->yres; y++)
        for (int x = 0; x < p->xres; x++)
            if (isnan(p->img[((p->yres - 1 - y) * p->xres + x) * 3]))
                p->bar_faults++;
}

static long uniform_count(int xres, int yres, int ps, float v)
{
    Probe pr = { .xres = xres, .yres = yres, .col = { v, v, v } };
    TrcPixParams p = { xres, yres, ps, .05, 0 };
    float *img = rc_alloc((size_t)xres * yres * 3 * sizeof(float));
    if (!img)
        return -1;
    long n = trc_pixsamp_frame(&p, img, trace_const, NULL, &pr);
    rc_free(img);
    return pr.nbad ? -2 : n;
}

/* ---- uniform images (content-independent) --------------------------------- */

TEST(pixsamp_steps)
{
    /* §3.2's table (integer division of rpict's formulas) */
    static const int hs[17] = { 0, 1, 3, 4, 6, 7, 8, 10, 11, 13, 14, 16, 17, 18, 20, 21, 23 };
    static const int vs[17] = { 0, 1, 1, 2, 3, 4, 4, 5, 6, 6, 7, 8, 8, 9, 10, 11, 11 };
    for (int ps = 1; ps <= 16; ps++) {
        CHECK_EQ_INT(trc_pixsamp_hstep(ps), hs[ps]);
        CHECK_EQ_INT(trc_pixsamp_vstep(ps), vs[ps]);
    }
}

static const int MIN_PS[6] = { 2, 3, 4, 6, 8, 16 };

/* §3.5's minima, measured with a counting rpict.  64x48 at P = 16 is the
** one case where the byte read past the density array matters: stock
** rpict gave 171 there, the sampler with that byte as 0 gives 159. */
TEST(pixsamp_uniform_minima)
{
    static const struct { int x, y; long n[6]; } rows[] = {
        { 512, 512, { 88234, 34047, 15731, 9723, 5191, 2368 } },
        { 256, 190, { 16615, 6621, 3145, 2170, 1246, 751 } },
        { 64, 48, { 1125, 519, 287, 251, 172, 159 } },
    };
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++)
        for (int k = 0; k < 6; k++) {
            long n = uniform_count(rows[r].x, rows[r].y, MIN_PS[k], 0.25f);
            if (n != rows[r].n[k])
                FAILF("%dx%d -ps %d: %ld samples, rpict %ld",
                      rows[r].x, rows[r].y, MIN_PS[k], n, rows[r].n[k]);
        }
}

/* The stock 171 of 64x48 P = 16 is reached by some value of the stray
** byte: the model differs from rpict only there. */
TEST(pixsamp_uniform_stray)
{
    float *vals = rc_alloc(64 * 48 * 3 * sizeof(float));
    if (!vals) {
        FAILF("out of memory");
        return;
    }
    for (int i = 0; i < 64 * 48 * 3; i++)
        vals[i] = 0.5f;
    TrcPixParams p = { 64, 48, 16, .05, 0 };
    int hit = -1;
    for (int s = 0; s <= 127 && hit < 0; s++)
        if (trc_pixsamp_count(&p, vals, NULL, s) == 171)
            hit = s;
    CHECK(hit > 0);
    CHECK_EQ_INT(trc_pixsamp_count(&p, vals, NULL, 0), 159);
    tst_note(t, "64x48 -ps 16: stock 171 = stray byte %d", hit);
    rc_free(vals);
}

/* §10.2: inst.oct has no light sources and -av 0, so every pixel is black
** (two zeros are "no difference"): the counts are the minima again. */
TEST(pixsamp_inst_black)
{
    static const long n512[6] = { 88234, 34047, 15731, 9723, 5191, 2368 };
    for (int k = 0; k < 6; k++)
        CHECK_EQ_INT(uniform_count(512, 512, MIN_PS[k], 0.f), n512[k]);
    CHECK_EQ_INT(uniform_count(64, 48, 1, 0.f), 3096);
}

/* P = 1: every pixel once, pixel 0 once more on base lines of even call
** number (rpict's zig-zag start at hs/2 = 0). */
TEST(pixsamp_ps1)
{
    static const int sizes[][2] = { { 64, 48 }, { 48, 37 }, { 100, 72 }, { 37, 27 },
                                    { 128, 92 }, { 1, 1 }, { 5, 1 }, { 1, 6 }, { 64, 50 } };
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int X = sizes[s][0], Y = sizes[s][1];
        int *nt = calloc((size_t)X * Y, sizeof *nt);
        float *img = rc_alloc((size_t)X * Y * 3 * sizeof(float));
        Probe pr = { .xres = X, .yres = Y, .col = { 1, 2, 3 }, .ntraced = nt };
        TrcPixParams p = { X, Y, 1, .05, 0 };
        long n = trc_pixsamp_frame(&p, img, trace_const, NULL, &pr);
        CHECK_EQ_INT(n, (long)X * Y + Y / 2);
        long wrong = 0;
        for (int r = 0; r < Y; r++)             /* image row r = rpict row Y-1-r, nc = r+1 */
            for (int x = 0; x < X; x++)
                wrong += nt[r * X + x] != ((x == 0 && (r + 1) % 2 == 0) ? 2 : 1);
        CHECK_EQ_INT(wrong, 0);
        CHECK_EQ_INT(pr.nbad, 0);
        free(nt);
        rc_free(img);
    }
    /* the cmds frames of §3.1, measured */
    CHECK_EQ_INT(uniform_count(100, 72, 1, 0.f), 7236);
    CHECK_EQ_INT(uniform_count(37, 27, 1, 0.f), 1012);
    CHECK_EQ_INT(uniform_count(128, 92, 1, 0.f), 11822);
}

/* Structure: at P >= 2 no pixel is traced twice, every pixel gets a value,
** bars come top-down over rows 0..Y-2 with their rows complete. */
TEST(pixsamp_structure)
{
    static const int sizes[][2] = { { 64, 48 }, { 61, 43 }, { 120, 89 }, { 23, 11 } };
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int ps = 2; ps <= 16; ps++) {
            int X = sizes[s][0], Y = sizes[s][1];
            int *nt = calloc((size_t)X * Y, sizeof *nt);
            float *img = rc_alloc((size_t)X * Y * 3 * sizeof(float));
            for (int i = 0; i < X * Y * 3; i++)
                img[i] = NAN;
            Probe pr = { .xres = X, .yres = Y, .col = { .5f, .5f, .5f },
                         .ntraced = nt, .img = img, .next_top = Y - 2 };
            TrcPixParams p = { X, Y, ps, .05, ps & 1 };
            trc_pixsamp_frame(&p, img, trace_const, bar_check, &pr);
            long twice = 0, unset = 0;
            for (int i = 0; i < X * Y; i++) {
                twice += nt[i] > 1;
                unset += isnan(img[3 * i]) || img[3 * i] != .5f;
            }
            if (twice || unset || pr.bar_faults || pr.next_top != -1 || pr.nbad)
                FAILF("%dx%d -ps %d: %ld twice, %ld unset, %ld bar faults, ends at %d",
                      X, Y, ps, twice, unset, pr.bar_faults, pr.next_top);
            free(nt);
            rc_free(img);
        }
}

/* Untraced pixels are interpolated linearly between traced ones: a ramp
** along x with -pt large enough never to trace is reproduced closely. */
static void trace_ramp(void *ctx, int x, int y, float col[3], float *z)
{
    (void)ctx; (void)y;
    col[0] = col[1] = col[2] = 1.f + (float)x;
    if (z)
        *z = 10.f + (float)x;
}

TEST(pixsamp_interpolation)
{
    enum { X = 64, Y = 40 };
    float *img = rc_alloc((size_t)X * Y * 3 * sizeof(float));
    float *zimg = rc_alloc((size_t)X * Y * sizeof(float));
    TrcPixParams p = { X, Y, 4, 1e9, 1 };
    TrcPixState st = { 0, 0, zimg };
    long n = trc_pixsamp_frame_ex(&p, img, trace_ramp, NULL, NULL, &st);
    CHECK(n > 0 && n < X * Y / 4);
    CHECK_EQ_INT(n, trc_pixsamp_frame(&p, img, trace_ramp, NULL, NULL));
    double worst = 0, zworst = 0;
    for (int r = 0; r < Y; r++)
        for (int x = 0; x < X; x++) {
            double d = fabs(img[(r * X + x) * 3] - (1.0 + x));
            double dz = fabs(zimg[r * X + x] - (10.0 + x));
            worst = d > worst ? d : worst;
            zworst = dz > zworst ? dz : zworst;
        }
    CHECK(worst < 1e-4);
    CHECK(zworst < 1e-4);
    rc_free(zimg);
    rc_free(img);
}

TEST(pixsamp_edges)
{
    TrcPixParams p = { 0, 10, 4, .05, 0 };
    CHECK_EQ_INT(trc_pixsamp_frame(&p, NULL, trace_const, NULL, NULL), 0);
    /* out-of-range -ps is clamped as rpict does */
    CHECK_EQ_INT(uniform_count(64, 48, 40, 0.f), uniform_count(64, 48, 16, 0.f));
    CHECK_EQ_INT(uniform_count(64, 48, 0, 0.f), uniform_count(64, 48, 1, 0.f));
    /* nc carries over between frames: 48 rows at -ps 4 take 17 base lines */
    TrcPixState st = { 0, 0, NULL };
    float *img = rc_alloc(64 * 48 * 3 * sizeof(float));
    Probe pr = { .xres = 64, .yres = 48 };
    TrcPixParams q = { 64, 48, 4, .05, 0 };
    trc_pixsamp_frame_ex(&q, img, trace_const, NULL, &pr, &st);
    CHECK_EQ_INT(st.nc, 1 + (48 - 1 + 2) / 3);
    trc_pixsamp_frame_ex(&q, img, trace_const, NULL, &pr, &st);
    CHECK_EQ_INT(st.nc, 2 * 17);
    rc_free(img);
    /* out of memory is reported, not crashed on */
    size_t old = rc_mem_limit();
    rc_set_mem_limit(rc_mem_used() + 8);
    float one[3 * 512];
    TrcPixParams big = { 512, 1, 4, .05, 1 };
    CHECK_EQ_INT(trc_pixsamp_frame(&big, one, trace_const, NULL, &pr), -1);
    rc_set_mem_limit(old);
}

/* ---- value-driven: rtrace's pixel values against rpict's counts ----------- */

typedef struct RefImage {
    int    xres, yres;
    float *vals, *z;
} RefImage;

static float float_of_hex(const char *w, char **end)
{
    uint32_t u = (uint32_t)strtoul(w, end, 16);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* test/data/pixsamp/NAME.txt: '#' lines, "X Y", then per pixel the hex
** bits of R G B and the primary ray's distance, rows top-down. */
static int load_ref(Tst *t, const char *name, RefImage *im)
{
    char rel[64];
    snprintf(rel, sizeof rel, "pixsamp/%s.txt", name);
    const char *path = tst_fixture(rel);
    char *txt = path ? tst_slurp(path, NULL) : NULL;
    if (!txt) {
        tst_skip(t, "%s not present", rel);
        return -1;
    }
    char *s = txt;
    while (*s == '#')
        s = strchr(s, '\n') + 1;
    im->xres = (int)strtol(s, &s, 10);
    im->yres = (int)strtol(s, &s, 10);
    size_t n = (size_t)im->xres * im->yres;
    im->vals = malloc(n * 3 * sizeof(float));
    im->z = malloc(n * sizeof(float));
    for (size_t i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++)
            im->vals[3 * i + c] = float_of_hex(s, &s);
        char *was = s;
        im->z[i] = float_of_hex(s, &s);
        if (s == was) {
            FAILF("%s: pixel %zu of %zu missing", rel, i, n);
            free(txt);
            return -1;
        }
    }
    free(txt);
    return 0;
}

static void copy_ref(void *ctx, int x, int y, float col[3], float *z)
{
    const RefImage *im = ctx;
    size_t at = (size_t)(im->yres - 1 - y) * im->xres + x;
    memcpy(col, im->vals + 3 * at, 3 * sizeof(float));
    *z = im->z[at];
}

/* The same count through trc_pixsamp_frame_ex with a whole depth image. */
static long count_with_zimg(const TrcPixParams *p, const RefImage *im)
{
    size_t n = (size_t)im->xres * im->yres;
    float *img = malloc(n * 3 * sizeof(float)), *zimg = malloc(n * sizeof(float));
    TrcPixState st = { 0, 0, zimg };
    long c = trc_pixsamp_frame_ex(p, img, copy_ref, NULL, (void *)im, &st);
    free(img);
    free(zimg);
    return c;
}

/* Each line of counts.tsv for `name`: the sampler's count must equal the
** counting rpict's primary count minus its start-up walks.  Where rpict
** reads the byte past its density array (the count changes with that
** byte), the stock count must be one the sampler gives for some byte
** value: that byte is uninitialised heap in rpict and varies between runs
** (office 120x89 -ps 8 has given 6 060 = byte 0 and 6 068 = byte >= 6). */
static void check_counts(Tst *t, const char *name)
{
    RefImage im;
    if (load_ref(t, name, &im) < 0)
        return;
    const char *path = tst_fixture("pixsamp/counts.tsv");
    char *txt = path ? tst_slurp(path, NULL) : NULL;
    if (!txt) {
        tst_skip(t, "pixsamp/counts.tsv not present");
        goto out;
    }
    int ncase = 0, nexact = 0;
    for (char *line = strtok(txt, "\n"); line; line = strtok(NULL, "\n")) {
        char sc[32];
        int res, ps, z;
        double pt;
        long primary, start;
        if (sscanf(line, "%31s %d %d %lf %d %ld %ld", sc, &res, &ps, &pt, &z,
                   &primary, &start) != 7 || strcmp(sc, name))
            continue;
        TrcPixParams p = { im.xres, im.yres, ps, pt, z };
        long want = primary - start, got = trc_pixsamp_count(&p, im.vals, im.z, 0);
        ncase++;
        if (z && count_with_zimg(&p, &im) != got)
            FAILF("%s -ps %d -pt %g -z: the caller's depth image changes the count", name, ps, pt);
        if (got == want) {
            nexact++;
            continue;
        }
        int hit = -1;
        for (int s = 1; s <= 127 && hit < 0; s++)
            if (trc_pixsamp_count(&p, im.vals, im.z, s) == want)
                hit = s;
        if (hit < 0)
            FAILF("%s %dx%d -ps %d -pt %g%s: %ld samples, rpict %ld",
                  name, im.xres, im.yres, ps, pt, z ? " -z" : "", got, want);
        else
            tst_note(t, "%s -ps %d -pt %g%s: rpict %ld = stray byte %d (byte 0: %ld)",
                     name, ps, pt, z ? " -z" : "", want, hit, got);
    }
    CHECK(ncase >= 20);
    tst_note(t, "%s %dx%d: %d of %d cases exact with the stray byte 0",
             name, im.xres, im.yres, nexact, ncase);
    free(txt);
out:
    free(im.vals);
    free(im.z);
}

TEST(pixsamp_office)
{
    check_counts(t, "office");
}

TEST(pixsamp_prims)
{
    check_counts(t, "prims");
}

/* ---- the order of the samples --------------------------------------------- */

typedef struct OrderHash {
    const RefImage *im;
    uint64_t        h;
} OrderHash;

static void hash_ref(void *ctx, int x, int y, float col[3], float *z)
{
    OrderHash *o = ctx;
    int32_t xy[2] = { x, y };
    unsigned char b[8];
    for (int i = 0; i < 8; i++)         /* little-endian, as the script packs */
        b[i] = (unsigned char)((uint32_t)xy[i / 4] >> (8 * (i % 4)));
    for (int i = 0; i < 8; i++)
        o->h = (o->h ^ b[i]) * 0x100000001b3ULL;
    copy_ref((void *)o->im, x, y, col, z ? z : &(float){ 0 });
}

/* The sampler must call its tracer for the same pixels in the same order
** as rpict calls pixvalue (a tracer with state, such as an ambient cache
** or a random sequence, depends on it): order.tsv has the count and a
** hash of the (x, y) sequence a logging copy of rpict wrote. */
static void check_order(Tst *t, const char *name)
{
    RefImage im;
    if (load_ref(t, name, &im) < 0)
        return;
    const char *path = tst_fixture("pixsamp/order.tsv");
    char *txt = path ? tst_slurp(path, NULL) : NULL;
    if (!txt) {
        tst_skip(t, "pixsamp/order.tsv not present");
        goto out;
    }
    int ncase = 0;
    size_t n = (size_t)im.xres * im.yres;
    float *img = malloc(n * 3 * sizeof(float));
    for (char *line = strtok(txt, "\n"); line; line = strtok(NULL, "\n")) {
        char sc[32];
        int res, ps, z;
        long want;
        unsigned long long hash;
        if (sscanf(line, "%31s %d %d %d %ld %llx", sc, &res, &ps, &z, &want, &hash) != 6
                || strcmp(sc, name))
            continue;
        ncase++;
        TrcPixParams p = { im.xres, im.yres, ps, .05, z };
        int found = -1;
        long got0 = 0;
        for (int s = 0; s <= 127 && found < 0; s++) {
            OrderHash o = { &im, 0xcbf29ce484222325ULL };
            TrcPixState st = { 0, s, NULL };
            long got = trc_pixsamp_frame_ex(&p, img, hash_ref, NULL, &o, &st);
            if (s == 0)
                got0 = got;
            if (got == want && o.h == hash)
                found = s;
        }
        if (found < 0)
            FAILF("%s -ps %d%s: samples or their order differ from rpict's (%ld vs %ld)",
                  name, ps, z ? " -z" : "", got0, want);
        else if (found > 0)
            tst_note(t, "%s -ps %d%s: rpict's order = stray byte %d", name, ps,
                     z ? " -z" : "", found);
    }
    CHECK(ncase >= 4);
    free(img);
    free(txt);
out:
    free(im.vals);
    free(im.z);
}

TEST(pixsamp_order)
{
    check_order(t, "office");
    check_order(t, "prims");
}
