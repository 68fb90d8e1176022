/*
** calclib.c — the library functions of the expression language, with
** Radiance's semantics: if(c, a, b) takes a when c > 0; select(i, a1,
** a2, ...) gives a_i (select(0, ...) the count); max and min take any
** number of arguments; rand(x) is Radiance's hash of x into [0, 1).
** Functions the generators add (hermite, bezier, bspline, ...) go in
** the same table.
*/
#include "rad/calcint.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#define A(i) calc_arg(c, (i))

static double l_if(Calc *c, void *ud)
{
    (void)ud;
    return A(1) > 0.0 ? A(2) : A(3);
}

static double l_select(Calc *c, void *ud)
{
    int narg = calc_nargs(c), n;
    double a1 = A(1);
    (void)ud;
    if (a1 < -.5 || !(a1 + .5 < narg)) {    /* also NaN, and no int overflow */
        c->cerrno = EDOM;
        return 0.0;
    }
    n = (int)(a1 + .5);
    if (n == 0)
        return narg - 1;
    return A(n + 1);
}

static double l_max(Calc *c, void *ud)
{
    int n = calc_nargs(c);
    double vmax = A(1);
    (void)ud;
    while (n > 1) {
        double v = A(n--);
        if (vmax < v)
            vmax = v;
    }
    return vmax;
}

static double l_min(Calc *c, void *ud)
{
    int n = calc_nargs(c);
    double vmin = A(1);
    (void)ud;
    while (n > 1) {
        double v = A(n--);
        if (vmin > v)
            vmin = v;
    }
    return vmin;
}

static double l_rand(Calc *c, void *ud)
{
    double x = A(1);
    (void)ud;
    x *= 1.0 / fma(x, x, 1.0) + 2.71828182845904;    /* fused in the stock build */
    x += .785398163397447 - floor(x);
    x = 1e5 / x;
    return x - floor(x);
}

static double l_floor(Calc *c, void *ud) { (void)ud; return floor(A(1)); }
static double l_ceil(Calc *c, void *ud)  { (void)ud; return ceil(A(1)); }
static double l_sqrt(Calc *c, void *ud)  { (void)ud; return sqrt(A(1)); }
static double l_sin(Calc *c, void *ud)   { (void)ud; return sin(A(1)); }
static double l_cos(Calc *c, void *ud)   { (void)ud; return cos(A(1)); }
static double l_tan(Calc *c, void *ud)   { (void)ud; return tan(A(1)); }
static double l_asin(Calc *c, void *ud)  { (void)ud; return asin(A(1)); }
static double l_acos(Calc *c, void *ud)  { (void)ud; return acos(A(1)); }
static double l_atan(Calc *c, void *ud)  { (void)ud; return atan(A(1)); }
static double l_exp(Calc *c, void *ud)   { (void)ud; return exp(A(1)); }
static double l_log(Calc *c, void *ud)   { (void)ud; return log(A(1)); }
static double l_log10(Calc *c, void *ud) { (void)ud; return log10(A(1)); }

static double l_atan2(Calc *c, void *ud)
{
    double y = A(1);
    (void)ud;
    return atan2(y, A(2));
}

static const struct { const char *name; int nargs; CalcLibFn fn; } STD[] = {
    { "acos", 1, l_acos }, { "asin", 1, l_asin }, { "atan", 1, l_atan },
    { "atan2", 2, l_atan2 }, { "ceil", 1, l_ceil }, { "cos", 1, l_cos },
    { "exp", 1, l_exp }, { "floor", 1, l_floor }, { "if", 3, l_if },
    { "log", 1, l_log }, { "log10", 1, l_log10 }, { "max", 1, l_max },
    { "min", 1, l_min }, { "rand", 1, l_rand }, { "select", 1, l_select },
    { "sin", 1, l_sin }, { "sqrt", 1, l_sqrt }, { "tan", 1, l_tan },
};

const CalcLib *calc_lib_find(const Calc *c, const char *name)
{
    int i;
    for (i = 0; i < c->nlib; i++)
        if (!strcmp(c->lib[i].name, name))
            return &c->lib[i];
    return NULL;
}

int calc_set_lib(Calc *c, const char *name, int nargs, int constant,
                 CalcLibFn fn, void *ud, RcErr *err)
{
    CalcLib *lib = (CalcLib *)calc_lib_find(c, name);
    if (strlen(name) > CALC_MAX_NAME)
        return rc_fail(err, NULL, 0, "library function name '%.40s...' too long", name);
    if (lib == NULL) {
        if (c->nlib >= CALC_MAXLIB)
            return rc_fail(err, NULL, 0, "too many library functions (limit is %d)",
                           CALC_MAXLIB);
        lib = &c->lib[c->nlib++];
        strcpy(lib->name, name);
    }
    lib->nargs = nargs;
    lib->constant = constant;
    lib->fn = fn;
    lib->ud = ud;
    return 0;
}

int calc_lib_init(Calc *c)
{
    size_t i;
    for (i = 0; i < sizeof STD / sizeof STD[0]; i++)
        if (calc_set_lib(c, STD[i].name, STD[i].nargs, 1, STD[i].fn, NULL, NULL) < 0)
            return -1;
    return 0;
}
