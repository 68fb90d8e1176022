/*
** cone.c — the transform that puts a cone, cup, cylinder, tube or ring in
** canonical position (spec radiance.md §6.4), and 4x4 matrix helpers with
** the spec's left-to-right sums.  Kept here, not in rad/prim.c, so the
** tracer owns exactly the arithmetic it must reproduce.
*/
#include <math.h>
#include <string.h>
#include "trace/trcint.h"

static void mat_ident(double m[4][4])
{
    memset(m, 0, 16 * sizeof(double));
    m[0][0] = m[1][1] = m[2][2] = m[3][3] = 1.0;
}

/* c = a x b, C[i][j] = ((a[i][0]b[0][j] + a[i][1]b[1][j]) + a[i][2]b[2][j]) + a[i][3]b[3][j] */
static void mat_mul(double c[4][4], const double a[4][4], const double b[4][4])
{
    double t[4][4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            t[i][j] = ((a[i][0] * b[0][j] + a[i][1] * b[1][j]) + a[i][2] * b[2][j])
                      + a[i][3] * b[3][j];
    memcpy(c, t, sizeof t);
}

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

void trc_cone_tm(const RadCone *c, int type, double tm[4][4])
{
    double q[4][4], d;
    int conic = type == RAD_CONE || type == RAD_CUP || type == RAD_RING;
    d = conic ? c->r0 / (c->r1 - c->r0) : 0.0;
    mat_ident(tm);
    for (int i = 0; i < 3; i++)
        tm[3][i] = d * (c->p1[i] - c->p0[i]) - c->p0[i];
    /* rotation taking the axis to +z */
    const double *ad = c->ad;
    mat_ident(q);
    if (ad[1] * ad[1] + ad[2] * ad[2] <= RC_FTINY * RC_FTINY) {
        q[0][0] = 0.0;
        q[0][2] = ad[0];
        q[2][0] = -ad[0];
        q[2][2] = 0.0;
    } else {
        double w = sqrt(ad[1] * ad[1] + ad[2] * ad[2]);
        q[0][0] = w;
        q[1][0] = -ad[0] * ad[1] / w;
        q[2][0] = -ad[0] * ad[2] / w;
        q[1][1] = ad[2] / w;
        q[2][1] = -ad[1] / w;
        q[0][2] = ad[0];
        q[1][2] = ad[1];
        q[2][2] = ad[2];
    }
    mat_mul(tm, tm, q);
    if (type == RAD_CONE || type == RAD_CUP) {
        double z[4][4];
        mat_ident(z);
        z[2][2] = (c->r1 - c->r0) / c->al;
        mat_mul(tm, tm, z);
    }
}
