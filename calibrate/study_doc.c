/*
** study_doc.c — the README's summary.  Numbers come from this run (the
** StudySummary the parts fill); the explanations are what the figures
** showed when the study was written (docs/study/README.md, full run) and
** are worded so the reader can check them against the tables below.
*/
#include "calibrate/study.h"

#include <math.h>
#include <string.h>

static StudySummary the_summary;

StudySummary *study_summary(void)
{
    return &the_summary;
}

static const char *cells_name(int v)
{
    static char buf[SV_N][32];
    const char *nm = study_variant_name[v];
    const char *m = strstr(nm, ", m");
    snprintf(buf[v], sizeof buf[v], "%.*s", m ? (int)(m - nm) : (int)strlen(nm), nm);
    return buf[v];
}

static double err_of(const StudySummary *s, const char *name, int tests)
{
    int i;
    for (i = 0; i < s->nsrc; i++)
        if (!strcmp(s->name[i], name))
            return tests ? s->err_tests[i] : s->err_cells[i];
    return NAN;
}

static int all_beats_full(const StudySummary *s)
{
    int v;
    for (v = 0; v < 4; v++)
        if (!(s->mape_tests[v] < s->mape_tests[v + 4]))
            return 0;
    return 1;
}

/* The paper's suspect, and the crate, when those scenes were studied. */
static void balls_text(const StudySummary *s, RcBuf *md)
{
    double fc = err_of(s, "balls.rad", 0), ft = err_of(s, "balls.rad", 1);
    double mc = err_of(s, "balls", 0), cc = err_of(s, "crate", 0);
    rc_buf_puts(md, "- **The balls ground plane.** The paper blames it.");
    if (fc == fc)
        rc_buf_printf(md, "  Fixture balls.rad (the SPD flake on a ground plane): cells "
                      "%+.0f %%, tests %+.0f %%; the plane is in most full leaves, so m̄ "
                      "counts it everywhere while a ray tests it once.", fc, ft);
    if (mc == mc)
        rc_buf_printf(md, "  Our balls model (a 30 m plane under a 4 m flake): cells %+.0f %%.  "
                      "The plane makes the octree cube far larger than the flake, the "
                      "estimate's averages are dominated by the big empty leaves over the "
                      "plane, while the render's rays are aimed at the flake and cross its "
                      "small leaves (its random rays, spread over the whole cube, see fewer "
                      "cells: compare the random columns below).", mc);
    if (cc == cc)
        rc_buf_printf(md, "  The crate: cells %+.0f %%.  Its p̄ is tiny (nails and plank "
                      "edges in many deep leaves) so Ct is near 2^D̄, but its rays are "
                      "stopped early by a few big surfaces (floor, crate sides): blocking is "
                      "not uniform.", cc);
    rc_buf_puts(md, "  The estimator assumes rays sample leaves uniformly and blocking is the "
                    "same everywhere; scenes whose rays or blockers are concentrated break it.\n");
}

static void fig3_text(const StudySummary *s, RcBuf *md)
{
    int i, n = 0;
    rc_buf_printf(md,
        "- **Traversal cost (figure 3 left).** The paper's estimate as printed (box blocking, "
        "p̄ weighted 8^-h) misses the -ab 1 render's cells per ray by %.0f %% on average "
        "(MAPE over every scene and -n) and real Radiance's rpict on the fixture octrees by "
        "%.0f %%; it ranks octrees well within one scene (per-scene lines in "
        "fig3-traversal.svg) but its scale differs from scene to scene.  Best variant: "
        "**%s** (%.0f %% against the render, %.0f %% against Radiance).\n",
        s->mape_cells[SV_BOX8_ALL], s->mape_cells_rp[SV_BOX8_ALL], cells_name(s->best_cells),
        s->mape_cells[s->best_cells], s->mape_cells_rp[s->best_cells]);
    rc_buf_printf(md,
        "- **Random rays** (origins uniform inside the cube) cross far fewer cells than "
        "the estimate says (MAPE %.0f %%, box 8^-h; r² %.2f): the estimate describes a ray "
        "that crosses the scene from outside, while a random ray starts part way through "
        "and often in open space.  The render is the measurement the estimate should be "
        "held to, as in the paper.\n",
        s->mape_cells_rnd[SV_BOX8_ALL], s->r2_cells_rnd[SV_BOX8_ALL]);
    rc_buf_printf(md,
        "- **8^-h or 4^-h.** Weighting p̄ by 4^-h (cell surface, as the paper's text says) "
        "rather than 8^-h (cell volume, as its eq 6 is printed) gives %.0f %% instead of "
        "%.0f %% (box blocking).  **Box or area blocking** hardly matters: %.0f %% (box) "
        "against %.0f %% (area), both 8^-h.\n",
        s->mape_cells[SV_BOX4_ALL], s->mape_cells[SV_BOX8_ALL], s->mape_cells[SV_BOX8_ALL],
        s->mape_cells[SV_AREA8_ALL]);
    rc_buf_printf(md,
        "- **Intersection tests (figure 3 right).** m̄Ct is much worse: %.0f %% (m̄ over all "
        "leaves) and %.0f %% (m̄ over full leaves), box 8^-h; best: **%s** (%.0f %%).  "
        "m̄ over all leaves %s m̄ over full leaves in every pairing.  The estimate counts "
        "an object again in every leaf a ray enters, but Radiance's walk tests an object "
        "once per ray (the checked set): at -n 2, where objects spread over many small "
        "leaves, m̄Ct overshoots most (see every point below); at -n 16 it falls short on "
        "the rooms.  "
        "Large objects that sit in many leaves (ground planes, floors, walls) inflate m̄ "
        "without adding tests.\n",
        s->mape_tests[SV_BOX8_ALL], s->mape_tests[SV_BOX8_FULL],
        study_variant_name[s->best_tests], s->mape_tests[s->best_tests],
        all_beats_full(s) ? "beats" : "does not beat");
    rc_buf_puts(md, "- **Where it fails** (mean error over -n above 30 % for cells or 60 % "
                    "for tests):");
    for (i = 0; i < s->nsrc; i++)
        if (fabs(s->err_cells[i]) > 30 || fabs(s->err_tests[i]) > 60)
            rc_buf_printf(md, "%s %s (cells %+.0f %%, tests %+.0f %%)", n++ ? "," : "",
                          s->name[i], s->err_cells[i], s->err_tests[i]);
    rc_buf_puts(md, n ? ".\n" : " none.\n");
    balls_text(s, md);
    rc_buf_printf(md,
        "- **A better estimator falls out of the data.**  The paper averages m̄ over "
        "leaves unweighted, while eq 4 weighs a leaf by 4^-h, how often a ray spread "
        "uniformly enters it.  Weighting m̄ the same way (m̄₄ = Σ n 4^-h / Σ 4^-h over all "
        "leaves; column m4_all) and p̄ by 4^-h gives a mean absolute error in tests per ray "
        "of %.0f %% against the render (paper's reading: %.0f %%) and %.0f %% against "
        "Radiance (paper's reading: %.0f %%): the small, "
        "crowded leaves round surfaces no longer dominate m̄, which is also what the "
        "checked set does to the real count.  Plots: fig3-traversal-4h.svg, "
        "fig3-tests-4h.svg.  It is computed in the study (calibrate/study_row.c); it is "
        "not yet an option of `raycost estimate`.\n",
        s->mape_tests[SV_BOX4_ALL4], s->mape_tests[SV_BOX8_ALL],
        s->mape_tests_rp[SV_BOX4_ALL4], s->mape_tests_rp[SV_BOX8_ALL]);
}

void study_findings(const StudyCfg *c, RcBuf *md)
{
    const StudySummary *s = &the_summary;
    (void)c;
    rc_buf_puts(md, "\n## Summary\n\n");
    if (s->have3)
        fig3_text(s, md);
    if (s->have4)
        rc_buf_printf(md,
            "- **Lights (figure 4 left).** Rays grow linearly with the number of light "
            "sources: %.0f more rays per light, R² = %.4f (one shadow ray per source per "
            "hit, as the paper found).  **Materials (figure 4 right)**: turning a fraction "
            "of the balls into mirrors lowers the rays (a mirror hit spawns one specular "
            "ray but no diffuse or shadow rays; slope %.0f, R² = %.3f); a 10 %% mirror "
            "component on plastic raises them (one more ray per hit; slope %+.0f, R² = "
            "%.3f).  %s\n",
            s->light_slope, s->light_r2, s->spec_slope, s->spec_r2, s->mixed_slope,
            s->mixed_r2, s->spec_r2 > 0.9 && s->mixed_r2 > 0.9
            ? "Both are close to linear in the fraction, which is what the area-weighted "
              "ray model assumes."
            : "At least one is clearly not linear in the fraction.");
    if (s->havev)
        rc_buf_printf(md,
            "- **View points.** Office: mean cells per ray %.2f, variance %.3f; crate: "
            "mean %.2f, variance %.3f (paper: 12.46, 0.012 and 7.73, 0.019).  %s\n",
            s->vmean[0], s->vvar[0], s->vmean[1], s->vvar[1],
            s->vvar[0] < 0.01 * s->vmean[0] * s->vmean[0] &&
            s->vvar[1] < 0.01 * s->vmean[1] * s->vmean[1]
            ? "Our variances are larger than the paper's but small against the means "
              "(standard deviation under 10 %), so one low-resolution view is a fair "
              "sample of a scene's cost."
            : "The cost depends on the view here (standard deviation over 10 % of the "
              "mean): one view is not a fair sample.");
    if (s->havep)
        rc_buf_printf(md,
            "- **Predicting renders (issue 7).** Leave-one-model-out: rays within ±15 %% in "
            "%d of %d cases; CPU seconds within ±20 %% in %d of %d with eq 8 (α·Ct + "
            "β·m̄Ct) and %d of %d with the measured-counts form.  Eq 8 has no per-ray "
            "constant for shading and ray set-up, and it inherits the estimate's errors "
            "scene by scene (the crate's Ct is about 3 times too high, so its time comes "
            "out several times too high).  The counts form (a per-ray constant plus the "
            "probe's measured cells and tests) is the better one: it meets the target in %d "
            "of %d -ab 1 renders and %d of %d -ab 0 renders.  Two things we measured "
            "make its job hard: a render has a fixed CPU cost of a few milliseconds "
            "(threads, buffers), so small calibration runs overstate the time per ray "
            "(the study makes its -ab 0 calibration runs 16 times larger for that "
            "reason), and on a shared machine the CPU time of the same render varies with "
            "the load by a few per cent (hence the least of repeated runs).  A "
            "fit with a per-render constant, and a constant per ray kind, are the next "
            "steps (calibrate/fit.c).\n",
            s->ok_rays, s->ncases, s->ok8, s->ncases, s->okc, s->ncases, s->okc_ab[1],
            s->ncases_ab[1], s->okc_ab[0], s->ncases_ab[0]);
}
