/*
** hdr.c — images out: Radiance RGBE pictures (.hdr, .pic; run-length
** encoded scanlines, or flat with -flat / .unf) with the usual header and a
** VIEW= line, and binary PPM (P6) or PNG (uncompressed), tone-mapped for a
** quick look.
*/
#include "trace/trace.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

void trc_rgbe_from_color(const float c[3], unsigned char rgbe[4])
{
    double v = c[0];
    int e;
    if (c[1] > v) v = c[1];
    if (c[2] > v) v = c[2];
    if (!(v > 1e-32)) {
        memset(rgbe, 0, 4);
        return;
    }
    v = frexp(v, &e) * 256.0 / v;
    for (int i = 0; i < 3; i++)
        rgbe[i] = c[i] > 0 ? (unsigned char)(c[i] * v) : 0;
    rgbe[3] = (unsigned char)(e + 128);
}

void trc_color_from_rgbe(const unsigned char rgbe[4], float c[3])
{
    if (!rgbe[3]) {
        c[0] = c[1] = c[2] = 0;
        return;
    }
    double f = ldexp(1.0, (int)rgbe[3] - (128 + 8));
    for (int i = 0; i < 3; i++)
        c[i] = (float)((rgbe[i] + 0.5) * f);
}

/* One component of a scanline, run-length encoded (runs of >= 4 equal
** bytes as 128+n, n <= 127; other bytes in literal blocks of <= 128). */
static void put_component(FILE *fp, const unsigned char *b, int n)
{
    int i = 0;
    while (i < n) {
        int run = 1, beg;
        /* find the next run of at least 4 */
        for (beg = i; beg < n; beg += run) {
            run = 1;
            while (beg + run < n && run < 127 && b[beg + run] == b[beg])
                run++;
            if (run >= 4)
                break;
        }
        while (i < beg) {                       /* literals before it */
            int k = beg - i > 128 ? 128 : beg - i;
            putc(k, fp);
            fwrite(b + i, 1, (size_t)k, fp);
            i += k;
        }
        if (beg < n) {
            putc(128 + run, fp);
            putc(b[beg], fp);
            i = beg + run;
        }
    }
}

static void put_scanline(FILE *fp, const unsigned char *rgbe, int w, unsigned char *tmp,
                         int flat)
{
    if (flat || w < 8 || w > 0x7fff) {
        fwrite(rgbe, 4, (size_t)w, fp);
        return;
    }
    putc(2, fp);
    putc(2, fp);
    putc(w >> 8, fp);
    putc(w & 0xff, fp);
    for (int c = 0; c < 4; c++) {
        for (int x = 0; x < w; x++)
            tmp[x] = rgbe[4*x + c];
        put_component(fp, tmp, w);
    }
}

int trc_hdr_write(const TrcImage *img, FILE *fp, const TrcView *v, const char *cmdline,
                  int flat)
{
    RcBuf vb = { 0 };
    unsigned char *line = rc_alloc((size_t)img->xres * 5);
    if (!line)
        return -1;
    fputs("#?RADIANCE\n", fp);
    if (cmdline && *cmdline)
        fprintf(fp, "%s\n", cmdline);
    fputs("SOFTWARE= raycost trace\n", fp);
    if (v) {
        trc_view_print(v, &vb);
        if (vb.s)
            fprintf(fp, "VIEW=%s\n", vb.s);
        rc_buf_free(&vb);
    }
    fputs("FORMAT=32-bit_rle_rgbe\n\n", fp);
    fprintf(fp, "-Y %d +X %d\n", img->yres, img->xres);
    for (int y = 0; y < img->yres; y++) {
        const float *row = img->pix + (size_t)3 * y * img->xres;
        for (int x = 0; x < img->xres; x++)
            trc_rgbe_from_color(row + 3*x, line + 4*x);
        put_scanline(fp, line, img->xres, line + 4 * (size_t)img->xres, flat);
    }
    rc_free(line);
    return ferror(fp) ? -1 : 0;
}

/* Tone mapping for the PPM: scale so the log-average luminance of the lit
** pixels maps to 0.18 (Reinhard's key value), clip, gamma 2.2. */
static double ppm_scale(const TrcImage *img)
{
    double sum = 0;
    long n = 0;
    for (size_t i = 0; i < (size_t)img->xres * img->yres; i++) {
        const float *c = img->pix + 3*i;
        double lum = 0.265*c[0] + 0.670*c[1] + 0.065*c[2];
        if (lum > 1e-9) {
            sum += log(lum);
            n++;
        }
    }
    return n ? 0.18 / exp(sum / n) : 1.0;
}

int trc_ppm_write(const TrcImage *img, FILE *fp)
{
    double s = ppm_scale(img);
    fprintf(fp, "P6\n%d %d\n255\n", img->xres, img->yres);
    for (size_t i = 0; i < (size_t)img->xres * img->yres * 3; i++) {
        double v = img->pix[i] * s;
        v = v <= 0 ? 0 : v >= 1 ? 1 : pow(v, 1 / 2.2);
        putc((int)(v * 255 + 0.5), fp);
    }
    return ferror(fp) ? -1 : 0;
}

/* ---- PNG: tone-mapped like the PPM, written by trc_png_write_rgb8 ---- */

int trc_png_write(const TrcImage *img, FILE *fp)
{
    size_t n = (size_t)3 * img->xres * img->yres;
    unsigned char *rgb = rc_alloc(n ? n : 1);
    double s = ppm_scale(img);
    int rc;
    if (!rgb)
        return -1;
    for (size_t i = 0; i < n; i++) {
        double v = img->pix[i] * s;
        v = v <= 0 ? 0 : v >= 1 ? 1 : pow(v, 1 / 2.2);
        rgb[i] = (unsigned char)(v * 255 + 0.5);
    }
    rc = trc_png_write_rgb8(rgb, img->xres, img->yres, fp);
    rc_free(rgb);
    return rc;
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), k = strlen(ext);
    return n > k && !strcasecmp(path + n - k, ext);
}

int trc_image_type_known(const char *path)
{
    return has_ext(path, ".ppm") || has_ext(path, ".png") || has_ext(path, ".hdr") ||
           has_ext(path, ".pic") || has_ext(path, ".unf");
}

int trc_image_write(const TrcImage *img, const char *path, const TrcView *v,
                    const char *cmdline, int flat, RcErr *err)
{
    int ppm = has_ext(path, ".ppm"), rc;
    FILE *fp;
    if (!trc_image_type_known(path))
        return rc_fail(err, path, 0, "unknown image type (use .hdr, .pic, .unf, .ppm or .png)");
    if (!(fp = fopen(path, "wb")))
        return rc_fail(err, path, 0, "cannot write: %s", strerror(errno));
    rc = ppm ? trc_ppm_write(img, fp)
       : has_ext(path, ".png") ? trc_png_write(img, fp)
       : trc_hdr_write(img, fp, v, cmdline, flat || has_ext(path, ".unf"));
    if (fclose(fp) != 0 || rc < 0)
        return rc_fail(err, path, 0, "write error");
    return 0;
}
