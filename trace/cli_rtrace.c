/*
** cli_rtrace.c — `raycost trace --rtrace [rtrace options] scene.oct < rays`:
** traces the rays Radiance's rtrace would trace for the same input, in
** order, with one ambient cache for the whole run, and reports them by kind
** as `raycost trace` does for rpict.
*/
#include "trace/trace.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
"usage: raycost trace --rtrace [rtrace options] [-s seed] [-q] [--json]\n"
"                     [--points FILE] scene.oct|scene.rad [< rays]\n"
"\n"
"Traces the rays Radiance's rtrace would trace for the input rays (one\n"
"'ox oy oz dx dy dz' a line, or binary with -ff/-fd; from --points FILE or\n"
"the standard input) and counts them by kind (primary, shadow, diffuse =\n"
"ambient, specular, transmitted) with the cells and tests each walk costs.\n"
"One ambient cache and one set of shadow caches serve the whole run, as in\n"
"one rtrace process.  rtrace's options and defaults:\n"
"  direct -dt .03 -dc .75 -dj 0 -ds .2 -dr 2 -dp 512 -dv+\n"
"  ambient -ab 0 -aa .1 -ar 256 -ad 1024 -as 512 -av 0 0 0 -aw 0 -af file\n"
"          -ai mod -ae mod -aI file -aE file (only / never these modifiers)\n"
"  rays   -lr -10 -lw 1e-4 -st .15 -ss 1 -i- -I- -u+ -bv+ -ld- -me/-ma/-mg/-ms\n"
"  input  -fa -ff -fd   -x N -y N (stop after N x N rays)\n"
"  -I  irradiance at each point (no walk for the input ray: one direct and\n"
"      one ambient computation for a Lambertian surface facing it)\n"
"  -o  only o d c L p N s w m M ~ outputs: rtrace only casts (one walk a ray)\n"
"Options that change no ray (-h -n -e -w -P ...) are accepted and ignored.\n"
"raycost's own:\n"
"  -s N   random seed (default 1)     -q  no warnings     --json  one JSON object\n"
"  --points FILE  read the rays from FILE instead of the standard input\n";

typedef struct Cli {
    TrcROpts    o;
    TrcRTOpts   rt;
    const char *scene, *points;
    int         json;
} Cli;

static int own_option(Cli *c, int argc, char **argv, int *i, RcErr *err)
{
    const char *a = argv[*i];
    int k = trc_common_option(argc, argv, i, &c->json, &c->o.seed, err);
    if (k != 0)
        return k;
    if (!strcmp(a, "--rtrace")) {
        /* the mode: already chosen */
    } else if (!strcmp(a, "--points")) {
        if (*i + 1 >= argc)
            return rc_fail(err, NULL, 0, "--points needs a file name");
        c->points = argv[++*i];
    } else {
        return 0;
    }
    return 1;
}

int trc_rtrace_args(TrcROpts *o, TrcRTOpts *rt, const char **scene, int argc, char **argv,
                    TrcOwnOptFn own, void *ctx, RcErr *err)
{
    if (trc_render_words(o, rt, scene, argc, argv, own, ctx, err) < 0 ||
        trc_rtopts_finish(rt, o, err) < 0)
        return -1;
    return trc_ropts_finish(o, err);
}

static int own_cb(void *ctx, int argc, char **argv, int *i, RcErr *err)
{
    return own_option(ctx, argc, argv, i, err);
}

static int parse(Cli *c, int argc, char **argv, RcErr *err)
{
    memset(c, 0, sizeof *c);
    return trc_rtrace_args(&c->o, &c->rt, &c->scene, argc, argv, own_cb, c, err);
}

static void report_json(FILE *fp, const Cli *c, const TrcRPResult *r)
{
    fprintf(fp, "{\"scene\": ");
    rc_json_fquote(fp, c->scene);
    fprintf(fp, ", \"renderer\": \"rtrace\", \"mode\": \"%s\", \"seed\": %llu, \"sources\": %d",
            c->rt.castonly ? "cast" : c->o.irrad_point ? "irradiance" : "radiance",
            (unsigned long long)c->o.seed, r->nsources);
    trc_result_json(fp, r, "input_rays");
    fprintf(fp, "}\n");
}

static void report_text(FILE *fp, const Cli *c, const TrcRPResult *r)
{
    fprintf(fp, "raycost trace: %s as rtrace traces %lld input ray%s (%s), %d light source%s\n",
            c->scene, (long long)r->samples, r->samples == 1 ? "" : "s",
            c->rt.castonly ? "cast only" : c->o.irrad_point ? "irradiance, -I" : "radiance",
            r->nsources, r->nsources == 1 ? "" : "s");
    trc_result_text(fp, r, NULL);
}

/* rtrace's ray count limit: -x X -y Y rays, or Y when X <= 1 (0: none). */
static long ray_limit(const TrcRTOpts *rt)
{
    return rt->xres > 1 ? (long)rt->xres * rt->yres : rt->yres;
}

static int trace_input(TrcRT *rt, const Cli *c, FILE *fp, const char *name, RcErr *err)
{
    double org[3], dir[3];
    long line = 1, left = ray_limit(&c->rt);
    int k;
    while ((k = trc_rt_read(fp, c->rt.inform, org, dir, &line, name, err)) > 0) {
        trc_rt_ray(rt, org, dir);
        if (left > 0 && !--left)
            break;
    }
    return k < 0 ? -1 : 0;
}

static int run(const Cli *c, RcErr *err)
{
    TrcScene *ts = NULL;
    TrcRT *rt = NULL;
    TrcRPResult res;
    FILE *fp = stdin;
    int rc = -1;
    OctTree *t = NULL;
    if (c->points && !(fp = fopen(c->points, c->rt.inform == 'a' ? "r" : "rb")))
        return rc_fail(err, c->points, 0, "cannot open the points");
    if (!(t = trc_load_octree(c->scene, err)))
        goto done;
    if (!(ts = trc_scene_new(t, err)) || !(rt = trc_rt_new(ts, &c->o, &c->rt, err)))
        goto done;
    if (trace_input(rt, c, fp, c->points ? c->points : "<stdin>", err) < 0)
        goto done;
    trc_rt_result(rt, &res);
    rc = trc_rt_free(rt, err);
    rt = NULL;
    if (rc < 0)
        goto done;
    if (c->json)
        report_json(stdout, c, &res);
    else
        report_text(stdout, c, &res);
done:
    if (rt) {
        RcErr e2 = { 0 };
        trc_rt_free(rt, &e2);
    }
    if (fp != stdin)
        fclose(fp);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

int trc_rtrace_main(int argc, char **argv)
{
    Cli c;
    RcErr err = { 0 };
    if (trc_usage_shown(argc, argv, usage_text))
        return 0;
    if (parse(&c, argc, argv, &err) < 0 || run(&c, &err) < 0)
        return trc_command_failed("raycost trace", &err);
    return 0;
}
