/*
** calcparse.c — statements and expressions of the .cal language, parsed
** by recursive descent as Radiance's calcomp parses them:
**
**   E1 -> E1 (+|-) E2 | E2         E4 -> - E5 | + E5 | E5
**   E2 -> E2 (*|/) E3 | E3         E5 -> ( E1 ) | NUM | NAME | NAME ( E1, ... )
**   E3 -> E4 ^ E3 | E4
**
** so unary minus binds tighter than ^ (-2^2 is 4).  With folding on, the
** parser rewrites as Radiance does: constant subexpressions become
** numbers, x-c becomes x+(-c), x/c becomes x*(1/c), x*0 and 0*x become 0,
** x^0 and 1^x become 1, x^1 becomes x.  These change the last bits of
** results, which is why they are copied and not improved on.
*/
#include "rad/calcint.h"

#include <ctype.h>
#include <string.h>

#define NEXTC(c) ((c)->lx.nextc)
#define CALC_MAX_PARSE_DEPTH 400

CalcNode *calc_node(Calc *c, int type)
{
    CalcNode *n;
    if (c->nnodes >= CALC_MAX_NODES) {
        calc_syntax(c, "expressions too large (more than 1000000 nodes)");
        return NULL;
    }
    if ((n = rc_arena_alloc(c->arena, sizeof *n)) == NULL) {
        calc_syntax(c, "memory limit reached");
        return NULL;
    }
    c->nnodes++;
    memset(n, 0, sizeof *n);
    n->type = type;
    n->height = 1;
    n->src = c->lx.src;
    n->line = c->lx.nline;
    n->col = c->lx.ncol;
    return n;
}

/* Append kid k to n.  Fails when the tree grows too tall to evaluate. */
static int add_kid(Calc *c, CalcNode *n, CalcNode *k)
{
    CalcNode **p = &n->kid;
    while (*p)
        p = &(*p)->next;
    *p = k;
    k->next = NULL;
    n->nkids++;
    if (k->height + 1 > n->height)
        n->height = k->height + 1;
    if (n->height > CALC_MAX_HEIGHT)
        return calc_fail_at(c, n->src, n->line, n->col,
                            "expression nested deeper than %d levels", CALC_MAX_HEIGHT);
    return 0;
}

static CalcNode *number(Calc *c, double v, const CalcNode *at)
{
    CalcNode *n = calc_node(c, CN_NUM);
    if (n) {
        n->num = v;
        n->line = at->line;
        n->col = at->col;
        n->src = at->src;
    }
    return n;
}

/* Evaluate a constant subexpression now (Radiance's rconst). */
static CalcNode *fold(Calc *c, CalcNode *n)
{
    double v;
    c->cerrno = 0;
    c->steps = 0;
    v = calc_value(c, n);
    if (c->failed)
        return NULL;
    if (c->cerrno) {
        calc_fail_at(c, n->src, n->line, n->col, "bad constant expression");
        return NULL;
    }
    return number(c, v, n);
}

/* Is the definition behind n a constant one (':' variable, or a ':'
** function / constant library function called with constant arguments)? */
static int is_const_var(const Calc *c, const CalcNode *n)
{
    const CalcNode *a;
    if (n->type == CN_FUNC) {
        if (!calc_is_const_fun(c, n->kid))
            return 0;
        for (a = n->kid->next; a; a = a->next)
            if (a->type != CN_NUM && !calc_is_const_fun(c, a))
                return 0;
        return 1;
    }
    if (n->type != CN_VAR)
        return 0;
    return n->var->def && n->var->def->assign == ':' && n->var->def->nparams < 0;
}

static CalcNode *call(Calc *c, CalcNode *fn)
{
    CalcNode *f = calc_node(c, CN_FUNC), *a;
    if (!f)
        return NULL;
    f->line = fn->line;
    f->col = fn->col;
    if (add_kid(c, f, fn) < 0)
        return NULL;
    do {
        calc_scan(c);
        if ((a = calc_parse_e1(c)) == NULL || add_kid(c, f, a) < 0)
            return NULL;
    } while (NEXTC(c) == ',');
    if (NEXTC(c) != ')') {
        calc_syntax(c, "')' expected");
        return NULL;
    }
    calc_scan(c);
    return f;
}

static CalcNode *name_ref(Calc *c)
{
    char nam[CALC_MAX_NAME + 1];
    int line = c->lx.nline, col = c->lx.ncol, i;
    CalcNode *n = NULL;
    calc_get_name(c, nam);
    for (i = 0; i < c->nparams; i++)
        if (!strcmp(c->params[i], nam)) {
            if ((n = calc_node(c, CN_ARG)) == NULL)
                return NULL;
            n->arg = i + 1;
            break;
        }
    if (n == NULL) {
        if ((n = calc_node(c, CN_VAR)) == NULL)
            return NULL;
        if ((n->var = calc_var_get(c, nam)) == NULL) {
            calc_syntax(c, "memory limit reached");
            return NULL;
        }
    }
    n->line = line;
    n->col = col;
    if (NEXTC(c) == '(' && (n = call(c, n)) == NULL)
        return NULL;
    if (c->rconst && is_const_var(c, n))
        n = fold(c, n);
    return n;
}

static CalcNode *e5(Calc *c)
{
    int ch = NEXTC(c), ok;
    CalcNode *n;
    if (ch == '(') {
        calc_scan(c);
        if ((n = calc_parse_e1(c)) == NULL)
            return NULL;
        if (NEXTC(c) != ')') {
            calc_syntax(c, "')' expected");
            return NULL;
        }
        calc_scan(c);
        return n;
    }
    if (ch >= 0 && (isalpha(ch) || ch == '`'))
        return name_ref(c);
    if (ch >= 0 && (isdigit(ch) || ch == '.')) {
        if ((n = calc_node(c, CN_NUM)) == NULL)
            return NULL;
        n->num = calc_get_num(c, &ok);
        return ok ? n : NULL;
    }
    calc_syntax(c, ch < 0 ? "unexpected end of expression" : "unexpected character");
    return NULL;
}

static CalcNode *e4(Calc *c)
{
    CalcNode *n, *neg;
    if (NEXTC(c) == '-') {
        if ((neg = calc_node(c, CN_NEG)) == NULL)
            return NULL;
        calc_scan(c);
        if ((n = e5(c)) == NULL)
            return NULL;
        if (n->type == CN_NUM) {
            n->num = -n->num;
            return n;
        }
        if (n->type == CN_NEG)          /* no -(-x) */
            return n->kid;
        return add_kid(c, neg, n) < 0 ? NULL : neg;
    }
    if (NEXTC(c) == '+')
        calc_scan(c);
    return e5(c);
}

static int enter(Calc *c)
{
    if (++c->pdepth > CALC_MAX_PARSE_DEPTH)
        return calc_syntax(c, "expression nested too deeply");
    return 0;
}

static CalcNode *e3(Calc *c)
{
    CalcNode *a, *op, *b;
    if ((a = e4(c)) == NULL)
        return NULL;
    if (NEXTC(c) != '^')
        return a;
    if ((op = calc_node(c, '^')) == NULL || add_kid(c, op, a) < 0)
        return NULL;
    calc_scan(c);
    if (enter(c) < 0)
        return NULL;
    b = e3(c);
    c->pdepth--;
    if (b == NULL || add_kid(c, op, b) < 0)
        return NULL;
    if (!c->rconst)
        return op;
    if (a->type == CN_NUM && b->type == CN_NUM)
        return fold(c, op);
    if (a->type == CN_NUM && a->num == 0) {         /* 0^x */
        a->next = NULL;
        return a;
    }
    if ((b->type == CN_NUM && b->num == 0) || (a->type == CN_NUM && a->num == 1)) {
        op->type = CN_NUM;                          /* x^0, 1^x */
        op->num = 1;
        op->kid = NULL;
        op->nkids = 0;
        op->height = 1;
        return op;
    }
    if (b->type == CN_NUM && b->num == 1) {         /* x^1 */
        a->next = NULL;
        return a;
    }
    return op;
}

/* The rewrites of a product or quotient whose operands are a, b. */
static CalcNode *fold_mul(Calc *c, CalcNode *op, CalcNode *a, CalcNode *b)
{
    if (a->type == CN_NUM && b->type == CN_NUM)
        return fold(c, op);
    if (b->type == CN_NUM) {
        if (op->type == '/') {
            if (b->num == 0) {
                calc_fail_at(c, op->src, op->line, op->col, "division by zero constant");
                return NULL;
            }
            op->type = '*';                         /* x/c -> x*(1/c) */
            b->num = 1. / b->num;
        } else if (b->num == 0) {                   /* x*0 */
            return b;
        }
    } else if (a->type == CN_NUM && a->num == 0) {  /* 0*x, 0/x */
        a->next = NULL;
        return a;
    }
    return op;
}

static CalcNode *e2(Calc *c)
{
    CalcNode *a, *op, *b;
    if ((a = e3(c)) == NULL)
        return NULL;
    while (NEXTC(c) == '*' || NEXTC(c) == '/') {
        if ((op = calc_node(c, NEXTC(c))) == NULL || add_kid(c, op, a) < 0)
            return NULL;
        calc_scan(c);
        if ((b = e3(c)) == NULL || add_kid(c, op, b) < 0)
            return NULL;
        if (c->rconst && (op = fold_mul(c, op, a, b)) == NULL)
            return NULL;
        a = op;
    }
    return a;
}

CalcNode *calc_parse_e1(Calc *c)
{
    CalcNode *a, *op, *b;
    if (enter(c) < 0)
        return NULL;
    if ((a = e2(c)) == NULL)
        goto fail;
    while (NEXTC(c) == '+' || NEXTC(c) == '-') {
        if ((op = calc_node(c, NEXTC(c))) == NULL || add_kid(c, op, a) < 0)
            goto fail;
        calc_scan(c);
        if ((b = e2(c)) == NULL || add_kid(c, op, b) < 0)
            goto fail;
        if (c->rconst && b->type == CN_NUM) {
            if (a->type == CN_NUM) {
                if ((op = fold(c, op)) == NULL)
                    goto fail;
            } else if (op->type == '-') {           /* x-c -> x+(-c) */
                b->num *= -1;
                op->type = '+';
            }
        }
        a = op;
    }
    c->pdepth--;
    return a;
fail:
    c->pdepth--;
    return NULL;
}

/* ---- statements -------------------------------------------------------- */

#define CALC_MAX_PARAMS 64

/* NAME ( p1, p2, ... ): the parameter list of a function definition. */
static int params(Calc *c, const char **list, int *n)
{
    char nam[CALC_MAX_NAME + 1];
    *n = 0;
    do {
        calc_scan(c);
        if (!(NEXTC(c) >= 0 && isalpha(NEXTC(c))))
            return calc_syntax(c, "illegal parameter name");
        if (*n >= CALC_MAX_PARAMS)
            return calc_syntax(c, "more than 64 parameters");
        calc_get_name(c, nam);
        if (strchr(nam, '`'))
            return calc_syntax(c, "illegal parameter name");
        if ((list[(*n)++] = rc_arena_strdup(c->arena, nam)) == NULL)
            return calc_syntax(c, "memory limit reached");
    } while (NEXTC(c) == ',');
    if (NEXTC(c) != ')')
        return calc_syntax(c, "')' expected");
    calc_scan(c);
    return 0;
}

/* NAME = E1, NAME : E1, NAME(params) = E1, NAME(params) : E1 */
static int definition(Calc *c)
{
    char nam[CALC_MAX_NAME + 1];
    const char *plist[CALC_MAX_PARAMS];
    int np = -1, ch = NEXTC(c);
    CalcDef *d;
    CalcVar *v;
    if (!(ch >= 0 && (isalpha(ch) || ch == '`')))
        return calc_syntax(c, "illegal variable name");
    calc_get_name(c, nam);
    if (NEXTC(c) == '(' && params(c, plist, &np) < 0)
        return -1;
    if (NEXTC(c) != '=' && NEXTC(c) != ':')
        return calc_syntax(c, "'=' or ':' expected");
    if ((d = rc_arena_alloc(c->arena, sizeof *d)) == NULL)
        return calc_syntax(c, "memory limit reached");
    memset(d, 0, sizeof *d);
    d->assign = NEXTC(c);
    d->nparams = np;
    calc_scan(c);
    c->params = np >= 0 ? plist : NULL;
    c->nparams = np > 0 ? np : 0;
    d->expr = calc_parse_e1(c);
    c->params = NULL;
    c->nparams = 0;
    if (d->expr == NULL)
        return -1;
    d->clocked = np < 0 && d->expr->type != CN_NUM;
    if (c->optimized)
        calc_optimize_node(c, d->expr);
    if ((v = calc_var_get(c, nam)) == NULL)
        return calc_syntax(c, "memory limit reached");
    v->def = d;     /* the newest definition is the one that counts */
    return 0;
}

int calc_statement(Calc *c)
{
    if (NEXTC(c) == ';') {
        calc_scan(c);
        return 0;
    }
    if (definition(c) < 0)
        return -1;
    if (NEXTC(c) >= 0) {
        if (NEXTC(c) != ';')
            return calc_syntax(c, "';' expected");
        calc_scan(c);
    }
    return c->failed ? -1 : 0;
}
