/*
** rpdraw.c — rpict's small-source touch-up (spec rpict.md §3.7): sources
** whose outline in the picture is narrower than -ps pixels may fall
** between the samples, so after each bar rpict aims one shadow ray from
** the eye at the source through every pixel of the bar that the outline
** overlaps, and blends what arrives into that pixel.  Those rays are
** counted like any shadow ray; the blending matters because the next bar
** reads the bar's base line again when it decides where to sample.
**
** The outline is a convex polygon in image coordinates ([0,1]^2, y up):
** the four corners of a flat or distant source, or the hull of the six
** silhouette corners of the box of a sphere or cylinder.  A source with
** any corner behind the eye or outside the picture is left out, as
** rpict leaves it out.
*/
#include "trace/rpolicy.h"
#include "trace/rsrcint.h"

#include <math.h>
#include <string.h>

#define MAXVERT 10              /* corners of a clipped outline */
#define MAXDRAW 4096            /* sources listed for the touch-up */

typedef double Pt[2];

typedef struct DrawSrc {
    int sn;                     /* the source */
    int nv;
    Pt  v[MAXVERT];             /* its outline, clipped to the picture */
} DrawSrc;

struct RpDraw {
    TrcRP   *rp;
    int      xres, yres;
    int      n;
    DrawSrc *s;
};

/* ---- polygons -------------------------------------------------------- */

enum { CLIP_ABOVE, CLIP_BELOW, CLIP_RIGHT, CLIP_LEFT };

static int inside(const double p[2], double cv, int side)
{
    switch (side) {
    case CLIP_ABOVE: return p[1] < cv;
    case CLIP_BELOW: return p[1] >= cv;
    case CLIP_RIGHT: return p[0] < cv;
    default:         return p[0] >= cv;
    }
}

static void crossing(const double a[2], const double b[2], double cv, int side, double r[2])
{
    if (side == CLIP_ABOVE || side == CLIP_BELOW) {
        r[1] = cv;
        r[0] = a[0] + (cv - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
    } else {
        r[0] = cv;
        r[1] = a[1] + (cv - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    }
}

/* Sutherland–Hodgman against one half-plane; a convex polygon of nv <
** MAXVERT corners gains at most one. */
static int clip_half(const Pt *in, int nv, double cv, int side, Pt *out)
{
    int no = 0;
    const double *s = in[nv - 1];
    for (int j = 0; j < nv && no < MAXVERT - 1; j++) {
        const double *p = in[j];
        if (inside(p, cv, side)) {
            if (!inside(s, cv, side))
                crossing(s, p, cv, side, out[no++]);
            out[no][0] = p[0];
            out[no++][1] = p[1];
        } else if (inside(s, cv, side)) {
            crossing(s, p, cv, side, out[no++]);
        }
        s = p;
    }
    return no;
}

/* Clip to the box [xl,xr] x [yb,ya], rpict's order of sides; in and out
** may be the same array. */
static int clip_box(const Pt *in, int nv, double xl, double xr, double yb, double ya, Pt *out)
{
    Pt t[MAXVERT], u[MAXVERT];
    nv = clip_half(in, nv, yb, CLIP_BELOW, t);
    nv = clip_half(t, nv, ya, CLIP_ABOVE, u);
    nv = clip_half(u, nv, xl, CLIP_LEFT, t);
    return clip_half(t, nv, xr, CLIP_RIGHT, out);
}

static double area(const Pt *v, int nv)
{
    double a = 0, e0[2] = { v[1][0] - v[0][0], v[1][1] - v[0][1] };
    for (int i = 2; i < nv; i++) {
        double e1[2] = { v[i][0] - v[0][0], v[i][1] - v[0][1] };
        a += e0[0] * e1[1] - e0[1] * e1[0];
        e0[0] = e1[0];
        e0[1] = e1[1];
    }
    return a * (a >= 0 ? 0.5 : -0.5);
}

/* Drop corners while the polygon without one is no smaller (rpict's
** hull of six silhouette points, which need not come in convex order). */
static int hull(const Pt *in, int nv, Pt *out)
{
    Pt t[MAXVERT];
    memcpy(out, in, sizeof(Pt) * (size_t)nv);
    double a = area(out, nv);
    for (int i = 0; i < nv; i++) {
        int nt = nv - 1;
        memcpy(t, out, sizeof(Pt) * (size_t)i);
        memcpy(t + i, out + i + 1, sizeof(Pt) * (size_t)(nt - i));
        double at = area(t, nt);
        if (at >= a) {
            a = at;
            nv = nt;
            memcpy(out, t, sizeof(Pt) * (size_t)nv);
            i--;
        }
    }
    return nv;
}

/* The square of the polygon's least width (each side's farthest corner,
** minimised over sides), y scaled by ar2 = vn2/hn2: picture widths. */
static double min_width2(const Pt *v, int nv, double ar2)
{
    double wmin = RC_FHUGE;
    const double *p0 = v[nv - 1];
    for (int i = 0; i < nv; i++) {
        const double *p1 = v[i];
        double d2 = (p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) * ar2;
        double wmax = 0;
        for (int j = 1; j < nv - 1; j++) {
            const double *p2 = v[(i + j) % nv];
            double w = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
            w = w * w * ar2 / d2;
            if (w > wmax)
                wmax = w;
        }
        if (wmax < wmin)
            wmin = wmax;
        p0 = p1;
    }
    return wmin;
}

/* ---- outlines ---------------------------------------------------------- */

/* Radiance's viewloc, only its "good" answer: p in front of the eye,
** before -va, inside the picture.  1 with ip set, else 0. */
static int locate(const TrcView *v, const double p[3], double ip[2])
{
    double d[3], s, z;
    for (int i = 0; i < 3; i++)
        d[i] = p[i] - v->vp[i];
    s = rc_dot(d, v->vdir);
    if (v->type == TRC_VT_PAR) {
        z = s - v->vfore;
        if (v->vaft > RC_FTINY && z >= v->vaft - v->vfore)
            return 0;
        s = 1.0;
    } else {
        if (v->vaft > RC_FTINY && s >= v->vaft)
            return 0;
        if (s <= RC_FTINY)
            return 0;               /* behind, or at the infinite edge */
        z = sqrt(rc_dot(d, d)) * (1.0 - v->vfore / s);
    }
    ip[0] = rc_dot(d, v->hvec) / (s * v->hn2) + 0.5 - v->hoff;
    ip[1] = rc_dot(d, v->vvec) / (s * v->vn2) + 0.5 - v->voff;
    return z > 0 && ip[0] > 0 && ip[0] < 1 && ip[1] > 0 && ip[1] < 1;
}

/* Flat and distant sources: the four corners of their square. */
static int flat_outline(const TrcView *v, const TrcRSource *s, Pt *out)
{
    double a[3];
    if (s->shape == TRC_RS_DISTANT && (v->type == TRC_VT_PAR || s->srad >= 0.05))
        return 0;
    if (s->shape == TRC_RS_FLAT) {
        for (int i = 0; i < 3; i++)
            a[i] = s->loc[i] - v->vp[i];
        if (rc_dot(a, s->ss[2]) >= 0)
            return 0;               /* faces away */
    }
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 3; i++) {
            a[i] = s->loc[i] + ((j == 1 || j == 2) ? s->ss[0][i] : -s->ss[0][i])
                             + ((j == 2 || j == 3) ? s->ss[1][i] : -s->ss[1][i]);
            if (s->shape == TRC_RS_DISTANT)
                a[i] = a[i] * (1.0 + v->vfore) + v->vp[i];
        }
        if (!locate(v, a, out[j]))
            return 0;
    }
    return 4;
}

/* Spheres and cylinders: the six corners of their box that outline it
** from the eye, in rpict's order (from the corner pointing away). */
static int box_outline(const TrcView *v, const TrcRSource *s, Pt *out)
{
    static const short order[8][6] = { {1,3,2,6,4,5}, {0,4,5,7,3,2}, {0,1,3,7,6,4},
                                        {0,1,5,7,6,2}, {0,2,6,7,5,1}, {0,4,6,7,3,1},
                                        {0,2,3,7,5,4}, {1,5,4,6,2,3} };
    double a[3];
    Pt pt[6];
    for (int i = 0; i < 3; i++)
        a[i] = s->loc[i] - v->vp[i];
    int far = (rc_dot(a, s->ss[0]) > 0) | (rc_dot(a, s->ss[1]) > 0) << 1 |
              (rc_dot(a, s->ss[2]) > 0) << 2;
    for (int j = 0; j < 6; j++) {
        int c = order[far][j];
        for (int i = 0; i < 3; i++)
            a[i] = s->loc[i] + ((c & 1) ? s->ss[0][i] : -s->ss[0][i])
                             + ((c & 2) ? s->ss[1][i] : -s->ss[1][i])
                             + ((c & 4) ? s->ss[2][i] : -s->ss[2][i]);
        if (!locate(v, a, pt[j]))
            return 0;
    }
    return hull(pt, 6, out);
}

/* Illum sources are never drawn: their own material says illum (for a
** virtual source the relay's material, which is not). */
static int is_illum(const TrcRSource *s)
{
    return !(s->flags & TRC_RSF_VIRTUAL) && s->mtype == RAD_ILLUM;
}

RpDraw *rp_draw_new(TrcRP *rp, int xres, int yres)
{
    const TrcView *v = &rp->o.view;
    int n = trc_rsrc_count(rp->src);
    RpDraw *d;
    if (!rp->o.dv || rp->o.pd > RC_FTINY || n == 0 || !(d = rc_alloc(sizeof *d)))
        return NULL;
    memset(d, 0, sizeof *d);
    d->rp = rp;
    d->xres = xres;
    d->yres = yres;
    d->s = rc_alloc(sizeof *d->s * (size_t)(n < MAXDRAW ? n : MAXDRAW));
    if (!d->s) {
        rc_free(d);
        return NULL;
    }
    /* rpict pushes each listed source on the front of its list while it
    ** goes through them from the last: the list is in source order */
    for (int i = 0; i < n && d->n < MAXDRAW; i++) {
        const TrcRSource *s = trc_rsrc_get(rp->src, i);
        DrawSrc *ds = &d->s[d->n];
        int nv = 0;
        if (is_illum(s))
            continue;
        if (s->shape == TRC_RS_FLAT || s->shape == TRC_RS_DISTANT)
            nv = flat_outline(v, s, ds->v);
        else
            nv = box_outline(v, s, ds->v);
        if (nv)
            nv = clip_box(ds->v, nv, 0, 1, 0, 1, ds->v);
        if (nv < 3 || min_width2(ds->v, nv, v->vn2 / v->hn2) >
                      (double)rp->o.ps * rp->o.ps / xres / xres)
            continue;
        ds->sn = i;
        ds->nv = nv;
        d->n++;
    }
    if (d->n == 0) {
        rp_draw_free(d);
        return NULL;
    }
    return d;
}

void rp_draw_free(RpDraw *d)
{
    if (d) {
        rc_free(d->s);
        rc_free(d);
    }
}

static int big_diff(const double a[3], const float b[3], double md)
{
    for (int i = 0; i < 3; i++)
        if (a[i] - b[i] > md * b[i] || b[i] - a[i] > md * a[i])
            return 1;
    return 0;
}

/* One pixel's shadow ray through the centre of its part of the outline;
** what arrives is blended into pix by the part's area. */
static void draw_pixel(RpDraw *d, int sn, const Pt *part, int np, float pix[3])
{
    TrcRP *rp = d->rp;
    const TrcRSource *s = trc_rsrc_get(rp->src, sn);
    double cx = 0, cy = 0, org[3], dir[3];
    RpRay r;
    for (int i = 0; i < np; i++) {
        cx += part[i][0];
        cy += part[i][1];
    }
    if (!trc_view_ray(&rp->o.view, cx / np, cy / np, org, dir))
        return;
    if ((s->flags & TRC_RSF_SPOT) && rs_spotout(&rp->src->spot[sn], org, dir))
        return;
    rp_origin(rp, &r, RP_SHADOW, NULL, NULL);
    r.rsrc = sn;
    memcpy(r.w.org, org, sizeof org);
    memcpy(r.w.dir, dir, sizeof dir);
    rp_trace(rp, &r);
    if (rp_smax(r.col) <= RC_FTINY)
        return;                             /* missed or blocked */
    double w = area(part, np) * d->xres * d->yres;
    if (!big_diff(r.col, pix, 0.07)) {
        for (int i = 0; i < 3; i++)         /* rpict scales the pixel by the */
            pix[i] = (float)(pix[i] * w);   /* area here, blending nothing in */
        return;
    }
    for (int i = 0; i < 3; i++)
        pix[i] = (float)(pix[i] * (1.0 - w) + r.col[i] * w);
}

void rp_draw_bar(RpDraw *d, float *img, int ylo, int yhi)
{
    const double X = d->xres, Y = d->yres;
    for (int k = 0; k < d->n; k++) {
        const DrawSrc *ds = &d->s[k];
        Pt sp[MAXVERT], pp[MAXVERT];
        int nv = clip_box(ds->v, ds->nv, 0, 1, ylo / Y, (yhi + 1) / Y, sp);
        int xmin = d->xres, xmax = 0, ymin = yhi + 1, ymax = ylo;
        if (!nv)
            continue;
        for (int i = 0; i < nv; i++) {      /* the pixels it may cover */
            if (xmin / X > sp[i][0])
                xmin = (int)(sp[i][0] * X + RC_FTINY);
            if (xmax / X < sp[i][0])
                xmax = (int)(sp[i][0] * X - RC_FTINY);
            if (ymin / Y > sp[i][1])
                ymin = (int)(sp[i][1] * Y + RC_FTINY);
            if (ymax / Y < sp[i][1])
                ymax = (int)(sp[i][1] * Y - RC_FTINY);
        }
        for (int y = ymin; y <= ymax; y++)
            for (int x = xmin; x <= xmax; x++) {
                int np = clip_box(sp, nv, x / X, (x + 1) / X, y / Y, (y + 1) / Y, pp);
                if (np)
                    draw_pixel(d, ds->sn, pp, np,
                               img + 3 * ((size_t)(d->yres - 1 - y) * d->xres + x));
            }
    }
}
