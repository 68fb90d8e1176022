/*
** emitter.c — which objects are light sources, and their geometry.
**
** One rule for the tracer (trace/light.c builds its sources from it) and
** for the ray-count model (estimate/raymodel.c counts shadow rays from
** it): if the two disagreed, the model would predict shadow rays the
** tracer never sends.  A source is a surface whose material is light,
** illum, glow (with a radius) or spotlight (with a direction), shaped as
** a sphere, a polygon, a ring or a distant source (Radiance's own set).
*/
#include "rad/rad.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static double farg(const RadObj *o, int i, double dflt)
{
    return i < o->nfargs ? o->fargs[i] : dflt;
}

int rad_is_emitter_type(int type)
{
    return type == RAD_LIGHT || type == RAD_ILLUM || type == RAD_GLOW ||
           type == RAD_SPOTLIGHT;
}

/* The material's part: glow reach, spotlight cone.  0 if it lights nothing. */
static int emitter_material(const RadObj *m, RadEmitter *e)
{
    e->mtype = m->type;
    e->spotcos = -2;
    if (m->type == RAD_GLOW && !((e->maxrad = farg(m, 3, 0)) > RC_FTINY))
        return 0;                   /* glow without a radius lights nothing */
    if (m->type == RAD_SPOTLIGHT) {
        double d[3] = { farg(m, 4, 0), farg(m, 5, 0), farg(m, 6, -1) };
        if (rc_normalize(d) == 0)
            return 0;
        memcpy(e->spotdir, d, sizeof d);
        e->spotcos = cos(farg(m, 3, 180) * (PI / 360.0));
    }
    return 1;
}

int rad_emitter(const RadScene *sc, int32_t i, RadEmitter *e)
{
    const RadObj *o = &sc->obj[i];
    int32_t m;
    memset(e, 0, sizeof *e);
    if (rad_is_modifier(o->type) || (m = rad_material(sc, i)) == RAD_VOID ||
        !rad_is_emitter_type(sc->obj[m].type))
        return 0;
    e->obj = i;
    e->mat = m;
    if (!emitter_material(&sc->obj[m], e))
        return 0;
    switch (o->type) {
    case RAD_SPHERE:
        if (o->nfargs != 4 || fabs(o->fargs[3]) <= RC_FTINY)
            return 0;
        memcpy(e->c, o->fargs, sizeof e->c);
        e->r = fabs(o->fargs[3]);
        e->shape = RAD_EM_SPHERE;
        return 1;
    case RAD_POLYGON: {
        const RadFace *f = rad_face(sc, i);
        if (!f || f->nv < 3 || f->area <= 0)
            return 0;
        for (int k = 0; k < f->nv; k++)
            for (int j = 0; j < 3; j++)
                e->c[j] += f->v[3 * k + j] / f->nv;
        memcpy(e->n, f->norm, sizeof e->n);
        e->face = f;
        e->shape = RAD_EM_FACE;
        return 1;
    }
    case RAD_RING: {
        const RadCone *c = rad_cone(sc, i);
        if (!c || c->r1 <= c->r0)
            return 0;
        memcpy(e->c, c->p0, sizeof e->c);
        memcpy(e->n, c->ad, sizeof e->n);
        e->cone = c;
        e->shape = RAD_EM_RING;
        return 1;
    }
    case RAD_SOURCE: {
        double d[3] = { farg(o, 0, 0), farg(o, 1, 0), farg(o, 2, 0) };
        if (o->nfargs != 4 || rc_normalize(d) == 0 || o->fargs[3] <= 0)
            return 0;
        memcpy(e->n, d, sizeof e->n);
        e->cosmax = cos(o->fargs[3] * (PI / 360.0));
        e->shape = RAD_EM_DISTANT;
        return 1;
    }
    default:
        return 0;
    }
}
