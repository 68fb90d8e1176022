/* fz_rtm.c — libFuzzer target: bytes as a .rtm mesh file: the full reader
** (every triangle and vertex visited), then a scene with the mesh in it
** built as oconv does (cube only) and rays traced through it (the walk
** loads the whole mesh again). */
#include <string.h>
#include "trace/trace.h"
#include "test/fuzz/fzutil.h"

static int visit(void *ctx, int32_t id, const int32_t vid[3], int32_t mat)
{
    const RtmMesh *m = ctx;
    double p[3], n[3], uv[2];
    int32_t v2[3], m2;
    (void)mat;
    for (int i = 0; i < 3; i++)
        (void)oct_mesh_vertex(m, vid[i], p, n, uv);
    (void)oct_mesh_tri(m, id, v2, &m2);
    return 0;
}

static void trace_mesh(const char *path)
{
    char text[512];
    RcErr err;
    RadScene *sc = rad_scene_new(NULL);
    OctParams p;
    OctTree *t = NULL;
    TrcScene *ts;
    snprintf(text, sizeof text,
             "void plastic m 0 0 5 .5 .5 .5 0 0\n"
             "m mesh me 1 %s 0 0\n"
             "m mesh me2 5 %s -rx 30 -s 2 0 0\n", path, path);
    if (!sc || rad_read_text(sc, "fuzz.rad", ".", text, strlen(text), &err) < 0) {
        rad_scene_free(sc);
        return;
    }
    oct_params_default(&p);
    if (oct_build(&t, sc, &p, &err) < 0)
        return;
    if ((ts = trc_scene_new(t, &err)) != NULL) {
        fz_trace_cube(ts, t->org, t->size);
        trc_scene_free(ts);
    }
    oct_free(t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path;
    RtmMesh *m;
    RcErr err;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    if ((path = fz_tmpfile("rtm", data, size)) == NULL)
        return 0;
    if ((m = oct_mesh_read(path, &err)) != NULL) {
        (void)oct_mesh_triangles(m, visit, m);
        oct_mesh_free(m);
        trace_mesh(path);
    }
    return 0;
}
