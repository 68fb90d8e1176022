/*
** leafwork.c — the walk's work counted per leaf of the main octree, for
** comparing the cost map's predicted loads with what rays really do
** (issue 11).  It changes nothing in the walk: it gives trc_localhit a
** copy of the tree in which every leaf is FULL and its set ends with a
** tag, an id past every object's, unique to the leaf.  The tag is never
** in the checked set before, so the set callback is called in every
** leaf with the tag last: that says which leaf the walk is in.
**
** What the tag changes is undone in the callback: the tag's test and,
** for a leaf that was empty, its full-cell count are taken back; the
** checked set keeps the same real ids (tags sort after them, so
** truncation drops tags first); and a leaf that was empty must end the
** walk only where Radiance's empty leaf would (aft plane inside it), not
** where a full one would (best hit inside it) — ray.robj, which the walk
** reads right after the callback, is set to get that answer and put back
** at the next callback or at the end.
*/
#include <string.h>

#include "trace/scale.h"
#include "trace/trcint.h"

struct TrcLeafWork {
    const TrcOct *root;
    TrcTree  tree;              /* the tagged copy */
    OctNode *node;
    int32_t *set;
    int32_t  base;              /* tag of leaf 0 */
    long     nleaves;
    uint8_t *was_empty;
    double  (*org)[4];          /* leaf cube: x y z size */
};

typedef struct Build {
    TrcLeafWork   *lw;
    const TrcTree *src;
    size_t         nset, capset, capleaf, caporg, visited, nnode;
    RcErr         *err;
} Build;

static int add_leaf(Build *b, uint32_t node, const int32_t *ids, int n,
                    const double org[3], double size)
{
    TrcLeafWork *lw = b->lw;
    long i = lw->nleaves;
    if ((long)lw->base + i >= INT32_MAX)
        return rc_fail(b->err, NULL, 0, "leaf work: too many leaves");
    if (rc_grow((void **)&lw->set, &b->capset, b->nset + (size_t)n + 2, sizeof *lw->set) < 0
        || rc_grow((void **)&lw->was_empty, &b->capleaf, (size_t)i + 1, 1) < 0
        || rc_grow((void **)&lw->org, &b->caporg, (size_t)i + 1, sizeof *lw->org) < 0)
        return rc_fail(b->err, NULL, 0, "memory limit reached (leaf work)");
    lw->node[node] = OCT_MAKE(OCT_FULL, b->nset);
    lw->set[b->nset] = n + 1;
    if (n > 0)
        memcpy(lw->set + b->nset + 1, ids, (size_t)n * sizeof *ids);
    lw->set[b->nset + 1 + n] = lw->base + (int32_t)i;
    b->nset += (size_t)n + 2;
    lw->was_empty[i] = n == 0;
    memcpy(lw->org[i], org, 3 * sizeof *org);
    lw->org[i][3] = size;
    lw->nleaves++;
    return 0;
}

/* Children 0..7 in order, as oct_leaves and the cost map go. */
static int visit(Build *b, uint32_t node, int h, const double org[3], double size)
{
    OctNode nd = b->src->node[node];
    uint32_t ref = OCT_REF(nd);
    if (++b->visited > b->nnode || h > OCT_MAXDEPTH)
        return rc_fail(b->err, NULL, 0, "leaf work: malformed octree");
    if (OCT_KIND(nd) == OCT_EMPTY)
        return add_leaf(b, node, NULL, 0, org, size);
    if (OCT_KIND(nd) == OCT_FULL)
        return add_leaf(b, node, b->src->set + ref + 1, b->src->set[ref], org, size);
    if (ref <= node || (size_t)ref + 8 > b->nnode)
        return rc_fail(b->err, NULL, 0, "leaf work: malformed octree");
    for (int k = 0; k < 8; k++) {
        double h2 = size * 0.5, co[3];
        for (int a = 0; a < 3; a++)
            co[a] = (k >> a & 1) ? org[a] + h2 : org[a];
        if (visit(b, ref + (uint32_t)k, h + 1, co, h2) < 0)
            return -1;
    }
    return 0;
}

TrcLeafWork *trc_leafwork_new(const TrcScene *s, RcErr *err)
{
    const TrcOct *root = trc_scene_root(s);
    const OctTree *t = trc_oct_tree(root);
    TrcLeafWork *lw = rc_calloc(1, sizeof *lw);
    Build b = { lw, &root->walk, 0, 0, 0, 0, 0, t->nnode, err };
    if (!lw || !(lw->node = rc_alloc((t->nnode ? t->nnode : 1) * sizeof *lw->node))) {
        rc_free(lw);
        rc_fail(err, NULL, 0, "memory limit reached (leaf work)");
        return NULL;
    }
    lw->root = root;
    memcpy(lw->node, root->walk.node, t->nnode * sizeof *lw->node);
    lw->base = t->nobj > root->nobj ? t->nobj : root->nobj;
    for (size_t i = 0; i < t->nset; i++)    /* past every id in any set */
        if (t->set[i] >= lw->base && t->set[i] < INT32_MAX)
            lw->base = t->set[i] + 1;
    if (t->nnode == 0 || visit(&b, 0, 0, root->walk.org, root->walk.size) < 0) {
        if (t->nnode == 0)
            rc_fail(err, NULL, 0, "leaf work: empty octree");
        trc_leafwork_free(lw);
        return NULL;
    }
    lw->tree = root->walk;
    lw->tree.node = lw->node;
    lw->tree.set = lw->set;
    return lw;
}

void trc_leafwork_free(TrcLeafWork *lw)
{
    if (!lw)
        return;
    rc_free(lw->node);
    rc_free(lw->set);
    rc_free(lw->was_empty);
    rc_free(lw->org);
    rc_free(lw);
}

long trc_leafwork_nleaves(const TrcLeafWork *lw)
{
    return lw->nleaves;
}

int trc_leaftally_init(TrcLeafTally *t, const TrcLeafWork *lw, RcErr *err)
{
    t->cells = rc_calloc((size_t)lw->nleaves, sizeof *t->cells);
    t->tests = rc_calloc((size_t)lw->nleaves, sizeof *t->tests);
    t->lost = 0;
    if (!t->cells || !t->tests) {
        trc_leaftally_free(t);
        return rc_fail(err, NULL, 0, "memory limit reached (leaf tally)");
    }
    return 0;
}

void trc_leaftally_free(TrcLeafTally *t)
{
    rc_free(t->cells);
    rc_free(t->tests);
    t->cells = t->tests = NULL;
}

/* ---- the walk ------------------------------------------------------------- */

typedef struct Ctx {
    const TrcLeafWork *lw;
    TrcLeafTally *tally;
    int64_t  counted;           /* cells + tests put in a leaf this ray */
    int32_t  saved;             /* the real robj while it is bent */
    int      bent;
} Ctx;

static int incube(const double c[4], const double p[3])
{
    for (int i = 0; i < 3; i++)
        if (p[i] < c[i] || p[i] >= c[i] + c[3])
            return 0;
    return 1;
}

static void tagged_setfn(void *vctx, TrcRay *r, const int32_t *ids, int n, TrcCount *cnt)
{
    Ctx *c = vctx;
    const TrcLeafWork *lw = c->lw;
    long leaf;
    if (c->bent) {
        r->robj = c->saved;
        c->bent = 0;
    }
    if (ids[n - 1] < lw->base) {        /* a full set left no room for the tag */
        trc_oct_setfn((void *)lw->root, r, ids, n, cnt);
        return;
    }
    leaf = ids[n - 1] - lw->base;
    n--;
    cnt->tests--;
    if (lw->was_empty[leaf]) {
        cnt->fullcells--;
        c->saved = r->robj;
        c->bent = 1;
        r->robj = r->aft && incube(lw->org[leaf], r->rop) ? 0 : -1;
        c->tally->cells[leaf]++;
        c->counted++;
        return;
    }
    long c0 = cnt->cells, t0 = cnt->tests;
    if (n > 0)
        trc_oct_setfn((void *)lw->root, r, ids, n, cnt);
    c->tally->cells[leaf] += 1 + (cnt->cells - c0);
    c->tally->tests[leaf] += n + (cnt->tests - t0);
    c->counted += 1 + (cnt->cells - c0) + n + (cnt->tests - t0);
}

int trc_leafwork_trace(const TrcLeafWork *lw, TrcRay *r, TrcCount *cnt, TrcLeafTally *tally)
{
    Ctx c = { lw, tally, 0, -1, 0 };
    long c0 = cnt->cells, t0 = cnt->tests;
    trc_localhit(&lw->tree, r, tagged_setfn, &c, cnt);
    if (c.bent)
        r->robj = c.saved;
    tally->lost += (cnt->cells - c0) + (cnt->tests - t0) - c.counted;
    return !r->aft && (r->ro.oct != NULL || r->robj >= 0);
}
