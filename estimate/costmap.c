/*
** costmap.c — the per-cell cost map and the balanced split of the octree
** (issue 11).  One checked walk over the leaves in Morton order fills the
** rows; the split cuts the run of rows at its load quantiles.  See
** costmap.h for the model and docs/scale-out.md for how well it predicts.
*/
#include <math.h>
#include <string.h>

#include "estimate/costmap.h"

typedef struct Walk {
    const OctTree *t;
    EstCostMap    *m;
    size_t         visited;
    EstCell       *cur;         /* the row being filled, NULL between rows */
    RcErr         *err;
} Walk;

static EstCell *new_row(Walk *w, int depth, const double org[3], double size,
                        uint64_t path)
{
    EstCostMap *m = w->m;
    EstCell *c;
    if (m->ncell >= EST_CM_MAXCELLS) {
        rc_fail(w->err, NULL, 0, "cost map: more than %ld cells", EST_CM_MAXCELLS);
        return NULL;
    }
    if (rc_grow((void **)&m->cell, &m->capcell, (size_t)m->ncell + 1, sizeof *m->cell) < 0) {
        rc_fail(w->err, NULL, 0, "memory limit reached (cost map)");
        return NULL;
    }
    c = &m->cell[m->ncell++];
    memset(c, 0, sizeof *c);
    c->leaf0 = c->leaf1 = m->nleaves;
    c->depth = depth;
    memcpy(c->org, org, sizeof c->org);
    c->size = size;
    c->path = path;
    return c;
}

static void add_leaf(Walk *w, EstCell *c, int h, long n)
{
    double p = ldexp(1.0, -2 * h);      /* 4^-h, exact */
    c->leaf1 = ++w->m->nleaves;
    c->full += n > 0;
    c->objects += n;
    c->enter += p;
    c->isect += p * (double)n;
    c->load = c->enter + c->isect;
}

static int set_size(Walk *w, uint32_t ref, long *n)
{
    const OctTree *t = w->t;
    if ((size_t)ref >= t->nset || t->set[ref] < 0 || (size_t)t->set[ref] > t->nset - ref - 1)
        return rc_fail(w->err, NULL, 0, "malformed octree: set %lu out of range",
                       (unsigned long)ref);
    *n = t->set[ref];
    return 0;
}

/* Depth-first in child order; a row opens at the cut depth (or at a
** leaf above it) and gathers every leaf below. */
static int visit(Walk *w, uint32_t node, int h, const double org[3], double size,
                 uint64_t path)
{
    OctNode nd = w->t->node[node];
    uint32_t ref = OCT_REF(nd);
    int cut = w->m->depth >= 0 && h == w->m->depth;
    long n = 0;
    if (++w->visited > w->t->nnode)
        return rc_fail(w->err, NULL, 0, "malformed octree: nodes shared or cyclic");
    if ((cut || OCT_KIND(nd) != OCT_TREE) && !w->cur) {
        if (!(w->cur = new_row(w, h, org, size, path)))
            return -1;
    }
    switch (OCT_KIND(nd)) {
    case OCT_FULL:
        if (set_size(w, ref, &n) < 0)
            return -1;
        /* fall through */
    case OCT_EMPTY:
        add_leaf(w, w->cur, h, n);
        break;
    case OCT_TREE: {
        double half = size * 0.5;
        if (ref <= node || (size_t)ref + 8 > w->t->nnode)
            return rc_fail(w->err, NULL, 0, "malformed octree: node %lu has children at %lu",
                           (unsigned long)node, (unsigned long)ref);
        if (h >= OCT_MAXDEPTH)
            return rc_fail(w->err, NULL, 0, "octree deeper than %d levels", OCT_MAXDEPTH);
        for (int k = 0; k < 8; k++) {
            double co[3];
            for (int a = 0; a < 3; a++)
                co[a] = org[a] + ((k >> a & 1) ? half : 0.0);
            if (visit(w, ref + (uint32_t)k, h + 1, co, half,
                      h < 21 ? path << 3 | (uint64_t)k : path) < 0)
                return -1;
        }
        break;
    }
    default:
        return rc_fail(w->err, NULL, 0, "malformed octree: node kind 3");
    }
    if (cut || (OCT_KIND(nd) != OCT_TREE && w->m->depth < 0))
        w->cur = NULL;
    else if (OCT_KIND(nd) != OCT_TREE && h < w->m->depth)
        w->cur = NULL;          /* a leaf above the cut is a row of its own */
    return 0;
}

int est_costmap_build(const OctTree *t, int depth, EstCostMap *m, RcErr *err)
{
    Walk w = { t, m, 0, NULL, err };
    memset(m, 0, sizeof *m);
    m->depth = depth < 0 ? -1 : depth;
    if (depth > OCT_MAXDEPTH)
        return rc_fail(err, NULL, 0, "cost map: depth %d beyond %d", depth, OCT_MAXDEPTH);
    if (!t->node || t->nnode == 0)
        return rc_fail(err, NULL, 0, "octree has no root node");
    if (visit(&w, 0, 0, t->org, t->size, 0) < 0) {
        est_costmap_free(m);
        return -1;
    }
    for (long i = 0; i < m->ncell; i++) {     /* left to right */
        m->enter += m->cell[i].enter;
        m->isect += m->cell[i].isect;
    }
    m->load = m->enter + m->isect;
    return 0;
}

void est_costmap_free(EstCostMap *m)
{
    rc_free(m->cell);
    memset(m, 0, sizeof *m);
}

/* ---- the split ------------------------------------------------------------ */

int est_partition(const EstCostMap *m, int nparts, EstPart *parts, RcErr *err)
{
    double total = 0, acc = 0;
    long row = 0;
    if (nparts < 1 || nparts > EST_CM_MAXPARTS)
        return rc_fail(err, NULL, 0, "partition: %d parts, want 1..%d", nparts, EST_CM_MAXPARTS);
    if (nparts > m->ncell)
        return rc_fail(err, NULL, 0, "partition: %d parts but only %ld cells (use a deeper "
                       "--cost-depth or fewer parts)", nparts, m->ncell);
    for (long i = 0; i < m->ncell; i++)
        total += m->cell[i].load;
    for (int k = 0; k < nparts; k++) {
        EstPart *p = &parts[k];
        long last = m->ncell - (nparts - 1 - k);    /* leave a row for each later part */
        double target = total * (double)(k + 1) / nparts;
        p->row0 = row;
        p->load = 0;
        /* take rows while that brings the running sum nearer the quantile */
        do {
            acc += m->cell[row].load;
            p->load += m->cell[row].load;
            row++;
        } while (row < last && (k == nparts - 1 ||
                 fabs(acc + m->cell[row].load - target) <= fabs(acc - target)));
        if (k == nparts - 1)
            while (row < m->ncell) {
                p->load += m->cell[row].load;
                row++;
            }
        p->row1 = row;
        p->leaf0 = m->cell[p->row0].leaf0;
        p->leaf1 = m->cell[p->row1 - 1].leaf1;
        p->share = total > 0 ? p->load / total : 0;
    }
    return 0;
}

double est_partition_imbalance(const EstPart *parts, int nparts)
{
    double sum = 0, max = 0;
    for (int k = 0; k < nparts; k++) {
        sum += parts[k].load;
        if (parts[k].load > max)
            max = parts[k].load;
    }
    return sum > 0 ? max * nparts / sum : 1.0;
}

/* ---- writers --------------------------------------------------------------- */

static int part_of(const EstPart *parts, int nparts, long row)
{
    int lo = 0, hi = nparts - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (parts[mid].row0 <= row)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

static void path_text(char *s, const EstCell *c)
{
    int n = c->depth < 21 ? c->depth : 21;
    for (int i = 0; i < n; i++)
        s[i] = (char)('0' + (int)(c->path >> (3 * (n - 1 - i)) & 7));
    s[n] = '\0';
}

static double div0(double a, double b)
{
    return b > 0 ? a / b : 0;
}

void est_costmap_csv(RcBuf *b, const EstCostMap *m, const EstPart *parts, int nparts)
{
    char path[32];
    rc_buf_puts(b, "cell,leaf0,leaf1,depth,path,x,y,z,size,full,objects,"
                   "p_enter,tests,load,share,trav_share,isect_share");
    rc_buf_puts(b, parts ? ",part\n" : "\n");
    for (long i = 0; i < m->ncell; i++) {
        const EstCell *c = &m->cell[i];
        path_text(path, c);
        rc_buf_printf(b, "%ld,%ld,%ld,%d,r%s,%.12g,%.12g,%.12g,%.12g,%ld,%ld,"
                      "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", i, c->leaf0, c->leaf1, c->depth,
                      path, c->org[0], c->org[1], c->org[2], c->size, c->full, c->objects,
                      c->enter, c->isect, c->load, div0(c->load, m->load),
                      div0(c->enter, m->enter), div0(c->isect, m->isect));
        if (parts)
            rc_buf_printf(b, ",%d", part_of(parts, nparts, i));
        rc_buf_putc(b, '\n');
    }
}

void est_costmap_json(RcBuf *b, const EstCostMap *m, const EstPart *parts, int nparts)
{
    char path[32];
    if (m->blocked)
        rc_buf_printf(b, "{\"model\": \"blocked\", \"rays\": %ld", m->blocked);
    else
        rc_buf_puts(b, "{\"model\": \"area\"");
    rc_buf_printf(b, ", \"depth\": %d, \"leaves\": %ld, "
                  "\"cells\": %ld,\n \"enter\": %.9g, \"tests\": %.9g, \"load\": %.9g,\n"
                  " \"map\": [", m->depth, m->nleaves, m->ncell, m->enter, m->isect, m->load);
    for (long i = 0; i < m->ncell; i++) {
        const EstCell *c = &m->cell[i];
        path_text(path, c);
        rc_buf_printf(b, "%s\n  {\"cell\": %ld, \"leaf0\": %ld, \"leaf1\": %ld, \"depth\": %d, "
                      "\"path\": \"r%s\", \"org\": [%.12g, %.12g, %.12g], \"size\": %.12g, "
                      "\"full\": %ld, \"objects\": %ld, \"p_enter\": %.9g, \"tests\": %.9g, "
                      "\"load\": %.9g, \"share\": %.9g, \"trav_share\": %.9g, "
                      "\"isect_share\": %.9g", i ? "," : "", i, c->leaf0, c->leaf1, c->depth,
                      path, c->org[0], c->org[1], c->org[2], c->size, c->full, c->objects,
                      c->enter, c->isect, c->load, div0(c->load, m->load),
                      div0(c->enter, m->enter), div0(c->isect, m->isect));
        if (parts)
            rc_buf_printf(b, ", \"part\": %d", part_of(parts, nparts, i));
        rc_buf_putc(b, '}');
    }
    rc_buf_puts(b, "]");
    if (parts) {
        rc_buf_puts(b, ",\n \"partition\": ");
        est_partition_json(b, m, parts, nparts);
    }
    rc_buf_puts(b, "}\n");
}

void est_partition_json(RcBuf *b, const EstCostMap *m, const EstPart *parts, int nparts)
{
    rc_buf_printf(b, "{\"parts\": %d, \"imbalance\": %.6f, \"split\": [", nparts,
                  est_partition_imbalance(parts, nparts));
    for (int k = 0; k < nparts; k++)
        rc_buf_printf(b, "%s{\"part\": %d, \"cell0\": %ld, \"cell1\": %ld, \"leaf0\": %ld, "
                      "\"leaf1\": %ld, \"load\": %.9g, \"share\": %.9g}", k ? ", " : "", k,
                      parts[k].row0, parts[k].row1, parts[k].leaf0, parts[k].leaf1,
                      parts[k].load, div0(parts[k].load, m->load));
    rc_buf_puts(b, "]}");
}

void est_partition_text(FILE *fp, const EstCostMap *m, const EstPart *parts, int nparts)
{
    if (m->blocked)
        fprintf(fp, "partition into %d parts (contiguous leaves in Morton order; load = "
                "cells + tests per ray, %ld rays stopped by blocking):\n", nparts, m->blocked);
    else
        fprintf(fp, "partition into %d parts (contiguous leaves in Morton order; load = "
                "4^-h (1 + n), per ray meeting the cube):\n", nparts);
    fprintf(fp, "  %4s %10s %10s %10s %10s %12s %8s\n", "part", "cells", "leaf0", "leaf1",
            "leaves", "load", "share");
    for (int k = 0; k < nparts; k++)
        fprintf(fp, "  %4d %10ld %10ld %10ld %10ld %12.6g %7.2f%%\n", k,
                parts[k].row1 - parts[k].row0, parts[k].leaf0, parts[k].leaf1,
                parts[k].leaf1 - parts[k].leaf0, parts[k].load,
                100 * div0(parts[k].load, m->load));
    fprintf(fp, "  imbalance (largest / mean): %.4f\n", est_partition_imbalance(parts, nparts));
}
