/*
** cli_rprender.c — `raycost estimate [rpict options] scene.oct`: the rays
** (by kind), ambient records, cells and tests per ray of the rpict render
** those options ask for, at its full resolution, and its CPU time when
** this machine has an rpict calibration.
*/
#include <math.h>
#include <string.h>

#include "estimate/render.h"

int est_rpict_predict(EstRenderOpts *o, OctTree *t, const char *calib, RcErr *err)
{
    TrcScene *ts;
    int rc;
    if (trc_ropts_finish(&o->ro, err) < 0)
        return -1;
    if (calib)
        snprintf(o->fitpath, sizeof o->fitpath, "%s", calib);
    else
        cal_default_path(o->fitpath, sizeof o->fitpath);
    if (cal_rpict_load(o->fitpath, &o->rfit, err) < 0)
        return -1;
    if (!(ts = trc_scene_new(t, err)))
        return -1;
    rc = cal_rpict_predict(ts, &o->ro, &o->rpred, err);
    trc_scene_free(ts);
    if (rc < 0)
        return -1;
    if (o->rfit.ok)
        cal_rpict_seconds(&o->rfit, &o->rpred, &o->cpu_seconds, o->cpu_range);
    return 0;
}

static double per(double a, double n) { return n > 0 ? a / n : 0.0; }

void est_rpict_text(FILE *fp, const EstRenderOpts *o)
{
    const CalRpictPred *p = &o->rpred;
    fprintf(fp, "\nrender prediction: rpict at %d x %d (-ab %d -aa %g -ad %d -as %d -ps %d "
            "-dt %g -ds %g)\n", o->ro.xres, o->ro.yres, o->ro.ab, o->ro.aa, o->ro.ad, o->ro.as,
            o->ro.ps, o->ro.dt, o->ro.ds);
    fprintf(fp, "  light sources      %d (virtual ones included)\n", p->nsources);
    fprintf(fp, "  rays               %-12s %14s\n", "kind", "predicted");
    for (int k = 0; k < TRC_NKINDS; k++)
        fprintf(fp, "                     %-12s %14.0f\n", trc_kind_name[k], p->rays[k]);
    fprintf(fp, "                     %-12s %14.0f  (%.0f start-up, %.0f pixel samples)\n",
            "all", p->total, p->startup, p->samples);
    fprintf(fp, "  per ray            %.3f cells, %.3f tests\n", per(p->cells, p->total),
            per(p->tests, p->total));
    fprintf(fp, "  ambient records    %.0f", p->records);
    if (!p->exact && o->ro.ab > 0 && o->ro.aa > 1e-6)
        fprintf(fp, " (a pass of %.0f pixels made %.0f; priced at full size: growth "
                "pixels^%.2f)", p->pass_pixels[0],
                p->records / pow(p->pass_pixels[1] / p->pass_pixels[0], p->record_growth),
                p->record_growth);
    fprintf(fp, "\n");
    if (o->rfit.ok)
        fprintf(fp, "  time               %.4g s CPU (range %.3g..%.3g s) = %.4g core-hours, "
                "calibrated on %s (%s; leave-one-out error %.0f %%)\n", o->cpu_seconds,
                o->cpu_range[0], o->cpu_range[1], o->cpu_seconds / 3600, o->rfit.renderer,
                o->rfit.machine, 100 * o->rfit.loo_mape);
    else
        fprintf(fp, "  time               unknown: no rpict calibration in %s (run "
                "'raycost calibrate --rpict rpict')\n", o->fitpath);
    fprintf(fp, "  this estimate took %.3g s\n", p->estimate_seconds);
}

void est_rpict_json(RcBuf *b, const EstRenderOpts *o)
{
    while (b->len > 0 && (b->s[b->len - 1] == '\n' || b->s[b->len - 1] == ' '))
        b->len--;
    if (b->len > 0 && b->s[b->len - 1] == '}')
        b->len--;
    rc_buf_puts(b, ",\n  \"render\": ");
    est_rpict_render_object(b, o);
    rc_buf_puts(b, "\n}\n");
}

void est_rpict_render_object(RcBuf *b, const EstRenderOpts *o)
{
    const CalRpictPred *p = &o->rpred;
    rc_buf_printf(b, "{\"renderer\": \"rpict\", \"xres\": %d, \"yres\": %d, "
                  "\"sources\": %d, \"rays\": %.6g, \"rays_by_kind\": {", o->ro.xres, o->ro.yres,
                  p->nsources, p->total);
    for (int k = 0; k < TRC_NKINDS; k++)
        rc_buf_printf(b, "%s\"%s\": %.6g", k ? ", " : "", trc_kind_name[k], p->rays[k]);
    rc_buf_printf(b, "}, \"startup_rays\": %.6g, \"pixel_samples\": %.6g, "
                  "\"ambient_records\": %.6g, \"record_growth\": %.4g, \"cells_per_ray\": %.6g, "
                  "\"tests_per_ray\": %.6g, \"exact\": %s, \"estimate_seconds\": %.6g, "
                  "\"calibrated\": %s", p->startup, p->samples, p->records, p->record_growth,
                  per(p->cells, p->total), per(p->tests, p->total), p->exact ? "true" : "false",
                  p->estimate_seconds, o->rfit.ok ? "true" : "false");
    if (o->rfit.ok) {
        rc_buf_printf(b, ", \"cpu_seconds\": %.6g, \"cpu_seconds_range\": [%.6g, %.6g], "
                      "\"core_hours\": %.6g, \"calibration\": {\"renderer\": ", o->cpu_seconds,
                      o->cpu_range[0], o->cpu_range[1], o->cpu_seconds / 3600);
        rc_json_quote(b, o->rfit.renderer);
        rc_buf_puts(b, ", \"machine\": ");
        rc_json_quote(b, o->rfit.machine);
        rc_buf_printf(b, ", \"loo_mape\": %.4g}", o->rfit.loo_mape);
    }
    rc_buf_puts(b, "}");
}
