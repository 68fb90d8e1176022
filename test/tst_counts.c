/*
** tst_counts.c — our walk totals against a counting Radiance's
** (tst_counts.h).
*/
#include "test/tst_counts.h"

#include <math.h>

int tst_counts_match(const double ours[3], const double theirs[3], double d[3])
{
    double rays = ours[0], calls = theirs[0];
    d[0] = d[1] = d[2] = 0;
    if (calls > 0 && rays > 0) {
        d[0] = rays / calls - 1;
        d[1] = (ours[1] / rays) / (theirs[1] / calls) - 1;
        d[2] = (ours[2] / rays) / (theirs[2] / calls) - 1;
        return fabs(d[0]) <= 0.10 && fabs(d[1]) <= 0.05 && fabs(d[2]) <= 0.05;
    }
    if (calls > 0) {
        d[0] = -1;                      /* Radiance traced rays, we none */
        return 0;
    }
    return rays == 0;
}
