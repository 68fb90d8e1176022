/*
** t_setpool.c — the interned sets of octree/pool.c against a plain model:
** random interns and frees of sets drawn from a few members (so that the
** same set comes back often), about 740 of them live in a table of 1024
** slots (so runs grow long and wrap around the end, and deletions move
** entries back across it), checking that an equal set always
** gives the reference already held, a new one gets its own, and the stored
** members are what was asked for.
*/
#include "test/tst.h"
#include "octree/octint.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define NMODEL 1024
#define TARGET 740               /* live sets: the table of 1024 slots 72% full */

typedef struct Held {
    int32_t m[4], n;
    int64_t ref;
    int     count;              /* references held; 0 = slot unused */
} Held;

static uint64_t seed = 88172645463325252u;

static unsigned rnd(unsigned n)
{
    return tst_xorshift(&seed, n);
}

/* A random ascending set of 1-4 members below 16 (2,516 such sets). */
static int32_t random_set(int32_t m[4])
{
    int32_t n = 0;
    for (int32_t v = 0; v < 16 && n < 4; v++)
        if (rnd(4) == 0)
            m[n++] = v;
    if (n == 0)
        m[n++] = (int32_t)rnd(16);
    return n;
}

static Held *find_held(Held *h, const int32_t *m, int32_t n)
{
    for (int i = 0; i < NMODEL; i++)
        if (h[i].count && h[i].n == n && !memcmp(h[i].m, m, (size_t)n * sizeof *m))
            return &h[i];
    return NULL;
}

TEST(octree_set_pool_random)
{
    RcErr err;
    OctTree *tree = oct_tree_new(&err);
    OctPool p;
    Held *h = calloc(NMODEL, sizeof *h);
    int bad = 0, live = 0, most = 0;
    memset(&p, 0, sizeof p);
    if (tree == NULL || h == NULL) {
        FAILF("no memory");
        return;
    }
    for (int op = 0; op < 200000 && bad < 5; op++) {
        int32_t m[4], n = random_set(m);
        Held *e = find_held(h, m, n);
        if (rnd(100) < (live < TARGET ? 60u : 40u) || live == 0) {    /* intern */
            int64_t ref = oct_set_intern(tree, &p, m, n);
            if (e != NULL) {
                if (ref != e->ref)
                    bad++, FAILF("op %d: equal set, ref %lld not %lld", op,
                                 (long long)ref, (long long)e->ref);
                e->count++;
                continue;
            }
            for (e = h; e < h + NMODEL && e->count; e++)
                ;
            if (e == h + NMODEL || ref < 0) {
                if (ref >= 0)
                    oct_set_free(tree, &p, (uint32_t)ref);
                continue;
            }
            if (tree->set[ref] != n || memcmp(tree->set + ref + 1, m, (size_t)n * sizeof *m))
                bad++, FAILF("op %d: stored set differs", op);
            memcpy(e->m, m, sizeof m);
            e->n = n;
            e->ref = ref;
            e->count = 1;
            live++;
        } else {                                      /* free a held one */
            int k = (int)rnd(NMODEL);
            while (!h[k].count)
                k = (k + 1) % NMODEL;
            oct_set_free(tree, &p, (uint32_t)h[k].ref);
            if (--h[k].count == 0)
                live--;
        }
        if (live > most)
            most = live;
        if ((size_t)live != p.hcount)
            bad++, FAILF("op %d: %d live sets, the table holds %zu", op, live, p.hcount);
    }
    CHECK_EQ_INT(bad, 0);
    CHECK(most >= TARGET);          /* the table was as full as it gets */
    CHECK(p.hcap == 1024);
    oct_pool_free(&p);
    oct_free(tree);
    free(h);
}
