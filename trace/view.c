/*
** view.c — Radiance views for `raycost trace`: the -v options, view files,
** the image plane (setview), the resolution rule of rpict with -pa 1
** (normaspect) and pixel -> ray (viewray).  Only the perspective (-vtv)
** and parallel (-vtl) types are supported; the others are refused.
*/
#include "trace/trace.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

void trc_view_default(TrcView *v)
{
    memset(v, 0, sizeof *v);
    v->type = TRC_VT_PER;
    v->vdir[1] = 1.0;
    v->vup[2] = 1.0;
    v->vdist = 1.0;
    v->horiz = 45.0;
    v->vert = 45.0;
}

static int get_real(const char *w, double *x)
{
    char *end;
    if (!w || !*w)
        return -1;
    *x = strtod(w, &end);
    if (*end || !isfinite(*x))
        return -1;
    return 0;
}

/* n reals after the option word. */
static int get_reals(int argc, char **argv, int n, double *x, RcErr *err)
{
    int i;
    if (argc < n + 1)
        return rc_fail(err, NULL, 0, "view: bad option %s: needs %d number%s",
                       argv[0], n, n > 1 ? "s" : "");
    for (i = 0; i < n; i++)
        if (get_real(argv[i + 1], &x[i]) < 0)
            return rc_fail(err, NULL, 0, "view: bad option %s: '%s' is not a number",
                           argv[0], argv[i + 1]);
    return 0;
}

int trc_view_option(TrcView *v, int argc, char **argv, RcErr *err)
{
    const char *o = argv[0];
    double x[3];
    if (o[0] != '-' || o[1] != 'v' || !o[2])
        return 0;
    if (o[2] == 't') {                  /* -vtv, -vtl, or -vt v */
        int c = o[3];
        int used = 1;
        if (!c && argc > 1 && strlen(argv[1]) == 1) {
            c = argv[1][0];
            used = 2;
        } else if (c && o[4]) {
            c = '?';
        }
        if (c == 'v' || c == 'l') {
            v->type = c;
            return used;
        }
        if (c == 'h' || c == 'a' || c == 'c' || c == 's')
            return rc_fail(err, NULL, 0, "view: bad option %s: view type '%c' is not "
                           "supported (only -vtv perspective and -vtl parallel)", o, c);
        return rc_fail(err, NULL, 0, "view: bad option %s: unknown view type", o);
    }
    if (o[3])
        return rc_fail(err, NULL, 0, "view: bad option %s", o);
    switch (o[2]) {
    case 'p': case 'd': case 'u':
        if (get_reals(argc, argv, 3, x, err) < 0)
            return -1;
        memcpy(o[2] == 'p' ? v->vp : o[2] == 'd' ? v->vdir : v->vup, x, sizeof x);
        return 4;
    case 'h': case 'v': case 's': case 'l': case 'o': case 'a':
        if (get_reals(argc, argv, 1, x, err) < 0)
            return -1;
        switch (o[2]) {
        case 'h': v->horiz = x[0]; break;
        case 'v': v->vert = x[0]; break;
        case 's': v->hoff = x[0]; break;
        case 'l': v->voff = x[0]; break;
        case 'o': v->vfore = x[0]; break;
        default:  v->vaft = x[0]; break;
        }
        return 2;
    case 'f':
        if (argc < 2)
            return rc_fail(err, NULL, 0, "view: bad option -vf: needs a file name");
        if (trc_view_file(v, argv[1], err) < 0)
            return -1;
        return 2;
    }
    return rc_fail(err, NULL, 0, "view: bad option %s", o);
}

/* Split a line into words (in place). */
static int split_words(char *s, char **w, int maxw)
{
    int n = 0;
    while (*s) {
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
            *s++ = '\0';
        if (!*s)
            break;
        if (n == maxw)
            return -1;
        w[n++] = s;
        while (*s && *s != ' ' && *s != '\t' && *s != '\r' && *s != '\n')
            s++;
    }
    return n;
}

/* Is the first word a program that takes view options? */
static int is_view_program(const char *w)
{
    const char *b = strrchr(w, '/');
    b = b ? b + 1 : w;
    return !strcmp(b, "rview") || !strcmp(b, "rpict") || !strcmp(b, "rvu") ||
           !strcmp(b, "rtrace") || !strcmp(b, "vwrays") || !strcmp(b, "raycost");
}

/* Apply the view options among words w[0..n-1]; others are skipped, as
** Radiance's sscanview skips what it does not know. */
static int scan_view_words(TrcView *v, int n, char **w, const char *path, int line,
                           RcErr *err)
{
    int i = 0, k;
    while (i < n) {
        if (!strcmp(w[i], "-vf")) {        /* no nesting: the view follows */
            i += 2;
            continue;
        }
        k = trc_view_option(v, n - i, w + i, err);
        if (k < 0) {
            err->line = line;
            snprintf(err->file, sizeof err->file, "%s", path);
            return -1;
        }
        i += k ? k : 1;
    }
    return 0;
}

#define VF_MAXLINE 8192
#define VF_MAXWORDS 256

/* One line into buf (NUL-terminated, newline dropped); 0 at the end,
** -1 if longer than the buffer or not text. */
static int get_line(FILE *fp, char *buf, size_t n)
{
    size_t k = 0;
    int c;
    while ((c = getc(fp)) != EOF && c != '\n') {
        if (c == '\0' || k + 1 >= n)
            return -1;
        buf[k++] = (char)c;
    }
    buf[k] = '\0';
    return c == EOF && k == 0 ? 0 : 1;
}

int trc_view_file(TrcView *v, const char *path, RcErr *err)
{
    char *buf, *line, *w[VF_MAXWORDS];
    int lineno = 0, found = 0, n, k, rc = -1, picture = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return rc_fail(err, path, 0, "view: cannot open view file: %s", strerror(errno));
    if (!(buf = rc_alloc(VF_MAXLINE + 2))) {
        fclose(fp);
        return rc_fail(err, path, 0, "memory limit reached");
    }
    while ((k = get_line(fp, buf, VF_MAXLINE + 2)) > 0) {
        if (++lineno == 1)
            picture = !strncmp(buf, "#?", 2);
        /* a picture (or octree): only its information header is text */
        if (picture && !*buf)
            break;
        line = buf;
        if (!strncmp(line, "VIEW=", 5)) {
            line += 5;
            n = split_words(line, w, VF_MAXWORDS);
        } else {
            n = split_words(line, w, VF_MAXWORDS);
            if (n <= 0 || !is_view_program(w[0]))
                continue;
        }
        if (n < 0) {
            rc_fail(err, path, lineno, "view: too many words in view line");
            goto done;
        }
        if (scan_view_words(v, n, w, path, lineno, err) < 0)
            goto done;
        found = 1;
    }
    if (k < 0 && !found) {
        rc_fail(err, path, lineno + 1, "view: line too long or not text in view file");
        goto done;
    }
    if (!found) {
        rc_fail(err, path, 0, "view: no view in file (need a VIEW= line or an "
                "rpict/rview command line)");
        goto done;
    }
    rc = 0;
done:
    rc_free(buf);
    fclose(fp);
    return rc;
}

static void cross(double a[3], const double b[3], const double c[3])
{
    a[0] = b[1]*c[2] - b[2]*c[1];
    a[1] = b[2]*c[0] - b[0]*c[2];
    a[2] = b[0]*c[1] - b[1]*c[0];
}

int trc_view_setup(TrcView *v, RcErr *err)
{
    double hl, vl;
    int i;
    if (v->type != TRC_VT_PER && v->type != TRC_VT_PAR)
        return rc_fail(err, NULL, 0, "view: unsupported view type");
    if ((v->vdist = rc_normalize(v->vdir)) == 0.0)
        return rc_fail(err, NULL, 0, "view: zero view direction (-vd)");
    if (v->horiz <= RC_FTINY || v->vert <= RC_FTINY)
        return rc_fail(err, NULL, 0, "view: view size (-vh, -vv) must be positive");
    if (v->type == TRC_VT_PER && (v->horiz >= 180.0 - RC_FTINY || v->vert >= 180.0 - RC_FTINY))
        return rc_fail(err, NULL, 0, "view: perspective view angle (-vh, -vv) must be "
                       "below 180 degrees");
    if (v->vaft > RC_FTINY && v->vaft <= v->vfore)
        return rc_fail(err, NULL, 0, "view: aft clipping plane (-va) before fore (-vo)");
    cross(v->hvec, v->vdir, v->vup);
    if (rc_normalize(v->hvec) == 0.0)
        return rc_fail(err, NULL, 0, "view: view up (-vu) parallel to view direction (-vd)");
    cross(v->vvec, v->hvec, v->vdir);
    rc_normalize(v->vvec);
    if (v->type == TRC_VT_PER) {
        hl = 2.0 * tan(v->horiz * (DEG / 2.0));
        vl = 2.0 * tan(v->vert * (DEG / 2.0));
    } else {
        hl = v->horiz;
        vl = v->vert;
    }
    for (i = 0; i < 3; i++) {
        v->hvec[i] *= hl;
        v->vvec[i] *= vl;
    }
    v->hn2 = hl * hl;
    v->vn2 = vl * vl;
    return 0;
}

double trc_view_aspect(const TrcView *v)
{
    return sqrt(v->vn2 / v->hn2);
}

void trc_view_resolution(const TrcView *v, int *xres, int *yres)
{
    double va = trc_view_aspect(v);
    if (va * *xres > *yres)
        *xres = (int)(*yres / va + 0.5);
    else
        *yres = (int)(*xres * va + 0.5);
    if (*xres < 1)
        *xres = 1;
    if (*yres < 1)
        *yres = 1;
}

int trc_view_ray(const TrcView *v, double x, double y, double org[3], double dir[3])
{
    int i;
    x += v->hoff - 0.5;
    y += v->voff - 0.5;
    if (v->type == TRC_VT_PAR) {
        for (i = 0; i < 3; i++) {
            dir[i] = v->vdir[i];
            org[i] = v->vp[i] + x*v->hvec[i] + y*v->vvec[i];
            if (v->vfore > RC_FTINY)
                org[i] += v->vfore * dir[i];
        }
        return 1;
    }
    for (i = 0; i < 3; i++) {
        dir[i] = v->vdir[i] + x*v->hvec[i] + y*v->vvec[i];
        org[i] = v->vp[i];
        if (v->vfore > RC_FTINY)
            org[i] += v->vfore * dir[i];
    }
    return rc_normalize(dir) > 0.0;
}

int trc_view_pixel_ray(const TrcView *v, int xres, int yres, int px, int py,
                       double org[3], double dir[3])
{
    int row = yres - 1 - py;            /* Radiance's y counts from the bottom */
    return trc_view_ray(v, (px + 0.5) / xres, (row + 0.5) / yres, org, dir);
}

void trc_view_print(const TrcView *v, RcBuf *b)
{
    rc_buf_printf(b, " -vt%c -vp %.6g %.6g %.6g -vd %.6g %.6g %.6g -vu %.6g %.6g %.6g"
                  " -vh %.6g -vv %.6g -vo %.6g -va %.6g -vs %.6g -vl %.6g",
                  v->type, v->vp[0], v->vp[1], v->vp[2],
                  v->vdir[0] * v->vdist, v->vdir[1] * v->vdist, v->vdir[2] * v->vdist,
                  v->vup[0], v->vup[1], v->vup[2], v->horiz, v->vert,
                  v->vfore, v->vaft, v->hoff, v->voff);
}

int trc_view_locate(const TrcView *v, const double p[3], double *x, double *y)
{
    double d[3], s;
    int i;
    for (i = 0; i < 3; i++)
        d[i] = p[i] - v->vp[i];
    s = rc_dot(d, v->vdir);
    if (v->type == TRC_VT_PAR) {
        *x = rc_dot(d, v->hvec) / v->hn2 + 0.5 - v->hoff;
        *y = rc_dot(d, v->vvec) / v->vn2 + 0.5 - v->voff;
        return 1;
    }
    if (s <= RC_FTINY)
        return 0;                       /* behind the viewer */
    *x = rc_dot(d, v->hvec) / (s * v->hn2) + 0.5 - v->hoff;
    *y = rc_dot(d, v->vvec) / (s * v->vn2) + 0.5 - v->voff;
    return 1;
}
