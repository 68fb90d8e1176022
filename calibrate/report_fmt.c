/*
** report_fmt.c — the quote's numbers: how they read for people (two
** significant figures and a unit: 14 M rays, 2.3 h), the list of figures
** the page and its twin share, and the commands that give them again.
*/
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "calibrate/report.h"

/* Two significant figures, three from 100 up: "2.3", "14", "140". */
static void sig(char *buf, size_t n, double x, const char *unit)
{
    if (fabs(x) >= 99.5)
        snprintf(buf, n, "%.0f%s", x, unit);
    else if (fabs(x) >= 9.95)
        snprintf(buf, n, "%.0f%s", x, unit);
    else if (fabs(x) >= 0.995 || x == 0)
        snprintf(buf, n, "%.1f%s", x, unit);
    else {              /* fixed point, two significant figures: 0.42, 0.000015 */
        int dec = 1 - (int)floor(log10(fabs(x)));
        snprintf(buf, n, "%.*f%s", dec > 12 ? 12 : dec, x, unit);
    }
}

static void count(char *buf, size_t n, double v)
{
    static const struct { double f; const char *u; } units[] = {
        { 1e12, " T" }, { 1e9, " G" }, { 1e6, " M" }, { 1e3, " k" }
    };
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (fabs(v) >= units[i].f * 0.9995) {
            sig(buf, n, v / units[i].f, units[i].u);
            return;
        }
    snprintf(buf, n, "%.0f", v);
}

static void seconds(char *buf, size_t n, double s)
{
    if (s < 59.5)
        sig(buf, n, s, " s");
    else if (s < 3600 * 0.9995)
        sig(buf, n, s / 60, " min");
    else if (s < 86400 * 2)
        sig(buf, n, s / 3600, " h");
    else
        sig(buf, n, s / 86400, " d");
}

const char *rpt_human(double v, int kind, char *buf, size_t n)
{
    if (!isfinite(v))
        snprintf(buf, n, "n/a");
    else if (kind == RPT_COUNT)
        count(buf, n, v);
    else if (kind == RPT_SECONDS)
        seconds(buf, n, v);
    else if (kind == RPT_HOURS)
        sig(buf, n, v, "");
    else if (kind == RPT_PERCENT)
        sig(buf, n, v, " %");
    else
        snprintf(buf, n, "%.3g", v);
    return buf;
}

void rpt_base64(RcBuf *b, const unsigned char *d, size_t n)
{
    static const char abc[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)d[i] << 16 | (i + 1 < n ? (unsigned)d[i + 1] << 8 : 0)
                     | (i + 2 < n ? d[i + 2] : 0);
        char q[4] = { abc[v >> 18], abc[v >> 12 & 63],
                      i + 1 < n ? abc[v >> 6 & 63] : '=', i + 2 < n ? abc[v & 63] : '=' };
        rc_buf_add(b, q, 4);
    }
}

void rpt_fig(Report *r, const char *key, double v, int kind)
{
    RptFig *f;
    if (r->nfig >= RPT_MAXFIGS)
        return;
    f = &r->fig[r->nfig++];
    snprintf(f->key, sizeof f->key, "%s%s", r->prefix, key);
    f->v = v;
    f->kind = kind;
}

const RptFig *rpt_fig_find(const Report *r, const char *key)
{
    char k[64];
    snprintf(k, sizeof k, "%s%s", r->prefix, key);
    for (int i = 0; i < r->nfig; i++)
        if (!strcmp(r->fig[i].key, k))
            return &r->fig[i];
    return NULL;
}

/* ---- the figures ---------------------------------------------------------- */

static const char *const kind_key[EST_NKINDS] = {
    "rays_primary", "rays_shadow", "rays_diffuse", "rays_specular", "rays_transmitted"
};

static void octree_figures(Report *r)
{
    const EstResult *e = &r->est;
    rpt_fig(r, "objects", e->objects, RPT_COUNT);
    rpt_fig(r, "check_errors", r->checked ? r->check.nerr : 0, RPT_COUNT);
    rpt_fig(r, "check_warnings", r->checked ? r->check.nwarn : 0, RPT_COUNT);
    rpt_fig(r, "leaves", e->leaves, RPT_COUNT);
    rpt_fig(r, "full_leaves", e->full, RPT_COUNT);
    rpt_fig(r, "depth_max", e->maxdepth, RPT_COUNT);
    rpt_fig(r, "depth_avg", e->dbar, RPT_RATIO);
    rpt_fig(r, "blocking_avg", e->p8, RPT_RATIO);
    rpt_fig(r, "Ct", e->ct.ct, RPT_RATIO);
    rpt_fig(r, "objects_per_leaf", e->m_all, RPT_RATIO);
    rpt_fig(r, "tests_per_ray", e->mct, RPT_RATIO);
}

static void prediction_figures(Report *r)
{
    const RptQuote *q = &r->q;
    rpt_fig(r, "rays", q->total, RPT_COUNT);
    for (int k = 0; k < EST_NKINDS; k++)
        rpt_fig(r, kind_key[k], q->rays[k], RPT_COUNT);
    if (!q->timed)
        return;
    rpt_fig(r, "cpu_seconds", q->cpu, RPT_SECONDS);
    rpt_fig(r, "core_hours", q->cpu / 3600, RPT_HOURS);
    rpt_fig(r, "wall_seconds", q->wall, RPT_SECONDS);
    rpt_fig(r, "cpu_seconds_low", q->lo, RPT_SECONDS);
    rpt_fig(r, "cpu_seconds_high", q->hi, RPT_SECONDS);
    rpt_fig(r, "range_percent", q->range_percent, RPT_PERCENT);
    rpt_fig(r, "loo_error_percent", q->loo_percent, RPT_PERCENT);
}

static void pass_figures(Report *r)
{
    int64_t rays = 0, cells = 0, tests = 0, startup = 0;
    for (int k = 0; k < TRC_NKINDS; k++) {
        rays += r->pass_cnt.k[k].rays;
        cells += r->pass_cnt.k[k].cells;
        tests += r->pass_cnt.k[k].tests;
        startup += r->pass_startup.k[k].cells + r->pass_startup.k[k].tests;
    }
    rpt_fig(r, "pass_rays", (double)rays, RPT_COUNT);
    rpt_fig(r, "pass_cells_per_ray", rays ? (double)cells / rays : 0, RPT_RATIO);
    rpt_fig(r, "pass_tests_per_ray", rays ? (double)tests / rays : 0, RPT_RATIO);
    rpt_fig(r, "pass_cost", (double)(cells + tests), RPT_COUNT);
    rpt_fig(r, "pass_startup_cost", (double)startup, RPT_COUNT);
    rpt_fig(r, "cost_image_sum", r->cost_scale.sum, RPT_COUNT);
    rpt_fig(r, "cost_lo", r->cost_scale.lo, RPT_COUNT);
    rpt_fig(r, "cost_hi", r->cost_scale.hi, RPT_COUNT);
    rpt_fig(r, "pass_cpu_seconds", r->pass_cpu, RPT_SECONDS);
}

/* ---- the commands --------------------------------------------------------- */

static void cmd_add(Report *r, const char *what, const char *fmt, ...)
        __attribute__((format(printf, 3, 4)));

static void cmd_add(Report *r, const char *what, const char *fmt, ...)
{
    va_list ap;
    RptCmd *c;
    if (r->ncmd >= RPT_MAXCMDS)
        return;
    c = &r->cmd[r->ncmd++];
    if (r->nview > 1)
        snprintf(c->what, sizeof c->what, "view %s: %s", r->view_name, what);
    else
        snprintf(c->what, sizeof c->what, "%s", what);
    va_start(ap, fmt);
    vsnprintf(c->line, sizeof c->line, fmt, ap);
    va_end(ap);
}

/* The scene as the commands name it, quoted for the shell: the files
** given, or the octree a .rif's runs read. */
static void scene_words(const Report *r, RcBuf *b)
{
    if (r->rif) {
        rc_buf_putc(b, ' ');
        rad_quote_word(b, r->rifoct);
        return;
    }
    for (int i = 0; i < r->ninputs; i++) {
        rc_buf_putc(b, ' ');
        rad_quote_word(b, r->inputs[i]);
    }
}

typedef struct CmdWords {
    RcBuf sc, calib;
    const char *scene, *oconv, *mini;
    int own_oct;                /* trace builds with oconv's defaults: give it the octree */
} CmdWords;

static void shared_commands(Report *r, CmdWords *w)
{
    if (r->rif) {
        RcBuf f = { 0 };
        rad_quote_word(&f, r->rif);
        cmd_add(r, "the views and their rpict options, as rad would run them",
                "raycost rif --json %s", f.s ? f.s : "");
        rc_buf_free(&f);
    } else if (!r->from_oct)
        cmd_add(r, "the scene summary and warnings", "raycost check%s", w->scene);
    cmd_add(r, "the octree figures (eqs 4-8)", "raycost estimate%s%s --json%s", w->oconv,
            w->calib.s ? w->calib.s : "", w->scene);
    if (w->own_oct)
        cmd_add(r, "the octree the passes render", "raycost oconv%s%s > scene.oct",
                r->oconv_args, w->scene);
    cmd_add(r, "the costliest regions (sort by load)",
            "raycost estimate%s --cost-map regions.csv --cost-depth %d%s", w->oconv,
            r->region_depth, w->scene);
}

static void view_commands(Report *r, const CmdWords *w)
{
    cmd_add(r, "rays by kind and the predicted time", "raycost estimate%s%s%s%s --json%s",
            w->oconv, w->calib.s ? w->calib.s : "", w->mini, r->render_args, w->scene);
    cmd_add(r, "the low-resolution pass, its picture and cost image",
            "raycost trace%s%s -x %d -y %d%s -o picture.png --cost-image cost.png --json%s",
            w->mini, r->render_args, r->pass_side, r->pass_side,
            r->mini ? " -s 1 -q --no-predict" : "", w->own_oct ? " scene.oct" : w->scene);
}

static void totals(Report *r)
{
    double rays = 0, cpu = 0;
    int timed = 1;
    for (int i = 0; i < r->nview; i++) {
        rays += r->views[i].q.total;
        cpu += r->views[i].q.cpu;
        timed &= r->views[i].q.timed;
    }
    rpt_fig(r, "rays", rays, RPT_COUNT);
    if (timed) {
        rpt_fig(r, "cpu_seconds", cpu, RPT_SECONDS);
        rpt_fig(r, "core_hours", cpu / 3600, RPT_HOURS);
    }
}

void rpt_collect(Report *r)
{
    static const char *const keys[RPT_MAXREGIONS] = {
        "region_1_share", "region_2_share", "region_3_share", "region_4_share",
        "region_5_share", "region_6_share", "region_7_share", "region_8_share",
        "region_9_share", "region_10_share"
    };
    CmdWords w = { { 0 }, { 0 }, "", "", "", 0 };
    r->nfig = r->ncmd = 0;
    r->prefix[0] = '\0';
    octree_figures(r);
    for (int i = 0; i < r->nregion; i++)
        rpt_fig(r, keys[i], 100 * r->region[i].share, RPT_PERCENT);
    if (r->nview > 1)
        totals(r);
    scene_words(r, &w.sc);
    w.scene = w.sc.s ? w.sc.s : "";
    w.oconv = r->from_oct ? "" : r->oconv_args;
    w.mini = r->mini ? " --mini" : "";
    w.own_oct = !r->from_oct && r->oconv_args[0];
    if (r->calib) {
        rc_buf_puts(&w.calib, " -c ");
        rad_quote_word(&w.calib, r->calib);
    }
    shared_commands(r, &w);
    for (int i = 0; i < r->nview; i++) {
        rpt_view_load(r, i);
        prediction_figures(r);
        pass_figures(r);
        view_commands(r, &w);
    }
    memset(&r->png_cost, 0, sizeof r->png_cost);       /* lent by the last view */
    memset(&r->png_picture, 0, sizeof r->png_picture);
    r->prefix[0] = '\0';
    rc_buf_free(&w.sc);
    rc_buf_free(&w.calib);
}
