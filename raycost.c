/*
** raycost.c — main() and the subcommand table, nothing else.
**
** Each subcommand lives in its module as `int <name>_main(int argc,
** char **argv)` (argv[0] is the subcommand name) and returns the exit
** status.  Declarations are weak so the table can name a command before
** its module lands; a missing one says so instead of failing to link.
*/
#include <stdio.h>
#include <string.h>

#include "rad/rc.h"

typedef int (*CmdFn)(int argc, char **argv);

#define CMD(name) extern int name##_main(int, char **) __attribute__((weak));
CMD(cmd_check) CMD(cmd_xform) CMD(cmd_genbox) CMD(cmd_oconv) CMD(cmd_getinfo)
CMD(cmd_estimate) CMD(cmd_rays) CMD(cmd_trace) CMD(cmd_calibrate)
CMD(cmd_model) CMD(cmd_obj2mesh) CMD(cmd_study)
#undef CMD

static const struct Cmd {
    const char *name;
    CmdFn      *fn;
    const char *summary;
} cmds[] = {
    { "estimate",  NULL, "predict cells, tests and time per ray of a scene or octree" },
    { "trace",     NULL, "render at low resolution, counting cells and tests per ray" },
    { "rays",      NULL, "trace rays read from stdin, print dist cells fullcells tests" },
    { "oconv",     NULL, "build an octree exactly as Radiance's oconv does" },
    { "getinfo",   NULL, "print an octree's header (-d: its cube)" },
    { "check",     NULL, "check a scene a customer sent: objects, materials, problems" },
    { "xform",     NULL, "Radiance's xform, built in (no shell)" },
    { "genbox",    NULL, "Radiance's genbox, built in" },
    { "obj2mesh",  NULL, "convert Wavefront OBJ to a Radiance .rtm mesh" },
    { "model",     NULL, "write one of the built-in test models (office, crate, ...)" },
    { "calibrate", NULL, "fit the machine constants alpha and beta" },
    { "study",     NULL, "reproduce the paper's validation figures" },
};

static CmdFn lookup(const char *name)
{
    if (!strcmp(name, "estimate"))  return cmd_estimate_main;
    if (!strcmp(name, "trace"))     return cmd_trace_main;
    if (!strcmp(name, "rays"))      return cmd_rays_main;
    if (!strcmp(name, "oconv"))     return cmd_oconv_main;
    if (!strcmp(name, "getinfo"))   return cmd_getinfo_main;
    if (!strcmp(name, "check"))     return cmd_check_main;
    if (!strcmp(name, "xform"))     return cmd_xform_main;
    if (!strcmp(name, "genbox"))    return cmd_genbox_main;
    if (!strcmp(name, "obj2mesh"))  return cmd_obj2mesh_main;
    if (!strcmp(name, "model"))     return cmd_model_main;
    if (!strcmp(name, "calibrate")) return cmd_calibrate_main;
    if (!strcmp(name, "study"))     return cmd_study_main;
    return NULL;
}

static int usage(FILE *fp)
{
    size_t i;
    fprintf(fp, "usage: raycost COMMAND [options] [files]\n\n"
                "raycost tells what a Radiance render will cost before you run it.\n\n"
                "commands:\n");
    for (i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        fprintf(fp, "  %-10s %s%s\n", cmds[i].name, cmds[i].summary,
                lookup(cmds[i].name) ? "" : " (not built)");
    fprintf(fp, "\n'raycost COMMAND -h' describes a command.\n");
    return fp == stderr ? 2 : 0;
}

int main(int argc, char **argv)
{
    CmdFn fn;
    if (argc < 2)
        return usage(stderr);
    if (!strcmp(argv[1], "help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        if (argc > 2 && lookup(argv[2])) {
            char *hargv[] = { argv[2], "-h", NULL };
            return lookup(argv[2])(2, hargv);
        }
        return usage(stdout);
    }
    fn = lookup(argv[1]);
    if (fn == NULL) {
        fprintf(stderr, "raycost: unknown command '%s' (see 'raycost help')\n", argv[1]);
        return 2;
    }
    return fn(argc - 1, argv + 1);
}
