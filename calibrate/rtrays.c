/*
** rtrays.c — an rtrace job's input rays read whole into memory, as the
** prediction (rtpredict.c) and the calibration (rtcalib.c) want them:
** rtrace's reader, flushes (zero directions) dropped, -x/-y's limit kept.
*/
#include "calibrate/calibrate.h"

#include <string.h>

#define MAXRAYS 50000000L       /* input rays held in memory at most */

/* Room for one more ray in *v (cap rays): 0, or -1 when out of memory. */
static int grow(double **v, long n, long *cap)
{
    if (n < *cap)
        return 0;
    long c = *cap ? 2 * *cap : 4096;
    double *g = rc_alloc((size_t)c * 6 * sizeof *g);
    if (!g)
        return -1;
    if (*v)
        memcpy(g, *v, (size_t)n * 6 * sizeof *g);
    rc_free(*v);
    *v = g;
    *cap = c;
    return 0;
}

long cal_rtrace_read_rays(FILE *fp, const TrcRTOpts *rt, const char *name, double **out,
                          RcErr *err)
{
    double *v = NULL, org[3], dir[3];
    long n = 0, cap = 0, line = 1, left;
    int k;
    left = rt->xres > 1 ? (long)rt->xres * rt->yres : rt->yres;
    while ((k = trc_rt_read(fp, rt->inform, org, dir, &line, name, err)) > 0) {
        if (rc_dot(dir, dir) > 0.0) {
            if (n >= MAXRAYS) {
                rc_free(v);
                return rc_fail(err, name, 0, "more than %ld input rays", MAXRAYS);
            }
            if (grow(&v, n, &cap) < 0) {
                rc_free(v);
                return rc_fail(err, name, 0, "out of memory for %ld rays", 2 * cap);
            }
            memcpy(v + 6 * n, org, sizeof org);
            memcpy(v + 6 * n + 3, dir, sizeof dir);
            n++;
        }
        if (left > 0 && !--left)
            break;
    }
    if (k < 0) {
        rc_free(v);
        return -1;
    }
    *out = v;
    return n;
}
