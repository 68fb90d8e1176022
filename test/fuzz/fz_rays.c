/* fz_rays.c — libFuzzer target: the ray lines of `raycost rays`, through
** the real command (cmd_rays_main) with the input as standard input, on
** a small octree of every primitive and an instance, built once. */
#include <stdio.h>
#include <string.h>
#include "octree/octree.h"
#include "test/fuzz/fzutil.h"

int cmd_rays_main(int argc, char **argv);

static const char inner_rad[] =
    "void plastic red 0 0 5 .8 .2 .2 0 0\n"
    "red sphere s1 0 0 4 0 0 0 1\n"
    "red polygon p1 0 0 12 -5 -5 -1  5 -5 -1  5 5 -1  -5 5 -1\n"
    "red cone c1 0 0 8 2 0 0 2 0 1 .5 .2\n"
    "red cylinder cy 0 0 7 -2 0 0 -2 0 1 .4\n"
    "red tube tb 0 0 7 0 2 0 0 2 1 .3\n"
    "red cup cp 0 0 8 0 -2 0 0 -2 1 .3 .5\n"
    "red ring r1 0 0 8 0 0 2 0 0 1 .1 .6\n"
    "red bubble b1 0 0 4 1 1 1 .3\n"
    "void light lt 0 0 3 10 10 10\n"
    "lt source src 0 0 4 0 0 1 5\n";

static char inner[128], outer[128];

static void cleanup(void)
{
    unlink(inner);
    unlink(outer);
}

/* Build scene text into a frozen octree file; 0 on success. */
static int make_oct(const char *text, const char *path)
{
    RcErr err;
    RadScene *sc = rad_scene_new(NULL);
    OctParams p;
    OctTree *t = NULL;
    FILE *fp;
    int rc;
    if (!sc || rad_read_text(sc, "fuzz.rad", ".", text, strlen(text), &err) < 0) {
        fprintf(stderr, "fz_rays: %s\n", err.msg);
        rad_scene_free(sc);
        return -1;
    }
    oct_params_default(&p);
    p.frozen = 1;
    p.objlim = 2;
    if (oct_build(&t, sc, &p, &err) < 0) {
        fprintf(stderr, "fz_rays: %s\n", err.msg);
        return -1;
    }
    if ((fp = fopen(path, "wb")) == NULL) {
        oct_free(t);
        return -1;
    }
    rc = oct_write(t, fp, "fz_rays", &err);
    oct_free(t);
    return fclose(fp) || rc ? -1 : 0;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    char text[2048];
    (void)argc; (void)argv;
    snprintf(inner, sizeof inner, "%s/fz_rays_in.%d.oct", fz_dir(), (int)getpid());
    snprintf(outer, sizeof outer, "%s/fz_rays.%d.oct", fz_dir(), (int)getpid());
    snprintf(text, sizeof text, "%s"
             "void instance i1 5 %s -t 6 0 0 0 0\n"
             "void instance i2 5 %s -rz 45 -s .5 0 0\n",
             inner_rad, inner, inner);
    if (make_oct(inner_rad, inner) || make_oct(text, outer)) {
        fprintf(stderr, "fz_rays: cannot build the test octrees\n");
        return 1;
    }
    atexit(cleanup);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *argv[] = { "rays", "-on", outer, NULL };
    FILE *in, *save;
    FzQuiet q;
    if (size == 0)
        return 0;
    if ((in = fmemopen((void *)data, size, "r")) == NULL)
        return 0;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    save = stdin;
    stdin = in;
    fz_quiet_begin(&q);
    (void)cmd_rays_main(3, argv);
    fz_quiet_end(&q);
    stdin = save;
    fclose(in);
    return 0;
}
