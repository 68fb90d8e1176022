/*
** leaves.c — visit every leaf of a tree with its depth, cube and set.
*/
#include "octree/octint.h"

static int visit(const OctTree *t, OctNode n, int depth, const double org[3], double size,
                 OctLeafFn fn, void *ctx)
{
    int rc;
    switch (OCT_KIND(n)) {
    case OCT_EMPTY:
        return fn(ctx, depth, org, size, NULL, 0);
    case OCT_FULL: {
        const int32_t *s = t->set + OCT_REF(n);
        return fn(ctx, depth, org, size, s + 1, s[0]);
    }
    default:
        for (int k = 0; k < 8; k++) {
            double co[3];
            oct_child_org(org, size, k, co);
            if ((rc = visit(t, t->node[OCT_REF(n) + k], depth + 1, co, size * 0.5, fn, ctx)))
                return rc;
        }
        return 0;
    }
}

int oct_leaves(const OctTree *t, OctLeafFn fn, void *ctx)
{
    if (t->nnode == 0)
        return 0;
    return visit(t, t->node[0], 0, t->org, t->size, fn, ctx);
}
