/*
** rif.c — rad's control files: a .rif becomes the commands `rad -n`
** would run, in rad's order (Radiance's src/util/rad.c main()): read and
** check the variables, check the files and their dates, fill in the
** defaults (the zone from the octree cube), print the variables (-e),
** oconv/mkillum/mkpmap when out of date, the stale ambient file removed,
** then per view the rpict runs, pfilt and the raw file's removal.
*/
#include <string.h>

#include "estimate/rifint.h"

void est_rif_free(EstRif *r)
{
    if (r == NULL)
        return;
    rc_arena_free(r->arena);
    memset(r, 0, sizeof *r);
}

/* The .rif's name without its suffix (the default octree and picture). */
static char *root_name(Rif *r)
{
    char *s = rif_strdup(r, r->path), *dot = NULL, *dir = s;
    if (s == NULL)
        return NULL;
    for (char *p = s; *p; p++)
        if (*p == '/')
            dir = p;
        else if (*p == '.')
            dot = p;
    if (dot && dot > dir)
        *dot = '\0';
    return s;
}

static int plan(Rif *r, RcErr *err)
{
    RcBuf op = { 0 }, po = { 0 }, vars = { 0 };
    int rc = -1;
    if (rif_load(r, err) < 0 || rif_check(r, err) < 0 || rif_check_files(r) < 0
        || rif_defaults(r) < 0)
        return -1;
    r->out->nstep_early = r->out->nstep;
    if (rif_print_vars(r, &vars) < 0 || (r->out->vars = rif_strdup(r, vars.s ? vars.s : "")) == NULL)
        goto done;
    if (rif_oconv(r) < 0 || rif_mkpmap(r) < 0 || rif_ambfile(r) < 0)
        goto done;
    if (rif_render_opts(r, &op, &po) < 0)
        goto done;
    rc_buf_puts(&op, "");
    rc_buf_puts(&po, "");
    if (op.oom || po.oom) {
        rc_fail(err, r->path, 0, "out of memory planning the run");
        goto done;
    }
    rc = rif_runs(r, op.s, po.s);
done:
    rc_buf_free(&op);
    rc_buf_free(&po);
    rc_buf_free(&vars);
    return rc;
}

int est_rif_read(const char *path, const EstRifOptions *o, EstRif *out, RcErr *err)
{
    static const EstRifOptions none = { 0, NULL, { 0, 0, 0 }, NULL };
    Rif r;
    memset(out, 0, sizeof *out);
    memset(&r, 0, sizeof r);
    if ((out->arena = r.arena = rc_arena_new()) == NULL)
        return rc_fail(err, path, 0, "out of memory reading the control file");
    r.path = path;
    r.opt = o ? o : &none;
    r.err = err;
    r.out = out;
    r.c_oconv = "oconv";
    r.c_mkillum = "mkillum";
    r.c_mkpmap = "mkpmap";
    r.c_rpict = "rpict";
    r.c_pfilt = "pfilt";
    if ((r.radname = root_name(&r)) == NULL || plan(&r, err) < 0) {
        est_rif_free(out);
        return -1;
    }
    out->octree = (char *)r.oct1name;
    out->rpict = (char *)r.c_rpict;
    out->cube_from = r.cube_from;
    memcpy(out->cube_org, r.cube_org, sizeof r.cube_org);
    out->cube_size = r.cube_size;
    return 0;
}

void est_rif_print(const EstRif *r, int vars, RcBuf *b)
{
    for (int i = 0; i < r->nstep; i++) {
        if (vars && i == r->nstep_early)
            rc_buf_puts(b, r->vars);
        rc_buf_printf(b, "\t%s\n", r->step[i].command);
    }
    if (vars && r->nstep_early == r->nstep)
        rc_buf_puts(b, r->vars);
}
