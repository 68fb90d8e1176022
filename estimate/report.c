/*
** report.c — the estimate for people (text) and for pipelines (JSON).
**
** The JSON keys are an interface (issue 5): objects, leaves, full_leaves,
** depth_avg, blocking_avg, blocking_avg_area, Ct, objects_per_leaf,
** objects_per_full_leaf, tests_per_ray, Cray, seconds — all numbers.
** Everything else is extra and may grow (the ray-count model, seconds
** per render once calibrated).
*/
#include <math.h>
#include <string.h>

#include "estimate/estimate.h"

static const char *method_name[EST_NMETH] = { "box", "area", "paper" };

/* ---- JSON ---------------------------------------------------------------- */


/* A number; JSON has no inf or nan, so those become null. */
static void jnum(RcBuf *b, double v)
{
    if (isfinite(v))
        rc_buf_printf(b, "%.12g", v);
    else
        rc_buf_puts(b, "null");
}

static void jkey(RcBuf *b, const char *k, double v)
{
    rc_buf_printf(b, ",\n  \"%s\": ", k);
    jnum(b, v);
}

static void jct(RcBuf *b, const char *k, const EstCt *c)
{
    rc_buf_printf(b, "\"%s\": {\"N\": ", k);
    jnum(b, c->n);
    rc_buf_puts(b, ", \"sum\": ");
    jnum(b, c->sum);
    rc_buf_puts(b, ", \"mid\": ");
    jnum(b, c->mid);
    rc_buf_puts(b, ", \"tail\": ");
    jnum(b, c->tail);
    rc_buf_puts(b, ", \"Ct\": ");
    jnum(b, c->ct);
    rc_buf_puts(b, "}");
}

static void jvariants(RcBuf *b, const EstResult *r)
{
    int first = 1;
    rc_buf_puts(b, ",\n  \"variants\": {");
    for (int m = 0; m < EST_NMETH; m++) {
        const EstVariant *v = &r->var[m];
        if (!v->have)
            continue;
        rc_buf_printf(b, "%s\n    ", first ? "" : ",");
        first = 0;
        rc_json_quote(b, method_name[m]);
        rc_buf_puts(b, ": {\"blocking_avg\": ");
        jnum(b, v->p8);
        rc_buf_puts(b, ", \"blocking_avg_area\": ");
        jnum(b, v->p4);
        rc_buf_puts(b, ", \"Ct\": ");
        jnum(b, v->ct8.ct);
        rc_buf_puts(b, ", \"Ct_4h\": ");
        jnum(b, v->ct4.ct);
        rc_buf_puts(b, ", \"tests_per_ray\": ");
        jnum(b, r->m_all * v->ct8.ct);
        rc_buf_puts(b, "}");
    }
    rc_buf_puts(b, "\n  }");
}

void est_report_json(RcBuf *b, const EstResult *r)
{
    rc_buf_puts(b, "{\n  \"source\": ");
    rc_json_quote(b, r->source);
    if (r->model) {
        rc_buf_puts(b, ",\n  \"model\": ");
        rc_json_quote(b, r->model);
    }
    jkey(b, "objects", r->objects);
    jkey(b, "objects_in_tree", r->in_tree);
    rc_buf_printf(b, ",\n  \"cube\": [");
    for (int k = 0; k < 3; k++) {
        jnum(b, r->cube_org[k]);
        rc_buf_puts(b, ", ");
    }
    jnum(b, r->cube_size);
    rc_buf_puts(b, "]");
    jkey(b, "leaves", r->leaves);
    jkey(b, "full_leaves", r->full);
    jkey(b, "empty_leaves", r->empty);
    jkey(b, "depth_max", r->maxdepth);
    rc_buf_puts(b, ",\n  \"depth_hist\": [");
    for (int h = 0; h <= r->maxdepth; h++)
        rc_buf_printf(b, "%s%ld", h ? ", " : "", r->hist[h]);
    rc_buf_puts(b, "]");
    jkey(b, "depth_avg", r->dbar);
    jkey(b, "cells_unblocked", r->ct.n);
    rc_buf_puts(b, ",\n  \"blocking\": ");
    rc_json_quote(b, method_name[r->method]);
    jkey(b, "blocking_avg", r->p8);
    jkey(b, "blocking_avg_area", r->p4);
    jkey(b, "Ct", r->ct.ct);
    rc_buf_puts(b, ",\n  ");
    jct(b, "Ct_terms", &r->ct);
    jkey(b, "Ct_4h", r->var[r->method].ct4.ct);
    jkey(b, "objects_per_leaf", r->m_all);
    jkey(b, "objects_per_full_leaf", r->m_full);
    jkey(b, "tests_per_ray", r->mct);
    jkey(b, "objects_per_leaf_4h", r->m4);
    jkey(b, "tests_per_ray_4h", r->mct4);
    jkey(b, "Cray", r->cray);
    rc_buf_printf(b, ",\n  \"calibrated\": %s", r->machine.have ? "true" : "false");
    jkey(b, "alpha", r->machine.have ? r->machine.alpha : 1.0);
    jkey(b, "beta", r->machine.have ? r->machine.beta : 1.0);
    rc_buf_puts(b, ",\n  \"calibration\": ");
    rc_json_quote(b, r->machine.source[0] ? r->machine.source : "none");
    if (r->machine.have)
        jkey(b, "seconds_per_ray", r->cray);
    if (r->rays.have) {
        jkey(b, "rays", r->rays.rays);
        if (r->machine.have)
            jkey(b, "predicted_seconds", r->rays.rays * r->cray);
    }
    jvariants(b, r);
    jkey(b, "seconds", r->seconds);
    jkey(b, "cpu_seconds", r->cpu_seconds);
    jkey(b, "read_seconds", r->read_seconds);
    rc_buf_puts(b, "\n}\n");
}

/* ---- text ------------------------------------------------------------------ */

void est_report_text(FILE *fp, const EstResult *r)
{
    const EstCt *c = &r->ct;
    fprintf(fp, "raycost estimate: %s\n", r->source);    /* names the model, if any */
    fprintf(fp, "  objects            %ld (%ld in the octree)\n",
            (long)r->objects, (long)r->in_tree);
    fprintf(fp, "  cube               %.6g %.6g %.6g  size %.6g\n",
            r->cube_org[0], r->cube_org[1], r->cube_org[2], r->cube_size);
    fprintf(fp, "  leaf cells         %ld (%ld full, %ld empty)\n",
            r->leaves, r->full, r->empty);
    fprintf(fp, "  depth histogram   ");
    for (int h = 0; h <= r->maxdepth; h++)
        if (r->hist[h])
            fprintf(fp, " %d:%ld", h, r->hist[h]);
    fprintf(fp, "\n");
    fprintf(fp, "  average depth      D = %.4f (eq 4, 4^-h weights): an unblocked ray "
            "crosses 2^D = %.3f cells\n", r->dbar, c->n);
    fprintf(fp, "  blocking factor    p = %.5f (eq 6, 8^-h weights as written; %s boxes)\n",
            r->p8, r->method == EST_M_SURFACE ? "true surfaces, not" : "bounding");
    fprintf(fp, "                     p = %.5f with 4^-h weights (the text's reading)\n",
            r->p4);
    fprintf(fp, "  traversal cost     Ct = %.4f cells per ray (eq 7: %.4f + %.4f + %.4f)\n",
            c->ct, c->sum, c->mid, c->tail);
    fprintf(fp, "  objects per leaf   m = %.4f (%.4f per full leaf)\n", r->m_all, r->m_full);
    fprintf(fp, "  tests per ray      mCt = %.4f\n", r->mct);
    fprintf(fp, "  4^-h throughout    m4 = %.4f, Ct = %.4f, m4Ct = %.4f tests per ray "
            "(docs/study: the closest to measured)\n", r->m4, r->var[r->method].ct4.ct, r->mct4);
    if (r->machine.have)
        fprintf(fp, "  cost per ray       Cray = %.4g s  (alpha %.4g, beta %.4g from %s)\n",
                r->cray, r->machine.alpha, r->machine.beta, r->machine.source);
    else
        fprintf(fp, "  cost per ray       Cray = Ct + mCt = %.4f operations (no calibration: "
                "run 'raycost calibrate' for seconds)\n", r->cray);
    if (r->rays.have) {
        fprintf(fp, "  rays               %.4g (%s)\n", r->rays.rays, r->rays.what);
        if (r->machine.have)
            fprintf(fp, "  predicted time     %.4g s\n", r->rays.rays * r->cray);
    }
    fprintf(fp, "  readings           %-6s %10s %10s %10s %10s\n",
            "", "p (8^-h)", "p (4^-h)", "Ct", "Ct (4^-h)");
    for (int m = 0; m < EST_NMETH; m++) {
        const EstVariant *v = &r->var[m];
        if (v->have)
            fprintf(fp, "                     %-6s %10.5f %10.5f %10.4f %10.4f%s\n",
                    method_name[m], v->p8, v->p4, v->ct8.ct, v->ct4.ct,
                    m == r->method ? "  <- used" : "");
    }
    fprintf(fp, "  time               estimate %.3f s (CPU %.3f s), reading/building %.3f s\n",
            r->seconds, r->cpu_seconds, r->read_seconds);
}
