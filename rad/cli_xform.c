/*
** cli_xform.c — `raycost xform ARGS` and `raycost genbox ARGS`: drop-in
** replacements for Radiance's programs.  Output on stdout, errors as
** "xform: ..." / "genbox: ..." on stderr with exit status 1.
*/
#include "rad/xfint.h"

#include <stdio.h>
#include <string.h>

static int write_out(const RcBuf *b)
{
    if (b->len && fwrite(b->s, 1, b->len, stdout) != b->len)
        return -1;
    return fflush(stdout) == 0 ? 0 : -1;
}

static void print_err(const char *prog, const RcErr *e)
{
    if (e->file[0] && e->line > 0)
        fprintf(stderr, "%s: (%s): %s (line %d)\n", prog, e->file, e->msg, e->line);
    else if (e->file[0])
        fprintf(stderr, "%s: (%s): %s\n", prog, e->file, e->msg);
    else
        fprintf(stderr, "%s: %s\n", prog, e->msg);
}

int cmd_xform_main(int argc, char **argv)
{
    RadOptions opt;
    XfInput in;
    RcBuf out = {0};
    RcErr err;
    int rc, skip = 0;

    if (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        printf("usage: raycost xform [--allow-commands] [-m mod] [-n name] [-c|-e] [-I]\n"
               "        [-t x y z] [-rx|-ry|-rz deg] [-s f] [-mx|-my|-mz] [-i n]\n"
               "        [-a n ...] [-f argfile] [file ...]\n"
               "Radiance's xform, built in: transforms scene files (or stdin).\n"
               "Embedded !xform and !genbox lines run in-process; other commands\n"
               "only with --allow-commands.\n");
        return 0;
    }
    memset(&opt, 0, sizeof opt);
    memset(&in, 0, sizeof in);
    memset(&err, 0, sizeof err);
    if (argc > 1 && !strcmp(argv[1], "--allow-commands"))
        opt.allow_commands = 1, skip = 1;
    argv[skip] = "xform";
    in.lazy = 1;
    rc = xf_main(&opt, ".", argc - skip, argv + skip, &in, &out, 0, &err);
    rc_buf_free(&in.buf);
    if (rc == 0 && write_out(&out) < 0) {
        rc_fail(&err, NULL, 0, "write error on standard output");
        rc = -1;
    }
    rc_buf_free(&out);
    if (rc < 0) {
        print_err("xform", &err);
        return 1;
    }
    return 0;
}

int cmd_genbox_main(int argc, char **argv)
{
    RcBuf out = {0};
    RcErr err;
    int rc;

    if (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        printf("usage: raycost genbox mat name xsize ysize zsize [-i] [-b bevel | -r round [-n nsegs]]\n"
               "Radiance's genbox, built in (plain output; the tessellated -o and\n"
               "fine rounding variants are not supported).\n");
        return 0;
    }
    memset(&err, 0, sizeof err);
    argv[0] = "genbox";
    rc = rad_genbox_main(argc, argv, &out, &err);
    if (rc == 0 && write_out(&out) < 0)
        rc = rc_fail(&err, NULL, 0, "write error on standard output");
    rc_buf_free(&out);
    if (rc < 0) {
        const char *m = err.msg;
        if (!strncmp(m, "genbox: ", 8))
            m += 8;
        fprintf(stderr, "genbox: %s\n", m);
        return 1;
    }
    return 0;
}
