/*
** study_fig4.c — the paper's figure 4: rays against the number of light
** sources, and rays against the fraction of the balls that turn
** specular or mixed.
**
** Lights: the crate model with its own lights taken out and k = 1..8
** small light spheres put on a circle above the view point.  Materials:
** the balls model with a fraction f of the flake's spheres given a mirror
** ("specular") or a plastic with a 10 % mirror component ("mixed"); the
** same spheres are chosen for every f (a fixed hash of the record), so
** the fractions are nested.
*/
#include "calibrate/study.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define PI 3.14159265358979323846
#define MAXLIGHTS 8
#define MAXFRAC 21

static const StudySrc *find(const StudySrc *src, int nsrc, const char *name)
{
    int i;
    for (i = 0; i < nsrc; i++)
        if (src[i].is_model && !strcmp(src[i].name, name))
            return &src[i];
    return NULL;
}

/* Light materials seen so far (they precede their surfaces). */
typedef struct Lights {
    char name[16][64];
    int  n;
} Lights;

static const char *drop_lights(void *ctx, long idx, const char *mod, const char *type,
                               const char *id)
{
    Lights *l = ctx;
    int i;
    (void)idx;
    if (!strcmp(type, "light") || !strcmp(type, "illum") || !strcmp(type, "glow") ||
        !strcmp(type, "spotlight")) {
        if (l->n < 16)
            snprintf(l->name[l->n++], sizeof l->name[0], "%s", id);
        return NULL;
    }
    for (i = 0; i < l->n; i++)
        if (!strcmp(mod, l->name[i]))
            return NULL;
    return mod;
}

/* Render scene text at -ab 1; rays (all, shadow) and sources found. */
static int render_text(const StudyCfg *c, const char *name, const RcBuf *txt, const char *view,
                       double *rays, double *shadow, int *nsrc, double *cpu, RcErr *err)
{
    OctTree *t = NULL;
    TrcScene *ts = NULL;
    TrcRenderResult res;
    TrcShadeParams sp = { 1, c->f4_ad, 7, 2e-3 };
    TrcStage *st = NULL;
    int k, rc = -1;
    if (study_build_text(name, txt->s, txt->len, 6, &t, err) < 0)
        goto done;
    if (!(ts = trc_scene_new(t, err)) || !(st = trc_stage_new(ts, &sp, err)))
        goto done;
    *nsrc = trc_stage_nsources(st);
    if (study_render(t, ts, view, c->f4_res, 1, c->f4_ad, c->nthreads, &res, err) < 0)
        goto done;
    *rays = 0;
    for (k = 0; k < TRC_NKINDS; k++)
        *rays += (double)res.cnt.k[k].rays;
    *shadow = (double)res.cnt.k[TRC_K_SHADOW].rays;
    *cpu = res.cpu;
    rc = 0;
done:
    trc_stage_free(st);
    trc_scene_free(ts);
    oct_free(t);
    return rc;
}

static int parse_vp(const char *view, double vp[3], double vd[3])
{
    const char *p = strstr(view, "-vp "), *d = strstr(view, "-vd ");
    return p && d && sscanf(p + 4, "%lf %lf %lf", &vp[0], &vp[1], &vp[2]) == 3 &&
           sscanf(d + 4, "%lf %lf %lf", &vd[0], &vd[1], &vd[2]) == 3;
}

static int fig_lights(const StudyCfg *c, const StudySrc *s, RcBuf *md, RcErr *err)
{
    Lights l = { .n = 0 };
    RcBuf base = { 0 };
    double x[MAXLIGHTS], y[MAXLIGHTS], ysh[MAXLIGHTS], vp[3], vd[3], a, b, r2;
    CalSeries ser[2];
    char path[2048];
    int k, rc = -1;
    if (!parse_vp(s->view, vp, vd))
        return rc_fail(err, NULL, 0, "study: no -vp/-vd in the %s view", s->name);
    if (study_edit_text(s->text.s, s->text.len, drop_lights, &l, &base, err) < 0)
        goto done;
    rc_buf_puts(&base, "\nvoid light study_lamp\n0\n0\n3 30 30 30\n");
    rc_buf_printf(md, "\n### Rays against light sources (model %s, own lights removed, "
                      "%dx%d -ab 1 -ad %d)\n\n| lights | sources found | rays | shadow rays | CPU s |\n"
                      "|---:|---:|---:|---:|---:|\n", s->name, c->f4_res, c->f4_res, c->f4_ad);
    for (k = 1; k <= MAXLIGHTS; k++) {
        double ang = 2 * PI * (k - 1) / MAXLIGHTS, cpu;
        int ns;
        rc_buf_printf(&base, "\nstudy_lamp sphere study_lamp.%d\n0\n0\n4 %.6g %.6g %.6g 0.05\n", k,
                      vp[0] + 0.4 * vd[0] + 0.8 * cos(ang), vp[1] + 0.4 * vd[1] + 0.8 * sin(ang),
                      vp[2] + 0.4 * vd[2] + 0.8);
        if (render_text(c, s->name, &base, s->view, &y[k - 1], &ysh[k - 1], &ns, &cpu, err) < 0)
            goto done;
        x[k - 1] = k;
        rc_buf_printf(md, "| %d | %d | %.0f | %.0f | %.2f |\n", k, ns, y[k - 1], ysh[k - 1], cpu);
    }
    r2 = study_r2_line(x, y, MAXLIGHTS, &a, &b);
    study_summary()->light_slope = b;
    study_summary()->light_r2 = r2;
    rc_buf_printf(md, "\nLeast squares: rays = %.0f + %.0f × lights, R² = %.5f.\n", a, b, r2);
    ser[0] = (CalSeries){ "all rays", x, y, MAXLIGHTS };
    ser[1] = (CalSeries){ "shadow rays", x, ysh, MAXLIGHTS };
    snprintf(path, sizeof path, "%s/fig4-lights.svg", c->outdir);
    rc = cal_svg_scatter(path, "Fig 4 left: rays vs number of light sources",
                         "light sources", "rays traced", ser, 2, 0, err);
done:
    rc_buf_free(&base);
    return rc;
}

typedef struct Mix {
    double f;
    const char *mat;
} Mix;

/* A fixed pseudo-random number in [0,1) per record. */
static double hash01(long idx)
{
    uint64_t h = (uint64_t)idx * 0x9e3779b97f4a7c15ull;
    h ^= h >> 31;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 29;
    return (double)(h >> 11) / 9007199254740992.0;
}

static const char *retint(void *ctx, long idx, const char *mod, const char *type, const char *id)
{
    const Mix *m = ctx;
    if (!strcmp(type, "sphere") && !strncmp(id, "ball", 4) && hash01(idx) < m->f)
        return m->mat;
    return mod;
}

static int fig_materials(const StudyCfg *c, const StudySrc *s, RcBuf *md, RcErr *err)
{
    static const char *const mats[2] = { "study_spec", "study_mixed" };
    double x[2][MAXFRAC], y[2][MAXFRAC], sh, a, b;
    CalSeries ser[2];
    char path[2048];
    RcBuf txt = { 0 };
    int nf = c->nfrac < MAXFRAC ? c->nfrac : MAXFRAC, i, m, rc = -1, ns;
    rc_buf_printf(md, "\n### Rays against materials (model %s, %dx%d -ab 1 -ad %d)\n\n"
                      "| fraction of spheres | rays, specular (mirror) | rays, mixed (plastic, 10 %% mirror) |\n"
                      "|---:|---:|---:|\n", s->name, c->f4_res, c->f4_res, c->f4_ad);
    for (i = 0; i < nf; i++) {
        for (m = 0; m < 2; m++) {
            Mix mix = { nf > 1 ? (double)i / (nf - 1) : 0, mats[m] };
            double cpu;
            txt.len = 0;
            rc_buf_puts(&txt, "void mirror study_spec\n0\n0\n3 0.9 0.9 0.9\n\n"
                              "void plastic study_mixed\n0\n0\n5 0.6 0.6 0.6 0.1 0\n\n");
            if (study_edit_text(s->text.s, s->text.len, retint, &mix, &txt, err) < 0 ||
                render_text(c, s->name, &txt, s->view, &y[m][i], &sh, &ns, &cpu, err) < 0)
                goto done;
            x[m][i] = mix.f;
        }
        rc_buf_printf(md, "| %.2f | %.0f | %.0f |\n", x[0][i], y[0][i], y[1][i]);
    }
    for (m = 0; m < 2; m++) {
        double r2 = study_r2_line(x[m], y[m], nf, &a, &b);
        *(m ? &study_summary()->mixed_slope : &study_summary()->spec_slope) = b;
        *(m ? &study_summary()->mixed_r2 : &study_summary()->spec_r2) = r2;
        rc_buf_printf(md, "\n%s: rays = %.0f + %.0f × fraction, R² = %.4f.", m ? "Mixed" : "Specular",
                      a, b, r2);
    }
    rc_buf_putc(md, '\n');
    ser[0] = (CalSeries){ "specular (mirror)", x[0], y[0], nf };
    ser[1] = (CalSeries){ "mixed (plastic, 10% mirror)", x[1], y[1], nf };
    snprintf(path, sizeof path, "%s/fig4-materials.svg", c->outdir);
    rc = cal_svg_scatter(path, "Fig 4 right: rays vs fraction of balls specular or mixed",
                         "fraction of the flake's spheres changed", "rays traced", ser, 2, 0, err);
done:
    rc_buf_free(&txt);
    return rc;
}

int study_fig4(const StudyCfg *c, const StudySrc *src, int nsrc, RcBuf *md, RcErr *err)
{
    const StudySrc *crate = find(src, nsrc, "crate"), *balls = find(src, nsrc, "balls");
    if (!crate || !balls)
        return rc_fail(err, NULL, 0, "study: figure 4 needs the crate and balls models");
    if (fig_lights(c, crate, md, err) < 0 || fig_materials(c, balls, md, err) < 0)
        return -1;
    study_summary()->have4 = 1;
    return 0;
}
