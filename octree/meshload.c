/*
** meshload.c — the hook through which the instance code (inst.c) loads
** the .rtm a mesh object names (mesh.md §4.2): the cube only for oconv
** (load 0), the whole mesh for the walk.
*/
#include <string.h>

#include "octree/meshint.h"
#include "octree/octint.h"

int oct_mesh_load(OctFile *f, const char *path, int load, RcErr *err)
{
    RtmMesh *m;
    if (load <= 0)
        return oct_mesh_read_cube(path, f->org, &f->size, NULL, err);
    if (!(m = oct_mesh_read(path, err)))
        return -1;
    if (f->mesh)
        oct_mesh_free(f->mesh);
    f->mesh = m;
    memcpy(f->org, m->tree.org, sizeof f->org);
    f->size = m->tree.size;
    return 0;
}
