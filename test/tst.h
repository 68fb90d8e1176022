/*
** tst.h — the test runner.  A test is `TEST(name) { ... }` in any
** test/t_*.c file; the Makefile finds them with grep.  Checks record a
** failure and go on; tst_skip() marks a test skipped (with its reason).
*/
#ifndef TST_H
#define TST_H

#include <stdint.h>
#include <stdio.h>
#include <stddef.h>

typedef struct Tst {
    const char *name;
    int  nfail;         /* failed checks in this test */
    int  skipped;
    char reason[512];
    int  quiet_after;   /* stop printing failures after this many */
} Tst;

#define TEST(name) void tst_##name(Tst *t)

void tst_check(Tst *t, int ok, const char *expr, const char *file, int line);
void tst_failf(Tst *t, const char *file, int line, const char *fmt, ...)
        __attribute__((format(printf, 4, 5)));
void tst_skip(Tst *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Prints an informational line under the test (percentages, figures). */
void tst_note(Tst *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#define CHECK(c)        tst_check(t, !!(c), #c, __FILE__, __LINE__)
#define FAILF(...)      tst_failf(t, __FILE__, __LINE__, __VA_ARGS__)
#define CHECK_EQ_INT(a, b) do { long long a_ = (a), b_ = (b); if (a_ != b_) \
        FAILF("%s == %s: %lld != %lld", #a, #b, a_, b_); } while (0)
#define CHECK_NEAR(a, b, eps) do { double a_ = (a), b_ = (b); \
        if (!(fabs(a_ - b_) <= (eps))) \
        FAILF("%s ~ %s: %.17g vs %.17g", #a, #b, a_, b_); } while (0)

/* Path of a fixture: test/data/<rel> if present, else ../shared/fixtures/<rel>;
** NULL if neither exists (the caller then skips, naming the file).
** Returned string is static storage, valid until the next call. */
const char *tst_fixture(const char *rel);
/* Directory of the fixture scenes (for commands that run "in scenes/"). */
const char *tst_fixture_dir(const char *reldir);

/* Path of the raycost binary under test ($RAYCOST, else ./raycost). */
const char *tst_raycost(void);

/* Run a shell command; capture stdout and stderr (malloc'ed, NUL-terminated,
** may be NULL to discard).  Returns the exit status (or -1). */
int tst_run(const char *cmd, char **out, size_t *outlen, char **err);

/* Whole file into memory (malloc'ed); NULL if unreadable. */
char *tst_slurp(const char *path, size_t *len);
/* text as the whole of the file at path; 0, or -1 if it cannot be written. */
int tst_write_file(const char *path, const char *text);

/* A xorshift step of *state (non-zero): a number in [0, n), the same
** sequence on every machine. */
unsigned tst_xorshift(uint64_t *state, unsigned n);

/* Scratch directory for this run (created once, removed at exit). */
const char *tst_tmpdir(void);

#endif
