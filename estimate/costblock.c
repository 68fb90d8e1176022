/*
** costblock.c — the cost map's "blocked" model (issue 11): the chance
** that a ray *reaches* a leaf, not only that its line meets it.  Rays
** stop at the first surface, so leaves behind dense ones see fewer.  The
** paper's blocking factor p (eq 5, the union of the objects' projected
** boxes over the cell's face) is taken as the chance a ray crossing the
** leaf stops there: a sample of rays (origins uniform in the cube,
** directions uniform — a fixed sequence, so the map is reproducible) is
** followed through the leaves in order, its weight multiplied by 1 - p
** at each, and a leaf's load is the weight arriving × (1 + n).
** docs/scale-out.md compares it with the plain 4^-h map.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "estimate/costmap.h"
#include "estimate/estimate.h"

typedef struct Leaf {
    double org[3], size, p;
    long   n;
} Leaf;

typedef struct Hit {
    double t;
    long   leaf;
} Hit;

typedef struct Model {
    const OctTree *t;
    Leaf   *leaf;
    long    nleaf;
    int32_t *leafof;            /* node index -> leaf index */
    const EstBox *boxes;
    EstScratch sc;
    EstBox *tmp;
    size_t  captmp;
    Hit    *hit;
    size_t  nhit, caphit;
    RcErr  *err;
} Model;

static int leaf_fn(Model *md, uint32_t node, const double org[3], double size)
{
    const OctTree *t = md->t;
    OctNode nd = t->node[node];
    Leaf *l = &md->leaf[md->nleaf];
    memcpy(l->org, org, sizeof l->org);
    l->size = size;
    l->p = 0;
    l->n = 0;
    md->leafof[node] = (int32_t)md->nleaf++;
    if (OCT_KIND(nd) == OCT_FULL) {
        const int32_t *set = t->set + OCT_REF(nd);
        l->n = set[0];
        if (rc_grow((void **)&md->tmp, &md->captmp, (size_t)l->n, sizeof *md->tmp) < 0)
            return rc_fail(md->err, NULL, 0, "memory limit reached (cost map)");
        for (long k = 0; k < l->n; k++)
            md->tmp[k] = md->boxes[set[1 + k]];
        if (est_block_boxes(md->tmp, (int)l->n, org, size, 0, &md->sc, &l->p, md->err) < 0)
            return -1;
        if (l->p > 1)
            l->p = 1;
    }
    return 0;
}

/* The leaves in walk order (the map checked the tree already). */
static int leaves(Model *md, uint32_t node, const double org[3], double size)
{
    OctNode nd = md->t->node[node];
    if (OCT_KIND(nd) != OCT_TREE)
        return leaf_fn(md, node, org, size);
    for (int k = 0; k < 8; k++) {
        double h = size * 0.5, co[3];
        for (int a = 0; a < 3; a++)
            co[a] = org[a] + ((k >> a & 1) ? h : 0.0);
        if (leaves(md, OCT_REF(nd) + (uint32_t)k, co, h) < 0)
            return -1;
    }
    return 0;
}

/* Entry distance of the half-line o + t d (t >= 0) into the cube, or -1. */
static double enter(const double o[3], const double d[3], const double org[3], double size)
{
    double t0 = 0, t1 = HUGE_VAL;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            if (o[i] < org[i] || o[i] >= org[i] + size)
                return -1;
            continue;
        }
        double a = (org[i] - o[i]) / d[i], b = (org[i] + size - o[i]) / d[i];
        if (a > b) {
            double x = a;
            a = b;
            b = x;
        }
        if (a > t0)
            t0 = a;
        if (b < t1)
            t1 = b;
        if (t0 >= t1)
            return -1;
    }
    return t0;
}

static int crossed(Model *md, const double o[3], const double d[3], uint32_t node,
                   const double org[3], double size)
{
    OctNode nd = md->t->node[node];
    double t = enter(o, d, org, size);
    if (t < 0)
        return 0;
    if (OCT_KIND(nd) != OCT_TREE) {
        if (rc_grow((void **)&md->hit, &md->caphit, md->nhit + 1, sizeof *md->hit) < 0)
            return rc_fail(md->err, NULL, 0, "memory limit reached (cost map)");
        md->hit[md->nhit++] = (Hit){ t, md->leafof[node] };
        return 0;
    }
    for (int k = 0; k < 8; k++) {
        double h = size * 0.5, co[3];
        for (int a = 0; a < 3; a++)
            co[a] = org[a] + ((k >> a & 1) ? h : 0.0);
        if (crossed(md, o, d, OCT_REF(nd) + (uint32_t)k, co, h) < 0)
            return -1;
    }
    return 0;
}

static int by_t(const void *a, const void *b)
{
    double x = ((const Hit *)a)->t, y = ((const Hit *)b)->t;
    return x < y ? -1 : x > y;
}

/* splitmix64: the same sample on every machine */
static double uniform(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

static int follow(Model *md, long nrays, double *reach)
{
    const OctTree *t = md->t;
    uint64_t s = 1;
    for (long r = 0; r < nrays; r++) {
        double o[3], d[3], z, ph, w = 1;
        for (int i = 0; i < 3; i++)
            o[i] = t->org[i] + t->size * uniform(&s);
        z = 2 * uniform(&s) - 1;
        ph = 2 * M_PI * uniform(&s);
        d[0] = sqrt(1 - z * z) * cos(ph);
        d[1] = sqrt(1 - z * z) * sin(ph);
        d[2] = z;
        md->nhit = 0;
        if (crossed(md, o, d, 0, t->org, t->size) < 0)
            return -1;
        qsort(md->hit, md->nhit, sizeof *md->hit, by_t);
        for (size_t j = 0; j < md->nhit && w > 0; j++) {
            reach[md->hit[j].leaf] += w;
            w *= 1 - md->leaf[md->hit[j].leaf].p;
        }
    }
    return 0;
}

int est_costmap_blocked(OctTree *t, EstCostMap *m, long nrays, RcErr *err)
{
    Model md;
    EstBox *boxes = NULL;
    double *reach = NULL;
    int rc = -1;
    memset(&md, 0, sizeof md);
    md.t = t;
    md.err = err;
    if (nrays < 1 || nrays > EST_CM_MAXRAYS)
        return rc_fail(err, NULL, 0, "cost map: %ld rays, want 1..%ld", nrays, EST_CM_MAXRAYS);
    if (!t->scene)
        return rc_fail(err, NULL, 0, "cost map: the blocked model needs the objects "
                       "(an octree with its scene)");
    if (est_object_boxes(t, &boxes, err) < 0)
        return -1;
    md.boxes = boxes;
    md.leaf = rc_calloc((size_t)m->nleaves, sizeof *md.leaf);
    md.leafof = rc_calloc(t->nnode, sizeof *md.leafof);
    reach = rc_calloc((size_t)m->nleaves, sizeof *reach);
    if (!md.leaf || !md.leafof || !reach) {
        rc_fail(err, NULL, 0, "memory limit reached (cost map)");
        goto done;
    }
    if (leaves(&md, 0, t->org, t->size) < 0 || follow(&md, nrays, reach) < 0)
        goto done;
    m->enter = m->isect = 0;
    for (long i = 0; i < m->ncell; i++) {
        EstCell *c = &m->cell[i];
        c->enter = c->isect = 0;
        for (long k = c->leaf0; k < c->leaf1; k++) {
            c->enter += reach[k] / (double)nrays;
            c->isect += reach[k] * (double)md.leaf[k].n / (double)nrays;
        }
        c->load = c->enter + c->isect;
        m->enter += c->enter;
        m->isect += c->isect;
    }
    m->load = m->enter + m->isect;
    m->blocked = nrays;
    rc = 0;
done:
    rc_free(reach);
    rc_free(md.leafof);
    rc_free(md.leaf);
    rc_free(md.tmp);
    rc_free(md.hit);
    est_scratch_free(&md.sc);
    rc_free(boxes);
    return rc;
}
