/*
** genworm.c — Radiance's genworm, built in: a string of spheres at
** x(t), y(t), z(t) with radius r(t), joined by cylinders (equal radii)
** or cones cut where they touch the spheres.
*/
#include "rad/gen.h"

#include <math.h>
#include <string.h>

#define FTINY 1e-6
#define VFMT "%18.12g %18.12g %18.12g\n"

static const char *const FNAME[4] = { "X`SYS`", "Y`SYS`", "Z`SYS`", "R`SYS`" };

static void joint(RcBuf *out, char **argv, long i, const double *lastp, double lastr,
                  const double *p, double r)
{
    double f, d[3];
    if (lastr <= r + FTINY && lastr >= r - FTINY) {
        rc_buf_printf(out, "\n%s cylinder %s.c%ld\n0\n0\n7\n", argv[1], argv[2], i);
        rc_buf_printf(out, VFMT, lastp[0], lastp[1], lastp[2]);
        rc_buf_printf(out, VFMT, p[0], p[1], p[2]);
        rc_buf_printf(out, "%18.12g\n", r);
        return;
    }
    rc_buf_printf(out, "\n%s cone %s.c%ld\n0\n0\n8\n", argv[1], argv[2], i);
    d[0] = p[0] - lastp[0];     /* Radiance's dist2: squares summed in order */
    d[1] = p[1] - lastp[1];
    d[2] = p[2] - lastp[2];
    f = (lastr - r) / rc_fdot(d, d);
    /* the stock build fuses each "p + f*r*d" (fma) */
    rc_buf_printf(out, VFMT, fma(f * lastr, d[0], lastp[0]),
                  fma(f * lastr, d[1], lastp[1]), fma(f * lastr, d[2], lastp[2]));
    rc_buf_printf(out, VFMT, fma(f * r, d[0], p[0]), fma(f * r, d[1], p[1]),
                  fma(f * r, d[2], p[2]));
    f = fma(-(lastr - r), f, 1.0);
    f = f <= 0.0 ? 0.0 : sqrt(f);
    rc_buf_printf(out, "%18.12g %18.12g\n", f * lastr, f * r);
}

static int worm(Calc *c, char **argv, long nseg, RcBuf *out, RcErr *err)
{
    double t, lastr = 0, v[4], lastp[3] = { 0, 0, 0 };
    long i;
    int k;
    for (i = 0; i <= nseg && !out->oom; i++) {
        t = (double)i / nseg;
        for (k = 0; k < 4; k++)
            if (calc_call(c, FNAME[k], 1, &t, &v[k], err) < 0)
                return -1;
        if (i)
            joint(out, argv, i, lastp, lastr, v, v[3]);
        rc_buf_printf(out, "\n%s sphere %s.s%ld\n", argv[1], argv[2], i);
        rc_buf_printf(out, "0\n0\n4 %18.12g %18.12g %18.12g %18.12g\n", v[0], v[1], v[2], v[3]);
        memcpy(lastp, v, sizeof lastp);
        lastr = v[3];
    }
    return out->oom ? rc_fail(err, NULL, 0, "memory limit reached") : 0;
}

static int usage(RcErr *err, const char *prog)
{
    return rc_fail(err, NULL, 0, "Usage: %s material name x(t) y(t) z(t) r(t) nseg "
                   "[-e expr] [-f file]", prog);
}

int rad_genworm_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                     RcBuf *out, RcErr *err)
{
    static const char *const WHAT[4] = { "x(t)", "y(t)", "z(t)", "r(t)" };
    const char *prog = argc > 0 ? argv[0] : "genworm";
    long nseg = 0, maxobj = rad_max_objects(opt);
    Calc *c;
    int i, k, rc = -1;
    if (argc < 8)
        return usage(err, prog);
    if ((c = gen_calc_new(err)) == NULL)
        return -1;
    for (i = 8; i < argc; i++) {
        if ((k = gen_calc_option(c, dir, argc, argv, &i, err)) < 0)
            goto done;
        if (k == 0) {
            usage(err, prog);
            goto done;
        }
    }
    for (k = 0; k < 4; k++)
        if (gen_define(c, FNAME[k], "t", WHAT[k], argv[3 + k], err) < 0)
            goto done;
    if ((k = gen_count(c, "nseg", argv[7], (maxobj - 1) / 2, &nseg, err)) <= 0) {
        if (k == 0)
            usage(err, prog);
        goto done;
    }
    gen_header(out, argc, argv);
    calc_optimize(c);
    rc = worm(c, argv, nseg, out, err);
done:
    calc_free(c);
    return rc;
}
