/*
** cli_check.c — `raycost check`: the model check a render service runs on
** every scene a customer sends.  Reads the scene exactly as oconv would,
** then reports objects by type, materials used and unused, and problems:
** errors (the render would fail: exit 1) and warnings (Radiance accepts
** it, but probably not as the customer meant).
*/
#include "rad/check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
    "usage: raycost check [--json] [--allow-commands] [--max-depth N] [-M SIZE] scene.rad ...\n"
    "\n"
    "Reads the scene files (\"-\" = standard input, \"!cmd\" = a command's output)\n"
    "as oconv does and reports objects by type, materials used and unused, and\n"
    "problems: errors that make the scene unusable (exit 1) and warnings about\n"
    "what Radiance accepts but alters or ignores (degenerate surfaces, missing\n"
    "auxiliary files, surfaces without a material).  Messages go to stderr as\n"
    "file:line: text.  !xform and !genbox lines run built in; other commands\n"
    "only with --allow-commands.\n"
    "\n"
    "  --json            the report as one JSON object on stdout\n"
    "  --allow-commands  run other !commands through /bin/sh\n"
    "  --max-depth N     nesting limit for commands (default 32)\n"
    "  -M SIZE           memory ceiling, e.g. 500M or 2G (default: RAYCOST_MAXMEM, else none)\n";

typedef struct Opts {
    int json;
    RadOptions ro;
    int nin;
    char **in;
} Opts;

/* Options may come anywhere ("--" ends them); the scene inputs are
** gathered, in order, at the front of argv. */
static int parse(Opts *o, int argc, char **argv)
{
    int i, nin = 0, opts = 1;
    size_t sz;
    memset(o, 0, sizeof *o);
    for (i = 1; i < argc; i++) {
        char *a = argv[i];
        if (!opts || a[0] != '-' || a[1] == '\0') {
            argv[1 + nin++] = a;
        } else if (!strcmp(a, "--")) {
            opts = 0;
        } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage_text, stdout);
            return 0;
        } else if (!strcmp(a, "--json")) {
            o->json = 1;
        } else if (!strcmp(a, "--allow-commands")) {
            o->ro.allow_commands = 1;
        } else if (!strcmp(a, "--max-depth") && i + 1 < argc && rc_is_int_word(argv[i + 1])
                   && atoi(argv[i + 1]) > 0) {
            o->ro.max_depth = atoi(argv[++i]);
        } else if (!strcmp(a, "-M") && i + 1 < argc && rc_parse_size(argv[i + 1], &sz) == 0
                   && sz > 0) {
            rc_set_mem_limit(sz);
            i++;
        } else {
            fprintf(stderr, "raycost check: unknown option '%s'\n%s", a, usage_text);
            return 2;
        }
    }
    o->in = argv + 1;
    o->nin = nin;
    if (o->nin == 0) {
        fprintf(stderr, "raycost check: no scene files\n%s", usage_text);
        return 2;
    }
    return -1;
}

/* ---- JSON ---------------------------------------------------------------- */


static void jloc(FILE *fp, const char *file, int line)
{
    fputs("\"file\": ", fp);
    rc_json_fquote(fp, file ? file : "");
    fprintf(fp, ", \"line\": %d", line);
}

/* Used: some surface has it as material, or the geometry reaches it. */
static int is_used(const RadCheck *ck, int32_t i)
{
    return ck->uses[i] > 0 || ck->reached[i];
}

static void json_mods(FILE *fp, const RadCheck *ck, const char *key, int want_mat,
                      int want_used)
{
    const RadScene *sc = ck->sc;
    int32_t i;
    int first = 1;
    fprintf(fp, ",\n  \"%s\": [", key);
    for (i = 0; i < sc->nobj; i++) {
        const RadObj *o = &sc->obj[i];
        int mat = rad_type_class(o->type) == RAD_C_MATERIAL;
        if (!rad_is_modifier(o->type) || mat != want_mat || is_used(ck, i) != want_used)
            continue;
        fprintf(fp, "%s\n    {\"name\": ", first ? "" : ",");
        rc_json_fquote(fp, o->id);
        fprintf(fp, ", \"type\": \"%s\", \"index\": %ld, ", rad_type_name(o->type), (long)i);
        if (want_mat && want_used)
            fprintf(fp, "\"surfaces\": %ld, ", (long)ck->uses[i]);
        jloc(fp, o->file, o->line);
        fputc('}', fp);
        first = 0;
    }
    fputs(first ? "]" : "\n  ]", fp);
}

static void json_msgs(FILE *fp, const RadCheck *ck, const char *key, int error,
                      const RcErr *fatal)
{
    size_t i;
    int first = 1;
    fprintf(fp, ",\n  \"%s\": [", key);
    if (fatal) {
        fputs("\n    {", fp);
        jloc(fp, fatal->file, fatal->line);
        fputs(", \"message\": ", fp);
        rc_json_fquote(fp, fatal->msg);
        fputc('}', fp);
        first = 0;
    }
    for (i = 0; i < ck->nmsg; i++) {
        if (ck->msg[i].error != error)
            continue;
        fprintf(fp, "%s\n    {", first ? "" : ",");
        jloc(fp, ck->msg[i].file, ck->msg[i].line);
        fputs(", \"message\": ", fp);
        rc_json_fquote(fp, ck->msg[i].text);
        fputc('}', fp);
        first = 0;
    }
    fputs(first ? "]" : "\n  ]", fp);
}

static void report_json(const Opts *o, const RadCheck *ck, const RcErr *fatal, int usable)
{
    FILE *fp = stdout;
    int i, first = 1;
    fputs("{\n  \"inputs\": [", fp);
    for (i = 0; i < o->nin; i++) {
        fputs(i ? ", " : "", fp);
        rc_json_fquote(fp, o->in[i]);
    }
    fprintf(fp, "],\n  \"usable\": %s,\n  \"complete\": %s,\n  \"objects\": %ld,\n"
            "  \"types\": {", usable ? "true" : "false", fatal ? "false" : "true",
            (long)ck->sc->nobj);
    for (i = 0; i < RAD_NTYPES; i++) {
        if (!ck->ntype[i])
            continue;
        fprintf(fp, "%s\"%s\": %ld", first ? "" : ", ", rad_type_name(i), ck->ntype[i]);
        first = 0;
    }
    fputc('}', fp);
    json_mods(fp, ck, "materials_used", 1, 1);
    json_mods(fp, ck, "materials_unused", 1, 0);
    json_mods(fp, ck, "modifiers_unused", 0, 0);
    json_msgs(fp, ck, "errors", 1, fatal);
    json_msgs(fp, ck, "warnings", 0, NULL);
    fputs("\n}\n", fp);
}

/* ---- text ---------------------------------------------------------------- */

static void text_mods(FILE *fp, const RadCheck *ck, const char *title, int want_mat,
                      int want_used)
{
    const RadScene *sc = ck->sc;
    int32_t i, n = 0;
    for (i = 0; i < sc->nobj; i++) {
        const RadObj *o = &sc->obj[i];
        if (rad_is_modifier(o->type)
            && (rad_type_class(o->type) == RAD_C_MATERIAL) == want_mat
            && is_used(ck, i) == want_used)
            n++;
    }
    if (n == 0 && !want_used)
        return;
    fprintf(fp, "%s: %ld\n", title, (long)n);
    for (i = 0; i < sc->nobj; i++) {
        const RadObj *o = &sc->obj[i];
        if (!rad_is_modifier(o->type)
            || (rad_type_class(o->type) == RAD_C_MATERIAL) != want_mat
            || is_used(ck, i) != want_used)
            continue;
        fprintf(fp, "  %-24s %-11s", o->id, rad_type_name(o->type));
        if (want_mat && want_used)
            fprintf(fp, " %7ld surface%s", (long)ck->uses[i], ck->uses[i] == 1 ? " " : "s");
        fprintf(fp, "  %s:%d\n", o->file ? o->file : "", o->line);
    }
}

static void report_text(const Opts *o, const RadCheck *ck, const RcErr *fatal, int usable)
{
    FILE *fp = stdout;
    int i;
    fputs("scene:", fp);
    for (i = 0; i < o->nin; i++)
        fprintf(fp, " %s", o->in[i]);
    fprintf(fp, "\nobjects: %ld%s\n", (long)ck->sc->nobj,
            fatal ? " (read before the error)" : "");
    for (i = 0; i < RAD_NTYPES; i++)
        if (ck->ntype[i])
            fprintf(fp, "  %-12s %8ld\n", rad_type_name(i), ck->ntype[i]);
    text_mods(fp, ck, "materials used", 1, 1);
    text_mods(fp, ck, "materials unused", 1, 0);
    if (ck->ntype[RAD_MESH] || ck->ntype[RAD_INSTANCE])
        fputs("  (instanced octrees and meshes carry their own materials; those are "
              "not counted here)\n", fp);
    text_mods(fp, ck, "other modifiers unused", 0, 0);
    fprintf(fp, "%d error%s, %d warning%s: %s\n", ck->nerr + !!fatal,
            ck->nerr + !!fatal == 1 ? "" : "s", ck->nwarn, ck->nwarn == 1 ? "" : "s",
            usable ? "usable" : "NOT usable");
}

/* Every message on stderr, file:line: first. */
static void print_msgs(const RadCheck *ck, const RcErr *fatal)
{
    char buf[2048];
    size_t i;
    for (i = 0; i < ck->nmsg; i++) {
        const RadMsg *m = &ck->msg[i];
        if (m->file && m->line > 0)
            fprintf(stderr, "%s:%d: %s%s\n", m->file, m->line,
                    m->error ? "" : "warning: ", m->text);
        else
            fprintf(stderr, "%s%s%s%s\n", m->file ? m->file : "", m->file ? ": " : "",
                    m->error ? "" : "warning: ", m->text);
    }
    if (fatal)
        fprintf(stderr, "%s\n", rc_err_text(fatal, buf, sizeof buf));
}

int cmd_check_main(int argc, char **argv)
{
    Opts o;
    RadScene *sc;
    RadCheck ck;
    RcErr err;
    int rc = parse(&o, argc, argv), i, failed = 0, usable;
    if (rc >= 0)
        return rc;
    memset(&err, 0, sizeof err);
    if ((sc = rad_scene_new(&o.ro)) == NULL) {
        fprintf(stderr, "raycost check: memory limit reached\n");
        return 1;
    }
    for (i = 0; i < o.nin && !failed; i++)
        failed = rad_read_input(sc, o.in[i], &err) < 0;
    if (rad_check(&ck, sc) < 0) {
        fprintf(stderr, "raycost check: memory limit reached during the check\n");
        rad_check_free(&ck);
        rad_scene_free(sc);
        return 1;
    }
    usable = !failed && ck.nerr == 0;
    print_msgs(&ck, failed ? &err : NULL);
    if (o.json)
        report_json(&o, &ck, failed ? &err : NULL, usable);
    else
        report_text(&o, &ck, failed ? &err : NULL, usable);
    rad_check_free(&ck);
    rad_scene_free(sc);
    return usable ? 0 : 1;
}
