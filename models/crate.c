/*
** crate.c — a wooden shipping crate on a floor of boards, light from
** above.  Every board is a sawn plank with bevelled edges (26 polygons);
** every nail is a head (ring + short cylinder), a shank (cylinder) and a
** point (cone): 4 surfaces.
**
** The crate (1.8 x 1.2 x 1.3 m on three skids): planks make its four
** walls, bottom and lid; cleats, rails and diagonal braces hold the
** walls, battens the lid; each plank is nailed wherever a cleat crosses
** it.  The floor is a square of boards nailed to joists every 0.4 m;
** its size is solved so the total lands on the target (12,668 at -s 1),
** and a few dropped nails on the floor make up the last ones.
** -s narrows the planks (crate detail grows with s) and the floor follows.
** Random (per seed): dropped nails, the nails' exact spots, plank tints.
*/
#include "models/mdlint.h"

#include <math.h>
#include <string.h>

#define CX 0.9              /* crate half length (x) */
#define CY 0.6              /* half width (y) */
#define ZB 0.1              /* skid height: bottom planks start here */
#define T  0.02             /* plank thickness */
#define TC 0.025            /* cleat thickness */
#define ZT 1.3              /* top of the walls */
#define CW 0.09             /* cleat width */
#define CH 0.003            /* bevel */
#define FB 0.12             /* floor board width at -s 1 and above */
#define JS 0.4              /* joist spacing at -s 1 and above */

/* Below -s 1 the floor boards widen and the joists spread, so the floor
** shrinks with the crate's detail. */
typedef struct Floor { double fw, js; } Floor;

static void materials(MdlOut *o)
{
    mdl_comment(o, "materials");
    mdl_plastic(o, "pine", 0.62, 0.46, 0.28, 0.02, 0.15);
    mdl_plastic(o, "pine2", 0.56, 0.4, 0.24, 0.02, 0.15);
    mdl_plastic(o, "spruce", 0.68, 0.55, 0.36, 0.02, 0.15);
    mdl_plastic(o, "floorboard", 0.32, 0.2, 0.12, 0.03, 0.1);
    mdl_metal(o, "iron", 0.35, 0.35, 0.36, 0.6, 0.15);
    mdl_plastic(o, "wall", 0.5, 0.5, 0.5, 0, 0);
    mdl_light(o, "bulb", 60, 58, 50);
}

static const char *tint(MdlOut *o)
{
    static const char *const t[3] = { "pine", "pine2", "spruce" };
    return t[(int)(mdl_rand(o) * 3)];
}

static void board(MdlOut *o, const char *mat, double x0, double y0, double z0,
                  double x1, double y1, double z1)
{
    double lo[3] = { x0, y0, z0 }, hi[3] = { x1, y1, z1 };
    mdl_chamfer_box(o, mat, "plank", lo, hi, CH);
}

/* A nail whose head sits on point p, driven along unit d. */
static void nail(MdlOut *o, const double p[3], const double d[3])
{
    double a[3], b[3], c[3], e[3], up[3];
    int j;
    for (j = 0; j < 3; j++) {
        a[j] = p[j] - 0.0015 * d[j];
        b[j] = p[j] + 0.045 * d[j];
        c[j] = p[j] + 0.049 * d[j];
        e[j] = p[j];
        up[j] = -d[j];
    }
    mdl_ring(o, "iron", "nail", a, up, 0, 0.005);
    mdl_cylinder(o, "iron", "nail", a, e, 0.005);
    mdl_cylinder(o, "iron", "nail", e, b, 0.0014);
    mdl_cone(o, "iron", "nail", b, c, 0.0014, 0);
}

/* A board as a box, for the nailing pass. */
typedef struct Box { double lo[3], hi[3]; } Box;

/* Nail cleat c to plank p through face `ax` (normal axis), heads on the
** side `sgn` (+1: the high face of c, -1: the low face).  Nails go along
** the longer side of the overlap, one every 12 cm, at least two. */
static void nail_pair(MdlOut *o, const Box *c, const Box *p, int ax, int sgn)
{
    int u = (ax + 1) % 3, v = (ax + 2) % 3, j, i, n;
    double lo[3], hi[3], len, d[3] = { 0, 0, 0 };
    for (j = 0; j < 3; j++) {
        lo[j] = c->lo[j] > p->lo[j] ? c->lo[j] : p->lo[j];
        hi[j] = c->hi[j] < p->hi[j] ? c->hi[j] : p->hi[j];
    }
    if (hi[u] - lo[u] < 0.02 || hi[v] - lo[v] < 0.02)
        return;
    if (hi[v] - lo[v] > hi[u] - lo[u]) {
        int t = u;
        u = v;
        v = t;
    }
    len = hi[u] - lo[u];
    n = (int)(len / 0.12);
    if (n < 2)
        n = 2;
    d[ax] = -sgn;
    for (i = 0; i < n; i++) {
        double q[3];
        q[ax] = sgn > 0 ? c->hi[ax] : c->lo[ax];
        q[u] = lo[u] + (i + 0.5) / n * len + mdl_range(o, -0.004, 0.004);
        q[v] = 0.5 * (lo[v] + hi[v]) + mdl_range(o, -0.004, 0.004);
        nail(o, q, d);
    }
}

typedef struct Crate {
    Box   plank[4 * 60 + 2 * 90];    /* the caps in crate() */
    int   np;
    Box   cleat[64];
    int   nc;
} Crate;

static void plank(MdlOut *o, Crate *k, double x0, double y0, double z0,
                  double x1, double y1, double z1)
{
    Box *b = &k->plank[k->np++];
    b->lo[0] = x0; b->lo[1] = y0; b->lo[2] = z0;
    b->hi[0] = x1; b->hi[1] = y1; b->hi[2] = z1;
    board(o, tint(o), x0, y0, z0, x1, y1, z1);
}

static void cleat(MdlOut *o, Crate *k, double x0, double y0, double z0,
                  double x1, double y1, double z1)
{
    Box *b = &k->cleat[k->nc++];
    b->lo[0] = x0; b->lo[1] = y0; b->lo[2] = z0;
    b->hi[0] = x1; b->hi[1] = y1; b->hi[2] = z1;
    board(o, "spruce", x0, y0, z0, x1, y1, z1);
}

/* A diagonal brace in the plane y = const (ax 1) or x = const (ax 0),
** from (s0, z0) to (s1, z1) in that plane, on the outside at `face`;
** nailed once where it crosses each plank of the wall. */
static void brace(MdlOut *o, const Crate *k, int ax, double face, int sgn,
                  double s0, double z0, double s1, double z1, int p0, int p1)
{
    int su = ax == 1 ? 0 : 1, i;
    double c[3], axes[3][3] = { { 0 } }, h[3], ls = s1 - s0, lz = z1 - z0;
    double len = sqrt(ls * ls + lz * lz), d[3] = { 0, 0, 0 };
    c[ax] = face + sgn * TC / 2;
    c[su] = 0.5 * (s0 + s1);
    c[2] = 0.5 * (z0 + z1);
    axes[0][su] = ls / len; axes[0][2] = lz / len;      /* along the brace */
    axes[1][su] = -lz / len; axes[1][2] = ls / len;     /* across, in the wall */
    axes[2][ax] = 1;
    h[0] = len / 2; h[1] = CW / 2; h[2] = TC / 2;
    mdl_obox(o, "spruce", "brace", c, (const double (*)[3])axes, h);
    d[ax] = -sgn;
    for (i = p0; i < p1; i++) {
        double zm = 0.5 * (k->plank[i].lo[2] + k->plank[i].hi[2]), t = (zm - z0) / lz, q[3];
        if (t < 0.08 || t > 0.92)
            continue;
        q[ax] = face + sgn * TC;
        q[su] = s0 + t * ls;
        q[2] = zm;
        nail(o, q, d);
    }
}

/* One long wall (y = sgn * CY). */
static void long_wall(MdlOut *o, Crate *k, int sgn, int nz)
{
    double y0 = sgn > 0 ? CY - T : -CY, y1 = y0 + T, yc0 = sgn > 0 ? CY : -CY - TC;
    double dz = (ZT - ZB - T) / nz;
    int i, p0 = k->np, c0 = k->nc, c;
    static const double xs[3] = { -CX, -CW / 2, CX - CW };
    for (i = 0; i < nz; i++)
        plank(o, k, -CX, y0, ZB + T + i * dz + 0.002, CX, y1, ZB + T + (i + 1) * dz - 0.002);
    for (i = 0; i < 3; i++)
        cleat(o, k, xs[i], yc0, ZB + T, xs[i] + CW, yc0 + TC, ZT);
    for (i = 0; i < 2; i++) {
        double xa = i ? CW / 2 : -CX + CW, xb = i ? CX - CW : -CW / 2;
        cleat(o, k, xa, yc0, ZB + T, xb, yc0 + TC, ZB + T + CW);
        cleat(o, k, xa, yc0, ZT - CW, xb, yc0 + TC, ZT);
        brace(o, k, 1, sgn > 0 ? CY : -CY, sgn, xa + 0.05, ZB + T + CW + 0.05,
              xb - 0.05, ZT - CW - 0.05, p0, k->np);
    }
    for (c = c0; c < k->nc; c++)
        for (i = p0; i < k->np; i++)
            nail_pair(o, &k->cleat[c], &k->plank[i], 1, sgn);
}

/* One end wall (x = sgn * CX), between the long walls. */
static void end_wall(MdlOut *o, Crate *k, int sgn, int nz)
{
    double x0 = sgn > 0 ? CX - T : -CX, x1 = x0 + T, xc0 = sgn > 0 ? CX : -CX - TC;
    double dz = (ZT - ZB - T) / nz, ya = -CY + CW, yb = CY - CW;
    int i, p0 = k->np, c0 = k->nc, c;
    for (i = 0; i < nz; i++)
        plank(o, k, x0, -CY + T, ZB + T + i * dz + 0.002, x1, CY - T, ZB + T + (i + 1) * dz - 0.002);
    cleat(o, k, xc0, -CY, ZB + T, xc0 + TC, ya, ZT);
    cleat(o, k, xc0, yb, ZB + T, xc0 + TC, CY, ZT);
    cleat(o, k, xc0, ya, ZB + T, xc0 + TC, yb, ZB + T + CW);
    cleat(o, k, xc0, ya, ZT - CW, xc0 + TC, yb, ZT);
    brace(o, k, 0, sgn > 0 ? CX : -CX, sgn, ya + 0.05, ZB + T + CW + 0.05,
          yb - 0.05, ZT - CW - 0.05, p0, k->np);
    for (c = c0; c < k->nc; c++)
        for (i = p0; i < k->np; i++)
            nail_pair(o, &k->cleat[c], &k->plank[i], 0, sgn);
}

/* Bottom (on the skids) or lid (under the battens): planks across y. */
static void deck(MdlOut *o, Crate *k, int top, int nx)
{
    double z0 = top ? ZT : ZB, dx = 2 * CX / nx;
    int i, p0 = k->np, c0 = k->nc, c;
    static const double ys[3] = { -CY + 0.02, -0.045, CY - 0.02 - CW };
    for (i = 0; i < nx; i++)
        plank(o, k, -CX + i * dx + 0.002, -CY, z0, -CX + (i + 1) * dx - 0.002, CY, z0 + T);
    for (i = 0; i < 3; i++) {
        if (top)
            cleat(o, k, -CX, ys[i], ZT + T, CX, ys[i] + CW, ZT + T + TC);
        else
            cleat(o, k, -CX, ys[i], 0, CX, ys[i] + CW, ZB);
    }
    for (c = c0; c < k->nc; c++)
        for (i = p0; i < k->np; i++) {
            if (top)
                nail_pair(o, &k->cleat[c], &k->plank[i], 2, 1);
            else        /* driven down from inside through the plank */
                nail_pair(o, &k->plank[i], &k->cleat[c], 2, 1);
        }
}

static void crate(MdlOut *o, double w)
{
    Crate *k = rc_calloc(1, sizeof *k);
    int nz = (int)mdl_count((ZT - ZB - T) / w, 2), nx = (int)mdl_count(2 * CX / w, 2);
    if (k == NULL) {
        o->b.oom = 1;
        return;
    }
    if (nz > 60) nz = 60;
    if (nx > 90) nx = 90;
    mdl_comment(o, "the crate: %d planks a wall, %d in bottom and lid", nz, nx);
    deck(o, k, 0, nx);
    long_wall(o, k, -1, nz);
    long_wall(o, k, 1, nz);
    end_wall(o, k, -1, nz);
    end_wall(o, k, 1, nz);
    deck(o, k, 1, nx);
    rc_free(k);
}

/* Surfaces of a floor of nb boards (square, nb x FB wide). */
static long floor_cost(const Floor *fl, long nb)
{
    double f = nb * fl->fw;
    long nj = (long)(f / fl->js);
    return nb * (26 + 4 * 2 * nj);
}

static void floor_boards(MdlOut *o, const Floor *fl, long nb)
{
    double f = nb * fl->fw, h = f / 2, fw = fl->fw;
    long nj = (long)(f / fl->js), i, j;
    mdl_comment(o, "the floor: %ld boards of %.2f m, nailed to %ld joists", nb, f, nj);
    for (i = 0; i < nb; i++) {
        double x0 = -h + i * fw + 0.002, x1 = -h + (i + 1) * fw - 0.002;
        board(o, "floorboard", x0, -h, -0.022, x1, h, 0);
        for (j = 0; j < nj; j++) {
            double y = -h + (j + 0.5) * f / nj, d[3] = { 0, 0, -1 };
            double p1[3] = { x0 + 0.025, y, 0 }, p2[3] = { x1 - 0.025, y, 0 };
            nail(o, p1, d);
            nail(o, p2, d);
        }
    }
}

/* Nails dropped on the floor, lying flat, in front of the crate. */
static void dropped(MdlOut *o, long n)
{
    long i;
    for (i = 0; i < n; i++) {
        double a = mdl_range(o, 0, 2 * M_PI), r = mdl_range(o, 1.05, 1.6);
        double b = mdl_range(o, 0, 2 * M_PI);
        double p[3] = { r * cos(a), r * sin(a) * 0.9, 0.005 };
        double d[3] = { cos(b), sin(b), 0 };
        if (p[1] > -0.7 && fabs(p[0]) < 1.0)
            p[1] = -0.7 - 0.3 * mdl_rand(o);
        nail(o, p, d);
    }
}

int mdl_gen_crate(MdlOut *o)
{
    long target = lround(12668 * o->scale), nb;
    double w = 0.075 / o->scale, shrink = o->scale < 1 ? sqrt(o->scale) : 1;
    Floor fl;
    fl.fw = FB / shrink;
    fl.js = JS / shrink;
    if (w > 0.5) w = 0.5;
    if (w < 0.02) w = 0.02;
    materials(o);
    mdl_comment(o, "light from above, and the room around");
    {
        double c[3] = { 1.3, -1.1, 3.0 }, n[3] = { 0, 0, -1 };
        mdl_ring(o, "bulb", "lamp", c, n, 0, 0.25);
    }
    crate(o, w);
    nb = (long)ceil(2.8 / fl.fw);     /* wider than the crate, whatever the target */
    while (o->nsurf + floor_cost(&fl, nb + 1) <= target)
        nb++;
    floor_boards(o, &fl, nb);
    mdl_comment(o, "dropped nails");
    dropped(o, (target - o->nsurf) / 4 > 0 ? (target - o->nsurf) / 4 : 0);
    {
        double vp[3] = { 3.0, -2.4, 1.9 }, at[3] = { 0, 0, 0.6 };
        mdl_set_view(o, vp, at, 50, 40);
    }
    return 0;
}
