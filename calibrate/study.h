/*
** study.h — private to the validation study (`raycost study`, issue 9):
** calibrate/study*.c talk to each other through this header only.
**
** The study builds every scene at several -n, estimates it, measures it
** (a low-resolution render and random rays), and writes docs/study/: a
** CSV, SVG figures and markdown tables.  Each part is one file:
**   study.c        options, the run, the README
**   study_src.c    scene sources (built-in models, fixture scenes) and building
**   study_row.c    one (scene, -n) measurement: estimate, render, random rays
**   study_fig3.c   data.csv, figure 3 and the variant table
**   study_text.c   rewriting scene text record by record (figure 4)
**   study_fig4.c   rays vs lights, rays vs materials
**   study_views.c  the view-point test
**   study_pred.c   issue 7's prediction table
*/
#ifndef CALIBRATE_STUDY_H
#define CALIBRATE_STUDY_H

#include <stdio.h>
#include "calibrate/calibrate.h"

#define STUDY_MAXN    8
#define STUDY_MAXSRC  16

/* Settings of one study run (quick or full). */
typedef struct StudyCfg {
    int    quick;
    int    nthreads;
    double scale;               /* built-in model detail */
    int    nlist[STUDY_MAXN], nn;
    int    tr_res, tr_ad;       /* the low-resolution render: res x res, -ab 1 */
    int    nrandom;             /* random rays per octree */
    int    f4_res, f4_ad;       /* figure 4 renders (-ab 1) */
    int    nfrac;               /* figure 4 material fractions 0..1 */
    int    v_res;               /* view test renders (-ab 0) */
    int    nview_office, nview_crate;
    int    cal_res, cal_ad;     /* calibration runs (-ab 1) */
    int    cal_nlist[4], cal_nn;
    int    pr_res0;             /* prediction render -ab 0 */
    int    pr_res1, pr_ad1;     /* prediction render -ab 1 */
    int    repeats;             /* timed runs repeated, least CPU time kept */
    char   outdir[1024];        /* absolute */
    char   cwd[1024];           /* where the study was started */
} StudyCfg;

/* A scene to study: a built-in model (text generated) or a fixture file
** (read in its directory, so relative instance and !command files work). */
typedef struct StudySrc {
    int    is_model;
    char   name[32];
    char   dir[1024];           /* fixture: its directory (absolute) */
    char   file[64];            /* fixture: its file name in dir */
    char   view[256];           /* Radiance view options */
    RcBuf  text;                /* model: its scene text */
} StudySrc;

/* Find the sources: the five models, then the fixture scenes present. */
int  study_sources(const StudyCfg *c, StudySrc *src, int *nsrc, RcErr *err);
void study_sources_free(StudySrc *src, int nsrc);
/* Enter the source's directory (fixtures) or stay (models); back again. */
int  study_enter(const StudyCfg *c, const StudySrc *s, RcErr *err);
void study_leave(const StudyCfg *c);
/* Build scene text (or the source) into an octree with -n n. */
int  study_build_text(const char *name, const char *text, size_t len, int n,
                      OctTree **t, RcErr *err);
int  study_build(const StudySrc *s, int n, OctTree **t, RcErr *err);
/* Render t: res x res (aspect rule applied), given -ab/-ad. */
int  study_render(OctTree *t, const TrcScene *ts, const char *view, int res, int ab, int ad,
                  int nthreads, TrcRenderResult *res_out, RcErr *err);
/* A view string with -vp/-vd replaced. */
void study_view_at(char *out, size_t n, const double vp[3], const double vd[3],
                   const char *rest);

/* One (scene, -n) point of figure 3. */
typedef struct StudyRow {
    const char *kind;           /* "model" or "scene" */
    char   name[32];
    int    n;
    long   objects, leaves, full;
    double dbar;
    double p8_box, p4_box, p8_area, p4_area;
    double ct8_box, ct4_box, ct8_area, ct4_area;
    double m_all, m_full;
    double m4_all, m4_full;     /* m̄ weighted 4^-h (leaf surface), all / full leaves */
    double est_cpu;
    /* the low-resolution render, all rays and primary rays alone */
    double tr_rays, tr_cells, tr_tests, tr_pcells, tr_ptests, tr_cpu;
    /* random rays */
    double rnd_cells, rnd_tests, rnd_hit;
    /* Radiance's rpict on the fixture octree (render-counts.txt), -ab 1; <0 unknown */
    double rp_cells, rp_tests;
} StudyRow;

int study_row(const StudyCfg *c, const StudySrc *s, int n, StudyRow *row, RcErr *err);
/* Random rays through t: origins uniform in the cube, directions uniform
** on the sphere, fixed seed.  Per-ray means. */
void study_random_rays(const TrcScene *ts, const OctTree *t, int nrays, double *cells,
                       double *tests, double *hit);
/* Radiance's measured counts from render-counts.txt for a fixture at -n. */
void study_radiance_counts(const StudySrc *s, int n, double *cells, double *tests);

/* Estimated figures of a row by variant (figure 3 and the variant table). */
enum { SV_BOX8_ALL, SV_BOX4_ALL, SV_AREA8_ALL, SV_AREA4_ALL,
       SV_BOX8_FULL, SV_BOX4_FULL, SV_AREA8_FULL, SV_AREA4_FULL,
       SV_BOX8_ALL4, SV_BOX4_ALL4, SV_AREA8_ALL4, SV_AREA4_ALL4,
       SV_BOX8_FULL4, SV_BOX4_FULL4, SV_AREA8_FULL4, SV_AREA4_FULL4, SV_N };
extern const char *const study_variant_name[SV_N];
double study_est_cells(const StudyRow *r, int v);
double study_est_tests(const StudyRow *r, int v);

int study_write_csv(const StudyCfg *c, const StudyRow *rows, int nrows, RcErr *err);
int study_fig3(const StudyCfg *c, const StudyRow *rows, int nrows, RcBuf *md, RcErr *err);

/* Scene text rewriting, record by record.  fn sees each record's
** modifier, type and id (and its index among the records) and returns
** the modifier to write, or NULL to drop the record. */
typedef const char *(*StudyEditFn)(void *ctx, long idx, const char *mod, const char *type,
                                   const char *id);
int study_edit_text(const char *in, size_t len, StudyEditFn fn, void *ctx, RcBuf *out,
                    RcErr *err);

int study_fig4(const StudyCfg *c, const StudySrc *src, int nsrc, RcBuf *md, RcErr *err);
int study_views(const StudyCfg *c, const StudySrc *src, int nsrc, RcBuf *md, RcErr *err);
int study_prediction(const StudyCfg *c, RcBuf *md, RcErr *err);

/* What the parts found, for the README's summary (filled as they run). */
typedef struct StudySummary {
    int    have3, have4, havev, havep;
    /* figure 3: MAPE of each variant against the render, all rays */
    double mape_cells[SV_N], mape_tests[SV_N], r2_cells[SV_N], r2_tests[SV_N];
    double mape_cells_rp[SV_N], mape_tests_rp[SV_N];       /* against Radiance */
    double mape_cells_rnd[SV_N], r2_cells_rnd[SV_N];        /* against random rays */
    int    best_cells, best_tests, best_cells_rp, best_tests_rp;
    /* per source: mean signed error of the headline estimate (%) */
    char   name[STUDY_MAXSRC][32];
    double err_cells[STUDY_MAXSRC], err_tests[STUDY_MAXSRC];
    int    nsrc;
    /* figure 4 */
    double light_slope, light_r2, spec_slope, mixed_slope, spec_r2, mixed_r2;
    /* views: mean and variance of cells/ray, all rays */
    double vmean[2], vvar[2];
    /* prediction */
    int    ok_rays, ok8, okc, ncases;
    int    okc_ab[2], ncases_ab[2];     /* counts form, by -ab of the render */
} StudySummary;
StudySummary *study_summary(void);

/* The README's summary of what was found (study_doc.c). */
void study_findings(const StudyCfg *c, RcBuf *md);

/* Helpers. */
double study_mape(const double *est, const double *meas, int n);
double study_r2_line(const double *x, const double *y, int n, double *a, double *b);
int    study_write_file(const StudyCfg *c, const char *name, const RcBuf *b, RcErr *err);
void   study_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
