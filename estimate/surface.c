/*
** surface.c — the blocking factor from the objects' own surfaces
** (--blocking=area), the refinement the paper's conclusion names.
**
** Why c·A/(6 s²): for a convex body K inside a convex cell C, the chance
** that a random line through C meets K is S(K)/S(C) (Cauchy–Crofton), and
** for a box this is exactly eq 5's (Ax+Ay+Az)/(3 s²).  A flat piece of
** area A is a convex body of surface 2A; a curved surface (sphere, cone,
** tube) is crossed twice by most lines that meet it, so its piece counts
** once.  Hence a flat surface adds 2A/(6 s²) and a curved one A/(6 s²),
** A being the part of the surface inside the cell.  The pieces of a cell
** are summed (no overlap correction) and p is capped at 1.
**
** The part inside the cell: polygons are clipped exactly (Sutherland–
** Hodgman against the six faces).  Curved surfaces that cross the cell's
** boundary are sampled at 512 fixed points spread evenly by area (a
** sphere crossing it across one axis only is exact, by Archimedes);
** surfaces wholly inside or wholly outside need no sampling.
** Instances and meshes count the surface of their clipped bounding box.
*/
#include <math.h>
#include <string.h>

#include "estimate/estimate.h"

#define NSPH  512               /* sample points on a sphere */
#define NT    16                /* cone family: along the axis ... */
#define NTH   32                /* ... and around it */

static double sph[NSPH][3];
static double cth[NTH], sth[NTH];
static int    tables_ready;
static void   make_tables(void);

void est_surface_init(void)
{
    if (!tables_ready)
        make_tables();
}

static void make_tables(void)
{
    const double golden = M_PI * (3.0 - sqrt(5.0));
    for (int j = 0; j < NSPH; j++) {
        double z = 1.0 - (2.0 * j + 1.0) / NSPH, r = sqrt(1.0 - z * z);
        sph[j][0] = r * cos(golden * j);
        sph[j][1] = r * sin(golden * j);
        sph[j][2] = z;
    }
    for (int j = 0; j < NTH; j++) {
        cth[j] = cos(2.0 * M_PI * (j + 0.5) / NTH);
        sth[j] = sin(2.0 * M_PI * (j + 0.5) / NTH);
    }
    tables_ready = 1;
}

static int inside(const double p[3], const double org[3], double size)
{
    for (int k = 0; k < 3; k++)
        if (!(p[k] >= org[k] && p[k] <= org[k] + size))
            return 0;
    return 1;
}

/* 1 = box wholly inside the cell, 0 = partly, -1 = not at all. */
static int box_vs_cell(const EstBox *b, const double org[3], double size)
{
    int in = 1;
    for (int k = 0; k < 3; k++) {
        double hi = org[k] + size;
        if (b->hi[k] < org[k] || b->lo[k] > hi)
            return -1;
        if (b->lo[k] < org[k] || b->hi[k] > hi)
            in = 0;
    }
    return in;
}

/* ---- polygons: clip, then Newell's area -------------------------------- */

static int clip_plane(const double (*in)[3], int n, double (*out)[3], int k,
                      double plane, int keep_above)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        const double *a = in[i], *b = in[(i + 1) % n];
        double da = keep_above ? a[k] - plane : plane - a[k];
        double db = keep_above ? b[k] - plane : plane - b[k];
        if (da >= 0)
            memcpy(out[m++], a, sizeof out[0]);
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            for (int j = 0; j < 3; j++)
                out[m][j] = a[j] + (b[j] - a[j]) * t;
            out[m++][k] = plane;
        }
    }
    return m;
}

static double poly_area(const double (*v)[3], int n)
{
    double s[3] = { 0, 0, 0 };
    for (int i = 0; i < n; i++) {
        const double *a = v[i], *b = v[(i + 1) % n];
        s[0] += a[1] * b[2] - a[2] * b[1];
        s[1] += a[2] * b[0] - a[0] * b[2];
        s[2] += a[0] * b[1] - a[1] * b[0];
    }
    return 0.5 * sqrt(rc_dot(s, s));
}

/* Each of the six clips adds at most one vertex: 2 buffers of nv + 6. */
#define SMALLV 64

static double polygon_in_cell(const RadFace *f, const double org[3], double size)
{
    double small[2][SMALLV + 6][3], (*a)[3], (*b)[3], area;
    int n = f->nv;
    void *heap = NULL;
    if (n <= SMALLV) {
        a = small[0];
        b = small[1];
    } else {
        heap = rc_alloc(2 * (size_t)(n + 6) * sizeof *a);
        if (heap == NULL)
            return f->area;             /* out of memory: the whole polygon */
        a = heap;
        b = a + n + 6;
    }
    memcpy(a, f->v, (size_t)n * sizeof a[0]);
    for (int k = 0; k < 3 && n > 0; k++) {
        n = clip_plane((const double (*)[3])a, n, b, k, org[k], 1);
        n = clip_plane((const double (*)[3])b, n, a, k, org[k] + size, 0);
    }
    area = n >= 3 ? poly_area((const double (*)[3])a, n) : 0.0;
    rc_free(heap);
    return area;
}

/* ---- curved surfaces: sampled ------------------------------------------ */

/* Fraction of the sphere inside the cell, by the lattice points.  The
** cell is put in the unit sphere's frame once; the lattice's z runs along
** a crossing axis, and since its points are spaced evenly in z (that is
** what makes them even by area) the ones inside that axis's range are a
** run of indices; only those are tested on the other two axes. */
static double sphere_fraction(const double c[3], double r, const double org[3], double size,
                              int axis)
{
    double lo[3], hi[3], jlo, jhi;
    int u = (axis + 1) % 3, v = (axis + 2) % 3, hit = 0, j0, j1;
    for (int k = 0; k < 3; k++) {
        lo[k] = (org[k] - c[k]) / r;
        hi[k] = (org[k] + size - c[k]) / r;
    }
    /* z_j = 1 - (2j+1)/N lies in [lo, hi] for j in [jlo, jhi] */
    jlo = ceil((NSPH * (1.0 - hi[axis]) - 1.0) * 0.5);
    jhi = floor((NSPH * (1.0 - lo[axis]) - 1.0) * 0.5);
    j0 = jlo < 0 ? 0 : jlo > NSPH ? NSPH : (int)jlo;
    j1 = jhi >= NSPH ? NSPH - 1 : jhi < -1 ? -1 : (int)jhi;
    for (int j = j0; j <= j1; j++)
        hit += sph[j][0] >= lo[u] && sph[j][0] <= hi[u]
            && sph[j][1] >= lo[v] && sph[j][1] <= hi[v];
    return (double)hit / NSPH;
}

/* The sphere's area inside the cell.  When it crosses the cell's
** boundary across one axis only, Archimedes' hat-box theorem gives it
** exactly: a zone between two parallel planes has area 2πr × its height.
** Otherwise it is sampled. */
static double sphere_in_cell(const double c[3], double r, const double org[3], double size)
{
    int ncross = 0, axis = 0;
    for (int k = 0; k < 3; k++)
        if (c[k] - r < org[k] || c[k] + r > org[k] + size) {
            ncross++;
            axis = k;
        }
    if (ncross == 1) {
        double lo = c[axis] - r, hi = c[axis] + r;
        if (lo < org[axis]) lo = org[axis];
        if (hi > org[axis] + size) hi = org[axis] + size;
        return hi > lo ? 2.0 * M_PI * r * (hi - lo) : 0.0;
    }
    return 4.0 * M_PI * r * r * sphere_fraction(c, r, org, size, axis);
}

static void basis(const double ad[3], double e1[3], double e2[3])
{
    double ax[3] = { 0, 0, 0 };
    int k = 0;
    if (fabs(ad[1]) < fabs(ad[k])) k = 1;
    if (fabs(ad[2]) < fabs(ad[k])) k = 2;
    ax[k] = 1.0;
    e1[0] = ad[1] * ax[2] - ad[2] * ax[1];
    e1[1] = ad[2] * ax[0] - ad[0] * ax[2];
    e1[2] = ad[0] * ax[1] - ad[1] * ax[0];
    rc_normalize(e1);
    e2[0] = ad[1] * e1[2] - ad[2] * e1[1];
    e2[1] = ad[2] * e1[0] - ad[0] * e1[2];
    e2[2] = ad[0] * e1[1] - ad[1] * e1[0];
}

/* Fraction of a cone-family surface in the cell, weighted by area. */
static double cone_fraction(const RadCone *c, int ring, const double org[3], double size)
{
    double e1[3], e2[3], win = 0.0, wall = 0.0;
    basis(c->ad, e1, e2);
    for (int i = 0; i < NT; i++) {
        double t = (i + 0.5) / NT, r = c->r0 + (c->r1 - c->r0) * t, ctr[3];
        for (int k = 0; k < 3; k++)
            ctr[k] = ring ? c->p0[k] : c->p0[k] + (c->p1[k] - c->p0[k]) * t;
        for (int j = 0; j < NTH; j++) {
            double p[3];
            for (int k = 0; k < 3; k++)
                p[k] = ctr[k] + r * (cth[j] * e1[k] + sth[j] * e2[k]);
            wall += r;
            if (inside(p, org, size))
                win += r;
        }
    }
    return wall > 0 ? win / wall : 0.0;
}

static double box_surface(const EstBox *b, const double org[3], double size)
{
    double e[3];
    for (int k = 0; k < 3; k++) {
        double lo = b->lo[k] > org[k] ? b->lo[k] : org[k];
        double hi = b->hi[k] < org[k] + size ? b->hi[k] : org[k] + size;
        e[k] = hi > lo ? hi - lo : 0.0;
    }
    return 2.0 * ((e[0] * e[1] + e[1] * e[2]) + e[2] * e[0]);
}

/* ---- public ------------------------------------------------------------- */

int est_object_surface(const OctTree *t, int32_t i, EstSurf *sf)
{
    const RadScene *sc = t->scene;
    const RadObj *o;
    sf->kind = EST_S_NONE;
    sf->full = 0.0;
    if (sc == NULL || i < 0 || i >= sc->nobj || sc->obj[i].geom == NULL)
        goto other;
    o = &sc->obj[i];
    switch (o->type) {
    case RAD_POLYGON: {
        const RadFace *f = rad_face(sc, i);
        if (f) {
            sf->kind = EST_S_POLYGON;
            sf->full = 2.0 * f->area;
        }
        return sf->kind;
    }
    case RAD_SPHERE: case RAD_BUBBLE: {
        double r = fabs(o->fargs[3]);
        sf->kind = EST_S_SPHERE;
        sf->full = 4.0 * M_PI * r * r;
        return sf->kind;
    }
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING: {
        const RadCone *c = rad_cone(sc, i);
        if (c == NULL)
            return sf->kind;
        if (o->type == RAD_RING) {
            sf->kind = EST_S_RING;
            sf->full = 2.0 * M_PI * (c->r1 * c->r1 - c->r0 * c->r0);
        } else {
            sf->kind = EST_S_CONE;
            sf->full = M_PI * (c->r0 + c->r1) * c->sl;
        }
        return sf->kind;
    }
    }
other:
    /* Instances and meshes have no geom record; they count by their box. */
    if (sc && i >= 0 && i < sc->nobj
        && (sc->obj[i].type == RAD_INSTANCE || sc->obj[i].type == RAD_MESH))
        sf->kind = EST_S_BOX;
    return sf->kind;
}

double est_surface_p(const OctTree *t, int32_t i, const EstSurf *sf, const EstBox *box,
                     const double org[3], double size)
{
    const RadScene *sc = t->scene;
    double cell = 6.0 * size * size, a;
    int where;

    if (sf->kind == EST_S_NONE || !(cell > 0) || est_box_is_empty(box))
        return 0.0;
    where = box_vs_cell(box, org, size);
    if (where < 0)
        return 0.0;
    if (sf->kind == EST_S_BOX)
        return box_surface(box, org, size) / cell;
    if (where)
        return sf->full / cell;
    if (!tables_ready)
        make_tables();
    switch (sf->kind) {
    case EST_S_POLYGON:
        a = 2.0 * polygon_in_cell(rad_face(sc, i), org, size);
        break;
    case EST_S_SPHERE: {
        /* centre and radius from the box: the object stays out of the cache */
        double c[3], r = (box->hi[0] - box->lo[0]) * 0.5;
        for (int k = 0; k < 3; k++)
            c[k] = (box->lo[k] + box->hi[k]) * 0.5;
        a = sphere_in_cell(c, r, org, size);
        break;
    }
    default:                    /* EST_S_CONE, EST_S_RING */
        a = sf->full * cone_fraction(rad_cone(sc, i), sf->kind == EST_S_RING, org, size);
        break;
    }
    return a / cell;
}

double est_object_surface_p(OctTree *t, int32_t i, const EstBox *box,
                            const double org[3], double size)
{
    EstSurf sf;
    est_object_surface(t, i, &sf);
    return est_surface_p(t, i, &sf, box, org, size);
}
