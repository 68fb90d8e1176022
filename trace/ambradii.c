/*
** ambradii.c — the shape of a new cache record (spec rpict.md §5.3):
** the radii from the Hessian of irradiance over the triangulated sample
** hit points (Schwarzhaupt, Jensen and Jarosz, "Practical Hessian-based
** error control for irradiance caching", 2012), limited by the
** translational gradient and by minarad/maxarad; the rotational
** gradient; and the "corral" of light-leak directions.  The number of
** records a surface needs follows from these radii, so this is where
** the cache's cost is decided.
*/
#include "trace/ambint.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* One edge's share: a 3x3 Hessian and a gradient. */
typedef struct EdgeTerm {
    double H[3][3];
    double g[3];
} EdgeTerm;

static void sub3(double o[3], const double a[3], const double b[3])
{
    o[0] = a[0] - b[0];  o[1] = a[1] - b[1];  o[2] = a[2] - b[2];
}

/* The symmetric matrix a b^T + b a^T. */
static void sym_outer(double m[3][3], const double a[3], const double b[3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m[i][j] = i == j ? 2.0*a[i]*b[i] : a[i]*b[j] + a[j]*b[i];
}

/* The form-factor derivative terms of the edge from sample point p0 to
** p1 seen from org, for a receiver with normal nrm (the paper's
** eqs. for the gradient and the Hessian of one polygon edge).  An edge
** whose ends are in line with org adds nothing. */
static void edge_term(EdgeTerm *t, const double org[3], const double p0[3],
                      const double p1[3], const double nrm[3])
{
    double r0[3], r1[3], e[3], rcp[3], ncp[3], re[3];
    sub3(r0, p0, org);
    sub3(r1, p1, org);
    sub3(e, p1, p0);
    amb_cross(rcp, r0, r1);
    double cp2 = rc_dot(rcp, rcp), e2 = rc_dot(e, e);
    memset(t, 0, sizeof *t);
    if (!(cp2 > 0) || !(e2 > 0))
        return;
    double irc = 1.0/cp2, er0 = rc_dot(e, r0);
    double ir0 = 1.0/rc_dot(r0, r0), ir1 = 1.0/rc_dot(r1, r1);
    double cosang = rc_dot(r0, r1) * sqrt(ir0*ir1);
    if (cosang > 1) cosang = 1;
    if (cosang < -1) cosang = -1;
    double I1 = acos(cosang) * sqrt(irc);
    double I2 = (rc_dot(e, r1)*ir1 - er0*ir0 + e2*I1) * 0.5 * irc;
    double J2 = (0.5*(ir0 - ir1) - er0*I2) / e2;
    for (int k = 0; k < 3; k++)
        re[k] = I2*r0[k] + J2*e[k];
    amb_cross(ncp, nrm, e);
    double nr = rc_dot(nrm, rcp);
    for (int k = 0; k < 3; k++)             /* gradient */
        t->g[k] = (0.5/PI) * (I1*ncp[k] + 2.0*nr*re[k]);
    double ie = 1.0/e2;                      /* Hessian */
    double I3 = (rc_dot(e, r1)*ir1*ir1 - er0*ir0*ir0 + 3.0/ie*I2) / (4.0*cp2);
    double J3 = 0.25*ie*(ir0*ir0 - ir1*ir1) - er0*ie*I3;
    double K3 = ie*(I2 - I3/ir0 - 2.0*er0*J3);
    double m1[3][3], m2[3][3], m3[3][3], m4[3][3];
    sym_outer(m1, ncp, re);
    sym_outer(m2, r0, r0);
    sym_outer(m3, e, e);
    sym_outer(m4, r0, e);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double h = m1[i][j] + 2.0*nr*(I3*m2[i][j] + K3*m3[i][j] + 2.0*J3*m4[i][j]);
            h += -nr*I2*(i == j);
            t->H[i][j] = h * (-1.0/PI);
        }
}

static void neg_term(EdgeTerm *t)
{
    for (int i = 0; i < 3; i++) {
        t->g[i] = -t->g[i];
        for (int j = 0; j < 3; j++)
            t->H[i][j] = -t->H[i][j];
    }
}

/* A triangle's closed edge loop, weighted by its farthest vertex's value. */
static void add_triangle(double H[3][3], double g[3], const EdgeTerm *a,
                         const EdgeTerm *b, const EdgeTerm *c, double v)
{
    for (int i = 0; i < 3; i++) {
        g[i] += v * (a->g[i] + b->g[i] + c->g[i]);
        for (int j = 0; j < 3; j++)
            H[i][j] += v * (a->H[i][j] + b->H[i][j] + c->H[i][j]);
    }
}

/* The value of the farthest (smallest reciprocal distance) of three. */
static double far_value(const AmbHemi *h, int n1, int n2, int n3)
{
    const AmbSamp *s = h->sa;
    if (s[n1].d <= s[n2].d)
        return s[n1].d <= s[n3].d ? s[n1].v[0] : s[n3].v[0];
    return s[n2].d <= s[n3].d ? s[n2].v[0] : s[n3].v[0];
}

/* Sum over the two triangles of every grid square.  Each edge shared by
** two triangles is computed once and used with opposite signs, as the
** edge terms are odd in the edge's direction.  0, or -1 on OOM. */
static int hessian_sum(const AmbHemi *h, double H[3][3], double g[3])
{
    int ns = h->ns;
    const AmbSamp *s = h->sa;
    const double *o = h->org, *nrm = h->onrm;
    EdgeTerm *row = rc_alloc(sizeof *row * (ns - 1)), col, dia, q, coln;
    if (!row)
        return -1;
    memset(H, 0, sizeof(double[3][3]));
    memset(g, 0, sizeof(double[3]));
    for (int j = 0; j < ns-1; j++)
        edge_term(&row[j], o, s[j].p, s[j+1].p, nrm);
    for (int i = 0; i < ns-1; i++) {
        int r = i*ns, rn = (i+1)*ns;
        edge_term(&col, o, s[r].p, s[rn].p, nrm);
        for (int j = 0; j < ns-1; j++) {
            /* upper triangle (i,j) (i,j+1) (i+1,j) */
            edge_term(&dia, o, s[r+j+1].p, s[rn+j].p, nrm);
            neg_term(&col);
            add_triangle(H, g, &row[j], &dia, &col,
                         far_value(h, r+j, r+j+1, rn+j));
            /* lower triangle (i+1,j+1) (i+1,j) (i,j+1) */
            edge_term(&q, o, s[rn+j+1].p, s[rn+j].p, nrm);
            edge_term(&coln, o, s[r+j+1].p, s[rn+j+1].p, nrm);
            neg_term(&dia);
            add_triangle(H, g, &q, &dia, &coln,
                         far_value(h, rn+j+1, rn+j, r+j+1));
            neg_term(&q);
            row[j] = q;                     /* the next row's top edge */
            col = coln;
        }
    }
    rc_free(row);
    return 0;
}

/* Radii from the eigenvalues of the Hessian projected on the tangent
** plane, r = (4/lambda)^(1/4), smaller radius first; uv turned onto the
** eigenvectors.  A degenerate Hessian gives maxarad both ways. */
static void eigen_radii(double uv[2][3], float ra[2], const double H[3][3],
                        double maxarad)
{
    double a[3], b[3], ev[2], h00, h01, h10, h11, slope;
    for (int i = 0; i < 3; i++) {
        a[i] = rc_dot(H[i], uv[0]);
        b[i] = rc_dot(H[i], uv[1]);
    }
    h00 = rc_dot(uv[0], a);  h01 = rc_dot(uv[0], b);
    h10 = rc_dot(uv[1], a);  h11 = rc_dot(uv[1], b);
    int n = trc_quadratic(ev, 1.0, -h00 - h11, h00*h11 - h01*h10);
    if (n == 1)
        ev[1] = ev[0];
    ev[0] = fabs(ev[0]);
    ev[1] = fabs(ev[1]);
    if (n == 0 || !(ev[0] > RC_FTINY*RC_FTINY) || !(ev[1] > RC_FTINY*RC_FTINY)) {
        ra[0] = ra[1] = (float)maxarad;
        return;
    }
    double big = ev[0] > ev[1] ? ev[0] : ev[1], small = ev[0] > ev[1] ? ev[1] : ev[0];
    ra[0] = (float)sqrt(sqrt(4.0/big));
    ra[1] = (float)sqrt(sqrt(4.0/small));
    if (fabs(h01) <= RC_FTINY)
        return;                             /* uv already on the axes */
    slope = (small - h00) / h01;
    double xm = sqrt(1.0/(1.0 + slope*slope));
    for (int i = 0; i < 3; i++) {
        b[i] = xm*uv[0][i] + slope*xm*uv[1][i];
        a[i] = slope*xm*uv[0][i] - xm*uv[1][i];
    }
    memcpy(uv[0], a, sizeof a);
    memcpy(uv[1], b, sizeof b);
}

/* Gradient of the value over a rotation of the normal: values over
** their cosine times the tangent of the sample's angle. */
static void rotation_gradient(const AmbHemi *h, double uv[2][3], double dg[2])
{
    double s0 = 0, s1 = 0;
    for (int c = 0; c < h->ns*h->ns; c++) {
        const AmbSamp *s = &h->sa[c];
        double vd[3];
        sub3(vd, s->p, h->org);
        double gf = s->v[0] / rc_dot(h->onrm, vd);
        s0 -= rc_dot(uv[1], vd) * gf;
        s1 += rc_dot(uv[0], vd) * gf;
    }
    dg[0] = s0 / (h->ns*h->ns);
    dg[1] = s1 / (h->ns*h->ns);
}

static double atan2_safe(double y, double x)
{
    return (x == 0 && y == 0) ? 0 : atan2(y, x);
}

/* Directions (32 sectors about the normal) in which a perimeter sample
** hit something inside the record's ellipse of reach (r0, r1 already
** multiplied by -aa): lookups from those directions test for a leak.
** Only with 8+ divisions, and not under a low ceiling. */
static uint32_t leak_corral(const AmbHemi *h, double uv[2][3], double r0, double r1)
{
    int ns = h->ns;
    if (ns < 8)
        return 0;
    const double max_d = 1.0/(h->a->minarad*h->a->aa + 0.001);
    const double ang_res = 0.5*PI/ns;
    const double ang_step = ang_res/((int)(16/PI*ang_res) + 1.01);
    double avg_d = 0;
    for (int i = ns*3/4; i-- > ns>>2; )
        for (int j = ns*3/4; j-- > ns>>2; )
            avg_d += h->sa[i*ns + j].d;
    avg_d *= 4.0/(ns*ns);
    if (avg_d*r0 >= 1.0 || avg_d >= max_d)
        return 0;
    uint32_t flags = 0;
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < ns; j += (i == 0 || i == ns-1) ? 1 : ns-1) {
            const AmbSamp *s = &h->sa[i*ns + j];
            if (s->d <= RC_FTINY || s->d >= max_d)
                continue;
            double vec[3];
            sub3(vec, s->p, h->org);
            double u = rc_dot(vec, uv[0]), v = rc_dot(vec, uv[1]);
            if ((r0*r0*u*u + r1*r1*v*v) * s->d*s->d <= u*u + v*v)
                continue;               /* the occluder is beyond reach */
            double ang = atan2_safe(v, u);
            for (double a1 = ang - ang_res; a1 <= ang + ang_res; a1 += ang_step) {
                int k = (int)(16/PI*(a1 + 2.*PI*(a1 < 0)));
                if (k >= 0 && k < 32)
                    flags |= (uint32_t)1 << k;
            }
        }
    return flags;
}

/* The gradient, minarad, weight and maxarad limits on the radii, in
** floats as a record holds them. */
static void limit_radii(float ra[2], float pg[2], int have_pg, double wt,
                        const TrcAmb *a)
{
    double d;
    if (have_pg) {
        if (ra[0]*(d = fabs(pg[0])) > 1.0) ra[0] = (float)(1.0/d);
        if (ra[1]*(d = fabs(pg[1])) > 1.0) ra[1] = (float)(1.0/d);
        if (ra[0] > ra[1]) ra[0] = ra[1];
    }
    if (ra[0] < a->minarad) {
        ra[0] = (float)a->minarad;
        if (ra[1] < a->minarad)
            ra[1] = (float)a->minarad;
    }
    double s = 1.0/sqrt(fabs(wt));
    ra[0] = (float)(ra[0]*s);
    ra[1] = (float)(ra[1]*s);
    if (ra[1] > 2.0*ra[0])
        ra[1] = (float)(2.0*ra[0]);
    if (ra[1] > a->maxarad) {
        ra[1] = (float)a->maxarad;
        if (ra[0] > a->maxarad)
            ra[0] = (float)a->maxarad;
    }
    for (int k = 0; k < 2; k++)     /* NaN from a degenerate sampling */
        if (!(ra[k] > 0) || !isfinite(ra[k]))
            ra[k] = (float)a->maxarad;
}

int amb_record_shape(AmbHemi *h, double wt, AmbShape *out)
{
    const TrcAmb *a = h->a;
    int ns = h->ns;
    memset(out, 0, sizeof *out);
    if (h->sampok < 0 || ns < AMB_MINADIV)
        return 0;
    /* Normalise the values to a mean near 1 (+0.01, so black cells still
    ** weigh); an all-black hemisphere falls back on pure geometry. */
    double mean = (h->acol[0] + h->acol[1] + h->acol[2]) / 3, f = 0, K = 1;
    int lit = mean > RC_FTINY;
    if (lit) {
        f = 0.99*(ns*ns)/mean;
        K = 0.01;
    }
    for (int c = 0; c < ns*ns; c++) {
        double *v = h->sa[c].v;
        v[0] = (v[0] + v[1] + v[2]) / 3 * f + K;
    }
    memcpy(out->uv[0], h->ux, sizeof h->ux);
    memcpy(out->uv[1], h->uy, sizeof h->uy);
    double H[3][3], g[3];
    if (hessian_sum(h, H, g) < 0) {
        h->a->oom = 1;
        return 0;
    }
    float ra[2], pg[2] = { 0, 0 };
    eigen_radii(out->uv, ra, H, a->maxarad);
    if (lit) {
        pg[0] = (float)rc_dot(g, out->uv[0]);
        pg[1] = (float)rc_dot(g, out->uv[1]);
        rotation_gradient(h, out->uv, out->dg);
    }
    limit_radii(ra, pg, lit, wt, a);
    if (lit)
        out->corral = leak_corral(h, out->uv, ra[0]*a->aa, ra[1]*a->aa);
    double d2 = (double)pg[0]*pg[0]*ra[0]*ra[0] + (double)pg[1]*pg[1]*ra[1]*ra[1];
    if (d2 > 1.0) {             /* no extrapolation past a factor of 2 */
        d2 = 1.0/sqrt(d2);
        pg[0] = (float)(pg[0]*d2);
        pg[1] = (float)(pg[1]*d2);
    }
    out->ra[0] = ra[0];  out->ra[1] = ra[1];
    out->pg[0] = pg[0];  out->pg[1] = pg[1];
    return 1;
}
