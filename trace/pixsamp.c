/*
** pixsamp.c — rpict's adaptive pixel sampling (spec rpict.md §3.2–3.5).
**
** A frame is worked top-down in bars of vs rows.  Each bar's base line
** is sampled every hs pixels (alternate lines offset by hs/2), the gaps
** are bisected, and then every column of the bar is bisected between
** its two base lines.  A midpoint is traced when the two ends differ by
** more than -pt (or their depths do, with -z), or when the caller's
** "force" count is still positive; otherwise it is interpolated.  The
** force counts are what make a uniform image cost more than its grid:
** each segment hands half of the cuts its neighbour needed to the next
** one, and on the base lines a byte array remembers the cuts of the line
** above (the sample density) for the segment below it.
**
** Everything here follows rpict's arithmetic to the bit (float colours,
** double ratios, C integer division), because a count is only exact if
** every contrast test sees the very numbers rpict saw.
*/
#include <math.h>
#include <string.h>

#include "rad/rc.h"
#include "trace/pixsamp.h"

enum { MAX_PS = 16, MAX_STRAY = 127 };

typedef struct Sampler {
    int            xres, yres;
    double         pt;
    float         *img;         /* 3 floats a pixel, row 0 = top */
    int            zbuf;        /* -z: depths are kept and compared */
    float         *zring;       /* nzrow rows of depth (or NULL) */
    int            nzrow;
    float         *zimg;        /* or the caller's whole depth image */
    unsigned char *dens;        /* sample density, ndens bytes, NULL if hs <= 2 */
    int            ndens;
    int            stray;       /* what the read one past dens[] gives */
    int           *nc;          /* fill_scanline's call counter */
    TrcPixFn       fn;
    void          *ctx;
    long           ncall;
} Sampler;

static int clamp_ps(int ps)
{
    return ps < 1 ? 1 : ps > MAX_PS ? MAX_PS : ps;
}

int trc_pixsamp_hstep(int ps)
{
    return (clamp_ps(ps) * 140 + 49) / 99;
}

int trc_pixsamp_vstep(int ps)
{
    return (clamp_ps(ps) * 99 + 70) / 140;
}

/* Pixel (x, y) in rpict's numbering (y = 0 the bottom row). */
static float *color_at(const Sampler *s, int x, int y)
{
    return s->img + ((size_t)(s->yres - 1 - y) * (size_t)s->xres + (size_t)x) * 3;
}

/* Depth of pixel (x, y), NULL without -z.  Unless the caller gave a depth
** image, rows are kept for one bar only: a bar spans at most nzrow
** consecutive rows, so y modulo nzrow never collides within it. */
static float *depth_at(const Sampler *s, int x, int y)
{
    if (s->zimg)
        return s->zimg + (size_t)(s->yres - 1 - y) * (size_t)s->xres + (size_t)x;
    if (!s->zring)
        return NULL;
    return s->zring + (size_t)(y % s->nzrow) * (size_t)s->xres + (size_t)x;
}

static void trace_pixel(Sampler *s, int x, int y)
{
    s->fn(s->ctx, x, y, color_at(s, x, y), depth_at(s, x, y));
    s->ncall++;
}

/* Radiance's bigdiff: a relative difference above pt in any channel.  The
** differences are float subtractions, as in rpict; the bounds are double. */
static int colors_differ(const float *a, const float *b, double pt)
{
    for (int i = 0; i < 3; i++) {
        float ab = a[i] - b[i], ba = b[i] - a[i];
        if (ab > pt * b[i] || ba > pt * a[i])
            return 1;
    }
    return 0;
}

static int depths_differ(float z0, float z1, double pt)
{
    float dz = z0 - z1, sz = z0 + z1;
    return 2. * fabs(dz) > pt * sz;
}

/* The midpoint m of [0, len] as rpict interpolates it: the far end
** scaled first, the near end scaled into a float, then a float sum.  The
** depth's second term is added in double, and fused: Radiance's cmake
** build compiles with -mfma on Linux and gcc then contracts
** "zline[m] += zline[0]*ratio" into one fma (seen in rpict's code). */
static void interpolate(const Sampler *s, int xm, int ym, int x0, int y0,
                        int x1, int y1, int m, int len)
{
    const float *c0 = color_at(s, x0, y0), *c1 = color_at(s, x1, y1);
    float *cm = color_at(s, xm, ym);
    double ratio = (double)m / len, rest = 1.0 - ratio;
    for (int i = 0; i < 3; i++) {
        float near = (float)(c0[i] * rest);
        cm[i] = (float)(c1[i] * ratio);
        cm[i] += near;
    }
    if (s->zbuf) {
        float *zm = depth_at(s, xm, ym);
        *zm = (float)(*depth_at(s, x1, y1) * ratio);
        *zm = (float)fma(*depth_at(s, x0, y0), rest, *zm);
    }
}

/* rpict's fillsample: the segment from (x, y) over len pixels along
** (dx, dy), both ends known.  Returns the pixels it traced. */
static int subdivide(Sampler *s, int x, int y, int dx, int dy, int len,
                     int force)
{
    if (len <= 1)
        return 0;
    int m = len / 2, xm = x + m * dx, ym = y + m * dy;
    int x1 = x + len * dx, y1 = y + len * dy;
    int cuts = 0;
    if (force > 0
            || (s->zbuf && depths_differ(*depth_at(s, x, y),
                                          *depth_at(s, x1, y1), s->pt))
            || colors_differ(color_at(s, x, y), color_at(s, x1, y1), s->pt)) {
        trace_pixel(s, xm, ym);
        cuts = 1;
    } else {
        interpolate(s, xm, ym, x, y, x1, y1, m, len);
    }
    cuts += subdivide(s, x, y, dx, dy, m, (force - 1) / 2);
    cuts += subdivide(s, xm, ym, dx, dy, len - m, force / 2);
    return cuts;
}

/* The density byte k; rpict reads one byte past its array on some lines
** (uninitialised heap there; we give the caller's stray value). */
static int density(const Sampler *s, int k)
{
    return k < s->ndens ? s->dens[k] : s->stray;
}

static void set_density(Sampler *s, int k, int v)
{
    if (k < s->ndens)       /* always true: rpict never writes past it */
        s->dens[k] = (unsigned char)v;
}

/* rpict's fillscanline: the base line y, sampled every h pixels. */
static void fill_scanline(Sampler *s, int y, int h)
{
    int odd = ++*s->nc & 1;
    int b = h, bprev = h, k = 0;
    trace_pixel(s, 0, y);
    for (int i = odd ? h : h / 2; i < s->xres - 1 + h; i += h) {
        if (i >= s->xres) {             /* last segment ends at the edge */
            h += s->xres - 1 - i;
            i = s->xres - 1;
        }
        trace_pixel(s, i, y);
        if (s->dens) {
            int d0 = density(s, k), d1 = density(s, k + 1);
            b = d0 > d1 ? d0 : d1;
        }
        if (i <= h)
            b = subdivide(s, 0, y, 1, 0, i, b / 2);
        else
            b = subdivide(s, i - h, y, 1, 0, h, b / 2);
        if (s->dens)
            set_density(s, k++, odd ? bprev : b);
        bprev = b;
    }
    if (s->dens && odd)
        set_density(s, k, bprev);
}

/* rpict's fillscanbar: every column between base lines y and y+n. */
static void fill_bar(Sampler *s, int y, int n)
{
    int b = n;
    for (int i = 0; i < s->xres; i++)
        b = subdivide(s, i, y, 0, 1, n, b / 2);
}

static void run_frame(Sampler *s, int ps, TrcPixBarFn bar)
{
    int hs = trc_pixsamp_hstep(ps), vs = trc_pixsamp_vstep(ps);
    fill_scanline(s, s->yres - 1, hs);
    for (int y = s->yres - 1 - vs; y > -vs; y -= vs) {
        if (y < 0) {                    /* the last bar is shorter */
            vs += y;
            y = 0;
        }
        fill_scanline(s, y, hs);
        fill_bar(s, y, vs);
        if (bar)
            bar(s->ctx, y, y + vs - 1);
    }
}

long trc_pixsamp_frame_ex(const TrcPixParams *p, float *img, TrcPixFn fn,
                          TrcPixBarFn bar, void *ctx, TrcPixState *st)
{
    if (p->xres <= 0 || p->yres <= 0)
        return 0;                       /* rpict: empty picture, no rays */
    int ps = clamp_ps(p->ps), hs = trc_pixsamp_hstep(ps);
    Sampler s = {
        .xres = p->xres, .yres = p->yres, .pt = p->pt, .img = img,
        .nc = &st->nc, .fn = fn, .ctx = ctx,
        .stray = st->stray < 0 ? 0 : st->stray > MAX_STRAY ? MAX_STRAY : st->stray,
    };
    if (hs > 2) {
        s.ndens = p->xres / hs + 2;
        s.dens = rc_alloc((size_t)s.ndens);
        if (!s.dens)
            return -1;
        memset(s.dens, hs, (size_t)s.ndens);
    }
    if (p->zbuf) {
        s.zbuf = 1;
        s.nzrow = trc_pixsamp_vstep(ps) + 1;
        s.zimg = st->zimg;
        if (!s.zimg)
            s.zring = rc_alloc((size_t)s.nzrow * (size_t)p->xres * sizeof(float));
        if (!s.zimg && !s.zring) {
            rc_free(s.dens);
            return -1;
        }
    }
    run_frame(&s, ps, bar);
    rc_free(s.zring);
    rc_free(s.dens);
    return s.ncall;
}

long trc_pixsamp_frame(const TrcPixParams *p, float *img, TrcPixFn fn,
                       TrcPixBarFn bar, void *ctx)
{
    TrcPixState st = { 0, 0, NULL };
    return trc_pixsamp_frame_ex(p, img, fn, bar, ctx, &st);
}

typedef struct KnownImage {
    const float *vals, *zvals;
    int          xres, yres;
} KnownImage;

static void copy_known(void *ctx, int x, int y, float col[3], float *z)
{
    const KnownImage *k = ctx;
    size_t at = (size_t)(k->yres - 1 - y) * (size_t)k->xres + (size_t)x;
    memcpy(col, k->vals + at * 3, 3 * sizeof(float));
    if (z)
        *z = k->zvals ? k->zvals[at] : 0.f;
}

long trc_pixsamp_count(const TrcPixParams *p, const float *vals,
                       const float *zvals, int stray)
{
    if (p->xres <= 0 || p->yres <= 0)
        return 0;
    float *img = rc_alloc((size_t)p->xres * (size_t)p->yres * 3 * sizeof(float));
    if (!img)
        return -1;
    KnownImage k = { vals, zvals, p->xres, p->yres };
    TrcPixState st = { 0, stray, NULL };
    long n = trc_pixsamp_frame_ex(p, img, copy_known, NULL, &k, &st);
    rc_free(img);
    return n;
}
