/*
** raycost.c — main() and the subcommand table, nothing else.
**
** Each subcommand lives in its module as `int <name>_main(int argc,
** char **argv)` (argv[0] is the subcommand name) and returns the exit
** status.  Declarations are weak so the table can name a command before
** its module lands; a missing one says so instead of failing to link.
*/
#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "rad/rad.h"

typedef int (*CmdFn)(int argc, char **argv);

#define CMD(name) extern int name##_main(int, char **) __attribute__((weak));
CMD(cmd_gensurf) CMD(cmd_genrev) CMD(cmd_genworm)
CMD(cmd_check) CMD(cmd_xform) CMD(cmd_genbox) CMD(cmd_oconv) CMD(cmd_getinfo)
CMD(cmd_rif)
CMD(cmd_estimate) CMD(cmd_rays) CMD(cmd_trace) CMD(cmd_calibrate)
CMD(cmd_model) CMD(cmd_obj2mesh) CMD(cmd_study) CMD(cmd_report)
CMD(cmd_genprism) CMD(cmd_gensky)
#undef CMD

/* The one table: name, entry (NULL while its module is not linked in),
** summary for `raycost help`. */
static const struct Cmd {
    const char *name;
    CmdFn       fn;
    const char *summary;
} cmds[] = {
    { "estimate", cmd_estimate_main, "predict cells, tests and time per ray of a scene or octree" },
    { "trace", cmd_trace_main, "render at low resolution, counting cells and tests per ray" },
    { "rays", cmd_rays_main, "trace rays read from stdin, print dist cells fullcells tests" },
    { "oconv", cmd_oconv_main, "build an octree exactly as Radiance's oconv does" },
    { "rif", cmd_rif_main, "the rpict runs rad would make of a control file, as rad -n prints them" },
    { "getinfo", cmd_getinfo_main, "print an octree's header (-d: its cube)" },
    { "check", cmd_check_main, "check a scene a customer sent: objects, materials, problems" },
    { "xform", cmd_xform_main, "Radiance's xform, built in (no shell)" },
    { "genbox", cmd_genbox_main, "Radiance's genbox, built in" },
    { "gensurf", cmd_gensurf_main, "Radiance's gensurf, built in (no shell)" },
    { "genrev", cmd_genrev_main, "Radiance's genrev, built in (no shell)" },
    { "genworm", cmd_genworm_main, "Radiance's genworm, built in (no shell)" },
    { "genprism", cmd_genprism_main, "Radiance's genprism, built in" },
    { "gensky", cmd_gensky_main, "Radiance's gensky, built in" },
    { "obj2mesh", cmd_obj2mesh_main, "convert Wavefront OBJ to a Radiance .rtm mesh" },
    { "model", cmd_model_main, "write one of the built-in test models (office, crate, ...)" },
    { "calibrate", cmd_calibrate_main, "fit the machine constants alpha and beta" },
    { "study", cmd_study_main, "reproduce the paper's validation figures" },
    { "report", cmd_report_main, "the quote: one HTML page (and --json) of what a render costs" },
};
#define NCMDS (sizeof cmds / sizeof cmds[0])

static CmdFn lookup(const char *name)
{
    size_t i;
    for (i = 0; i < NCMDS; i++)
        if (!strcmp(name, cmds[i].name))
            return cmds[i].fn;
    return NULL;
}

static int usage(FILE *fp)
{
    size_t i;
    fprintf(fp, "usage: raycost COMMAND [options] [files]\n\n"
                "raycost tells what a Radiance render will cost before you run it.\n\n"
                "commands:\n");
    for (i = 0; i < NCMDS; i++)
        fprintf(fp, "  %-10s %s%s\n", cmds[i].name, cmds[i].summary,
                lookup(cmds[i].name) ? "" : " (not built)");
    fprintf(fp, "\n'raycost COMMAND -h' describes a command.\n"
                "'raycost -M SIZE COMMAND ...' (or RAYCOST_MAXMEM=SIZE) caps the memory\n"
                "raycost may use, e.g. -M 500M; past it the command stops with an error.\n"
                "'raycost --max-objects N COMMAND ...' (or RAYCOST_MAXOBJECTS=N) caps the\n"
                "objects a scene may hold (default 50000000); '--max-cpu SECONDS' (or\n"
                "RAYCOST_MAXCPU) the CPU time.  The memory ceiling defaults to 3/4 of RAM.\n");
    return fp == stderr ? 2 : 0;
}

/* The CPU-time limit: the kernel sends SIGXCPU when it is spent; say so
** and stop (async-signal-safe: write and _exit only). */
static void cpu_limit_reached(int sig)
{
    static const char msg[] = "raycost: CPU time limit reached (--max-cpu / RAYCOST_MAXCPU)\n";
    (void)sig;
    if (write(2, msg, sizeof msg - 1) < 0)
        _exit(4);
    _exit(4);
}

/* The limit `what` (an option or a variable) set from v, a count in
** 1..INT32_MAX (v NULL: the option had no value); 0, or 2 after a message. */
static int set_cpu_limit(const char *v, const char *what)
{
    struct rlimit rl;
    RcErr e;
    int sec;
    if (rc_int_option(what, v, 1, INT32_MAX, &sec, &e) < 0) {
        fprintf(stderr, "raycost: %s wants a positive number of CPU seconds\n", what);
        return 2;
    }
    rl.rlim_cur = (rlim_t)sec;
    rl.rlim_max = (rlim_t)sec + 5;      /* SIGKILL if the handler cannot run */
    signal(SIGXCPU, cpu_limit_reached);
    if (setrlimit(RLIMIT_CPU, &rl) != 0) {
        fprintf(stderr, "raycost: cannot set the CPU time limit: %s\n", strerror(errno));
        return 2;
    }
    return 0;
}

/* The same for the object limit. */
static int set_max_objects(const char *v, const char *what)
{
    RcErr e;
    int n;
    if (rc_int_option(what, v, 1, INT32_MAX, &n, &e) < 0) {
        fprintf(stderr, "raycost: %s wants a positive count of objects\n", what);
        return 2;
    }
    rad_set_max_objects(n);
    return 0;
}

/* Environment defaults of the global limits. */
static int limits_from_env(void)
{
    const char *env = getenv("RAYCOST_MAXMEM");
    size_t n;
    if (env && *env && rc_parse_size(env, &n) < 0) {
        fprintf(stderr, "raycost: RAYCOST_MAXMEM='%s' is not a size in bytes "
                "(e.g. 500000000, 500M, 2G)\n", env);
        return 2;
    }
    env = getenv("RAYCOST_MAXOBJECTS");
    if (env && *env && set_max_objects(env, "RAYCOST_MAXOBJECTS"))
        return 2;
    env = getenv("RAYCOST_MAXCPU");
    if (env && *env)
        return set_cpu_limit(env, "RAYCOST_MAXCPU");
    return 0;
}

/* Limits for every subcommand at once, taken out of argv here when they
** come before the command name or right after it:
**   -M SIZE, --max-memory SIZE   memory ceiling (500M, 2G; RAYCOST_MAXMEM)
**   --max-objects N              scene objects, also what one xform may
**                                write (RAYCOST_MAXOBJECTS; 50,000,000)
**   --max-cpu SECONDS            CPU time, all threads (RAYCOST_MAXCPU; none)
** Returns 0, or 2 after a message. */
static int limit_options(int *argc, char **argv, int at)
{
    while (at < *argc) {
        const char *o = argv[at], *v = at + 1 < *argc ? argv[at + 1] : NULL;
        size_t n;
        if (!strcmp(o, "-M") || !strcmp(o, "--max-memory")) {
            if (!v || rc_parse_size(v, &n) < 0) {
                fprintf(stderr, "raycost: %s wants a size in bytes (e.g. 500000000, 500M, "
                        "2G)\n", o);
                return 2;
            }
            rc_set_mem_limit(n);
        } else if (!strcmp(o, "--max-objects")) {
            if (set_max_objects(v, o))
                return 2;
        } else if (!strcmp(o, "--max-cpu")) {
            if (set_cpu_limit(v, o))
                return 2;
        } else
            return 0;
        memmove(argv + at, argv + at + 2, (size_t)(*argc - at - 1) * sizeof *argv);
        *argc -= 2;
    }
    return 0;
}

int main(int argc, char **argv)
{
    CmdFn fn;
    if (limits_from_env() || limit_options(&argc, argv, 1) || limit_options(&argc, argv, 2))
        return 2;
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
