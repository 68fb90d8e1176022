/*
** tst_counts.c — our walk totals against a counting Radiance's, and
** its tables read (tst_counts.h).
*/
#include "test/tst_counts.h"

#include "test/tst.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int tst_counts_match(const double ours[3], const double theirs[3], double d[3])
{
    double rays = ours[0], calls = theirs[0];
    d[0] = d[1] = d[2] = 0;
    if (calls > 0 && rays > 0) {
        d[0] = rays / calls - 1;
        d[1] = (ours[1] / rays) / (theirs[1] / calls) - 1;
        d[2] = (ours[2] / rays) / (theirs[2] / calls) - 1;
        return fabs(d[0]) <= 0.10 && fabs(d[1]) <= 0.05 && fabs(d[2]) <= 0.05;
    }
    if (calls > 0) {
        d[0] = -1;                      /* Radiance traced rays, we none */
        return 0;
    }
    return rays == 0;
}

int tst_table_rows(const char *path, void *rows, size_t size, int max,
                   int (*parse)(const char *line, void *row))
{
    char *text = tst_slurp(path, NULL), *save = NULL, *line;
    int n = 0;
    if (!text)
        return -1;
    for (line = strtok_r(text, "\n", &save); line && n < max; line = strtok_r(NULL, "\n", &save))
        n += parse(line, (char *)rows + (size_t)n * size) == 1;
    free(text);
    return n;
}
