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

void est_calibration_path(char *buf, size_t n)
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


int est_load_calibration(const char *path, EstMachine *m, RcErr *err)
{
    char buf[512];
    RcBuf b = { 0 };
    int ok;

    memset(m, 0, sizeof *m);
    snprintf(m->source, sizeof m->source, "none");
    if (path == NULL) {
        est_calibration_path(buf, sizeof buf);
        path = buf;
        if (access(path, F_OK) != 0)
            return 0;               /* no calibration yet: not an error */
    }
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    ok = b.s != NULL && rc_json_number(b.s, "alpha", &m->alpha)
         && rc_json_number(b.s, "beta", &m->beta);
    rc_buf_free(&b);
    if (!ok || !(m->alpha >= 0) || !(m->beta >= 0))
        return rc_fail(err, path, 0, "damaged calibration file (needs numbers alpha, beta >= 0)");
    m->have = 1;
    snprintf(m->source, sizeof m->source, "%s", path);
    return 1;
}
