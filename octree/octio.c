/*
** octio.c — the .oct file (spec §3, §4.1): exact bytes out, checked bytes
** in.
**
** The writer is byte-for-byte oconv's.  The reader trusts nothing: every
** count is bounded, every index checked against the object count, the tree
** depth limited, and an early end of file is "truncated octree" rather
** than garbage.  Both go through a private 64 KiB buffer, as the largest
** trees are tens of megabytes.
*/
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "octree/octint.h"

#define OCT_MAGIC   283
#define OBJSIZE     4               /* sizeof(OBJECT) we write */
#define MAXSTR      8192            /* longest string we read */
#define MAXHEADER   (1 << 20)
#define MAXNAMES    255
#define MAXTYPES    128
#define FMT         "Radiance_octree"

/* ======================================================================== */
/* writing                                                                  */

typedef struct Out {
    FILE  *fp;
    size_t n;
    int    bad;
    unsigned char buf[1 << 16];
} Out;

static void out_flush(Out *o)
{
    if (o->n && fwrite(o->buf, 1, o->n, o->fp) != o->n)
        o->bad = 1;
    o->n = 0;
}

static inline void out_byte(Out *o, int c)
{
    if (o->n == sizeof o->buf)
        out_flush(o);
    o->buf[o->n++] = (unsigned char)c;
}

static void out_int(Out *o, int64_t v, int n)
{
    while (n-- > 0)
        out_byte(o, (int)((uint64_t)v >> (8 * n)) & 0xff);
}

static void out_str(Out *o, const char *s)
{
    while (*s)
        out_byte(o, *s++);
    out_byte(o, 0);
}

void oct_real_encode(double x, long *mant, int *expo)
{
    int e;
    double m;
    long M;
    if (isnan(x))
        x = 0.0;
    m = frexp(x, &e);
    if (isinf(x)) {
        m = x > 0 ? 0.5 : -0.5;
        e = 200;
    }
    M = (long)(m * 2147483647.0);
    if (e > 127) {
        M = M < 0 ? -2147483647L : 2147483647L;
        e = 127;
    } else if (e < -128) {
        M = 0;
        e = 0;
    }
    *mant = M;
    *expo = e;
}

double oct_real_decode(long mant, int expo)
{
    if (mant == 0)
        return 0.0;
    return ldexp(((double)mant + (mant < 0 ? -0.5 : 0.5)) * (1.0 / 2147483647.0), expo);
}

/* 5-byte real of §3.2. */
static void out_real(Out *o, double x)
{
    long M;
    int e;
    oct_real_encode(x, &M, &e);
    out_int(o, M, 4);
    out_int(o, e, 1);
}

int oct_write_header(FILE *fp, const char *lines, const char *cmdline, RcErr *err)
{
    fputs(lines && lines[0] ? lines : "#?RADIANCE\n", fp);
    if (cmdline)
        fprintf(fp, "%s\n", cmdline);
    fputs("FORMAT=" FMT "\n\n", fp);
    if (ferror(fp))
        return rc_fail(err, NULL, 0, "write error: %s", strerror(errno));
    return 0;
}

static void out_tree(Out *o, const OctTree *t, OctNode n)
{
    switch (OCT_KIND(n)) {
    case OCT_EMPTY:
        out_byte(o, 0);
        break;
    case OCT_FULL: {
        const int32_t *s = t->set + OCT_REF(n);
        out_byte(o, 1);
        out_int(o, s[0], OBJSIZE);
        for (int32_t i = 1; i <= s[0]; i++)
            out_int(o, s[i], OBJSIZE);
        break;
    }
    default: {
        uint32_t c = OCT_REF(n);
        out_byte(o, 2);
        for (int k = 0; k < 8; k++)
            out_tree(o, t, t->node[c + k]);
    }
    }
}

static int out_scene(Out *o, const RadScene *sc, RcErr *err)
{
    for (int i = 0; i < RAD_NTYPES; i++)
        out_str(o, rad_type_name(i));
    out_str(o, "");
    for (int32_t i = 0; i < sc->nobj; i++) {
        const RadObj *ob = &sc->obj[i];
        if (ob->nsargs > 32767 || ob->nfargs > 32767)
            return rc_fail(err, ob->file, ob->line,
                           "object \"%s\" has too many arguments for an octree", ob->id);
        out_byte(o, ob->type);
        out_int(o, ob->mod, OBJSIZE);
        out_str(o, ob->id ? ob->id : "");
        out_int(o, ob->nsargs, 2);
        for (int k = 0; k < ob->nsargs; k++)
            out_str(o, ob->sargs[k]);
        out_int(o, ob->nfargs, 2);
        for (int k = 0; k < ob->nfargs; k++)
            out_real(o, ob->fargs[k]);
    }
    out_byte(o, 0xff);
    return 0;
}

int oct_write_body(const OctTree *t, FILE *fp, RcErr *err)
{
    Out *o = rc_alloc(sizeof *o);
    int rc = 0;
    if (o == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    o->fp = fp;
    o->n = 0;
    o->bad = 0;
    if (t->frozen && t->scene == NULL) {
        rc_free(o);
        return rc_fail(err, NULL, 0, "cannot write a frozen octree without its objects");
    }
    out_int(o, OCT_MAGIC + OBJSIZE, 2);
    for (int i = 0; i < 4; i++)
        out_str(o, t->cubestr[i]);
    if (!t->frozen)
        for (int i = 0; i < t->nfiles; i++)
            out_str(o, t->files[i]);
    out_str(o, "");
    out_int(o, t->nobj, OBJSIZE);
    out_tree(o, t, t->nnode ? t->node[0] : OCT_MAKE(OCT_EMPTY, 0));
    if (t->frozen)
        rc = out_scene(o, t->scene, err);
    out_flush(o);
    if (fflush(fp) != 0 || ferror(fp))
        o->bad = 1;
    if (rc == 0 && o->bad)
        rc = rc_fail(err, NULL, 0, "write error: %s", strerror(errno));
    rc_free(o);
    return rc;
}

int oct_write(const OctTree *t, FILE *fp, const char *cmdline, RcErr *err)
{
    if (oct_write_header(fp, t->header, cmdline, err) < 0)
        return -1;
    return oct_write_body(t, fp, err);
}

/* ======================================================================== */
/* reading                                                                  */

typedef struct In {
    FILE       *fp;
    const char *path;
    RcErr      *err;
    size_t      pos, len;
    int         objsize;
    int32_t     nobj;
    OctPool     pool;           /* interns the sets read */
    int32_t     mem[OCT_MAXSET];
    char        str[MAXSTR + 1];
    unsigned char buf[1 << 16];
} In;

static int in_fill(In *in)
{
    in->len = fread(in->buf, 1, sizeof in->buf, in->fp);
    in->pos = 0;
    return in->len > 0;
}

/* Next byte or -1 at end of file. */
static inline int in_byte(In *in)
{
    if (in->pos == in->len && !in_fill(in))
        return -1;
    return in->buf[in->pos++];
}

static int truncated(In *in)
{
    return rc_fail(in->err, in->path, 0, "truncated octree");
}

static int damaged(In *in, const char *what)
{
    return rc_fail(in->err, in->path, 0, "damaged octree (%s)", what);
}

/* n-byte big-endian two's complement, sign-extended. */
static int in_int(In *in, int n, int64_t *v)
{
    int c = in_byte(in);
    uint64_t r;
    if (c < 0)
        return truncated(in);
    r = (c & 0x80) ? ~(uint64_t)0xff | (uint64_t)c : (uint64_t)c;
    while (--n > 0) {
        if ((c = in_byte(in)) < 0)
            return truncated(in);
        r = r << 8 | (uint64_t)c;
    }
    *v = (int64_t)r;
    return 0;
}

static int in_str(In *in, char *buf, size_t max)
{
    size_t n = 0;
    for (;;) {
        int c = in_byte(in);
        if (c < 0)
            return truncated(in);
        if (n >= max)
            return damaged(in, "string too long");
        buf[n++] = (char)c;
        if (c == 0)
            return 0;
    }
}

static int in_real(In *in, double *x)
{
    int64_t m, e;
    if (in_int(in, 4, &m) < 0 || in_int(in, 1, &e) < 0)
        return -1;
    *x = oct_real_decode((long)m, (int)e);
    return 0;
}

/* ---- header ---------------------------------------------------------------- */

/* Header lines (without FORMAT lines) into *lines; checks FORMAT. */
static int in_header(In *in, RcBuf *keep, RcBuf *raw, int any_format)
{
    RcBuf line = { 0 };
    size_t total = 0;
    int first = 1, rc = 0;

    for (;;) {
        int c;
        line.len = 0;
        rc_buf_add(&line, "", 0);
        while ((c = in_byte(in)) >= 0 && c != '\n') {
            if (first && !isprint(c)) {
                rc = rc_fail(in->err, in->path, 0, "not an octree (no header)");
                goto done;
            }
            first = 0;
            rc_buf_putc(&line, c);
            if (++total > MAXHEADER) {
                rc = rc_fail(in->err, in->path, 0, "not an octree (header too long)");
                goto done;
            }
        }
        if (c < 0) {
            rc = first ? rc_fail(in->err, in->path, 0, "not an octree (empty file)")
                       : rc_fail(in->err, in->path, 0, "not an octree (header not ended)");
            goto done;
        }
        first = 0;
        total++;
        if (line.oom) {
            rc = rc_fail(in->err, in->path, 0, "memory limit reached");
            goto done;
        }
        if (raw) {
            rc_buf_add(raw, line.s, line.len);
            rc_buf_putc(raw, '\n');
        }
        if (line.len == 0 || (line.len == 1 && line.s[0] == '\r'))
            break;
        if (!strncmp(line.s, "FORMAT=", 7) && !any_format) {
            char *v = line.s + 7, *e = line.s + line.len;
            while (*v && isspace((unsigned char)*v))
                v++;
            while (e > v && isspace((unsigned char)e[-1]))
                *--e = '\0';
            if (strcmp(v, FMT) != 0) {
                rc = rc_fail(in->err, in->path, 0, "not an octree (format %s)", v);
                goto done;
            }
        } else if (keep) {
            rc_buf_add(keep, line.s, line.len);
            rc_buf_putc(keep, '\n');
        }
    }
done:
    rc_buf_free(&line);
    return rc;
}

int oct_read_header_text(FILE *fp, const char *name, RcBuf *out, RcErr *err)
{
    In *in = rc_alloc(sizeof *in);
    int rc;
    if (in == NULL)
        return rc_fail(err, name, 0, "memory limit reached");
    memset(in, 0, sizeof *in);
    in->fp = fp;
    in->path = name;
    in->err = err;
    rc = in_header(in, NULL, out, 1);       /* getinfo shows any header */
    rc_free(in);
    return rc;
}

/* ---- tree ---------------------------------------------------------------------- */

static int in_full(In *in, OctTree *t, OctNode *out)
{
    int64_t n, v, ref;
    if (in_int(in, in->objsize, &n) < 0)
        return -1;
    if (n < 1 || n > OCT_MAXSET)
        return rc_fail(in->err, in->path, 0, "bad set in getfullnode (%lld objects)",
                       (long long)n);
    for (int64_t i = 0; i < n; i++) {
        if (in_int(in, in->objsize, &v) < 0)
            return -1;
        if (v < 0 || v >= in->nobj)
            return rc_fail(in->err, in->path, 0,
                           "object index %lld out of range (octree has %ld objects)",
                           (long long)v, (long)in->nobj);
        if (i > 0 && v <= in->mem[i - 1])
            return damaged(in, "set not in increasing order");
        in->mem[i] = (int32_t)v;
    }
    if ((ref = oct_set_intern(t, &in->pool, in->mem, (int32_t)n)) < 0)
        return rc_fail(in->err, in->path, 0, "memory limit reached");
    *out = OCT_MAKE(OCT_FULL, ref);
    return 0;
}

static int in_node(In *in, OctTree *t, int depth, OctNode *out)
{
    int c = in_byte(in);
    int64_t first;
    switch (c) {
    case -1:
        return truncated(in);
    case 0:
        *out = OCT_MAKE(OCT_EMPTY, 0);
        return 0;
    case 1:
        return in_full(in, t, out);
    case 2:
        if (depth >= OCT_MAXDEPTH)
            return rc_fail(in->err, in->path, 0, "octree deeper than %d levels", OCT_MAXDEPTH);
        if ((first = oct_nodes_new(t, NULL)) < 0)
            return rc_fail(in->err, in->path, 0, "memory limit reached");
        for (int k = 0; k < 8; k++) {
            OctNode child;
            if (in_node(in, t, depth + 1, &child) < 0)
                return -1;
            t->node[first + k] = child;
        }
        *out = OCT_MAKE(OCT_TREE, first);
        return 0;
    }
    return rc_fail(in->err, in->path, 0, "damaged octree (node byte %d)", c);
}

/* ---- frozen objects ------------------------------------------------------------- */

typedef struct ObjBuf {
    RcBuf   str;                /* the strings, NUL-separated */
    size_t *off;
    size_t  capoff;
    char  **sv;
    size_t  capsv;
    double *rv;
    size_t  caprv;
} ObjBuf;

static int in_object(In *in, RadScene *sc, const int *tmap, int ntypes, int type,
                     ObjBuf *b)
{
    int64_t mod, ns, nr;
    char id[MAXSTR + 1];
    int32_t self = sc->nobj;

    if (type < 0 || type >= ntypes)
        return damaged(in, "type index out of range");
    if (tmap[type] < 0)
        return rc_fail(in->err, in->path, 0, "reference to unknown type");
    if (in_int(in, in->objsize, &mod) < 0)
        return -1;
    if (mod < -1 || mod >= self)
        return rc_fail(in->err, in->path, 0,
                       "modifier index %lld out of range for object %ld",
                       (long long)mod, (long)self);
    if (in_str(in, id, sizeof id) < 0 || in_int(in, 2, &ns) < 0)
        return -1;
    if (ns < 0)
        return damaged(in, "negative string count");
    b->str.len = 0;
    if (rc_grow((void **)&b->off, &b->capoff, (size_t)ns + 1, sizeof *b->off) < 0
        || rc_grow((void **)&b->sv, &b->capsv, (size_t)ns + 1, sizeof *b->sv) < 0)
        return rc_fail(in->err, in->path, 0, "memory limit reached");
    for (int64_t k = 0; k < ns; k++) {
        if (in_str(in, in->str, sizeof in->str) < 0)
            return -1;
        b->off[k] = b->str.len;
        rc_buf_add(&b->str, in->str, strlen(in->str) + 1);
    }
    if (b->str.oom)
        return rc_fail(in->err, in->path, 0, "memory limit reached");
    for (int64_t k = 0; k < ns; k++)
        b->sv[k] = b->str.s + b->off[k];
    if (in_int(in, 2, &nr) < 0)
        return -1;
    if (nr < 0)
        return damaged(in, "negative real count");
    if (rc_grow((void **)&b->rv, &b->caprv, (size_t)nr + 1, sizeof *b->rv) < 0)
        return rc_fail(in->err, in->path, 0, "memory limit reached");
    for (int64_t k = 0; k < nr; k++)
        if (in_real(in, &b->rv[k]) < 0)
            return -1;
    if (self >= in->nobj)
        return rc_fail(in->err, in->path, 0, "bad object count (more objects than %ld)",
                       (long)in->nobj);
    if (rad_add_object(sc, tmap[type], (int32_t)mod, id, (int)ns, b->sv, (int)nr, b->rv,
                       in->err) < 0) {
        rc_err_wrap(in->err, in->path, 0, "object %ld", (long)self);
        return -1;
    }
    return 0;
}

static int in_scene(In *in, RadScene *sc)
{
    int tmap[MAXTYPES], ntypes = 0, rc = 0;
    ObjBuf b;

    for (;;) {
        if (in_str(in, in->str, sizeof in->str) < 0)
            return -1;
        if (in->str[0] == '\0')
            break;
        if (ntypes >= MAXTYPES)
            return damaged(in, "type table too long");
        tmap[ntypes] = rad_type_index(in->str);
        if (tmap[ntypes] < 0)
            rc_warn(in->path, 0, "unknown type \"%s\" in octree", in->str);
        ntypes++;
    }
    memset(&b, 0, sizeof b);
    for (;;) {
        int64_t type;
        if ((rc = in_int(in, 1, &type)) < 0)
            break;
        if (type == -1)
            break;
        if ((rc = in_object(in, sc, tmap, ntypes, (int)type, &b)) < 0)
            break;
    }
    rc_buf_free(&b.str);
    rc_free(b.off);
    rc_free(b.sv);
    rc_free(b.rv);
    if (rc == 0 && sc->nobj != in->nobj)
        rc = rc_fail(in->err, in->path, 0, "bad object count (%ld objects, octree says %ld)",
                     (long)sc->nobj, (long)in->nobj);
    return rc;
}

/* ---- unfrozen: scene files ------------------------------------------------------ */

static int leaf_has_modifier(void *ctx, int depth, const double org[3], double size,
                             const int32_t *set, int n)
{
    const RadScene *sc = ctx;
    (void)depth; (void)org; (void)size;
    for (int k = 0; k < n; k++)
        if (rad_is_modifier(sc->obj[set[k]].type))
            return 1;
    return 0;
}

static int tree_has_modifier(const OctTree *t)
{
    return oct_leaves(t, leaf_has_modifier, t->scene);
}

static int in_scene_files(In *in, OctTree *t)
{
    struct stat so, sf;
    int newer = stat(in->path, &so) == 0;

    for (int i = 0; i < t->nfiles; i++)
        if (rad_read_input(t->scene, t->files[i], in->err) < 0)
            return -1;
    if (t->scene->nobj != in->nobj)
        return rc_fail(in->err, in->path, 0, "bad object count; octree stale? "
                       "(scene files give %ld objects, octree says %ld)",
                       (long)t->scene->nobj, (long)in->nobj);
    for (int i = 0; i < t->nfiles && newer; i++)
        if (t->files[i][0] != '!' && stat(t->files[i], &sf) == 0
            && sf.st_mtime >= so.st_mtime)
            newer = 0;
    if (!newer && tree_has_modifier(t))
        return rc_fail(in->err, in->path, 0, "modifier in tree; octree stale?");
    return 0;
}

/* ---- the whole file ------------------------------------------------------------ */

static int cube_string(In *in, OctTree *t, int k)
{
    char *e;
    double v;
    if (in_str(in, in->str, sizeof in->str) < 0)
        return -1;
    if (strlen(in->str) >= sizeof t->cubestr[k])
        return damaged(in, "cube string too long");
    v = strtod(in->str, &e);
    if (e == in->str || *e != '\0' || !isfinite(v) || (k == 3 && v < 0))
        return rc_fail(in->err, in->path, 0, "damaged octree (bad cube \"%s\")", in->str);
    strcpy(t->cubestr[k], in->str);
    if (k < 3)
        t->org[k] = atof(in->str);
    else
        t->size = atof(in->str);
    return 0;
}

static int read_body(In *in, OctTree *t, int load, const RadOptions *opt)
{
    int64_t v;
    RcBuf hdr = { 0 };
    size_t capfiles = 0;

    if (in_header(in, &hdr, NULL, 0) < 0) {
        rc_buf_free(&hdr);
        return -1;
    }
    t->header = hdr.s;          /* rc_alloc'ed by RcBuf */
    if (in_int(in, 2, &v) < 0)
        return -1;
    in->objsize = (int)(v - OCT_MAGIC);
    if (v - OCT_MAGIC < 1 || v - OCT_MAGIC > 8 || (size_t)(v - OCT_MAGIC) > sizeof(long))
        return rc_fail(in->err, in->path, 0,
                       "incompatible octree format (magic %lld, object size %lld)",
                       (long long)v, (long long)(v - OCT_MAGIC));
    for (int k = 0; k < 4; k++)
        if (cube_string(in, t, k) < 0)
            return -1;
    for (;;) {
        if (in_str(in, in->str, sizeof in->str) < 0)
            return -1;
        if (in->str[0] == '\0')
            break;
        if (t->nfiles >= MAXNAMES)
            return rc_fail(in->err, in->path, 0, "too many scene files (more than %d)",
                           MAXNAMES);
        if (rc_grow((void **)&t->files, &capfiles, (size_t)t->nfiles + 1,
                    sizeof *t->files) < 0
            || (t->files[t->nfiles] = rc_strdup(in->str)) == NULL)
            return rc_fail(in->err, in->path, 0, "memory limit reached");
        t->nfiles++;
    }
    t->frozen = t->nfiles == 0;
    if (in_int(in, in->objsize, &v) < 0)
        return -1;
    if (v < 0 || v > INT32_MAX || (opt && opt->max_objects > 0 && v > opt->max_objects))
        return rc_fail(in->err, in->path, 0, "bad object count %lld", (long long)v);
    t->nobj = in->nobj = (int32_t)v;
    if (load < 1)
        return 0;
    if (rc_grow((void **)&t->node, &t->capnode, 1, sizeof *t->node) < 0)
        return rc_fail(in->err, in->path, 0, "memory limit reached");
    t->nnode = 1;
    {   /* not &t->node[0]: reading the children may move t->node */
        OctNode root;
        if (in_node(in, t, 0, &root) < 0)
            return -1;
        t->node[0] = root;
    }
    if (load < 2)
        return 0;
    if ((t->scene = rad_scene_new(opt)) == NULL)
        return rc_fail(in->err, in->path, 0, "memory limit reached");
    if (t->frozen ? in_scene(in, t->scene) < 0 : in_scene_files(in, t) < 0)
        return -1;
    return 0;
}

int oct_read_shared(OctTree **out, const char *path, int load, int inst_load,
                    const RadOptions *opt,
                    OctFiles *shared, RcErr *err)
{
    OctTree *t;
    In *in;
    int rc;

    *out = NULL;
    if ((t = oct_tree_new(err)) == NULL)
        return -1;
    if ((in = rc_alloc(sizeof *in)) == NULL) {
        oct_free(t);
        return rc_fail(err, path, 0, "memory limit reached");
    }
    memset(in, 0, sizeof *in);
    in->path = path;
    in->err = err;
    in->fp = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (in->fp == NULL) {
        rc = rc_fail(err, path, 0, "cannot open octree: %s", strerror(errno));
    } else {
        rc = read_body(in, t, load, opt);
        if (in->fp != stdin)
            fclose(in->fp);
    }
    oct_pool_free(&in->pool);
    rc_free(in);
    if (rc == 0 && shared && oct_cache_attach(t, shared, err) < 0)
        rc = -1;
    if (rc == 0 && load >= 2 && oct_load_instances(t, inst_load, err) < 0)
        rc = -1;
    if (rc < 0) {
        oct_free(t);
        return -1;
    }
    *out = t;
    return 0;
}

int oct_read(OctTree **out, const char *path, int load, const RadOptions *opt, RcErr *err)
{
    return oct_read_shared(out, path, load, load, opt, NULL, err);
}
