/*
** rpcalib.c — `raycost calibrate --rpict PROGRAM`: the user's own rpict
** timed on the built-in models at a few option sets and sizes, each run
** counted with the ray policy (rpict's rays, cells, tests, ambient
** records, source samples), the constants fitted by rcalib.c.
**
**   raycost calibrate --rpict PROGRAM [models ...] [-o FILE] [--json] [--quick]
**   raycost calibrate --rpict PROGRAM --runs FILE [-o FILE] [--json]
*/
#include "calibrate/rcalib.h"

#include <stdio.h>
#include <string.h>

static const char *const option_sets[] = { "-ab 0", "-ab 1", "-ab 1 -aa 0 -ad 64 -as 0 -ps 1" };

/* Parse "VIEW OPTIONS" words into o (rpict's defaults first). */
static int options_from(TrcROpts *o, char **w, int n, RcErr *err)
{
    trc_ropts_default(o, TRC_RPICT);
    for (int i = 0; i < n; ) {
        int k = trc_ropts_option(o, n - i, w + i, err);
        if (k < 0)
            return -1;
        if (k == 0)
            return rc_fail(err, NULL, 0, "option '%s' is not one of rpict's", w[i]);
        i += k;
    }
    return trc_ropts_finish(o, err);
}

/* The counts of a run: traced with the policy when small, else predicted. */
static int count_run(const TrcScene *ts, const TrcROpts *o, RcalRun *r, RcErr *err)
{
    CalRpictPred p;
    if (cal_rpict_predict(ts, o, &p, err) < 0)
        return -1;
    rcal_set_counts(r, &p);
    r->xres = o->xres;
    r->yres = o->yres;
    return 0;
}

/* One run: `rpict VIEW SET -x RES -y RES octree`, counted and timed. */
static int one_run(const RcalJob *j, const char *model, const char *oct, const char *view,
                   const TrcScene *ts, int s, int res, RcalRun *r, RcErr *err)
{
    char line[1024], *w[130], *argv[134];
    TrcROpts o;
    snprintf(line, sizeof line, "%s %s -x %d -y %d", view, option_sets[s], res, res);
    int nw = rcal_split_words(line, w, 128);
    if (options_from(&o, w, nw, err) < 0 || count_run(ts, &o, r, err) < 0)
        return -1;
    argv[0] = (char *)j->prog;
    memcpy(argv + 1, w, sizeof(char *) * (size_t)nw);
    argv[nw + 1] = (char *)oct;
    argv[nw + 2] = NULL;
    rcal_progress(j, "%s %s at %dx%d", model, option_sets[s], res, res);
    if ((r->seconds = rcal_time_child(argv, NULL, err)) < 0)
        return -1;
    snprintf(r->model, sizeof r->model, "%s", model);
    snprintf(r->opts, sizeof r->opts, "%s", option_sets[s]);
    return 0;
}

static int model_runs(const RcalJob *j, const char *model, const char *oct, const char *view,
                      OctTree *t, const TrcScene *ts, RcalRun *runs, int *n, RcErr *err)
{
    (void)t;
    if (j->inputs_only)
        return 0;
    for (int s = 0; s < (j->quick ? 2 : 3); s++)
        for (int res = 64; res <= (j->quick ? 64 : 128) && *n < RCAL_MAXRUNS; res *= 2) {
            if (one_run(j, model, oct, view, ts, s, res, &runs[*n], err) < 0)
                return -1;
            ++*n;
        }
    return 0;
}

/* A --runs line: rpict [options] octree.  Counts are predicted. */
static int line_run(char **w, int nw, RcalRun *r, RcErr *err)
{
    int last = nw - 1, rc = -1;
    TrcROpts o;
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    if (options_from(&o, w + 1, last - 1, err) == 0 && oct_read(&t, w[last], 2, NULL, err) == 0 &&
        (ts = trc_scene_new(t, err)) && count_run(ts, &o, r, err) == 0)
        rc = 0;
    trc_scene_free(ts);
    oct_free(t);
    snprintf(r->model, sizeof r->model, "%s", w[last]);
    return rc;
}

const RcalRenderer rcal_rpict = {
    "rpict", 1, 15, "CPU-seconds rpict [options] octree", model_runs, line_run
};

int cal_rpict_main(int argc, char **argv)
{
    return rcal_main(&rcal_rpict, argc, argv);
}
