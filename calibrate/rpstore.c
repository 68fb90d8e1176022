/*
** rpstore.c — the rpict (and rtrace) calibration inside the calibration
** file: keys prefixed "rpict_" beside the mini tracer's, so that either
** can be refitted without losing the other.  The file stays one flat JSON
** object with one key a line.
*/
#include "calibrate/calibrate.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* The string value of "key" in text (no escapes beyond \" and \\). */
static int json_string(const char *text, const char *key, char *out, size_t n)
{
    char pat[128];
    const char *p;
    size_t k = 0;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    if (!(p = strstr(text, pat)))
        return 0;
    p += strlen(pat);
    while (*p == ' ')
        p++;
    if (*p++ != '"')
        return 0;
    while (*p && *p != '"' && k + 1 < n) {
        if (*p == '\\' && p[1])
            p++;
        out[k++] = *p++;
    }
    out[k] = '\0';
    return 1;
}

const char *const cal_rpict_kind[4] = { "primary", "shadow", "diffuse", "other" };

void cal_rpict_kind_rays(const CalRpictPred *p, double rays[4])
{
    rays[0] = p->rays[TRC_K_PRIMARY];
    rays[1] = p->rays[TRC_K_SHADOW];
    rays[2] = p->rays[TRC_K_DIFFUSE];
    rays[3] = p->rays[TRC_K_SPECULAR] + p->rays[TRC_K_TRANSMITTED];
}

int cal_rpict_load(const char *path, CalRpictFit *f, RcErr *err)
{
    RcBuf b = { 0 };
    double v;
    memset(f, 0, sizeof *f);
    if (access(path, F_OK) != 0)
        return 0;
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    if (!rc_json_number(b.s, "rpict_c0", &f->c0)) {
        rc_buf_free(&b);
        return 0;                           /* a file without rpict's keys */
    }
    int ok = 1;
    for (int k = 0; k < 4; k++) {
        char key[32];
        snprintf(key, sizeof key, "rpict_c_%s", cal_rpict_kind[k]);
        ok &= rc_json_number(b.s, key, &f->c_kind[k]) && f->c_kind[k] >= 0;
    }
    ok = ok &&
             rc_json_number(b.s, "rpict_c_cell", &f->c_cell) &&
             rc_json_number(b.s, "rpict_c_test", &f->c_test) &&
             rc_json_number(b.s, "rpict_c_record", &f->c_record);
    if (rc_json_number(b.s, "rpict_loo_mape", &v)) f->loo_mape = v;
    if (rc_json_number(b.s, "rpict_runs", &v)) f->nruns = (int)v;
    json_string(b.s, "rpict_renderer", f->renderer, sizeof f->renderer);
    json_string(b.s, "rpict_machine", f->machine, sizeof f->machine);
    rc_buf_free(&b);
    if (!ok || f->c0 < 0 || f->c_cell < 0 || f->c_test < 0 || f->c_record < 0)
        return rc_fail(err, path, 0, "damaged calibration file (rpict_c0, rpict_c_primary, "
                       "_shadow, _diffuse, _other, rpict_c_cell, rpict_c_test, rpict_c_record: "
                       "numbers >= 0)");
    f->ok = 1;
    return 1;
}

/* The key lines of the existing file that are rpict's (rpict != 0) or
** the others, each ending in ",\n". */
void cal_keep_keys(const char *path, int rpict, RcBuf *keep)
{
    RcBuf b = { 0 };
    RcErr e;
    char *save = NULL, *line;
    if (access(path, F_OK) != 0 || rc_buf_read_file(&b, path, &e) < 0)
        return;
    for (line = strtok_r(b.s, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        const char *p = line;
        size_t n;
        while (*p == ' ')
            p++;
        if (*p != '"' || !strncmp(p, "\"rpict_", 7) != !!rpict)
            continue;
        rc_buf_puts(keep, "  ");
        n = strlen(p);
        rc_buf_add(keep, p, n && p[n - 1] == ',' ? n - 1 : n);
        rc_buf_puts(keep, ",\n");
    }
    rc_buf_free(&b);
}

int cal_rpict_save(const char *path, const CalRpictFit *f, RcErr *err)
{
    RcBuf out = { 0 };
    FILE *fp;
    rc_buf_puts(&out, "{\n");
    cal_keep_keys(path, 0, &out);
    rc_buf_puts(&out, "  \"rpict_renderer\": ");
    rc_json_quote(&out, f->renderer);
    rc_buf_puts(&out, ",\n  \"rpict_machine\": ");
    rc_json_quote(&out, f->machine);
    rc_buf_printf(&out, ",\n  \"rpict_c0\": %.9g,\n", f->c0);
    for (int k = 0; k < 4; k++)
        rc_buf_printf(&out, "  \"rpict_c_%s\": %.9g,\n", cal_rpict_kind[k], f->c_kind[k]);
    rc_buf_printf(&out, "  \"rpict_c_cell\": %.9g,\n  \"rpict_c_test\": %.9g,\n"
                  "  \"rpict_c_record\": %.9g,\n  \"rpict_loo_mape\": %.4f,\n"
                  "  \"rpict_runs\": %d\n}\n", f->c_cell, f->c_test, f->c_record,
                  f->loo_mape, f->nruns);
    if (out.oom) {
        rc_buf_free(&out);
        return rc_fail(err, path, 0, "memory limit reached");
    }
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (!(fp = fopen(tmp, "w")) || fwrite(out.s, 1, out.len, fp) != out.len || fclose(fp) != 0 ||
        rename(tmp, path) != 0) {
        rc_buf_free(&out);
        return rc_fail(err, path, 0, "cannot write calibration: %s", strerror(errno));
    }
    rc_buf_free(&out);
    return 0;
}

void cal_rpict_seconds(const CalRpictFit *f, const CalRpictPred *p, double *cpu, double range[2])
{
    double e = f->loo_mape > 0.05 ? f->loo_mape : 0.05;
    double rays[4];
    cal_rpict_kind_rays(p, rays);
    *cpu = f->c0 + f->c_cell * p->cells + f->c_test * p->tests + f->c_record * p->records;
    for (int k = 0; k < 4; k++)
        *cpu += f->c_kind[k] * rays[k];
    range[0] = *cpu * (1 - e);
    range[1] = *cpu * (1 + e);
}
