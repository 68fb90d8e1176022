/*
** tree.c — an OctTree's life: creation, parameters, cube strings, free.
*/
#include <stdio.h>
#include <string.h>

#include "octree/octint.h"

void oct_params_default(OctParams *p)
{
    memset(p, 0, sizeof *p);
    p->objlim = 6;
    p->resolu = 16384;
}

OctTree *oct_tree_new(RcErr *err)
{
    OctTree *t = rc_calloc(1, sizeof *t);
    if (t == NULL) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    return t;
}

void oct_set_cubestr(OctTree *t)
{
    for (int i = 0; i < 3; i++)
        snprintf(t->cubestr[i], sizeof t->cubestr[i], "%.12g", t->org[i]);
    snprintf(t->cubestr[3], sizeof t->cubestr[3], "%.12g", t->size);
}

void oct_free(OctTree *t)
{
    if (t == NULL)
        return;
    rc_free(t->node);
    rc_free(t->set);
    for (int i = 0; i < t->nfiles; i++)
        rc_free(t->files[i]);
    rc_free(t->files);
    rc_free(t->header);
    if (t->cache)
        oct_cache_free(t->cache);
    if (t->scene)
        rad_scene_free(t->scene);
    rc_free(t);
}
