/*
** rpolicy.h — Radiance's ray policy: which rays rpict and rtrace trace
** for a hit, and why (spec rpict.md §2, §4.5–4.7, §7).  Private to trace/:
** rpolicy.c (ray bookkeeping, tracing, counting, shadow rays), rpmat.c
** (what each material spawns), rpdirect.c (the -dt/-dc selection of
** source samples), rpframe.c (a picture or a ray list).
**
** One TrcRP is the state of one render: its ambient cache and shadow
** caches change as it runs, so it is used by one thread.
*/
#ifndef TRACE_RPOLICY_H
#define TRACE_RPOLICY_H

#include "trace/trace.h"
#include "trace/rsource.h"
#include "trace/ambient.h"

/* Ray types, Radiance's bits (§2.1). */
enum {
    RP_PRIMARY = 0x001, RP_RSHADOW = 0x002, RP_REFLECTED = 0x004,
    RP_REFRACTED = 0x008, RP_TRANS = 0x010, RP_RAMBIENT = 0x020,
    RP_RSPECULAR = 0x040, RP_TSHADOW = 0x080, RP_TAMBIENT = 0x100,
    RP_TSPECULAR = 0x200
};
#define RP_SHADOW   (RP_RSHADOW | RP_TSHADOW)
#define RP_AMBIENT  (RP_RAMBIENT | RP_TAMBIENT)
#define RP_SPECULAR (RP_RSPECULAR | RP_TSPECULAR)

/* One ray of the policy: the walk's ray plus Radiance's bookkeeping. */
typedef struct RpRay {
    TrcRay  w;                  /* the walk: org, dir, best hit */
    const struct RpRay *parent;
    int     rtype, crtype;      /* own type; OR over the ancestors */
    int     rlvl;               /* reflection level (-lr) */
    double  rweight;            /* Radiance's rweight (-lw) */
    double  coef[3];            /* what the parent multiplies this ray by */
    double  col[3];             /* the ray's radiance, as shading adds it */
    double  mcol[3];            /* of which its mirror (pure reflection) part */
    double  rxt, rmt;           /* effective lengths: through transparent
                                ** surfaces, and along the mirror reflection */
    int     rsrc;               /* source aimed at (shadow rays), -1 */
    double  cext[3];            /* extinction coefficients of the medium it
                                ** travels (-me, or a dielectric's inside) */
} RpRay;

typedef struct TrcRP {
    const TrcScene *ts;
    const TrcOct   *root;
    const RadScene *sc;         /* the root octree's objects */
    TrcROpts        o;
    TrcRSources    *src;
    TrcAmb         *amb;
    TrcRng          rng;
    TrcCounts       cnt;        /* every walk, by kind */
    int64_t         npot, npot_amb; /* source samples whose potential direct()
                                ** computed (no walk, but CPU), and of those
                                ** the ones for cached hemispheres */
    TrcCounts       cnt_amb;    /* of those, the walks made for a cached
                                ** hemisphere (they follow the records) */
    double          cube_org[3], cube_size;
    double          lummax;     /* brightest source, for tone in images */
    int64_t         ncall;      /* walks, for the --max-cpu check */
    struct RpDirState *dstate;  /* rpdirect.c's buffers and statistics */
    double          pixcost_acc;    /* cells + tests since the pixel began */
    int             price;      /* pricing pass: primary rays and cache
                                ** decisions only (trc_rpict_price) */
} TrcRP;

/* rpolicy.c */
/* Radiance's rayorigin (§2.2–2.3): set r up as a child of parent (NULL:
** a top-level ray) of type `type` with coefficient coef (NULL: weight
** unchanged).  Returns 1 if the ray may be traced, 0 if refused. */
int  rp_origin(TrcRP *rp, RpRay *r, int type, const RpRay *parent, const double coef[3]);
/* Radiance's raytrace: one walk from r->w.org along r->w.dir, then
** shading of what it hit (or a distant source) into r->col, less what
** the medium absorbed on the way (rp_absorb). */
void rp_trace(TrcRP *rp, RpRay *r);
/* What a medium of extinction cext lets through over len, per channel
** (1 without a medium; 0 over RC_FHUGE, a miss or a distant source, in
** one): Radiance's path extinction. */
void rp_absorb(const double cext[3], double len, double f[3]);
/* One walk, counted by r's kind; 1 on a hit. */
int  rp_walk(TrcRP *rp, RpRay *r);
/* Radiance's raydistance: the effective length of a traced ray, the
** mirrored one if the mirror part is over half its value, else the one
** through transparent surfaces (the plain hit distance on opaque ones).
** Ambient samples place their hit points with it (record radii), and
** rpict's -z depths are it. */
double rp_distance(const RpRay *r);
/* Continue r straight through the surface it hit (raytrans): one TRANS
** ray, its value added to r->col. */
void rp_pass(TrcRP *rp, RpRay *r);
/* A shadow test of a direct() sample from org (parent's hit point, or
** any point with parent NULL): 2 if the first walk finds the source (or
** nothing), so the sample's potential stands; 1 if a continuation
** through transparent surfaces or relays reaches it, with col = what
** arrives; 0 if blocked (*blocker = the surface first hit). */
int  rp_shadow(TrcRP *rp, const RpRay *parent, const double org[3], int type, int src,
               const double dir[3], double col[3], TrcObj *blocker);
/* The material of the object r hit (after aliases), NULL for void. */
const RadObj *rp_material(const TrcRP *rp, RpRay *r, int32_t *midx);

/* rpmat.c: shade r's hit with material m (index midx) into r->col. */
void rp_shade(TrcRP *rp, RpRay *r, const RadObj *m, int32_t midx);
/* The value of a light-source material for r, by §4.7's rules. */
void rp_light(TrcRP *rp, RpRay *r, const RadObj *m, int32_t midx);

/* rpdirect.c: the direct calculation at r's hit. `coef(ctx, dir, dom,
** out)` is the material's coefficient for light arriving along dir from
** a solid angle dom. */
typedef void (*RpCoefFn)(void *ctx, const double dir[3], double dom, double out[3]);
void rp_direct(TrcRP *rp, RpRay *r, RpCoefFn coef, void *ctx);
int  rp_direct_init(TrcRP *rp);     /* after rp->src is made; -1 out of memory */
void rp_direct_free(TrcRP *rp);

/* rpamb.c: ambient from one side of r's hit (Radiance's multambient);
** back != 0 for the far side (diffuse transmission), n then pointing there. */
void rp_ambient(TrcRP *rp, RpRay *r, const double coef[3], const double n[3], int back);
/* ambnotify.c: is modifier mod of octree oct in rpict's -ai/-ae list
** (listed by name, and known to the list)?  0 for RAD_VOID. */
int  rp_amb_listed(const TrcRP *rp, const TrcOct *oct, int32_t mod);

/* rpdraw.c: rpict's small-source touch-up (§3.7) for an xres x yres
** picture.  rp_draw_new lists the sources narrower than -ps pixels (NULL
** when there are none, -dv- or -pd: nothing to do, or out of memory,
** which only loses the touch-up); rp_draw_bar traces its shadow rays for
** the rows ylo..yhi (bottom-up numbering) of img (3 floats a pixel, row
** 0 = top) and blends what they see into those pixels. */
typedef struct RpDraw RpDraw;
RpDraw *rp_draw_new(TrcRP *rp, int xres, int yres);
void    rp_draw_bar(RpDraw *d, float *img, int ylo, int yhi);
void    rp_draw_free(RpDraw *d);

/* rpframe.c: a render's state made (start-up rays traced: shadow-cache
** seeds, virtual-source pretest; the ambient cache opened) and freed;
** shared by rpict's frame and rtrace's ray list (rtframe.c). */
int  rp_setup(TrcRP *rp, const TrcScene *ts, const TrcROpts *o, RcErr *err);
void rp_teardown(TrcRP *rp);
/* The first part of rp_setup: rp cleared, then the scene, its octree's
** cube, the options and the seeded random numbers; nothing traced or
** allocated (all rtrace's cast-only mode needs). */
void rp_scene_init(TrcRP *rp, const TrcScene *ts, const TrcROpts *o);

static inline double rp_smax(const double c[3])
{ return c[0] > c[1] ? (c[0] > c[2] ? c[0] : c[2]) : (c[1] > c[2] ? c[1] : c[2]); }
static inline double rp_lum(const double c[3])
{ return 0.265074126*c[0] + 0.670114631*c[1] + 0.064811243*c[2]; }
static inline double rp_mean(const double c[3])
{ return (c[0] + c[1] + c[2]) / 3.0; }

#endif
