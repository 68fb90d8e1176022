/*
** xform.c — the built-in xform program (spec §7.1, §7.3, §7.5, §7.6):
** argument files, arrays, program options, the header line, the RAYPATH
** search for input files.  The transformation itself is in xfobj.c.
**
** Arrays and argument files work as Radiance's xform does: by re-running
** the program with a rewritten argument list, so each copy writes its own
** header and nested arrays fall out of the recursion.  We are one
** process: instead of changing directory for a file's commands, the
** directory is passed down.
*/
#include "rad/xfint.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define XF_MAXCOPIES 1000000L   /* largest -a count */
#define XF_MAXWORDS  100000     /* words on one -f line */

int xf_max_depth(const RadOptions *opt)
{
    return opt && opt->max_depth > 0 ? opt->max_depth : RAD_DEFAULT_MAX_DEPTH;
}

static int get_stdin(XfInput *in, const char **text, size_t *len, RcErr *err)
{
    if (in->lazy && !in->loaded) {
        if (rc_buf_read_file(&in->buf, "-", err) < 0)
            return -1;
        in->loaded = 1;
    }
    if (in->lazy) {
        *text = in->buf.s ? in->buf.s : "";
        *len = in->buf.len;
    } else {
        *text = in->text ? in->text : "";
        *len = in->text ? in->len : 0;
    }
    return 0;
}

/* dir + "/" + p, or p alone when dir is "." / empty or p is absolute. */
static char *join(const char *dir, const char *p)
{
    RcBuf b = {0};
    if (!dir || !*dir || !strcmp(dir, ".") || p[0] == '/')
        rc_buf_puts(&b, p);
    else
        rc_buf_printf(&b, "%s/%s", dir, p);
    if (b.oom) {
        rc_buf_free(&b);
        return NULL;
    }
    return b.s;
}

/* Locate an input file (§7.3, RAYPATH as in §4.2).  On success *path is
** the file to open (relative to the process's directory) and *shown the
** name for messages (leading "./" dropped); both rc_alloc'ed. */
static int find_file(const char *dir, const char *name, char **path,
                     char **shown, RcErr *err)
{
    const char *rp = getenv("RAYPATH"), *e;
    *path = *shown = NULL;
    if (name[0] == '~') {               /* used as is: ~/ is the home directory */
        const char *home = getenv("HOME");
        RcBuf b = {0};
        if (name[1] == '/' && home && *home)
            rc_buf_printf(&b, "%s%s", home, name + 1);
        else
            rc_buf_puts(&b, name);
        *path = b.oom ? (rc_buf_free(&b), NULL) : b.s;
        *shown = rc_strdup(name);
        goto done;
    }
    if (name[0] == '/' || name[0] == '.') {
        *path = join(dir, name);
        *shown = rc_strdup(strncmp(name, "./", 2) ? name : name + 2);
        goto done;
    }
    if (!rp)
        rp = ":/usr/local/lib/ray";
    for (e = rp;; ) {
        size_t n = strcspn(e, ":");
        RcBuf cand = {0};
        char *full;
        if (n)
            rc_buf_printf(&cand, "%.*s/%s", (int)n, e, name);
        else
            rc_buf_puts(&cand, name);
        if (cand.oom || (full = join(dir, cand.s)) == NULL) {
            rc_buf_free(&cand);
            return rc_fail(err, NULL, 0, "memory limit reached");
        }
        if (access(full, R_OK) == 0) {
            *path = full;
            *shown = rc_strdup(strncmp(cand.s, "./", 2) ? cand.s : cand.s + 2);
            rc_buf_free(&cand);
            goto done;
        }
        rc_free(full);
        rc_buf_free(&cand);
        if (e[n] != ':')
            break;
        e += n + 1;
    }
    return rc_fail(err, NULL, 0, "cannot find file \"%s\"", name);
done:
    if (!*path || !*shown) {
        rc_free(*path), rc_free(*shown);
        return rc_fail(err, NULL, 0, "memory limit reached");
    }
    return 0;
}

/* The directory of a path (the part before its last '/'). */
static char *dir_of(const char *path, const char *dflt)
{
    const char *slash = strrchr(path, '/');
    char *d;
    if (!slash)
        return rc_strdup(dflt && *dflt ? dflt : ".");
    if (slash == path)
        return rc_strdup("/");
    if ((d = rc_alloc((size_t)(slash - path) + 1)) == NULL)
        return NULL;
    memcpy(d, path, (size_t)(slash - path));
    d[slash - path] = '\0';
    return d;
}

static int do_file(XfRun *r, const char *dir, const char *name, int depth, RcErr *err)
{
    char *path, *shown, *fdir = NULL;
    RcBuf text = {0};
    int rc;
    if (find_file(dir, name, &path, &shown, err) < 0)
        return -1;
    rc = rc_buf_read_file(&text, path, err);
    if (rc == 0 && (fdir = dir_of(path, dir)) == NULL)
        rc = rc_fail(err, shown, 0, "memory limit reached");
    if (rc == 0)
        rc = xf_text(r, shown, fdir, text.s ? text.s : "", text.len, depth, err);
    rc_free(fdir);
    rc_buf_free(&text);
    rc_free(path);
    rc_free(shown);
    return rc;
}

/* One run: program options, transform, header, inputs (§7.1, §7.3). */
static int run_one(const RadOptions *opt, const char *dir, int argc, char **argv,
                   XfInput *in, RcBuf *out, int depth, RcErr *err)
{
    XfRun r;
    RcBuf pfx = {0};
    char *cflags;
    int i, k, rc = 0, ninv = 0;

    memset(&r, 0, sizeof r);
    r.opt = opt, r.argc = argc, r.argv = argv, r.in = in, r.out = out;
    r.expand = 1;
    if ((cflags = rc_calloc((size_t)argc + 1, 1)) == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    for (i = 1; i < argc; ) {
        const char *a = argv[i];
        if (!strcmp(a, "-m") && i + 1 < argc) {
            if (!r.newmod)
                r.newmod = argv[i + 1];
            i += 2;
        } else if (!strcmp(a, "-n") && i + 1 < argc) {
            if (pfx.len)
                rc_buf_putc(&pfx, '.');
            rc_buf_puts(&pfx, argv[i + 1]);
            i += 2;
        } else if (!strcmp(a, "-c")) {
            r.expand = 0, cflags[i++] = 1;
        } else if (!strcmp(a, "-e")) {
            r.expand = 1, i++;
        } else if (!strcmp(a, "-I")) {
            ninv++, i++;
        } else {
            break;
        }
    }
    r.prefix = pfx.len ? pfx.s : NULL;
    r.cflags = cflags;
    r.tstart = i;
    r.xac = i + rad_xf_parse(&r.xf, NULL, argc - i, argv + i);
    if (pfx.oom)
        rc = rc_fail(err, NULL, 0, "memory limit reached");
    else if (r.xac < argc && argv[r.xac][0] == '-')
        rc = rc_fail(err, NULL, 0, "command line error at '%s'", argv[r.xac]);
    if (rc == 0) {
        r.reverse = r.xf.sca < 0.0;
        r.sca = fabs(r.xf.sca);
        if (ninv & 1)
            r.invert = 1, r.reverse = !r.reverse;
        rc_buf_putc(out, '#');
        for (k = 0; k < r.xac; k++)
            rc_buf_printf(out, " %s", argv[k]);
        rc_buf_putc(out, '\n');
        if (r.xac == argc) {
            const char *t;
            size_t n;
            rc = get_stdin(in, &t, &n, err);
            if (rc == 0)
                rc = xf_text(&r, "standard input", dir, t, n, depth, err);
        }
        for (k = r.xac; rc == 0 && k < argc; k++)
            rc = do_file(&r, dir, argv[k], depth, err);
    }
    rc_free(cflags);
    rc_buf_free(&pfx);
    return rc;
}

/* A private copy of an argument list with room to grow: strings owned
** by `keep` are freed with the list. */
typedef struct Args {
    char **v;
    int n;
    size_t cap;
    char **keep;
    int nkeep;
    size_t capkeep;
} Args;

static int args_push(Args *a, char *w)
{
    if (rc_grow((void **)&a->v, &a->cap, (size_t)a->n + 2, sizeof *a->v) < 0)
        return -1;
    a->v[a->n++] = w;
    a->v[a->n] = NULL;
    return 0;
}

/* Record an allocated string so args_free releases it. */
static char *args_own(Args *a, char *s)
{
    if (!s)
        return NULL;
    if (rc_grow((void **)&a->keep, &a->capkeep, (size_t)a->nkeep + 1, sizeof *a->keep) < 0) {
        rc_free(s);
        return NULL;
    }
    a->keep[a->nkeep++] = s;
    return s;
}

static char *args_fmt(Args *a, const char *fmt, const char *s, long i)
{
    RcBuf b = {0};
    rc_buf_printf(&b, fmt, s, i);
    if (b.oom) {
        rc_buf_free(&b);
        return NULL;
    }
    return args_own(a, b.s);
}

static void args_free(Args *a)
{
    int i;
    for (i = 0; i < a->nkeep; i++)
        rc_free(a->keep[i]);
    rc_free(a->keep);
    rc_free(a->v);
    memset(a, 0, sizeof *a);
}

/* Give every "-n X" the value <last X>.<i>, or insert "-n <pfx><i>"
** after argv[0] if there is none.  a->v[0] must already be in place. */
static int args_number(Args *a, const char *pfx, long i)
{
    int k, last = -1;
    char *nv;
    for (k = 1; k + 1 < a->n; k++)
        if (!strcmp(a->v[k], "-n"))
            last = k + 1;
    if (last < 0) {
        if ((nv = args_fmt(a, "%s%ld", pfx, i)) == NULL || args_push(a, NULL) < 0
            || args_push(a, NULL) < 0)
            return -1;
        memmove(a->v + 3, a->v + 1, (size_t)(a->n - 3) * sizeof *a->v);
        a->v[1] = "-n";
        a->v[2] = nv;
        return 0;
    }
    if ((nv = args_fmt(a, "%s.%ld", a->v[last], i)) == NULL)
        return -1;
    for (k = 1; k + 1 < a->n; k++)
        if (!strcmp(a->v[k], "-n"))
            a->v[++k] = nv;
    return 0;
}

static int dispatch(const RadOptions *opt, const char *dir, int argc, char **argv,
                    XfInput *in, RcBuf *out, int depth, RcErr *err);

/* -a N at argv[ai]: N copies, -a N -> -i <copy> (§7.5). */
static int run_array(const RadOptions *opt, const char *dir, int argc, char **argv,
                     int ai, XfInput *in, RcBuf *out, int depth, RcErr *err)
{
    long n = ai + 1 < argc ? strtol(argv[ai + 1], NULL, 10) : 0;
    long i;
    int k, rc = 0;
    if (n <= 0)
        return rc_fail(err, NULL, 0, "missing count for -a option");
    {
        /* all the arrays still to unfold multiply: bound their product */
        double copies = 1.0;
        for (k = ai; k + 1 < argc; k++)
            if (!strcmp(argv[k], "-a"))
                copies *= fmax(1.0, (double)strtol(argv[k + 1], NULL, 10));
        if (copies > XF_MAXCOPIES)
            return rc_fail(err, NULL, 0, "-a: more than %ld copies in all", XF_MAXCOPIES);
    }
    for (i = 0; rc == 0 && i < n; i++) {
        Args a = {0};
        char *iv = args_fmt(&a, "%s%ld", "", i);
        for (k = 0; k < argc && iv; k++)
            if (args_push(&a, k == ai ? "-i" : k == ai + 1 ? iv : argv[k]) < 0)
                iv = NULL;
        if (!iv || args_number(&a, "a", i) < 0)
            rc = rc_fail(err, NULL, 0, "memory limit reached");
        else
            rc = dispatch(opt, dir, a.n, a.v, in, out, depth, err);
        args_free(&a);
    }
    return rc;
}

/* Split an argument-file line into words; a word starting with a quote
** runs to the matching quote (quotes dropped). */
static int split_words(Args *a, char *s)
{
    while (*s) {
        char *w;
        while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r' || *s == '\\')
            s++;
        if (!*s)
            break;
        if (*s == '"' || *s == '\'') {
            char q = *s++;
            w = s;
            while (*s && *s != q)
                s++;
        } else {
            w = s;
            while (*s && *s != ' ' && *s != '\t' && *s != '\n' && *s != '\r')
                s++;
        }
        if (*s)
            *s++ = '\0';
        if (a->n > XF_MAXWORDS || args_push(a, w) < 0)
            return -1;
    }
    return 0;
}

/* -f file at argv[fi] (§7.6). */
static int run_argfile(const RadOptions *opt, const char *dir, int argc, char **argv,
                       int fi, XfInput *in, RcBuf *out, int depth, RcErr *err)
{
    RcBuf text = {0};
    const char *t;
    size_t len, pos = 0;
    long k = 0;
    int rc = 0, j;
    char *path;

    if (fi + 1 >= argc)
        return rc_fail(err, NULL, 0, "missing file name for -f option");
    if (!strcmp(argv[fi + 1], "-")) {
        if (get_stdin(in, &t, &len, err) < 0)
            return -1;
    } else {
        if ((path = join(dir, argv[fi + 1])) == NULL)
            return rc_fail(err, NULL, 0, "memory limit reached");
        rc = rc_buf_read_file(&text, path, err);
        rc_free(path);
        if (rc < 0)
            return -1;
        t = text.s ? text.s : "";
        len = text.len;
    }
    while (rc == 0 && pos < len) {
        RcBuf line = {0};
        Args a = {0};
        char *s;
        /* one line, backslash-newline continued */
        while (pos < len && t[pos] != '\n') {
            if (t[pos] == '\\' && pos + 1 < len && t[pos + 1] == '\n') {
                rc_buf_add(&line, " ", 1);
                pos += 2;
                continue;
            }
            rc_buf_add(&line, t + pos++, 1);
        }
        pos++;
        rc_buf_add(&line, "", 0);
        s = line.s ? line.s : "";
        if (line.oom) {
            rc = rc_fail(err, argv[fi + 1], 0, "memory limit reached");
        } else if (s[strspn(s, " \t\r")] == '\0' || s[0] == '#') {
            rc_buf_printf(out, "%s\n", s);
        } else {
            if (*s == '!')
                s++;
            if (!strncmp(s, "xform ", 6))
                s += 6;
            for (j = 0; j < fi && rc == 0; j++)
                rc = args_push(&a, argv[j]);
            if (rc == 0)
                rc = split_words(&a, s);
            for (j = fi + 2; j < argc && rc == 0; j++)
                rc = args_push(&a, argv[j]);
            if (rc == 0)
                rc = args_number(&a, "i", k);
            if (rc < 0)
                rc = rc_fail(err, argv[fi + 1], 0, "line too long or memory limit reached");
            else
                rc = dispatch(opt, dir, a.n, a.v, in, out, depth + 1, err);
            k++;
        }
        args_free(&a);
        rc_buf_free(&line);
    }
    rc_buf_free(&text);
    return rc;
}

static int dispatch(const RadOptions *opt, const char *dir, int argc, char **argv,
                    XfInput *in, RcBuf *out, int depth, RcErr *err)
{
    int i;
    if (depth > xf_max_depth(opt))
        return rc_fail(err, NULL, 0, "xform nested deeper than %d (a file that "
                       "includes itself?)", xf_max_depth(opt));
    for (i = 1; i < argc; i++)
        if (!strcmp(argv[i], "-f"))
            return run_argfile(opt, dir, argc, argv, i, in, out, depth, err);
    for (i = 1; i < argc; i++)
        if (!strcmp(argv[i], "-a"))
            return run_array(opt, dir, argc, argv, i, in, out, depth, err);
    return run_one(opt, dir, argc, argv, in, out, depth, err);
}

int xf_main(const RadOptions *opt, const char *dir, int argc, char **argv,
            XfInput *in, RcBuf *out, int depth, RcErr *err)
{
    int rc;
    if (argc < 1)
        return rc_fail(err, NULL, 0, "xform: no program name");
    rc = dispatch(opt, dir, argc, argv, in, out, depth, err);
    if (rc == 0 && out->oom)
        rc = rc_fail(err, NULL, 0, "memory limit reached");
    return rc;
}

int rad_xform_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                   const char *stdin_text, size_t stdin_len, RcBuf *out,
                   int depth, RcErr *err)
{
    XfInput in;
    memset(&in, 0, sizeof in);
    in.text = stdin_text;
    in.len = stdin_len;
    return xf_main(opt, dir, argc, argv, &in, out, depth, err);
}
