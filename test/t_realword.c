/*
** t_realword.c — rad_real_word (rad/realword.c) against strtod: the same
** bits for every real word, the same verdict on every word.  The reference
** is the C library's strtod itself, on many generated words (a fixed
** seed): short scene-like numbers, long digit strings, exponents around
** the edges of the exact powers of ten, zeros, signs, junk.
*/
#include "test/tst.h"
#include "rad/rc.h"
#include "rad/realword.h"

#include <fenv.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng = 0x9e3779b97f4a7c15u;

static unsigned rnd(unsigned n)
{
    return tst_xorshift(&rng, n);
}

static void digits(char **p, int n)
{
    for (int i = 0; i < n; i++)
        *(*p)++ = (char)('0' + rnd(10));
}

/* A real word of the grammar, with lengths and exponents where the fast
** path ends (19 digits, 2^53, 10^22) well represented. */
static void make_word(char *w)
{
    char *p = w;
    int nint = (int)rnd(4) == 0 ? (int)rnd(24) : (int)rnd(8);
    int nfrac = (int)rnd(3) == 0 ? (int)rnd(24) : (int)rnd(9);
    const char *sign[] = { "", "", "-", "+" };
    p += sprintf(p, "%s", sign[rnd(4)]);
    if (rnd(5) == 0)
        p += sprintf(p, "%s", rnd(2) ? "0" : "000");
    digits(&p, nint);
    if (nint == 0 || rnd(3) != 0) {
        *p++ = '.';
        digits(&p, nint == 0 && nfrac == 0 ? 1 : nfrac);
    }
    if (rnd(3) == 0) {
        int x = rnd(4) == 0 ? (int)rnd(400) : (int)rnd(30);
        p += sprintf(p, "%c%s%d", rnd(2) ? 'e' : 'E', rnd(2) ? "-" : (rnd(2) ? "+" : ""), x);
    }
    *p = '\0';
}

/* One word: same verdict as rc_is_real_word, and strtod's bits. */
static int same(Tst *t, const char *w)
{
    double a = 0, b;
    int ok = rad_real_word(w, &a);
    if (ok != rc_is_real_word(w)) {
        FAILF("'%s': rad_real_word says %d, rc_is_real_word %d", w, ok, rc_is_real_word(w));
        return 0;
    }
    if (!ok)
        return 1;
    b = strtod(w, NULL);
    if (memcmp(&a, &b, sizeof a) != 0) {
        FAILF("'%s': %.17g, strtod %.17g", w, a, b);
        return 0;
    }
    return 1;
}

TEST(rad_realword_edges)
{
    static const char *words[] = {
        "0", "-0", "+0", "0.0", "-0.0e10", "-0e-400", ".0", "0.", "1", "1.", ".5", "-.5e-3",
        "12", "0.0246914", "-1.48541", "3.45679", "0.1", "0.2", "0.3", "2.675",
        "9007199254740991", "9007199254740992", "9007199254740993", "9007199254740994",
        "-9007199254740993", "900719925474099.3e1", "1e22", "1e23", "1e-22", "1e-23",
        "9.999999999999999e22", "123456789012345678", "1234567890123456789",
        "12345678901234567890", "1.50000000000000000000000", "3.14159265358979323846",
        "0.000000000000000000000000001", "00000000000000000000000001.5",
        "2.2250738585072014e-308", "2.2250738585072011e-308", "4.9e-324", "2.4e-324",
        "1e-400", "1.7976931348623157e308", "1.7976931348623159e308", "1e309", "-1e309",
        "5e-324", "1e00000000000000000000000005", "1e-0000000000000000000000000005",
        "0e99999999999999999999", "1e99999999999999999999", "7e+0", "7E-0",
        /* not real words */
        "", "+", "-", ".", "+.", "e5", ".e5", "1e", "1e+", "1e-", "1.2.3", "1e5.0", "1x",
        "0x10", "inf", "nan", "-inf", "1 ", " 1", "1,5", "++1", "1e++5", "1..", "--0",
    };
    int n = (int)(sizeof words / sizeof *words), bad = 0;
    for (int i = 0; i < n; i++)
        bad += !same(t, words[i]);
    CHECK_EQ_INT(bad, 0);
}

TEST(rad_realword_random)
{
    char w[128];
    int bad = 0, real = 0;
    for (int i = 0; i < 300000 && bad < 10; i++) {
        make_word(w);
        real += rc_is_real_word(w);
        bad += !same(t, w);
    }
    CHECK_EQ_INT(bad, 0);
    CHECK(real > 250000);           /* the generator makes real words */
    /* junk from the characters of numbers: the verdicts agree */
    for (int i = 0; i < 100000 && bad < 10; i++) {
        static const char alpha[] = "0123456789+-.eE";
        int len = 1 + (int)rnd(8);
        for (int k = 0; k < len; k++)
            w[k] = alpha[rnd(sizeof alpha - 1)];
        w[len] = '\0';
        bad += !same(t, w);
    }
    CHECK_EQ_INT(bad, 0);
}

/* The directed rounding modes, where the sign must come before the
** rounding (as in strtod), not after. */
TEST(rad_realword_rounding_modes)
{
    static const int modes[] = { FE_DOWNWARD, FE_UPWARD, FE_TOWARDZERO, FE_TONEAREST };
    char w[128];
    int bad = 0;
    for (int m = 0; m < 4; m++) {
        if (fesetround(modes[m]) != 0) {
            tst_note(t, "rounding mode %d not available", m);
            continue;
        }
        for (int i = 0; i < 30000 && bad < 10; i++) {
            make_word(w);
            bad += !same(t, w);
        }
    }
    fesetround(FE_TONEAREST);
    CHECK_EQ_INT(bad, 0);
}
