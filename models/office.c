/*
** office.c — the computer room: rows of workstations (desk, CRT monitor,
** keyboard with keys, mouse, tower, office chair, papers), bookcases
** filled with books along the back wall, a grid of ceiling lamps
** (`light` polygons facing down), windows of `glass` in the east wall.
**
** At -s 1: 48 workstations (about 190 surfaces each), 24 lamps, 5
** windows; the books make up the rest, so the surface count is the
** paper's 10,929 (give or take the last partial book).  -s multiplies
** workstations, lamps, bookcases and the target together.
** Random (per seed): monitor and chair placement, papers, books.
**
** Axes: x east, y north, z up; metres; the room's corner is the origin.
*/
#include "models/mdlint.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define H      3.0          /* ceiling */
#define PX     1.8          /* workstation pitch, x */
#define PY     2.4          /* workstation pitch, y */
#define X0     2.6          /* first workstation centre */
#define Y0     2.4
#define CASE_W 0.9          /* bookcase width, pitch 0.95 */
#define CASE_D 0.32
#define CASE_H 2.0
#define LEVELS 5

typedef struct Room { double w, d; long nx, ny, nstations; } Room;

static void materials(MdlOut *o)
{
    mdl_comment(o, "materials");
    mdl_plastic(o, "wall", 0.7, 0.68, 0.62, 0, 0);
    mdl_plastic(o, "ceiling", 0.8, 0.8, 0.8, 0, 0);
    mdl_plastic(o, "carpet", 0.2, 0.22, 0.25, 0, 0);
    mdl_plastic(o, "wood", 0.5, 0.35, 0.2, 0.03, 0.08);
    mdl_metal(o, "steel", 0.6, 0.6, 0.62, 0.8, 0.05);
    mdl_plastic(o, "beige", 0.65, 0.62, 0.52, 0.02, 0.05);
    mdl_plastic(o, "screen", 0.03, 0.05, 0.04, 0.06, 0);
    mdl_plastic(o, "keycap", 0.75, 0.73, 0.66, 0.02, 0.08);
    mdl_plastic(o, "black", 0.03, 0.03, 0.03, 0.03, 0.05);
    mdl_plastic(o, "fabric", 0.15, 0.2, 0.45, 0, 0);
    mdl_trans(o, "paper", 0.85, 0.85, 0.82, 0, 0, 0.15, 0);
    mdl_glass(o, "window", 0.88, 0.88, 0.88);
    mdl_plastic(o, "frame", 0.9, 0.9, 0.88, 0.02, 0.05);
    mdl_light(o, "fluorescent", 25, 25, 23);
    mdl_plastic(o, "book0", 0.6, 0.1, 0.1, 0.02, 0.1);
    mdl_plastic(o, "book1", 0.1, 0.3, 0.6, 0.02, 0.1);
    mdl_plastic(o, "book2", 0.1, 0.45, 0.15, 0.02, 0.1);
    mdl_plastic(o, "book3", 0.7, 0.6, 0.2, 0.02, 0.1);
    mdl_plastic(o, "book4", 0.25, 0.2, 0.18, 0.02, 0.1);
}

static void quad(MdlOut *o, const char *mat, const char *id,
                 double x0, double y0, double z0, double x1, double y1, double z1,
                 double ox, double oy, double oz)
{
    /* an axis-aligned rectangle: one of the three spans is zero */
    double v[4][3], out[3] = { ox, oy, oz };
    if (x0 == x1) {
        double w[4][3] = { { x0, y0, z0 }, { x0, y1, z0 }, { x0, y1, z1 }, { x0, y0, z1 } };
        memcpy(v, w, sizeof v);
    } else if (y0 == y1) {
        double w[4][3] = { { x0, y0, z0 }, { x1, y0, z0 }, { x1, y0, z1 }, { x0, y0, z1 } };
        memcpy(v, w, sizeof v);
    } else {
        double w[4][3] = { { x0, y0, z0 }, { x1, y0, z0 }, { x1, y1, z0 }, { x0, y1, z0 } };
        memcpy(v, w, sizeof v);
    }
    mdl_polygon_out(o, mat, id, 4, (const double (*)[3])v, out);
}

static void chair(MdlOut *o, double x, double y, double ang)
{
    MdlFrame f, leg;
    int k;
    mdl_frame(&f, x, y, 0, ang);
    mdl_fbox(o, &f, "fabric", "chair", -0.23, -0.22, 0.42, 0.23, 0.22, 0.48);
    mdl_fbox(o, &f, "fabric", "chair", -0.21, -0.29, 0.55, 0.21, -0.24, 0.95);
    mdl_fbox(o, &f, "steel", "chair", -0.03, -0.31, 0.30, 0.03, -0.27, 0.62);
    mdl_fcyl(o, &f, "steel", "chair", 0, 0, 0.08, 0, 0, 0.42, 0.025);
    for (k = 0; k < 5; k++) {
        mdl_frame(&leg, x, y, 0, ang + 72 * k);
        mdl_fbox(o, &leg, "steel", "chair", 0, -0.02, 0.05, 0.3, 0.02, 0.08);
        mdl_fsphere(o, &leg, "black", "chair", 0.28, 0, 0.03, 0.03);
    }
    for (k = -1; k <= 1; k += 2) {
        mdl_fbox(o, &f, "black", "chair", k * 0.24, -0.15, 0.62, k * 0.27, 0.12, 0.65);
        mdl_fbox(o, &f, "black", "chair", k * 0.24, -0.05, 0.48, k * 0.27, -0.02, 0.62);
    }
}

static void keyboard(MdlOut *o, const MdlFrame *f)
{
    int r, c;
    mdl_fbox(o, f, "beige", "keyboard", -0.23, -0.28, 0.75, 0.23, -0.12, 0.775);
    for (r = 0; r < 5; r++)
        for (c = 0; c < 14; c++) {
            double x = -0.21 + c * 0.03, y = -0.27 + r * 0.03;
            double v[4][3] = { { x, y, 0.782 }, { x + 0.024, y, 0.782 },
                               { x + 0.024, y + 0.024, 0.782 }, { x, y + 0.024, 0.782 } };
            double up[3] = { 0, 0, 1 };
            mdl_fpoly4(o, f, "keycap", "key", (const double (*)[3])v, up);
        }
}

static void workstation(MdlOut *o, double x, double y)
{
    MdlFrame f, m;
    int k, npaper;
    mdl_frame(&f, x, y, 0, 0);
    mdl_fbox(o, &f, "wood", "desk", -0.7, -0.35, 0.72, 0.7, 0.35, 0.75);
    for (k = 0; k < 4; k++)
        mdl_fcyl(o, &f, "steel", "desk", (k & 1) ? 0.65 : -0.65, (k & 2) ? 0.3 : -0.3, 0,
                 (k & 1) ? 0.65 : -0.65, (k & 2) ? 0.3 : -0.3, 0.72, 0.025);
    /* the monitor: a CRT on a foot, screen facing -y */
    mdl_frame(&m, x + mdl_range(o, -0.2, 0.2), y + mdl_range(o, -0.03, 0.03), 0,
              mdl_range(o, -12, 12));
    mdl_fbox(o, &m, "beige", "monitor", -0.12, 0.05, 0.75, 0.12, 0.3, 0.8);
    mdl_fbox(o, &m, "beige", "monitor", -0.2, 0.0, 0.8, 0.2, 0.38, 1.16);
    {
        double v[4][3] = { { -0.17, -0.002, 0.83 }, { 0.17, -0.002, 0.83 },
                           { 0.17, -0.002, 1.13 }, { -0.17, -0.002, 1.13 } };
        double front[3] = { 0, -1, 0 };
        mdl_fpoly4(o, &m, "screen", "monitor", (const double (*)[3])v, front);
    }
    keyboard(o, &f);
    {
        double mx = mdl_range(o, 0.28, 0.4), my = mdl_range(o, -0.3, -0.12);
        mdl_fbox(o, &f, "black", "mouse", mx, my, 0.75, mx + 0.06, my + 0.1, 0.78);
    }
    /* the tower under the desk, drive slot facing -y */
    mdl_fbox(o, &f, "beige", "tower", 0.35, -0.1, 0, 0.55, 0.35, 0.45);
    quad(o, "black", "tower", x + 0.38, y - 0.101, 0.36, x + 0.52, y - 0.101, 0.38, 0, -1, 0);
    npaper = (int)(mdl_rand(o) * 4);
    for (k = 0; k < npaper; k++) {
        MdlFrame p;
        double v[4][3] = { { -0.105, -0.15, 0.7505 + 0.0005 * k }, { 0.105, -0.15, 0.7505 + 0.0005 * k },
                           { 0.105, 0.15, 0.7505 + 0.0005 * k }, { -0.105, 0.15, 0.7505 + 0.0005 * k } };
        double up[3] = { 0, 0, 1 };
        mdl_frame(&p, x + mdl_range(o, -0.55, -0.35), y + mdl_range(o, -0.15, 0.15), 0,
                  mdl_range(o, -30, 30));
        mdl_fpoly4(o, &p, "paper", "paper", (const double (*)[3])v, up);
    }
    chair(o, x + mdl_range(o, -0.15, 0.15), y - 0.75 + mdl_range(o, -0.15, 0.1),
          mdl_range(o, -30, 30));
}

static void lamps(MdlOut *o, const Room *r)
{
    long i, k, nlx = r->nx / 2 > 0 ? r->nx / 2 : 1, nly = r->ny > 0 ? r->ny : 1;
    double sx = (r->w - 1) / nlx, sy = (r->d - 1) / nly;
    mdl_comment(o, "ceiling lamps: %ld x %ld", nlx, nly);
    for (i = 0; i < nlx; i++)
        for (k = 0; k < nly; k++) {
            double cx = 0.5 + (i + 0.5) * sx, cy = 0.5 + (k + 0.5) * sy;
            double lo[3] = { cx - 0.62, cy - 0.16, H - 0.09 }, hi[3] = { cx + 0.62, cy + 0.16, H - 0.01 };
            mdl_box(o, "frame", "lamp", lo, hi);
            quad(o, "fluorescent", "lamp", cx - 0.58, cy - 0.13, H - 0.091,
                 cx + 0.58, cy + 0.13, H - 0.091, 0, 0, -1);
        }
}

/* The east wall x = w, cut round nw windows (sill 0.9, head 2.4). */
static void window_wall(MdlOut *o, const Room *r)
{
    long nw = mdl_count((r->d - 1) / 3.0, 1), i;
    double x = r->w, pitch = r->d / nw, ww = pitch * 0.55;
    mdl_comment(o, "east wall with %ld windows", nw);
    quad(o, "wall", "wall", x, 0, 0, x, r->d, 0.9, -1, 0, 0);
    quad(o, "wall", "wall", x, 0, 2.4, x, r->d, H, -1, 0, 0);
    for (i = 0; i <= nw; i++) {
        double y0 = i == 0 ? 0 : (i - 0.5) * pitch + ww / 2;
        double y1 = i == nw ? r->d : (i + 0.5) * pitch - ww / 2;
        quad(o, "wall", "wall", x, y0, 0.9, x, y1, 2.4, -1, 0, 0);
    }
    for (i = 0; i < nw; i++) {
        double yc = (i + 0.5) * pitch, y0 = yc - ww / 2, y1 = yc + ww / 2;
        double lo[3], hi[3];
        quad(o, "window", "window", x, y0, 0.9, x, y1, 2.4, -1, 0, 0);
        lo[0] = x - 0.08; hi[0] = x;
        lo[1] = y0; hi[1] = y1; lo[2] = 0.85; hi[2] = 0.9;         /* sill */
        mdl_box(o, "frame", "window", lo, hi);
        lo[2] = 2.4; hi[2] = 2.45;                                  /* head */
        mdl_box(o, "frame", "window", lo, hi);
        lo[1] = y0 - 0.05; hi[1] = y0; lo[2] = 0.85; hi[2] = 2.45; /* jambs */
        mdl_box(o, "frame", "window", lo, hi);
        lo[1] = y1; hi[1] = y1 + 0.05;
        mdl_box(o, "frame", "window", lo, hi);
        lo[0] = x - 0.05; lo[1] = yc - 0.025; hi[1] = yc + 0.025;  /* mullion */
        lo[2] = 0.9; hi[2] = 2.4;
        mdl_box(o, "frame", "window", lo, hi);
    }
}

static void room(MdlOut *o, const Room *r)
{
    mdl_comment(o, "room %.1f x %.1f x %.1f m", r->w, r->d, H);
    quad(o, "carpet", "floor", 0, 0, 0, r->w, r->d, 0, 0, 0, 1);
    quad(o, "ceiling", "ceiling", 0, 0, H, r->w, r->d, H, 0, 0, -1);
    quad(o, "wall", "wall", 0, 0, 0, 0, r->d, H, 1, 0, 0);
    quad(o, "wall", "wall", 0, 0, 0, r->w, 0, H, 0, 1, 0);
    quad(o, "wall", "wall", 0, r->d, 0, r->w, r->d, H, 0, -1, 0);
    window_wall(o, r);
}

static void bookcase(MdlOut *o, double x0, double y1, long nbooks)
{
    double y0 = y1 - CASE_D, lo[3], hi[3], lv = (CASE_H - 0.04) / LEVELS;
    long per = nbooks / LEVELS, extra = nbooks % LEVELS;
    int l;
    static const double part[4][6] = {
        { 0, 0, 0, 0.02, CASE_D, CASE_H },                  /* left side */
        { CASE_W - 0.02, 0, 0, CASE_W, CASE_D, CASE_H },    /* right side */
        { 0.02, CASE_D - 0.01, 0, CASE_W - 0.02, CASE_D, CASE_H },  /* back */
        { 0.02, 0, CASE_H - 0.02, CASE_W - 0.02, CASE_D - 0.01, CASE_H },  /* top */
    };
    for (l = 0; l < 4; l++) {
        lo[0] = x0 + part[l][0]; lo[1] = y0 + part[l][1]; lo[2] = part[l][2];
        hi[0] = x0 + part[l][3]; hi[1] = y0 + part[l][4]; hi[2] = part[l][5];
        mdl_box(o, "wood", "bookcase", lo, hi);
    }
    for (l = 0; l < LEVELS; l++) {
        double z = l * lv, room = CASE_W - 0.06, x = x0 + 0.03;
        long n = per + (l < extra), b;
        lo[0] = x0 + 0.02; hi[0] = x0 + CASE_W - 0.02;
        lo[1] = y0; hi[1] = y0 + CASE_D - 0.01;
        lo[2] = z; hi[2] = z + 0.02;
        mdl_box(o, "wood", "bookcase", lo, hi);
        for (b = 0; b < n; b++) {
            double t = mdl_range(o, 0.02, 0.045), hgt = mdl_range(o, 0.17, 0.3);
            char mat[8];
            if (t > room / n - 0.002)
                t = room / n - 0.002;
            if (hgt > lv - 0.05)
                hgt = lv - 0.05;
            snprintf(mat, sizeof mat, "book%d", (int)(mdl_rand(o) * 5));
            lo[0] = x; hi[0] = x + t;
            lo[1] = y1 - 0.01 - mdl_range(o, 0.16, 0.24); hi[1] = y1 - 0.012;
            lo[2] = z + 0.02; hi[2] = z + 0.02 + hgt;
            mdl_box(o, mat, "book", lo, hi);
            x += room / n;
        }
    }
}

/* Bookcases along the north wall; the books bring the surface count
** to the target (6 surfaces a book, 54 a bookcase, 1 a pinned note). */
static void shelves(MdlOut *o, const Room *r, long target)
{
    long left = target - o->nsurf, maxcases = (long)((r->w - 1.5) / (CASE_W + 0.05));
    long ncase = mdl_count(4 * o->scale, 1), books, cap, i, done = 0;
    if (ncase > maxcases)
        ncase = maxcases > 0 ? maxcases : 1;
    cap = LEVELS * 30;
    while ((left - 54 * ncase) / 6 > cap * ncase && ncase < maxcases)
        ncase++;
    books = (left - 54 * ncase) / 6;
    if (books < 0)
        books = 0;
    if (books > cap * ncase)
        books = cap * ncase;
    mdl_comment(o, "%ld bookcases with %ld books", ncase, books);
    for (i = 0; i < ncase; i++) {
        long n = books / ncase + (i < books % ncase);
        bookcase(o, 1.5 + i * (CASE_W + 0.05), r->d, n);
        done += n;
    }
    mdl_comment(o, "notes pinned to the west wall");
    for (i = 0; o->nsurf < target && i < 5; i++) {
        double y = 1.2 + 0.4 * i;
        quad(o, "paper", "note", 0.002, y, 1.4, 0.002, y + 0.21, 1.7, 1, 0, 0);
    }
}

int mdl_gen_office(MdlOut *o)
{
    Room r;
    long target = lround(10929 * o->scale), i;
    r.nstations = mdl_count(48 * o->scale, 1);
    r.nx = mdl_count(sqrt(r.nstations * 4.0 / 3.0), 1);
    r.ny = (r.nstations + r.nx - 1) / r.nx;
    r.w = X0 + r.nx * PX + 1.4;
    r.d = Y0 + r.ny * PY + 0.8;
    if (r.w < 6)
        r.w = 6;
    materials(o);
    room(o, &r);
    lamps(o, &r);
    mdl_comment(o, "%ld workstations", r.nstations);
    for (i = 0; i < r.nstations; i++)
        workstation(o, X0 + (i % r.nx) * PX, Y0 + (i / r.nx) * PY);
    shelves(o, &r, target);
    {
        double vp[3] = { 1, 1, 1.6 }, at[3] = { 2, 1.75, 1.5 };
        mdl_set_view(o, vp, at, 70, 55);
    }
    return 0;
}
