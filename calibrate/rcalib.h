/*
** rcalib.h — private to calibrate/: what `raycost calibrate --rpict` and
** `--rtrace` share (rcalib.c): finding and running the user's renderer
** with the child's CPU seconds from wait4, the built-in models as
** octrees, the non-negative least-squares fit of the time constants with
** its leave-one-model-out error, printing, and keeping the constants in
** the calibration file under the renderer's own keys.  Each renderer adds
** a table (RcalRenderer) saying how it runs a model and reads a job line.
*/
#ifndef CALIBRATE_RCALIB_H
#define CALIBRATE_RCALIB_H

#include "calibrate/calibrate.h"

#define RCAL_MAXRUNS  512
#define RCAL_NPARAM   CAL_NTERMS        /* c0, rays of 4 kinds, cells, tests, records, potentials,
                                ** scene words, input rays, ambient lookups,
                                ** instances entered, tests of polygons,
                                ** spheres, cones, rings */
#define RCAL_MAXWORDS 250       /* words of one command line */

/* One timed run and what the policy says it traced. */
typedef struct RcalRun {
    char   model[64];           /* leave-one-out group: model or octree */
    char   opts[256];           /* the option set, or "line N" of --runs */
    char   input[32];           /* rtrace: "grid", "view" or the points file */
    int    xres, yres;          /* rpict: the picture; rtrace: xres = input rays */
    double seconds;             /* measured CPU seconds */
    double x[RCAL_NPARAM];      /* 1, rays by kind (4), cells, tests, records, potentials,
                                ** scene words, input rays, lookups, instances entered,
                                ** tests by kind (the renderer's first nterms) */
    double rays;
    double pred;                /* the fit's seconds (leave-one-out) */
    double estimate_seconds;    /* what counting it took */
} RcalRun;

/* What a calibration was asked for and where it runs. */
typedef struct RcalJob {
    const char *program, *out, *runs;
    const char *keep;           /* --keep DIR: the models' octrees and inputs stay there */
    int  inputs_only;           /* --inputs DIR: write them there, run nothing */
    const char *models[16];
    int  nmodels, json, quick;
    char prog[1024];            /* the program found */
    char dir[512];              /* scratch directory of the runs */
} RcalJob;

typedef struct RcalRenderer {
    const char *name;           /* "rpict": its option --rpict, its keys rpict_... */
    int  picture;               /* runs have a picture size (else input rays) */
    int  nterms;                /* terms of the fit: RcalRun.x's first nterms */
    const char *runs_form;      /* one --runs line, for messages */
    /* The runs of built-in model `model` (octree file oct, read as t,
    ** scene ts, its default view), appended at runs + *n (at most
    ** RCAL_MAXRUNS). */
    int (*model_runs)(const RcalJob *j, const char *model, const char *oct, const char *view,
                      OctTree *t, const TrcScene *ts, RcalRun *runs, int *n, RcErr *err);
    /* One --runs line's command, w[0] the program's name: r's counts. */
    int (*line_run)(char **w, int nw, RcalRun *r, RcErr *err);
} RcalRenderer;

extern const RcalRenderer rcal_rpict, rcal_rtrace;

/* `raycost calibrate --NAME PROGRAM ...` for renderer R. */
int  rcal_main(const RcalRenderer *R, int argc, char **argv);

/* Split s in place at blanks: the number of words (at most max). */
int  rcal_split_words(char *s, char **w, int max);
/* Run argv (argv[0] a path) with stdin from `in` (NULL: /dev/null) and
** stdout to /dev/null: its CPU seconds (user + system), or -1 with err
** quoting the first line it wrote on stderr. */
double rcal_run_child(char *const *argv, const char *in, RcErr *err);
/* The same, timed three times and the least kept when it is cheap (under
** 2 CPU seconds): the time a calibration takes. */
double rcal_time_child(char *const *argv, const char *in, RcErr *err);
/* A run's x from the policy's counts. */
void rcal_set_counts(RcalRun *r, const CalRpictPred *p);
/* "raycost calibrate: what ...\n" on stderr unless j->json. */
void rcal_progress(const RcalJob *j, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
