/*
** inst.c — instance and mesh objects: their transforms and the files
** they name (spec §1.8, §4.2; mesh.md §4.2).
**
** A file is loaded once per run whatever number of objects name it, keyed
** by the name exactly as written; nested trees (an instanced octree that
** itself holds instances) share the table of the outermost tree, which is
** how a file that includes itself is caught: it is asked for again while
** it is still being loaded.
*/
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "octree/octint.h"

#define MAX_NEST 16             /* instances inside instances */

typedef struct OctInstRec {
    OctInstance in;
    size_t      file;           /* index in the file table */
    int         load;           /* load level `in` reflects */
} OctInstRec;

/* ---- locating files ------------------------------------------------------ */

static char *join(const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name);
    char *s = rc_alloc(a + b + 2);
    if (s == NULL)
        return NULL;
    memcpy(s, dir, a);
    s[a] = '/';
    memcpy(s + a + 1, name, b + 1);
    return s;
}

char *oct_find_file(const char *name)
{
    const char *rp, *p;
    if (name == NULL || name[0] == '\0')
        return NULL;
    if (name[0] == '~' && (name[1] == '/' || name[1] == '\0')) {
        const char *home = getenv("HOME");
        char *s = home ? join(home, name[1] ? name + 2 : "") : NULL;
        if (s && access(s, R_OK) == 0)
            return s;
        rc_free(s);
        return NULL;
    }
    if (name[0] == '/' || name[0] == '.' || name[0] == '~')
        return access(name, R_OK) == 0 ? rc_strdup(name) : NULL;
    rp = getenv("RAYPATH");
    if (rp == NULL)
        rp = ":/usr/local/lib/ray";
    for (p = rp;; p++) {
        const char *e = strchr(p, ':');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        char *s;
        if (n == 0)
            s = rc_strdup(name);
        else {
            char *dir = rc_alloc(n + 1);
            if (dir == NULL)
                return NULL;
            memcpy(dir, p, n);
            dir[n] = '\0';
            s = join(dir, name);
            rc_free(dir);
        }
        if (s && access(s, R_OK) == 0)
            return s;
        rc_free(s);
        if (e == NULL)
            return NULL;
        p = e;
    }
}

/* ---- the cache ------------------------------------------------------------ */

int oct_cache_attach(OctTree *t, OctFiles *shared, RcErr *err)
{
    struct OctCache *c;
    if (t->cache)
        return 0;
    c = rc_calloc(1, sizeof *c);
    if (c == NULL)
        return rc_fail(err, NULL, 0, "memory limit reached");
    if (shared == NULL) {
        shared = rc_calloc(1, sizeof *shared);
        if (shared == NULL) {
            rc_free(c);
            return rc_fail(err, NULL, 0, "memory limit reached");
        }
        c->owns_files = 1;
    }
    c->files = shared;
    t->cache = c;
    return 0;
}

static void files_release(OctFiles *fs)
{
    for (size_t i = 0; i < fs->n; i++) {
        OctFile *f = &fs->f[i];
        rc_free(f->name);
        if (f->oct)                 /* its cache borrows fs: no recursion */
            oct_free(f->oct);
        if (f->mesh && oct_mesh_free)
            oct_mesh_free(f->mesh);
    }
    rc_free(fs->f);
    rc_free(fs);
}

void oct_cache_free(struct OctCache *c)
{
    for (size_t i = 0; i < c->nper; i++)
        rc_free(c->per[i]);
    rc_free(c->per);
    if (c->files && c->owns_files)
        files_release(c->files);
    rc_free(c);
}

static OctFile *file_entry(OctFiles *fs, const char *name, size_t *index, RcErr *err)
{
    for (size_t i = 0; i < fs->n; i++)
        if (!strcmp(fs->f[i].name, name)) {
            *index = i;
            return &fs->f[i];
        }
    if (rc_grow((void **)&fs->f, &fs->cap, fs->n + 1, sizeof *fs->f) < 0) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    OctFile *f = &fs->f[fs->n];
    memset(f, 0, sizeof *f);
    f->load = -1;
    f->name = rc_strdup(name);
    if (f->name == NULL) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    *index = fs->n++;
    return f;
}

/* Bring file f up to `load`. */
static int file_load(OctTree *t, OctFile *f, size_t fi, int mesh, int load,
                     const RadObj *o, RcErr *err)
{
    OctFiles *fs = t->cache->files;
    const char *what = mesh ? "mesh" : "octree";
    char *path;
    int rc;

    if (f->loading)
        return rc_fail(err, o->file, o->line, "instance cycle: %s file \"%s\" includes itself",
                       what, f->name);
    if (f->load >= load)
        return 0;
    if (mesh && oct_mesh_load == NULL)
        return rc_fail(err, o->file, o->line, "mesh \"%s\": mesh not supported", o->id);
    if (fs->depth >= MAX_NEST)
        return rc_fail(err, o->file, o->line, "instances nested deeper than %d (at \"%s\")",
                       MAX_NEST, f->name);
    path = oct_find_file(f->name);
    if (path == NULL)
        return rc_fail(err, o->file, o->line, "cannot find %s file \"%s\"", what, f->name);
    f->loading = 1;
    fs->depth++;
    if (mesh) {
        rc = oct_mesh_load(f, path, load, err);
    } else {
        OctTree *ot = NULL;
        rc = oct_read_shared(&ot, path, load, load, &t->scene->opt, fs, err);
        f = &fs->f[fi];             /* the table may have moved */
        if (rc == 0) {
            OctTree *old = f->oct;
            f->oct = ot;
            memcpy(f->org, ot->org, sizeof f->org);
            f->size = ot->size;
            if (old)
                oct_free(old);
        }
    }
    f = &fs->f[fi];
    fs->depth--;
    f->loading = 0;
    if (rc == 0)
        f->load = load;
    else
        rc_err_wrap(err, o->file, o->line, "%s \"%s\"", rad_type_name(o->type), o->id);
    rc_free(path);
    return rc;
}

static OctInstRec *new_rec(OctTree *t, int32_t i, RcErr *err)
{
    struct OctCache *c = t->cache;
    RadObj *o = &t->scene->obj[i];
    OctInstRec *r;
    int n;

    if ((size_t)i >= c->nper) {
        size_t want = (size_t)t->scene->nobj, old = c->nper;
        OctInstRec **np = rc_realloc(c->per, want * sizeof *np);
        if (np == NULL) {
            rc_fail(err, NULL, 0, "memory limit reached");
            return NULL;
        }
        memset(np + old, 0, (want - old) * sizeof *np);
        c->per = (OctInstance **)np;
        c->nper = want;
    }
    if (c->per[i])
        return (OctInstRec *)c->per[i];
    if (o->nsargs < 1) {
        rc_fail(err, o->file, o->line, "bad # of arguments for %s \"%s\"",
                rad_type_name(o->type), o->id);
        return NULL;
    }
    r = rc_calloc(1, sizeof *r);
    if (r == NULL) {
        rc_fail(err, NULL, 0, "memory limit reached");
        return NULL;
    }
    n = rad_xf_parse(&r->in.fwd, &r->in.inv, o->nsargs - 1, o->sargs + 1);
    if (n != o->nsargs - 1) {
        rc_free(r);
        rc_fail(err, o->file, o->line, "bad transform for %s \"%s\"",
                rad_type_name(o->type), o->id);
        return NULL;
    }
    if (r->in.fwd.sca < 0) {
        r->in.fwd.sca = -r->in.fwd.sca;
        r->in.inv.sca = -r->in.inv.sca;
    }
    r->load = -1;
    c->per[i] = &r->in;
    return r;
}

const OctInstance *oct_instance(OctTree *t, int32_t i, int load, RcErr *err)
{
    OctInstRec *r;
    OctFile *f;
    RadObj *o;
    int mesh;

    if (t->scene == NULL || i < 0 || i >= t->scene->nobj) {
        rc_fail(err, NULL, 0, "instance object %ld out of range", (long)i);
        return NULL;
    }
    o = &t->scene->obj[i];
    if (o->type != RAD_INSTANCE && o->type != RAD_MESH) {
        rc_fail(err, o->file, o->line, "object \"%s\" is not an instance or mesh", o->id);
        return NULL;
    }
    if (t->cache && (size_t)i < t->cache->nper && t->cache->per[i]
        && ((OctInstRec *)t->cache->per[i])->load >= load)
        return t->cache->per[i];
    if (oct_cache_attach(t, NULL, err) < 0 || (r = new_rec(t, i, err)) == NULL)
        return NULL;
    mesh = o->type == RAD_MESH;
    f = file_entry(t->cache->files, o->sargs[0], &r->file, err);
    if (f == NULL || file_load(t, f, r->file, mesh, load, o, err) < 0)
        return NULL;
    f = &t->cache->files->f[r->file];
    r->in.oct = f->oct;
    r->in.mesh = f->mesh;
    memcpy(r->in.org, f->org, sizeof r->in.org);
    r->in.size = f->size;
    r->load = f->load;
    return &r->in;
}

int oct_load_instances(OctTree *t, int load, RcErr *err)
{
    if (t->scene == NULL)
        return 0;
    for (int32_t i = 0; i < t->scene->nobj; i++) {
        int type = t->scene->obj[i].type;
        if ((type == RAD_INSTANCE || type == RAD_MESH) && oct_instance(t, i, load, err) == NULL)
            return -1;
    }
    return 0;
}
