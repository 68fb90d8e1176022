/*
** mesh.c — obj2mesh's mesh octree (mesh.md §2.3–§2.6): bounds and cube,
** triangle insertion (which differs from oconv's: objlim 9, a full set of
** 511 keeps splitting down to mincusize/256), combining, converting the
** leaves into vertex patches and triangle IDs, and the checks before the
** file is written.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "octree/meshint.h"
#include "octree/octint.h"

#define MESH_OMARGIN   (10*RC_FTINY)
#define MESH_MAXNODES  (1L << 22)     /* our least limit on mesh octree nodes */
#define MESH_MAXLEVEL  60             /* our limit on mesh octree depth */

void mesh_build_init(MeshBuild *mb)
{
    memset(mb, 0, sizeof *mb);
    mb->objlim = 9;
    mb->resolu = 16384;
}

void mesh_build_free(MeshBuild *mb)
{
    size_t i;
    for (i = 0; i < mb->nnode; i++)
        rc_free(mb->node[i].set);
    rc_free(mb->node);
    for (i = 0; i < mb->npatch; i++)
        rc_free(mb->patch[i]);
    rc_free(mb->patch);
    rc_free(mb->vhash);
    rc_free(mb->tri);
    if (mb->mats)
        rad_scene_free(mb->mats);
    memset(mb, 0, sizeof *mb);
}

/* ---- face record (R§1.8, polygon with three vertices) ------------------ */

double mesh_face_record(MeshTri *t)
{
    double a[3], b[3], len;
    int i;
    for (i = 0; i < 3; i++) {
        a[i] = t->p[1][i] - t->p[0][i];
        b[i] = t->p[2][i] - t->p[0][i];
    }
    t->norm[0] = 0.0 + (a[1]*b[2] - a[2]*b[1]);
    t->norm[1] = 0.0 + (a[2]*b[0] - a[0]*b[2]);
    t->norm[2] = 0.0 + (a[0]*b[1] - a[1]*b[0]);
    len = rc_normalize(t->norm);
    if (len == 0.0) {
        t->offset = 0.0;
        t->ax = 0;
        return 0.0;
    }
    t->offset = ((rc_dot(t->norm, t->p[0]) + rc_dot(t->norm, t->p[1]))
                 + rc_dot(t->norm, t->p[2])) / 3;
    t->ax = fabs(t->norm[1]) > fabs(t->norm[0]) ? 1 : 0;
    if (fabs(t->norm[2]) > fabs(t->norm[t->ax])) t->ax = 2;
    return len * 0.5;
}

static void tri_face(const MeshTri *t, RadFace *f)
{
    f->nv = 3;
    f->v = (double *)&t->p[0][0];
    memcpy(f->norm, t->norm, sizeof f->norm);
    f->offset = t->offset;
    f->area = 1.0;                      /* only "non-zero" matters */
    f->ax = t->ax;
}

/* The polygon cube test of R§2.6 is oconv's (cell.c): the mesh octree
** uses it unchanged on the triangles' face records (mesh.md §2.4). */
int mesh_face_cube(const RadFace *f, const double org[3], double size)
{
    return oct_cube_face(f, org, size) != OCT_MISS;
}

/* ---- bounds, cube, uv limits (§2.3) ------------------------------------- */

int mesh_bounds(MeshBuild *mb, RcErr *err)
{
    double uvlo[2] = { RC_FHUGE, RC_FHUGE }, uvhi[2] = { -RC_FHUGE, -RC_FHUGE };
    size_t t;
    int i, k;
    if (mb->ntri == 0)
        return rc_fail(err, "", 0, "no polygons in mesh");
    for (i = 0; i < 3; i++) { mb->bmin[i] = RC_FHUGE; mb->bmax[i] = -RC_FHUGE; }
    for (t = 0; t < mb->ntri; t++) {
        const MeshTri *tr = &mb->tri[t];
        for (k = 0; k < 3; k++) {
            for (i = 0; i < 3; i++) {
                if (tr->p[k][i] < mb->bmin[i]) mb->bmin[i] = tr->p[k][i];
                if (tr->p[k][i] > mb->bmax[i]) mb->bmax[i] = tr->p[k][i];
            }
            if (!(tr->flags & MESH_UV)) continue;
            for (i = 0; i < 2; i++) {
                if (tr->uv[k][i] < uvlo[i]) uvlo[i] = tr->uv[k][i];
                if (tr->uv[k][i] > uvhi[i]) uvhi[i] = tr->uv[k][i];
            }
        }
    }
    mb->size = 0.0;
    for (i = 0; i < 3; i++) {
        mb->bmin[i] -= MESH_OMARGIN;
        mb->bmax[i] += MESH_OMARGIN;
        if (mb->bmax[i] - mb->bmin[i] > mb->size) mb->size = mb->bmax[i] - mb->bmin[i];
    }
    for (i = 0; i < 3; i++)
        mb->org[i] = ((mb->bmax[i] + mb->bmin[i]) - mb->size) * 0.5;
    if (uvlo[0] > uvhi[0]) {
        mb->uvmin[0] = mb->uvmin[1] = mb->uvmax[0] = mb->uvmax[1] = 0.0;
    } else {
        for (i = 0; i < 2; i++) {
            double m = (2.0/65536.0)*(uvhi[i] - uvlo[i]) + RC_FTINY;
            mb->uvmin[i] = uvlo[i] - m;
            mb->uvmax[i] = uvhi[i] + m;
        }
    }
    if (!(mb->size > 0.0) || !isfinite(mb->size))
        return rc_fail(err, "", 0, "bad mesh bounds");
    return 0;
}

/* ---- the mesh octree (§2.4) --------------------------------------------- */

static int32_t new_nodes(MeshBuild *mb, int n, RcErr *err)
{
    size_t first = mb->nnode;
    /* Real meshes need about 2 nodes per triangle; many coincident
    ** triangles split down to the resolution everywhere they lie. */
    long maxnodes = MESH_MAXNODES > 32L*(long)mb->ntri ? MESH_MAXNODES : 32L*(long)mb->ntri;
    if ((long)(mb->nnode + (size_t)n) > maxnodes) {
        rc_fail(err, "", 0, "mesh octree larger than %ld nodes (more than -n %d "
                "triangles overlap over a large area, or meet closer than -r %d "
                "resolves; try a larger -n or a smaller -r)", maxnodes, mb->objlim,
                mb->resolu);
        return -1;
    }
    if (rc_grow((void **)&mb->node, &mb->capnode, mb->nnode + (size_t)n, sizeof *mb->node)) {
        rc_fail(err, "", 0, "memory limit reached");
        return -1;
    }
    memset(mb->node + first, 0, (size_t)n * sizeof *mb->node);
    mb->nnode += (size_t)n;
    return (int32_t)first;
}

static int set_add(MeshNode *nd, int32_t t, RcErr *err)
{
    int i;
    if (nd->n >= nd->cap) {
        size_t cap = (size_t)nd->cap;
        if (rc_grow((void **)&nd->set, &cap, (size_t)nd->n + 1, sizeof *nd->set))
            return rc_fail(err, "", 0, "memory limit reached");
        nd->cap = (int)cap;
    }
    for (i = nd->n; i > 0 && nd->set[i - 1] > t; i--)
        nd->set[i] = nd->set[i - 1];
    nd->set[i] = t;
    nd->n++;
    return 0;
}

static int insert(MeshBuild *mb, int32_t ni, const double org[3], double s,
                  int32_t t, int level, RcErr *err)
{
    RadFace f;
    MeshNode *nd;
    tri_face(&mb->tri[t], &f);
    if (!mesh_face_cube(&f, org, s))
        return 0;
    nd = &mb->node[ni];
    if (nd->kind == OCT_TREE) {
        int32_t kid = nd->kid;
        int k, i;
        for (k = 0; k < 8; k++) {
            double co[3];
            for (i = 0; i < 3; i++) co[i] = org[i] + ((k >> i & 1) ? s/2 : 0.0);
            if (insert(mb, kid + k, co, s/2, t, level + 1, err)) return -1;
        }
        return 0;
    }
    if (nd->kind == OCT_EMPTY) {
        nd->kind = OCT_FULL;
        return set_add(nd, t, err);
    }
    {
        double lim = nd->n < OCT_MAXSET ? mb->mincusize : mb->mincusize/256;
        int32_t *S, kid;
        int n, k, i, j;
        if (nd->n < mb->objlim || s/2 < lim) {
            if (nd->n >= OCT_MAXSET)
                return mb->internal = 1, rc_fail(err, "", 0, "set overflow in addobject (t%ld)",
                               (long)mb->nmatobj + (long)t);
            return set_add(nd, t, err);
        }
        /* Stock obj2mesh recurses until it crashes here (mesh.md §2.4
        ** caution): below FTINY the widened cube test cannot separate the
        ** triangles any more. */
        if (mb->mincusize <= 0.0 && s/2 < RC_FTINY/64)
            return rc_fail(err, "", 0, "mesh octree cannot separate %d triangles meeting "
                           "within 1e-6 (-r %d is too fine for a mesh of size %g; use a "
                           "smaller -r or larger -n)", nd->n + 1, mb->resolu, mb->size);
        if (level >= MESH_MAXLEVEL)
            return rc_fail(err, "", 0, "mesh octree deeper than %d levels (mesh too "
                           "small for the resolution; try a smaller -r)", MESH_MAXLEVEL);
        S = nd->set; n = nd->n;
        kid = new_nodes(mb, 8, err);
        if (kid < 0) { mb->node[ni].set = S; return -1; }
        nd = &mb->node[ni];
        nd->kind = OCT_TREE; nd->kid = kid; nd->set = NULL; nd->n = nd->cap = 0;
        for (k = 0; k < 8; k++) {
            double co[3];
            for (i = 0; i < 3; i++) co[i] = org[i] + ((k >> i & 1) ? s/2 : 0.0);
            for (j = 0; j < n; j++)
                if (insert(mb, kid + k, co, s/2, S[j], level + 1, err)) { rc_free(S); return -1; }
            if (insert(mb, kid + k, co, s/2, t, level + 1, err)) { rc_free(S); return -1; }
        }
        rc_free(S);
        return 0;
    }
}

static int same_leaf(const MeshNode *a, const MeshNode *b)
{
    if (a->kind != b->kind || a->kind == OCT_TREE) return 0;
    if (a->kind == OCT_EMPTY) return 1;
    return a->n == b->n && !memcmp(a->set, b->set, (size_t)a->n * sizeof *a->set);
}

/* R§2.7: bottom-up, a TREE of 8 identical leaves becomes that leaf. */
static void combine(MeshBuild *mb, int32_t ni)
{
    MeshNode *nd = &mb->node[ni], *kids;
    int k;
    if (nd->kind != OCT_TREE) return;
    for (k = 0; k < 8; k++)
        combine(mb, nd->kid + k);
    kids = &mb->node[nd->kid];
    for (k = 1; k < 8; k++)
        if (!same_leaf(&kids[0], &kids[k])) return;
    nd->kind = kids[0].kind;
    nd->set = kids[0].set; nd->n = kids[0].n; nd->cap = kids[0].cap;
    kids[0].set = NULL; kids[0].kind = OCT_EMPTY;
    for (k = 1; k < 8; k++) {
        rc_free(kids[k].set);
        kids[k].set = NULL;
        kids[k].kind = OCT_EMPTY;
    }
}

int mesh_make_octree(MeshBuild *mb, RcErr *err)
{
    size_t t;
    mb->mincusize = mb->size / mb->resolu - RC_FTINY;
    if (new_nodes(mb, 1, err) < 0) return -1;
    for (t = 0; t < mb->ntri; t++)
        if (insert(mb, 0, mb->org, mb->size, (int32_t)t, 0, err)) return -1;
    if (mb->leftover)           /* the pending zero-area object (§1.6) */
        rc_warn(NULL, 0, "zero area for polygon \"t%ld\"", mb->leftover_num);
    combine(mb, 0);
    if (mb->node[0].kind == OCT_EMPTY)
        rc_warn(NULL, 0, "mesh is empty");
    return 0;
}

/* ---- vertices and patches (§2.5) ---------------------------------------- */

struct MeshVKey {
    uint32_t xyz[3], uv[2];
    int32_t  ncode;
    int32_t  flags;             /* 0 = empty slot */
    int32_t  id;
};

static uint32_t vkey_hash(const MeshVKey *k)
{
    uint64_t h = 1469598103934665603ull;
    uint32_t w[7] = { k->xyz[0], k->xyz[1], k->xyz[2], k->uv[0], k->uv[1],
                      (uint32_t)k->ncode, (uint32_t)k->flags };
    int i;
    for (i = 0; i < 7; i++) { h ^= w[i]; h *= 1099511628211ull; h ^= h >> 29; }
    return (uint32_t)(h ^ (h >> 32));
}

static int vkey_eq(const MeshVKey *a, const MeshVKey *b)
{
    return a->flags == b->flags && a->xyz[0] == b->xyz[0] && a->xyz[1] == b->xyz[1] &&
           a->xyz[2] == b->xyz[2] &&
           (!(a->flags & MESH_N) || a->ncode == b->ncode) &&
           (!(a->flags & MESH_UV) || (a->uv[0] == b->uv[0] && a->uv[1] == b->uv[1]));
}

static int vhash_grow(MeshBuild *mb, RcErr *err)
{
    size_t cap = mb->caphash ? 2*mb->caphash : 1024, i;
    MeshVKey *nh = rc_calloc(cap, sizeof *nh);
    if (!nh) return rc_fail(err, "", 0, "memory limit reached");
    for (i = 0; i < mb->caphash; i++) {
        size_t j;
        if (!mb->vhash[i].flags) continue;
        for (j = vkey_hash(&mb->vhash[i]) & (cap - 1); nh[j].flags; j = (j + 1) & (cap - 1))
            ;
        nh[j] = mb->vhash[i];
    }
    rc_free(mb->vhash);
    mb->vhash = nh;
    mb->caphash = cap;
    return 0;
}

int32_t mesh_encode_dir(const double n[3])
{
    int32_t c[3], code = 0, d1, d2, big;
    int i;
    for (i = 0; i < 3; i++) {
        c[i] = (int32_t)(fabs(n[i])*11584.5 + 0.5);
        if (n[i] < 0.0) code |= 1 << i;
    }
    if (!c[0] && !c[1] && !c[2]) return 0;
    if (c[0] <= c[1]) { code |= 0x08; d1 = c[0]; big = c[1]; }
    else { d1 = c[1]; big = c[0]; }
    if (c[2] <= big) { code |= 0x10; d2 = c[2]; }
    else d2 = big;
    code |= d1 << 5 | d2 << 18;
    return code ? code : 8;
}

void mesh_decode_dir(int32_t code, double n[3])
{
    double a, b, c;
    if (!code) { n[0] = n[1] = n[2] = 0.0; return; }
    a = ((code >> 5) & 0x1fff) * (1/11584.5);
    b = ((code >> 18) & 0x1fff) * (1/11584.5);
    c = 1 - a*a - b*b;
    c = c > 0.0 ? sqrt(c) : 0.0;
    switch (code & 0x18) {
    case 0x00: n[0] = b; n[1] = a; n[2] = c; break;
    case 0x08: n[0] = a; n[1] = b; n[2] = c; break;
    case 0x10: n[0] = c; n[1] = a; n[2] = b; break;
    default:   n[0] = a; n[1] = c; n[2] = b; break;
    }
    for (int i = 0; i < 3; i++)
        if (code & (1 << i)) n[i] = -n[i];
}

static int encode_vertex(MeshBuild *mb, const MeshTri *t, int k, MeshVKey *key,
                         RcErr *err)
{
    int i;
    memset(key, 0, sizeof *key);
    key->flags = t->flags;
    for (i = 0; i < 3; i++) {
        if (t->p[k][i] < mb->org[i] || t->p[k][i] >= mb->org[i] + mb->size)
            return mb->internal = 1,
               rc_fail(err, "", 0, "addmeshtri failed (vertex outside the cube)");
        key->xyz[i] = (uint32_t)(4294967296.0*(t->p[k][i] - mb->org[i]) / mb->size);
    }
    if (t->flags & MESH_N)
        key->ncode = mesh_encode_dir(t->n[k]);
    if (t->flags & MESH_UV)
        for (i = 0; i < 2; i++) {
            double lo = mb->uvmin[i], hi = mb->uvmax[i];
            if (t->uv[k][i] <= lo || t->uv[k][i] >= hi)
                return mb->internal = 1,
                       rc_fail(err, "", 0, "addmeshtri failed (uv out of range)");
            key->uv[i] = (uint32_t)(4294967296.0*(t->uv[k][i] - lo) / (hi - lo));
        }
    return 0;
}

static MeshPatch *patch_new(MeshBuild *mb, RcErr *err)
{
    MeshPatch *p;
    if (mb->npatch >= MESH_MAXPATCH) {
        rc_fail(err, "", 0, "too many mesh patches");
        return NULL;
    }
    if (rc_grow((void **)&mb->patch, &mb->cappatch, mb->npatch + 1, sizeof *mb->patch) ||
        !(p = rc_calloc(1, sizeof *p))) {
        rc_fail(err, "", 0, "memory limit reached");
        return NULL;
    }
    mb->patch[mb->npatch++] = p;
    return p;
}

/* The vertex ID of a triangle corner, adding the vertex if new. */
static int32_t vertex_id(MeshBuild *mb, const MeshTri *t, int k, RcErr *err)
{
    MeshVKey key;
    MeshPatch *p;
    size_t j;
    int s;
    if (encode_vertex(mb, t, k, &key, err)) return -1;
    if (2*(mb->nvhash + 1) > mb->caphash && vhash_grow(mb, err)) return -1;
    for (j = vkey_hash(&key) & (mb->caphash - 1); mb->vhash[j].flags;
         j = (j + 1) & (mb->caphash - 1))
        if (vkey_eq(&mb->vhash[j], &key)) return mb->vhash[j].id;
    p = mb->npatch ? mb->patch[mb->npatch - 1] : NULL;
    if (!p || p->nv >= MESH_PATCHVERTS)
        if (!(p = patch_new(mb, err))) return -1;
    s = p->nv++;
    memcpy(p->xyz[s], key.xyz, sizeof key.xyz);
    if (key.flags & MESH_N) { p->has_n = 1; p->ncode[s] = key.ncode; }
    if (key.flags & MESH_UV) { p->has_uv = 1; p->uv[s][0] = key.uv[0]; p->uv[s][1] = key.uv[1]; }
    key.id = (int32_t)((mb->npatch - 1) << 8 | (size_t)s);
    mb->vhash[j] = key;
    mb->nvhash++;
    mb->nverts++;
    return key.id;
}

static void local_material(MeshPatch *p, int k, int32_t mat)
{
    int i;
    if (k == 0) {
        p->solemat = mat;
    } else if (!p->have_matlist && mat != p->solemat) {
        p->have_matlist = 1;
        for (i = 0; i < k; i++) p->localmat[i] = (int16_t)p->solemat;
    }
    if (p->have_matlist) p->localmat[k] = (int16_t)mat;
}

/* Store triangle t in the patches; returns its ID or -1. */
static int32_t add_triangle(MeshBuild *mb, MeshTri *t, RcErr *err)
{
    int32_t v[3], pt[3], r[3], mat = t->mat;
    MeshPatch *p;
    int k, c;
    for (k = 0; k < 3; k++) {
        if ((v[k] = vertex_id(mb, t, k, err)) < 0) return -1;
        pt[k] = v[k] >> 8;
    }
    if (mat > 32766)
        return rc_fail(err, "", 0, "too many mesh materials"), -1;
    if (mat + 1 > mb->nmats) mb->nmats = mat + 1;
    if (pt[0] == pt[1] && pt[1] == pt[2] && mb->patch[pt[0]]->nlocal < MESH_MAXLOCAL) {
        p = mb->patch[pt[0]];
        k = p->nlocal++;
        for (c = 0; c < 3; c++) p->local[k][c] = (uint8_t)(v[c] & 0xff);
        local_material(p, k, mat);
        return pt[0] << 10 | k;
    }
    if (pt[0] == pt[1] && pt[1] != pt[2]) { r[0] = v[2]; r[1] = v[0]; r[2] = v[1]; }
    else if (pt[0] == pt[2] && pt[0] != pt[1]) { r[0] = v[1]; r[1] = v[2]; r[2] = v[0]; }
    else { r[0] = v[0]; r[1] = v[1]; r[2] = v[2]; }
    for (k = 0; k < 3; k++) pt[k] = r[k] >> 8;
    if (pt[1] == pt[2] && mb->patch[pt[1]]->nj1 < MESH_MAXJ) {
        p = mb->patch[pt[1]];
        k = p->nj1++;
        p->j1[k].v1 = r[0];
        p->j1[k].s2 = (uint8_t)(r[1] & 0xff);
        p->j1[k].s3 = (uint8_t)(r[2] & 0xff);
        p->j1[k].mat = (int16_t)mat;
        return pt[1] << 10 | 0x200 | k;
    }
    c = 0;
    for (k = 1; k < 3; k++)
        if (mb->patch[pt[k]]->nj2 < mb->patch[pt[c]]->nj2) c = k;
    p = mb->patch[pt[c]];
    if (p->nj2 >= MESH_MAXJ)
        return mb->internal = 1, rc_fail(err, "", 0, "too many patch triangles in addmeshtri"), -1;
    k = p->nj2++;
    p->j2[k].v1 = r[(c + 1) % 3];
    p->j2[k].v2 = r[(c + 2) % 3];
    p->j2[k].s3 = (uint8_t)(r[c] & 0xff);
    p->j2[k].mat = (int16_t)mat;
    return pt[c] << 10 | 0x300 | k;
}

static int cmp_i32(const void *a, const void *b)
{
    int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
    return (x > y) - (x < y);
}

static int convert(MeshBuild *mb, int32_t ni, RcErr *err)
{
    MeshNode *nd = &mb->node[ni];
    int k;
    if (nd->kind == OCT_TREE) {
        int32_t kid = nd->kid;
        for (k = 7; k >= 0; k--)
            if (convert(mb, kid + k, err)) return -1;
        return 0;
    }
    if (nd->kind != OCT_FULL) return 0;
    for (k = nd->n - 1; k >= 0; k--) {
        MeshTri *t = &mb->tri[nd->set[k]];
        if (t->id < 0 && (t->id = add_triangle(mb, t, err)) < 0) return -1;
    }
    nd = &mb->node[ni];
    for (k = 0; k < nd->n; k++)
        nd->set[k] = mb->tri[nd->set[k]].id;
    qsort(nd->set, (size_t)nd->n, sizeof *nd->set, cmp_i32);
    return 0;
}

int mesh_make_patches(MeshBuild *mb, RcErr *err)
{
    return convert(mb, 0, err);
}

/* ---- validation (§2.6) -------------------------------------------------- */

int mesh_validate(const MeshBuild *mb, RcErr *err)
{
    size_t i;
    int k;
    for (i = 0; i < (size_t)mb->nmats; i++) {
        const RadObj *o = &mb->mats->obj[i];
        if (!rad_is_modifier(o->type))
            return rc_fail(err, "", 0, "non-modifier in mesh (%s \"%s\")",
                           rad_type_name(o->type), o->id ? o->id : "");
    }
    if (mb->nmats <= 0) return 0;
    for (i = 0; i < mb->npatch; i++) {
        const MeshPatch *p = mb->patch[i];
        if (p->nlocal > 0) {
            if (!p->have_matlist && (p->solemat < 0 || p->solemat >= mb->nmats))
                return rc_fail(err, "", 0, "bad local triangle material");
            for (k = 0; p->have_matlist && k < p->nlocal; k++)
                if (p->localmat[k] < 0 || p->localmat[k] >= mb->nmats)
                    return rc_fail(err, "", 0, "bad local triangle material");
        }
        for (k = 0; k < p->nj1; k++)
            if (p->j1[k].mat < 0 || p->j1[k].mat >= mb->nmats)
                return rc_fail(err, "", 0, "bad j1 triangle material");
        for (k = 0; k < p->nj2; k++)
            if (p->j2[k].mat < 0 || p->j2[k].mat >= mb->nmats)
                return rc_fail(err, "", 0, "bad j2 triangle material");
    }
    return 0;
}

/* ---- statistics (§2.7) -------------------------------------------------- */

static void count_leaves(const MeshBuild *mb, int32_t ni, long *leaves, long *empty,
                         long *members)
{
    const MeshNode *nd = &mb->node[ni];
    int k;
    if (nd->kind == OCT_TREE) {
        for (k = 0; k < 8; k++) count_leaves(mb, nd->kid + k, leaves, empty, members);
        return;
    }
    (*leaves)++;
    if (nd->kind == OCT_EMPTY) (*empty)++;
    else *members += nd->n;
}

void mesh_print_stats(const MeshBuild *mb, FILE *fp)
{
    long nn = 0, nuv = 0, nloc = 0, nj1 = 0, ntri, leaves = 0, empty = 0, members = 0;
    size_t i;
    int k;
    for (i = 0; i < mb->npatch; i++) {
        const MeshPatch *p = mb->patch[i];
        for (k = 0; k < p->nv; k++) {
            nn += p->has_n && p->ncode[k] != 0;
            nuv += p->has_uv && (p->uv[k][0] || p->uv[k][1]);
        }
        nloc += p->nlocal;
        nj1 += p->nj1;
    }
    ntri = (long)mb->ntri;
    count_leaves(mb, 0, &leaves, &empty, &members);
    fprintf(fp, "Mesh statistics:\n");
    fprintf(fp, "\t%ld materials\n", (long)mb->nmats);
    fprintf(fp, "\t%ld patches (%.2f MBytes)\n", (long)mb->npatch,
            (double)(mb->npatch * sizeof(MeshPatch)) / (1024.0*1024.0));
    fprintf(fp, "\t%ld vertices (%.1f%% w/ normals, %.1f%% w/ uv)\n", mb->nverts,
            mb->nverts ? 100.0*nn/mb->nverts : 0.0, mb->nverts ? 100.0*nuv/mb->nverts : 0.0);
    fprintf(fp, "\t%ld triangles (%.1f%% local, %.1f%% joiner)\n", ntri,
            ntri ? 100.0*nloc/ntri : 0.0, ntri ? 100.0*nj1/ntri : 0.0);
    fprintf(fp, "\t%ld leaves in octree (%.1f%% empty, %.2f avg. set size)\n", leaves,
            leaves ? 100.0*empty/leaves : 0.0,
            leaves > empty ? (double)members/(leaves - empty) : 0.0);
}
