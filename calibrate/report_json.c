/*
** report_json.c — the quote's JSON twin: the same figures as the page
** (first, under "figures", with the keys the page's data-key attributes
** name), then the tables behind the page.
*/
#include <math.h>
#include <string.h>

#include "calibrate/report.h"

static void jnum(RcBuf *b, double v)
{
    if (isfinite(v))
        rc_buf_printf(b, "%.17g", v);
    else
        rc_buf_puts(b, "null");
}

static void figures(RcBuf *b, const Report *r)
{
    rc_buf_puts(b, "  \"figures\": {");
    for (int i = 0; i < r->nfig; i++) {
        rc_buf_printf(b, "%s\n    \"%s\": ", i ? "," : "", r->fig[i].key);
        jnum(b, r->fig[i].v);
    }
    rc_buf_puts(b, "\n  }");
}

static void render(RcBuf *b, const Report *r)
{
    const RptQuote *q = &r->q;
    rc_buf_puts(b, "{\"name\": ");
    rc_json_quote(b, r->view_name);
    rc_buf_printf(b, ", \"figure_prefix\": \"%s\",\n   \"render\": {\"renderer\": \"%s\", "
                  "\"xres\": %d, \"yres\": %d, \"threads\": %d, \"sources\": %d, \"options\": ",
                  r->prefix, r->mini ? "raycost trace --mini" : "rpict", q->xres, q->yres,
                  q->threads, q->nsources);
    rc_json_quote(b, r->render_args);
    rc_buf_printf(b, ", \"default_view\": %s}", r->default_view ? "true" : "false");
    rc_buf_printf(b, ",\n   \"calibration\": {\"calibrated\": %s, \"file\": ",
                  q->timed ? "true" : "false");
    rc_json_quote(b, r->render.fitpath);
    rc_buf_puts(b, ", \"machine\": ");
    rc_json_quote(b, q->timed ? q->machine : "");
    rc_buf_puts(b, ", \"renderer\": ");
    rc_json_quote(b, q->timed ? q->renderer : "");
    rc_buf_printf(b, ", \"runs\": %d, \"form\": ", q->timed ? q->runs : 0);
    rc_json_quote(b, q->timed ? q->form : "");
    rc_buf_puts(b, "}");
}

static void check(RcBuf *b, const Report *r)
{
    const RadCheck *ck = &r->check;
    int first = 1;
    rc_buf_printf(b, ",\n  \"check\": {\"checked\": %s, \"types\": {", r->checked ? "true" : "false");
    for (int i = 0; r->checked && i < RAD_NTYPES; i++)
        if (ck->ntype[i]) {
            rc_buf_printf(b, "%s\"%s\": %ld", first ? "" : ", ", rad_type_name(i), ck->ntype[i]);
            first = 0;
        }
    rc_buf_puts(b, "}, \"messages\": [");
    for (size_t i = 0; r->checked && i < ck->nmsg && i < RPT_MAXMSGS; i++) {
        const RadMsg *m = &ck->msg[i];
        rc_buf_printf(b, "%s\n    {\"error\": %s, \"file\": ", i ? "," : "",
                      m->error ? "true" : "false");
        rc_json_quote(b, m->file ? m->file : "");
        rc_buf_printf(b, ", \"line\": %d, \"message\": ", m->line);
        rc_json_quote(b, m->text);
        rc_buf_puts(b, "}");
    }
    rc_buf_printf(b, "], \"more_messages\": %zu}",
                  r->checked && ck->nmsg > RPT_MAXMSGS ? ck->nmsg - RPT_MAXMSGS : 0);
}

static void pass(RcBuf *b, const Report *r)
{
    rc_buf_printf(b, ",\n   \"pass\": {\"xres\": %d, \"yres\": %d, \"seed\": 1, \"by_kind\": {",
                  r->pass_x, r->pass_y);
    for (int k = 0; k < TRC_NKINDS; k++) {
        const TrcKindCount *c = &r->pass_cnt.k[k];
        rc_buf_printf(b, "%s\"%s\": {\"rays\": %lld, \"cells\": %lld, \"fullcells\": %lld, "
                      "\"tests\": %lld}", k ? ", " : "", trc_kind_name[k], (long long)c->rays,
                      (long long)c->cells, (long long)c->fullcells, (long long)c->tests);
    }
    rc_buf_puts(b, "},\n    \"cost_image\": ");
    trc_cost_scale_json(b, &r->cost_scale);
    rc_buf_puts(b, "}}");
}

static void regions(RcBuf *b, const Report *r)
{
    rc_buf_printf(b, ",\n  \"regions\": {\"depth\": %d, \"rows\": %ld, \"top\": [", r->region_depth,
                  r->nrows);
    for (int i = 0; i < r->nregion; i++) {
        const RptRegion *g = &r->region[i];
        rc_buf_printf(b, "%s\n    {\"rank\": %d, \"share\": ", i ? "," : "", i + 1);
        jnum(b, g->share);
        rc_buf_printf(b, ", \"org\": [%.17g, %.17g, %.17g], \"size\": %.17g, \"depth\": %d, "
                      "\"leaves\": [%ld, %ld], \"objects\": %ld, \"full\": %ld, \"load\": ",
                      g->cell.org[0], g->cell.org[1], g->cell.org[2], g->cell.size,
                      g->cell.depth, g->cell.leaf0, g->cell.leaf1, g->cell.objects,
                      g->cell.full);
        jnum(b, g->cell.load);
        rc_buf_printf(b, ", \"in_view\": %s", g->seen ? "true" : "false");
        if (g->seen)
            rc_buf_printf(b, ", \"x\": %.6g, \"y\": %.6g", g->x, g->y);
        rc_buf_puts(b, "}");
    }
    rc_buf_puts(b, "]}");
}

void rpt_json(RcBuf *b, Report *r)
{
    rc_buf_puts(b, "{\n");
    figures(b, r);
    rc_buf_puts(b, ",\n  \"inputs\": [");
    for (int i = 0; i < r->ninputs; i++) {
        rc_buf_puts(b, i ? ", " : "");
        rc_json_quote(b, r->inputs[i]);
    }
    rc_buf_puts(b, "]");
    if (r->rif) {
        rc_buf_puts(b, ",\n  \"rif\": ");
        rc_json_quote(b, r->rif);
        rc_buf_puts(b, ", \"octree\": ");
        rc_json_quote(b, r->rifoct);
    }
    rc_buf_puts(b, ",\n  \"views\": [");
    for (int i = 0; i < r->nview; i++) {
        rpt_view_load(r, i);
        rc_buf_puts(b, i ? ",\n  " : "\n  ");
        render(b, r);
        pass(b, r);
    }
    rc_buf_puts(b, "]");
    memset(&r->png_cost, 0, sizeof r->png_cost);       /* lent by the last view */
    memset(&r->png_picture, 0, sizeof r->png_picture);
    r->prefix[0] = '\0';
    check(b, r);
    regions(b, r);
    rc_buf_puts(b, ",\n  \"commands\": [");
    for (int i = 0; i < r->ncmd; i++) {
        rc_buf_printf(b, "%s\n    {\"what\": ", i ? "," : "");
        rc_json_quote(b, r->cmd[i].what);
        rc_buf_puts(b, ", \"command\": ");
        rc_json_quote(b, r->cmd[i].line);
        rc_buf_puts(b, "}");
    }
    rc_buf_puts(b, "]\n}\n");
}
