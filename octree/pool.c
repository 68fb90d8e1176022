/*
** pool.c — storage for nodes and sets without a malloc per node.
**
** All nodes of a tree are one array, all sets another.  Sets are interned:
** a set that occurs in many leaves (the usual case around instances, and
** for big objects crossing many cells) is stored once, with a reference
** count, and found again through a hash table.  So a tree of 5 million
** leaves over 28 instances needs a few kilobytes of sets, and "the same
** set" in combine (spec §2.7) is just the same reference.
**
** Set block at word b: set[b] = reference count, set[b+1] = count,
** set[b+2..] = members ascending; a FULL node's ref is b+1, so set[ref] is
** the count as octree.h promises.  Freed blocks go to free lists by size;
** freed 8-node blocks to a free list of their own.
*/
#include <string.h>

#include "octree/octint.h"

#define REF_MAX   0x3fffffffu

static uint32_t hash_members(const int32_t *m, int32_t n)
{
    uint32_t h = 2166136261u ^ (uint32_t)n;
    for (int32_t i = 0; i < n; i++) {
        h ^= (uint32_t)m[i];
        h *= 16777619u;
        h ^= h >> 15;
    }
    return h;
}

/* ---- hash table of interned sets ------------------------------------------ */

/* Slot j is hash[2j] (the entry: ref+1, 0 empty) and hash[2j+1] (the set's
** hash): a probe rejects most other sets without reading them, and growing
** needs no set read at all.  Linear probing, at most three quarters full;
** a deletion moves later entries of the run back (no tombstones), so the
** table is never rebuilt only to sweep them (leaves growing one member at a
** time free a set per insert).  It is kept small because on a virtual
** machine each new page costs microseconds: a table grown to 4 times the
** live sets made a quarter of oconv's page faults on office. */
static int hash_grow(OctPool *p)
{
    size_t ncap = p->hcap ? 2 * p->hcap : 1024;
    uint32_t *nh = rc_calloc(2 * ncap, sizeof *nh);
    if (nh == NULL)
        return -1;
    for (size_t i = 0; i < p->hcap; i++) {
        uint32_t e = p->hash[2 * i], h = p->hash[2 * i + 1];
        if (e == 0)
            continue;
        size_t j = h & (ncap - 1);
        while (nh[2 * j])
            j = (j + 1) & (ncap - 1);
        nh[2 * j] = e;
        nh[2 * j + 1] = h;
    }
    rc_free(p->hash);
    p->hash = nh;
    p->hcap = ncap;
    return 0;
}

/* Slot holding the set equal to m[0..n-1], or the empty slot to put it in. */
static size_t hash_find(const OctTree *t, const OctPool *p, const int32_t *m, int32_t n,
                        uint32_t h, int *found)
{
    size_t j = h & (p->hcap - 1);
    for (;; j = (j + 1) & (p->hcap - 1)) {
        uint32_t e = p->hash[2 * j];
        if (e == 0) {
            *found = 0;
            return j;
        }
        if (p->hash[2 * j + 1] != h)
            continue;
        const int32_t *s = t->set + (e - 1);
        if (s[0] == n && !memcmp(s + 1, m, (size_t)n * sizeof *m)) {
            *found = 1;
            return j;
        }
    }
}

/* Empty slot i: each later entry of the run whose home slot is not in
** (i, j] (cyclically) would no longer be found past the hole, so it moves
** into the hole, which moves on to where it was. */
static void hash_delete(OctPool *p, size_t i)
{
    size_t mask = p->hcap - 1, j = i;
    for (;;) {
        j = (j + 1) & mask;
        if (p->hash[2 * j] == 0)
            break;
        size_t home = p->hash[2 * j + 1] & mask;
        if (i <= j ? (home > i && home <= j) : (home > i || home <= j))
            continue;
        p->hash[2 * i] = p->hash[2 * j];
        p->hash[2 * i + 1] = p->hash[2 * j + 1];
        i = j;
    }
    p->hash[2 * i] = 0;
    p->hash[2 * i + 1] = 0;
}

/* ---- blocks ------------------------------------------------------------- */

static int64_t block_new(OctTree *t, OctPool *p, int32_t n)
{
    size_t words = (size_t)n + 2;
    if (p->freeset[n]) {
        uint32_t b = p->freeset[n] - 1;
        p->freeset[n] = (uint32_t)t->set[b];
        p->freewords -= words;
        return b;
    }
    if (t->nset + words > REF_MAX)
        return -1;
    if (rc_grow((void **)&t->set, &t->capset, t->nset + words, sizeof *t->set) < 0)
        return -1;
    t->nset += words;
    return (int64_t)(t->nset - words);
}

int64_t oct_set_intern(OctTree *t, OctPool *p, const int32_t *m, int32_t n)
{
    uint32_t h = hash_members(m, n);
    size_t j;
    int found;
    int64_t b;

    if (n < 1 || n > OCT_MAXSET)
        return -1;
    if ((p->hcount + 1) * 4 > p->hcap * 3 && hash_grow(p) < 0)
        return -1;
    j = hash_find(t, p, m, n, h, &found);
    if (found) {
        t->set[p->hash[2 * j] - 2]++;
        return p->hash[2 * j] - 1;
    }
    if ((b = block_new(t, p, n)) < 0)
        return -1;
    t->set[b] = 1;
    t->set[b + 1] = n;
    memcpy(t->set + b + 2, m, (size_t)n * sizeof *m);
    p->hash[2 * j] = (uint32_t)b + 2;
    p->hash[2 * j + 1] = h;
    p->hcount++;
    return b + 1;
}

void oct_set_free(OctTree *t, OctPool *p, uint32_t ref)
{
    int32_t n = t->set[ref];
    uint32_t b = ref - 1;
    int found;
    size_t j;

    if (--t->set[b] > 0)
        return;
    /* the slot holding exactly this block: no set comparisons needed */
    j = hash_members(t->set + ref + 1, n) & (p->hcap - 1);
    for (found = 0; p->hash[2 * j] != 0; j = (j + 1) & (p->hcap - 1))
        if (p->hash[2 * j] == ref + 1) {
            found = 1;
            break;
        }
    if (found) {
        hash_delete(p, j);
        p->hcount--;
    }
    t->set[b] = (int32_t)p->freeset[n];
    p->freeset[n] = b + 1;
    p->freewords += (size_t)n + 2;
}

int64_t oct_set_new(OctTree *t, OctPool *p, int32_t obj)
{
    return oct_set_intern(t, p, &obj, 1);
}

int64_t oct_set_insert(OctTree *t, OctPool *p, uint32_t ref, int32_t obj)
{
    int32_t m[OCT_MAXSET + 1], n = t->set[ref], i, k = 0;
    const int32_t *s = t->set + ref + 1;
    int64_t nr;
    for (i = 0; i < n && s[i] < obj; i++)
        m[k++] = s[i];
    m[k++] = obj;
    for (; i < n; i++)
        m[k++] = s[i];
    if ((nr = oct_set_intern(t, p, m, k)) < 0)
        return -1;
    oct_set_free(t, p, ref);
    return nr;
}

int64_t oct_nodes_new(OctTree *t, OctPool *p)
{
    int64_t first;
    if (p != NULL && p->freenode) {
        first = p->freenode - 1;
        p->freenode = t->node[first];
        p->nfreenode--;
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
    p->nfreenode++;
}

void oct_pool_free(OctPool *p)
{
    rc_free(p->hash);
    memset(p, 0, sizeof *p);
}

/* ---- combine (spec §2.7) -------------------------------------------------- */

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
    /* interned sets: equal contents is equal reference */
    if (OCT_KIND(t->node[c]) == OCT_TREE)
        return;
    for (k = 1; k < 8; k++)
        if (t->node[c + k] != t->node[c])
            return;
    if (OCT_KIND(t->node[c]) == OCT_FULL)
        for (k = 1; k < 8; k++)
            oct_set_free(t, p, OCT_REF(t->node[c]));
    t->node[ni] = t->node[c];
    oct_nodes_free(t, p, c);
}

/* ---- re-layout ------------------------------------------------------------ */

typedef struct Relay {
    OctTree *src;
    OctTree  dst;               /* only node/set arrays used */
    OctPool *pool;
} Relay;

static int relay_node(Relay *r, OctNode n, OctNode *out)
{
    OctTree *s = r->src;
    if (OCT_KIND(n) == OCT_EMPTY) {
        *out = n;
    } else if (OCT_KIND(n) == OCT_FULL) {
        const int32_t *set = s->set + OCT_REF(n);
        int64_t ref = oct_set_intern(&r->dst, r->pool, set + 1, set[0]);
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

int oct_relayout(OctTree *t, OctPool *pool, RcErr *err)
{
    Relay r;
    OctNode root;
    memset(&r, 0, sizeof r);
    r.src = t;
    r.pool = pool;
    oct_pool_free(pool);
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
    oct_pool_free(pool);
    return rc_fail(err, NULL, 0, "memory limit reached (octree of %zu nodes)", t->nnode);
}

int oct_compact(OctTree *t, OctPool *p, RcErr *err)
{
    size_t garbage = p->nfreenode * 8 + p->freewords;
    int rc = 0;
    if (garbage * 4 > t->nnode + t->nset)
        rc = oct_relayout(t, p, err);
    oct_pool_free(p);
    return rc;
}
