/*
** xfobj.c — xform's reading loop and per-type transformation (spec §7.3,
** §7.4).  White space between objects is dropped, comments are copied,
** ! lines are expanded (their output transformed with the same settings)
** or copied with -c, and each object is written back transformed.  The
** number formats are part of the contract: G = %18.12g, g = %12.6g.
*/
#include "rad/xfint.h"
#include "rad/lex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define XF_MAXARGS 100000000L   /* largest string or real count accepted */

/* One object as read. */
typedef struct XfObj {
    char mod[LEX_WORDMAX + 1], type[LEX_WORDMAX + 1], id[LEX_WORDMAX + 1];
    int t, line;
    int ns, nr;
    char **s;
    double *r;
    size_t caps, capr;
} XfObj;

static void obj_clear(XfObj *o)
{
    int i;
    for (i = 0; i < o->ns; i++)
        rc_free(o->s[i]);
    rc_free(o->s);
    rc_free(o->r);
    o->s = NULL, o->r = NULL;
    o->ns = o->nr = 0;
    o->caps = o->capr = 0;
}

/* A count word: integer word, 0 <= n <= XF_MAXARGS.  -1 if not. */
static long count_word(RadLex *lx, char *w)
{
    long n;
    if (!lex_word(lx, w) || !rc_is_int_word(w))
        return -1;
    n = strtol(w, NULL, 10);
    return n < 0 || n > XF_MAXARGS ? -1 : n;
}

/* The argument lists (§1.3).  Returns 0, -1 on malformed input, -2 out of
** memory.  Arrays grow with what is actually read, so a hostile count
** only runs into the end of the text. */
static int read_args(RadLex *lx, XfObj *o)
{
    char w[LEX_WORDMAX + 1];
    long n, i;
    if ((n = count_word(lx, w)) < 0)
        return -1;
    for (i = 0; i < n; i++) {
        if (!lex_word(lx, w))
            return -1;
        if (rc_grow((void **)&o->s, &o->caps, (size_t)o->ns + 1, sizeof *o->s) < 0
            || (o->s[o->ns] = rc_strdup(w)) == NULL)
            return -2;
        o->ns++;
    }
    if (count_word(lx, w) != 0)
        return -1;
    if ((n = count_word(lx, w)) < 0)
        return -1;
    for (i = 0; i < n; i++) {
        if (!lex_word(lx, w) || !rc_is_real_word(w))
            return -1;
        if (rc_grow((void **)&o->r, &o->capr, (size_t)o->nr + 1, sizeof *o->r) < 0)
            return -2;
        o->r[o->nr++] = atof(w);
    }
    return 0;
}

static void put_G(RcBuf *b, double v) { rc_buf_printf(b, " %18.12g", v); }

static void put_point(XfRun *r, const double *p)
{
    double q[3];
    rad_xf_point(&r->xf, p, q);
    put_G(r->out, q[0]), put_G(r->out, q[1]), put_G(r->out, q[2]);
}

static void put_vector(XfRun *r, const double *v, int negate)
{
    double q[3];
    rad_xf_vector(&r->xf, v, q);
    if (negate)
        q[0] = -q[0], q[1] = -q[1], q[2] = -q[2];
    put_G(r->out, q[0]), put_G(r->out, q[1]), put_G(r->out, q[2]);
}

/* nS and the strings (quoted), without the newline. */
static void put_strings(XfRun *r, const XfObj *o, int extra)
{
    int i;
    rc_buf_printf(r->out, "%d", o->ns + extra);
    for (i = 0; i < o->ns; i++) {
        rc_buf_putc(r->out, ' ');
        rad_quote_word(r->out, o->s[i]);
    }
}

static void put_reals_plain(XfRun *r, const XfObj *o)
{
    int i;
    rc_buf_printf(r->out, "\n0\n%d", o->nr);
    for (i = 0; i < o->nr; i++)
        put_G(r->out, o->r[i]);
    rc_buf_putc(r->out, '\n');
}

/* Function types, instance, mesh: our transform words go into the strings. */
static void put_function(XfRun *r, const XfObj *o)
{
    int ntw = r->xac - r->tstart, addi = ntw > 0 && strcmp(r->argv[r->tstart], "-i") != 0;
    int k;
    put_strings(r, o, ntw + (addi ? 2 : 0));
    if (addi)
        rc_buf_puts(r->out, " -i 1");
    for (k = r->tstart; k < r->xac; k++) {
        rc_buf_putc(r->out, ' ');
        rc_buf_puts(r->out, r->argv[k]);
    }
    put_reals_plain(r, o);
}

static void put_mist(XfRun *r, const XfObj *o)
{
    int i;
    rc_buf_printf(r->out, "%d", o->ns);
    for (i = 0; i < o->ns; i++) {
        const char *p = o->s[i];
        rc_buf_putc(r->out, ' ');
        if (!r->prefix) {
            rc_buf_puts(r->out, p);
            continue;
        }
        for (;;) {                  /* every '>'-separated name gets pfx. */
            size_t n = strcspn(p, ">");
            rc_buf_printf(r->out, "%s.", r->prefix);
            rc_buf_add(r->out, p, n);
            if (p[n] != '>')
                break;
            rc_buf_putc(r->out, '>');
            p += n + 1;
        }
    }
    rc_buf_printf(r->out, "\n0\n%d", o->nr);
    for (i = 0; i < o->nr; i++)
        rc_buf_printf(r->out, " %12.6g", i < 3 && o->nr > 2 ? o->r[i] / r->sca : o->r[i]);
    rc_buf_putc(r->out, '\n');
}

static void put_text(XfRun *r, const XfObj *o)
{
    int i;
    put_strings(r, o, 0);
    rc_buf_printf(r->out, "\n0\n%d\n", o->nr);
    put_point(r, o->r);
    rc_buf_putc(r->out, '\n');
    put_vector(r, o->r + 3, 0);
    rc_buf_putc(r->out, '\n');
    put_vector(r, o->r + 6, 0);
    for (i = 9; i < o->nr; i++) {
        if (i % 3 == 0)
            rc_buf_putc(r->out, '\n');
        put_G(r->out, o->r[i]);
    }
    rc_buf_putc(r->out, '\n');
}

/* Write the arguments of o; 0, or -1 if they break the type's rules. */
static int put_args(XfRun *r, const XfObj *o)
{
    RcBuf *b = r->out;
    int i, nr = o->nr;
    const double *v = o->r;
    double e = 1.0 / r->sca;

    switch (o->t) {
    case RAD_POLYGON:
        if (o->ns || nr % 3)
            return -1;
        rc_buf_printf(b, "0\n0\n%d\n", nr);
        for (i = 0; i < nr / 3; i++) {
            put_point(r, v + 3 * (r->reverse ? nr / 3 - 1 - i : i));
            rc_buf_putc(b, '\n');
        }
        return 0;
    case RAD_SPHERE: case RAD_BUBBLE:
        if (o->ns || nr != 4)
            return -1;
        rc_buf_puts(b, "0\n0\n4");
        put_point(r, v);
        put_G(b, v[3] * r->sca);
        rc_buf_putc(b, '\n');
        return 0;
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING: {
        int ring = o->t == RAD_RING, cyl = o->t == RAD_CYLINDER || o->t == RAD_TUBE;
        if (o->ns || nr != (cyl ? 7 : 8))
            return -1;
        rc_buf_printf(b, "0\n0\n%d\n", nr);
        put_point(r, v);
        rc_buf_putc(b, '\n');
        if (ring)
            put_vector(r, v + 3, r->invert);
        else
            put_point(r, v + 3);
        rc_buf_putc(b, '\n');
        put_G(b, v[6] * r->sca);
        if (!cyl)
            put_G(b, v[7] * r->sca);
        rc_buf_putc(b, '\n');
        return 0;
    }
    case RAD_SOURCE:
        if (o->ns || nr != 4)
            return -1;
        rc_buf_puts(b, "0\n0\n4");
        put_vector(r, v, 0);
        put_G(b, v[3]);
        rc_buf_putc(b, '\n');
        return 0;
    case RAD_GLOW:
        if (o->ns || nr != 4)
            return -1;
        rc_buf_puts(b, "0\n0\n4");
        put_G(b, v[0]), put_G(b, v[1]), put_G(b, v[2]);
        put_G(b, v[3] * r->sca);
        rc_buf_putc(b, '\n');
        return 0;
    case RAD_SPOTLIGHT: {
        double q[3];
        if (o->ns || nr != 7)
            return -1;
        rc_buf_puts(b, "0\n0\n7");
        put_G(b, v[0]), put_G(b, v[1]), put_G(b, v[2]), put_G(b, v[3]);
        rad_xf_vector(&r->xf, v + 4, q);
        rc_buf_printf(b, "\n\t%18.12g %18.12g %18.12g\n", q[0], q[1], q[2]);
        return 0;
    }
    case RAD_DIELECTRIC:
        if (o->ns || nr != 5)
            return -1;
        rc_buf_puts(b, "0\n0\n5");
        for (i = 0; i < 5; i++)
            rc_buf_printf(b, " %12.6g", i < 3 ? pow(v[i], e) : v[i]);
        rc_buf_putc(b, '\n');
        return 0;
    case RAD_INTERFACE:
        if (o->ns || nr != 8)
            return -1;
        rc_buf_puts(b, "0\n0\n8\n");
        for (i = 0; i < 2; i++)
            rc_buf_printf(b, "%12.6g %12.6g %12.6g %12.6g\n", pow(v[4*i], e),
                          pow(v[4*i + 1], e), pow(v[4*i + 2], e), v[4*i + 3]);
        return 0;
    case RAD_MIST:
        if (nr > 7)
            return -1;
        put_mist(r, o);
        return 0;
    case RAD_BRIGHTTEXT: case RAD_COLORTEXT: case RAD_MIXTEXT:
        if (nr < 9)
            return -1;
        put_text(r, o);
        return 0;
    case RAD_INSTANCE: case RAD_MESH:
        put_function(r, o);
        return 0;
    default:
        if (rad_is_function_type(o->t))
            put_function(r, o);
        else {
            put_strings(r, o, 0);
            put_reals_plain(r, o);
        }
        return 0;
    }
}

static int inverse_type(int t)
{
    switch (t) {
    case RAD_CONE: return RAD_CUP;
    case RAD_CUP: return RAD_CONE;
    case RAD_SPHERE: return RAD_BUBBLE;
    case RAD_BUBBLE: return RAD_SPHERE;
    case RAD_CYLINDER: return RAD_TUBE;
    case RAD_TUBE: return RAD_CYLINDER;
    default: return t;
    }
}

/* The "mod type id" line (after its leading newline). */
static void put_head(XfRun *r, const XfObj *o)
{
    RcBuf *b = r->out;
    int surf = !rad_is_modifier(o->t);
    rc_buf_putc(b, '\n');
    rad_quote_word(b, surf && r->newmod ? r->newmod : o->mod);
    rc_buf_printf(b, " %s ", rad_type_name(surf && r->invert ? inverse_type(o->t) : o->t));
    if (surf && r->prefix) {
        RcBuf id = {0};
        rc_buf_printf(&id, "%s.%s", r->prefix, o->id);
        rad_quote_word(b, id.oom || !id.s ? "" : id.s);
        rc_buf_free(&id);
    } else {
        rad_quote_word(b, o->id);
    }
    rc_buf_putc(b, '\n');
}

static int do_object(XfRun *r, RadLex *lx, const char *name, XfObj *o, RcErr *err)
{
    int rc;
    lex_word(lx, o->mod);
    o->line = lx->word_line;
    if (!lex_word(lx, o->type))
        o->type[0] = '\0';
    o->type[15] = '\0';             /* xform keeps at most 15 characters */
    if ((o->t = rad_type_index(o->type)) < 0)
        return rc_fail(err, name, o->line, "unknown object type \"%s\"", o->type);
    if (!lex_word(lx, o->id))
        o->id[0] = '\0';
    /* Counted as written: an array of a big input would otherwise make
    ** millions of objects as text before the scene reader counts one. */
    if (++r->in->nobj > rad_max_objects(r->opt))
        return rc_fail(err, name, o->line, "xform writes too many objects (limit %ld)",
                       rad_max_objects(r->opt));
    if (o->t == RAD_ALIAS) {
        char old[LEX_WORDMAX + 1];
        if (!lex_word(lx, old))
            return rc_fail(err, name, o->line, "bad %s \"%s\"", o->type, o->id);
        put_head(r, o);
        rc_buf_putc(r->out, '\t');
        rad_quote_word(r->out, old);
        rc_buf_putc(r->out, '\n');
        return 0;
    }
    rc = read_args(lx, o);
    if (rc == -2)
        return rc_fail(err, name, o->line, "memory limit reached");
    if (rc < 0)
        return rc_fail(err, name, o->line, "bad %s \"%s\"", o->type, o->id);
    put_head(r, o);
    if (put_args(r, o) < 0)
        return rc_fail(err, name, o->line, "bad %s \"%s\"", o->type, o->id);
    return 0;
}

/* A ! line: expanded, or copied (with -c) with a pipe into this xform. */
static int do_command(XfRun *r, const char *name, int line, const char *dir,
                      const char *cmd, int depth, RcErr *err)
{
    RcBuf sub = {0};
    int k, rc;
    if (!r->expand) {
        rc_buf_printf(r->out, "\n%s", cmd);
        if (r->xac > 1) {
            rc_buf_printf(r->out, " | %s -e", r->argv[0]);
            for (k = 1; k < r->xac; k++)
                if (!r->cflags[k])
                    rc_buf_printf(r->out, " %s", r->argv[k]);
        }
        rc_buf_putc(r->out, '\n');
        return 0;
    }
    rc = rad_run_command(r->opt, dir, cmd + 1, NULL, 0, &sub, depth + 1, err);
    if (rc == 0 && sub.oom)
        rc = rc_fail(err, name, line, "memory limit reached");
    if (rc == 0)
        rc = xf_text(r, cmd, dir, sub.s ? sub.s : "", sub.len, depth + 1, err);
    if (rc < 0 && strncmp(err->msg, "in '", 4) != 0)    /* the innermost context only */
        rc_err_wrap(err, name, line, "in '%.200s'", cmd);
    rc_buf_free(&sub);
    return rc;
}

int xf_text(XfRun *r, const char *name, const char *dir,
            const char *text, size_t len, int depth, RcErr *err)
{
    RadLex lx;
    RcBuf cmd = {0};
    XfObj *o;
    int c, rc = 0;

    if (depth > xf_max_depth(r->opt))
        return rc_fail(err, name, 0, "commands nested deeper than %d", xf_max_depth(r->opt));
    if ((o = rc_calloc(1, sizeof *o)) == NULL)
        return rc_fail(err, name, 0, "memory limit reached");
    lex_init(&lx, name, text, len);
    while (rc == 0 && (c = lex_peek_nonspace(&lx)) >= 0) {
        if (c == '#') {
            lex_comment(&lx, r->out);
        } else if (c == '!') {
            int line = lx.line;
            lex_command_line(&lx, &cmd);
            rc = cmd.oom ? rc_fail(err, name, line, "memory limit reached")
                         : do_command(r, name, line, dir, cmd.s, depth, err);
        } else {
            rc = do_object(r, &lx, name, o, err);
            obj_clear(o);
        }
        if (rc == 0 && r->out->oom)
            rc = rc_fail(err, name, lx.line, "memory limit reached");
    }
    rc_buf_free(&cmd);
    rc_free(o);
    return rc;
}
