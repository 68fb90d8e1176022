/*
** rifplan.c — what rad decides from file dates before it renders: which
** files exist, the defaults, the octree cube, whether oconv (and mkillum,
** mkpmap) must run, whether the ambient file is stale.
**
** rad runs with -n here: it prints commands instead of running them, and
** takes the date of a file it would have made to be "now".  The cube comes
** from the octree when that is up to date (getinfo -d: the cube strings of
** its header), else from the scene files' bounding box (getbbox, whose
** %9g printing rounds the box to six digits before rad reads it back).
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "estimate/rifint.h"

time_t rif_fdate(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? st.st_mtime : 0;
}

char *rif_strdup(Rif *r, const char *s)
{
    char *d = rc_arena_strdup(r->arena, s);
    if (d == NULL)
        rc_fail(r->err, r->path, 0, "out of memory planning the run");
    return d;
}

/* Append a command of the given kind to the plan; cmd is emptied. */
int rif_step(Rif *r, int kind, RcBuf *cmd)
{
    EstRif *o = r->out;
    EstRifStep *s;
    char *text = cmd->oom ? NULL : rif_strdup(r, cmd->s ? cmd->s : "");
    rc_buf_free(cmd);
    if (text == NULL)
        return -1;
    if (o->nstep >= RIF_MAXSTEPS)
        return rc_fail(r->err, r->path, 0, "more than %d commands", RIF_MAXSTEPS);
    if (o->nstep == r->capstep) {           /* doubling: the arena keeps old blocks */
        int cap = r->capstep ? 2 * r->capstep : 16;
        s = rc_arena_alloc(r->arena, (size_t)cap * sizeof *s);
        if (s == NULL)
            return rc_fail(r->err, r->path, 0, "out of memory planning the run");
        if (o->nstep)
            memcpy(s, o->step, (size_t)o->nstep * sizeof *s);
        o->step = s;
        r->capstep = cap;
    }
    s = &o->step[o->nstep++];
    s->kind = kind;
    s->run = -1;
    s->command = text;
    return 0;
}

/* rad's nextword: one word, or a quoted string without its quotes. */
static const char *next_word(char *w, size_t n, const char *s)
{
    int quote = 0;
    while (*s == ' ' || (*s >= '\t' && *s <= '\r'))
        s++;
    if (!*s)
        return NULL;
    if (*s == '"' || *s == '\'')
        quote = *s++;
    while (n > 1 && *s && (quote ? *s != quote : !(*s == ' ' || (*s >= '\t' && *s <= '\r')))) {
        *w++ = *s++;
        n--;
    }
    *w = '\0';
    if (quote && *s == quote)
        s++;
    return s;
}

/* Newest date of the files a variable names (a !command counts as 1);
** a file that does not exist is an error at its assignment's line. */
static int check_last(Rif *r, int v, time_t *last)
{
    char w[4096];
    const RifAss *a = r->v[v].parts ? r->v[v].parts : r->v[v].first;
    *last = 0;
    for (; a; a = a->next)
        for (const char *s = a->val; (s = next_word(w, sizeof w, s)) != NULL;) {
            time_t d;
            if (w[0] == '!' || (w[0] == '\\' && w[1] == '!')) {
                if (!*last)
                    *last = 1;
                continue;
            }
            if ((d = rif_fdate(w)) == 0) {
                if (strchr(w, 127))     /* rad's escape mark: a backslash it kept */
                    return rc_fail(r->err, r->path, a->line < 0 ? 0 : a->line,
                                   "%s: a backslash right after '=' stays in the value (as in"
                                   " rad); start the value on the same line", rif_var_name(v));
                if (a->line < 0)
                    return rc_fail(r->err, r->path, 0, "%s file '%s' (set on the command line)"
                                   " not found", rif_var_name(v), w);
                return rc_fail(r->err, r->path, a->line, "%s file '%s' not found",
                               rif_var_name(v), w);
            }
            if (d > *last)
                *last = d;
        }
    return 0;
}

/* The octree name with `pred` before its suffix (t.oct -> t0.oct). */
static const char *new_name(Rif *r, const char *orig, int pred)
{
    size_t n = strlen(orig), suffix = n;
    char *s;
    for (size_t i = 0; i < n; i++)
        if (orig[i] == '.')
            suffix = i;
        else if (orig[i] == '/')
            suffix = n;
    if ((s = rc_arena_alloc(r->arena, n + 2)) == NULL) {
        rc_fail(r->err, r->path, 0, "out of memory planning the run");
        return NULL;
    }
    memcpy(s, orig, suffix);
    s[suffix] = (char)pred;
    memcpy(s + suffix + 1, orig + suffix, n - suffix + 1);
    return s;
}

static int photon_map(Rif *r, int v, const char **name, time_t *date)
{
    char w[4096];
    const char *s = rif_val(r, v);
    if (s == NULL)
        return 0;
    if (!*rif_skip_words(s, 1))
        return rif_fail(r, v, "%s needs a file name and a number of photons", rif_var_name(v));
    rif_first_word(w, sizeof w, s);
    if ((*name = rif_strdup(r, w)) == NULL)
        return -1;
    *date = rif_fdate(w);
    return 0;
}

int rif_check_files(Rif *r)
{
    time_t objdate;
    const char *oct;
    if (rif_val(r, RV_OCTREE) == NULL) {
        RcBuf b = { 0 };
        int bad;
        rc_buf_printf(&b, "%s.oct", r->radname);
        bad = b.oom || rif_set(r, RV_OCTREE, b.s) < 0;
        rc_buf_free(&b);
        if (bad)
            return rc_fail(r->err, r->path, 0, "out of memory planning the run");
    } else if (rif_val(r, RV_OCTREE)[0] == '!') {
        return rif_fail(r, RV_OCTREE, "OCTREE may not be a command");
    }
    oct = rif_val(r, RV_OCTREE);
    r->octreedate = rif_fdate(oct);
    if (rif_val(r, RV_ILLUM)) {          /* mkillum works on two more octrees */
        if ((r->oct0name = new_name(r, oct, '0')) == NULL
            || (r->oct1name = new_name(r, oct, '1')) == NULL)
            return -1;
        r->oct0date = rif_fdate(r->oct0name);
        r->oct1date = rif_fdate(r->oct1name);
    } else {
        r->oct0name = r->oct1name = oct;
    }
    if (check_last(r, RV_SCENE, &r->scenedate) < 0)
        return -1;
    if (r->scenedate) {
        if (check_last(r, RV_OBJECT, &objdate) < 0)
            return -1;
        if (objdate > r->scenedate)
            r->scenedate = objdate;
    }
    if (check_last(r, RV_ILLUM, &r->illumdate) < 0)
        return -1;
    if (!r->octreedate && !r->scenedate && !r->illumdate)
        return rc_fail(r->err, r->path, 0, "no scene: set scene (or illum), or OCTREE to an"
                       " existing octree ('%s' not found)", oct);
    if (photon_map(r, RV_PGMAP, &r->pgmapname, &r->pgmapdate) < 0
        || photon_map(r, RV_PCMAP, &r->pcmapname, &r->pcmapdate) < 0)
        return -1;
    return check_last(r, RV_MATERIAL, &r->matdate);
}

/* ---- the cube --------------------------------------------------------- */

static int read_words(Rif *r, RadScene *sc, const char *list)
{
    int argc;
    char **argv;
    if (list == NULL)
        return 0;
    if (rif_split_words(r, list, &argc, &argv) < 0)
        return -1;
    for (int i = 0; i < argc; i++)
        if (rad_read_input(sc, argv[i], r->err) < 0)
            return -1;
    return 0;
}

/* getbbox -w -h of the scene files (materials read first, as their
** modifiers are needed; they add nothing to the box). */
static int scene_box(Rif *r, double lo[3], double hi[3])
{
    OctTree *t = rc_calloc(1, sizeof *t);
    int32_t first;
    int rc = -1;
    if (t == NULL || (t->scene = rad_scene_new(&r->opt->ro)) == NULL) {
        rc_free(t);
        return rc_fail(r->err, r->path, 0, "out of memory reading the scene");
    }
    for (int k = 0; k < 3; k++) {
        lo[k] = RC_FHUGE;
        hi[k] = -RC_FHUGE;
    }
    if (read_words(r, t->scene, rif_val(r, RV_MATERIAL)) < 0)
        goto done;
    first = t->scene->nobj;
    if (read_words(r, t->scene, rif_val(r, RV_SCENE) ? rif_val(r, RV_SCENE)
                                                     : rif_val(r, RV_ILLUM)) < 0)
        goto done;
    for (int32_t i = first; i < t->scene->nobj; i++) {
        double a[3], b[3];
        int got = oct_object_bbox(t, i, a, b, r->err);
        if (got < 0)
            goto done;
        for (int k = 0; got && k < 3; k++) {
            if (a[k] < lo[k]) lo[k] = a[k];
            if (b[k] > hi[k]) hi[k] = b[k];
        }
    }
    rc = 0;
done:
    oct_free(t);
    return rc;
}

static int cube_from_scene(Rif *r)
{
    double lo[3], hi[3], size = 0;
    char text[256];
    if (scene_box(r, lo, hi) < 0)
        return -1;
    /* rad reads getbbox's printed figures, not the doubles */
    snprintf(text, sizeof text, "%9g %9g %9g %9g %9g %9g", lo[0], hi[0], lo[1], hi[1],
             lo[2], hi[2]);
    if (sscanf(text, "%lf %lf %lf %lf %lf %lf", &lo[0], &hi[0], &lo[1], &hi[1], &lo[2],
               &hi[2]) != 6)
        return rc_fail(r->err, r->path, 0, "cannot read the scene's bounding box");
    for (int k = 0; k < 3; k++)
        if (hi[k] - lo[k] > size)
            size = hi[k] - lo[k];
    for (int k = 0; k < 3; k++)
        r->cube_org[k] = (hi[k] + lo[k] - size) * .5;
    r->cube_size = size;
    r->cube_from = EST_RIF_CUBE_SCENE;
    r->have_cube = size > RC_FTINY;     /* rad asks again while it is empty */
    return 0;
}

static int cube_from_octree(Rif *r)
{
    OctTree *t = NULL;
    if (rif_oconv(r) < 0)
        return -1;
    if (oct_read(&t, r->oct1name, 0, &r->opt->ro, r->err) < 0)
        return -1;
    for (int k = 0; k < 3; k++)
        r->cube_org[k] = strtod(t->cubestr[k], NULL);
    r->cube_size = strtod(t->cubestr[3], NULL);
    oct_free(t);
    r->cube_from = EST_RIF_CUBE_OCTREE;
    r->have_cube = r->cube_size > RC_FTINY;
    return 0;
}

int rif_cube(Rif *r, double org[3], double *size)
{
    time_t newest = r->scenedate > r->illumdate ? r->scenedate : r->illumdate;
    if (!r->have_cube
        && (rif_fdate(r->oct1name) < newest ? cube_from_scene(r) : cube_from_octree(r)) < 0)
        return -1;
    memcpy(org, r->cube_org, sizeof r->cube_org);
    *size = r->cube_size;
    return 0;
}

/* ---- defaults ------------------------------------------------------------ */

int rif_defaults(Rif *r)
{
    static const struct { int v; const char *val; } fixed[] = {
        { RV_INDIRECT, "0" }, { RV_QUALITY, "L" }, { RV_RESOLUTION, "512" },
        { RV_PICTURE, NULL }, { RV_VIEWS, "X" }, { RV_DETAIL, "M" },
        { RV_PENUMBRAS, "F" }, { RV_VARIABILITY, "L" },
    };
    double org[3], lim[3], size;
    char buf[256];
    if (rif_val(r, RV_ZONE) == NULL) {
        if (rif_cube(r, org, &size) < 0)
            return -1;
        snprintf(buf, sizeof buf, "E %g %g %g %g %g %g", org[0], org[0] + size, org[1],
                 org[1] + size, org[2], org[2] + size);
        if (rif_set(r, RV_ZONE, buf) < 0)
            return -1;
    }
    if (rif_val(r, RV_EYESEP) == NULL) {
        if (sscanf(rif_val(r, RV_ZONE), "%*s %lf %lf %lf %lf %lf %lf", &org[0], &lim[0],
                   &org[1], &lim[1], &org[2], &lim[2]) != 6)
            return rif_fail(r, RV_ZONE, "ZONE wants I or E and six numbers, xmin xmax ymin"
                            " ymax zmin zmax");
        snprintf(buf, sizeof buf, "%f",
                 0.01 * (lim[0] - org[0] + lim[1] - org[1] + lim[2] - org[2]));
        if (rif_set(r, RV_EYESEP, buf) < 0)
            return -1;
    }
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
        if (rif_val(r, fixed[i].v) == NULL
            && rif_set(r, fixed[i].v, fixed[i].val ? fixed[i].val : r->radname) < 0)
            return -1;
    return 0;
}

/* ---- oconv, mkillum, mkpmap, the ambient file ---------------------------- */

/* A program variable (oconv=, mkillum=, ...): a value not starting with
** '-' names the program first.  Its options go to *opts as " opts". */
static int program_opts(Rif *r, int v, const char **prog, RcBuf *opts)
{
    const char *s = rif_val(r, v);
    char w[4096];
    if (s == NULL)
        return 0;
    if (s[0] != '-') {
        rif_first_word(w, sizeof w, s);
        if ((*prog = rif_strdup(r, w)) == NULL)
            return -1;
        rif_addarg(opts, rif_skip_words(s, 1));
    } else {
        rif_addarg(opts, s);
    }
    return 0;
}

static int run_mkillum(Rif *r, const char *ocopts, time_t now)
{
    const char *oct = rif_val(r, RV_OCTREE), *illum = rif_val(r, RV_ILLUM);
    const char *mat = rif_val(r, RV_MATERIAL), *tmp = "ilXXXXXX";
    RcBuf c = { 0 }, mo = { 0 };
    if (r->oct0date < r->scenedate || r->oct0date < r->illumdate) {
        if (r->octreedate)
            rc_buf_printf(&c, "%s%s -i %s %s > %s", r->c_oconv, ocopts, oct, illum, r->oct0name);
        else if (mat)
            rc_buf_printf(&c, "%s%s %s %s > %s", r->c_oconv, ocopts, mat, illum, r->oct0name);
        else
            rc_buf_printf(&c, "%s%s %s > %s", r->c_oconv, ocopts, illum, r->oct0name);
        if (rif_step(r, EST_RIF_OCONV, &c) < 0)
            return -1;
        r->oct0date = now;
        if (r->oct0date < r->octreedate)
            r->oct0date = r->octreedate;
        if (r->oct0date < r->illumdate)
            r->oct0date = r->illumdate;
    }
    if (program_opts(r, RV_MKILLUM, &r->c_mkillum, &mo) < 0)
        return -1;
    /* rad's mktemp name differs per run; the template stands for it */
    rc_buf_printf(&c, "%s%s %s \"<\" %s > %s", r->c_mkillum, mo.s ? mo.s : "", r->oct0name,
                  illum, tmp);
    rc_buf_free(&mo);
    if (rif_step(r, EST_RIF_MKILLUM, &c) < 0)
        return -1;
    rc_buf_printf(&c, "rm -f %s", r->oct0name);
    if (rif_step(r, EST_RIF_FILE, &c) < 0)
        return -1;
    if (r->octreedate)
        rc_buf_printf(&c, "%s%s -f -i %s %s > %s", r->c_oconv, ocopts, oct, tmp, r->oct1name);
    else if (mat)
        rc_buf_printf(&c, "%s%s -f %s %s > %s", r->c_oconv, ocopts, mat, tmp, r->oct1name);
    else
        rc_buf_printf(&c, "%s%s -f %s > %s", r->c_oconv, ocopts, tmp, r->oct1name);
    if (rif_step(r, EST_RIF_OCONV, &c) < 0)
        return -1;
    rc_buf_printf(&c, "rm -f %s", tmp);
    if (rif_step(r, EST_RIF_FILE, &c) < 0)
        return -1;
    r->oct1date = now > r->oct0date ? now : r->oct0date;
    return 0;
}

int rif_oconv(Rif *r)
{
    RcBuf oo = { 0 }, c = { 0 };
    const char *mat = rif_val(r, RV_MATERIAL);
    time_t now = time(NULL);
    int rc = -1;
    if (program_opts(r, RV_OCONV, &r->c_oconv, &oo) < 0)
        return -1;
    if (r->octreedate < r->scenedate) {
        if (mat)
            rc_buf_printf(&c, "%s%s %s %s > %s", r->c_oconv, oo.s ? oo.s : "", mat,
                          rif_val(r, RV_SCENE), rif_val(r, RV_OCTREE));
        else
            rc_buf_printf(&c, "%s%s %s > %s", r->c_oconv, oo.s ? oo.s : "",
                          rif_val(r, RV_SCENE), rif_val(r, RV_OCTREE));
        if (rif_step(r, EST_RIF_OCONV, &c) < 0)
            goto done;
        r->octreedate = now > r->scenedate ? now : r->scenedate;
    }
    if (r->oct1name == rif_val(r, RV_OCTREE))
        r->oct1date = r->octreedate > r->matdate ? r->octreedate : r->matdate;
    if (r->oct1date >= r->octreedate && r->oct1date >= r->matdate
        && r->oct1date >= r->illumdate)
        rc = 0;
    else
        rc = run_mkillum(r, oo.s ? oo.s : "", now);
done:
    rc_buf_free(&oo);
    return rc;
}

/* " -t N [-e file]" from REPORT (minutes [error file]). */
int rif_report(Rif *r, char *rep, size_t n)
{
    char file[4096];
    double minutes;
    int got;
    rep[0] = '\0';
    if (rif_val(r, RV_REPORT) == NULL)
        return 0;
    got = sscanf(rif_val(r, RV_REPORT), "%lf %4095s", &minutes, file);
    if (got == 2)
        snprintf(rep, n, " -t %d -e %s", (int)(minutes * 60), file);
    else if (got == 1)
        snprintf(rep, n, " -t %d", (int)(minutes * 60));
    else
        return rif_fail(r, RV_REPORT, "REPORT wants minutes [error file]");
    return 0;
}

static int map_opt(Rif *r, RcBuf *c, const char *flag, int v)
{
    size_t at;
    const char *s;
    rif_addarg(c, flag);
    at = c->len;
    rif_addarg(c, rif_val(r, v));
    if (c->oom)
        return -1;
    s = rif_skip_words(c->s + at, 1);   /* file and photon count; no bandwidth */
    while (*s && *s != ' ' && !(*s >= '\t' && *s <= '\r'))
        s++;
    c->len = (size_t)(s - c->s);
    c->s[c->len] = '\0';
    return 0;
}

int rif_mkpmap(Rif *r)
{
    int pg = r->pgmapname && r->pgmapdate < r->oct1date;
    int pc = r->pcmapname && r->pcmapdate < r->oct1date;
    char rep[4200];
    RcBuf c = { 0 };
    time_t now;
    if (!pg && !pc)
        return 0;
    if (program_opts(r, RV_MKPMAP, &r->c_mkpmap, &c) < 0)
        return -1;
    {
        RcBuf full = { 0 };
        rc_buf_puts(&full, r->c_mkpmap);
        if (c.s)
            rc_buf_puts(&full, c.s);
        rc_buf_free(&c);
        c = full;
    }
    rif_addarg(&c, "-fo+");
    if (rif_report(r, rep, sizeof rep) < 0) {
        rc_buf_free(&c);
        return -1;
    }
    rc_buf_puts(&c, rep);
    if ((pg && map_opt(r, &c, "-apg", RV_PGMAP) < 0) || (pc && map_opt(r, &c, "-apc", RV_PCMAP) < 0)) {
        rc_buf_free(&c);
        return rc_fail(r->err, r->path, 0, "out of memory planning the run");
    }
    rif_addarg(&c, r->oct1name);
    if (rif_step(r, EST_RIF_MKPMAP, &c) < 0)
        return -1;
    now = time(NULL);
    if (r->pgmapname)
        r->pgmapdate = now;
    if (r->pcmapname)
        r->pcmapdate = now;
    r->oct1date = now;
    return 0;
}

int rif_ambfile(Rif *r)
{
    const char *amb = rif_val(r, RV_AMBFILE);
    time_t d;
    RcBuf c = { 0 };
    if (amb == NULL || (d = rif_fdate(amb)) == 0 || r->oct1date <= d)
        return 0;
    rc_buf_printf(&c, "rm -f %s", amb);
    return rif_step(r, EST_RIF_FILE, &c);
}
