/*
** t_rpdraw.c — rpict's small-source touch-up (spec rpict.md §3.7) against
** the counting rpict: the fixture balls has three sphere lamps about one
** pixel wide at 32x32.  At -ps 1 the pixel loop does not depend on what
** the pixels show, so -dv+ minus -dv- is exactly the touch-up's shadow
** rays: 12 at 32x32 and none at 64x64 (measured, spec §3.7).
*/
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Shadow rays of `raycost trace` on balls with the given options; -1 on failure. */
static long balls_shadow(Tst *t, const char *oct, const char *opts)
{
    char cmd[2048], *out = NULL;
    long n = -1;
    snprintf(cmd, sizeof cmd, "'%s' trace -vp 20 -16 10 -vd -1 0.8 -0.5 -vu 0 0 1 -vh 50 "
             "-vv 40 %s '%s' --json -q", tst_raycost(), opts, oct);
    if (tst_run(cmd, &out, NULL, NULL) != 0 || !out) {
        FAILF("'%s' failed", cmd);
    } else {
        const char *k = strstr(out, "\"shadow\": {\"rays\":");
        if (!k || sscanf(k + strlen("\"shadow\": {\"rays\":"), "%ld", &n) != 1)
            FAILF("no shadow count in the JSON of '%s'", opts);
    }
    free(out);
    return n;
}

TEST(rpdraw_balls_counts)
{
    static const struct { const char *res; long extra; } cases[] = {
        { "-x 32 -y 32", 12 }, { "-x 64 -y 64", 0 },
    };
    const char *oct = tst_fixture("octrees/balls.oct");
    char opts[256];
    if (!oct) {
        tst_skip(t, "octrees/balls.oct not found");
        return;
    }
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        snprintf(opts, sizeof opts, "%s -ps 1 -dv+", cases[i].res);
        long on = balls_shadow(t, oct, opts);
        snprintf(opts, sizeof opts, "%s -ps 1 -dv-", cases[i].res);
        long off = balls_shadow(t, oct, opts);
        if (on >= 0 && off >= 0 && on - off != cases[i].extra)
            FAILF("%s: the touch-up traced %ld shadow rays, rpict %ld", cases[i].res,
                  on - off, cases[i].extra);
    }
}
