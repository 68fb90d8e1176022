/*
** calclex.c — the scanner of the expression language, read a character
** at a time as Radiance reads it: `nextc` is the next character that is
** not blank and not inside a {comment}; names and numbers are read from
** the raw characters, so a blank or a comment ends them.
*/
#include "rad/calcint.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IS_ID(ch) ((ch) >= 0 && (isalnum(ch) || (ch) == '_' || (ch) == '.' || (ch) == '`'))

void calc_lex_init(Calc *c, const char *src, int line, int colshift,
                   const char *text, size_t len)
{
    CalcLex *lx = &c->lx;
    memset(lx, 0, sizeof *lx);
    lx->src = src;
    lx->s = text;
    lx->n = len;
    lx->line = line > 0 ? line : 1;
    lx->col = 1 - colshift;
    calc_scan(c);
}

/* The next raw character (-1 at the end or at a NUL byte) and where it is. */
static int raw(CalcLex *lx, int *line, int *col)
{
    int ch;
    *line = lx->line;
    *col = lx->col;
    if (lx->pos >= lx->n || lx->s[lx->pos] == '\0')
        return -1;
    ch = (unsigned char)lx->s[lx->pos++];
    if (ch == '\n') {
        lx->line++;
        lx->col = 1;
    } else {
        lx->col++;
    }
    return ch;
}

/* Skip a {comment} whose '{' was just read; comments nest. */
static int skip_comment(Calc *c)
{
    CalcLex *lx = &c->lx;
    int depth = 1, line, col, ch;
    while (depth > 0) {
        if ((ch = raw(lx, &line, &col)) < 0) {
            lx->nline = line;
            lx->ncol = col;
            lx->nextc = -1;
            return calc_syntax(c, "'}' expected");
        }
        depth += (ch == '{') - (ch == '}');
    }
    return 0;
}

int calc_scan(Calc *c)
{
    CalcLex *lx = &c->lx;
    int lnext = 0;
    do {
        lx->nextc = raw(lx, &lx->nline, &lx->ncol);
        if (!lnext)
            lnext = lx->nextc;
        if (lx->nextc == '{') {
            if (skip_comment(c) < 0)
                return -1;
            lx->nextc = ' ';            /* and go on to the next character */
        }
    } while (lx->nextc >= 0 && isspace(lx->nextc));
    return lnext;
}

int calc_fail_at(Calc *c, const char *src, int line, int col, const char *fmt, ...)
{
    char msg[sizeof c->err->msg];
    va_list ap;
    if (c->failed)
        return -1;              /* keep the first error */
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    c->failed = 1;
    rc_fail(&c->first, NULL, 0, "%s", msg);
    snprintf(c->first.file, sizeof c->first.file, "%s:%d:%d", src ? src : "expression",
             line, col);
    if (c->err)
        *c->err = c->first;
    return -1;
}

int calc_stopped(Calc *c, RcErr *err)
{
    if (!c->failed)
        return 0;
    if (err)
        *err = c->first;
    return -1;
}

int calc_syntax(Calc *c, const char *msg)
{
    return calc_fail_at(c, c->lx.src, c->lx.nline, c->lx.ncol, "%s", msg);
}

char *calc_get_name(Calc *c, char *buf)
{
    int i, lnext = c->lx.nextc;
    for (i = 0; i < CALC_MAX_NAME && IS_ID(lnext); i++, lnext = calc_scan(c))
        buf[i] = (char)lnext;
    buf[i] = '\0';
    while (IS_ID(lnext))            /* Radiance drops the rest of a long name */
        lnext = calc_scan(c);
    return buf;
}

static int take(Calc *c, char *str, int *i, int lnext)
{
    str[(*i)++] = (char)lnext;
    return calc_scan(c);
}

/* A number without sign: digits [. digits] [e [+-] digits], as atof reads it. */
double calc_get_num(Calc *c, int *ok)
{
    char str[CALC_MAX_NAME + 1];
    int i = 0, lnext = c->lx.nextc;
    *ok = 0;
    while (lnext >= 0 && isdigit(lnext) && i < CALC_MAX_NAME)
        lnext = take(c, str, &i, lnext);
    if (lnext == '.' && i < CALC_MAX_NAME) {
        lnext = take(c, str, &i, lnext);
        if (i == 1 && !(lnext >= 0 && isdigit(lnext)))
            return calc_syntax(c, "badly formed number");
        while (lnext >= 0 && isdigit(lnext) && i < CALC_MAX_NAME)
            lnext = take(c, str, &i, lnext);
    }
    if ((lnext == 'e' || lnext == 'E') && i < CALC_MAX_NAME) {
        lnext = take(c, str, &i, lnext);
        if ((lnext == '-' || lnext == '+') && i < CALC_MAX_NAME)
            lnext = take(c, str, &i, lnext);
        if (!(lnext >= 0 && isdigit(lnext)))
            return calc_syntax(c, "missing exponent");
        while (lnext >= 0 && isdigit(lnext) && i < CALC_MAX_NAME)
            lnext = take(c, str, &i, lnext);
    }
    str[i] = '\0';
    *ok = !c->failed;
    return atof(str);
}
