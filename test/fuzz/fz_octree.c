/* fz_octree.c — libFuzzer target: bytes as a .oct file (tree and frozen
** objects loaded; instance files resolve nowhere). */
#include <stdint.h>
#include <stddef.h>
#include <stdio.h>
#include <unistd.h>
#include "octree/octree.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    RadOptions opt = { 0 };
    OctTree *t = NULL;
    RcErr err;
    FILE *fp;
    if (!path[0])
        snprintf(path, sizeof path, "/tmp/fz_octree.%d.oct", (int)getpid());
    fp = fopen(path, "wb");
    if (fp == NULL)
        return 0;
    fwrite(data, 1, size, fp);
    fclose(fp);
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    opt.max_depth = 8;
    if (oct_read(&t, path, 2, &opt, &err) == 0)
        oct_free(t);
    return 0;
}
