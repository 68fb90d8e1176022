/*
** estimate.h — the paper's cost estimate (Reinhard, Kok & Jansen 1996,
** section 2, eqs 4–8) computed from an octree alone.  Public face of the
** estimate/ module.
**
** The core takes an OctTree and one bounding box per object; it does not
** care whether the tree was built in memory, read from a .oct or put
** together by hand in a test.  The pieces of each formula are exposed as
** small accumulators so each can be checked on its own.
*/
#ifndef ESTIMATE_H
#define ESTIMATE_H

#include <stdio.h>
#include "rad/rc.h"
#include "octree/octree.h"

/* ---- eq 4: weighted average depth D̄ = Σ h 4^-h / Σ 4^-h ------------- */
typedef struct EstDepth {
    double w;               /* Σ 4^-h, leaves in walk order */
    double hw;              /* Σ h 4^-h */
} EstDepth;
void   est_depth_add(EstDepth *d, int h);
double est_depth_avg(const EstDepth *d);    /* 0 if no leaves */

/* ---- eq 6: weighted mean blocking factor p̄ ----------------------------
** The formula weighs by 8^-h (cell volume); the text says "surface",
** which would be 4^-h.  Both are kept. */
typedef struct EstMean {
    double w8, pw8;         /* Σ 8^-h, Σ p 8^-h */
    double w4, pw4;         /* Σ 4^-h, Σ p 4^-h */
} EstMean;
void   est_mean_add(EstMean *m, int h, double p);
double est_mean_avg8(const EstMean *m);     /* eq 6 as written */
double est_mean_avg4(const EstMean *m);     /* 4^-h reading */

/* ---- eq 7: traversal cost Ct ------------------------------------------
** With N = 2^D̄ (not an integer in general) and F = floor(N):
**   Ct = Σ_{i=1..F} i p (1-p)^(i-1)  +  N (N - F) p (1-p)^(N-F)  +  N (1-p)^N
** exactly as printed, middle term included. */
typedef struct EstCt {
    double n;               /* N = 2^D̄ */
    double sum, mid, tail;  /* the three terms */
    double ct;              /* their sum, left to right */
} EstCt;
#define EST_CT_MAXN 1e8     /* floor(N) beyond this: refused unless the terms underflow */
int est_ct(double dbar, double p, EstCt *out, RcErr *err);

/* ---- eq 5: blocking factor of one leaf ---------------------------------
** An axis-aligned box; lo > hi on any axis means "no box". */
typedef struct EstBox {
    double lo[3], hi[3];
} EstBox;
void est_box_empty(EstBox *b);
int  est_box_is_empty(const EstBox *b);

/* A 2-d rectangle on one cell face. */
typedef struct EstRect {
    double x0, y0, x1, y1;
} EstRect;

/* Scratch memory reused from leaf to leaf (the sweep's arrays). */
typedef struct EstScratch {
    void  *mem;
    size_t cap;
    EstRect *rect;          /* per-leaf projections */
    size_t caprect;
    EstBox  *box;           /* per-leaf clipped boxes */
    size_t capbox;
    EstRect *proj;          /* their projections on one face */
    size_t capproj;
} EstScratch;
void est_scratch_free(EstScratch *s);

/* Exact area of the union of n rectangles: a sweep over x with a
** segment tree over the compressed y coordinates, O(n log n); up to 16
** rectangles a slab-by-slab merge that is quicker at that size.
** Returns -1 only when out of memory. */
int est_union_area(const EstRect *r, int n, EstScratch *s, double *area, RcErr *err);
/* The sweep alone, whatever n (for tests and comparisons). */
int est_union_area_sweep(const EstRect *r, int n, EstScratch *s, double *area, RcErr *err);

/* The paper's algorithm: a list of boxes and signed overlaps,
** inclusion–exclusion.  Exact too, but the list can grow as 2^n with
** overlapping boxes, so it refuses more than maxn rectangles or a list
** longer than maxlist entries (-1 with err). */
#define EST_PAPER_MAXN     64
#define EST_PAPER_MAXLIST  (1L << 20)
int est_union_area_paper(const EstRect *r, int n, long maxlist, double *area, RcErr *err);

/* p_i of eq 5 for a cell (org, size) holding the given boxes: each box
** clipped to the cell, projected on the three faces, p = (Ax+Ay+Az)/(3 s²).
** paper > 0 uses the paper's list algorithm for the union areas, with
** that many list entries at most; 0 uses the sweep. */
int est_block_boxes(const EstBox *boxes, int n, const double org[3], double size,
                    long paper, EstScratch *s, double *p, RcErr *err);

/* ---- object boxes and surfaces (bbox.c, surface.c) -------------------- */

/* The bounding box of object i per the rules: polygon vertices;
** sphere/bubble centre ± r; cone family the exact box of the end disks;
** ring its outer disk; instance/mesh the instanced cube's 8 corners through
** the transform.  Other or rejected objects: an empty box.  Returns 0 or
** -1 (err) when an instance file cannot be loaded. */
int est_object_box(OctTree *t, int32_t i, EstBox *b, RcErr *err);
/* Boxes of all t->scene objects (rc_alloc'ed array of t->scene->nobj). */
int est_object_boxes(OctTree *t, EstBox **out, RcErr *err);

/* The surface reading (--blocking=area): the contribution of object i to
** a cell's p: c·A/(6 s²), A the area of the object's surface inside the
** cell, c = 2 for flat surfaces (both sides), 1 for curved ones (a line
** crosses them twice); instance/mesh: the clipped box's surface.  So a
** box gives the same p as eq 5.  See surface.c. */
double est_object_surface_p(OctTree *t, int32_t i, const EstBox *box,
                            const double org[3], double size);
/* The same in two steps, so a walk touches each object once: what the
** object is and its whole surface (c·A), then its share in a cell. */
enum { EST_S_NONE, EST_S_POLYGON, EST_S_SPHERE, EST_S_CONE, EST_S_RING, EST_S_BOX };
typedef struct EstSurf {
    double full;            /* c·A of the whole object */
    int    kind;            /* EST_S_* */
} EstSurf;
int    est_object_surface(const OctTree *t, int32_t i, EstSurf *sf);   /* after rad_prepare */
/* The sample tables, made once; call before using est_surface_p from threads. */
void   est_surface_init(void);
double est_surface_p(const OctTree *t, int32_t i, const EstSurf *sf, const EstBox *box,
                     const double org[3], double size);

/* ---- the machine constants of eq 8 ------------------------------------ */
typedef struct EstMachine {
    double alpha, beta;     /* seconds per cell, seconds per test */
    int    have;            /* 1 if from a calibration file */
    char   source[512];     /* its path, or "none" */
} EstMachine;
/* Read α and β from a calibration file (path NULL: the default place,
** $RAYCOST_CALIB, $XDG_CONFIG_HOME/raycost/calib.json or
** ~/.config/raycost/calib.json, the file calibrate/ writes).  Returns 1
** if loaded, 0 if there is none (have = 0, "none"), -1 if damaged. */
int est_load_calibration(const char *path, EstMachine *m, RcErr *err);
/* That default place. */
void est_calibration_path(char *buf, size_t n);

/* ---- the whole estimate ------------------------------------------------ */
enum { EST_BLOCK_BOX, EST_BLOCK_AREA, EST_BLOCK_PAPER };
enum { EST_M_BOX, EST_M_SURFACE, EST_M_PAPER, EST_NMETH };

typedef struct EstOptions {
    int  blocking;          /* EST_BLOCK_*: which p drives Ct */
    int  surface;           /* also compute the surface reading (default 1) */
    long paper_maxlist;     /* guard of the paper algorithm */
} EstOptions;
void est_options_default(EstOptions *o);

/* Room for a ray-count model (issue 7): rays a render spawns. */
typedef struct EstRays {
    int    have;
    double rays;            /* predicted rays of the render */
    char   what[256];       /* how they were predicted */
} EstRays;

typedef struct EstVariant {
    int    have;
    double p8, p4;          /* p̄ with 8^-h and 4^-h weights */
    EstCt  ct8, ct4;        /* Ct with either p̄ */
} EstVariant;

typedef struct EstResult {
    int32_t objects;        /* objects in the scene (or the file's count) */
    int32_t in_tree;        /* objects found in at least one leaf */
    long    leaves, full, empty;
    long    hist[OCT_MAXDEPTH + 1];
    int     maxdepth;
    double  sum_n;          /* Σ n_i over leaves */
    double  sum_nw4;        /* Σ n_i 4^-h_i: m̄ weighted as eq 4 weighs leaves */
    double  m4;             /* that mean, Σ n 4^-h / Σ 4^-h (docs/study: predicts best) */
    double  mct4;           /* m̄₄ · Ct with 4^-h weights */
    EstDepth depth;
    double  dbar;           /* eq 4 */
    EstVariant var[EST_NMETH];
    int     method;         /* EST_M_* used for the headline figures */
    double  p8, p4;         /* headline p̄ (eq 6 as written) and 4^-h */
    EstCt   ct;             /* headline Ct, eq 7 */
    double  m_all;          /* m̄ over all leaves */
    double  m_full;         /* m̄ over full leaves */
    double  mct;            /* m̄Ct: tests per ray */
    EstMachine machine;
    double  cray;           /* αCt + βm̄Ct (α = β = 1 when uncalibrated) */
    EstRays rays;
    double  seconds;        /* wall time of the estimate itself */
    double  cpu_seconds;    /* its CPU time (a fairer figure on a busy machine) */
    double  read_seconds;   /* reading/building the tree (set by the caller) */
    double  cube_org[3], cube_size;
    char    source[512];    /* what was estimated */
    const char *model;      /* --model NAME, or NULL */
} EstResult;

/* Estimate tree t using boxes[0..nbox-1] (one per object index).  If
** t->scene is set, the surface reading is computed as well (when asked).
** Validates the tree (references in range, no shared nodes). */
int est_run_boxes(OctTree *t, const EstBox *boxes, int32_t nbox,
                  const EstOptions *o, EstResult *r, RcErr *err);
/* Estimate tree t whose objects are in t->scene (boxes computed here). */
int est_run(OctTree *t, const EstOptions *o, EstResult *r, RcErr *err);
/* Fill machine-dependent figures (Cray) once r->machine is set. */
void est_apply_machine(EstResult *r);

/* ---- reports ------------------------------------------------------------ */
void est_report_text(FILE *fp, const EstResult *r);
/* One JSON object (keys listed in docs and issue 5) and a newline. */
void est_report_json(RcBuf *b, const EstResult *r);

/* ---- ray-count model (raymodel.c, issue 7) ------------------------------ */

/* Ray kinds, in the order `raycost trace` reports them. */
enum { EST_K_PRIMARY, EST_K_SHADOW, EST_K_DIFFUSE, EST_K_SPECULAR,
       EST_K_TRANSMITTED, EST_NKINDS };
/* Material classes of the area-weighted model. */
enum { EST_RC_DIFFUSE, EST_RC_SPECULAR, EST_RC_TRANSMIT, EST_RC_LIGHT, EST_NRC };

/* The render whose rays are predicted (raycost trace's options). */
typedef struct EstRender {
    int    xres, yres;          /* image size after the aspect rule */
    int    ab, ad, lr;
    double lw;
    double hit_primary;         /* > 0: measured hit probabilities (a probe) */
    double hit_secondary;       /*      instead of the paper's miss term */
} EstRender;

typedef struct EstRayPred {
    double rays[EST_NKINDS];    /* predicted rays by kind */
    double total;
    double phit_primary;        /* probability a primary ray hits a surface */
    double phit;                /* the same for secondary rays */
    int    nsources;            /* light sources found */
    double shadow_per_hit;      /* shadow rays per diffuse hit */
    double frac[EST_NRC];       /* area fractions by material class */
    int    probed;              /* 1 if a probe drove the figures */
} EstRayPred;

/* A probe: a few rays of the render actually traced (calibrate/predict.c
** makes one), telling what fraction hit and what they hit: the surface's
** scene and material, the hit point and the normal facing the ray. */
typedef struct EstProbeHit {
    const RadScene *sc;
    int32_t mat;
    double  p[3], n[3];
} EstProbeHit;
typedef struct EstProbe {
    int nprimary, nprimary_hit;     /* primary probe rays, and hits */
    EstProbeHit *primary;           /* nprimary_hit of them */
    int nsecondary, nsecondary_hit; /* one diffuse ray per primary hit */
    EstProbeHit *secondary;
    int nspecular, nspecular_hit;   /* the mirror / straight-through ray of
                                    ** each primary hit that spawns one */
    EstProbeHit *specular;
    /* measured walk counts of the probe rays, by kind (EST_K_*; shadow:
    ** one ray from each primary hit to a random light source) */
    double nrays[EST_NKINDS], cells[EST_NKINDS], tests[EST_NKINDS];
    /* shadow rays from the diffuse probe hits, apart from those above */
    double shadow2_rays, shadow2_cells, shadow2_tests;
} EstProbe;

/* The light sources the tracer will find (light, illum, spotlight, glow
** with a radius; spheres, polygons, rings, distant sources).  rc_free(*out). */
typedef struct EstLight {
    int    shape;               /* 0 sphere, 1 flat (polygon/ring), 2 distant */
    double c[3], n[3], r;       /* centre, normal (flat) or direction (distant), radius */
    double maxrad;              /* glow reach (0 = unlimited) */
    double spotdir[3], spotcos; /* spotlight cone (spotcos < -1: none) */
} EstLight;
/* Would the tracer send a shadow ray to l from point p with normal n? */
int est_light_sees(const EstLight *l, const double p[3], const double n[3]);
int est_light_points(const OctTree *t, EstLight **out, int *n, RcErr *err);

/* Predict the rays of a `raycost trace` render of tree t (objects loaded)
** whose estimate is r.  With a probe (may be NULL) the hit probabilities
** and the material mix of the hits come from it; without, from the
** paper's miss term and the surface areas. */
int est_ray_model(OctTree *t, const EstResult *r, const EstRender *p, const EstProbe *probe,
                  EstRayPred *out, RcErr *err);

/* ---- rad's control files (rif*.c, issue 17) -----------------------------
** A .rif turned into the commands `rad -n` would run, in its order and
** printed as it prints them: oconv (and mkillum) when the octree is out of
** date, one rpict per view (an overture run first when it fills an
** ambient file), pfilt, file removals.  Only the rpict runs are priced. */
enum { EST_RIF_OCONV, EST_RIF_MKILLUM, EST_RIF_MKPMAP, EST_RIF_RPICT,
       EST_RIF_PFILT, EST_RIF_FILE };           /* step kinds; FILE = rm, mv, touch */
enum { EST_RIF_CUBE_NONE, EST_RIF_CUBE_OCTREE, EST_RIF_CUBE_SCENE };

typedef struct EstRifRun {
    char   name[64];        /* "overture", or the view's name */
    char   view[64];        /* the view's name (rad's picture suffix) */
    int    overture;        /* 1: the 64x64 -ps 1 pass that fills AMBFILE */
    int    resume;          /* 1: rpict -ro, continuing an existing raw file */
    int    argc;
    char **argv;            /* rpict's arguments as rad passes them (shell
                            ** words): -t/-e, view, -x -y [-pa], options,
                            ** pixel options; no program, octree or redirection */
} EstRifRun;

typedef struct EstRifStep {
    int   kind;             /* EST_RIF_* */
    int   run;              /* index in runs for rpict steps, else -1 */
    char *command;          /* as rad -n prints it, without its leading tab */
} EstRifStep;

typedef struct EstRif {
    EstRifRun  *run;
    int         nrun;
    EstRifStep *step;       /* every command, runs included, in rad's order */
    int         nstep;
    int         nstep_early;    /* of which rad prints these before the variables */
    char       *vars;       /* the variables as `rad -e` prints them */
    char       *octree;     /* the octree rpict reads */
    char       *rpict;      /* the renderer's name (rpict= may change it) */
    int         cube_from;  /* EST_RIF_CUBE_*: where the octree cube came from */
    double      cube_org[3], cube_size;
    RcArena    *arena;      /* owns everything above */
} EstRif;

typedef struct EstRifOptions {
    int          nset;      /* extra VAR=value assignments, after the file's, */
    char *const *set;       /* as rad takes them on its command line */
    RadOptions   ro;        /* for reading scene files when their box is needed */
    const char  *view;      /* rad -v: only this view (a number, a name in the
                            ** file, a standard view, or view options); NULL: all */
} EstRifOptions;

/* Read the control file at `path` (NULL options: none) and plan rad's
** run.  Relative names in it are taken from the current directory, as
** rad takes them; file dates decide what is out of date, as in rad.
** Nothing is written.  Returns 0, or -1 with err (file:line of the
** assignment at fault); *out is then empty.  Free with est_rif_free. */
int  est_rif_read(const char *path, const EstRifOptions *o, EstRif *out, RcErr *err);
void est_rif_free(EstRif *r);
/* What `rad -n [-e]` prints for it (vars: with the variables first). */
void est_rif_print(const EstRif *r, int vars, RcBuf *b);

int cmd_rif_main(int argc, char **argv);

int cmd_estimate_main(int argc, char **argv);

#endif
