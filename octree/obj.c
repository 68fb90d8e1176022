/*
** obj.c — Wavefront OBJ as obj2mesh reads it (mesh.md §1): logical lines,
** statements, vertex references, triangulation of larger faces by ear
** clipping, and the checks that turn three references into an accepted
** mesh triangle.  Arithmetic is the strict form of mesh.md §7.
*/
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "octree/meshint.h"

#define OBJ_LINEMAX  8191       /* characters kept per logical line */
#define OBJ_MAXWORDS 511        /* words kept per statement */
#define OBJ_MAXVERTS 50000000L  /* our limit on v / vt / vn statements */

typedef struct ObjReader {
    MeshBuild  *mb;
    const char *name;
    const char *p, *end;
    int         line;           /* physical lines consumed */
    double    (*v)[3];  size_t nv, capv;
    double    (*vt)[2]; size_t nvt, capvt;
    double    (*vn)[3]; size_t nvn, capvn;
    char       *mat, *group;    /* current material / group ("" = none) */
    long        nstmt, nunrec;
    int         pending;        /* a triangle object exists (§1.6 quirk) */
    int32_t     pending_mat;
    char        buf[OBJ_LINEMAX + 1];
    char       *word[OBJ_MAXWORDS];
    int         nword;
} ObjReader;

/* A resolved vertex reference: indices, -1 for an absent t / n. */
typedef struct ObjRef { long v, t, n; } ObjRef;

static int syntax(ObjReader *r, RcErr *err, const char *what)
{
    return rc_fail(err, r->name, r->line, "Wavefront syntax error: %s", what);
}

/* ---- logical lines and words (§1.1) ------------------------------------ */

static int next_char(ObjReader *r)
{
    int c;
    if (r->p >= r->end)
        return -1;
    c = (unsigned char)*r->p++;
    if (c == '\r') {                    /* CR LF and a lone CR are both LF */
        if (r->p < r->end && *r->p == '\n')
            r->p++;
        c = '\n';
    }
    return c;
}

/* Read the next logical line into r->buf; 0 at end of input. */
static int read_line(ObjReader *r)
{
    int n = 0, c;
    while (n < OBJ_LINEMAX && (c = next_char(r)) >= 0) {
        r->buf[n++] = (char)c;
        if (c == '\n') {
            r->line++;
            if (n < 2 || r->buf[n - 2] != '\\')
                break;
        }
    }
    if (n == 0)
        return 0;
    if (r->buf[n - 1] != '\n' && r->p >= r->end)
        r->line++;                      /* a last line without LF */
    r->buf[n] = '\0';
    return 1;
}

static int is_sep(int c) { return isspace(c) || c == '\\'; }

static void split_words(ObjReader *r)
{
    char *s = r->buf;
    r->nword = 0;
    for (;;) {
        while (*s && is_sep((unsigned char)*s)) s++;
        if (!*s) break;
        if (r->nword < OBJ_MAXWORDS)
            r->word[r->nword++] = s;
        while (*s && !is_sep((unsigned char)*s)) s++;
        if (*s) *s++ = '\0';
    }
}

/* C atoi, saturating instead of overflowing (the result is then invalid). */
static long obj_atoi(const char *s)
{
    int neg = 0;
    long v = 0;
    while (isspace((unsigned char)*s)) s++;
    if (*s == '+' || *s == '-') neg = (*s++ == '-');
    while (isdigit((unsigned char)*s)) {
        if (v < LONG_MAX / 20) v = v * 10 + (*s - '0');
        s++;
    }
    return neg ? -v : v;
}

/* ---- storage ------------------------------------------------------------ */

static int push3(double (**a)[3], size_t *n, size_t *cap, const double x[3],
                 ObjReader *r, RcErr *err)
{
    if ((long)*n >= OBJ_MAXVERTS)
        return rc_fail(err, r->name, r->line, "more than %ld vertices", OBJ_MAXVERTS);
    if (rc_grow((void **)a, cap, *n + 1, sizeof **a))
        return rc_fail(err, r->name, r->line, "memory limit reached");
    memcpy((*a)[(*n)++], x, sizeof(double[3]));
    return 0;
}

static int set_name(char **dst, const char *src, ObjReader *r, RcErr *err)
{
    char *s = rc_strdup(src ? src : "");
    if (!s)
        return rc_fail(err, r->name, r->line, "memory limit reached");
    rc_free(*dst);
    *dst = s;
    return 0;
}

/* ---- references (§1.3) -------------------------------------------------- */

static int resolve(long k, size_t c, int required, long *out)
{
    if (k > 0) {
        if ((size_t)k > c) return -1;
        *out = k - 1;
    } else if (k < 0) {
        if ((long)c + k < 0) return -1;
        *out = (long)c + k;
    } else {
        if (required) return -1;
        *out = -1;
    }
    return 0;
}

static int parse_ref(const ObjReader *r, const char *w, ObjRef *ref)
{
    const char *s1 = strchr(w, '/'), *s2 = s1 ? strchr(s1 + 1, '/') : NULL;
    if (resolve(obj_atoi(w), r->nv, 1, &ref->v)) return -1;
    if (resolve(s1 ? obj_atoi(s1 + 1) : 0, r->nvt, 0, &ref->t)) return -1;
    if (resolve(s2 ? obj_atoi(s2 + 1) : 0, r->nvn, 0, &ref->n)) return -1;
    return 0;
}

/* ---- materials (§1.4) --------------------------------------------------- */

static int triangle_material(ObjReader *r, int32_t *mat, RcErr *err)
{
    const char *name;
    MeshBuild *mb = r->mb;
    *mat = RAD_VOID;
    if (!mb->mats || mb->nmatobj == 0 || !strcmp(r->mat, "void"))
        return 0;
    name = *r->mat ? r->mat : r->group;
    if (!*name)
        return 0;
    *mat = rad_lookup(mb->mats, name);
    if (*mat == RAD_VOID)
        return rc_fail(err, r->name, r->line, "undefined modifier \"%s\"", name);
    return 0;
}

/* ---- three references -> a mesh triangle (§1.6) ------------------------- */

static void sub3(double out[3], const double a[3], const double b[3])
{
    out[0] = a[0] - b[0]; out[1] = a[1] - b[1]; out[2] = a[2] - b[2];
}

static void cross3(double c[3], const double a[3], const double b[3])
{
    c[0] = a[1]*b[2] - a[2]*b[1];
    c[1] = a[2]*b[0] - a[0]*b[2];
    c[2] = a[0]*b[1] - a[1]*b[0];
}

static void swap13(double *a, double *b, int n)
{
    int i;
    for (i = 0; i < n; i++) { double x = a[i]; a[i] = b[i]; b[i] = x; }
}

/* Decide about normals: 0 keep, 1 drop, -1 degenerate triangle. */
static int check_normals(MeshTri *t)
{
    double e1[3], e2[3], g[3], d[3];
    int k, rev = 1, bent = 0, flat;
    sub3(e1, t->p[1], t->p[0]);
    sub3(e2, t->p[2], t->p[1]);
    cross3(g, e1, e2);
    if (rc_normalize(g) == 0.0)
        return -1;
    for (k = 0; k < 3; k++) {
        d[k] = rc_dot(g, t->n[k]);
        if (!(d[k] < 0.0)) rev = 0;
    }
    if (rev) {
        for (k = 0; k < 3; k++)
            if (d[k] > -MESH_COSTOL) bent = 1;
        if (bent)
            swap13(t->n[0], t->n[2], 3);
        swap13(t->p[0], t->p[2], 3);
        swap13(t->uv[0], t->uv[2], 2);
        return bent ? 0 : 1;
    }
    flat = 1;
    for (k = 0; k < 3; k++)
        if (d[k] < MESH_COSTOL) flat = 0;
    return flat;
}

static int accept_triangle(ObjReader *r, MeshTri *t, int32_t mat, RcErr *err)
{
    MeshBuild *mb = r->mb;
    if (!r->pending) {                  /* the object takes this material */
        r->pending = 1;
        r->pending_mat = mat;
    }
    if (mesh_face_record(t) == 0.0) {
        long num = (long)mb->nmatobj + (long)mb->ntri;
        rc_warn(r->name, r->line, "zero area for polygon \"t%ld\"", num);
        mb->leftover = 1;
        mb->leftover_num = num;
        return 0;
    }
    t->mat = r->pending_mat;
    r->pending = 0;
    mb->leftover = 0;
    if ((long)mb->ntri >= MESH_MAXTRIS)
        return rc_fail(err, r->name, r->line, "more than %ld triangles", MESH_MAXTRIS);
    if (rc_grow((void **)&mb->tri, &mb->captri, mb->ntri + 1, sizeof *mb->tri))
        return rc_fail(err, r->name, r->line, "memory limit reached");
    t->id = -1;
    mb->tri[mb->ntri++] = *t;
    return 0;
}

/* The 3-reference path; `what` names the fatal error ("bad triangle"). */
static int obj_triangle(ObjReader *r, const char *w0, const char *w1, const char *w2,
                        const char *what, RcErr *err)
{
    const char *w[3] = { w0, w1, w2 };
    ObjRef ref[3];
    MeshTri t;
    int k, hn = 1, ht = 1, nrm;
    int32_t mat;
    for (k = 0; k < 3; k++)
        if (parse_ref(r, w[k], &ref[k])) {
            rc_warn(r->name, r->line, "bad vertex reference");
            return syntax(r, err, what);
        }
    memset(&t, 0, sizeof t);
    for (k = 0; k < 3; k++) {
        memcpy(t.p[k], r->v[ref[k].v], sizeof t.p[k]);
        if (ref[k].n < 0) hn = 0;
        else memcpy(t.n[k], r->vn[ref[k].n], sizeof t.n[k]);
        if (ref[k].t < 0) ht = 0;
        else memcpy(t.uv[k], r->vt[ref[k].t], sizeof t.uv[k]);
    }
    if (triangle_material(r, &mat, err))
        return -1;
    t.flags = MESH_V;
    if (hn) {
        nrm = check_normals(&t);
        if (nrm < 0) {
            rc_warn(r->name, r->line, "degenerate triangle");
            return 0;
        }
        if (nrm == 0) t.flags |= MESH_N;
    }
    if (ht) t.flags |= MESH_UV;
    return accept_triangle(r, &t, mat, err);
}

/* ---- faces with more than three references (§1.5) ---------------------- */

typedef struct Ear { double (*q)[2]; int *L; int n; } Ear;

static double earx(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax)*(cy - ay) - (by - ay)*(cx - ax);
}

/* Dominant axis from the last usable vertex triple; -1 if none. */
static int dominant_axis(ObjReader *r, char **w, int n)
{
    int i, j, k;
    for (i = n - 3; i >= 0; i--) {
        ObjRef ref[3];
        double e1[3], e2[3], c[3];
        for (j = 0; j < 3; j++)
            if (parse_ref(r, w[i + j], &ref[j])) break;
        if (j < 3) continue;
        sub3(e1, r->v[ref[1].v], r->v[ref[0].v]);
        sub3(e2, r->v[ref[2].v], r->v[ref[1].v]);
        cross3(c, e1, e2);
        k = 2;
        if (c[1]*c[1] > c[k]*c[k]) k = 1;
        if (c[0]*c[0] > c[k]*c[k]) k = 0;
        if (c[k]*c[k] > 1e-24)
            return k;
    }
    return -1;
}

static void ear_remove(int *L, int *m, int v)
{
    memmove(L + v, L + v + 1, (size_t)(*m - v - 1) * sizeof *L);
    (*m)--;
}

/* Is any other point of L inside-or-on the triangle (a, b, c)? */
static int ear_blocked(double (*q)[2], const int *L, int m, int u, int v, int w)
{
    const double *a = q[L[u]], *b = q[L[v]], *c = q[L[w]];
    int p;
    for (p = 0; p < m; p++) {
        const double *P = q[L[p]];
        if (p == u || p == v || p == w) continue;
        if ((P[0] == a[0] && P[1] == a[1]) || (P[0] == b[0] && P[1] == b[1]) ||
            (P[0] == c[0] && P[1] == c[1]))
            continue;
        if ((c[0]-b[0])*(P[1]-b[1]) - (c[1]-b[1])*(P[0]-b[0]) >= 0.0 &&
            (a[0]-c[0])*(P[1]-c[1]) - (a[1]-c[1])*(P[0]-c[0]) >= 0.0 &&
            (b[0]-a[0])*(P[1]-a[1]) - (b[1]-a[1])*(P[0]-a[0]) >= 0.0)
            return 1;
    }
    return 0;
}

static int obj_polygon(ObjReader *r, char **w, int n, RcErr *err)
{
    double (*q)[2] = NULL;
    int *L = NULL, (*tris)[3] = NULL;
    int i, k, x, y, m, budget, u, v, wv, ntris = 0, rev, rc = 0;
    double area = 0.0;

    k = dominant_axis(r, w, n);
    if (k < 0)
        return 0;                               /* dropped without a word */
    q = rc_alloc((size_t)n * sizeof *q);
    L = rc_alloc((size_t)n * sizeof *L);
    tris = rc_alloc((size_t)n * sizeof *tris);
    if (!q || !L || !tris) {
        rc = rc_fail(err, r->name, r->line, "memory limit reached");
        goto done;
    }
    x = (k + 1) % 3;
    y = (x + 1) % 3;
    for (i = 0; i < n; i++) {
        ObjRef ref;
        if (parse_ref(r, w[i], &ref)) {
            rc_warn(r->name, r->line, "bad vertex reference");
            rc = syntax(r, err, "bad face");
            goto done;
        }
        q[i][0] = r->v[ref.v][x];
        q[i][1] = r->v[ref.v][y];
    }
    for (i = 0; i < n; i++) {
        int p = (i == 0) ? n - 1 : i - 1;
        area += q[p][0]*q[i][1] - q[i][0]*q[p][1];
    }
    area *= 0.5;
    rev = area < 0.0;
    for (i = 0; i < n; i++)
        L[i] = area > 0.0 ? i : n - 1 - i;
    m = n;
    budget = 2*m;
    v = m - 1;
    while (m > 2) {
        double cr;
        if (budget <= 0) {
            rc_warn(r->name, r->line, "self-intersecting face with %d vertices", n);
            break;
        }
        budget--;
        u = v;      if (u >= m) u = 0;
        v = u + 1;  if (v >= m) v = 0;
        wv = v + 1; if (wv >= m) wv = 0;
        cr = earx(q[L[u]][0], q[L[u]][1], q[L[v]][0], q[L[v]][1],
                  q[L[wv]][0], q[L[wv]][1]);
        if (cr > -1e-10 && cr < 1e-10) {
            ear_remove(L, &m, v);
        } else if (cr <= -1e-10) {
            continue;
        } else {
            if (ear_blocked(q, L, m, u, v, wv))
                continue;
            tris[ntris][0] = L[u]; tris[ntris][1] = L[v]; tris[ntris][2] = L[wv];
            ntris++;
            ear_remove(L, &m, v);
        }
        budget = 2*m;
    }
    for (i = 0; i < ntris && rc == 0; i++) {
        int a = tris[i][0], b = tris[i][1], c = tris[i][2];
        rc = rev ? obj_triangle(r, w[c], w[b], w[a], "bad face", err)
                 : obj_triangle(r, w[a], w[b], w[c], "bad face", err);
    }
done:
    rc_free(q); rc_free(L); rc_free(tris);
    return rc;
}

/* ---- statements (§1.2) -------------------------------------------------- */

static int real3(ObjReader *r, double x[3], int nneed)
{
    int i;
    if (r->nword < nneed + 1)
        return -1;
    for (i = 0; i < nneed; i++) {
        if (!rc_is_real_word(r->word[i + 1]))
            return -1;
        x[i] = atof(r->word[i + 1]);
    }
    return 0;
}

static int statement(ObjReader *r, RcErr *err)
{
    const char *w0 = r->word[0];
    double x[3];
    if (!strcmp(w0, "v")) {
        if (real3(r, x, 3)) return syntax(r, err, "bad vertex");
        return push3(&r->v, &r->nv, &r->capv, x, r, err);
    }
    if (!strcmp(w0, "vn")) {
        if (real3(r, x, 3)) return syntax(r, err, "bad normal");
        if (rc_normalize(x) == 0.0) return syntax(r, err, "zero normal");
        return push3(&r->vn, &r->nvn, &r->capvn, x, r, err);
    }
    if (!strcmp(w0, "vt")) {
        if (real3(r, x, 2)) { r->nunrec++; return 0; }
        if (rc_grow((void **)&r->vt, &r->capvt, r->nvt + 1, sizeof *r->vt))
            return rc_fail(err, r->name, r->line, "memory limit reached");
        r->vt[r->nvt][0] = x[0];
        r->vt[r->nvt][1] = x[1];
        r->nvt++;
        return 0;
    }
    if (!strcmp(w0, "f")) {
        if (r->nword < 4) return syntax(r, err, "too few vertices");
        if (r->nword == 4)
            return obj_triangle(r, r->word[1], r->word[2], r->word[3], "bad triangle", err);
        return obj_polygon(r, r->word + 1, r->nword - 1, err);
    }
    if (!strcmp(w0, "usemtl"))
        return set_name(&r->mat, r->nword > 1 ? r->word[1] : "", r, err);
    if (!strcmp(w0, "g"))
        return set_name(&r->group, r->nword > 1 ? r->word[1] : "", r, err);
    if (!strcmp(w0, "usemap") || !strcmp(w0, "o") || w0[0] == '#')
        return 0;
    r->nunrec++;
    return 0;
}

int mesh_read_obj(MeshBuild *mb, const char *name, const char *text, size_t len,
                  RcErr *err)
{
    ObjReader *r = rc_calloc(1, sizeof *r);
    int rc = 0;
    if (!r)
        return rc_fail(err, name, 0, "memory limit reached");
    r->mb = mb;
    r->name = name;
    r->p = text;
    r->end = text + len;
    if (set_name(&r->mat, "", r, err) || set_name(&r->group, "", r, err))
        rc = -1;
    while (rc == 0 && read_line(r)) {
        split_words(r);
        if (r->nword == 0)
            continue;
        r->nstmt++;
        rc = statement(r, err);
    }
    if (rc == 0 && r->nunrec > 0)
        rc_warn(name, 0, "%ld of %ld statements unrecognized", r->nunrec, r->nstmt);
    rc_free(r->v); rc_free(r->vt); rc_free(r->vn);
    rc_free(r->mat); rc_free(r->group);
    rc_free(r);
    return rc;
}
