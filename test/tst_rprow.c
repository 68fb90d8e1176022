/*
** tst_rprow.c — rows of the counting rpict's small tables, rendered and
** judged (tst_rprow.h).
*/
#include "test/tst_rprow.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int tst_rprow_parse(const char *line, TstRpRow *c)
{
    double fullcells;
    int n = 0;
    memset(c, 0, sizeof *c);
    if (sscanf(line, "%31[^\t]\t%31[^\t]\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%lf\t%d\t%d\t%n",
               c->name, c->scene, &c->calls, &c->cells, &fullcells, &c->tests, &c->kind[0],
               &c->kind[1], &c->kind[2], &c->kind[3], &c->kind[4], &c->kind[5], &c->xres,
               &c->yres, &n) != 14 || n <= 0)
        return 0;
    snprintf(c->options, sizeof c->options, "%s", line + n);
    return c->options[0] != '\0' && c->calls > 0;
}

int tst_rprow_render(Tst *t, const TstRpRow *c, const TrcROpts *o, const char *dir,
                     const char *octpath, TrcRPResult *res, int *xres, int *yres)
{
    RcErr err;
    OctTree *tree = NULL;
    TrcScene *ts = NULL;
    TrcImage img;
    char here[1024];
    int rc = -1;
    if (!getcwd(here, sizeof here))
        return -1;
    if (!dir || chdir(dir) != 0) {
        FAILF("%s: no folder %s", c->name, dir ? dir : "(none)");
        return -1;
    }
    if ((tree = trc_load_octree(octpath, &err)) && (ts = trc_scene_new(tree, &err)) &&
        trc_rpict_render(ts, o, &img, NULL, res, &err) == 0) {
        *xres = img.xres;
        *yres = img.yres;
        trc_image_free(&img);
        rc = 0;
    } else {
        FAILF("%s: %s", c->name, err.msg);
    }
    trc_scene_free(ts);
    oct_free(tree);
    if (chdir(here) != 0)
        FAILF("cannot return to %s", here);
    return rc;
}

static double pct(double ours, double theirs) { return 100 * (ours / theirs - 1); }

void tst_rprow_check(Tst *t, const TstRpRow *c, const TrcRPResult *res, int xres, int yres)
{
    static const char *const names[TRC_NKINDS] = { "primary", "shadow", "ambient",
                                                   "specular", "trans" };
    TrcKindCount all;
    trc_counts_total(&res->cnt, &all);
    double rays = (double)all.rays, cells = (double)all.cells, tests = (double)all.tests;
    CHECK_EQ_INT(xres, c->xres);
    CHECK_EQ_INT(yres, c->yres);
    double dr = pct(rays, c->calls);
    double dc = pct(cells / rays, c->cells / c->calls), dt = pct(tests / rays, c->tests / c->calls);
    tst_note(t, "%s: rays %.0f (rpict %.0f, %+.1f %%), cells/ray %+.1f %%, tests/ray %+.1f %%",
             c->name, rays, c->calls, dr, dc, dt);
    if (fabs(dr) > 10 || fabs(dc) > 5 || fabs(dt) > 5)
        FAILF("%s: rays %+.1f %% (%.0f, rpict %.0f), cells/ray %+.1f %%, tests/ray %+.1f %%",
              c->name, dr, rays, c->calls, dc, dt);
    for (int k = 0; k < TRC_NKINDS; k++) {
        double ours = (double)res->cnt.k[k].rays, want = c->kind[k];
        if (want >= 0.05 * c->calls && fabs(pct(ours, want)) > 10)
            FAILF("%s: %s walks %+.1f %% (%.0f, rpict %.0f)", c->name, names[k],
                  pct(ours, want), ours, want);
    }
}
