/*
** calceval.c — evaluating expression trees as Radiance's calcomp does.
**
** Names are bound when evaluated, so a definition may use one made after
** it.  A variable's value is kept: a ':' constant once computed, a '='
** variable until the clock moves (the generators move it once, so their
** variables are computed once).  A call's arguments are computed when
** the callee first asks for them, in the caller's context, and the first
** ten are kept; that is what lets `f(n) = if(n, n*f(n-1), 1)` end.
** Radiance's cal_errno is kept in c->cerrno with the same set and reset
** points, as a domain error inside an argument zeroes the library call
** around it too.
*/
#include "rad/calcint.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* ---- names --------------------------------------------------------------- */

static unsigned hash_name(const char *s)
{
    unsigned h = 5381;
    while (*s)
        h = h * 33 + (unsigned char)*s++;
    return h % CALC_NHASH;
}

/* Radiance's qualified name in the global context: a leading and a
** trailing context mark are dropped. */
static const char *qualify(const char *name, char *buf)
{
    size_t n;
    if (*name == '`')
        name++;
    n = strlen(name);
    if (n > CALC_MAX_NAME + 1)
        n = CALC_MAX_NAME + 1;
    memcpy(buf, name, n);
    buf[n] = '\0';
    if (n > 0 && buf[n - 1] == '`')
        buf[n - 1] = '\0';
    return buf;
}

CalcVar *calc_var_find(const Calc *c, const char *name)
{
    char buf[CALC_MAX_NAME + 2];
    CalcVar *v;
    name = qualify(name, buf);
    for (v = c->hash[hash_name(name)]; v; v = v->next)
        if (!strcmp(v->name, name))
            return v;
    return NULL;
}

CalcVar *calc_var_get(Calc *c, const char *name)
{
    char buf[CALC_MAX_NAME + 2];
    CalcVar *v = calc_var_find(c, name);
    unsigned h;
    if (v)
        return v;
    name = qualify(name, buf);
    if ((v = rc_arena_alloc(c->arena, sizeof *v)) == NULL ||
        (v->name = rc_arena_strdup(c->arena, name)) == NULL)
        return NULL;
    v->def = NULL;
    h = hash_name(name);
    v->next = c->hash[h];
    c->hash[h] = v;
    return v;
}

int calc_is_const_fun(const Calc *c, const CalcNode *n)
{
    const CalcLib *lib;
    if (n->type != CN_VAR)
        return 0;
    if (n->var->def)
        return n->var->def->nparams >= 0 && n->var->def->assign == ':';
    lib = calc_lib_find(c, n->var->name);
    return lib && lib->constant;
}

/* ---- evaluation ------------------------------------------------------------ */

static int fail_node(Calc *c, const CalcNode *n, const char *fmt, const char *name)
{
    if (n)
        return calc_fail_at(c, n->src, n->line, n->col, fmt, name);
    return calc_fail_at(c, "evaluation", 0, 0, fmt, name);
}

static double var_value(Calc *c, CalcVar *v, const CalcNode *at)
{
    CalcDef *d = v->def;
    if (d == NULL || d->nparams >= 0) {
        fail_node(c, at, "undefined variable '%s'", v->name);
        return 0.0;
    }
    if (d->expr->type == CN_NUM)
        return d->expr->num;
    if (c->eclock >= CALC_CLOCK_MAX)
        c->eclock = 1;
    if (d->tick < CALC_CLOCK_MAX && (d->tick == 0 || d->tick != c->eclock)) {
        /* marked before computing, as Radiance does: a variable that uses
        ** itself sees its old value instead of recursing for ever */
        d->tick = d->assign == ':' ? CALC_CLOCK_MAX : c->eclock;
        d->value = calc_value(c, d->expr);
    }
    return d->value;
}

static double lib_call(Calc *c, const char *name, const CalcNode *at)
{
    const CalcLib *lib = calc_lib_find(c, name);
    double d;
    if (lib == NULL) {
        fail_node(c, at, "undefined function '%s'", name);
        return 0.0;
    }
    c->cerrno = 0;
    d = lib->fn(c, lib->ud);
    if (c->failed)
        return 0.0;
    if (c->cerrno == 0 && (isnan(d) || isinf(d)))
        c->cerrno = isnan(d) ? EDOM : ERANGE;
    if (c->cerrno) {
        if (!c->warned_domain++)
            rc_warn(at ? at->src : NULL, at ? at->line : 0,
                    "%s(): %s error, using 0 (as Radiance does)", name,
                    c->cerrno == EDOM ? "domain" : "range");
        return 0.0;
    }
    return d;
}

/* The function an argument stands for, through the chain of callers. */
static CalcVar *arg_function(Calc *c, int n, const CalcNode *at)
{
    const CalcAct *a;
    const CalcNode *k;
    for (a = c->cur; a && n > 0; a = a->prev) {
        int i;
        if (a->fun == NULL)
            break;
        for (k = a->fun->kid, i = 0; k && i < n; i++)
            k = k->next;
        if (k == NULL) {
            fail_node(c, at, "%s(): too few arguments", a->name);
            return NULL;
        }
        if (k->type == CN_VAR)
            return k->var;
        if (k->type != CN_ARG)
            break;
        n = k->arg;
    }
    fail_node(c, at, "%s(): argument not a function", a ? a->name : "?");
    return NULL;
}

static double call(Calc *c, const CalcNode *n)
{
    double alist[CALC_ALIST], v;
    const CalcNode *f = n->kid;
    CalcVar *var = f->type == CN_VAR ? f->var : arg_function(c, f->arg, f);
    CalcAct act;
    if (var == NULL)
        return 0.0;
    act.name = var->name;
    act.prev = c->cur;
    act.ap = alist;
    act.an = 0;
    act.fun = n;
    c->cur = &act;
    if (var->def && var->def->nparams >= 0)
        v = calc_value(c, var->def->expr);
    else
        v = lib_call(c, var->name, n);
    c->cur = act.prev;
    return v;
}

double calc_arg(Calc *c, int i)
{
    CalcAct *a = c->cur;
    const CalcNode *k;
    double v;
    int n = i - 1, j;
    if (a == NULL || n < 0) {
        calc_fail_at(c, "evaluation", 0, 0, "bad call to argument");
        return 0.0;
    }
    if (n < 64 && ((a->an >> n) & 1))
        return a->ap[n];
    for (k = a->fun ? a->fun->kid : NULL, j = 0; k && j <= n; j++)
        k = k->next;
    if (k == NULL) {
        fail_node(c, a->fun, "%s(): too few arguments", a->name);
        return 0.0;
    }
    c->cur = a->prev;               /* arguments belong to the caller */
    v = calc_value(c, k);
    c->cur = a;
    if (n < CALC_ALIST) {
        a->ap[n] = v;
        a->an |= 1UL << n;
    }
    return v;
}

int calc_nargs(Calc *c)
{
    int n = 0;
    if (c->cur == NULL)
        return 0;
    if (c->cur->fun == NULL) {
        while (n < 64 && ((c->cur->an >> n) & 1))
            n++;
        return n;
    }
    return c->cur->fun->nkids - 1;
}

static double power(Calc *c, const CalcNode *n)
{
    double a, b, d;
    c->cerrno = 0;
    a = calc_value(c, n->kid);
    b = calc_value(c, n->kid->next);
    d = pow(a, b);
    if (c->cerrno == 0 && (isnan(d) || isinf(d)))
        c->cerrno = isnan(d) ? EDOM : ERANGE;
    if (c->cerrno) {
        if (!c->warned_domain++)
            rc_warn(n->src, n->line, "illegal power, using 0 (as Radiance does)");
        return 0.0;
    }
    return d;
}

static double operate(Calc *c, const CalcNode *n)
{
    const CalcNode *k;
    double v, den;
    switch (n->type) {
    case '+':
        for (v = 0, k = n->kid; k; k = k->next)     /* from 0: -0 + -0 is 0 */
            v += calc_value(c, k);
        return v;
    case '*':
        for (v = 1, k = n->kid; k; k = k->next)
            v *= calc_value(c, k);
        return v;
    case '-':
        v = calc_value(c, n->kid);
        return v - calc_value(c, n->kid->next);
    case '/':
        den = calc_value(c, n->kid->next);          /* Radiance computes it first */
        if (den == 0.0 && !c->failed) {
            calc_fail_at(c, n->src, n->line, n->col, "division by zero");
            return 0.0;
        }
        return calc_value(c, n->kid) / den;
    case '^':
        return power(c, n);
    }
    calc_fail_at(c, n->src, n->line, n->col, "bad expression");
    return 0.0;
}

double calc_value(Calc *c, const CalcNode *n)
{
    double v;
    if (c->failed)
        return 0.0;
    if (++c->total_steps > CALC_MAX_TOTAL_STEPS) {
        calc_fail_at(c, n->src, n->line, n->col, "evaluations take more than %ld steps in all",
                     (long)CALC_MAX_TOTAL_STEPS);
        return 0.0;
    }
    if (++c->steps > c->max_steps) {
        calc_fail_at(c, n->src, n->line, n->col, "evaluation takes more than %ld steps",
                     c->max_steps);
        return 0.0;
    }
    if (++c->depth > CALC_MAX_DEPTH) {
        calc_fail_at(c, n->src, n->line, n->col, "evaluation nested deeper than %d "
                     "levels (a definition that calls itself without end?)", CALC_MAX_DEPTH);
        c->depth--;
        return 0.0;
    }
    switch (n->type) {
    case CN_NUM:  v = n->num; break;
    case CN_VAR:  v = var_value(c, n->var, n); break;
    case CN_ARG:
        if (c->cur && n->arg <= 64 && ((c->cur->an >> (n->arg - 1)) & 1))
            v = c->cur->ap[n->arg - 1];
        else
            v = calc_arg(c, n->arg);
        break;
    case CN_FUNC: v = call(c, n); break;
    case CN_NEG:  v = -calc_value(c, n->kid); break;
    default:      v = operate(c, n); break;
    }
    c->depth--;
    return v;
}

/* ---- optimization (Radiance's epflatten and epoptimize) ------------------ */

/* Merge nested sums (products) into one list, then combine its numbers
** into the first one.  The struct copies are Radiance's, side effects
** and all. */
static void flatten(Calc *c, CalcNode *p)
{
    CalcNode *k, *k1 = NULL;
    double combined = 0;
    for (k = p->kid; k; k = k->next)
        while (k->type == p->type && k->nkids > 0) {
            CalcNode *last = k->kid;
            while (last->next)
                last = last->next;
            last->next = k->next;
            p->nkids += k->nkids - 1;
            *k = *k->kid;
        }
    if (!c->rconst)
        return;
    for (k = p->kid; k; k = k->next)
        if (k->type == CN_NUM) {
            if (k1 == NULL)
                combined = (k1 = k)->num;
            else if (p->type == '+')
                combined += k->num;
            else
                combined *= k->num;
        }
    if (k1 == NULL)
        return;
    k1->num = combined;
    while (k1->next)
        if (k1->next->type == CN_NUM) {
            k1->next = k1->next->next;
            p->nkids--;
        } else {
            k1 = k1->next;
        }
    if (p->nkids == 1)
        *p = *p->kid;
}

void calc_optimize_node(Calc *c, CalcNode *n)
{
    CalcNode *k;
    if (n->type == '+' || n->type == '*')
        flatten(c, n);
    if (n->nkids)
        for (k = n->kid; k; k = k->next)
            calc_optimize_node(c, k);
}

void calc_optimize(Calc *c)
{
    int i;
    CalcVar *v;
    if (!c->optimized) {
        c->optimized = 1;
        for (i = 0; i < CALC_NHASH; i++)
            for (v = c->hash[i]; v; v = v->next)
                if (v->def)
                    calc_optimize_node(c, v->def->expr);
    }
    c->eclock++;
}

int calc_fun_nargs(const Calc *c, const char *name)
{
    const CalcVar *v = calc_var_find(c, name);
    const CalcLib *lib;
    if (v && v->def && v->def->nparams >= 0)
        return v->def->nparams;
    lib = calc_lib_find(c, name);
    return lib ? lib->nargs : 0;
}

int calc_call(Calc *c, const char *name, int n, const double *a, double *v, RcErr *err)
{
    CalcAct act;
    CalcVar *var = calc_var_find(c, name);
    c->err = err;
    c->steps = 0;
    if (calc_stopped(c, err) < 0)
        return -1;
    act.name = var ? var->name : name;
    act.prev = c->cur;
    act.ap = (double *)a;           /* never written: all n are known */
    act.an = n < 64 ? (1UL << n) - 1 : ~0UL;
    act.fun = NULL;
    c->cur = &act;
    if (var && var->def && var->def->nparams >= 0)
        *v = calc_value(c, var->def->expr);
    else
        *v = lib_call(c, name, NULL);
    c->cur = act.prev;
    return c->failed ? -1 : 0;
}
