/*
** mini.h — private to the mini ray tracer of `raycost trace` (view.c,
** shade.c, render.c, hdr.c, cli_trace.c).  The walk itself is trace.h;
** this header is only how the tracer's own files talk to each other.
*/
#ifndef TRACE_MINI_H
#define TRACE_MINI_H

#include <stdint.h>
#include "rad/rc.h"
#include "octree/octree.h"
#include "trace/trace.h"

/* ---- views (view.c) ---------------------------------------------------- */

enum { TRC_VT_PER = 'v', TRC_VT_PAR = 'l' };

typedef struct TrcView {
    int    type;                    /* TRC_VT_PER or TRC_VT_PAR */
    double vp[3], vdir[3], vup[3];  /* as given (vdir normalised by setup) */
    double vdist;                   /* focal distance (length of -vd) */
    double horiz, vert;             /* degrees (perspective) or size (parallel) */
    double hoff, voff;              /* -vs -vl */
    double vfore, vaft;             /* -vo -va */
    /* derived by trc_view_setup() */
    double hvec[3], vvec[3];        /* image plane spanning vectors */
    double hn2, vn2;                /* their squared lengths */
} TrcView;

void trc_view_default(TrcView *v);
/* Try a view option at argv[0] (argc words left).  Returns the number of
** words consumed, 0 if argv[0] is not a view option, -1 on a bad one. */
int  trc_view_option(TrcView *v, int argc, char **argv, RcErr *err);
/* Read a view file: lines with `VIEW=` or starting with rview/rpict/rvu
** options.  Returns 0, or -1 if unreadable or no view in it. */
int  trc_view_file(TrcView *v, const char *path, RcErr *err);
/* Check the view and compute hvec/vvec (Radiance's setview). */
int  trc_view_setup(TrcView *v, RcErr *err);
/* Radiance's viewaspect(): image height over width. */
double trc_view_aspect(const TrcView *v);
/* rpict's resolution rule with -pa 1: shrink *xres or *yres so pixels
** are square. */
void trc_view_resolution(const TrcView *v, int *xres, int *yres);
/* Ray through image point (x, y) in [0,1]^2 (y up).  Returns 0 if the
** point is outside the view, else 1 with org and unit dir filled. */
int  trc_view_ray(const TrcView *v, double x, double y, double org[3], double dir[3]);
/* The ray of pixel (px, py) of an xres x yres image, py counted from the
** top row (row 0 = top, as written to files). */
int  trc_view_pixel_ray(const TrcView *v, int xres, int yres, int px, int py,
                        double org[3], double dir[3]);
/* Where world point p falls in the image ((x, y) in [0,1]^2 when inside;
** Radiance's viewloc).  0 if p is behind a perspective viewer. */
int  trc_view_locate(const TrcView *v, const double p[3], double *x, double *y);
/* " -vtv -vp ... -vl ..." as Radiance prints a view. */
void trc_view_print(const TrcView *v, RcBuf *b);

/* ---- random numbers (render.c) ----------------------------------------- */

/* A small, fast generator (xoshiro256**); one per pixel, seeded from the
** seed and pixel so results do not depend on the thread count. */
typedef struct TrcRng { uint64_t s[4]; } TrcRng;
void   trc_rng_seed(TrcRng *r, uint64_t seed, uint64_t stream);
double trc_rng_uniform(TrcRng *r);       /* [0, 1) */

/* ---- counters ---------------------------------------------------------- */

enum { TRC_K_PRIMARY, TRC_K_SHADOW, TRC_K_DIFFUSE, TRC_K_SPECULAR,
       TRC_K_TRANSMITTED, TRC_NKINDS };
extern const char *const trc_kind_name[TRC_NKINDS];

typedef struct TrcKindCount {
    int64_t rays, cells, fullcells, tests;
} TrcKindCount;

typedef struct TrcCounts {
    TrcKindCount k[TRC_NKINDS];
} TrcCounts;
void trc_counts_add(TrcCounts *into, const TrcCounts *c);

/* ---- shading (shade.c) ------------------------------------------------- */

typedef struct TrcShadeParams {
    int    ab;                      /* -ab: diffuse bounces */
    int    ad;                      /* -ad: rays per diffuse hit */
    int    lr;                      /* -lr: ray depth limit */
    double lw;                      /* weight below which no ray is spawned */
} TrcShadeParams;

/* The walk's scene plus what shading needs: the light sources.  Read-only
** once made, shared by all threads. */
typedef struct TrcStage TrcStage;

TrcStage *trc_stage_new(const TrcScene *ts, const TrcShadeParams *p, RcErr *err);
void      trc_stage_free(TrcStage *st);     /* not the TrcScene */
int       trc_stage_nsources(const TrcStage *st);
/* -dt: Radiance-like source culling (0, the default, tests every source:
** one shadow ray each).  Set before rendering. */
void      trc_stage_set_dt(TrcStage *st, double dt);

/* Per-thread state: the random stream of the current pixel and counters. */
typedef struct TrcShader {
    const TrcStage *st;
    TrcRng    rng;
    TrcCounts cnt;
} TrcShader;

/* Radiance of a primary ray (unit dir). */
void trc_shade_primary(TrcShader *sh, const double org[3], const double dir[3],
                       double col[3]);

/* ---- rendering (render.c) ---------------------------------------------- */

typedef struct TrcRenderParams {
    TrcView view;                   /* set up */
    int     xres, yres;             /* final resolution (after aspect rule) */
    uint64_t seed;
    int     nthreads;               /* 0 = all cores */
    int     quiet;                  /* no progress line */
} TrcRenderParams;

typedef struct TrcImage {
    int    xres, yres;
    float *pix;                     /* 3*xres*yres, row 0 = top */
} TrcImage;

typedef struct TrcRenderResult {
    TrcCounts cnt;
    double    wall, cpu;            /* seconds */
    int       nthreads;
} TrcRenderResult;

/* Row y of the image into pix (3 floats a pixel): each pixel's random
** stream seeded from its position, so rows may be shaded anywhere (threads,
** MPI ranks) and the image stays the same. */
void trc_render_row(TrcShader *sh, const TrcRenderParams *p, int y, float *pix);
int  trc_render(const TrcStage *st, const TrcRenderParams *p, TrcImage *img,
                TrcRenderResult *res, RcErr *err);
void trc_image_free(TrcImage *img);

/* ---- images (hdr.c) ---------------------------------------------------- */

/* Write by extension: .hdr/.pic/.unf (RGBE, run-length encoded unless flat),
** .ppm (P6) or .png (uncompressed), tone-mapped.  `cmdline` goes in the header. */
int  trc_image_write(const TrcImage *img, const char *path, const TrcView *v,
                     const char *cmdline, int flat, RcErr *err);
/* 0 if trc_image_write does not know the file type of path, else non-zero. */
int  trc_image_type_known(const char *path);
int  trc_hdr_write(const TrcImage *img, FILE *fp, const TrcView *v,
                   const char *cmdline, int flat);
int  trc_ppm_write(const TrcImage *img, FILE *fp);
int  trc_png_write(const TrcImage *img, FILE *fp);
void trc_rgbe_from_color(const float c[3], unsigned char rgbe[4]);
void trc_color_from_rgbe(const unsigned char rgbe[4], float c[3]);

#endif
