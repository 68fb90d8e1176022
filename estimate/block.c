/*
** block.c — eq 5, the blocking factor of one leaf cell.
**
** Each object's bounding box is clipped to the cell and projected on the
** three faces; p = (Ax + Ay + Az) / (3 s²) where A is the area of the
** union of the projections on the face perpendicular to that axis.
**
** The union is computed by a sweep: the rectangles' x edges are events in
** x order, and a segment tree over the distinct y coordinates keeps the
** length of y covered by at least one rectangle.  Between two events the
** covered length is constant, so area = Σ covered × Δx.  O(n log n) and
** exact up to rounding.
**
** The paper's own algorithm (a list of boxes and their signed overlaps,
** inclusion–exclusion) is kept for comparison; its list grows as 2^n when
** boxes overlap each other, hence its guards.
*/
#include <stdlib.h>
#include <string.h>

#include "estimate/estimate.h"

void est_box_empty(EstBox *b)
{
    for (int k = 0; k < 3; k++) {
        b->lo[k] = RC_FHUGE;
        b->hi[k] = -RC_FHUGE;
    }
}

int est_box_is_empty(const EstBox *b)
{
    return !(b->lo[0] <= b->hi[0] && b->lo[1] <= b->hi[1] && b->lo[2] <= b->hi[2]);
}

void est_scratch_free(EstScratch *s)
{
    rc_free(s->mem);
    rc_free(s->rect);
    rc_free(s->box);
    rc_free(s->proj);
    memset(s, 0, sizeof *s);
}

static double rect_area(const EstRect *r)
{
    return (r->x1 - r->x0) * (r->y1 - r->y0);
}

/* ---- the sweep ---------------------------------------------------------- */

typedef struct Event {
    double x;
    int    y0, y1;          /* indices into the sorted distinct ys */
    int    d;               /* +1 left edge, -1 right edge */
} Event;

typedef struct Sweep {
    const double *ys;
    int   *cnt;             /* per segment-tree node: cover count */
    double *len;            /* per node: covered length below it */
} Sweep;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int cmp_event(const void *a, const void *b)
{
    const Event *e = a, *f = b;
    if (e->x != f->x)
        return (e->x > f->x) - (e->x < f->x);
    return f->d - e->d;     /* order at equal x does not change the area */
}

static int y_index(const double *ys, int ny, double y)
{
    int lo = 0, hi = ny - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (ys[mid] < y)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Add d to the cover of elementary intervals [a, b) within node k,
** which spans [l, r). */
static void sweep_update(Sweep *s, int k, int l, int r, int a, int b, int d)
{
    if (b <= l || r <= a)
        return;
    if (a <= l && r <= b)
        s->cnt[k] += d;
    else {
        int m = (l + r) / 2;
        sweep_update(s, 2 * k, l, m, a, b, d);
        sweep_update(s, 2 * k + 1, m, r, a, b, d);
    }
    if (s->cnt[k] > 0)
        s->len[k] = s->ys[r] - s->ys[l];
    else if (r - l == 1)
        s->len[k] = 0.0;
    else
        s->len[k] = s->len[2 * k] + s->len[2 * k + 1];
}

static void *scratch_mem(EstScratch *s, size_t n)
{
    if (n > s->cap) {
        void *p = rc_alloc(n);
        if (p == NULL)
            return NULL;
        rc_free(s->mem);
        s->mem = p;
        s->cap = n;
    }
    return s->mem;
}

static int sweep_area(const EstRect *r, int m, EstScratch *scr, double *area, RcErr *err)
{
    int ne = 2 * m, ny, i, nseg;
    size_t need;
    double *ys, covered_x, a = 0.0;
    Event *ev;
    Sweep s;
    char *p;

    nseg = 4 * ne;
    need = (size_t)ne * sizeof(Event) + (size_t)ne * sizeof(double)
         + (size_t)nseg * (sizeof(int) + sizeof(double));
    if ((p = scratch_mem(scr, need)) == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached (blocking factor)");
    ev = (Event *)p;
    ys = (double *)(p + (size_t)ne * sizeof(Event));
    s.len = ys + ne;
    s.cnt = (int *)(s.len + nseg);
    for (i = 0; i < m; i++) {
        ys[2 * i] = r[i].y0;
        ys[2 * i + 1] = r[i].y1;
    }
    qsort(ys, ne, sizeof *ys, cmp_double);
    for (ny = 1, i = 1; i < ne; i++)
        if (ys[i] != ys[ny - 1])
            ys[ny++] = ys[i];
    for (i = 0; i < m; i++) {
        int y0 = y_index(ys, ny, r[i].y0), y1 = y_index(ys, ny, r[i].y1);
        ev[2 * i] = (Event){ r[i].x0, y0, y1, 1 };
        ev[2 * i + 1] = (Event){ r[i].x1, y0, y1, -1 };
    }
    qsort(ev, ne, sizeof *ev, cmp_event);
    memset(s.cnt, 0, (size_t)nseg * sizeof(int));
    memset(s.len, 0, (size_t)nseg * sizeof(double));
    s.ys = ys;
    covered_x = ev[0].x;
    for (i = 0; i < ne; i++) {
        a += s.len[1] * (ev[i].x - covered_x);
        covered_x = ev[i].x;
        sweep_update(&s, 1, 0, ny - 1, ev[i].y0, ev[i].y1, ev[i].d);
    }
    *area = a;
    return 0;
}

/* For a few rectangles (the usual leaf holds objlim = 6 or fewer) a
** plainer method is quicker than the sweep: for each slab between two
** successive distinct x edges, merge the y intervals of the rectangles
** spanning it.  O(m³) in the worst case but with no sorting library calls
** and no recursion; exact up to rounding like the sweep. */
#define SLAB_MAX 16

static void sort_doubles(double *v, int n)
{
    for (int i = 1; i < n; i++) {
        double x = v[i];
        int j = i;
        for (; j > 0 && v[j - 1] > x; j--)
            v[j] = v[j - 1];
        v[j] = x;
    }
}

static double slab_area(const EstRect *r, int m)
{
    double xs[2 * SLAB_MAX], y0[SLAB_MAX], y1[SLAB_MAX], a = 0.0;
    int nx = 0, i, j;
    for (i = 0; i < m; i++) {
        xs[nx++] = r[i].x0;
        xs[nx++] = r[i].x1;
    }
    sort_doubles(xs, nx);
    for (j = 0; j + 1 < nx; j++) {
        double lo = xs[j], hi = xs[j + 1], len = 0.0, top;
        int ny = 0;
        if (!(hi > lo))
            continue;
        for (i = 0; i < m; i++)         /* intervals sorted by y0 on entry */
            if (r[i].x0 <= lo && r[i].x1 >= hi) {
                int k = ny++;
                for (; k > 0 && y0[k - 1] > r[i].y0; k--) {
                    y0[k] = y0[k - 1];
                    y1[k] = y1[k - 1];
                }
                y0[k] = r[i].y0;
                y1[k] = r[i].y1;
            }
        if (ny == 0)
            continue;
        top = y0[0];
        for (i = 0; i < ny; i++) {
            double b = y0[i] > top ? y0[i] : top;
            if (y1[i] > b) {
                len += y1[i] - b;
                top = y1[i];
            }
        }
        a += (hi - lo) * len;
    }
    return a;
}

static int keep_with_area(const EstRect *r, int n, EstScratch *scr, RcErr *err)
{
    int m = 0;
    if (n > 0 && (size_t)n > scr->caprect
        && rc_grow((void **)&scr->rect, &scr->caprect, (size_t)n, sizeof *scr->rect) < 0)
        return rc_fail(err, NULL, 0, "memory limit reached (blocking factor)");
    /* Rectangles without area cover nothing; they would only be events. */
    for (int i = 0; i < n; i++)
        if (r[i].x1 > r[i].x0 && r[i].y1 > r[i].y0)
            scr->rect[m++] = r[i];
    return m;
}

int est_union_area(const EstRect *r, int n, EstScratch *scr, double *area, RcErr *err)
{
    int m = keep_with_area(r, n, scr, err);
    const EstRect *pos = scr->rect;
    EstRect o;
    if (m < 0)
        return -1;
    switch (m) {
    case 0:
        *area = 0.0;
        return 0;
    case 1:
        *area = rect_area(&pos[0]);
        return 0;
    case 2:
        o.x0 = pos[0].x0 > pos[1].x0 ? pos[0].x0 : pos[1].x0;
        o.y0 = pos[0].y0 > pos[1].y0 ? pos[0].y0 : pos[1].y0;
        o.x1 = pos[0].x1 < pos[1].x1 ? pos[0].x1 : pos[1].x1;
        o.y1 = pos[0].y1 < pos[1].y1 ? pos[0].y1 : pos[1].y1;
        *area = rect_area(&pos[0]) + rect_area(&pos[1]);
        if (o.x1 > o.x0 && o.y1 > o.y0)
            *area -= rect_area(&o);
        return 0;
    }
    if (m <= SLAB_MAX) {
        *area = slab_area(pos, m);
        return 0;
    }
    return sweep_area(pos, m, scr, area, err);
}

int est_union_area_sweep(const EstRect *r, int n, EstScratch *scr, double *area, RcErr *err)
{
    int m = keep_with_area(r, n, scr, err);
    if (m < 0)
        return -1;
    if (m == 0) {
        *area = 0.0;
        return 0;
    }
    return sweep_area(scr->rect, m, scr, area, err);
}

/* ---- the paper's list algorithm ----------------------------------------- */

typedef struct Signed {
    EstRect r;
    int     sign;
} Signed;

static int overlap(const EstRect *a, const EstRect *b, EstRect *o)
{
    o->x0 = a->x0 > b->x0 ? a->x0 : b->x0;
    o->y0 = a->y0 > b->y0 ? a->y0 : b->y0;
    o->x1 = a->x1 < b->x1 ? a->x1 : b->x1;
    o->y1 = a->y1 < b->y1 ? a->y1 : b->y1;
    return o->x1 > o->x0 && o->y1 > o->y0;
}

static int list_add(Signed **l, size_t *n, size_t *cap, long maxlist,
                    const EstRect *r, int sign, RcErr *err)
{
    if ((long)*n >= maxlist)
        return rc_fail(err, NULL, 0, "--blocking=paper: the overlap list passed %ld "
                       "entries (use --blocking=box)", maxlist);
    if (rc_grow((void **)l, cap, *n + 1, sizeof **l) < 0)
        return rc_fail(err, NULL, 0, "memory limit reached (--blocking=paper)");
    (*l)[*n].r = *r;
    (*l)[(*n)++].sign = sign;
    return 0;
}

int est_union_area_paper(const EstRect *r, int n, long maxlist, double *area, RcErr *err)
{
    Signed *l = NULL;
    size_t nl = 0, cap = 0, k, old;
    double total = 0.0;
    int i;

    if (n > EST_PAPER_MAXN)
        return rc_fail(err, NULL, 0, "--blocking=paper: %d objects in one cell, more than "
                       "the %d its overlap list can take (use --blocking=box)",
                       n, EST_PAPER_MAXN);
    for (i = 0; i < n; i++) {
        double a = rect_area(&r[i]);
        if (!(r[i].x1 > r[i].x0 && r[i].y1 > r[i].y0))
            continue;           /* no area: no overlap with anything either */
        total += a;
        old = nl;
        for (k = 0; k < old; k++) {
            EstRect o;
            if (!overlap(&r[i], &l[k].r, &o))
                continue;
            total += -l[k].sign * rect_area(&o);
            if (list_add(&l, &nl, &cap, maxlist, &o, -l[k].sign, err) < 0)
                goto fail;
        }
        if (list_add(&l, &nl, &cap, maxlist, &r[i], 1, err) < 0)
            goto fail;
    }
    rc_free(l);
    *area = total;
    return 0;
fail:
    rc_free(l);
    return -1;
}

/* ---- eq 5 ---------------------------------------------------------------- */

static int clip_boxes(const EstBox *b, int n, const double org[3], double size,
                      EstScratch *s)
{
    int m = 0;
    if (n > 0 && (size_t)n > s->capbox
        && rc_grow((void **)&s->box, &s->capbox, (size_t)n, sizeof *s->box) < 0)
        return -1;
    for (int i = 0; i < n; i++) {
        EstBox c;
        int k;
        for (k = 0; k < 3; k++) {
            double hi = org[k] + size;
            c.lo[k] = b[i].lo[k] > org[k] ? b[i].lo[k] : org[k];
            c.hi[k] = b[i].hi[k] < hi ? b[i].hi[k] : hi;
            if (!(c.lo[k] <= c.hi[k]))
                break;
        }
        if (k == 3)
            s->box[m++] = c;
    }
    return m;
}

int est_block_boxes(const EstBox *boxes, int n, const double org[3], double size,
                    long paper, EstScratch *s, double *p, RcErr *err)
{
    double a[3] = { 0, 0, 0 }, face = size * size;
    int m, axis;

    m = clip_boxes(boxes, n, org, size, s);
    if (m < 0)
        return rc_fail(err, NULL, 0, "memory limit reached (blocking factor)");
    if (m == 0 || !(face > 0)) {
        *p = 0.0;
        return 0;
    }
    /* The projections have a buffer of their own: est_union_area keeps
    ** the rectangles with area in s->rect. */
    if ((size_t)m > s->capproj
        && rc_grow((void **)&s->proj, &s->capproj, (size_t)m, sizeof *s->proj) < 0)
        return rc_fail(err, NULL, 0, "memory limit reached (blocking factor)");
    for (axis = 0; axis < 3; axis++) {
        int u = (axis + 1) % 3, v = (axis + 2) % 3, rc;
        for (int i = 0; i < m; i++)
            s->proj[i] = (EstRect){ s->box[i].lo[u], s->box[i].lo[v],
                                    s->box[i].hi[u], s->box[i].hi[v] };
        rc = paper > 0 ? est_union_area_paper(s->proj, m, paper, &a[axis], err)
                       : est_union_area(s->proj, m, s, &a[axis], err);
        if (rc < 0)
            return -1;
    }
    *p = ((a[0] + a[1]) + a[2]) / (3.0 * face);
    if (*p > 1.0)
        *p = 1.0;           /* rounding only: each union lies inside the face */
    return 0;
}
