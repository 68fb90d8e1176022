/*
** gensurf.c — Radiance's gensurf, built in: the surface x(s,t), y(s,t),
** z(s,t) cut into m by n quadrilaterals, each written as one polygon when
** flat and as two triangles when not.  -s adds Phong normals (surf.cal),
** -i turns the normals round, -o writes Wavefront OBJ, a "valid(s,t)"
** function drops vertices, and z may be a file of data values.  The
** arithmetic follows the program step for step (its vector helpers, its
** 4x4 Gauss-Jordan) because the output is compared byte for byte; the
** stock binaries are built with -mfma, so where GCC fused a multiply and
** an add there (the first product of a sum), fma() is called here.
*/
#include "rad/gen.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FTINY 1e-6
#define VFMT "%18.12g %18.12g %18.12g\n"

static const char XNAME[] = "X`SYS", YNAME[] = "Y`SYS", ZNAME[] = "Z`SYS";

static void putv(RcBuf *out, const double *p)
{
    rc_buf_printf(out, VFMT, p[0], p[1], p[2]);
}

static void vsub(double *r, const double *a, const double *b)
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

static void vsum(double *r, const double *a, const double *b, double f)
{
    r[0] = fma(f, b[0], a[0]);
    r[1] = fma(f, b[1], a[1]);
    r[2] = fma(f, b[2], a[2]);
}

static void vcross(double *r, const double *a, const double *b)
{
    double t[3];
    t[0] = fma(a[1], b[2], -(a[2] * b[1]));
    t[1] = fma(a[2], b[0], -(a[0] * b[2]));
    t[2] = fma(a[0], b[1], -(a[1] * b[0]));
    memcpy(r, t, sizeof t);
}

static double vdot(const double *a, const double *b)
{
    return rc_fdot(a, b);
}

/* Radiance's invmat4: Gauss-Jordan with partial pivoting.  In the stock
** build every row update is fused except that of the second row of the
** matrix being reduced (GCC vectorised that one as products, then a
** subtraction); checked against its object code on 100,000 matrices. */
static int invert4(double inv[4][4], double m[4][4])
{
    int i, j, k;
    double t;
    memset(inv, 0, 16 * sizeof(double));
    for (i = 0; i < 4; i++)
        inv[i][i] = 1.0;
    for (i = 0; i < 4; i++) {
        t = FTINY;
        j = -1;
        for (k = i; k < 4; k++)
            if (fabs(m[k][i]) > t) {
                t = fabs(m[k][i]);
                j = k;
            }
        if (j == -1)
            return 0;
        if (j != i)
            for (k = 0; k < 4; k++) {
                t = m[i][k]; m[i][k] = m[j][k]; m[j][k] = t;
                t = inv[i][k]; inv[i][k] = inv[j][k]; inv[j][k] = t;
            }
        t = m[i][i];
        for (k = 0; k < 4; k++) {
            m[i][k] /= t;
            inv[i][k] /= t;
        }
        for (j = 0; j < 4; j++)
            if (j != i) {
                t = m[j][i];
                for (k = 0; k < 4; k++) {
                    m[j][k] = j == 1 ? m[j][k] - m[i][k] * t : fma(-m[i][k], t, m[j][k]);
                    inv[j][k] = fma(-inv[i][k], t, inv[j][k]);
                }
            }
    }
    return 1;
}

/* ---- one run ---------------------------------------------------------- */

typedef struct SurfPoint {
    int valid;          /* 0, else 1 (after objrow: the vertex number) */
    int nvalid;         /* OBJ normal number, 0 = none */
    double p[3], n[3], uv[2];
} SurfPoint;

/* Values read from a file (z, or x y z triplets), s varying fastest. */
typedef struct SurfData {
    int border;         /* includes the values at s, t = 0 and 1 */
    int triplets;
    long m, n;          /* values along s and t */
    double *v;
} SurfData;

/* Which coordinate a data function gives. */
typedef struct DataFn {
    const struct Surf *s;
    int axis;
} DataFn;

typedef struct Surf {
    Calc *c;
    RcBuf *out;
    RcErr *err;
    const char *mod, *name;
    int smooth, objout, rev, failed;
    int nverts, nnorms, nout;
    double prevnorm[3];
    SurfData data;
    DataFn fn[3];
} Surf;

static double fval(Surf *s, const char *fn, const double st[2])
{
    double v = 0;
    if (!s->failed && calc_call(s->c, fn, 2, st, &v, s->err) < 0)
        s->failed = 1;
    return v;
}

static void comprow(Surf *s, double sv, SurfPoint *row, int siz)
{
    double st[2];
    int i = 0, end = siz, checkvalid;
    if (s->smooth) {
        i = -1;                         /* one past each end, for normals */
        end = siz + 1;
    } else if (sv < -FTINY || sv > 1.0 + FTINY) {
        return;
    }
    st[0] = sv;
    checkvalid = calc_fun_nargs(s->c, "valid") == 2;
    for (; i <= end && !s->failed; i++) {
        SurfPoint *p = &row[i];
        st[1] = (double)i / siz;
        if (checkvalid && fval(s, "valid", st) <= 0.0) {
            /* the normal is left as it was: Radiance does, and the Phong
            ** matrices of squares next to a hole use it */
            p->valid = 0;
            memset(p->p, 0, sizeof p->p);
            memset(p->uv, 0, sizeof p->uv);
            continue;
        }
        p->valid = 1;
        p->p[0] = fval(s, XNAME, st);
        p->p[1] = fval(s, YNAME, st);
        p->p[2] = fval(s, ZNAME, st);
        p->uv[0] = st[0];
        p->uv[1] = st[1];
    }
}

/* The averaged normal of one point of row r1 from its neighbours. */
static void point_normal(const Surf *s, const SurfPoint *r0, SurfPoint *r1,
                         const SurfPoint *r2)
{
    double v1[3], v2[3];
    if (!r1->valid)
        return;
    if (!r0->valid) {
        if (!r2->valid)
            goto zero;
        vsum(v1, r2->p, r1->p, -1.0);
    } else if (!r2->valid) {
        vsum(v1, r1->p, r0->p, -1.0);
    } else {
        vsum(v1, r2->p, r0->p, -1.0);
    }
    if (!r1[-1].valid) {
        if (!r1[1].valid)
            goto zero;
        vsum(v2, r1[1].p, r1->p, -1.0);
    } else if (!r1[1].valid) {
        vsum(v2, r1->p, r1[-1].p, -1.0);
    } else {
        vsum(v2, r1[1].p, r1[-1].p, -1.0);
    }
    if (s->rev)
        vcross(r1->n, v2, v1);
    else
        vcross(r1->n, v1, v2);
    rc_fnormalize(r1->n);
    return;
zero:
    r1->n[0] = r1->n[1] = r1->n[2] = 0.0;
}

static void compnorms(const Surf *s, SurfPoint *r0, SurfPoint *r1, SurfPoint *r2, int siz)
{
    if (!s->smooth)
        return;
    while (siz-- >= 0) {
        point_normal(s, r0, r1, r2);
        r0++, r1++, r2++;
    }
}

/* The Phong normal interpolation of a square: its axis, or -1. */
static int norminterp(const Surf *s, double res[4][3], const SurfPoint *p[4])
{
    double m[4][4], inv[4][4], v1[3];
    int ax, u, v, i, j;
    if (!s->smooth)
        return -1;
    memcpy(v1, p[0]->n, sizeof v1);
    for (i = 1; i < 4; i++)
        vsum(v1, v1, p[i]->n, 1.0);
    ax = fabs(v1[0]) > fabs(v1[1]) ? 0 : 1;
    ax = fabs(v1[ax]) > fabs(v1[2]) ? ax : 2;
    u = (ax + 1) % 3;
    v = (ax + 2) % 3;
    for (i = 0; i < 4; i++) {
        m[i][0] = p[i]->p[u] * p[i]->p[v];
        m[i][1] = p[i]->p[u];
        m[i][2] = p[i]->p[v];
        m[i][3] = 1.0;
    }
    if (!invert4(inv, m))
        return -1;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 3; i++)
            res[j][i] = fma(inv[j][3], p[3]->n[i], fma(inv[j][2], p[2]->n[i],
                            fma(inv[j][0], p[0]->n[i], inv[j][1] * p[1]->n[i])));
    return ax;
}

static void objvert(Surf *s, const SurfPoint *p)
{
    int pti = p->valid ? p->valid - s->nverts - 1 : 0;
    int ni = p->nvalid ? p->nvalid - s->nnorms - 1 : 0;
    rc_buf_printf(s->out, " %d/%d/%d", pti, pti, ni);
}

static void objrow(Surf *s, SurfPoint *rp, int n)
{
    for (; n-- >= 0; rp++) {
        if (!rp->valid)
            continue;
        rc_buf_puts(s->out, "v ");
        putv(s->out, rp->p);
        rp->valid = ++s->nverts;
        rc_buf_printf(s->out, "\tvt %.9g %.9g\n", rp->uv[0], rp->uv[1]);
        if (!s->smooth || vdot(rp->n, rp->n) <= FTINY * FTINY) {
            rp->nvalid = 0;
        } else if (fabs(rp->n[0] - s->prevnorm[0]) <= FTINY &&
                   fabs(rp->n[1] - s->prevnorm[1]) <= FTINY &&
                   fabs(rp->n[2] - s->prevnorm[2]) <= FTINY) {
            rp->nvalid = s->nnorms;
        } else {
            rc_buf_printf(s->out, "\tvn %.9g %.9g %.9g\n", rp->n[0], rp->n[1], rp->n[2]);
            rp->nvalid = ++s->nnorms;
            memcpy(s->prevnorm, rp->n, sizeof s->prevnorm);
        }
    }
}

static void objface(Surf *s, const SurfPoint *a, const SurfPoint *b,
                    const SurfPoint *c, const SurfPoint *d)
{
    rc_buf_putc(s->out, 'f');
    objvert(s, a);
    objvert(s, b);
    objvert(s, c);
    if (d)
        objvert(s, d);
    rc_buf_putc(s->out, '\n');
}

/* The modifier line, with the Phong texture first when smoothing. */
static void head(Surf *s, int axis, double norm[4][3], const double *last)
{
    rc_buf_printf(s->out, "\n%s ", s->mod);
    if (axis != -1) {
        rc_buf_printf(s->out, "texfunc Phong\n4 surf_dx surf_dy surf_dz surf.cal\n");
        rc_buf_printf(s->out, "0\n13\t%d\n", axis);
        putv(s->out, norm[0]);
        putv(s->out, norm[1]);
        putv(s->out, norm[2]);
        putv(s->out, last);
        rc_buf_puts(s->out, "\nPhong ");
    }
    rc_buf_printf(s->out, "polygon %s.%d\n", s->name, ++s->nout);
}

static void polygon(Surf *s, int axis, double norm[4][3], const double *last,
                    const SurfPoint **v, int nv)
{
    int i;
    head(s, axis, norm, last);
    rc_buf_printf(s->out, "0\n0\n%d\n", 3 * nv);
    for (i = 0; i < nv; i++)
        putv(s->out, v[i]->p);
}

static int face_normal(double *vc, const SurfPoint *o, const SurfPoint *a,
                       const SurfPoint *b)
{
    double v1[3], v2[3];
    if (!(o->valid && a->valid && b->valid))
        return 0;
    vsub(v1, a->p, o->p);
    vsub(v2, b->p, o->p);
    vcross(vc, v1, v2);
    return rc_fnormalize(vc) != 0.0;
}

static void putsquare(Surf *s, const SurfPoint *p0, const SurfPoint *p1,
                      const SurfPoint *p2, const SurfPoint *p3)
{
    double norm[4][3], vc1[3], vc2[3], v[3] = {0, 0, 0};
    const SurfPoint *q[4];
    int ok1, ok2, axis;
    if (s->rev) {
        const SurfPoint *t = p1;
        p1 = p2;
        p2 = t;
    }
    ok1 = face_normal(vc1, p0, p1, p2);
    ok2 = face_normal(vc2, p3, p2, p1);
    if (!(ok1 | ok2))
        return;
    if (s->objout) {
        if (ok1 & ok2 && vdot(vc1, vc2) >= 1.0 - FTINY * FTINY) {
            objface(s, p0, p1, p3, p2);
            return;
        }
        if (ok1)
            objface(s, p0, p1, p2, NULL);
        if (ok2)
            objface(s, p2, p1, p3, NULL);
        return;
    }
    q[0] = p0, q[1] = p1, q[2] = p2, q[3] = p3;
    axis = norminterp(s, norm, q);
    if (ok1 & ok2 && vdot(vc1, vc2) >= 1.0 - FTINY * FTINY) {
        if (axis != -1) {
            vsum(v, norm[3], vc1, -0.5);
            vsum(v, v, vc2, -0.5);
        }
        q[2] = p3, q[3] = p2;
        polygon(s, axis, norm, v, q, 4);
        return;
    }
    if (ok1) {
        if (axis != -1)
            vsum(v, norm[3], vc1, -1.0);
        polygon(s, axis, norm, v, q, 3);
    }
    if (ok2) {
        if (axis != -1)
            vsum(v, norm[3], vc2, -1.0);
        q[0] = p2, q[1] = p1, q[2] = p3;
        polygon(s, axis, norm, v, q, 3);
    }
}

/* ---- data values from a file (gensurf's z argument naming a file) ------ */

/* (int)x as Radiance takes it, for an index then clamped to 0..hi. */
static long cell(double x, long hi)
{
    long i = !(x >= 0) ? 0 : x >= hi ? hi : (long)x;
    return i > hi ? hi : i;
}

/* Bilinear interpolation of the data at (s, t). */
static double l_dataval(Calc *c, void *ud)
{
    const DataFn *f = ud;
    const SurfData *d = &f->s->data;
    double u = calc_arg(c, 1), v = calc_arg(c, 2), d00, d01, d10, d11;
    const double *dp;
    long i, j;
    if (d->border) {
        u *= d->m - 1;
        v *= d->n - 1;
    } else {
        u = fma(u, (double)d->m, -.5);
        v = fma(v, (double)d->n, -.5);
    }
    i = cell(u, d->m - 2);
    j = cell(v, d->n - 2);
    if (d->triplets) {
        dp = d->v + 3 * (j * d->m + i) + f->axis;
        d00 = dp[0]; d01 = dp[3];
        dp += 3 * d->m;
        d10 = dp[0]; d11 = dp[3];
    } else {
        dp = d->v + j * d->m + i;
        d00 = dp[0]; d01 = dp[1];
        dp += d->m;
        d10 = dp[0]; d11 = dp[1];
    }
    return fma(j + 1 - v, fma(i + 1 - u, d00, (u - i) * d01),
               (v - j) * fma(i + 1 - u, d10, (u - i) * d11));
}

/* Read the values: with the border (m+1)(n+1) of them, or without m*n. */
static int load_data(Surf *s, const char *dir, const char *file, const char *in,
                     size_t inlen, long m, long n, int ps, RcErr *err)
{
    RcBuf text = {0}, path = {0};
    SurfData *d = &s->data;
    const char *shown = strcmp(file, "-") ? file : "<stdin>", *p, *end;
    double size = (double)(m + 1) * (n + 1) * ps;
    long k = 0, want;
    int rc = 0;
    if (size > 1e9)
        return rc_fail(err, shown, 0, "too many data points wanted (%.0f)", size);
    want = (long)size;
    if (strcmp(file, "-")) {
        if (dir && *dir && strcmp(dir, ".") && file[0] != '/')
            rc_buf_printf(&path, "%s/%s", dir, file);
        else
            rc_buf_puts(&path, file);
        if (path.oom || rc_buf_read_file(&text, path.s, err) < 0) {
            rc_buf_free(&path);
            return path.oom ? rc_fail(err, NULL, 0, "memory limit reached") : -1;
        }
        in = text.s ? text.s : "";
        inlen = text.len;
    } else if (in == NULL) {
        in = "", inlen = 0;
    }
    if ((d->v = rc_alloc((size_t)want * sizeof(double))) == NULL) {
        rc = rc_fail(err, NULL, 0, "memory limit reached");
        goto out;
    }
    d->border = 1;
    d->triplets = ps == 3;
    d->m = m + 1;
    d->n = n + 1;
    for (p = in, end = in + inlen; ; ) {
        char word[64];
        size_t len;
        while (p < end && strchr(" \t\r\n\f\v", *p) && *p)
            p++;
        if (p >= end || *p == '\0')
            break;
        len = strcspn(p, " \t\r\n\f\v");
        if (len > (size_t)(end - p))
            len = (size_t)(end - p);
        if (k == want) {            /* one value too many */
            k = -1;
            break;
        }
        snprintf(word, sizeof word, "%.*s", (int)(len < 63 ? len : 63), p);
        if (len > 63 || !rc_is_real_word(word)) {
            rc = rc_fail(err, shown, 0, "garbled data value: %s", word);
            goto out;
        }
        d->v[k++] = atof(word);
        p += len;
    }
    if (k >= 0 && want - k == (m + n + 1) * ps) {   /* no border after all */
        d->border = 0;
        d->m = m;
        d->n = n;
        k = want;
    }
    if (d->m < 2 || d->n < 2 || k != want)
        rc = rc_fail(err, shown, 0, "bad number of data points");
out:
    rc_buf_free(&text);
    rc_buf_free(&path);
    return rc;
}

static int usage(RcErr *err, const char *prog)
{
    return rc_fail(err, NULL, 0, "Usage: %s material name x(s,t) y(s,t) z(s,t) m n "
                   "[-s][-o][-e expr][-f file]", prog);
}

/* The three coordinate functions: formulas, or z (or x y z) from a file. */
static int define_xyz(Surf *s, const char *dir, char **argv, const char *in, size_t inlen,
                      long m, long n, RcErr *err)
{
    RcBuf path = {0};
    int isfile = !strcmp(argv[5], "-"), i;
    if (!isfile) {
        if (dir && *dir && strcmp(dir, ".") && argv[5][0] != '/')
            rc_buf_printf(&path, "%s/%s", dir, argv[5]);
        else
            rc_buf_puts(&path, argv[5]);
        isfile = !path.oom && access(path.s, R_OK) == 0;
        rc_buf_free(&path);
    }
    if (!isfile)
        return gen_define(s->c, XNAME, "s,t", "x(s,t)", argv[3], err) < 0 ||
               gen_define(s->c, YNAME, "s,t", "y(s,t)", argv[4], err) < 0 ||
               gen_define(s->c, ZNAME, "s,t", "z(s,t)", argv[5], err) < 0 ? -1 : 0;
    for (i = 0; i < 3; i++) {
        s->fn[i].s = s;
        s->fn[i].axis = i;
    }
    if (calc_set_lib(s->c, ZNAME, 2, 1, l_dataval, &s->fn[2], err) < 0)
        return -1;
    if (!strcmp(argv[5], argv[3]) && !strcmp(argv[5], argv[4]))
        return load_data(s, dir, argv[5], in, inlen, m, n, 3, err) < 0 ||
               calc_set_lib(s->c, XNAME, 2, 1, l_dataval, &s->fn[0], err) < 0 ||
               calc_set_lib(s->c, YNAME, 2, 1, l_dataval, &s->fn[1], err) < 0 ? -1 : 0;
    return load_data(s, dir, argv[5], in, inlen, m, n, 1, err) < 0 ||
           gen_define(s->c, XNAME, "s,t", "x(s,t)", argv[3], err) < 0 ||
           gen_define(s->c, YNAME, "s,t", "y(s,t)", argv[4], err) < 0 ? -1 : 0;
}

static void square_row(Surf *s, SurfPoint *row0, SurfPoint *row1, long n)
{
    long j;
    for (j = 0; j < n; j++) {
        int orient = (int)(j & 1);
        if (!(row0[j].valid && row1[j + 1].valid))
            orient = 1;
        else if (!(row1[j].valid && row0[j + 1].valid))
            orient = 0;
        if (orient)
            putsquare(s, &row0[j], &row1[j], &row0[j + 1], &row1[j + 1]);
        else
            putsquare(s, &row1[j], &row1[j + 1], &row0[j], &row0[j + 1]);
    }
}

static int surface(Surf *s, long m, long n, RcErr *err)
{
    SurfPoint *buf = rc_calloc(3 * (size_t)(n + 3), sizeof(SurfPoint));
    SurfPoint *row0, *row1, *row2, *rp;
    long i;
    if (buf == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    row0 = buf + 1;
    row1 = row0 + (n + 3);
    row2 = row1 + (n + 3);
    calc_optimize(s->c);
    comprow(s, -1.0 / m, row0, (int)n);
    comprow(s, 0.0, row1, (int)n);
    comprow(s, 1.0 / m, row2, (int)n);
    compnorms(s, row0, row1, row2, (int)n);
    if (s->objout) {
        rc_buf_printf(s->out, "\nusemtl %s\n\no %s\n\n", s->mod, s->name);
        objrow(s, row1, (int)n);
    }
    for (i = 0; i < m && !s->failed && !s->out->oom; i++) {
        rp = row0;
        row0 = row1;
        row1 = row2;
        row2 = rp;
        comprow(s, (double)(i + 2) / m, row2, (int)n);
        compnorms(s, row0, row1, row2, (int)n);
        if (s->objout)
            objrow(s, row1, (int)n);
        square_row(s, row0, row1, n);
    }
    rc_free(buf);
    if (s->failed)
        return -1;
    return s->out->oom ? rc_fail(err, NULL, 0, "memory limit reached") : 0;
}

int rad_gensurf_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                     const char *in, size_t inlen, RcBuf *out, RcErr *err)
{
    const char *prog = argc > 0 ? argv[0] : "gensurf";
    long m = 0, n = 0, maxobj = rad_max_objects(opt);
    Surf s;
    int i, rc = -1, k;
    memset(&s, 0, sizeof s);
    if (argc < 8)
        return usage(err, prog);
    if ((s.c = gen_calc_new(err)) == NULL)
        return -1;
    s.out = out;
    s.err = err;
    for (i = 8; i < argc; i++) {
        if ((k = gen_calc_option(s.c, dir, argc, argv, &i, err)) < 0)
            goto done;
        if (k)
            continue;
        if (!strcmp(argv[i], "-s"))
            s.smooth++;
        else if (!strcmp(argv[i], "-o"))
            s.objout++;
        else if (!strcmp(argv[i], "-i"))
            s.rev = 1;
        else {
            usage(err, prog);
            goto done;
        }
    }
    s.mod = argv[1];
    s.name = argv[2];
    if ((k = gen_count(s.c, "m", argv[6], 100000000L, &m, err)) <= 0 ||
        (k = gen_count(s.c, "n", argv[7], 100000000L, &n, err)) <= 0) {
        if (k == 0)
            usage(err, prog);
        goto done;
    }
    if (2.0 * m * n > (double)maxobj) {
        rc_fail(err, NULL, 0, "%ld by %ld would make up to %.0f objects, more than %ld "
                "(--max-objects)", m, n, 2.0 * m * n, maxobj);
        goto done;
    }
    if (define_xyz(&s, dir, argv, in, inlen, m, n, err) < 0)
        goto done;
    gen_header(out, argc, argv);
    rc = surface(&s, m, n, err);
done:
    rc_free(s.data.v);
    calc_free(s.c);
    return rc;
}
