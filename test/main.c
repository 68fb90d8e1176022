/*
** main.c — runs every TEST() (or those whose names contain argv[1]) and
** ends with the line "N passed, N failed".  Skipped tests are listed by
** name with their reason and counted apart.
*/
#include "test/tst.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define T(name) TEST(name);
#include "registry.h"
#undef T

static const struct { const char *name; void (*fn)(Tst *); } tests[] = {
#define T(name) { #name, tst_##name },
#include "registry.h"
#undef T
};

void tst_check(Tst *t, int ok, const char *expr, const char *file, int line)
{
    if (!ok)
        tst_failf(t, file, line, "check failed: %s", expr);
}

void tst_failf(Tst *t, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    t->nfail++;
    if (t->nfail > 20)
        return;
    printf("    %s:%d: ", file, line);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    if (t->nfail == 20)
        printf("    (further failures of this test not shown)\n");
}

void tst_skip(Tst *t, const char *fmt, ...)
{
    va_list ap;
    t->skipped = 1;
    va_start(ap, fmt);
    vsnprintf(t->reason, sizeof t->reason, fmt, ap);
    va_end(ap);
}

void tst_note(Tst *t, const char *fmt, ...)
{
    va_list ap;
    (void)t;
    printf("    note: ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static char root[4096];

static const char *project_root(void)
{
    if (!root[0]) {
        const char *r = getenv("RAYCOST_ROOT");
        if (r)
            snprintf(root, sizeof root, "%s", r);
        else if (!getcwd(root, sizeof root))
            strcpy(root, ".");
    }
    return root;
}

const char *tst_fixture(const char *rel)
{
    static char path[4096];
    snprintf(path, sizeof path, "%s/test/data/%s", project_root(), rel);
    if (exists(path))
        return path;
    snprintf(path, sizeof path, "%s/../shared/fixtures/%s", project_root(), rel);
    if (exists(path))
        return path;
    return NULL;
}

const char *tst_fixture_dir(const char *reldir)
{
    return tst_fixture(reldir);
}

const char *tst_raycost(void)
{
    static char path[4096];
    const char *r = getenv("RAYCOST");
    if (r)
        return r;
    snprintf(path, sizeof path, "%s/raycost", project_root());
    return path;
}

static char tmpdir[256];

static void remove_tmpdir(void)
{
    char cmd[300];
    if (tmpdir[0] && !getenv("TST_KEEP")) {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
        if (system(cmd) != 0)
            fprintf(stderr, "could not remove %s\n", tmpdir);
    }
}

const char *tst_tmpdir(void)
{
    if (!tmpdir[0]) {
        snprintf(tmpdir, sizeof tmpdir, "/tmp/raycost-test.XXXXXX");
        if (!mkdtemp(tmpdir)) {
            perror("mkdtemp");
            exit(2);
        }
        atexit(remove_tmpdir);
    }
    return tmpdir;
}

unsigned tst_xorshift(uint64_t *state, unsigned n)
{
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    return (unsigned)(*state % n);
}

char *tst_slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    char *buf = NULL;
    size_t n = 0, cap = 0, r;
    if (!fp)
        return NULL;
    for (;;) {
        if (cap - n < 65536) {
            cap = cap ? cap * 2 : 131072;
            buf = realloc(buf, cap + 1);
            if (!buf) {
                fclose(fp);
                return NULL;
            }
        }
        r = fread(buf + n, 1, cap - n, fp);
        if (r == 0)
            break;
        n += r;
    }
    fclose(fp);
    buf[n] = '\0';
    if (len)
        *len = n;
    return buf;
}

int tst_write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return -1;
    fputs(text, fp);
    return fclose(fp);
}

int tst_run(const char *cmd, char **out, size_t *outlen, char **err)
{
    char full[16384], ofile[512], efile[512];
    int st;
    static int seq;
    snprintf(ofile, sizeof ofile, "%s/run%d.out", tst_tmpdir(), seq);
    snprintf(efile, sizeof efile, "%s/run%d.err", tst_tmpdir(), seq++);
    snprintf(full, sizeof full, "( %s ) >'%s' 2>'%s' </dev/null", cmd, ofile, efile);
    st = system(full);
    if (out)
        *out = tst_slurp(ofile, outlen);
    if (err)
        *err = tst_slurp(efile, NULL);
    unlink(ofile);
    unlink(efile);
    if (st == -1 || !WIFEXITED(st))
        return -1;
    return WEXITSTATUS(st);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    size_t i, ntests = sizeof tests / sizeof tests[0];
    int passed = 0, failed = 0, skipped = 0;
    project_root();
    setvbuf(stdout, NULL, _IOLBF, 0);
    {   /* hermetic: no test sees the user's calibration file */
        char calib[400];
        snprintf(calib, sizeof calib, "%s/calib.json", tst_tmpdir());
        setenv("RAYCOST_CALIB", calib, 1);
    }
    for (i = 0; i < ntests; i++) {
        Tst t;
        if (argc > 1 && !strstr(tests[i].name, argv[1]))
            continue;
        double t0;
        memset(&t, 0, sizeof t);
        t.name = tests[i].name;
        t0 = now();
        tests[i].fn(&t);
        if (t.nfail) {
            printf("FAIL %s (%.1f s)\n", t.name, now() - t0);
            failed++;
        } else if (t.skipped) {
            printf("skip %s: %s\n", t.name, t.reason);
            skipped++;
        } else {
            printf("ok   %s (%.1f s)\n", t.name, now() - t0);
            passed++;
        }
    }
    if (skipped)
        printf("%d skipped (listed above)\n", skipped);
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
