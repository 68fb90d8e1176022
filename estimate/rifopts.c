/*
** rifopts.c — rad's table of rendering options: QUALITY picks a column,
** DETAIL, PENUMBRAS and VARIABILITY a row, the zone and the octree cube
** give -ar and -ms, EXPOSURE (or the zone's kind) -av.  Spec rpict.md
** §11.2 has the table; the strings below are rad's, byte for byte, as
** rpict is handed them.
*/
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "estimate/rifint.h"

void rif_addarg(RcBuf *b, const char *arg)
{
    rc_buf_putc(b, ' ');
    rc_buf_puts(b, arg);
}

const char *rif_skip_words(const char *s, int n)
{
    while (isspace((unsigned char)*s))
        s++;
    while (n-- > 0) {
        while (*s && !isspace((unsigned char)*s))
            s++;
        while (isspace((unsigned char)*s))
            s++;
    }
    return s;
}

void rif_first_word(char *dst, size_t n, const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    while (n > 1 && *s && !isspace((unsigned char)*s)) {
        *dst++ = *s++;
        n--;
    }
    *dst = '\0';
}

/* The zone's extents; a zone rad cannot read, or a flat one, is an error. */
static int zone_size(Rif *r, double siz[3])
{
    double org[3];
    if (sscanf(rif_val(r, RV_ZONE), "%*s %lf %lf %lf %lf %lf %lf", &org[0], &siz[0], &org[1],
               &siz[1], &org[2], &siz[2]) != 6)
        return rif_fail(r, RV_ZONE, "ZONE wants I or E and six numbers, xmin xmax ymin ymax"
                        " zmin zmax");
    for (int k = 0; k < 3; k++)
        siz[k] -= org[k];
    if (siz[0] <= RC_FTINY || siz[1] <= RC_FTINY || siz[2] <= RC_FTINY)
        return rif_fail(r, RV_ZONE, "ZONE '%s' is flat or inside out%s", rif_val(r, RV_ZONE),
                        r->v[RV_ZONE].first->line == 0 ? " (the scene's box: is the scene empty?)"
                                                       : "");
    return 0;
}

/* -av: from EXPOSURE (a stop count when signed, else a multiplier), else
** bright outdoors or dim indoors. */
static int amb_value(Rif *r, double *av)
{
    const char *e = rif_val(r, RV_EXPOSURE);
    if (e) {
        *av = (e[0] == '+' || e[0] == '-') ? .18 / pow(2., atof(e)) : .18 / atof(e);
        return 0;
    }
    switch (rif_let(r, RV_ZONE)) {
    case 'E': *av = 10.; return 0;
    case 'I': *av = .01; return 0;
    }
    return rif_fail(r, RV_ZONE, "ZONE must start with I (interior) or E (exterior)");
}

static void amb_file(Rif *r, RcBuf *op)
{
    if (rif_val(r, RV_AMBFILE))
        rc_buf_printf(op, " -af %s", rif_val(r, RV_AMBFILE));
    else
        r->overture = 0;
}

static int low_opts(Rif *r, RcBuf *op, RcBuf *po)
{
    static const char *const ps[3] = { "-ps 16", "-ps 8", "-ps 4" };
    static const char *const dp[3] = { "-dp 64", "-dp 128", "-dp 256" };
    static const char *const aa[3] = { "-aa .3 -ad 256", "-aa .25 -ad 512", "-aa .2 -ad 1024" };
    double siz[3], org[3], d, av;
    int det = rif_let(r, RV_DETAIL), k = det == 'L' ? 0 : det == 'M' ? 1 : 2;
    int var = rif_let(r, RV_VARIABILITY), j = var == 'L' ? 0 : var == 'M' ? 1 : 2;

    if (zone_size(r, siz) < 0 || rif_cube(r, org, &d) < 0)
        return -1;
    d *= 3. / (siz[0] + siz[1] + siz[2]);
    rif_addarg(po, ps[k]);
    rif_addarg(op, dp[k]);
    rc_buf_printf(op, " -ar %d", (int)((8 << k) * d));
    rif_addarg(po, "-pt .16");
    rif_addarg(op, rif_let(r, RV_PENUMBRAS) == 'T' ? "-ds .4" : "-ds 0");
    rif_addarg(op, "-dt .1 -dc .5 -dr 0 -ss 0 -st .5");
    amb_file(r, op);
    rif_addarg(op, aa[j]);
    rif_addarg(op, "-as 0");
    if (amb_value(r, &av) < 0)
        return -1;
    rc_buf_printf(op, " -av %.2g %.2g %.2g", av, av, av);
    rif_addarg(op, "-lr 6 -lw .001");
    return 0;
}

/* Medium and high quality share their shape; the figures differ. */
typedef struct QualTable {
    const char *ps_pen[3], *ps[3], *dp[3];
    int ar[3];
    double ms[3];
    const char *pt, *ds_pen, *ds, *fixed, *aa[3], *tail;
    int ab_plus;            /* high quality adds one bounce, always */
} QualTable;

static const QualTable medium = {
    { "-ps 4", "-ps 3", "-ps 2" }, { "-ps 8", "-ps 6", "-ps 4" },
    { "-dp 256", "-dp 512", "-dp 1024" }, { 16, 32, 64 }, { 20., 40., 80. },
    "-pt .08", "-ds .2 -dj .9", "-ds .3", "-dt .07 -dc .7 -dr 1 -ss 1 -st .1",
    { "-aa .2 -ad 329 -as 42", "-aa .15 -ad 800 -as 128", "-aa .1 -ad 1536 -as 392" },
    "-lr 8 -lw 1e-4", 0,
};
static const QualTable high = {
    { "-ps 1", "-ps 1", "-ps 1" }, { "-ps 8", "-ps 5", "-ps 3" },
    { "-dp 1024", "-dp 2048", "-dp 4096" }, { 32, 64, 128 }, { 40., 80., 160. },
    "-pt .04", "-ds .1 -dj .9", "-ds .2", "-dt .04 -dc .9 -dr 3 -ss 16 -st .01",
    { "-aa .125 -ad 512 -as 64", "-aa .1 -ad 1536 -as 768", "-aa .075 -ad 4096 -as 2048" },
    "-lr 12 -lw 5e-6", 1,
};

static int mid_high_opts(Rif *r, const QualTable *q, RcBuf *op, RcBuf *po)
{
    double siz[3], org[3], d, asz, av;
    int det = rif_let(r, RV_DETAIL), k = det == 'L' ? 0 : det == 'M' ? 1 : 2;
    int var = rif_let(r, RV_VARIABILITY), j = var == 'L' ? 0 : var == 'M' ? 1 : 2;
    int pen = rif_let(r, RV_PENUMBRAS) == 'T';

    if (zone_size(r, siz) < 0 || rif_cube(r, org, &d) < 0)
        return -1;
    asz = (siz[0] + siz[1] + siz[2]) / 3.;
    d /= asz;
    rif_addarg(po, pen ? q->ps_pen[k] : q->ps[k]);
    rif_addarg(op, q->dp[k]);
    rc_buf_printf(op, " -ar %d", (int)(q->ar[k] * d));
    rc_buf_printf(op, " -ms %.2g", asz / q->ms[k]);
    rif_addarg(po, q->pt);
    rif_addarg(op, pen ? q->ds_pen : q->ds);
    rif_addarg(op, q->fixed);
    r->overture = atoi(rif_val(r, RV_INDIRECT)) + q->ab_plus;
    if (q->ab_plus || r->overture)
        rc_buf_printf(op, " -ab %d", r->overture);
    amb_file(r, op);
    rif_addarg(op, q->aa[j]);
    if (amb_value(r, &av) < 0)
        return -1;
    rc_buf_printf(op, " -av %.2g %.2g %.2g", av, av, av);
    rif_addarg(op, q->tail);
    return 0;
}

/* -ap from a photon map variable: file [photons [bandwidth ...]]. */
static void photon_opt(Rif *r, int v, RcBuf *op)
{
    const char *s = rif_val(r, v), *bw;
    char f[4096];
    if (s == NULL)
        return;
    bw = rif_skip_words(s, 2);
    rif_first_word(f, sizeof f, s);
    rif_addarg(op, "-ap");
    rif_addarg(op, f);
    if (atoi(bw) > 0)
        rif_addarg(op, bw);
}

int rif_render_opts(Rif *r, RcBuf *op, RcBuf *po)
{
    const char *ren = rif_val(r, RV_RENDER), *rp = rif_val(r, RV_RPICT);
    int q = rif_let(r, RV_QUALITY), rc;
    photon_opt(r, RV_PGMAP, op);
    rc = q == 'L' ? low_opts(r, op, po) : mid_high_opts(r, q == 'M' ? &medium : &high, op, po);
    if (rc < 0)
        return -1;
    photon_opt(r, RV_PCMAP, op);
    if (ren) {
        const char *aa = strstr(ren, "-aa ");
        rif_addarg(op, ren);
        if (aa && atof(aa + 4) <= RC_FTINY)    /* no ambient cache to fill */
            r->overture = 0;
    }
    if (rp) {
        if (rp[0] != '-') {
            char w[4096];
            rif_first_word(w, sizeof w, rp);
            if ((r->c_rpict = rif_strdup(r, w)) == NULL)
                return -1;
            rif_addarg(po, rif_skip_words(rp, 1));
        } else {
            rif_addarg(po, rp);
        }
    }
    if (op->oom || po->oom)
        return rc_fail(r->err, r->path, 0, "out of memory planning the run");
    return 0;
}

void rif_pfilt_opts(Rif *r, RcBuf *po)
{
    const char *e = rif_val(r, RV_EXPOSURE), *pf = rif_val(r, RV_PFILT);
    if (e) {
        rif_addarg(po, "-1 -e");
        rif_addarg(po, e);
    }
    switch (rif_let(r, RV_QUALITY)) {
    case 'M': rif_addarg(po, "-r .6"); break;
    case 'H': rif_addarg(po, "-m .25"); break;
    }
    if (pf) {
        if (pf[0] != '-') {
            char w[4096];
            rif_first_word(w, sizeof w, pf);
            r->c_pfilt = rif_strdup(r, w);
            rif_addarg(po, rif_skip_words(pf, 1));
        } else {
            rif_addarg(po, pf);
        }
    }
}
