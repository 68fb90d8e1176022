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
** asked for) receives the primary ray's distance.  Where the jittered
** sample falls (-pj) is the callback's business.  A sample outside the
** view gives colour 0 and z 0 and traces no ray, as rpict's pixvalue. */
typedef void (*TrcPixFn)(void *ctx, int x, int y, float col[3], float *z);
/* Rows ylo..yhi (inclusive, bottom-up numbering) of a bar are complete:
** rpict's small-source touch-up runs here.  May be NULL.  ylo..yhi are the
** rows the bar added (its base line and interior; its top line came with
** the bar before), exactly the rows rpict's drawsources clips to; the
** frame's top row is in no bar, as in rpict.  The callback may change
** those pixels of img: the next bar reads the base line ylo again, as
** rpict's does after its touch-up. */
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

/* What trc_pixsamp_frame_ex takes beyond trc_pixsamp_frame. */
typedef struct TrcPixState {
    int    nc;      /* in/out: rpict's fillscanline call counter, 0 before
                    ** the first frame; rpict never resets it, so a sequence
                    ** of frames passes it on (its parity decides the
                    ** quincunx offset of each base line) */
    int    stray;   /* the byte rpict reads one past its sample-density
                    ** array on some lines (uninitialised heap there, §3.3);
                    ** 0 in trc_pixsamp_frame; clamped to 0..127 (a char) */
    float *zimg;    /* NULL, or with p->zbuf the caller's depth image
                    ** (xres*yres floats, row 0 = top): the sampler keeps
                    ** traced and interpolated depths there instead of in
                    ** its own bar-high rows, so the caller can write
                    ** rpict's -z file and the bar callback can lower a
                    ** depth as rpict's touch-up does */
} TrcPixState;

/* trc_pixsamp_frame with rpict's hidden inputs made explicit. */
long trc_pixsamp_frame_ex(const TrcPixParams *p, float *img, TrcPixFn fn,
                          TrcPixBarFn bar, void *ctx, TrcPixState *st);

/* The number of samples rpict traces for an image known beforehand:
** vals holds its pixels (3 floats each, row 0 = top, as img above) and,
** when p->zbuf is set, zvals their primary distances (1 float each, same
** order; may be NULL otherwise).  A frame of its own (nc from 0).
** Returns the count, or -1 if memory runs out. */
long trc_pixsamp_count(const TrcPixParams *p, const float *vals,
                       const float *zvals, int stray);

/* rpict's horizontal and vertical sample steps for -ps P (§3.2). */
int trc_pixsamp_hstep(int ps);
int trc_pixsamp_vstep(int ps);

#endif
