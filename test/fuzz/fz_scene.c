/* fz_scene.c — libFuzzer target: scene text through the reader, with
** built-in !xform/!genbox lines allowed and shell commands refused; a
** small scene that reads is then put in an octree as oconv would. */
#include "octree/octree.h"
#include "test/fuzz/fzutil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    RadOptions opt = { 0 };
    RadScene *sc;
    OctParams p;
    OctTree *t = NULL;
    RcErr err;
    opt.max_depth = 8;
    opt.max_objects = 20000;     /* each object costs ~60 us under the sanitizers */
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    sc = rad_scene_new(&opt);
    if (sc == NULL)
        return 0;
    if (rad_read_text(sc, "fuzz.rad", "/nonexistent", (const char *)data, size, &err) < 0
        || sc->nobj > 2000) {
        rad_scene_free(sc);
        return 0;
    }
    oct_params_default(&p);
    p.resolu = 256;             /* as in fz_obj.c: keeps each run short */
    if (oct_build(&t, sc, &p, &err) == 0)
        oct_free(t);
    return 0;
}
