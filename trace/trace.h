/*
** trace.h — the public face of the trace/ module: Radiance's octree walk,
** exactly (spec radiance.md §5, §6), with the counters of §5.5; then the
** mini ray tracer of `raycost trace` built on it (views, shading, the
** render loop, images), which calibrate/ and the MPI build use too.
**
** Use:
**     TrcScene *s = trc_scene_new(oct, &err);     // prepares geometry, loads instances
**     TrcRay r;  TrcCount c = {0};
**     trc_ray_init(&r, org, dir);                 // normalises dir as rtrace does
**     if (trc_trace(s, &r, &c)) ... r.rot, r.rop, r.ron, r.hit ...
**
** After trc_scene_new() the scene is read-only: any number of threads may
** trace at once, each with its own TrcRay and TrcCount.  A walk keeps its
** checked set on the stack (about 4 KB per instance nesting level).
*/
#ifndef TRACE_H
#define TRACE_H

#include <stdint.h>
#include <stdio.h>
#include "octree/octree.h"

#define TRC_MAXCSET   1023      /* checked set limit, 2*(OCT_MAXSET+1)-1 */
#define TRC_MAXNEST   16        /* instance-in-instance nesting limit */

/* The tests by the kind of object tested: an intersection costs
** differently for each (a polygon, a sphere, a cone's transform, an
** instance's ray transform and walk).  Mesh triangles and other objects
** are the tests not split here. */
enum { TRC_OT_FACE, TRC_OT_SPHERE, TRC_OT_CONE, TRC_OT_RING, TRC_OT_INSTANCE,
       TRC_NOTESTS };

/* Counters of spec §5.5.  Per ray or per thread: plain adds, no locks. */
typedef struct TrcCount {
    long cells;                 /* leaves entered, empty or full */
    long fullcells;             /* of those, the ones holding objects */
    long tests;                 /* objects left after the checked-set filter */
    long otests[TRC_NOTESTS];   /* of those, tests of each kind (instance:
                                ** instances and meshes entered) */
} TrcCount;

typedef struct TrcScene TrcScene;
typedef struct TrcOct   TrcOct;    /* one octree of the scene (main or instanced) */

/* An object of the scene: the octree it belongs to and its index there.
** oct == NULL means none. */
typedef struct TrcObj {
    const TrcOct *oct;
    int32_t       idx;
} TrcObj;

/* A ray and its best hit so far (Radiance's RAY, the parts the walk needs). */
typedef struct TrcRay {
    double org[3], dir[3];      /* dir unit length (trc_ray_init) */
    double rmax;                /* aft clipping distance, 0 = none */
    /* best hit */
    TrcObj ro;                  /* Radiance's ro: the object whose material
                                ** applies (instance with a modifier, else
                                ** the surface inside); oct NULL = none */
    TrcObj surf;                /* the surface actually hit (innermost) */
    int    aft;                 /* ro is the aft plane (rmax) */
    double rot;                 /* distance, RC_FHUGE if none */
    double rop[3];              /* hit point (world) */
    double ron[3];              /* unit surface normal (world), outward */
    double rod;                 /* -(dir . ron): > 0 seen from the front */
    int32_t robj;               /* index, in the octree being walked, of
                                ** the object that last reported a hit
                                ** (-1 none); a top-level hit's member */
} TrcRay;

/* Build the tracing view of an octree read with oct_read(..., 2, ...):
** prepares every object in the tree (rad_prepare), loads every instance
** octree (recursively, at most TRC_MAXNEST deep) and mesh.  The tree stays
** owned by the caller and must outlive the scene.  NULL with err on failure. */
TrcScene *trc_scene_new(OctTree *oct, RcErr *err);
void      trc_scene_free(TrcScene *s);
const TrcOct *trc_scene_root(const TrcScene *s);

/* The octree and objects behind a TrcOct (for materials, names). */
const OctTree  *trc_oct_tree(const TrcOct *o);
const RadScene *trc_oct_scene(const TrcOct *o);
const RadObj   *trc_obj(TrcObj o);          /* NULL if o.oct == NULL */

/* rtrace's ray setup (spec §5.1): dir normalised with rc_normalize(),
** best hit reset.  Returns the direction's length before (0 = zero ray). */
double trc_ray_init(TrcRay *r, const double org[3], const double dir[3]);

/* Trace r through the scene: 1 if it hit something (r->ro, r->rot ...),
** 0 if not.  Counts go into *cnt (added, not reset). */
int trc_trace(const TrcScene *s, TrcRay *r, TrcCount *cnt);

/* ---- the generic walk, for octrees of other objects (meshes) ----------- */

/* An octree of OctNode words over a cube: the walk needs no more. */
typedef struct TrcTree {
    const OctNode *node;        /* node[0] is the root */
    const int32_t *set;         /* set pool as in OctTree */
    double org[3], size;
} TrcTree;

/* Tests the members ids[0..n-1] (ascending, already filtered by the
** checked set and counted) — Radiance tries them highest first.  Each
** routine that records a new best hit in r sets r->robj to its id. */
typedef void (*TrcSetFn)(void *ctx, TrcRay *r, const int32_t *ids, int n,
                         TrcCount *cnt);

/* §5.2–5.4: enter the cube, walk, filter, confirm.  Returns 1 on a hit
** (r->robj >= 0 and not only the aft plane), else 0. */
int trc_localhit(const TrcTree *t, TrcRay *r, TrcSetFn fn, void *ctx, TrcCount *cnt);

/* ---- pieces, exposed for tests and the tracer --------------------------- */

/* Roots of a t^2 + b t + c, ascending (spec §6.7).  Returns 0, 1 or 2. */
int trc_quadratic(double root[2], double a, double b, double c);

/* Radiance's rayreject (spec §6.1): 1 = reject candidate x at t with
** orientation rodx, 0 = accept.  `x` must be a surface of octree `xo`. */
int trc_reject(const TrcRay *r, TrcObj x, double t, double rodx);

/* Intersect object idx of octree o (any in-tree type); updates r on a new
** best hit and returns 1, else 0.  Instances walk their octree (counting). */
int trc_hit_object(const TrcOct *o, int32_t idx, TrcRay *r, TrcCount *cnt);

/* ---- meshes (mesh.md §5), written in the mesh engineer's file ----------
** Defined weak in trace/meshhook.c as "never hit"; a strong definition
** elsewhere replaces it.  `inst` is the mesh object's record (transform,
** mesh).  Same contract as trc_hit_object: update r (ro = mesh object or
** its material owner, rot, rop, ron, rod) and return 1 on a closer hit. */
int trc_mesh_hit(const TrcOct *o, int32_t idx, const OctInstance *inst,
                 TrcRay *r, TrcCount *cnt);
/* Non-zero once a real mesh intersection is linked in. */
int trc_mesh_supported(void);

/* What shading needs of a mesh hit (mesh.md §4.3), for r after a
** top-level hit on a mesh object (r->surf): the triangle, its embedded
** material (NULL = void: the mesh object's own modifier then applies, if
** any), the normal interpolated from the vertex normals (world, unit;
** r->ron when the vertices have none) and uv.  Re-walks the mesh
** uncounted.  Returns 1, or 0 (out->normal = r->ron) if r->surf is not a
** mesh of the root octree.  Written in trace/mesh.c. */
typedef struct TrcMeshSurf {
    int32_t         tri;        /* triangle ID, -1 if none */
    const RadScene *matscene;   /* the mesh's embedded materials */
    const RadObj   *mat;        /* the triangle's material, NULL if void */
    double          normal[3];
    double          uv[2];
    int             has_uv;
} TrcMeshSurf;
int trc_mesh_surface(const TrcScene *s, const TrcRay *r, TrcMeshSurf *out);

/* ==== the mini ray tracer (view.c, shade.c, render.c, hdr.c) ============ */

/* ---- views (view.c) ---------------------------------------------------- */

enum { TRC_VT_PER = 'v', TRC_VT_PAR = 'l' };

typedef struct TrcView {
    int    type;                    /* TRC_VT_PER or TRC_VT_PAR */
    double vp[3], vdir[3], vup[3];  /* as given (vdir normalised by setup) */
    double vdist;                   /* focal distance (length of -vd) */
    double horiz, vert;             /* degrees (perspective) or size (parallel) */
    double hoff, voff;              /* -vs -vl */
    double vfore, vaft;             /* -vo -va */
    /* derived by trc_view_setup() */
    double hvec[3], vvec[3];        /* image plane spanning vectors */
    double hn2, vn2;                /* their squared lengths */
} TrcView;

void trc_view_default(TrcView *v);
/* Try a view option at argv[0] (argc words left).  Returns the number of
** words consumed, 0 if argv[0] is not a view option, -1 on a bad one. */
int  trc_view_option(TrcView *v, int argc, char **argv, RcErr *err);
/* Read a view file: lines with `VIEW=` or starting with rview/rpict/rvu
** options.  Returns 0, or -1 if unreadable or no view in it. */
int  trc_view_file(TrcView *v, const char *path, RcErr *err);
/* Check the view and compute hvec/vvec (Radiance's setview). */
int  trc_view_setup(TrcView *v, RcErr *err);
/* Radiance's viewaspect(): image height over width. */
double trc_view_aspect(const TrcView *v);
/* rpict's resolution rule with -pa 1: shrink *xres or *yres so pixels
** are square. */
void trc_view_resolution(const TrcView *v, int *xres, int *yres);
/* Ray through image point (x, y) in [0,1]^2 (y up).  Returns 0 if the
** point is outside the view, else 1 with org and unit dir filled. */
int  trc_view_ray(const TrcView *v, double x, double y, double org[3], double dir[3]);
/* The ray of pixel (px, py) of an xres x yres image, py counted from the
** top row (row 0 = top, as written to files). */
int  trc_view_pixel_ray(const TrcView *v, int xres, int yres, int px, int py,
                        double org[3], double dir[3]);
/* Where world point p falls in the image ((x, y) in [0,1]^2 when inside;
** Radiance's viewloc).  0 if p is behind a perspective viewer. */
int  trc_view_locate(const TrcView *v, const double p[3], double *x, double *y);
/* " -vtv -vp ... -vl ..." as Radiance prints a view. */
void trc_view_print(const TrcView *v, RcBuf *b);

/* ---- random numbers (render.c) ----------------------------------------- */

/* A small, fast generator (xoshiro256**); one per pixel, seeded from the
** seed and pixel so results do not depend on the thread count. */
typedef struct TrcRng { uint64_t s[4]; } TrcRng;
void   trc_rng_seed(TrcRng *r, uint64_t seed, uint64_t stream);
double trc_rng_uniform(TrcRng *r);       /* [0, 1) */

/* ---- counters ---------------------------------------------------------- */

enum { TRC_K_PRIMARY, TRC_K_SHADOW, TRC_K_DIFFUSE, TRC_K_SPECULAR,
       TRC_K_TRANSMITTED, TRC_NKINDS };
extern const char *const trc_kind_name[TRC_NKINDS];

typedef struct TrcKindCount {
    int64_t rays, cells, fullcells, tests;
    int64_t otests[TRC_NOTESTS];
} TrcKindCount;
/* One walk's counts c into k (a ray more). */
void trc_kind_add_walk(TrcKindCount *k, const TrcCount *c);

typedef struct TrcCounts {
    TrcKindCount k[TRC_NKINDS];
} TrcCounts;
void trc_counts_add(TrcCounts *into, const TrcCounts *c);
void trc_counts_sub(TrcCounts *from, const TrcCounts *c);
/* All kinds added up; the by_kind JSON object ("by_kind": {...}, no
** newline after) and the text table the policy's commands print (countsout.c). */
void trc_counts_total(const TrcCounts *c, TrcKindCount *all);
void trc_counts_json_by_kind(FILE *fp, const TrcCounts *c);
void trc_counts_text_table(FILE *fp, const TrcCounts *c);

/* ---- shading (shade.c) ------------------------------------------------- */

typedef struct TrcShadeParams {
    int    ab;                      /* -ab: diffuse bounces */
    int    ad;                      /* -ad: rays per diffuse hit */
    int    lr;                      /* -lr: ray depth limit */
    double lw;                      /* weight below which no ray is spawned */
} TrcShadeParams;

/* The walk's scene plus what shading needs: the light sources.  Read-only
** once made, shared by all threads. */
typedef struct TrcStage TrcStage;

TrcStage *trc_stage_new(const TrcScene *ts, const TrcShadeParams *p, RcErr *err);
void      trc_stage_free(TrcStage *st);     /* not the TrcScene */
int       trc_stage_nsources(const TrcStage *st);
/* -dt: Radiance-like source culling (0, the default, tests every source:
** one shadow ray each).  Set before rendering. */
void      trc_stage_set_dt(TrcStage *st, double dt);

/* Per-thread state: the random stream of the current pixel and counters. */
typedef struct TrcShader {
    const TrcStage *st;
    TrcRng    rng;
    TrcCounts cnt;
} TrcShader;

/* Radiance of a primary ray (unit dir). */
void trc_shade_primary(TrcShader *sh, const double org[3], const double dir[3],
                       double col[3]);

/* ---- rendering (render.c) ---------------------------------------------- */

typedef struct TrcRenderParams {
    TrcView view;                   /* set up */
    int     xres, yres;             /* final resolution (after aspect rule) */
    uint64_t seed;
    int     nthreads;               /* 0 = all cores */
    int     quiet;                  /* no progress line */
    float  *cost;                   /* NULL, or xres*yres floats (row 0 = top)
                                    ** the caller owns: trc_render puts each
                                    ** pixel's cells + tests, all its rays, there */
} TrcRenderParams;

typedef struct TrcImage {
    int    xres, yres;
    float *pix;                     /* 3*xres*yres, row 0 = top */
} TrcImage;

typedef struct TrcRenderResult {
    TrcCounts cnt;
    double    wall, cpu;            /* seconds */
    int       nthreads;
} TrcRenderResult;

/* Row y of the image into pix (3 floats a pixel): each pixel's random
** stream seeded from its position, so rows may be shaded anywhere (threads,
** MPI ranks) and the image stays the same. */
void trc_render_row(TrcShader *sh, const TrcRenderParams *p, int y, float *pix);
/* The same, and (cost not NULL) each pixel's cells + tests into cost[x]. */
void trc_render_row_cost(TrcShader *sh, const TrcRenderParams *p, int y, float *pix,
                         float *cost);
int  trc_render(const TrcStage *st, const TrcRenderParams *p, TrcImage *img,
                TrcRenderResult *res, RcErr *err);
void trc_image_free(TrcImage *img);

/* ---- images (hdr.c) ---------------------------------------------------- */

/* Write by extension: .hdr/.pic/.unf (RGBE, run-length encoded unless flat),
** .ppm (P6) or .png (uncompressed), tone-mapped.  `cmdline` goes in the header. */
int  trc_image_write(const TrcImage *img, const char *path, const TrcView *v,
                     const char *cmdline, int flat, RcErr *err);
/* 0 if trc_image_write does not know the file type of path, else non-zero. */
int  trc_image_type_known(const char *path);
int  trc_hdr_write(const TrcImage *img, FILE *fp, const TrcView *v,
                   const char *cmdline, int flat);
int  trc_ppm_write(const TrcImage *img, FILE *fp);
int  trc_png_write(const TrcImage *img, FILE *fp);
void trc_rgbe_from_color(const float c[3], unsigned char rgbe[4]);
void trc_color_from_rgbe(const unsigned char rgbe[4], float c[3]);

/* ==== Radiance's ray policy (rpict and rtrace): options ================= */

/* Whose defaults and behaviour: rpict renders a view with adaptive pixel
** sampling; rtrace traces the rays it is given. */
enum { TRC_RPICT, TRC_RTRACE };

/* The -ai/-ae/-aI/-aE list (ambset.c): surfaces whose modifier -- the
** one their record names, Radiance's ro->omod -- is listed alone compute
** indirect light (include), or are the ones that never do (exclude);
** the others take -av.  Giving the other kind starts a new list. */
enum { TRC_AMB_ALL, TRC_AMB_INCLUDE, TRC_AMB_EXCLUDE };
#define TRC_AMBLIST_MAX  512            /* names, as many as Radiance's list */
#define TRC_AMBLIST_TEXT 16384          /* bytes of names, NULs included */
typedef struct TrcAmbList {
    int     mode;                       /* TRC_AMB_* */
    int     n;                          /* names held */
    int32_t used;                       /* bytes of text used */
    int32_t sorted[TRC_AMBLIST_MAX];    /* offsets into text, in strcmp order */
    char    text[TRC_AMBLIST_TEXT];
} TrcAmbList;

/* -ai NAME, -ae NAME, -aI FILE, -aE FILE at argv[0] (a file's names are
** separated by white space, found as rpict finds it: as given when it
** starts with '/' or '.', else along RAYPATH).  Returns the words
** consumed, 0 if argv[0] is none of them, -1 with err. */
int trc_amblist_option(TrcAmbList *l, int argc, char **argv, RcErr *err);
/* Is name in l's list? */
int trc_amblist_has(const TrcAmbList *l, const char *name);

/* Every rpict/rtrace option that changes which rays are traced, with the
** renderer's default (spec rpict.md §2.3, §11.1).  Options that change no
** ray are accepted by trc_ropts_option() and dropped. */
typedef struct TrcROpts {
    int     renderer;               /* TRC_RPICT or TRC_RTRACE */
    TrcView view;
    int     xres, yres;             /* -x -y (maxima) */
    double  pa;                     /* -pa pixel aspect */
    int     ps;                     /* -ps sample spacing */
    double  pt, pj, pm, pd;         /* -pt -pj -pm -pd */
    double  dt, dc, dj, ds;         /* -dt -dc -dj -ds */
    int     dr, dp, dv;             /* -dr -dp -dv */
    int     ab, ar, ad, as;         /* -ab -ar -ad -as */
    double  aa, av[3];              /* -aa -av */
    int     aw;                     /* -aw */
    int     lr;                     /* -lr (negative: Russian roulette) */
    double  lw;                     /* -lw */
    double  st, ss;                 /* -st -ss */
    int     irrad;                  /* -i */
    int     irrad_point;            /* rtrace -I */
    int     urand;                  /* -u (random, not quasi-random) */
    int     bv;                     /* -bv back faces visible */
    double  me[3], ma[3], mg, ms;   /* -me -ma -mg -ms */
    char    af[1024];               /* -af ambient file, "" = none */
    TrcAmbList amblist;             /* -ai -ae -aI -aE */
    int     zbuf;                   /* -z given: depth joins the -pt test */
    int     nthreads;               /* -t (rtrace -n); rays do not depend on it */
    uint64_t seed;                  /* our random seed (raycost's -s) */
} TrcROpts;

void trc_ropts_default(TrcROpts *o, int renderer);
/* Try the option at argv[0] (argc words left), parsed as the renderer
** parses it.  Returns the words consumed, 0 if argv[0] is not one of the
** renderer's options, -1 on a bad value (err says which). */
int  trc_ropts_option(TrcROpts *o, int argc, char **argv, RcErr *err);
/* After parsing: view set up, resolution adjusted (-pa), limits checked. */
int  trc_ropts_finish(TrcROpts *o, RcErr *err);

/* The octree of a scene file: a .oct read, or scene text built in memory
** as oconv would (default -n 6 -r 16384).  NULL with err. */
OctTree *trc_load_octree(const char *path, RcErr *err);
/* "raycost ARGV..." with each word quoted as a shell would need it, for
** the headers of the files a command writes (cli_trace.c). */
void trc_command_line(RcBuf *b, int argc, char **argv);
/* `raycost trace --mini ...`: the mini tracer's command (cli_trace.c). */
int trc_mini_main(int argc, char **argv);

/* ---- a picture as rpict renders it (rpframe.c) --------------------------- */

typedef struct TrcRPResult {
    TrcCounts cnt;              /* every walk, by kind, start-up included */
    TrcCounts startup;          /* of those, the walks before the first pixel */
    TrcCounts cached;           /* of those, the walks for new ambient records
                                ** (hemispheres of the cache, -aa > 0) */
    int64_t   samples;          /* pixel samples traced */
    int64_t   amb_records;      /* ambient records made */
    int64_t   amb_lookups;      /* ambient cache lookups */
    int64_t   potentials;       /* source samples evaluated by direct() (CPU, no walk) */
    int64_t   potentials_cached;    /* of those, for new ambient records */
    int       nsources;         /* light sources, virtual ones included */
    double    wall, cpu;        /* seconds */
} TrcRPResult;

/* Render o->view at o->xres x o->yres (after trc_ropts_finish) with
** rpict's ray policy: start-up rays, adaptive pixel sampling, direct light
** with source subdivision and culling, the ambient cache, materials as
** Radiance's.  img receives the picture; cost (NULL, or xres*yres floats,
** row 0 = top) the cells plus tests of the walks each traced pixel
** started.  Deterministic for a given o->seed.  0, or -1 with err. */
int trc_rpict_render(const TrcScene *ts, const TrcROpts *o, TrcImage *img, float *cost,
                     TrcRPResult *res, RcErr *err);

/* The same, handing out the frame's ambient cache (free it with
** trc_rpict_cache_free) as the model of a pricing pass. */
typedef struct TrcAmb TrcAmb;
int  trc_rpict_render_keep(const TrcScene *ts, const TrcROpts *o, TrcImage *img,
                           TrcRPResult *res, TrcAmb **cache, RcErr *err);
/* A pricing pass at o's resolution: primary rays and the ambient cache's
** decisions only (no direct, specular or ambient rays, no start-up); new
** records copy the shape of model's nearest one.  res counts the primary
** walks, the pixel samples and the records such a render would make. */
int  trc_rpict_price(const TrcScene *ts, const TrcROpts *o, const TrcAmb *model,
                     TrcRPResult *res, RcErr *err);
void trc_rpict_cache_free(TrcAmb *cache);
/* The pixel samples rpict traces when they do not depend on the picture
** (-ps 1: every pixel, some twice; -z's depth test aside), without a ray;
** -1 when they do depend on it, or out of memory. */
int64_t trc_rpict_samples_fixed(const TrcROpts *o);

/* ==== the cost image (costimg.c) ======================================== */

/* What each pixel's rays cost the walk -- cells entered plus objects
** tested, all ray kinds, a float per pixel, row 0 = top (TrcRenderParams.cost)
** -- false-coloured on a log scale with a legend at the left, like
** Radiance's falsecolor.  The scale, found by trc_cost_scale(): */
typedef struct TrcCostScale {
    double lo, hi;                  /* legend ends, whole decades of cost per
                                    ** pixel; cheaper pixels get lo's colour */
    double sum, max;                /* over all pixels (sum: the image's total) */
    long   zero;                    /* pixels that cost nothing: black */
    int    magnify;                 /* each pixel drawn magnify x magnify */
    int    legend;                  /* legend strip width (output pixels, left) */
    int    width, height;           /* the picture written */
} TrcCostScale;

void trc_cost_scale(const float *cost, int xres, int yres, TrcCostScale *s);
/* Palette position t in [0, 1] (lo .. hi, log) to a colour. */
void trc_cost_palette(double t, unsigned char rgb[3]);
/* The false-colour picture with its legend, s->width x s->height RGB
** bytes, row 0 = top (rc_alloc'ed into *out). */
int  trc_cost_picture(const float *cost, int xres, int yres, const TrcCostScale *s,
                      unsigned char **out, RcErr *err);
/* Find the scale (into *s) and write the picture: .png (8-bit RGB) or
** .hdr/.pic (a Radiance picture of the same colours). */
int  trc_cost_image_write(const float *cost, int xres, int yres, const char *path,
                          const char *cmdline, TrcCostScale *s, RcErr *err);
int  trc_cost_image_fwrite(const float *cost, int xres, int yres, FILE *fp, int hdr,
                           const char *cmdline, TrcCostScale *s, RcErr *err);
int  trc_cost_image_type_known(const char *path);
/* The same when the scale is not wanted (raycost trace's rpict policy). */
int  trc_cost_image_write_file(const float *cost, int xres, int yres, const char *path,
                               RcErr *err);
/* The scale as one JSON object (no newline). */
void trc_cost_scale_json(RcBuf *b, const TrcCostScale *s);
/* An uncompressed PNG of w x h RGB bytes. */
int  trc_png_write_rgb8(const unsigned char *rgb, int w, int h, FILE *fp);

/* ==== rays as rtrace traces them (rtframe.c, rtinput.c) ================== */

/* rtrace's own options, beside TrcROpts (spec rpict.md §11.1). */
typedef struct TrcRTOpts {
    char    inform;                 /* -f?: input 'a' (text), 'f' float, 'd' double */
    int     castonly;               /* no output needs a value (-o of o d c L p N s
                                    ** w m M ~ only): one walk a ray, no start-up */
    int     lim_dist;               /* -ld: the direction's length limits the ray */
    int     xres, yres;             /* -x -y: stop after x*y rays (y if x <= 1) */
} TrcRTOpts;

void trc_rtopts_default(TrcRTOpts *r);
/* An rtrace-only option at argv[0] (-o -f -x -y -ld -h): words consumed, 0
** if not one, -1 on a bad value.  Try it before trc_ropts_option. */
int  trc_rtopts_option(TrcRTOpts *r, int argc, char **argv, RcErr *err);
/* Any rtrace option at argv[0], into rt or o: words consumed, 0 if none,
** -1 on a bad value. */
int  trc_rtrace_option(TrcROpts *o, TrcRTOpts *rt, int argc, char **argv, RcErr *err);
/* After parsing: -I and -i need a value output, as rtrace says. */
int  trc_rtopts_finish(const TrcRTOpts *r, const TrcROpts *o, RcErr *err);
/* The next input ray in format fmt: 1 with org and dir (as read, not
** normalised), 0 at the end, -1 on bad input (*line counts text lines
** or, for binary input, rays). */
int  trc_rt_read(FILE *fp, char fmt, double org[3], double dir[3], long *line,
                 const char *name, RcErr *err);

/* One rtrace process: its start-up rays, then one ambient cache and one
** set of shadow caches shared by every input ray, in input order. */
typedef struct TrcRT TrcRT;

TrcRT *trc_rt_new(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt, RcErr *err);
/* One input ray (dir as read; a zero dir is a flush: no ray).  Returns
** the cells plus tests of the walks it caused. */
double trc_rt_ray(TrcRT *rt, const double org[3], const double dir[3]);
/* The counts so far (samples = input rays traced, start-up included in cnt). */
void   trc_rt_result(const TrcRT *rt, TrcRPResult *res);
/* Closes the ambient file (-af); frees.  0, or -1 with err. */
int    trc_rt_free(TrcRT *rt, RcErr *err);
/* A command's own option at argv[*i] (it may consume more, moving *i):
** 1 taken, 0 not its own, -1 bad (err). */
typedef int (*TrcOwnOptFn)(void *ctx, int argc, char **argv, int *i, RcErr *err);
/* An rtrace command line: rtrace's defaults, the command's own options
** first (own), then rtrace's, one scene; finished as rtrace would.
** 0, or -1 with err (cli_rtrace.c). */
int trc_rtrace_args(TrcROpts *o, TrcRTOpts *rt, const char **scene, int argc, char **argv,
                    TrcOwnOptFn own, void *ctx, RcErr *err);
/* `raycost trace --rtrace ...` (cli_rtrace.c). */
int    trc_rtrace_main(int argc, char **argv);

/* ---- what the renderers' commands share on their command lines (cmdline.c) */

/* The usage printed on stdout when the command line asks for it (--help,
** or -h as the last word: elsewhere -h is an rtrace option); 1 if it did. */
int trc_usage_shown(int argc, char **argv, const char *usage);
/* raycost's own options at argv[*i] that these commands share: --json
** (sets *json), -q (no warnings), -s N (the seed; moves *i past N).
** 1 taken, 0 not one of them, -1 bad (err). */
int trc_common_option(int argc, char **argv, int *i, int *json, uint64_t *seed, RcErr *err);
/* A renderer's command line, not yet finished: its defaults (rt NULL:
** rpict's, else rtrace's), one scene, each option tried as the command's
** own first (own), then as the renderer's.  0, or -1 with err. */
int trc_render_words(TrcROpts *o, TrcRTOpts *rt, const char **scene, int argc, char **argv,
                     TrcOwnOptFn own, void *ctx, RcErr *err);
/* "cmd: file:line: message" on stderr; returns the exit status, 1. */
int trc_command_failed(const char *cmd, const RcErr *err);
/* A render's counts as the commands report them (countsout.c).  JSON:
** the members after the command's own, from ",\n \"rays\": ..." to the
** by_kind object (no newline after), the samples under samples_key.
** Text: the table by kind, the start-up rays (and the samples, when
** samples_name is not NULL), the ambient cache and the time. */
void trc_result_json(FILE *fp, const TrcRPResult *r, const char *samples_key);
void trc_result_text(FILE *fp, const TrcRPResult *r, const char *samples_name);

#endif
