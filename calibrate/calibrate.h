/*
** calibrate.h — the machine constants α and β of the paper's eq 8
** (Cray = αCt + βm̄Ct), fitted by least squares from measured runs, and
** the per-machine calibration file.  Public face of calibrate/.
*/
#ifndef CALIBRATE_H
#define CALIBRATE_H

#include "rad/rc.h"
#include "estimate/estimate.h"
#include "trace/trace.h"

/* One measured run: the estimate's figures and what it cost. */
typedef struct CalRun {
    char   model[64];       /* model or octree name (leave-one-out groups) */
    char   path[512];       /* octree or scene file the run rendered */
    int    ab;              /* -ab of the render */
    int    n;               /* -n of the octree */
    double ct;              /* Ct, eq 7 */
    double mct;             /* m̄Ct, tests per ray predicted */
    double cells;           /* measured cells per ray (0 if unknown) */
    double tests;           /* measured tests per ray (0 if unknown) */
    double rays;            /* rays traced */
    double seconds;         /* wall seconds of the run */
    double spr;             /* seconds per ray = seconds / rays */
    double pred_spr;        /* filled by cal_fit: α Ct + β m̄Ct */
} CalRun;

typedef struct CalFit {
    double alpha, beta;     /* eq 8 constants (seconds) */
    double r2;              /* coefficient of determination of the fit */
    double loo_mape;        /* leave-one-model-out mean abs. % error of spr */
    double a_cells, b_tests;/* the measured-counts form: spr = c + a·cells + b·tests */
    double c_ray;           /* per-ray cost outside the walk (shading, setup) */
    double r2_counts;
    double loo_mape_counts; /* leave-one-model-out error of the counts form */
    int    nruns;
} CalFit;

/* Fit y = a·x1 + b·x2 (no intercept) by least squares over n points;
** weights w (NULL = equal).  Returns 0, or -1 if the system is singular. */
int cal_lsq2(const double *x1, const double *x2, const double *y, const double *w,
             int n, double *a, double *b);

/* Fit α, β (relative errors weighted equally) and fill pred_spr and the
** leave-one-model-out error.  Returns 0 or -1 with err. */
int cal_fit(CalRun *runs, int n, CalFit *fit, RcErr *err);

/* The calibration file: a small JSON object.  Default path:
** $RAYCOST_CALIB, else $XDG_CONFIG_HOME/raycost/calib.json, else
** ~/.config/raycost/calib.json.  cal_load returns 1 if found, 0 if none,
** -1 on a damaged file. */
const char *cal_default_path(char *buf, size_t n);
int cal_save(const char *path, const CalFit *fit, const char *machine, RcErr *err);
int cal_load(const char *path, CalFit *fit, RcErr *err);

/* Read runs.csv (docs/runs-example.csv describes the columns). */
int cal_read_runs_csv(const char *path, CalRun **runs, int *nruns, RcErr *err);

/* ---- predicting a render (predict.c) ---------------------------------- */

/* Trace a coarse grid (at most 32 x 32) of the render's primary rays and
** one diffuse ray from each hit; what they hit feeds est_ray_model(). */
int  cal_probe(const TrcScene *ts, const TrcView *v, int xres, int yres, EstProbe *pr,
               RcErr *err);
void cal_probe_free(EstProbe *pr);

typedef struct CalPrediction {
    EstRayPred rays;            /* rays by kind */
    double spr;                 /* CPU seconds per ray, eq 8 (0: uncalibrated) */
    double cpu_seconds;         /* for the whole render, eq 8 */
    double cells[EST_NKINDS];   /* probe's cells and tests per ray, by kind */
    double tests[EST_NKINDS];
    double probe_cells, probe_tests;    /* per ray, weighted by predicted rays */
    double cpu_seconds_counts;  /* for the whole render, counts form (probe) */
    double rel_err;             /* ± range, relative */
} CalPrediction;

/* Predict a render: rays (with a probe when ts and v are given) and CPU
** seconds with the fit's α, β (fit NULL or empty: rays only). */
int cal_predict(OctTree *t, const EstResult *er, const EstRender *rp, const TrcScene *ts,
                const TrcView *v, const CalFit *fit, CalPrediction *out, RcErr *err);

/* What `raycost trace` prints next to its measured figures. */
typedef struct CalTracePrediction {  /* struct tag used by trace/cli_trace.c */
    CalPrediction pred;
    CalFit fit;
    int    calibrated;          /* a calibration file was found */
    double cpu_seconds;         /* headline: counts form if possible, else eq 8 */
} CalTracePrediction;
/* Estimate t and predict the render about to be made (default
** calibration file). */
int cal_predict_trace(OctTree *t, const TrcScene *ts, const TrcView *v, int xres, int yres,
                      int ab, int ad, int lr, double lw, CalTracePrediction *out, RcErr *err);

/* ---- measured runs (measure.c) ---------------------------------------- */

/* How a calibration run renders. */
typedef struct CalMeasure {
    double scale;               /* model detail (1 = the paper's size) */
    int    xres, yres, ab, ad, lr, nthreads;
} CalMeasure;

/* Generate model `name`, build it with -n n, estimate, render with the
** model's default view, and fill run (CPU seconds, rays, counts). */
int cal_measure_model(const CalMeasure *m, const char *name, int n, CalRun *run, RcErr *err);
/* Parse "-vp ... -vd ..." (Radiance view options) and set the view up. */
int cal_view_parse(TrcView *v, const char *s, RcErr *err);

/* ---- plots (svg.c) ------------------------------------------------------ */

/* One series of a scatter plot (borrowed arrays). */
typedef struct CalSeries {
    const char   *name;
    const double *x, *y;
    int           n;
} CalSeries;

/* Scatter plot to an SVG file: a colour and a least-squares line per
** series; with `diagonal` the axes share a range, y = x is drawn and the
** legend gives R² and the mean absolute percentage error of x against y
** (x = estimate, y = measured); otherwise R² and the slope. */
int cal_svg_scatter(const char *path, const char *title, const char *xlabel,
                    const char *ylabel, const CalSeries *s, int ns, int diagonal,
                    RcErr *err);

/* ---- predicting an rpict render (rpredict.c) ---------------------------- */

/* A full-resolution rpict render predicted from two small passes of the
** ray policy (docs/calibration.md). */
typedef struct CalRpictPred {
    double rays[TRC_NKINDS], total;     /* walks by kind, start-up included */
    double cells, tests;                /* their totals */
    double startup;                     /* start-up walks (any resolution) */
    double samples;                     /* pixel samples traced */
    double records;                     /* ambient records made */
    double potentials;                  /* source samples direct() evaluates */
    double record_growth;               /* b of records ~ pixels^b */
    double pass_pixels[2];              /* the passes' sizes */
    int    exact;                       /* small render: traced, not predicted */
    int    nsources;
    double estimate_seconds;            /* what the prediction took */
    double scene_words;                 /* the scene's objects and their
                                        ** arguments (the start-up reads them) */
    double lookups;                     /* ambient cache lookups */
    double otests[TRC_NOTESTS];         /* the tests by object kind */
    double pixels;                      /* rpict: the picture's (0: rtrace) */
} CalRpictPred;

int cal_rpict_predict(const TrcScene *ts, const TrcROpts *o, CalRpictPred *p, RcErr *err);
/* What a renderer's start-up reads: a word for each object, string and
** real argument (a triangle weighs 10, a sphere 5). */
double cal_scene_words(const RadScene *sc);

/* This machine's constants for rpict: CPU seconds = c0 + the rays of each
** kind times its c_kind (primary, shadow, diffuse, specular and
** transmitted together) + c_cell*cells + c_test*tests + c_record*records
** + c_potential*potentials (source samples direct() evaluates),
** fitted on the user's
** own rpict (rpcalib.c), kept under "rpict_" keys of the calibration file. */
typedef struct CalRpictFit {
    int    ok;
    char   renderer[256];               /* what `rpict -version` said */
    char   machine[256];
    double c0, c_kind[4], c_cell, c_test, c_record, c_potential;
    double loo_mape;                    /* leave-one-model-out error */
    int    nruns;
    double c_word, c_input;             /* rtrace only (else 0): per scene word
                                        ** (start-up) and per input ray (samples) */
    double c_lookup;                    /* rtrace only: per ambient cache lookup */
    double c_instance;                  /* per instance or mesh entered, beyond
                                        ** its test (its ray's transform) */
    double c_pixel;                     /* rpict: per pixel of the picture */
    double c_record_ray;                /* rpict: per hemisphere ray of a record
                                        ** (c_kind[2] prices diffuse rays without
                                        ** a cache) */
} CalRpictFit;

/* The terms of the time fit, in this order: 1, rays of the four kinds,
** cells, tests, records, potentials, scene words, pixel samples or input
** rays, lookups, instances entered, pixels, record rays, then the tests of
** polygons, spheres, cones, rings (counted, not fitted). */
#define CAL_NTERMS 19
/* A prediction's terms (x) and a fit's constants in the same order (c):
** CPU seconds = c . x. */
void cal_rpict_terms(const CalRpictPred *p, double x[CAL_NTERMS]);
void cal_fit_vector(const CalRpictFit *f, double c[CAL_NTERMS]);
void cal_fit_from_vector(CalRpictFit *f, const double c[CAL_NTERMS]);

/* The kinds of c_kind, and a prediction's rays split that way. */
extern const char *const cal_rpict_kind[4];
void cal_rpict_kind_rays(const CalRpictPred *p, double rays[4]);
/* Walks c, times f, into p's rays by kind, cells and tests. */
void cal_pred_add(CalRpictPred *p, const TrcCounts *c, double f);
/* What every prediction (rpict's, rtrace's) ends with: the totals, the
** start-up and the scene from the real pass r, and the time taken since t0. */
void cal_pred_finish(CalRpictPred *p, const TrcScene *ts, const TrcRPResult *r, double t0);
/* 1 loaded, 0 none in the file (or no file), -1 damaged. */
int  cal_rpict_load(const char *path, CalRpictFit *f, RcErr *err);
/* Writes f's keys, keeping the file's other keys. */
int  cal_rpict_save(const char *path, const CalRpictFit *f, RcErr *err);
/* The calibration file's key lines that are the renderers' (rpict != 0:
** "rpict_" and "rtrace_" keys) or the others (the mini tracer's),
** appended to keep as "  \"key\": value,\n" lines. */
void cal_keep_keys(const char *path, int rpict, RcBuf *keep);
/* The same for every key line not starting with prefix ("rtrace_"). */
void cal_keep_keys_except(const char *path, const char *prefix, RcBuf *keep);
/* cal_rpict_load/save for either renderer's keys: name "rpict" or
** "rtrace" (keys "rtrace_c0", ...; the same terms). */
int  cal_renderer_load(const char *path, const char *name, CalRpictFit *f, RcErr *err);
int  cal_renderer_save(const char *path, const char *name, const CalRpictFit *f, RcErr *err);
/* Weighted non-negative least squares: min sum w_i (A_i.x - y_i)^2, x >= 0;
** A is n rows of p (p <= 12).  0, or -1 on bad sizes. */
int  cal_nnls(const double *A, const double *y, const double *w, int n, int p, double *x);
/* `raycost calibrate --rpict PROGRAM ...` (rpcalib.c). */
int  cal_rpict_main(int argc, char **argv);
/* The predicted CPU seconds and a range from the fit's error. */
void cal_rpict_seconds(const CalRpictFit *f, const CalRpictPred *p, double *cpu, double range[2]);

/* ---- predicting an rtrace job (rtpredict.c) ------------------------------ */

/* An rtrace run over n input rays (6 numbers each: origin, direction;
** flushes removed) predicted from two evenly spread samples of them, in
** CalRpictPred's terms (samples = input rays, pass_pixels = the samples'
** sizes, record_growth = b of records ~ rays^b); traced whole when small. */
int cal_rtrace_predict(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt,
                       const double *rays, long n, CalRpictPred *p, RcErr *err);
/* The same job traced whole (exact for the policy), however many rays. */
int cal_rtrace_trace(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt,
                     const double *rays, long n, CalRpictPred *p, RcErr *err);
/* All input rays of fp in rt's input format (flushes dropped, -x/-y's
** limit kept) into *out (rc_alloc'ed, 6 numbers a ray): their number, or
** -1 with err. */
long cal_rtrace_read_rays(FILE *fp, const TrcRTOpts *rt, const char *name, double **out,
                          RcErr *err);
/* `raycost calibrate --rtrace PROGRAM ...` (rtcalib.c): this machine's
** rtrace constants, kept under "rtrace_" keys (CalRpictFit's terms). */
int  cal_rtrace_main(int argc, char **argv);

#endif
