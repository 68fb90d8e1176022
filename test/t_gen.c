/* t_gen.c — the built-in gensurf, genrev and genworm and their .cal
** evaluator: every line of test/data/gen/CASES gives the bytes the stock
** programs gave (test/ref/gen.sh made them); a scene's !gensurf line
** reads as the program's output does; the language's values agree with
** Radiance's rcalc; hostile input stops with a located error. */
#include "test/tst.h"
#include "rad/rad.h"
#include "rad/calc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Run every CASES line whose name starts with `prefix`; returns how many. */
static int run_cases(Tst *t, const char *prefix)
{
    const char *p = tst_fixture("gen/CASES");
    char dir[4096], *text, *line, *save;
    int n = 0;
    if (!p) {
        tst_skip(t, "fixture gen/CASES not found");
        return -1;
    }
    snprintf(dir, sizeof dir, "%s", p);
    *strrchr(dir, '/') = '\0';
    if ((text = tst_slurp(p, NULL)) == NULL) {
        FAILF("cannot read %s", p);
        return -1;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *colon = strstr(line, ": "), rel[4400], cmd[8192], *out = NULL, *err = NULL, *want;
        size_t olen = 0, wlen = 0;
        int st;
        if (!colon || strncmp(line, prefix, strlen(prefix)))
            continue;
        *colon = '\0';
        snprintf(rel, sizeof rel, "%s/%s.rad", dir, line);
        if ((want = tst_slurp(rel, &wlen)) == NULL) {
            FAILF("%s: no reference output %s", line, rel);
            continue;
        }
        snprintf(cmd, sizeof cmd, "cd '%s' && RAYPATH=. '%s' %s", dir, tst_raycost(), colon + 2);
        st = tst_run(cmd, &out, &olen, &err);
        if (st != 0)
            FAILF("%s: `%s` exited %d: %s", line, colon + 2, st, err ? err : "");
        else if (!out || olen != wlen || memcmp(out, want, wlen) != 0)
            FAILF("%s: output differs from the stock program's (%zu bytes, want %zu)",
                  line, out ? olen : 0, wlen);
        free(out);
        free(err);
        free(want);
        n++;
    }
    free(text);
    return n;
}

TEST(gen_cases_gensurf)
{
    int n = run_cases(t, "surf_");
    if (n >= 0) {
        CHECK(n >= 15);
        tst_note(t, "%d gensurf cases", n);
    }
}

TEST(gen_cases_genrev)
{
    int n = run_cases(t, "rev_");
    if (n >= 0) {
        CHECK(n >= 15);
        tst_note(t, "%d genrev cases", n);
    }
}

TEST(gen_cases_genworm)
{
    int n = run_cases(t, "worm_");
    if (n >= 0) {
        CHECK(n >= 15);
        tst_note(t, "%d genworm cases", n);
    }
}

/* A scene's "!genworm ..." line, read without --allow-commands, gives the
** objects the stock program's output gives. */
TEST(gen_scene_line)
{
    const char *p = tst_fixture("gen/worm_cone.rad");
    const char *line = "void plastic m 0 0 5 .5 .5 .5 0 0\n"
                       "!genworm m c t 0 0 '.1+.1*t' 4\n";
    RadScene *a = rad_scene_new(NULL), *b = rad_scene_new(NULL);
    RcErr err;
    int32_t i;
    if (!p) {
        tst_skip(t, "fixture gen/worm_cone.rad not found");
        goto out;
    }
    if (rad_read_text(a, "scene", NULL, line, strlen(line), &err) < 0) {
        FAILF("!genworm line: %s:%d: %s", err.file, err.line, err.msg);
        goto out;
    }
    if (rad_read_text(b, "scene", NULL, line, strchr(line, '!') - line, &err) < 0 ||
        rad_read_input(b, p, &err) < 0) {
        FAILF("reference: %s", err.msg);
        goto out;
    }
    CHECK_EQ_INT(a->nobj, b->nobj);
    for (i = 0; i < a->nobj && i < b->nobj; i++) {
        CHECK_EQ_INT(a->obj[i].type, b->obj[i].type);
        CHECK_EQ_INT(a->obj[i].nfargs, b->obj[i].nfargs);
        if (a->obj[i].nfargs == b->obj[i].nfargs && a->obj[i].nfargs > 0)
            CHECK(!memcmp(a->obj[i].fargs, b->obj[i].fargs,
                          sizeof(double) * (size_t)a->obj[i].nfargs));
    }
out:
    rad_scene_free(a);
    rad_scene_free(b);
}

/* Values printed by Radiance's rcalc (%.9g) for the same definitions:
** echo | rcalc -n -e "$DEFS" -e '$1=EXPR' with the stock build. */
TEST(gen_calc_rcalc_values)
{
    static const char DEFS[] =
        "fact(n)=if(n-.5,n*fact(n-1),1);g(f)=f(PI/2);x:3;y=x*2;z={comment}4;"
        "u(a)=if(a,a+u(a-1),0);PI:3.14159265358979323846";
    static const struct { const char *expr, *want; } V[] = {
        { "-2^2", "4" }, { "if(0,1,2)", "2" }, { "if(1e-300,1,2)", "1" },
        { "select(2,5,6,7)", "6" }, { "select(0,5,6,7)", "3" }, { "fact(5)", "120" },
        { "2^3^2", "512" }, { "7/2*3", "10.5" }, { "max(1,5,3)+min(4,-2,8)", "3" },
        { "floor(-1.5)+ceil(-1.5)", "-3" }, { "g(sin)", "1" }, { "x+y", "9" },
        { "z", "4" }, { "rand(1.5)", "0.206038798" }, { "1e2+.5e-1", "100.05" },
        { "u(3)", "6" },
    };
    size_t i;
    for (i = 0; i < sizeof V / sizeof V[0]; i++) {
        Calc *c = calc_new();
        RcErr err;
        double v = 0;
        char got[64];
        if (!c || calc_compile(c, "defs", 1, 0, DEFS, strlen(DEFS), &err) < 0 ||
            calc_eval_string(c, "expr", V[i].expr, &v, &err) < 0) {
            FAILF("%s: %s: %s", V[i].expr, c ? err.file : "", c ? err.msg : "no memory");
        } else {
            snprintf(got, sizeof got, "%.9g", v);
            if (strcmp(got, V[i].want))
                FAILF("%s = %s, rcalc says %s", V[i].expr, got, V[i].want);
        }
        calc_free(c);
    }
}

/* Run a command; it must fail with a message holding every `want` part. */
static void expect_error(Tst *t, const char *cmd, const char *want1, const char *want2)
{
    size_t n = strlen(cmd) + 8192, olen = 0;
    char *full = malloc(n), *out = NULL, *err = NULL;
    int st;
    if (!full) {
        FAILF("no memory");
        return;
    }
    snprintf(full, n, "cd '%s' && '%s' %s", tst_tmpdir(), tst_raycost(), cmd);
    st = tst_run(full, &out, &olen, &err);
    free(full);
    if (st == 0)
        FAILF("`%.200s` succeeded, expected an error", cmd);
    else if (!err || !strstr(err, want1) || (want2 && !strstr(err, want2)))
        FAILF("`%.200s`: message %s, expected '%s'%s%s", cmd, err ? err : "(none)", want1,
              want2 ? " and " : "", want2 ? want2 : "");
    free(out);
    free(err);
}

TEST(gen_hostile_input)
{
    expect_error(t, "gensurf m s s t 0 1e9 1e9", "more than", NULL);
    expect_error(t, "gensurf m s s t 0 20000 20000", "--max-objects", NULL);
    expect_error(t, "genworm m w t 0 0 .1 '1e12'", "more than", NULL);
    expect_error(t, "gensurf m s s t 'f(s)' 2 2 -e 'f(x)=f(x)+1'", "-e:1:", "deeper");
    expect_error(t, "gensurf m s s t 'f(30)' 2 2 -e 'f(n)=if(n,f(n-1)+f(n-1),1)'",
                 "-e:1:", "steps");
    expect_error(t, "gensurf m s s t 's/(t-t)' 2 2", "z(s,t):1:2: division by zero", NULL);
    expect_error(t, "genrev m r t 1 2 -e 'a=1/(1-1)'", "-e:1:", "division by zero");
    expect_error(t, "genrev m r t 'a/0' 2", "r(t):1:2:", "division by zero constant");
    expect_error(t, "gensurf m s s t foo 2 2", "z(s,t):1:1: undefined variable 'foo'", NULL);
    expect_error(t, "genworm m w 'bar(t)' 0 0 .1 2", "x(t):1:1: undefined function", NULL);
    expect_error(t, "genrev m r t 1 2 -f nosuch.cal", "cannot find file 'nosuch.cal'", NULL);
    expect_error(t, "genworm m w t 0 0 .1 2 -e 'a=(1'", "-e:1:5: ')' expected", NULL);
    expect_error(t, "genworm m w t 0 0 .1 2 -e 'a=1 {'", "-e:1:", "'}' expected");
    expect_error(t, "gensurf m s s t 0 2", "Usage", NULL);
    expect_error(t, "gensurf m s s t 0 2 2 -e", "-e needs a value", NULL);
    expect_error(t, "gensurf m s s t 0 0 2", "Usage", NULL);
}

/* Write a .cal file "deep.cal" into the scratch directory: w(t) = body. */
static int write_cal(Tst *t, const char *open, const char *mid, const char *close, int n)
{
    char path[4096];
    FILE *fp;
    int i;
    snprintf(path, sizeof path, "%s/deep.cal", tst_tmpdir());
    if ((fp = fopen(path, "w")) == NULL) {
        FAILF("cannot write %s", path);
        return -1;
    }
    fputs("{ made by t_gen.c }\nw(t) = ", fp);
    for (i = 0; i < n; i++)
        fputs(open, fp);
    fputs(mid, fp);
    for (i = 0; i < n; i++)
        fputs(close, fp);
    fputs(";\n", fp);
    return fclose(fp) == 0 ? 0 : -1;
}

/* Nesting deep enough to overflow a C stack is refused, not followed. */
TEST(gen_hostile_nesting)
{
    if (write_cal(t, "(", "t", ")", 100000) == 0)
        expect_error(t, "genworm m w 'w(t)' 0 0 .1 2 -f ./deep.cal", "deep.cal:2:",
                     "nested too deeply");
    if (write_cal(t, "t-", "t", "", 20000) == 0)
        expect_error(t, "genworm m w 'w(t)' 0 0 .1 2 -f ./deep.cal", "deep.cal:2:",
                     "nested deeper than");
    if (write_cal(t, "-(", "t", ")", 20000) == 0)
        expect_error(t, "genworm m w 'w(t)' 0 0 .1 2 -f ./deep.cal", "deep.cal:2:",
                     "nested");
}

/* In a scene the error names the scene line, then where in the command. */
TEST(gen_scene_error)
{
    const char *line = "!gensurf m s s t 's/(t-t)' 2 2\n";
    RadScene *sc = rad_scene_new(NULL);
    RcErr err;
    char text[2048];
    int rc = rad_read_text(sc, "room.rad", NULL, line, strlen(line), &err);
    CHECK(rc < 0);
    if (rc < 0) {
        rc_err_text(&err, text, sizeof text);
        if (!strstr(text, "room.rad:1") || !strstr(text, "z(s,t):1:2: division by zero"))
            FAILF("message: %s", text);
    }
    rad_scene_free(sc);
}

TEST(gen_cli_help)
{
    static const char *const prog[] = { "gensurf", "genrev", "genworm" };
    int i;
    for (i = 0; i < 3; i++) {
        char cmd[4200], *out = NULL;
        snprintf(cmd, sizeof cmd, "'%s' %s -h", tst_raycost(), prog[i]);
        CHECK_EQ_INT(tst_run(cmd, &out, NULL, NULL), 0);
        CHECK(out && strstr(out, "usage: raycost") && strstr(out, prog[i]));
        free(out);
    }
}

/* Under every memory ceiling a generator line either works or stops with
** "memory limit reached", and gives all its memory back. */
TEST(gen_memory_ceiling)
{
    const char *text = "void plastic m 0 0 5 .5 .5 .5 0 0\n"
        "!gensurf m s 'f(s)' 't' 's*t' 6 5 -s -e 'f(x)=x+g(x);g(y):y^2;K:3'\n"
        "!genrev m r 't' '1+t' 4 -s\n!genworm m w t 0 0 .1 3\n";
    size_t old = rc_mem_limit(), base, extra;
    int ok = 0, failed = 0;
    for (extra = 64; extra < (4u << 20); extra = extra * 3 / 2) {
        RadScene *sc;
        RcErr err;
        int rc;
        base = rc_mem_used();
        rc_set_mem_limit(base + extra);
        sc = rad_scene_new(NULL);
        rc = sc ? rad_read_text(sc, "mem.rad", NULL, text, strlen(text), &err) : -1;
        if (sc && rc < 0 && !strstr(err.msg, "memory limit"))
            FAILF("ceiling +%zu: %s: %s", extra, err.file, err.msg);
        rc == 0 ? ok++ : failed++;
        rad_scene_free(sc);
        rc_set_mem_limit(old);
        if (rc_mem_used() != base)
            FAILF("ceiling +%zu: %zu bytes not given back", extra, rc_mem_used() - base);
    }
    CHECK(ok > 0 && failed > 0);
    tst_note(t, "%d ceilings failed cleanly, %d worked", failed, ok);
}
