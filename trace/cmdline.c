/*
** cmdline.c — what the commands that take rpict's or rtrace's options
** (raycost trace, trace --rtrace, estimate --rtrace) share on their
** command lines: when -h asks for the usage, raycost's own options
** common to them, the scan of the words, and how a failed run is
** reported.
*/
#include "trace/trace.h"

#include <stdio.h>
#include <string.h>

/* -h is also an rtrace option (no header), so only --help, or -h as the
** last word, where no renderer would read it as an option, asks. */
int trc_usage_shown(int argc, char **argv, const char *usage)
{
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--help") || (!strcmp(argv[i], "-h") && i + 1 == argc)) {
            fputs(usage, stdout);
            return 1;
        }
    return 0;
}

int trc_common_option(int argc, char **argv, int *i, int *json, uint64_t *seed, RcErr *err)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--json")) {
        *json = 1;
    } else if (!strcmp(a, "-q")) {
        rc_set_warnings(0);
    } else if (!strcmp(a, "-s")) {
        int v;
        if (rc_int_option("-s", *i + 1 < argc ? argv[*i + 1] : NULL, 0, 2147483647, &v, err) < 0)
            return -1;
        *seed = (uint64_t)v;
        ++*i;
    } else {
        return 0;
    }
    return 1;
}

int trc_render_words(TrcROpts *o, TrcRTOpts *rt, const char **scene, int argc, char **argv,
                     TrcOwnOptFn own, void *ctx, RcErr *err)
{
    trc_ropts_default(o, rt ? TRC_RTRACE : TRC_RPICT);
    if (rt)
        trc_rtopts_default(rt);
    *scene = NULL;
    for (int i = 1; i < argc; i++) {
        int k;
        if (argv[i][0] != '-' || !argv[i][1]) {
            if (*scene)
                return rc_fail(err, NULL, 0, "more than one scene ('%s', '%s')", *scene, argv[i]);
            *scene = argv[i];
            continue;
        }
        if ((k = own(ctx, argc, argv, &i, err)) < 0)
            return -1;
        if (k > 0)
            continue;
        k = rt ? trc_rtrace_option(o, rt, argc - i, argv + i, err)
               : trc_ropts_option(o, argc - i, argv + i, err);
        if (k < 0)
            return -1;
        if (k == 0)
            return rc_fail(err, NULL, 0, "unknown option %s (try -h)", argv[i]);
        i += k - 1;
    }
    if (!*scene)
        return rc_fail(err, NULL, 0, "no scene given (try -h)");
    return 0;
}

int trc_command_failed(const char *cmd, const RcErr *err)
{
    char buf[2048];
    fprintf(stderr, "%s: %s\n", cmd, rc_err_text(err, buf, sizeof buf));
    return 1;
}
