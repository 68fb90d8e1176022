/*
** report.h — private to calibrate/: `raycost report`, the quote a render
** service hands a customer.  One self-contained HTML page (and a JSON twin
** of the same content) from one scene: the check's summary and warnings,
** the paper's octree figures, the predicted time, rays by kind, the cost
** image of a low-resolution pass beside its picture, the costliest octree
** regions and the commands that give every number again.
**
**   report.c       the command: options, reading the scene, the order of work
**   report_pass.c  the low-resolution pass and its two pictures; the regions
**   report_fmt.c   numbers for people (2.3 h, 14 M), base64, the figure list
**   report_html.c  the page
**   report_json.c  its twin
*/
#ifndef CALIBRATE_REPORT_H
#define CALIBRATE_REPORT_H

#include "calibrate/calibrate.h"
#include "estimate/costmap.h"
#include "estimate/render.h"     /* the prediction of `raycost estimate -x ...` */
#include "rad/check.h"

#define RPT_MAXFIGS     1024
#define RPT_MAXREGIONS  10
#define RPT_MAXVIEWS    32      /* views of one .rif */
#define RPT_MAXCMDS     (8 + 2 * RPT_MAXVIEWS)
#define RPT_MAXMSGS     40      /* check messages listed; the rest are counted */

/* How a figure reads for people (report_fmt.c). */
enum { RPT_COUNT, RPT_SECONDS, RPT_HOURS, RPT_RATIO, RPT_PERCENT };

/* One number the page shows: the key it has in the JSON twin and in the
** page's data-key attribute, its exact value and how it reads. */
typedef struct RptFig {
    char        key[48];
    double      v;
    int         kind;
} RptFig;

/* One of the costliest octree regions (a cost map row). */
typedef struct RptRegion {
    EstCell cell;
    double  share;              /* of the map's load */
    int     seen;               /* its centre falls in the view */
    double  x, y;               /* where, in [0,1]^2, y up */
} RptRegion;

typedef struct RptCmd {
    char        what[128];      /* which numbers it gives */
    char        line[2048];
} RptCmd;

/* The prediction, whichever renderer it is for: rpict (the default) or
** raycost trace --mini. */
typedef struct RptQuote {
    int    xres, yres;
    double rays[TRC_NKINDS], total;
    int    nsources;
    int    timed;                   /* the machine has a calibration for it */
    double cpu, lo, hi;             /* CPU seconds and their range */
    double range_percent, loo_percent;
    int    threads;                 /* of the render (rpict: 1) */
    double wall;
    int    runs;                    /* calibration runs fitted */
    char   renderer[256], machine[256], form[256];
} RptQuote;

/* One view's part of the quote (a .rif has several); the Report's own
** fields of the same names hold the view being worked on. */
typedef struct RptView {
    char         name[64];
    EstRenderOpts render;
    char         render_args[1024];
    RptQuote     q;
    int          pass_side, pass_x, pass_y;
    TrcCounts    pass_cnt, pass_startup;
    double       pass_cpu;
    TrcCostScale cost_scale;
    RcBuf        png_cost, png_picture;
    int          seen[RPT_MAXREGIONS];
    double       rx[RPT_MAXREGIONS], ry[RPT_MAXREGIONS];
} RptView;

typedef struct Report {
    /* options */
    char      **inputs;
    int         ninputs;
    const char *out;            /* -o page.html */
    int         json;           /* --json: the twin on stdout */
    const char *calib;          /* -c */
    OctParams   op;
    RadOptions  ro;
    EstOptions  eo;
    int         mini;           /* --mini: quote raycost trace --mini, not rpict */
    EstRenderOpts render;       /* the render's options (rpict's, or -x -y -ab ...) */
    char        render_args[1024];  /* those options as given, for the commands */
    int         pass_max;       /* --pass-x: the pass's largest side */
    double      pass_budget;    /* --pass-rays: predicted rays it may take */
    int         region_depth;   /* --region-depth */
    char        oconv_args[256];/* -n -r -b -f as given, for the commands */
    int         default_view;   /* no view given: rad's X view of the cube */
    /* what was found */
    OctTree    *tree;
    int         from_oct;       /* the input was an octree */
    RadCheck    check;
    int         checked;
    EstResult   est;
    RptQuote    q;
    /* the pass */
    int         pass_side;      /* the -x and -y asked of the pass */
    int         pass_x, pass_y; /* what it got (the view's aspect) */
    TrcCounts   pass_cnt;       /* every walk of the pass */
    TrcCounts   pass_startup;   /* of those, rpict's start-up (in no pixel) */
    double      pass_cpu;
    TrcCostScale cost_scale;
    RcBuf       png_cost, png_picture;  /* base64 */
    /* the regions */
    RptRegion   region[RPT_MAXREGIONS];
    int         nregion;
    long        nrows;          /* rows of the cost map */
    /* the views: one, or a .rif's */
    const char *rif;            /* the input was this control file */
    char        rifoct[1024];   /* the octree its rpict runs read */
    char        view_name[64];  /* of the view being worked on */
    RptView    *views;          /* nview of them (rc_alloc'ed) */
    int         nview;
    char        prefix[24];     /* of figure keys: "" or "view2_" */
    /* the page's numbers and commands */
    RptFig      fig[RPT_MAXFIGS];
    int         nfig;
    RptCmd      cmd[RPT_MAXCMDS];
    int         ncmd;
} Report;

int  cmd_report_main(int argc, char **argv);

/* report_pass.c */
int  rpt_pass(Report *r, RcErr *err);
int  rpt_regions(Report *r, RcErr *err);
/* Where the regions' centres fall in the current view. */
void rpt_locate(Report *r);
/* The current view into views[i], or views[i] back into it; and the
** figure key prefix of view i. */
void rpt_view_save(Report *r, int i);
void rpt_view_load(Report *r, int i);

/* report_fmt.c */
/* v for people: "14 M", "2.3 h", "0.42"; into buf (n >= 32). */
const char *rpt_human(double v, int kind, char *buf, size_t n);
void rpt_base64(RcBuf *b, const unsigned char *d, size_t n);
/* Append a figure, its key after r->prefix (quietly ignored past RPT_MAXFIGS). */
void rpt_fig(Report *r, const char *key, double v, int kind);
/* The figure r->prefix + key, NULL if none. */
const RptFig *rpt_fig_find(const Report *r, const char *key);
/* Fill r->fig and r->cmd from what was found. */
void rpt_collect(Report *r);

/* report_html.c, report_json.c */
void rpt_html(RcBuf *b, Report *r);
void rpt_json(RcBuf *b, Report *r);

#endif
