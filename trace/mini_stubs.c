/*
** mini_stubs.c — weak stand-ins for the walk's scene functions, so the
** tree links while trace/scene.c is being written.  The real definitions
** replace these at link time; delete this file once they have landed.
*/
#include "trace/trace.h"

__attribute__((weak)) TrcScene *trc_scene_new(OctTree *oct, RcErr *err)
{
    (void)oct;
    rc_fail(err, NULL, 0, "the octree walk is not built yet");
    return NULL;
}

__attribute__((weak)) void trc_scene_free(TrcScene *s) { (void)s; }
__attribute__((weak)) const TrcOct *trc_scene_root(const TrcScene *s) { (void)s; return NULL; }
__attribute__((weak)) const RadScene *trc_oct_scene(const TrcOct *o) { (void)o; return NULL; }

__attribute__((weak)) int trc_trace(const TrcScene *s, TrcRay *r, TrcCount *cnt)
{
    (void)s; (void)r; (void)cnt;
    return 0;
}
