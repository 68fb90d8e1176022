/*
** t_hardening.c — hostile input (issue 10): every fuzzer finding kept in
** test/fuzz/regress/<target>/ replayed through the command that reads
** that kind of input, limits with clear messages, the memory ceiling.
**
** Resolutions as in the fuzz targets (oconv -r 256, obj2mesh -r 64):
** coincident surfaces split down to the resolution.
** Commands run with fork/exec (no shell: fuzz inputs become argv words
** and file contents verbatim).  A run passes when it exits (no signal,
** status < 128), prints no sanitizer report, and a failure says what is
** wrong with which input ("file:line: msg" or "file: msg").
*/
#include "test/tst.h"
#include "rad/rad.h"

#include <dirent.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Run argv (argv[0] = path) with stdin from `in` (NULL = /dev/null),
** stdout discarded unless `outpath`; stderr into *err (malloc'ed).
** Returns the exit status, 128 + signal if killed, -1 if not run. */
static int run_argv(char *const *argv, const char *in, const char *outpath,
                    const char *env, char **err)
{
    char efile[600];
    static int seq;
    pid_t pid;
    int st;
    snprintf(efile, sizeof efile, "%s/hard%d.err", tst_tmpdir(), seq++);
    fflush(NULL);
    if ((pid = fork()) < 0)
        return -1;
    if (pid == 0) {
        int i = open(in ? in : "/dev/null", O_RDONLY);
        int o = open(outpath ? outpath : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = open(efile, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (i < 0 || o < 0 || e < 0)
            _exit(127);
        dup2(i, 0);
        dup2(o, 1);
        dup2(e, 2);
        if (env)
            putenv((char *)env);
        execv(argv[0], argv);
        _exit(127);
    }
    if (waitpid(pid, &st, 0) < 0)
        return -1;
    if (err)
        *err = tst_slurp(efile, NULL);
    unlink(efile);
    if (WIFSIGNALED(st))
        return 128 + WTERMSIG(st);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The checks every hostile run must pass.  `who` names the input in
** messages; `mention` (may be NULL) must appear in a failure's message. */
static void check_run(Tst *t, const char *who, int st, const char *err, const char *mention)
{
    const char *e = err ? err : "";
    if (st < 0 || st >= 128)
        FAILF("%s: exit status %d (crash or signal)", who, st);
    if (strstr(e, "Sanitizer") || strstr(e, "runtime error") || strstr(e, "LeakSanitizer"))
        FAILF("%s: sanitizer report:\n%.600s", who, e);
    if (st != 0 && st < 128) {
        if (!*e)
            FAILF("%s: exit %d without a message", who, st);
        else if (!strchr(e, ':'))
            FAILF("%s: message has no 'file:' part: %.300s", who, e);
        else if (mention && !strstr(e, mention) && !strstr(e, "memory limit"))
            FAILF("%s: message does not name '%s': %.300s", who, mention, e);
    }
}

static const char *scratch(const char *name)
{
    static char p[4][600];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", tst_tmpdir(), name);
    return p[k];
}

/* A small frozen octree (and the rays used on every octree) in the
** scratch directory; NULL if it cannot be made. */
static const char *tiny_oct(Tst *t)
{
    static char oct[600];
    static int done;
    char *err = NULL;
    if (!done) {
        char rad[600];
        done = 1;
        snprintf(rad, sizeof rad, "%s", scratch("tiny.rad"));
        snprintf(oct, sizeof oct, "%s", scratch("tiny.oct"));
        tst_write_file(rad, "void plastic red 0 0 5 .8 .2 .2 0 0\n"
                        "red sphere s 0 0 4 0 0 0 1\n"
                        "red polygon p 0 0 12 -5 -5 -1 5 -5 -1 5 5 -1 -5 5 -1\n"
                        "void light l 0 0 3 100 100 100\nl sphere lamp 0 0 4 0 0 4 .5\n");
        tst_write_file(scratch("cube.rays"), "0 0 10 0 0 -1\n-10 0 0 1 .01 .02\n"
                   "0 0 0 1 1 1\n1e10 1e10 1e10 -1 -1 -1\n3 3 3 -1 -1 -1\n");
        char *argv[] = { (char *)tst_raycost(), "oconv", "-f", rad, NULL };
        if (run_argv(argv, NULL, oct, NULL, &err) != 0)
            oct[0] = '\0';
        free(err);
    }
    if (!oct[0])
        tst_skip(t, "cannot build a small octree with raycost oconv");
    return oct[0] ? oct : NULL;
}

/* ---- the regression corpus ----------------------------------------------- */

typedef void (*ReplayFn)(Tst *t, const char *path);

static void replay_scene(Tst *t, const char *path)
{
    char *err = NULL;
    /* the object limit of fz_scene.c, so an input that stops there
    ** stops here too */
    char *argv[] = { (char *)tst_raycost(), "--max-objects", "20000", "oconv", "-r", "256",
                     (char *)path, NULL };
    int st = run_argv(argv, NULL, NULL, NULL, &err);
    check_run(t, path, st, err, strrchr(path, '/') + 1);
    free(err);
}

static void replay_octree(Tst *t, const char *path)
{
    char *err = NULL;
    char *rays[] = { (char *)tst_raycost(), "rays", "-on", (char *)path, NULL };
    char *info[] = { (char *)tst_raycost(), "getinfo", "-d", (char *)path, NULL };
    int st = run_argv(rays, scratch("cube.rays"), NULL, NULL, &err);
    check_run(t, path, st, err, strrchr(path, '/') + 1);
    free(err);
    st = run_argv(info, NULL, NULL, NULL, &err);
    check_run(t, path, st, err, strrchr(path, '/') + 1);
    free(err);
}

/* A view input both as a view file (-vf) and as command-line words. */
static void replay_view(Tst *t, const char *path)
{
    const char *oct = tiny_oct(t);
    char *err = NULL, *text, *argv[80], *w;
    int n = 0, st;
    if (!oct)
        return;
    char *vf[] = { (char *)tst_raycost(), "trace", "-q", "-x", "8", "-y", "8", "-vf",
                   (char *)path, (char *)oct, NULL };
    st = run_argv(vf, NULL, NULL, NULL, &err);
    check_run(t, path, st, err, NULL);
    free(err);
    if ((text = tst_slurp(path, NULL)) == NULL)
        return;
    argv[n++] = (char *)tst_raycost();
    argv[n++] = "trace";
    argv[n++] = "-q";
    for (w = strtok(text, " \t\r\n"); w && n < 72; w = strtok(NULL, " \t\r\n"))
        if (w[0] == '-' && w[1] == 'v' && w[2] != 'f')     /* view options only */
            argv[n++] = w;
    argv[n++] = "-x"; argv[n++] = "8"; argv[n++] = "-y"; argv[n++] = "8";
    argv[n++] = (char *)oct;
    argv[n] = NULL;
    st = run_argv(argv, NULL, NULL, NULL, &err);
    check_run(t, path, st, err, NULL);
    free(err);
    free(text);
}

static void replay_rays(Tst *t, const char *path)
{
    const char *oct = tiny_oct(t);
    char *err = NULL;
    if (!oct)
        return;
    char *argv[] = { (char *)tst_raycost(), "rays", "-on", (char *)oct, NULL };
    int st = run_argv(argv, path, NULL, NULL, &err);
    check_run(t, path, st, err, "stdin");
    free(err);
}

static void replay_obj(Tst *t, const char *path)
{
    char *err = NULL;
    char *argv[] = { (char *)tst_raycost(), "obj2mesh", "-r", "64", (char *)path,
                     (char *)scratch("out.rtm"), NULL };
    int st = run_argv(argv, NULL, NULL, NULL, &err);
    check_run(t, path, st, err, strrchr(path, '/') + 1);
    free(err);
}

/* A mesh input: a scene holding it through oconv, then rays through it. */
static void replay_rtm(Tst *t, const char *path)
{
    char text[1200], *err = NULL, abs[1024];
    const char *rad = scratch("mesh.rad"), *oct = scratch("mesh.oct");
    int st;
    if (!realpath(path, abs))
        return;
    snprintf(text, sizeof text, "void plastic m 0 0 5 .5 .5 .5 0 0\n"
             "m mesh me 1 %s 0 0\n", abs);
    tst_write_file(rad, text);
    char *oc[] = { (char *)tst_raycost(), "oconv", (char *)rad, NULL };
    st = run_argv(oc, NULL, oct, NULL, &err);
    check_run(t, path, st, err, strrchr(path, '/') + 1);
    free(err);
    if (st != 0)
        return;
    char *rays[] = { (char *)tst_raycost(), "rays", (char *)oct, NULL };
    st = run_argv(rays, scratch("cube.rays"), NULL, NULL, &err);
    check_run(t, path, st, err, strrchr(path, '/') + 1);
    free(err);
}

static int replay_dir(Tst *t, const char *target, ReplayFn fn)
{
    char dir[512], path[1024];
    struct dirent *de;
    DIR *d;
    int n = 0;
    snprintf(dir, sizeof dir, "test/fuzz/regress/%s", target);
    if ((d = opendir(dir)) == NULL)
        return 0;
    while ((de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
        fn(t, path);
        n++;
    }
    closedir(d);
    return n;
}

TEST(hardening_regress)
{
    static const struct { const char *name; ReplayFn fn; } tg[] = {
        { "scene", replay_scene }, { "octree", replay_octree }, { "view", replay_view },
        { "rays", replay_rays }, { "obj", replay_obj }, { "rtm", replay_rtm },
    };
    int total = 0;
    if (!tiny_oct(t))
        return;
    for (size_t i = 0; i < sizeof tg / sizeof tg[0]; i++) {
        int n = replay_dir(t, tg[i].name, tg[i].fn);
        tst_note(t, "%s: %d regression inputs", tg[i].name, n);
        total += n;
    }
    if (total == 0)
        tst_skip(t, "no inputs in test/fuzz/regress/");
}

/* ---- limits and hostile input, one case each ----------------------------- */

/* Run `raycost <args>` on scene text `text` (as file `name` in scratch);
** expect failure with `want` in the message. */
static void expect_fail(Tst *t, const char *name, const char *text, const char *want,
                        const char *cmd)
{
    const char *path = scratch(name);
    char *err = NULL;
    int st;
    tst_write_file(path, text);
    char *argv[] = { (char *)tst_raycost(), (char *)cmd, (char *)path, NULL };
    st = run_argv(argv, NULL, NULL, NULL, &err);
    check_run(t, name, st, err, name);
    if (st == 0)
        FAILF("%s: accepted, wanted an error '%s'", name, want);
    else if (!err || !strstr(err, want))
        FAILF("%s: wanted '%s' in: %.300s", name, want, err ? err : "");
    free(err);
}

TEST(hardening_scene_limits)
{
    expect_fail(t, "count.rad", "void polygon p 0 0 999999999 1 2 3\n", "too large", "oconv");
    expect_fail(t, "scount.rad", "void plastic m 99999999999 a 0 0\n", "too large", "oconv");
    {
        char line[700];
        snprintf(line, sizeof line, "!xform %s\n", scratch("self.rad"));
        expect_fail(t, "self.rad", line, "nested deeper", "oconv");
    }
    expect_fail(t, "shell.rad", "!echo void sphere s 0 0 4 0 0 0 1\n", "not run", "oconv");
    expect_fail(t, "nan.rad", "void sphere s 0 0 4 0 0 0 nan\n", "not a number", "oconv");
    expect_fail(t, "huge.rad", "void sphere s 0 0 4 0 0 0 1e400\n", "out of range", "oconv");
    expect_fail(t, "array.rad", "!xform -a 100000000 -t 1 0 0 self.rad\n", "copies", "oconv");
    expect_fail(t, "zero.rad", "!xform /dev/zero\n", "not a text file", "oconv");
    expect_fail(t, "quote.rad", "!xform -n \"unterminated\n", "quote", "oconv");
    expect_fail(t, "check.rad", "void plastic m 0 0 1e999\n", "check.rad", "check");
}

TEST(hardening_binary_input)
{
    char *err = NULL;
    char *argv[] = { (char *)tst_raycost(), "oconv", "/dev/zero", NULL };
    int st = run_argv(argv, NULL, NULL, NULL, &err);
    check_run(t, "/dev/zero", st, err, "/dev/zero");
    CHECK(st != 0 && err && strstr(err, "not a text file"));
    free(err);
    char *obj[] = { (char *)tst_raycost(), "obj2mesh", NULL };
    st = run_argv(obj, "/dev/zero", NULL, NULL, &err);
    check_run(t, "obj2mesh < /dev/zero", st, err, NULL);
    CHECK(st != 0 && err && strstr(err, "not a text file"));
    free(err);
}

/* Octrees instancing each other: a cycle, and a chain deeper than the
** walk's nesting limit. */
TEST(hardening_instances)
{
    const char *oct = tiny_oct(t);
    char text[1200], *err = NULL, prev[600], cur[600];
    int st, i;
    if (!oct)
        return;
    /* cycle: a.oct instancing a.oct (oconv reads only the cube of an instance) */
    snprintf(cur, sizeof cur, "%s", scratch("cyc.oct"));
    snprintf(text, sizeof text, "void instance i 1 %s 0 0\n", cur);
    tst_write_file(scratch("cyc.rad"), text);
    {
        char buf[1200];
        snprintf(buf, sizeof buf, "cp '%s' '%s' && cd '%s' && '%s' oconv -f cyc.rad > cyc2.oct"
                 " && mv cyc2.oct cyc.oct", oct, cur, tst_tmpdir(), tst_raycost());
        CHECK(tst_run(buf, NULL, NULL, NULL) == 0);
    }
    char *rays[] = { (char *)tst_raycost(), "rays", cur, NULL };
    st = run_argv(rays, scratch("cube.rays"), NULL, NULL, &err);
    check_run(t, "instance cycle", st, err, NULL);
    CHECK(st != 0 && err && strstr(err, "cycle"));
    free(err);
    /* chain of 20 */
    snprintf(prev, sizeof prev, "%s", oct);
    for (i = 0; i < 20; i++) {
        char name[64], buf[2400];
        snprintf(name, sizeof name, "chain%d", i);
        snprintf(cur, sizeof cur, "%s/%s.oct", tst_tmpdir(), name);
        snprintf(text, sizeof text, "void instance i%d 1 %s 0 0\n", i, prev);
        snprintf(buf, sizeof buf, "%s/%s.rad", tst_tmpdir(), name);
        tst_write_file(buf, text);
        char *oc[] = { (char *)tst_raycost(), "oconv", "-f", buf, NULL };
        if (run_argv(oc, NULL, cur, NULL, NULL) != 0) {
            FAILF("oconv of instance chain level %d failed", i);
            return;
        }
        snprintf(prev, sizeof prev, "%s", cur);
    }
    char *deep[] = { (char *)tst_raycost(), "rays", cur, NULL };
    st = run_argv(deep, scratch("cube.rays"), NULL, NULL, &err);
    check_run(t, "instance chain", st, err, NULL);
    CHECK(st != 0 && err && strstr(err, "nested deeper"));
    free(err);
}

TEST(hardening_ray_lines)
{
    const char *oct = tiny_oct(t), *in = scratch("bad.rays");
    char *err = NULL, *line;
    int st;
    if (!oct)
        return;
    char *argv[] = { (char *)tst_raycost(), "rays", (char *)oct, NULL };
    tst_write_file(in, "0 0 10 0 0 -1\n0 0 10 0 0 x\n");
    st = run_argv(argv, in, NULL, NULL, &err);
    check_run(t, "bad ray", st, err, "stdin:2");
    CHECK(st != 0);
    free(err);
    line = calloc(1, 5000);
    memset(line, '1', 4998);
    line[4998] = '\n';
    tst_write_file(in, line);
    free(line);
    st = run_argv(argv, in, NULL, NULL, &err);
    check_run(t, "long ray line", st, err, "stdin:1");
    CHECK(st != 0 && err && strstr(err, "too long"));
    free(err);
    /* nan and inf are refused (they would give nonsense, not an error) */
    tst_write_file(in, "0 0 10 0 0 -1\nnan 0 0 1 0 0\n");
    st = run_argv(argv, in, NULL, NULL, &err);
    check_run(t, "nan ray", st, err, "stdin:2");
    CHECK(st != 0 && err && strstr(err, "finite"));
    free(err);
    tst_write_file(in, "0 0 0 -inf 0 0\n");
    st = run_argv(argv, in, NULL, NULL, &err);
    CHECK(st != 0 && err && strstr(err, "stdin:1"));
    free(err);
    /* huge, zero and overflowing directions: misses, with a warning */
    tst_write_file(in, "1e308 1e308 1e308 -1 -1 -1\n0 0 0 0 0 0\n0 0 0 1e200 1e200 0\n"
               "0x10 0 0 -1 0 0\n");
    st = run_argv(argv, in, NULL, NULL, &err);
    check_run(t, "odd numbers", st, err, "stdin");
    CHECK(st == 0 && err && strstr(err, "2 rays with zero direction"));
    free(err);
}

TEST(hardening_views)
{
    static const char *bad[][4] = {
        { "-vd", "0", "0", "0" }, { "-vh", "180", NULL, NULL }, { "-vh", "nan", NULL, NULL },
        { "-vtz", NULL, NULL, NULL }, { "-vp", "1", NULL, NULL }, { "-vu", "0", "1", "0" },
        { "-vh", "-5", NULL, NULL },
    };
    const char *oct = tiny_oct(t);
    if (!oct)
        return;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *argv[24], *err = NULL;
        int n = 0, st;
        argv[n++] = (char *)tst_raycost();
        argv[n++] = "trace";
        argv[n++] = "-q";
        argv[n++] = "-vd";
        argv[n++] = "0"; argv[n++] = "1"; argv[n++] = "0";
        for (int k = 0; k < 4 && bad[i][k]; k++)
            argv[n++] = (char *)bad[i][k];
        argv[n++] = "-x"; argv[n++] = "4"; argv[n++] = "-y"; argv[n++] = "4";
        argv[n++] = (char *)oct;
        argv[n] = NULL;
        st = run_argv(argv, NULL, NULL, NULL, &err);
        check_run(t, bad[i][0], st, err, NULL);
        if (st == 0)
            FAILF("view %s %s accepted", bad[i][0], bad[i][1] ? bad[i][1] : "");
        else if (!err || !strstr(err, "view"))
            FAILF("view %s: message does not say view: %.200s", bad[i][0], err ? err : "");
        free(err);
    }
}

/* ---- the memory ceiling ---------------------------------------------------- */

TEST(hardening_parse_size)
{
    size_t n;
    CHECK(rc_parse_size("123", &n) == 0 && n == 123);
    CHECK(rc_parse_size("64k", &n) == 0 && n == 65536);
    CHECK(rc_parse_size("500M", &n) == 0 && n == 500u * 1024 * 1024);
    CHECK(rc_parse_size("2G", &n) == 0 && n == 2048ull * 1024 * 1024);
    CHECK(rc_parse_size("1.5kB", &n) == 0 && n == 1536);
    CHECK(rc_parse_size("0", &n) == 0 && n == 0);
    CHECK(rc_parse_size("", &n) < 0 && rc_parse_size("-5", &n) < 0);
    CHECK(rc_parse_size("5x", &n) < 0 && rc_parse_size("inf", &n) < 0);
    CHECK(rc_parse_size(" 5", &n) < 0 && rc_parse_size("1e30", &n) < 0);
}

/* Every command that reads input, under a ceiling far too small: a
** "memory limit reached" message and a plain failure, never a crash.
** Both ways to set the ceiling: -M (before or after the command name)
** and RAYCOST_MAXMEM. */
TEST(hardening_memory_limit)
{
    char prims[600], oct[600], obj[600], *err = NULL;
    const char *rels[3] = { "scenes/prims.rad", "octrees/prims.oct", "meshes/cab.obj" };
    char *dst[3] = { prims, oct, obj };
    int st, have = 1;
    for (int k = 0; k < 3; k++) {       /* tst_fixture's string is reused */
        const char *p = tst_fixture(rels[k]);
        have &= p != NULL;
        snprintf(dst[k], 600, "%s", p ? p : "");
    }
    if (!have) {
        tst_skip(t, "fixtures scenes/prims.rad, octrees/prims.oct, meshes/cab.obj needed");
        return;
    }
    const char *rays = scratch("prims.rays");
    tst_write_file(rays, "0 0 10 0 0 -1\n");
    struct { const char *argv[12]; const char *in; } cases[] = {
        { { "-M", "2k", "check", prims }, NULL },
        { { "oconv", "-M", "2k", prims }, NULL },
        { { "-M", "2k", "estimate", prims }, NULL },
        { { "-M", "20k", "estimate", oct }, NULL },
        { { "--max-memory", "20k", "rays", oct }, rays },
        { { "-M", "20k", "trace", "-q", "-x", "4", "-y", "4", oct }, NULL },
        { { "-M", "1k", "xform", "-rz", "30", prims }, NULL },
        { { "-M", "4k", "obj2mesh", obj, "/dev/null" }, NULL },
        { { "-M", "4k", "getinfo", "-d", oct }, NULL },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *argv[16];
        int n = 0;
        argv[n++] = (char *)tst_raycost();
        for (int k = 0; cases[i].argv[k]; k++)
            argv[n++] = (char *)cases[i].argv[k];
        argv[n] = NULL;
        st = run_argv(argv, cases[i].in, NULL, NULL, &err);
        check_run(t, cases[i].argv[2], st, err, NULL);
        if (st == 0 && strcmp(cases[i].argv[2], "getinfo"))
            FAILF("%s %s: succeeded under a tiny ceiling", argv[1], argv[3]);
        else if (st != 0 && (!err || !strstr(err, "memory limit")))
            FAILF("%s %s: no 'memory limit' message: %.300s", argv[1], argv[3],
                  err ? err : "");
        free(err);
    }
    /* the environment variable, with a suffix */
    char *chk[] = { (char *)tst_raycost(), "oconv", (char *)prims, NULL };
    st = run_argv(chk, NULL, NULL, "RAYCOST_MAXMEM=2k", &err);
    check_run(t, "RAYCOST_MAXMEM=2k", st, err, NULL);
    CHECK(st != 0 && err && strstr(err, "memory limit"));
    free(err);
    st = run_argv(chk, NULL, NULL, "RAYCOST_MAXMEM=1G", &err);
    if (st != 0)
        FAILF("RAYCOST_MAXMEM=1G: %.300s", err ? err : "");
    free(err);
    st = run_argv(chk, NULL, NULL, "RAYCOST_MAXMEM=lots", &err);
    CHECK(st == 2 && err && strstr(err, "RAYCOST_MAXMEM"));
    free(err);
    /* a bad -M value */
    char *bad[] = { (char *)tst_raycost(), "-M", "5x", "oconv", (char *)prims, NULL };
    st = run_argv(bad, NULL, NULL, NULL, &err);
    CHECK(st == 2 && err && strstr(err, "-M"));
    free(err);
    /* a generous one changes nothing */
    char *ok[] = { (char *)tst_raycost(), "-M", "1G", "oconv", (char *)prims, NULL };
    if (run_argv(ok, NULL, NULL, NULL, &err) != 0)
        FAILF("-M 1G: %.300s", err ? err : "");
    free(err);
}

/* 530 coincident spheres overflow oconv's sets (511) in every leaf: a
** warning each time, as oconv gives; only the first 200 are printed. */
TEST(hardening_warning_flood)
{
    const char *rad = scratch("flood.rad");
    char *err = NULL;
    FILE *fp = fopen(rad, "w");
    int st, lines = 0;
    if (!fp) {
        FAILF("cannot write %s", rad);
        return;
    }
    fputs("void plastic m 0 0 5 1 1 1 0 0\n", fp);
    for (int i = 0; i < 530; i++)
        fprintf(fp, "m sphere s%d 0 0 4 0 0 0 1\n", i);
    fclose(fp);
    char *argv[] = { (char *)tst_raycost(), "oconv", "-r", "4", (char *)rad, NULL };
    st = run_argv(argv, NULL, NULL, NULL, &err);
    check_run(t, "flood.rad", st, err, NULL);
    for (const char *p = err ? err : ""; *p; p++)
        lines += *p == '\n';
    CHECK(strstr(err ? err : "", "set overflow") != NULL);
    CHECK(strstr(err ? err : "", "the rest are not shown") != NULL);
    CHECK(lines <= 202);
    free(err);
}

/* The total object count limit (RadOptions.max_objects, 50,000,000 by
** default), small here. */
TEST(hardening_object_limit)
{
    RadOptions opt = { 0, 0, 10 };
    RadScene *sc = rad_scene_new(&opt);
    RcErr err;
    char text[2048] = "void plastic m 0 0 5 1 1 1 0 0\n";
    for (int i = 0; i < 12; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text),
                 "m sphere s%d 0 0 4 %d 0 0 1\n", i, i);
    if (!sc) {
        FAILF("no scene");
        return;
    }
    CHECK(rad_read_text(sc, "many.rad", NULL, text, strlen(text), &err) < 0);
    if (!strstr(err.msg, "too many objects") || err.line != 11)
        FAILF("wanted too many objects at line 11: %d: %s", err.line, err.msg);
    rad_scene_free(sc);
}

/* An xform array counts the objects its copies write against the same
** limit, before the scene reader sees any: 500 copies of a 6-sided box
** are 3,000 objects, over a limit of 1,000 (fuzzer finding: 222,222
** copies of a rounded box wrote 5.8 million objects as text first). */
TEST(hardening_xform_object_limit)
{
    static const char text[] = "void plastic wall 0 0 5 .5 .5 .5 0 0\n"
                               "!genbox wall cab 1 .5 2 | xform -a 500 -t 1 0 0\n";
    RadOptions opt = { 0, 0, 1000 };
    RadScene *sc = rad_scene_new(&opt);
    RcErr err;
    if (!sc) {
        FAILF("no scene");
        return;
    }
    CHECK(rad_read_text(sc, "array.rad", NULL, text, strlen(text), &err) < 0);
    if (!strstr(err.msg, "xform writes too many objects (limit 1000)"))
        FAILF("wanted xform's object limit: %s", err.msg);
    CHECK(sc->nobj == 1);
    rad_scene_free(sc);
    opt.max_objects = 3001;         /* exactly enough: reads */
    sc = rad_scene_new(&opt);
    CHECK(sc && rad_read_text(sc, "array.rad", NULL, text, strlen(text), &err) == 0);
    CHECK(sc && sc->nobj == 3001);
    rad_scene_free(sc);
}

/* --max-cpu: a command past its CPU seconds stops with a message and
** exit status 4 (not a signal); a bad value is refused at once. */
TEST(hardening_cpu_limit)
{
    char *err = NULL;
    char *cal[] = { (char *)tst_raycost(), "--max-cpu", "1", "calibrate", "--no-save", "-q",
                    NULL };
    char *bad[] = { (char *)tst_raycost(), "--max-cpu", "0", "help", NULL };
    char *objs[] = { (char *)tst_raycost(), "--max-objects", "-3", "help", NULL };
    double t0 = rc_now();
    int st = run_argv(cal, NULL, NULL, NULL, &err);
    if (st != 4 || !err || !strstr(err, "CPU time limit reached"))
        FAILF("--max-cpu 1 calibrate: status %d: %.300s", st, err ? err : "");
    if (rc_now() - t0 > 60)
        FAILF("--max-cpu 1 took %.0f s of wall time", rc_now() - t0);
    free(err);
    st = run_argv(bad, NULL, NULL, NULL, &err);
    if (st != 2 || !err || !strstr(err, "positive number of CPU seconds"))
        FAILF("--max-cpu 0: status %d: %.300s", st, err ? err : "");
    free(err);
    st = run_argv(objs, NULL, NULL, NULL, &err);
    if (st != 2 || !err || !strstr(err, "positive count"))
        FAILF("--max-objects -3: status %d: %.300s", st, err ? err : "");
    free(err);
}
