/* t_octree.c — the octree module against real oconv: every octree of
** fixtures/octrees/SHA256SIZE rebuilt and hashed (bytes after the header),
** every fixture octree read back and re-written, the spec's confirmed
** examples (§2–§3), getinfo, and damaged files (§4.1). */
#include "test/tst.h"
#include "octree/octree.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- helpers ------------------------------------------------------------ */

/* Length of the information header (through the first empty line), or -1. */
static long header_length(const char *path)
{
    FILE *fp = fopen(path, "rb");
    int c, prev = '\n';
    long n = 0;
    if (fp == NULL)
        return -1;
    while ((c = getc(fp)) != EOF) {
        n++;
        if (c == '\n' && prev == '\n') {
            fclose(fp);
            return n;
        }
        prev = c;
        if (n > (1 << 20))
            break;
    }
    fclose(fp);
    return -1;
}

/* sha256 of the bytes after the header, via sha256sum; 0 or -1. */
static int body_sha(Tst *t, const char *path, char hex[65])
{
    char cmd[4096], *out = NULL;
    long h = header_length(path);
    if (h < 0) {
        FAILF("%s: no information header", path);
        return -1;
    }
    snprintf(cmd, sizeof cmd, "tail -c +%ld '%s' | sha256sum", h + 1, path);
    if (tst_run(cmd, &out, NULL, NULL) != 0 || out == NULL || strlen(out) < 64) {
        FAILF("sha256sum failed on %s", path);
        free(out);
        return -1;
    }
    memcpy(hex, out, 64);
    hex[64] = '\0';
    free(out);
    return 0;
}

/* Directory holding fixture scene `base`.rad (and what it needs), or NULL. */
static const char *scene_dir(const char *base, char *buf, size_t n)
{
    char rel[256];
    const char *p;
    snprintf(rel, sizeof rel, "scenes/%s.rad", base);
    if ((p = tst_fixture(rel)) == NULL)
        return NULL;
    snprintf(buf, n, "%s", p);
    *strrchr(buf, '/') = '\0';
    return buf;
}

typedef struct ShaLine {
    char body[65];
    char name[128];             /* NAME.oct etc. */
    char base[128];             /* scene name */
    char opts[64];              /* oconv options the name implies */
} ShaLine;

/* Parse a SHA256SIZE, .oct lines only (duplicates dropped).  Returns
** the count, -1 if absent. */
static int sha_lines_of(const char *rel, ShaLine *v, int max)
{
    const char *p = tst_fixture(rel);
    char *text, *line, *save;
    int n = 0;
    if (p == NULL || (text = tst_slurp(p, NULL)) == NULL)
        return -1;
    for (line = strtok_r(text, "\n", &save); line && n < max;
         line = strtok_r(NULL, "\n", &save)) {
        char full[65], body[65], name[128], *dot;
        long size;
        int dup = 0;
        if (sscanf(line, "%64s %64s %ld %127s", full, body, &size, name) != 4
            || strlen(name) < 5 || strcmp(name + strlen(name) - 4, ".oct") != 0)
            continue;
        for (int i = 0; i < n; i++)
            dup |= !strcmp(v[i].name, name);
        if (dup)
            continue;
        ShaLine *s = &v[n++];
        strcpy(s->body, body);
        strcpy(s->name, name);
        snprintf(s->base, sizeof s->base, "%s", name);
        *strrchr(s->base, '.') = '\0';              /* drop .oct */
        strcpy(s->opts, "-f");
        if ((dot = strrchr(s->base, '.')) != NULL) {
            if (!strcmp(dot, ".unfrozen"))
                s->opts[0] = '\0';
            else if (dot[1] == 'n')
                snprintf(s->opts, sizeof s->opts, "-f -n %d", atoi(dot + 2));
            *dot = '\0';
        }
    }
    free(text);
    return n;
}

static int sha_lines(ShaLine *v, int max)
{
    return sha_lines_of("octrees/SHA256SIZE", v, max);
}

static int run_to_file(const char *dir, const char *args, const char *out, char **err)
{
    char cmd[20000];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s > '%s'", dir, tst_raycost(), args, out);
    return tst_run(cmd, NULL, NULL, err);
}

/* Shell jobs run side by side (xargs -P, one per core): job i's stdout
** goes to res[i] (malloc'ed).  A job prints "<sha of the bytes after the
** header> <exit status of raycost>" via strip_and_hash below. */
static void run_jobs(Tst *t, const char *tag, char **cmds, int n, char **res)
{
    char dir[1024], path[1200], cmd[2400];
    snprintf(dir, sizeof dir, "%s/jobs_%s", tst_tmpdir(), tag);
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    tst_run(cmd, NULL, NULL, NULL);
    for (int i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/%03d.sh", dir, i);
        FILE *fp = fopen(path, "w");
        if (fp == NULL) {
            FAILF("cannot write %s", path);
            return;
        }
        fprintf(fp, "%s\n", cmds[i]);
        fclose(fp);
    }
    snprintf(cmd, sizeof cmd,
             "cd '%s' && ls *.sh | xargs -P \"$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)\""
             " -I@ sh -c 'sh @ > @.out 2> @.err'", dir);
    if (tst_run(cmd, NULL, NULL, NULL) != 0)
        FAILF("running the %s jobs failed", tag);
    for (int i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/%03d.sh.out", dir, i);
        res[i] = tst_slurp(path, NULL);
        if (res[i] == NULL || res[i][0] == '\0') {
            char *e;
            snprintf(path, sizeof path, "%s/%03d.sh.err", dir, i);
            e = tst_slurp(path, NULL);
            FAILF("job %s failed: %s", cmds[i], e ? e : "");
            free(e);
        }
    }
}

/* A shell pipeline tail: drop the header (lines through the first empty
** one), sha256sum the rest; then print raycost's exit status. */
static void job_command(char *buf, size_t n, const char *dir, const char *args)
{
    static int seq;
    char rc[1200];
    /* the status file lives in the scratch directory: scene dirs may be read-only */
    snprintf(rc, sizeof rc, "%s/status.%d", tst_tmpdir(), seq++);
    snprintf(buf, n,
             "cd '%s' || exit 1\n"
             "{ '%s' %s; echo $? > '%s'; } | { while IFS= read -r l && [ -n \"$l\" ]; do :; done;"
             " sha256sum; } | cut -c1-64 | tr '\\n' ' '\n"
             "cat '%s'\n", dir, tst_raycost(), args, rc, rc);
}

/* Check "<hash> <status>" against the expected hash. */
static void check_job(Tst *t, const char *name, const char *what, const char *res,
                      const char *want)
{
    char hex[65];
    int rc = -1;
    if (res == NULL)
        return;                                 /* reported by run_jobs */
    if (sscanf(res, "%64s %d", hex, &rc) != 2) {
        FAILF("%s: %s: no result (\"%s\")", name, what, res);
        return;
    }
    if (rc != 0)
        FAILF("%s: %s failed (exit %d)", name, what, rc);
    else if (strcmp(hex, want) != 0)
        FAILF("%s: %s: sha256 after header differs", name, what);
}

/* Octrees to make and compare with their SHA256SIZE line, run together. */
typedef struct Jobs {
    char       *cmds[64], *res[64];
    const char *names[64], *want[64];
    int         n;
} Jobs;

/* `raycost args` in dir makes the octree name, whose hash should be want. */
static void job_add(Jobs *j, const char *dir, const char *args, const char *name,
                    const char *want)
{
    j->cmds[j->n] = malloc(16384);
    job_command(j->cmds[j->n], 16384, dir, args);
    j->names[j->n] = name;
    j->want[j->n++] = want;
}

/* Runs the jobs, checks each (what: the step, for the messages), frees. */
static void jobs_check(Tst *t, Jobs *j, const char *tag, const char *what)
{
    run_jobs(t, tag, j->cmds, j->n, j->res);
    for (int i = 0; i < j->n; i++) {
        check_job(t, j->names[i], what, j->res[i], j->want[i]);
        free(j->cmds[i]);
        free(j->res[i]);
    }
}

/* ---- every SHA256SIZE octree, rebuilt ------------------------------------- */

TEST(octree_sha_all)
{
    ShaLine v[64];
    int n = sha_lines(v, 64), skipped = 0;
    char dirbuf[4096], args[512];
    Jobs j = { .n = 0 };
    if (n < 0) {
        tst_skip(t, "fixture octrees/SHA256SIZE not found");
        return;
    }
    for (int i = 0; i < n; i++) {
        const char *dir = scene_dir(v[i].base, dirbuf, sizeof dirbuf);
        if (dir == NULL) {
            tst_note(t, "skipped %s: scenes/%s.rad not found", v[i].name, v[i].base);
            skipped++;
            continue;
        }
        snprintf(args, sizeof args, "oconv %s %s.rad", v[i].opts, v[i].base);
        job_add(&j, dir, args, v[i].name, v[i].body);
    }
    jobs_check(t, &j, "sha", "raycost oconv");
    tst_note(t, "%d octrees rebuilt and compared, %d skipped", j.n, skipped);
}

/* ---- every fixture octree read back and re-written -------------------------- */

/* oconv -i old.oct with no new scene reads everything (objects, or the
** scene files re-read) and writes the tree again: the same bytes. */
TEST(octree_roundtrip_all)
{
    ShaLine v[64];
    int n = sha_lines(v, 64);
    char dirbuf[4096], args[8192], rel[256];
    Jobs j = { .n = 0 };
    if (n < 0) {
        tst_skip(t, "fixture octrees/SHA256SIZE not found");
        return;
    }
    for (int i = 0; i < n; i++) {
        const char *oct, *dir;
        char octpath[4096];
        snprintf(rel, sizeof rel, "octrees/%s", v[i].name);
        if ((oct = tst_fixture(rel)) == NULL)
            continue;                       /* too large to ship */
        snprintf(octpath, sizeof octpath, "%s", oct);
        if ((dir = scene_dir(v[i].base, dirbuf, sizeof dirbuf)) == NULL) {
            tst_note(t, "skipped %s: its scene directory is absent", v[i].name);
            continue;
        }
        snprintf(args, sizeof args, "oconv -w -i '%s'", octpath);
        job_add(&j, dir, args, v[i].name, v[i].body);
    }
    jobs_check(t, &j, "rt", "read back and re-write");
    tst_note(t, "%d fixture octrees read back and re-written", j.n);
}

/* The same in-process for a frozen octree: oct_read + oct_write. */
TEST(octree_roundtrip_api)
{
    const char *p = tst_fixture("octrees/prims.oct");
    char out[1024], src[4096];
    OctTree *tr;
    RcErr err;
    FILE *fp;
    if (p == NULL) {
        tst_skip(t, "fixture octrees/prims.oct not found");
        return;
    }
    snprintf(src, sizeof src, "%s", p);
    if (oct_read(&tr, src, 2, NULL, &err) < 0) {
        FAILF("oct_read: %s", err.msg);
        return;
    }
    CHECK(tr->frozen);
    CHECK_EQ_INT(tr->nobj, 38);
    CHECK(!strcmp(tr->cubestr[2], "-3.5004554354"));
    snprintf(out, sizeof out, "%s/api.oct", tst_tmpdir());
    fp = fopen(out, "wb");
    CHECK(fp != NULL);
    if (fp) {
        CHECK(oct_write(tr, fp, "oconv -f prims.rad", &err) == 0);
        fclose(fp);
        size_t la, lb;
        char *a = tst_slurp(src, &la), *b = tst_slurp(out, &lb);
        long ha = header_length(src), hb = header_length(out);
        CHECK(a && b && ha > 0 && hb > 0);
        if (a && b && ha > 0 && hb > 0)
            CHECK(la - ha == lb - hb && !memcmp(a + ha, b + hb, la - ha));
        free(a);
        free(b);
    }
    oct_free(tr);
}

/* ---- spec §3.6 worked example, §3.2 reals -------------------------------------- */

static char *run_oconv(Tst *t, const char *dir, const char *args, size_t *len, int *status)
{
    char cmd[4096], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' oconv %s", dir, tst_raycost(), args);
    *status = tst_run(cmd, &out, len, &err);
    if (*status != 0 && err && err[0] && !strstr(args, "2>&1"))
        tst_note(t, "oconv %s: %s", args, err);
    free(err);
    return out;
}

static const unsigned char *body_of(const char *s, size_t len, size_t *blen)
{
    const char *e = memmem(s, len, "\n\n", 2);
    if (e == NULL)
        return NULL;
    *blen = len - (size_t)(e + 2 - s);
    return (const unsigned char *)e + 2;
}

TEST(octree_worked_example)
{
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len, blen;
    int st;
    static const unsigned char want[] = {
        0x01, 0x1f, '-','1','.','0','0','0','0','1',0, '-','1','.','0','0','0','0','1',0,
        '-','1','.','0','0','0','0','1',0, '2','.','0','0','0','0','2',0,
        't','1','.','r','a','d',0, 0, 0,0,0,2, 1, 0,0,0,1, 0,0,0,1 };
    snprintf(path, sizeof path, "%s/t1.rad", d);
    tst_write_file(path, "void plastic red 0 0 5 .5 .1 .1 0 0\nred sphere s1 0 0 4 0 0 0 1\n");
    char *out = run_oconv(t, d, "t1.rad", &len, &st);
    CHECK_EQ_INT(st, 0);
    CHECK_EQ_INT(len, 106);
    if (out && len > 0) {
        CHECK(!strncmp(out, "#?RADIANCE\noconv t1.rad\nFORMAT=Radiance_octree\n\n", 48));
        const unsigned char *b = body_of(out, len, &blen);
        CHECK(b && blen == sizeof want && !memcmp(b, want, sizeof want));
    }
    free(out);
    /* frozen: the object records of §3.6 */
    out = run_oconv(t, d, "-f t1.rad", &len, &st);
    CHECK_EQ_INT(st, 0);
    static const unsigned char rec[] = {
        0x0c, 0xff,0xff,0xff,0xff, 'r','e','d',0, 0,0, 0,5,
        0x3f,0xff,0xff,0xff,0x00, 0x66,0x66,0x66,0x65,0xfd, 0x66,0x66,0x66,0x65,0xfd,
        0,0,0,0,0, 0,0,0,0,0,
        0x02, 0,0,0,0, 's','1',0, 0,0, 0,4, 0,0,0,0,0, 0,0,0,0,0, 0,0,0,0,0,
        0x3f,0xff,0xff,0xff,0x01, 0xff };
    CHECK(out && len > sizeof rec && !memcmp(out + len - sizeof rec, rec, sizeof rec));
    free(out);
}

TEST(octree_real_encoding)
{
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len;
    int st;
    /* spec §3.2 examples, in this order */
    static const unsigned char want[] = {
        0x3f,0xff,0xff,0xff,0x00,  0x3f,0xff,0xff,0xff,0x01,  0x66,0x66,0x66,0x65,0xfd,
        0x4c,0xcc,0xcc,0xcc,0xff,  0xc0,0x00,0x00,0x01,0x00,  0xa0,0x00,0x00,0x01,0x02,
        0,0,0,0,0,  0,0,0,0,0,  0,0,0,0,0,  0x7f,0xff,0xff,0xff,0x7f };
    snprintf(path, sizeof path, "%s/reals.rad", d);
    tst_write_file(path, "void plastic m 0 0 10 0.5 1.0 0.1 0.3 -0.5 -3 0 -0 -1e-40 1e40\n"
                     "m sphere s 0 0 4 0 0 0 1\n");
    char *out = run_oconv(t, d, "-f reals.rad", &len, &st);
    CHECK_EQ_INT(st, 0);
    CHECK(out && memmem(out, len, want, sizeof want) != NULL);
    free(out);
    /* read back: 0.1 -> 0.09999999999417923, 3 -> 3.0000000004656613 */
    snprintf(path, sizeof path, "%s/reals.oct", d);
    char args[1200];
    snprintf(args, sizeof args, "-f reals.rad > '%s'", path);
    free(run_oconv(t, d, args, &len, &st));
    OctTree *tr;
    RcErr err;
    if (oct_read(&tr, path, 2, NULL, &err) < 0) {
        FAILF("oct_read: %s", err.msg);
        return;
    }
    CHECK(tr->scene->obj[0].nfargs == 10);
    CHECK(tr->scene->obj[0].fargs[2] == 0.09999999999417923);
    CHECK(tr->scene->obj[0].fargs[5] == -3.0000000004656613);
    /* 0.5 is written as M = 0x3fffffff, e = 0 */
    CHECK(tr->scene->obj[0].fargs[0] == (1073741823 + 0.5) * (1.0 / 2147483647));
    oct_free(tr);
}

/* ---- oconv behaviour confirmed in the spec ------------------------------------- */

TEST(octree_bcube)
{
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len;
    int st;
    snprintf(path, sizeof path, "%s/unit.rad", d);
    tst_write_file(path, "void plastic w 0 0 5 .5 .5 .5 0 0\nw sphere s 0 0 4 0 0 0 1\n");
    free(run_oconv(t, d, "-b -1 -1 -1 2 unit.rad", &len, &st));
    CHECK_EQ_INT(st, 0);
    char *out = run_oconv(t, d, "-b -0.99 -1 -1 2 unit.rad 2>&1", &len, &st);
    CHECK(st != 0);
    CHECK(out && strstr(out, "boundary does not encompass scene"));
    free(out);
}

TEST(octree_set_overflow)
{
    /* 600 concentric spheres at -r 2: one root FULL node of 511 objects */
    const char *d = tst_tmpdir();
    char path[1024];
    FILE *fp;
    size_t len, blen;
    int st;
    snprintf(path, sizeof path, "%s/many.rad", d);
    fp = fopen(path, "w");
    fprintf(fp, "void plastic w 0 0 5 .5 .5 .5 0 0\n");
    for (int i = 0; i < 600; i++)
        fprintf(fp, "w sphere s%d 0 0 4 0 0 0 %g\n", i, 1.0 + i * 0.01);
    fclose(fp);
    char *out = run_oconv(t, d, "-w -r 2 many.rad", &len, &st);
    CHECK_EQ_INT(st, 0);
    const unsigned char *b = out ? body_of(out, len, &blen) : NULL;
    CHECK(b != NULL);
    if (b) {
        /* magic, 4 cube strings, file name, terminator, count, root */
        size_t i = 2;
        for (int k = 0; k < 6 && i < blen; k++)
            i += strlen((const char *)b + i) + 1;
        i += 4;
        CHECK(i + 5 <= blen && b[i] == 1);
        if (i + 5 <= blen)
            CHECK_EQ_INT((b[i + 1] << 24) | (b[i + 2] << 16) | (b[i + 3] << 8) | b[i + 4], 511);
        CHECK_EQ_INT(blen, i + 5 + 4 * 511);
    }
    free(out);
}

TEST(octree_modifiers_only)
{
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len, blen;
    int st;
    snprintf(path, sizeof path, "%s/mods.rad", d);
    tst_write_file(path, "void plastic w 0 0 5 .5 .5 .5 0 0\n");
    char *out = run_oconv(t, d, "mods.rad", &len, &st);
    static const unsigned char want[] = { 1, 0x1f, '0',0,'0',0,'0',0,'0',0,
        'm','o','d','s','.','r','a','d',0, 0, 0,0,0,1, 0 };
    const unsigned char *b = out ? body_of(out, len, &blen) : NULL;
    CHECK(b && blen == sizeof want && !memcmp(b, want, sizeof want));
    free(out);
}

TEST(octree_include_old)
{
    /* oconv -i a.oct b.rad: names t1.rad then b.rad; header lines copied */
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len, blen;
    int st;
    snprintf(path, sizeof path, "%s/i1.rad", d);
    tst_write_file(path, "void plastic red 0 0 5 .5 .1 .1 0 0\nred sphere s1 0 0 4 0 0 0 1\n");
    snprintf(path, sizeof path, "%s/i2.rad", d);
    tst_write_file(path, "red sphere s2 0 0 4 0.5 0 0 0.25\n");
    free(run_oconv(t, d, "i1.rad > i1u.oct", &len, &st));
    CHECK_EQ_INT(st, 0);
    char *out = run_oconv(t, d, "-i i1u.oct i2.rad", &len, &st);
    CHECK_EQ_INT(st, 0);
    static const char hdr[] = "#?RADIANCE\noconv i1.rad\noconv -i i1u.oct i2.rad\n"
                              "FORMAT=Radiance_octree\n\n";
    static const char names[] = "i1.rad\0i2.rad\0\0\0\0\0\3";
    CHECK(out && !strncmp(out, hdr, sizeof hdr - 1));
    const unsigned char *b = out ? body_of(out, len, &blen) : NULL;
    CHECK(b && memmem(b, blen, names, sizeof names - 1) != NULL);
    free(out);
    out = run_oconv(t, d, "-b 0 0 0 1 -i i1u.oct i2.rad 2>&1", &len, &st);
    CHECK(st != 0 && out && strstr(out, "only one of"));
    free(out);
}

TEST(octree_header_quoting)
{
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len;
    int st;
    snprintf(path, sizeof path, "%s/a b.rad", d);
    tst_write_file(path, "void plastic w 0 0 5 .5 .5 .5 0 0\n");
    char *out = run_oconv(t, d, "'a b.rad'", &len, &st);
    CHECK_EQ_INT(st, 0);
    CHECK(out && !strncmp(out, "#?RADIANCE\noconv \"a b.rad\"\n", 27));
    free(out);
    out = run_oconv(t, d, "-x a.rad 2>&1", &len, &st);
    CHECK(st != 0 && out && strstr(out, "unknown option"));
    free(out);
}

/* ---- getinfo --------------------------------------------------------------------- */

TEST(octree_getinfo)
{
    const char *p = tst_fixture("octrees/prims.oct");
    char cmd[10000], dir[4096], *out = NULL;
    if (p == NULL) {
        tst_skip(t, "fixture octrees/prims.oct not found");
        return;
    }
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' getinfo prims.oct", dir, tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, &out, NULL, NULL), 0);
    CHECK(out && !strcmp(out, "prims.oct:\n\t#?RADIANCE\n\toconv -f prims.rad\n"
                              "\tFORMAT=Radiance_octree\n\t\n"));
    free(out);
    out = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' getinfo -d prims.oct", dir, tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, &out, NULL, NULL), 0);
    CHECK(out && !strcmp(out, "prims.oct: -5.00001 -5.00001 -3.5004554354 10.00002\n"));
    free(out);
    out = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' getinfo < prims.oct", dir, tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, &out, NULL, NULL), 0);
    CHECK(out && !strcmp(out, "#?RADIANCE\noconv -f prims.rad\nFORMAT=Radiance_octree\n\n"));
    free(out);
}

/* ---- leaves ----------------------------------------------------------------------- */

typedef struct LeafSum {
    double volume;
    long leaves, full, members;
    int maxdepth, bad;
    double rootsize;
} LeafSum;

static int sum_leaf(void *ctx, int depth, const double org[3], double size,
                    const int32_t *set, int n)
{
    LeafSum *s = ctx;
    (void)org;
    s->volume += size * size * size;
    s->leaves++;
    s->full += n > 0;
    s->members += n;
    if (depth > s->maxdepth)
        s->maxdepth = depth;
    if (size != ldexp(s->rootsize, -depth))
        s->bad++;
    for (int k = 1; k < n; k++)
        if (set[k] <= set[k - 1])
            s->bad++;
    return 0;
}

TEST(octree_leaves)
{
    const char *p = tst_fixture("octrees/chair.oct");
    OctTree *tr;
    RcErr err;
    LeafSum s;
    char path[4096];
    if (p == NULL) {
        tst_skip(t, "fixture octrees/chair.oct not found");
        return;
    }
    snprintf(path, sizeof path, "%s", p);
    if (oct_read(&tr, path, 1, NULL, &err) < 0) {
        FAILF("oct_read: %s", err.msg);
        return;
    }
    memset(&s, 0, sizeof s);
    s.rootsize = tr->size;
    CHECK_EQ_INT(oct_leaves(tr, sum_leaf, &s), 0);
    CHECK_EQ_INT(s.bad, 0);
    CHECK(fabs(s.volume - tr->size * tr->size * tr->size) <= 1e-9 * s.volume);
    CHECK(s.full > 0 && s.leaves >= s.full && s.maxdepth > 0);
    tst_note(t, "chair.oct: %ld leaves, %ld full, %ld members, depth %d", s.leaves, s.full,
             s.members, s.maxdepth);
    oct_free(tr);
}

/* ---- damaged files (§4.1) -------------------------------------------------------- */

static const char HDR[] = "#?RADIANCE\noconv x.rad\nFORMAT=Radiance_octree\n\n";

typedef struct Bytes {
    unsigned char b[4096];
    size_t n;
} Bytes;

static void put(Bytes *b, const void *p, size_t n)
{
    memcpy(b->b + b->n, p, n);
    b->n += n;
}
static void put_str(Bytes *b, const char *s) { put(b, s, strlen(s) + 1); }
static void put_int(Bytes *b, long v, int n)
{
    while (n-- > 0)
        b->b[b->n++] = (unsigned char)((unsigned long)v >> (8 * n));
}

/* Start of a file: header, magic, cube, no names, count. */
static void start(Bytes *b, int magic, long nobj)
{
    b->n = 0;
    put(b, HDR, strlen(HDR));
    put_int(b, magic, 2);
    put_str(b, "0"); put_str(b, "0"); put_str(b, "0"); put_str(b, "1");
    put_str(b, "");
    put_int(b, nobj, 4);
}

/* A minimal frozen scene: the type table and `nobj` spheres. */
static void scene(Bytes *b, int nobj)
{
    for (int i = 0; i < RAD_NTYPES; i++)
        put_str(b, rad_type_name(i));
    put_str(b, "");
    for (int i = 0; i < nobj; i++) {
        put_int(b, RAD_SPHERE, 1);
        put_int(b, -1, 4);
        put_str(b, "s");
        put_int(b, 0, 2);
        put_int(b, 4, 2);
        for (int k = 0; k < 3; k++)
            put_int(b, 0, 5);
        put_int(b, 0x3fffffffL, 4);
        put_int(b, 1, 1);
    }
    put_int(b, 0xff, 1);
}

/* Write b, read it with load 2: must fail with `msg` in the message. */
static void expect_bad(Tst *t, const char *what, const Bytes *b, const char *msg)
{
    char path[1024];
    FILE *fp;
    OctTree *tr = NULL;
    RcErr err;
    snprintf(path, sizeof path, "%s/bad.oct", tst_tmpdir());
    fp = fopen(path, "wb");
    fwrite(b->b, 1, b->n, fp);
    fclose(fp);
    memset(&err, 0, sizeof err);
    if (oct_read(&tr, path, 2, NULL, &err) == 0) {
        FAILF("%s: accepted", what);
        oct_free(tr);
    } else if (strstr(err.msg, msg) == NULL)
        FAILF("%s: message \"%s\" lacks \"%s\"", what, err.msg, msg);
}

TEST(octree_bad_files)
{
    Bytes b;

    start(&b, 287, 1); put_int(&b, 1, 1); put_int(&b, 1, 4); put_int(&b, 0, 4); scene(&b, 1);
    {   /* the good file reads */
        char path[1024];
        FILE *fp;
        OctTree *tr;
        RcErr err;
        snprintf(path, sizeof path, "%s/good.oct", tst_tmpdir());
        fp = fopen(path, "wb");
        fwrite(b.b, 1, b.n, fp);
        fclose(fp);
        CHECK(oct_read(&tr, path, 2, NULL, &err) == 0);
        if (tr)
            oct_free(tr);
        /* every truncation of it is "truncated octree" (after the header) */
        Bytes c = b;
        size_t h = strlen(HDR);
        for (c.n = h; c.n < b.n; c.n += 3)
            expect_bad(t, "truncated", &c, "truncated");
    }
    start(&b, 300, 1); put_int(&b, 0, 1);
    expect_bad(t, "object size 17", &b, "incompatible octree format");
    start(&b, 283, 1); put_int(&b, 0, 1);
    expect_bad(t, "object size 0", &b, "incompatible octree format");
    b.n = 0;
    put(&b, "#?RADIANCE\nFORMAT=Radiance_picture\n\n", 37);
    put_int(&b, 287, 2);
    expect_bad(t, "wrong format", &b, "not an octree");
    b.n = 0;
    put(&b, "\x01\x1f\x00", 3);
    expect_bad(t, "no header", &b, "not an octree");

    start(&b, 287, 1); put_int(&b, 1, 1); put_int(&b, 1, 4); put_int(&b, 5, 4); scene(&b, 1);
    expect_bad(t, "object id out of range", &b, "out of range");
    start(&b, 287, 1); put_int(&b, 1, 1); put_int(&b, 1, 4); put_int(&b, -3, 4); scene(&b, 1);
    expect_bad(t, "negative object id", &b, "out of range");
    start(&b, 287, 2); put_int(&b, 1, 1); put_int(&b, 2, 4); put_int(&b, 1, 4);
    put_int(&b, 0, 4); scene(&b, 2);
    expect_bad(t, "unsorted set", &b, "increasing");
    start(&b, 287, 1); put_int(&b, 1, 1); put_int(&b, 500, 4); put_int(&b, 0, 4);
    expect_bad(t, "set count larger than the file", &b, "truncated");
    start(&b, 287, 1); put_int(&b, 1, 1); put_int(&b, 512, 4); put_int(&b, 0, 4);
    expect_bad(t, "set count > 511", &b, "bad set");
    start(&b, 287, 1); put_int(&b, 7, 1);
    expect_bad(t, "bad node byte", &b, "damaged");
    start(&b, 287, 1);
    for (int i = 0; i <= OCT_MAXDEPTH; i++)
        put_int(&b, 2, 1);
    expect_bad(t, "too deep", &b, "deeper than");
    start(&b, 287, 2); put_int(&b, 0, 1); scene(&b, 1);
    expect_bad(t, "fewer objects than counted", &b, "bad object count");
    start(&b, 287, 1); put_int(&b, 0, 1); scene(&b, 2);
    expect_bad(t, "more objects than counted", &b, "bad object count");
    {
        /* modifier index pointing forward */
        Bytes c;
        start(&c, 287, 1); put_int(&c, 0, 1);
        for (int i = 0; i < RAD_NTYPES; i++)
            put_str(&c, rad_type_name(i));
        put_str(&c, "");
        put_int(&c, RAD_SPHERE, 1); put_int(&c, 0, 4); put_str(&c, "s");
        put_int(&c, 0, 2); put_int(&c, 0, 2); put_int(&c, 0xff, 1);
        expect_bad(t, "modifier out of range", &c, "modifier index");
        /* a type byte beyond the table */
        start(&c, 287, 1); put_int(&c, 0, 1); put_str(&c, "sphere"); put_str(&c, "");
        put_int(&c, 3, 1);
        expect_bad(t, "type out of range", &c, "type");
        /* a type the reader does not know, used */
        start(&c, 287, 1); put_int(&c, 0, 1); put_str(&c, "hyperboloid"); put_str(&c, "");
        put_int(&c, 0, 1); put_int(&c, -1, 4); put_str(&c, "h"); put_int(&c, 0, 2);
        put_int(&c, 0, 2); put_int(&c, 0xff, 1);
        rc_set_warnings(0);
        expect_bad(t, "unknown type", &c, "unknown type");
        rc_set_warnings(1);
    }
    /* the command line gives a clear error and a non-zero status too */
    {
        char cmd[2048], *err = NULL;
        start(&b, 287, 1); put_int(&b, 1, 1); put_int(&b, 500, 4);
        char path[1024];
        snprintf(path, sizeof path, "%s/bad.oct", tst_tmpdir());
        FILE *fp = fopen(path, "wb");
        fwrite(b.b, 1, b.n, fp);
        fclose(fp);
        snprintf(cmd, sizeof cmd, "'%s' oconv -i '%s' > /dev/null", tst_raycost(), path);
        CHECK(tst_run(cmd, NULL, NULL, &err) != 0);
        CHECK(err && strstr(err, "truncated octree"));
        free(err);
    }
}

TEST(octree_instance_cycle)
{
    /* a frozen octree holding an instance of itself */
    char path[1024];
    Bytes b;
    FILE *fp;
    OctTree *tr = NULL;
    RcErr err;
    snprintf(path, sizeof path, "%s/self.oct", tst_tmpdir());
    start(&b, 287, 1);
    put_int(&b, 1, 1); put_int(&b, 1, 4); put_int(&b, 0, 4);
    for (int i = 0; i < RAD_NTYPES; i++)
        put_str(&b, rad_type_name(i));
    put_str(&b, "");
    put_int(&b, RAD_INSTANCE, 1); put_int(&b, -1, 4); put_str(&b, "me");
    put_int(&b, 1, 2); put_str(&b, path); put_int(&b, 0, 2);
    put_int(&b, 0xff, 1);
    fp = fopen(path, "wb");
    fwrite(b.b, 1, b.n, fp);
    fclose(fp);
    memset(&err, 0, sizeof err);
    if (oct_read(&tr, path, 2, NULL, &err) == 0) {
        FAILF("self-including octree accepted");
        oct_free(tr);
    } else
        CHECK(strstr(err.msg, "cycle") != NULL);
    /* oconv only reads an instance's cube: using it is fine */
    char rad[1200], cmd[4096], *e = NULL;
    snprintf(rad, sizeof rad, "%s/useself.rad", tst_tmpdir());
    fp = fopen(rad, "w");
    fprintf(fp, "void instance i1 1 '%s' 0 0\n", path);
    fclose(fp);
    snprintf(cmd, sizeof cmd, "'%s' oconv -f '%s' > '%s/useself.oct'", tst_raycost(), rad,
             tst_tmpdir());
    CHECK_EQ_INT(tst_run(cmd, NULL, NULL, &e), 0);
    free(e);
    /* but loading that for tracing finds the cycle */
    snprintf(rad, sizeof rad, "%s/useself.oct", tst_tmpdir());
    CHECK(oct_read(&tr, rad, 2, NULL, &err) < 0 && strstr(err.msg, "cycle"));
}

TEST(octree_missing_instance)
{
    const char *d = tst_tmpdir();
    char path[1024];
    size_t len;
    int st;
    snprintf(path, sizeof path, "%s/noinst.rad", d);
    tst_write_file(path, "void instance i1 1 nowhere.oct 0 0\n");
    char *out = run_oconv(t, d, "noinst.rad 2>&1", &len, &st);
    CHECK(st != 0 && out && strstr(out, "cannot find octree file"));
    free(out);
    tst_write_file(path, "void instance i1 3 nowhere.oct -rx zz 0 0\n");
    out = run_oconv(t, d, "noinst.rad 2>&1", &len, &st);
    CHECK(st != 0 && out && strstr(out, "bad transform"));
    free(out);
}

/* ---- meshes (mesh.md §4.2): the oconv side of mesh objects ------------------ */

TEST(octree_sha_meshes)
{
    ShaLine v[16];
    int n = sha_lines_of("meshes/SHA256SIZE", v, 16), done = 0;
    const char *p = tst_fixture("meshes/land.rtm");
    char out[1024], dir[4096], hex[65], args[8192], rel[256], scene[4200];
    if (n < 0 || p == NULL) {
        tst_skip(t, "fixtures meshes/SHA256SIZE or meshes/land.rtm not found");
        return;
    }
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    snprintf(scene, sizeof scene, "%s/meshes.rad", dir);
    if (access(scene, R_OK) != 0) {
        tst_skip(t, "meshes.rad not next to land.rtm");
        return;
    }
    snprintf(out, sizeof out, "%s/mesh.oct", tst_tmpdir());
    for (int i = 0; i < n; i++) {
        char *err = NULL;
        snprintf(args, sizeof args, "oconv %s %s.rad", v[i].opts, v[i].base);
        if (run_to_file(dir, args, out, &err) != 0)
            FAILF("%s: raycost %s failed: %s", v[i].name, args, err ? err : "");
        else if (body_sha(t, out, hex) == 0 && strcmp(hex, v[i].body) != 0)
            FAILF("%s: raycost %s: sha256 after header differs", v[i].name, args);
        free(err);
        err = NULL;
        snprintf(rel, sizeof rel, "meshes/%s", v[i].name);
        if ((p = tst_fixture(rel)) != NULL) {
            snprintf(args, sizeof args, "oconv -w -i '%s'", p);
            if (run_to_file(dir, args, out, &err) != 0)
                FAILF("%s: read back failed: %s", v[i].name, err ? err : "");
            else if (body_sha(t, out, hex) == 0 && strcmp(hex, v[i].body) != 0)
                FAILF("%s: re-written bytes differ", v[i].name);
            free(err);
        }
        done++;
    }
    tst_note(t, "%d mesh octrees rebuilt, compared and re-written", done);
}

/* ---- §1.8 rewrites stored by a frozen octree ----------------------------------- */

TEST(octree_prepare_rewrites)
{
    const char *d = tst_tmpdir();
    char path[1024], args[1200];
    size_t len;
    int st;
    OctTree *tr;
    RcErr err;
    snprintf(path, sizeof path, "%s/rew.rad", d);
    tst_write_file(path,
        "void sphere s1 0 0 4 0 0 0 -1\n"                  /* -> bubble, r 1 */
        "void bubble b1 0 0 4 3 0 0 -0.5\n"                /* -> sphere, r .5 */
        "void cone c1 0 0 8 0 0 0 0 0 1 -1 -1\n"           /* -> cup -> tube, 7 reals */
        "void cone c2 0 0 8 0 0 0 0 0 1 1 1\n"             /* -> cylinder, 7 reals */
        "void cone c3 0 0 8 0 0 0 0 0 1 -2 -0.5\n"         /* -> cup, radii 2 .5 */
        "void cylinder y1 0 0 7 0 0 0 0 0 1 -0.3\n"        /* -> tube, r .3 */
        "void ring r1 0 0 8 0 0 0 0 0 1 1 1\n"             /* illegal: kept as is */
        "void polygon p1 0 0 12 0 0 0 1 0 0 1 1 0 0 0 0\n"); /* 4 vertices kept */
    snprintf(args, sizeof args, "-w -f rew.rad > rew.oct");
    free(run_oconv(t, d, args, &len, &st));
    CHECK_EQ_INT(st, 0);
    snprintf(path, sizeof path, "%s/rew.oct", d);
    if (oct_read(&tr, path, 2, NULL, &err) < 0) {
        FAILF("oct_read: %s", err.msg);
        return;
    }
    RadObj *o = tr->scene->obj;
    CHECK_EQ_INT(tr->scene->nobj, 8);
    CHECK(o[0].type == RAD_BUBBLE && o[0].fargs[3] > 0.99 && o[0].fargs[3] < 1.01);
    CHECK(o[1].type == RAD_SPHERE && o[1].fargs[3] > 0.49 && o[1].fargs[3] < 0.51);
    CHECK(o[2].type == RAD_TUBE && o[2].nfargs == 7 && o[2].fargs[6] > 0.99);
    CHECK(o[3].type == RAD_CYLINDER && o[3].nfargs == 7);
    CHECK(o[4].type == RAD_CUP && o[4].nfargs == 8 && o[4].fargs[7] > 0.49
          && o[4].fargs[7] < 0.51 && o[4].fargs[6] > 1.99);
    CHECK(o[5].type == RAD_TUBE && o[5].fargs[6] > 0.29 && o[5].fargs[6] < 0.31);
    CHECK(o[6].type == RAD_RING && o[6].nfargs == 8);
    CHECK(o[7].type == RAD_POLYGON && o[7].nfargs == 12);
    /* prepared again after reading: roles and the face record */
    CHECK(rad_prepare(tr->scene, 4, &err) == 1);
    const RadCone *c = rad_cone(tr->scene, 4);
    CHECK(c && c->r0 < c->r1 && c->p0[2] > 0.99 && c->p1[2] == 0.0);
    CHECK(c && c->ad[2] < -0.99 && c->have_tm);
    CHECK(rad_prepare(tr->scene, 7, &err) == 1);
    const RadFace *f = rad_face(tr->scene, 7);
    CHECK(f && f->nv == 3 && f->ax == 2 && f->norm[2] > 0.99);
    CHECK(f && f->area > 0.49 && f->area < 0.51);
    double in[3] = { 0.6, 0.3, 0 }, out[3] = { 0.3, 0.6, 0 };
    CHECK(f && rad_inside_face(f, in) && !rad_inside_face(f, out));
    rc_set_warnings(0);
    CHECK(rad_prepare(tr->scene, 6, &err) == 0);
    rc_set_warnings(1);
    oct_free(tr);
}

TEST(octree_stdin_and_limits)
{
    const char *d = tst_tmpdir();
    char path[1024], args[4096];
    size_t len, blen;
    int st;
    snprintf(path, sizeof path, "%s/st.rad", d);
    tst_write_file(path, "void plastic red 0 0 5 .5 .1 .1 0 0\nred sphere s1 0 0 4 0 0 0 1\n");
    /* '-' reads standard input and freezes the output: no names, type table */
    char *out = run_oconv(t, d, "- < st.rad", &len, &st);
    CHECK_EQ_INT(st, 0);
    CHECK(out && !strncmp(out, "#?RADIANCE\noconv -\nFORMAT=Radiance_octree\n\n", 43));
    const unsigned char *b = out ? body_of(out, len, &blen) : NULL;
    CHECK(b && memmem(b, blen, "2.00002\0\0", 9) && memmem(b, blen, "polygon\0cone\0", 13));
    free(out);
    /* at most 255 scene file names */
    size_t n = snprintf(args, sizeof args, "st.rad");
    for (int i = 0; i < 255; i++)
        n += snprintf(args + n, sizeof args - n, " st.rad");
    snprintf(args + n, sizeof args - n, " 2>&1");
    out = run_oconv(t, d, args, &len, &st);
    CHECK(st != 0 && out && strstr(out, "too many scene files"));
    free(out);
}
