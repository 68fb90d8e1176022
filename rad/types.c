/*
** types.c — Radiance's object type table (spec §1.7).  The index of a
** name is the byte a frozen octree stores, so the order is fixed.
*/
#include "rad/rad.h"

#include <string.h>

#define S RAD_C_SURFACE
#define V RAD_C_VOLUME
#define M RAD_C_MATERIAL
#define P RAD_C_PATTERN
#define T RAD_C_TEXTURE
#define X RAD_C_MIXTURE
#define A RAD_C_ALIAS

static const struct TypeInfo {
    const char *name;
    int cls;
    int func;           /* xform's "function" types: transform words in strings */
} types[RAD_NTYPES] = {
    { "polygon", S, 0 },     { "cone", S, 0 },        { "sphere", S, 0 },
    { "texfunc", T, 1 },     { "ring", S, 0 },        { "cylinder", S, 0 },
    { "instance", V, 0 },    { "cup", S, 0 },         { "bubble", S, 0 },
    { "tube", S, 0 },        { "mesh", V, 0 },        { "alias", A, 0 },
    { "plastic", M, 0 },     { "metal", M, 0 },       { "glass", M, 0 },
    { "trans", M, 0 },       { "dielectric", M, 0 },  { "plastic2", M, 1 },
    { "metal2", M, 1 },      { "trans2", M, 1 },      { "interface", M, 0 },
    { "plasfunc", M, 1 },    { "metfunc", M, 1 },     { "brightfunc", P, 1 },
    { "brightdata", P, 1 },  { "brighttext", P, 0 },  { "colorpict", P, 1 },
    { "glow", M, 0 },        { "source", S, 0 },      { "light", M, 0 },
    { "illum", M, 0 },       { "spotlight", M, 0 },   { "mist", M, 0 },
    { "mirror", M, 0 },      { "transfunc", M, 1 },   { "BRTDfunc", M, 1 },
    { "BSDF", M, 1 },        { "aBSDF", M, 1 },       { "WGMDfunc", M, 1 },
    { "plasdata", M, 1 },    { "metdata", M, 1 },     { "transdata", M, 1 },
    { "colorfunc", P, 1 },   { "antimatter", M, 0 },  { "colordata", P, 1 },
    { "colortext", P, 0 },   { "texdata", T, 1 },     { "mixfunc", X, 1 },
    { "mixdata", X, 1 },     { "mixtext", X, 0 },     { "mixpict", X, 1 },
    { "prism1", M, 1 },      { "prism2", M, 1 },      { "ashik2", M, 1 },
    { "spectrum", P, 0 },    { "specfile", P, 0 },    { "specfunc", P, 1 },
    { "specdata", P, 1 },    { "specpict", P, 1 },
};

#undef S
#undef V
#undef M
#undef P
#undef T
#undef X
#undef A

const char *rad_type_name(int type)
{
    return type >= 0 && type < RAD_NTYPES ? types[type].name : NULL;
}

int rad_type_index(const char *name)
{
    int i;
    for (i = 0; i < RAD_NTYPES; i++)
        if (strcmp(types[i].name, name) == 0)
            return i;
    return -1;
}

int rad_type_class(int type)
{
    return type >= 0 && type < RAD_NTYPES ? types[type].cls : 0;
}

int rad_is_modifier(int type)
{
    return (rad_type_class(type) & RAD_C_MODIFIER) != 0;
}

int rad_is_function_type(int type)
{
    return type >= 0 && type < RAD_NTYPES && types[type].func;
}

/* Surfaces and volumes, except `source` (its cube test always misses). */
int rad_in_tree(int type)
{
    return (rad_type_class(type) & (RAD_C_SURFACE | RAD_C_VOLUME)) != 0
        && type != RAD_SOURCE;
}
