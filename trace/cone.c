/*
** cone.c — mapping points and directions through the 4x4 matrices of
** cones (spec radiance.md §6.4; the matrix itself is made once by
** rad_prepare) and instances, with the spec's left-to-right sums.
*/
#include <math.h>
#include <string.h>
#include "trace/trcint.h"

void trc_mult_point(const double m[4][4], const double p[3], double out[3])
{
    double q[3];
    for (int j = 0; j < 3; j++)
        q[j] = ((p[0] * m[0][j] + p[1] * m[1][j]) + p[2] * m[2][j]) + m[3][j];
    memcpy(out, q, sizeof q);
}

void trc_mult_vector(const double m[4][4], const double v[3], double out[3])
{
    double q[3];
    for (int j = 0; j < 3; j++)
        q[j] = (v[0] * m[0][j] + v[1] * m[1][j]) + v[2] * m[2][j];
    memcpy(out, q, sizeof q);
}
