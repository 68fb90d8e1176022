/* t_models.c — the five built-in models: they generate, read back through
** rad/ with the counts their header states and no warnings, every
** surface is valid geometry, they are deterministic for a seed, at -s 1
** within 2 % of the paper's object counts, and -s scales them. */
#include "test/tst.h"
#include "models/models.h"
#include "rad/rad.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parse "# raycost model NAME: N surfaces, M objects" (first line). */
static int header_counts(const char *text, long *ns, long *no)
{
    char name[64];
    return sscanf(text, "# raycost model %63[^:]: %ld surfaces, %ld objects", name, ns, no) == 3;
}

static int gen(Tst *t, const char *name, double s, unsigned seed, RcBuf *b)
{
    RcErr err = { 0 };
    char msg[1600];
    memset(b, 0, sizeof *b);
    if (mdl_generate(name, s, seed, b, &err) < 0) {
        FAILF("%s -s %g: %s", name, s, rc_err_text(&err, msg, sizeof msg));
        rc_buf_free(b);
        return -1;
    }
    return 0;
}

/* Read the text back; check counts against the header, prepare every
** surface (must be usable geometry) and count warnings. */
static void read_back(Tst *t, const char *name, const RcBuf *b)
{
    RadScene *sc = rad_scene_new(NULL);
    RcErr err = { 0 };
    char msg[1600];
    long ns = -1, no = -1, nsurf = 0, nlight = 0, warn0 = rc_nwarnings;
    int32_t i;
    int kinds[RAD_NTYPES] = { 0 };
    CHECK(header_counts(b->s, &ns, &no));
    CHECK(strstr(b->s, "\n# view: -vp ") != NULL);
    if (rad_read_text(sc, name, NULL, b->s, b->len, &err) < 0) {
        FAILF("%s: %s", name, rc_err_text(&err, msg, sizeof msg));
        rad_scene_free(sc);
        return;
    }
    CHECK_EQ_INT(sc->nobj, no);
    for (i = 0; i < sc->nobj; i++) {
        int ty = sc->obj[i].type;
        kinds[ty]++;
        if (!rad_in_tree(ty))
            continue;
        nsurf++;
        if (rad_prepare(sc, i, &err) != 1) {
            FAILF("%s: object %d (%s) rejected", name, (int)i, sc->obj[i].id);
            break;
        }
        if (sc->obj[i].mod == RAD_VOID) {
            FAILF("%s: surface %s has no material", name, sc->obj[i].id);
            break;
        }
        if (sc->obj[rad_material(sc, i)].type == RAD_LIGHT)
            nlight++;
    }
    CHECK_EQ_INT(nsurf, ns);
    CHECK_EQ_INT(rc_nwarnings - warn0, 0);
    CHECK(nlight > 0);                      /* every model is lit */
    CHECK(kinds[RAD_PLASTIC] > 0);
    tst_note(t, "%s: %ld surfaces (%ld light), %ld objects", name, ns, nlight, no);
    rad_scene_free(sc);
}

TEST(models_read_back)
{
    const char *const *n;
    for (n = mdl_names(); *n; n++) {
        RcBuf b;
        if (gen(t, *n, 1, 1, &b) == 0)
            read_back(t, *n, &b);
        rc_buf_free(&b);
    }
}

TEST(models_paper_counts)
{
    const char *const *n;
    int k = 0;
    for (n = mdl_names(); *n; n++, k++) {
        MdlStats st;
        RcErr err = { 0 };
        long paper = mdl_paper_count(*n);
        CHECK(mdl_stats(*n, 1, 1, &st, &err) == 0);
        if (fabs(st.nsurf - (double)paper) > 0.02 * paper)
            FAILF("%s: %ld surfaces, paper %ld (more than 2 %% off)", *n, st.nsurf, paper);
    }
    CHECK_EQ_INT(k, 5);
    /* the paper's Fig. 2 */
    CHECK_EQ_INT(mdl_paper_count("office"), 10929);
    CHECK_EQ_INT(mdl_paper_count("conference"), 23177);
    CHECK_EQ_INT(mdl_paper_count("crate"), 12668);
    CHECK_EQ_INT(mdl_paper_count("balls"), 7385);
    CHECK_EQ_INT(mdl_paper_count("teapot"), 6420);
    CHECK_EQ_INT(mdl_paper_count("nosuch"), -1);
}

TEST(models_deterministic)
{
    const char *const *n;
    for (n = mdl_names(); *n; n++) {
        RcBuf a, b;
        if (gen(t, *n, 1, 7, &a) == 0 && gen(t, *n, 1, 7, &b) == 0)
            if (a.len != b.len || memcmp(a.s, b.s, a.len))
                FAILF("%s: two runs with seed 7 differ", *n);
        rc_buf_free(&a);
        rc_buf_free(&b);
    }
}

TEST(models_seeds_differ)
{
    static const char *const random[] = { "office", "conference", "crate" };
    static const char *const fixed[] = { "balls", "teapot" };
    size_t i;
    for (i = 0; i < 3; i++) {
        RcBuf a, b;
        if (gen(t, random[i], 1, 1, &a) == 0 && gen(t, random[i], 1, 2, &b) == 0) {
            const char *ba = strchr(a.s, '\n'), *bb = strchr(b.s, '\n');
            /* the geometry differs, the header's counts do not */
            CHECK(a.len != b.len || memcmp(a.s, b.s, a.len) != 0);
            CHECK(ba - a.s == bb - b.s && !memcmp(a.s, b.s, ba - a.s));
        }
        rc_buf_free(&a);
        rc_buf_free(&b);
    }
    for (i = 0; i < 2; i++) {     /* no randomness: the seed only shows in the header */
        RcBuf a, b;
        if (gen(t, fixed[i], 1, 1, &a) == 0 && gen(t, fixed[i], 1, 2, &b) == 0) {
            const char *ba = strstr(a.s, "\n# view"), *bb = strstr(b.s, "\n# view");
            CHECK(ba && bb && !strcmp(ba, bb));
        }
        rc_buf_free(&a);
        rc_buf_free(&b);
    }
}

TEST(models_scale)
{
    const char *const *n;
    static const double s[] = { 0.25, 0.5, 2 };
    for (n = mdl_names(); *n; n++) {
        size_t i;
        long base = 0;
        for (i = 0; i < 3; i++) {
            MdlStats st;
            RcErr err = { 0 };
            double want;
            if (mdl_stats(*n, s[i], 1, &st, &err) < 0) {
                FAILF("%s -s %g fails", *n, s[i]);
                continue;
            }
            want = s[i] * mdl_paper_count(*n);
            if (fabs(st.nsurf - want) > 0.15 * want)
                FAILF("%s -s %g: %ld surfaces, want about %.0f", *n, s[i], st.nsurf, want);
            if (st.nsurf <= base)
                FAILF("%s: -s %g does not add detail", *n, s[i]);
            base = st.nsurf;
        }
    }
}

TEST(models_scaled_read_back)
{
    static const char *const names[] = { "office", "conference", "crate", "balls", "teapot" };
    size_t i;
    for (i = 0; i < 5; i++) {
        RcBuf b;
        if (gen(t, names[i], i & 1 ? 0.3 : 1.7, 3, &b) == 0)
            read_back(t, names[i], &b);
        rc_buf_free(&b);
    }
}

TEST(models_errors)
{
    RcBuf b = { 0 };
    RcErr err = { 0 };
    CHECK(mdl_generate("nosuch", 1, 1, &b, &err) < 0 && strstr(err.msg, "unknown model"));
    CHECK(mdl_generate("office", 0, 1, &b, &err) < 0 && strstr(err.msg, "out of range"));
    CHECK(mdl_generate("office", 1e9, 1, &b, &err) < 0);
    CHECK(mdl_generate("office", NAN, 1, &b, &err) < 0);
    CHECK(b.len == 0);
    rc_buf_free(&b);
}

TEST(models_cli)
{
    char cmd[1024], *out = NULL, *err = NULL;
    size_t len = 0;
    const char *tmp = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "%s model -l", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) == 0);
    CHECK(out && strstr(out, "office") && strstr(out, "10929") && strstr(out, "teapot"));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "%s model office --view", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) == 0);
    CHECK(out && !strcmp(out, "-vp 1 1 1.6 -vd 1 0.75 -0.1 -vu 0 0 1 -vh 70 -vv 55\n"));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "%s model balls -s 0.5 --seed 3 -o %s/b.rad && head -1 %s/b.rad",
             tst_raycost(), tmp, tmp);
    CHECK(tst_run(cmd, &out, &len, &err) == 0);
    CHECK(out && !strncmp(out, "# raycost model balls: ", 23));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "%s model teapot | head -1", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) == 0);
    CHECK(out && strstr(out, "surfaces"));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "%s model nosuch", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) != 0);
    CHECK(err && strstr(err, "unknown model"));
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "%s model office -s abc", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) == 2);
    free(out); free(err); out = err = NULL;
    snprintf(cmd, sizeof cmd, "%s model -h", tst_raycost());
    CHECK(tst_run(cmd, &out, &len, &err) == 0);
    CHECK(out && strstr(out, "usage: raycost model"));
    free(out); free(err);
}

/* Extend box lo/hi by the geometry of object o (rough: enough for a
** sanity check of scale and view). */
static void grow_box(const RadObj *o, double lo[3], double hi[3])
{
    int i, j, np = 0;
    double r = 0;
    switch (o->type) {
    case RAD_POLYGON: np = o->nfargs / 3; break;
    case RAD_SPHERE:  np = 1; r = o->fargs[3]; break;
    case RAD_CYLINDER: np = 2; r = o->fargs[6]; break;
    case RAD_CONE:    np = 2; r = fmax(o->fargs[6], o->fargs[7]); break;
    case RAD_RING:    np = 1; r = o->fargs[7]; break;
    default: return;
    }
    for (i = 0; i < np; i++)
        for (j = 0; j < 3; j++) {
            double v = o->fargs[3 * i + j];
            if (v - r < lo[j]) lo[j] = v - r;
            if (v + r > hi[j]) hi[j] = v + r;
        }
}

TEST(models_scale_and_view)
{
    const char *const *n;
    for (n = mdl_names(); *n; n++) {
        RcBuf b;
        RadScene *sc;
        RcErr err = { 0 };
        double lo[3] = { 1e30, 1e30, 1e30 }, hi[3] = { -1e30, -1e30, -1e30 };
        double vp[3], vd[3], t0 = 0, t1 = 1e30, size = 0;
        const char *v;
        int32_t i;
        int j, room = !strcmp(*n, "office") || !strcmp(*n, "conference");
        if (gen(t, *n, 1, 1, &b) < 0)
            continue;
        v = strstr(b.s, "# view: ");
        CHECK(v && sscanf(v, "# view: -vp %lf %lf %lf -vd %lf %lf %lf", &vp[0], &vp[1], &vp[2],
                          &vd[0], &vd[1], &vd[2]) == 6);
        sc = rad_scene_new(NULL);
        if (rad_read_text(sc, *n, NULL, b.s, b.len, &err) == 0)
            for (i = 0; i < sc->nobj; i++)
                grow_box(&sc->obj[i], lo, hi);
        for (j = 0; j < 3; j++) {
            size = fmax(size, hi[j] - lo[j]);
            if (room && (vp[j] <= lo[j] || vp[j] >= hi[j]))
                FAILF("%s: the view point is outside the room", *n);
            if (vd[j] != 0) {       /* slab test: the view's central ray meets the scene */
                double a = (lo[j] - vp[j]) / vd[j], c = (hi[j] - vp[j]) / vd[j];
                t0 = fmax(t0, fmin(a, c));
                t1 = fmin(t1, fmax(a, c));
            } else if (vp[j] < lo[j] || vp[j] > hi[j]) {
                t1 = -1;
            }
        }
        if (!(size > 1 && size < 100))      /* metres: a room, a crate, a teapot */
            FAILF("%s: %g m across", *n, size);
        if (!(t0 <= t1))
            FAILF("%s: the default view looks past the scene", *n);
        if (!strcmp(*n, "teapot") && !(size < 3))
            FAILF("teapot scene %g m across", size);
        tst_note(t, "%s: %.2f x %.2f x %.2f m", *n, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
        rad_scene_free(sc);
        rc_buf_free(&b);
    }
}
