/*
** scene.c — the tracing view of an octree: every object in the tree
** prepared once (so tracing only reads and threads need no locks), every
** instance octree loaded and given its global index range.
*/
#include <stdlib.h>
#include <string.h>
#include "trace/trcint.h"

static TrcOct *add_oct(TrcScene *s, OctTree *t, int depth, RcErr *err);

/* Check every node reference and mark the objects the tree holds. */
static int scan_tree(const OctTree *t, int32_t nobj, uint8_t *intree, RcErr *err)
{
    if (t->nnode == 0)
        return rc_fail(err, NULL, 0, "octree has no root node");
    for (size_t i = 0; i < t->nnode; i++) {
        OctNode n = t->node[i];
        size_t ref = OCT_REF(n);
        if (OCT_KIND(n) == OCT_TREE) {
            if (ref + 8 > t->nnode)
                return rc_fail(err, NULL, 0, "octree node %zu: child index out of range", i);
        } else if (OCT_KIND(n) == OCT_FULL) {
            if (ref >= t->nset || t->set[ref] < 0 || t->set[ref] > OCT_MAXSET
                || ref + 1 + (size_t)t->set[ref] > t->nset)
                return rc_fail(err, NULL, 0, "octree node %zu: bad object set", i);
            for (int32_t k = 1; k <= t->set[ref]; k++) {
                int32_t o = t->set[ref + k];
                if (o < 0 || o >= nobj)
                    return rc_fail(err, NULL, 0,
                                   "octree set holds object %d of %d", (int)o, (int)nobj);
                intree[o] = 1;
            }
        } else if (OCT_KIND(n) != OCT_EMPTY) {
            return rc_fail(err, NULL, 0, "octree node %zu: bad kind", i);
        }
    }
    return 0;
}

/* Fill the geometry record of in-tree object i. */
static int prep_object(TrcScene *s, TrcOct *o, OctTree *t, int32_t i, int depth, RcErr *err)
{
    RadScene *sc = t->scene;
    TrcGeom *g = &o->g[i];
    int ok = rad_prepare(sc, i, err);
    if (ok < 0)
        return -1;
    if (ok == 0)
        return 0;                       /* rejected: never hit */
    const RadObj *ob = &sc->obj[i];
    switch (ob->type) {
    case RAD_POLYGON: {
        const RadFace *f = rad_face(sc, i);
        if (!f || f->area == 0.0)
            return 0;
        g->u.face = f;
        break;
    }
    case RAD_SPHERE: case RAD_BUBBLE:
        if (ob->nfargs != 4)
            return 0;
        memcpy(g->u.sph.c, ob->fargs, sizeof g->u.sph.c);
        g->u.sph.r = ob->fargs[3];
        break;
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING: {
        const RadCone *c = rad_cone(sc, i);
        if (!c)
            return 0;
        TrcCone *k = rc_arena_alloc(s->arena, sizeof *k);
        if (!k)
            return rc_fail(err, NULL, 0, "memory limit reached");
        k->c = c;
        memcpy(k->tm, c->tm, sizeof k->tm);     /* §6.4, made by rad_prepare */
        g->u.cone = k;
        break;
    }
    case RAD_INSTANCE: case RAD_MESH: {
        const OctInstance *in = oct_instance(t, i, 2, err);
        if (!in)
            return -1;
        g->u.in.inst = in;
        g->u.in.sub = NULL;
        if (ob->type == RAD_INSTANCE) {
            if (!in->oct)
                return rc_fail(err, ob->file, ob->line, "instance '%s' has no octree", ob->id);
            g->u.in.sub = add_oct(s, in->oct, depth + 1, err);
            if (!g->u.in.sub) {
                rc_err_wrap(err, ob->file, ob->line, "in instance '%s': ", ob->id);
                return -1;
            }
        }
        break;
    }
    default:
        return 0;
    }
    g->kind = (int16_t)ob->type;
    return 0;
}

/* Radiance walks the cube it parses from the file's %.12g strings (spec
** §5.1); a tree built in this process has the same strings, so parse
** them when present and the walk is the one of the written file. */
static void walk_cube(const OctTree *t, double org[3], double *size)
{
    for (int i = 0; i < 4; i++)
        if (t->cubestr[i][0] == '\0') {
            memcpy(org, t->org, 3 * sizeof *org);
            *size = t->size;
            return;
        }
    for (int i = 0; i < 3; i++)
        org[i] = atof(t->cubestr[i]);
    *size = atof(t->cubestr[3]);
}

static TrcOct *add_oct(TrcScene *s, OctTree *t, int depth, RcErr *err)
{
    for (int k = 0; k < s->noct; k++)
        if (s->oct[k]->tree == t) {
            if (s->oct[k]->building) {
                rc_fail(err, NULL, 0, "instance octree contains itself");
                return NULL;
            }
            return s->oct[k];
        }
    if (depth > TRC_MAXNEST) {
        rc_fail(err, NULL, 0, "instances nested deeper than %d", TRC_MAXNEST);
        return NULL;
    }
    if (!t->scene) {
        rc_fail(err, NULL, 0, "octree was read without its objects");
        return NULL;
    }
    int32_t nobj = t->scene->nobj;
    if ((int64_t)s->nglobal + nobj > INT32_MAX) {
        rc_fail(err, NULL, 0, "too many objects in scene and instances");
        return NULL;
    }
    TrcOct *o = rc_arena_alloc(s->arena, sizeof *o);
    uint8_t *intree = rc_calloc((size_t)nobj + 1, 1);
    if (!o || !intree || rc_grow((void **)&s->oct, &s->capoct, (size_t)s->noct + 1,
                                 sizeof *s->oct) < 0) {
        rc_free(intree);
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    memset(o, 0, sizeof *o);
    o->tree = t;
    o->nobj = nobj;
    o->base = s->nglobal;
    s->nglobal += nobj;
    o->walk.node = t->node;
    o->walk.set = t->set;
    walk_cube(t, o->walk.org, &o->walk.size);
    o->building = 1;
    s->oct[s->noct++] = o;
    o->g = rc_arena_alloc(s->arena, (size_t)(nobj ? nobj : 1) * sizeof *o->g);
    if (!o->g) {
        rc_free(intree);
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    int rc = scan_tree(t, nobj, intree, err);
    for (int32_t i = 0; rc == 0 && i < nobj; i++) {
        TrcGeom *g = &o->g[i];
        const RadObj *ob = &t->scene->obj[i];
        memset(g, 0, sizeof *g);
        g->kind = -1;
        g->gmod = ob->mod < 0 ? ob->mod : o->base + ob->mod;
        int32_t m = rad_material(t->scene, i);
        g->mat = m == RAD_VOID ? TRC_MAT_NONE
               : rad_is_transparent(t->scene, m) ? TRC_MAT_TRANSP : TRC_MAT_OPAQUE;
        if (intree[i])
            rc = prep_object(s, o, t, i, depth, err);
    }
    rc_free(intree);
    o->building = 0;
    return rc == 0 ? o : NULL;
}

static int warned_mesh(const TrcScene *s)
{
    for (int k = 0; k < s->noct; k++)
        for (int32_t i = 0; i < s->oct[k]->nobj; i++)
            if (s->oct[k]->g[i].kind == RAD_MESH)
                return 1;
    return 0;
}

TrcScene *trc_scene_new(OctTree *oct, RcErr *err)
{
    TrcScene *s = rc_calloc(1, sizeof *s);
    if (!s || !(s->arena = rc_arena_new())) {
        rc_free(s);
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    if (!add_oct(s, oct, 0, err)) {
        trc_scene_free(s);
        return NULL;
    }
    if (!trc_mesh_supported() && warned_mesh(s))
        rc_warn(NULL, 0, "mesh objects are not traced yet: rays miss them");
    return s;
}

void trc_scene_free(TrcScene *s)
{
    if (!s)
        return;
    rc_free(s->oct);
    rc_arena_free(s->arena);
    rc_free(s);
}

const TrcOct *trc_scene_root(const TrcScene *s) { return s->oct[0]; }
const OctTree *trc_oct_tree(const TrcOct *o) { return o->tree; }
const RadScene *trc_oct_scene(const TrcOct *o) { return o->tree->scene; }

const RadObj *trc_obj(TrcObj o)
{
    if (!o.oct || o.idx < 0 || o.idx >= o.oct->nobj)
        return NULL;
    return &o.oct->tree->scene->obj[o.idx];
}

int trc_trace(const TrcScene *s, TrcRay *r, TrcCount *cnt)
{
    const TrcOct *root = s->oct[0];
    return trc_localhit(&root->walk, r, trc_oct_setfn, (void *)root, cnt);
}
