/*
** t_rtcalsets.c — the option sets `raycost calibrate --rtrace` runs are
** those of the stock rtrace's timings in test/data/ref/rtrace-cpu-models.tsv
** (test/ref/rtrace.sh models): the rtrace study fits on that table, so a
** set added or changed in calibrate/rtcalib.c without remaking it would
** leave the study fitting runs that no longer exist.  One model (teapot,
** the quickest) with a stand-in rtrace; no Radiance needed.
*/
#include "test/tst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAXSETS 32

static const char fake[] =
    "#!/bin/sh\n"
    "[ \"$1\" = -version ] && { echo 'RADIANCE fake 1.0 (test rtrace)'; exit 0; }\n"
    "cat > /dev/null\n";

/* "options\tinput" of the table's rows for model (at most MAXSETS). */
static int table_sets(const char *text, const char *model, char sets[][128])
{
    int n = 0;
    const char *line = strchr(text, '\n');      /* past the header */
    size_t ml = strlen(model);
    while (line && *++line && n < MAXSETS) {
        if (!strncmp(line, model, ml) && line[ml] == '\t') {
            const char *opts = line + ml + 1, *tab = strchr(opts, '\t');
            const char *end = tab ? strchr(tab + 1, '\t') : NULL;
            if (end)
                snprintf(sets[n++], 128, "%.*s", (int)(end - opts), opts);
        }
        line = strchr(line, '\n');
    }
    return n;
}

/* The same from calibrate's JSON: "options": "...", "input": "...". */
static int run_sets(const char *json, char sets[][128])
{
    int n = 0;
    const char *p = json;
    while ((p = strstr(p, "\"options\": \"")) && n < MAXSETS) {
        const char *o = p + 12, *oe = strchr(o, '"');
        const char *i = oe ? strstr(oe, "\"input\": \"") : NULL;
        const char *ie = i ? strchr(i + 10, '"') : NULL;
        if (!ie)
            break;
        snprintf(sets[n++], 128, "%.*s\t%.*s", (int)(oe - o), o, (int)(ie - i - 10), i + 10);
        p = ie;
    }
    return n;
}

TEST(rtcalsets_match_reference_table)
{
    const char *ref = tst_fixture("ref/rtrace-cpu-models.tsv");
    char prog[1024], cmd[4096], table[MAXSETS][128], runs[MAXSETS][128];
    char *text, *out = NULL;
    FILE *fp;
    if (!ref) {
        tst_skip(t, "no test/data/ref/rtrace-cpu-models.tsv");
        return;
    }
    snprintf(prog, sizeof prog, "%s/rtcalsets-rtrace", tst_tmpdir());
    CHECK((fp = fopen(prog, "w")) != NULL);
    if (!fp)
        return;
    fputs(fake, fp);
    fclose(fp);
    chmod(prog, 0755);
    snprintf(cmd, sizeof cmd, "'%s' calibrate --rtrace '%s' teapot --json -o '%s/rtcalsets.json'",
             tst_raycost(), prog, tst_tmpdir());
    CHECK(tst_run(cmd, &out, NULL, NULL) == 0);
    text = tst_slurp(ref, NULL);
    int nt = text ? table_sets(text, "teapot", table) : 0, nr = out ? run_sets(out, runs) : 0;
    CHECK(nt >= 6);                             /* the Honeybee-direct set among them */
    CHECK_EQ_INT(nr, nt);
    for (int k = 0; k < nt && k < nr; k++)
        if (strcmp(table[k], runs[k]))
            FAILF("set %d: calibrate runs '%s', the reference table has '%s'", k + 1, runs[k],
                  table[k]);
    CHECK(out && strstr(out, "\"options\": \"-I -ab 1 -dt 0.5 -dc 0.25 -ds 0.5\""));
    free(text);
    free(out);
}
