/*
** rtm.c — the .rtm mesh file (mesh.md §3): writing what obj2mesh writes,
** and reading it back for oconv (the cube, §4.2) and for the walk (the
** octree of triangle IDs, the materials, the patches).
*/
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "octree/meshint.h"

#define RTM_MAXHEADER (1L << 20)    /* our limit on the information header */

/* ====================================================================== */
/* writing                                                                */

static void put_int(FILE *fp, long long v, int n)
{
    while (n-- > 0)
        putc((int)((unsigned long long)v >> (8*n) & 0xff), fp);
}

static void put_str(FILE *fp, const char *s)
{
    fputs(s, fp);
    putc(0, fp);
}

/* Radiance's 5-byte real (R§3.2). */
static void put_real(FILE *fp, double x)
{
    long M;
    int e;
    oct_real_encode(isfinite(x) ? x : 0.0, &M, &e);    /* not finite: 0 */
    put_int(fp, M, 4);
    put_int(fp, e, 1);
}

int mesh_write_header(FILE *fp, const char *cmdline, RcErr *err)
{
    fprintf(fp, "#?RADIANCE\n%s\nFORMAT=Radiance_tmesh\n\n", cmdline);
    if (ferror(fp))
        return rc_fail(err, "", 0, "write error: %s", strerror(errno));
    return 0;
}

static void put_tree(const MeshBuild *mb, int32_t ni, FILE *fp)
{
    const MeshNode *nd = &mb->node[ni];
    int k;
    putc(nd->kind, fp);
    if (nd->kind == OCT_TREE) {
        for (k = 0; k < 8; k++) put_tree(mb, nd->kid + k, fp);
    } else if (nd->kind == OCT_FULL) {
        put_int(fp, nd->n, 4);
        for (k = 0; k < nd->n; k++) put_int(fp, nd->set[k], 4);
    }
}

static void put_object(FILE *fp, const RadObj *o)
{
    int i;
    put_int(fp, o->type, 1);
    put_int(fp, o->mod, 4);
    put_str(fp, o->id ? o->id : "");
    put_int(fp, o->nsargs, 2);
    for (i = 0; i < o->nsargs; i++) put_str(fp, o->sargs[i]);
    put_int(fp, o->nfargs, 2);
    for (i = 0; i < o->nfargs; i++) put_real(fp, o->fargs[i]);
}

static void put_patch(FILE *fp, const MeshPatch *p)
{
    int k;
    put_int(fp, 1 | (p->has_n ? 2 : 0) | (p->has_uv ? 4 : 0), 1);
    put_int(fp, p->nv, 2);
    for (k = 0; k < p->nv; k++) {
        put_int(fp, p->xyz[k][0], 4); put_int(fp, p->xyz[k][1], 4); put_int(fp, p->xyz[k][2], 4);
    }
    if (p->has_n)
        for (k = 0; k < p->nv; k++) put_int(fp, p->ncode[k], 4);
    if (p->has_uv)
        for (k = 0; k < p->nv; k++) { put_int(fp, p->uv[k][0], 4); put_int(fp, p->uv[k][1], 4); }
    put_int(fp, p->nlocal, 2);
    for (k = 0; k < p->nlocal; k++) {
        putc(p->local[k][0], fp); putc(p->local[k][1], fp); putc(p->local[k][2], fp);
    }
    if (p->have_matlist) {
        put_int(fp, p->nlocal, 2);
        for (k = 0; k < p->nlocal; k++) put_int(fp, p->localmat[k], 2);
    } else {
        put_int(fp, 1, 2);
        put_int(fp, p->solemat, 2);
    }
    put_int(fp, p->nj1, 2);
    for (k = 0; k < p->nj1; k++) {
        put_int(fp, p->j1[k].v1, 4);
        putc(p->j1[k].s2, fp); putc(p->j1[k].s3, fp);
        put_int(fp, p->j1[k].mat, 2);
    }
    put_int(fp, p->nj2, 2);
    for (k = 0; k < p->nj2; k++) {
        put_int(fp, p->j2[k].v1, 4); put_int(fp, p->j2[k].v2, 4);
        putc(p->j2[k].s3, fp);
        put_int(fp, p->j2[k].mat, 2);
    }
}

int mesh_write_body(const MeshBuild *mb, FILE *fp, RcErr *err)
{
    char s[64];
    int i;
    size_t k;
    put_int(fp, MESH_MAGIC, 2);
    for (i = 0; i < 3; i++) { snprintf(s, sizeof s, "%.12g", mb->org[i]); put_str(fp, s); }
    snprintf(s, sizeof s, "%.12g", mb->size);
    put_str(fp, s);
    put_real(fp, mb->uvmin[0]); put_real(fp, mb->uvmax[0]);
    put_real(fp, mb->uvmin[1]); put_real(fp, mb->uvmax[1]);
    put_tree(mb, 0, fp);
    for (i = 0; i < RAD_NTYPES; i++) put_str(fp, rad_type_name(i));
    put_str(fp, "");
    for (i = 0; i < mb->nmats; i++) put_object(fp, &mb->mats->obj[i]);
    put_int(fp, -1, 1);
    put_int(fp, (long long)mb->npatch, 4);
    for (k = 0; k < mb->npatch; k++) put_patch(fp, mb->patch[k]);
    if (fflush(fp) || ferror(fp))
        return rc_fail(err, "", 0, "write error: %s", strerror(errno));
    return 0;
}

int mesh_write_rtm(const MeshBuild *mb, FILE *fp, const char *cmdline, RcErr *err)
{
    if (mesh_write_header(fp, cmdline, err)) return -1;
    return mesh_write_body(mb, fp, err);
}

/* ====================================================================== */
/* reading                                                                */

typedef struct RtmIn {
    FILE       *fp;
    const char *path;
    int         objsize;
    int         eof;
} RtmIn;

static int in_fail(RtmIn *in, RcErr *err, const char *what)
{
    return rc_fail(err, in->path, 0, "%s", what);
}

static long long get_int(RtmIn *in, int n)
{
    unsigned long long v = 0;
    int i, c;
    for (i = 0; i < n; i++) {
        if ((c = getc(in->fp)) == EOF) { in->eof = 1; return 0; }
        v = v << 8 | (unsigned)c;
    }
    if (n < 8 && (v >> (8*n - 1) & 1))            /* sign-extend */
        v |= ~0ull << (8*n);
    return (long long)v;
}

static unsigned long long get_uint(RtmIn *in, int n)
{
    unsigned long long v = 0;
    int i, c;
    for (i = 0; i < n; i++) {
        if ((c = getc(in->fp)) == EOF) { in->eof = 1; return 0; }
        v = v << 8 | (unsigned)c;
    }
    return v;
}

/* A NUL-terminated string of at most cap-1 bytes; -1 if longer or at EOF. */
static int get_str(RtmIn *in, char *buf, size_t cap)
{
    size_t n = 0;
    int c;
    for (;;) {
        if ((c = getc(in->fp)) == EOF) { in->eof = 1; return -1; }
        if (n + 1 >= cap) return -1;
        buf[n++] = (char)c;
        if (!c) return 0;
    }
}

static double get_real(RtmIn *in)
{
    long long M = get_int(in, 4);
    int e = (int)get_int(in, 1);
    return oct_real_decode((long)M, e);
}

static int read_header(RtmIn *in, RcErr *err)
{
    long n = 0, linelen = 0;
    int c, last = 0;
    for (;;) {
        if ((c = getc(in->fp)) == EOF)
            return in_fail(in, err, "truncated mesh header");
        if (++n > RTM_MAXHEADER)
            return in_fail(in, err, "mesh header too long (not a mesh?)");
        if (c == '\n') {
            if (linelen == 0 || (linelen == 1 && last == '\r')) return 0;
            linelen = 0;
        } else {
            linelen++;
        }
        last = c;
    }
}

/* Header, magic, cube strings and the uv reals (§3.5 steps 1–3). */
static int read_start(RtmIn *in, OctTree *t, double uv[4], RcErr *err)
{
    int i, magic;
    if (read_header(in, err)) return -1;
    magic = (int)get_int(in, 2);
    in->objsize = magic - 319;
    if (in->eof || in->objsize < 1 || in->objsize > 8)
        return in_fail(in, err, "incompatible mesh format");
    for (i = 0; i < 4; i++)
        if (get_str(in, t->cubestr[i], sizeof t->cubestr[i]))
            return in_fail(in, err, "truncated or damaged mesh cube");
    for (i = 0; i < 3; i++) t->org[i] = atof(t->cubestr[i]);
    t->size = atof(t->cubestr[3]);
    for (i = 0; i < 4; i++) uv[i] = get_real(in);
    if (in->eof)
        return in_fail(in, err, "truncated mesh file");
    if (!(t->size > RC_FTINY) || !isfinite(t->size) || !isfinite(t->org[0]) ||
        !isfinite(t->org[1]) || !isfinite(t->org[2]))
        return in_fail(in, err, "illegal octree bounds in mesh");
    return 0;
}

static FILE *open_mesh(const char *path, RcErr *err)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        rc_fail(err, path, 0, "cannot open mesh file: %s", strerror(errno));
    return fp;
}

int oct_mesh_read_cube(const char *path, double org[3], double *size,
                       char cubestr[4][40], RcErr *err)
{
    RtmIn in = { 0 };
    OctTree t;
    double uv[4];
    int rc;
    memset(&t, 0, sizeof t);
    if (!(in.fp = open_mesh(path, err))) return -1;
    in.path = path;
    rc = read_start(&in, &t, uv, err);
    fclose(in.fp);
    if (rc) return -1;
    memcpy(org, t.org, sizeof t.org);
    *size = t.size;
    if (cubestr) memcpy(cubestr, t.cubestr, sizeof t.cubestr);
    return 0;
}

/* ---- the tree ----------------------------------------------------------- */

static int tree_alloc(OctTree *t, int n, RcErr *err, RtmIn *in)
{
    if (rc_grow((void **)&t->node, &t->capnode, t->nnode + (size_t)n, sizeof *t->node))
        return in_fail(in, err, "memory limit reached");
    t->nnode += (size_t)n;
    return 0;
}

static int read_node(RtmIn *in, OctTree *t, size_t at, int depth, RcErr *err)
{
    int c = getc(in->fp), k;
    long long n, i, prev = -1;
    if (c == EOF) return in_fail(in, err, "truncated mesh octree");
    if (depth > OCT_MAXDEPTH) return in_fail(in, err, "mesh octree too deep");
    if (c == OCT_EMPTY) { t->node[at] = OCT_MAKE(OCT_EMPTY, 0); return 0; }
    if (c == OCT_TREE) {
        size_t kid = t->nnode;
        if (kid > 0x3fffffffu - 8) return in_fail(in, err, "mesh octree too large");
        if (tree_alloc(t, 8, err, in)) return -1;
        t->node[at] = OCT_MAKE(OCT_TREE, kid);
        for (k = 0; k < 8; k++)
            if (read_node(in, t, kid + (size_t)k, depth + 1, err)) return -1;
        return 0;
    }
    if (c != OCT_FULL) return in_fail(in, err, "damaged mesh octree");
    n = get_int(in, in->objsize);
    if (in->eof) return in_fail(in, err, "truncated mesh octree");
    if (n < 0 || n > OCT_MAXSET) return in_fail(in, err, "bad set in getfullnode");
    if (t->nset + (size_t)n + 1 > 0x3fffffffu) return in_fail(in, err, "mesh octree too large");
    if (rc_grow((void **)&t->set, &t->capset, t->nset + (size_t)n + 1, sizeof *t->set))
        return in_fail(in, err, "memory limit reached");
    t->node[at] = OCT_MAKE(OCT_FULL, t->nset);
    t->set[t->nset++] = (int32_t)n;
    for (i = 0; i < n; i++) {
        long long id = get_int(in, in->objsize);
        if (in->eof) return in_fail(in, err, "truncated mesh octree");
        if (id <= prev || id > INT32_MAX) return in_fail(in, err, "bad set in mesh octree");
        t->set[t->nset++] = (int32_t)(prev = id);
    }
    return 0;
}

/* ---- materials ---------------------------------------------------------- */

static int read_materials(RtmIn *in, RtmMesh *m, RcErr *err)
{
    int map[256], ntypes = 0, i;
    char name[512], **sargs = NULL;
    double *fargs = NULL;
    int rc = -1;
    if (!(m->mats = rad_scene_new(NULL))) return in_fail(in, err, "memory limit reached");
    for (;;) {
        if (get_str(in, name, sizeof name)) return in_fail(in, err, "truncated mesh file");
        if (!name[0]) break;
        if (ntypes >= 255) return in_fail(in, err, "damaged mesh type table");
        map[ntypes++] = rad_type_index(name);
    }
    for (;;) {
        int type = (int)get_int(in, 1), ns, nr, k;
        int32_t mod;
        char id[512];
        RcErr e2;
        if (in->eof) { in_fail(in, err, "truncated mesh file"); goto out; }
        if (type == -1) break;
        if (type < 0 || type >= ntypes || map[type] < 0) {
            in_fail(in, err, "reference to unknown type in mesh");
            goto out;
        }
        mod = (int32_t)get_int(in, in->objsize);
        if (get_str(in, id, sizeof id)) { in_fail(in, err, "truncated mesh file"); goto out; }
        ns = (int)get_int(in, 2);
        if (ns < 0) { in_fail(in, err, "damaged mesh materials"); goto out; }
        sargs = rc_calloc((size_t)ns + 1, sizeof *sargs);
        if (!sargs) { in_fail(in, err, "memory limit reached"); goto out; }
        for (k = 0; k < ns; k++) {
            if (get_str(in, name, sizeof name) || !(sargs[k] = rc_strdup(name))) {
                in_fail(in, err, "truncated mesh file");
                goto out;
            }
        }
        nr = (int)get_int(in, 2);
        if (nr < 0 || in->eof) { in_fail(in, err, "damaged mesh materials"); goto out; }
        fargs = rc_alloc(((size_t)nr + 1) * sizeof *fargs);
        if (!fargs) { in_fail(in, err, "memory limit reached"); goto out; }
        for (k = 0; k < nr; k++) fargs[k] = get_real(in);
        if (in->eof) { in_fail(in, err, "truncated mesh file"); goto out; }
        if (mod < -1 || mod >= m->mats->nobj) { in_fail(in, err, "bad modifier in mesh"); goto out; }
        if (rad_add_object(m->mats, map[type], mod, id, ns, sargs, nr, fargs, &e2) < 0) {
            rc_fail(err, in->path, 0, "mesh material: %s", e2.msg);
            goto out;
        }
        for (k = 0; k < ns; k++) rc_free(sargs[k]);
        rc_free(sargs); sargs = NULL;
        rc_free(fargs); fargs = NULL;
        if (m->mats->nobj > 32767) { in_fail(in, err, "too many mesh materials"); goto out; }
    }
    m->nmats = m->mats->nobj;
    for (i = 0; i < m->nmats; i++)
        if (!rad_is_modifier(m->mats->obj[i].type)) {
            rc_fail(err, in->path, 0, "non-modifier in mesh (%s \"%s\")",
                    rad_type_name(m->mats->obj[i].type), m->mats->obj[i].id);
            goto out;
        }
    rc = 0;
out:
    if (sargs) { for (i = 0; sargs[i]; i++) rc_free(sargs[i]); rc_free(sargs); }
    rc_free(fargs);
    return rc;
}

/* ---- patches ------------------------------------------------------------ */

static int bad_mat(const RtmMesh *m, int mat) { return mat < -1 || mat >= m->nmats; }

static int read_patch(RtmIn *in, RtmMesh *m, RtmPatch *p, RcErr *err)
{
    double r = (1/4294967296.0) * m->tree.size;
    int k, i, n;
    p->flags = (int)get_int(in, 1);
    if (in->eof) return in_fail(in, err, "truncated mesh file");
    if (!(p->flags & 1) || (p->flags & ~7)) return in_fail(in, err, "bad patch flags");
    p->nv = (int)get_int(in, 2);
    if (p->nv < 1 || p->nv > MESH_PATCHVERTS)
        return in_fail(in, err, "bad number of patch vertices");
    if (!(p->pos = rc_alloc((size_t)p->nv * sizeof *p->pos)))
        return in_fail(in, err, "memory limit reached");
    for (k = 0; k < p->nv; k++)
        for (i = 0; i < 3; i++) {
            double X = (double)get_uint(in, 4);
            p->pos[k][i] = m->tree.org[i] + (X + 0.5)*r;
        }
    if (p->flags & 2) {
        if (!(p->ncode = rc_alloc((size_t)p->nv * sizeof *p->ncode)))
            return in_fail(in, err, "memory limit reached");
        for (k = 0; k < p->nv; k++) p->ncode[k] = (int32_t)get_int(in, 4);
    }
    if (p->flags & 4) {
        if (!(p->uv = rc_alloc((size_t)p->nv * sizeof *p->uv)))
            return in_fail(in, err, "memory limit reached");
        for (k = 0; k < p->nv; k++) {
            p->uv[k][0] = (uint32_t)get_uint(in, 4);
            p->uv[k][1] = (uint32_t)get_uint(in, 4);
        }
    }
    p->nlocal = (int)get_int(in, 2);
    if (p->nlocal < 0 || p->nlocal > MESH_MAXLOCAL)
        return in_fail(in, err, "bad number of local triangles");
    if (p->nlocal && !(p->local = rc_alloc((size_t)p->nlocal * sizeof *p->local)))
        return in_fail(in, err, "memory limit reached");
    for (k = 0; k < p->nlocal; k++)
        for (i = 0; i < 3; i++) {
            p->local[k][i] = (uint8_t)get_uint(in, 1);
            if (p->local[k][i] >= p->nv) return in_fail(in, err, "bad local triangle slot");
        }
    n = (int)get_int(in, 2);
    if (n == 1) {
        p->solemat = (int32_t)get_int(in, 2);
        if (p->nlocal && bad_mat(m, p->solemat))
            return in_fail(in, err, "bad local triangle material");
    } else if (n == p->nlocal && n > 1) {
        if (!(p->localmat = rc_alloc((size_t)n * sizeof *p->localmat)))
            return in_fail(in, err, "memory limit reached");
        for (k = 0; k < n; k++) {
            p->localmat[k] = (int16_t)get_int(in, 2);
            if (bad_mat(m, p->localmat[k])) return in_fail(in, err, "bad local triangle material");
        }
    } else {
        return in_fail(in, err, "bad number of local triangle materials");
    }
    p->nj1 = (int)get_int(in, 2);
    if (p->nj1 < 0 || p->nj1 > MESH_MAXJ) return in_fail(in, err, "bad number of joiners");
    if (p->nj1 && (!(p->j1v = rc_alloc((size_t)p->nj1 * sizeof *p->j1v)) ||
                   !(p->j1s = rc_alloc((size_t)p->nj1 * sizeof *p->j1s)) ||
                   !(p->j1mat = rc_alloc((size_t)p->nj1 * sizeof *p->j1mat))))
        return in_fail(in, err, "memory limit reached");
    for (k = 0; k < p->nj1; k++) {
        p->j1v[k] = (int32_t)get_int(in, 4);
        p->j1s[k][0] = (uint8_t)get_uint(in, 1);
        p->j1s[k][1] = (uint8_t)get_uint(in, 1);
        p->j1mat[k] = (int16_t)get_int(in, 2);
        if (p->j1s[k][0] >= p->nv || p->j1s[k][1] >= p->nv)
            return in_fail(in, err, "bad joiner slot");
        if (bad_mat(m, p->j1mat[k])) return in_fail(in, err, "bad j1 triangle material");
    }
    p->nj2 = (int)get_int(in, 2);
    if (p->nj2 < 0 || p->nj2 > MESH_MAXJ) return in_fail(in, err, "bad number of joiners");
    if (p->nj2 && (!(p->j2v = rc_alloc((size_t)p->nj2 * sizeof *p->j2v)) ||
                   !(p->j2s = rc_alloc((size_t)p->nj2 * sizeof *p->j2s)) ||
                   !(p->j2mat = rc_alloc((size_t)p->nj2 * sizeof *p->j2mat))))
        return in_fail(in, err, "memory limit reached");
    for (k = 0; k < p->nj2; k++) {
        p->j2v[k][0] = (int32_t)get_int(in, 4);
        p->j2v[k][1] = (int32_t)get_int(in, 4);
        p->j2s[k] = (uint8_t)get_uint(in, 1);
        p->j2mat[k] = (int16_t)get_int(in, 2);
        if (p->j2s[k] >= p->nv) return in_fail(in, err, "bad joiner slot");
        if (bad_mat(m, p->j2mat[k])) return in_fail(in, err, "bad j2 triangle material");
    }
    if (in->eof) return in_fail(in, err, "truncated mesh file");
    return 0;
}

static int valid_vertex(const RtmMesh *m, int32_t vid)
{
    return vid >= 0 && (vid >> 8) < m->npatch && (vid & 0xff) < m->patch[vid >> 8].nv;
}

static int valid_tri(const RtmMesh *m, int32_t id)
{
    const RtmPatch *p;
    if (id < 0 || (id >> 10) >= m->npatch) return 0;
    p = &m->patch[id >> 10];
    if (!(id & 0x200)) return (id & 0x1ff) < p->nlocal;
    if (id & 0x100) return (id & 0xff) < p->nj2;
    return (id & 0xff) < p->nj1;
}

/* Joiner vertex IDs and every ID in the tree must name something. */
static int check_refs(RtmIn *in, RtmMesh *m, RcErr *err)
{
    int32_t i;
    size_t s;
    int k;
    for (i = 0; i < m->npatch; i++) {
        const RtmPatch *p = &m->patch[i];
        for (k = 0; k < p->nj1; k++)
            if (!valid_vertex(m, p->j1v[k])) return in_fail(in, err, "bad joiner vertex");
        for (k = 0; k < p->nj2; k++)
            if (!valid_vertex(m, p->j2v[k][0]) || !valid_vertex(m, p->j2v[k][1]))
                return in_fail(in, err, "bad joiner vertex");
    }
    for (s = 0; s < m->tree.nnode; s++) {
        OctNode nd = m->tree.node[s];
        int32_t j, n;
        if (OCT_KIND(nd) != OCT_FULL) continue;
        n = m->tree.set[OCT_REF(nd)];
        for (j = 1; j <= n; j++)
            if (!valid_tri(m, m->tree.set[OCT_REF(nd) + (size_t)j]))
                return in_fail(in, err, "bad triangle ID in mesh octree");
    }
    for (i = 0; i < m->npatch; i++)
        m->ntris += m->patch[i].nlocal + m->patch[i].nj1 + m->patch[i].nj2;
    return 0;
}

void oct_mesh_free(RtmMesh *m)
{
    int32_t i;
    if (!m) return;
    for (i = 0; i < m->npatch; i++) {
        RtmPatch *p = &m->patch[i];
        rc_free(p->pos); rc_free(p->ncode); rc_free(p->uv); rc_free(p->local);
        rc_free(p->localmat); rc_free(p->j1v); rc_free(p->j1s); rc_free(p->j1mat);
        rc_free(p->j2v); rc_free(p->j2s); rc_free(p->j2mat);
    }
    rc_free(m->patch);
    rc_free(m->tree.node);
    rc_free(m->tree.set);
    if (m->mats) rad_scene_free(m->mats);
    rc_free(m->path);
    rc_free(m);
}

static int load(RtmIn *in, RtmMesh *m, RcErr *err)
{
    long long np;
    int32_t i;
    if (read_start(in, &m->tree, m->uvlim, err)) return -1;
    if (tree_alloc(&m->tree, 1, err, in)) return -1;
    if (read_node(in, &m->tree, 0, 0, err)) return -1;
    if (read_materials(in, m, err)) return -1;
    np = get_int(in, 4);
    if (in->eof) return in_fail(in, err, "truncated mesh file");
    if (np < 0 || np > MESH_MAXPATCH) return in_fail(in, err, "bad number of mesh patches");
    if (np && !(m->patch = rc_calloc((size_t)np, sizeof *m->patch)))
        return in_fail(in, err, "memory limit reached");
    for (i = 0; i < (int32_t)np; i++) {
        m->npatch = i + 1;
        if (read_patch(in, m, &m->patch[i], err)) return -1;
    }
    if (check_refs(in, m, err)) return -1;
    if (OCT_KIND(m->tree.node[0]) == OCT_EMPTY)
        rc_warn(in->path, 0, "mesh is empty");
    return 0;
}

RtmMesh *oct_mesh_read(const char *path, RcErr *err)
{
    RtmIn in = { 0 };
    RtmMesh *m = rc_calloc(1, sizeof *m);
    if (!m || !(m->path = rc_strdup(path))) {
        rc_free(m);
        rc_fail(err, path, 0, "memory limit reached");
        return NULL;
    }
    if (!(in.fp = open_mesh(path, err))) { oct_mesh_free(m); return NULL; }
    in.path = path;
    if (load(&in, m, err)) {
        fclose(in.fp);
        oct_mesh_free(m);
        return NULL;
    }
    fclose(in.fp);
    return m;
}

/* ---- access ------------------------------------------------------------- */

const OctTree *oct_mesh_octree(const RtmMesh *m) { return &m->tree; }
const RadScene *oct_mesh_materials(const RtmMesh *m) { return m->mats; }
long oct_mesh_ntris(const RtmMesh *m) { return m->ntris; }

int oct_mesh_tri(const RtmMesh *m, int32_t id, int32_t vid[3], int32_t *mat)
{
    const RtmPatch *p;
    int32_t P, k, mt;
    if (!valid_tri(m, id)) return -1;
    P = id >> 10;
    p = &m->patch[P];
    if (!(id & 0x200)) {
        k = id & 0x1ff;
        vid[0] = P << 8 | p->local[k][0];
        vid[1] = P << 8 | p->local[k][1];
        vid[2] = P << 8 | p->local[k][2];
        mt = p->localmat ? p->localmat[k] : p->solemat;
    } else if (!(id & 0x100)) {
        k = id & 0xff;
        vid[0] = p->j1v[k];
        vid[1] = P << 8 | p->j1s[k][0];
        vid[2] = P << 8 | p->j1s[k][1];
        mt = p->j1mat[k];
    } else {
        k = id & 0xff;
        vid[0] = p->j2v[k][0];
        vid[1] = p->j2v[k][1];
        vid[2] = P << 8 | p->j2s[k];
        mt = p->j2mat[k];
    }
    if (mat) *mat = mt;
    return 0;
}

const double *oct_mesh_pos(const RtmMesh *m, int32_t vid)
{
    return m->patch[vid >> 8].pos[vid & 0xff];
}

int oct_mesh_vertex(const RtmMesh *m, int32_t vid, double pos[3], double nrm[3],
                    double uv[2])
{
    const RtmPatch *p;
    int s, flags = MESH_V;
    if (!valid_vertex(m, vid)) return -1;
    p = &m->patch[vid >> 8];
    s = vid & 0xff;
    if (pos) memcpy(pos, p->pos[s], sizeof p->pos[s]);
    if (p->ncode && p->ncode[s]) {
        flags |= MESH_N;
        if (nrm) mesh_decode_dir(p->ncode[s], nrm);
    }
    if (p->uv && p->uv[s][0]) {
        flags |= MESH_UV;
        if (uv) {
            int i;
            for (i = 0; i < 2; i++) {
                double lo = m->uvlim[2*i], hi = m->uvlim[2*i + 1];
                uv[i] = lo + (hi - lo)*(p->uv[s][i] + 0.5)*(1/4294967296.0);
            }
        }
    }
    return flags;
}

int oct_mesh_triangles(const RtmMesh *m, OctMeshTriFn fn, void *ctx)
{
    int32_t i, k, vid[3], mat;
    int rc;
    for (i = 0; i < m->npatch; i++) {
        const RtmPatch *p = &m->patch[i];
        for (k = 0; k < p->nlocal; k++)
            if (!oct_mesh_tri(m, i << 10 | k, vid, &mat) && (rc = fn(ctx, i << 10 | k, vid, mat)))
                return rc;
        for (k = 0; k < p->nj1; k++)
            if (!oct_mesh_tri(m, i << 10 | 0x200 | k, vid, &mat) &&
                (rc = fn(ctx, i << 10 | 0x200 | k, vid, mat)))
                return rc;
        for (k = 0; k < p->nj2; k++)
            if (!oct_mesh_tri(m, i << 10 | 0x300 | k, vid, &mat) &&
                (rc = fn(ctx, i << 10 | 0x300 | k, vid, mat)))
                return rc;
    }
    return 0;
}
