/*
** pixsamp.h — rpict's adaptive pixel sampling (spec rpict.md §3.2–3.5):
** the sample grid of -ps, the contrast test of -pt, scanline bars in
** rpict's order, and linear interpolation of the pixels not traced.
** Private to trace/.
*/
#ifndef TRACE_PIXSAMP_H
#define TRACE_PIXSAMP_H

/* Trace pixel (x, y) of the frame, y = 0 the bottom row (rpict's
** numbering), and give its colour; z (may be NULL when depth is not
** asked for) receives the primary ray's distance. */
typedef void (*TrcPixFn)(void *ctx, int x, int y, float col[3], float *z);
/* Rows ylo..yhi (inclusive, bottom-up numbering) of a bar are complete:
** rpict's small-source touch-up runs here.  May be NULL. */
typedef void (*TrcPixBarFn)(void *ctx, int ylo, int yhi);

typedef struct TrcPixParams {
    int    xres, yres;              /* the final resolution */
    int    ps;                      /* -ps, clamped to 1..16 by the caller */
    double pt;                      /* -pt */
    int    zbuf;                    /* -z: depth difference also forces samples */
} TrcPixParams;

/* Fill img (3 floats a pixel, xres*yres, row 0 = the TOP row as files
** store it) by rpict's sampling, calling fn for every traced sample in
** rpict's order (pixel 0 of some rows is traced twice at -ps 1, as rpict
** does).  Returns the number of fn calls, or -1 if memory runs out. */
long trc_pixsamp_frame(const TrcPixParams *p, float *img, TrcPixFn fn,
                       TrcPixBarFn bar, void *ctx);

/* rpict's horizontal and vertical sample steps for -ps P (§3.2). */
int trc_pixsamp_hstep(int ps);
int trc_pixsamp_vstep(int ps);

#endif
