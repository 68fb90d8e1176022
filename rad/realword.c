/*
** realword.c — a real argument word to its double, bit for bit what
** strtod() makes of it, without strtod's cost for the usual short word.
**
** A word of at most 19 significant digits is m * 10^e for an integer m.
** When m <= 2^53 and |e| <= 22 both m and 10^|e| are exact doubles, so
** one IEEE multiplication or division, rounded once, gives the word's
** value correctly rounded: what strtod promises (Clinger's fast path;
** glibc's strtod rounds correctly, and both follow the rounding mode).  Every other word goes to
** strtod itself.  Scene numbers ("0.0246914", "-1.48541", "12") nearly
** always take the fast path.  test/t_realword.c checks it against strtod.
*/
#include "rad/realword.h"

#include <float.h>
#include <stdint.h>
#include <stdlib.h>

#define MAX_DIGITS 19           /* m < 10^19 fits in 64 bits */
#define EXACT_POW  22           /* 10^22 is the largest exact power of ten */

static const double pow10[EXACT_POW + 1] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

static int is_digit(int c)
{
    return c >= '0' && c <= '9';
}

/* Digits from *pp into m (leading zeros skipped); counts kept for the
** caller.  frac: after the point, where each digit taken lowers e. */
static void take_digits(const char **pp, uint64_t *m, int *sig, int *e, int *any, int frac)
{
    const char *p = *pp;
    for (; is_digit((unsigned char)*p); p++) {
        int d = *p - '0';
        *any = 1;
        if (*m == 0 && d == 0) {
            *e -= frac;         /* a leading zero: only its place counts */
            continue;
        }
        if (*sig < MAX_DIGITS)
            *m = *m * 10 + (uint64_t)d;
        (*sig)++;               /* past MAX_DIGITS: not exact here (strtod) */
        *e -= frac;
    }
    *pp = p;
}

int rad_real_word(const char *w, double *v)
{
    const char *p = w;
    uint64_t m = 0;
    int neg = 0, sig = 0, e = 0, any = 0, x = 0, xneg = 0;
    double d;

    if (*p == '+' || *p == '-')
        neg = *p++ == '-';
    take_digits(&p, &m, &sig, &e, &any, 0);
    if (*p == '.') {
        p++;
        take_digits(&p, &m, &sig, &e, &any, 1);
    }
    if (!any)
        return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            xneg = *p++ == '-';
        if (!is_digit((unsigned char)*p))
            return 0;
        for (; is_digit((unsigned char)*p); p++)
            if (x < 100000)         /* beyond, e is far out of range anyway */
                x = x * 10 + (*p - '0');
    }
    if (*p != '\0')
        return 0;
    e += xneg ? -x : x;
#if FLT_EVAL_METHOD == 0        /* doubles computed as doubles (no x87 excess) */
    if (m == 0) {
        *v = neg ? -0.0 : 0.0;
        return 1;
    }
    if (sig <= MAX_DIGITS && m <= (UINT64_C(1) << 53) && e >= -EXACT_POW && e <= EXACT_POW) {
        d = neg ? -(double)m : (double)m;      /* exact; the sign before the
                                                ** rounding, as strtod has it */
        *v = e < 0 ? d / pow10[-e] : d * pow10[e];
        return 1;
    }
#endif
    *v = strtod(w, NULL);
    return 1;
}
