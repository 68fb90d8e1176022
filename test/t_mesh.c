/*
** t_mesh.c — meshes against real Radiance (fixtures/meshes): obj2mesh's
** .rtm bytes, bad OBJ input, oconv of meshes.rad (all -n variants byte for
** byte) and the per-ray counts through the meshes (meshes.*.ref).
*/
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "test/tst.h"
#include "octree/octree.h"
#include "trace/trace.h"
#include <unistd.h>

/* Offset of the first byte after the information header (the blank line). */
static size_t after_header(const char *s, size_t n)
{
    size_t i;
    for (i = 0; i + 1 < n; i++)
        if (s[i] == '\n' && s[i + 1] == '\n')
            return i + 2;
    return n;
}

/* Compare two files after their headers; 1 if equal. */
static int same_body(Tst *t, const char *what, const char *ref, const char *got)
{
    size_t nr, ng, hr, hg, i;
    char *a = tst_slurp(ref, &nr), *b = tst_slurp(got, &ng);
    int ok = 0;
    if (!a || !b) {
        FAILF("%s: cannot read %s", what, !a ? ref : got);
    } else {
        hr = after_header(a, nr);
        hg = after_header(b, ng);
        ok = nr - hr == ng - hg && !memcmp(a + hr, b + hg, nr - hr);
        if (!ok) {
            for (i = 0; hr + i < nr && hg + i < ng && a[hr + i] == b[hg + i]; i++)
                ;
            FAILF("%s: body differs at byte %zu after the header (sizes %zu / %zu)",
                  what, i, nr - hr, ng - hg);
        }
    }
    free(a);
    free(b);
    return ok;
}

static int copy_file(const char *from, const char *to)
{
    size_t n;
    char *s = tst_slurp(from, &n);
    FILE *fp;
    int ok;
    if (!s) return -1;
    fp = fopen(to, "wb");
    ok = fp && fwrite(s, 1, n, fp) == n;
    if (fp && fclose(fp)) ok = 0;
    free(s);
    return ok ? 0 : -1;
}

static int write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    if (!fp) return -1;
    fputs(text, fp);
    return fclose(fp);
}

/* ---- obj2mesh: the three fixture meshes ------------------------------ */

static void obj2mesh_fixture(Tst *t, const char *name)
{
    char rel[256], objcopy[PATH_MAX], out[PATH_MAX], cmd[3 * PATH_MAX];
    char *err = NULL;
    const char *p;
    int st;
    snprintf(rel, sizeof rel, "meshes/%s.obj", name);
    if (!(p = tst_fixture(rel))) { tst_skip(t, "%s not present", rel); return; }
    snprintf(objcopy, sizeof objcopy, "%s/%s.obj", tst_tmpdir(), name);
    if (copy_file(p, objcopy)) { FAILF("cannot copy %s", rel); return; }
    snprintf(out, sizeof out, "%s/%s.out.rtm", tst_tmpdir(), name);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' obj2mesh %s.obj '%s'", tst_tmpdir(),
             tst_raycost(), name, out);
    st = tst_run(cmd, NULL, NULL, &err);
    if (st != 0) {
        FAILF("obj2mesh %s.obj exited %d: %.300s", name, st, err ? err : "");
    } else {
        snprintf(rel, sizeof rel, "meshes/%s.rtm", name);
        if (!(p = tst_fixture(rel))) tst_skip(t, "%s not present", rel);
        else same_body(t, rel, p, out);
    }
    free(err);
}

TEST(mesh_obj2mesh_ball) { obj2mesh_fixture(t, "ball"); }
TEST(mesh_obj2mesh_cab)  { obj2mesh_fixture(t, "cab"); }
TEST(mesh_obj2mesh_land) { obj2mesh_fixture(t, "land"); }

TEST(mesh_obj2mesh_header_and_warning)
{
    char cmd[3 * PATH_MAX], *out = NULL, *err = NULL;
    const char *p = tst_fixture("meshes/cab.obj");
    size_t n;
    if (!p) { tst_skip(t, "meshes/cab.obj not present"); return; }
    /* to standard output; the header names the input (mesh.md §3.1) */
    snprintf(cmd, sizeof cmd, "'%s' obj2mesh '%s'", tst_raycost(), p);
    CHECK_EQ_INT(tst_run(cmd, &out, &n, &err), 0);
    CHECK(out && !strncmp(out, "#?RADIANCE\nobj2mesh ", 20));
    CHECK(out && strstr(out, "\nFORMAT=Radiance_tmesh\n\n"));
    CHECK(err && strstr(err, "27 of 400 statements unrecognized"));
    free(out); free(err);
    snprintf(cmd, sizeof cmd, "'%s' obj2mesh -h", tst_raycost());
    CHECK_EQ_INT(tst_run(cmd, NULL, NULL, NULL), 0);
}

/* ---- the .rtm reader on the fixtures --------------------------------- */

static int count_tri(void *ctx, int32_t id, const int32_t vid[3], int32_t mat)
{
    (void)id; (void)vid; (void)mat;
    ++*(long *)ctx;
    return 0;
}

TEST(mesh_rtm_read_fixtures)
{
    const char *p = tst_fixture("meshes/cab.rtm");
    RcErr err;
    RtmMesh *m;
    double org[3], size, pos[3];
    long ntri = 0;
    int32_t vid[3], mat;
    if (!p) { tst_skip(t, "meshes/cab.rtm not present"); return; }
    CHECK_EQ_INT(oct_mesh_read_cube(p, org, &size, NULL, &err), 0);
    CHECK(org[0] == 9.758812 && org[1] == 3.508812 && size == 2.732376);
    m = oct_mesh_read(p, &err);
    if (!m) { FAILF("cab.rtm: %s", err.msg); return; }
    oct_mesh_triangles(m, count_tri, &ntri);
    CHECK_EQ_INT(ntri, 240);            /* mesh.md §3.6 */
    CHECK_EQ_INT(oct_mesh_ntris(m), 240);
    CHECK_EQ_INT(oct_mesh_tri(m, 0, vid, &mat), 0);
    CHECK(vid[0] == 0 && vid[1] == 1 && vid[2] == 2 && mat == -1);
    CHECK(oct_mesh_vertex(m, 0, pos, NULL, NULL) == 1);
    CHECK(pos[0] == 11.572833999806175 && pos[1] == 5.322833999806174 &&
          pos[2] == 16.138889000057695);
    CHECK(oct_mesh_tri(m, 240, vid, &mat) < 0);
    oct_mesh_free(m);
}

TEST(mesh_rtm_bad_files)
{
    char path[PATH_MAX];
    RcErr err;
    double org[3], size;
    snprintf(path, sizeof path, "%s/bad.rtm", tst_tmpdir());
    write_text(path, "#?RADIANCE\nFORMAT=Radiance_tmesh\n\n\001\037");   /* .oct magic */
    CHECK(oct_mesh_read_cube(path, org, &size, NULL, &err) < 0);
    CHECK(strstr(err.msg, "incompatible mesh format") != NULL);
    write_text(path, "#?RADIANCE\n\n\001\103" "0\0000\0000\0000.000001");
    CHECK(oct_mesh_read_cube(path, org, &size, NULL, &err) < 0);
    CHECK(oct_mesh_read(path, &err) == NULL);
    snprintf(path, sizeof path, "%s/none.rtm", tst_tmpdir());
    CHECK(oct_mesh_read(path, &err) == NULL);
}

/* ---- bad OBJ: non-zero exit with file:line ---------------------------- */

static void bad_obj(Tst *t, const char *name, const char *text, const char *where,
                    const char *what)
{
    char path[PATH_MAX], cmd[3 * PATH_MAX], *err = NULL;
    int st;
    snprintf(path, sizeof path, "%s/%s", tst_tmpdir(), name);
    if (write_text(path, text)) { FAILF("cannot write %s", path); return; }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' obj2mesh %s out.rtm", tst_tmpdir(),
             tst_raycost(), name);
    st = tst_run(cmd, NULL, NULL, &err);
    if (st == 0) FAILF("%s: exit 0, expected an error", name);
    if (!err || !strstr(err, where) || !strstr(err, what))
        FAILF("%s: want '%s' and '%s' in: %.300s", name, where, what, err ? err : "(none)");
    free(err);
}

TEST(mesh_obj_errors)
{
    static const char verts[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    char buf[512];
    snprintf(buf, sizeof buf, "%sf 1 2 5\n", verts);
    bad_obj(t, "range.obj", buf, "range.obj:5:", "bad triangle");
    snprintf(buf, sizeof buf, "%s# comment\nf 1 2 3 9\n", verts);
    bad_obj(t, "range4.obj", buf, "range4.obj:6:", "bad face");
    snprintf(buf, sizeof buf, "%sf -5 1 2\n", verts);
    bad_obj(t, "neg.obj", buf, "neg.obj:5:", "bad triangle");
    snprintf(buf, sizeof buf, "f 1 2 3\n%s", verts);           /* forward reference */
    bad_obj(t, "fwd.obj", buf, "fwd.obj:1:", "bad triangle");
    snprintf(buf, sizeof buf, "%sf 1/1 2/1 3/1\n", verts);     /* no vt defined */
    bad_obj(t, "tex.obj", buf, "tex.obj:5:", "bad triangle");
    snprintf(buf, sizeof buf, "%s\nf 1 2\n", verts);
    bad_obj(t, "few.obj", buf, "few.obj:6:", "too few vertices");
    bad_obj(t, "garbage.obj", "v 1 2 x\n", "garbage.obj:1:", "bad vertex");
    bad_obj(t, "vn.obj", "v 0 0 0\nvn 0 0 0\n", "vn.obj:2:", "zero normal");
    bad_obj(t, "junk.obj", "\x7f\x45LF binary junk \x01\x02\n", "junk.obj", "no polygons");
    bad_obj(t, "empty.obj", "", "empty.obj", "no polygons");
}

/* Every face-index form and negative indices give the same mesh. */
TEST(mesh_obj_index_forms)
{
    static const char head[] =
        "v 0 0 0\nv 1 0 0\nv 1 1 0.2\nv 0 1 0.1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "vn 0 0 1\nvn 0 0.1 1\nvn 0.1 0 1\nvn 0.1 0.1 1\n";
    const char *faces[] = {
        "f 1/1/1 2/2/2 3/3/3 4/4/4\n",
        "f -4/-4/-4 -3/-3/-3 -2/-2/-2 -1/-1/-1\n",
        "f 1/1/1 2/2/2 3/3/3\nf 3/3/3 4/4/4 1/1/1\n",
    };
    char path[PATH_MAX], out[3][PATH_MAX], cmd[3 * PATH_MAX], text[1024];
    char *err = NULL;
    int i;
    for (i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/forms%d.obj", tst_tmpdir(), i);
        snprintf(text, sizeof text, "%s%s", head, faces[i]);
        write_text(path, text);
        snprintf(out[i], sizeof out[i], "%s/forms%d.rtm", tst_tmpdir(), i);
        snprintf(cmd, sizeof cmd, "'%s' obj2mesh '%s' '%s'", tst_raycost(), path, out[i]);
        if (tst_run(cmd, NULL, NULL, &err) != 0)
            FAILF("forms%d.obj: %.200s", i, err ? err : "");
        free(err);
        err = NULL;
    }
    same_body(t, "negative indices", out[0], out[1]);
    {   /* the quad becomes two triangles; uv and normals kept */
        RcErr e;
        RtmMesh *m = oct_mesh_read(out[0], &e);
        long n = 0;
        double nrm[3], uv[2];
        if (!m) { FAILF("forms0.rtm: %s", e.msg); return; }
        oct_mesh_triangles(m, count_tri, &n);
        CHECK_EQ_INT(n, 2);
        CHECK(oct_mesh_vertex(m, 0, NULL, nrm, uv) == 7);
        oct_mesh_free(m);
    }
}

/* ---- oconv of meshes.rad: all five octrees byte for byte -------------- */

/* A scratch copy of the meshes directory; NULL (skipped) if incomplete. */
static const char *mesh_dir(Tst *t)
{
    static char dir[PATH_MAX];
    static const char *files[] = { "meshes.rad", "ball.rtm", "cab.rtm", "land.rtm" };
    char rel[128], to[2 * PATH_MAX];
    size_t i;
    snprintf(dir, sizeof dir, "%s/meshes", tst_tmpdir());
    snprintf(to, sizeof to, "mkdir -p '%s'", dir);
    if (system(to) != 0) return NULL;
    for (i = 0; i < sizeof files / sizeof files[0]; i++) {
        const char *p;
        snprintf(rel, sizeof rel, "meshes/%s", files[i]);
        if (!(p = tst_fixture(rel))) { tst_skip(t, "%s not present", rel); return NULL; }
        snprintf(to, sizeof to, "%s/%s", dir, files[i]);
        if (copy_file(p, to)) { FAILF("cannot copy %s", rel); return NULL; }
    }
    return dir;
}

static int have_command(const char *name)
{
    char cmd[PATH_MAX + 64];
    snprintf(cmd, sizeof cmd, "'%s' %s -h", tst_raycost(), name);
    return tst_run(cmd, NULL, NULL, NULL) == 0;
}

TEST(mesh_oconv_octrees)
{
    static const char *variants[] = { "", "-n 2", "-n 4", "-n 10", "-n 16" };
    static const char *names[] = { "meshes.oct", "meshes.n2.oct", "meshes.n4.oct",
                                   "meshes.n10.oct", "meshes.n16.oct" };
    const char *dir, *ref;
    char cmd[3 * PATH_MAX], out[PATH_MAX], rel[128], *err = NULL;
    size_t i;
    if (!have_command("oconv")) { tst_skip(t, "raycost oconv is not built yet"); return; }
    if (!(dir = mesh_dir(t))) return;
    for (i = 0; i < 5; i++) {
        snprintf(rel, sizeof rel, "meshes/%s", names[i]);
        if (!(ref = tst_fixture(rel))) { tst_note(t, "%s not present, skipped", rel); continue; }
        snprintf(out, sizeof out, "%s/out.%s", dir, names[i]);
        snprintf(cmd, sizeof cmd, "cd '%s' && '%s' oconv -f %s meshes.rad > '%s'", dir,
                 tst_raycost(), variants[i], out);
        if (tst_run(cmd, NULL, NULL, &err) != 0)
            FAILF("oconv -f %s meshes.rad: %.300s", variants[i], err ? err : "");
        else
            same_body(t, rel, ref, out);
        free(err);
        err = NULL;
    }
}

/* ---- rays through the meshes ------------------------------------------ */

typedef struct Ref { double dist; long c, f, k; } Ref;

/* Reference rays: the six input columns to `in`, the four results to *refs. */
static long read_rays(const char *path, const char *in, Ref **refs)
{
    FILE *fp = fopen(path, "r"), *out = fopen(in, "w");
    char line[1024];
    long n = 0, cap = 0;
    Ref *r = NULL;
    if (!fp || !out) { if (fp) fclose(fp); if (out) fclose(out); return -1; }
    while (fgets(line, sizeof line, fp)) {
        double v[7];
        long c, f, k;
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %ld %ld %ld", &v[0], &v[1], &v[2],
                   &v[3], &v[4], &v[5], &v[6], &c, &f, &k) != 10)
            continue;                   /* the column-header line */
        if (n == cap) {
            Ref *nr = realloc(r, (size_t)(cap = cap ? 2*cap : 1024) * sizeof *r);
            if (!nr) break;
            r = nr;
        }
        r[n].dist = v[6]; r[n].c = c; r[n].f = f; r[n].k = k;
        n++;
        {   /* the first six words exactly as written */
            char *p = line;
            int w;
            for (w = 0; w < 6 && p; w++) { p = strchr(p, ' '); if (p) p++; }
            if (p) p[-1] = '\0';
            fprintf(out, "%s\n", line);
        }
    }
    fclose(fp);
    fclose(out);
    *refs = r;
    return n;
}

static void rays_file(Tst *t, const char *kind)
{
    const char *dir, *p;
    char rel[128], in[PATH_MAX], oct[PATH_MAX], cmd[4 * PATH_MAX], *out = NULL, *err = NULL;
    Ref *ref = NULL;
    long n, i, okc = 0, okd = 0, listed = 0;
    size_t len;
    char *q;
    if (!have_command("rays")) { tst_skip(t, "raycost rays is not built yet"); return; }
    if (!(dir = mesh_dir(t))) return;
    snprintf(rel, sizeof rel, "meshes/meshes.%s.ref", kind);
    if (!(p = tst_fixture(rel))) { tst_skip(t, "%s not present", rel); return; }
    snprintf(in, sizeof in, "%s/%s.in", dir, kind);
    if ((n = read_rays(p, in, &ref)) <= 0) { FAILF("%s: cannot read", rel); free(ref); return; }
    if (!(p = tst_fixture("meshes/meshes.oct"))) { tst_skip(t, "meshes.oct not present"); free(ref); return; }
    snprintf(oct, sizeof oct, "%s/meshes.oct", dir);
    copy_file(p, oct);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' rays -t 0 meshes.oct < '%s'", dir,
             tst_raycost(), in);
    if (tst_run(cmd, &out, &len, &err) != 0) {
        FAILF("raycost rays meshes.oct: %.300s", err ? err : "");
        goto done;
    }
    for (i = 0, q = out; i < n && q && *q; i++) {
        double d;
        long c, f, k;
        int oc, od;
        if (sscanf(q, "%lf %ld %ld %ld", &d, &c, &f, &k) != 4) break;
        oc = c == ref[i].c && f == ref[i].f && k == ref[i].k;
        od = (ref[i].dist >= 1e10 || d >= 1e10) ? ((ref[i].dist >= 1e10) == (d >= 1e10))
             : fabs(ref[i].dist - d) <= 1e-4 * fabs(ref[i].dist);
        okc += oc;
        okd += od;
        if ((!oc || !od) && listed++ < 8)
            tst_note(t, "  %s ray %ld: ref %e %ld %ld %ld, got %e %ld %ld %ld", kind, i + 1,
                     ref[i].dist, ref[i].c, ref[i].f, ref[i].k, d, c, f, k);
        q = strchr(q, '\n');
        if (q) q++;
    }
    if (i != n) FAILF("%s: %ld output lines for %ld rays", rel, i, n);
    tst_note(t, "%s: %ld rays, counts agree %.2f %%, dist agrees %.2f %%", rel, n,
             100.0*okc/n, 100.0*okd/n);
    if (okc < 0.999*n || okd < 0.999*n)
        FAILF("%s: below 99.9 %%", rel);
done:
    free(out);
    free(err);
    free(ref);
}

TEST(mesh_rays_random) { rays_file(t, "random"); }
TEST(mesh_rays_view)   { rays_file(t, "view"); }

/* ---- triangulation and materials (mesh.md §1.4, §1.5 worked examples) -- */

/* Run obj2mesh on text (extra options before the file); returns the exit
** status, the mesh read back in *m (NULL on failure). */
static int obj2mesh_text(Tst *t, const char *name, const char *opts, const char *text,
                         RtmMesh **m, char **errout)
{
    char path[PATH_MAX], out[PATH_MAX], cmd[3 * PATH_MAX + 256];
    RcErr e;
    int st;
    snprintf(path, sizeof path, "%s/%s.obj", tst_tmpdir(), name);
    snprintf(out, sizeof out, "%s/%s.rtm", tst_tmpdir(), name);
    if (write_text(path, text)) { FAILF("cannot write %s", path); return -1; }
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' obj2mesh %s %s.obj %s.rtm", tst_tmpdir(),
             tst_raycost(), opts, name, name);
    st = tst_run(cmd, NULL, NULL, errout);
    if (m) *m = st == 0 ? oct_mesh_read(out, &e) : NULL;
    return st;
}

/* Position index (1-based, into pts) of a decoded vertex, by nearest point. */
static int which_point(const double (*pts)[3], int n, const double p[3])
{
    int i, best = 0;
    double bd = 1e300;
    for (i = 0; i < n; i++) {
        double d = fabs(pts[i][0] - p[0]) + fabs(pts[i][1] - p[1]) + fabs(pts[i][2] - p[2]);
        if (d < bd) { bd = d; best = i + 1; }
    }
    return best;
}

typedef struct TriList { const RtmMesh *m; const double (*pts)[3]; int n; int got[16][3]; int ng; } TriList;

static int collect(void *ctx, int32_t id, const int32_t vid[3], int32_t mat)
{
    TriList *l = ctx;
    int k;
    (void)id; (void)mat;
    if (l->ng >= 16) return 1;
    for (k = 0; k < 3; k++) l->got[l->ng][k] = which_point(l->pts, l->n, oct_mesh_pos(l->m, vid[k]));
    l->ng++;
    return 0;
}

/* Is (a b c) among the triangles, as a cyclic rotation? */
static int has_tri(const TriList *l, int a, int b, int c)
{
    int i, r;
    for (i = 0; i < l->ng; i++)
        for (r = 0; r < 3; r++)
            if (l->got[i][r] == a && l->got[i][(r + 1) % 3] == b && l->got[i][(r + 2) % 3] == c)
                return 1;
    return 0;
}

static void check_faces(Tst *t, const char *name, const char *text, const double (*pts)[3],
                        int npts, const int (*want)[3], int nwant)
{
    RtmMesh *m = NULL;
    TriList l;
    char *err = NULL;
    int i;
    if (obj2mesh_text(t, name, "", text, &m, &err) != 0 || !m) {
        FAILF("%s: %.200s", name, err ? err : "cannot read back");
        free(err);
        return;
    }
    memset(&l, 0, sizeof l);
    l.m = m; l.pts = pts; l.n = npts;
    oct_mesh_triangles(m, collect, &l);
    CHECK_EQ_INT(l.ng, nwant);
    for (i = 0; i < nwant; i++)
        if (!has_tri(&l, want[i][0], want[i][1], want[i][2]))
            FAILF("%s: triangle (%d %d %d) missing", name, want[i][0], want[i][1], want[i][2]);
    oct_mesh_free(m);
    free(err);
}

TEST(mesh_obj_triangulation)
{
    static const double quad[4][3] = { {0,0,0}, {1,0,0}, {1,1,0}, {0,1,0} };
    static const int ccw[2][3] = { {4,1,2}, {2,3,4} }, cw[2][3] = { {3,2,1}, {1,4,3} };
    static const double pent[5][3] = { {0,0,0}, {1,0,0}, {2,0,0}, {2,1,0}, {0,1,0} };
    static const int pw[3][3] = { {5,1,2}, {2,3,4}, {4,5,2} };
    check_faces(t, "ccw", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", quad, 4, ccw, 2);
    /* clockwise in the projection: (c,d,a), (a,b,c) of f a b c d = f 4 3 2 1 */
    check_faces(t, "cw", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 4 3 2\n", quad, 4, cw, 2);
    check_faces(t, "pent", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4 5\n",
                pent, 5, pw, 3);
    /* a fully colinear polygon yields nothing: no polygons in mesh */
    CHECK(obj2mesh_text(t, "colin", "", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n",
                        NULL, NULL) != 0);
}

TEST(mesh_obj_materials)
{
    static const char verts[] = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    char mats[PATH_MAX], text[512], *err = NULL;
    RtmMesh *m = NULL;
    int32_t vid[3], mat;
    snprintf(mats, sizeof mats, "%s/mats.rad", tst_tmpdir());
    write_text(mats, "void plastic red 0 0 5 1 0 0 0 0\nvoid plastic blue 0 0 5 0 0 1 0 0\n");
    snprintf(text, sizeof text, "%susemtl blue\nf 1 2 3\nusemtl red\nf 1 3 4\n", verts);
    CHECK_EQ_INT(obj2mesh_text(t, "mat2", "-a mats.rad", text, &m, &err), 0);
    if (m) {
        const RadScene *ms = oct_mesh_materials(m);
        int seen = 0;
        CHECK_EQ_INT(ms->nobj, 2);            /* objects 0..highest used */
        for (int32_t id = 0; id < 2; id++)
            if (oct_mesh_tri(m, id, vid, &mat) == 0) seen |= 1 << mat;
        CHECK_EQ_INT(seen, 3);
        oct_mesh_free(m);
    }
    free(err); err = NULL;
    /* without -a, usemtl has no effect: all void, no materials */
    CHECK_EQ_INT(obj2mesh_text(t, "mat0", "", text, &m, &err), 0);
    if (m) { CHECK_EQ_INT(oct_mesh_materials(m)->nobj, 0); oct_mesh_free(m); }
    free(err); err = NULL;
    /* an undefined name is fatal */
    snprintf(text, sizeof text, "%susemtl green\nf 1 2 3\n", verts);
    CHECK(obj2mesh_text(t, "matu", "-a mats.rad", text, NULL, &err) != 0);
    CHECK(err && strstr(err, "undefined modifier"));
    free(err); err = NULL;
    /* void and non-void triangles mixed: fails at write time, header only */
    snprintf(text, sizeof text, "%susemtl red\nf 1 2 3\nusemtl void\nf 1 3 4\n", verts);
    CHECK(obj2mesh_text(t, "matv", "-a mats.rad", text, NULL, &err) != 0);
    CHECK(err && strstr(err, "bad local triangle material"));
    free(err); err = NULL;
    {
        char out[PATH_MAX];
        size_t n = 0;
        char *s;
        snprintf(out, sizeof out, "%s/matv.rtm", tst_tmpdir());
        s = tst_slurp(out, &n);
        CHECK(s && after_header(s, n) == n);
        free(s);
    }
}

/* A tiny mesh at the default resolution: stock obj2mesh recurses until it
** crashes (mesh.md §2.4 caution); we stop with a message, and a coarser
** -r works. */
TEST(mesh_obj_tiny_fan)
{
    char text[4096];
    size_t n = 0;
    int i;
    char *err = NULL;
    RtmMesh *m = NULL;
    n += (size_t)snprintf(text + n, sizeof text - n, "v 0 0 0\n");
    for (i = 0; i < 20; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "v %.6f %.6f 0\n",
                              0.001*cos(2*M_PI*i/20), 0.001*sin(2*M_PI*i/20));
    for (i = 0; i < 20; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "f 1 %d %d\n", i + 2, (i + 1) % 20 + 2);
    CHECK(obj2mesh_text(t, "fan", "", text, NULL, &err) != 0);
    CHECK(err && strstr(err, "cannot separate"));
    free(err); err = NULL;
    CHECK_EQ_INT(obj2mesh_text(t, "fan", "-r 100", text, &m, &err), 0);
    if (m) { CHECK_EQ_INT(oct_mesh_ntris(m), 20); oct_mesh_free(m); }
    free(err);
}

/* The worked example ray of mesh.md §5.3 through the in-process walk:
** counts 8 2 15, land hit at 10.192668; then what shading gets of it. */
TEST(mesh_walk_worked_example)
{
    const char *dir;
    char oct[PATH_MAX], cwd[PATH_MAX];
    const char *p;
    OctTree *tree = NULL;
    TrcScene *sc = NULL;
    TrcRay r;
    TrcCount c = { 0 };
    TrcMeshSurf ms;
    RcErr err;
    double o[3] = { 4.129045, 7.614006, 8.656843 }, d[3] = { 0.574039, 0.103339, -0.812281 };
    if (!(dir = mesh_dir(t))) return;
    if (!(p = tst_fixture("meshes/meshes.oct"))) { tst_skip(t, "meshes/meshes.oct not present"); return; }
    snprintf(oct, sizeof oct, "%s/meshes.oct", dir);
    if (copy_file(p, oct) || !getcwd(cwd, sizeof cwd)) { FAILF("setup"); return; }
    if (chdir(dir)) { FAILF("chdir %s", dir); return; }
    if (oct_read(&tree, "meshes.oct", 2, NULL, &err) || !(sc = trc_scene_new(tree, &err))) {
        FAILF("meshes.oct: %s", err.msg);
        goto done;
    }
    trc_ray_init(&r, o, d);
    CHECK(trc_trace(sc, &r, &c) == 1);
    CHECK(c.cells == 8 && c.fullcells == 2 && c.tests == 15);
    CHECK(fabs(r.rot - 10.192668) < 1e-5);
    CHECK(r.surf.oct && !strcmp(trc_obj(r.surf)->id, "land"));
    CHECK_EQ_INT(trc_mesh_surface(sc, &r, &ms), 1);
    CHECK(ms.tri >= 0 && ms.mat == NULL && ms.has_uv);     /* no -a: void triangles */
    CHECK(fabs(rc_dot(ms.normal, ms.normal) - 1.0) < 1e-9);
    CHECK(fabs(rc_dot(ms.normal, r.ron)) > 0.8);            /* smooth, near the facet's */
    CHECK(ms.uv[0] > 0.0 && ms.uv[0] < 1.0 && ms.uv[1] > 0.0 && ms.uv[1] < 1.0);
done:
    if (sc) trc_scene_free(sc);
    if (tree) oct_free(tree);
    if (chdir(cwd)) FAILF("chdir back");
}

/* 600 coincident tiny triangles: a set of 511 below mincusize/256 is
** obj2mesh's internal error "set overflow" (mesh.md §2.4), exit 3. */
TEST(mesh_obj_set_overflow)
{
    char *text = malloc(16384), *err = NULL;
    size_t n = 0;
    int i;
    if (!text) { FAILF("out of memory"); return; }
    n += (size_t)snprintf(text + n, 16384 - n, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0.5 0.25 0\n"
                          "v 0.5000001 0.25 0\nv 0.5 0.2500001 0\nf 1 2 3\n");
    for (i = 0; i < 600; i++)
        n += (size_t)snprintf(text + n, 16384 - n, "f 4 5 6\n");
    CHECK_EQ_INT(obj2mesh_text(t, "ovf", "", text, NULL, &err), 3);
    CHECK(err && strstr(err, "set overflow"));
    free(err);
    free(text);
}

/* No file arguments: OBJ from standard input, mesh to standard output. */
TEST(mesh_obj2mesh_stdio)
{
    char cmd[3 * PATH_MAX], *out = NULL;
    const char *p = tst_fixture("meshes/ball.obj");
    size_t n = 0;
    if (!p) { tst_skip(t, "meshes/ball.obj not present"); return; }
    snprintf(cmd, sizeof cmd, "'%s' obj2mesh -n 9 < '%s'", tst_raycost(), p);
    CHECK_EQ_INT(tst_run(cmd, &out, &n, NULL), 0);
    CHECK(out && n > 20 && !strncmp(out, "#?RADIANCE\nobj2mesh -n 9\n", 25));
    if (out && (p = tst_fixture("meshes/ball.rtm"))) {
        char path[PATH_MAX];
        FILE *fp;
        snprintf(path, sizeof path, "%s/stdio.rtm", tst_tmpdir());
        if ((fp = fopen(path, "wb"))) {
            fwrite(out, 1, n, fp);
            fclose(fp);
            same_body(t, "stdin -> stdout", p, path);
        }
    }
    free(out);
}
