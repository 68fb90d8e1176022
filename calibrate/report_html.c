/*
** report_html.c — the quote as one HTML page that needs nothing else:
** inline CSS, pictures as data: URIs, charts as inline SVG, no script.
** Its content security policy forbids anything from elsewhere, so a
** browser says so (on its console) if the page ever asks for more.
** Every number carries its exact value and its key in the JSON twin
** (data-key, data-value) beside the rounded text people read.
*/
#include <math.h>
#include <string.h>

#include "calibrate/report.h"

static void esc(RcBuf *b, const char *s)
{
    for (; s && *s; s++)
        switch (*s) {
        case '<': rc_buf_puts(b, "&lt;"); break;
        case '>': rc_buf_puts(b, "&gt;"); break;
        case '&': rc_buf_puts(b, "&amp;"); break;
        case '"': rc_buf_puts(b, "&quot;"); break;
        default:  rc_buf_putc(b, *s);
        }
}

/* A figure by key: <span data-key data-value>text</span>; "n/a" if the
** report has no such figure (an uncalibrated machine has no time). */
static void num(RcBuf *b, const Report *r, const char *key)
{
    const RptFig *f = rpt_fig_find(r, key);
    char t[64];
    if (!f) {
        rc_buf_puts(b, "<span class=\"na\">n/a</span>");
        return;
    }
    rc_buf_printf(b, "<span class=\"n\" data-key=\"%s\" data-value=\"%.17g\">%s</span>",
                  f->key, f->v, rpt_human(f->v, f->kind, t, sizeof t));
}

static const char css[] =
":root{--fg:#1b1f24;--mut:#5b6470;--line:#d8dde3;--card:#f4f6f8;--acc:#0b5fff}"
"*{box-sizing:border-box}"
"body{margin:0;font:16px/1.45 system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;"
"color:var(--fg);background:#fff}"
"main{max-width:980px;margin:0 auto;padding:16px}"
"h1{font-size:1.6em;margin:.2em 0}h2{font-size:1.2em;margin:1.6em 0 .5em;"
"border-bottom:1px solid var(--line);padding-bottom:.2em}"
".sub,.mut,figcaption,.na{color:var(--mut)}"
".cards{display:grid;grid-template-columns:repeat(auto-fit,minmax(170px,1fr));gap:10px}"
".card{background:var(--card);border-radius:8px;padding:10px 12px}"
".card .big{font-size:1.7em;font-weight:600;display:block}"
".card .lab{font-size:.85em;color:var(--mut)}"
".wrap{overflow-x:auto}"
"table{border-collapse:collapse;width:100%;font-size:.95em}"
"th,td{text-align:left;padding:4px 8px;border-bottom:1px solid var(--line);vertical-align:top}"
"td.r,th.r{text-align:right;font-variant-numeric:tabular-nums}"
".pics{display:flex;flex-wrap:wrap;gap:12px}"
".pics figure{margin:0;flex:1 1 0;min-width:0}"
".pics img{width:100%;height:auto;image-rendering:pixelated;display:block;background:#000}"
".over{position:relative}.over svg{position:absolute;left:0;top:0;width:100%;height:100%}"
"svg text{font:14px system-ui,sans-serif}svg.chart{max-width:640px;display:block}"
"pre{background:var(--card);padding:10px;border-radius:6px;white-space:pre-wrap;"
"word-break:break-all;font-size:.85em}"
"h2.view{font-size:1.35em;border-bottom:3px solid var(--acc);margin-top:2em}"
"h2.view small{display:block;font-size:.55em;font-weight:400;word-break:break-word}"
"ul.msgs{padding-left:1.2em;font-size:.9em}.err{color:#b00020}"
"footer{margin-top:2em;font-size:.8em;color:var(--mut)}"
"@media (max-width:600px){body{font-size:15px}main{padding:10px}.card .big{font-size:1.4em}"
".pics{flex-direction:column}.pics figure{flex:none}}"
"@media print{body{font-size:10pt}main{max-width:none;padding:0}"
"section,figure,table,pre{break-inside:avoid}h2{break-after:avoid}"
".card{border:1px solid var(--line);background:none}pre{background:none;border:1px solid var(--line)}"
"@page{margin:15mm}}";

static void head(RcBuf *b, const Report *r)
{
    rc_buf_puts(b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
                "img-src data:; style-src 'unsafe-inline'\">\n<title>Render quote: ");
    esc(b, r->inputs[0]);
    rc_buf_printf(b, "</title>\n<style>%s</style>\n</head><body><main>\n", css);
}

static void card(RcBuf *b, const Report *r, const char *key, const char *label)
{
    rc_buf_puts(b, "<div class=\"card\"><span class=\"big\">");
    num(b, r, key);
    rc_buf_printf(b, "</span><span class=\"lab\">%s</span></div>\n", label);
}

static void headline(RcBuf *b, Report *r)
{
    rc_buf_puts(b, "<header><h1>Render quote</h1><p class=\"sub\">");
    for (int i = 0; i < r->ninputs; i++) {
        esc(b, r->inputs[i]);
        rc_buf_putc(b, ' ');
    }
    if (r->nview > 1) {
        rc_buf_printf(b, "&middot; %d views by rpict on ", r->nview);
        esc(b, r->rifoct);
        rc_buf_puts(b, ":");
        for (int i = 0; i < r->nview; i++) {
            rc_buf_puts(b, i ? ", " : " ");
            esc(b, r->views[i].name);
        }
        rc_buf_puts(b, " (the cards: all views together)");
    } else {
        rc_buf_printf(b, "&middot; %s at %d &times; %d pixels &middot; options:",
                      r->mini ? "raycost trace --mini" : "rpict", r->q.xres, r->q.yres);
        esc(b, r->render_args);
        if (r->default_view)
            rc_buf_puts(b, " (none given: Radiance rad's default view X of the octree cube)");
    }
    rc_buf_puts(b, "</p></header>\n<section class=\"cards\">\n");
    card(b, r, "cpu_seconds", "CPU time, predicted");
    card(b, r, "core_hours", "core-hours");
    card(b, r, "rays", "rays");
    card(b, r, "tests_per_ray", "intersection tests per ray (m&#773;Ct)");
    rc_buf_puts(b, "</section>\n");
}

static void time_section(RcBuf *b, const Report *r)
{
    const EstRenderOpts *o = &r->render;
    const RptQuote *q = &r->q;
    rc_buf_puts(b, "<section class=\"time\"><h2>Predicted time</h2>\n");
    if (!q->timed) {
        rc_buf_printf(b, "<p>This machine has no calibration for %s, so only rays and cells "
                      "are predicted, not seconds. Run <code>raycost calibrate%s</code> (looked "
                      "for: ", r->mini ? "the mini tracer" : "rpict",
                      r->mini ? "" : " --rpict rpict");
        esc(b, o->fitpath);
        rc_buf_puts(b, ").</p></section>\n");
        return;
    }
    rc_buf_puts(b, "<p>");
    num(b, r, "cpu_seconds");
    rc_buf_puts(b, " of CPU (");
    num(b, r, "core_hours");
    rc_buf_printf(b, " core-hours), ");
    num(b, r, "wall_seconds");
    rc_buf_printf(b, " on %d thread%s. Range ", q->threads, q->threads == 1 ? "" : "s");
    num(b, r, "cpu_seconds_low");
    rc_buf_puts(b, " to ");
    num(b, r, "cpu_seconds_high");
    rc_buf_puts(b, " CPU (&plusmn;");
    num(b, r, "range_percent");
    rc_buf_puts(b, ", from the calibration's leave-one-model-out error).</p>\n"
                "<div class=\"wrap\"><table><tr><th>calibration</th><td>");
    esc(b, o->fitpath);
    rc_buf_puts(b, "</td></tr><tr><th>machine</th><td>");
    esc(b, q->machine);
    rc_buf_puts(b, "</td></tr><tr><th>renderer and version</th><td>");
    esc(b, q->renderer);
    rc_buf_printf(b, "</td></tr><tr><th>runs fitted</th><td>%d</td></tr><tr><th>form</th><td>",
                  q->runs);
    esc(b, q->form);
    rc_buf_puts(b, "</td></tr><tr><th>leave-one-model-out error</th><td>");
    num(b, r, "loo_error_percent");
    rc_buf_puts(b, "</td></tr></table></div></section>\n");
}

static const char *const kind_label[EST_NKINDS] = {
    "primary", "shadow", "diffuse", "specular", "transmitted"
};
static const char *const kind_key[EST_NKINDS] = {
    "rays_primary", "rays_shadow", "rays_diffuse", "rays_specular", "rays_transmitted"
};
static const char *const kind_colour[EST_NKINDS] = {
    "#0b5fff", "#6b7785", "#1a9e55", "#e0a000", "#8e44ad"
};

/* Horizontal bars, linear, each labelled with its count. */
static void rays_chart(RcBuf *b, const Report *r)
{
    const RptQuote *q = &r->q;
    double max = 0;
    char t[64];
    for (int k = 0; k < EST_NKINDS; k++)
        if (q->rays[k] > max)
            max = q->rays[k];
    rc_buf_printf(b, "<svg class=\"chart\" viewBox=\"0 0 440 %d\" width=\"100%%\" role=\"img\" "
                  "aria-label=\"rays by kind\" xmlns=\"http://www.w3.org/2000/svg\">\n",
                  EST_NKINDS * 28 + 8);
    for (int k = 0; k < EST_NKINDS; k++) {
        double w = max > 0 ? 260 * q->rays[k] / max : 0;
        int y = 8 + 28 * k;
        rc_buf_printf(b, "<text x=\"0\" y=\"%d\">%s</text><rect x=\"100\" y=\"%d\" "
                      "width=\"%.1f\" height=\"18\" fill=\"%s\"/><text x=\"%.1f\" y=\"%d\">%s"
                      "</text>\n", y + 14, kind_label[k], y, w, kind_colour[k], 106 + w, y + 14,
                      rpt_human(q->rays[k], RPT_COUNT, t, sizeof t));
    }
    rc_buf_puts(b, "</svg>\n");
}

static void rays_section(RcBuf *b, const Report *r)
{
    const RptQuote *q = &r->q;
    const EstRayPred *mq = &r->render.pred.rays;
    rc_buf_puts(b, "<section class=\"rays\"><h2>Rays by kind</h2>\n");
    rays_chart(b, r);
    rc_buf_puts(b, "<div class=\"wrap\"><table><tr><th>kind</th><th class=\"r\">rays, predicted"
                "</th></tr>\n");
    for (int k = 0; k < EST_NKINDS; k++) {
        rc_buf_printf(b, "<tr><td>%s</td><td class=\"r\">", kind_label[k]);
        num(b, r, kind_key[k]);
        rc_buf_puts(b, "</td></tr>\n");
    }
    rc_buf_puts(b, "<tr><th>all</th><th class=\"r\">");
    num(b, r, "rays");
    rc_buf_printf(b, "</th></tr></table></div><p class=\"mut\">%d light source%s",
                  q->nsources, q->nsources == 1 ? "" : "s");
    if (r->mini)
        rc_buf_printf(b, "; hit probability %.2f (primary), %.2f (secondary), %s", mq->phit_primary,
                      mq->phit, mq->probed ? "measured by a probe of the view"
                                           : "the paper's miss term");
    else
        rc_buf_printf(b, "; %.0f start-up rays, %.0f pixel samples, %.0f ambient records "
                      "(rpict's ray policy on two small passes, scaled to the full size)",
                      r->render.rpred.startup, r->render.rpred.samples, r->render.rpred.records);
    rc_buf_puts(b, ".</p></section>\n");
}

/* Numbered rings over the cost image where the costliest regions'
** centres fall in the view. */
static void region_marks(RcBuf *b, const Report *r)
{
    const TrcCostScale *s = &r->cost_scale;
    double iw = (double)r->pass_x * s->magnify, ih = (double)r->pass_y * s->magnify;
    rc_buf_printf(b, "<svg viewBox=\"0 0 %d %d\" xmlns=\"http://www.w3.org/2000/svg\" "
                  "aria-hidden=\"true\">", s->width, s->height);
    for (int i = 0; i < r->nregion; i++) {
        const RptRegion *g = &r->region[i];
        double x = s->legend + g->x * iw, y = (1 - g->y) * ih;
        if (!g->seen)
            continue;
        rc_buf_printf(b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"7\" fill=\"none\" stroke=\"#fff\" "
                      "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\" fill=\"#fff\" "
                      "font-size=\"10\" text-anchor=\"middle\">%d</text>", x, y, x, y + 3.5, i + 1);
    }
    rc_buf_puts(b, "</svg>");
}

static void pass_section(RcBuf *b, const Report *r)
{
    rc_buf_printf(b, "<section class=\"pass\"><h2>Where the time goes</h2>\n<p>A low-resolution "
                  "pass of the same render (%d &times; %d pixels, %s): ", r->pass_x, r->pass_y,
                  r->mini ? "one ray a pixel as raycost trace --mini renders"
                          : "rpict's ray policy, the quoted options but the size");
    num(b, r, "pass_rays");
    rc_buf_puts(b, " rays, ");
    num(b, r, "pass_cells_per_ray");
    rc_buf_puts(b, " cells and ");
    num(b, r, "pass_tests_per_ray");
    /* flex-grow by aspect ratio: side by side, the two pictures are as high */
    rc_buf_printf(b, " tests a ray, measured.</p>\n<div class=\"pics\"><figure style=\"flex-grow:"
                  "%.4f\"><img alt=\"the scene, low resolution\" src=\"data:image/png;base64,",
                  (double)r->pass_x / r->pass_y);
    rc_buf_add(b, r->png_picture.s ? r->png_picture.s : "", r->png_picture.len);
    rc_buf_puts(b, "\"><figcaption>The scene (tone-mapped).</figcaption></figure>\n"
                "<figure style=\"flex-grow:");
    rc_buf_printf(b, "%.4f\"><div class=\"over\"><img alt=\"cost per pixel\" "
                  "src=\"data:image/png;base64,",
                  (double)r->cost_scale.width / r->cost_scale.height);
    rc_buf_add(b, r->png_cost.s ? r->png_cost.s : "", r->png_cost.len);
    rc_buf_puts(b, "\">");
    region_marks(b, r);
    rc_buf_puts(b, "</div><figcaption>Cost per pixel: cells entered plus objects tested by all "
                "its rays, log scale from ");
    num(b, r, "cost_lo");
    rc_buf_puts(b, " to ");
    num(b, r, "cost_hi");
    rc_buf_puts(b, "; black: nothing traced there (the ray missed the octree, or rpict interpolated the pixel). The image sums to ");
    num(b, r, "cost_image_sum");
    rc_buf_puts(b, " (the pass's cells + tests: ");
    num(b, r, "pass_cost");
    rc_buf_puts(b, ", of which ");
    num(b, r, "pass_startup_cost");
    rc_buf_puts(b, " before the first pixel, in none). Rings: the costliest regions below."
                "</figcaption></figure></div></section>\n");
}

static void regions_section(RcBuf *b, const Report *r)
{
    rc_buf_printf(b, "<section id=\"regions\"><h2>Costliest octree regions</h2>\n<p class=\"mut\">"
                  "The cost map of raycost estimate: the octree cut at depth %d (%ld regions); "
                  "a region's share is the cell visits and tests that random rays, stopped by "
                  "each leaf's blocking factor, spend there.</p>\n<div class=\"wrap\"><table>"
                  "<tr><th>#</th><th class=\"r\">share</th><th>origin</th><th class=\"r\">size"
                  "</th><th class=\"r\">objects</th><th class=\"r\">full leaves</th><th>in view"
                  "</th></tr>\n", r->region_depth, r->nrows);
    for (int i = 0; i < r->nregion; i++) {
        const RptRegion *g = &r->region[i];
        char key[32];
        snprintf(key, sizeof key, "region_%d_share", i + 1);
        rc_buf_printf(b, "<tr><td>%d</td><td class=\"r\">", i + 1);
        num(b, r, key);
        rc_buf_printf(b, "</td><td>%.4g %.4g %.4g</td><td class=\"r\">%.4g</td><td class=\"r\">"
                      "%ld</td><td class=\"r\">%ld</td><td>", g->cell.org[0],
                      g->cell.org[1], g->cell.org[2], g->cell.size, g->cell.objects,
                      g->cell.full);
        if (r->nview == 1)
            rc_buf_puts(b, r->views[0].seen[i] ? "yes" : "no");
        else
            for (int v = 0, n = 0; v < r->nview; v++)
                if (r->views[v].seen[i]) {
                    rc_buf_puts(b, n++ ? ", " : "");
                    esc(b, r->views[v].name);
                }
        rc_buf_puts(b, "</td></tr>\n");
    }
    rc_buf_puts(b, "</table></div></section>\n");
}

static void row(RcBuf *b, const Report *r, const char *sym, const char *what, const char *key)
{
    rc_buf_printf(b, "<tr><td>%s</td><td>%s</td><td class=\"r\">", sym, what);
    num(b, r, key);
    rc_buf_puts(b, "</td></tr>\n");
}

static void octree_section(RcBuf *b, const Report *r)
{
    rc_buf_puts(b, "<section id=\"octree\"><h2>Octree figures</h2>\n<p class=\"mut\">Reinhard, "
                "Kok &amp; Jansen 1996, eqs 4&ndash;8, from the octree alone.</p>\n"
                "<div class=\"wrap\"><table><tr><th></th><th>figure</th><th class=\"r\">value"
                "</th></tr>\n");
    row(b, r, "", "objects", "objects");
    row(b, r, "", "leaves", "leaves");
    row(b, r, "", "full leaves", "full_leaves");
    row(b, r, "", "deepest leaf", "depth_max");
    row(b, r, "D&#772;", "weighted mean depth (eq 4)", "depth_avg");
    row(b, r, "p&#772;", "mean blocking factor (eq 6)", "blocking_avg");
    row(b, r, "Ct", "cells a ray visits (eq 7)", "Ct");
    row(b, r, "m&#772;", "objects per leaf", "objects_per_leaf");
    row(b, r, "m&#772;Ct", "intersection tests per ray", "tests_per_ray");
    rc_buf_puts(b, "</table></div></section>\n");
}

static void msg_line(RcBuf *b, const RadMsg *m)
{
    rc_buf_printf(b, "<li%s>", m->error ? " class=\"err\"" : "");
    if (m->file) {
        esc(b, m->file);
        if (m->line > 0)
            rc_buf_printf(b, ":%d", m->line);
        rc_buf_puts(b, ": ");
    }
    esc(b, m->error ? "error: " : "");
    esc(b, m->text);
    rc_buf_puts(b, "</li>\n");
}

static void scene_section(RcBuf *b, const Report *r)
{
    const RadCheck *ck = &r->check;
    rc_buf_puts(b, "<section id=\"scene\"><h2>Scene check</h2>\n<p>");
    num(b, r, "objects");
    rc_buf_puts(b, " objects, ");
    num(b, r, "check_errors");
    rc_buf_puts(b, " errors, ");
    num(b, r, "check_warnings");
    rc_buf_puts(b, " warnings.</p>\n");
    if (!r->checked) {
        rc_buf_puts(b, "<p class=\"mut\">The octree holds no scene to check.</p></section>\n");
        return;
    }
    rc_buf_puts(b, "<div class=\"wrap\"><table><tr><th>type</th><th class=\"r\">count</th>"
                "</tr>\n");
    for (int i = 0; i < RAD_NTYPES; i++)
        if (ck->ntype[i])
            rc_buf_printf(b, "<tr><td>%s</td><td class=\"r\">%ld</td></tr>\n",
                          rad_type_name(i), ck->ntype[i]);
    rc_buf_puts(b, "</table></div>\n");
    if (ck->nmsg) {
        rc_buf_puts(b, "<ul class=\"msgs\">\n");
        for (size_t i = 0; i < ck->nmsg && i < RPT_MAXMSGS; i++)
            msg_line(b, &ck->msg[i]);
        rc_buf_puts(b, "</ul>\n");
        if (ck->nmsg > RPT_MAXMSGS)
            rc_buf_printf(b, "<p class=\"mut\">and %zu more (raycost check lists them all).</p>\n",
                          ck->nmsg - RPT_MAXMSGS);
    }
    rc_buf_puts(b, "</section>\n");
}

static void commands_section(RcBuf *b, const Report *r)
{
    rc_buf_puts(b, "<section id=\"commands\"><h2>Reproduce</h2>\n<p class=\"mut\">Each number "
                "above comes from one of these (the pass and the cost map exactly, for the same "
                "seed; times vary with the machine's load).</p>\n");
    for (int i = 0; i < r->ncmd; i++) {
        rc_buf_puts(b, "<p>");
        esc(b, r->cmd[i].what);
        rc_buf_puts(b, ":</p><pre>");
        esc(b, r->cmd[i].line);
        rc_buf_puts(b, "</pre>\n");
    }
    rc_buf_puts(b, "</section>\n");
}

void rpt_html(RcBuf *b, Report *r)
{
    head(b, r);
    rpt_view_load(r, 0);
    r->prefix[0] = '\0';               /* the cards: the view, or all of them */
    headline(b, r);
    for (int i = 0; i < r->nview; i++) {
        rpt_view_load(r, i);
        if (r->nview > 1) {
            rc_buf_puts(b, "<h2 class=\"view\">View ");
            esc(b, r->view_name);
            rc_buf_printf(b, " (%d of %d): rpict at %d &times; %d <small class=\"mut\">", i + 1,
                          r->nview, r->q.xres, r->q.yres);
            esc(b, r->render_args);
            rc_buf_puts(b, "</small></h2>\n");
        }
        time_section(b, r);
        rays_section(b, r);
        pass_section(b, r);
    }
    memset(&r->png_cost, 0, sizeof r->png_cost);       /* lent by the last view */
    memset(&r->png_picture, 0, sizeof r->png_picture);
    r->prefix[0] = '\0';
    regions_section(b, r);
    octree_section(b, r);
    scene_section(b, r);
    commands_section(b, r);
    rc_buf_puts(b, "<footer>Made by raycost report. Predictions follow the paper's model and "
                "this machine's calibration; the pass and the cost image are measured.</footer>\n"
                "</main></body></html>\n");
}
