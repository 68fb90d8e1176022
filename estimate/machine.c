/*
** machine.c — α and β of eq 8 from the calibration file.
**
** calibrate/ writes the file (a flat JSON object); estimate/ sits below
** calibrate/ in the dependency order, so it reads the two numbers it
** needs itself rather than calling calibrate/.  The default path is the
** one calibrate/ uses.
*/
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "estimate/estimate.h"

static void default_path(char *buf, size_t n)
{
    const char *e = getenv("RAYCOST_CALIB"), *home;
    if (e && *e)
        snprintf(buf, n, "%s", e);
    else if ((e = getenv("XDG_CONFIG_HOME")) && *e)
        snprintf(buf, n, "%s/raycost/calib.json", e);
    else if ((home = getenv("HOME")) && *home)
        snprintf(buf, n, "%s/.config/raycost/calib.json", home);
    else
        snprintf(buf, n, ".raycost-calib.json");
}

/* "key": number anywhere in the text; 1 if found. */
static int json_number(const char *text, const char *key, double *v)
{
    char pat[64];
    const char *p;
    char *end;
    snprintf(pat, sizeof pat, "\"%s\"", key);
    if ((p = strstr(text, pat)) == NULL)
        return 0;
    p += strlen(pat);
    while (isspace((unsigned char)*p))
        p++;
    if (*p++ != ':')
        return 0;
    *v = strtod(p, &end);
    return end != p;
}

int est_load_calibration(const char *path, EstMachine *m, RcErr *err)
{
    char buf[512];
    RcBuf b = { 0 };
    int ok;

    memset(m, 0, sizeof *m);
    snprintf(m->source, sizeof m->source, "none");
    if (path == NULL) {
        default_path(buf, sizeof buf);
        path = buf;
        if (access(path, F_OK) != 0)
            return 0;               /* no calibration yet: not an error */
    }
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    ok = b.s != NULL && json_number(b.s, "alpha", &m->alpha)
         && json_number(b.s, "beta", &m->beta);
    rc_buf_free(&b);
    if (!ok || !(m->alpha >= 0) || !(m->beta >= 0))
        return rc_fail(err, path, 0, "damaged calibration file (needs numbers alpha, beta >= 0)");
    m->have = 1;
    snprintf(m->source, sizeof m->source, "%s", path);
    return 1;
}
