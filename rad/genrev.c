/*
** genrev.c — Radiance's genrev, built in: the curve z(t), r(t) turned
** round the z axis, one cone, cup, cylinder, tube or ring per segment
** (the kind follows from whether z and r grow or shrink); -s puts a
** Phong texture (rev.cal) under each piece.
*/
#include "rad/gen.h"

#include <math.h>
#include <string.h>

#define FTINY 1e-9              /* genrev's own, not Radiance's usual 1e-6 */
enum { OUT = 1, IN = 2, UP = 4, DOWN = 8 };

static const char ZNAME[] = "Z`SYS`", RNAME[] = "R`SYS`";

typedef struct Rev {
    Calc *c;
    RcErr *err;
    int failed;
} Rev;

static double fval(Rev *r, const char *fn, double t)
{
    double v = 0;
    if (!r->failed && calc_call(r->c, fn, 1, &t, &v, r->err) < 0)
        r->failed = 1;
    return v;
}

static void computen(double *nzp, double *nrp, double z0, double r0, double z1, double r1)
{
    double dr, dz, len;
    dz = r0 - r1;               /* at right angles to the segment */
    dr = z1 - z0;
    len = sqrt(fma(dr, dr, dz * dz));    /* fused as the stock build does */
    *nzp = dz / len;
    *nrp = dr / len;
}

static int orientation(double lastz, double z, double lastr, double r)
{
    int o = 0;
    if (z < lastz - FTINY)
        o |= DOWN;
    else if (z > lastz + FTINY)
        o |= UP;
    if (r < lastr - FTINY)
        o |= IN;
    else if (r > lastr + FTINY)
        o |= OUT;
    return o;
}

/* The Phong texture: how the normal varies along z and r. */
static void phong(RcBuf *out, const char *mat, int o, double lastz, double z,
                  double lastr, double r, const double nz[2], const double nr[2])
{
    double t;
    rc_buf_printf(out, "\n%s texfunc Phong\n4 rev_dx rev_dy rev_dz rev.cal\n0\n4\n", mat);
    if (o & (UP | DOWN)) {
        t = (nz[1] - nz[0]) / (z - lastz);
        rc_buf_printf(out, "\t%18.12g\t%18.12g\n", t, fma(-t, lastz, nz[0]));
    } else {
        rc_buf_printf(out, "\t0\t%d\n", o & IN ? 1 : -1);
    }
    if (o & (OUT | IN)) {
        t = (nr[1] - nr[0]) / (r - lastr);
        rc_buf_printf(out, "\t%18.12g\t%18.12g\n", t, fma(-t, lastr, nr[0]));
    } else {
        rc_buf_printf(out, "\t0\t%d\n", o & UP ? 1 : -1);
    }
}

static void piece(RcBuf *out, const char *mod, const char *name, int i, int o,
                  double lastz, double z, double lastr, double r)
{
    if (!(o & (IN | OUT))) {
        rc_buf_printf(out, "\n%s %s %s.%d\n0\n0\n7\n", mod, o & DOWN ? "tube" : "cylinder",
                      name, i);
        rc_buf_printf(out, "\t0\t0\t%18.12g\n\t0\t0\t%18.12g\n\t%18.12g\n", lastz, z, r);
    } else if (!(o & (UP | DOWN))) {
        rc_buf_printf(out, "\n%s ring %s.%d\n0\n0\n8\n", mod, name, i);
        rc_buf_printf(out, "\t0\t0\t%18.12g\n\t0\t0\t%18.12g\n\t%18.12g\t%18.12g\n",
                      z, o & IN ? 1.0 : -1.0, lastr, r);
    } else {
        rc_buf_printf(out, "\n%s %s %s.%d\n0\n0\n8\n", mod, o & DOWN ? "cup" : "cone",
                      name, i);
        rc_buf_printf(out, "\t0\t0\t%18.12g\n\t0\t0\t%18.12g\n\t%18.12g\t%18.12g\n",
                      lastz, z, lastr, r);
    }
}

static int revolve(Rev *rv, char **argv, long nseg, int smooth, RcBuf *out)
{
    const char *mod = smooth ? "Phong" : argv[1];
    double t, lastz, z, nextz = 0, lastr, r, nextr = 0;
    double lastnz = 0, lastnr = 0, nz, nr, nextnz, nextnr;
    long i;
    lastz = fval(rv, ZNAME, 0.0);
    lastr = fval(rv, RNAME, 0.0);
    t = 1.0 / nseg;
    z = fval(rv, ZNAME, t);
    r = fval(rv, RNAME, t);
    computen(&nz, &nr, lastz, lastr, z, r);
    for (i = 1; i <= nseg && !rv->failed && !out->oom; i++) {
        int o;
        if (i < nseg) {
            t = (double)(i + 1) / nseg;
            nextz = fval(rv, ZNAME, t);
            nextr = fval(rv, RNAME, t);
            computen(&nextnz, &nextnr, z, r, nextz, nextr);
        } else {
            nextnz = nextnr = 0.0;
        }
        if ((o = orientation(lastz, z, lastr, r)) != 0) {
            if (smooth) {
                const double nzs[2] = { lastnz, nextnz }, nrs[2] = { lastnr, nextnr };
                phong(out, argv[1], o, lastz, z, lastr, r, nzs, nrs);
            }
            piece(out, mod, argv[2], (int)i, o, lastz, z, lastr, r);
        }
        lastz = z; lastr = r;
        z = nextz; r = nextr;
        lastnz = nz; lastnr = nr;
        nz = nextnz; nr = nextnr;
    }
    if (rv->failed)
        return -1;
    return out->oom ? rc_fail(rv->err, NULL, 0, "memory limit reached") : 0;
}

static int usage(RcErr *err, const char *prog)
{
    return rc_fail(err, NULL, 0, "Usage: %s material name z(t) r(t) nseg "
                   "[-e expr] [-f file] [-s]", prog);
}

int rad_genrev_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                    RcBuf *out, RcErr *err)
{
    const char *prog = argc > 0 ? argv[0] : "genrev";
    long nseg = 0, maxobj = rad_max_objects(opt);
    Rev rv;
    int i, k, smooth = 0, rc = -1;
    memset(&rv, 0, sizeof rv);
    if (argc < 6)
        return usage(err, prog);
    if ((rv.c = gen_calc_new(err)) == NULL)
        return -1;
    rv.err = err;
    for (i = 6; i < argc; i++) {
        if ((k = gen_calc_option(rv.c, dir, argc, argv, &i, err)) < 0)
            goto done;
        if (k)
            continue;
        if (strcmp(argv[i], "-s")) {
            usage(err, prog);
            goto done;
        }
        smooth = 1;
    }
    if (gen_define(rv.c, ZNAME, "t", "z(t)", argv[3], err) < 0 ||
        gen_define(rv.c, RNAME, "t", "r(t)", argv[4], err) < 0)
        goto done;
    if ((k = gen_count(rv.c, "nseg", argv[5], maxobj / 2, &nseg, err)) <= 0) {
        if (k == 0)
            usage(err, prog);
        goto done;
    }
    gen_header(out, argc, argv);
    calc_optimize(rv.c);
    rc = revolve(&rv, argv, nseg, smooth, out);
done:
    calc_free(rv.c);
    return rc;
}
