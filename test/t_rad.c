/* t_rad.c — the scene reader: tokenizer, numbers, records, modifier
** resolution, aliases, fixture scenes against the frozen octrees, and
** bad input through `raycost check`. */
#include "test/tst.h"
#include "rad/rad.h"
#include "rad/lex.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- tokenizer --------------------------------------------------------- */

/* Split text into words joined by '|'. */
static void words_of(const char *text, char *out, size_t n)
{
    RadLex lx;
    char w[LEX_WORDMAX + 1];
    size_t len = 0;
    int k = 0;
    out[0] = '\0';
    lex_init(&lx, "t", text, strlen(text));
    while (lex_word(&lx, w))
        len += (size_t)snprintf(out + len, n - len, "%s%s", k++ ? "|" : "", w);
}

TEST(rad_lex_quotes)
{
    char out[1024];
    words_of("a\"b c\"d", out, sizeof out);
    CHECK(strcmp(out, "ab cd") == 0);
    words_of("'my mat' s'p q'r \"it's\" 'say \"x\"'", out, sizeof out);
    CHECK(strcmp(out, "my mat|sp qr|it's|say \"x\"") == 0);
    words_of("\"\" x '' y", out, sizeof out);
    CHECK(strcmp(out, "|x||y") == 0);
    words_of("back\\slash  \t\n tab", out, sizeof out);
    CHECK(strcmp(out, "back\\slash|tab") == 0);
    words_of("   \n ", out, sizeof out);
    CHECK(strcmp(out, "") == 0);
}

TEST(rad_lex_word_limit)
{
    /* 511 x, then Y0: the Y is the 512th character, lost; 0 is a word */
    char text[600], w[LEX_WORDMAX + 1];
    RadLex lx;
    memset(text, 'x', 511);
    strcpy(text + 511, "Y0 z");
    lex_init(&lx, "t", text, strlen(text));
    CHECK(lex_word(&lx, w) == 1);
    CHECK_EQ_INT(strlen(w), 511);
    CHECK(lex_word(&lx, w) == 1 && strcmp(w, "0") == 0);
    CHECK(lex_word(&lx, w) == 1 && strcmp(w, "z") == 0);
    CHECK(lex_word(&lx, w) == 0);
}

TEST(rad_lex_lines)
{
    const char *text = "a\r\nb\rc\n#comment\r\n!cmd x \\\r\n y\nlast";
    RadLex lx;
    RcBuf b = {0};
    char w[LEX_WORDMAX + 1];
    lex_init(&lx, "t", text, strlen(text));
    CHECK(lex_word(&lx, w) && lx.word_line == 1);
    CHECK(lex_word(&lx, w) && strcmp(w, "b") == 0 && lx.word_line == 2);
    CHECK(lex_word(&lx, w) && strcmp(w, "c") == 0 && lx.word_line == 3);
    CHECK(lex_peek_nonspace(&lx) == '#' && lx.line == 4);
    lex_comment(&lx, &b);
    CHECK(b.s && strcmp(b.s, "#comment\r\n") == 0);
    CHECK(lex_peek_nonspace(&lx) == '!' && lx.line == 5);
    lex_command_line(&lx, &b);
    CHECK(b.s && strcmp(b.s, "!cmd x \\\n y") == 0);
    CHECK(lex_word(&lx, w) && strcmp(w, "last") == 0 && lx.word_line == 7);
    rc_buf_free(&b);
}

TEST(rad_lex_long_comment)
{
    /* a comment takes at most 2047 characters after '#'; the rest is text */
    size_t n = 1 + 2047 + 4;
    char *text = malloc(n + 1);
    RadLex lx;
    char w[LEX_WORDMAX + 1];
    text[0] = '#';
    memset(text + 1, 'c', 2047);
    memcpy(text + 2048, "word", 5);
    lex_init(&lx, "t", text, n);
    CHECK(lex_peek_nonspace(&lx) == '#');
    lex_comment(&lx, NULL);
    CHECK(lex_word(&lx, w) && strcmp(w, "word") == 0);
    free(text);
}
