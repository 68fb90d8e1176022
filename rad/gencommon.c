/*
** gencommon.c — the set-up gensurf, genrev and genworm share: PI, the
** spline functions they add to the library, -e/-f, the header line.
*/
#include "rad/gen.h"
#include "rad/genmisc.h"

#include <math.h>
#include <string.h>

/* Cubic segments through the control values a1..a4 at parameter a5,
** summed as the stock binaries sum them (see rc_fdot). */
static double l_hermite(Calc *c, void *ud)
{
    double t = calc_arg(c, 5), a1 = calc_arg(c, 1), s, a2, a3, a4;
    (void)ud;
    s = fma(fma(2.0, t, -3.0) * t, t, 1.0);
    a2 = calc_arg(c, 2);
    s = fma(a1, s, a2 * fma(-2.0, t, 3.0) * t * t);
    a3 = calc_arg(c, 3);
    s = fma(a3 * fma(t - 2.0, t, 1.0), t, s);
    a4 = calc_arg(c, 4);
    return fma(a4 * (t - 1.0) * t, t, s);
}

static double l_bezier(Calc *c, void *ud)
{
    double t = calc_arg(c, 5), a1 = calc_arg(c, 1), s, a2, a3, a4;
    (void)ud;
    s = fma(t, fma(t, 3. - t, -3.), 1.);
    a2 = calc_arg(c, 2);
    s = fma(a1, s, a2 * 3. * t * fma(t, t - 2., 1.));
    a3 = calc_arg(c, 3);
    s = fma(a3 * 3. * t * t, 1. - t, s);
    a4 = calc_arg(c, 4);
    return fma(a4 * t * t, t, s);
}

static double l_bspline(Calc *c, void *ud)
{
    double t = calc_arg(c, 5), a1 = calc_arg(c, 1), s, a2, a3, a4;
    double t6 = 1. / 6. * t;            /* shared, so not fused */
    (void)ud;
    s = fma(t, fma(t, 1. / 2. - t6, -1. / 2.), 1. / 6.);
    a2 = calc_arg(c, 2);
    s = fma(a1, s, a2 * fma(t * t, fma(1. / 2., t, -1.), 2. / 3.));
    a3 = calc_arg(c, 3);
    s = fma(a3, fma(t, fma(t, fma(-1. / 2., t, 1. / 2.), 1. / 2.), 1. / 6.), s);
    a4 = calc_arg(c, 4);
    return fma(a4, t6 * t * t, s);
}

Calc *gen_calc_new(RcErr *err)
{
    Calc *c = calc_new();
    if (c == NULL) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    if (calc_set_const(c, "PI", 3.14159265358979323846, err) < 0 ||
        calc_set_lib(c, "hermite", 5, 1, l_hermite, NULL, err) < 0 ||
        calc_set_lib(c, "bezier", 5, 1, l_bezier, NULL, err) < 0 ||
        calc_set_lib(c, "bspline", 5, 1, l_bspline, NULL, err) < 0) {
        calc_free(c);
        return NULL;
    }
    return c;
}

int gen_calc_option(Calc *c, const char *dir, int argc, char **argv, int *i, RcErr *err)
{
    const char *a = argv[*i];
    if (strcmp(a, "-e") && strcmp(a, "-f"))
        return 0;
    if (*i + 1 >= argc)
        return rc_fail(err, NULL, 0, "%s needs a value", a);
    (*i)++;
    if (a[1] == 'e')
        return calc_compile(c, "-e", 1, 0, argv[*i], strlen(argv[*i]), err) < 0 ? -1 : 1;
    return calc_compile_file(c, dir, argv[*i], err) < 0 ? -1 : 1;
}

int gen_define(Calc *c, const char *fname, const char *params, const char *what,
               const char *expr, RcErr *err)
{
    RcBuf b = {0};
    int rc, shift;
    rc_buf_printf(&b, "%s(%s)=", fname, params);
    shift = (int)b.len;
    rc_buf_printf(&b, "%s;", expr);
    rc = b.oom ? rc_fail(err, NULL, 0, "memory limit reached")
               : calc_compile(c, what, 1, shift, b.s, b.len, err);
    rc_buf_free(&b);
    return rc;
}

int gen_count(Calc *c, const char *what, const char *expr, long max, long *n, RcErr *err)
{
    double v;
    if (calc_eval_string(c, what, expr, &v, err) < 0)
        return -1;
    v += .5;
    if (!(v >= 1.0))
        return 0;
    if (v >= (double)max + 1.0)
        return rc_fail(err, NULL, 0, "%s = %.6g: more than %ld", what, v - .5, max);
    *n = (long)v;
    return 1;
}

void gen_header(RcBuf *out, int argc, char **argv)
{
    rad_gen_header(out, argc, argv);        /* one header for every generator */
}
