/*
** build.c — oconv's octree (spec §2.3–§2.7): bounding box, cube,
** insertion with its split order, combine.
**
** Objects are inserted one at a time from the root; every level re-tests
** the object against its cube, exactly as oconv does, because the tests
** are not monotone (a child may be hit where the parent test said HIT
** only by the FTINY margins) and byte-identity depends on it.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "octree/octint.h"

#define FTINY   RC_FTINY
#define FHUGE   RC_FHUGE
#define OMARGIN (10 * RC_FTINY)

/* ---- bounding box (§2.3) ------------------------------------------------- */

static void ext_point(double lo[3], double hi[3], const double p[3])
{
    for (int i = 0; i < 3; i++) {
        if (p[i] < lo[i])
            lo[i] = p[i];
        if (p[i] > hi[i])
            hi[i] = p[i];
    }
}

static void ext_circle(double lo[3], double hi[3], const double c[3], const double ad[3],
                       double r)
{
    for (int i = 0; i < 3; i++) {
        double k = sqrt(1.0 - ad[i] * ad[i]);
        double a = c[i] + k * r, b = c[i] - k * r;
        if (a > hi[i])
            hi[i] = a;
        if (b < lo[i])
            lo[i] = b;
    }
}

static int is_volume(int type)
{
    return type == RAD_INSTANCE || type == RAD_MESH;
}

/* Extend lo/hi by object i; 0 if nothing was added, -1 on error. */
static int object_bbox(OctTree *t, int32_t i, double lo[3], double hi[3], RcErr *err)
{
    RadScene *sc = t->scene;
    RadObj *o = &sc->obj[i];
    int r;

    switch (o->type) {
    case RAD_SPHERE: case RAD_BUBBLE: {
        double p[3];
        if (o->nfargs != 4)
            return rc_fail(err, o->file, o->line, "bad # arguments for %s \"%s\"",
                           rad_type_name(o->type), o->id);
        /* the raw radius: a negative one is flipped only by the cube test */
        for (int k = 0; k < 3; k++) {
            memcpy(p, o->fargs, sizeof p);
            p[k] -= o->fargs[3];
            ext_point(lo, hi, p);
            p[k] += 2.0 * o->fargs[3];
            ext_point(lo, hi, p);
        }
        return 1;
    }
    case RAD_POLYGON: {
        const RadFace *f;
        if (rad_prepare(sc, i, err) < 0)
            return -1;
        f = rad_face(sc, i);
        for (int k = 0; k < f->nv; k++)
            ext_point(lo, hi, f->v + 3 * k);
        return 1;
    }
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING: {
        const RadCone *c;
        if ((r = rad_prepare(sc, i, err)) <= 0)
            return r;
        c = rad_cone(sc, i);
        if (o->type != RAD_RING)
            ext_circle(lo, hi, c->p0, c->ad, c->r0);
        ext_circle(lo, hi, c->p1, c->ad, c->r1);
        return 1;
    }
    case RAD_INSTANCE: case RAD_MESH: {
        const OctInstance *in = oct_instance(t, i, 0, err);
        double p[3], q[3];
        if (in == NULL)
            return -1;
        for (int k = 0; k < 8; k++) {
            p[0] = (k & 1) ? in->org[0] + in->size : in->org[0];
            p[1] = (k & 2) ? in->org[1] + in->size : in->org[1];
            p[2] = (k & 4) ? in->org[2] + in->size : in->org[2];
            oct_xf_pt(in->fwd.m, p, q);
            ext_point(lo, hi, q);
        }
        return 1;
    }
    }
    return 0;
}

int oct_object_bbox(OctTree *t, int32_t i, double lo[3], double hi[3], RcErr *err)
{
    for (int k = 0; k < 3; k++) {
        lo[k] = FHUGE;
        hi[k] = -FHUGE;
    }
    if (t->scene == NULL || i < 0 || i >= t->scene->nobj)
        return rc_fail(err, NULL, 0, "object %ld out of range", (long)i);
    return object_bbox(t, i, lo, hi, err);
}

/* ---- insertion (§2.5) ---------------------------------------------------- */

static int oom(RcErr *err)
{
    return rc_fail(err, NULL, 0, "memory limit reached while building the octree");
}

/* A child being filled by split.  Until it holds objlim objects every
** object that meets it is simply added (addfull's rule), so they are
** gathered here and the child's set is made once, not once per object;
** from the next one on (which may split the child) oct_add takes over. */
typedef struct Kid {
    uint32_t ni;
    double   org[3], size;
    int      depth;
    int      open;              /* still gathering */
    int      n;
    int32_t  m[OCT_MAXSET];
} Kid;

static int kid_close(OctBuild *b, Kid *kid)
{
    OctTree *t = b->ctx.t;
    int64_t ref;
    kid->open = 0;
    if (kid->n == 0)
        return 0;
    for (int i = 1; i < kid->n; i++) {          /* ascending, as sets are kept */
        int32_t x = kid->m[i];
        int j = i;
        for (; j > 0 && kid->m[j - 1] > x; j--)
            kid->m[j] = kid->m[j - 1];
        kid->m[j] = x;
    }
    if ((ref = oct_set_intern(t, &b->pool, kid->m, kid->n)) < 0)
        return oom(b->ctx.err);
    t->node[kid->ni] = OCT_MAKE(OCT_FULL, ref);
    return 0;
}

static int add_tested(OctBuild *b, uint32_t ni, const double org[3], double size, int depth,
                      int32_t obj, int r);

/* r: the object's test against the kid's cube if made already, else
** UNTESTED (made here, in the order oconv makes it). */
#define UNTESTED 3
#define KIDS_KNOWN 0x100

/* Kid k's answer from a split's kids[] entry. */
static int kid_answer(uint16_t kids, int k)
{
    if (!(kids & KIDS_KNOWN))
        return UNTESTED;
    return (kids >> k) & 1 ? OCT_HIT : OCT_MISS;
}

static int kid_add(OctBuild *b, Kid *kid, int32_t obj, int r)
{
    if (kid->open && kid->n >= b->objlim && kid_close(b, kid) < 0)
        return -1;
    if (kid->open && kid->n >= OCT_MAXSET   /* objlim above the set limit: addfull's warning */
        && kid_close(b, kid) < 0)
        return -1;
    if (r == UNTESTED)
        r = oct_cube_test(&b->ctx, obj, kid->org, kid->size);
    if (r <= 0)
        return r;
    if (!kid->open)
        return add_tested(b, kid->ni, kid->org, kid->size, kid->depth, obj, r);
    kid->m[kid->n++] = obj;
    return 0;
}

static int split(OctBuild *b, uint32_t ni, const double org[3], double size, int depth,
                 int32_t obj)
{
    OctTree *t = b->ctx.t;
    const RadObj *objs = t->scene->obj;
    int32_t mem[OCT_MAXSET];
    unsigned char kind[OCT_MAXSET];     /* 0 plain, 1 volume not IN, 2 volume IN */
    uint16_t kids[OCT_MAXSET + 1];      /* KIDS_KNOWN | hits of oct_cube_kids, or 0 */
    uint32_t ref = OCT_REF(t->node[ni]);
    int n = t->set[ref], j, k, pass;
    int64_t first;

    if (depth >= OCT_MAXDEPTH)
        return rc_fail(b->ctx.err, NULL, 0,
                       "octree deeper than %d levels (too many objects meet in one point;"
                       " lower -r)", OCT_MAXDEPTH);
    if (t->nnode >= b->maxnodes)
        return rc_fail(b->ctx.err, NULL, 0,
                       "octree of more than %zu nodes: objects lie too close together for"
                       " this -r and -n (lower -r or raise -n)", b->maxnodes);
    memcpy(mem, t->set + ref + 1, (size_t)n * sizeof *mem);
    for (j = 0; j < n; j++) {
        kind[j] = 0;
        if (is_volume(objs[mem[j]].type)) {
            int r = oct_cube_test(&b->ctx, mem[j], org, size);
            if (r < 0)
                return -1;
            kind[j] = r == OCT_IN ? 2 : 1;
        }
    }
    /* the answers of the tests that can be made for all 8 kids at once (pure
    ** ones: making them before their turn changes nothing); obj's at kids[n] */
    for (j = 0; j <= n; j++) {
        unsigned hits;
        kids[j] = oct_cube_kids(&b->ctx, j < n ? mem[j] : obj, org, size, &hits)
                  ? (uint16_t)(KIDS_KNOWN | hits) : 0;
    }
    oct_set_free(t, &b->pool, ref);
    if ((first = oct_nodes_new(t, &b->pool)) < 0)
        return oom(b->ctx.err);
    t->node[ni] = OCT_MAKE(OCT_TREE, first);
    for (k = 0; k < 8; k++) {
        Kid kid;
        kid.ni = (uint32_t)first + k;
        kid.n = 0;
        kid.open = b->objlim > 0;
        kid.size = size * 0.5;
        kid.depth = depth + 1;
        oct_child_org(org, size, k, kid.org);
        for (pass = 0; pass < 4; pass++) {
            if (pass == 1) {
                if (kid_add(b, &kid, obj, kid_answer(kids[n], k)) < 0)
                    return -1;
                continue;
            }
            for (j = 0; j < n; j++)
                if (kind[j] == (pass == 0 ? 0 : pass - 1)
                    && kid_add(b, &kid, mem[j], kid_answer(kids[j], k)) < 0)
                    return -1;
        }
        if (kid.open && kid_close(b, &kid) < 0)
            return -1;
    }
    return 0;
}

static int addfull(OctBuild *b, uint32_t ni, const double org[3], double size, int depth,
                   int32_t obj, int r)
{
    OctTree *t = b->ctx.t;
    uint32_t ref = OCT_REF(t->node[ni]);
    int n = t->set[ref];
    int64_t nr;

    if (r == OCT_IN || n < b->objlim || size * 0.5 < b->ctx.mincusize) {
        if (n >= OCT_MAXSET) {
            rc_warn(NULL, 0, "set overflow in add2full (%s)", t->scene->obj[obj].id);
            return 0;
        }
        if ((nr = oct_set_insert(t, &b->pool, ref, obj)) < 0)
            return oom(b->ctx.err);
        t->node[ni] = OCT_MAKE(OCT_FULL, nr);
        return 0;
    }
    return split(b, ni, org, size, depth, obj);
}

/* add() once the test of obj against this cube said r (HIT or IN). */
static int add_tested(OctBuild *b, uint32_t ni, const double org[3], double size, int depth,
                      int32_t obj, int r)
{
    OctTree *t = b->ctx.t;
    OctNode n = t->node[ni];
    int64_t ref;
    unsigned hits;

    switch (OCT_KIND(n)) {
    case OCT_TREE: {
        uint32_t c = OCT_REF(n);
        int all = !oct_cube_kids(&b->ctx, obj, org, size, &hits);
        for (int k = 0; k < 8; k++) {
            double co[3];
            if (!all && !((hits >> k) & 1))
                continue;
            oct_child_org(org, size, k, co);
            if (all ? oct_add(b, c + k, co, size * 0.5, depth + 1, obj) < 0
                    : add_tested(b, c + k, co, size * 0.5, depth + 1, obj, OCT_HIT) < 0)
                return -1;
        }
        return 0;
    }
    case OCT_EMPTY:
        if ((ref = oct_set_new(t, &b->pool, obj)) < 0)
            return oom(b->ctx.err);
        t->node[ni] = OCT_MAKE(OCT_FULL, ref);
        return 0;
    default:
        return addfull(b, ni, org, size, depth, obj, r);
    }
}

int oct_add(OctBuild *b, uint32_t ni, const double org[3], double size, int depth,
            int32_t obj)
{
    int r = oct_cube_test(&b->ctx, obj, org, size);
    if (r <= 0)
        return r;
    return add_tested(b, ni, org, size, depth, obj, r);
}

/* ---- the whole build ------------------------------------------------------- */

/* Cube from the bounding box (§2.4). */
static void bbox_cube(OctTree *t, double lo[3], double hi[3])
{
    if (!(lo[0] <= hi[0]))
        return;                 /* nothing bounded: 0 0 0 0 */
    for (int i = 0; i < 3; i++) {
        lo[i] -= OMARGIN;
        hi[i] += OMARGIN;
    }
    t->size = hi[0] - lo[0];
    if (hi[1] - lo[1] > t->size)
        t->size = hi[1] - lo[1];
    if (hi[2] - lo[2] > t->size)
        t->size = hi[2] - lo[2];
    for (int i = 0; i < 3; i++)
        t->org[i] = ((hi[i] + lo[i]) - t->size) * 0.5;
}

/* The OctObjRef array and the polygons' boxes, polygons filled in
** (spheres are at their first test).  On out of memory both stay NULL:
** the tests then read the object records, with the same answers. */
static void object_refs(OctCtx *ctx, RadScene *sc, int32_t start)
{
    OctObjRef *fr = rc_calloc((size_t)sc->nobj, sizeof *fr);
    double (*box)[6];
    int32_t nface = 0;
    RcErr ignore;
    if (fr == NULL)
        return;
    for (int32_t i = start; i < sc->nobj; i++)
        nface += sc->obj[i].type == RAD_POLYGON;
    if ((box = rc_alloc((size_t)(nface ? nface : 1) * sizeof *box)) == NULL) {
        rc_free(fr);
        return;
    }
    nface = 0;
    for (int32_t i = start; i < sc->nobj; i++) {
        const RadFace *f;
        double *lo = box[nface], *hi = box[nface] + 3;
        if (sc->obj[i].type != RAD_POLYGON || rad_prepare(sc, i, &ignore) <= 0
            || (f = rad_face(sc, i)) == NULL)
            continue;
        fr[i].kind = OCT_REF_FACE;
        fr[i].box = nface++;
        fr[i].p = f;
        memcpy(lo, f->v, 3 * sizeof *lo);
        memcpy(hi, f->v, 3 * sizeof *hi);
        for (int k = 1; k < f->nv; k++)
            ext_point(lo, hi, f->v + 3 * k);
    }
    ctx->refs = fr;
    ctx->boxes = box;
}

int oct_insert_objects(OctTree *t, int32_t start, const OctParams *p, int have_cube,
                       RcErr *err)
{
    RadScene *sc = t->scene;
    double lo[3] = { FHUGE, FHUGE, FHUGE }, hi[3] = { -FHUGE, -FHUGE, -FHUGE };
    OctBuild b;
    int32_t i;

    if (p->resolu < 1)
        return rc_fail(err, NULL, 0, "bad resolution %d (-r wants a positive integer)",
                       p->resolu);
    for (i = start; i < sc->nobj; i++)
        if (object_bbox(t, i, lo, hi, err) < 0)
            return -1;
    if (!have_cube)
        bbox_cube(t, lo, hi);
    else
        for (int k = 0; k < 3; k++)
            if (lo[k] < t->org[k] || hi[k] > t->org[k] + t->size)
                return rc_fail(err, NULL, 0, "boundary does not encompass scene");
    oct_set_cubestr(t);
    memset(&b, 0, sizeof b);
    b.ctx.t = t;
    b.ctx.err = err;
    b.ctx.mincusize = t->size / p->resolu - FTINY;
    b.objlim = p->objlim;
    /* Coincident surfaces below FTINY-sized cells split without end (oconv
    ** itself never stops); far above any real tree, give up with a reason. */
    b.maxnodes = (size_t)1 << 25;
    if ((size_t)sc->nobj * 64 > b.maxnodes)
        b.maxnodes = (size_t)sc->nobj * 64;
    if (t->nnode == 0) {
        if (rc_grow((void **)&t->node, &t->capnode, 1, sizeof *t->node) < 0)
            return oom(err);
        t->nnode = 1;
        t->node[0] = OCT_MAKE(OCT_EMPTY, 0);
    } else if (oct_relayout(t, &b.pool, err) < 0)
        return -1;
    object_refs(&b.ctx, sc, start);
    for (i = start; i < sc->nobj; i++)
        if (oct_add(&b, 0, t->org, t->size, 0, i) < 0) {
            rc_free(b.ctx.refs);
            rc_free(b.ctx.boxes);
            oct_pool_free(&b.pool);
            return -1;
        }
    rc_free(b.ctx.refs);
    rc_free(b.ctx.boxes);
    oct_combine(t, &b.pool, 0);
    t->nobj = sc->nobj;
    return oct_compact(t, &b.pool, err);
}

int oct_build(OctTree **out, RadScene *sc, const OctParams *p, RcErr *err)
{
    OctTree *t = oct_tree_new(err);
    *out = NULL;
    if (t == NULL) {
        rad_scene_free(sc);
        return -1;
    }
    t->scene = sc;
    t->frozen = p->frozen;
    if (p->have_cube) {
        for (int k = 0; k < 3; k++)
            t->org[k] = p->bcube[k] - OMARGIN;
        t->size = p->bcube[3] + 2 * OMARGIN;
    }
    if (sc->nfiles > 0) {
        t->files = rc_calloc((size_t)sc->nfiles, sizeof *t->files);
        if (t->files == NULL) {
            oct_free(t);
            return oom(err);
        }
        for (int k = 0; k < sc->nfiles; k++)
            if (strcmp(sc->files[k], "-") != 0
                && (t->files[t->nfiles++] = rc_strdup(sc->files[k])) == NULL) {
                oct_free(t);
                return oom(err);
            }
    }
    if (oct_insert_objects(t, 0, p, p->have_cube, err) < 0) {
        oct_free(t);
        return -1;
    }
    *out = t;
    return 0;
}
