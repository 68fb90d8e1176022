/*
** cli_genmisc.c — `raycost genprism ARGS` and `raycost gensky ARGS`:
** drop-in replacements for Radiance's programs.  Output on stdout, errors
** as "genprism: ..." / "gensky: ..." on stderr with exit status 1.
*/
#include "rad/genmisc.h"

#include <stdio.h>
#include <string.h>

static int finish(const char *prog, int rc, RcBuf *out, RcErr *err)
{
    if (rc == 0 && out->len && fwrite(out->s, 1, out->len, stdout) != out->len)
        rc = rc_fail(err, NULL, 0, "write error on standard output");
    if (rc == 0 && fflush(stdout) != 0)
        rc = rc_fail(err, NULL, 0, "write error on standard output");
    rc_buf_free(out);
    if (rc < 0) {
        const char *m = err->msg;
        size_t n = strlen(prog);
        if (!strncmp(m, prog, n) && !strncmp(m + n, ": ", 2))
            m += n + 2;
        fprintf(stderr, "%s: %s\n", prog, m);
        return 1;
    }
    return 0;
}

static int wants_help(int argc, char **argv)
{
    return argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"));
}

int cmd_genprism_main(int argc, char **argv)
{
    RcBuf out = {0}, in = {0};
    RcErr err;
    int rc;
    if (wants_help(argc, argv)) {
        printf("usage: raycost genprism material name { - | vfile | N x1 y1 .. xN yN }\n"
               "        [-l lx ly lz] [-r radius] [-c] [-e]\n"
               "Radiance's genprism, built in: extrudes a polygon outline into a prism.\n");
        return 0;
    }
    memset(&err, 0, sizeof err);
    argv[0] = "genprism";
    if (argc > 3 && !strcmp(argv[3], "-") && rc_buf_read_file(&in, "-", &err) < 0)
        return finish("genprism", -1, &out, &err);
    rc = rad_genprism_main(".", argc, argv, in.s, in.len, &out, &err);
    rc_buf_free(&in);
    return finish("genprism", rc, &out, &err);
}

int cmd_gensky_main(int argc, char **argv)
{
    RcBuf out = {0};
    RcErr err;
    if (wants_help(argc, argv)) {
        printf("usage: raycost gensky month day [+]hour[zone] [options]\n"
               "       raycost gensky -ang altitude azimuth [options]\n"
               "       raycost gensky -defaults\n"
               "options: +s -s +i -i -c -u -r|-R sun -b|-B zenith -t turbidity\n"
               "         -g refl -a lat -o lon -m meridian -y year\n"
               "Radiance's gensky, built in: a CIE sky and its sun.\n");
        return 0;
    }
    memset(&err, 0, sizeof err);
    argv[0] = "gensky";
    return finish("gensky", rad_gensky_main(argc, argv, &out, &err), &out, &err);
}
