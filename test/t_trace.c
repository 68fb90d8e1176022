/*
** t_trace.c — the mini ray tracer of `raycost trace`: views against the
** rays Radiance's vwrays made, the RGBE writer against an independent
** decoder, renders of the fixture scenes checked on image statistics
** (lit floor brighter than shadowed floor, a mirror shows what is in
** front of it, lamps show their radiance, sourceless scenes stay black),
** determinism across thread counts, and the primary rays' counts against
** `raycost rays` on the same rays.
*/
#include "test/tst.h"
#include "trace/trace.h"
#include "estimate/estimate.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers -------------------------------------------------------------- */

/* The view of `scene` in views.txt, set up.  0 = ok. */
static int fixture_view(Tst *t, const char *scene, TrcView *v)
{
    const char *p = tst_fixture("views.txt");
    char *txt, *line, *w[64];
    size_t len;
    int n = 0, found = 0;
    RcErr err = { 0 };
    if (!p || !(txt = tst_slurp(p, &len))) {
        tst_skip(t, "views.txt not present");
        return -1;
    }
    for (line = strtok(txt, "\n"); line; line = strtok(NULL, "\n")) {
        size_t k = strlen(scene);
        if (!strncmp(line, scene, k) && line[k] == ' ') {
            char *s = line + k;
            for (char *tok = strtok_r(s, " \t", &s); tok && n < 64; tok = strtok_r(NULL, " \t", &s))
                w[n++] = tok;
            found = 1;
            break;
        }
    }
    trc_view_default(v);
    for (int i = 0; found && i < n;) {
        int k = trc_view_option(v, n - i, w + i, &err);
        if (k <= 0) {
            FAILF("views.txt %s: word '%s': %s", scene, w[i], err.msg);
            free(txt);
            return -1;
        }
        i += k;
    }
    free(txt);
    if (!found) {
        FAILF("views.txt has no view for %s", scene);
        return -1;
    }
    if (trc_view_setup(v, &err) < 0) {
        FAILF("views.txt %s: %s", scene, err.msg);
        return -1;
    }
    return 0;
}

typedef struct Render {
    OctTree        *oct;
    TrcScene       *ts;
    TrcStage       *st;
    TrcRenderParams rp;
    TrcImage        img;
    TrcRenderResult res;
} Render;

static void render_free(Render *r)
{
    trc_image_free(&r->img);
    trc_stage_free(r->st);
    trc_scene_free(r->ts);
    oct_free(r->oct);
    memset(r, 0, sizeof *r);
}

/* Load octrees/<name>.oct (no instances: those need scenes/ as cwd). */
static int load_scene(Tst *t, Render *r, const char *name, int ab, int ad)
{
    char rel[256];
    const char *p;
    RcErr err = { 0 };
    TrcShadeParams sp = { ab, ad, 7, 2e-3 };
    memset(r, 0, sizeof *r);
    snprintf(rel, sizeof rel, "octrees/%s.oct", name);
    if (!(p = tst_fixture(rel))) {
        tst_skip(t, "%s not present", rel);
        return -1;
    }
    if (oct_read(&r->oct, p, 2, NULL, &err) < 0 || !(r->ts = trc_scene_new(r->oct, &err)) ||
        !(r->st = trc_stage_new(r->ts, &sp, &err))) {
        FAILF("%s: %s", rel, err.msg);
        render_free(r);
        return -1;
    }
    return 0;
}

static int do_render(Tst *t, Render *r, const TrcView *v, int x, int y, int threads,
                     uint64_t seed)
{
    RcErr err = { 0 };
    trc_image_free(&r->img);
    memset(&r->rp, 0, sizeof r->rp);
    r->rp.view = *v;
    r->rp.xres = x;
    r->rp.yres = y;
    trc_view_resolution(v, &r->rp.xres, &r->rp.yres);
    r->rp.seed = seed;
    r->rp.nthreads = threads;
    r->rp.quiet = 1;
    if (trc_render(r->st, &r->rp, &r->img, &r->res, &err) < 0) {
        FAILF("render: %s", err.msg);
        return -1;
    }
    return 0;
}

static double lum(const float *c)
{
    return 0.265*c[0] + 0.670*c[1] + 0.065*c[2];
}

/* The primary ray of a pixel, traced by the walk alone (no shading). */
static int pixel_hit(const Render *r, int px, int py, TrcRay *ray)
{
    double org[3], dir[3];
    TrcCount c = { 0 };
    if (!trc_view_pixel_ray(&r->rp.view, r->img.xres, r->img.yres, px, py, org, dir))
        return 0;
    trc_ray_init(ray, org, dir);
    return trc_trace(r->ts, ray, &c);
}

static const char *hit_material_name(const TrcRay *ray)
{
    const RadScene *sc = trc_oct_scene(ray->ro.oct);
    int32_t m = rad_material(sc, ray->ro.idx);
    return m == RAD_VOID ? "void" : sc->obj[m].id;
}

/* ---- views ---------------------------------------------------------------- */

/* Our pixel -> ray against the rays of an 80x60 view made by vwrays. */
static void check_view_rays(Tst *t, const char *scene)
{
    char rel[256];
    const char *p;
    char *txt, *q;
    size_t len;
    TrcView v;
    int x = 80, y = 60, bad = 0;
    long n = 0;
    if (fixture_view(t, scene, &v) < 0)
        return;
    snprintf(rel, sizeof rel, "rays/%s.view.ref", scene);
    if (!(p = tst_fixture(rel)) || !(txt = tst_slurp(p, &len))) {
        tst_note(t, "%s not present", rel);
        return;
    }
    trc_view_resolution(&v, &x, &y);
    q = strchr(txt, '\n');                  /* column header */
    while (q && *++q) {
        double ref[6], org[3], dir[3];
        if (sscanf(q, "%lf %lf %lf %lf %lf %lf", ref, ref+1, ref+2, ref+3, ref+4, ref+5) != 6)
            break;
        if (n < (long)x * y) {
            trc_view_pixel_ray(&v, x, y, (int)(n % x), (int)(n / x), org, dir);
            for (int i = 0; i < 3; i++)
                if (fabs(org[i] - ref[i]) > 1e-5 * (1 + fabs(ref[i])) ||
                    fabs(dir[i] - ref[3+i]) > 1e-5) {
                    if (bad++ < 5)
                        FAILF("%s ray %ld (pixel %ld,%ld): dir %.6f %.6f %.6f, vwrays %.6f "
                              "%.6f %.6f", scene, n + 1, n % x, n / x, dir[0], dir[1],
                              dir[2], ref[3], ref[4], ref[5]);
                    break;
                }
        }
        n++;
        q = strchr(q, '\n');
    }
    free(txt);
    if (n != (long)x * y)
        FAILF("%s: %ld reference rays, our view gives %d x %d = %d", scene, n, x, y, x * y);
}

TEST(trace_view_matches_vwrays)
{
    const char *s[] = { "prims", "office", "balls", "cmds", "chair", "inst", "terrain" };
    for (size_t i = 0; i < sizeof s / sizeof s[0]; i++)
        check_view_rays(t, s[i]);
}

TEST(trace_view_options_and_errors)
{
    TrcView v;
    RcErr err = { 0 };
    char *ok1[] = { "-vtl", "-vh", "10", "-vv", "5" };
    char *bad[][4] = { { "-vp", "1", "2", NULL }, { "-vh", "wide", NULL, NULL },
                       { "-vth", NULL, NULL, NULL }, { "-vz", "1", NULL, NULL },
                       { "-vtq", NULL, NULL, NULL } };
    int nbad[] = { 3, 2, 1, 2, 1 };
    double org[3], dir[3], x, y;
    trc_view_default(&v);
    CHECK_EQ_INT(trc_view_option(&v, 5, ok1, &err), 1);
    CHECK_EQ_INT(trc_view_option(&v, 4, ok1 + 1, &err), 2);
    CHECK_EQ_INT(trc_view_option(&v, 2, ok1 + 3, &err), 2);
    CHECK(v.type == TRC_VT_PAR && v.horiz == 10 && v.vert == 5);
    CHECK_EQ_INT(trc_view_setup(&v, &err), 0);
    /* parallel: every ray has the view direction; origins span the size */
    trc_view_ray(&v, 0, 0.5, org, dir);
    CHECK(dir[0] == 0 && dir[1] == 1 && dir[2] == 0);
    CHECK_NEAR(org[0], -5, 1e-12);
    x = 10;
    {
        int xr = 100, yr = 100;
        trc_view_resolution(&v, &xr, &yr);
        CHECK_EQ_INT(xr, 100);
        CHECK_EQ_INT(yr, 50);
    }
    /* viewloc inverts viewray */
    trc_view_default(&v);
    trc_view_setup(&v, &err);
    trc_view_ray(&v, 0.3, 0.8, org, dir);
    {
        double p[3] = { org[0] + 7*dir[0], org[1] + 7*dir[1], org[2] + 7*dir[2] };
        CHECK(trc_view_locate(&v, p, &x, &y));
        CHECK_NEAR(x, 0.3, 1e-12);
        CHECK_NEAR(y, 0.8, 1e-12);
    }
    for (size_t i = 0; i < sizeof nbad / sizeof nbad[0]; i++) {
        trc_view_default(&v);
        if (trc_view_option(&v, nbad[i], bad[i], &err) >= 0)
            FAILF("%s accepted", bad[i][0]);
        else if (!strstr(err.msg, "view: bad option"))
            FAILF("%s: message '%s'", bad[i][0], err.msg);
    }
    trc_view_default(&v);
    v.vdir[1] = 0;
    CHECK(trc_view_setup(&v, &err) < 0 && strstr(err.msg, "zero view direction"));
    trc_view_default(&v);
    v.vup[1] = 1; v.vup[2] = 0;
    CHECK(trc_view_setup(&v, &err) < 0 && strstr(err.msg, "parallel"));
    trc_view_default(&v);
    v.horiz = 180;
    CHECK(trc_view_setup(&v, &err) < 0);
}

TEST(trace_view_file)
{
    char path[512];
    FILE *fp;
    TrcView v;
    RcErr err = { 0 };
    snprintf(path, sizeof path, "%s/trace.vf", tst_tmpdir());
    fp = fopen(path, "w");
    fputs("#?RADIANCE\nrpict -x 100 -vp 1 2 3 -vd 0 1 0 -ab 2\n"
          "VIEW= -vh 30 -vv 20 -vtv\nsomething -vh 99\n", fp);
    fclose(fp);
    trc_view_default(&v);
    CHECK_EQ_INT(trc_view_file(&v, path, &err), 0);
    CHECK(v.vp[0] == 1 && v.vp[1] == 2 && v.vp[2] == 3);
    CHECK(v.horiz == 30 && v.vert == 20);
    fp = fopen(path, "w");
    fputs("nothing here\n", fp);
    fclose(fp);
    CHECK(trc_view_file(&v, path, &err) < 0 && strstr(err.msg, "no view"));
    CHECK(trc_view_file(&v, "/nonexistent/x.vf", &err) < 0);
    /* a picture we wrote: its VIEW= line, the pixels not read as text */
    {
        TrcView pv;
        TrcImage img = { 64, 64, NULL };
        img.pix = calloc(3 * 64 * 64, sizeof(float));
        for (int i = 0; i < 3 * 64 * 64; i++)
            img.pix[i] = (float)((i * 7919) % 1000) / 100;
        trc_view_default(&pv);
        pv.type = TRC_VT_PAR;
        pv.vp[0] = 0.5; pv.horiz = 3; pv.vert = 2;
        trc_view_setup(&pv, &err);
        snprintf(path, sizeof path, "%s/trace_vf.hdr", tst_tmpdir());
        CHECK_EQ_INT(trc_image_write(&img, path, &pv, "rpict -vf x.vf -vh 77", 0, &err), 0);
        trc_view_default(&v);
        if (trc_view_file(&v, path, &err) < 0)
            FAILF("view of a picture: %s", err.msg);
        CHECK(v.type == TRC_VT_PAR && v.vp[0] == 0.5 && v.horiz == 3 && v.vert == 2);
        free(img.pix);
    }
}

/* ---- images ---------------------------------------------------------------- */

/* An independent reader of what trc_hdr_write wrote. */
static int decode_hdr(Tst *t, const unsigned char *b, size_t n, int *xr, int *yr,
                      unsigned char *out, size_t cap)
{
    const unsigned char *end;
    size_t i;
    char *hdr;
    if (n < 11 || memcmp(b, "#?RADIANCE\n", 11)) {
        FAILF("no #?RADIANCE magic");
        return -1;
    }
    end = memmem(b, n, "\n\n", 2);
    if (!end) {
        FAILF("header does not end");
        return -1;
    }
    i = (size_t)(end - b) + 2;
    hdr = strndup((const char *)b, i);
    CHECK(strstr(hdr, "\nFORMAT=32-bit_rle_rgbe\n") != NULL);
    CHECK(strstr(hdr, "\nVIEW= -vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45") != NULL);
    free(hdr);
    if (sscanf((const char *)b + i, "-Y %d +X %d", yr, xr) != 2) {
        FAILF("no resolution string");
        return -1;
    }
    while (i < n && b[i] != '\n') i++;
    i++;
    for (int y = 0; y < *yr; y++) {
        unsigned char *row = out + (size_t)4 * *xr * y;
        if ((size_t)4 * *xr * (y + 1) > cap || i + 4 > n)
            return -1;
        if (b[i] == 2 && b[i+1] == 2 && ((b[i+2] << 8) | b[i+3]) == *xr) {
            i += 4;
            for (int c = 0; c < 4; c++)
                for (int x = 0; x < *xr;) {
                    int k = b[i++];
                    if (k > 128) {
                        k -= 128;
                        for (int j = 0; j < k && x < *xr; j++) row[4*x++ + c] = b[i];
                        i++;
                    } else {
                        for (int j = 0; j < k && x < *xr; j++) row[4*x++ + c] = b[i++];
                    }
                    if (k == 0 || i > n) return -1;
                }
        } else {
            memcpy(row, b + i, (size_t)4 * *xr);
            i += (size_t)4 * *xr;
        }
    }
    return i == n ? 0 : -1;
}

TEST(trace_hdr_roundtrip)
{
    TrcImage img;
    TrcView v;
    RcErr err = { 0 };
    char path[512];
    int xr = 0, yr = 0;
    unsigned char *dec = malloc(4 * 300 * 3);
    img.xres = 300;
    img.yres = 3;
    img.pix = calloc(3 * 300 * 3, sizeof(float));
    for (int i = 0; i < 300 * 3; i++) {
        float *c = img.pix + 3*i;
        int x = i % 300;
        if (x < 150) { c[0] = 0.5f; c[1] = 0.25f; c[2] = 0.125f; }    /* a long run */
        else { c[0] = (float)(x * 0.37); c[1] = (float)(i % 7) * 1e-3f; c[2] = 1e5f; }
    }
    trc_view_default(&v);
    trc_view_setup(&v, &err);
    for (int flat = 0; flat < 2; flat++) {
        size_t n;
        unsigned char *b;
        snprintf(path, sizeof path, "%s/rt%d.%s", tst_tmpdir(), flat, flat ? "unf" : "hdr");
        CHECK_EQ_INT(trc_image_write(&img, path, &v, "raycost trace test", 0, &err), 0);
        b = (unsigned char *)tst_slurp(path, &n);
        if (!b || decode_hdr(t, b, n, &xr, &yr, dec, 4 * 300 * 3) < 0) {
            FAILF("%s: does not decode", path);
            free(b);
            continue;
        }
        CHECK_EQ_INT(xr, 300);
        CHECK_EQ_INT(yr, 3);
        if (!flat)
            CHECK(n < 300 * 3 * 4);         /* the run-length coding did something */
        for (int i = 0; i < 300 * 3; i++) {
            unsigned char e[4];
            float c[3];
            trc_rgbe_from_color(img.pix + 3*i, e);
            if (memcmp(e, dec + 4*i, 4)) {
                FAILF("%s pixel %d differs", path, i);
                break;
            }
            trc_color_from_rgbe(e, c);
            for (int k = 0; k < 3; k++)
                if (fabs(c[k] - img.pix[3*i+k]) > 0.01 * img.pix[3*i] + 0.01 * img.pix[3*i+2])
                    FAILF("rgbe of %g is %g", img.pix[3*i+k], c[k]);
        }
        free(b);
    }
    snprintf(path, sizeof path, "%s/rt.ppm", tst_tmpdir());
    CHECK_EQ_INT(trc_image_write(&img, path, &v, NULL, 0, &err), 0);
    {
        size_t n;
        char *b = tst_slurp(path, &n);
        CHECK(b && !strncmp(b, "P6\n300 3\n255\n", 13) && n == 13 + 300 * 3 * 3);
        free(b);
    }
    snprintf(path, sizeof path, "%s/rt.png", tst_tmpdir());
    CHECK_EQ_INT(trc_image_write(&img, path, &v, NULL, 0, &err), 0);
    {
        size_t n, raw = 3 * (1 + 300 * 3);
        unsigned char *b = (unsigned char *)tst_slurp(path, &n);
        CHECK(b && !memcmp(b, "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x01\x2c\0\0\0\x03", 24));
        CHECK(n == 8 + 25 + 12 + 2 + raw + 5 + 4 + 12);
        CHECK(b && n > 12 && !memcmp(b + n - 8, "IEND", 4));
        free(b);
    }
    CHECK(trc_image_write(&img, "x.jpg", &v, NULL, 0, &err) < 0);
    free(img.pix);
    free(dec);
}

/* ---- renders ------------------------------------------------------------------ */

/* Source "centres" of a scene (top-level light-material spheres, polygons,
** rings; distant sources as directions) to classify floor points. */
typedef struct Centre { int32_t obj; int distant; double p[3]; } Centre;

static int centres(const RadScene *sc, Centre *c, int max)
{
    int n = 0;
    for (int32_t i = 0; i < sc->nobj && n < max; i++) {
        const RadObj *o = &sc->obj[i];
        int32_t m;
        if (rad_is_modifier(o->type) || (m = rad_material(sc, i)) == RAD_VOID)
            continue;
        int mt = sc->obj[m].type;
        if (mt != RAD_LIGHT && mt != RAD_ILLUM && mt != RAD_SPOTLIGHT)
            continue;
        Centre *k = &c[n];
        k->obj = i;
        k->distant = o->type == RAD_SOURCE;
        memset(k->p, 0, sizeof k->p);
        if (o->type == RAD_SPHERE || o->type == RAD_RING || o->type == RAD_SOURCE) {
            memcpy(k->p, o->fargs, sizeof k->p);
        } else if (o->type == RAD_POLYGON) {
            for (int v = 0; v < o->nfargs / 3; v++)
                for (int j = 0; j < 3; j++)
                    k->p[j] += o->fargs[3*v + j] / (o->nfargs / 3);
        } else {
            continue;
        }
        if (k->distant)
            rc_normalize(k->p);
        n++;
    }
    return n;
}

/* How many of the source centres p sees directly (walk only). */
static int visible_sources(const Render *r, const double p[3], const double n[3],
                           const Centre *c, int nc)
{
    int vis = 0;
    for (int k = 0; k < nc; k++) {
        double d[3];
        TrcRay ray;
        TrcCount cnt = { 0 };
        for (int i = 0; i < 3; i++)
            d[i] = c[k].distant ? c[k].p[i] : c[k].p[i] - p[i];
        if (rc_dot(d, n) <= 0)
            continue;
        trc_ray_init(&ray, p, d);
        int hit = trc_trace(r->ts, &ray, &cnt);
        if (c[k].distant ? !hit : (hit && ray.surf.oct == trc_scene_root(r->ts) &&
                                   ray.surf.idx == c[k].obj))
            vis++;
    }
    return vis;
}

/* Pixels on surfaces of material `mat`: mean luminance of those that see
** at least `lit` source centres versus those that see at most `dark`. */
static void lit_vs_shadow(Tst *t, const char *scene, const char *mat, int lit, int dark,
                          int x, int y, double ratio)
{
    Render r;
    TrcView v;
    Centre c[64];
    double sl = 0, sd = 0;
    int nl = 0, ndk = 0, nc;
    if (fixture_view(t, scene, &v) < 0 || load_scene(t, &r, scene, 0, 1) < 0)
        return;
    nc = centres(trc_oct_scene(trc_scene_root(r.ts)), c, 64);
    if (do_render(t, &r, &v, x, y, 0, 7) == 0) {
        for (int py = 0; py < r.img.yres; py++)
            for (int px = 0; px < r.img.xres; px++) {
                TrcRay ray;
                double n[3];
                if (!pixel_hit(&r, px, py, &ray) || strcmp(hit_material_name(&ray), mat))
                    continue;
                for (int i = 0; i < 3; i++)
                    n[i] = ray.rod < 0 ? -ray.ron[i] : ray.ron[i];
                int vis = visible_sources(&r, ray.rop, n, c, nc);
                double l = lum(r.img.pix + 3 * ((size_t)py * r.img.xres + px));
                if (vis >= lit) { sl += l; nl++; }
                else if (vis <= dark) { sd += l; ndk++; }
            }
        tst_note(t, "%s: %d sources; '%s' pixels seeing >= %d: %d (mean %.4g), <= %d: %d "
                 "(mean %.4g)", scene, nc, mat, lit, nl, nl ? sl / nl : 0, dark, ndk,
                 ndk ? sd / ndk : 0);
        if (nl < 3 || ndk < 3)
            FAILF("%s: too few lit (%d) or shadowed (%d) '%s' pixels to compare", scene,
                  nl, ndk, mat);
        else if (!(sl / nl > ratio * (sd / ndk)))
            FAILF("%s: lit '%s' (%.4g) not %.1f x brighter than shadowed (%.4g)", scene,
                  mat, sl / nl, ratio, sd / ndk);
    }
    render_free(&r);
}

/* prims: the sun (distant source), the downlight, the spotlight and the
** window; the steel ball's shadow on the floor sees none of them. */
TEST(trace_render_prims_shadows)  { lit_vs_shadow(t, "prims", "floor", 3, 0, 64, 64, 4.0); }
/* balls: three lamp spheres over a ground plane and a sphere flake. */
TEST(trace_render_balls_shadows)  { lit_vs_shadow(t, "balls", "floor", 3, 0, 64, 64, 4.0); }
/* office: 48 ceiling lamps over a big room: the floor sees a good part of
** them everywhere, but the chairs' fabric under the desks sees few. */
TEST(trace_render_office_shadows) { lit_vs_shadow(t, "office", "fabric", 32, 7, 48, 48, 3.0); }

/* Lamps seen from the front show exactly their radiance. */
static void lamps_show_radiance(Tst *t, const char *scene)
{
    Render r;
    TrcView v;
    int n = 0, bad = 0;
    if (fixture_view(t, scene, &v) < 0 || load_scene(t, &r, scene, 0, 1) < 0)
        return;
    if (do_render(t, &r, &v, 48, 48, 0, 3) == 0) {
        for (int py = 0; py < r.img.yres; py++)
            for (int px = 0; px < r.img.xres; px++) {
                TrcRay ray;
                const float *c = r.img.pix + 3 * ((size_t)py * r.img.xres + px);
                if (!pixel_hit(&r, px, py, &ray) || strcmp(hit_material_name(&ray), "lamp") ||
                    ray.rod <= 0)
                    continue;
                n++;
                if (!(c[0] == 40 && c[1] == 40 && c[2] == 36) && bad++ < 3)
                    FAILF("%s pixel %d,%d on a lamp: %g %g %g", scene, px, py, c[0], c[1], c[2]);
            }
        tst_note(t, "%s: %d lamp pixels", scene, n);
        if (n == 0)
            FAILF("%s: no lamp in view", scene);
    }
    render_free(&r);
}

TEST(trace_render_office_lamps) { lamps_show_radiance(t, "office"); }

/* prims: look at the mirror (x = 4.9, facing -x) from (2, 0, 1.25); what
** it shows must be what a camera at the mirror image of the eye, looking
** back (its rays starting just in front of the mirror with -vo), sees,
** left and right swapped, times the mirror's 0.9. */
TEST(trace_render_prims_mirror)
{
    Render r;
    TrcView v, w;
    RcErr err = { 0 };
    float *virt;
    double sm = 0, sv = 0, smm = 0, svv = 0, smv = 0;
    int n = 0, x, y;
    if (load_scene(t, &r, "prims", 0, 1) < 0)
        return;
    trc_view_default(&v);
    v.vp[0] = 2; v.vp[1] = 0; v.vp[2] = 1.25;
    v.vdir[0] = 1; v.vdir[1] = 0;
    v.horiz = 40; v.vert = 32;
    w = v;
    w.vp[0] = 2 * 4.9 - 2;
    w.vdir[0] = -1;
    w.vfore = 2.95;
    CHECK_EQ_INT(trc_view_setup(&v, &err), 0);
    CHECK_EQ_INT(trc_view_setup(&w, &err), 0);
    if (do_render(t, &r, &w, 48, 48, 0, 11) < 0)
        goto done;
    x = r.img.xres;
    y = r.img.yres;
    virt = r.img.pix;
    r.img.pix = NULL;
    if (do_render(t, &r, &v, 48, 48, 0, 5) == 0)
        for (int py = 0; py < y; py++)
            for (int px = 0; px < x; px++) {
                TrcRay ray;
                if (!pixel_hit(&r, px, py, &ray) || strcmp(hit_material_name(&ray), "silver"))
                    continue;
                double a = lum(r.img.pix + 3 * ((size_t)py * x + px));
                double b = 0.9 * lum(virt + 3 * ((size_t)py * x + (x - 1 - px)));
                sm += a; sv += b; smm += a*a; svv += b*b; smv += a*b;
                n++;
            }
    rc_free(virt);
    if (n < 100) {
        FAILF("only %d mirror pixels", n);
        goto done;
    }
    double ma = sm / n, mb = sv / n;
    double cov = smv / n - ma*mb, va = smm / n - ma*ma, vb = svv / n - mb*mb;
    double corr = va > 0 && vb > 0 ? cov / sqrt(va * vb) : 0;
    tst_note(t, "%d mirror pixels: mean %.4g, 0.9 x mirrored camera %.4g, correlation %.3f",
             n, ma, mb, corr);
    CHECK(mb > 0);
    CHECK(fabs(ma - mb) <= 0.1 * mb);
    CHECK(corr > 0.8);
done:
    render_free(&r);
}

/* chair and cmds have no light sources: black, no shadow rays; with -ab 1
** the diffuse rays are still traced (as Radiance does). */
static void sourceless(Tst *t, const char *scene)
{
    Render r;
    TrcView v;
    if (fixture_view(t, scene, &v) < 0 || load_scene(t, &r, scene, 1, 4) < 0)
        return;
    CHECK_EQ_INT(trc_stage_nsources(r.st), 0);
    if (do_render(t, &r, &v, 24, 24, 0, 1) == 0) {
        float mx = 0;
        for (size_t i = 0; i < (size_t)r.img.xres * r.img.yres * 3; i++)
            if (r.img.pix[i] > mx) mx = r.img.pix[i];
        CHECK(mx == 0);
        CHECK_EQ_INT(r.res.cnt.k[TRC_K_SHADOW].rays, 0);
        CHECK_EQ_INT(r.res.cnt.k[TRC_K_PRIMARY].rays, (long long)r.img.xres * r.img.yres);
        CHECK(r.res.cnt.k[TRC_K_DIFFUSE].rays > 0);
    }
    render_free(&r);
}

TEST(trace_render_chair_black) { sourceless(t, "chair"); }
TEST(trace_render_cmds_black)  { sourceless(t, "cmds"); }

static int same_counts(const TrcCounts *a, const TrcCounts *b)
{
    return !memcmp(a, b, sizeof *a);
}

/* The same seed gives the same image and counts for 1, 2 and 3 threads. */
TEST(trace_render_deterministic)
{
    Render r;
    TrcView v;
    float *one;
    TrcCounts c1;
    size_t n;
    if (fixture_view(t, "prims", &v) < 0 || load_scene(t, &r, "prims", 1, 8) < 0)
        return;
    if (do_render(t, &r, &v, 24, 24, 1, 42) < 0)
        goto done;
    n = (size_t)r.img.xres * r.img.yres * 3;
    one = r.img.pix;
    r.img.pix = NULL;
    c1 = r.res.cnt;
    CHECK(c1.k[TRC_K_SHADOW].rays > 0 && c1.k[TRC_K_DIFFUSE].rays > 0 &&
          c1.k[TRC_K_SPECULAR].rays > 0 && c1.k[TRC_K_TRANSMITTED].rays > 0);
    for (int th = 2; th <= 3; th++) {
        if (do_render(t, &r, &v, 24, 24, th, 42) < 0)
            break;
        CHECK_EQ_INT(r.res.nthreads, th);
        if (memcmp(one, r.img.pix, n * sizeof(float)))
            FAILF("%d threads: image differs", th);
        if (!same_counts(&c1, &r.res.cnt))
            FAILF("%d threads: counts differ", th);
    }
    if (do_render(t, &r, &v, 24, 24, 2, 43) == 0) {
        CHECK(memcmp(one, r.img.pix, n * sizeof(float)) != 0);
        CHECK(!memcmp(&c1.k[TRC_K_PRIMARY], &r.res.cnt.k[TRC_K_PRIMARY], sizeof c1.k[0]));
    }
    rc_free(one);
done:
    render_free(&r);
}

/* ---- the command line ------------------------------------------------------------ */

/* The integer after "key": inside the object after "kind": (NULL = top). */
static long long json_int(const char *js, const char *kind, const char *key)
{
    char pat[64];
    const char *p = js;
    if (kind) {
        snprintf(pat, sizeof pat, "\"%s\": {", kind);
        if (!(p = strstr(js, pat)))
            return -1;
    }
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    if (!(p = strstr(p, pat)))
        return -1;
    return atoll(p + strlen(pat));
}

static int abs_path(const char *rel, char *out)
{
    const char *p = tst_fixture(rel);
    return p && realpath(p, out) ? 0 : -1;
}

/* Primary rays: our view's rays, fed to `raycost rays`, give the same
** cells, full cells and tests as the primary rays of `raycost trace`. */
static void primary_counts(Tst *t, const char *scene)
{
    char oct[PATH_MAX], scenes[PATH_MAX], rays[PATH_MAX + 32], rel[128], cmd[4 * PATH_MAX];
    char *out = NULL, *err = NULL;
    size_t len;
    TrcView v;
    int x = 40, y = 40;
    long long sum[3] = { 0, 0, 0 }, nr = 0;
    FILE *fp;
    snprintf(rel, sizeof rel, "octrees/%s.oct", scene);
    if (fixture_view(t, scene, &v) < 0)
        return;
    if (abs_path(rel, oct) < 0 || abs_path("scenes", scenes) < 0) {
        tst_note(t, "%s or scenes/ not present, skipped", rel);
        return;
    }
    trc_view_resolution(&v, &x, &y);
    snprintf(rays, sizeof rays, "%s/%s.primary", tst_tmpdir(), scene);
    if (!(fp = fopen(rays, "w"))) {
        FAILF("cannot write %s", rays);
        return;
    }
    for (int py = 0; py < y; py++)
        for (int px = 0; px < x; px++) {
            double o[3], d[3];
            trc_view_pixel_ray(&v, x, y, px, py, o, d);
            fprintf(fp, "%.17g %.17g %.17g %.17g %.17g %.17g\n", o[0], o[1], o[2], d[0], d[1], d[2]);
        }
    fclose(fp);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' rays '%s' < '%s'", scenes, tst_raycost(),
             oct, rays);
    if (tst_run(cmd, &out, &len, &err) != 0) {
        FAILF("%s: raycost rays failed: %.300s", scene, err ? err : "");
        goto done;
    }
    for (char *q = out; q && *q; q = strchr(q, '\n') ? strchr(q, '\n') + 1 : NULL) {
        double dist;
        long c, f, k;
        if (sscanf(q, "%lf %ld %ld %ld", &dist, &c, &f, &k) != 4)
            break;
        sum[0] += c; sum[1] += f; sum[2] += k;
        nr++;
    }
    free(out); free(err); out = err = NULL;
    char vopt[1024];
    {
        RcBuf b = { 0 };
        trc_view_print(&v, &b);
        snprintf(vopt, sizeof vopt, "%s", b.s ? b.s : "");
        rc_buf_free(&b);
    }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' trace --mini -q --json %s -x 40 -y 40 -ab 0 -t 2 '%s'",
             scenes, tst_raycost(), vopt, oct);
    if (tst_run(cmd, &out, &len, &err) != 0) {
        FAILF("%s: raycost trace failed: %.300s", scene, err ? err : "");
        goto done;
    }
    CHECK_EQ_INT(nr, (long long)x * y);
    CHECK_EQ_INT(json_int(out, "primary", "rays"), nr);
    CHECK_EQ_INT(json_int(out, "primary", "cells"), sum[0]);
    CHECK_EQ_INT(json_int(out, "primary", "fullcells"), sum[1]);
    CHECK_EQ_INT(json_int(out, "primary", "tests"), sum[2]);
    tst_note(t, "%s: %lld primary rays, %lld cells, %lld tests: trace and rays agree",
             scene, nr, sum[0], sum[2]);
done:
    free(out);
    free(err);
}

TEST(trace_cli_primary_counts_prims) { primary_counts(t, "prims"); }
TEST(trace_cli_primary_counts_inst)  { primary_counts(t, "inst"); }
TEST(trace_cli_primary_counts_office) { primary_counts(t, "office"); }

/* The JSON report has the keys the checks rely on, and adds up. */
TEST(trace_cli_json)
{
    char oct[PATH_MAX], cmd[2 * PATH_MAX], *out = NULL, *err = NULL;
    size_t len;
    const char *keys[] = { "\"rays\": ", "\"cells_per_ray\": ", "\"tests_per_ray\": ",
                           "\"seconds\": ", "\"by_kind\": {", "\"fullcells_per_ray\": ",
                           "\"cpu_seconds\": ", "\"rays_per_second\": " };
    if (abs_path("octrees/prims.oct", oct) < 0) {
        tst_skip(t, "octrees/prims.oct not present");
        return;
    }
    snprintf(cmd, sizeof cmd, "'%s' trace --mini -q --json -vp 8 -7 4 -vd -1 1 -0.45 -vh 50 -vv 40 "
             "-x 16 -y 16 -ab 1 -ad 4 '%s' -o '%s/p.hdr'", tst_raycost(), oct, tst_tmpdir());
    if (tst_run(cmd, &out, &len, &err) != 0) {
        FAILF("trace failed: %.300s", err ? err : "");
        goto done;
    }
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (!strstr(out, keys[i]))
            FAILF("no %s in %s", keys[i], out);
    long long sum = 0;
    for (int k = 0; k < TRC_NKINDS; k++) {
        long long n = json_int(out, trc_kind_name[k], "rays");
        if (n < 0)
            FAILF("by_kind has no %s", trc_kind_name[k]);
        sum += n;
    }
    CHECK_EQ_INT(sum, json_int(out, NULL, "rays"));
    CHECK(json_int(out, "diffuse", "rays") > 0);
    {
        char p[PATH_MAX + 16];
        size_t n;
        snprintf(p, sizeof p, "%s/p.hdr", tst_tmpdir());
        char *b = tst_slurp(p, &n);
        CHECK(b && !strncmp(b, "#?RADIANCE\n", 11) && strstr(b, "\n-Y 12 +X 16\n"));
        free(b);
    }
done:
    free(out);
    free(err);
}

TEST(trace_cli_errors)
{
    char oct[PATH_MAX], cmd[2 * PATH_MAX], *out = NULL, *err = NULL;
    size_t len;
    const char *bad[] = { "-vtx", "-vp 1 2", "-vh wide", "-vth", "-vd 0 0 0", "-x 0",
                          "-ab -1", "-vf /nonexistent.vf", "-bogus", "-o x.jpg", "-dt 2" };
    const char *msg[] = { "view: bad option", "view: bad option", "view: bad option",
                          "view: bad option", "view: zero view direction", "-x",
                          "-ab", "nonexistent.vf", "unknown option", "unknown image type",
                          "-dt" };
    snprintf(cmd, sizeof cmd, "'%s' trace -h", tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, &out, &len, &err), 0);
    CHECK(out && strstr(out, "usage: raycost trace"));
    free(out); free(err); out = err = NULL;
    if (abs_path("octrees/prims.oct", oct) < 0) {
        tst_skip(t, "octrees/prims.oct not present");
        return;
    }
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(cmd, sizeof cmd, "'%s' trace --mini -q -x 4 -y 4 %s '%s'", tst_raycost(), bad[i], oct);
        int st = tst_run(cmd, &out, &len, &err);
        if (st == 0 || !err || !strstr(err, msg[i]))
            FAILF("'%s': status %d, stderr '%s'", bad[i], st, err ? err : "");
        free(out); free(err); out = err = NULL;
    }
    snprintf(cmd, sizeof cmd, "'%s' trace -q", tst_raycost());
    CHECK(tst_run(cmd, NULL, NULL, NULL) != 0);
}

/* -dt culls light sources as Radiance does: fewer shadow rays, about the
** same picture (the untested sources count with the tested ones' ratio). */
TEST(trace_render_office_dt)
{
    Render r;
    TrcView v;
    double mean[2] = { 0, 0 };
    int64_t shadow[2] = { 0, 0 };
    if (fixture_view(t, "office", &v) < 0 || load_scene(t, &r, "office", 0, 1) < 0)
        return;
    for (int k = 0; k < 2; k++) {
        trc_stage_set_dt(r.st, k ? 0.05 : 0);
        if (do_render(t, &r, &v, 32, 32, 0, 9) < 0)
            break;
        for (int i = 0; i < r.img.xres * r.img.yres; i++) {
            double l = lum(r.img.pix + 3*i);
            mean[k] += l < 1 ? l : 1;       /* lamps themselves left out */
        }
        mean[k] /= r.img.xres * r.img.yres;
        shadow[k] = r.res.cnt.k[TRC_K_SHADOW].rays;
    }
    tst_note(t, "office %dx%d: shadow rays %lld (one per source) vs %lld (-dt 0.05); "
             "mean %.4g vs %.4g", r.img.xres, r.img.yres, (long long)shadow[0],
             (long long)shadow[1], mean[0], mean[1]);
    CHECK(shadow[1] > 0 && shadow[1] < 0.8 * shadow[0]);
    CHECK(fabs(mean[1] - mean[0]) < 0.1 * mean[0]);
    render_free(&r);
}

/* The tracer's light sources and the ray model's are one list
** (rad_emitter): every shape and the ways of not being a source — a
** glow without a radius, a sphere of radius 0, a distant source of angle
** 0, a cylinder (not a source shape in Radiance) — counted by both. */
TEST(trace_light_sources_match_the_ray_model)
{
    static const char text[] =
        "void light l 0 0 3 10 10 10\n"
        "void glow g0 0 0 4 1 1 1 0\n"
        "void glow g1 0 0 4 1 1 1 5\n"
        "void spotlight sp 0 0 7 10 10 10 40 0 0 -1\n"
        "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
        "grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n"
        "l sphere s1 0 0 4 0 0 5 .5\n"
        "l sphere s0 0 0 4 1 0 5 0\n"
        "l polygon p1 0 0 12 0 0 4 1 0 4 1 1 4 0 1 4\n"
        "l ring r1 0 0 8 2 2 3 0 0 -1 0 .5\n"
        "l source sun 0 0 4 0 0 1 .5\n"
        "l source sun0 0 0 4 0 1 1 0\n"
        "g0 sphere gs0 0 0 4 3 0 1 .5\n"
        "g1 sphere gs1 0 0 4 -3 0 1 .5\n"
        "sp polygon sp1 0 0 12 -1 -1 4 0 -1 4 0 0 4 -1 0 4\n"
        "l cylinder cy 0 0 7 4 4 0 4 4 1 .2\n";
    RadScene *sc = rad_scene_new(NULL);
    OctTree *oct = NULL;
    OctParams op;
    TrcScene *ts = NULL;
    TrcStage *st = NULL;
    TrcShadeParams sp = { 0, 1, 7, 2e-3 };
    EstLight *l = NULL;
    RcErr err = { 0 };
    int nl = -1;
    rc_set_warnings(0);         /* the cylinder's "not a light source" */
    oct_params_default(&op);
    if (!sc || rad_read_text(sc, "lights.rad", ".", text, sizeof text - 1, &err) < 0 ||
        oct_build(&oct, sc, &op, &err) < 0 || !(ts = trc_scene_new(oct, &err)) ||
        !(st = trc_stage_new(ts, &sp, &err)) || est_light_points(oct, &l, &nl, &err) < 0) {
        FAILF("lights.rad: %s", err.msg);
    } else {
        CHECK(trc_stage_nsources(st) == 6);     /* s1 p1 r1 sun gs1 sp1 */
        CHECK(nl == trc_stage_nsources(st));
    }
    rc_set_warnings(1);
    rc_free(l);
    trc_stage_free(st);
    trc_scene_free(ts);
    oct_free(oct);
}
