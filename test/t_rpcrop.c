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
#include "test/tst_rprow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CROPS   "test/data/ref/rpict-counts-crops.tsv"
#define MAXWORD 64

/* rpict's options of crop c into o; 0, or -1 after a failure. */
static int crop_options(Tst *t, const TstRpRow *c, TrcROpts *o)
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

TEST(rpcrop_fixture_counts)
{
    char *text = tst_slurp(CROPS, NULL), *save = NULL, *line;
    int ran = 0, rows = 0;
    if (!text) {
        FAILF("%s unreadable", CROPS);
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        TstRpRow c;
        char rel[64], octpath[2100], here[1024];
        TrcRPResult res;
        int xres = 0, yres = 0;
        if (!strncmp(line, "name\t", 5))
            continue;
        if (!tst_rprow_parse(line, &c)) {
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
        TrcROpts o;
        if (crop_options(t, &c, &o) == 0 &&
            tst_rprow_render(t, &c, &o, tst_fixture_dir("scenes"), octpath, &res, &xres,
                             &yres) == 0) {
            tst_rprow_check(t, &c, &res, xres, yres);
            ran++;
        }
    }
    free(text);
    CHECK(rows >= 1);
    if (ran == 0 && rows > 0)
        tst_skip(t, "fixture octrees not found (octrees/*.oct)");
}
