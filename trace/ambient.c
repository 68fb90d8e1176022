/*
** ambient.c — Radiance's multambient (spec rpict.md §5.1): the bounce
** counter against -ab, the constant -av (averaged with the cache's
** values under -aw), uncached hemispheres at -aa 0, and otherwise a cache
** lookup, then a new record (§5.3) when the cache has nothing to give.
*/
#include "trace/ambint.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void trc_amb_radius_bounds(int ar, double cube_size, double *minarad, double *maxarad)
{
    double lo, hi;
    if (ar <= 0) {
        lo = 0;
        hi = cube_size*0.2;
    } else {
        lo = cube_size / ar;
        hi = 64.0 * lo;                     /* Radiance's heuristic */
        if (hi > cube_size*0.2)
            hi = cube_size*0.2;
    }
    if (lo <= RC_FTINY)
        lo = 10.0*RC_FTINY;
    if (hi <= lo)
        hi = 64.0 * lo;
    *minarad = lo;
    *maxarad = hi;
}

TrcAmb *trc_amb_new(const TrcROpts *o, const double cube_org[3], double cube_size,
                    RcErr *err)
{
    if (o->ad > AMB_MAXAD) {
        rc_fail(err, "", 0, "-ad %d: at most %d ambient divisions are supported",
                o->ad, AMB_MAXAD);
        return NULL;
    }
    if (!(cube_size > 0) || !isfinite(cube_size)) {
        rc_fail(err, "", 0, "ambient cache: bad scene cube size %g", cube_size);
        return NULL;
    }
    double aa = o->aa > 0 ? o->aa : 0;
    TrcAmb *a = rc_calloc(1, sizeof *a);
    if (!a || amb_cache_init(a) < 0 || amb_jitter_init(a, !o->urand, o->seed) < 0) {
        if (a)
            rc_free(a->node);
        rc_free(a);
        rc_fail(err, "", 0, "out of memory (ambient cache)");
        return NULL;
    }
    a->ab = o->ab;
    a->ad = o->ad;
    a->as = o->as;
    a->aw = o->aw;
    a->ar = o->ar;
    a->aa = aa;
    a->lw = o->lw;
    memcpy(a->av, o->av, sizeof a->av);
    memcpy(a->cube_org, cube_org, sizeof a->cube_org);
    a->cube_size = cube_size;
    trc_amb_radius_bounds(o->ar, cube_size, &a->minarad, &a->maxarad);
    if (o->af[0] && aa <= RC_FTINY) {
        rc_warn(o->af, 0, "zero ambient accuracy, so the ambient file is not used");
    } else if (o->af[0]) {
        snprintf(a->af, sizeof a->af, "%s", o->af);
        if (amb_file_load(a, a->af, err) < 0) {
            trc_amb_free(a);
            return NULL;
        }
        a->st.loaded = (int64_t)a->nloaded;
    }
    return a;
}

void trc_amb_append_file(TrcAmb *a, int on) { a->append = on; }

int trc_amb_close(TrcAmb *a, RcErr *err)
{
    if (a && a->oom)
        return rc_fail(err, "", 0, "out of memory in the ambient cache");
    if (a && a->append && a->af[0])
        return amb_file_append(a, a->af, err);
    return 0;
}

void trc_amb_free(TrcAmb *a)
{
    if (!a)
        return;
    rc_free(a->rec);
    rc_free(a->node);
    rc_free(a->urperm);
    rc_free(a);
}

int trc_amb_depth(const TrcAmb *a) { return a->depth; }

void trc_amb_stats(const TrcAmb *a, TrcAmbStats *s) { *s = a->st; }

/* No rays: -av, or with -aw N the log-average of -av (weight N) and
** the records' values, each taken as reflected once more at 0.5. */
void trc_amb_constant(const TrcAmb *a, const double coef[3], double acol[3])
{
    if (a->aw <= 0 || a->navsum == 0) {
        for (int k = 0; k < 3; k++)
            acol[k] += coef[k]*a->av[k];
        return;
    }
    const double logabsorp = log(1.0 - AMB_AVGREFL);
    double l = amb_lum(a->av), d;
    if (l > RC_FTINY) {
        d = (log(l)*(double)a->aw + a->avsum + logabsorp*a->navsum) /
            (double)(a->aw + a->navsum);
        d = exp(d) / l;
        for (int k = 0; k < 3; k++)
            acol[k] += coef[k]*d*a->av[k];
    } else {
        d = exp(a->avsum/(double)a->navsum + logabsorp);
        for (int k = 0; k < 3; k++)
            acol[k] += coef[k]*d;
    }
}

static void hemi_init(AmbHemi *h, TrcAmb *a, TrcRng *rng, const double p[3],
                      const double n[3], int back, double rweight,
                      TrcAmbRayFn fn, void *ctx)
{
    memset(h, 0, sizeof *h);
    h->a = a;
    h->rng = rng;
    h->fn = fn;
    h->ctx = ctx;
    h->org = p;
    h->rweight = rweight;
    h->back = back;
    h->cached = a->aa > RC_FTINY;
    memcpy(h->onrm, n, sizeof h->onrm);
}

/* Radiance's makeambient: a hemisphere at level al with weight W =
** 0.5^al (1.25 rweight for weak rays), stored as a record when every
** sample was traced.  Returns 0 if nothing was sampled, else 1 with the
** value (mean radiance) in val. */
static int new_record(TrcAmb *a, TrcRng *rng, const double p[3], const double n[3],
                      int back, double rweight, int al, TrcAmbRayFn fn, void *ctx,
                      double val[3])
{
    static const double half[3] = { AMB_AVGREFL, AMB_AVGREFL, AMB_AVGREFL };
    double w = 1.0;
    for (int i = al; i-- > 0; )
        w *= AMB_AVGREFL;
    if (rweight < 0.1*w)
        w = 1.25*rweight;
    AmbHemi h;
    hemi_init(&h, a, rng, p, n, back, rweight, fn, ctx);
    if (!amb_hemi_sample(&h, half, w))
        return 0;
    for (int k = 0; k < 3; k++)
        val[k] = h.acol[k] / AMB_AVGREFL;
    AmbShape sh;
    if (amb_record_shape(&h, w, &sh) && sh.ra[0] > RC_FTINY) {
        AmbRec r;
        memset(&r, 0, sizeof r);
        for (int k = 0; k < 3; k++) {
            r.pos[k] = (float)p[k];
            r.val[k] = (float)val[k];
        }
        /* directions as Radiance keeps them: 32-bit codes */
        amb_dir_decode(r.ndir, amb_dir_encode(n));
        amb_dir_decode(r.udir, amb_dir_encode(sh.uv[0]));
        r.lvl = al;
        r.weight = (float)w;
        r.rad[0] = (float)sh.ra[0];  r.rad[1] = (float)sh.ra[1];
        r.gpos[0] = (float)sh.pg[0]; r.gpos[1] = (float)sh.pg[1];
        r.gdir[0] = (float)sh.dg[0]; r.gdir[1] = (float)sh.dg[1];
        r.corral = sh.corral;
        if (amb_cache_insert(a, &r) < 0)
            a->oom = 1;         /* the value still counts; no record */
        else
            a->st.records++;
    }
    amb_hemi_free(&h);
    return 1;
}

void trc_amb_multambient_side(TrcAmb *a, TrcRng *rng, const double coef[3],
                              const double p[3], const double n[3], int back,
                              double rweight, TrcAmbRayFn fn, TrcAmbLeakFn leak,
                              void *ctx, double acol[3])
{
    if (rweight > 1)
        rweight = 1;            /* rayorigin never gives more */
    if (!(rweight > 0) || a->ad <= 0 || a->depth >= a->ab || a->depth >= AMB_MAXDEPTH) {
        trc_amb_constant(a, coef, acol);
        return;
    }
    if (!(a->aa > RC_FTINY)) {  /* uncached: a hemisphere every time */
        AmbHemi h;
        hemi_init(&h, a, rng, p, n, back, rweight, fn, ctx);
        a->depth++;
        int ok = amb_hemi_sample(&h, coef, rweight);
        a->depth--;
        if (!ok) {
            trc_amb_constant(a, coef, acol);
            return;
        }
        for (int k = 0; k < 3; k++)
            acol[k] += h.acol[k];
        amb_hemi_free(&h);
        return;
    }
    double val[3] = { 0, 0, 0 };
    double wsum = amb_cache_lookup(a, p, n, rweight, a->depth, leak, ctx, val);
    if (wsum > RC_FTINY) {
        a->st.hits++;
        for (int k = 0; k < 3; k++)
            acol[k] += coef[k] * (val[k] / wsum);
        return;
    }
    a->depth++;
    int ok = a->model ? amb_price_record(a, p, n, a->depth - 1, rweight, val)
                      : new_record(a, rng, p, n, back, rweight, a->depth - 1, fn, ctx, val);
    a->depth--;
    if (!ok) {
        trc_amb_constant(a, coef, acol);
        return;
    }
    for (int k = 0; k < 3; k++)
        acol[k] += coef[k] * val[k];
}

void trc_amb_multambient(TrcAmb *a, TrcRng *rng, const double coef[3],
                         const double p[3], const double n[3], double rweight,
                         TrcAmbRayFn fn, TrcAmbLeakFn leak, void *ctx,
                         double acol[3])
{
    trc_amb_multambient_side(a, rng, coef, p, n, 0, rweight, fn, leak, ctx, acol);
}
