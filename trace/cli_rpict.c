/*
** cli_rpict.c — `raycost trace [rpict options] scene.oct`: the verification
** pass.  Traces the rays rpict would trace for the same options (rpict's
** defaults are ours), every one through the Radiance-exact walk, and
** reports them by kind with cells and tests per ray and the ambient
** cache's records and lookups.  `--mini` hands over to the mini tracer.
*/
#include "trace/trace.h"
#include "trace/scale.h"     /* trc_mpi_render: set in the MPI build */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
"usage: raycost trace [rpict options] [-s seed] [-q] [--json] [-o out.hdr]\n"
"                     [--cost-image cost.png] scene.oct|scene.rad\n"
"       raycost trace --mini ...   (the mini tracer: raycost trace --mini -h)\n"
"       raycost trace --rtrace ... (rays as rtrace traces them: --rtrace -h)\n"
"\n"
"Traces the rays Radiance's rpict would trace for the same command line and\n"
"counts them by kind (primary, shadow, diffuse = ambient, specular,\n"
"transmitted) with the cells, full cells and intersection tests each walk\n"
"costs.  rpict's options and defaults:\n"
"  view   -vt? -vp -vd -vu -vh -vv -vs -vl -vo -va -vf file\n"
"  image  -x 512 -y 512 -pa 1   -ps 4 -pt .05 -pj .67   -z file (depth test)\n"
"  direct -dt .05 -dc .5 -dj 0 -ds .25 -dr 1 -dp 512 -dv+\n"
"  ambient -ab 0 -aa .2 -ar 64 -ad 512 -as 128 -av 0 0 0 -aw 0 -af file\n"
"          -ai mod -ae mod -aI file -aE file (only / never these modifiers)\n"
"  rays   -lr 7 -lw 1e-4 -st .15 -ss 1 -i- -u- -bv+ -me/-ma 0 0 0 -mg 0 -ms 0\n"
"Options that change no ray (-t -e -o -r -ro -w -S -P -pR -pX -pc ...) are\n"
"accepted and ignored.  raycost's own:\n"
"  -s N   random seed (default 1): same seed, same counts and picture\n"
"  -q     no warnings about the scene      --json  one JSON object\n"
"  -o F   the picture (.hdr/.pic/.unf, .ppm, .png)\n"
"  --cost-image F  per pixel, the cells and tests its rays cost\n"
"The render is sequential, as rpict's is: the ambient cache depends on the\n"
"order of the pixels (docs/trace.md).\n";

typedef struct Cli {
    TrcROpts    o;
    const char *scene, *out, *costimg;
    int         json;
} Cli;

static int own_option(Cli *c, int argc, char **argv, int *i, RcErr *err)
{
    const char *a = argv[*i];
    int k = trc_common_option(argc, argv, i, &c->json, &c->o.seed, err);
    if (k != 0)
        return k;
    if (!strcmp(a, "-o") || !strcmp(a, "--cost-image")) {
        if (*i + 1 >= argc)
            return rc_fail(err, NULL, 0, "%s needs a file name", a);
        *(!strcmp(a, "-o") ? &c->out : &c->costimg) = argv[++*i];
    } else {
        return 0;
    }
    return 1;
}

static int own_cb(void *ctx, int argc, char **argv, int *i, RcErr *err)
{
    return own_option(ctx, argc, argv, i, err);
}

static int parse(Cli *c, int argc, char **argv, RcErr *err)
{
    memset(c, 0, sizeof *c);
    if (trc_render_words(&c->o, NULL, &c->scene, argc, argv, own_cb, c, err) < 0)
        return -1;
    if (c->out && !trc_image_type_known(c->out))
        return rc_fail(err, c->out, 0, "unknown image type (use .hdr, .pic, .unf, .ppm or .png)");
    return trc_ropts_finish(&c->o, err);
}

static void report_json(FILE *fp, const Cli *c, const TrcRPResult *r, const TrcCostScale *cs)
{
    fprintf(fp, "{\"scene\": ");
    rc_json_fquote(fp, c->scene);
    fprintf(fp, ", \"renderer\": \"rpict\", \"xres\": %d, \"yres\": %d, \"seed\": %llu, "
            "\"sources\": %d", c->o.xres, c->o.yres, (unsigned long long)c->o.seed, r->nsources);
    trc_result_json(fp, r, "pixel_samples");
    if (cs) {
        RcBuf b = { 0 };
        trc_cost_scale_json(&b, cs);
        fprintf(fp, ",\n \"cost_image\": %s", b.s ? b.s : "null");
        rc_buf_free(&b);
    }
    fprintf(fp, "}\n");
}

static void report_text(FILE *fp, const Cli *c, const TrcRPResult *r)
{
    fprintf(fp, "raycost trace: %s as rpict renders it, %d x %d pixels, %d light source%s\n",
            c->scene, c->o.xres, c->o.yres, r->nsources, r->nsources == 1 ? "" : "s");
    trc_result_text(fp, r, "pixel samples");
}

static int run(const Cli *c, int argc, char **argv, RcErr *err)
{
    TrcImage img = { 0, 0, NULL };
    TrcRPResult res;
    TrcScene *ts = NULL;
    float *cost = NULL;
    int rc = -1;
    OctTree *t = trc_load_octree(c->scene, err);
    if (!t)
        return -1;
    if (!(ts = trc_scene_new(t, err)))
        goto done;
    if (c->costimg &&
        !(cost = rc_alloc(sizeof(float) * (size_t)c->o.xres * (size_t)c->o.yres))) {
        rc_fail(err, NULL, 0, "out of memory");
        goto done;
    }
    if (trc_rpict_render(ts, &c->o, &img, cost, &res, err) < 0)
        goto done;
    if (c->out) {
        RcBuf cmd = { 0 };
        trc_command_line(&cmd, argc, argv);
        rc = trc_image_write(&img, c->out, &c->o.view, cmd.s, 0, err);
        rc_buf_free(&cmd);
        if (rc < 0)
            goto done;
        rc = -1;
    }
    TrcCostScale scale;
    if (c->costimg) {
        RcBuf cmd = { 0 };
        rc_buf_puts(&cmd, "raycost trace --cost-image");
        rc = trc_cost_image_write(cost, c->o.xres, c->o.yres, c->costimg, cmd.s, &scale, err);
        rc_buf_free(&cmd);
        if (rc < 0)
            goto done;
        rc = -1;
    }
    if (c->json)
        report_json(stdout, c, &res, c->costimg ? &scale : NULL);
    else
        report_text(stdout, c, &res);
    rc = 0;
done:
    rc_free(cost);
    trc_image_free(&img);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

int cmd_trace_main(int argc, char **argv)
{
    Cli c;
    RcErr err = { 0 };
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--mini"))
            return trc_mini_main(argc, argv);
        else if (!strcmp(argv[i], "--rtrace"))
            return trc_rtrace_main(argc, argv);     /* cli_rtrace.c */
    if (trc_usage_shown(argc, argv, usage_text))
        return 0;
    if (trc_mpi_render) {       /* rpict's policy is sequential: nothing to share out */
        fprintf(stderr, "raycost trace: the MPI build renders with the mini tracer only "
                "(add --mini)\n");
        return 1;
    }
    if (parse(&c, argc, argv, &err) < 0 || run(&c, argc, argv, &err) < 0)
        return trc_command_failed("raycost trace", &err);
    return 0;
}
