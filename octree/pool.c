/*
** pool.c — storage for nodes and sets without a malloc per node.
**
** All nodes of a tree are one array, all sets another (see octint.h for
** the block layout).  Building needs sets that grow one member at a time
** and nodes that are split and merged; both reuse freed blocks through
** free lists, so memory stays near what the final tree needs.
*/
#include <string.h>

#include "octree/octint.h"

#define REF_MAX 0x3fffffffu

static int set_class(int32_t count)
{
    int k = 1;
    while ((1 << k) < count + 1)
        k++;
    return k;
}

/* A block of 2^k words in t->set; ref or -1. */
static int64_t set_block(OctTree *t, OctPool *p, int k)
{
    size_t n = (size_t)1 << k;
    if (p->freeset[k]) {
        uint32_t ref = p->freeset[k] - 1;
        p->freeset[k] = (uint32_t)t->set[ref + 1];
        return ref;
    }
    if (t->nset + n > REF_MAX)
        return -1;
    if (rc_grow((void **)&t->set, &t->capset, t->nset + n, sizeof *t->set) < 0)
        return -1;
    t->nset += n;
    return (int64_t)(t->nset - n);
}

static void set_block_free(OctTree *t, OctPool *p, uint32_t ref, int k)
{
    t->set[ref + 1] = (int32_t)p->freeset[k];
    p->freeset[k] = ref + 1;
}

int64_t oct_set_new(OctTree *t, OctPool *p, int32_t obj)
{
    int64_t ref = set_block(t, p, 1);
    if (ref < 0)
        return -1;
    t->set[ref] = 1;
    t->set[ref + 1] = obj;
    return ref;
}

int64_t oct_set_insert(OctTree *t, OctPool *p, uint32_t ref, int32_t obj)
{
    int32_t n = t->set[ref];
    int k = set_class(n), k2 = set_class(n + 1);
    int32_t *s;
    int i;
    if (k2 != k) {
        int64_t nr = set_block(t, p, k2);
        if (nr < 0)
            return -1;
        memcpy(t->set + nr, t->set + ref, (size_t)(n + 1) * sizeof *t->set);
        set_block_free(t, p, ref, k);
        ref = (uint32_t)nr;
    }
    s = t->set + ref + 1;
    for (i = n; i > 0 && s[i - 1] > obj; i--)
        s[i] = s[i - 1];
    s[i] = obj;
    t->set[ref] = n + 1;
    return ref;
}

void oct_set_free(OctTree *t, OctPool *p, uint32_t ref)
{
    set_block_free(t, p, ref, set_class(t->set[ref]));
}

int64_t oct_nodes_new(OctTree *t, OctPool *p)
{
    int64_t first;
    if (p != NULL && p->freenode) {
        first = p->freenode - 1;
        p->freenode = t->node[first];
    } else {
        if (t->nnode + 8 > REF_MAX)
            return -1;
        if (rc_grow((void **)&t->node, &t->capnode, t->nnode + 8, sizeof *t->node) < 0)
            return -1;
        first = (int64_t)t->nnode;
        t->nnode += 8;
    }
    memset(t->node + first, 0, 8 * sizeof *t->node);
    return first;
}

void oct_nodes_free(OctTree *t, OctPool *p, uint32_t first)
{
    t->node[first] = p->freenode;
    p->freenode = first + 1;
}

int64_t oct_set_append(OctTree *t, const int32_t *members, int32_t count)
{
    size_t n = (size_t)count + 1;
    int64_t ref = (int64_t)t->nset;
    if (t->nset + n > REF_MAX)
        return -1;
    if (rc_grow((void **)&t->set, &t->capset, t->nset + n, sizeof *t->set) < 0)
        return -1;
    t->set[ref] = count;
    memcpy(t->set + ref + 1, members, (size_t)count * sizeof *members);
    t->nset += n;
    return ref;
}

/* ---- combine (spec §2.7) -------------------------------------------------- */

static int same_leaf(const OctTree *t, OctNode a, OctNode b)
{
    if (OCT_KIND(a) != OCT_KIND(b) || OCT_KIND(a) == OCT_TREE)
        return 0;
    if (OCT_KIND(a) == OCT_EMPTY || a == b)
        return 1;
    const int32_t *sa = t->set + OCT_REF(a), *sb = t->set + OCT_REF(b);
    return sa[0] == sb[0] && !memcmp(sa + 1, sb + 1, (size_t)sa[0] * sizeof *sa);
}

void oct_combine(OctTree *t, OctPool *p, uint32_t ni)
{
    OctNode n = t->node[ni];
    uint32_t c;
    int k;
    if (OCT_KIND(n) != OCT_TREE)
        return;
    c = OCT_REF(n);
    for (k = 0; k < 8; k++)
        oct_combine(t, p, c + k);
    for (k = 1; k < 8; k++)
        if (!same_leaf(t, t->node[c], t->node[c + k]))
            return;
    if (OCT_KIND(t->node[c]) == OCT_FULL)
        for (k = 1; k < 8; k++)
            if (t->node[c + k] != t->node[c])
                oct_set_free(t, p, OCT_REF(t->node[c + k]));
    t->node[ni] = t->node[c];
    oct_nodes_free(t, p, c);
}

/* ---- re-layout ------------------------------------------------------------ */

typedef struct Relay {
    OctTree *src;
    OctTree  dst;               /* only node/set arrays used */
    OctPool *pool;              /* NULL: exact sets; else growable blocks */
} Relay;

static int relay_node(Relay *r, OctNode n, OctNode *out)
{
    OctTree *s = r->src;
    if (OCT_KIND(n) == OCT_EMPTY) {
        *out = n;
    } else if (OCT_KIND(n) == OCT_FULL) {
        const int32_t *set = s->set + OCT_REF(n);
        int64_t ref;
        if (r->pool == NULL)
            ref = oct_set_append(&r->dst, set + 1, set[0]);
        else {
            int k = set_class(set[0]);
            ref = set_block(&r->dst, r->pool, k);
            if (ref >= 0)
                memcpy(r->dst.set + ref, set, (size_t)(set[0] + 1) * sizeof *set);
        }
        if (ref < 0)
            return -1;
        *out = OCT_MAKE(OCT_FULL, ref);
    } else {
        int64_t first = oct_nodes_new(&r->dst, NULL);
        uint32_t c = OCT_REF(n);
        if (first < 0)
            return -1;
        for (int k = 0; k < 8; k++) {
            OctNode child;
            if (relay_node(r, s->node[c + k], &child) < 0)
                return -1;
            r->dst.node[first + k] = child;
        }
        *out = OCT_MAKE(OCT_TREE, first);
    }
    return 0;
}

static int relayout(OctTree *t, OctPool *pool, RcErr *err)
{
    Relay r;
    OctNode root;
    memset(&r, 0, sizeof r);
    r.src = t;
    r.pool = pool;
    if (pool != NULL)
        memset(pool, 0, sizeof *pool);
    /* node[0] is the root: reserve it by hand, children follow. */
    if (rc_grow((void **)&r.dst.node, &r.dst.capnode, 1, sizeof *r.dst.node) < 0)
        goto oom;
    r.dst.nnode = 1;
    if (t->nnode == 0)
        root = OCT_MAKE(OCT_EMPTY, 0);
    else if (relay_node(&r, t->node[0], &root) < 0)
        goto oom;
    r.dst.node[0] = root;
    rc_free(t->node);
    rc_free(t->set);
    t->node = r.dst.node; t->nnode = r.dst.nnode; t->capnode = r.dst.capnode;
    t->set = r.dst.set; t->nset = r.dst.nset; t->capset = r.dst.capset;
    return 0;
oom:
    rc_free(r.dst.node);
    rc_free(r.dst.set);
    return rc_fail(err, NULL, 0, "memory limit reached (octree of %zu nodes)", t->nnode);
}

int oct_compact(OctTree *t, RcErr *err)
{
    return relayout(t, NULL, err);
}

int oct_make_growable(OctTree *t, OctPool *p, RcErr *err)
{
    return relayout(t, p, err);
}
