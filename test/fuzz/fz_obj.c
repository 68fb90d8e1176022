/* fz_obj.c — libFuzzer target: Wavefront OBJ text through obj2mesh's
** pipeline in memory (reader, cube, mesh octree, patches, validation,
** .rtm writer), then the written .rtm read back. */
#include <string.h>
#include "octree/meshint.h"
#include "test/fuzz/fzutil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[128];
    MeshBuild mb;
    RcErr err;
    FILE *fp;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    if (!path[0])                       /* scratch name, removed at exit */
        snprintf(path, sizeof path, "%s", fz_tmpfile("obj", NULL, 0));
    mesh_build_init(&mb);
    /* -r 64, not 16384: coincident triangles split down to the
    ** resolution, work growing as its square (as in Radiance); 16384
    ** makes such inputs take seconds under the sanitizers. */
    mb.resolu = 64;
    if (mesh_read_obj(&mb, "fuzz.obj", (const char *)data, size, &err) == 0
        && mb.ntri > 0 && mesh_bounds(&mb, &err) == 0
        && (fp = fopen(path, "wb")) != NULL) {
        int ok = mesh_write_header(fp, "obj2mesh fuzz.obj", &err) == 0
                 && mesh_make_octree(&mb, &err) == 0
                 && mesh_make_patches(&mb, &err) == 0
                 && mesh_validate(&mb, &err) == 0
                 && mesh_write_body(&mb, fp, &err) == 0;
        if (fclose(fp) == 0 && ok) {
            RtmMesh *m = oct_mesh_read(path, &err);
            if (m == NULL)
                __builtin_trap();       /* we cannot read what we wrote */
            oct_mesh_free(m);
        }
    }
    mesh_build_free(&mb);
    return 0;
}
