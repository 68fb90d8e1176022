/*
** genround.c — genbox -r with more than one segment per quarter circle
** (rounding level > 1): every corner is an octant of a sphere made by
** recursive midpoint subdivision, every edge a strip of quads along the
** same arc points, every face one quad.  Polygons are numbered
** <name>.1, <name>.2, ... in output order.
**
** The spec leaves this output unspecified (§8.1); the layout here was
** read off the fixture of `genbox wall pill 1 1 1 -r 0.2 -n 4` (level 2):
** corner order, the order of the subdivision's children, the edge and
** face tables and each polygon's vertex order.  Only level 2 is accepted,
** since only it has been compared with Radiance.
*/
#include "rad/genround.h"

#include <string.h>

typedef struct Round {
    RcBuf *out;
    const char *mat, *name;
    const double *size;
    double r;
    int count;                  /* polygons written so far */
} Round;

/* Unit-vector midpoint of two unit vectors (Radiance's normalize). */
static void midpoint(const double a[3], const double b[3], double m[3])
{
    int i;
    for (i = 0; i < 3; i++)
        m[i] = a[i] + b[i];
    rc_normalize(m);
}

/* Corner centre of the corner whose axis signs are s (+1 / -1). */
static void centre(const Round *g, const int s[3], double c[3])
{
    int i;
    for (i = 0; i < 3; i++)
        c[i] = s[i] > 0 ? g->size[i] - g->r : g->r;
}

static void put_vertex(Round *g, const double c[3], const double u[3])
{
    int i;
    rc_buf_putc(g->out, '\t');
    for (i = 0; i < 3; i++)
        rc_buf_printf(g->out, i ? " %18.12g" : "%18.12g", c[i] + g->r * u[i]);
    rc_buf_putc(g->out, '\n');
}

static void put_head(Round *g, int nv)
{
    rc_buf_printf(g->out, "\n%s polygon %s.%d\n0\n0\n%d\n", g->mat, g->name,
                  ++g->count, 3 * nv);
}

/* Triangle (a,b,c) of the octant around c0, subdivided lev more times:
** children in the order centre, then the corners at c, b, a. */
static void octant(Round *g, const double c0[3], const double a[3],
                   const double b[3], const double c[3], int lev)
{
    double ab[3], bc[3], ca[3];
    if (lev == 0) {
        put_head(g, 3);
        put_vertex(g, c0, a);
        put_vertex(g, c0, b);
        put_vertex(g, c0, c);
        return;
    }
    midpoint(a, b, ab);
    midpoint(b, c, bc);
    midpoint(c, a, ca);
    octant(g, c0, ab, bc, ca, lev - 1);
    octant(g, c0, c, ca, bc, lev - 1);
    octant(g, c0, b, bc, ab, lev - 1);
    octant(g, c0, a, ab, ca, lev - 1);
}

/* The arc from unit vector a0 to a1 in n = 2^lev steps: pts[0..n]. */
static void arc(const double a0[3], const double a1[3], int lev, double pts[][3])
{
    int n = 1 << lev, step, k;
    memcpy(pts[0], a0, sizeof pts[0]);
    memcpy(pts[n], a1, sizeof pts[n]);
    for (step = n; step > 1; step >>= 1)
        for (k = 0; k < n; k += step)
            midpoint(pts[k], pts[k + step], pts[k + step / 2]);
}

/* Edges: the axis they run along, the arc's start and end directions
** (signed axis numbers, 1-based: +2 = +y, -1 = -x), and the vertex order
** of their quads (0: lo-a1 hi-a1 hi-a0 lo-a0, 1: hi-a1 lo-a1 lo-a0 hi-a0). */
static const int EDGES[12][4] = {
    {0, +2, +3, 0}, {1, +3, -1, 1}, {2, -1, +2, 1}, {1, +3, +1, 0},
    {0, -2, +3, 1}, {2, +1, -2, 1}, {2, +1, +2, 0}, {0, +2, -3, 1},
    {1, -3, +1, 1}, {1, -3, -1, 0}, {2, -1, -2, 0}, {0, -2, -3, 0},
};

/* Faces: per vertex and axis, l/h = inner coordinate low/high, 0/S = the
** face at 0 / at size. */
static const char *const FACES[6] = {
    "lhS llS hlS hhS", "Slh Sll Shl Shh", "hSl lSl lSh hSh",
    "lh0 hh0 hl0 ll0", "0lh 0hh 0hl 0ll", "h0l h0h l0h l0l",
};

static void unit(int code, double u[3])
{
    u[0] = u[1] = u[2] = 0.0;
    u[(code > 0 ? code : -code) - 1] = code > 0 ? 1.0 : -1.0;
}

static void edge(Round *g, const int *e, int lev)
{
    double a0[3], a1[3], pts[65][3], clo[3], chi[3];
    int s[3] = {0, 0, 0}, n = 1 << lev, k, i, ax = e[0];
    unit(e[1], a0);
    unit(e[2], a1);
    for (i = 0; i < 3; i++)                 /* the side the edge is on */
        s[i] = a0[i] + a1[i] < 0 ? -1 : 1;
    s[ax] = -1;
    centre(g, s, clo);
    s[ax] = 1;
    centre(g, s, chi);
    arc(a0, a1, lev, pts);
    for (k = 0; k < n; k++) {
        const double *lo = e[3] ? chi : clo, *hi = e[3] ? clo : chi;
        put_head(g, 4);
        put_vertex(g, lo, pts[k + 1]);
        put_vertex(g, hi, pts[k + 1]);
        put_vertex(g, hi, pts[k]);
        put_vertex(g, lo, pts[k]);
    }
}

static void face(Round *g, const char *f)
{
    int v, i;
    put_head(g, 4);
    for (v = 0; v < 4; v++, f += 4) {
        int s[3];
        double c[3], u[3] = {0, 0, 0};
        for (i = 0; i < 3; i++) {
            s[i] = f[i] == 'h' || f[i] == 'S' ? 1 : -1;
            if (f[i] == '0' || f[i] == 'S')
                u[i] = s[i];
        }
        centre(g, s, c);
        put_vertex(g, c, u);
    }
}

int genbox_round(RcBuf *out, const char *mat, const char *name,
                 const double size[3], double r, int level)
{
    Round g;
    int ci, i;
    if (level != 2)
        return -1;
    g.out = out, g.mat = mat, g.name = name, g.size = size, g.r = r, g.count = 0;
    for (ci = 0; ci < 8; ci++) {
        int s[3] = { ci & 1 ? -1 : 1, ci & 2 ? -1 : 1, ci & 4 ? -1 : 1 };
        double c[3], x[3] = {s[0], 0, 0}, y[3] = {0, s[1], 0}, z[3] = {0, 0, s[2]};
        centre(&g, s, c);
        if ((s[0] * s[1] * s[2]) > 0)       /* even number of minus signs */
            octant(&g, c, x, y, z, level);
        else
            octant(&g, c, y, x, z, level);
    }
    for (i = 0; i < 12; i++)
        edge(&g, EDGES[i], level);
    for (i = 0; i < 6; i++)
        face(&g, FACES[i]);
    return 0;
}
