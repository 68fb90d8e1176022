/*
** costmap.h — the per-cell cost map of `raycost estimate --cost-map` and
** the balanced split of `--partition P` (issue 11, scale-out).  Private
** to estimate/ for now (estimate.h is being reworked); tests and the
** scale-out code include it directly.  Could move into estimate.h as is.
**
** The model.  A random line that meets the octree cube meets a convex
** cell inside it with probability area(cell)/area(cube) (Cauchy's
** formula), so a leaf at depth h is entered with probability 4^-h, the
** weight of the paper's eq 4.  A ray that enters it pays one cell visit
** and one test per object in it: load = 4^-h (1 + n).  Shares are the
** loads over their sum.  Blocking, the checked set and where rays start
** are ignored: docs/scale-out.md measures what that costs.
*/
#ifndef ESTIMATE_COSTMAP_H
#define ESTIMATE_COSTMAP_H

#include <stdio.h>
#include "rad/rc.h"
#include "octree/octree.h"

#define EST_CM_MAXCELLS  (1L << 26)     /* cells in one map */
#define EST_CM_MAXPARTS  65536
#define EST_CM_MAXRAYS   (1L << 24)

/* One row of the map: a leaf, or a subtree cut at the chosen depth
** (leaves shallower than it are rows of their own).  Rows are in walk
** order (children 0..7, bit 0 = x, 1 = y, 2 = z: Morton order), and a
** row covers the leaves [leaf0, leaf1) of that order. */
typedef struct EstCell {
    long    leaf0, leaf1;
    int     depth;              /* of the row's node (root = 0) */
    double  org[3], size;
    long    full;               /* full leaves inside */
    long    objects;            /* Σ n over its leaves (set sizes) */
    double  enter;              /* Σ 4^-h over its leaves: expected leaf visits
                                ** of a random line through the cube */
    double  isect;              /* Σ 4^-h n: expected tests */
    double  load;               /* enter + isect */
    uint64_t path;              /* child digits from the root, 3 bits each,
                                ** first digit highest (depth <= 21 shown) */
} EstCell;

typedef struct EstCostMap {
    EstCell *cell;
    long     ncell;
    size_t   capcell;
    long     nleaves;
    int      depth;             /* the cut depth, -1 = every leaf a row */
    double   enter, isect, load;    /* totals */
    long     blocked;           /* rays of the blocked model, 0 = 4^-h map */
} EstCostMap;

/* Build the map of t (depth < 0: one row per leaf).  Checks every
** reference of the tree.  0, or -1 with err. */
int  est_costmap_build(const OctTree *t, int depth, EstCostMap *m, RcErr *err);
void est_costmap_free(EstCostMap *m);

/* The blocked model (costblock.c): replace the rows' enter/tests/load of
** a map of t by what nrays sample rays (origins uniform in the cube,
** directions uniform, a fixed sequence) bring there when each leaf stops
** a ray crossing it with its blocking factor p (eq 5, box projections).
** Needs t->scene.  Units: expected leaf visits and tests per ray. */
int  est_costmap_blocked(OctTree *t, EstCostMap *m, long nrays, RcErr *err);

/* A part of the split: rows [row0, row1), leaves [leaf0, leaf1). */
typedef struct EstPart {
    long   row0, row1, leaf0, leaf1;
    double load, share;
} EstPart;

/* Split the rows into nparts contiguous runs of about equal load (each
** cut at the row boundary nearest its quantile; none empty).  Needs
** nparts <= m->ncell.  0, or -1 with err. */
int  est_partition(const EstCostMap *m, int nparts, EstPart *parts, RcErr *err);
/* Largest part load over the mean (1 = perfect). */
double est_partition_imbalance(const EstPart *parts, int nparts);

/* Writers.  parts may be NULL; if given, rows get their part number. */
void est_costmap_csv(RcBuf *b, const EstCostMap *m, const EstPart *parts, int nparts);
void est_costmap_json(RcBuf *b, const EstCostMap *m, const EstPart *parts, int nparts);
void est_partition_text(FILE *fp, const EstCostMap *m, const EstPart *parts, int nparts);
void est_partition_json(RcBuf *b, const EstCostMap *m, const EstPart *parts, int nparts);

/* ---- the CLI hook (estimate/cli.c calls these two) -------------------- */
typedef struct EstCostOpts {
    const char *map;            /* --cost-map FILE (.json: JSON, else CSV) */
    int         depth;          /* --cost-depth D, -1 = leaves */
    int         parts;          /* --partition P, 0 = none */
    int         area;           /* --cost-model area: the 4^-h map */
    int         rays;           /* --cost-rays N for the blocked model */
} EstCostOpts;
void est_costopts_default(EstCostOpts *o);
/* Option at argv[i]: words consumed (1 or 2), 0 if not ours, -1 if bad
** (message printed). */
int  est_costopts_parse(EstCostOpts *o, int argc, char **argv, int i);
/* After the estimate: write the map, print the split (JSON when json). */
int  est_costmap_run(const EstCostOpts *o, OctTree *t, int json, RcErr *err);

#endif
