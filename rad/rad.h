/*
** rad.h — Radiance scene text -> RadScene (spec: ../shared/spec/radiance.md §1,
** §7 xform, §8 genbox).  The public face of the rad/ module.
*/
#ifndef RAD_H
#define RAD_H

#include <stdio.h>
#include "rad/rc.h"

/* Object types, in the order of Radiance's type table (spec §1.7): the
** index is the byte a frozen octree stores. */
enum {
    RAD_POLYGON, RAD_CONE, RAD_SPHERE, RAD_TEXFUNC, RAD_RING, RAD_CYLINDER,
    RAD_INSTANCE, RAD_CUP, RAD_BUBBLE, RAD_TUBE, RAD_MESH, RAD_ALIAS,
    RAD_PLASTIC, RAD_METAL, RAD_GLASS, RAD_TRANS, RAD_DIELECTRIC,
    RAD_PLASTIC2, RAD_METAL2, RAD_TRANS2, RAD_INTERFACE, RAD_PLASFUNC,
    RAD_METFUNC, RAD_BRIGHTFUNC, RAD_BRIGHTDATA, RAD_BRIGHTTEXT,
    RAD_COLORPICT, RAD_GLOW, RAD_SOURCE, RAD_LIGHT, RAD_ILLUM, RAD_SPOTLIGHT,
    RAD_MIST, RAD_MIRROR, RAD_TRANSFUNC, RAD_BRTDFUNC, RAD_BSDF, RAD_ABSDF,
    RAD_WGMDFUNC, RAD_PLASDATA, RAD_METDATA, RAD_TRANSDATA, RAD_COLORFUNC,
    RAD_ANTIMATTER, RAD_COLORDATA, RAD_COLORTEXT, RAD_TEXDATA, RAD_MIXFUNC,
    RAD_MIXDATA, RAD_MIXTEXT, RAD_MIXPICT, RAD_PRISM1, RAD_PRISM2,
    RAD_ASHIK2, RAD_SPECTRUM, RAD_SPECFILE, RAD_SPECFUNC, RAD_SPECDATA,
    RAD_SPECPICT,
    RAD_NTYPES                              /* 59 */
};

/* Type classes (spec §1.7). */
enum {
    RAD_C_SURFACE = 1, RAD_C_VOLUME = 2, RAD_C_MATERIAL = 4,
    RAD_C_PATTERN = 8, RAD_C_TEXTURE = 16, RAD_C_MIXTURE = 32,
    RAD_C_ALIAS = 64
};
#define RAD_C_MODIFIER (RAD_C_MATERIAL|RAD_C_PATTERN|RAD_C_TEXTURE|RAD_C_MIXTURE|RAD_C_ALIAS)

const char *rad_type_name(int type);        /* NULL if out of range */
int         rad_type_index(const char *name);   /* -1 if unknown */
int         rad_type_class(int type);
int         rad_is_modifier(int type);
int         rad_is_function_type(int type);     /* xform's "function" types */
int         rad_in_tree(int type);              /* may enter the octree */

#define RAD_VOID (-1)

/* One object record.  Geometry-derived data (polygon face record, cone
** roles) lives in `geom`, filled by rad_prepare(). */
typedef struct RadObj {
    int      type;          /* RAD_* */
    int32_t  mod;           /* modifier index, RAD_VOID = none */
    char    *id;
    int      nsargs;
    char   **sargs;
    int      nfargs;
    double  *fargs;
    const char *file;       /* where the record starts, for messages */
    int      line;
    void    *geom;          /* see rad_prepare(); owned by the scene */
} RadObj;

/* Options that change how scene text is read. */
typedef struct RadOptions {
    int allow_commands;     /* run non-builtin !commands through /bin/sh */
    int max_depth;          /* nesting of !commands / xform files (default 32) */
    long max_objects;       /* total objects (default 50,000,000); also what one
                            ** built-in xform may write */
} RadOptions;
#define RAD_DEFAULT_MAX_DEPTH   32
#define RAD_DEFAULT_MAX_OBJECTS 50000000L
/* The object limit used when RadOptions.max_objects is 0 (process-wide;
** `raycost --max-objects N`). */
void rad_set_max_objects(long n);
long rad_max_objects(const RadOptions *opt);

typedef struct RadNames RadNames;           /* modifier name table (private) */

typedef struct RadScene {
    RadObj   *obj;
    int32_t   nobj;
    size_t    capobj;
    RcArena  *arena;        /* ids, arguments, geometry: freed all at once */
    RadNames *names;
    RadOptions opt;
    char    **files;        /* scene inputs as given, in order (unfrozen .oct) */
    int       nfiles;
} RadScene;

RadScene *rad_scene_new(const RadOptions *opt);     /* opt may be NULL */
void      rad_scene_free(RadScene *sc);

/* Read one scene input: a file name, "-" for standard input, or a
** "!command" string.  Objects are appended (numbered as oconv numbers
** them, spec §1.6).  Returns 0, or -1 with err filled as file:line: msg. */
int rad_read_input(RadScene *sc, const char *input, RcErr *err);
/* Read scene text from memory; `name` is used in messages; `dir` is the
** directory relative to which nested !commands run (NULL = "."). */
int rad_read_text(RadScene *sc, const char *name, const char *dir,
                  const char *text, size_t len, RcErr *err);

/* Append an object exactly as given (modifier already an index), entering
** it in the modifier table with the equivalence rule of spec §1.5.  Used
** by the frozen .oct reader.  Strings and reals are copied.  Returns the
** new index or -1. */
int32_t rad_add_object(RadScene *sc, int type, int32_t mod, const char *id,
                       int nsargs, char *const *sargs,
                       int nfargs, const double *fargs, RcErr *err);

/* The index a modifier name resolves to now (RAD_VOID if none). */
int32_t rad_lookup(const RadScene *sc, const char *name);
/* The latest modifier definition of `name` with index < before (spec §6.1.1). */
int32_t rad_lookup_before(const RadScene *sc, const char *name, int32_t before);
/* The parts of the equivalence rule of spec §1.5 (names.c): does string
** argument i of an object of this type (with nsargs strings) name a
** modifier; do two real arguments match (to 1e-6, relative). */
int rad_string_names_modifier(int type, int i, int nsargs);
int rad_reals_match(double a, double b);

/* The material of an object (spec §6.1.1), RAD_VOID if none. */
int32_t rad_material(const RadScene *sc, int32_t obj);
/* Is the material a transparent one (spec §1.7 list)? */
int     rad_is_transparent(const RadScene *sc, int32_t mat);

/* ---- geometry (rad/prim.c, spec §1.8) --------------------------------- */

/* Polygon face record. */
typedef struct RadFace {
    int     nv;             /* vertices used (duplicate last dropped) */
    double *v;              /* 3*nv, points into the object's fargs */
    double  norm[3];        /* unit normal */
    double  offset;         /* plane: norm . p = offset */
    double  area;
    int     ax;             /* principal axis */
} RadFace;

/* Cone family (cone, cup, cylinder, tube, ring) internal roles. */
typedef struct RadCone {
    double p0[3], p1[3];    /* start, end (ring: both the centre) */
    double r0, r1;          /* start, end radius (ring: inner, outer) */
    double ad[3];           /* unit axis */
    double al, sl;          /* axis length, side length */
    double tm[4][4];        /* to canonical position, spec §6.4 (lazy) */
    int    have_tm;
} RadCone;

/* Apply the lazy checks of spec §1.8 to object i: flip types, take
** absolute radii, turn equal-radius cones into cylinders, compute the
** face or cone record.  Returns 1 if the object is usable geometry, 0 if
** rejected (with a warning), -1 on a fatal error (err filled). */
int rad_prepare(RadScene *sc, int32_t i, RcErr *err);
const RadFace *rad_face(const RadScene *sc, int32_t i);   /* NULL unless prepared polygon */
const RadCone *rad_cone(const RadScene *sc, int32_t i);   /* NULL unless prepared cone family */
/* ---- light sources (emitter.c) ------------------------------------------ */

enum { RAD_EM_NONE, RAD_EM_SPHERE, RAD_EM_FACE, RAD_EM_RING, RAD_EM_DISTANT };

/* A light source as the tracer and the ray model both see it. */
typedef struct RadEmitter {
    int32_t obj, mat;           /* the surface and its material */
    int     shape;              /* RAD_EM_* */
    int     mtype;              /* RAD_LIGHT, RAD_ILLUM, RAD_GLOW, RAD_SPOTLIGHT */
    double  maxrad;             /* glow: lights only within this distance; else 0 */
    double  spotdir[3], spotcos;/* spotlight cone (cos of half its angle); else -2 */
    double  c[3], r;            /* sphere centre and radius; face: vertex mean; ring: centre */
    double  n[3];               /* face, ring: unit normal; distant: unit direction */
    double  cosmax;             /* distant: cos of half the angle it subtends */
    const RadFace *face;        /* face: the prepared polygon */
    const RadCone *cone;        /* ring: the prepared ring */
} RadEmitter;

/* Is material type t one that emits (light, illum, glow, spotlight)? */
int rad_is_emitter_type(int t);
/* 1 and *e filled if object i (of a prepared scene) is a light source:
** an emitting material (glow with a radius, spotlight with a direction)
** on a sphere, polygon of non-zero area, ring with r1 > r0 or distant
** source with a positive angle.  0 if not. */
int rad_emitter(const RadScene *sc, int32_t i, RadEmitter *e);

/* Radiance's inside-polygon test (spec §6.2) on the face's projection. */
int rad_inside_face(const RadFace *f, const double p[3]);

/* ---- transforms (rad/xf.c, spec §7.2) ---------------------------------- */

typedef struct RadXf {
    double m[4][4];
    double sca;
} RadXf;

/* Parse transform words argv[0..argc-1] (forward and inverse).  Returns
** the number of words consumed (parsing stops at the first word that is
** not part of the grammar). */
int  rad_xf_parse(RadXf *fwd, RadXf *inv, int argc, char *const *argv);
void rad_xf_point(const RadXf *x, const double p[3], double out[3]);
void rad_xf_vector(const RadXf *x, const double v[3], double out[3]);

/* ---- commands: xform, genbox, and the rest (rad/cmd.c) ----------------- */

/* Run a command line (without the leading '!'), pipelines included, in
** directory `dir`; its standard output is appended to out.  xform and
** genbox run in-process; anything else only if opt->allow_commands.
** `stdin_text` (may be NULL) is given to the first command. */
int rad_run_command(const RadOptions *opt, const char *dir, const char *cmdline,
                    const char *stdin_text, size_t stdin_len, RcBuf *out,
                    int depth, RcErr *err);

/* Drop-in xform and genbox: argv[0] is the program name as typed. */
int rad_xform_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                   const char *stdin_text, size_t stdin_len, RcBuf *out,
                   int depth, RcErr *err);
int rad_genbox_main(int argc, char **argv, RcBuf *out, RcErr *err);

/* Radiance's word quoting for command lines (spec §3.1). */
void rad_quote_word(RcBuf *b, const char *w);

#endif
