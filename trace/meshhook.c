/*
** meshhook.c — placeholders for mesh intersection (mesh.md §5).  Both are
** weak: the mesh engineer's strong definitions replace them at link time.
** Until then a mesh is never hit (trc_scene_new warns once per scene).
*/
#include "trace/trace.h"

__attribute__((weak))
int trc_mesh_hit(const TrcOct *o, int32_t idx, const OctInstance *inst,
                 TrcRay *r, TrcCount *cnt)
{
    (void)o; (void)idx; (void)inst; (void)r; (void)cnt;
    return 0;
}

__attribute__((weak))
int trc_mesh_supported(void)
{
    return 0;
}
