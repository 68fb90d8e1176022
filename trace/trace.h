/*
** trace.h — Radiance's octree walk, exactly (spec radiance.md §5, §6),
** with the counters of §5.5.  The public face of the trace/ module.
**
** Use:
**     TrcScene *s = trc_scene_new(oct, &err);     // prepares geometry, loads instances
**     TrcRay r;  TrcCount c = {0};
**     trc_ray_init(&r, org, dir);                 // normalises dir as rtrace does
**     if (trc_trace(s, &r, &c)) ... r.rot, r.rop, r.ron, r.hit ...
**
** After trc_scene_new() the scene is read-only: any number of threads may
** trace at once, each with its own TrcRay and TrcCount.  A walk keeps its
** checked set on the stack (about 4 KB per instance nesting level).
*/
#ifndef TRACE_H
#define TRACE_H

#include "octree/octree.h"

#define TRC_MAXCSET   1023      /* checked set limit, 2*(OCT_MAXSET+1)-1 */
#define TRC_MAXNEST   16        /* instance-in-instance nesting limit */

/* Counters of spec §5.5.  Per ray or per thread: plain adds, no locks. */
typedef struct TrcCount {
    long cells;                 /* leaves entered, empty or full */
    long fullcells;             /* of those, the ones holding objects */
    long tests;                 /* objects left after the checked-set filter */
} TrcCount;

typedef struct TrcScene TrcScene;
typedef struct TrcOct   TrcOct;    /* one octree of the scene (main or instanced) */

/* An object of the scene: the octree it belongs to and its index there.
** oct == NULL means none. */
typedef struct TrcObj {
    const TrcOct *oct;
    int32_t       idx;
} TrcObj;

/* A ray and its best hit so far (Radiance's RAY, the parts the walk needs). */
typedef struct TrcRay {
    double org[3], dir[3];      /* dir unit length (trc_ray_init) */
    double rmax;                /* aft clipping distance, 0 = none */
    /* best hit */
    TrcObj ro;                  /* Radiance's ro: the object whose material
                                ** applies (instance with a modifier, else
                                ** the surface inside); oct NULL = none */
    TrcObj surf;                /* the surface actually hit (innermost) */
    int    aft;                 /* ro is the aft plane (rmax) */
    double rot;                 /* distance, RC_FHUGE if none */
    double rop[3];              /* hit point (world) */
    double ron[3];              /* unit surface normal (world), outward */
    double rod;                 /* -(dir . ron): > 0 seen from the front */
    int32_t robj;               /* index, in the octree being walked, of
                                ** the object that last reported a hit
                                ** (-1 none); a top-level hit's member */
} TrcRay;

/* Build the tracing view of an octree read with oct_read(..., 2, ...):
** prepares every object in the tree (rad_prepare), loads every instance
** octree (recursively, at most TRC_MAXNEST deep) and mesh.  The tree stays
** owned by the caller and must outlive the scene.  NULL with err on failure. */
TrcScene *trc_scene_new(OctTree *oct, RcErr *err);
void      trc_scene_free(TrcScene *s);
const TrcOct *trc_scene_root(const TrcScene *s);

/* The octree and objects behind a TrcOct (for materials, names). */
const OctTree  *trc_oct_tree(const TrcOct *o);
const RadScene *trc_oct_scene(const TrcOct *o);
const RadObj   *trc_obj(TrcObj o);          /* NULL if o.oct == NULL */

/* rtrace's ray setup (spec §5.1): dir normalised with rc_normalize(),
** best hit reset.  Returns the direction's length before (0 = zero ray). */
double trc_ray_init(TrcRay *r, const double org[3], const double dir[3]);

/* Trace r through the scene: 1 if it hit something (r->ro, r->rot ...),
** 0 if not.  Counts go into *cnt (added, not reset). */
int trc_trace(const TrcScene *s, TrcRay *r, TrcCount *cnt);

/* ---- the generic walk, for octrees of other objects (meshes) ----------- */

/* An octree of OctNode words over a cube: the walk needs no more. */
typedef struct TrcTree {
    const OctNode *node;        /* node[0] is the root */
    const int32_t *set;         /* set pool as in OctTree */
    double org[3], size;
} TrcTree;

/* Tests the members ids[0..n-1] (ascending, already filtered by the
** checked set and counted) — Radiance tries them highest first.  Each
** routine that records a new best hit in r sets r->robj to its id. */
typedef void (*TrcSetFn)(void *ctx, TrcRay *r, const int32_t *ids, int n,
                         TrcCount *cnt);

/* §5.2–5.4: enter the cube, walk, filter, confirm.  Returns 1 on a hit
** (r->robj >= 0 and not only the aft plane), else 0. */
int trc_localhit(const TrcTree *t, TrcRay *r, TrcSetFn fn, void *ctx, TrcCount *cnt);

/* ---- pieces, exposed for tests and the tracer --------------------------- */

/* Roots of a t^2 + b t + c, ascending (spec §6.7).  Returns 0, 1 or 2. */
int trc_quadratic(double root[2], double a, double b, double c);

/* Radiance's rayreject (spec §6.1): 1 = reject candidate x at t with
** orientation rodx, 0 = accept.  `x` must be a surface of octree `xo`. */
int trc_reject(const TrcRay *r, TrcObj x, double t, double rodx);

/* Intersect object idx of octree o (any in-tree type); updates r on a new
** best hit and returns 1, else 0.  Instances walk their octree (counting). */
int trc_hit_object(const TrcOct *o, int32_t idx, TrcRay *r, TrcCount *cnt);

/* ---- meshes (mesh.md §5), written in the mesh engineer's file ----------
** Defined weak in trace/meshhook.c as "never hit"; a strong definition
** elsewhere replaces it.  `inst` is the mesh object's record (transform,
** mesh).  Same contract as trc_hit_object: update r (ro = mesh object or
** its material owner, rot, rop, ron, rod) and return 1 on a closer hit. */
int trc_mesh_hit(const TrcOct *o, int32_t idx, const OctInstance *inst,
                 TrcRay *r, TrcCount *cnt);
/* Non-zero once a real mesh intersection is linked in. */
int trc_mesh_supported(void);

/* What shading needs of a mesh hit (mesh.md §4.3), for r after a
** top-level hit on a mesh object (r->surf): the triangle, its embedded
** material (NULL = void: the mesh object's own modifier then applies, if
** any), the normal interpolated from the vertex normals (world, unit;
** r->ron when the vertices have none) and uv.  Re-walks the mesh
** uncounted.  Returns 1, or 0 (out->normal = r->ron) if r->surf is not a
** mesh of the root octree.  Written in trace/mesh.c. */
typedef struct TrcMeshSurf {
    int32_t         tri;        /* triangle ID, -1 if none */
    const RadScene *matscene;   /* the mesh's embedded materials */
    const RadObj   *mat;        /* the triangle's material, NULL if void */
    double          normal[3];
    double          uv[2];
    int             has_uv;
} TrcMeshSurf;
int trc_mesh_surface(const TrcScene *s, const TrcRay *r, TrcMeshSurf *out);

#endif
