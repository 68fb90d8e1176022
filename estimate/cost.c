/*
** cost.c — eqs 6, 7 and 8: the mean blocking factor, the traversal cost
** Ct and the cost per ray Cray.
**
** Eq 7 is used exactly as printed.  With N = 2^D̄ and F = floor(N):
**
**   Ct = Σ_{i=1..F} i p (1-p)^(i-1) + N (N-F) p (1-p)^(N-F) + N (1-p)^N
**
** The first term is the expected index of the blocking cell among the
** first F cells, the last is "never blocked: all N cells".  The middle
** term is the paper's correction for a non-integer N; it is odd (its
** exponent is the fraction N-F, not F) but it is what the paper wrote,
** and the issue asks for it as written.  Its value is reported apart so
** the validation study can judge it.
*/
#include <math.h>

#include "estimate/estimate.h"

void est_mean_add(EstMean *m, int h, double p)
{
    double w8 = ldexp(1.0, -3 * h), w4 = ldexp(1.0, -2 * h);
    m->w8 += w8;
    m->pw8 += p * w8;
    m->w4 += w4;
    m->pw4 += p * w4;
}

double est_mean_avg8(const EstMean *m)
{
    return m->w8 > 0 ? m->pw8 / m->w8 : 0.0;
}

double est_mean_avg4(const EstMean *m)
{
    return m->w4 > 0 ? m->pw4 / m->w4 : 0.0;
}

/* Σ_{i=1..F} i p q^(i-1), left to right.  The terms only shrink once
** q^(i-1) has underflowed to 0, so the loop may stop there. */
static int first_term(double f, double p, double *sum, RcErr *err)
{
    double q = 1.0 - p, qi = 1.0, s = 0.0, i;
    if (p == 0.0) {
        *sum = 0.0;
        return 0;
    }
    if (f > EST_CT_MAXN && pow(q, EST_CT_MAXN) > 0.0)
        return rc_fail(err, NULL, 0, "eq 7: 2^D = %g cells is too many to sum", f);
    for (i = 1.0; i <= f; i += 1.0) {
        s += i * p * qi;
        qi *= q;
        if (qi == 0.0)
            break;
    }
    *sum = s;
    return 0;
}

int est_ct(double dbar, double p, EstCt *out, RcErr *err)
{
    double n, f, q;
    if (!(dbar >= 0 && dbar <= OCT_MAXDEPTH) || !(p >= 0 && p <= 1))
        return rc_fail(err, NULL, 0, "eq 7: depth %g or blocking factor %g out of range",
                       dbar, p);
    n = pow(2.0, dbar);
    f = floor(n);
    q = 1.0 - p;
    out->n = n;
    if (first_term(f, p, &out->sum, err) < 0)
        return -1;
    out->mid = n * (n - f) * p * pow(q, n - f);
    out->tail = n * pow(q, n);
    out->ct = (out->sum + out->mid) + out->tail;
    return 0;
}

void est_apply_machine(EstResult *r)
{
    double a = r->machine.have ? r->machine.alpha : 1.0;
    double b = r->machine.have ? r->machine.beta : 1.0;
    r->cray = a * r->ct.ct + b * r->mct;
}
