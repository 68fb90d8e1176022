/*
** calc.c — the evaluator's entry points: making one, compiling text and
** files into it, evaluating a lone expression.
*/
#include "rad/calcint.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

Calc *calc_new(void)
{
    Calc *c = rc_calloc(1, sizeof *c);
    if (c == NULL)
        return NULL;
    if ((c->arena = rc_arena_new()) == NULL || calc_lib_init(c) < 0) {
        calc_free(c);
        return NULL;
    }
    c->rconst = 1;      /* the generators all ask Radiance for folding */
    c->max_steps = CALC_MAX_STEPS;
    return c;
}

void calc_set_step_limit(Calc *c, long steps)
{
    if (steps > 0 && steps < CALC_MAX_STEPS)
        c->max_steps = steps;
}

void calc_free(Calc *c)
{
    if (c == NULL)
        return;
    rc_arena_free(c->arena);
    rc_free(c);
}

/* Keep names and sources for messages as long as the evaluator lives. */
static const char *keep(Calc *c, const char *s)
{
    return rc_arena_strdup(c->arena, s ? s : "expression");
}

int calc_set_const(Calc *c, const char *name, double v, RcErr *err)
{
    CalcVar *var = calc_var_get(c, name);
    CalcDef *d = rc_arena_alloc(c->arena, sizeof *d);
    CalcNode *n = rc_arena_alloc(c->arena, sizeof *n);
    if (var == NULL || d == NULL || n == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    memset(d, 0, sizeof *d);
    memset(n, 0, sizeof *n);
    n->type = CN_NUM;
    n->num = v;
    n->height = 1;
    n->src = "constant";
    d->assign = ':';
    d->nparams = -1;
    d->expr = n;
    var->def = d;
    return 0;
}

int calc_compile(Calc *c, const char *src, int line, int colshift,
                 const char *text, size_t len, RcErr *err)
{
    c->err = err;
    if (calc_stopped(c, err) < 0)
        return -1;
    if ((src = keep(c, src)) == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    calc_lex_init(c, src, line, colshift, text, len);
    while (!c->failed && c->lx.nextc >= 0)
        if (calc_statement(c) < 0)
            return -1;
    return c->failed ? -1 : 0;
}

int calc_eval_string(Calc *c, const char *src, const char *expr, double *v, RcErr *err)
{
    CalcNode *n;
    int save = c->rconst;
    c->err = err;
    if (calc_stopped(c, err) < 0)
        return -1;
    if ((src = keep(c, src)) == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    c->rconst = 0;                  /* eval() does not fold */
    c->steps = 0;
    calc_lex_init(c, src, 1, 0, expr, strlen(expr));
    n = calc_parse_e1(c);
    c->rconst = save;
    if (n && c->lx.nextc >= 0)
        calc_syntax(c, "unexpected character");
    if (calc_stopped(c, err) < 0)
        return -1;
    *v = calc_value(c, n);
    return c->failed ? -1 : 0;
}

/* dir/p unless p is absolute or dir is "." or empty. */
static void join(RcBuf *b, const char *dir, const char *p)
{
    b->len = 0;
    if (!dir || !*dir || !strcmp(dir, ".") || p[0] == '/')
        rc_buf_puts(b, p);
    else
        rc_buf_printf(b, "%s/%s", dir, p);
}

/* Radiance's getpath(name, RAYPATH, R_OK), relative to dir: into *shown
** the name as Radiance would print it, into *path the file to open. */
static int find(const char *dir, const char *name, RcBuf *shown, RcBuf *path)
{
    const char *rp = getenv("RAYPATH"), *e;
    if (name[0] == '/' || name[0] == '.') {
        rc_buf_puts(shown, name);
        join(path, dir, name);
        return access(path->s, R_OK) == 0 ? 0 : -1;
    }
    if (name[0] == '~' && name[1] == '/' && getenv("HOME")) {
        rc_buf_printf(shown, "%s%s", getenv("HOME"), name + 1);
        join(path, dir, shown->s);
        return access(path->s, R_OK) == 0 ? 0 : -1;
    }
    for (e = rp ? rp : ":/usr/local/lib/ray";; e++) {
        size_t n = strcspn(e, ":");
        shown->len = 0;
        if (n)
            rc_buf_printf(shown, "%.*s%s%s", (int)n, e, e[n - 1] == '/' ? "" : "/", name);
        else
            rc_buf_puts(shown, name);
        join(path, dir, shown->s);
        if (!path->oom && access(path->s, R_OK) == 0)
            return 0;
        e += n;
        if (*e != ':')
            return -1;
    }
}

int calc_compile_file(Calc *c, const char *dir, const char *name, RcErr *err)
{
    RcBuf shown = {0}, path = {0}, text = {0};
    int rc;
    if (calc_stopped(c, err) < 0)
        return -1;
    if (find(dir, name, &shown, &path) < 0) {
        rc = shown.oom || path.oom ? rc_fail(err, NULL, 0, "memory limit reached")
                                   : rc_fail(err, NULL, 0, "cannot find file '%s'", name);
    } else if ((rc = rc_buf_read_file(&text, path.s, err)) == 0) {
        rc = text.oom ? rc_fail(err, shown.s, 0, "memory limit reached")
                      : calc_compile(c, shown.s, 1, 0, text.s ? text.s : "", text.len, err);
    }
    rc_buf_free(&shown);
    rc_buf_free(&path);
    rc_buf_free(&text);
    return rc;
}
