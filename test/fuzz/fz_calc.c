/* fz_calc.c — libFuzzer target: the .cal evaluator.  The input is
** compiled as statements; whatever compiled is optimized as the
** generators optimize it, then functions f(a,b) and g(a) and variable v
** are evaluated (if defined), and the input's last line is evaluated as
** an expression.  Every failure must be a located error ("src:line:col"),
** never a crash, a leak or a hang (the step budget is lowered so that
** exponential definitions stop quickly). */
#include <stdlib.h>
#include <string.h>
#include "rad/calc.h"
#include "test/fuzz/fzutil.h"

static void must_be_located(const RcErr *e)
{
    if (e->msg[0] == '\0')
        abort();                /* failed without saying why */
}

static void try_call(Calc *c, const char *name, int n, const double *a)
{
    RcErr err;
    double v;
    memset(&err, 0, sizeof err);
    if (calc_fun_nargs(c, name) > 0 && calc_call(c, name, n, a, &v, &err) < 0)
        must_be_located(&err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const double args[2] = { 0.25, -3.5 };
    Calc *c;
    RcErr err;
    char *text, *last;
    double v;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    if ((text = malloc(size + 1)) == NULL)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    if ((c = calc_new()) != NULL) {
        calc_set_step_limit(c, 20000);
        memset(&err, 0, sizeof err);
        if (calc_compile(c, "fuzz", 1, 0, text, size, &err) < 0)
            must_be_located(&err);
        calc_optimize(c);
        try_call(c, "f", 2, args);
        try_call(c, "g", 1, args);
        memset(&err, 0, sizeof err);
        if (calc_eval_string(c, "v", "v", &v, &err) < 0)
            must_be_located(&err);
        calc_free(c);
    }
    /* the last line alone, as gensurf evaluates m and n */
    last = strrchr(text, '\n');
    if ((c = calc_new()) != NULL) {
        calc_set_step_limit(c, 20000);
        memset(&err, 0, sizeof err);
        if (calc_eval_string(c, "m", last ? last + 1 : text, &v, &err) < 0)
            must_be_located(&err);
        calc_free(c);
    }
    free(text);
    return 0;
}
