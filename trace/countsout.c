/*
** countsout.c — the walk counts by ray kind as the policy's commands
** report them (raycost trace and raycost trace --rtrace): the totals,
** the by_kind JSON object and the text table, and a render's result
** around them (rays, start-up, samples, ambient cache, time).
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

void trc_result_json(FILE *fp, const TrcRPResult *r, const char *samples_key)
{
    TrcKindCount all, st;
    trc_counts_total(&r->cnt, &all);
    trc_counts_total(&r->startup, &st);
    fprintf(fp, ",\n \"rays\": %lld, \"cells\": %lld, \"fullcells\": %lld, \"tests\": %lld, "
            "\"cells_per_ray\": %.6f, \"tests_per_ray\": %.6f,\n"
            " \"startup_rays\": %lld, \"%s\": %lld, \"ambient_records\": %lld, "
            "\"ambient_lookups\": %lld, \"seconds\": %.6f, \"cpu_seconds\": %.6f,\n ",
            (long long)all.rays, (long long)all.cells, (long long)all.fullcells,
            (long long)all.tests, per(all.cells, all.rays), per(all.tests, all.rays),
            (long long)st.rays, samples_key, (long long)r->samples, (long long)r->amb_records,
            (long long)r->amb_lookups, r->wall, r->cpu);
    trc_counts_json_by_kind(fp, &r->cnt);
}

void trc_result_text(FILE *fp, const TrcRPResult *r, const char *samples_name)
{
    TrcKindCount st;
    trc_counts_total(&r->startup, &st);
    trc_counts_text_table(fp, &r->cnt);
    fprintf(fp, "  %lld start-up rays (shadow caches, virtual-source pretest)", (long long)st.rays);
    if (samples_name)
        fprintf(fp, ", %lld %s", (long long)r->samples, samples_name);
    fprintf(fp, "\n  ambient cache: %lld records made, %lld lookups\n",
            (long long)r->amb_records, (long long)r->amb_lookups);
    fprintf(fp, "  %.3f s wall, %.3f s cpu\n", r->wall, r->cpu);
}
