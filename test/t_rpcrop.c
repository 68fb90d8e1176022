/*
** t_rpcrop.c — the ray policy against the counting rpict on small parts of
** fixture views rendered at the pixel density of the full 1024x768 picture
** (test/data/ref/rpict-counts-crops.tsv, made by test/ref/rpict-crops.sh):
** effects that only show at full size, checked in about a second.  Each
** row holds rpict's options as they were given; the same options go to the
** trace, which must give the same picture size, rays within +-10 %, cells
** and tests per ray within +-5 %, and every ray kind that holds 5 % of
** rpict's walks within +-10 %.
**
** prims-bubble: prims' water bubble is a dielectric whose inside medium
** holds the camera, so every ray that meets it has travelled water.  Before
** that medium was modelled (its extinction on the rays' weights, values
** and direct potentials, and the eta^2 of the refracted coefficient) this
** crop traced 25 % too few rays, its specular and transmitted ones 43 % too
** few; the full 1024x768 picture 13.8 % too few.
*/
#include "test/tst.h"
#include "trace/trace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CROPS   "test/data/ref/rpict-counts-crops.tsv"
#define MAXWORD 64

typedef struct Crop {
    char   name[32], scene[32];
    double calls, cells, tests, kind[6];    /* primary shadow ambient specular trans other */
    int    xres, yres;
    char   options[512];
} Crop;

/* One data line (tab-separated, as the script writes it); 1 if it parsed. */
static int parse_crop(const char *line, Crop *c)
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
    return c->options[0] != '\0';
}

/* rpict's options of crop c into o; 0, or -1 after a failure. */
static int crop_options(Tst *t, const Crop *c, TrcROpts *o)
{
    char buf[sizeof c->options], *w[MAXWORD], *save = NULL;
    int nw = 0;
    RcErr err;
    snprintf(buf, sizeof buf, "%s", c->options);
    for (char *tk = strtok_r(buf, " ", &save); tk && nw < MAXWORD; tk = strtok_r(NULL, " ", &save))
        w[nw++] = tk;
    trc_ropts_default(o, TRC_RPICT);
    for (int i = 0; i < nw; ) {
        int k = trc_ropts_option(o, nw - i, w + i, &err);
        if (k <= 0) {
            FAILF("%s: option %s refused", c->name, w[i]);
            return -1;
        }
        i += k;
    }
    if (trc_ropts_finish(o, &err) < 0) {
        FAILF("%s: %s", c->name, err.msg);
        return -1;
    }
    return 0;
}

/* Render crop c in the fixture scenes' folder (instances name their
** octrees from there); 0 with *res and the picture size filled. */
static int render_crop(Tst *t, const Crop *c, const char *octpath, TrcRPResult *res,
                       int *xres, int *yres)
{
    TrcROpts o;
    RcErr err;
    OctTree *tree = NULL;
    TrcScene *ts = NULL;
    TrcImage img;
    char here[1024];
    int rc = -1;
    if (crop_options(t, c, &o) < 0 || !getcwd(here, sizeof here))
        return -1;
    if (chdir(tst_fixture_dir("scenes")) != 0) {
        FAILF("%s: no scenes folder", c->name);
        return -1;
    }
    if (oct_read(&tree, octpath, 2, NULL, &err) == 0 && (ts = trc_scene_new(tree, &err)) &&
        trc_rpict_render(ts, &o, &img, NULL, res, &err) == 0) {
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

/* Our render of crop c against rpict's counts. */
static void check_crop(Tst *t, const Crop *c, const TrcRPResult *res, int xres, int yres)
{
    static const char *const names[TRC_NKINDS] = { "primary", "shadow", "ambient",
                                                   "specular", "trans" };
    double rays = 0, cells = 0, tests = 0;
    for (int k = 0; k < TRC_NKINDS; k++) {
        rays += (double)res->cnt.k[k].rays;
        cells += (double)res->cnt.k[k].cells;
        tests += (double)res->cnt.k[k].tests;
    }
    CHECK_EQ_INT(xres, c->xres);
    CHECK_EQ_INT(yres, c->yres);
    double dr = pct(rays, c->calls);
    double dc = pct(cells / rays, c->cells / c->calls), dt = pct(tests / rays, c->tests / c->calls);
    tst_note(t, "%s: rays %+.1f %%, cells/ray %+.1f %%, tests/ray %+.1f %%", c->name, dr, dc, dt);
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

TEST(rpcrop_fixture_counts)
{
    char *text = tst_slurp(CROPS, NULL), *save = NULL, *line;
    int ran = 0, rows = 0;
    if (!text) {
        FAILF("%s unreadable", CROPS);
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        Crop c;
        char rel[64], octpath[2100], here[1024];
        TrcRPResult res;
        int xres = 0, yres = 0;
        if (!strncmp(line, "name\t", 5))
            continue;
        if (!parse_crop(line, &c)) {
            FAILF("%s: bad line: %.60s", CROPS, line);
            continue;
        }
        rows++;
        snprintf(rel, sizeof rel, "octrees/%s.oct", c.scene);
        const char *fx = tst_fixture(rel);
        if (!fx || !getcwd(here, sizeof here))
            continue;
        snprintf(octpath, sizeof octpath, "%s%s%s", fx[0] == '/' ? "" : here,
                 fx[0] == '/' ? "" : "/", fx);
        if (render_crop(t, &c, octpath, &res, &xres, &yres) == 0) {
            check_crop(t, &c, &res, xres, yres);
            ran++;
        }
    }
    free(text);
    CHECK(rows >= 1);
    if (ran == 0 && rows > 0)
        tst_skip(t, "fixture octrees not found (octrees/*.oct)");
}
