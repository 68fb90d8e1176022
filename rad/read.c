/*
** read.c — scene text to object records (spec §1.1, §1.3, §1.5, §1.6).
**
** The top-level loop skips white space, drops comments, runs !command
** lines (reading their output on the spot, so their objects are numbered
** there) and otherwise reads one object record.  Every record error is
** fatal and names the file and line.  Counts are checked against the text
** that is left before anything is allocated, so a hostile count fails at
** once instead of asking for gigabytes.
*/
#include "rad/rad.h"
#include "rad/lex.h"
#include "rad/names.h"
#include "rad/realword.h"
#include "rad/textmap.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ARGS            (1L << 24)   /* strings or reals of one object */

/* What is being read: a file, or the output of a !command. */
typedef struct Src {
    const char *name;       /* for messages (file name or the !command) */
    const char *dir;        /* where nested commands run */
    int depth;              /* command nesting */
    const char *at_file;    /* objects from command output are attributed */
    int at_line;            /*   to the outermost ! line in a real file */
} Src;

typedef struct Reader {
    RadScene *sc;
    RadLex lx;
    const Src *src;
    RcErr *err;
    char w[LEX_WORDMAX + 1];
} Reader;

static int read_src(RadScene *sc, const Src *src, const char *text, size_t len,
                    RcErr *err);

/* ---- scene ------------------------------------------------------------- */

static long default_max_objects = RAD_DEFAULT_MAX_OBJECTS;

void rad_set_max_objects(long n)
{
    default_max_objects = n > 0 ? n : RAD_DEFAULT_MAX_OBJECTS;
}

long rad_max_objects(const RadOptions *opt)
{
    return opt && opt->max_objects > 0 ? opt->max_objects : default_max_objects;
}

RadScene *rad_scene_new(const RadOptions *opt)
{
    RadScene *sc = rc_calloc(1, sizeof *sc);
    if (sc == NULL)
        return NULL;
    if (opt)
        sc->opt = *opt;
    if (sc->opt.max_depth <= 0)
        sc->opt.max_depth = RAD_DEFAULT_MAX_DEPTH;
    sc->opt.max_objects = rad_max_objects(&sc->opt);
    sc->arena = rc_arena_new();
    sc->names = rad_names_new();
    if (sc->arena == NULL || sc->names == NULL) {
        rad_scene_free(sc);
        return NULL;
    }
    return sc;
}

void rad_scene_free(RadScene *sc)
{
    if (sc == NULL)
        return;
    rc_free(sc->obj);
    rc_free(sc->files);
    rad_names_free(sc->names);
    rc_arena_free(sc->arena);
    rc_free(sc);
}

static int oom(RcErr *err, const char *file, int line)
{
    return rc_fail(err, file, line, "memory limit reached");
}

/* Append an object whose strings and reals already live in the arena. */
static int32_t append(RadScene *sc, const RadObj *o, RcErr *err)
{
    int32_t i = sc->nobj;
    if (sc->nobj >= sc->opt.max_objects || sc->nobj == INT32_MAX)
        return rc_fail(err, o->file, o->line, "too many objects (limit %ld)",
                       sc->opt.max_objects);
    if (rc_grow((void **)&sc->obj, &sc->capobj, (size_t)i + 1, sizeof(RadObj)) < 0)
        return oom(err, o->file, o->line);
    sc->obj[i] = *o;
    sc->nobj++;
    if (rad_names_enter(sc, i) < 0) {
        sc->nobj--;
        return oom(err, o->file, o->line);
    }
    return i;
}

int32_t rad_add_object(RadScene *sc, int type, int32_t mod, const char *id,
                       int nsargs, char *const *sargs,
                       int nfargs, const double *fargs, RcErr *err)
{
    RadObj o;
    int k;
    memset(&o, 0, sizeof o);
    if (type < 0 || type >= RAD_NTYPES)
        return rc_fail(err, NULL, 0, "object %ld: bad type %d", (long)sc->nobj, type);
    if (mod < RAD_VOID || mod >= sc->nobj
        || (mod != RAD_VOID && !rad_is_modifier(sc->obj[mod].type)))
        return rc_fail(err, NULL, 0, "object %ld: bad modifier index %ld",
                       (long)sc->nobj, (long)mod);
    if (nsargs < 0 || nfargs < 0 || nsargs > MAX_ARGS || nfargs > MAX_ARGS)
        return rc_fail(err, NULL, 0, "object %ld: bad argument count", (long)sc->nobj);
    o.type = type;
    o.mod = mod;
    o.id = rc_arena_strdup(sc->arena, id ? id : "");
    o.nsargs = nsargs;
    o.nfargs = nfargs;
    if (o.id == NULL)
        return oom(err, NULL, 0);
    if (nsargs) {
        o.sargs = rc_arena_alloc(sc->arena, (size_t)nsargs * sizeof(char *));
        if (o.sargs == NULL)
            return oom(err, NULL, 0);
        for (k = 0; k < nsargs; k++)
            if ((o.sargs[k] = rc_arena_strdup(sc->arena, sargs[k])) == NULL)
                return oom(err, NULL, 0);
    }
    if (nfargs) {
        o.fargs = rc_arena_alloc(sc->arena, (size_t)nfargs * sizeof(double));
        if (o.fargs == NULL)
            return oom(err, NULL, 0);
        memcpy(o.fargs, fargs, (size_t)nfargs * sizeof(double));
    }
    return append(sc, &o, err);
}

/* ---- words ------------------------------------------------------------- */

/* Read a word; fail on a quote still open when the word ends (at end of
** input, or cut by the length limit).  Returns 1, 0 at end of input, -1.
** The quote state is found by replaying the characters lex_word took. */
static int word(Reader *r)
{
    RadLex *lx = &r->lx;
    const char *start, *p;
    int quote = 0, got;
    long nquote = 0, used;
    if (lex_peek_nonspace(lx) < 0) {
        r->w[0] = '\0';
        lx->word_len = 0;
        lx->word_plain = 1;
        return 0;
    }
    start = lx->p;
    got = lex_word(lx, r->w);
    if (lx->word_plain)
        return got;             /* no quote, nothing cut */
    for (p = start; p < lx->p; p++) {
        if (quote ? *p == quote : (*p == '"' || *p == '\'')) {
            quote = quote ? 0 : *p;
            nquote++;
        }
    }
    if (quote) {
        if (lx->p >= lx->end)
            return rc_fail(r->err, r->src->name, lx->word_line,
                           "unterminated quote (%c)", quote);
        return rc_fail(r->err, r->src->name, lx->word_line,
                       "quoted word longer than %d characters (unterminated quote?)",
                       LEX_WORDMAX);
    }
    /* characters taken that are neither stored, quotes nor the terminator */
    used = (long)(lx->p - start) - nquote - lx->word_len;
    if (lx->p > start && isspace((unsigned char)lx->p[-1]))
        used--;
    if (used > 0)
        rc_warn(r->src->name, lx->word_line,
                "word longer than %d characters cut (the rest starts the next word)",
                LEX_WORDMAX);
    return got;
}

static int no_tab(Reader *r, const char *what)
{
    if (!r->lx.word_plain && memchr(r->w, '\t', (size_t)r->lx.word_len))   /* only quoted */
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "tab character in %s '%s'", what, r->w);
    return 0;
}

/* ---- object records ---------------------------------------------------- */

/* The word just read, copied into the scene's arena. */
static char *arena_word(Reader *r)
{
    char *s = rc_arena_alloc(r->sc->arena, (size_t)r->lx.word_len + 1);
    if (s != NULL)
        memcpy(s, r->w, (size_t)r->lx.word_len + 1);
    return s;
}

/* The usual count word, 1 to 9 plain digits: its value in *n, 1; else 0. */
static int small_count(const Reader *r, long *n)
{
    long v = 0;
    if (r->lx.word_len < 1 || r->lx.word_len > 9)
        return 0;
    for (int i = 0; i < r->lx.word_len; i++) {
        if (r->w[i] < '0' || r->w[i] > '9')
            return 0;
        v = v * 10 + (r->w[i] - '0');
    }
    *n = v;
    return 1;
}

/* A count word: an integer word >= 0 that the rest of the text could hold
** (each word takes at least one character and a separator). */
static int count(Reader *r, const RadObj *o, const char *what, long *n)
{
    long left = (long)(r->lx.end - r->lx.p);
    char *e;
    int got = word(r);
    if (got < 0)
        return -1;
    if (got == 0)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "bad arguments for %s '%s': end of input before the %s count",
                       rad_type_name(o->type), o->id, what);
    if (!small_count(r, n)) {
        if (!rc_is_int_word(r->w))
            return rc_fail(r->err, r->src->name, r->lx.word_line,
                           "bad arguments for %s '%s': %s count '%s' is not an integer",
                           rad_type_name(o->type), o->id, what, r->w);
        errno = 0;
        *n = strtol(r->w, &e, 10);
        if (*n < 0)
            return rc_fail(r->err, r->src->name, r->lx.word_line,
                           "bad arguments for %s '%s': negative %s count %s",
                           rad_type_name(o->type), o->id, what, r->w);
        if (errno == ERANGE)
            *n = LONG_MAX;                      /* too large, as said next */
    }
    if (*n > MAX_ARGS)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "bad arguments for %s '%s': %s count %s is too large (limit %ld)",
                       rad_type_name(o->type), o->id, what, r->w, MAX_ARGS);
    if (*n > (left + 1) / 2)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "bad arguments for %s '%s': %s count %s, but only %ld characters "
                       "of input are left", rad_type_name(o->type), o->id, what, r->w, left);
    return 0;
}

static int premature_end(Reader *r, const RadObj *o, const char *what, long k, long n)
{
    return rc_fail(r->err, r->src->name, r->lx.word_line,
                   "bad arguments for %s '%s': end of input after %ld of %ld %s",
                   rad_type_name(o->type), o->id, k, n, what);
}

static int read_strings(Reader *r, RadObj *o)
{
    long n, k;
    int got;
    if (count(r, o, "string", &n) < 0)
        return -1;
    o->nsargs = (int)n;
    if (n == 0)
        return 0;
    o->sargs = rc_arena_alloc(r->sc->arena, (size_t)n * sizeof(char *));
    if (o->sargs == NULL)
        return oom(r->err, r->src->name, r->lx.word_line);
    for (k = 0; k < n; k++) {
        if ((got = word(r)) <= 0)
            return got < 0 ? -1 : premature_end(r, o, "strings", k, n);
        if ((o->sargs[k] = arena_word(r)) == NULL)
            return oom(r->err, r->src->name, r->lx.word_line);
    }
    return 0;
}

static int read_reals(Reader *r, RadObj *o)
{
    long n, k;
    int got;
    if (count(r, o, "real", &n) < 0)
        return -1;
    o->nfargs = (int)n;
    if (n == 0)
        return 0;
    o->fargs = rc_arena_alloc(r->sc->arena, (size_t)n * sizeof(double));
    if (o->fargs == NULL)
        return oom(r->err, r->src->name, r->lx.word_line);
    for (k = 0; k < n; k++) {
        if ((got = word(r)) <= 0)
            return got < 0 ? -1 : premature_end(r, o, "reals", k, n);
        if (!rad_real_word(r->w, &o->fargs[k]))
            return rc_fail(r->err, r->src->name, r->lx.word_line,
                           "bad arguments for %s '%s': real %ld '%s' is not a number",
                           rad_type_name(o->type), o->id, k + 1, r->w);
        if (!isfinite(o->fargs[k]))
            return rc_fail(r->err, r->src->name, r->lx.word_line,
                           "bad arguments for %s '%s': real %ld '%s' is out of range",
                           rad_type_name(o->type), o->id, k + 1, r->w);
    }
    return 0;
}

static int read_args(Reader *r, RadObj *o)
{
    long ni;
    if (read_strings(r, o) < 0)
        return -1;
    if (count(r, o, "integer", &ni) < 0)
        return -1;
    if (ni != 0)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "bad arguments for %s '%s': integer argument count must be 0",
                       rad_type_name(o->type), o->id);
    return read_reals(r, o);
}

/* `mod alias new old` (spec §1.5): resolve old, skip pass-through
** aliases, then either inherit (modifier = ref, no arguments) or keep
** mod with the one string `old`. */
static int read_alias(Reader *r, RadObj *o, const char *modword, int32_t mod)
{
    RadScene *sc = r->sc;
    int32_t ref;
    int got = word(r);
    if (got <= 0)
        return got < 0 ? -1 : rc_fail(r->err, r->src->name, r->lx.word_line,
                                      "alias '%s': end of input before the aliased name", o->id);
    ref = rad_lookup(sc, r->w);
    if (ref == RAD_VOID)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "alias '%s': bad reference '%s' (no modifier of that name)",
                       o->id, r->w);
    while (sc->obj[ref].type == RAD_ALIAS && sc->obj[ref].nsargs == 0
           && sc->obj[ref].mod != RAD_VOID)
        ref = sc->obj[ref].mod;
    if (strcmp(modword, "inherit") == 0 || mod == sc->obj[ref].mod) {
        o->mod = ref;
        return 0;
    }
    o->mod = mod;
    o->nsargs = 1;
    o->sargs = rc_arena_alloc(sc->arena, sizeof(char *));
    if (o->sargs == NULL || (o->sargs[0] = rc_arena_strdup(sc->arena, r->w)) == NULL)
        return oom(r->err, r->src->name, r->lx.word_line);
    return 0;
}

static int read_object(Reader *r)
{
    RadScene *sc = r->sc;
    RadObj o;
    char modword[LEX_WORDMAX + 1];
    int modline, got;
    int32_t mod = RAD_VOID;
    memset(&o, 0, sizeof o);
    if (word(r) < 0 || no_tab(r, "modifier") < 0)
        return -1;
    memcpy(modword, r->w, (size_t)r->lx.word_len + 1);
    modline = r->lx.word_line;
    o.line = r->src->at_file ? r->src->at_line : modline;
    o.file = r->src->at_file ? r->src->at_file : r->src->name;
    if ((got = word(r)) < 0)
        return -1;
    if (got == 0)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "end of input after modifier '%s' (object type missing)", modword);
    if ((o.type = rad_type_index(r->w)) < 0)
        return rc_fail(r->err, r->src->name, r->lx.word_line, "unknown type '%s'", r->w);
    if ((got = word(r)) < 0 || no_tab(r, "identifier") < 0)
        return -1;
    if (got == 0)
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "end of input in %s record (identifier missing)",
                       rad_type_name(o.type));
    if (rad_is_modifier(o.type) && (!strcmp(r->w, "void") || !strcmp(r->w, "inherit")))
        return rc_fail(r->err, r->src->name, r->lx.word_line,
                       "a modifier may not be named '%s'", r->w);
    if ((o.id = arena_word(r)) == NULL)
        return oom(r->err, r->src->name, r->lx.word_line);
    if (!strcmp(modword, "inherit")) {
        if (o.type != RAD_ALIAS)
            return rc_fail(r->err, r->src->name, modline,
                           "inappropriate use of 'inherit' modifier");
    } else if (strcmp(modword, "void") != 0) {
        mod = rad_lookup(sc, modword);
        if (mod == RAD_VOID)
            return rc_fail(r->err, r->src->name, modline,
                           "undefined modifier '%s' (for %s '%s')",
                           modword, rad_type_name(o.type), o.id);
    }
    o.mod = mod;
    if (o.type == RAD_ALIAS ? read_alias(r, &o, modword, mod) : read_args(r, &o))
        return -1;
    return append(sc, &o, r->err) < 0 ? -1 : 0;
}

/* ---- !commands ----------------------------------------------------------- */

/* "in '!cmd': inner", keeping the innermost message when the chain is long. */
static void wrap_command_error(RcErr *err, const Src *src, int line, const char *cmd,
                               const char *inner_name)
{
    char inner[sizeof err->msg + sizeof err->file + 32], msg[sizeof err->msg];
    const char *tail;
    if (!err->file[0] && strncmp(err->msg, "command '", 9) == 0) {
        snprintf(msg, sizeof msg, "%s", err->msg);     /* names the command itself */
        rc_fail(err, src->name, line, "%s", msg);
        return;
    }
    if (inner_name && strcmp(err->file, inner_name) == 0 && err->line > 0)
        snprintf(inner, sizeof inner, "line %d of its output: %s", err->line, err->msg);
    else
        rc_err_text(err, inner, sizeof inner);
    tail = inner;
    if (strlen(tail) > 700)
        tail += strlen(tail) - 700;
    snprintf(msg, sizeof msg, "in '%.200s%s': %s%.700s", cmd, strlen(cmd) > 200 ? "..." : "",
             tail == inner ? "" : "...", tail);
    rc_fail(err, src->name, line, "%s", msg);
}

static int run_line(Reader *r, const char *cmd, int line)
{
    RcBuf out = {0};
    Src sub;
    char *name;
    int rc;
    rad_cmd_origin(r->src->at_file ? r->src->at_file : r->src->name,
                   r->src->at_file ? r->src->at_line : line);
    /* a scene's command gets empty input, never the process's stdin (which
    ** may be a terminal, or the scene itself when it was read from "-") */
    rc = rad_run_command(&r->sc->opt, r->src->dir, cmd + 1, "", 0, &out,
                         r->src->depth + 1, r->err);
    rad_cmd_origin(NULL, 0);
    if (rc < 0) {
        rc_buf_free(&out);
        wrap_command_error(r->err, r->src, line, cmd, NULL);
        return -1;
    }
    name = rc_arena_strdup(r->sc->arena, cmd);
    if (name == NULL) {
        rc_buf_free(&out);
        return oom(r->err, r->src->name, line);
    }
    sub.name = name;
    sub.dir = r->src->dir;
    sub.depth = r->src->depth + 1;
    sub.at_file = r->src->at_file ? r->src->at_file : r->src->name;
    sub.at_line = r->src->at_file ? r->src->at_line : line;
    rc = read_src(r->sc, &sub, out.s ? out.s : "", out.len, r->err);
    rc_buf_free(&out);
    if (rc < 0)
        wrap_command_error(r->err, r->src, line, cmd, name);
    return rc;
}

/* ---- the top-level loop -------------------------------------------------- */

static int read_src(RadScene *sc, const Src *src, const char *text, size_t len,
                    RcErr *err)
{
    Reader *r;
    RcBuf cmd = {0};
    const char *nul = memchr(text, '\0', len);
    int32_t before = sc->nobj;
    int c, rc = 0;
    if (nul) {
        int line = 1;
        const char *p;
        for (p = text; p < nul; p++)
            line += *p == '\n';
        return rc_fail(err, src->name, line, "NUL byte in scene text (a binary file?)");
    }
    if (src->depth > sc->opt.max_depth)
        return rc_fail(err, src->name, 0, "scene inputs nested deeper than %d",
                       sc->opt.max_depth);
    if ((r = rc_alloc(sizeof *r)) == NULL)
        return oom(err, src->name, 0);
    r->sc = sc;
    r->src = src;
    r->err = err;
    lex_init(&r->lx, src->name, text, len);
    while (rc == 0 && (c = lex_peek_nonspace(&r->lx)) >= 0) {
        if (c == '#') {
            lex_comment(&r->lx, NULL);
        } else if (c == '!') {
            int line = r->lx.line;
            lex_command_line(&r->lx, &cmd);
            if (cmd.oom)
                rc = oom(err, src->name, line);
            else
                rc = run_line(r, cmd.s, line);
        } else {
            rc = read_object(r);
        }
    }
    rc_buf_free(&cmd);
    rc_free(r);
    if (rc == 0 && sc->nobj == before)
        rc_warn(src->at_file ? src->at_file : src->name,
                src->at_file ? src->at_line : 0, "(%s): empty file", src->name);
    return rc;
}

int rad_read_text(RadScene *sc, const char *name, const char *dir,
                  const char *text, size_t len, RcErr *err)
{
    Src src;
    memset(&src, 0, sizeof src);
    src.name = rc_arena_strdup(sc->arena, name ? name : "(text)");
    src.dir = rc_arena_strdup(sc->arena, dir ? dir : ".");
    if (src.name == NULL || src.dir == NULL)
        return oom(err, name, 0);
    return read_src(sc, &src, text, len, err);
}

static int remember_input(RadScene *sc, const char *input, RcErr *err)
{
    char *s = rc_arena_strdup(sc->arena, input);
    size_t cap = (size_t)sc->nfiles;      /* grown exactly: rc_grow doubles from here */
    char **nf;
    if (s == NULL)
        return oom(err, input, 0);
    nf = rc_realloc(sc->files, (cap + 1) * sizeof(char *));
    if (nf == NULL)
        return oom(err, input, 0);
    sc->files = nf;
    sc->files[sc->nfiles++] = s;
    return 0;
}

/* A regular file, read from its mapping: 1 done, -1 failed, 0 not mapped. */
static int read_mapped(RadScene *sc, const char *path, RcErr *err)
{
    RadText t;
    int rc = rad_text_map(&t, path, err);
    if (rc <= 0)
        return rc;
    rc = rad_read_text(sc, path, ".", t.s, t.len, err);
    if (rad_text_unmap(&t, path, err) < 0)
        rc = -1;                /* the file changed: that, not what it made */
    return rc < 0 ? -1 : 1;
}

int rad_read_input(RadScene *sc, const char *input, RcErr *err)
{
    RcBuf text = {0};
    int rc;
    if (remember_input(sc, input, err) < 0)
        return -1;
    if (input[0] == '!') {
        Src src;
        memset(&src, 0, sizeof src);
        src.name = sc->files[sc->nfiles - 1];
        src.dir = ".";
        src.depth = 1;
        if (rad_run_command(&sc->opt, ".", input + 1, NULL, 0, &text, 1, err) < 0) {
            rc_buf_free(&text);
            return -1;
        }
        rc = read_src(sc, &src, text.s ? text.s : "", text.len, err);
        rc_buf_free(&text);
        return rc;
    }
    if ((rc = read_mapped(sc, input, err)) != 0)
        return rc < 0 ? -1 : 0;
    if (rc_buf_read_file(&text, input, err) < 0) {
        rc_buf_free(&text);
        return -1;
    }
    rc = rad_read_text(sc, strcmp(input, "-") == 0 ? "standard input" : input, ".",
                       text.s, text.len, err);
    rc_buf_free(&text);
    return rc;
}
