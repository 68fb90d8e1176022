/*
** rpstore.c — the rpict and rtrace calibrations inside the calibration
** file: keys prefixed "rpict_" and "rtrace_" beside the mini tracer's, so
** that any of the three can be refitted without losing the others.  The
** file stays one flat JSON object with one key a line.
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

void cal_pred_add(CalRpictPred *p, const TrcCounts *c, double f)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        p->rays[k] += f * (double)c->k[k].rays;
        p->cells += f * (double)c->k[k].cells;
        p->tests += f * (double)c->k[k].tests;
        for (int o = 0; o < TRC_NOTESTS; o++)
            p->otests[o] += f * (double)c->k[k].otests[o];
    }
}

void cal_pred_finish(CalRpictPred *p, const TrcScene *ts, const TrcRPResult *r, double t0)
{
    p->total = p->startup = 0;
    for (int k = 0; k < TRC_NKINDS; k++) {
        p->total += p->rays[k];
        p->startup += (double)r->startup.k[k].rays;
    }
    p->nsources = r->nsources;
    p->scene_words = cal_scene_words(trc_oct_scene(trc_scene_root(ts)));
    p->estimate_seconds = rc_now() - t0;
}

int cal_renderer_load(const char *path, const char *name, CalRpictFit *f, RcErr *err)
{
    RcBuf b = { 0 };
    double v;
    char key[64];
    memset(f, 0, sizeof *f);
    if (access(path, F_OK) != 0)
        return 0;
    if (rc_buf_read_file(&b, path, err) < 0)
        return -1;
    snprintf(key, sizeof key, "%s_c0", name);
    if (!rc_json_number(b.s, key, &f->c0)) {
        rc_buf_free(&b);
        return 0;                           /* a file without this renderer's keys */
    }
    int ok = 1;
    for (int k = 0; k < 4; k++) {
        snprintf(key, sizeof key, "%s_c_%s", name, cal_rpict_kind[k]);
        ok &= rc_json_number(b.s, key, &f->c_kind[k]) && f->c_kind[k] >= 0;
    }
    static const char *const term[3] = { "cell", "test", "record" };
    double *val[3] = { &f->c_cell, &f->c_test, &f->c_record };
    for (int k = 0; k < 3; k++) {
        snprintf(key, sizeof key, "%s_c_%s", name, term[k]);
        ok = ok && rc_json_number(b.s, key, val[k]);
    }
    snprintf(key, sizeof key, "%s_c_potential", name);
    if (rc_json_number(b.s, key, &v) && v >= 0) f->c_potential = v;
    snprintf(key, sizeof key, "%s_c_word", name);
    if (rc_json_number(b.s, key, &v) && v >= 0) f->c_word = v;
    snprintf(key, sizeof key, "%s_c_input", name);
    if (rc_json_number(b.s, key, &v) && v >= 0) f->c_input = v;
    snprintf(key, sizeof key, "%s_c_lookup", name);
    if (rc_json_number(b.s, key, &v) && v >= 0) f->c_lookup = v;
    f->c_record_ray = f->c_kind[2];     /* a file from before the term: one price */
    static const char *const extra[3] = { "instance", "pixel", "record_ray" };
    double *xval[3] = { &f->c_instance, &f->c_pixel, &f->c_record_ray };
    for (int k = 0; k < 3; k++) {
        snprintf(key, sizeof key, "%s_c_%s", name, extra[k]);
        if (rc_json_number(b.s, key, &v) && v >= 0)
            *xval[k] = v;
    }
    snprintf(key, sizeof key, "%s_loo_mape", name);
    if (rc_json_number(b.s, key, &v)) f->loo_mape = v;
    snprintf(key, sizeof key, "%s_runs", name);
    if (rc_json_number(b.s, key, &v)) f->nruns = (int)v;
    snprintf(key, sizeof key, "%s_renderer", name);
    json_string(b.s, key, f->renderer, sizeof f->renderer);
    snprintf(key, sizeof key, "%s_machine", name);
    json_string(b.s, key, f->machine, sizeof f->machine);
    rc_buf_free(&b);
    if (!ok || f->c0 < 0 || f->c_cell < 0 || f->c_test < 0 || f->c_record < 0)
        return rc_fail(err, path, 0, "damaged calibration file (%s_c0, %s_c_primary, "
                       "_shadow, _diffuse, _other, %s_c_cell, %s_c_test, %s_c_record: "
                       "numbers >= 0)", name, name, name, name, name);
    f->ok = 1;
    return 1;
}

int cal_rpict_load(const char *path, CalRpictFit *f, RcErr *err)
{
    return cal_renderer_load(path, "rpict", f, err);
}

/* Does the key line p (at its opening quote) belong to a renderer? */
static int renderer_key(const char *p)
{
    return !strncmp(p, "\"rpict_", 7) || !strncmp(p, "\"rtrace_", 8);
}

/* The key lines of the existing file for which keep(line, prefix) holds,
** each ending in ",\n". */
static void keep_lines(const char *path, int (*keep)(const char *, const char *),
                       const char *prefix, RcBuf *out)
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
        if (*p != '"' || !keep(p, prefix))
            continue;
        rc_buf_puts(out, "  ");
        n = strlen(p);
        rc_buf_add(out, p, n && p[n - 1] == ',' ? n - 1 : n);
        rc_buf_puts(out, ",\n");
    }
    rc_buf_free(&b);
}

static int is_renderer(const char *p, const char *prefix)
{
    (void)prefix;
    return renderer_key(p);
}

static int is_mini(const char *p, const char *prefix)
{
    (void)prefix;
    return !renderer_key(p);
}

static int not_prefixed(const char *p, const char *prefix)
{
    return strncmp(p + 1, prefix, strlen(prefix)) != 0;
}

void cal_keep_keys(const char *path, int rpict, RcBuf *keep)
{
    keep_lines(path, rpict ? is_renderer : is_mini, NULL, keep);
}

void cal_keep_keys_except(const char *path, const char *prefix, RcBuf *keep)
{
    keep_lines(path, not_prefixed, prefix, keep);
}

int cal_renderer_save(const char *path, const char *name, const CalRpictFit *f, RcErr *err)
{
    RcBuf out = { 0 };
    FILE *fp;
    char prefix[40];
    snprintf(prefix, sizeof prefix, "%s_", name);
    rc_buf_puts(&out, "{\n");
    cal_keep_keys_except(path, prefix, &out);
    rc_buf_printf(&out, "  \"%srenderer\": ", prefix);
    rc_json_quote(&out, f->renderer);
    rc_buf_printf(&out, ",\n  \"%smachine\": ", prefix);
    rc_json_quote(&out, f->machine);
    rc_buf_printf(&out, ",\n  \"%sc0\": %.9g,\n", prefix, f->c0);
    for (int k = 0; k < 4; k++)
        rc_buf_printf(&out, "  \"%sc_%s\": %.9g,\n", prefix, cal_rpict_kind[k], f->c_kind[k]);
    rc_buf_printf(&out, "  \"%sc_word\": %.9g,\n  \"%sc_input\": %.9g,\n"
                  "  \"%sc_lookup\": %.9g,\n  \"%sc_instance\": %.9g,\n"
                  "  \"%sc_pixel\": %.9g,\n  \"%sc_record_ray\": %.9g,\n", prefix, f->c_word,
                  prefix, f->c_input, prefix, f->c_lookup, prefix, f->c_instance, prefix,
                  f->c_pixel, prefix, f->c_record_ray);
    rc_buf_printf(&out, "  \"%sc_cell\": %.9g,\n  \"%sc_test\": %.9g,\n"
                  "  \"%sc_record\": %.9g,\n  \"%sc_potential\": %.9g,\n"
                  "  \"%sloo_mape\": %.4f,\n  \"%sruns\": %d\n}\n", prefix, f->c_cell,
                  prefix, f->c_test, prefix, f->c_record, prefix, f->c_potential, prefix,
                  f->loo_mape, prefix, f->nruns);
    if (out.oom) {
        rc_buf_free(&out);
        return rc_fail(err, path, 0, "memory limit reached");
    }
    /* written whole beside the file, then renamed: a failure leaves the old file */
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    int bad = !(fp = fopen(tmp, "w"));
    if (!bad) {
        bad = fwrite(out.s, 1, out.len, fp) != out.len;
        bad = (fclose(fp) != 0) || bad;
        bad = bad || rename(tmp, path) != 0;
        if (bad)
            remove(tmp);
    }
    if (bad) {
        rc_buf_free(&out);
        return rc_fail(err, path, 0, "cannot write calibration: %s", strerror(errno));
    }
    rc_buf_free(&out);
    return 0;
}

int cal_rpict_save(const char *path, const CalRpictFit *f, RcErr *err)
{
    return cal_renderer_save(path, "rpict", f, err);
}

void cal_rpict_terms(const CalRpictPred *p, double x[CAL_NTERMS])
{
    x[0] = 1;
    cal_rpict_kind_rays(p, x + 1);
    x[5] = p->cells;
    x[6] = p->tests;
    x[7] = p->records;
    x[8] = p->potentials;
    x[9] = p->scene_words;
    x[10] = p->samples;
    x[11] = p->lookups;
    x[12] = p->otests[TRC_OT_INSTANCE];
    x[13] = p->pixels;
    x[14] = 0;
    /* A picture's records sample their hemispheres with the cache's
    ** gradients and super-samples: rpict's fit prices those rays apart from
    ** diffuse rays without a cache.  (rtrace's runs without a cache are
    ** too few to tell the two apart: its diffuse rays stay one term.) */
    if (p->pixels > 0 && p->records > 0) {
        x[14] = x[3];
        x[3] = 0;
    }
    for (int o = 0; o < TRC_OT_INSTANCE; o++)
        x[15 + o] = p->otests[o];
}

void cal_fit_vector(const CalRpictFit *f, double c[CAL_NTERMS])
{
    const double v[15] = { f->c0, f->c_kind[0], f->c_kind[1], f->c_kind[2], f->c_kind[3],
                           f->c_cell, f->c_test, f->c_record, f->c_potential, f->c_word,
                           f->c_input, f->c_lookup, f->c_instance, f->c_pixel,
                           f->c_record_ray };
    for (int k = 0; k < CAL_NTERMS; k++)
        c[k] = k < 15 ? v[k] : 0;
}

void cal_fit_from_vector(CalRpictFit *f, const double c[CAL_NTERMS])
{
    double *v[15] = { &f->c0, &f->c_kind[0], &f->c_kind[1], &f->c_kind[2], &f->c_kind[3],
                      &f->c_cell, &f->c_test, &f->c_record, &f->c_potential, &f->c_word,
                      &f->c_input, &f->c_lookup, &f->c_instance, &f->c_pixel,
                      &f->c_record_ray };
    for (int k = 0; k < 15; k++)
        *v[k] = c[k];
}

void cal_rpict_seconds(const CalRpictFit *f, const CalRpictPred *p, double *cpu, double range[2])
{
    double e = f->loo_mape > 0.05 ? f->loo_mape : 0.05;
    double x[CAL_NTERMS], c[CAL_NTERMS];
    cal_rpict_terms(p, x);
    cal_fit_vector(f, c);
    *cpu = 0;
    for (int k = 0; k < CAL_NTERMS; k++)
        *cpu += c[k] * x[k];
    range[0] = *cpu * (1 - e);
    range[1] = *cpu * (1 + e);
}
