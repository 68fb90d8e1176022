/*
** render.h — private to `raycost estimate`: the render prediction of
** issue 7 (rays by kind and seconds of a `raycost trace` render).  The
** CLI is the top of the program, so this glue may use calibrate/ and
** trace/ although the estimator itself (estimate.h) stays below them.
*/
#ifndef ESTIMATE_RENDER_H
#define ESTIMATE_RENDER_H

#include <stdio.h>
#include "calibrate/calibrate.h"

typedef struct EstRenderOpts {
    int       on;               /* some render option was given */
    int       mini;             /* --mini: predict raycost trace --mini */
    TrcROpts  ro;               /* rpict's options (the default prediction) */
    CalRpictPred rpred;         /* its result */
    CalRpictFit  rfit;          /* this machine's rpict constants */
    double    cpu_range[2];
    EstRender p;                /* -x -y -ab -ad -lr -lw */
    int       nthreads;         /* -t (0 = all cores) */
    TrcView   view;
    int       have_view;
    /* results */
    CalPrediction pred;
    CalFit    fit;
    int       have_fit;
    char      fitpath[1024];
    double    cpu_seconds, wall_seconds;    /* headline time */
    const char *form;           /* which time form gave it */
} EstRenderOpts;

void est_render_default(EstRenderOpts *o);
/* Try a render option at argv[i]: words consumed, 0 if not one, -1 bad. */
int  est_render_parse(EstRenderOpts *o, int argc, char **argv, int i);
/* Predict for tree t (estimated in r); model: its default view if none given. */
int  est_render_predict(EstRenderOpts *o, OctTree *t, const EstResult *r,
                        const char *model, const char *calib, RcErr *err);
void est_render_text(FILE *fp, const EstRenderOpts *o, const EstResult *r);
/* Adds "render": {...} to the JSON object in b (which ends in "}\n"). */
void est_render_json(RcBuf *b, const EstRenderOpts *o);

/* The rpict prediction (cli_rprender.c). */
int  est_rpict_predict(EstRenderOpts *o, OctTree *t, const char *calib, RcErr *err);
void est_rpict_text(FILE *fp, const EstRenderOpts *o);
void est_rpict_json(RcBuf *b, const EstRenderOpts *o);
/* The "render" object alone ({...}, no newline). */
void est_rpict_render_object(RcBuf *b, const EstRenderOpts *o);
/* `raycost estimate file.rif`: every rpict run rad would make (cli_rif.c). */
int  est_rif_estimate(const char *path, int json, const char *calib, RcErr *err);

/* `raycost estimate --rtrace ...`: an rtrace job predicted (cli_rtrace.c). */
int  est_rtrace_main(int argc, char **argv);

#endif
