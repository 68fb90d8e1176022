/*
** cli.c — `raycost oconv` and `raycost getinfo`, with oconv's and
** getinfo's behaviour (spec §2.1, §2.2, §3.1, §3.7).
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "octree/octint.h"

#define MAXNAMES 255

static const char oconv_usage[] =
    "usage: raycost oconv [-f] [-n N] [-r R] [-b x y z s | -i old.oct] [-w]\n"
    "                     [--allow-commands] files... > out.oct\n"
    "Builds the octree Radiance's oconv builds, byte for byte after the header.\n"
    "  -f        freeze: store the objects in the octree (else the file names)\n"
    "  -n N      set size limit before a cell splits (default 6)\n"
    "  -r R      maximum resolution (default 16384)\n"
    "  -b ...    fixed cube: minimum corner and size\n"
    "  -i f.oct  add the scene files to an existing octree\n"
    "  -w        no warnings\n"
    "  --allow-commands  run !commands other than xform and genbox through /bin/sh\n"
    "A file '-' reads standard input (and freezes the output).\n";

static int fail(const char *cmd, const RcErr *err)
{
    char buf[2048];
    fprintf(stderr, "raycost %s: %s\n", cmd, rc_err_text(err, buf, sizeof buf));
    return 1;
}

static int usage_error(const char *msg, const char *arg)
{
    fprintf(stderr, "raycost oconv: %s%s%s\n%s", msg, arg ? " " : "", arg ? arg : "",
            oconv_usage);
    return 2;
}

/* The command line as oconv writes it: argv[0] without directories. */
static char *command_line(int argc, char **argv)
{
    RcBuf b = { 0 };
    const char *name = strrchr(argv[0], '/');
    rad_quote_word(&b, name ? name + 1 : argv[0]);
    for (int i = 1; i < argc; i++) {
        rc_buf_putc(&b, ' ');
        rad_quote_word(&b, argv[i]);
    }
    if (b.oom) {
        rc_buf_free(&b);
        return NULL;
    }
    return b.s;
}

typedef struct OconvArgs {
    OctParams   p;
    const char *old;            /* -i */
    int         nowarn, allow_commands;
    int         first;          /* first scene argument */
} OconvArgs;

static int want(int argc, int i, int n)
{
    return i + n < argc;
}

/* Returns 0, 1 for -h (done), or 2 for a usage error (printed). */
static int parse_args(int argc, char **argv, OconvArgs *a)
{
    int i;
    memset(a, 0, sizeof *a);
    oct_params_default(&a->p);
    for (i = 1; i < argc && argv[i][0] == '-' && argv[i][1]; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            fputs(oconv_usage, stdout);
            return 1;
        } else if (!strcmp(o, "-f"))
            a->p.frozen = 1;
        else if (!strcmp(o, "-w"))
            a->nowarn = 1;
        else if (!strcmp(o, "--allow-commands"))
            a->allow_commands = 1;
        else if (!strcmp(o, "-n") && want(argc, i, 1))
            a->p.objlim = atoi(argv[++i]);
        else if (!strcmp(o, "-r") && want(argc, i, 1))
            a->p.resolu = atoi(argv[++i]);
        else if (!strcmp(o, "-i") && want(argc, i, 1))
            a->old = argv[++i];
        else if (!strcmp(o, "-b") && want(argc, i, 4)) {
            for (int k = 0; k < 4; k++)
                a->p.bcube[k] = atof(argv[++i]);
            a->p.have_cube = 1;
        } else if (!strcmp(o, "-n") || !strcmp(o, "-r") || !strcmp(o, "-i")
                   || !strcmp(o, "-b"))
            return usage_error("missing argument to", o);
        else
            return usage_error("unknown option", o);
    }
    a->first = i;
    /* -b's cube is "given" when its size (with the margins) exceeds FTINY */
    if (a->p.have_cube && a->old && a->p.bcube[3] + 20 * RC_FTINY > RC_FTINY)
        return usage_error("only one of '-b' or '-i'", NULL);
    return 0;
}

/* -i: the old octree, its objects re-read, tree ready for insertion. */
static int oconv_old(const OconvArgs *a, const RadOptions *opt, OctTree **t, RcErr *err)
{
    /* everything of the old tree; of its instances only the cubes */
    if (oct_read_shared(t, a->old, 2, 0, opt, NULL, err) < 0)
        return -1;
    if ((*t)->frozen && !a->p.frozen)
        rc_warn(a->old, 0, "frozen octree");
    return 0;
}

static int add_names(OctTree *t, int argc, char **argv, int first, RcErr *err)
{
    int n = t->nfiles;
    for (int i = first; i < argc; i++)
        if (strcmp(argv[i], "-") != 0)
            n++;
    if (n > MAXNAMES)
        return rc_fail(err, NULL, 0, "too many scene files (%d, at most %d)", n, MAXNAMES);
    char **f = rc_realloc(t->files, (size_t)(n ? n : 1) * sizeof *f);
    if (f == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    t->files = f;
    for (int i = first; i < argc; i++)
        if (strcmp(argv[i], "-") != 0
            && (t->files[t->nfiles++] = rc_strdup(argv[i])) == NULL)
            return rc_fail(err, NULL, 0, "memory limit reached");
    return 0;
}

int cmd_oconv_main(int argc, char **argv)
{
    OconvArgs a;
    RadOptions opt;
    OctTree *t = NULL;
    RadScene *sc = NULL;
    RcErr err;
    char *cmdline;
    int rc, frozen;

    if ((rc = parse_args(argc, argv, &a)) != 0)
        return rc == 1 ? 0 : rc;
    if (a.nowarn)
        rc_set_warnings(0);
    memset(&opt, 0, sizeof opt);
    opt.allow_commands = a.allow_commands;
    memset(&err, 0, sizeof err);
    if (a.old && oconv_old(&a, &opt, &t, &err) < 0)
        return fail("oconv", &err);
    {
        int names = t ? t->nfiles : 0;
        for (int i = a.first; i < argc; i++)
            names += strcmp(argv[i], "-") != 0;
        if (names > MAXNAMES) {
            oct_free(t);
            rc_fail(&err, NULL, 0, "too many scene files (%d, at most %d)", names, MAXNAMES);
            return fail("oconv", &err);
        }
    }
    if ((cmdline = command_line(argc, argv)) == NULL) {
        oct_free(t);
        fputs("raycost oconv: memory limit reached\n", stderr);
        return 1;
    }
    /* The header goes out before any scene is read, as oconv does it. */
    rc = oct_write_header(stdout, t ? t->header : NULL, cmdline, &err);
    rc_free(cmdline);
    if (rc < 0)
        goto bad;
    frozen = a.p.frozen || (t && t->frozen);
    for (int i = a.first; i < argc; i++)
        if (!strcmp(argv[i], "-"))
            frozen = 1;
    if (t == NULL) {
        if ((sc = rad_scene_new(&opt)) == NULL) {
            rc_fail(&err, NULL, 0, "memory limit reached");
            goto bad;
        }
        for (int i = a.first; i < argc; i++)
            if (rad_read_input(sc, argv[i], &err) < 0) {
                rad_scene_free(sc);
                goto bad;
            }
        a.p.frozen = frozen;
        if (oct_build(&t, sc, &a.p, &err) < 0)
            goto bad;
        for (int i = 0; i < t->nfiles; i++)
            rc_free(t->files[i]);
        t->nfiles = 0;
        if (add_names(t, argc, argv, a.first, &err) < 0)
            goto bad;
    } else {
        int32_t start = t->scene->nobj;
        if (add_names(t, argc, argv, a.first, &err) < 0)
            goto bad;
        for (int i = a.first; i < argc; i++)
            if (rad_read_input(t->scene, argv[i], &err) < 0)
                goto bad;
        t->frozen = frozen;
        if (oct_insert_objects(t, start, &a.p, 1, &err) < 0)
            goto bad;
    }
    if (oct_write_body(t, stdout, &err) < 0)
        goto bad;
    oct_free(t);
    return 0;
bad:
    oct_free(t);
    return fail("oconv", &err);
}

/* ---- getinfo ----------------------------------------------------------------- */

static const char getinfo_usage[] =
    "usage: raycost getinfo [-d|-s] file.oct ...   (or: raycost getinfo < file.oct)\n"
    "Prints an octree's information header; -d prints its cube instead;\n"
    "-s (raycost only) its statistics: objects, leaves, full leaves, set members,\n"
    "deepest leaf.\n";

typedef struct Stats {
    long leaves, full, members;
    int depth;
} Stats;

static int count_leaf(void *ctx, int depth, const double org[3], double size,
                      const int32_t *set, int n)
{
    Stats *s = ctx;
    (void)org; (void)size; (void)set;
    s->leaves++;
    s->full += n > 0;
    s->members += n;
    if (depth > s->depth)
        s->depth = depth;
    return 0;
}

static int getinfo_stats(const char *path)
{
    RcErr err;
    OctTree *t;
    Stats s = { 0, 0, 0, 0 };
    if (oct_read(&t, path, 1, NULL, &err) < 0)
        return fail("getinfo", &err);
    oct_leaves(t, count_leaf, &s);
    printf("%s: objects %ld leaves %ld full %ld members %ld depth %d\n", path,
           (long)t->nobj, s.leaves, s.full, s.members, s.depth);
    oct_free(t);
    return 0;
}

static int getinfo_one(const char *path, int dims)
{
    RcErr err;
    memset(&err, 0, sizeof err);
    if (dims == 2)
        return getinfo_stats(path);
    if (dims) {
        OctTree *t;
        if (oct_read(&t, path, 0, NULL, &err) < 0)
            return fail("getinfo", &err);
        printf("%s: %s %s %s %s\n", path, t->cubestr[0], t->cubestr[1], t->cubestr[2],
               t->cubestr[3]);
        oct_free(t);
        return 0;
    }
    FILE *fp = fopen(path, "rb");
    RcBuf h = { 0 };
    if (fp == NULL) {
        rc_fail(&err, path, 0, "cannot open");
        return fail("getinfo", &err);
    }
    int rc = oct_read_header_text(fp, path, &h, &err);
    fclose(fp);
    if (rc < 0) {
        rc_buf_free(&h);
        return fail("getinfo", &err);
    }
    /* every header line (not the blank one) followed by a tab */
    printf("%s:\n\t", path);
    for (size_t i = 0; i + 1 < h.len; i++) {
        putchar(h.s[i]);
        if (h.s[i] == '\n')
            putchar('\t');
    }
    putchar('\n');
    rc_buf_free(&h);
    return 0;
}

int cmd_getinfo_main(int argc, char **argv)
{
    int i = 1, dims = 0, status = 0;
    if (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        fputs(getinfo_usage, stdout);
        return 0;
    }
    if (i < argc && (!strcmp(argv[i], "-d") || !strcmp(argv[i], "-s"))) {
        dims = argv[i][1] == 'd' ? 1 : 2;
        i++;
    }
    if (i == argc) {
        RcErr err;
        RcBuf h = { 0 };
        memset(&err, 0, sizeof err);
        if (dims) {
            fputs(getinfo_usage, stderr);
            return 2;
        }
        if (oct_read_header_text(stdin, "standard input", &h, &err) < 0) {
            rc_buf_free(&h);
            return fail("getinfo", &err);
        }
        fwrite(h.s, 1, h.len, stdout);
        rc_buf_free(&h);
        return 0;
    }
    for (; i < argc; i++)
        if (getinfo_one(argv[i], dims) != 0)
            status = 1;
    return status;
}
