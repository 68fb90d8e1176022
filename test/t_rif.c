/*
** t_rif.c — rad's control files: `raycost rif -e` must print what the
** stock `rad -n -e` printed for every case of test/data/rif/CASES
** (expect/NAME.out, made by test/ref/rif.sh), octree absent or built;
** broken files fail with file:line; the run list matches the commands.
*/
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "estimate/estimate.h"
#include "test/tst.h"

typedef struct RifCase {
    char name[64], rif[64], oct[64], opts[80];
    const char *args;
} RifCase;

/* Next case from CASES (comments and blank lines skipped); the arguments
** are the rest of the line, shell text. */
static int next_case(char **p, RifCase *c)
{
    while (**p) {
        char *line = *p, *nl = strchr(line, '\n'), *rest;
        int used = 0;
        if (nl) {
            *nl = '\0';
            *p = nl + 1;
        } else {
            *p = line + strlen(line);
        }
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (sscanf(line, "%63s %63s %63s %n", c->name, c->rif, c->oct, &used) < 3)
            continue;
        rest = line + used;
        c->opts[0] = '\0';
        if (!strncmp(rest, "-v ", 3)) {    /* rad's option, not an assignment */
            int k = 3;
            while (rest[k] && rest[k] != ' ')
                k++;
            snprintf(c->opts, sizeof c->opts, "%.*s", k, rest);
            rest += k;
        }
        c->args = rest;
        return 1;
    }
    return 0;
}

static int expected_status(const char *status, const char *name)
{
    size_t n = strlen(name);
    for (const char *s = status; s && *s;) {
        if (!strncmp(s, name, n) && s[n] == ' ')
            return atoi(s + n + 1);
        s = strchr(s, '\n');
        s = s ? s + 1 : NULL;
    }
    return -1;
}

/* One copy of the data directory serves every case: raycost rif writes
** nothing, and a case's octree is copied in (last, so it is newer than
** the scene files) just before the run and removed after it. */
static int copy_data(Tst *t, const char *data, char *dir, size_t n)
{
    char cmd[16384];
    snprintf(dir, n, "%s/rif_cases", tst_tmpdir());
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s' && cd '%s' && tar cf - --exclude=./CASES --exclude=./expect"
             " --exclude=./oct . | (cd '%s' && tar xf -)", dir, data, dir);
    if (tst_run(cmd, NULL, NULL, NULL) != 0) {
        FAILF("cannot copy %s", data);
        return -1;
    }
    return 0;
}

/* The shell command of one case, run in dir: make its files (octrees
** from oct/, others empty, ~NAME dated 2001-01-01), run, remove them. */
static void case_command(char *cmd, size_t n, const char *data, const char *dir,
                         const RifCase *c)
{
    RcBuf b = { 0 }, rm = { 0 };
    char files[64], *f, *save = NULL;
    rc_buf_printf(&b, "cd '%s' || exit 99; ", dir);
    snprintf(files, sizeof files, "%s", c->oct);
    for (f = strtok_r(files, ",", &save); f; f = strtok_r(NULL, ",", &save)) {
        const char *name = f + (f[0] == '~');
        size_t len = strlen(name);
        if (!strcmp(f, "-"))
            continue;
        rc_buf_printf(&b, "mkdir -p \"$(dirname '%s')\" || exit 99; ", name);
        if (len > 4 && !strcmp(name + len - 4, ".oct")) {
            rc_buf_printf(&b, "cp '%s/oct/", data);
            for (const char *s = name; *s; s++)
                rc_buf_putc(&b, *s == '/' ? '_' : *s);
            rc_buf_printf(&b, "' '%s' || exit 99; ", name);
        } else {
            rc_buf_printf(&b, ": >'%s'; ", name);
        }
        if (f[0] == '~')
            rc_buf_printf(&b, "touch -d 2001-01-01 '%s'; ", name);
        rc_buf_printf(&rm, " '%s'", name);
    }
    rc_buf_printf(&b, "'%s' rif -e %s %s %s; rc=$?; rm -f%s; exit $rc", tst_raycost(), c->opts,
                  c->rif, c->args, rm.s ? rm.s : " ''");
    snprintf(cmd, n, "%s", b.s);
    rc_buf_free(&b);
    rc_buf_free(&rm);
}

static void first_difference(Tst *t, const char *name, const char *want, const char *got)
{
    int line = 1;
    const char *a = want, *b = got;
    while (*a && *a == *b) {
        line += *a == '\n';
        a++, b++;
    }
    while (a > want && a[-1] != '\n')
        a--, b--;
    FAILF("%s: output differs from rad's at line %d:\n  rad:  %.160s\n  ours: %.160s", name,
          line, a, b);
}

/* The folder of test/data/rif/CASES into data (n bytes); -1 with the test
** skipped when it is not there. */
static int rif_data_dir(Tst *t, char *data, size_t n)
{
    const char *cases_path = tst_fixture("rif/CASES");
    if (cases_path == NULL) {
        tst_skip(t, "test/data/rif missing");
        return -1;
    }
    snprintf(data, n, "%s", cases_path);
    *strrchr(data, '/') = '\0';
    return 0;
}

/* Into that folder, where the .rif files name their files; old receives
** where we were.  -1 when skipped or on failure (reported). */
static int enter_rif_data(Tst *t, char data[4096], char old[4096])
{
    if (rif_data_dir(t, data, 4096) < 0)
        return -1;
    if (getcwd(old, 4096) == NULL || chdir(data) != 0) {
        FAILF("cannot chdir to %s", data);
        return -1;
    }
    return 0;
}

/* Every case: same exit status class, and for rad's successes the same
** bytes on standard output. */
TEST(rif_rad_cases)
{
    const char *cases_path = tst_fixture("rif/CASES");
    char data[4096], dir[4096], status_path[4200], *text, *status, *p;
    int ncase = 0, nsame = 0, nfail = 0;
    RifCase c;
    if (cases_path == NULL) {
        tst_skip(t, "test/data/rif/CASES missing");
        return;
    }
    snprintf(data, sizeof data, "%s", cases_path);
    *strrchr(data, '/') = '\0';
    snprintf(status_path, sizeof status_path, "%s/expect/STATUS", data);
    if (copy_data(t, data, dir, sizeof dir) < 0)
        return;
    text = tst_slurp(cases_path, NULL);
    status = tst_slurp(status_path, NULL);
    if (text == NULL || status == NULL) {
        FAILF("cannot read %s or %s", cases_path, status_path);
        free(text);
        free(status);
        return;
    }
    for (p = text; next_case(&p, &c);) {
        char cmd[16384], want_path[4300], *out = NULL, *err = NULL, *want;
        int rc, erc = expected_status(status, c.name);
        ncase++;
        if (erc < 0) {
            FAILF("%s: not in expect/STATUS (run test/ref/rif.sh)", c.name);
            continue;
        }
        case_command(cmd, sizeof cmd, data, dir, &c);
        rc = tst_run(cmd, &out, NULL, &err);
        if (rc == 99) {
            FAILF("%s: cannot make the case's files (octrees: run test/ref/rif.sh)", c.name);
            rc = -1;
        }
        snprintf(want_path, sizeof want_path, "%s/expect/%s.out", data, c.name);
        want = tst_slurp(want_path, NULL);
        if (erc != 0) {
            nfail++;
            if (rc == 0)
                FAILF("%s: rad fails (status %d), raycost rif did not", c.name, erc);
            else if (err == NULL || strncmp(err, "raycost rif: ", 13) != 0 || strchr(err, '\n') != err + strlen(err) - 1)
                FAILF("%s: want one 'raycost rif: ...' line on stderr, got '%s'", c.name,
                      err ? err : "");
        } else if (rc != 0) {
            FAILF("%s: exit status %d: %s", c.name, rc, err ? err : "");
        } else if (want == NULL) {
            FAILF("%s: cannot read %s", c.name, want_path);
        } else if (strcmp(want, out ? out : "") != 0) {
            first_difference(t, c.name, want, out ? out : "");
        } else {
            nsame++;
        }
        free(out);
        free(err);
        free(want);
    }
    tst_note(t, "%d cases: %d outputs identical to rad -n -e, %d failures as rad's", ncase, nsame,
             nfail);
    CHECK(ncase >= 90);
    free(text);
    free(status);
}

/* Broken files name the file and the line at fault (the lines are those
** of the files in test/data/rif). */
TEST(rif_errors_file_line)
{
    static const struct { const char *rif, *where, *what; } bad[] = {
        { "bad_unknown.rif", "bad_unknown.rif:3:", "COLOUR" },
        { "bad_missing.rif", "bad_missing.rif:2:", "nosuch.rad" },
        { "bad_mat.rif", "bad_mat.rif:2:", "nosuch_mat.rad" },
        { "bad_qual.rif", "bad_qual.rif:2:", "QUALITY" },
        { "bad_bool.rif", "bad_bool.rif:2:", "PENUMBRAS" },
        { "bad_int.rif", "bad_int.rif:2:", "INDIRECT" },
        { "bad_flt.rif", "bad_flt.rif:2:", "EXPOSURE" },
        { "bad_zone.rif", "bad_zone.rif:2:", "ZONE" },
        { "bad_flat.rif", "bad_flat.rif:2:", "ZONE" },
        { "bad_res.rif", "bad_res.rif:2:", "RESOLUTION" },
        { "bad_up.rif", "bad_up.rif:2:", "UP" },
        { "bad_report.rif", "bad_report.rif:2:", "REPORT" },
        { "bad_octcmd.rif", "bad_octcmd.rif:2:", "OCTREE" },
        { "bad_noscene.rif", "bad_noscene.rif: ", "scene" },
        { "bad_viewname.rif", "bad_viewname.rif:4:", "longer than 63" },
    };
    char data[4096];
    if (rif_data_dir(t, data, sizeof data) < 0)
        return;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char cmd[16384], *err = NULL;
        int rc;
        snprintf(cmd, sizeof cmd, "cd '%s' && '%s' rif %s", data, tst_raycost(), bad[i].rif);
        rc = tst_run(cmd, NULL, NULL, &err);
        if (rc != 1)
            FAILF("%s: exit status %d, want 1", bad[i].rif, rc);
        if (err == NULL || strstr(err, bad[i].where) == NULL || strstr(err, bad[i].what) == NULL)
            FAILF("%s: want '%s ... %s' on stderr, got '%s'", bad[i].rif, bad[i].where,
                  bad[i].what, err ? err : "");
        free(err);
    }
}

/* What rad would cut into two lines is refused, with its line number;
** a backslash continuation counts the lines it spans. */
TEST(rif_long_line_and_continuation)
{
    char dir[4096], path[4200], text[8192];
    EstRif r;
    RcErr err;
    snprintf(dir, sizeof dir, "%s/rif_lines", tst_tmpdir());
    snprintf(path, sizeof path, "mkdir -p '%s'", dir);
    CHECK(tst_run(path, NULL, NULL, NULL) == 0);
    snprintf(path, sizeof path, "%s/long.rif", dir);
    memset(text, 0, sizeof text);
    strcpy(text, "# a\nscene= \\\n x.rad\nrender= ");
    memset(text + strlen(text), 'a', 600);
    strcat(text, "\n");
    CHECK(tst_write_file(path, text) == 0);
    if (est_rif_read(path, NULL, &r, &err) == 0) {
        FAILF("a 600-character line was accepted");
        est_rif_free(&r);
    } else {
        CHECK_EQ_INT(err.line, 4);
        CHECK(strstr(err.msg, "longer than") != NULL);
    }
    /* the scene file is missing: the error is at the continued line's start */
    snprintf(text, sizeof text, "# a\nscene= %s \\\n x.rad\n", path);
    CHECK(tst_write_file(path, text) == 0);
    if (est_rif_read(path, NULL, &r, &err) == 0) {
        FAILF("a missing scene file was accepted");
        est_rif_free(&r);
    } else {
        CHECK_EQ_INT(err.line, 2);
        CHECK(strstr(err.msg, "x.rad") != NULL);
    }
    /* a continuation right after '=' leaves rad's escape mark in the value */
    strcpy(text, "# a\nscene= \\\n x.rad\n");
    CHECK(tst_write_file(path, text) == 0);
    if (est_rif_read(path, NULL, &r, &err) == 0) {
        FAILF("an escape mark as a file name was accepted");
        est_rif_free(&r);
    } else {
        CHECK_EQ_INT(err.line, 2);
        CHECK(strstr(err.msg, "backslash") != NULL);
    }
}

/* Runs against the commands: each rpict step is the program, the run's
** words, the octree and a redirection; the overture comes first, is
** named so, and ends with rad's -x 64 -y 64 -ps 1. */
static void check_runs(Tst *t, const char *name, const EstRif *r, int want_overture)
{
    int nover = 0, nrun = 0;
    for (int i = 0; i < r->nstep; i++) {
        const EstRifStep *s = &r->step[i];
        RcBuf b = { 0 };
        const EstRifRun *u;
        if (s->kind != EST_RIF_RPICT) {
            if (s->run != -1)
                FAILF("%s: step %d is not rpict but names run %d", name, i, s->run);
            continue;
        }
        if (s->run < 0 || s->run >= r->nrun) {
            FAILF("%s: rpict step %d has no run", name, i);
            continue;
        }
        u = &r->run[s->run];
        nrun++;
        rc_buf_puts(&b, r->rpict);
        for (int k = 0; k < u->argc; k++) {
            rc_buf_putc(&b, ' ');
            rc_buf_puts(&b, u->argv[k]);
        }
        rc_buf_printf(&b, " %s > ", r->octree);
        if (strncmp(s->command, b.s, b.len) != 0)
            FAILF("%s: run %d words '%s' do not make the command '%s'", name, s->run, b.s,
                  s->command);
        if (u->overture) {
            nover++;
            CHECK(!strcmp(u->name, "overture"));
            CHECK(u->argc >= 5 && !strcmp(u->argv[u->argc - 1], "1")
                  && !strcmp(u->argv[u->argc - 2], "-ps") && !strcmp(u->argv[u->argc - 3], "64"));
            CHECK(strstr(s->command, "> /dev/null") != NULL);
            /* the render of the same view follows it */
            CHECK(s->run + 1 < r->nrun && !r->run[s->run + 1].overture
                  && !strcmp(r->run[s->run + 1].view, u->view));
        } else {
            CHECK(strcmp(u->name, u->view) == 0);
        }
        rc_buf_free(&b);
    }
    CHECK_EQ_INT(nrun, r->nrun);
    if (want_overture >= 0)
        CHECK_EQ_INT(nover, want_overture);
}

TEST(rif_runs_api)
{
    static const struct { const char *rif; int nrun, nover; const char *view0; } want[] = {
        { "room.rif", 2, 1, "in" },           /* M, INDIRECT 1, AMBFILE: overture */
        { "full.rif", 4, 0, "X" },            /* Low quality never runs one */
        { "views.rif", 18, 0, "X" },
        { "p.rif", 1, 0, "X" },               /* the default view */
    };
    char data[4096], old[4096];
    if (enter_rif_data(t, data, old) < 0)
        return;
    rc_set_warnings(0);
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        EstRif r;
        RcErr err;
        char msg[1600];
        if (est_rif_read(want[i].rif, NULL, &r, &err) < 0) {
            FAILF("%s: %s", want[i].rif, rc_err_text(&err, msg, sizeof msg));
            continue;
        }
        CHECK_EQ_INT(r.nrun, want[i].nrun);
        if (r.nrun > 0)
            CHECK(!strcmp(r.run[0].view, want[i].view0));
        check_runs(t, want[i].rif, &r, want[i].nover);
        CHECK(r.cube_from == EST_RIF_CUBE_SCENE || r.cube_from == EST_RIF_CUBE_NONE);
        est_rif_free(&r);
    }
    rc_set_warnings(1);
    if (chdir(old) != 0)
        FAILF("cannot chdir back");
}

/* Out of memory at every point of reading full.rif: a clean error. */
TEST(rif_out_of_memory)
{
    char data[4096], old[4096];
    size_t saved = rc_mem_limit();
    int nfail = 0, ok = 0;
    if (enter_rif_data(t, data, old) < 0)
        return;
    rc_set_warnings(0);
    for (size_t extra = 256; extra < (64u << 20) && !ok; extra += extra / 4) {
        EstRif r;
        RcErr err;
        rc_set_mem_limit(rc_mem_used() + extra);
        if (est_rif_read("full.rif", NULL, &r, &err) == 0) {
            ok = 1;
            est_rif_free(&r);
        } else {
            nfail++;
        }
        rc_set_mem_limit(saved);
    }
    rc_set_warnings(1);
    if (chdir(old) != 0)
        FAILF("cannot chdir back");
    CHECK(ok);
    CHECK(nfail > 3);
}

/* --json: the runs as argument lists, the overture named, the steps
** that are not priced listed by kind; -h prints the usage and exits 0. */
TEST(rif_cli_json_and_help)
{
    char data[4096], cmd[16384], *out = NULL;
    int rc;
    if (rif_data_dir(t, data, sizeof data) < 0)
        return;
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' rif --json room.rif", data, tst_raycost());
    rc = tst_run(cmd, &out, NULL, NULL);
    CHECK_EQ_INT(rc, 0);
    if (out) {
        CHECK(strstr(out, "\"name\": \"overture\", \"view\": \"in\", \"overture\": true") != NULL);
        CHECK(strstr(out, "\"rpict_options\": [\"-t\", \"150\", \"-e\", \"room.err\", \"-vp\"")
              != NULL);
        CHECK(strstr(out, "{\"kind\": \"oconv\", \"command\": \"oconv -f -n 8 mats.rad room.rad"
                          " > room.oct\"}") != NULL);
        CHECK(strstr(out, "{\"kind\": \"pfilt\"") != NULL);
        CHECK(strstr(out, "\"cube\": {\"from\": \"scene\"") != NULL);
    }
    free(out);
    out = NULL;
    snprintf(cmd, sizeof cmd, "'%s' rif -h", tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, &out, NULL, NULL), 0);
    CHECK(out && strstr(out, "usage: raycost rif") != NULL);
    free(out);
    snprintf(cmd, sizeof cmd, "'%s' rif", tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, NULL, NULL, NULL), 2);
}

/* POSIX cksum: CRC-32 (0x04C11DB7, most significant bit first) of the
** bytes and then of the length, least significant byte first. */
static uint32_t crc_byte(uint32_t crc, unsigned c)
{
    crc ^= (uint32_t)c << 24;
    for (int k = 0; k < 8; k++)
        crc = crc & 0x80000000u ? (crc << 1) ^ 0x04C11DB7u : crc << 1;
    return crc;
}

static uint32_t posix_cksum(const char *p, size_t n)
{
    uint32_t crc = 0;
    for (size_t i = 0; i < n; i++)
        crc = crc_byte(crc, (unsigned char)p[i]);
    for (size_t len = n; len; len >>= 8)
        crc = crc_byte(crc, (unsigned)(len & 0xff));
    return ~crc;
}

/* One GRID code (see test/ref/rif_grid.sh) as rad's command-line settings. */
static int grid_settings(const char *code, char buf[8][64], char **set)
{
    static const char *const zone[2] = { "ZONE=I -5 5 -5 5 0 3", "ZONE=E -6 6 -6 6 -2 5" };
    static const char *const res[3] = { "RESOLUTION=256", "RESOLUTION=300 200",
                                        "RESOLUTION=640 480 1.2" };
    int n = 0;
    snprintf(buf[n++], 64, "QUALITY=%c", code[0]);
    snprintf(buf[n++], 64, "DETAIL=%c", code[1]);
    snprintf(buf[n++], 64, "VARIABILITY=%c", code[2]);
    snprintf(buf[n++], 64, "PENUMBRAS=%c", code[3]);
    snprintf(buf[n++], 64, "INDIRECT=%c", code[5]);
    snprintf(buf[n++], 64, "%s", res[code[6] - '0']);
    if (code[4] != '-')
        snprintf(buf[n++], 64, "%s", zone[code[4] == 'E']);
    if (code[6] != '0')
        snprintf(buf[n++], 64, "AMBFILE=g.amb");
    for (int i = 0; i < n; i++)
        set[i] = buf[i];
    return n;
}

/* Every cell of rad's table with every zone kind, INDIRECT 0..2 and three
** ambient/resolution settings: our rad -n -e output has the checksum of
** rad's (GRID, made by test/ref/rif_grid.sh). */
TEST(rif_rad_grid)
{
    const char *grid_path = tst_fixture("rif/GRID");
    char data[4096], old[4096], *text, *line, *next;
    int ncase = 0, nsame = 0;
    if (grid_path == NULL) {
        tst_skip(t, "test/data/rif/GRID missing");
        return;
    }
    CHECK(posix_cksum("123456789", 9) == 930766865u);
    CHECK(posix_cksum("", 0) == 4294967295u);
    snprintf(data, sizeof data, "%s", grid_path);
    *strrchr(data, '/') = '\0';
    if ((text = tst_slurp(grid_path, NULL)) == NULL || getcwd(old, sizeof old) == NULL
        || chdir(data) != 0) {
        FAILF("cannot read %s or chdir there", grid_path);
        free(text);
        return;
    }
    rc_set_warnings(0);
    for (line = text; line && *line; line = next) {
        char code[16], buf[8][64], *set[8];
        unsigned long crc, bytes;
        EstRifOptions o;
        EstRif r;
        RcErr err;
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        if (line[0] == '#' || sscanf(line, "%15s %lu %lu", code, &crc, &bytes) != 3)
            continue;
        if (strlen(code) != 7) {
            FAILF("GRID: bad code '%s'", code);
            continue;
        }
        ncase++;
        memset(&o, 0, sizeof o);
        o.nset = grid_settings(code, buf, set);
        o.set = set;
        if (est_rif_read("p.rif", &o, &r, &err) < 0) {
            FAILF("%s: %s", code, err.msg);
            continue;
        } else {
            RcBuf b = { 0 };
            est_rif_print(&r, 1, &b);
            if (b.len != bytes || posix_cksum(b.s, b.len) != crc)
                FAILF("%s: output (%zu bytes) is not rad's (%lu bytes):\n%s", code, b.len, bytes,
                      b.s ? b.s : "");
            else
                nsame++;
            rc_buf_free(&b);
            est_rif_free(&r);
        }
    }
    rc_set_warnings(1);
    if (chdir(old) != 0)
        FAILF("cannot chdir back");
    tst_note(t, "%d combinations, %d identical to rad -n -e", ncase, nsame);
    CHECK(ncase >= 1000);
    free(text);
}

/* The view limit: 1000 views plan (quickly), 1001 are refused at the
** line of the one too many. */
TEST(rif_view_limit)
{
    const char *scene = tst_fixture("rif/prims.rad");
    char path[4200];
    RcBuf b = { 0 };
    EstRif r;
    RcErr err;
    FILE *fp;
    if (scene == NULL) {
        tst_skip(t, "test/data/rif/prims.rad missing");
        return;
    }
    snprintf(path, sizeof path, "%s/rif_views.rif", tst_tmpdir());
    rc_buf_printf(&b, "scene= %s\nZONE= I 0 1 0 1 0 1\n", scene);
    for (int i = 0; i < 1000; i++)
        rc_buf_printf(&b, "view= v%d -vp %d 0 0\n", i, i);
    for (int pass = 0; pass < 2; pass++) {
        if ((fp = fopen(path, "w")) == NULL) {
            FAILF("cannot write %s", path);
            break;
        }
        fputs(b.s, fp);
        fclose(fp);
        if (pass == 0) {
            if (est_rif_read(path, NULL, &r, &err) < 0) {
                FAILF("1000 views: %s", err.msg);
            } else {
                CHECK_EQ_INT(r.nrun, 1000);
                CHECK(!strcmp(r.run[999].name, "v999"));
                est_rif_free(&r);
            }
            rc_buf_puts(&b, "view= one_too_many -vp 0 0 0\n");
        } else if (est_rif_read(path, NULL, &r, &err) == 0) {
            FAILF("1001 views were accepted");
            est_rif_free(&r);
        } else {
            CHECK_EQ_INT(err.line, 1003);
            CHECK(strstr(err.msg, "views") != NULL);
        }
    }
    rc_buf_free(&b);
}
