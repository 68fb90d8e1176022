/*
** fit.c — least squares for the paper's machine constants.
**
** Time per ray is modelled as spr = α·Ct + β·m̄Ct (eq 8).  Runs differ in
** cost by orders of magnitude, so an unweighted fit would be decided by
** the slowest scenes alone; we weight each run by 1/spr², which makes the
** fit minimise relative error, the error a user reads off the report.
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <string.h>

int cal_lsq2(const double *x1, const double *x2, const double *y, const double *w,
             int n, double *a, double *b)
{
    double s11 = 0, s12 = 0, s22 = 0, s1y = 0, s2y = 0, det;
    int i;
    for (i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        s11 += wi * x1[i] * x1[i];
        s12 += wi * x1[i] * x2[i];
        s22 += wi * x2[i] * x2[i];
        s1y += wi * x1[i] * y[i];
        s2y += wi * x2[i] * y[i];
    }
    det = s11 * s22 - s12 * s12;
    if (!(fabs(det) > 1e-300 * (s11 * s22 + 1e-300)) || n < 2) {
        /* Collinear columns: fall back to the one-parameter fit on x1+x2
        ** shape, split so that a and b stay non-negative and meaningful. */
        if (s11 + s22 <= 0)
            return -1;
        if (s11 >= s22) {
            *a = s1y / s11;
            *b = 0;
        } else {
            *a = 0;
            *b = s2y / s22;
        }
        return 0;
    }
    *a = (s1y * s22 - s2y * s12) / det;
    *b = (s2y * s11 - s1y * s12) / det;
    /* Machine constants are costs: a negative one means the data cannot
    ** tell the two apart, so fit the other alone (non-negative LSQ for
    ** two unknowns). */
    if (*a < 0 || *b < 0) {
        double a1 = s1y / s11, b2 = s2y / s22;
        double r1 = 0, r2 = 0;
        for (i = 0; i < n; i++) {
            double wi = w ? w[i] : 1.0, e1 = y[i] - a1 * x1[i], e2 = y[i] - b2 * x2[i];
            r1 += wi * e1 * e1;
            r2 += wi * e2 * e2;
        }
        if (r1 <= r2 && a1 >= 0) {
            *a = a1;
            *b = 0;
        } else {
            *a = 0;
            *b = b2 > 0 ? b2 : 0;
        }
    }
    return 0;
}

/* y = c + a·x1 + b·x2, weighted; by Cramer's rule on the normal
** equations.  Falls back to c = 0 (cal_lsq2) when a term comes out
** negative or the system is singular. */
static int lsq3(const double *x1, const double *x2, const double *y, const double *w, int n,
                double *a, double *b, double *c)
{
    double S[3][3] = { { 0 } }, R[3] = { 0 }, det, M[3][3], sol[3];
    int i, j, k;
    for (i = 0; i < n; i++) {
        double v[3] = { 1, x1[i], x2[i] }, wi = w ? w[i] : 1;
        for (j = 0; j < 3; j++) {
            R[j] += wi * v[j] * y[i];
            for (k = 0; k < 3; k++)
                S[j][k] += wi * v[j] * v[k];
        }
    }
#define DET3(m) ((m)[0][0]*((m)[1][1]*(m)[2][2]-(m)[1][2]*(m)[2][1]) \
               - (m)[0][1]*((m)[1][0]*(m)[2][2]-(m)[1][2]*(m)[2][0]) \
               + (m)[0][2]*((m)[1][0]*(m)[2][1]-(m)[1][1]*(m)[2][0]))
    det = DET3(S);
    if (n >= 4 && fabs(det) > 1e-300) {
        for (k = 0; k < 3; k++) {
            memcpy(M, S, sizeof M);
            for (j = 0; j < 3; j++)
                M[j][k] = R[j];
            sol[k] = DET3(M) / det;
        }
        if (sol[0] >= 0 && sol[1] >= 0 && sol[2] >= 0) {
            *c = sol[0];
            *a = sol[1];
            *b = sol[2];
            return 0;
        }
    }
#undef DET3
    *c = 0;
    return cal_lsq2(x1, x2, y, w, n, a, b);
}

/* Weighted fit over the runs selected by `use` (NULL = all). */
static int fit_subset(const CalRun *r, int n, const char *skip_model,
                      double *alpha, double *beta, int counts_form, double *c)
{
    double x1[4096], x2[4096], y[4096], w[4096];
    int i, m = 0;
    for (i = 0; i < n && m < 4096; i++) {
        if (skip_model && strcmp(r[i].model, skip_model) == 0)
            continue;
        if (!(r[i].spr > 0))
            continue;
        x1[m] = counts_form ? r[i].cells : r[i].ct;
        x2[m] = counts_form ? r[i].tests : r[i].mct;
        y[m] = r[i].spr;
        w[m] = 1.0 / (r[i].spr * r[i].spr);
        m++;
    }
    if (m < 1)
        return -1;
    if (c)
        return lsq3(x1, x2, y, w, m, alpha, beta, c);
    return cal_lsq2(x1, x2, y, w, m, alpha, beta);
}

static double r_squared(const CalRun *r, int n, double a, double b, int counts_form, double c)
{
    double mean = 0, ss_tot = 0, ss_res = 0;
    int i, m = 0;
    for (i = 0; i < n; i++)
        if (r[i].spr > 0)
            mean += r[i].spr, m++;
    if (m == 0)
        return 0;
    mean /= m;
    for (i = 0; i < n; i++) {
        double p;
        if (!(r[i].spr > 0))
            continue;
        p = counts_form ? c + a * r[i].cells + b * r[i].tests : a * r[i].ct + b * r[i].mct;
        ss_res += (r[i].spr - p) * (r[i].spr - p);
        ss_tot += (r[i].spr - mean) * (r[i].spr - mean);
    }
    return ss_tot > 0 ? 1.0 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
}

/* Leave-one-model-out: fit without each model, predict its runs. */
static double loo_mape(const CalRun *r, int n)
{
    double sum = 0;
    int i, m = 0;
    for (i = 0; i < n; i++) {
        double a, b;
        if (!(r[i].spr > 0))
            continue;
        if (fit_subset(r, n, r[i].model, &a, &b, 0, NULL) < 0)
            continue;           /* only one model: no out-of-sample figure */
        sum += fabs((a * r[i].ct + b * r[i].mct) - r[i].spr) / r[i].spr;
        m++;
    }
    return m ? 100.0 * sum / m : NAN;
}

/* The same for the counts form (what a probe predicts with). */
static double loo_mape_counts(const CalRun *r, int n)
{
    double sum = 0;
    int i, m = 0;
    for (i = 0; i < n; i++) {
        double a, b, c;
        if (!(r[i].spr > 0) || fit_subset(r, n, r[i].model, &a, &b, 1, &c) < 0)
            continue;
        sum += fabs((c + a * r[i].cells + b * r[i].tests) - r[i].spr) / r[i].spr;
        m++;
    }
    return m ? 100.0 * sum / m : NAN;
}

int cal_fit(CalRun *runs, int n, CalFit *fit, RcErr *err)
{
    int i, have_counts = 1;
    memset(fit, 0, sizeof *fit);
    if (n < 2)
        return rc_fail(err, NULL, 0, "need at least 2 runs to fit alpha and beta (got %d)", n);
    if (n > 4096)
        return rc_fail(err, NULL, 0, "too many runs (limit is 4096)");
    for (i = 0; i < n; i++) {
        if (runs[i].rays > 0 && runs[i].seconds > 0)
            runs[i].spr = runs[i].seconds / runs[i].rays;
        if (runs[i].cells <= 0)
            have_counts = 0;
    }
    if (fit_subset(runs, n, NULL, &fit->alpha, &fit->beta, 0, NULL) < 0)
        return rc_fail(err, NULL, 0, "runs do not determine alpha and beta");
    for (i = 0; i < n; i++)
        runs[i].pred_spr = fit->alpha * runs[i].ct + fit->beta * runs[i].mct;
    fit->r2 = r_squared(runs, n, fit->alpha, fit->beta, 0, 0);
    fit->loo_mape = loo_mape(runs, n);
    if (have_counts &&
        fit_subset(runs, n, NULL, &fit->a_cells, &fit->b_tests, 1, &fit->c_ray) == 0) {
        fit->r2_counts = r_squared(runs, n, fit->a_cells, fit->b_tests, 1, fit->c_ray);
        fit->loo_mape_counts = loo_mape_counts(runs, n);
    }
    fit->nruns = n;
    return 0;
}
