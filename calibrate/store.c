/*
** store.c — the per-machine calibration file and the runs.csv reader.
**
** The file is one flat JSON object of numbers and strings; we write it
** ourselves and read back only the keys we know, so a hand-edited file
** with extra keys still loads.
*/
#include "calibrate/calibrate.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <math.h>
#include <unistd.h>

const char *cal_default_path(char *buf, size_t n)
{
    est_calibration_path(buf, n);       /* one place decides, estimate/machine.c */
    return buf;
}

/* mkdir -p of the directory part of path. */
static void make_parent_dirs(const char *path)
{
    char d[1024];
    size_t i;
    snprintf(d, sizeof d, "%s", path);
    for (i = 1; d[i]; i++)
        if (d[i] == '/') {
            d[i] = '\0';
            mkdir(d, 0755);
            d[i] = '/';
        }
}

int cal_save(const char *path, const CalFit *f, const char *machine, RcErr *err)
{
    FILE *fp;
    char host[256] = "unknown";
    RcBuf rpict = { 0 };                /* the rpict calibration stays */
    make_parent_dirs(path);
    cal_keep_keys(path, 1, &rpict);
    fp = fopen(path, "w");
    if (fp == NULL)
        return rc_fail(err, path, 0, "cannot write calibration: %s", strerror(errno));
    if (machine == NULL) {
        gethostname(host, sizeof host - 1);
        machine = host;
    }
    fputs("{\n", fp);
    if (rpict.len)
        fwrite(rpict.s, 1, rpict.len, fp);
    rc_buf_free(&rpict);
    fputs("  \"machine\": ", fp);
    rc_json_fquote(fp, machine);
    fprintf(fp, ",\n  \"created\": %ld,\n", (long)time(NULL));
    fprintf(fp, "  \"alpha\": %.9g,\n  \"beta\": %.9g,\n  \"r2\": %.6f,\n",
            f->alpha, f->beta, f->r2);
    fprintf(fp, "  \"loo_mape\": %.4f,\n  \"a_cells\": %.9g,\n  \"b_tests\": %.9g,\n",
            isnan(f->loo_mape) ? -1.0 : f->loo_mape, f->a_cells, f->b_tests);
    fprintf(fp, "  \"c_ray\": %.9g,\n  \"loo_mape_counts\": %.4f,\n", f->c_ray,
            isnan(f->loo_mape_counts) ? -1.0 : f->loo_mape_counts);
    fprintf(fp, "  \"r2_counts\": %.6f,\n  \"runs\": %d\n}\n", f->r2_counts, f->nruns);
    if (fclose(fp) != 0)
        return rc_fail(err, path, 0, "cannot write calibration: %s", strerror(errno));
    return 0;
}


int cal_load(const char *path, CalFit *f, RcErr *err)
{
    RcBuf b = { 0 };
    RcErr e2;
    double v;
    int ok;
    memset(f, 0, sizeof *f);
    if (access(path, F_OK) != 0)
        return 0;
    if (rc_buf_read_file(&b, path, &e2) < 0) {
        *err = e2;
        return -1;
    }
    ok = rc_json_number(b.s, "alpha", &f->alpha) && rc_json_number(b.s, "beta", &f->beta);
    if (rc_json_number(b.s, "r2", &v)) f->r2 = v;
    if (rc_json_number(b.s, "loo_mape", &v)) f->loo_mape = v;
    if (rc_json_number(b.s, "a_cells", &v)) f->a_cells = v;
    if (rc_json_number(b.s, "b_tests", &v)) f->b_tests = v;
    if (rc_json_number(b.s, "runs", &v)) f->nruns = (int)v;
    if (rc_json_number(b.s, "c_ray", &v)) f->c_ray = v;
    if (rc_json_number(b.s, "loo_mape_counts", &v)) f->loo_mape_counts = v;
    rc_buf_free(&b);
    if (!ok || !(f->alpha >= 0) || !(f->beta >= 0))
        return rc_fail(err, path, 0, "damaged calibration file (needs numbers alpha, beta >= 0)");
    return 1;
}

/* ---- runs.csv ---------------------------------------------------------- */

/* Split a line on commas or white space into at most max fields. */
static int split_fields(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    while (*p && n < max) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (!*p || *p == '\n' || *p == '\r')
            break;
        f[n++] = p;
        while (*p && *p != ',' && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r')
            p++;
        if (*p)
            *p++ = '\0';
    }
    return n;
}

static int column(char **hdr, int nh, const char *name)
{
    int i;
    for (i = 0; i < nh; i++)
        if (strcmp(hdr[i], name) == 0)
            return i;
    return -1;
}

static int parse_num(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && *v >= 0 && *v < 1e300;
}

/* Columns by header name: octree (required), seconds (required), rays
** (required: traced rays), ab, n, cells_per_ray, tests_per_ray.  The
** fixtures' render-counts.txt (space separated) is such a file. */
int cal_read_runs_csv(const char *path, CalRun **out, int *nout, RcErr *err)
{
    RcBuf b = { 0 };
    char *line, *save = NULL, *hdr[32], *f[32], hbuf[1024];
    int nh = 0, lineno = 0, n = 0, cap = 0;
    int c_oct = -1, c_sec = -1, c_rays = -1, c_ab = -1, c_n = -1, c_cells = -1, c_tests = -1;
    CalRun *runs = NULL;
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    for (line = strtok_r(b.s, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        lineno++;
        if (line[0] == '#' || line[strspn(line, " \t\r,")] == '\0')
            continue;
        if (nh == 0) {
            snprintf(hbuf, sizeof hbuf, "%s", line);
            nh = split_fields(hbuf, hdr, 32);
            c_oct = column(hdr, nh, "octree");
            c_sec = column(hdr, nh, "seconds");
            c_rays = column(hdr, nh, "rays");
            c_ab = column(hdr, nh, "ab");
            c_n = column(hdr, nh, "n");
            c_cells = column(hdr, nh, "cells_per_ray");
            c_tests = column(hdr, nh, "tests_per_ray");
            if (c_oct < 0 || c_sec < 0 || c_rays < 0) {
                rc_buf_free(&b);
                return rc_fail(err, path, lineno,
                               "header must name the columns octree, seconds and rays");
            }
            continue;
        }
        {
            int nf = split_fields(line, f, 32);
            CalRun r;
            double v;
            const char *slash;
            memset(&r, 0, sizeof r);
            if (nf != nh) {
                rc_free(runs);
                rc_buf_free(&b);
                return rc_fail(err, path, lineno, "%d fields, the header has %d", nf, nh);
            }
            snprintf(r.path, sizeof r.path, "%s", f[c_oct]);
            slash = strrchr(f[c_oct], '/');
            snprintf(r.model, sizeof r.model, "%.*s", (int)strcspn(slash ? slash + 1 : f[c_oct], "."),
                     slash ? slash + 1 : f[c_oct]);
            if (!parse_num(f[c_sec], &r.seconds) || !parse_num(f[c_rays], &r.rays)
                || (c_ab >= 0 && !parse_num(f[c_ab], &v))) {
                rc_free(runs);
                rc_buf_free(&b);
                return rc_fail(err, path, lineno, "not a non-negative number");
            }
            if (c_ab >= 0)
                r.ab = (int)v;
            if (c_n >= 0 && parse_num(f[c_n], &v))
                r.n = (int)v;
            else {              /* NAME.nK.oct is oconv -n K; NAME.oct the default 6 */
                const char *dn = strstr(r.path, ".n");
                r.n = dn && isdigit((unsigned char)dn[2]) ? atoi(dn + 2) : 6;
            }
            if (c_cells >= 0)
                parse_num(f[c_cells], &r.cells);
            if (c_tests >= 0)
                parse_num(f[c_tests], &r.tests);
            if (n >= 4096) {
                rc_free(runs);
                rc_buf_free(&b);
                return rc_fail(err, path, lineno, "too many runs (limit is 4096)");
            }
            if (n == cap) {
                size_t c = (size_t)cap;
                if (rc_grow((void **)&runs, &c, (size_t)n + 1, sizeof *runs) < 0) {
                    rc_free(runs);
                    rc_buf_free(&b);
                    return rc_fail(err, path, lineno, "memory limit reached");
                }
                cap = (int)c;
            }
            runs[n++] = r;
        }
    }
    rc_buf_free(&b);
    if (nh == 0)
        return rc_fail(err, path, 0, "no header line");
    *out = runs;
    *nout = n;
    return 0;
}
