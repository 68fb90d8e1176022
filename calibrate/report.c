/*
** report.c — `raycost report`: read the scene, check it, estimate it,
** predict the render, make the low-resolution pass and the cost map, and
** write the quote (HTML, -o) and its JSON twin (--json).
*/
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "calibrate/report.h"

static const char usage_text[] =
"usage: raycost report [estimate options] [render options] scene.oct|scene.rad ...\n"
"                      -o quote.html [--json]\n"
"       raycost report [estimate options] file.rif -o quote.html [--json]\n"
"\n"
"Writes the quote of a render as one self-contained HTML page (no scripts,\n"
"no files beside it): the scene check's summary and warnings, the paper's\n"
"octree figures, the predicted CPU time and core-hours with their range and\n"
"the calibration behind them, rays by kind, the cost image of a\n"
"low-resolution pass beside its picture, the ten costliest octree regions,\n"
"and the commands that give every number again.  A rad control file (.rif)\n"
"quotes each of its views with the rpict options rad would give it, on the\n"
"octree it names (which must exist).\n"
"\n"
"  -o FILE          the page (.html)\n"
"  --json           the same content as one JSON object on stdout\n"
"  -n N -r N -b x y z s -f   oconv's options, for scene files\n"
"  --blocking=box|area|paper  as raycost estimate\n"
"  -c FILE          calibration file (default: calibrate's)\n"
"  rpict's options  the render quoted (-x -y -ab -aa -ad -ps -dt ..., rpict's\n"
"                   defaults), as raycost estimate and raycost trace read them\n"
"  --mini           quote raycost trace --mini instead (-x -y -ab -ad -lr -lw -t)\n"
"  -vp -vd -vu -vh -vv -vt -vf ...  its view; none: Radiance rad's default\n"
"                   view X of the octree cube\n"
"  --pass-x N       largest side of the low-resolution pass (default 64)\n"
"  --pass-rays N    shrink the pass so it takes about N rays (default 2000000)\n"
"  --region-depth D the cost map's regions are the subtrees at depth D (default 3)\n"
"  -w               no warnings   --allow-commands  run !commands other than\n"
"                   xform and genbox\n";

static int ends_with(const char *s, const char *e)
{
    size_t n = strlen(s), k = strlen(e);
    return n >= k && !strcmp(s + n - k, e);
}

static int bad(RcErr *err, const char *what, const char *opt)
{
    return rc_fail(err, NULL, 0, "%s %s (try -h)", opt, what);
}

/* oconv's options, kept as text for the reproducing commands too. */
static int oconv_option(Report *r, int argc, char **argv, int i, RcErr *err)
{
    const char *s = argv[i];
    size_t n = strlen(r->oconv_args);
    int k;
    if (!strcmp(s, "-f")) {
        r->op.frozen = 1;
        k = 1;
    } else if (!strcmp(s, "-n") || !strcmp(s, "-r")) {
        int v;
        if (rc_int_option(s, i + 1 < argc ? argv[i + 1] : NULL, 1, 1 << 30, &v, err) < 0)
            return -1;
        *(s[1] == 'n' ? &r->op.objlim : &r->op.resolu) = v;
        k = 2;
    } else if (!strcmp(s, "-b")) {
        for (int j = 0; j < 4; j++) {
            char *end;
            if (i + 1 + j >= argc)
                return bad(err, "needs 4 numbers", s);
            r->op.bcube[j] = strtod(argv[i + 1 + j], &end);
            if (*end || end == argv[i + 1 + j])
                return bad(err, "needs 4 numbers", s);
        }
        r->op.have_cube = 1;
        k = 5;
    } else
        return 0;
    for (int j = 0; j < k && n < sizeof r->oconv_args - 1; j++)
        n += snprintf(r->oconv_args + n, sizeof r->oconv_args - n, " %s", argv[i + j]);
    return k;
}

static int count_option(const char *s, const char *v, int lo, int *out, RcErr *err)
{
    return rc_int_option(s, v, lo, 1 << 30, out, err);
}

/* A render option (raycost estimate's reading of it), kept as given for
** the commands.  Words consumed, 0 if not one, -1 if bad. */
static int render_option(Report *r, int argc, char **argv, int i)
{
    int k = est_render_parse(&r->render, argc, argv, i);
    size_t n = strlen(r->render_args);
    if (k <= 0 || !strcmp(argv[i], "--mini"))
        return k;
    for (int j = 0; j < k && n < sizeof r->render_args - 1; j++) {
        RcBuf w = { 0 };
        rad_quote_word(&w, argv[i + j]);
        n += snprintf(r->render_args + n, sizeof r->render_args - n, " %s", w.s ? w.s : "");
        rc_buf_free(&w);
    }
    return k;
}

static int parse(Report *r, int argc, char **argv, RcErr *err)
{
    int i, k, v;
    for (i = 1; i < argc; i++) {
        const char *s = argv[i], *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (s[0] != '-' || !s[1]) {
            r->inputs[r->ninputs++] = argv[i];
        } else if (!strcmp(s, "-o")) {
            if (!next)
                return bad(err, "needs a file name", s);
            r->out = argv[++i];
        } else if (!strcmp(s, "--json")) {
            r->json = 1;
        } else if (!strcmp(s, "-c")) {
            if (!next)
                return bad(err, "needs a file name", s);
            r->calib = argv[++i];
        } else if (!strcmp(s, "-w")) {
            rc_set_warnings(0);
        } else if (!strcmp(s, "--allow-commands")) {
            r->ro.allow_commands = 1;
        } else if (!strncmp(s, "--blocking=", 11)) {
            const char *m = s + 11;
            if (!strcmp(m, "box")) r->eo.blocking = EST_BLOCK_BOX;
            else if (!strcmp(m, "area")) r->eo.blocking = EST_BLOCK_AREA;
            else if (!strcmp(m, "paper")) r->eo.blocking = EST_BLOCK_PAPER;
            else return bad(err, "wants box, area or paper", "--blocking");
        } else if (!strcmp(s, "--pass-x")) {
            if (count_option(s, next, 4, &r->pass_max, err) < 0 || r->pass_max > 1024)
                return bad(err, "wants 4..1024", s);
            i++;
        } else if (!strcmp(s, "--pass-rays")) {
            if (count_option(s, next, 1000, &v, err) < 0)
                return -1;
            r->pass_budget = v;
            i++;
        } else if (!strcmp(s, "--region-depth")) {
            if (rc_int_option(s, next, 0, 20, &r->region_depth, err) < 0)
                return -1;
            i++;
        } else if ((k = oconv_option(r, argc, argv, i, err)) != 0) {
            if (k < 0)
                return -1;
            i += k - 1;
        } else if ((k = render_option(r, argc, argv, i)) != 0) {
            if (k < 0)
                return rc_fail(err, NULL, 0, "bad %s", s);
            i += k - 1;
        } else {
            return rc_fail(err, NULL, 0, "unknown option %s (try -h)", s);
        }
    }
    if (r->ninputs == 0)
        return rc_fail(err, NULL, 0, "no scene given (try -h)");
    if (r->ninputs == 1 && ends_with(r->inputs[0], ".rif")) {
        r->rif = r->inputs[0];
        if (r->render_args[0] || r->mini)
            return rc_fail(err, r->rif, 0, "a control file gives the views and their options: "
                           "no render options beside it");
    }
    if (!r->out && !r->json)
        return rc_fail(err, NULL, 0, "give -o quote.html, --json or both");
    return 0;
}

/* Is this file an octree?  Its header says so. */
static int is_octree(const char *path)
{
    char buf[4096];
    size_t n;
    FILE *fp;
    if (path[0] == '!' || !strcmp(path, "-") || !(fp = fopen(path, "rb")))
        return 0;
    n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    return n > 10 && !memcmp(buf, "#?RADIANCE", 10) && memmem(buf, n, "FORMAT=Radiance_octree", 22);
}

static int load(Report *r, RcErr *err)
{
    RadScene *sc;
    if (r->ninputs == 1 && is_octree(r->inputs[0])) {
        r->from_oct = 1;
        return oct_read(&r->tree, r->inputs[0], 2, &r->ro, err);
    }
    for (int i = 0; i < r->ninputs; i++)
        if (is_octree(r->inputs[i]))
            return rc_fail(err, r->inputs[i], 0, "an octree must be the only input");
    if (!(sc = rad_scene_new(&r->ro)))
        return rc_fail(err, NULL, 0, "memory limit reached");
    for (int i = 0; i < r->ninputs; i++)
        if (rad_read_input(sc, r->inputs[i], err) < 0) {
            rad_scene_free(sc);
            return -1;
        }
    return oct_build(&r->tree, sc, &r->op, err);   /* sc is the tree's now */
}

/* No view given: Radiance rad's default view "X" with the zone set to the
** octree cube seen from outside: from twice the cube's size along +x of
** its centre, looking back, 45 degrees each way, z up. */
static int default_view(Report *r, RcErr *err)
{
    const OctTree *t = r->tree;
    double c[3], s = t->size;
    char text[256], *word[24], *save = NULL;
    int n = 0;
    for (int k = 0; k < 3; k++)
        c[k] = t->org[k] + 0.5 * s;
    snprintf(text, sizeof text, "-vtv -vp %.3g %.3g %.3g -vd %.3g 0 0 -vu 0 0 1 -vh 45 -vv 45",
             c[0] + 2 * s, c[1], c[2], -s);
    for (char *w = strtok_r(text, " ", &save); w && n < 24; w = strtok_r(NULL, " ", &save))
        word[n++] = w;
    for (int i = 0, k; i < n; i += k)
        if ((k = render_option(r, n, word, i)) <= 0)
            return rc_fail(err, NULL, 0, "the default view: bad %s", word[i]);
    r->default_view = 1;
    return 0;
}

/* The machine's name, as the mini tracer's calibration file records it. */
static void machine_name(const char *path, char *buf, size_t n)
{
    RcBuf b = { 0 };
    RcErr e;
    const char *p;
    snprintf(buf, n, "unknown");
    if (rc_buf_read_file(&b, path, &e) < 0 || !b.s) {
        rc_buf_free(&b);
        return;
    }
    if ((p = strstr(b.s, "\"machine\"")) && (p = strchr(p + 9, '"')))
        snprintf(buf, n, "%.*s", (int)strcspn(p + 1, "\"\n"), p + 1);
    rc_buf_free(&b);
}

static void quote_mini(Report *r)
{
    const EstRenderOpts *o = &r->render;
    RptQuote *q = &r->q;
    q->xres = o->p.xres;
    q->yres = o->p.yres;
    for (int k = 0; k < TRC_NKINDS; k++)
        q->rays[k] = o->pred.rays.rays[k];
    q->total = o->pred.rays.total;
    q->nsources = o->pred.rays.nsources;
    q->timed = o->have_fit;
    q->cpu = o->cpu_seconds;
    q->lo = q->cpu * (1 - o->pred.rel_err);
    q->hi = q->cpu * (1 + o->pred.rel_err);
    q->range_percent = 100 * o->pred.rel_err;
    q->loo_percent = o->pred.cpu_seconds_counts > 0 ? o->fit.loo_mape_counts : o->fit.loo_mape;
    q->threads = o->nthreads;
    q->wall = o->wall_seconds;
    q->runs = o->fit.nruns;
    snprintf(q->renderer, sizeof q->renderer, "raycost trace --mini (mini ray tracer, "
             "Radiance-exact octree walk)");
    if (q->timed)
        machine_name(o->fitpath, q->machine, sizeof q->machine);
    snprintf(q->form, sizeof q->form, "%s", o->form ? o->form : "");
}

static void quote_rpict(Report *r)
{
    const EstRenderOpts *o = &r->render;
    RptQuote *q = &r->q;
    q->xres = o->ro.xres;
    q->yres = o->ro.yres;
    for (int k = 0; k < TRC_NKINDS; k++)
        q->rays[k] = o->rpred.rays[k];
    q->total = o->rpred.total;
    q->nsources = o->rpred.nsources;
    q->timed = o->rfit.ok;
    q->cpu = o->cpu_seconds;
    q->lo = o->cpu_range[0];
    q->hi = o->cpu_range[1];
    q->range_percent = q->cpu > 0 ? 100 * (q->hi - q->cpu) / q->cpu : 0;
    q->loo_percent = 100 * o->rfit.loo_mape;
    q->threads = 1;                 /* rpict is one process */
    q->wall = q->cpu;
    q->runs = o->rfit.nruns;
    snprintf(q->renderer, sizeof q->renderer, "%s", o->rfit.renderer[0] ? o->rfit.renderer
                                                                         : "rpict");
    snprintf(q->machine, sizeof q->machine, "%s", o->rfit.machine[0] ? o->rfit.machine
                                                                     : "unknown");
    snprintf(q->form, sizeof q->form, "c0 + rays by kind + c_cell cells + c_test tests + "
             "c_record records, fitted on this machine's rpict");
}

/* The view being worked on: predicted, its pass made, the regions found
** in it, and kept as views[nview]. */
static int do_view(Report *r, RcErr *err)
{
    r->render.on = 1;
    if (est_render_predict(&r->render, r->tree, &r->est, NULL, r->calib, err) < 0)
        return -1;
    if (r->mini)
        quote_mini(r);
    else
        quote_rpict(r);
    if (rpt_pass(r, err) < 0)
        return -1;
    rpt_locate(r);
    rpt_view_save(r, r->nview++);
    return 0;
}

/* A control file: rad's plan for it, and its octree, which must exist. */
static int read_rif(Report *r, EstRif *rif, RcErr *err)
{
    EstRifOptions o;
    FILE *fp;
    memset(&o, 0, sizeof o);
    o.ro = r->ro;
    if (est_rif_read(r->rif, &o, rif, err) < 0)
        return -1;
    snprintf(r->rifoct, sizeof r->rifoct, "%s", rif->octree ? rif->octree : "");
    if (!(fp = fopen(r->rifoct, "rb")))
        return rc_fail(err, r->rif, 0, "its octree '%s' is not there yet: rad would build it "
                       "first (raycost rif %s shows how)", r->rifoct, r->rif);
    fclose(fp);
    r->from_oct = 1;
    return oct_read(&r->tree, r->rifoct, 2, &r->ro, err);
}

/* Each rpict run of the file (not the overture that fills its ambient
** file) is a view of the quote, with rpict's options as rad gives them. */
static int rif_views(Report *r, const EstRif *rif, RcErr *err)
{
    for (int v = 0; v < rif->nrun; v++) {
        const EstRifRun *u = &rif->run[v];
        if (u->overture)
            continue;
        if (r->nview >= RPT_MAXVIEWS)
            return rc_fail(err, r->rif, 0, "more than %d views", RPT_MAXVIEWS);
        est_render_default(&r->render);
        r->render_args[0] = '\0';
        snprintf(r->view_name, sizeof r->view_name, "%s", u->view[0] ? u->view : u->name);
        for (int i = 0, k; i < u->argc; i += k)
            if ((k = render_option(r, u->argc, u->argv, i)) <= 0)
                return rc_fail(err, r->rif, 0, "view %s: rpict option '%s' not understood",
                               r->view_name, u->argv[i]);
        if (do_view(r, err) < 0)
            return -1;
    }
    return r->nview ? 0 : rc_fail(err, r->rif, 0, "no view to render");
}

static int gather(Report *r, RcErr *err)
{
    EstRif rif;
    int rc = -1;
    memset(&rif, 0, sizeof rif);
    if (!(r->views = rc_calloc(RPT_MAXVIEWS, sizeof *r->views)))
        return rc_fail(err, NULL, 0, "memory limit reached");
    if (r->rif ? read_rif(r, &rif, err) < 0 : load(r, err) < 0)
        goto done;
    if (r->tree->scene) {
        if (rad_check(&r->check, r->tree->scene) < 0) {
            rc_fail(err, NULL, 0, "memory limit reached during the check");
            goto done;
        }
        r->checked = 1;
    }
    if (est_load_calibration(r->calib, &r->est.machine, err) < 0)
        goto done;
    snprintf(r->est.source, sizeof r->est.source, "%.500s", r->rif ? r->rifoct : r->inputs[0]);
    if (est_run(r->tree, &r->eo, &r->est, err) < 0 || rpt_regions(r, err) < 0)
        goto done;
    if (r->rif)
        rc = rif_views(r, &rif, err);
    else if (!r->render.have_view && default_view(r, err) < 0)
        goto done;
    else
        rc = do_view(r, err);
    if (rc == 0)
        rpt_collect(r);
done:
    if (r->rif)
        est_rif_free(&rif);
    return rc;
}

static int write_out(Report *r, RcErr *err)
{
    RcBuf b = { 0 };
    if (r->out) {
        FILE *fp;
        rpt_html(&b, r);
        if (b.oom) {
            rc_buf_free(&b);
            return rc_fail(err, NULL, 0, "memory limit reached (page)");
        }
        if (!(fp = fopen(r->out, "wb"))) {
            rc_buf_free(&b);
            return rc_fail(err, r->out, 0, "cannot write: %s", strerror(errno));
        }
        fwrite(b.s, 1, b.len, fp);
        rc_buf_free(&b);
        if (fclose(fp) != 0)
            return rc_fail(err, r->out, 0, "write error");
    }
    if (r->json) {
        rpt_json(&b, r);
        if (b.oom) {
            rc_buf_free(&b);
            return rc_fail(err, NULL, 0, "memory limit reached (JSON)");
        }
        fwrite(b.s, 1, b.len, stdout);
        rc_buf_free(&b);
    }
    return 0;
}

static void report_free(Report *r)
{
    if (r->checked)
        rad_check_free(&r->check);
    rc_buf_free(&r->png_cost);          /* a view's, before it was kept */
    rc_buf_free(&r->png_picture);
    for (int i = 0; r->views && i < r->nview; i++) {
        rc_buf_free(&r->views[i].png_cost);
        rc_buf_free(&r->views[i].png_picture);
    }
    rc_free(r->views);
    oct_free(r->tree);
    rc_free(r->inputs);
}

int cmd_report_main(int argc, char **argv)
{
    static Report r;            /* large; one per process */
    RcErr err = { 0 };
    char msg[2048];
    int rc = 0;
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            fputs(usage_text, stdout);
            return 0;
        }
    memset(&r, 0, sizeof r);
    oct_params_default(&r.op);
    est_options_default(&r.eo);
    est_render_default(&r.render);
    r.pass_max = 64;
    r.pass_budget = 2e6;
    r.region_depth = 3;
    for (int i = 1; i < argc; i++)     /* before parsing: it changes the options */
        if (!strcmp(argv[i], "--mini"))
            r.mini = r.render.mini = 1;
    if (!(r.inputs = rc_alloc((size_t)argc * sizeof *r.inputs))) {
        fprintf(stderr, "raycost report: memory limit reached\n");
        return 1;
    }
    if (parse(&r, argc, argv, &err) < 0)
        rc = 2;
    else if (gather(&r, &err) < 0 || write_out(&r, &err) < 0)
        rc = 1;
    if (rc)
        fprintf(stderr, "raycost report: %s\n", rc_err_text(&err, msg, sizeof msg));
    report_free(&r);
    if (rc == 0 && fflush(stdout) != 0)
        rc = 1;
    return rc;
}
