/*
** study_text.c — rewrite Radiance scene text record by record: drop a
** record or give it another modifier.  Figure 4 uses it to take a
** model's own lights out (then adds its own) and to change the material
** of a fraction of the balls.  Comments are dropped, !command lines kept
** as they are; every record is written back in the plain layout
**     mod type id
**     N s...
**     N i...
**     N r...
*/
#include "calibrate/study.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

typedef struct Lex {
    const char *p, *end;
} Lex;

/* The next word (quoted words keep their quotes); 0 at the end. */
static int word(Lex *x, const char **w, size_t *n)
{
    for (;;) {
        while (x->p < x->end && isspace((unsigned char)*x->p))
            x->p++;
        if (x->p < x->end && *x->p == '#') {
            while (x->p < x->end && *x->p != '\n')
                x->p++;
            continue;
        }
        break;
    }
    if (x->p >= x->end)
        return 0;
    *w = x->p;
    if (*x->p == '"') {
        x->p++;
        while (x->p < x->end && *x->p != '"')
            x->p++;
        if (x->p < x->end)
            x->p++;
    } else
        while (x->p < x->end && !isspace((unsigned char)*x->p))
            x->p++;
    *n = (size_t)(x->p - *w);
    return 1;
}

/* A count then that many words, appended to out as one line. */
static int args(Lex *x, RcBuf *out, RcErr *err)
{
    const char *w;
    size_t n;
    char num[32];
    long k, i;
    if (!word(x, &w, &n) || n >= sizeof num)
        return rc_fail(err, NULL, 0, "study: scene text ends inside a record");
    memcpy(num, w, n);
    num[n] = 0;
    k = strtol(num, NULL, 10);
    if (k < 0 || k > 1000000)
        return rc_fail(err, NULL, 0, "study: bad argument count '%s'", num);
    rc_buf_puts(out, num);
    for (i = 0; i < k; i++) {
        if (!word(x, &w, &n))
            return rc_fail(err, NULL, 0, "study: scene text ends inside a record");
        rc_buf_putc(out, ' ');
        rc_buf_add(out, w, n);
    }
    rc_buf_putc(out, '\n');
    return 0;
}

int study_edit_text(const char *in, size_t len, StudyEditFn fn, void *ctx, RcBuf *out,
                    RcErr *err)
{
    Lex x = { in, in + len };
    RcBuf rec = { 0 };
    long idx = 0;
    int rc = 0;
    for (;;) {
        const char *w[3];
        size_t n[3];
        char mod[256], type[64], id[256];
        const char *nm;
        if (!word(&x, &w[0], &n[0]))
            break;
        if (*w[0] == '!') {             /* a command line, kept whole */
            const char *e = w[0];
            while (e < x.end && *e != '\n')
                e++;
            rc_buf_add(out, w[0], (size_t)(e - w[0]));
            rc_buf_putc(out, '\n');
            x.p = e;
            continue;
        }
        if (!word(&x, &w[1], &n[1]) || !word(&x, &w[2], &n[2]) || n[0] >= sizeof mod ||
            n[1] >= sizeof type || n[2] >= sizeof id) {
            rc = rc_fail(err, NULL, 0, "study: bad record header in scene text");
            break;
        }
        snprintf(mod, sizeof mod, "%.*s", (int)n[0], w[0]);
        snprintf(type, sizeof type, "%.*s", (int)n[1], w[1]);
        snprintf(id, sizeof id, "%.*s", (int)n[2], w[2]);
        rec.len = 0;
        if (args(&x, &rec, err) < 0 || args(&x, &rec, err) < 0 || args(&x, &rec, err) < 0) {
            rc = -1;
            break;
        }
        nm = fn(ctx, idx++, mod, type, id);
        if (nm) {
            rc_buf_printf(out, "%s %s %s\n", nm, type, id);
            rc_buf_add(out, rec.s, rec.len);
            rc_buf_putc(out, '\n');
        }
    }
    rc_buf_free(&rec);
    return rc;
}
