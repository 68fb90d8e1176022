/*
** cli_gen.c — `raycost gensurf|genrev|genworm ARGS`: drop-in replacements
** for Radiance's programs, Radiance's arguments.  Output on stdout; an
** error as "prog: where: what" on stderr with exit status 1.  .cal files
** named by -f are looked up along RAYPATH and only read.
*/
#include "rad/gen.h"

#include <stdio.h>
#include <string.h>

typedef enum { GEN_SURF, GEN_REV, GEN_WORM } GenKind;

static const char *const HELP[] = {
    "usage: raycost gensurf mat name 'x(s,t)' 'y(s,t)' 'z(s,t)' m n [-s] [-i] [-o]\n"
    "        [-e expr] [-f file.cal]\n"
    "Radiance's gensurf, built in: a parametric surface as m*n quadrilaterals\n"
    "(polygons, or triangle pairs where not flat); -s smooths with Phong normals.\n"
    "z may name a file of data values.  No shell is run.\n",
    "usage: raycost genrev mat name 'z(t)' 'r(t)' nseg [-s] [-e expr] [-f file.cal]\n"
    "Radiance's genrev, built in: a curve turned round the z axis.\n",
    "usage: raycost genworm mat name 'x(t)' 'y(t)' 'z(t)' 'r(t)' nseg\n"
    "        [-e expr] [-f file.cal]\n"
    "Radiance's genworm, built in: spheres joined by cones and cylinders.\n",
};
static const char *const NAME[] = { "gensurf", "genrev", "genworm" };

/* Standard input, read whole when it is gensurf's data file ("-" as z). */
static int read_stdin(RcBuf *b, int argc, char **argv, RcErr *err)
{
    if (argc > 5 && !strcmp(argv[5], "-"))
        return rc_buf_read_file(b, "-", err);
    return 0;
}

static int gen_cli(GenKind kind, int argc, char **argv)
{
    RcBuf out = {0}, in = {0};
    RcErr err;
    char text[sizeof err.file + sizeof err.msg + 8];
    int rc = 0;
    if (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        fputs(HELP[kind], stdout);
        return 0;
    }
    memset(&err, 0, sizeof err);
    argv[0] = (char *)NAME[kind];
    if (kind == GEN_SURF) {
        rc = read_stdin(&in, argc, argv, &err);
        if (rc == 0)
            rc = rad_gensurf_main(NULL, ".", argc, argv, in.s, in.len, &out, &err);
    } else if (kind == GEN_REV) {
        rc = rad_genrev_main(NULL, ".", argc, argv, &out, &err);
    } else {
        rc = rad_genworm_main(NULL, ".", argc, argv, &out, &err);
    }
    if (rc == 0 && out.len && fwrite(out.s, 1, out.len, stdout) != out.len)
        rc = rc_fail(&err, NULL, 0, "write error on standard output");
    if (rc == 0 && fflush(stdout) != 0)
        rc = rc_fail(&err, NULL, 0, "write error on standard output");
    rc_buf_free(&out);
    rc_buf_free(&in);
    if (rc < 0) {
        fprintf(stderr, "%s: %s\n", NAME[kind], rc_err_text(&err, text, sizeof text));
        return 1;
    }
    return 0;
}

int cmd_gensurf_main(int argc, char **argv) { return gen_cli(GEN_SURF, argc, argv); }
int cmd_genrev_main(int argc, char **argv)  { return gen_cli(GEN_REV, argc, argv); }
int cmd_genworm_main(int argc, char **argv) { return gen_cli(GEN_WORM, argc, argv); }
