/* t_xform.c — the built-in xform and genbox: every fixture CASES line
** byte for byte, the transform grammar (spec §7.2), quoting (§3.1),
** the spec's confirmed samples, and error cases. */
#include "test/tst.h"
#include "rad/rad.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- fixture cases ------------------------------------------------------ */

/* The command of case `name` in CASES ("name: command"), malloc'ed, or NULL. */
static char *case_command(Tst *t, const char *name)
{
    const char *p = tst_fixture("xform/CASES");
    char *text, *line, *save, *cmd = NULL;
    if (!p) {
        tst_skip(t, "fixture xform/CASES not found");
        return NULL;
    }
    if ((text = tst_slurp(p, NULL)) == NULL) {
        FAILF("cannot read %s", p);
        return NULL;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *colon = strstr(line, ": ");
        if (colon && (size_t)(colon - line) == strlen(name) && !strncmp(line, name, strlen(name))) {
            cmd = strdup(colon + 2);
            break;
        }
    }
    free(text);
    if (!cmd)
        tst_skip(t, "case %s not in CASES", name);
    return cmd;
}

/* Print where two outputs first differ, by line. */
static void first_difference(Tst *t, const char *name, const char *got, size_t glen,
                             const char *want, size_t wlen)
{
    size_t i = 0, ls = 0;
    int line = 1;
    while (i < glen && i < wlen && got[i] == want[i]) {
        if (got[i] == '\n')
            line++, ls = i + 1;
        i++;
    }
    {
        size_t ge = ls, we = ls;
        while (ge < glen && got[ge] != '\n')
            ge++;
        while (we < wlen && want[we] != '\n')
            we++;
        FAILF("%s: output differs at line %d (got %zu bytes, want %zu)\n"
              "    got:  %.*s%s\n    want: %.*s%s", name, line, glen, wlen,
              (int)(ge - ls), got + ls, ls >= glen ? "<end>" : "",
              (int)(we - ls), want + ls, ls >= wlen ? "<end>" : "");
    }
}

static void run_case_cmd(Tst *t, const char *name, const char *command)
{
    char rel[256], scenes[4096], cmd[8192], *out = NULL, *err = NULL, *want;
    const char *p;
    size_t olen = 0, wlen = 0;
    int st;

    if ((p = tst_fixture_dir("scenes")) == NULL) {
        tst_skip(t, "fixture directory scenes not found");
        return;
    }
    snprintf(scenes, sizeof scenes, "%s", p);
    snprintf(rel, sizeof rel, "xform/%s.rad", name);
    if ((p = tst_fixture(rel)) == NULL) {
        tst_skip(t, "fixture %s not found", rel);
        return;
    }
    if ((want = tst_slurp(p, &wlen)) == NULL) {
        FAILF("cannot read %s", p);
        return;
    }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s", scenes, tst_raycost(), command);
    st = tst_run(cmd, &out, &olen, &err);
    if (st != 0)
        FAILF("%s: `%s` exited %d: %s", name, command, st, err ? err : "");
    else if (!out || olen != wlen || memcmp(out, want, wlen) != 0)
        first_difference(t, name, out ? out : "", out ? olen : 0, want, wlen);
    free(out);
    free(err);
    free(want);
}

static void run_case(Tst *t, const char *name)
{
    char *command = case_command(t, name);
    if (command)
        run_case_cmd(t, name, command);
    free(command);
}

TEST(xform_case_identity)  { run_case(t, "identity"); }
TEST(xform_case_rot)       { run_case(t, "rot"); }
TEST(xform_case_scale)     { run_case(t, "scale"); }
TEST(xform_case_mirror)    { run_case(t, "mirror"); }
TEST(xform_case_mirrorz)   { run_case(t, "mirrorz"); }
TEST(xform_case_stack)     { run_case(t, "stack"); }
TEST(xform_case_array)     { run_case(t, "array"); }
TEST(xform_case_named)     { run_case(t, "named"); }
TEST(xform_case_expand)    { run_case(t, "expand"); }
TEST(xform_case_cmds)      { run_case(t, "cmds"); }
TEST(xform_case_box)       { run_case(t, "box"); }
TEST(xform_case_boxinv)    { run_case(t, "boxinv"); }
TEST(xform_case_boxround)  { run_case(t, "boxround"); }
TEST(xform_case_boxbevel)  { run_case(t, "boxbevel"); }
TEST(xform_case_boxroundn) { run_case(t, "boxroundn"); }

/* Any CASES line not covered by a named test above still gets checked. */
TEST(xform_cases_other)
{
    static const char *named[] = { "identity", "rot", "scale", "mirror", "mirrorz",
        "stack", "array", "named", "expand", "cmds", "box", "boxinv", "boxround",
        "boxbevel", "boxroundn", NULL };
    const char *p = tst_fixture("xform/CASES");
    char *text, *line, *save;
    int n = 0, k;
    if (!p) {
        tst_skip(t, "fixture xform/CASES not found");
        return;
    }
    if ((text = tst_slurp(p, NULL)) == NULL) {
        FAILF("cannot read %s", p);
        return;
    }
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *colon = strstr(line, ": ");
        if (!colon)
            continue;
        *colon = '\0';
        for (k = 0; named[k] && strcmp(named[k], line); k++)
            ;
        if (!named[k]) {
            run_case_cmd(t, line, colon + 2);
            n++;
        }
    }
    free(text);
    tst_note(t, "%d further case(s)", n);
}

/* ---- the transform grammar ---------------------------------------------- */

static int parse_words(RadXf *f, RadXf *inv, const char *s)
{
    char buf[1024], *w[64], *save, *p;
    int n = 0;
    snprintf(buf, sizeof buf, "%s", s);
    for (p = strtok_r(buf, " ", &save); p && n < 64; p = strtok_r(NULL, " ", &save))
        w[n++] = p;
    return rad_xf_parse(f, inv, n, w);
}

TEST(xform_grammar_confirmed_example)
{
    RadXf f, inv;
    double o[3] = { 0, 0, 0 }, q[3], back[3];
    char s[128];
    CHECK_EQ_INT(parse_words(&f, &inv, "-t 1 0 0 -i 3 -rz 30"), 8);
    rad_xf_point(&f, o, q);
    snprintf(s, sizeof s, "%.12g %.12g %.12g", q[0], q[1], q[2]);
    if (strcmp(s, "2.07170436782e-16 1 0") != 0)
        FAILF("origin maps to %s, spec says 2.07170436782e-16 1 0", s);
    rad_xf_point(&inv, q, back);
    CHECK(fabs(back[0]) < 1e-12 && fabs(back[1]) < 1e-12 && fabs(back[2]) < 1e-12);
}

TEST(xform_grammar_stops)
{
    RadXf f;
    CHECK_EQ_INT(parse_words(&f, NULL, "-tx 1 2 3"), 0);
    CHECK_EQ_INT(parse_words(&f, NULL, "-t 1 2"), 0);
    CHECK_EQ_INT(parse_words(&f, NULL, "-t 1 2 x"), 0);
    CHECK_EQ_INT(parse_words(&f, NULL, "-rz 90 -s 0 -t 1 2 3"), 2);     /* -s 0 ends */
    CHECK_EQ_INT(parse_words(&f, NULL, "-s 2 -i 1.5 -mx"), 2);          /* -i needs an int */
    CHECK_EQ_INT(parse_words(&f, NULL, "-mx -my -mz -mw"), 3);
    CHECK_EQ_INT(parse_words(&f, NULL, "-rz 30 file.rad -t 1 1 1"), 2);
    CHECK_EQ_INT(parse_words(&f, NULL, "-rq 30"), 0);
    CHECK_EQ_INT(parse_words(&f, NULL, "-i 99999999999 -rz 1"), 0);    /* hostile count */
    CHECK_EQ_INT(parse_words(&f, NULL, "-s 1e"), 0);
    CHECK_EQ_INT(parse_words(&f, NULL, "-s .5 -i 0 -rz 45"), 6);
    CHECK(f.sca == 0.5);                                /* -i 0 cancels the rotation */
    CHECK_EQ_INT(parse_words(&f, NULL, "-mx -s 2 -my"), 4);
    CHECK(f.sca == 2.0);
    CHECK_EQ_INT(parse_words(&f, NULL, "-mx -s 3"), 3);
    CHECK(f.sca == -3.0);
}

/* A reproducible random transform word list. */
static unsigned long rng = 12345;
static double frand(void)
{
    rng = rng * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void random_xf(char *s, size_t n)
{
    size_t len = 0;
    int k, nopt = 1 + (int)(frand() * 7);
    s[0] = '\0';
    for (k = 0; k < nopt; k++) {
        int c = (int)(frand() * 8);
        switch (c) {
        case 0: len += snprintf(s + len, n - len, " -t %.6g %.6g %.6g", frand() * 10 - 5,
                                frand() * 10 - 5, frand() * 10 - 5); break;
        case 1: len += snprintf(s + len, n - len, " -rx %.5g", frand() * 360 - 180); break;
        case 2: len += snprintf(s + len, n - len, " -ry %.5g", frand() * 360 - 180); break;
        case 3: len += snprintf(s + len, n - len, " -rz %.5g", frand() * 360 - 180); break;
        case 4: len += snprintf(s + len, n - len, " -s %.4g", 0.2 + frand() * 3); break;
        case 5: len += snprintf(s + len, n - len, " -m%c", "xyz"[(int)(frand() * 3)]); break;
        case 6: len += snprintf(s + len, n - len, " -i %d", (int)(frand() * 4)); break;
        default: len += snprintf(s + len, n - len, " -rz 90 -t 1 0 0"); break;
        }
    }
}

TEST(xform_grammar_inverse)
{
    int trial, bad = 0;
    char s[1024];
    for (trial = 0; trial < 500; trial++) {
        RadXf f, inv;
        double p[3], q[3], back[3], v[3], vq[3], vb[3], big;
        int n, i;
        random_xf(s, sizeof s);
        n = parse_words(&f, &inv, s + 1);
        {
            RadXf f2;
            if (parse_words(&f2, NULL, s + 1) != n)
                bad++;
        }
        for (i = 0; i < 3; i++)
            p[i] = frand() * 20 - 10, v[i] = frand() * 2 - 1;
        rad_xf_point(&f, p, q);
        rad_xf_point(&inv, q, back);
        rad_xf_vector(&f, v, vq);
        rad_xf_vector(&inv, vq, vb);
        big = 1 + fabs(q[0]) + fabs(q[1]) + fabs(q[2]);
        for (i = 0; i < 3; i++)
            if (fabs(back[i] - p[i]) > 1e-9 * big || fabs(vb[i] - v[i]) > 1e-9 * big)
                break;
        if (i < 3 || fabs(f.sca * inv.sca - 1.0) > 1e-12) {
            if (bad++ < 3)
                FAILF("inverse of '%s' is not forward^-1 (%.17g %.17g %.17g vs %.17g %.17g %.17g,"
                      " sca %g * %g)", s + 1, back[0], back[1], back[2], p[0], p[1], p[2],
                      f.sca, inv.sca);
        }
    }
    CHECK_EQ_INT(bad, 0);
}

/* ---- quoting (§3.1) ----------------------------------------------------- */

static int quoted_is(const char *w, const char *want)
{
    RcBuf b = {0};
    int ok;
    rad_quote_word(&b, w);
    ok = b.s && !strcmp(b.s, want);
    rc_buf_free(&b);
    return ok;
}

TEST(xform_quote_word)
{
    CHECK(quoted_is("plain", "plain"));
    CHECK(quoted_is("", "\"\""));
    CHECK(quoted_is("a b.rad", "\"a b.rad\""));
    CHECK(quoted_is("it's.rad", "\"it's.rad\""));
    CHECK(quoted_is("a\"b.rad", "'a\"b.rad'"));
    CHECK(quoted_is("'end'", "'end'"));             /* quotes only at the ends */
    CHECK(quoted_is("tab\there", "\"tab\there\""));
}

/* ---- CLI behaviour from the spec's text --------------------------------- */

static int starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

/* Run `cmd` (a shell command line), return status; output in *out. */
static int run(const char *cmd, char **out, char **err)
{
    return tst_run(cmd, out, NULL, err);
}

TEST(xform_spec_samples)
{
    char cmd[4096], *out = NULL;
    const char *d = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "%s/xs.rad", d);
    tst_write_file(cmd, "void glow g 0 0 4 1 1 1 2\nvoid dielectric w 0 0 5 .9 .9 .9 1.33 0\n");
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' xform -s 2 -rz 90 xs.rad", d, tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && strstr(out, "4                  1                  1                  1"
                             "                  4\n"));
    CHECK(out && strstr(out, "5     0.948683"));
    CHECK(out && starts_with(out, "# xform -s 2 -rz 90\n"));
    free(out);
}

TEST(xform_invert_and_names)
{
    char cmd[4096], *out = NULL;
    const char *d = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "%s/xi.rad", d);
    tst_write_file(cmd, "m sphere s 0 0 4 0 0 0 1\nm cone c 0 0 8 0 0 0 0 0 1 1 0\n"
                    "m polygon p 0 0 9 0 0 0 1 0 0 0 1 0\nm ring r 0 0 8 0 0 0 0 0 1 0 1\n"
                    "void plastic m 0 0 5 .5 .5 .5 0 0\n");
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' xform -I -n pre -m 'new mod' xi.rad", d, tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && strstr(out, "\n\"new mod\" bubble pre.s\n"));
    CHECK(out && strstr(out, "\n\"new mod\" cup pre.c\n"));
    /* vertices reversed: (0,1,0) first */
    CHECK(out && strstr(out, "pre.p\n0\n0\n9\n                  0                  1                  0\n"));
    /* ring normal negated */
    CHECK(out && strstr(out, "\n                 -0                 -0                 -1\n"));
    CHECK(out && strstr(out, "\nvoid plastic m\n"));        /* modifiers keep name and modifier */
    free(out);
}

TEST(xform_copy_commands)
{
    char cmd[4096], *out = NULL;
    const char *d = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "%s/xc.rad", d);
    tst_write_file(cmd, "!genbox a b 1 1 1\n");
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' xform -c -rz 90 xc.rad", d, tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && !strcmp(out, "# xform -c -rz 90\n\n!genbox a b 1 1 1 | xform -e -rz 90\n"));
    free(out);
}

TEST(xform_argfile_and_stdin)
{
    char cmd[4096], *out = NULL;
    const char *d = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "%s/xf.txt", d);
    tst_write_file(cmd, "# two copies\n-t 1 0 0\n!xform -rz 90\n");
    snprintf(cmd, sizeof cmd, "cd '%s' && echo 'void plastic m 0 0 0 m sphere s 0 0 4 0 0 0 1' | "
             "'%s' xform -f xf.txt", d, tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && starts_with(out, "# two copies\n# xform -n i0 -t 1 0 0\n"));
    CHECK(out && strstr(out, "\n# xform -n i1 -rz 90\n"));
    CHECK(out && strstr(out, "\nm sphere i0.s\n0\n0\n4                  1"));
    CHECK(out && strstr(out, "\nm sphere i1.s\n"));
    free(out);
}

TEST(xform_raypath)
{
    char cmd[4096], *out = NULL, *err = NULL;
    const char *d = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/lib' '%s/elsewhere'", d, d);
    CHECK_EQ_INT(run(cmd, NULL, NULL), 0);
    snprintf(cmd, sizeof cmd, "%s/lib/found.rad", d);
    tst_write_file(cmd, "m sphere s 0 0 4 0 0 0 1\n");
    snprintf(cmd, sizeof cmd, "cd '%s/elsewhere' && RAYPATH=/nonexistent:'%s/lib' '%s' xform found.rad",
             d, d, tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && strstr(out, "\nm sphere s\n"));
    free(out);
    out = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s/elsewhere' && RAYPATH=/nonexistent '%s' xform found.rad",
             d, tst_raycost());
    CHECK(run(cmd, &out, &err) != 0);
    CHECK(err && strstr(err, "xform: ") && strstr(err, "found.rad"));
    free(out);
    free(err);
}

/* ---- errors ------------------------------------------------------------- */

/* Scene text in a file, `xform ARGS file`: expect failure with `want` in stderr. */
static void expect_error(Tst *t, const char *args, const char *text, const char *want)
{
    char cmd[4096], *out = NULL, *err = NULL;
    const char *d = tst_tmpdir();
    int st;
    snprintf(cmd, sizeof cmd, "%s/bad.rad", d);
    tst_write_file(cmd, text);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' xform %s", d, tst_raycost(), args);
    st = run(cmd, &out, &err);
    if (st == 0 || !err || !strstr(err, want))
        FAILF("`xform %s` on %.40s...: exit %d, stderr '%s', want '%s'", args, text, st,
              err ? err : "", want);
    free(out);
    free(err);
}

TEST(xform_errors)
{
    expect_error(t, "bad.rad", "m blob x 0 0 0\n", "xform: (bad.rad): unknown object type \"blob\"");
    expect_error(t, "bad.rad", "m polygon tri 0 0 8 0 0 0 1 0 0 0 1\n",
                 "xform: (bad.rad): bad polygon \"tri\"");
    expect_error(t, "bad.rad", "m sphere s 0 0 3 0 0 0\n", "xform: (bad.rad): bad sphere \"s\"");
    expect_error(t, "bad.rad", "m sphere s 1 a 0 4 0 0 0 1\n", "xform: (bad.rad): bad sphere \"s\"");
    expect_error(t, "bad.rad", "m cone c 0 0 7 0 0 0 0 0 1 1\n", "xform: (bad.rad): bad cone \"c\"");
    expect_error(t, "bad.rad", "m ring r 0 0 8 0 0 0 0 0 1 0\n", "xform: (bad.rad): bad ring \"r\"");
    expect_error(t, "bad.rad", "void plastic p 0 0 9999999999 1\n", "xform: (bad.rad): bad plastic \"p\"");
    expect_error(t, "bad.rad", "void plastic p 0 0 5 1 x 1 0 0\n", "xform: (bad.rad): bad plastic \"p\"");
    expect_error(t, "bad.rad", "void plastic p 0 1 5 5 1 1 1 0 0\n", "xform: (bad.rad): bad plastic \"p\"");
    expect_error(t, "bad.rad", "void plastic p 0 0 5 1 1\n", "xform: (bad.rad): bad plastic \"p\"");
    expect_error(t, "bad.rad", "void spotlight q 0 0 4 1 1 1 1\n", "bad spotlight \"q\"");
    expect_error(t, "-tx 1 bad.rad", "", "xform: command line error at '-tx'");
    expect_error(t, "-i 99999999999 -rz 1 bad.rad", "", "command line error at '-i'");
    expect_error(t, "-a bad.rad", "", "xform: missing count for -a option");
    expect_error(t, "-a 0 -t 1 0 0 bad.rad", "", "missing count for -a option");
    expect_error(t, "-a 100000 -t 1 0 0 -a 100000 -rz 1 bad.rad", "", "copies");
    expect_error(t, "-i 600000 -rz 1 -i 600000 -rz 2 bad.rad", "", "command line error at '-i'");
    expect_error(t, "nosuch.rad", "", "nosuch.rad");
    expect_error(t, "bad.rad", "m polygon 'unterminated 0 0 9 0 0 0 1 0 0 0 1 0\n", "bad polygon");
    /* a file that xforms itself ends cleanly at the depth limit */
    expect_error(t, "bad.rad", "!xform bad.rad\n", "deeper than");
}

TEST(xform_genbox_spec)
{
    char cmd[1024], *out = NULL, *err = NULL, *p;
    int n;
    snprintf(cmd, sizeof cmd, "'%s' genbox m b 1 2 3 -r .1", tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && starts_with(out, "# genbox m b 1 2 3 -r .1\n\nm polygon b.dhgc\n0\n0\n12\n"
                                  "\t               0.9\t                 0\t               0.1\n"));
    for (n = 0, p = out; p && (p = strstr(p, "\n\nm ")) != NULL; p++)
        n++;
    CHECK_EQ_INT(n, 26);
    free(out);
    snprintf(cmd, sizeof cmd, "'%s' genbox m b 1 2 3 -b .1", tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    for (n = 0, p = out; p && (p = strstr(p, "\n\nm polygon ")) != NULL; p++)
        n++;
    CHECK_EQ_INT(n, 26);
    free(out);
    snprintf(cmd, sizeof cmd, "'%s' genbox mat box 1 2 3", tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && strstr(out, "\nmat polygon box.1540\n0\n0\n12\n"
                             "\t                 1\t                 0\t                 0\n"
                             "\t                 1\t                 0\t                 3\n"
                             "\t                 0\t                 0\t                 3\n"
                             "\t                 0\t                 0\t                 0\n"));
    free(out);
    snprintf(cmd, sizeof cmd, "'%s' genbox m b 1 0 3", tst_raycost());
    CHECK(run(cmd, &out, &err) != 0);
    CHECK(err && strstr(err, "genbox: "));
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "'%s' genbox m b 1 1 1 x", tst_raycost());
    CHECK(run(cmd, &out, &err) != 0);
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "'%s' genbox m b 1 1", tst_raycost());
    CHECK(run(cmd, &out, &err) != 0);
    free(out);
    free(err);
}

TEST(xform_shell_commands)
{
    char cmd[4096], *out = NULL, *err = NULL;
    const char *d = tst_tmpdir();
    snprintf(cmd, sizeof cmd, "%s/xsh.rad", d);
    tst_write_file(cmd, "!echo void plastic m 0 0 0\n");
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' xform --allow-commands -n p xsh.rad", d, tst_raycost());
    CHECK_EQ_INT(run(cmd, &out, NULL), 0);
    CHECK(out && !strcmp(out, "# xform -n p\n\nvoid plastic m\n0\n0\n0\n"));
    free(out);
    out = NULL;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' xform xsh.rad", d, tst_raycost());
    CHECK(run(cmd, &out, &err) != 0);
    CHECK(err && strstr(err, "--allow-commands"));
    free(out);
    free(err);
}
