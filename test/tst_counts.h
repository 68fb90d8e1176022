/*
** tst_counts.h — what the conformance tests against Radiance's counting
** builds share (t_rpict.c, t_rtrace.c): how our walk totals compare
** with the counts the real program printed.
*/
#ifndef TST_COUNTS_H
#define TST_COUNTS_H

#include <stddef.h>

/* ours and theirs: walks, cells, tests (totals of a whole run).  d[0]
** receives the relative difference in walks, d[1] and d[2] in cells and
** tests per walk.  1 when the walks are within +-10 % and cells and tests
** per walk within +-5 %; a run in which Radiance traced nothing matches
** only one in which we trace nothing too. */
int tst_counts_match(const double ours[3], const double theirs[3], double d[3]);

/* The rows of a reference table (one a line): each line goes to
** parse(line, row), row the next of `max` elements of `size` bytes at
** rows, which returns 1 when the line made that row (0: not a row, the
** element is reused).  The rows made, or -1 if path cannot be read. */
int tst_table_rows(const char *path, void *rows, size_t size, int max,
                   int (*parse)(const char *line, void *row));

#endif
