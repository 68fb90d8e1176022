/* fz_rif.c — libFuzzer target: rad's control files.  The input is a .rif
** (lines starting with '+' are given as command-line VAR=value settings
** instead, one starting with '=' as rad's -v view), read in a scratch directory that holds a small scene (s.rad),
** its materials (m.rad) and an octree of them (s.oct), so that file
** dates, both cube sources and the views are reached.  Inputs naming
** paths with '/' are skipped: they could name devices (/dev/zero as a
** scene never ends).  Every plan that is made is printed both ways and
** its runs checked against its steps. */
#include <string.h>
#include <sys/stat.h>
#include "estimate/estimate.h"
#include "test/fuzz/fzutil.h"

#define MAXSET 64

static const char mats[] = "void plastic red\n0\n0\n5 .5 .1 .1 0 0\n";
static const char scene[] =
    "red sphere ball\n0\n0\n4 0 0 1 1\n"
    "red polygon floor\n0\n0\n12 -3 -3 0 3 -3 0 3 3 0 -3 3 0\n";

static int put(const char *path, const char *text, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (fp == NULL)
        return -1;
    if (n && fwrite(text, 1, n, fp) != n) {
        fclose(fp);
        return -1;
    }
    return fclose(fp);
}

static char dir[256];

static void cleanup(void)
{
    static const char *const names[] = { "in.rif", "m.rad", "s.rad", "s.oct" };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        unlink(names[i]);
    if (chdir("..") == 0)
        rmdir(dir);
}

/* The scratch directory, made once; the process works in it. */
static int setup(void)
{
    static int done;
    RadScene *sc;
    OctTree *t = NULL;
    OctParams p;
    RcErr err;
    FILE *fp;
    if (done)
        return done > 0 ? 0 : -1;
    done = -1;
    snprintf(dir, sizeof dir, "%s/fz_rif.%d", fz_dir(), (int)getpid());
    if ((mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) || chdir(dir) != 0)
        return -1;
    atexit(cleanup);
    if (put("m.rad", mats, strlen(mats)) < 0 || put("s.rad", scene, strlen(scene)) < 0 || (sc = rad_scene_new(NULL)) == NULL)
        return -1;
    if (rad_read_input(sc, "m.rad", &err) < 0 || rad_read_input(sc, "s.rad", &err) < 0) {
        rad_scene_free(sc);
        return -1;
    }
    oct_params_default(&p);
    if (oct_build(&t, sc, &p, &err) < 0 || (fp = fopen("s.oct", "wb")) == NULL) {
        oct_free(t);
        return -1;
    }
    oct_write(t, fp, "oconv m.rad s.rad", &err);
    fclose(fp);
    oct_free(t);
    done = 1;
    return 0;
}

static void check_plan(const EstRif *r)
{
    RcBuf b = { 0 };
    int nrun = 0;
    for (int i = 0; i < r->nstep; i++) {
        const EstRifStep *s = &r->step[i];
        if ((s->kind == EST_RIF_RPICT) != (s->run >= 0) || s->run >= r->nrun || !s->command)
            abort();
        nrun += s->kind == EST_RIF_RPICT;
    }
    if (nrun != r->nrun || r->nstep_early > r->nstep)
        abort();
    for (int i = 0; i < r->nrun; i++)
        for (int k = 0; k < r->run[i].argc; k++)
            if (r->run[i].argv[k] == NULL)
                abort();
    est_rif_print(r, 1, &b);
    rc_buf_free(&b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text, *set[MAXSET], *line, *next;
    RcBuf file = { 0 };
    EstRifOptions o;
    EstRif r;
    RcErr err;
    if (memchr(data, '/', size) || setup() < 0 || (text = malloc(size + 1)) == NULL)
        return 0;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    memcpy(text, data, size);
    text[size] = '\0';
    memset(&o, 0, sizeof o);
    o.ro.max_depth = 8;
    o.ro.max_objects = 20000;
    for (line = text; line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        if (line[0] == '+' && o.nset < MAXSET) {
            set[o.nset++] = line + 1;
        } else if (line[0] == '=') {
            o.view = line + 1;      /* rad -v */
        } else {
            rc_buf_puts(&file, line);
            rc_buf_putc(&file, '\n');
        }
    }
    o.set = set;
    if (!file.oom && put("in.rif", file.s ? file.s : "", file.len) == 0
        && est_rif_read("in.rif", &o, &r, &err) == 0) {
        check_plan(&r);
        est_rif_free(&r);
    }
    rc_buf_free(&file);
    free(text);
    return 0;
}
