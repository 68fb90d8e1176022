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

#define RPT_MAXFIGS     64
#define RPT_MAXREGIONS  10
#define RPT_MAXCMDS     8
#define RPT_MAXMSGS     40      /* check messages listed; the rest are counted */

/* How a figure reads for people (report_fmt.c). */
enum { RPT_COUNT, RPT_SECONDS, RPT_HOURS, RPT_RATIO, RPT_PERCENT };

/* One number the page shows: the key it has in the JSON twin and in the
** page's data-key attribute, its exact value and how it reads. */
typedef struct RptFig {
    const char *key;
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
    const char *what;           /* which numbers it gives */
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

/* report_fmt.c */
/* v for people: "14 M", "2.3 h", "0.42"; into buf (n >= 32). */
const char *rpt_human(double v, int kind, char *buf, size_t n);
void rpt_base64(RcBuf *b, const unsigned char *d, size_t n);
/* Append a figure (quietly ignored past RPT_MAXFIGS). */
void rpt_fig(Report *r, const char *key, double v, int kind);
const RptFig *rpt_fig_find(const Report *r, const char *key);
/* Fill r->fig and r->cmd from what was found. */
void rpt_collect(Report *r);

/* report_html.c, report_json.c */
void rpt_html(RcBuf *b, const Report *r);
void rpt_json(RcBuf *b, const Report *r);

#endif
