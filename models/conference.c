/*
** conference.c — the conference room: a hall with a stage at the north
** end (steps, lectern, projection screen of `trans`), a long panel table
** on the stage with chairs, microphones and name cards, rows of theatre
** seats facing the stage, a grid of square ceiling lamps.
**
** The seat count is solved for: the layout is generated once without
** counting output, the seats are set so the surfaces come just under
** the target (30 a seat), and water glasses on the table (1 each) make
** up the last few.  At -s 1 that gives the paper's 23,177 surfaces.
** Random (per seed): panel chairs, microphones, glasses.
**
** Axes: x east, y north (towards the stage), z up; metres.
*/
#include "models/mdlint.h"

#include <math.h>
#include <string.h>

#define H     6.0           /* ceiling */
#define STAGE 6.0           /* stage depth */
#define SZ    0.8           /* stage height */
#define SEAT_PITCH 0.55
#define ROW_PITCH  0.95

typedef struct Hall {
    long   spr, nseats, rows, npanel, nglass;
    double w, l;
} Hall;

static void materials(MdlOut *o)
{
    mdl_comment(o, "materials");
    mdl_plastic(o, "wall", 0.65, 0.6, 0.55, 0, 0);
    mdl_plastic(o, "ceiling", 0.8, 0.8, 0.78, 0, 0);
    mdl_plastic(o, "carpet", 0.3, 0.1, 0.08, 0, 0);
    mdl_plastic(o, "stage", 0.3, 0.18, 0.1, 0.04, 0.05);
    mdl_plastic(o, "wood", 0.5, 0.33, 0.18, 0.03, 0.08);
    mdl_plastic(o, "velvet", 0.45, 0.05, 0.06, 0, 0);
    mdl_metal(o, "steel", 0.6, 0.6, 0.62, 0.8, 0.05);
    mdl_plastic(o, "black", 0.03, 0.03, 0.03, 0.03, 0.05);
    mdl_plastic(o, "card", 0.85, 0.85, 0.82, 0, 0);
    mdl_trans(o, "screen", 0.8, 0.8, 0.8, 0, 0, 0.3, 0);
    mdl_glass(o, "glass", 0.9, 0.9, 0.9);
    mdl_plastic(o, "lampframe", 0.85, 0.85, 0.85, 0.02, 0.05);
    mdl_light(o, "lamp", 40, 40, 36);
}

static void rect(MdlOut *o, const char *mat, const char *id, double x0, double y0, double z0,
                 double x1, double y1, double z1, double ox, double oy, double oz)
{
    double v[4][3], out[3] = { ox, oy, oz };
    int i;
    for (i = 0; i < 4; i++) {
        int a = (i == 1 || i == 2), b = (i >= 2);
        v[i][0] = x0 == x1 ? x0 : (a ? x1 : x0);
        v[i][1] = y0 == y1 ? y0 : (x0 == x1 ? (a ? y1 : y0) : (b ? y1 : y0));
        v[i][2] = z0 == z1 ? z0 : (b ? z1 : z0);
    }
    mdl_polygon_out(o, mat, id, 4, (const double (*)[3])v, out);
}

static void hall(MdlOut *o, const Hall *h)
{
    mdl_comment(o, "hall %.1f x %.1f x %.1f m", h->w, h->l, H);
    rect(o, "carpet", "floor", 0, 0, 0, h->w, h->l, 0, 0, 0, 1);
    rect(o, "ceiling", "ceiling", 0, 0, H, h->w, h->l, H, 0, 0, -1);
    rect(o, "wall", "wall", 0, 0, 0, 0, h->l, H, 1, 0, 0);
    rect(o, "wall", "wall", h->w, 0, 0, h->w, h->l, H, -1, 0, 0);
    rect(o, "wall", "wall", 0, 0, 0, h->w, 0, H, 0, 1, 0);
    rect(o, "wall", "wall", 0, h->l, 0, h->w, h->l, H, 0, -1, 0);
    rect(o, "wood", "door", 1.0, 0.002, 0, 2.6, 0.002, 2.2, 0, 1, 0);
    rect(o, "wood", "door", h->w - 2.6, 0.002, 0, h->w - 1.0, 0.002, 2.2, 0, 1, 0);
}

static void stage(MdlOut *o, const Hall *h)
{
    double y0 = h->l - STAGE, lo[3], hi[3];
    int k;
    mdl_comment(o, "the stage");
    lo[0] = 0.01; lo[1] = y0; lo[2] = 0; hi[0] = h->w - 0.01; hi[1] = h->l - 0.01; hi[2] = SZ;
    mdl_box(o, "stage", "stage", lo, hi);
    for (k = 1; k <= 3; k++) {
        lo[0] = h->w / 2 - 1; hi[0] = h->w / 2 + 1;
        lo[1] = y0 - 0.3 * (4 - k); hi[1] = y0;
        lo[2] = 0; hi[2] = 0.2 * k;
        mdl_box(o, "stage", "step", lo, hi);
    }
    lo[0] = h->w - 3.5; hi[0] = h->w - 2.9; lo[1] = y0 + 1.5; hi[1] = y0 + 2.0;
    lo[2] = SZ; hi[2] = SZ + 1.1;
    mdl_box(o, "wood", "lectern", lo, hi);
    lo[0] -= 0.05; hi[0] += 0.05; lo[1] -= 0.08; lo[2] = hi[2]; hi[2] += 0.04;
    mdl_box(o, "wood", "lectern", lo, hi);
    rect(o, "screen", "screen", h->w / 2 - 3, h->l - 0.02, 2.4, h->w / 2 + 3, h->l - 0.02, 5.4,
         0, -1, 0);
}

/* A four-legged chair, seat centred on the frame origin, facing +y. */
static void chair(MdlOut *o, const MdlFrame *f)
{
    int k;
    mdl_fbox(o, f, "velvet", "chair", -0.22, -0.21, 0.43, 0.22, 0.21, 0.48);
    mdl_fbox(o, f, "velvet", "chair", -0.21, -0.25, 0.55, 0.21, -0.21, 0.9);
    for (k = 0; k < 4; k++)
        mdl_fcyl(o, f, "steel", "chair", (k & 1) ? 0.19 : -0.19, (k & 2) ? 0.18 : -0.18, 0,
                 (k & 1) ? 0.19 : -0.19, (k & 2) ? 0.18 : -0.18, 0.43, 0.012);
    for (k = -1; k <= 1; k += 2)
        mdl_fcyl(o, f, "steel", "chair", k * 0.19, -0.23, 0.48, k * 0.19, -0.23, 0.9, 0.012);
}

static void panel(MdlOut *o, const Hall *h)
{
    double tl = h->npanel * 0.75, x0 = h->w / 2 - tl / 2, yf = h->l - 3.9, lo[3], hi[3];
    long i, nleg = (long)(tl / 1.5) + 1;
    mdl_comment(o, "the panel table with %ld places", h->npanel);
    lo[0] = x0; hi[0] = x0 + tl; lo[1] = yf; hi[1] = yf + 0.8; lo[2] = SZ + 0.72; hi[2] = SZ + 0.75;
    mdl_box(o, "wood", "table", lo, hi);
    lo[1] = yf + 0.02; hi[1] = yf + 0.05; lo[2] = SZ + 0.1; hi[2] = SZ + 0.72;
    mdl_box(o, "wood", "table", lo, hi);
    for (i = 0; i < nleg; i++) {
        double x = x0 + 0.05 + i * (tl - 0.1) / (nleg - 1 > 0 ? nleg - 1 : 1);
        double a[3] = { x, yf + 0.7, SZ }, b[3] = { x, yf + 0.7, SZ + 0.72 };
        mdl_cylinder(o, "steel", "table", a, b, 0.025);
    }
    for (i = 0; i < h->npanel; i++) {
        double x = x0 + 0.375 + i * 0.75;
        MdlFrame f;
        double mx = x + mdl_range(o, -0.1, 0.1), top = SZ + 0.75;
        double m0[3] = { mx, yf + 0.3, top }, m1[3] = { mx, yf + 0.25, top + 0.3 };
        double cv[2][4][3] = {
            { { x - 0.1, yf + 0.1, top }, { x + 0.1, yf + 0.1, top },
              { x + 0.1, yf + 0.13, top + 0.06 }, { x - 0.1, yf + 0.13, top + 0.06 } },
            { { x - 0.1, yf + 0.16, top }, { x + 0.1, yf + 0.16, top },
              { x + 0.1, yf + 0.13, top + 0.06 }, { x - 0.1, yf + 0.13, top + 0.06 } } };
        double fr[3] = { 0, -1, 0.5 }, bk[3] = { 0, 1, 0.5 };
        mdl_frame(&f, x + mdl_range(o, -0.08, 0.08), yf + 1.25 + mdl_range(o, -0.05, 0.15), SZ,
                  180 + mdl_range(o, -20, 20));
        chair(o, &f);
        mdl_cylinder(o, "black", "mic", m0, m1, 0.006);
        mdl_sphere(o, "black", "mic", m1, 0.02);
        mdl_polygon_out(o, "card", "card", 4, (const double (*)[3])cv[0], fr);
        mdl_polygon_out(o, "card", "card", 4, (const double (*)[3])cv[1], bk);
    }
}

static void seat(MdlOut *o, double x, double y)
{
    MdlFrame f;
    int k;
    mdl_frame(&f, x, y, 0, 0);
    mdl_fbox(o, &f, "velvet", "seat", -0.235, -0.2, 0.42, 0.235, 0.22, 0.48);
    mdl_fbox(o, &f, "velvet", "seat", -0.235, -0.3, 0.45, 0.235, -0.22, 0.98);
    mdl_fbox(o, &f, "steel", "seat", -0.04, -0.22, 0, 0.04, 0.02, 0.42);
    for (k = -1; k <= 1; k += 2)
        mdl_fbox(o, &f, "wood", "seat", k * 0.245, -0.25, 0.62, k * 0.27, 0.15, 0.66);
}

static void seating(MdlOut *o, const Hall *h)
{
    long i, half = h->spr / 2;
    double block = half * SEAT_PITCH, aisle = 1.4;
    double xl = h->w / 2 - aisle / 2 - block, xr = h->w / 2 + aisle / 2;
    mdl_comment(o, "%ld seats in %ld rows", h->nseats, h->rows);
    for (i = 0; i < h->nseats; i++) {
        long r = i / h->spr, c = i % h->spr;
        long inrow = (r == h->rows - 1) ? h->nseats - r * h->spr : h->spr;
        double y = h->l - STAGE - 4.0 - r * ROW_PITCH, x;
        if (inrow < h->spr)             /* the last, partial row: centred */
            c += (h->spr - inrow) / 2;
        x = c < half ? xl + (c + 0.5) * SEAT_PITCH : xr + (c - half + 0.5) * SEAT_PITCH;
        seat(o, x, y);
    }
}

static void lights(MdlOut *o, const Hall *h)
{
    long lx = mdl_count(h->w / 3.2, 2), ly = mdl_count(h->l / 3.2, 2), i, k;
    mdl_comment(o, "ceiling light grid %ld x %ld", lx, ly);
    for (i = 0; i < lx; i++)
        for (k = 0; k < ly; k++) {
            double cx = (i + 0.5) * h->w / lx, cy = (k + 0.5) * h->l / ly;
            double lo[3] = { cx - 0.33, cy - 0.33, H - 0.12 }, hi[3] = { cx + 0.33, cy + 0.33, H - 0.02 };
            mdl_box(o, "lampframe", "lamp", lo, hi);
            rect(o, "lamp", "lamp", cx - 0.3, cy - 0.3, H - 0.121, cx + 0.3, cy + 0.3, H - 0.121,
                 0, 0, -1);
        }
}

static void glasses(MdlOut *o, const Hall *h)
{
    double tl = h->npanel * 0.75, x0 = h->w / 2 - tl / 2, yf = h->l - 3.9;
    long i;
    for (i = 0; i < h->nglass; i++) {
        double x = x0 + 0.1 + (i + mdl_rand(o)) * (tl - 0.2) / h->nglass;
        double a[3] = { x, yf + 0.45, SZ + 0.75 }, b[3] = { x, yf + 0.45, SZ + 0.87 };
        mdl_cylinder(o, "glass", "glass", a, b, 0.035);
    }
}

static void layout(Hall *h, long nseats)
{
    h->nseats = nseats;
    h->rows = (nseats + h->spr - 1) / h->spr;
    h->w = h->spr * SEAT_PITCH + 4.4;
    if (h->w < h->npanel * 0.75 + 3)
        h->w = h->npanel * 0.75 + 3;
    h->l = 3.0 + h->rows * ROW_PITCH + 4.0 + STAGE;
}

static void emit(MdlOut *o, const Hall *h)
{
    hall(o, h);
    lights(o, h);
    stage(o, h);
    panel(o, h);
    seating(o, h);
    glasses(o, h);
}

/* Surfaces the layout gives, from a throw-away run with the same state. */
static long trial(const MdlOut *o, const Hall *h)
{
    MdlOut t = *o;
    memset(&t.b, 0, sizeof t.b);
    t.dry = 1;
    emit(&t, h);
    rc_buf_free(&t.b);
    return t.nsurf - o->nsurf;
}

int mdl_gen_conference(MdlOut *o)
{
    Hall h;
    long target = lround(23177 * o->scale), n, got, iter;
    memset(&h, 0, sizeof h);
    h.spr = 2 * mdl_count(16 * sqrt(o->scale), 2);
    h.npanel = mdl_count(20 * sqrt(o->scale), 2);
    materials(o);
    n = mdl_count(target / 30.0 * 0.95, 1);
    for (iter = 0; iter < 8; iter++) {      /* the lamp grid follows the hall's length */
        long d;
        layout(&h, n);
        got = trial(o, &h);
        d = (target - got) / 30;
        if (d == 0 || n + d < 1)
            break;
        n += d;
    }
    layout(&h, n);
    got = trial(o, &h);
    while (got > target && n > 1) {
        n -= (got - target + 29) / 30;
        if (n < 1)
            n = 1;
        layout(&h, n);
        got = trial(o, &h);
    }
    h.nglass = target - got;
    if (h.nglass > 60)
        h.nglass = 60;
    emit(o, &h);
    {
        double vp[3] = { 1.5, 1.2, 2.8 }, at[3] = { h.w / 2, h.l - 3.5, 1.4 };
        mdl_set_view(o, vp, at, 70, 50);
    }
    return 0;
}
