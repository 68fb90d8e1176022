/*
** rifcli.c — `raycost rif`: the commands rad would run for a control
** file, printed as `rad -n` prints them (with -e, the variables first), so
** the two can be compared line by line; or, with --json, the rpict runs
** as argument lists and the steps that are not priced.
*/
#include <stdio.h>
#include <string.h>

#include "estimate/estimate.h"

static int usage(FILE *fp)
{
    fprintf(fp,
"usage: raycost rif [-e] [-w] [-v view] [--json] [--allow-commands] file.rif [VAR=value ...]\n"
"\n"
"Prints the commands Radiance's rad would run for the control file, as\n"
"`rad -n` prints them: oconv when the octree is out of date, the rpict run of\n"
"each view (after an overture run that fills AMBFILE), pfilt.  Nothing is run\n"
"or written.  Names in the file are taken from the current directory, as rad\n"
"takes them.\n"
"\n"
"  -e                the variables first, as rad -e prints them\n"
"  -w                no warnings\n"
"  -v view           only this view, as rad -v: its number, its name, a\n"
"                    standard view (xZ, ...) or view options\n"
"  --json            the rpict runs (name, view, overture, rpict_options) and\n"
"                    the steps that are not priced (oconv, mkillum, pfilt, ...)\n"
"  --allow-commands  run !commands in scene files that are not built in, when\n"
"                    the scene's bounding box is needed (no octree yet)\n"
"  VAR=value         more assignments, after the file's, as rad takes them\n");
    return fp == stdout ? 0 : 2;
}

static void json_runs(const EstRif *r, RcBuf *b)
{
    static const char *const kind[] = { "oconv", "mkillum", "mkpmap", "rpict", "pfilt", "file" };
    rc_buf_puts(b, "{\"octree\": ");
    rc_json_quote(b, r->octree);
    rc_buf_puts(b, ", \"rpict\": ");
    rc_json_quote(b, r->rpict);
    if (r->cube_from != EST_RIF_CUBE_NONE)
        rc_buf_printf(b, ", \"cube\": {\"from\": \"%s\", \"org\": [%.17g, %.17g, %.17g],"
                      " \"size\": %.17g}", r->cube_from == EST_RIF_CUBE_OCTREE ? "octree" : "scene",
                      r->cube_org[0], r->cube_org[1], r->cube_org[2], r->cube_size);
    rc_buf_puts(b, ",\n \"views\": [");
    for (int i = 0; i < r->nrun; i++) {
        const EstRifRun *u = &r->run[i];
        rc_buf_puts(b, i ? ",\n  {\"name\": " : "\n  {\"name\": ");
        rc_json_quote(b, u->name);
        rc_buf_puts(b, ", \"view\": ");
        rc_json_quote(b, u->view);
        rc_buf_printf(b, ", \"overture\": %s, \"resume\": %s, \"rpict_options\": [",
                      u->overture ? "true" : "false", u->resume ? "true" : "false");
        for (int k = 0; k < u->argc; k++) {
            if (k)
                rc_buf_puts(b, ", ");
            rc_json_quote(b, u->argv[k]);
        }
        rc_buf_puts(b, "]}");
    }
    rc_buf_puts(b, "],\n \"not_priced\": [");
    for (int i = 0, n = 0; i < r->nstep; i++) {
        if (r->step[i].kind == EST_RIF_RPICT)
            continue;
        rc_buf_puts(b, n++ ? ",\n  {\"kind\": \"" : "\n  {\"kind\": \"");
        rc_buf_puts(b, kind[r->step[i].kind]);
        rc_buf_puts(b, "\", \"command\": ");
        rc_json_quote(b, r->step[i].command);
        rc_buf_putc(b, '}');
    }
    rc_buf_puts(b, "]}\n");
}

int cmd_rif_main(int argc, char **argv)
{
    EstRifOptions o;
    EstRif rif;
    RcErr err;
    RcBuf b = { 0 };
    int vars = 0, json = 0, i, ok;
    char msg[1600];

    memset(&o, 0, sizeof o);
    for (i = 1; i < argc && argv[i][0] == '-'; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help"))
            return usage(stdout);
        else if (!strcmp(argv[i], "-e"))
            vars = 1;
        else if (!strcmp(argv[i], "-w"))
            rc_set_warnings(0);
        else if (!strcmp(argv[i], "--json"))
            json = 1;
        else if (!strcmp(argv[i], "--allow-commands"))
            o.ro.allow_commands = 1;
        else if (!strcmp(argv[i], "-v") && i + 1 < argc)
            o.view = argv[++i];
        else {
            fprintf(stderr, "raycost rif: unknown option '%s'\n", argv[i]);
            return usage(stderr);
        }
    }
    if (i >= argc)
        return usage(stderr);
    o.nset = argc - i - 1;
    o.set = argv + i + 1;
    if (est_rif_read(argv[i], &o, &rif, &err) < 0) {
        fprintf(stderr, "raycost rif: %s\n", rc_err_text(&err, msg, sizeof msg));
        return 1;
    }
    if (json)
        json_runs(&rif, &b);
    else
        est_rif_print(&rif, vars, &b);
    ok = !b.oom && fwrite(b.s ? b.s : "", 1, b.len, stdout) == b.len && fflush(stdout) == 0;
    rc_buf_free(&b);
    est_rif_free(&rif);
    if (!ok)
        fprintf(stderr, "raycost rif: cannot write the output\n");
    return ok ? 0 : 1;
}
