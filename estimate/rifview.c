/*
** rifview.c — rad's views and the rpict runs it makes of them.
**
** A view is `name options`, `options` (named by its number), or a
** standard view: X, x, Y, y, Z, z in that order (upper case: the positive
** side), then an optional type letter (v l a h s c), then more options.  A
** standard view looks at the zone's centre from 2 zone sizes away along
** each named axis (0.45 for an interior zone), up along UP (default Z)
** unless it looks along that axis.  A named view without options ends
** the list, as in rad.
**
** Per view: the overture (when the ambient file must be filled first),
** the render at the resolution times the quality multiplier, pfilt back
** down, and the raw file removed (or renamed to RAWFILE).
*/
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "estimate/rifint.h"

#define NULL_DEVICE "/dev/null"

static int up_axis(Rif *r, int *upax)
{
    const char *up = rif_val(r, RV_UP);
    *upax = 0;
    if (up == NULL)
        return 0;
    if (up[0] == '-' || up[0] == '+')
        *upax = 1 - 'X' + (up[1] & ~0x20);
    else
        *upax = 1 - 'X' + (up[0] & ~0x20);
    if (*upax < 1 || *upax > 3)
        return rif_fail(r, RV_UP, "UP wants X, Y or Z, with an optional sign");
    if (up[0] == '-')
        *upax = -*upax;
    return 0;
}

/* The options of a standard view, after its letters (vs: what follows). */
static int standard_view(Rif *r, RcBuf *b, const int pos[3], int type, int upax)
{
    static const char *const vup[7] = { "-vu 0 0 -1", "-vu 0 -1 0", "-vu -1 0 0",
        "-vu 0 0 1", "-vu 1 0 0", "-vu 0 1 0", "-vu 0 0 1" };
    double cent[3], dim[3], mult;
    if (sscanf(rif_val(r, RV_ZONE), "%*s %lf %lf %lf %lf %lf %lf", &cent[0], &dim[0], &cent[1],
               &dim[1], &cent[2], &dim[2]) != 6)
        return rif_fail(r, RV_ZONE, "ZONE wants I or E and six numbers");
    for (int i = 0; i < 3; i++) {
        dim[i] -= cent[i];
        if (dim[i] <= RC_FTINY)
            return rif_fail(r, RV_ZONE, "ZONE '%s' is flat or inside out", rif_val(r, RV_ZONE));
        cent[i] += .5 * dim[i];
    }
    mult = rif_let(r, RV_ZONE) == 'E' ? 2. : .45;
    rc_buf_printf(b, "-vt%c -vp %.3g %.3g %.3g -vd %.3g %.3g %.3g", type,
                  cent[0] + pos[0] * mult * dim[0], cent[1] + pos[1] * mult * dim[1],
                  cent[2] + pos[2] * mult * dim[2], -pos[0] * dim[0], -pos[1] * dim[1],
                  -pos[2] * dim[2]);
    switch (upax) {             /* an up along the view direction is moved */
    case 3: case -3: case 0:
        if (!(pos[0] | pos[1]))
            upax = 2;
        break;
    case 2: case -2:
        if (!(pos[0] | pos[2]))
            upax = 1;
        break;
    case 1: case -1:
        if (!(pos[1] | pos[2]))
            upax = 3;
        break;
    }
    rif_addarg(b, vup[upax + 3]);
    switch (type) {
    case 'v':
        rif_addarg(b, "-vh 45 -vv 45");
        break;
    case 'l': {
        double d = sqrt(dim[0] * dim[0] + dim[1] * dim[1] + dim[2] * dim[2]);
        rc_buf_printf(b, " -vh %.3g -vv %.3g", d, d);
        break;
    }
    case 'c':
        rif_addarg(b, "-vh 180 -vv 90");
        break;
    default:
        rif_addarg(b, "-vh 180 -vv 180");
        break;
    }
    return 0;
}

/* rad's specview: the view options rpict gets for a view value; 1 when
** made, 0 when the value ends the view list (a name alone). */
static int spec_view(Rif *r, const char *vs, RcBuf *b)
{
    int pos[3] = { 0, 0, 0 }, type = 'v', upax;
    static const char axes[3] = { 'X', 'Y', 'Z' };
    if (*vs == '-') {
        rc_buf_puts(b, vs);
        return 1;
    }
    if (up_axis(r, &upax) < 0)
        return -1;
    for (int k = 0; k < 3; k++)
        if (*vs == axes[k] || *vs == (axes[k] | 0x20)) {
            pos[k] = *vs == axes[k] ? 1 : -1;
            vs++;
        }
    if (*vs && strchr("vlahsc", *vs))
        type = *vs++;
    if ((!*vs || isspace((unsigned char)*vs)) && (pos[0] | pos[1] | pos[2])) {
        if (standard_view(r, b, pos, type, upax) < 0)
            return -1;
        rc_buf_puts(b, vs);
        return 1;
    }
    while (!isspace((unsigned char)*vs))    /* a named view: skip the name */
        if (!*vs++)
            return 0;
    if (upax) {
        static const char *const vup[7] = { "-vu 0 0 -1", "-vu 0 -1 0", "-vu -1 0 0",
            "-vu 0 0 1", "-vu 1 0 0", "-vu 0 1 0", "-vu 0 0 1" };
        rc_buf_puts(b, vup[upax + 3]);
        rc_buf_puts(b, vs);
    } else {
        rc_buf_puts(b, vs + 1);
    }
    return 1;
}

/* ---- words ------------------------------------------------------------ */

/* Split a command text into words as /bin/sh would for plain text:
** blanks separate, quotes group, a backslash protects the next character.
** No expansions. */
int rif_split_words(Rif *r, const char *s, int *argc, char ***argv)
{
    size_t n = strlen(s);
    char *buf = rc_arena_alloc(r->arena, n + 1), *w = buf;
    char **v = rc_arena_alloc(r->arena, (n / 2 + 2) * sizeof *v);
    int nw = 0;
    if (buf == NULL || v == NULL)
        return rc_fail(r->err, r->path, 0, "out of memory planning the run");
    while (*s) {
        int in = 0;
        while (isspace((unsigned char)*s))
            s++;
        if (!*s)
            break;
        v[nw++] = w;
        while (*s && (in || !isspace((unsigned char)*s))) {
            if (!in && (*s == '\'' || *s == '"')) {
                in = *s++;
            } else if (in && *s == in) {
                in = 0;
                s++;
            } else if (*s == '\\' && in != '\'' && s[1]
                       && (!in || strchr("\"\\$`", s[1]))) {
                *w++ = s[1];
                s += 2;
            } else {
                *w++ = *s++;
            }
        }
        *w++ = '\0';
    }
    v[nw] = NULL;
    *argc = nw;
    *argv = v;
    return 0;
}

/* ---- runs ------------------------------------------------------------- */

static int add_run(Rif *r, const char *view, int overture, int resume, const char *args,
                   RcBuf *cmd)
{
    EstRif *o = r->out;
    EstRifRun *run;
    if (o->nrun == r->caprun) {             /* doubling: the arena keeps old blocks */
        int cap = r->caprun ? 2 * r->caprun : 8;
        run = rc_arena_alloc(r->arena, (size_t)cap * sizeof *run);
        if (run == NULL)
            return rc_fail(r->err, r->path, 0, "out of memory planning the run");
        if (o->nrun)
            memcpy(run, o->run, (size_t)o->nrun * sizeof *run);
        o->run = run;
        r->caprun = cap;
    }
    run = &o->run[o->nrun];
    memset(run, 0, sizeof *run);
    snprintf(run->name, sizeof run->name, "%s", overture ? "overture" : view);
    snprintf(run->view, sizeof run->view, "%s", view);
    run->overture = overture;
    run->resume = resume;
    if (rif_split_words(r, args ? args : "", &run->argc, &run->argv) < 0
        || rif_step(r, EST_RIF_RPICT, cmd) < 0)
        return -1;
    o->step[o->nstep - 1].run = o->nrun++;
    return 0;
}

typedef struct RunCtx {
    const char *opts, *po;      /* as printed (OPTFILE: " @file") */
    const char *aopts;          /* as rpict reads them */
    char rep[4200], res[96];
    int mult;
} RunCtx;

/* The view's name: its first word, or its number when it starts with '-'. */
static int view_name(Rif *r, const char *mv, int n, char *vs, size_t size)
{
    size_t k = 0;
    if (*mv == '-') {
        snprintf(vs, size, "%d", n + 1);
        return 0;
    }
    while (mv[k] && !isspace((unsigned char)mv[k]))
        k++;
    if (k >= size) {
        int line = r->opt->view == mv ? -1 : rif_nline(r, RV_VIEWS, n);
        return rc_fail(r->err, line < 0 ? NULL : r->path, line < 0 ? 0 : line,
                       "view name '%.*s' longer than %d characters", (int)k, mv, (int)size - 1);
    }
    memcpy(vs, mv, k);
    vs[k] = '\0';
    return 0;
}

/* The rpict runs of one view: a raw file at least as new as the octree
** is continued (-ro); else the overture, if any, then the render. */
static int view_runs(Rif *r, const RunCtx *c, const char *vs, const char *vw, const char *zopt,
                     const char *rawfile)
{
    RcBuf cmd = { 0 }, args = { 0 };
    int rc = -1;
    if (rif_fdate(rawfile) >= r->oct1date) {
        rc_buf_printf(&cmd, "%s%s%s%s%s -ro %s %s", r->c_rpict, c->rep, c->opts, c->po, zopt,
                      rawfile, r->oct1name);
        rc_buf_printf(&args, "%s%s%s%s -ro %s", c->rep, c->aopts, c->po, zopt, rawfile);
        rc = add_run(r, vs, 0, 1, args.s, &cmd);
        goto done;
    }
    if (r->overture) {
        rc_buf_printf(&cmd, "%s%s %s%s%s -x 64 -y 64 -ps 1 %s > %s", r->c_rpict, c->rep, vw,
                      c->opts, c->po, r->oct1name, NULL_DEVICE);
        rc_buf_printf(&args, "%s %s%s%s -x 64 -y 64 -ps 1", c->rep, vw, c->aopts, c->po);
        if (add_run(r, vs, 1, 0, args.s, &cmd) < 0)
            goto done;
        rc_buf_free(&args);
    }
    rc_buf_printf(&cmd, "%s%s %s %s%s%s%s %s > %s", r->c_rpict, c->rep, vw, c->res, c->opts,
                  c->po, zopt, r->oct1name, rawfile);
    rc_buf_printf(&args, "%s %s %s%s%s%s", c->rep, vw, c->res, c->aopts, c->po, zopt);
    rc = add_run(r, vs, 0, 0, args.s, &cmd);
done:
    rc_buf_free(&cmd);
    rc_buf_free(&args);
    return rc;
}

/* After the render: pfilt down to the picture (unless the raw file is
** the picture), then the raw file removed or kept as RAWFILE_view.hdr. */
static int view_finish(Rif *r, const RunCtx *c, const char *vs, const char *rawfile,
                       const char *picfile)
{
    const char *pic = rif_val(r, RV_PICTURE), *raw0 = rif_val(r, RV_RAWFILE);
    RcBuf cmd = { 0 };
    if (raw0 == NULL || strcmp(raw0, pic) != 0) {
        RcBuf pf = { 0 };
        rif_pfilt_opts(r, &pf);
        rc_buf_puts(&pf, "");
        if (c->mult > 1)
            rc_buf_printf(&cmd, "%s%s -x /%d -y /%d %s > %s", r->c_pfilt, pf.s, c->mult, c->mult,
                          rawfile, picfile);
        else
            rc_buf_printf(&cmd, "%s%s %s > %s", r->c_pfilt, pf.s, rawfile, picfile);
        rc_buf_free(&pf);
        if (rif_step(r, EST_RIF_PFILT, &cmd) < 0)
            return -1;
    }
    if (raw0)
        rc_buf_printf(&cmd, "mv %s %s_%s.hdr", rawfile, raw0, vs);
    else
        rc_buf_printf(&cmd, "rm -f %s", rawfile);
    return rif_step(r, EST_RIF_FILE, &cmd);
}

/* One view, unless its picture is already as new as the octree. */
static int one_view(Rif *r, const RunCtx *c, const char *vs, const char *vw)
{
    const char *pic = rif_val(r, RV_PICTURE), *raw0 = rif_val(r, RV_RAWFILE);
    RcBuf picfile = { 0 }, rawfile = { 0 }, zopt = { 0 };
    int rc = 0;
    rc_buf_printf(&picfile, "%s_%s.hdr", pic, vs);
    rc_buf_printf(&rawfile, "%s_%s.unf", raw0 ? raw0 : pic, vs);
    if (rif_val(r, RV_ZFILE))
        rc_buf_printf(&zopt, " -z %s_%s.zbf", rif_val(r, RV_ZFILE), vs);
    rc_buf_puts(&zopt, "");
    if (picfile.oom || rawfile.oom || zopt.oom)
        rc = rc_fail(r->err, r->path, 0, "out of memory planning the run");
    else if (rif_fdate(picfile.s) < r->oct1date)
        rc = view_runs(r, c, vs, vw, zopt.s, rawfile.s) < 0
             || view_finish(r, c, vs, rawfile.s, picfile.s) < 0 ? -1 : 0;
    rc_buf_free(&picfile);
    rc_buf_free(&rawfile);
    rc_buf_free(&zopt);
    return rc;
}

/* rad's matchword: the first word of s1 is the first word of s2. */
static int match_word(const char *s1, const char *s2)
{
    while (isspace((unsigned char)*s1))
        s1++;
    while (isspace((unsigned char)*s2))
        s2++;
    while (*s1 && !isspace((unsigned char)*s1))
        if (*s1++ != *s2++)
            return 0;
    return !*s2 || isspace((unsigned char)*s2);
}

static int is_int(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    s += *s == '-' || *s == '+';
    if (!isdigit((unsigned char)*s))
        return 0;
    while (isdigit((unsigned char)*s))
        s++;
    return *s == '\0';
}

/* View n of the list (or, with rad's -v, the one selected: a number, a
** name in the list, a standard view, or options used as they are): its
** name in vs and its options in vw.  1, 0 when there is none, -1. */
static int get_view(Rif *r, int n, char *vs, size_t size, RcBuf *vw)
{
    const char *sel = r->opt->view, *mv;
    if (sel) {
        if (n)
            return 0;
        if (is_int(sel)) {
            n = atoi(sel) - 1;
        } else if (sel[0] == '-') {
            snprintf(vs, size, "0");
            rc_buf_puts(vw, sel);
            return 1;
        } else {
            if (view_name(r, sel, 0, vs, size) < 0)
                return -1;
            for (int k = 0; (mv = rif_nval(r, RV_VIEWS, k)) != NULL; k++)
                if (match_word(sel, mv))
                    return spec_view(r, mv, vw);
            return spec_view(r, sel, vw);
        }
    }
    if (n < 0 || (mv = rif_nval(r, RV_VIEWS, n)) == NULL)
        return 0;
    if (view_name(r, mv, n, vs, size) < 0)
        return -1;
    return spec_view(r, mv, vw);
}

static int resolution(Rif *r, RunCtx *c)
{
    int xres, yres, n;
    double aspect;
    int q = rif_let(r, RV_QUALITY);
    c->mult = q == 'L' ? 1 : q == 'M' ? 2 : 3;
    n = sscanf(rif_val(r, RV_RESOLUTION), "%d %d %lf", &xres, &yres, &aspect);
    if (n == 3)
        snprintf(c->res, sizeof c->res, "-x %d -y %d -pa %.3f", c->mult * xres, c->mult * yres,
                 aspect);
    else if (n == 1 || n == 2)
        snprintf(c->res, sizeof c->res, "-x %d -y %d", c->mult * xres,
                 c->mult * (n == 1 ? xres : yres));
    else
        return rif_fail(r, RV_RESOLUTION, "RESOLUTION wants x [y [pixel aspect]]");
    return 0;
}

int rif_runs(Rif *r, const char *opts, const char *po)
{
    RunCtx c;
    RcBuf printed = { 0 };
    int rc = 0;
    c.aopts = opts;
    c.po = po;
    c.opts = opts;
    if (rif_val(r, RV_OPTFILE) && strlen(opts) >= 2) {
        /* rad writes the options to that file and passes @file instead;
        ** nothing is written here, the runs keep the options themselves */
        rc_buf_printf(&printed, " @%s", rif_val(r, RV_OPTFILE));
        c.opts = printed.s;
    }
    if (resolution(r, &c) < 0 || rif_report(r, c.rep, sizeof c.rep) < 0) {
        rc_buf_free(&printed);
        return -1;
    }
    for (int n = 0; rc == 0; n++) {
        char vs[64];
        RcBuf vw = { 0 };
        int got = get_view(r, n, vs, sizeof vs, &vw);
        rc_buf_puts(&vw, "");
        if (got <= 0)
            rc = got;
        else if (vw.oom)
            rc = rc_fail(r->err, r->path, 0, "out of memory planning the run");
        else
            rc = one_view(r, &c, vs, vw.s);
        rc_buf_free(&vw);
        if (got == 0)
            break;
    }
    rc_buf_free(&printed);
    return rc < 0 ? -1 : 0;
}
