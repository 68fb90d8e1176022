/*
** balls.c — the SPD "balls" model: a sphere flake.  A sphere carries
** nine spheres of a third of its radius (six round its equator, three
** above), each of those nine more, and so on; at depth 4 that is
** 1 + 9 + 81 + 729 + 6561 = 7381 spheres.  With the ground plane and
** three point-like light spheres: 7385 surfaces, the paper's count.
**
** -s sets the number of spheres (7381 x s), filled breadth first, so a
** partial last level is filled parent by parent.  No randomness.
*/
#include "models/mdlint.h"

#include <math.h>
#include <string.h>

typedef struct Ball {
    double c[3], r;
    double w[3], u[3], v[3];    /* frame: w points away from the parent */
    int    level;
} Ball;

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void unit(double v[3])
{
    double l = sqrt(rc_dot(v, v));
    v[0] /= l; v[1] /= l; v[2] /= l;
}

/* Child k (0..8) of parent p. */
static void child(const Ball *p, int k, Ball *c)
{
    double az, el, d[3], ref[3] = { 0, 0, 1 };
    int j;
    if (k < 6) {
        az = k * (M_PI / 3);
        el = 0;
    } else {
        az = M_PI / 6 + (k - 6) * (2 * M_PI / 3);
        el = 55 * (M_PI / 180);
    }
    for (j = 0; j < 3; j++)
        d[j] = cos(el) * (cos(az) * p->u[j] + sin(az) * p->v[j]) + sin(el) * p->w[j];
    unit(d);
    c->r = p->r / 3;
    for (j = 0; j < 3; j++)
        c->c[j] = p->c[j] + (p->r + c->r) * d[j];
    memcpy(c->w, d, sizeof d);
    if (fabs(d[2]) > 0.9) {
        ref[0] = 1;
        ref[2] = 0;
    }
    cross(ref, d, c->u);
    unit(c->u);
    cross(d, c->u, c->v);
    c->level = p->level + 1;
}

int mdl_gen_balls(MdlOut *o)
{
    long n = mdl_count(7381 * o->scale, 1), i, have = 1;
    double zmin = 0, ground = 15;
    Ball *b = rc_alloc((size_t)n * sizeof *b);
    static const char *mats[] = { "chrome", "gold", "gold", "ivory", "ivory" };
    if (b == NULL) {
        o->b.oom = 1;
        return -1;
    }
    memset(&b[0], 0, sizeof b[0]);
    b[0].r = 1;
    b[0].w[2] = 1;
    b[0].u[0] = 1;
    b[0].v[1] = 1;
    for (i = 0; have < n; i++) {
        int k;
        for (k = 0; k < 9 && have < n; k++)
            child(&b[i], k, &b[have++]);
    }
    for (i = 0; i < n; i++)
        if (b[i].c[2] - b[i].r < zmin)
            zmin = b[i].c[2] - b[i].r;

    mdl_comment(o, "materials");
    mdl_mirror(o, "chrome", 0.8, 0.8, 0.8);
    mdl_metal(o, "gold", 0.8, 0.6, 0.3, 0.5, 0.08);
    mdl_plastic(o, "ivory", 0.8, 0.75, 0.6, 0.04, 0.05);
    mdl_plastic(o, "ground", 0.4, 0.4, 0.38, 0, 0);
    mdl_light(o, "bulb", 1000, 1000, 900);

    mdl_comment(o, "the ground plane, far larger than the flake");
    {
        double v[4][3] = { { -ground, -ground, 0 }, { ground, -ground, 0 },
                           { ground, ground, 0 }, { -ground, ground, 0 } };
        double up[3] = { 0, 0, 1 };
        mdl_polygon_out(o, "ground", "ground", 4, (const double (*)[3])v, up);
    }
    mdl_comment(o, "three point-like lights");
    {
        static const double lp[3][3] = { { 6, -4, 9 }, { -5, -6, 7 }, { 2, 7, 8 } };
        for (i = 0; i < 3; i++)
            mdl_sphere(o, "bulb", "light", lp[i], 0.15);
    }
    mdl_comment(o, "the flake: %ld spheres, breadth first", n);
    for (i = 0; i < n; i++) {
        double c[3] = { b[i].c[0], b[i].c[1], b[i].c[2] - zmin };
        mdl_sphere(o, mats[b[i].level < 5 ? b[i].level : 4], "ball", c, b[i].r);
    }
    rc_free(b);
    {
        double vp[3] = { 4.8, -3.8, 2.3 }, at[3] = { 0, 0, -zmin };
        mdl_set_view(o, vp, at, 50, 40);
    }
    return 0;
}
