/*
** ambint.h — internals of the ambient calculation (ambient.c, ambhemi.c,
** ambradii.c, ambcache.c): the cache records and their octree, one
** hemisphere in progress, and the calls between those files.  Private to
** the ambient files; everyone else uses trace/ambient.h.
*/
#ifndef TRACE_AMBINT_H
#define TRACE_AMBINT_H

#include "trace/ambient.h"

#define AMB_AVGREFL   0.5       /* reflectance assumed for cached values */
#define AMB_MINADIV   7         /* least divisions of a cached hemisphere */
#define AMB_MINSDIST  0.2       /* least sample spacing, in divisions */
#define AMB_MAXAD     (1 << 20) /* our -ad limit: 1024^2 samples at most */
#define AMB_LOTSIZE   512       /* positions kept for trading (ambjitter.c) */
#define AMB_MAXDEPTH  256       /* hemispheres nested at most (-ab beyond
                                ** this could never finish anyway) */

/* One cache record.  Position, weight and radii are floats as in
** Radiance's records: the lookup's boundary cases depend on it (a point
** at exactly aa*r from a record is outside it). */
typedef struct AmbRec {
    float   pos[3];
    double  ndir[3];            /* oriented unperturbed normal */
    double  udir[3];            /* first axis; the second is ndir x udir */
    int     lvl;                /* hemisphere depth it was made at */
    float   weight;             /* W of spec §5.3 */
    float   rad[2];             /* rad[0] <= rad[1], along udir, vdir */
    float   gpos[2];            /* value gradient over position (u, v) */
    float   gdir[2];            /* value gradient over rotation (u, v) */
    uint32_t corral;            /* light-leak direction flags, 32 sectors */
    float   val[3];             /* the irradiance estimate (mean radiance) */
    int32_t next;               /* next record of the node's list, -1 */
} AmbRec;

/* A node of the record octree: its list (sorted by level, then by
** decreasing weight) and the first of its 8 children, or -1. */
typedef struct AmbNode {
    int32_t alist;
    int32_t kid;
} AmbNode;

struct TrcAmb {
    /* options */
    int     ab, ad, as, aw;
    double  aa, av[3], lw;
    double  cube_org[3], cube_size;
    double  minarad, maxarad;
    /* state */
    int     depth;              /* hemispheres on the call stack */
    AmbRec *rec;   size_t nrec, caprec;
    AmbNode *node; size_t nnode, capnode;   /* node[0] is the trunk */
    double  avsum;              /* sum of log(lum(val)) for -aw */
    long    navsum;
    int     oom;                /* memory ran out once: sticky */
    int     ar;                 /* -ar, for an ambient file's header */
    char    af[1024];           /* -af, "" = none */
    int     append;             /* write new records to af at close */
    size_t  nloaded;            /* rec[0..nloaded-1] came from af */
    const TrcAmb *model;        /* pricing: new records copy this cache's */
    TrcAmbStats st;
    /* where samples fall in their cells (ambjitter.c) */
    uint16_t *urperm;           /* rpict's quasi-random table; NULL: -u+ */
    float   lot[AMB_LOTSIZE][2];    /* positions kept for trading */
    int     gterm[5];           /* ends of the lot's corner classes, fill */
    TrcRng  lotrng;
};

/* A sample cell of a hemisphere. */
typedef struct AmbSamp {
    double p[3];                /* first hit point (distance clamped) */
    double d;                   /* reciprocal of the closest hit distance */
    double v[3];                /* the cell's value (coefficient applied) */
} AmbSamp;

/* One hemisphere in progress. */
typedef struct AmbHemi {
    TrcAmb     *a;
    TrcRng     *rng;
    TrcAmbRayFn fn;
    void       *ctx;
    const double *org;          /* the point sampled */
    double  rweight;            /* the weight of the ray at org */
    int     back;               /* TAMBIENT rays, else RAMBIENT */
    int     cached;             /* -aa > 0: coefficient 0.5 to rayorigin */
    unsigned key;               /* the hemisphere's quasi-random key */
    int     ns;                 /* divisions per axis */
    int     sampok;             /* cells traced; negative = some refused */
    double  acoef[3];           /* per-cell coefficient, c/N^2 */
    double  acol[3];            /* running sum of the cells' values */
    double  onrm[3], ux[3], uy[3];
    AmbSamp *sa;                /* ns*ns cells, row i at sa + i*ns */
} AmbHemi;

/* ambhemi.c: sample the hemisphere about onrm at org for coefficient c
** and weight wt (Radiance's samp_hemi).  Returns 0 when nothing could be
** sampled (h->sa freed), else 1 with h filled (the caller frees h->sa
** with amb_hemi_free); h->sampok < 0 marks refused samples. */
int  amb_hemi_sample(AmbHemi *h, const double c[3], double wt);
void amb_hemi_free(AmbHemi *h);

/* ambjitter.c: the quasi-random table (quasi != 0: rpict's -u-) and the
** trade lot, 0 or -1 out of memory; a hemisphere's key; the position in
** [0,1)^2 of the n-th sample of a cell (n > 0: super-samples); and a
** position traded in for one too close to a neighbour's. */
int      amb_jitter_init(TrcAmb *a, int quasi, uint64_t seed);
unsigned amb_jitter_key(const TrcAmb *a, TrcRng *rng);
void     amb_cell_position(const TrcAmb *a, TrcRng *rng, unsigned key, int cell, int n,
                           double ss[2]);
void     amb_trade_position(TrcAmb *a, double ss[2]);

/* ambradii.c: what a record needs from a fully sampled hemisphere of
** weight wt: axes uv, radii ra, gradients pg and dg, leak flags.  The
** sample values are normalised in place.  Returns 1, or 0 if no radii
** can be had (too few divisions or refused samples). */
typedef struct AmbShape {
    double   uv[2][3];
    double   ra[2], pg[2], dg[2];
    uint32_t corral;
} AmbShape;
int  amb_record_shape(AmbHemi *h, double wt, AmbShape *out);

/* ambcache.c */
/* Weighted sum of the records around p (normal n, oriented) into acol;
** returns the weight sum (spec §5.4). */
double amb_cache_lookup(TrcAmb *a, const double p[3], const double n[3],
                        double rweight, int al, TrcAmbLeakFn leak,
                        void *ctx, double acol[3]);
/* Store rec (copied) in the octree.  0, or -1 when out of memory. */
int  amb_cache_insert(TrcAmb *a, const AmbRec *rec);
/* The node pool with the empty trunk.  0, or -1 when out of memory. */
int  amb_cache_init(TrcAmb *a);

/* ambfile.c: Radiance's direction codes; load the records of an
** ambient file (a missing file is empty); append the records made since
** to it.  0, or -1 with err. */
int32_t amb_dir_encode(const double v[3]);
void    amb_dir_decode(double v[3], int32_t code);
int     amb_file_load(TrcAmb *a, const char *path, RcErr *err);
int     amb_file_append(const TrcAmb *a, const char *path, RcErr *err);

/* ambprice.c: a new record at p shaped as the model's nearest one, no
** rays; 1 with its value in val, 0 if it could not be stored. */
int     amb_price_record(TrcAmb *a, const double p[3], const double n[3], int al,
                         double rweight, double val[3]);

/* Radiance's lum (pbright) and smax (sintens). */
static inline double amb_lum(const double c[3])
{ return 0.265074126*c[0] + 0.670114631*c[1] + 0.064811243*c[2]; }
static inline double amb_smax(const double c[3])
{ double m = c[0] > c[1] ? c[0] : c[1]; return m > c[2] ? m : c[2]; }
static inline void amb_cross(double o[3], const double a[3], const double b[3])
{
    o[0] = a[1]*b[2] - a[2]*b[1];
    o[1] = a[2]*b[0] - a[0]*b[2];
    o[2] = a[0]*b[1] - a[1]*b[0];
}

#endif
