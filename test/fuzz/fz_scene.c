/* fz_scene.c — libFuzzer target: scene text through the reader, with
** built-in !xform/!genbox lines allowed and shell commands refused. */
#include <stdint.h>
#include <stddef.h>
#include "rad/rad.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    RadOptions opt = { 0 };
    RadScene *sc;
    RcErr err;
    opt.max_depth = 8;
    opt.max_objects = 100000;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    sc = rad_scene_new(&opt);
    if (sc == NULL)
        return 0;
    (void)rad_read_text(sc, "fuzz.rad", "/nonexistent", (const char *)data, size, &err);
    rad_scene_free(sc);
    return 0;
}
