/*
** ambnotify.c — which modifiers rpict's ambient include/exclude list can
** hold.  rpict fills the list as objects load, from each modifier whose
** name is listed; but a modifier that only repeats the definition its
** name already has (spec radiance.md §1.5's equivalence) never enters
** the name table, and that is also where the list is told of it.  In one
** scene that changes nothing: its surfaces use the definitions that did
** enter.  An instanced octree, though, keeps its own copies of its
** modifiers, and its surfaces use those: when a copy repeats the main
** scene's definition of the name, the list does not know it, so an
** included name does not include the instance's surfaces and an excluded
** one does not exclude them.
**
** Not modelled: instanced octrees are loaded as rays first reach them,
** and one that redefines a name becomes the definition the next one is
** compared with; here every instanced copy is compared with the main
** scene's definition.
*/
#include "trace/rpolicy.h"

#include <math.h>
#include <string.h>

#define EQUIV_MAX_STEPS 1000        /* hostile chains are taken as different */

static int reals_match(double a, double b)
{
    if (b == 0.0)
        return fabs(a) <= 1e-6;
    return fabs(a / b - 1.0) <= 1e-6;
}

/* Does string i of a modifier of this type name another modifier? */
static int names_modifier(int type, int i, int nsargs)
{
    switch (type) {
    case RAD_ALIAS: case RAD_ILLUM: case RAD_MIRROR:
        return i == 0;
    case RAD_MIXFUNC: case RAD_MIXDATA: case RAD_MIXTEXT: case RAD_MIXPICT:
        return i < 2 && nsargs >= 2;
    case RAD_ANTIMATTER:
        return 1;
    default:
        return 0;
    }
}

/* Object a of scene sa (the instanced copy) against b of sb (the main
** scene's definition): the §1.5 rule across two object lists. */
static int same_definition(const RadScene *sa, int32_t a, const RadScene *sb, int32_t b,
                           int *steps)
{
    for (;;) {
        if (a < 0 || b < 0)
            return a < 0 && b < 0;
        if (++*steps > EQUIV_MAX_STEPS)
            return 0;
        const RadObj *oa = &sa->obj[a], *ob = &sb->obj[b];
        if (oa->type != ob->type || oa->nsargs != ob->nsargs || oa->nfargs != ob->nfargs)
            return 0;
        for (int i = 0; i < oa->nfargs; i++)
            if (!reals_match(oa->fargs[i], ob->fargs[i]))
                return 0;
        for (int i = 0; i < oa->nsargs; i++) {
            if (!names_modifier(oa->type, i, oa->nsargs)) {
                if (strcmp(oa->sargs[i], ob->sargs[i]))
                    return 0;
            } else if (!same_definition(sa, rad_lookup_before(sa, oa->sargs[i], a),
                                        sb, rad_lookup_before(sb, ob->sargs[i], b), steps)) {
                return 0;
            }
        }
        if (oa->mod >= a || ob->mod >= b)   /* modifiers precede their users */
            return 0;
        a = oa->mod;
        b = ob->mod;
    }
}

int rp_amb_listed(const TrcRP *rp, const TrcOct *oct, int32_t mod)
{
    const RadScene *sc = trc_oct_scene(oct);
    int32_t main_def;
    int steps = 0;
    if (mod == RAD_VOID || !trc_amblist_has(&rp->o.amblist, sc->obj[mod].id))
        return 0;
    if (oct == rp->root)
        return 1;
    main_def = rad_lookup(rp->sc, sc->obj[mod].id);
    return main_def == RAD_VOID || !same_definition(sc, mod, rp->sc, main_def, &steps);
}
