/*
** costimg.c — the cost image: what each pixel's rays cost the walk
** (cells entered plus objects tested, all ray kinds), false-coloured on a
** log scale with a legend at the left, the way Radiance's falsecolor
** shows luminance.  Written as PNG (8-bit RGB, stored deflate) or as a
** Radiance picture of the same colours.
**
** The legend spans whole decades, from the one below the cheapest pixel
** that cost anything to the one above the dearest; pixels that cost
** nothing (rays that missed the octree cube) are black.  Small images are
** magnified by a whole factor so the legend's digits fit.
*/
#include "trace/trace.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define LEGEND_W     72         /* legend strip, output pixels */
#define MIN_HEIGHT   192        /* magnify smaller images up to this */
#define MAX_MAGNIFY  8
#define MAX_DECADES  9          /* the legend's lowest decade at most this far down */
#define BAR_X0       4          /* the colour bar inside the legend */
#define BAR_X1       16
#define BAR_TOP      20
#define BAR_BOTTOM   8          /* margin below the bar */

/* ---- the palette: dark blue, blue, green, yellow, red (t in [0,1]) ------ */

static const unsigned char stops[5][3] = {
    { 32, 0, 96 }, { 0, 64, 224 }, { 0, 184, 96 }, { 240, 208, 0 }, { 224, 16, 16 }
};

void trc_cost_palette(double t, unsigned char rgb[3])
{
    double u;
    int i;
    if (!(t > 0))
        t = 0;
    if (t > 1)
        t = 1;
    u = t * 4;
    i = u >= 4 ? 3 : (int)u;
    u -= i;
    for (int c = 0; c < 3; c++)
        rgb[c] = (unsigned char)(stops[i][c] + u * (stops[i + 1][c] - stops[i][c]) + 0.5);
}

/* Where cost c falls on the legend, 0 (lo) .. 1 (hi). */
static double legend_pos(const TrcCostScale *s, double c)
{
    double a = log10(s->lo), b = log10(s->hi);
    return c <= s->lo ? 0 : c >= s->hi ? 1 : (log10(c) - a) / (b - a);
}

void trc_cost_scale(const float *cost, int xres, int yres, TrcCostScale *s)
{
    double minpos = 0;
    memset(s, 0, sizeof *s);
    for (size_t i = 0; i < (size_t)xres * yres; i++) {
        double c = cost[i];
        s->sum += c;
        if (c > s->max)
            s->max = c;
        if (c > 0 && (minpos == 0 || c < minpos))
            minpos = c;
        s->zero += !(c > 0);
    }
    s->lo = minpos > 0 ? pow(10, floor(log10(minpos))) : 1;
    s->hi = s->max > 0 ? pow(10, ceil(log10(s->max))) : 10;
    if (s->hi <= s->lo)
        s->hi = s->lo * 10;
    if (s->hi / s->lo > pow(10, MAX_DECADES))
        s->lo = s->hi / pow(10, MAX_DECADES);
    s->magnify = 1;
    while (yres * s->magnify < MIN_HEIGHT && s->magnify < MAX_MAGNIFY)
        s->magnify++;
    s->legend = LEGEND_W;
    s->width = LEGEND_W + xres * s->magnify;
    s->height = yres * s->magnify;
    if (s->height < MIN_HEIGHT)
        s->height = MIN_HEIGHT;
}

/* ---- a 5x7 font for the legend: digits, k M G, and "cost/px" ------------ */

static const struct Glyph { char c; unsigned char row[7]; } font[] = {
    { '0', { 14, 17, 19, 21, 25, 17, 14 } }, { '1', { 4, 12, 4, 4, 4, 4, 14 } },
    { '2', { 14, 17, 1, 2, 4, 8, 31 } },     { '3', { 31, 2, 4, 2, 1, 17, 14 } },
    { '4', { 2, 6, 10, 18, 31, 2, 2 } },     { '5', { 31, 16, 30, 1, 1, 17, 14 } },
    { '6', { 6, 8, 16, 30, 17, 17, 14 } },   { '7', { 31, 1, 2, 4, 8, 8, 8 } },
    { '8', { 14, 17, 17, 14, 17, 17, 14 } }, { '9', { 14, 17, 17, 15, 1, 2, 12 } },
    { 'k', { 16, 16, 18, 20, 24, 20, 18 } }, { 'M', { 17, 27, 21, 21, 17, 17, 17 } },
    { 'G', { 14, 17, 16, 23, 17, 17, 15 } }, { 'c', { 0, 0, 14, 16, 16, 17, 14 } },
    { 'o', { 0, 0, 14, 17, 17, 17, 14 } },   { 's', { 0, 0, 15, 16, 14, 1, 30 } },
    { 't', { 8, 8, 28, 8, 8, 9, 6 } },       { '/', { 1, 1, 2, 4, 8, 16, 16 } },
    { 'p', { 0, 0, 30, 17, 30, 16, 16 } },   { 'x', { 0, 0, 17, 10, 4, 10, 17 } },
};

typedef struct Canvas {
    unsigned char *rgb;
    int w, h;
} Canvas;

static void put_pixel(Canvas *cv, int x, int y, const unsigned char c[3])
{
    if (x >= 0 && x < cv->w && y >= 0 && y < cv->h)
        memcpy(cv->rgb + 3 * ((size_t)y * cv->w + x), c, 3);
}

static void draw_text(Canvas *cv, int x, int y, const char *s)
{
    static const unsigned char white[3] = { 255, 255, 255 };
    for (; *s; s++, x += 6)
        for (size_t g = 0; g < sizeof font / sizeof font[0]; g++) {
            if (font[g].c != *s)
                continue;
            for (int r = 0; r < 7; r++)
                for (int b = 0; b < 5; b++)
                    if (font[g].row[r] & (16 >> b))
                        put_pixel(cv, x + b, y + r, white);
        }
}

/* 1, 10, 100, 1k ... 100G; legend ends are whole decades. */
static void decade_label(double v, char *buf, size_t n)
{
    static const char unit[] = " kMG";
    int e = (int)floor(log10(v) + 0.5), u = e / 3;
    if (e < 0 || u > 3) {
        snprintf(buf, n, "%d", e);      /* not expected: costs are counts */
        return;
    }
    snprintf(buf, n, "%.0f%.*s", pow(10, e - 3 * u), u > 0, unit + u);
}

static void draw_legend(Canvas *cv, const TrcCostScale *s)
{
    int y0 = BAR_TOP, y1 = cv->h - BAR_BOTTOM, decades;
    unsigned char c[3];
    draw_text(cv, 2, 4, "cost/px");
    for (int y = y0; y < y1; y++) {
        trc_cost_palette((double)(y1 - 1 - y) / (y1 - 1 - y0), c);
        for (int x = BAR_X0; x < BAR_X1; x++)
            put_pixel(cv, x, y, c);
    }
    decades = (int)floor(log10(s->hi / s->lo) + 0.5);
    for (int d = 0; d <= decades; d++) {
        static const unsigned char white[3] = { 255, 255, 255 };
        int y = y1 - 1 - (int)floor((double)d / decades * (y1 - 1 - y0) + 0.5);
        char label[16];
        if (decades > 6 && d % 2 && d != decades)
            continue;               /* room for every other label only */
        for (int x = BAR_X1; x < BAR_X1 + 3; x++)
            put_pixel(cv, x, y, white);
        decade_label(s->lo * pow(10, d), label, sizeof label);
        draw_text(cv, BAR_X1 + 5, y - 3, label);
    }
}

int trc_cost_picture(const float *cost, int xres, int yres, const TrcCostScale *s,
                     unsigned char **out, RcErr *err)
{
    Canvas cv = { NULL, s->width, s->height };
    int m = s->magnify;
    if (!(cv.rgb = rc_calloc((size_t)cv.w * cv.h, 3)))
        return rc_fail(err, NULL, 0, "memory limit reached (cost image)");
    for (int y = 0; y < yres; y++)
        for (int x = 0; x < xres; x++) {
            double v = cost[(size_t)y * xres + x];
            unsigned char c[3] = { 0, 0, 0 };
            if (v > 0)
                trc_cost_palette(legend_pos(s, v), c);
            for (int j = 0; j < m; j++)
                for (int i = 0; i < m; i++)
                    put_pixel(&cv, s->legend + x * m + i, y * m + j, c);
        }
    draw_legend(&cv, s);
    *out = cv.rgb;
    return 0;
}

/* ---- PNG, 8-bit RGB, deflate "stored" blocks (no zlib needed) ----------- */

static uint32_t crc32_update(uint32_t crc, const unsigned char *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        crc ^= b[i];
        for (int k = 0; k < 8; k++)
            crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1)));
    }
    return crc;
}

static void be32(unsigned char *b, uint32_t v)
{
    b[0] = (unsigned char)(v >> 24); b[1] = (unsigned char)(v >> 16);
    b[2] = (unsigned char)(v >> 8);  b[3] = (unsigned char)v;
}

static void chunk(FILE *fp, const char *type, const unsigned char *d, size_t n)
{
    unsigned char b[4];
    uint32_t crc = crc32_update(0xffffffffu, (const unsigned char *)type, 4);
    be32(b, (uint32_t)n);
    fwrite(b, 1, 4, fp);
    fwrite(type, 1, 4, fp);
    if (n)
        fwrite(d, 1, n, fp);
    be32(b, crc32_update(crc, d, n) ^ 0xffffffffu);
    fwrite(b, 1, 4, fp);
}

/* The zlib stream of raw: header, stored blocks of <= 65535 bytes, Adler-32. */
static size_t zlib_stored(const unsigned char *raw, size_t n, unsigned char *d)
{
    size_t o = 0, i = 0;
    uint32_t a = 1, b = 0;
    d[o++] = 0x78;
    d[o++] = 0x01;
    do {
        size_t k = n - i > 65535 ? 65535 : n - i;
        d[o++] = i + k == n;                    /* last block? */
        d[o++] = (unsigned char)k;
        d[o++] = (unsigned char)(k >> 8);
        d[o++] = (unsigned char)~k;
        d[o++] = (unsigned char)(~k >> 8);
        memcpy(d + o, raw + i, k);
        o += k;
        i += k;
    } while (i < n);
    for (i = 0; i < n; i++) {
        a = (a + raw[i]) % 65521;
        b = (b + a) % 65521;
    }
    be32(d + o, b << 16 | a);
    return o + 4;
}

int trc_png_write_rgb8(const unsigned char *rgb, int w, int h, FILE *fp)
{
    size_t row = 1 + (size_t)3 * w, raw = row * h;
    unsigned char *r = rc_alloc(raw), *d = rc_alloc(raw + 5 * (raw / 65535 + 1) + 6);
    unsigned char ihdr[13];
    if (!r || !d) {
        rc_free(r);
        rc_free(d);
        return -1;
    }
    for (int y = 0; y < h; y++) {
        r[row * y] = 0;                         /* filter: none */
        memcpy(r + row * y + 1, rgb + (size_t)3 * w * y, (size_t)3 * w);
    }
    fwrite("\x89PNG\r\n\x1a\n", 1, 8, fp);
    be32(ihdr, (uint32_t)w);
    be32(ihdr + 4, (uint32_t)h);
    ihdr[8] = 8; ihdr[9] = 2; ihdr[10] = ihdr[11] = ihdr[12] = 0;
    chunk(fp, "IHDR", ihdr, 13);
    chunk(fp, "IDAT", d, zlib_stored(r, raw, d));
    chunk(fp, "IEND", NULL, 0);
    rc_free(r);
    rc_free(d);
    return ferror(fp) ? -1 : 0;
}

/* ---- files -------------------------------------------------------------- */

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), k = strlen(ext);
    return n > k && !strcasecmp(path + n - k, ext);
}

int trc_cost_image_type_known(const char *path)
{
    return has_ext(path, ".png") || has_ext(path, ".hdr") || has_ext(path, ".pic");
}

/* The same colours as a Radiance picture: sRGB-ish bytes back to linear
** values, so a viewer at exposure 1 shows the palette. */
static int write_hdr(const unsigned char *rgb, const TrcCostScale *s, FILE *fp,
                     const char *cmdline)
{
    TrcImage img = { s->width, s->height, NULL };
    size_t n = (size_t)s->width * s->height * 3;
    int rc;
    if (!(img.pix = rc_alloc(n * sizeof(float))))
        return -1;
    for (size_t i = 0; i < n; i++)
        img.pix[i] = (float)pow(rgb[i] / 255.0, 2.2);
    rc = trc_hdr_write(&img, fp, NULL, cmdline, 0);
    rc_free(img.pix);
    return rc;
}

int trc_cost_image_fwrite(const float *cost, int xres, int yres, FILE *fp, int hdr,
                          const char *cmdline, TrcCostScale *s, RcErr *err)
{
    unsigned char *rgb;
    int rc;
    trc_cost_scale(cost, xres, yres, s);
    if (trc_cost_picture(cost, xres, yres, s, &rgb, err) < 0)
        return -1;
    rc = hdr ? write_hdr(rgb, s, fp, cmdline) : trc_png_write_rgb8(rgb, s->width, s->height, fp);
    rc_free(rgb);
    return rc < 0 ? rc_fail(err, NULL, 0, "write error (cost image)") : 0;
}

int trc_cost_image_write(const float *cost, int xres, int yres, const char *path,
                         const char *cmdline, TrcCostScale *s, RcErr *err)
{
    FILE *fp;
    int rc;
    if (!trc_cost_image_type_known(path))
        return rc_fail(err, path, 0, "unknown cost image type (use .png, .hdr or .pic)");
    if (!(fp = fopen(path, "wb")))
        return rc_fail(err, path, 0, "cannot write: %s", strerror(errno));
    rc = trc_cost_image_fwrite(cost, xres, yres, fp, !has_ext(path, ".png"), cmdline, s, err);
    if (fclose(fp) != 0 && rc == 0)
        return rc_fail(err, path, 0, "write error");
    if (rc < 0) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err->msg);
        return rc_fail(err, path, 0, "%s", msg);
    }
    return 0;
}

void trc_cost_scale_json(RcBuf *b, const TrcCostScale *s)
{
    rc_buf_printf(b, "{\"quantity\": \"cells+tests per pixel, all ray kinds\", "
                  "\"scale\": \"log10\", \"lo\": %.17g, \"hi\": %.17g, \"sum\": %.17g, "
                  "\"max\": %.17g, \"zero_pixels\": %ld, \"magnify\": %d, \"legend_width\": %d, "
                  "\"width\": %d, \"height\": %d}", s->lo, s->hi, s->sum, s->max, s->zero,
                  s->magnify, s->legend, s->width, s->height);
}

int trc_cost_image_write_file(const float *cost, int xres, int yres, const char *path,
                              RcErr *err)
{
    TrcCostScale s;
    return trc_cost_image_write(cost, xres, yres, path, NULL, &s, err);
}
