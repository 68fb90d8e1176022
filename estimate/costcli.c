/*
** costcli.c — the cost-map options of `raycost estimate` (issue 11):
**   --cost-map FILE   per-cell predicted share of the work (.json: JSON, else CSV)
**   --cost-depth D    one row per subtree at depth D instead of per leaf
**   --partition P     print a balanced split of the octree into P parts
**   --cost-model blocked|area   rays stopped by each leaf's blocking factor
**                     (default), or the plain 4^-h (1 + n) map
**   --cost-rays N     sample rays of the blocked model (default 4096)
** estimate/cli.c hands unknown options here and calls est_costmap_run()
** after the estimate.
*/
#include <stdlib.h>
#include <string.h>

#include "estimate/costmap.h"

void est_costopts_default(EstCostOpts *o)
{
    o->map = NULL;
    o->depth = -1;
    o->parts = 0;
    o->area = 0;
    o->rays = 4096;
}

static int int_word(const char *s, long lo, long hi, int *v)
{
    char *end;
    long x = strtol(s, &end, 10);
    if (end == s || *end || x < lo || x > hi)
        return 0;
    *v = (int)x;
    return 1;
}

int est_costopts_parse(EstCostOpts *o, int argc, char **argv, int i)
{
    const char *s = argv[i];
    int isdepth = !strcmp(s, "--cost-depth"), isparts = !strcmp(s, "--partition");
    int ismodel = !strcmp(s, "--cost-model"), israys = !strcmp(s, "--cost-rays");
    if (strcmp(s, "--cost-map") && !isdepth && !isparts && !ismodel && !israys)
        return 0;
    if (i + 1 >= argc) {
        fprintf(stderr, "raycost estimate: %s needs an argument\n", s);
        return -1;
    }
    if (ismodel) {
        if (strcmp(argv[i + 1], "blocked") && strcmp(argv[i + 1], "area")) {
            fprintf(stderr, "raycost estimate: --cost-model %s: want blocked or area\n",
                    argv[i + 1]);
            return -1;
        }
        o->area = argv[i + 1][0] == 'a';
        return 2;
    }
    if (israys) {
        if (!int_word(argv[i + 1], 1, EST_CM_MAXRAYS, &o->rays)) {
            fprintf(stderr, "raycost estimate: --cost-rays %s: want an integer in 1..%ld\n",
                    argv[i + 1], EST_CM_MAXRAYS);
            return -1;
        }
        return 2;
    }
    if (!isdepth && !isparts)
        o->map = argv[i + 1];
    else if (!int_word(argv[i + 1], isdepth ? 0 : 1, isdepth ? OCT_MAXDEPTH : EST_CM_MAXPARTS,
                       isdepth ? &o->depth : &o->parts)) {
        fprintf(stderr, "raycost estimate: %s %s: want an integer in %d..%ld\n", s, argv[i + 1],
                isdepth ? 0 : 1, isdepth ? (long)OCT_MAXDEPTH : EST_CM_MAXPARTS);
        return -1;
    }
    return 2;
}

static int ends_with(const char *s, const char *e)
{
    size_t n = strlen(s), k = strlen(e);
    return n >= k && !strcmp(s + n - k, e);
}

static int write_map(const char *path, const EstCostMap *m, const EstPart *parts, int np,
                     RcErr *err)
{
    RcBuf b = { 0 };
    FILE *fp;
    int ok;
    if (ends_with(path, ".json"))
        est_costmap_json(&b, m, parts, np);
    else
        est_costmap_csv(&b, m, parts, np);
    if (b.oom) {
        rc_buf_free(&b);
        return rc_fail(err, NULL, 0, "memory limit reached (cost map)");
    }
    fp = strcmp(path, "-") ? fopen(path, "w") : stdout;
    if (!fp) {
        rc_buf_free(&b);
        return rc_fail(err, path, 0, "cannot write the cost map");
    }
    ok = fwrite(b.s, 1, b.len, fp) == b.len;
    if (fp != stdout)
        ok = (fclose(fp) == 0) && ok;
    rc_buf_free(&b);
    return ok ? 0 : rc_fail(err, path, 0, "write error");
}

int est_costmap_run(const EstCostOpts *o, OctTree *t, int json, RcErr *err)
{
    EstCostMap m;
    EstPart *parts = NULL;
    int rc = -1;
    if (!o->map && !o->parts)
        return 0;
    if (est_costmap_build(t, o->depth, &m, err) < 0)
        return -1;
    if (!o->area && est_costmap_blocked(t, &m, o->rays, err) < 0)
        goto done;
    if (o->parts) {
        if (!(parts = rc_calloc((size_t)o->parts, sizeof *parts))) {
            rc_fail(err, NULL, 0, "memory limit reached (partition)");
            goto done;
        }
        if (est_partition(&m, o->parts, parts, err) < 0)
            goto done;
    }
    if (o->map && write_map(o->map, &m, parts, o->parts, err) < 0)
        goto done;
    if (parts && json) {
        /* stdout is then JSON Lines: the report, then this */
        RcBuf b = { 0 };
        rc_buf_puts(&b, "{\"partition\": ");
        est_partition_json(&b, &m, parts, o->parts);
        rc_buf_puts(&b, "}\n");
        if (!b.oom)
            fwrite(b.s, 1, b.len, stdout);
        rc_buf_free(&b);
    } else if (parts)
        est_partition_text(stdout, &m, parts, o->parts);
    rc = 0;
done:
    rc_free(parts);
    est_costmap_free(&m);
    return rc;
}
