/* fz_octree.c — libFuzzer target: bytes as a .oct file (tree and frozen
** objects loaded; instance files resolve nowhere), then, if it loads, the
** walk's scene made from it and a few rays traced through it, and the
** estimate of it made. */
#include "trace/trace.h"
#include "estimate/estimate.h"
#include "test/fuzz/fzutil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    RadOptions opt = { 0 };
    OctTree *t = NULL;
    TrcScene *ts;
    RcErr err;
    const char *path;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    opt.max_depth = 8;
    if ((path = fz_tmpfile("octree", data, size)) == NULL)
        return 0;
    if (oct_read(&t, path, 2, &opt, &err) == 0) {
        if ((ts = trc_scene_new(t, &err)) != NULL) {
            fz_trace_cube(ts, t->org, t->size);
            trc_scene_free(ts);
        }
        if (t->nnode < 100000) {
            EstOptions eo;
            EstResult *r = calloc(1, sizeof *r);
            est_options_default(&eo);
            if (r)
                (void)est_run(t, &eo, r, &err);
            free(r);
        }
        oct_free(t);
    }
    return 0;
}
