/*
** quote.c — Radiance's word quoting for command lines and names
** (spec §3.1).  A word is quoted when it is empty, holds white space, or
** holds a quote character other than at its first or last position.
** The quote used is the one that does not clash with the last such
** inner quote; there is no escaping, so a word holding both kinds inside
** cannot be written faithfully (Radiance has the same limit).
*/
#include "rad/rad.h"

#include <ctype.h>
#include <string.h>

void rad_quote_word(RcBuf *b, const char *w)
{
    size_t n = strlen(w), i;
    int space = 0, quote = 0;
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)w[i];
        if (isspace(c))
            space = 1;
        else if ((c == '"' || c == '\'') && i > 0 && i + 1 < n)
            quote = c == '"' ? '\'' : '"';
    }
    if (n == 0 || space || quote) {
        int q = quote ? quote : '"';
        rc_buf_putc(b, q);
        rc_buf_add(b, w, n);
        rc_buf_putc(b, q);
    } else {
        rc_buf_add(b, w, n);
    }
}
