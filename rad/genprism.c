/*
** genprism.c — Radiance's genprism: a 2-D outline in the xy plane swept
** along a vector into a prism (sides, and end caps unless -e).  With -r
** the vertical edges and the cap rims are rounded: sides are pulled in
** and joined by cylinders, and convex corners get spheres.
**
** The output is Radiance's to the byte: the same "%18.12g" numbers from
** the same arithmetic in the same order, with fma() wherever the stock
** build (gcc -O3 -mfma) fuses a multiply and an add, the same object names
** (name.N sides, name.b / name.t caps, name.eN / .beN / .teN edges,
** name.bcN / .tcN corners).  Where Radiance would read past its
** arguments or take a word that is no number as 0, we stop with an error.
*/
#include "rad/genmisc.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PRISM_MAXVERT 1024      /* Radiance's limit on vertices */
#define PRISM_TINY    1e-6

typedef struct Prism {
    const char *prog, *mat, *name;
    int    nv;
    double v[PRISM_MAXVERT][2];
    double u[PRISM_MAXVERT][2];     /* unit vector from vertex i back to i-1 */
    double a[PRISM_MAXVERT];        /* corner trim at vertex i, signed by turn */
    double lv[3];                   /* extrusion vector */
    int    lvdir;                   /* sign of lv[2] */
    double llen;
    double crad;                    /* rounding radius, times lvdir once set */
    int    ends, complete;
} Prism;

static void pt(RcBuf *out, double x, double y, double z)
{
    rc_buf_printf(out, "\t%18.12g\t%18.12g\t%18.12g\n", x, y, z);
}

static void head(RcBuf *out, const Prism *p, const char *type, const char *tag,
                 int n, int nreal)
{
    if (n > 0)
        rc_buf_printf(out, "\n%s %s %s.%s%d\n0\n0\n", p->mat, type, p->name, tag, n);
    else
        rc_buf_printf(out, "\n%s %s %s.%s\n0\n0\n", p->mat, type, p->name, tag);
    if (nreal > 0)
        rc_buf_printf(out, "%d\n", nreal);
}

/* ---- plain prism ---------------------------------------------------------- */

static void plain_side(RcBuf *out, const Prism *p, int i0, int i1)
{
    const double *l = p->lv;
    head(out, p, "polygon", "", i0 + 1, 12);
    pt(out, p->v[i0][0], p->v[i0][1], 0.0);
    pt(out, p->v[i0][0] + l[0], p->v[i0][1] + l[1], l[2]);
    pt(out, p->v[i1][0] + l[0], p->v[i1][1] + l[1], l[2]);
    pt(out, p->v[i1][0], p->v[i1][1], 0.0);
}

static void plain_ends(RcBuf *out, const Prism *p)
{
    int i;
    head(out, p, "polygon", "b", 0, 3 * p->nv);
    for (i = 0; i < p->nv; i++)
        pt(out, p->v[i][0], p->v[i][1], 0.0);
    head(out, p, "polygon", "t", 0, 3 * p->nv);
    for (i = p->nv; i--; )
        pt(out, p->v[i][0] + p->lv[0], p->v[i][1] + p->lv[1], p->lv[2]);
}

/* ---- rounded prism -------------------------------------------------------- */

/* Edge directions and corner trims; fails on a zero-length side or on two
** sides that fold back onto each other. */
static int rounding_vectors(Prism *p, RcErr *err)
{
    const double *v0 = p->v[p->nv - 1], *u1;
    int i;
    for (i = 0; i < p->nv; i++) {
        const double *v1 = p->v[i];
        double dx = v0[0] - v1[0], dy = v0[1] - v1[1];
        double len = sqrt(fma(dx, dx, dy*dy));
        if (len <= PRISM_TINY)
            return rc_fail(err, NULL, 0, "%s: degenerate side in prism (vertex %d)",
                           p->prog, i + 1);
        p->u[i][0] = dx / len;
        p->u[i][1] = dy / len;
        v0 = v1;
    }
    u1 = p->u[0];
    for (i = p->nv; i--; ) {
        const double *u0 = p->u[i];
        double c = fma(u0[0], u1[0], u0[1]*u1[1]);
        if (1 + c <= PRISM_TINY)
            return rc_fail(err, NULL, 0, "%s: overlapping sides in prism (vertex %d)",
                           p->prog, i + 1);
        if (1 - c <= 0.) {
            p->a[i] = 0.;
        } else {
            p->a[i] = sqrt((1 - c)/(1 + c));
            if (fma(u1[0], u0[1], -(u1[1]*u0[0])) < 0.)
                p->a[i] = -p->a[i];
        }
        u1 = u0;
    }
    return 0;
}

static void round_side(RcBuf *out, const Prism *p, int i0, int i1)
{
    const double *l = p->lv, *u = p->u[i1], *v0 = p->v[i0], *v1 = p->v[i1];
    double r = p->crad, a0 = p->a[i0], a1 = p->a[i1], t[3] = { 0., 0., 0. };
    double s = p->lvdir*fma(l[1], u[0], -(l[0]*u[1]))/p->llen;
    double b0x, b0y, b1x, b1y, ex, ey;
    if (s < -PRISM_TINY || s > PRISM_TINY) {    /* tilted: lean the offset */
        double c = sqrt(fma(-s, s, 1.));
        t[0] = (c - 1.)*u[1];
        t[1] = (1. - c)*u[0];
        t[2] = s;
    }
    b0x = fma(-a0, u[0], t[0]);                 /* offsets of the side's ends */
    b0y = fma(-a0, u[1], t[1]);
    b1x = fma(a1, u[0], t[0]);
    b1y = fma(a1, u[1], t[1]);
    head(out, p, "polygon", "", i0 + 1, 12);
    pt(out, fma(r, b0x, v0[0]), fma(r, b0y, v0[1]), r*(t[2] + 1.));
    pt(out, fma(r, b0x, v0[0] + l[0]), fma(r, b0y, v0[1] + l[1]), fma(r, t[2] - 1., l[2]));
    pt(out, fma(r, b1x, v1[0] + l[0]), fma(r, b1y, v1[1] + l[1]), fma(r, t[2] - 1., l[2]));
    pt(out, fma(r, b1x, v1[0]), fma(r, b1y, v1[1]), r*(t[2] + 1.));
    if (p->lvdir*a1 < 0.)
        return;                                 /* concave corner: no edge */
    ex = fma(a1, u[0], -u[1]);
    ey = fma(a1, u[1], u[0]);
    head(out, p, "cylinder", "e", i0 + 1, 7);
    pt(out, fma(r, ex, v1[0]), fma(r, ey, v1[1]), r);
    pt(out, fma(r, ex, v1[0] + l[0]), fma(r, ey, v1[1] + l[1]), l[2] - r);
    rc_buf_printf(out, "\t%18.12g\n", p->lvdir*r);
}

/* Vertex i of a cap pulled in by the rounding, on the top cap shifted by
** lv first (adding 0 to the bottom's would turn a -0 into 0). */
static void inset(const Prism *p, int i, int top, double c[2])
{
    double x = p->v[i][0], y = p->v[i][1];
    if (top)
        x = x + p->lv[0], y = y + p->lv[1];
    c[0] = fma(p->crad, fma(p->a[i], p->u[i][0], -p->u[i][1]), x);
    c[1] = fma(p->crad, fma(p->a[i], p->u[i][1], p->u[i][0]), y);
}

/* The rim of one cap: a cylinder per side, a sphere per convex corner. */
static void round_rim(RcBuf *out, const Prism *p, int top)
{
    double z = top ? p->lv[2] - p->crad : p->crad, c0[2], c1[2];
    int i;
    inset(p, p->nv - 1, top, c0);
    for (i = 0; i < p->nv; i++) {
        inset(p, i, top, c1);
        if (p->lvdir*p->a[i] > 0.) {
            head(out, p, "sphere", top ? "tc" : "bc", i + 1, 0);
            rc_buf_printf(out, "4 %18.12g %18.12g %18.12g %18.12g\n",
                          c1[0], c1[1], z, p->lvdir*p->crad);
        }
        head(out, p, "cylinder", top ? "te" : "be", i + 1, 7);
        pt(out, c0[0], c0[1], z);
        pt(out, c1[0], c1[1], z);
        rc_buf_printf(out, "\t%18.12g\n", p->lvdir*p->crad);
        c0[0] = c1[0];
        c0[1] = c1[1];
    }
}

static void round_ends(RcBuf *out, const Prism *p)
{
    double c[2];
    int i;
    head(out, p, "polygon", "b", 0, 3 * p->nv);
    for (i = 0; i < p->nv; i++) {
        inset(p, i, 0, c);
        pt(out, c[0], c[1], 0.0);
    }
    head(out, p, "polygon", "t", 0, 3 * p->nv);
    for (i = p->nv; i--; ) {
        inset(p, i, 1, c);
        pt(out, c[0], c[1], p->lv[2]);
    }
    round_rim(out, p, 0);
    round_rim(out, p, 1);
}

static void sides(RcBuf *out, const Prism *p, int round)
{
    int i, n = p->complete ? p->nv - 1 : p->nv;
    for (i = 0; i < n; i++) {
        int j = i + 1 < p->nv ? i + 1 : 0;
        if (round)
            round_side(out, p, i, j);
        else
            plain_side(out, p, i, j);
    }
}

/* ---- input ------------------------------------------------------------------ */

static int usage(RcErr *err, const char *prog)
{
    return rc_fail(err, NULL, 0, "Usage: %s material name { - | vfile | N v1 v2 .. vN } "
                   "[-l lvect][-r radius][-c][-e]", prog);
}

static const char *skip_space(const char *s, const char *end)
{
    while (s < end && isspace((unsigned char)*s))
        s++;
    return s;
}

/* One number as scanf's %lf reads it; NULL if there is none at s. */
static const char *scan_number(const char *s, const char *end, double *v)
{
    char *e;
    s = skip_space(s, end);
    if (s == end)
        return NULL;
    *v = strtod(s, &e);     /* text is NUL-terminated: strtod stops there */
    return e == s ? NULL : e;
}

/* Vertex pairs from a text, as Radiance reads its vertex file: pairs up to
** the first word that is no number (a warning) or the end. */
static int parse_vertices(Prism *p, const char *what, const char *s, size_t len, RcErr *err)
{
    const char *end = s + len, *q;
    double x, y;
    p->nv = 0;
    while ((q = scan_number(s, end, &x)) != NULL && (q = scan_number(q, end, &y)) != NULL) {
        if (p->nv >= PRISM_MAXVERT)
            return rc_fail(err, NULL, 0, "%s: too many vertices (limit is %d)",
                           what, PRISM_MAXVERT - 1);
        p->v[p->nv][0] = x;
        p->v[p->nv][1] = y;
        p->nv++;
        s = q;
        if (p->nv == PRISM_MAXVERT && skip_space(s, end) < end)
            return rc_fail(err, NULL, 0, "%s: too many vertices (limit is %d)",
                           what, PRISM_MAXVERT - 1);
    }
    q = scan_number(s, end, &x);            /* an odd number at the end is dropped */
    if (skip_space(q ? q : s, end) < end)
        rc_warn(NULL, 0, "%s: non-numerical data", what);
    return 0;
}

static int read_vertex_file(Prism *p, const char *dir, const char *name, RcErr *err)
{
    RcBuf text = {0}, path = {0};
    RcErr ferr;
    int rc;
    if (!dir || !*dir || !strcmp(dir, ".") || name[0] == '/')
        rc_buf_puts(&path, name);
    else
        rc_buf_printf(&path, "%s/%s", dir, name);
    if (path.oom) {
        rc_buf_free(&path);
        return rc_fail(err, NULL, 0, "%s: memory limit reached", p->prog);
    }
    memset(&ferr, 0, sizeof ferr);
    if (rc_buf_read_file(&text, path.s, &ferr) < 0) {
        rc_buf_free(&path);
        rc_buf_free(&text);
        return rc_fail(err, NULL, 0, "%s: cannot open", name);
    }
    rc_buf_add(&text, "", 0);               /* NUL-terminated even when empty */
    rc = text.oom ? rc_fail(err, NULL, 0, "%s: memory limit reached", p->prog)
                  : parse_vertices(p, name, text.s, text.len, err);
    rc_buf_free(&path);
    rc_buf_free(&text);
    return rc;
}

/* Vertices from the command line ("N x1 y1 ..."); returns the index of the
** first option word, or -1. */
static int vertex_args(Prism *p, int argc, char **argv, RcErr *err)
{
    int i;
    if (!rc_is_int_word(argv[3]))
        return rc_fail(err, NULL, 0, "%s: vertex count '%.60s' is not an integer",
                       p->prog, argv[3]);
    errno = 0;
    long n = strtol(argv[3], NULL, 10);
    if (n > PRISM_MAXVERT || errno)
        return rc_fail(err, NULL, 0, "%s: too many vertices (%.60s, limit is %d)",
                       p->prog, argv[3], PRISM_MAXVERT);
    if (n < 0 || argc - 4 < 2 * n)
        return usage(err, p->prog);
    p->nv = (int)n;
    for (i = 0; i < 2 * p->nv; i++) {
        char what[32];
        snprintf(what, sizeof what, "vertex %d %c", i / 2 + 1, i % 2 ? 'y' : 'x');
        if (rad_gen_real(p->prog, what, argv[4 + i], &p->v[i / 2][i % 2], err) < 0)
            return -1;
    }
    return 4 + 2 * p->nv;
}

static int set_length(Prism *p, char **argv, int argc, int *an, RcErr *err)
{
    int k;
    for (k = 0; k < 3; k++) {
        const char *w = *an + 1 < argc ? argv[++*an] : NULL;
        if (rad_gen_real(p->prog, "-l", w, &p->lv[k], err) < 0)
            return -1;
    }
    if (p->lv[2] < -PRISM_TINY)
        p->lvdir = -1;
    else if (p->lv[2] > PRISM_TINY)
        p->lvdir = 1;
    else
        return rc_fail(err, NULL, 0, "%s: illegal extrusion vector", p->prog);
    p->llen = sqrt(fma(p->lv[2], p->lv[2], fma(p->lv[0], p->lv[0], p->lv[1]*p->lv[1])));
    return 0;
}

/* Options after the vertices; Radiance looks only at the letter after '-'. */
static int options(Prism *p, int an, int argc, char **argv, RcErr *err)
{
    for (; an < argc; an++) {
        if (argv[an][0] != '-')
            return usage(err, p->prog);
        switch (argv[an][1]) {
        case 'l':
            if (set_length(p, argv, argc, &an, err) < 0)
                return -1;
            break;
        case 'r':
            if (rad_gen_real(p->prog, "-r", an + 1 < argc ? argv[an + 1] : NULL,
                             &p->crad, err) < 0)
                return -1;
            an++;
            break;
        case 'e':
            p->ends = !p->ends;
            break;
        case 'c':
            p->complete = !p->complete;
            break;
        default:
            return usage(err, p->prog);
        }
    }
    return 0;
}

static int read_args(Prism *p, const char *dir, int argc, char **argv,
                     const char *in, size_t inlen, RcErr *err)
{
    int an = 4;
    p->mat = argv[1];
    p->name = argv[2];
    p->lv[2] = 1.0;
    p->lvdir = 1;
    p->llen = 1.0;
    p->ends = 1;
    if (!strcmp(argv[3], "-")) {
        RcBuf t = {0};
        rc_buf_add(&t, in ? in : "", in ? inlen : 0);
        rc_buf_add(&t, "", 0);
        an = t.oom ? rc_fail(err, NULL, 0, "%s: memory limit reached", p->prog)
                   : parse_vertices(p, "<stdin>", t.s, t.len, err);
        rc_buf_free(&t);
        if (an < 0)
            return -1;
        an = 4;
    } else if (isdigit((unsigned char)argv[3][0])) {
        if ((an = vertex_args(p, argc, argv, err)) < 0)
            return -1;
    } else if (read_vertex_file(p, dir, argv[3], err) < 0) {
        return -1;
    }
    if (p->nv < 3)
        return rc_fail(err, NULL, 0, "%s: not enough vertices", p->prog);
    return options(p, an, argc, argv, err);
}

int rad_genprism_main(const char *dir, int argc, char **argv,
                      const char *stdin_text, size_t stdin_len, RcBuf *out, RcErr *err)
{
    const char *prog = argc > 0 ? argv[0] : "genprism";
    Prism *p;
    int round, rc = 0;
    if (argc < 4)
        return usage(err, prog);
    if ((p = rc_calloc(1, sizeof *p)) == NULL)
        return rc_fail(err, NULL, 0, "%s: memory limit reached", prog);
    p->prog = prog;
    if (read_args(p, dir, argc, argv, stdin_text, stdin_len, err) < 0) {
        rc_free(p);
        return -1;
    }
    round = p->crad > PRISM_TINY;
    if (round && p->crad > p->lvdir*p->lv[2]) {
        rc = rc_fail(err, NULL, 0, "%s: rounding greater than height", prog);
    } else if (round) {
        p->crad *= p->lvdir;                    /* the formulas want it signed */
        rc = rounding_vectors(p, err);
    }
    if (rc == 0) {
        rad_gen_header(out, argc, argv);
        if (p->ends)
            (round ? round_ends : plain_ends)(out, p);
        sides(out, p, round);
        if (out->oom)
            rc = rc_fail(err, NULL, 0, "%s: memory limit reached", prog);
    }
    rc_free(p);
    return rc;
}
