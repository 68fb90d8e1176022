/* t_base.c — the base layer: numbers as Radiance reads them, normalize. */
#include "test/tst.h"
#include "rad/rc.h"
#include <math.h>
#include <string.h>

TEST(base_int_words)
{
    CHECK(rc_is_int_word("5"));
    CHECK(rc_is_int_word("-12"));
    CHECK(rc_is_int_word("+0"));
    CHECK(!rc_is_int_word("5.0"));
    CHECK(!rc_is_int_word("0x1"));
    CHECK(!rc_is_int_word("1e2"));
    CHECK(!rc_is_int_word(""));
    CHECK(!rc_is_int_word("-"));
}

TEST(base_real_words)
{
    const char *ok[] = { "5.", ".5", "+0", "-0", "1.e0", "1E0", "1e+5", "12.25e-3" };
    const char *bad[] = { ".", "e5", "1e", "1e+", "0x1", "inf", "nan", "1,5", "" };
    size_t i;
    for (i = 0; i < sizeof ok / sizeof ok[0]; i++)
        if (!rc_is_real_word(ok[i]))
            FAILF("'%s' should be a real", ok[i]);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
        if (rc_is_real_word(bad[i]))
            FAILF("'%s' should not be a real", bad[i]);
}

TEST(base_normalize)
{
    double v[3] = { 3, 0, 4 }, u[3] = { 1, 0, 1e-7 }, z[3] = { 0, 0, 0 };
    CHECK(rc_normalize(v) == 5.0);
    CHECK(v[0] == 3 * (1.0 / 5) && v[2] == 4 * (1.0 / 5));  /* scale by 1/len, not divide */
    /* nearly unit: the first-order shortcut, len = 0.5 + 0.5 q */
    CHECK(rc_normalize(u) == 0.5 + 0.5 * (1.0 + 1e-14));
    CHECK(rc_normalize(z) == 0.0);
}

TEST(base_mem_limit)
{
    size_t old = rc_mem_limit();
    void *p;
    rc_set_mem_limit(rc_mem_used() + 1000);
    p = rc_alloc(1 << 20);
    CHECK(p == NULL);
    rc_set_mem_limit(old);
    p = rc_alloc(100);
    CHECK(p != NULL);
    rc_free(p);
}
