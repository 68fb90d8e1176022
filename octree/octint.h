/*
** octint.h — private to octree/: the node/set pool, the cube tests and
** the insertion core, shared by the oconv builder (build.c), the reader
** (octio.c) and the mesh octree builder (mesh*.c, mesh.md §2.4).
*/
#ifndef OCTINT_H
#define OCTINT_H

#include "octree/octree.h"

/* Cube test answers (spec §2.5). */
enum { OCT_MISS = 0, OCT_HIT = 1, OCT_IN = 2 };

/* ---- node and set storage (pool.c) -------------------------------------
** Nodes live in OctTree.node; a TREE's 8 children are consecutive.  A
** FULL node's set lives in OctTree.set at its ref: set[ref] = count,
** set[ref+1..] = members ascending.  While a tree is being built a set
** occupies a block of 2^k words (k >= 1, 2^k > count) so that it can grow
** in place; freed blocks go to per-size free lists (the link is stored in
** the block's second word).  oct_compact() copies a tree into exact-size
** storage, children in pre-order-friendly blocks. */
typedef struct OctPool {
    uint32_t freeset[11];       /* free block lists by class, +1 (0 = none) */
    uint32_t freenode;          /* free 8-node blocks, +1 (0 = none) */
} OctPool;

/* New set {obj}; returns its ref or -1 (out of memory / too large). */
int64_t oct_set_new(OctTree *t, OctPool *p, int32_t obj);
/* Insert obj (not yet present) keeping order; returns the (possibly
** moved) ref or -1.  The caller checks count < OCT_MAXSET first. */
int64_t oct_set_insert(OctTree *t, OctPool *p, uint32_t ref, int32_t obj);
void    oct_set_free(OctTree *t, OctPool *p, uint32_t ref);
/* Eight EMPTY nodes; returns the index of the first or -1. */
int64_t oct_nodes_new(OctTree *t, OctPool *p);
void    oct_nodes_free(OctTree *t, OctPool *p, uint32_t first);
/* Append count+1 words exactly (reader); returns ref or -1. */
int64_t oct_set_append(OctTree *t, const int32_t *members, int32_t count);
/* Make exact-size sets growable (before inserting into a read tree). */
int     oct_make_growable(OctTree *t, OctPool *p, RcErr *err);
/* Copy into compact storage (after combine). */
int     oct_compact(OctTree *t, RcErr *err);
/* §2.7 combine, bottom-up from node ni. */
void    oct_combine(OctTree *t, OctPool *p, uint32_t ni);

/* ---- cube tests (cell.c, spec §2.6) -------------------------------------- */

typedef struct OctCtx {
    OctTree  *t;                /* the tree being built (scene, instances) */
    double    mincusize;        /* size/resolu - FTINY */
    RcErr    *err;
} OctCtx;

/* loc(), clip(), dist2lseg() of §2.6. */
int    oct_loc(const double p[3], const double lo[3], const double hi[3]);
int    oct_clip(const double a[3], const double b[3], const double lo[3], const double hi[3]);
double oct_dist2lseg(const double p[3], const double a[3], const double b[3]);

/* The polygon test on a face record (shared with the mesh octree). */
int oct_cube_face(const RadFace *f, const double org[3], double size);
int oct_cube_sphere(const double c[3], double r, const double org[3], double size);
int oct_cube_cone(const RadCone *c, const double org[3], double size, double mincusize);
int oct_cube_instance(const OctInstance *in, const double org[3], double size);
/* Object i against the cube: OCT_MISS/HIT/IN, or -1 with ctx->err. */
int oct_cube_test(OctCtx *ctx, int32_t i, const double org[3], double size);

/* Child k's origin (spec §2.5). */
static inline void oct_child_org(const double org[3], double size, int k, double out[3])
{
    double h = size * 0.5;
    out[0] = (k & 1) ? org[0] + h : org[0];
    out[1] = (k & 2) ? org[1] + h : org[1];
    out[2] = (k & 4) ? org[2] + h : org[2];
}

/* ---- insertion (build.c) -------------------------------------------------- */

typedef struct OctBuild {
    OctCtx   ctx;
    OctPool  pool;
    int      objlim;
} OctBuild;

/* add(node, cube, obj) of §2.5 from node ni (cube org/size at depth). */
int oct_add(OctBuild *b, uint32_t ni, const double org[3], double size, int depth,
            int32_t obj);

/* Bounding box of objects start.. , cube (unless have_cube: t->org/size
** given), insertion, combine, compaction (the rest of §2.2). */
int oct_insert_objects(OctTree *t, int32_t start, const OctParams *p, int have_cube,
                       RcErr *err);

/* ---- instances (inst.c) ------------------------------------------------- */

typedef struct OctFile {
    char    *name;              /* as written in the instance (cache key) */
    OctTree *oct;
    struct RtmMesh *mesh;
    double   org[3], size;
    int      load;              /* load level held, -1 = nothing yet */
    int      loading;           /* being loaded right now (cycle check) */
} OctFile;

typedef struct OctFiles {
    OctFile *f;
    size_t   n, cap;
    int      depth;             /* nesting of loads in progress */
} OctFiles;

struct OctCache {
    OctFiles     *files;        /* shared by nested trees */
    int           owns_files;   /* the outermost tree frees the table */
    OctInstance **per;          /* per object of the tree's scene */
    size_t        nper;
};

int  oct_cache_attach(OctTree *t, OctFiles *shared, RcErr *err);
void oct_cache_free(struct OctCache *c);
/* Load every instance/mesh the tree's objects name (load as in oct_read). */
int  oct_load_instances(OctTree *t, int load, RcErr *err);

/* Reader with a shared file table (for nested instances). */
int  oct_read_shared(OctTree **out, const char *path, int load, const RadOptions *opt,
                     OctFiles *shared, RcErr *err);

/* Mesh hook: the mesh code (octree/mesh*.c) defines this to load the
** .rtm at `path` into f (f->org, f->size at least; f->mesh when load > 0).
** Undefined -> "mesh not supported". */
int  oct_mesh_load(OctFile *f, const char *path, int load, RcErr *err) __attribute__((weak));
void oct_mesh_free(struct RtmMesh *m) __attribute__((weak));

/* ---- .oct bytes (octio.c) ------------------------------------------------ */

/* Header: `lines` (old header lines, NULL = "#?RADIANCE\n"), the command
** line, FORMAT, blank line. */
int oct_write_header(FILE *fp, const char *lines, const char *cmdline, RcErr *err);
int oct_write_body(const OctTree *t, FILE *fp, RcErr *err);
/* The raw header text up to and including the blank line (getinfo). */
int oct_read_header_text(FILE *fp, const char *name, RcBuf *out, RcErr *err);

/* ---- misc --------------------------------------------------------------- */

OctTree *oct_tree_new(RcErr *err);
/* %.12g of the cube into t->cubestr. */
void oct_set_cubestr(OctTree *t);

#endif
