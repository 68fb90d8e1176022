/*
** genmisc.c — what the built-in generators share: the "# command" header
** line and strict number words.  Radiance's generators read numbers with
** atof, so "abc" silently becomes 0; ours refuse such a word instead, as a
** scene from a stranger should not turn into a different scene quietly.
*/
#include "rad/genmisc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void rad_gen_header(RcBuf *out, int argc, char **argv)
{
    const char *prog = strrchr(argv[0], '/');
    int i;
    rc_buf_puts(out, "# ");
    rad_quote_word(out, prog ? prog + 1 : argv[0]);
    for (i = 1; i < argc; i++) {
        rc_buf_putc(out, ' ');
        rad_quote_word(out, argv[i]);
    }
    rc_buf_putc(out, '\n');
}

int rad_gen_real(const char *prog, const char *what, const char *word, double *v, RcErr *err)
{
    if (word == NULL)
        return rc_fail(err, NULL, 0, "%s: %s needs a number", prog, what);
    if (!rc_is_real_word(word))
        return rc_fail(err, NULL, 0, "%s: %s: '%.60s' is not a number", prog, what, word);
    *v = strtod(word, NULL);
    if (!isfinite(*v))
        return rc_fail(err, NULL, 0, "%s: %s: '%.60s' is out of range", prog, what, word);
    return 0;
}
