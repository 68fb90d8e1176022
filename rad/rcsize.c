/*
** rcsize.c — byte counts as people write them: "500000", "64k", "500M",
** "2G" (powers of 1024, either case, an optional trailing B).  Used for
** the memory ceiling (-M, --max-memory, RAYCOST_MAXMEM).
*/
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include "rad/rc.h"

int rc_parse_size(const char *s, size_t *out)
{
    char *e;
    double v, mul = 1.0;
    if (s == NULL || !isdigit((unsigned char)*s))
        return -1;                  /* no sign, no leading blanks, no "inf" */
    errno = 0;
    v = strtod(s, &e);
    if (e == s || errno == ERANGE || !isfinite(v))
        return -1;
    switch (*e) {
    case 'k': case 'K': mul = 1024.0; e++; break;
    case 'm': case 'M': mul = 1024.0 * 1024; e++; break;
    case 'g': case 'G': mul = 1024.0 * 1024 * 1024; e++; break;
    case 't': case 'T': mul = 1024.0 * 1024 * 1024 * 1024; e++; break;
    default: break;
    }
    if (*e == 'b' || *e == 'B')
        e++;
    v *= mul;
    if (*e || v >= 1.8e19)          /* beyond size_t */
        return -1;
    *out = (size_t)v;
    return 0;
}
