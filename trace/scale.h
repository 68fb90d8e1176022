/*
** scale.h — private to trace/: the scale-out pieces of issue 11.
**   mpi.c       `raycost trace` under mpirun (built with make MPI=1)
**   leafwork.c  the walk's work counted per leaf of the main octree
*/
#ifndef TRACE_SCALE_H
#define TRACE_SCALE_H

#include "trace/trace.h"

/* Render as trc_render does, but when started by mpirun with more than
** one process, over all of them: rank 0 hands out rows one at a time as
** processes ask, gathers the pixels into img and sums the counters into
** res.  The image and the counts are those of a single-process run (a
** random stream per pixel).  *is_root is 1 on the process that must
** write the output (rank 0, or any process when not under mpirun), 0 on
** the others (img then holds nothing).  Without mpirun this is
** trc_render.  Only defined in the MPI build: test the weak symbol. */
int trc_mpi_render(const TrcStage *st, const TrcRenderParams *p, TrcImage *img,
                   TrcRenderResult *res, int *is_root, RcErr *err);
#pragma weak trc_mpi_render

/* ---- per-leaf work (leafwork.c) ------------------------------------------ */

/* The main octree's leaves in walk order (children 0..7, as oct_leaves
** and the cost map number them), and a copy of the tree that reports,
** through trc_localhit's set callback, which leaf the walk is in. */
typedef struct TrcLeafWork TrcLeafWork;

TrcLeafWork *trc_leafwork_new(const TrcScene *s, RcErr *err);
void         trc_leafwork_free(TrcLeafWork *lw);
long         trc_leafwork_nleaves(const TrcLeafWork *lw);

/* Per-leaf tallies of one thread: cells[i] visits of leaf i, tests[i]
** intersection tests made there (an instance's inner walk counted in
** the leaf that tested the instance, cells and tests).  `lost` gets the
** work of leaves that could not be told apart (a set of OCT_MAXSET
** objects has no room for the leaf's tag). */
typedef struct TrcLeafTally {
    int64_t *cells, *tests;
    int64_t  lost;
} TrcLeafTally;
int  trc_leaftally_init(TrcLeafTally *t, const TrcLeafWork *lw, RcErr *err);
void trc_leaftally_free(TrcLeafTally *t);

/* trc_trace with the work also added per leaf into *tally.  Same result,
** same r, same *cnt as trc_trace. */
int trc_leafwork_trace(const TrcLeafWork *lw, TrcRay *r, TrcCount *cnt, TrcLeafTally *tally);

#endif
