/*
** study_src.c — what the study looks at: the five built-in models (their
** text generated once) and the fixture scenes found on disk, and how a
** source becomes an octree and a render.
**
** Fixture scenes name other files (chair.oct, chairpart.rad) relative to
** their own directory, so a fixture is read, built, estimated and traced
** with that directory as the current one.
*/
#include "calibrate/study.h"
#include "models/models.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const fixture_names[] = {
    "prims", "chair", "inst", "cmds", "office", "balls", "terrain", NULL
};

/* Where fixture scenes may be, in order (relative to the study's start). */
static const char *const fixture_dirs[] = {
    "test/data/scenes", "../shared/fixtures/scenes", NULL
};

void study_log(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "raycost study: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static int exists(const char *dir, const char *file)
{
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return access(p, R_OK) == 0;
}

/* The view line of a fixture from views.txt next to its scenes dir. */
static int fixture_view(const char *dir, const char *name, char *view, size_t n)
{
    char p[2048], line[512];
    FILE *fp;
    size_t k = strlen(name);
    int found = 0;
    snprintf(p, sizeof p, "%s/../views.txt", dir);
    if (!(fp = fopen(p, "r")))
        return 0;
    while (!found && fgets(line, sizeof line, fp))
        if (!strncmp(line, name, k) && line[k] == ' ') {
            line[strcspn(line, "\r\n")] = 0;
            snprintf(view, n, "%s", line + k + 1);
            found = 1;
        }
    fclose(fp);
    return found;
}

static int add_fixture(const StudyCfg *c, const char *name, StudySrc *s)
{
    char file[64];
    int i;
    snprintf(file, sizeof file, "%s.rad", name);
    for (i = 0; fixture_dirs[i]; i++) {
        char abs[sizeof s->dir];
        const char *d = fixture_dirs[i];
        int len = d[0] != '/' ? snprintf(abs, sizeof abs, "%s/%s", c->cwd, d)
                              : snprintf(abs, sizeof abs, "%s", d);
        if (len >= (int)sizeof abs || !exists(abs, file))
            continue;
        memset(s, 0, sizeof *s);
        snprintf(s->name, sizeof s->name, "%s.rad", name);   /* apart from the models */
        snprintf(s->dir, sizeof s->dir, "%s", abs);
        snprintf(s->file, sizeof s->file, "%s", file);
        if (!fixture_view(abs, name, s->view, sizeof s->view))
            continue;
        return 1;
    }
    return 0;
}

int study_sources(const StudyCfg *c, StudySrc *src, int *nsrc, RcErr *err)
{
    const char *const *nm = mdl_names();
    /* quick: the small fixtures only, so the test stays fast */
    static const char *const quick_fixtures[] = { "prims", "chair", "inst", "cmds", NULL };
    const char *const *fx = c->quick ? quick_fixtures : fixture_names;
    int n = 0;
    for (; *nm && n < STUDY_MAXSRC; nm++) {
        MdlStats ms;
        StudySrc *s = &src[n];
        memset(s, 0, sizeof *s);
        s->is_model = 1;
        snprintf(s->name, sizeof s->name, "%s", *nm);
        if (mdl_stats(*nm, c->scale, 1, &ms, err) < 0 ||
            mdl_generate(*nm, c->scale, 1, &s->text, err) < 0) {
            study_sources_free(src, n + 1);
            return -1;
        }
        snprintf(s->view, sizeof s->view, "%s", ms.view);
        n++;
    }
    for (; *fx && n < STUDY_MAXSRC; fx++)
        if (add_fixture(c, *fx, &src[n]))
            n++;
        else
            study_log("fixture scene %s not found: left out", *fx);
    *nsrc = n;
    return 0;
}

void study_sources_free(StudySrc *src, int nsrc)
{
    int i;
    for (i = 0; i < nsrc; i++)
        rc_buf_free(&src[i].text);
}

int study_enter(const StudyCfg *c, const StudySrc *s, RcErr *err)
{
    (void)c;
    if (!s->is_model && chdir(s->dir) != 0)
        return rc_fail(err, s->dir, 0, "cannot enter the scene's directory");
    return 0;
}

void study_leave(const StudyCfg *c)
{
    if (chdir(c->cwd) != 0)
        study_log("cannot return to %s", c->cwd);
}

static int build_scene(RadScene *sc, int n, OctTree **t, RcErr *err)
{
    OctParams op;
    oct_params_default(&op);
    op.objlim = n;
    op.frozen = 1;
    return oct_build(t, sc, &op, err);     /* owns sc, also on failure */
}

int study_build_text(const char *name, const char *text, size_t len, int n, OctTree **t,
                     RcErr *err)
{
    RadScene *sc = rad_scene_new(NULL);
    *t = NULL;
    if (!sc)
        return rc_fail(err, NULL, 0, "memory limit reached");
    if (rad_read_text(sc, name, ".", text, len, err) < 0) {
        rad_scene_free(sc);
        return -1;
    }
    return build_scene(sc, n, t, err);
}

int study_build(const StudySrc *s, int n, OctTree **t, RcErr *err)
{
    RadScene *sc;
    if (s->is_model)
        return study_build_text(s->name, s->text.s, s->text.len, n, t, err);
    *t = NULL;
    if (!(sc = rad_scene_new(NULL)))
        return rc_fail(err, NULL, 0, "memory limit reached");
    if (rad_read_input(sc, s->file, err) < 0) {
        rad_scene_free(sc);
        return -1;
    }
    return build_scene(sc, n, t, err);
}

int study_render(OctTree *t, const TrcScene *ts, const char *view, int res, int ab, int ad,
                 int nthreads, TrcRenderResult *out, RcErr *err)
{
    TrcShadeParams sp;
    TrcRenderParams rp;
    TrcStage *st;
    TrcImage img = { 0 };
    int rc;
    (void)t;
    memset(&sp, 0, sizeof sp);
    sp.ab = ab;
    sp.ad = ad;
    sp.lr = 7;
    sp.lw = 2e-3;
    memset(&rp, 0, sizeof rp);
    if (cal_view_parse(&rp.view, view, err) < 0)
        return -1;
    rp.xres = rp.yres = res;
    trc_view_resolution(&rp.view, &rp.xres, &rp.yres);
    rp.seed = 1;
    rp.nthreads = nthreads;
    rp.quiet = 1;
    if (!(st = trc_stage_new(ts, &sp, err)))
        return -1;
    rc = trc_render(st, &rp, &img, out, err);
    trc_image_free(&img);
    trc_stage_free(st);
    return rc;
}

void study_view_at(char *out, size_t n, const double vp[3], const double vd[3],
                   const char *rest)
{
    snprintf(out, n, "-vp %.6g %.6g %.6g -vd %.6g %.6g %.6g %s", vp[0], vp[1], vp[2],
             vd[0], vd[1], vd[2], rest);
}
