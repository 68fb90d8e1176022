/*
** nnls.c — weighted non-negative least squares for a handful of unknowns
** (Lawson and Hanson's active-set method): min sum w_i (A_i x - y_i)^2
** subject to x >= 0.  Costs must not come out negative, so the rpict time
** fit uses this rather than plain least squares.
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <string.h>

#define MAXP CAL_NTERMS

/* Solve the normal equations restricted to the columns in `set` (p
** unknowns, the others 0) by Gaussian elimination with pivoting. */
static int solve_subset(const double *A, const double *y, const double *w, int n, int p,
                        const int *set, double *z)
{
    double M[MAXP][MAXP + 1];
    int idx[MAXP], m = 0;
    for (int j = 0; j < p; j++)
        if (set[j])
            idx[m++] = j;
    for (int a = 0; a < m; a++) {
        for (int b = 0; b <= m; b++)
            M[a][b] = 0;
        for (int i = 0; i < n; i++) {
            double wa = w[i] * A[i * p + idx[a]];
            for (int b = 0; b < m; b++)
                M[a][b] += wa * A[i * p + idx[b]];
            M[a][m] += wa * y[i];
        }
    }
    for (int c = 0; c < m; c++) {
        int piv = c;
        for (int r = c + 1; r < m; r++)
            if (fabs(M[r][c]) > fabs(M[piv][c]))
                piv = r;
        if (fabs(M[piv][c]) < 1e-300)
            return -1;
        for (int b = 0; b <= m; b++) {
            double t = M[c][b];
            M[c][b] = M[piv][b];
            M[piv][b] = t;
        }
        for (int r = 0; r < m; r++) {
            if (r == c)
                continue;
            double f = M[r][c] / M[c][c];
            for (int b = c; b <= m; b++)
                M[r][b] -= f * M[c][b];
        }
    }
    memset(z, 0, sizeof(double) * (size_t)p);
    for (int a = 0; a < m; a++)
        z[idx[a]] = M[a][m] / M[a][a];
    return 0;
}

/* The gradient of the objective's negative half: A^T W (y - A x). */
static void gradient(const double *A, const double *y, const double *w, int n, int p,
                     const double *x, double *g)
{
    for (int j = 0; j < p; j++)
        g[j] = 0;
    for (int i = 0; i < n; i++) {
        double r = y[i];
        for (int j = 0; j < p; j++)
            r -= A[i * p + j] * x[j];
        for (int j = 0; j < p; j++)
            g[j] += w[i] * A[i * p + j] * r;
    }
}

int cal_nnls(const double *A, const double *y, const double *w, int n, int p, double *x)
{
    int set[MAXP] = { 0 };
    double g[MAXP], z[MAXP];
    if (p > MAXP || n < 1)
        return -1;
    memset(x, 0, sizeof(double) * (size_t)p);
    for (int outer = 0; outer < 3 * p + 10; outer++) {
        int jmax = -1;
        gradient(A, y, w, n, p, x, g);
        for (int j = 0; j < p; j++)
            if (!set[j] && g[j] > 1e-12 * (1 + fabs(g[j])) && (jmax < 0 || g[j] > g[jmax]))
                jmax = j;
        if (jmax < 0)
            return 0;
        set[jmax] = 1;
        for (int inner = 0; inner < 3 * p + 10; inner++) {
            if (solve_subset(A, y, w, n, p, set, z) < 0) {
                set[jmax] = 0;
                return 0;
            }
            double alpha = 1.0;
            int neg = 0;
            for (int j = 0; j < p; j++)
                if (set[j] && z[j] <= 0) {
                    neg = 1;
                    if (x[j] - z[j] > 0 && x[j] / (x[j] - z[j]) < alpha)
                        alpha = x[j] / (x[j] - z[j]);
                }
            if (!neg) {
                memcpy(x, z, sizeof(double) * (size_t)p);
                break;
            }
            for (int j = 0; j < p; j++) {
                x[j] += alpha * (z[j] - x[j]);
                if (set[j] && x[j] <= 1e-300) {
                    x[j] = 0;
                    set[j] = 0;
                }
            }
        }
    }
    return 0;
}
