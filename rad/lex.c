/*
** lex.c — words, comments and !lines of scene text (spec §1.1, §1.2).
**
** Line counting: a line ends at '\n', and at a '\r' that is not followed
** by '\n' (so "\r\n" counts once).  Every character is consumed through
** take(), which keeps the count, so the count is right no matter where a
** word, comment or command happens to stop.
*/
#include "rad/lex.h"

#include <string.h>

void lex_init(RadLex *lx, const char *name, const char *text, size_t len)
{
    lx->name = name;
    lx->p = text;
    lx->end = text + len;
    lx->line = 1;
    lx->word_line = 1;
    lx->word_len = 0;
    lx->word_plain = 0;
}

/* isspace() of the C locale (raycost never sets another), without the
** table look-up per character. */
static int is_space(int c)
{
    return c == ' ' || (c >= '\t' && c <= '\r');
}

/* Consume one character and return it (-1 at end). */
static int take(RadLex *lx)
{
    int c;
    if (lx->p >= lx->end)
        return -1;
    c = (unsigned char)*lx->p++;
    if (c == '\n' || (c == '\r' && (lx->p >= lx->end || *lx->p != '\n')))
        lx->line++;
    return c;
}

static int peek(const RadLex *lx)
{
    return lx->p < lx->end ? (unsigned char)*lx->p : -1;
}

int lex_peek_nonspace(RadLex *lx)
{
    int c;
    while ((c = peek(lx)) >= 0 && is_space(c))
        take(lx);
    return c;
}

/* Quotes open and close stretches and are dropped; the other quote
** character is literal inside a quote; there are no escapes.  Unquoted
** white space ends the word and is consumed.  After LEX_WORDMAX stored
** characters the next character read is discarded and the word ends. */
int lex_word(RadLex *lx, char *buf)
{
    int c, quote = 0, n = 0;
    lx->word_len = 0;
    lx->word_plain = 0;
    if (lex_peek_nonspace(lx) < 0) {
        buf[0] = '\0';
        return 0;
    }
    lx->word_line = lx->line;
    /* fast path: plain characters (no quote, no white space, hence no line
    ** end) are copied without take()'s line counting */
    while (lx->p < lx->end && n < LEX_WORDMAX) {
        c = (unsigned char)*lx->p;
        if (c == '"' || c == '\'' || is_space(c))
            break;
        buf[n++] = (char)c;
        lx->p++;
    }
    if (n < LEX_WORDMAX && (lx->p >= lx->end || is_space((unsigned char)*lx->p))) {
        take(lx);               /* the white space that ends it, if any */
        buf[n] = '\0';
        lx->word_len = n;
        lx->word_plain = 1;
        return 1;
    }
    while ((c = take(lx)) >= 0) {
        if (quote) {
            if (c == quote) {
                quote = 0;
                continue;
            }
        } else if (c == '"' || c == '\'') {
            quote = c;
            continue;
        } else if (is_space(c)) {
            break;
        }
        if (n == LEX_WORDMAX)
            break;                  /* the 512th character: discarded */
        buf[n++] = (char)c;
    }
    buf[n] = '\0';
    lx->word_len = n;
    return 1;
}

/* Consume a newline sequence if one is next: "\n", "\r\n" or "\r".
** Returns the number of characters consumed (0 if none). */
static int take_newline(RadLex *lx)
{
    int c = peek(lx);
    if (c == '\n') {
        take(lx);
        return 1;
    }
    if (c == '\r') {
        take(lx);
        if (peek(lx) == '\n') {
            take(lx);
            return 2;
        }
        return 1;
    }
    return 0;
}

void lex_comment(RadLex *lx, RcBuf *copy)
{
    const char *start = lx->p;
    int n = 0, c;
    if (peek(lx) == '#')
        take(lx);
    /* after the '#', at most LEX_LINEMAX characters, the newline included */
    while (n < LEX_LINEMAX && (c = peek(lx)) >= 0) {
        if (c == '\n' || c == '\r') {
            take_newline(lx);
            break;
        }
        take(lx);
        n++;
    }
    if (copy)
        rc_buf_add(copy, start, (size_t)(lx->p - start));
}

void lex_command_line(RadLex *lx, RcBuf *out)
{
    int c;
    out->len = 0;
    rc_buf_add(out, "", 0);
    while (out->len < LEX_LINEMAX && (c = peek(lx)) >= 0) {
        if (c == '\n' || c == '\r') {
            int continued = out->len > 0 && out->s[out->len - 1] == '\\';
            take_newline(lx);
            if (!continued)
                return;             /* the ending newline: consumed, not stored */
            rc_buf_putc(out, '\n');
            continue;
        }
        take(lx);
        rc_buf_putc(out, c);
    }
}
