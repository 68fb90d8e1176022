/*
** rtinput.c — what rtrace reads beside the options TrcROpts holds: its
** input format (-fa, -ff, -fd), its output specification (which decides
** whether it only casts rays), -ld, -x/-y (how many rays it reads), and
** the input rays themselves (spec rpict.md §11.1).
*/
#include "trace/trace.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define MAXOUTSPEC 64

void trc_rtopts_default(TrcRTOpts *r)
{
    memset(r, 0, sizeof *r);
    r->inform = 'a';
}

/* rtrace's -o letters that need no value: with only these it casts. */
static int outspec(TrcRTOpts *r, const char *spec, RcErr *err)
{
    if (!*spec)
        return rc_fail(err, NULL, 0, "-o: empty output specification");
    if (strlen(spec) > MAXOUTSPEC)
        return rc_fail(err, NULL, 0, "-o%s: output specification too long", spec);
    r->castonly = 1;
    for (const char *s = spec; *s; s++) {
        if ((*s == 't' || *s == 'T') && s[1])
            r->castonly = 0;            /* tracing the whole tree */
        else if (strchr("rRxXvVlnW", *s))
            r->castonly = 0;
        else if (!strchr("odcLpNswmM~tT", *s))
            return rc_fail(err, NULL, 0, "-o%s: unrecognized output option '%c'", spec, *s);
    }
    return 1;
}

/* -f<in>[<out>]: the input format is the first letter. */
static int format(TrcRTOpts *r, const char *a, RcErr *err)
{
    if (!a[2] || !strchr("afd", a[2]) || (a[3] && (!strchr("afdc", a[3]) || a[4])))
        return rc_fail(err, NULL, 0, "command line error at '%s'", a);
    r->inform = a[2];
    return 1;
}

static int resolution(int argc, char **argv, int *v, RcErr *err)
{
    if (argc < 2 || !rc_is_int_word(argv[1]))
        return rc_fail(err, NULL, 0, "command line error at '%s'", argv[0]);
    *v = atoi(argv[1]);
    return 2;
}

int trc_rtopts_option(TrcRTOpts *r, int argc, char **argv, RcErr *err)
{
    const char *a = argv[0];
    if (argc < 1 || a[0] != '-')
        return 0;
    if (a[1] == 'o')
        return outspec(r, a + 2, err);
    if (a[1] == 'f' && a[2] != '\0')
        return format(r, a, err);
    if (!strcmp(a, "-x"))
        return resolution(argc, argv, &r->xres, err);
    if (!strcmp(a, "-y"))
        return resolution(argc, argv, &r->yres, err);
    if (!strncmp(a, "-ld", 3) && (!a[3] || (strchr("+-01", a[3]) && !a[4]))) {
        r->lim_dist = a[3] ? strchr("+1", a[3]) != NULL : !r->lim_dist;
        return 1;
    }
    if (!strncmp(a, "-h", 2) && (!a[2] || (strchr("+-01", a[2]) && !a[3])))
        return 1;                       /* header: changes no ray */
    return 0;
}

int trc_rtrace_option(TrcROpts *o, TrcRTOpts *rt, int argc, char **argv, RcErr *err)
{
    int k = trc_rtopts_option(rt, argc, argv, err);
    return k != 0 ? k : trc_ropts_option(o, argc, argv, err);
}

int trc_rtopts_finish(const TrcRTOpts *r, const TrcROpts *o, RcErr *err)
{
    if (r->castonly && (o->irrad || o->irrad_point))
        return rc_fail(err, NULL, 0, "-I+ and -i+ options require some value output");
    if (r->xres < 0 || r->yres < 0)
        return rc_fail(err, NULL, 0, "-x %d -y %d: negative resolution", r->xres, r->yres);
    return 0;
}

/* One number of text input; 0 at a clean end of file. */
static int text_number(FILE *fp, double *v, long *line, const char *name, RcErr *err)
{
    int c;
    char buf[128];
    size_t n = 0;
    while ((c = getc(fp)) != EOF && (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ','))
        if (c == '\n')
            ++*line;
    if (c == EOF)
        return 0;
    while (c != EOF && c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != ',') {
        if (n + 1 >= sizeof buf)
            return rc_fail(err, name, *line, "number too long");
        buf[n++] = (char)c;
        c = getc(fp);
    }
    buf[n] = '\0';
    if (c != EOF)
        ungetc(c, fp);
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    if (*end || end == buf)
        return rc_fail(err, name, *line, "'%s' is not a number", buf);
    return 1;
}

static int text_ray(FILE *fp, double v[6], long *line, const char *name, RcErr *err)
{
    for (int i = 0; i < 6; i++) {
        int k = text_number(fp, &v[i], line, name, err);
        if (k < 0)
            return -1;
        if (k == 0) {
            if (i == 0)
                return 0;
            return rc_fail(err, name, *line, "end of input inside a ray (%d of 6 numbers)", i);
        }
    }
    return 1;
}

static int binary_ray(FILE *fp, char fmt, double v[6], long *nray, const char *name, RcErr *err)
{
    size_t sz = fmt == 'f' ? sizeof(float) : sizeof(double), got;
    unsigned char buf[6 * sizeof(double)];
    got = fread(buf, 1, 6 * sz, fp);
    if (got == 0)
        return 0;
    if (got < 6 * sz)
        return rc_fail(err, name, 0, "ray %ld: input ends inside it (%zu of %zu bytes)",
                       *nray + 1, got, 6 * sz);
    for (int i = 0; i < 6; i++) {
        if (fmt == 'f') {
            float f;
            memcpy(&f, buf + i * sz, sz);
            v[i] = f;
        } else {
            memcpy(&v[i], buf + i * sz, sz);
        }
    }
    ++*nray;
    return 1;
}

int trc_rt_read(FILE *fp, char fmt, double org[3], double dir[3], long *line,
                const char *name, RcErr *err)
{
    double v[6];
    int k = fmt == 'a' ? text_ray(fp, v, line, name, err)
                       : binary_ray(fp, fmt, v, line, name, err);
    if (k <= 0)
        return k;
    for (int i = 0; i < 6; i++)
        if (!(v[i] > -1e30 && v[i] < 1e30))
            return rc_fail(err, name, *line, "ray value %g out of range", v[i]);
    memcpy(org, v, 3 * sizeof *org);
    memcpy(dir, v + 3, 3 * sizeof *dir);
    return 1;
}
