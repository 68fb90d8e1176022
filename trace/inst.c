/*
** inst.c — an instance: the ray carried into the instanced octree, a
** nested walk with its own checked set, and the hit carried back (spec
** radiance.md §6.6).  Counts of the nested walk add to the ray's.
*/
#include "trace/trcint.h"

int trc_hit_instance(const TrcOct *o, int32_t idx, TrcRay *r, TrcCount *cnt)
{
    const TrcGeom *g = &o->g[idx];
    const OctInstance *in = g->u.in.inst;
    const TrcOct *sub = g->u.in.sub;
    TrcRay ir;
    int i;

    trc_mult_point(in->inv.m, r->org, ir.org);
    trc_mult_vector(in->inv.m, r->dir, ir.dir);
    for (i = 0; i < 3; i++)
        ir.dir[i] /= in->inv.sca;
    ir.rmax = r->rmax * in->inv.sca;
    ir.ro.oct = NULL;
    ir.ro.idx = -1;
    ir.surf = ir.ro;
    ir.aft = 0;
    ir.rot = RC_FHUGE;
    for (i = 0; i < 3; i++) {
        ir.rop[i] = ir.org[i];
        ir.ron[i] = 0.0;
    }
    ir.rod = 1.0;
    ir.robj = -1;

    if (!trc_localhit(&sub->walk, &ir, trc_oct_setfn, (void *)sub, cnt))
        return 0;
    if (ir.rot * in->fwd.sca >= r->rot)
        return 0;
    if (o->tree->scene->obj[idx].mod != RAD_VOID) {
        r->ro.oct = o;
        r->ro.idx = idx;
    } else {
        r->ro = ir.ro;
    }
    r->surf = ir.surf;
    r->aft = 0;
    r->rot = ir.rot * in->fwd.sca;
    trc_mult_point(in->fwd.m, ir.rop, r->rop);
    trc_mult_vector(in->fwd.m, ir.ron, r->ron);
    for (i = 0; i < 3; i++)
        r->ron[i] /= in->fwd.sca;
    r->rod = ir.rod;
    return 1;
}
