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
** Nodes live in OctTree.node; a TREE's 8 children are consecutive.  Sets
** are interned with a reference count (see pool.c): a FULL node's ref r
** has set[r] = count, set[r+1..] = members ascending, set[r-1] = refs. */
typedef struct OctPool {
    uint32_t  freeset[OCT_MAXSET + 1];  /* free blocks by set size, +1 (0 = none) */
    uint32_t  freenode;         /* free 8-node blocks, +1 (0 = none) */
    size_t    nfreenode, freewords;
    uint32_t *hash;             /* open addressing, per slot: ref+1 (0 empty)
                                ** and the set's hash (pool.c) */
    size_t    hcap, hcount;
} OctPool;

/* The set m[0..n-1] (ascending, 1 <= n <= 511), one more reference.
** Returns its ref or -1 (out of memory). */
int64_t oct_set_intern(OctTree *t, OctPool *p, const int32_t *m, int32_t n);
int64_t oct_set_new(OctTree *t, OctPool *p, int32_t obj);
/* The set at ref plus obj (not yet present); drops one reference to ref.
** The caller checks count < OCT_MAXSET first. */
int64_t oct_set_insert(OctTree *t, OctPool *p, uint32_t ref, int32_t obj);
void    oct_set_free(OctTree *t, OctPool *p, uint32_t ref);   /* drop a reference */
/* Eight EMPTY nodes (p may be NULL: no reuse); index of the first or -1. */
int64_t oct_nodes_new(OctTree *t, OctPool *p);
void    oct_nodes_free(OctTree *t, OctPool *p, uint32_t first);
void    oct_pool_free(OctPool *p);
/* Copy the tree reachable from the root into fresh arrays, interning the
** sets in p (a tree read from a file becomes ready for insertion). */
int     oct_relayout(OctTree *t, OctPool *p, RcErr *err);
/* After building: relayout if much was freed; frees p. */
int     oct_compact(OctTree *t, OctPool *p, RcErr *err);
/* §2.7 combine, bottom-up from node ni. */
void    oct_combine(OctTree *t, OctPool *p, uint32_t ni);

/* ---- cube tests (cell.c, spec §2.6) -------------------------------------- */

/* The cube tests call fma() where the stock build fuses (spec §9).  On x86
** with GCC they get a second copy for FMA hardware, chosen at load time,
** where fma() is one instruction instead of a library call; the results
** are the same bits either way (fma rounds once by definition), and
** -ffp-contract=off still keeps every other expression unfused. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define OCT_FMA_CLONES __attribute__((target_clones("fma", "default")))
#else
#define OCT_FMA_CLONES
#endif

/* What the cube test of a polygon or sphere reads, per object in one
** array (object records, face records and arguments lie far apart in
** memory).  A polygon's entry holds its vertices' bounding box: a cube
** beyond one side of it misses, exactly as the vertex codes of §2.6 step 3
** would say, after 6 comparisons. */
enum { OCT_REF_RECORD, OCT_REF_FACE, OCT_REF_SPHERE };
typedef struct OctObjRef {
    int32_t kind;               /* OCT_REF_RECORD: test from the object record */
    int32_t box;                /* OCT_REF_FACE: its bounding box, OctCtx.boxes[box] */
    const void *p;              /* the RadFace, or the sphere's centre and radius */
} OctObjRef;

typedef struct OctCtx {
    OctTree  *t;                /* the tree being built (scene, instances) */
    double    mincusize;        /* size/resolu - FTINY */
    RcErr    *err;
    OctObjRef *refs;            /* per object of t->scene, or NULL */
    double  (*boxes)[6];        /* lo[3], hi[3] per polygon of refs */
} OctCtx;

/* loc(), clip(), dist2lseg() of §2.6.  loc is the innermost test of all
** (instances run it 8 times per cube): inline. */
static inline int oct_loc(const double p[3], const double lo[3], const double hi[3])
{
    int code = 0;
    for (int i = 0; i < 3; i++) {
        if (p[i] < lo[i] - RC_FTINY)
            code |= 1 << (2 * i);
        else if (p[i] > hi[i] + RC_FTINY)
            code |= 2 << (2 * i);
    }
    return code;
}
int    oct_clip(const double a[3], const double b[3], const double lo[3], const double hi[3]);
double oct_dist2lseg(const double p[3], const double a[3], const double b[3]);

/* The polygon test on a face record (shared with the mesh octree). */
int oct_cube_face(const RadFace *f, const double org[3], double size);
int oct_cube_faceref(const RadFace *f, const double box[6], const double org[3], double size);
int oct_cube_sphere(const double c[3], double r, const double org[3], double size);
int oct_cube_cone(const RadCone *c, const double org[3], double size, double mincusize);
int oct_cube_instance(const OctInstance *in, const double org[3], double size);
/* Object i against the cube: OCT_MISS/HIT/IN, or -1 with ctx->err. */
int oct_cube_test(OctCtx *ctx, int32_t i, const double org[3], double size);
/* Object i against the 8 children of the cube at once: bit k of *hits is
** set where oct_cube_test would say HIT for child k (these objects are never
** IN).  Returns 1, or 0 when the object has no such test (then test child
** by child): it is for spheres and polygons with their OctObjRef, whose
** tests never fail. */
int oct_cube_kids(OctCtx *ctx, int32_t i, const double org[3], double size, unsigned *hits);
unsigned oct_sphere_kids(const double c[3], double r, const double org[3], double size);

/* Child k's origin (spec §2.5). */
static inline void oct_child_org(const double org[3], double size, int k, double out[3])
{
    double h = size * 0.5;
    out[0] = (k & 1) ? org[0] + h : org[0];
    out[1] = (k & 2) ? org[1] + h : org[1];
    out[2] = (k & 4) ? org[2] + h : org[2];
}

/* A point through a matrix, strict sums (oconv is uncontracted, spec §9;
** rad_xf_point follows the FMA-contracted tracer instead). */
static inline void oct_xf_pt(const double m[4][4], const double p[3], double o[3])
{
    for (int j = 0; j < 3; j++)
        o[j] = ((p[0] * m[0][j] + p[1] * m[1][j]) + p[2] * m[2][j]) + m[3][j];
}

/* ---- insertion (build.c) -------------------------------------------------- */

typedef struct OctBuild {
    OctCtx   ctx;
    OctPool  pool;
    int      objlim;
    size_t   maxnodes;          /* give up beyond this many nodes */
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

/* Reader with a shared file table (for nested instances).  With load 2
** the instances and meshes its objects name are loaded at inst_load
** (oconv -i needs only their cubes: 0). */
int  oct_read_shared(OctTree **out, const char *path, int load, int inst_load,
                     const RadOptions *opt,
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
/* The raw header text up to and including the blank line, any FORMAT
** (getinfo shows the header of any Radiance file). */
int oct_read_header_text(FILE *fp, const char *name, RcBuf *out, RcErr *err);

/* ---- misc --------------------------------------------------------------- */

OctTree *oct_tree_new(RcErr *err);
/* %.12g of the cube into t->cubestr. */
void oct_set_cubestr(OctTree *t);

#endif
