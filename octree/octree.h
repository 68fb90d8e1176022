/*
** octree.h — the octree oconv builds, and its .oct file (spec radiance.md
** §2–§4).  Public face of the octree/ module.
*/
#ifndef OCTREE_H
#define OCTREE_H

#include <stdio.h>
#include "rad/rad.h"

/* A node is a 32-bit word: the kind in the top two bits, a reference in
** the rest.  TREE: index of the first of 8 consecutive children in
** OctTree.node.  FULL: offset in OctTree.set, where set[ref] is the count
** and set[ref+1 ..] the ascending object indices. */
typedef uint32_t OctNode;
enum { OCT_EMPTY = 0, OCT_FULL = 1, OCT_TREE = 2 };
#define OCT_KIND(n)   ((int)((n) >> 30))
#define OCT_REF(n)    ((n) & 0x3fffffffu)
#define OCT_MAKE(k,r) (((uint32_t)(k) << 30) | (uint32_t)(r))
#define OCT_MAXSET    511       /* largest set oconv makes */
#define OCT_MAXDEPTH  64        /* deeper than any real octree */

typedef struct OctTree {
    double    org[3], size;     /* cube; from the strings when read */
    char      cubestr[4][40];   /* the %.12g strings as written/read */
    OctNode  *node;             /* node[0] is the root */
    size_t    nnode, capnode;
    int32_t  *set;
    size_t    nset, capset;
    int32_t   nobj;             /* object count field of the file */
    int       frozen;
    char    **files;            /* scene file names (unfrozen) */
    int       nfiles;
    char     *header;           /* information header lines read, if any */
    RadScene *scene;            /* objects; owned */
    struct OctCache *cache;     /* instance octrees and meshes it refers to */
} OctTree;

typedef struct OctParams {
    int    objlim;              /* -n, default 6 */
    int    resolu;              /* -r, default 16384 */
    int    have_cube;           /* -b given */
    double bcube[4];            /* -b xmin ymin zmin size (raw, margin added inside) */
    int    frozen;              /* -f */
} OctParams;
void oct_params_default(OctParams *p);

/* Build the octree of every object of sc, as oconv does (§2).  Takes
** ownership of sc (freed with the tree, also on failure). */
int  oct_build(OctTree **out, RadScene *sc, const OctParams *p, RcErr *err);

/* Write the .oct (header with `cmdline`, §3).  Frozen if t->frozen. */
int  oct_write(const OctTree *t, FILE *fp, const char *cmdline, RcErr *err);

/* Read a .oct.  load = 0: cube, names and count only (what oconv needs of
** an instance); 1: tree too; 2: tree and objects (frozen objects, or the
** scene files re-read, relative to the current directory). */
int  oct_read(OctTree **out, const char *path, int load, const RadOptions *opt, RcErr *err);
void oct_free(OctTree *t);

/* Radiance's portable 5-byte real (§3.2; also in .rtm meshes and ambient
** files): a 4-byte mantissa scaled by 2^31-1 and a 1-byte exponent,
** clamped to the exponent's range; NaN is written as 0, infinities as
** the largest value.  Decoding rounds to the middle of the mantissa's
** step, as Radiance's getflt does. */
void   oct_real_encode(double x, long *mant, int *expo);
double oct_real_decode(long mant, int expo);

/* Visit every leaf: its depth (root = 0), cube and set (n = 0 for EMPTY).
** Stops early when fn returns non-zero (and returns that). */
typedef int (*OctLeafFn)(void *ctx, int depth, const double org[3], double size,
                         const int32_t *set, int n);
int  oct_leaves(const OctTree *t, OctLeafFn fn, void *ctx);

/* oconv's bounding box contribution of object i (§2.3): returns 0 if the
** object contributes nothing.  Instances/meshes need `t` for the cache. */
int  oct_object_bbox(OctTree *t, int32_t i, double lo[3], double hi[3], RcErr *err);

/* Instances and meshes referenced by a tree's objects, loaded once per
** name (spec §4.2). */
typedef struct OctInstance {
    RadXf    fwd, inv;          /* forward / inverse transform */
    OctTree *oct;               /* instanced octree (NULL for a mesh) */
    struct RtmMesh *mesh;       /* mesh (NULL for an instance) */
    double   org[3], size;      /* the instanced cube */
} OctInstance;
/* The instance record of object i (instance or mesh), loading the file on
** first use (load as in oct_read).  NULL with err on failure. */
const OctInstance *oct_instance(OctTree *t, int32_t i, int load, RcErr *err);

/* Locate a file as Radiance does: absolute, ./, ../, ~ as is; else along
** RAYPATH.  Returns an rc_alloc'ed path or NULL. */
char *oct_find_file(const char *name);


/* ==== meshes: .rtm files (mesh.md §3, §4) — octree/rtm.c, owner issue 12 ====
** A loaded mesh: its octree of triangle IDs (cube parsed from the file's
** strings), its embedded materials, its patches of vertices. */
typedef struct RtmMesh RtmMesh;
/* The cube part of an .rtm only (what oconv reads, mesh.md §4.2): header,
** magic, cube strings (parsed with atof), uv reals; size <= FTINY fails.
** cubestr may be NULL. */
int  oct_mesh_read_cube(const char *path, double org[3], double *size,
                        char cubestr[4][40], RcErr *err);
RtmMesh *oct_mesh_read(const char *path, RcErr *err);      /* everything */
void oct_mesh_free(RtmMesh *m);
/* The mesh octree: org/size/cubestr, node[] and set[] as in OctTree, the
** sets holding triangle IDs (scene and cache are unused). */
const OctTree  *oct_mesh_octree(const RtmMesh *m);
const RadScene *oct_mesh_materials(const RtmMesh *m);    /* embedded, 0-based */
long oct_mesh_ntris(const RtmMesh *m);
/* Triangle ID -> its three vertex IDs and material (-1 void; else an index
** into oct_mesh_materials).  -1 if the ID names no triangle. */
int  oct_mesh_tri(const RtmMesh *m, int32_t id, int32_t vid[3], int32_t *mat);
/* Decoded position of a vertex ID returned by oct_mesh_tri (no checks). */
const double *oct_mesh_pos(const RtmMesh *m, int32_t vid);
/* Position, normal, uv of a vertex; returns flags 1 | 2 (normal) | 4 (uv)
** or -1 for a bad ID.  Any output may be NULL. */
int  oct_mesh_vertex(const RtmMesh *m, int32_t vid, double pos[3], double nrm[3],
                     double uv[2]);
/* Every triangle, patch by patch; stops when fn returns non-zero. */
typedef int (*OctMeshTriFn)(void *ctx, int32_t id, const int32_t vid[3], int32_t mat);
int  oct_mesh_triangles(const RtmMesh *m, OctMeshTriFn fn, void *ctx);
/* ==== end of meshes ==== */

#endif
