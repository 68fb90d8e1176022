/*
** meshint.h — private to octree/: building Radiance triangle meshes the
** way obj2mesh does (mesh.md §1–§3) and the loaded .rtm file.
**
** The pipeline: obj.c reads a Wavefront OBJ into accepted triangles
** (MeshBuild.tri), mesh.c inserts them into the mesh octree, converts the
** leaves into patches and triangle IDs and validates, rtm.c writes the
** .rtm.  rtm.c also reads a .rtm back into an RtmMesh (public, opaque in
** octree.h) for oconv (cube only) and the walk (everything).
*/
#ifndef OCT_MESHINT_H
#define OCT_MESHINT_H

#include <stdio.h>
#include "octree/octree.h"

#define MESH_V    1             /* vertex flags: position, normal, uv */
#define MESH_N    2
#define MESH_UV   4

#define MESH_PATCHVERTS  256    /* vertices per patch */
#define MESH_MAXLOCAL    512    /* local triangles per patch */
#define MESH_MAXJ        256    /* single / double joiners per patch */
#define MESH_MAXPATCH    (1 << 22)
#define MESH_MAGIC       323    /* 319 + sizeof(OBJECT) */
#define MESH_COSTOL      0.999995
#define MESH_MAXTRIS     50000000L   /* our limit on accepted triangles */

/* One accepted triangle (mesh.md §1.6): corners after the orientation
** swap, its face record, and what it asks of the mesh. */
typedef struct MeshTri {
    double  p[3][3];
    double  n[3][3];            /* valid with MESH_N */
    double  uv[3][2];           /* valid with MESH_UV */
    double  norm[3], offset;    /* face record (R§1.8, n = 3) */
    int     ax;
    int     flags;              /* MESH_V [| MESH_N] [| MESH_UV] */
    int32_t mat;                /* modifier index, -1 = void */
    int32_t id;                 /* triangle ID once converted, else -1 */
} MeshTri;

/* A patch of at most 256 vertices and the triangles stored with it. */
typedef struct MeshPatch {
    int      nv;
    uint32_t xyz[MESH_PATCHVERTS][3];
    int32_t  ncode[MESH_PATCHVERTS];      /* normal codes (0 = none) */
    uint32_t uv[MESH_PATCHVERTS][2];
    int      has_n, has_uv;
    int      nlocal;
    uint8_t  local[MESH_MAXLOCAL][3];
    int16_t  localmat[MESH_MAXLOCAL];
    int      have_matlist;              /* per-triangle local materials */
    int32_t  solemat;
    int      nj1;
    struct { int32_t v1; uint8_t s2, s3; int16_t mat; } j1[MESH_MAXJ];
    int      nj2;
    struct { int32_t v1, v2; uint8_t s3; int16_t mat; } j2[MESH_MAXJ];
} MeshPatch;

/* A node of the mesh octree under construction. */
typedef struct MeshNode {
    int      kind;              /* OCT_EMPTY / OCT_FULL / OCT_TREE */
    int32_t  kid;               /* TREE: index of the first of 8 children */
    int32_t *set;               /* FULL: sorted members */
    int      n, cap;
} MeshNode;

typedef struct MeshVKey MeshVKey;   /* vertex hash (mesh.c) */

typedef struct MeshBuild {
    /* options (mesh.md §2.1) */
    int       objlim, resolu;
    /* -a / -l objects; NULL when none were read */
    RadScene *mats;
    int32_t   nmatobj;
    /* accepted triangles, in triangle-number order */
    MeshTri  *tri;
    size_t    ntri, captri;
    /* a zero-area reject still pending at the end (§1.6 leftover) */
    int       leftover;
    long      leftover_num;
    /* bounds and cube (§2.3) */
    double    bmin[3], bmax[3];
    double    uvmin[2], uvmax[2];   /* u, v limits after the margin */
    double    org[3], size;
    double    mincusize;
    /* octree */
    MeshNode *node;
    size_t    nnode, capnode;
    /* patches */
    MeshPatch **patch;
    size_t    npatch, cappatch;
    MeshVKey *vhash;
    size_t    nvhash, caphash;
    int32_t   nmats;            /* 1 + highest material index used */
    long      nverts;           /* statistics */
    int       internal;         /* the error is obj2mesh's "internal" kind (exit 3) */
} MeshBuild;

/* obj.c: read OBJ text (named `name` in messages) into mb->tri. */
int  mesh_read_obj(MeshBuild *mb, const char *name, const char *text, size_t len,
                   RcErr *err);

/* mesh.c */
void mesh_build_init(MeshBuild *mb);
void mesh_build_free(MeshBuild *mb);
/* Face record of a triangle (R§1.8 with n = 3); returns the area. */
double mesh_face_record(MeshTri *t);
/* Bounds, cube and uv limits (§2.3); -1 with "no polygons in mesh". */
int  mesh_bounds(MeshBuild *mb, RcErr *err);
/* Octree (§2.4), combine, patches (§2.5). */
int  mesh_make_octree(MeshBuild *mb, RcErr *err);
int  mesh_make_patches(MeshBuild *mb, RcErr *err);
/* Validation (§2.6). */
int  mesh_validate(const MeshBuild *mb, RcErr *err);
/* -v statistics (§2.7). */
void mesh_print_stats(const MeshBuild *mb, FILE *fp);
/* The polygon cube test of R§2.6 on a face record (1 = HIT). */
int  mesh_face_cube(const RadFace *f, const double org[3], double size);

/* rtm.c */
int  mesh_write_rtm(const MeshBuild *mb, FILE *fp, const char *cmdline, RcErr *err);
/* Header only (a validation failure leaves this much, §2.2 step 8). */
int  mesh_write_header(FILE *fp, const char *cmdline, RcErr *err);
int  mesh_write_body(const MeshBuild *mb, FILE *fp, RcErr *err);

/* Encoding helpers shared by writer and reader. */
int32_t mesh_encode_dir(const double n[3]);
void    mesh_decode_dir(int32_t code, double n[3]);

/* A loaded .rtm (rtm.c). */
typedef struct RtmPatch {
    int       nv, flags;
    double   (*pos)[3];         /* decoded with the parsed cube */
    int32_t  *ncode;            /* NULL unless flag 2 */
    uint32_t (*uv)[2];          /* NULL unless flag 4 */
    int       nlocal;
    uint8_t  (*local)[3];
    int16_t  *localmat;         /* NULL: solemat for all */
    int32_t   solemat;
    int       nj1;
    int32_t  *j1v;              /* nj1 vertex IDs */
    uint8_t  (*j1s)[2];
    int16_t  *j1mat;
    int       nj2;
    int32_t  (*j2v)[2];
    uint8_t  *j2s;
    int16_t  *j2mat;
} RtmPatch;

struct RtmMesh {
    char     *path;
    OctTree   tree;             /* cube (parsed strings), node/set of IDs */
    double    uvlim[4];         /* umin umax vmin vmax as read back */
    RadScene *mats;             /* embedded materials (may have 0 objects) */
    int32_t   nmats;
    RtmPatch *patch;
    int32_t   npatch;
    long      ntris;
};

#endif
