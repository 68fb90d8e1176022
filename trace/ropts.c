/*
** ropts.c — rpict's and rtrace's command-line options, parsed as those
** programs parse them (spec rpict.md §2.3, §11.1): a letter tree of
** option names, values checked by type, booleans written -X, -X+, -X-
** (also 1 and 0; a bare -X toggles), and each renderer's defaults.
** Options that change no ray are accepted and dropped, so a user's
** command line can be pasted as it is.
*/
#include "trace/trace.h"

#include <stddef.h>
#include <stdlib.h>
#include <string.h>

void trc_ropts_default(TrcROpts *o, int renderer)
{
    int rt = renderer == TRC_RTRACE;
    memset(o, 0, sizeof *o);
    o->renderer = renderer;
    trc_view_default(&o->view);
    o->xres = o->yres = 512;
    o->pa = 1.0;
    o->ps = 4;
    o->pt = 0.05;
    o->pj = 0.67;
    o->dt = rt ? 0.03 : 0.05;
    o->dc = rt ? 0.75 : 0.5;
    o->ds = rt ? 0.2 : 0.25;
    o->dr = rt ? 2 : 1;
    o->dp = 512;
    o->dv = 1;
    o->st = 0.15;
    o->ss = 1.0;
    o->aa = rt ? 0.1 : 0.2;
    o->ar = rt ? 256 : 64;
    o->ad = rt ? 1024 : 512;
    o->as = rt ? 512 : 128;
    o->lr = rt ? -10 : 7;
    o->lw = 1e-4;
    o->urand = rt;
    o->bv = 1;
    o->seed = 1;
}

/* ---- value checks, as Radiance's badarg() ------------------------------ */

/* The n words after argv[0] are all of type fmt[k] ('i', 'f', 's'). */
static int values_ok(int argc, char **argv, const char *fmt)
{
    int n = (int)strlen(fmt);
    if (argc - 1 < n)
        return 0;
    for (int k = 0; k < n; k++) {
        const char *w = argv[k + 1];
        if (fmt[k] == 'i' && !rc_is_int_word(w))
            return 0;
        if (fmt[k] == 'f' && !rc_is_real_word(w))
            return 0;
        if (fmt[k] == 's' && !*w)
            return 0;
    }
    return 1;
}

static int bad(char **argv, RcErr *err)
{
    return rc_fail(err, NULL, 0, "command line error at '%s'", argv[0]);
}

/* Option name `name` (all of argv[0]) with values of types fmt: the
** words consumed, or -1 (bad value) — or 0 when argv[0] is not `name`. */
static int takes(int argc, char **argv, const char *name, const char *fmt, RcErr *err)
{
    if (strcmp(argv[0], name))
        return 0;
    if (!values_ok(argc, argv, fmt))
        return bad(argv, err);
    return 1 + (int)strlen(fmt);
}

/* A boolean option written name, name+, name-, name1 or name0. */
static int boolean(char **argv, const char *name, int *var)
{
    size_t n = strlen(name);
    const char *a = argv[0];
    if (strncmp(a, name, n))
        return 0;
    switch (a[n]) {
    case '\0': *var = !*var; return 1;
    case '+': case '1': *var = 1; return 1;
    case '-': case '0': *var = 0; return 1;
    }
    return 0;
}

/* ---- the tables ---------------------------------------------------------- */

typedef struct IntOpt { const char *name; size_t off; } IntOpt;
typedef struct RealOpt { const char *name; size_t off; } RealOpt;

#define OFF(f) offsetof(TrcROpts, f)

static const IntOpt int_opts[] = {
    { "-x", OFF(xres) }, { "-y", OFF(yres) }, { "-ps", OFF(ps) },
    { "-dr", OFF(dr) }, { "-dp", OFF(dp) }, { "-ab", OFF(ab) },
    { "-ar", OFF(ar) }, { "-ad", OFF(ad) }, { "-as", OFF(as) },
    { "-aw", OFF(aw) }, { "-lr", OFF(lr) }, { "-t", OFF(nthreads) },
};
static const RealOpt real_opts[] = {
    { "-pa", OFF(pa) }, { "-pt", OFF(pt) }, { "-pj", OFF(pj) },
    { "-pm", OFF(pm) }, { "-pd", OFF(pd) }, { "-dt", OFF(dt) },
    { "-dc", OFF(dc) }, { "-dj", OFF(dj) }, { "-ds", OFF(ds) },
    { "-aa", OFF(aa) }, { "-lw", OFF(lw) }, { "-st", OFF(st) },
    { "-ss", OFF(ss) }, { "-mg", OFF(mg) }, { "-ms", OFF(ms) },
};
static const RealOpt color_opts[] = {
    { "-av", OFF(av) }, { "-me", OFF(me) }, { "-ma", OFF(ma) },
};

/* Options that change no ray, with their value types: accepted, dropped. */
static const struct { const char *name, *fmt; int renderer; } ignored[] = {
    { "-o", "s", TRC_RPICT }, { "-r", "s", TRC_RPICT }, { "-ro", "s", TRC_RPICT },
    { "-e", "s", -1 }, { "-f", "s", -1 }, { "-S", "i", TRC_RPICT },
    { "-P", "s", -1 }, { "-PP", "s", -1 }, { "-pR", "", TRC_RPICT },
    { "-pX", "", TRC_RPICT }, { "-pc", "ffffffff", TRC_RPICT }, { "-cs", "i", -1 },
    { "-cw", "ff", -1 }, { "-n", "i", TRC_RTRACE }, { "-h", "", TRC_RTRACE },
    { "-h+", "", TRC_RTRACE }, { "-h-", "", TRC_RTRACE },
};

static int is_rpict(const TrcROpts *o) { return o->renderer == TRC_RPICT; }

/* rpict-only pixel options are unknown to rtrace. */
static int renderer_has(const TrcROpts *o, const char *name)
{
    static const char *const pict_only[] = { "-x", "-y", "-ps", "-pt", "-pj", "-pa",
                                             "-pm", "-pd", "-t", NULL };
    if (is_rpict(o))
        return 1;
    for (int k = 0; pict_only[k]; k++)
        if (!strcmp(name, pict_only[k]))
            return !strcmp(name, "-x") || !strcmp(name, "-y");   /* rtrace groups output */
    return 1;
}

static int table_option(TrcROpts *o, int argc, char **argv, RcErr *err)
{
    int k;
    char *base = (char *)o;
    for (size_t i = 0; i < sizeof int_opts / sizeof *int_opts; i++) {
        if (!renderer_has(o, int_opts[i].name))
            continue;
        if ((k = takes(argc, argv, int_opts[i].name, "i", err)) != 0) {
            if (k > 0)
                *(int *)(base + int_opts[i].off) = atoi(argv[1]);
            return k;
        }
    }
    for (size_t i = 0; i < sizeof real_opts / sizeof *real_opts; i++) {
        if (!renderer_has(o, real_opts[i].name))
            continue;
        if ((k = takes(argc, argv, real_opts[i].name, "f", err)) != 0) {
            if (k > 0)
                *(double *)(base + real_opts[i].off) = atof(argv[1]);
            return k;
        }
    }
    for (size_t i = 0; i < sizeof color_opts / sizeof *color_opts; i++)
        if ((k = takes(argc, argv, color_opts[i].name, "fff", err)) != 0) {
            if (k > 0)
                for (int c = 0; c < 3; c++)
                    ((double *)(base + color_opts[i].off))[c] = atof(argv[1 + c]);
            return k;
        }
    return 0;
}

static int string_option(TrcROpts *o, int argc, char **argv, RcErr *err)
{
    int k;
    if ((k = takes(argc, argv, "-af", "s", err)) > 0) {
        if (strlen(argv[1]) >= sizeof o->af)
            return rc_fail(err, NULL, 0, "-af %s: file name too long", argv[1]);
        strcpy(o->af, argv[1]);
    } else if (k == 0 && is_rpict(o) && (k = takes(argc, argv, "-z", "s", err)) > 0) {
        o->zbuf = 1;
    } else if (k == 0 && (k = takes(argc, argv, "-vf", "s", err)) > 0) {
        if (trc_view_file(&o->view, argv[1], err) < 0)
            return -1;
    }
    return k;
}

static int bool_option(TrcROpts *o, char **argv)
{
    int w = 1;
    if (boolean(argv, "-dv", &o->dv) || boolean(argv, "-bv", &o->bv) ||
        boolean(argv, "-u", &o->urand) || boolean(argv, "-i", &o->irrad))
        return 1;
    if (!is_rpict(o) && boolean(argv, "-I", &o->irrad_point))
        return 1;
    if (boolean(argv, "-w", &w))        /* warnings: changes no ray */
        return 1;
    return 0;
}

int trc_ropts_option(TrcROpts *o, int argc, char **argv, RcErr *err)
{
    int k;
    if (argc < 1 || argv[0][0] != '-')
        return 0;
    if ((k = trc_view_option(&o->view, argc, argv, err)) != 0)
        return k;
    if ((k = table_option(o, argc, argv, err)) != 0)
        return k;
    if ((k = string_option(o, argc, argv, err)) != 0)
        return k;
    if (bool_option(o, argv))
        return 1;
    for (size_t i = 0; i < sizeof ignored / sizeof *ignored; i++)
        if (ignored[i].renderer < 0 || ignored[i].renderer == o->renderer)
            if ((k = takes(argc, argv, ignored[i].name, ignored[i].fmt, err)) != 0)
                return k;
    if ((k = trc_amblist_option(&o->amblist, argc, argv, err)) != 0)
        return k;               /* -ai -ae -aI -aE (ambset.c) */
    if (!is_rpict(o) && argv[0][1] == 'o')      /* rtrace output spec: no ray */
        return 1;
    if (!is_rpict(o) && argv[0][1] == 'f' && argv[0][2] && strchr("adf", argv[0][2]))
        return 1;   /* input/output formats: read by the caller from o->... later */
    return 0;
}

/* rpict's pixel aspect rule (Radiance's normaspect, §3.1): -pa 0 keeps
** both sizes; otherwise the axis that would make pixels wider than -pa
** shrinks. */
static void resolution(const TrcView *v, double *pa, int *x, int *y)
{
    double va = trc_view_aspect(v);
    if (*pa <= 1e-6)
        *pa = va * *x / *y;
    else if (va * *x > *pa * *y)
        *x = (int)(*y / va * *pa + 0.5);
    else
        *y = (int)(*x * va / *pa + 0.5);
}

int trc_ropts_finish(TrcROpts *o, RcErr *err)
{
    if (o->xres <= 0 || o->yres <= 0)
        return rc_fail(err, NULL, 0, "-x %d -y %d: resolution must be positive",
                       o->xres, o->yres);
    if (o->xres > 16384 || o->yres > 16384)
        return rc_fail(err, NULL, 0, "-x %d -y %d: resolution above 16384 is not supported",
                       o->xres, o->yres);
    if (o->ps < 1)
        o->ps = 1;
    if (o->ps > 16) {
        rc_warn(NULL, 0, "-ps %d: sample spacing too large, reduced to 16", o->ps);
        o->ps = 16;
    }
    if (o->lr <= 0 && o->lw <= 0)
        return rc_fail(err, NULL, 0, "-lr %d needs a positive -lw (Russian roulette)", o->lr);
    if (o->ad > (1 << 20) || o->as > (1 << 20))
        return rc_fail(err, NULL, 0, "-ad %d -as %d: at most %d samples", o->ad, o->as, 1 << 20);
    if (o->ab > 100 || o->ab < -100)
        return rc_fail(err, NULL, 0, "-ab %d: at most 100 bounces", o->ab);
    if (o->dr > 64)
        return rc_fail(err, NULL, 0, "-dr %d: at most 64 relay levels", o->dr);
    if (o->dp > (1 << 20))
        return rc_fail(err, NULL, 0, "-dp %d: at most %d pretest samples", o->dp, 1 << 20);
    if (trc_view_setup(&o->view, err) < 0)
        return -1;
    if (is_rpict(o))
        resolution(&o->view, &o->pa, &o->xres, &o->yres);
    return 0;
}
