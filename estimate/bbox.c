/*
** bbox.c — the bounding box of each object, as issue 5 defines it.
**
** polygon: its vertices; sphere/bubble: centre ± radius; cone, cup,
** cylinder, tube: the exact box of the two end disks (along axis k a disk
** of radius r and unit normal a reaches r·sqrt(1 − a_k²) from its
** centre); ring: its outer disk; instance and mesh: the 8 corners of the
** instanced octree's (mesh's) cube mapped through the forward transform.
** Everything else (modifiers, sources, rejected surfaces) has no box.
*/
#include <math.h>
#include <string.h>

#include "estimate/estimate.h"

static void box_point(EstBox *b, const double p[3])
{
    for (int k = 0; k < 3; k++) {
        if (p[k] < b->lo[k]) b->lo[k] = p[k];
        if (p[k] > b->hi[k]) b->hi[k] = p[k];
    }
}

static void box_disk(EstBox *b, const double c[3], const double ad[3], double r)
{
    for (int k = 0; k < 3; k++) {
        double e = 1.0 - ad[k] * ad[k];
        e = r * sqrt(e > 0 ? e : 0.0);
        if (c[k] - e < b->lo[k]) b->lo[k] = c[k] - e;
        if (c[k] + e > b->hi[k]) b->hi[k] = c[k] + e;
    }
}

static int box_instance(OctTree *t, int32_t i, EstBox *b, RcErr *err)
{
    const OctInstance *in = oct_instance(t, i, 0, err);
    if (in == NULL)
        return -1;
    for (int c = 0; c < 8; c++) {
        double p[3], q[3];
        for (int k = 0; k < 3; k++)
            p[k] = in->org[k] + ((c >> k & 1) ? in->size : 0.0);
        rad_xf_point(&in->fwd, p, q);
        box_point(b, q);
    }
    return 0;
}

int est_object_box(OctTree *t, int32_t i, EstBox *b, RcErr *err)
{
    RadScene *sc = t->scene;
    const RadObj *o;
    int ok;

    est_box_empty(b);
    if (sc == NULL || i < 0 || i >= sc->nobj || !rad_in_tree(sc->obj[i].type))
        return 0;
    ok = rad_prepare(sc, i, err);
    if (ok < 0)
        return -1;
    if (ok == 0)
        return 0;
    o = &sc->obj[i];                /* rad_prepare may have changed its type */
    switch (o->type) {
    case RAD_POLYGON: {
        const RadFace *f = rad_face(sc, i);
        if (f)
            for (int v = 0; v < f->nv; v++)
                box_point(b, f->v + 3 * v);
        return 0;
    }
    case RAD_SPHERE: case RAD_BUBBLE: {
        double r = fabs(o->fargs[3]);
        for (int k = 0; k < 3; k++) {
            b->lo[k] = o->fargs[k] - r;
            b->hi[k] = o->fargs[k] + r;
        }
        return 0;
    }
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: {
        const RadCone *c = rad_cone(sc, i);
        if (c) {
            box_disk(b, c->p0, c->ad, c->r0);
            box_disk(b, c->p1, c->ad, c->r1);
        }
        return 0;
    }
    case RAD_RING: {
        const RadCone *c = rad_cone(sc, i);
        if (c)
            box_disk(b, c->p0, c->ad, c->r1);
        return 0;
    }
    case RAD_INSTANCE: case RAD_MESH:
        return box_instance(t, i, b, err);
    }
    return 0;
}

int est_object_boxes(OctTree *t, EstBox **out, RcErr *err)
{
    int32_t n = t->scene ? t->scene->nobj : 0;
    EstBox *b = rc_alloc((size_t)(n > 0 ? n : 1) * sizeof *b);
    *out = NULL;
    if (b == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached (%ld object boxes)", (long)n);
    for (int32_t i = 0; i < n; i++)
        if (est_object_box(t, i, &b[i], err) < 0) {
            rc_free(b);
            return -1;
        }
    *out = b;
    return 0;
}
