/*
** predict.c — the answer to "how long will this render take here?".
**
** Rays come from the ray-count model (estimate/raymodel.c), fed by a
** probe: a coarse grid of the render's own primary rays, traced, and one
** diffuse ray from each hit.  The probe costs a few hundred rays, far
** below the render (it is the paper's "quick look", not a render); it
** tells what fraction of rays hit and what they hit, which the scene's
** areas alone cannot.  Time per ray is eq 8 with this machine's α, β.
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define PROBE_MAX 32            /* probe grid: at most 32 x 32 rays */

/* The hit as the model wants it: material, point, normal facing the ray. */
static void record(const TrcRay *r, EstProbeHit *h)
{
    const RadScene *sc = trc_oct_scene(r->ro.oct);
    int k;
    h->sc = sc;
    h->mat = rad_material(sc, r->ro.idx);
    for (k = 0; k < 3; k++) {
        h->p[k] = r->rop[k];
        h->n[k] = r->rod < 0 ? -r->ron[k] : r->ron[k];
    }
}

/* A cosine-weighted direction about n (the tracer's diffuse sampling). */
static void cosine_dir(const double n[3], uint64_t *g, double d[3])
{
    double u[3], v[3], u1 = rc_rand_uniform(g), phi = 2 * PI * rc_rand_uniform(g), sr = sqrt(u1), cz = sqrt(1 - u1);
    int k;
    if (fabs(n[0]) < 0.6) { u[0] = 0; u[1] = n[2]; u[2] = -n[1]; }
    else { u[0] = -n[2]; u[1] = 0; u[2] = n[0]; }
    rc_normalize(u);
    v[0] = n[1] * u[2] - n[2] * u[1];
    v[1] = n[2] * u[0] - n[0] * u[2];
    v[2] = n[0] * u[1] - n[1] * u[0];
    for (k = 0; k < 3; k++)
        d[k] = cz * n[k] + sr * (cos(phi) * u[k] + sin(phi) * v[k]);
    rc_normalize(d);
}

/* The specular or transmitted child of a primary hit, if its material
** spawns one (mirror, glass, shiny plastic or metal, trans). */
/* Trace a probe ray of a kind and add its counts; 1 if it hit. */
static int probe_ray(const TrcScene *ts, EstProbe *pr, int kind, const double o[3],
                     const double d[3], TrcRay *r)
{
    TrcCount c = { 0 };
    int hit;
    trc_ray_init(r, o, d);
    hit = trc_trace(ts, r, &c) && r->ro.oct != NULL;
    pr->nrays[kind] += 1;
    pr->cells[kind] += (double)c.cells;
    pr->tests[kind] += (double)c.tests;
    return hit;
}

static void probe_specular(const TrcScene *ts, const TrcRay *r0, const EstProbeHit *h,
                           EstProbe *pr)
{
    const RadObj *m = h->mat == RAD_VOID ? NULL : &h->sc->obj[h->mat];
    double d[3], dn;
    int k, through;
    TrcRay r;
    TrcCount c = { 0 };
    if (m == NULL)
        return;
    switch (m->type) {
    case RAD_MIRROR: case RAD_METAL: case RAD_PLASTIC:
        if (m->type != RAD_MIRROR && !(m->nfargs > 3 && m->fargs[3] > 0))
            return;
        through = 0;
        break;
    case RAD_GLASS: case RAD_DIELECTRIC: case RAD_TRANS: case RAD_INTERFACE:
        through = 1;
        break;
    default:
        return;
    }
    dn = rc_dot(r0->dir, h->n);
    for (k = 0; k < 3; k++)
        d[k] = through ? r0->dir[k] : r0->dir[k] - 2 * dn * h->n[k];
    pr->nspecular++;
    (void)c;
    if (probe_ray(ts, pr, EST_K_SPECULAR, h->p, d, &r))
        record(&r, &pr->specular[pr->nspecular_hit++]);
}

/* One shadow ray from a hit toward a random one of the light sources
** the tracer would send a shadow ray to from there. */
static void probe_shadow(const TrcScene *ts, EstProbe *pr, const EstLight *l, int nl,
                         const EstProbeHit *h, uint64_t *g, int secondary)
{
    int seen[256], ns = 0, k;
    double d[3];
    const EstLight *s;
    TrcRay r;
    for (k = 0; k < nl && ns < 256; k++)
        if (est_light_sees(&l[k], h->p, h->n))
            seen[ns++] = k;
    if (ns == 0)
        return;
    s = &l[seen[(int)(rc_rand_uniform(g) * ns) % ns]];
    for (k = 0; k < 3; k++)
        d[k] = s->shape == 2 ? s->n[k] : s->c[k] - h->p[k];
    if (rc_normalize(d) == 0)
        return;
    if (secondary) {            /* kept apart: they start elsewhere */
        TrcCount c = { 0 };
        trc_ray_init(&r, h->p, d);
        trc_trace(ts, &r, &c);
        pr->shadow2_rays += 1;
        pr->shadow2_cells += (double)c.cells;
        pr->shadow2_tests += (double)c.tests;
    } else
        probe_ray(ts, pr, EST_K_SHADOW, h->p, d, &r);
}

int cal_probe(const TrcScene *ts, const TrcView *v, int xres, int yres, EstProbe *pr,
              RcErr *err)
{
    EstLight *lights = NULL;
    int nl = 0;
    int nx = xres < PROBE_MAX ? xres : PROBE_MAX, ny = yres < PROBE_MAX ? yres : PROBE_MAX;
    int i, j;
    uint64_t g = 0x2545f4914f6cdd1dull;
    memset(pr, 0, sizeof *pr);
    if (nx < 1 || ny < 1)
        return rc_fail(err, NULL, 0, "probe: empty image");
    pr->primary = rc_calloc((size_t)nx * ny, sizeof *pr->primary);
    pr->secondary = rc_calloc((size_t)nx * ny, sizeof *pr->secondary);
    pr->specular = rc_calloc((size_t)nx * ny, sizeof *pr->specular);
    if (!pr->primary || !pr->secondary || !pr->specular) {
        cal_probe_free(pr);
        return rc_fail(err, NULL, 0, "memory limit reached (probe)");
    }
    if (est_light_points(trc_oct_tree(trc_scene_root(ts)), &lights, &nl, err) < 0) {
        cal_probe_free(pr);
        return -1;
    }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int px = (int)((i + 0.5) * xres / nx), py = (int)((j + 0.5) * yres / ny);
            double o[3], d[3];
            TrcRay r;
            TrcCount c = { 0 };
            EstProbeHit *h;
            if (!trc_view_pixel_ray(v, xres, yres, px, py, o, d))
                continue;
            pr->nprimary++;
            (void)c;
            if (!probe_ray(ts, pr, EST_K_PRIMARY, o, d, &r))
                continue;
            h = &pr->primary[pr->nprimary_hit++];
            record(&r, h);
            probe_specular(ts, &r, h, pr);
            probe_shadow(ts, pr, lights, nl, h, &g, 0);
            cosine_dir(h->n, &g, d);
            pr->nsecondary++;
            if (probe_ray(ts, pr, EST_K_DIFFUSE, h->p, d, &r)) {
                EstProbeHit *h2 = &pr->secondary[pr->nsecondary_hit++];
                record(&r, h2);
                probe_shadow(ts, pr, lights, nl, h2, &g, 1);    /* with -ab, most do */
            }
        }
    rc_free(lights);
    return 0;
}

void cal_probe_free(EstProbe *pr)
{
    rc_free(pr->primary);
    rc_free(pr->secondary);
    rc_free(pr->specular);
    memset(pr, 0, sizeof *pr);
}

int cal_predict(OctTree *t, const EstResult *er, const EstRender *rp, const TrcScene *ts,
                const TrcView *v, const CalFit *fit, CalPrediction *out, RcErr *err)
{
    EstProbe probe;
    int have_probe = 0, k;
    memset(out, 0, sizeof *out);
    if (ts && v) {
        if (cal_probe(ts, v, rp->xres, rp->yres, &probe, err) < 0)
            return -1;
        have_probe = 1;
    }
    if (est_ray_model(t, er, rp, have_probe ? &probe : NULL, &out->rays, err) < 0) {
        if (have_probe)
            cal_probe_free(&probe);
        return -1;
    }
    if (have_probe) {
        /* Walk counts per kind from the probe; a kind it did not sample
        ** takes the primary rays' figures. */
        for (k = 0; k < EST_NKINDS; k++) {
            int src = probe.nrays[k] > 0 ? k : EST_K_PRIMARY;
            double nr = probe.nrays[src] > 0 ? probe.nrays[src] : 1;
            out->cells[k] = probe.cells[src] / nr;
            out->tests[k] = probe.tests[src] / nr;
            out->probe_cells += out->rays.rays[k] * out->cells[k];
            out->probe_tests += out->rays.rays[k] * out->tests[k];
        }
        /* Shadow rays from primary hits and from deeper hits cost
        ** differently (a floor seen by the camera, a wall seen by a
        ** diffuse ray); the model says how many of each there are. */
        if (probe.shadow2_rays > 0 && out->rays.rays[EST_K_SHADOW] > 0) {
            double all = out->rays.rays[EST_K_SHADOW];
            double n0 = out->rays.rays[EST_K_PRIMARY] * out->rays.phit_primary *
                        out->rays.shadow_per_hit;
            double n1 = all - n0 > 0 ? all - n0 : 0;
            double c1 = probe.shadow2_cells / probe.shadow2_rays;
            double t1 = probe.shadow2_tests / probe.shadow2_rays;
            double c0 = out->cells[EST_K_SHADOW], t0 = out->tests[EST_K_SHADOW];
            if (n0 > all)
                n0 = all;
            if (probe.nrays[EST_K_SHADOW] <= 0)
                c0 = c1, t0 = t1;
            out->probe_cells += all * ((n0 * c0 + n1 * c1) / all - out->cells[EST_K_SHADOW]);
            out->probe_tests += all * ((n0 * t0 + n1 * t1) / all - out->tests[EST_K_SHADOW]);
            out->cells[EST_K_SHADOW] = (n0 * c0 + n1 * c1) / all;
            out->tests[EST_K_SHADOW] = (n0 * t0 + n1 * t1) / all;
        }
        if (out->rays.total > 0) {
            out->probe_cells /= out->rays.total;
            out->probe_tests /= out->rays.total;
        }
        if (fit && (fit->a_cells > 0 || fit->b_tests > 0 || fit->c_ray > 0))
            out->cpu_seconds_counts = out->rays.total *
                (fit->c_ray + fit->a_cells * out->probe_cells + fit->b_tests * out->probe_tests);
        cal_probe_free(&probe);
    }
    out->spr = fit && fit->nruns >= 0 && (fit->alpha > 0 || fit->beta > 0)
               ? fit->alpha * er->ct.ct + fit->beta * er->mct : 0;
    out->cpu_seconds = out->spr * out->rays.total;
    /* The range: the leave-one-model-out error of the calibration when it
    ** is known, else the ±20 % the issue holds us to. */
    out->rel_err = fit && fit->loo_mape > 0 ? fit->loo_mape / 100.0 : 0.20;
    if (out->cpu_seconds_counts > 0)
        out->rel_err = fit->loo_mape_counts > 0 ? fit->loo_mape_counts / 100.0 : 0.20;
    if (out->rel_err < 0.10)
        out->rel_err = 0.10;
    for (k = 0; k < EST_NKINDS; k++)
        if (out->rays.rays[k] < 0)
            out->rays.rays[k] = 0;
    return 0;
}

int cal_predict_trace(OctTree *t, const TrcScene *ts, const TrcView *v, int xres, int yres,
                      int ab, int ad, int lr, double lw, CalTracePrediction *out, RcErr *err)
{
    EstOptions eo;
    EstResult er = { 0 };    /* est_run reads er.machine */
    EstRender rp;
    char path[1024];
    int got;
    memset(out, 0, sizeof *out);
    est_options_default(&eo);
    eo.surface = 0;                 /* the box reading is the one used */
    if (est_run(t, &eo, &er, err) < 0)
        return -1;
    memset(&rp, 0, sizeof rp);
    rp.xres = xres;
    rp.yres = yres;
    rp.ab = ab;
    rp.ad = ad;
    rp.lr = lr;
    rp.lw = lw;
    got = cal_load(cal_default_path(path, sizeof path), &out->fit, err);
    if (got < 0)
        return -1;
    out->calibrated = got > 0;
    if (cal_predict(t, &er, &rp, ts, v, out->calibrated ? &out->fit : NULL, &out->pred, err) < 0)
        return -1;
    out->cpu_seconds = out->pred.cpu_seconds_counts > 0 ? out->pred.cpu_seconds_counts
                                                        : out->pred.cpu_seconds;
    return 0;
}
