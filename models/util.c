/*
** util.c — the emitter shared by all models: material and surface
** records, boxes, a vertical-axis frame, a portable random generator.
**
** Every number is printed with %.8g and the geometry checks are made on
** the values as printed, so what we validate is what Radiance will read.
** Checks are stricter than Radiance's own (FTINY = 1e-6): a polygon must
** have area and be planar to 1e-7, radii must be positive.
*/
#include "models/mdlint.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MIN_AREA   1e-10        /* m^2: smaller polygons are bugs */
#define MIN_RADIUS 1e-5
#define MAX_NONPLANAR 1e-7

/* ---- random numbers ---------------------------------------------------- */

void mdl_seed(MdlOut *o, unsigned seed)
{
    o->rng = 0x9E3779B97F4A7C15ull * ((uint64_t)seed + 1);
}

double mdl_rand(MdlOut *o)
{
    uint64_t z = (o->rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

double mdl_range(MdlOut *o, double lo, double hi)
{
    return lo + (hi - lo) * mdl_rand(o);
}

long mdl_count(double x, long min)
{
    long n = lround(x);
    return n < min ? min : n;
}

/* ---- low-level output -------------------------------------------------- */

static void fail(MdlOut *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void fail(MdlOut *o, const char *fmt, ...)
{
    va_list ap;
    if (o->bad)
        return;
    o->bad = 1;
    va_start(ap, fmt);
    vsnprintf(o->why, sizeof o->why, fmt, ap);
    va_end(ap);
}

/* The value Radiance will read back for x. */
static double printed(double x)
{
    char s[40];
    snprintf(s, sizeof s, "%.8g", x);
    return strtod(s, NULL);
}

static void put_reals(MdlOut *o, int n, const double *v)
{
    int i;
    if (o->dry)
        return;
    rc_buf_printf(&o->b, "0\n0\n%d", n);
    for (i = 0; i < n; i++)
        rc_buf_printf(&o->b, " %.8g", v[i] == 0 ? 0.0 : v[i]);   /* no "-0" */
    rc_buf_putc(&o->b, '\n');
}

static void head(MdlOut *o, const char *mat, const char *type, const char *id, int surface)
{
    o->nobj++;
    if (surface)
        o->nsurf++;
    if (o->dry)
        return;
    if (surface)
        rc_buf_printf(&o->b, "\n%s %s %s.%ld\n", mat, type, id, o->nobj - 1);
    else
        rc_buf_printf(&o->b, "\n%s %s %s\n", mat, type, id);
}

void mdl_comment(MdlOut *o, const char *fmt, ...)
{
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    rc_buf_printf(&o->b, "\n# %s\n", line);
}

/* ---- materials --------------------------------------------------------- */

static void material(MdlOut *o, const char *type, const char *name, int n, const double *v)
{
    head(o, "void", type, name, 0);
    put_reals(o, n, v);
}

void mdl_plastic(MdlOut *o, const char *name, double r, double g, double b,
                 double spec, double rough)
{
    double v[5] = { r, g, b, spec, rough };
    material(o, "plastic", name, 5, v);
}

void mdl_metal(MdlOut *o, const char *name, double r, double g, double b,
               double spec, double rough)
{
    double v[5] = { r, g, b, spec, rough };
    material(o, "metal", name, 5, v);
}

void mdl_trans(MdlOut *o, const char *name, double r, double g, double b,
               double spec, double rough, double trans, double tspec)
{
    double v[7] = { r, g, b, spec, rough, trans, tspec };
    material(o, "trans", name, 7, v);
}

void mdl_glass(MdlOut *o, const char *name, double r, double g, double b)
{
    double v[3] = { r, g, b };
    material(o, "glass", name, 3, v);
}

void mdl_mirror(MdlOut *o, const char *name, double r, double g, double b)
{
    double v[3] = { r, g, b };
    material(o, "mirror", name, 3, v);
}

void mdl_light(MdlOut *o, const char *name, double r, double g, double b)
{
    double v[3] = { r, g, b };
    material(o, "light", name, 3, v);
}

/* ---- surfaces ---------------------------------------------------------- */

static void sub3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[0] - b[0]; out[1] = a[1] - b[1]; out[2] = a[2] - b[2];
}

/* Sum of fan cross products: twice the area times the unit normal. */
static void poly_normal(int n, const double (*v)[3], double nrm[3])
{
    int i;
    nrm[0] = nrm[1] = nrm[2] = 0;
    for (i = 2; i < n; i++) {
        double a[3], b[3];
        sub3(v[i - 1], v[0], a);
        sub3(v[i], v[0], b);
        nrm[0] += a[1] * b[2] - a[2] * b[1];
        nrm[1] += a[2] * b[0] - a[0] * b[2];
        nrm[2] += a[0] * b[1] - a[1] * b[0];
    }
}

#define MAXV 16

static void polygon(MdlOut *o, const char *mat, const char *id, int n,
                    const double (*v)[3], const double *out)
{
    double p[MAXV][3], nrm[3], len, off = 0, flat[3 * MAXV];
    int i, j;
    if (o->dry) {
        head(o, mat, "polygon", id, 1);
        return;
    }
    if (n < 3 || n > MAXV) {
        fail(o, "polygon %s with %d vertices", id, n);
        return;
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < 3; j++)
            p[i][j] = printed(v[i][j]);
    poly_normal(n, (const double (*)[3])p, nrm);
    len = sqrt(rc_dot(nrm, nrm));
    if (!(len * 0.5 > MIN_AREA)) {
        fail(o, "degenerate polygon %s (area %g)", id, len * 0.5);
        return;
    }
    for (j = 0; j < 3; j++)
        nrm[j] /= len;
    for (i = 0; i < n; i++)
        off += rc_dot(nrm, p[i]);
    off /= n;
    for (i = 0; i < n; i++)
        if (fabs(rc_dot(nrm, p[i]) - off) > MAX_NONPLANAR) {
            fail(o, "non-planar polygon %s", id);
            return;
        }
    for (i = 0; i < n; i++) {
        int k = (out && rc_dot(nrm, out) < 0) ? n - 1 - i : i;
        for (j = 0; j < 3; j++)
            flat[3 * i + j] = p[k][j];
    }
    head(o, mat, "polygon", id, 1);
    rc_buf_printf(&o->b, "0\n0\n%d\n", 3 * n);
    for (i = 0; i < n; i++)
        rc_buf_printf(&o->b, "\t%.8g %.8g %.8g\n", flat[3 * i] + 0.0,
                      flat[3 * i + 1] + 0.0, flat[3 * i + 2] + 0.0);
}

void mdl_polygon(MdlOut *o, const char *mat, const char *id, int n, const double (*v)[3])
{
    polygon(o, mat, id, n, v, NULL);
}

void mdl_polygon_out(MdlOut *o, const char *mat, const char *id, int n,
                     const double (*v)[3], const double out[3])
{
    polygon(o, mat, id, n, v, out);
}

void mdl_sphere(MdlOut *o, const char *mat, const char *id, const double c[3], double r)
{
    double v[4] = { c[0], c[1], c[2], r };
    if (!(printed(r) > MIN_RADIUS)) {
        fail(o, "sphere %s with radius %g", id, r);
        return;
    }
    head(o, mat, "sphere", id, 1);
    put_reals(o, 4, v);
}

static int axis_ok(MdlOut *o, const char *id, const double p0[3], const double p1[3])
{
    double d[3];
    int j;
    for (j = 0; j < 3; j++)
        d[j] = printed(p1[j]) - printed(p0[j]);
    if (!(sqrt(rc_dot(d, d)) > 1e-5)) {
        fail(o, "%s has no length", id);
        return 0;
    }
    return 1;
}

void mdl_cylinder(MdlOut *o, const char *mat, const char *id,
                  const double p0[3], const double p1[3], double r)
{
    double v[7] = { p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], r };
    if (!(printed(r) > MIN_RADIUS)) {
        fail(o, "cylinder %s with radius %g", id, r);
        return;
    }
    if (!axis_ok(o, id, p0, p1))
        return;
    head(o, mat, "cylinder", id, 1);
    put_reals(o, 7, v);
}

void mdl_cone(MdlOut *o, const char *mat, const char *id,
              const double p0[3], const double p1[3], double r0, double r1)
{
    double v[8] = { p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], r0, r1 };
    if (!(r0 >= 0 && r1 >= 0 && fabs(printed(r0) - printed(r1)) > MIN_RADIUS)) {
        fail(o, "cone %s with radii %g %g", id, r0, r1);
        return;
    }
    if (!axis_ok(o, id, p0, p1))
        return;
    head(o, mat, "cone", id, 1);
    put_reals(o, 8, v);
}

void mdl_ring(MdlOut *o, const char *mat, const char *id, const double c[3],
              const double n[3], double r0, double r1)
{
    double v[8] = { c[0], c[1], c[2], n[0], n[1], n[2], r0, r1 };
    double z[3] = { 0, 0, 0 };
    if (!(r0 >= 0 && printed(r1) - printed(r0) > MIN_RADIUS)) {
        fail(o, "ring %s with radii %g %g", id, r0, r1);
        return;
    }
    if (!axis_ok(o, id, z, n))
        return;
    head(o, mat, "ring", id, 1);
    put_reals(o, 8, v);
}

/* ---- boxes ------------------------------------------------------------- */

/* Corner k of a box: bit 0 = +x side, bit 1 = +y, bit 2 = +z. */
static const int box_faces[6][4] = {
    { 0, 2, 6, 4 }, { 1, 5, 7, 3 },     /* -x, +x */
    { 0, 4, 5, 1 }, { 2, 3, 7, 6 },     /* -y, +y */
    { 0, 1, 3, 2 }, { 4, 6, 7, 5 },     /* -z, +z */
};

static void box_from_corners(MdlOut *o, const char *mat, const char *id,
                             const double corner[8][3], const double c[3])
{
    int f, i, j;
    for (f = 0; f < 6; f++) {
        double v[4][3], mid[3] = { 0, 0, 0 }, out[3];
        for (i = 0; i < 4; i++)
            for (j = 0; j < 3; j++) {
                v[i][j] = corner[box_faces[f][i]][j];
                mid[j] += v[i][j] / 4;
            }
        sub3(mid, c, out);
        mdl_polygon_out(o, mat, id, 4, (const double (*)[3])v, out);
    }
}

void mdl_obox(MdlOut *o, const char *mat, const char *id, const double c[3],
              const double ax[3][3], const double h[3])
{
    double corner[8][3];
    int k, j;
    for (k = 0; k < 8; k++)
        for (j = 0; j < 3; j++) {
            double sx = (k & 1) ? h[0] : -h[0], sy = (k & 2) ? h[1] : -h[1],
                   sz = (k & 4) ? h[2] : -h[2];
            corner[k][j] = c[j] + ax[0][j] * sx + ax[1][j] * sy + ax[2][j] * sz;
        }
    box_from_corners(o, mat, id, (const double (*)[3])corner, c);
}

void mdl_box(MdlOut *o, const char *mat, const char *id, const double lo[3], const double hi[3])
{
    double corner[8][3], c[3];
    int k, j;
    for (j = 0; j < 3; j++)
        c[j] = 0.5 * (lo[j] + hi[j]);
    for (k = 0; k < 8; k++)
        for (j = 0; j < 3; j++)
            corner[k][j] = (k >> j & 1) ? hi[j] : lo[j];
    box_from_corners(o, mat, id, (const double (*)[3])corner, c);
}

/* A bevelled box: 6 shrunken faces, 12 edge strips, 8 corner triangles.
** Point (i,j,k) with each index in 0..3 picks lo, lo+ch, hi-ch, hi. */
static void cpt(const double lo[3], const double hi[3], double ch,
                const int ix[3], double out[3])
{
    int j;
    for (j = 0; j < 3; j++) {
        static const int sgn[4] = { 0, 1, -1, 0 };
        out[j] = (ix[j] < 2 ? lo[j] : hi[j]) + sgn[ix[j]] * ch;
    }
}

void mdl_chamfer_box(MdlOut *o, const char *mat, const char *id,
                     const double lo[3], const double hi[3], double ch)
{
    int a, s, j;
    for (j = 0; j < 3; j++) {
        if (!(hi[j] - lo[j] > 2 * ch + 1e-4)) {
            fail(o, "plank %s too thin for its bevel", id);
            return;
        }
    }
    /* faces: axis a, side s (0 = lo, 3 = hi); the other two span 1..2 */
    for (a = 0; a < 3; a++)
        for (s = 0; s <= 3; s += 3) {
            int b = (a + 1) % 3, d = (a + 2) % 3, q;
            static const int sq[4][2] = { { 1, 1 }, { 2, 1 }, { 2, 2 }, { 1, 2 } };
            double v[4][3], out[3] = { 0, 0, 0 };
            for (q = 0; q < 4; q++) {
                int ix[3];
                ix[a] = s; ix[b] = sq[q][0]; ix[d] = sq[q][1];
                cpt(lo, hi, ch, ix, v[q]);
            }
            out[a] = s ? 1 : -1;
            mdl_polygon_out(o, mat, id, 4, (const double (*)[3])v, out);
        }
    /* edges: along axis a, at corner (sb, sd) of the other two axes */
    for (a = 0; a < 3; a++) {
        int b = (a + 1) % 3, d = (a + 2) % 3, sb, sd;
        for (sb = 0; sb <= 3; sb += 3)
            for (sd = 0; sd <= 3; sd += 3) {
                double v[4][3], out[3] = { 0, 0, 0 };
                int ix[4][3], q;
                for (q = 0; q < 4; q++) {
                    ix[q][a] = (q == 0 || q == 3) ? 1 : 2;
                    ix[q][b] = (q < 2) ? sb : (sb ? 2 : 1);
                    ix[q][d] = (q < 2) ? (sd ? 2 : 1) : sd;
                    cpt(lo, hi, ch, ix[q], v[q]);
                }
                out[b] = sb ? 1 : -1;
                out[d] = sd ? 1 : -1;
                mdl_polygon_out(o, mat, id, 4, (const double (*)[3])v, out);
            }
    }
    /* corners */
    for (s = 0; s < 8; s++) {
        double v[3][3], out[3];
        int q;
        for (q = 0; q < 3; q++) {
            int ix[3];
            for (j = 0; j < 3; j++) {
                int hi_side = s >> j & 1;
                ix[j] = (j == q) ? (hi_side ? 3 : 0) : (hi_side ? 2 : 1);
            }
            cpt(lo, hi, ch, ix, v[q]);
        }
        for (j = 0; j < 3; j++)
            out[j] = (s >> j & 1) ? 1 : -1;
        mdl_polygon_out(o, mat, id, 3, (const double (*)[3])v, out);
    }
}

/* ---- frames ------------------------------------------------------------ */

void mdl_frame(MdlFrame *f, double x, double y, double z, double angle_deg)
{
    double a = angle_deg * (M_PI / 180);
    f->org[0] = x; f->org[1] = y; f->org[2] = z;
    f->c = cos(a);
    f->s = sin(a);
}

void mdl_fpoint(const MdlFrame *f, const double p[3], double out[3])
{
    out[0] = f->org[0] + f->c * p[0] - f->s * p[1];
    out[1] = f->org[1] + f->s * p[0] + f->c * p[1];
    out[2] = f->org[2] + p[2];
}

void mdl_fbox(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
              double x0, double y0, double z0, double x1, double y1, double z1)
{
    double lc[3] = { 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1) }, c[3];
    double h[3] = { 0.5 * fabs(x1 - x0), 0.5 * fabs(y1 - y0), 0.5 * fabs(z1 - z0) };
    double ax[3][3] = { { f->c, f->s, 0 }, { -f->s, f->c, 0 }, { 0, 0, 1 } };
    mdl_fpoint(f, lc, c);
    mdl_obox(o, mat, id, c, (const double (*)[3])ax, h);
}

void mdl_fcyl(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
              double x0, double y0, double z0, double x1, double y1, double z1, double r)
{
    double a[3] = { x0, y0, z0 }, b[3] = { x1, y1, z1 }, p0[3], p1[3];
    mdl_fpoint(f, a, p0);
    mdl_fpoint(f, b, p1);
    mdl_cylinder(o, mat, id, p0, p1, r);
}

void mdl_fsphere(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
                 double x, double y, double z, double r)
{
    double a[3] = { x, y, z }, c[3];
    mdl_fpoint(f, a, c);
    mdl_sphere(o, mat, id, c, r);
}

void mdl_fpoly4(MdlOut *o, const MdlFrame *f, const char *mat, const char *id,
                const double (*v)[3], const double out[3])
{
    double w[4][3], dir[3] = { f->c * out[0] - f->s * out[1], f->s * out[0] + f->c * out[1], out[2] };
    int i;
    for (i = 0; i < 4; i++)
        mdl_fpoint(f, v[i], w[i]);
    mdl_polygon_out(o, mat, id, 4, (const double (*)[3])w, dir);
}

void mdl_set_view(MdlOut *o, const double vp[3], const double at[3], double vh, double vv)
{
    double d[3];
    sub3(at, vp, d);
    snprintf(o->view, sizeof o->view,
             "-vp %.4g %.4g %.4g -vd %.4g %.4g %.4g -vu 0 0 1 -vh %g -vv %g",
             vp[0], vp[1], vp[2], d[0], d[1], d[2], vh, vv);
}
