/*
** rtframe.c — a list of rays as rtrace traces them (spec rpict.md §11.1):
** the start-up rays once, then each input ray in input order through the
** same ray policy as rpict's pixels, with one ambient cache and one set of
** shadow caches for the whole run.  rtrace -n N forks after the start-up
** and shares the cache through its file; the rays do not depend on N.
**
** Three ways to trace an input ray, as rtrace chooses:
**   cast only   no output needs a value: one walk, nothing shaded;
**   -I          irradiance at the point: no walk, a Lambertian surface of
**               reflectance pi assumed just ahead, shaded once (one
**               direct and one ambient computation);
**   otherwise   the radiance of the ray, as a pixel's primary ray.
*/
#include "trace/rpolicy.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

struct TrcRT {
    TrcRP       rp;
    TrcRTOpts   rt;
    int         started;        /* rp_setup ran (not in cast-only mode) */
    TrcCounts   startup;
    int64_t     nrays;          /* input rays traced (flushes not counted) */
    double      w0, c0;         /* clocks at the start */
};

/* Radiance's stand-in surface for -I: plastic of colour pi, not specular. */
static const RadObj lambertian = { RAD_PLASTIC, RAD_VOID, "Lambertian", 0, NULL, 5,
                                   (double[]){ PI, PI, PI, 0, 0 }, "", 0, NULL };

TrcRT *trc_rt_new(const TrcScene *ts, const TrcROpts *o, const TrcRTOpts *rt, RcErr *err)
{
    TrcRT *r = rc_alloc(sizeof *r);
    if (!r) {
        rc_fail(err, NULL, 0, "out of memory");
        return NULL;
    }
    memset(r, 0, sizeof *r);
    r->rt = *rt;
    r->w0 = rc_now();
    r->c0 = rc_cpu_now();
    if (rt->castonly) {
        rp_scene_init(&r->rp, ts, o);   /* no sources, no cache, no start-up */
        return r;
    }
    r->started = 1;
    if (rp_setup(&r->rp, ts, o, err) < 0) {
        rp_teardown(&r->rp);
        rc_free(r);
        return NULL;
    }
    r->startup = r->rp.cnt;
    return r;
}

/* rtrace -I: the input ray turned round and started 1.1e-4 along it, its
** "hit" 1e-5 ahead facing the input direction; shaded as plastic without
** the -i substitution (rtrace calls the material directly). */
static void irradiance(TrcRP *rp, const double org[3], const double dir[3])
{
    RpRay r;
    int irrad = rp->o.irrad;
    rp_origin(rp, &r, RP_PRIMARY, NULL, NULL);
    for (int i = 0; i < 3; i++) {
        r.w.org[i] = org[i] + 1.1e-4 * dir[i];
        r.w.dir[i] = -dir[i];
    }
    r.w.rmax = 0.0;
    r.w.rot = 1e-5;
    for (int i = 0; i < 3; i++) {
        r.w.rop[i] = r.w.org[i] + r.w.dir[i] * r.w.rot;
        r.w.ron[i] = -r.w.dir[i];
    }
    r.w.rod = 1.0;
    r.w.ro.oct = r.w.surf.oct = NULL;
    r.w.robj = -1;
    rp->o.irrad = 0;
    rp_shade(rp, &r, &lambertian, RAD_VOID);
    rp->o.irrad = irrad;
}

double trc_rt_ray(TrcRT *rt, const double org[3], const double dir[3])
{
    TrcRP *rp = &rt->rp;
    double d[3] = { dir[0], dir[1], dir[2] };
    double len = sqrt(rc_dot(d, d));
    RpRay r;
    if (len <= 0.0 || !isfinite(len))
        return 0.0;                     /* a flush request: no ray */
    for (int i = 0; i < 3; i++)
        d[i] /= len;
    rt->nrays++;
    rp->pixcost_acc = 0;
    if (rp->o.irrad_point && !rt->rt.castonly) {
        irradiance(rp, org, d);
        return rp->pixcost_acc;
    }
    rp_origin(rp, &r, RP_PRIMARY, NULL, NULL);
    memcpy(r.w.org, org, sizeof r.w.org);
    memcpy(r.w.dir, d, sizeof r.w.dir);
    r.w.rmax = rt->rt.lim_dist ? len : 0.0;
    if (rt->rt.castonly)
        rp_walk(rp, &r);                /* first intersection only */
    else
        rp_trace(rp, &r);
    return rp->pixcost_acc;
}

void trc_rt_result(const TrcRT *rt, TrcRPResult *res)
{
    memset(res, 0, sizeof *res);
    res->cnt = rt->rp.cnt;
    res->startup = rt->startup;
    res->cached = rt->rp.cnt_amb;
    res->samples = rt->nrays;
    res->potentials = rt->rp.npot;
    res->potentials_cached = rt->rp.npot_amb;
    if (rt->rp.amb) {
        TrcAmbStats as;
        trc_amb_stats(rt->rp.amb, &as);
        res->amb_records = as.records;
        res->amb_lookups = as.lookups;
    }
    res->nsources = rt->rp.src ? trc_rsrc_count(rt->rp.src) : 0;
    res->wall = rc_now() - rt->w0;
    res->cpu = rc_cpu_now() - rt->c0;
}

int trc_rt_free(TrcRT *rt, RcErr *err)
{
    int rc = 0;
    if (!rt)
        return 0;
    if (rt->started) {
        if (rt->rp.amb && trc_amb_close(rt->rp.amb, err) < 0)
            rc = -1;
        rp_teardown(&rt->rp);
    }
    rc_free(rt);
    return rc;
}
