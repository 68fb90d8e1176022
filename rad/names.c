/*
** names.c — the modifier name table (spec §1.5) and the questions asked
** of it: which object a name means now, which it meant before a given
** object, an object's material (§6.1.1), transparency (§1.7).
**
** The table maps a name to two indices: `cur`, what the name resolves to
** (the last non-equivalent definition), and `last`, its latest definition
** of all.  Every modifier also records the previous definition of its name
** (`prev`), so "the latest definition before k" walks a short chain
** instead of the whole object list.
*/
#include "rad/names.h"

#include <math.h>
#include <string.h>

typedef struct Slot { int32_t cur, last; } Slot;   /* last < 0: empty */

struct RadNames {
    Slot    *slot;
    size_t   nslot, nused;      /* nslot is a power of two */
    int32_t *prev;              /* per object: previous definition of its name */
    size_t   capprev;
};

/* Bounds on the equivalence walk: legitimate chains are short; hostile
** ones must not cost quadratic time or deep recursion.  Past a bound the
** objects are taken as different (the name then moves to the new one). */
#define EQUIV_MAX_STEPS  100000
#define EQUIV_MAX_DEPTH  200

RadNames *rad_names_new(void)
{
    return rc_calloc(1, sizeof(RadNames));
}

void rad_names_free(RadNames *t)
{
    if (t == NULL)
        return;
    rc_free(t->slot);
    rc_free(t->prev);
    rc_free(t);
}

static uint32_t hash_name(const char *s)
{
    uint32_t h = 2166136261u;          /* FNV-1a */
    while (*s)
        h = (h ^ (unsigned char)*s++) * 16777619u;
    return h;
}

/* The slot for name: its entry, or the empty slot where it would go. */
static Slot *find_slot(const RadScene *sc, const char *name)
{
    const RadNames *t = sc->names;
    size_t mask, i;
    if (t->nslot == 0)
        return NULL;
    mask = t->nslot - 1;
    for (i = hash_name(name) & mask;; i = (i + 1) & mask) {
        Slot *s = &t->slot[i];
        if (s->last < 0 || strcmp(sc->obj[s->last].id, name) == 0)
            return s;
    }
}

static int grow_table(RadScene *sc)
{
    RadNames *t = sc->names;
    size_t n = t->nslot ? t->nslot * 2 : 256, i, oldn = t->nslot;
    Slot *old = t->slot, *nw;
    if (n > SIZE_MAX / 2 / sizeof(Slot) || (nw = rc_alloc(n * sizeof(Slot))) == NULL)
        return -1;
    for (i = 0; i < n; i++)
        nw[i].cur = nw[i].last = -1;
    t->slot = nw;
    t->nslot = n;
    for (i = 0; i < oldn; i++)
        if (old[i].last >= 0)
            *find_slot(sc, sc->obj[old[i].last].id) = old[i];
    rc_free(old);
    return 0;
}

int32_t rad_lookup(const RadScene *sc, const char *name)
{
    const Slot *s = find_slot(sc, name);
    return s && s->last >= 0 ? s->cur : RAD_VOID;
}

int32_t rad_lookup_before(const RadScene *sc, const char *name, int32_t before)
{
    const Slot *s = find_slot(sc, name);
    int32_t k;
    if (s == NULL || s->last < 0)
        return RAD_VOID;
    if (s->cur < before)
        return s->cur;               /* the final table entry, as Radiance does */
    for (k = s->last; k >= before && k >= 0; k = sc->names->prev[k])
        ;
    return k >= 0 ? k : RAD_VOID;
}

int rad_string_names_modifier(int type, int i, int nsargs)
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

int rad_reals_match(double a, double b)
{
    if (b == 0.0)
        return fabs(a) <= 1e-6;
    return fabs(a / b - 1.0) <= 1e-6;
}

/* Equivalence of objects a (the newer side) and b, spec §1.5. */
static int equivalent(const RadScene *sc, int32_t a, int32_t b, int depth, long *steps)
{
    int i;
    for (;;) {
        const RadObj *oa, *ob;
        if (a == b)
            return 1;
        if (a < 0 || b < 0 || ++*steps > EQUIV_MAX_STEPS)
            return 0;
        oa = &sc->obj[a];
        ob = &sc->obj[b];
        if (oa->type != ob->type || oa->nsargs != ob->nsargs || oa->nfargs != ob->nfargs)
            return 0;
        for (i = 0; i < oa->nfargs; i++)
            if (!rad_reals_match(oa->fargs[i], ob->fargs[i]))
                return 0;
        for (i = 0; i < oa->nsargs; i++) {
            if (!rad_string_names_modifier(oa->type, i, oa->nsargs)) {
                if (strcmp(oa->sargs[i], ob->sargs[i]) != 0)
                    return 0;
            } else if (depth >= EQUIV_MAX_DEPTH
                       || !equivalent(sc, rad_lookup_before(sc, oa->sargs[i], a),
                                      rad_lookup_before(sc, ob->sargs[i], b),
                                      depth + 1, steps)) {
                return 0;
            }
        }
        /* modifiers always precede their users; anything else is a cycle */
        if (oa->mod >= a || ob->mod >= b)
            return 0;
        a = oa->mod;
        b = ob->mod;
    }
}

int rad_names_enter(RadScene *sc, int32_t i)
{
    RadNames *t = sc->names;
    const RadObj *o = &sc->obj[i];
    Slot *s;
    long steps = 0;
    if (rc_grow((void **)&t->prev, &t->capprev, (size_t)i + 1, sizeof(int32_t)) < 0)
        return -1;
    t->prev[i] = -1;
    if (!rad_is_modifier(o->type))
        return 0;
    if ((t->nused + 1) * 2 > t->nslot && grow_table(sc) < 0)
        return -1;
    s = find_slot(sc, o->id);
    if (s->last < 0) {
        s->cur = s->last = i;
        t->nused++;
        return 0;
    }
    t->prev[i] = s->last;
    s->last = i;
    if (!equivalent(sc, i, s->cur, 0, &steps))
        s->cur = i;
    return 0;
}

/* ---- material (spec §6.1.1) -------------------------------------------- */

static int is_material(const RadScene *sc, int32_t i)
{
    return i >= 0 && rad_type_class(sc->obj[i].type) == RAD_C_MATERIAL;
}

static int is_mixture(int type)
{
    return rad_type_class(type) == RAD_C_MIXTURE;
}

/* An alias with a string: follow names (each looked up before the index
** reached so far) and string-less aliases to the first non-alias. */
static int32_t resolve_named_alias(const RadScene *sc, int32_t k)
{
    int32_t a = k;
    long steps = 0;
    while (a >= 0 && sc->obj[a].type == RAD_ALIAS && ++steps < EQUIV_MAX_STEPS) {
        const RadObj *o = &sc->obj[a];
        if (o->nsargs == 0) {
            if (o->mod >= a)
                return RAD_VOID;
            a = o->mod;
        } else {
            a = rad_lookup_before(sc, o->sargs[0], k);
            k = a;
        }
    }
    return a >= 0 && sc->obj[a].type != RAD_ALIAS ? a : RAD_VOID;
}

int32_t rad_material(const RadScene *sc, int32_t obj)
{
    int32_t cur = obj;
    long steps = 0;
    while (cur >= 0 && cur < sc->nobj && ++steps < EQUIV_MAX_STEPS) {
        const RadObj *o = &sc->obj[cur];
        if (is_material(sc, cur))
            return cur;
        if (o->type == RAD_ALIAS && o->nsargs > 0) {
            int32_t r = resolve_named_alias(sc, cur);
            if (is_material(sc, r))
                return r;
        }
        if (o->mod == RAD_VOID)
            return is_mixture(o->type) ? cur : RAD_VOID;
        if (o->mod >= cur)
            return RAD_VOID;            /* not a chain (damaged input) */
        cur = o->mod;
    }
    return RAD_VOID;
}

static int str_is_zero(const RadObj *o, int i)
{
    return strcmp(o->sargs[i], "0") == 0;
}

int rad_is_transparent(const RadScene *sc, int32_t mat)
{
    const RadObj *o;
    if (mat < 0 || mat >= sc->nobj)
        return 0;
    o = &sc->obj[mat];
    switch (o->type) {
    case RAD_TRANS: case RAD_TRANS2: case RAD_DIELECTRIC: case RAD_INTERFACE:
    case RAD_MIST: case RAD_GLASS: case RAD_ABSDF:
        return 1;
    case RAD_WGMDFUNC:
        return o->nsargs > 5 && !str_is_zero(o, 5);
    case RAD_BRTDFUNC:
        return o->nsargs > 5 && (!str_is_zero(o, 3) || !str_is_zero(o, 4)
                                 || !str_is_zero(o, 5));
    default:
        return 0;
    }
}
