/*
** run.c — the whole estimate: one walk over the leaves feeds every
** accumulator (eq 4 depth, eq 5/6 blocking, the object counts), then
** eqs 7 and 8 turn the means into costs.
**
** The walk is our own rather than oct_leaves so that the estimator
** checks what it is given: a tree read from a damaged file, or put
** together by hand, must give an error, not a crash or a loop.
*/
#include <math.h>
#include <pthread.h>
#include <string.h>

#include "estimate/estimate.h"

typedef int (*LeafFn)(void *ctx, int h, const double org[3], double size,
                      const int32_t *set, int n, RcErr *err);

typedef struct Pending {
    uint32_t node;
    int      h;
    double   org[3], size;
} Pending;

/* Visit the leaves of t in order (children 0..7, bit 0 = x, 1 = y,
** 2 = z), checking every reference.  Children always come after their
** parent in oconv's node array and every node is visited at most once. */
static int walk(const OctTree *t, int32_t nobj, LeafFn fn, void *ctx, RcErr *err)
{
    Pending st[8 * (OCT_MAXDEPTH + 1)];
    size_t visited = 0;
    int sp = 0;

    if (t->node == NULL || t->nnode == 0)
        return rc_fail(err, NULL, 0, "octree has no root node");
    st[sp++] = (Pending){ 0, 0, { t->org[0], t->org[1], t->org[2] }, t->size };
    while (sp > 0) {
        Pending c = st[--sp];
        OctNode nd = t->node[c.node];
        uint32_t ref = OCT_REF(nd);
        if (++visited > t->nnode)
            return rc_fail(err, NULL, 0, "malformed octree: nodes shared or cyclic");
        switch (OCT_KIND(nd)) {
        case OCT_EMPTY:
            if (fn(ctx, c.h, c.org, c.size, NULL, 0, err) < 0)
                return -1;
            break;
        case OCT_FULL: {
            int32_t n;
            if ((size_t)ref >= t->nset || (n = t->set[ref]) < 0
                || (size_t)n > t->nset - ref - 1)
                return rc_fail(err, NULL, 0, "malformed octree: set %lu out of range",
                               (unsigned long)ref);
            for (int32_t j = 1; j <= n; j++)
                if (t->set[ref + j] < 0 || t->set[ref + j] >= nobj)
                    return rc_fail(err, NULL, 0, "malformed octree: object %ld in a set "
                                   "of a tree of %ld objects",
                                   (long)t->set[ref + j], (long)nobj);
            if (fn(ctx, c.h, c.org, c.size, t->set + ref + 1, n, err) < 0)
                return -1;
            break;
        }
        case OCT_TREE: {
            double half = c.size * 0.5;
            if (ref <= c.node || (size_t)ref + 8 > t->nnode)
                return rc_fail(err, NULL, 0, "malformed octree: node %lu has children "
                               "at %lu", (unsigned long)c.node, (unsigned long)ref);
            if (c.h >= OCT_MAXDEPTH)
                return rc_fail(err, NULL, 0, "octree deeper than %d levels", OCT_MAXDEPTH);
            for (int k = 7; k >= 0; k--) {
                Pending ch = { ref + (uint32_t)k, c.h + 1, { 0, 0, 0 }, half };
                for (int a = 0; a < 3; a++)
                    ch.org[a] = c.org[a] + ((k >> a & 1) ? half : 0.0);
                st[sp++] = ch;
            }
            break;
        }
        default:
            return rc_fail(err, NULL, 0, "malformed octree: node kind 3");
        }
    }
    return 0;
}

/* ---- the per-leaf work -------------------------------------------------- */

/* What the walk needs of an object, in one cache line: on a large scene
** the leaves visit objects in spatial order, not memory order, and each
** visit costs a cache miss or two; one line keeps it to one. */
typedef struct Rec {
    EstBox box;
    double full;            /* EstSurf.full */
    int    kind;            /* EstSurf.kind, -1 = not computed yet */
    int    seen;            /* met in some leaf */
} Rec;

typedef struct Acc {
    OctTree       *t;
    Rec           *rec;
    const EstOptions *o;
    EstResult     *r;
    EstMean        mean[EST_NMETH];
    EstScratch     scr;
    EstBox        *leafbox;
    size_t         capleafbox;
    int            surface;     /* compute the surface reading ... */
    int            surface_here;/* ... in this walk (else in a thread of its own) */
} Acc;

/* The surface reading of one leaf (the records' kinds are filled in
** before the walk: this may run in a second thread, reading only). */
static int surface_leaf(void *ctx, int h, const double org[3], double size,
                        const int32_t *set, int n, RcErr *err)
{
    Acc *a = ctx;
    double ps = 0.0;
    (void)err;
    for (int j = 0; j < n; j++) {
        const Rec *o = &a->rec[set[j]];
        EstSurf sf = { o->full, o->kind };
        ps += est_surface_p(a->t, set[j], &sf, &o->box, org, size);
    }
    if (ps > 1.0)
        ps = 1.0;
    est_mean_add(&a->mean[EST_M_SURFACE], h, ps);
    return 0;
}

static int on_leaf(void *ctx, int h, const double org[3], double size,
                   const int32_t *set, int n, RcErr *err)
{
    Acc *a = ctx;
    EstResult *r = a->r;
    double p = 0.0, pp = 0.0;

    r->leaves++;
    r->hist[h]++;
    if (h > r->maxdepth)
        r->maxdepth = h;
    est_depth_add(&r->depth, h);
    r->sum_n += n;
    r->sum_nw4 += n * ldexp(1.0, -2 * h);
    if (n > 0) {
        r->full++;
        if ((size_t)n > a->capleafbox
            && rc_grow((void **)&a->leafbox, &a->capleafbox, (size_t)n, sizeof *a->leafbox) < 0)
            return rc_fail(err, NULL, 0, "memory limit reached (blocking factor)");
        for (int j = 0; j < n; j++) {
            Rec *o = &a->rec[set[j]];
            if (!o->seen) {
                o->seen = 1;
                r->in_tree++;
            }
            a->leafbox[j] = o->box;
        }
        if (est_block_boxes(a->leafbox, n, org, size, 0, &a->scr, &p, err) < 0)
            return -1;
        if (a->o->blocking == EST_BLOCK_PAPER
            && est_block_boxes(a->leafbox, n, org, size, a->o->paper_maxlist,
                               &a->scr, &pp, err) < 0)
            return -1;
    } else
        r->empty++;
    est_mean_add(&a->mean[EST_M_BOX], h, p);
    est_mean_add(&a->mean[EST_M_PAPER], h, pp);
    if (a->surface_here)
        surface_leaf(a, h, org, size, set, n, err);
    return 0;
}

static int finish(Acc *a, RcErr *err)
{
    EstResult *r = a->r;
    r->dbar = est_depth_avg(&r->depth);
    r->var[EST_M_BOX].have = 1;
    r->var[EST_M_SURFACE].have = a->surface;
    r->var[EST_M_PAPER].have = a->o->blocking == EST_BLOCK_PAPER;
    for (int m = 0; m < EST_NMETH; m++) {
        EstVariant *v = &r->var[m];
        if (!v->have)
            continue;
        v->p8 = est_mean_avg8(&a->mean[m]);
        v->p4 = est_mean_avg4(&a->mean[m]);
        if (est_ct(r->dbar, v->p8, &v->ct8, err) < 0
            || est_ct(r->dbar, v->p4, &v->ct4, err) < 0)
            return -1;
    }
    r->method = a->o->blocking == EST_BLOCK_AREA ? EST_M_SURFACE
              : a->o->blocking == EST_BLOCK_PAPER ? EST_M_PAPER : EST_M_BOX;
    r->p8 = r->var[r->method].p8;
    r->p4 = r->var[r->method].p4;
    r->ct = r->var[r->method].ct8;
    r->m_all = r->leaves > 0 ? r->sum_n / r->leaves : 0.0;
    r->m_full = r->full > 0 ? r->sum_n / r->full : 0.0;
    r->mct = r->m_all * r->ct.ct;
    r->m4 = r->depth.w > 0 ? r->sum_nw4 / r->depth.w : 0.0;
    r->mct4 = r->m4 * r->var[r->method].ct4.ct;
    est_apply_machine(r);
    return 0;
}

void est_options_default(EstOptions *o)
{
    memset(o, 0, sizeof *o);
    o->blocking = EST_BLOCK_BOX;
    o->surface = 1;
    o->paper_maxlist = EST_PAPER_MAXLIST;
}

static void result_init(EstResult *r, const OctTree *t, int32_t nbox)
{
    EstMachine keep = r->machine;
    EstRays rays = r->rays;
    char src[sizeof r->source];
    const char *model = r->model;
    double rs = r->read_seconds;
    memcpy(src, r->source, sizeof src);
    memset(r, 0, sizeof *r);
    r->machine = keep;
    r->rays = rays;
    r->model = model;
    r->read_seconds = rs;
    memcpy(r->source, src, sizeof src);
    r->objects = t->scene ? t->scene->nobj : (t->nobj > nbox ? t->nobj : nbox);
    memcpy(r->cube_org, t->org, sizeof r->cube_org);
    r->cube_size = t->size;
}

/* The surface reading walks the tree a second time in a thread of its
** own when the tree is large enough to be worth it: both walks visit the
** leaves in the same order and each keeps its own sums, so the figures are
** the same as from one walk. */
#define EST_THREAD_MINNODES 20000

typedef struct SurfaceJob {
    Acc     acc;
    int32_t nrec;
    int     rc;
    RcErr   err;
} SurfaceJob;

static void *surface_job(void *v)
{
    SurfaceJob *j = v;
    j->rc = walk(j->acc.t, j->nrec, surface_leaf, &j->acc, &j->err);
    return NULL;
}

static int run_core(OctTree *t, Rec *rec, int32_t nrec,
                    const EstOptions *o, EstResult *r, RcErr *err)
{
    EstOptions def;
    Acc a;
    SurfaceJob job;
    pthread_t tid;
    int rc, threaded = 0;

    if (o == NULL) {
        est_options_default(&def);
        o = &def;
    }
    result_init(r, t, nrec);
    memset(&a, 0, sizeof a);
    a.t = t;
    a.rec = rec;
    a.o = o;
    a.r = r;
    a.surface = (o->surface || o->blocking == EST_BLOCK_AREA) && t->scene != NULL;
    if (o->blocking == EST_BLOCK_AREA && t->scene == NULL)
        return rc_fail(err, NULL, 0, "--blocking=area needs the objects (a frozen "
                       "octree or the scene files)");
    if (a.surface) {
        est_surface_init();
        for (int32_t i = 0; i < nrec; i++)
            if (rec[i].kind < 0) {
                EstSurf sf;
                est_object_surface(t, i, &sf);
                rec[i].full = sf.full;
                rec[i].kind = sf.kind;
            }
        a.surface_here = 1;
        if (t->nnode >= EST_THREAD_MINNODES) {
            memset(&job, 0, sizeof job);
            job.acc = a;
            job.nrec = nrec;
            threaded = pthread_create(&tid, NULL, surface_job, &job) == 0;
            a.surface_here = !threaded;
        }
    }
    rc = walk(t, nrec, on_leaf, &a, err);
    if (threaded) {
        pthread_join(tid, NULL);
        a.mean[EST_M_SURFACE] = job.acc.mean[EST_M_SURFACE];
        if (rc == 0 && job.rc < 0) {
            *err = job.err;
            rc = -1;
        }
    }
    if (rc == 0)
        rc = finish(&a, err);
    est_scratch_free(&a.scr);
    rc_free(a.leafbox);
    return rc;
}

static Rec *recs_new(int32_t n, RcErr *err)
{
    Rec *rec = rc_alloc((size_t)(n > 0 ? n : 1) * sizeof *rec);
    if (rec == NULL)
        rc_fail(err, NULL, 0, "memory limit reached (%ld objects)", (long)n);
    return rec;
}

int est_run_boxes(OctTree *t, const EstBox *boxes, int32_t nbox,
                  const EstOptions *o, EstResult *r, RcErr *err)
{
    double t0 = rc_now(), c0 = rc_cpu_now();
    Rec *rec = recs_new(nbox, err);
    int rc;
    if (rec == NULL)
        return -1;
    for (int32_t i = 0; i < nbox; i++)
        rec[i] = (Rec){ boxes[i], 0.0, -1, 0 };
    rc = run_core(t, rec, nbox, o, r, err);
    rc_free(rec);
    r->seconds = rc_now() - t0;
    r->cpu_seconds = rc_cpu_now() - c0;
    return rc;
}

/* ---- the estimate of a scene's tree ------------------------------------ */

/* The boxes (and surface records) are computed in index order, which
** reads the objects in the order they lie in memory: much kinder to the
** cache than the spatial order of the leaves on a large scene.  Objects
** that are not in the tree cost little: modifiers are skipped by type,
** rejected surfaces were rejected once already. */
int est_run(OctTree *t, const EstOptions *o, EstResult *r, RcErr *err)
{
    int32_t n = t->scene ? t->scene->nobj : 0;
    double t0 = rc_now(), c0 = rc_cpu_now();
    int rc = -1, want_surf;
    Rec *rec;

    if (t->scene == NULL)
        return rc_fail(err, NULL, 0, "the octree's objects are not loaded");
    want_surf = o == NULL || o->surface || o->blocking == EST_BLOCK_AREA;
    if ((rec = recs_new(n, err)) == NULL)
        return -1;
    for (int32_t i = 0; i < n; i++) {
        EstSurf sf = { 0.0, EST_S_NONE };
        if (est_object_box(t, i, &rec[i].box, err) < 0)
            goto done;
        if (want_surf && !est_box_is_empty(&rec[i].box))
            est_object_surface(t, i, &sf);
        rec[i].full = sf.full;
        rec[i].kind = sf.kind;
        rec[i].seen = 0;
    }
    rc = run_core(t, rec, n, o, r, err);
    r->seconds = rc_now() - t0;
    r->cpu_seconds = rc_cpu_now() - c0;
done:
    rc_free(rec);
    return rc;
}
