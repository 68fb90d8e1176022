/*
** cli.c — `raycost model`: write a built-in test model.
*/
#include "models/models.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *fp)
{
    fprintf(fp,
        "usage: raycost model NAME [-s size] [--seed N] [-o file] [--view]\n"
        "       raycost model -l\n\n"
        "Writes one of the paper's five test models as Radiance scene text\n"
        "(standard output unless -o).  NAME: office, conference, crate, balls, teapot.\n"
        "  -s size    detail factor (default 1 = the paper's object count; %g to %g)\n"
        "  --seed N   random variation (default 1; balls and teapot have none)\n"
        "  -o file    write there instead of standard output\n"
        "  --view     print the model's default Radiance view options instead\n"
        "  -l         list the models with their surface and object counts\n",
        MDL_MIN_SCALE, MDL_MAX_SCALE);
}

static int list(void)
{
    const char *const *n;
    RcErr err = { 0 };
    printf("%-11s %9s %9s %9s  %s\n", "model", "paper", "surfaces", "objects", "what");
    for (n = mdl_names(); *n; n++) {
        MdlStats st;
        char buf[1600];
        if (mdl_stats(*n, 1.0, 1, &st, &err) < 0) {
            fprintf(stderr, "raycost model: %s\n", rc_err_text(&err, buf, sizeof buf));
            return 1;
        }
        printf("%-11s %9ld %9ld %9ld  %s\n", *n, mdl_paper_count(*n), st.nsurf, st.nobj,
               mdl_summary(*n));
    }
    return 0;
}

static int parse_real(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && *end == 0;
}

static int parse_seed(const char *s, unsigned *v)
{
    char *end;
    unsigned long x = strtoul(s, &end, 10);
    if (end == s || *end || s[0] == '-' || x > 0xFFFFFFFFul)
        return 0;
    *v = (unsigned)x;
    return 1;
}

static int write_out(const char *path, const RcBuf *b)
{
    FILE *fp = path ? fopen(path, "w") : stdout;
    int bad;
    if (fp == NULL) {
        fprintf(stderr, "raycost model: cannot write %s\n", path);
        return 1;
    }
    bad = b->len && fwrite(b->s, 1, b->len, fp) != b->len;
    if (path)
        bad |= fclose(fp) != 0;
    else
        bad |= fflush(fp) != 0;
    if (bad) {
        fprintf(stderr, "raycost model: write error on %s\n", path ? path : "standard output");
        return 1;
    }
    return 0;
}

int cmd_model_main(int argc, char **argv)
{
    const char *name = NULL, *outpath = NULL;
    double scale = 1;
    unsigned seed = 1;
    int i, view = 0, rc;
    RcErr err = { 0 };
    char ebuf[1600];
    RcBuf b = { 0 };

    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "-l")) {
            return list();
        } else if (!strcmp(a, "--view")) {
            view = 1;
        } else if (!strcmp(a, "-s") || !strcmp(a, "--seed") || !strcmp(a, "-o")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "raycost model: %s needs a value\n", a);
                return 2;
            }
            i++;
            if (!strcmp(a, "-o"))
                outpath = argv[i];
            else if (!strcmp(a, "-s") ? !parse_real(argv[i], &scale)
                                      : !parse_seed(argv[i], &seed)) {
                fprintf(stderr, "raycost model: bad value '%s' for %s\n", argv[i], a);
                return 2;
            }
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "raycost model: unknown option '%s'\n", a);
            usage(stderr);
            return 2;
        } else if (name == NULL) {
            name = a;
        } else {
            fprintf(stderr, "raycost model: one model at a time ('%s')\n", a);
            return 2;
        }
    }
    if (name == NULL) {
        usage(stderr);
        return 2;
    }
    if (view) {
        MdlStats st;
        if (mdl_stats(name, scale, seed, &st, &err) < 0) {
            fprintf(stderr, "raycost model: %s\n", rc_err_text(&err, ebuf, sizeof ebuf));
            return 1;
        }
        rc_buf_printf(&b, "%s\n", st.view);
    } else if (mdl_generate(name, scale, seed, &b, &err) < 0) {
        fprintf(stderr, "raycost model: %s\n", rc_err_text(&err, ebuf, sizeof ebuf));
        rc_buf_free(&b);
        return 1;
    }
    rc = write_out(outpath, &b);
    rc_buf_free(&b);
    return rc;
}
