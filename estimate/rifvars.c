/*
** rifvars.c — the variables of a .rif, read and checked as rad reads and
** checks them (Radiance's loadvars.c and the table in rad.c).
**
** A line is `NAME= value` or `NAME value`; '#' starts a comment, a
** backslash protects the next character (a backslash-newline continues the
** line).  Runs of blanks in a value shrink to their first blank, except
** inside quotes.  A name may be abbreviated to its first `nick` letters
** (case matters: `QUA` is QUALITY, `vi` is view).  Single-valued variables
** keep their last assignment (with a warning), list-valued ones join them
** with spaces, views stay one per assignment.
*/
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "estimate/rifint.h"

static const struct {
    const char *name;
    short nick, kind;
} vars[RV_N] = {
    [RV_AMBFILE]    = { "AMBFILE", 3, RK_STR },
    [RV_DETAIL]     = { "DETAIL", 3, RK_QUAL },
    [RV_EXPOSURE]   = { "EXPOSURE", 3, RK_FLT },
    [RV_EYESEP]     = { "EYESEP", 3, RK_FLT },
    [RV_ILLUM]      = { "illum", 3, RK_CAT },
    [RV_INDIRECT]   = { "INDIRECT", 3, RK_INT },
    [RV_MATERIAL]   = { "materials", 3, RK_CAT },
    [RV_MKILLUM]    = { "mkillum", 3, RK_CAT },
    [RV_MKPMAP]     = { "mkpmap", 3, RK_CAT },
    [RV_OBJECT]     = { "objects", 3, RK_CAT },
    [RV_OCONV]      = { "oconv", 3, RK_CAT },
    [RV_OCTREE]     = { "OCTREE", 3, RK_STR },
    [RV_OPTFILE]    = { "OPTFILE", 3, RK_STR },
    [RV_PCMAP]      = { "PCMAP", 2, RK_STR },
    [RV_PENUMBRAS]  = { "PENUMBRAS", 3, RK_BOOL },
    [RV_PFILT]      = { "pfilt", 2, RK_CAT },
    [RV_PGMAP]      = { "PGMAP", 2, RK_STR },
    [RV_PICTURE]    = { "PICTURE", 3, RK_STR },
    [RV_QUALITY]    = { "QUALITY", 3, RK_QUAL },
    [RV_RAWFILE]    = { "RAWFILE", 3, RK_STR },
    [RV_RENDER]     = { "render", 3, RK_CAT },
    [RV_REPORT]     = { "REPORT", 3, RK_ONE },
    [RV_RESOLUTION] = { "RESOLUTION", 3, RK_ONE },
    [RV_RPICT]      = { "rpict", 3, RK_CAT },
    [RV_RVU]        = { "rvu", 3, RK_CAT },
    [RV_SCENE]      = { "scene", 3, RK_CAT },
    [RV_UP]         = { "UP", 2, RK_ONE },
    [RV_VARIABILITY]= { "VARIABILITY", 3, RK_QUAL },
    [RV_VIEWS]      = { "view", 2, RK_LIST },
    [RV_ZFILE]      = { "ZFILE", 2, RK_STR },
    [RV_ZONE]       = { "ZONE", 2, RK_ONE },
};

#define NOCHAR 127      /* rad's mark for an escaped character's backslash */

const char *rif_var_name(int v) { return vars[v].name; }
int rif_var_kind(int v) { return vars[v].kind; }

const char *rif_val(const Rif *r, int v)
{
    return r->v[v].last ? r->v[v].last->val : NULL;
}

const char *rif_nval(const Rif *r, int v, int n)
{
    const RifAss *a = r->v[v].first;
    while (a && n-- > 0)
        a = a->next;
    return a ? a->val : NULL;
}

int rif_nline(const Rif *r, int v, int n)
{
    const RifAss *a = r->v[v].first;
    while (a && n-- > 0)
        a = a->next;
    return a ? a->line : 0;
}

int rif_line(const Rif *r, int v)
{
    return r->v[v].last ? r->v[v].last->line : 0;
}

int rif_let(const Rif *r, int v)
{
    const char *s = rif_val(r, v);
    return s ? (*s & ~0x20) : 0;
}

/* An error about variable v, at the line of its last assignment (the
** command line when it came from there). */
int rif_fail(const Rif *r, int v, const char *fmt, ...)
{
    char msg[900];
    va_list ap;
    int line = v >= 0 ? rif_line(r, v) : 0;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line < 0)
        return rc_fail(r->err, r->path, 0, "%s (set on the command line)", msg);
    return rc_fail(r->err, r->path, line, "%s", msg);
}

static int oom(Rif *r)
{
    return rc_fail(r->err, r->path, 0, "out of memory reading the control file");
}

static RifAss *append(Rif *r, int v, char *val, int line)
{
    RifAss *a;
    if (++r->nass > RIF_MAXASS) {
        rc_fail(r->err, r->path, line, "more than %d assignments", RIF_MAXASS);
        return NULL;
    }
    if (v == RV_VIEWS && r->v[v].nass >= RIF_MAXVIEWS) {
        rc_fail(r->err, r->path, line, "more than %d views", RIF_MAXVIEWS);
        return NULL;
    }
    if ((a = rc_arena_alloc(r->arena, sizeof *a)) == NULL) {
        oom(r);
        return NULL;
    }
    a->val = val;
    a->line = line;
    a->next = NULL;
    if (r->v[v].last)
        r->v[v].last->next = a;
    else
        r->v[v].first = a;
    r->v[v].last = a;
    r->v[v].nass++;
    return a;
}

int rif_set(Rif *r, int v, const char *val)
{
    char *s = rc_arena_strdup(r->arena, val);
    if (s == NULL)
        return oom(r);
    return append(r, v, s, 0) ? 0 : -1;
}

/* rad's matchvar: the first variable whose name starts with nam, nam
** being at least its nickname long. */
static int match_var(const char *nam)
{
    size_t n = strlen(nam);
    for (int i = 0; i < RV_N; i++)
        if (n >= (size_t)vars[i].nick && !strncmp(nam, vars[i].name, n))
            return i;
    return -1;
}

/* The value of an assignment, squeezed as rad's setvariable does it:
** the first character as is; after a blank, blanks and escape marks are
** skipped; quoted parts are copied untouched; escape marks dropped. */
static char *squeeze(Rif *r, const char *ass, size_t n)
{
    char *val = rc_arena_alloc(r->arena, n + 2), *cp = val;
    int quote = 0;
    if (val == NULL)
        return NULL;
    *cp = ass[0];
    for (size_t i = 1; i <= n; i++) {
        if ((unsigned char)ass[i] == NOCHAR)
            continue;
        if (quote) {
            quote *= ass[i] != quote;
        } else {
            if (isspace((unsigned char)*cp))
                while (isspace((unsigned char)ass[i]) || (unsigned char)ass[i] == NOCHAR)
                    i++;
            if (ass[i] == '"' || ass[i] == '\'')
                quote = ass[i];
        }
        *++cp = ass[i];
        if (ass[i] == '\0')     /* the skip above may reach the end */
            break;
    }
    if (isspace((unsigned char)*cp))
        *cp = '\0';
    cp[1] = '\0';
    return val;
}

/* One assignment: 1 if made, 0 if the text assigns nothing (no name or
** no value: rad ignores it), -1 for an unknown name (err not filled). */
static int assign(Rif *r, const char *ass, int line, int *which)
{
    char name[32], *cp = name;
    size_t n;
    char *val;
    int v;

    while (isspace((unsigned char)*ass))
        ass++;
    while (cp < name + sizeof name - 1 && *ass && !isspace((unsigned char)*ass) && *ass != '=')
        *cp++ = *ass++;
    *cp = '\0';
    if (!name[0])
        return 0;
    while (isspace((unsigned char)*ass) || *ass == '=')
        ass++;
    for (n = strlen(ass); n > 0; n--)
        if (!isspace((unsigned char)ass[n - 1]))
            break;
    if (n == 0)
        return 0;
    if ((v = match_var(name)) < 0)
        return -1;
    *which = v;
    if ((val = squeeze(r, ass, n)) == NULL)
        return oom(r) - 1;
    return append(r, v, val, line) ? 1 : -2;
}

/* Comments and escapes of one line, in place (rad's loadvars). */
static void strip_line(char *buf)
{
    for (char *cp = buf; *cp; cp++) {
        if (*cp == '\\') {
            *cp++ = (char)NOCHAR;
            if (!*cp)
                break;
        } else if (*cp == '#') {
            *cp = '\0';
            break;
        }
    }
}

/* Next line as rad's fgetline reads it: CR LF and lone CR end a line,
** a newline after a backslash does not (both stay in the line). */
static int next_line(const char **p, const char *end, char *buf, int *nphys)
{
    const char *s = *p;
    size_t n = 0;
    if (s >= end)
        return 0;
    while (s < end) {
        int c = (unsigned char)*s++;
        if (c == '\r') {
            if (s < end && *s == '\n')
                s++;
            c = '\n';
        }
        if (c == '\n') {
            ++*nphys;
            if (n == 0 || buf[n - 1] != '\\')
                break;
        }
        if (n >= RIF_MAXLINE)
            return -1;
        buf[n++] = (char)c;
    }
    buf[n] = '\0';
    *p = s;
    return 1;
}

static int load_file(Rif *r, RcErr *err)
{
    RcBuf text = { 0 };
    char buf[RIF_MAXLINE + 1];
    const char *p, *end;
    int nphys = 0, got, v = 0;

    if (rc_buf_read_file(&text, r->path, err) < 0)
        return -1;
    p = text.s ? text.s : "";
    end = p + text.len;
    for (;;) {
        int line = nphys + 1;
        if ((got = next_line(&p, end, buf, &nphys)) == 0)
            break;
        if (got < 0) {
            rc_buf_free(&text);
            return rc_fail(err, r->path, line, "line longer than %d characters", RIF_MAXLINE);
        }
        strip_line(buf);
        got = assign(r, buf, line, &v);
        if (got == -1) {
            char name[40];
            rif_first_word(name, sizeof name, buf);
            if (strchr(name, '='))
                *strchr(name, '=') = '\0';
            rc_buf_free(&text);
            return rc_fail(err, r->path, line, "unknown variable '%s'", name);
        }
        if (got < -1) {
            rc_buf_free(&text);
            return -1;
        }
    }
    rc_buf_free(&text);
    return 0;
}

int rif_load(Rif *r, RcErr *err)
{
    const EstRifOptions *o = r->opt;
    int v = 0;
    if (load_file(r, err) < 0)
        return -1;
    for (int i = 0; o && i < o->nset; i++) {
        int got = assign(r, o->set[i], -1, &v);
        if (got == -1)
            return rc_fail(err, NULL, 0, "unknown setting: %s", o->set[i]);
        if (got < -1)
            return -1;
        if (got == 0)
            rc_warn(NULL, 0, "bad variable assignment: %s (ignored)", o->set[i]);
    }
    return 0;
}

/* ---- checkvalues ---------------------------------------------------- */

/* Case-insensitive prefix of `word` (upper case), not empty. */
static int prefix_of(const char *s, const char *word)
{
    if (!*s)
        return 0;
    for (; *s; s++, word++)
        if (!*word || (*s & ~0x20) != *word)
            return 0;
    return 1;
}

/* Radiance's integer and real word checks (words.c): sign, digits,
** for reals a point and an exponent with digits right after the e. */
static const char *skip_int(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    s += *s == '-' || *s == '+';
    if (!isdigit((unsigned char)*s))
        return NULL;
    while (isdigit((unsigned char)*s))
        s++;
    return s;
}

static const char *skip_flt(const char *s)
{
    const char *cp;
    while (isspace((unsigned char)*s))
        s++;
    s += *s == '-' || *s == '+';
    cp = s;
    while (isdigit((unsigned char)*cp))
        cp++;
    if (*cp == '.') {
        cp++;
        s++;
        while (isdigit((unsigned char)*cp))
            cp++;
    }
    if (cp == s)
        return NULL;
    if (*cp == 'e' || *cp == 'E')
        return isspace((unsigned char)cp[1]) ? NULL : skip_int(cp + 1);
    return cp;
}

static void keep_last(Rif *r, int v)
{
    RifVar *x = &r->v[v];
    if (x->nass < 2)
        return;
    rc_warn(r->path, x->last->line, "multiple assignment of variable '%s' (the last one counts)",
            vars[v].name);
    x->first = x->last;
    x->nass = 1;
}

static int join_all(Rif *r, int v)
{
    RifVar *x = &r->v[v];
    RcBuf b = { 0 };
    RifAss *joined;
    x->parts = x->first;
    if (x->nass < 2)
        return 0;
    for (RifAss *a = x->first; a; a = a->next) {
        if (a != x->first)
            rc_buf_putc(&b, ' ');
        rc_buf_puts(&b, a->val);
    }
    joined = rc_arena_alloc(r->arena, sizeof *joined);
    if (joined)
        joined->val = b.oom ? NULL : rc_arena_strdup(r->arena, b.s);
    rc_buf_free(&b);
    if (joined == NULL || joined->val == NULL)
        return oom(r);
    joined->line = x->last->line;   /* the last line stands for them all */
    joined->next = NULL;
    x->first = x->last = joined;
    x->nass = 1;
    return 0;
}

static int check_one(Rif *r, int v)
{
    const char *s;
    char *q;
    switch (vars[v].kind) {
    case RK_CAT:
        return join_all(r, v);
    case RK_LIST:
        return 0;
    }
    keep_last(r, v);
    s = rif_val(r, v);
    switch (vars[v].kind) {
    case RK_STR:
        q = r->v[v].last->val;
        if (q[0] == '"' || q[0] == '\'') {
            size_t n = strlen(q);
            if (n > 1 && q[n - 1] == q[0]) {
                q[n - 1] = '\0';
                r->v[v].last->val = q + 1;
            }
        }
        return 0;
    case RK_QUAL:
        if ((*s & ~0x20) == 'L' ? prefix_of(s, "LOW") : (*s & ~0x20) == 'M' ? prefix_of(s, "MEDIUM")
            : (*s & ~0x20) == 'H' ? prefix_of(s, "HIGH") : 0)
            return 0;
        return rif_fail(r, v, "%s=%s: wants Low, Medium or High", vars[v].name, s);
    case RK_BOOL:
        if ((*s & ~0x20) == 'T' ? prefix_of(s, "TRUE") : (*s & ~0x20) == 'F' ? prefix_of(s, "FALSE") : 0)
            return 0;
        return rif_fail(r, v, "%s=%s: wants True or False", vars[v].name, s);
    case RK_INT: {
        const char *e = skip_int(s);
        if (e && !*e)
            return 0;
        return rif_fail(r, v, "%s=%s: wants an integer", vars[v].name, s);
    }
    case RK_FLT: {
        const char *e = skip_flt(s);
        if (e && !*e)
            return 0;
        return rif_fail(r, v, "%s=%s: wants a number", vars[v].name, s);
    }
    }
    return 0;
}

int rif_check(Rif *r, RcErr *err)
{
    (void)err;
    for (int v = 0; v < RV_N; v++)
        if (r->v[v].nass && check_one(r, v) < 0)
            return -1;
    return 0;
}

/* ---- rad -e ---------------------------------------------------------- */

static int single_valued(int kind)
{
    return kind == RK_STR || kind == RK_FLT || kind == RK_INT || kind == RK_QUAL
           || kind == RK_BOOL;
}

/* One assignment, folded as rad folds long values: list-valued ones
** start a new `name=` line, the others end the line with a backslash. */
static void print_one(RcBuf *b, int v, const char *cp)
{
    int cat = vars[v].kind == RK_CAT;
    int clip = (cat ? 64 : 236) - (int)strlen(vars[v].name), k = clip;
    rc_buf_puts(b, vars[v].name);
    rc_buf_putc(b, '=');
    if (!single_valued(vars[v].kind))
        rc_buf_putc(b, ' ');
    while (*cp) {
        rc_buf_putc(b, *cp++);
        if (--k > 0)
            continue;
        while (*cp && !isspace((unsigned char)*cp))
            rc_buf_putc(b, *cp++);
        if (*cp) {
            if (cat) {
                rc_buf_putc(b, '\n');
                rc_buf_puts(b, vars[v].name);
                rc_buf_putc(b, '=');
            } else {
                rc_buf_puts(b, " \\\n");
            }
            k = clip;
        }
    }
    rc_buf_putc(b, '\n');
}

int rif_print_vars(const Rif *r, RcBuf *b)
{
    for (int v = 0; v < RV_N; v++)
        for (const RifAss *a = r->v[v].first; a; a = a->next)
            print_one(b, v, a->val);
    return b->oom ? -1 : 0;
}
