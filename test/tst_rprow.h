/*
** tst_rprow.h — what the tests against small tables of the counting rpict
** share (t_rpcrop.c, t_ambset.c): a row (name, scene, rpict's counts and
** picture size, its options as given), our render of it, and the verdict.
*/
#ifndef TST_RPROW_H
#define TST_RPROW_H

#include "test/tst.h"
#include "trace/trace.h"

typedef struct TstRpRow {
    char   name[32], scene[32];
    double calls, cells, tests, kind[6];    /* primary shadow ambient specular trans other */
    int    xres, yres;
    char   options[512];
} TstRpRow;

/* One tab-separated data line (name scene calls cells fullcells tests, the
** six kinds, xres yres, options); 1 if it parsed into c. */
int  tst_rprow_parse(const char *line, TstRpRow *c);
/* Render c with options o in folder dir (where its instances are named
** from); 0 with *res and the picture's size, or -1 after a failure. */
int  tst_rprow_render(Tst *t, const TstRpRow *c, const TrcROpts *o, const char *dir,
                      const char *octpath, TrcRPResult *res, int *xres, int *yres);
/* The verdict: rpict's picture size, rays within +-10 %, cells and tests
** per ray within +-5 %, every kind holding 5 % of rpict's walks within
** +-10 %. */
void tst_rprow_check(Tst *t, const TstRpRow *c, const TrcRPResult *res, int xres, int yres);

#endif
