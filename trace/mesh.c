/*
** mesh.c — a ray against a Radiance mesh (mesh.md §5): the ray carried
** into mesh space, a nested walk of the mesh's own octree with its own
** checked set (counted like any walk), Radiance's edge-sign triangle
** test, and the hit carried back.  Replaces the weak stubs of meshhook.c.
**
** Arithmetic is strict (no FMA), which mesh.md §7 reports reproduces all
** fixture rays.
*/
#include <math.h>
#include <string.h>

#include "trace/trcint.h"

typedef struct MeshHit {
    const RtmMesh *m;
    double n[3];                /* unnormalised normal of the best triangle */
} MeshHit;

/* Orientation of the ray relative to the edge (i, j), computed in the
** canonical order (lower vertex ID first) so that two triangles sharing
** an edge agree on it. */
static int side(const RtmMesh *m, const TrcRay *r, int32_t i, int32_t j)
{
    int32_t lo = i < j ? i : j, hi = i < j ? j : i;
    const double *pl = oct_mesh_pos(m, lo), *ph = oct_mesh_pos(m, hi), *d = r->dir;
    double A[3], W[3], c[3], vol;
    int k, s;
    for (k = 0; k < 3; k++) {
        A[k] = pl[k] - r->org[k];
        W[k] = ph[k] - r->org[k];
    }
    c[0] = W[1]*d[2] - W[2]*d[1];
    c[1] = W[2]*d[0] - W[0]*d[2];
    c[2] = W[0]*d[1] - W[1]*d[0];
    vol = (A[0]*c[0] + A[1]*c[1]) + A[2]*c[2];
    s = vol > 0.0 ? 1 : -1;
    return i < j ? s : -s;
}

static void tri_test(MeshHit *h, TrcRay *r, int32_t id)
{
    int32_t v[3];
    const double *p0, *p1, *p2;
    double a[3], b[3], n[3], e[3], den, t;
    int s12, k;
    if (oct_mesh_tri(h->m, id, v, NULL))
        return;
    s12 = side(h->m, r, v[1], v[2]);
    if (side(h->m, r, v[0], v[1]) != s12 || side(h->m, r, v[2], v[0]) != s12)
        return;
    p0 = oct_mesh_pos(h->m, v[0]);
    p1 = oct_mesh_pos(h->m, v[1]);
    p2 = oct_mesh_pos(h->m, v[2]);
    for (k = 0; k < 3; k++) {
        a[k] = p0[k] - p2[k];
        b[k] = p1[k] - p0[k];
        e[k] = p0[k] - r->org[k];
    }
    n[0] = a[1]*b[2] - a[2]*b[1];
    n[1] = a[2]*b[0] - a[0]*b[2];
    n[2] = a[0]*b[1] - a[1]*b[0];
    den = rc_dot(r->dir, n);
    if (den == 0.0)
        return;
    t = rc_dot(e, n) / den;
    if (t <= RC_FTINY || t >= r->rot)
        return;
    r->rot = t;
    r->aft = 0;
    for (k = 0; k < 3; k++)
        r->rop[k] = r->org[k] + r->dir[k]*t;
    memcpy(h->n, n, sizeof h->n);
    r->robj = id;
}

/* The set test of the mesh walk: triangle IDs, highest first (§5.2). */
static void mesh_setfn(void *ctx, TrcRay *r, const int32_t *ids, int n, TrcCount *cnt)
{
    int i;
    (void)cnt;
    for (i = n - 1; i >= 0; i--)
        tri_test(ctx, r, ids[i]);
}

/* The ray in mesh space and the walk of the mesh octree (§5.1 steps 1–3).
** Returns 1 with mr, h filled if a triangle was hit. */
static int mesh_walk(const OctInstance *inst, const TrcRay *r, TrcRay *mr, MeshHit *h,
                     TrcCount *cnt)
{
    const OctTree *mt;
    TrcTree tree;
    int i;

    if (!inst || !inst->mesh)
        return 0;
    h->m = inst->mesh;
    mt = oct_mesh_octree(h->m);
    tree.node = mt->node;
    tree.set = mt->set;
    memcpy(tree.org, mt->org, sizeof tree.org);
    tree.size = mt->size;

    memset(mr, 0, sizeof *mr);
    trc_mult_point(inst->inv.m, r->org, mr->org);
    trc_mult_vector(inst->inv.m, r->dir, mr->dir);
    for (i = 0; i < 3; i++)
        mr->dir[i] /= inst->inv.sca;
    mr->rmax = r->rmax * inst->inv.sca;
    mr->ro.oct = NULL;
    mr->ro.idx = -1;
    mr->surf = mr->ro;
    mr->rot = RC_FHUGE;
    memcpy(mr->rop, mr->org, sizeof mr->rop);
    mr->rod = 1.0;
    mr->robj = -1;
    return trc_localhit(&tree, mr, mesh_setfn, h, cnt) && mr->robj >= 0;
}

int trc_mesh_hit(const TrcOct *o, int32_t idx, const OctInstance *inst,
                 TrcRay *r, TrcCount *cnt)
{
    TrcRay mr;
    MeshHit h;

    if (!mesh_walk(inst, r, &mr, &h, cnt))
        return 0;
    if (mr.rot * inst->fwd.sca >= r->rot)
        return 0;
    r->ro.oct = o;
    r->ro.idx = idx;
    r->surf = r->ro;
    r->aft = 0;
    r->rot = mr.rot * inst->fwd.sca;
    trc_mult_point(inst->fwd.m, mr.rop, r->rop);
    trc_mult_vector(inst->fwd.m, h.n, r->ron);
    rc_normalize(r->ron);
    r->rod = -rc_dot(r->dir, r->ron);
    return 1;
}

/* Barycentric weights of p (on the triangle's plane) from sub-areas. */
static void bary(const double *p0, const double *p1, const double *p2, const double p[3],
                 double w[3])
{
    const double *v[3] = { p0, p1, p2 };
    double e1[3], e2[3], n[3], a[3], b[3], c[3], tot;
    int i, k;
    for (k = 0; k < 3; k++) { e1[k] = p1[k] - p0[k]; e2[k] = p2[k] - p0[k]; }
    n[0] = e1[1]*e2[2] - e1[2]*e2[1];
    n[1] = e1[2]*e2[0] - e1[0]*e2[2];
    n[2] = e1[0]*e2[1] - e1[1]*e2[0];
    tot = rc_dot(n, n);
    for (i = 0; i < 3; i++) {
        const double *q1 = v[(i + 1) % 3], *q2 = v[(i + 2) % 3];
        for (k = 0; k < 3; k++) { a[k] = q1[k] - p[k]; b[k] = q2[k] - p[k]; }
        c[0] = a[1]*b[2] - a[2]*b[1];
        c[1] = a[2]*b[0] - a[0]*b[2];
        c[2] = a[0]*b[1] - a[1]*b[0];
        w[i] = tot > 0.0 ? rc_dot(c, n) / tot : 1.0/3;
    }
}

int trc_mesh_surface(const TrcScene *s, const TrcRay *r, TrcMeshSurf *out)
{
    const TrcOct *o = r->surf.oct;
    const OctInstance *inst;
    const RadScene *ms;
    TrcRay mr;
    MeshHit h;
    TrcCount dummy = { 0 };
    int32_t v[3], mat;
    double w[3], n[3] = { 0, 0, 0 }, nv[3], uv[2];
    int k, i, nn = 0, nuv = 0;

    memset(out, 0, sizeof *out);
    out->tri = -1;
    memcpy(out->normal, r->ron, sizeof out->normal);
    if (!o || o != trc_scene_root(s) || r->surf.idx < 0 || r->surf.idx >= o->nobj ||
        o->g[r->surf.idx].kind != RAD_MESH)
        return 0;
    inst = o->g[r->surf.idx].u.in.inst;
    if (!mesh_walk(inst, r, &mr, &h, &dummy) || oct_mesh_tri(h.m, mr.robj, v, &mat))
        return 0;
    ms = oct_mesh_materials(h.m);
    out->tri = mr.robj;
    out->matscene = ms;
    if (mat >= 0 && mat < ms->nobj) {
        int32_t m = rad_material(ms, mat);
        out->mat = m == RAD_VOID ? NULL : &ms->obj[m];
    }
    bary(oct_mesh_pos(h.m, v[0]), oct_mesh_pos(h.m, v[1]), oct_mesh_pos(h.m, v[2]),
         mr.rop, w);
    for (k = 0; k < 3; k++) {
        int f = oct_mesh_vertex(h.m, v[k], NULL, nv, uv);
        if (f & 2) { nn++; for (i = 0; i < 3; i++) n[i] += w[k]*nv[i]; }
        if (f & 4) { nuv++; for (i = 0; i < 2; i++) out->uv[i] += w[k]*uv[i]; }
    }
    out->has_uv = nuv == 3;
    if (!out->has_uv) out->uv[0] = out->uv[1] = 0.0;
    if (nn == 3) {
        trc_mult_vector(inst->fwd.m, n, out->normal);
        if (rc_normalize(out->normal) == 0.0)
            memcpy(out->normal, r->ron, sizeof out->normal);
    }
    return 1;
}

int trc_mesh_supported(void)
{
    return 1;
}
