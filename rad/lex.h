/*
** lex.h — words, comments and !lines of scene text (spec §1.1, §1.2).
** Private to rad/ (used by read.c and xform.c).
*/
#ifndef RAD_LEX_H
#define RAD_LEX_H

#include "rad/rc.h"

#define LEX_WORDMAX 511         /* longest word; a 512th character ends it */
#define LEX_LINEMAX 2047        /* longest comment or !command line */

typedef struct RadLex {
    const char *name;           /* for messages */
    const char *p, *end;        /* the text being read */
    int line;                   /* current line (1-based) */
    int word_line;              /* line where the last word started */
    int word_len;               /* characters lex_word stored */
    int word_plain;             /* 1: the last word had no quote and was not
                                ** cut by the length limit (the usual case) */
} RadLex;

void lex_init(RadLex *lx, const char *name, const char *text, size_t len);
/* Skip white space; return the next character without consuming it, or -1 at end. */
int  lex_peek_nonspace(RadLex *lx);
/* Read a word (quotes per §1.2) into buf (LEX_WORDMAX+1 bytes).
** Returns 1, or 0 at end of input with nothing collected. */
int  lex_word(RadLex *lx, char *buf);
/* At '#': consume the comment (up to LEX_LINEMAX chars and its newline);
** if copy != NULL append the comment text including '#' and the newline. */
void lex_comment(RadLex *lx, RcBuf *copy);
/* At '!': read the command line with backslash-newline continuation
** (kept in the text), without the final newline, into out (cleared first).
** Includes the leading '!'. */
void lex_command_line(RadLex *lx, RcBuf *out);

#endif
