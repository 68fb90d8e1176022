/* fzutil.h — small helpers shared by the libFuzzer targets (header-only:
** each target is one .c linked with the module objects). */
#ifndef FZUTIL_H
#define FZUTIL_H

#include <stdint.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Scratch directory: memory-backed if there is one (a disk file per run
** would make the file-reading targets I/O bound). */
static inline const char *fz_dir(void)
{
    return access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
}

/* Write the input to a per-process scratch file named after `tag`;
** returns its path (static), or NULL. */
static char fz_path[128];
static inline void fz_cleanup(void) { unlink(fz_path); }
static inline const char *fz_tmpfile(const char *tag, const uint8_t *data, size_t size)
{
    char *path = fz_path;
    FILE *fp;
    if (!path[0]) {
        snprintf(path, sizeof fz_path, "%s/fz_%s.%d", fz_dir(), tag, (int)getpid());
        atexit(fz_cleanup);
    }
    if ((fp = fopen(path, "wb")) == NULL)
        return NULL;
    if (size && fwrite(data, 1, size, fp) != size) {
        fclose(fp);
        return NULL;
    }
    return fclose(fp) == 0 ? path : NULL;
}

/* Silence stdout/stderr FILE streams around a CLI call (the sanitizers
** write their reports to fd 2 directly, so those still show). */
typedef struct FzQuiet { FILE *out, *err; } FzQuiet;
static inline void fz_quiet_begin(FzQuiet *q)
{
    static FILE *null;
    if (!null)
        null = fopen("/dev/null", "w");
    q->out = stdout;
    q->err = stderr;
    if (null) {
        stdout = null;
        stderr = null;
    }
}
static inline void fz_quiet_end(FzQuiet *q)
{
    fflush(stdout);
    stdout = q->out;
    stderr = q->err;
}

#ifdef TRACE_H
/* Trace 14 rays at a cube from outside (6 nearly axial, 8 diagonal). */
static inline void fz_trace_cube(const TrcScene *ts, const double org[3], double size)
{
    double c[3], o[3], d[3];
    for (int k = 0; k < 3; k++)
        c[k] = org[k] + 0.5 * size;
    for (int r = 0; r < 14; r++) {
        TrcRay ray;
        TrcCount cnt = { 0 };
        for (int k = 0; k < 3; k++) {
            d[k] = r < 6 ? (r / 2 == k ? (r & 1 ? -1.0 : 1.0) : 0.01 * (k + 1))
                         : (((r - 6) >> k) & 1 ? -1.0 : 1.0);
            o[k] = c[k] - d[k] * size;
        }
        trc_ray_init(&ray, o, d);
        (void)trc_trace(ts, &ray, &cnt);
    }
}
#endif

#endif
