/*
** check.c — what a render service wants to know about a scene before
** it renders it: what is in it, which materials are used, and what will
** fail (errors) or be quietly ignored or altered by Radiance (warnings).
**
** The geometry rules are those of spec §1.8, applied read-only: the scene
** is not modified, unlike oconv's lazy checks.
*/
#include "rad/check.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FTINY RC_FTINY

#define KIND_SHOW 10     /* messages shown per kind (same format string) */

/* Count a message of this kind; is it among the first KIND_SHOW? */
static int show_kind(RadCheck *ck, int error, const char *fmt, const char *text)
{
    int k;
    for (k = 0; k < ck->nkind; k++)
        if (ck->kind[k].fmt == fmt)
            return ++ck->kind[k].n <= KIND_SHOW;
    if (ck->nkind < (int)(sizeof ck->kind / sizeof ck->kind[0])) {
        struct RadMsgKind *kd = &ck->kind[ck->nkind++];
        kd->fmt = fmt;
        kd->error = error;
        kd->n = 1;
        snprintf(kd->first, sizeof kd->first, "%.99s", text);
    }
    return 1;
}

static void add_msg(RadCheck *ck, int error, const char *file, int line, const char *buf)
{
    RadMsg *m;
    if (rc_grow((void **)&ck->msg, &ck->capmsg, ck->nmsg + 1, sizeof(RadMsg)) < 0) {
        ck->oom = 1;
        return;
    }
    m = &ck->msg[ck->nmsg];
    if ((m->text = rc_strdup(buf)) == NULL) {
        ck->oom = 1;
        return;
    }
    m->error = error;
    m->file = file;
    m->line = line;
    ck->nmsg++;
}

void rad_check_msg(RadCheck *ck, int error, const char *file, int line,
                   const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    if (error)
        ck->nerr++;
    else
        ck->nwarn++;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (show_kind(ck, error, fmt, buf))
        add_msg(ck, error, file, line, buf);
}

/* "... and N more like this" for every kind past its first few. */
static void summarize_kinds(RadCheck *ck)
{
    int k;
    for (k = 0; k < ck->nkind; k++) {
        char buf[256];
        if (ck->kind[k].n <= KIND_SHOW)
            continue;
        snprintf(buf, sizeof buf, "... and %ld more %s like \"%s\"",
                 ck->kind[k].n - KIND_SHOW, ck->kind[k].error ? "errors" : "warnings",
                 ck->kind[k].first);
        add_msg(ck, ck->kind[k].error, NULL, 0, buf);
    }
}

void rad_check_free(RadCheck *ck)
{
    size_t i;
    for (i = 0; i < ck->nmsg; i++)
        rc_free(ck->msg[i].text);
    rc_free(ck->msg);
    rc_free(ck->uses);
    rc_free(ck->reached);
    memset(ck, 0, sizeof *ck);
}

#define OBJ_ERR(o, ...)  rad_check_msg(ck, 1, (o)->file, (o)->line, __VA_ARGS__)
#define OBJ_WARN(o, ...) rad_check_msg(ck, 0, (o)->file, (o)->line, __VA_ARGS__)

/* ---- files ------------------------------------------------------------- */

static int readable(const char *p)
{
    return access(p, R_OK) == 0;
}

char *rad_find_file(const char *name)
{
    const char *rp = getenv("RAYPATH"), *e;
    if (name[0] == '/' || name[0] == '.' || name[0] == '~')
        return readable(name) ? rc_strdup(name) : NULL;
    if (rp == NULL)
        rp = ":/usr/local/lib/ray";
    for (e = rp;;) {
        size_t n = strcspn(e, ":");
        RcBuf b = {0};
        if (n)
            rc_buf_printf(&b, "%.*s/%s", (int)n, e, name);
        else
            rc_buf_puts(&b, name);
        if (!b.oom && readable(b.s))
            return b.s;
        rc_buf_free(&b);
        if (e[n] == '\0')
            return NULL;
        e += n + 1;
    }
}

/* Header up to the blank line, then the magic number: an octree has
** 283 + objsize, a mesh 319 + objsize (objsize 1..8).  Returns NULL if
** the file looks right, else what is wrong. */
static const char *bad_binary(const char *path, int mesh)
{
    FILE *fp = fopen(path, "rb");
    char line[4096];
    int c1, c2, magic, base = mesh ? 319 : 283;
    if (fp == NULL)
        return "cannot open";
    for (;;) {
        if (fgets(line, sizeof line, fp) == NULL) {
            fclose(fp);
            return "truncated header";
        }
        if (!strcmp(line, "\n") || !strcmp(line, "\r\n"))
            break;
        if (!mesh && !strncmp(line, "FORMAT=", 7)) {
            char *v = line + 7, *end;
            while (*v == ' ' || *v == '\t')
                v++;
            end = v + strlen(v);
            while (end > v && (end[-1] == '\n' || end[-1] == '\r' || end[-1] == ' '
                               || end[-1] == '\t'))
                *--end = '\0';
            if (strcmp(v, "Radiance_octree") != 0) {
                fclose(fp);
                return "not an octree";
            }
        }
    }
    c1 = getc(fp);
    c2 = getc(fp);
    fclose(fp);
    if (c1 == EOF || c2 == EOF)
        return "truncated file";
    magic = c1 << 8 | c2;
    if (magic - base < 1 || magic - base > 8)
        return mesh ? "incompatible mesh format (not a Radiance mesh)"
                    : "incompatible octree format (not an octree)";
    return NULL;
}

/* ---- geometry (spec §1.8, read-only) --------------------------------- */

static int want_reals(RadCheck *ck, const RadObj *o, int n)
{
    if (o->nfargs == n)
        return 1;
    OBJ_ERR(o, "%s '%s' needs %d reals, has %d", rad_type_name(o->type), o->id,
            n, o->nfargs);
    return 0;
}

static void check_polygon(RadCheck *ck, const RadObj *o)
{
    const double *v = o->fargs;
    double nrm[3] = { 0, 0, 0 }, len, off = 0, dev = 0, size = 0;
    int n, i, j;
    if (o->nfargs < 9 || o->nfargs % 3) {
        OBJ_ERR(o, "polygon '%s' needs 3 or more vertices (a multiple of 3 reals, "
                "at least 9), has %d reals", o->id, o->nfargs);
        return;
    }
    n = o->nfargs / 3;
    if (n > 3) {
        double d[3] = { v[0] - v[3*n-3], v[1] - v[3*n-2], v[2] - v[3*n-1] };
        if (rc_dot(d, d) <= FTINY * FTINY)
            n--;                            /* closing vertex repeats the first */
    }
    for (i = 2; i < n; i++) {
        double a[3], b[3];
        for (j = 0; j < 3; j++) {
            a[j] = v[3*(i-1) + j] - v[j];
            b[j] = v[3*i + j] - v[j];
        }
        nrm[0] += a[1]*b[2] - a[2]*b[1];
        nrm[1] += a[2]*b[0] - a[0]*b[2];
        nrm[2] += a[0]*b[1] - a[1]*b[0];
    }
    len = rc_normalize(nrm);
    if (len == 0.0) {
        OBJ_WARN(o, "polygon '%s' has zero area (Radiance never hits it)", o->id);
        return;
    }
    for (i = 0; i < n; i++)
        off += rc_dot(nrm, v + 3*i);
    off /= n;
    for (i = 0; i < n; i++) {
        double d = fabs(rc_dot(nrm, v + 3*i) - off), e[3];
        for (j = 0; j < 3; j++)
            e[j] = v[3*i + j] - v[j];
        if (d > dev)
            dev = d;
        if (sqrt(rc_dot(e, e)) > size)
            size = sqrt(rc_dot(e, e));
    }
    if (dev > 1e-3 * size && dev > FTINY)
        OBJ_WARN(o, "polygon '%s' is badly non-planar: a vertex is %.3g off its plane "
                 "(%.2g%% of its size)", o->id, dev, 100 * dev / size);
}

static void check_sphere(RadCheck *ck, const RadObj *o)
{
    double r;
    if (!want_reals(ck, o, 4))
        return;
    r = o->fargs[3];
    if (fabs(r) <= FTINY)
        OBJ_WARN(o, "%s '%s' has zero radius (Radiance never hits it)",
                 rad_type_name(o->type), o->id);
    else if (r < 0)
        OBJ_WARN(o, "%s '%s' has negative radius %g (Radiance turns it into a %s)",
                 rad_type_name(o->type), o->id, r,
                 o->type == RAD_SPHERE ? "bubble" : "sphere");
}

static int sign_of(double x)
{
    return x > FTINY ? 1 : x < -FTINY ? -1 : 0;
}

static void check_cone(RadCheck *ck, const RadObj *o)
{
    const char *tn = rad_type_name(o->type);
    const double *f = o->fargs;
    double ax[3];
    int cyl = o->type == RAD_CYLINDER || o->type == RAD_TUBE;
    int ring = o->type == RAD_RING, s0, s1;
    if (!want_reals(ck, o, cyl ? 7 : 8))
        return;
    if (cyl) {
        s0 = s1 = sign_of(f[6]);
        if (s0 <= 0) {
            OBJ_WARN(o, "%s '%s' has %s radius %g (illegal radii: Radiance ignores it)",
                     tn, o->id, s0 ? "negative" : "zero", f[6]);
            if (s0 == 0)
                return;
        }
    } else {
        s0 = sign_of(f[6]);
        s1 = sign_of(f[7]);
        if (s0 + s1 == 0 || (ring && (s0 < 0 || s1 < 0
                                      || fabs(fabs(f[7]) - fabs(f[6])) <= FTINY))) {
            OBJ_WARN(o, "%s '%s' has illegal radii %g %g (Radiance ignores it)",
                     tn, o->id, f[6], f[7]);
            return;
        }
        if (s0 < 0 || s1 < 0)
            OBJ_WARN(o, "%s '%s' has a negative radius (Radiance turns it into a %s)",
                     tn, o->id, o->type == RAD_CONE ? "cup" : "cone");
    }
    if (ring) {
        ax[0] = f[3]; ax[1] = f[4]; ax[2] = f[5];
    } else {
        ax[0] = f[3] - f[0]; ax[1] = f[4] - f[1]; ax[2] = f[5] - f[2];
    }
    if (rc_normalize(ax) == 0.0)
        OBJ_WARN(o, "%s '%s' has a zero-length %s (unknown orientation: Radiance "
                 "ignores it)", tn, o->id, ring ? "normal" : "axis");
}

static void check_instance(RadCheck *ck, const RadObj *o)
{
    const char *tn = rad_type_name(o->type), *bad;
    int mesh = o->type == RAD_MESH, n;
    char *path;
    RadXf f, b;
    if (o->nsargs < 1 || o->nfargs != 0) {
        OBJ_ERR(o, "%s '%s' needs a file name and a transform as strings, no reals",
                tn, o->id);
        return;
    }
    n = rad_xf_parse(&f, &b, o->nsargs - 1, o->sargs + 1);
    if (n != o->nsargs - 1)
        OBJ_ERR(o, "%s '%s': bad transform at '%s'", tn, o->id, o->sargs[1 + n]);
    if ((path = rad_find_file(o->sargs[0])) == NULL) {
        OBJ_ERR(o, "%s '%s': cannot find %s '%s' (searched RAYPATH)", tn, o->id,
                mesh ? "mesh file" : "octree", o->sargs[0]);
        return;
    }
    if ((bad = bad_binary(path, mesh)) != NULL)
        OBJ_ERR(o, "%s '%s': %s: %s", tn, o->id, path, bad);
    rc_free(path);
}

/* Strings of patterns, textures and materials that name auxiliary files
** (function files, data, pictures, fonts).  Radiance looks for them along
** RAYPATH at render time; its own library files (rayinit.cal, ...) are
** not installed here, so a missing one is only a warning. */
static int looks_like_file(const char *s)
{
    static const char *ext[] = { ".cal", ".dat", ".pic", ".hdr", ".xml", ".tif",
                                 ".tiff", ".exr", ".fnt", ".txt", ".spd", ".sky" };
    const char *dot = strrchr(s, '.');
    size_t i;
    if (dot == NULL || dot == s)
        return 0;
    for (i = 0; i < sizeof ext / sizeof ext[0]; i++)
        if (strcasecmp(dot, ext[i]) == 0)
            return 1;
    return 0;
}

static void check_aux_files(RadCheck *ck, const RadObj *o)
{
    int i;
    for (i = 0; i < o->nsargs; i++) {
        char *p;
        if (!looks_like_file(o->sargs[i]))
            continue;
        if ((p = rad_find_file(o->sargs[i])) != NULL) {
            rc_free(p);
            continue;
        }
        OBJ_WARN(o, "%s '%s': file '%s' not found along RAYPATH (needed to render%s)",
                 rad_type_name(o->type), o->id, o->sargs[i],
                 strchr(o->sargs[i], '/') || !strstr(o->sargs[i], ".cal")
                 ? "" : "; a Radiance library file?");
    }
}

static void check_object(RadCheck *ck, int32_t i)
{
    const RadScene *sc = ck->sc;
    const RadObj *o = &sc->obj[i];
    switch (o->type) {
    case RAD_POLYGON:
        check_polygon(ck, o);
        break;
    case RAD_SPHERE: case RAD_BUBBLE:
        check_sphere(ck, o);
        break;
    case RAD_CONE: case RAD_CUP: case RAD_CYLINDER: case RAD_TUBE: case RAD_RING:
        check_cone(ck, o);
        break;
    case RAD_SOURCE:
        want_reals(ck, o, 4);
        break;
    case RAD_INSTANCE: case RAD_MESH:
        check_instance(ck, o);
        break;
    default:
        if (rad_is_modifier(o->type))
            check_aux_files(ck, o);
        break;
    }
}

/* ---- materials --------------------------------------------------------- */

/* Does string k of this modifier name another modifier? */
static int string_names_modifier(const RadObj *o, int k)
{
    switch (o->type) {
    case RAD_ALIAS: case RAD_ILLUM: case RAD_MIRROR:
        return k == 0;
    case RAD_MIXFUNC: case RAD_MIXDATA: case RAD_MIXTEXT: case RAD_MIXPICT:
        return k < 2;
    case RAD_ANTIMATTER:
        return 1;
    default:
        return 0;
    }
}

/* Mark every modifier the geometry depends on: modifier chains, and the
** modifiers named by alias, illum, mirror, mixture and antimatter strings. */
static int mark_reached(RadCheck *ck)
{
    const RadScene *sc = ck->sc;
    int32_t *stack, i, top = 0;
    stack = rc_alloc((size_t)(sc->nobj ? sc->nobj : 1) * sizeof(int32_t));
    if (stack == NULL)
        return -1;
    for (i = 0; i < sc->nobj; i++) {
        const RadObj *o = &sc->obj[i];
        if (rad_is_modifier(o->type) || o->mod < 0 || ck->reached[o->mod])
            continue;
        ck->reached[o->mod] = 1;
        stack[top++] = o->mod;
        while (top > 0) {
            int32_t m = stack[--top], k, r;
            const RadObj *mo = &sc->obj[m];
            if (mo->mod >= 0 && !ck->reached[mo->mod]) {
                ck->reached[mo->mod] = 1;
                stack[top++] = mo->mod;
            }
            for (k = 0; k < mo->nsargs; k++) {
                if (!string_names_modifier(mo, k))
                    continue;
                r = rad_lookup_before(sc, mo->sargs[k], m);
                if (r >= 0 && !ck->reached[r]) {
                    ck->reached[r] = 1;
                    stack[top++] = r;
                }
            }
        }
    }
    rc_free(stack);
    return 0;
}

/* Count the surface as a user of its material (spec §6.1.1). */
static void check_material_of(RadCheck *ck, int32_t i)
{
    const RadScene *sc = ck->sc;
    const RadObj *o = &sc->obj[i];
    int32_t m;
    if (rad_is_modifier(o->type) || o->type == RAD_INSTANCE || o->type == RAD_MESH)
        return;
    m = rad_material(sc, i);
    if (m >= 0)
        ck->uses[m]++;
    else if (o->mod == RAD_VOID)
        OBJ_WARN(o, "%s '%s' has modifier void (no material)",
                 rad_type_name(o->type), o->id);
    else
        OBJ_WARN(o, "%s '%s' has no material in its modifier chain",
                 rad_type_name(o->type), o->id);
}

/* Real-argument counts the renderer insists on for common materials
** (it stops with "bad number of arguments" when it first shades one).
** exact = 0: at least `n`. */
static const struct { int type, n, exact; } mat_reals[] = {
    { RAD_PLASTIC, 5, 1 }, { RAD_METAL, 5, 1 }, { RAD_TRANS, 7, 1 },
    { RAD_DIELECTRIC, 5, 1 }, { RAD_INTERFACE, 8, 1 }, { RAD_GLASS, 3, 0 },
    { RAD_LIGHT, 3, 0 }, { RAD_GLOW, 4, 0 }, { RAD_ILLUM, 3, 0 }, { RAD_SPOTLIGHT, 7, 0 },
    { RAD_MIRROR, 3, 0 }, { RAD_PLASTIC2, 6, 0 }, { RAD_METAL2, 6, 0 },
    { RAD_TRANS2, 8, 0 },
};

/* After marking: a used material with bad arguments breaks the render
** (error); an unused one only would (warning). */
static void check_material_args(RadCheck *ck, int32_t i)
{
    const RadObj *o = &ck->sc->obj[i];
    size_t k;
    for (k = 0; k < sizeof mat_reals / sizeof mat_reals[0]; k++) {
        int n = mat_reals[k].n;
        if (mat_reals[k].type != o->type)
            continue;
        if (mat_reals[k].exact ? o->nfargs == n : o->nfargs >= n)
            return;
        rad_check_msg(ck, ck->uses[i] > 0 || ck->reached[i], o->file, o->line,
                      "%s '%s' needs %s%d reals, has %d%s", rad_type_name(o->type), o->id,
                      mat_reals[k].exact ? "" : "at least ", n, o->nfargs,
                      ck->uses[i] > 0 || ck->reached[i] ? "" : " (unused)");
        return;
    }
}

int rad_check(RadCheck *ck, const RadScene *sc)
{
    int32_t i;
    memset(ck, 0, sizeof *ck);
    ck->sc = sc;
    ck->uses = rc_calloc((size_t)(sc->nobj ? sc->nobj : 1), sizeof(int32_t));
    ck->reached = rc_calloc((size_t)(sc->nobj ? sc->nobj : 1), 1);
    if (ck->uses == NULL || ck->reached == NULL)
        return -1;
    for (i = 0; i < sc->nobj; i++) {
        ck->ntype[sc->obj[i].type]++;
        check_object(ck, i);
        check_material_of(ck, i);
    }
    if (mark_reached(ck) < 0)
        return -1;
    for (i = 0; i < sc->nobj; i++)
        check_material_args(ck, i);
    summarize_kinds(ck);
    return ck->oom ? -1 : 0;
}
