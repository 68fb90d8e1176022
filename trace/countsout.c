/*
** countsout.c — the walk counts by ray kind as the policy's commands
** report them (raycost trace and raycost trace --rtrace): the totals,
** the by_kind JSON object and the text table.
*/
#include "trace/trace.h"

#include <string.h>

static double per(int64_t a, int64_t n) { return n ? (double)a / (double)n : 0.0; }

void trc_counts_total(const TrcCounts *c, TrcKindCount *all)
{
    memset(all, 0, sizeof *all);
    for (int k = 0; k < TRC_NKINDS; k++) {
        all->rays += c->k[k].rays;
        all->cells += c->k[k].cells;
        all->fullcells += c->k[k].fullcells;
        all->tests += c->k[k].tests;
    }
}

void trc_counts_json_by_kind(FILE *fp, const TrcCounts *c)
{
    fprintf(fp, "\"by_kind\": {");
    for (int k = 0; k < TRC_NKINDS; k++) {
        const TrcKindCount *q = &c->k[k];
        fprintf(fp, "%s\n  \"%s\": {\"rays\": %lld, \"cells\": %lld, \"fullcells\": %lld, "
                "\"tests\": %lld, \"cells_per_ray\": %.6f, \"tests_per_ray\": %.6f}",
                k ? "," : "", trc_kind_name[k], (long long)q->rays, (long long)q->cells,
                (long long)q->fullcells, (long long)q->tests, per(q->cells, q->rays),
                per(q->tests, q->rays));
    }
    fprintf(fp, "}");
}

void trc_counts_text_table(FILE *fp, const TrcCounts *c)
{
    TrcKindCount all;
    trc_counts_total(c, &all);
    fprintf(fp, "  %-12s %12s %10s %10s\n", "rays", "count", "cells/ray", "tests/ray");
    for (int k = 0; k < TRC_NKINDS; k++)
        fprintf(fp, "  %-12s %12lld %10.3f %10.3f\n", trc_kind_name[k],
                (long long)c->k[k].rays, per(c->k[k].cells, c->k[k].rays),
                per(c->k[k].tests, c->k[k].rays));
    fprintf(fp, "  %-12s %12lld %10.3f %10.3f\n", "all", (long long)all.rays,
            per(all.cells, all.rays), per(all.tests, all.rays));
}
