/* t_rad.c — the scene reader: tokenizer, numbers, records, modifier
** resolution, aliases, fixture scenes against the frozen octrees, and
** bad input through `raycost check`. */
#include "test/tst.h"
#include "rad/rad.h"
#include "rad/lex.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- tokenizer --------------------------------------------------------- */

/* Split text into words joined by '|'. */
static void words_of(const char *text, char *out, size_t n)
{
    RadLex lx;
    char w[LEX_WORDMAX + 1];
    size_t len = 0;
    int k = 0;
    out[0] = '\0';
    lex_init(&lx, "t", text, strlen(text));
    while (lex_word(&lx, w))
        len += (size_t)snprintf(out + len, n - len, "%s%s", k++ ? "|" : "", w);
}

TEST(rad_lex_quotes)
{
    char out[1024];
    words_of("a\"b c\"d", out, sizeof out);
    CHECK(strcmp(out, "ab cd") == 0);
    words_of("'my mat' s'p q'r \"it's\" 'say \"x\"'", out, sizeof out);
    CHECK(strcmp(out, "my mat|sp qr|it's|say \"x\"") == 0);
    words_of("\"\" x '' y", out, sizeof out);
    CHECK(strcmp(out, "|x||y") == 0);
    words_of("back\\slash  \t\n tab", out, sizeof out);
    CHECK(strcmp(out, "back\\slash|tab") == 0);
    words_of("   \n ", out, sizeof out);
    CHECK(strcmp(out, "") == 0);
}

TEST(rad_lex_word_limit)
{
    /* 511 x, then Y0: the Y is the 512th character, lost; 0 is a word */
    char text[600], w[LEX_WORDMAX + 1];
    RadLex lx;
    memset(text, 'x', 511);
    strcpy(text + 511, "Y0 z");
    lex_init(&lx, "t", text, strlen(text));
    CHECK(lex_word(&lx, w) == 1);
    CHECK_EQ_INT(strlen(w), 511);
    CHECK(lex_word(&lx, w) == 1 && strcmp(w, "0") == 0);
    CHECK(lex_word(&lx, w) == 1 && strcmp(w, "z") == 0);
    CHECK(lex_word(&lx, w) == 0);
}

TEST(rad_lex_lines)
{
    const char *text = "a\r\nb\rc\n#comment\r\n!cmd x \\\r\n y\nlast";
    RadLex lx;
    RcBuf b = {0};
    char w[LEX_WORDMAX + 1];
    lex_init(&lx, "t", text, strlen(text));
    CHECK(lex_word(&lx, w) && lx.word_line == 1);
    CHECK(lex_word(&lx, w) && strcmp(w, "b") == 0 && lx.word_line == 2);
    CHECK(lex_word(&lx, w) && strcmp(w, "c") == 0 && lx.word_line == 3);
    CHECK(lex_peek_nonspace(&lx) == '#' && lx.line == 4);
    lex_comment(&lx, &b);
    CHECK(b.s && strcmp(b.s, "#comment\r\n") == 0);
    CHECK(lex_peek_nonspace(&lx) == '!' && lx.line == 5);
    lex_command_line(&lx, &b);
    CHECK(b.s && strcmp(b.s, "!cmd x \\\n y") == 0);
    CHECK(lex_word(&lx, w) && strcmp(w, "last") == 0 && lx.word_line == 7);
    rc_buf_free(&b);
}

TEST(rad_lex_long_comment)
{
    /* a comment takes at most 2047 characters after '#'; the rest is text */
    size_t n = 1 + 2047 + 4;
    char *text = malloc(n + 1);
    RadLex lx;
    char w[LEX_WORDMAX + 1];
    text[0] = '#';
    memset(text + 1, 'c', 2047);
    memcpy(text + 2048, "word", 5);
    lex_init(&lx, "t", text, n);
    CHECK(lex_peek_nonspace(&lx) == '#');
    lex_comment(&lx, NULL);
    CHECK(lex_word(&lx, w) && strcmp(w, "word") == 0);
    free(text);
}

/* ---- helpers ------------------------------------------------------------- */

/* Read text into a fresh scene; returns the scene (NULL + message on error). */
static RadScene *scene_of(const char *text, const RadOptions *opt, RcErr *err)
{
    RadScene *sc = rad_scene_new(opt);
    if (sc && rad_read_text(sc, "t.rad", ".", text, strlen(text), err) < 0) {
        rad_scene_free(sc);
        return NULL;
    }
    return sc;
}

/* Expect text to fail with a message at `line` containing `what`. */
static void expect_fail(Tst *t, const char *text, int line, const char *what)
{
    RcErr err;
    RadScene *sc;
    memset(&err, 0, sizeof err);
    rc_set_warnings(0);
    sc = scene_of(text, NULL, &err);
    rc_set_warnings(1);
    if (sc) {
        FAILF("'%.60s' read without error", text);
        rad_scene_free(sc);
        return;
    }
    if (err.line != line || strcmp(err.file, "t.rad") != 0 || !strstr(err.msg, what))
        FAILF("'%.60s': got %s:%d: %s (want line %d, '%s')", text, err.file, err.line,
              err.msg, line, what);
}

/* ---- types ------------------------------------------------------------- */

TEST(rad_types_table)
{
    /* spot checks against the table of spec §1.7 */
    static const struct { int i; const char *n; int cls; } row[] = {
        { 0, "polygon", RAD_C_SURFACE }, { 3, "texfunc", RAD_C_TEXTURE },
        { 6, "instance", RAD_C_VOLUME }, { 10, "mesh", RAD_C_VOLUME },
        { 11, "alias", RAD_C_ALIAS }, { 23, "brightfunc", RAD_C_PATTERN },
        { 28, "source", RAD_C_SURFACE }, { 35, "BRTDfunc", RAD_C_MATERIAL },
        { 43, "antimatter", RAD_C_MATERIAL }, { 47, "mixfunc", RAD_C_MIXTURE },
        { 53, "ashik2", RAD_C_MATERIAL }, { 58, "specpict", RAD_C_PATTERN },
    };
    static const char *func[] = { "texfunc", "plastic2", "metal2", "trans2", "plasfunc",
        "metfunc", "brightfunc", "brightdata", "colorpict", "transfunc", "BRTDfunc",
        "BSDF", "aBSDF", "WGMDfunc", "plasdata", "metdata", "transdata", "colorfunc",
        "colordata", "texdata", "mixfunc", "mixdata", "mixpict", "prism1", "prism2",
        "ashik2", "specfunc", "specdata", "specpict" };
    static const char *tree[] = { "polygon", "cone", "sphere", "ring", "cylinder",
        "instance", "cup", "bubble", "tube", "mesh" };
    size_t k;
    int i, nfunc = 0, ntree = 0;
    CHECK_EQ_INT(RAD_NTYPES, 59);
    for (k = 0; k < sizeof row / sizeof row[0]; k++) {
        CHECK(strcmp(rad_type_name(row[k].i), row[k].n) == 0);
        CHECK_EQ_INT(rad_type_index(row[k].n), row[k].i);
        CHECK_EQ_INT(rad_type_class(row[k].i), row[k].cls);
    }
    for (i = 0; i < RAD_NTYPES; i++) {
        CHECK_EQ_INT(rad_type_index(rad_type_name(i)), i);
        nfunc += rad_is_function_type(i);
        ntree += rad_in_tree(i);
        CHECK(rad_is_modifier(i) == !(rad_type_class(i) & (RAD_C_SURFACE | RAD_C_VOLUME)));
    }
    for (k = 0; k < sizeof func / sizeof func[0]; k++)
        CHECK(rad_is_function_type(rad_type_index(func[k])));
    for (k = 0; k < sizeof tree / sizeof tree[0]; k++)
        CHECK(rad_in_tree(rad_type_index(tree[k])));
    CHECK_EQ_INT(nfunc, 29);
    CHECK_EQ_INT(ntree, 10);
    CHECK(rad_type_index("Polygon") == -1 && rad_type_name(59) == NULL);
}

/* ---- records and numbers --------------------------------------------------- */

TEST(rad_records_basic)
{
    RcErr err;
    RadScene *sc = scene_of("# a comment\nvoid plastic 'my mat' 0 0 5 .5 .5 .5 0 0 # tail\n"
                            "'my mat' sphere s1 0 0 4 0 0 0 1\n"
                            "\"my mat\" polygon p 2 a\"b c\"d '' 0 9 0 0 0 1 0 0 0 1 -0\n",
                            NULL, &err);
    CHECK(sc != NULL);
    if (!sc)
        return;
    CHECK_EQ_INT(sc->nobj, 3);
    CHECK(strcmp(sc->obj[0].id, "my mat") == 0 && sc->obj[0].mod == RAD_VOID);
    CHECK(sc->obj[1].type == RAD_SPHERE && sc->obj[1].mod == 0 && sc->obj[1].line == 3);
    CHECK(sc->obj[2].nsargs == 2 && strcmp(sc->obj[2].sargs[0], "ab cd") == 0
          && sc->obj[2].sargs[1][0] == '\0');
    CHECK(sc->obj[2].nfargs == 9 && sc->obj[2].fargs[8] == 0 && signbit(sc->obj[2].fargs[8]));
    CHECK(sc->obj[0].fargs[0] == 0.5 && sc->obj[0].fargs[1] == strtod(".5", NULL));
    CHECK(rad_lookup(sc, "my mat") == 0 && rad_lookup(sc, "s1") == RAD_VOID);
    rad_scene_free(sc);
}

TEST(rad_numeric_grammar)
{
    const char *ok[] = { "5.", ".5", "+0", "-0", "1.e0", "1E0", "1e+5", "7" };
    const char *bad[] = { ".", "e5", "1e", "1e+", "0x1", "inf", "nan", "1,5" };
    char text[200];
    size_t i;
    for (i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        RcErr err;
        RadScene *sc;
        snprintf(text, sizeof text, "void plastic m 0 0 1 %s\n", ok[i]);
        sc = scene_of(text, NULL, &err);
        if (!sc)
            FAILF("real '%s' rejected: %s", ok[i], err.msg);
        else if (sc->obj[0].fargs[0] != strtod(ok[i], NULL))
            FAILF("real '%s' misread", ok[i]);
        rad_scene_free(sc);
    }
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(text, sizeof text, "void plastic m 0 0 1 %s\n", bad[i]);
        expect_fail(t, text, 1, "not a number");
    }
    /* counts are integer words */
    expect_fail(t, "void plastic m 0 0 1.0 5\n", 1, "not an integer");
    expect_fail(t, "void plastic m 0x1 0 0\n", 1, "not an integer");
    expect_fail(t, "void plastic m 0 1 5 0\n", 1, "integer argument count must be 0");
    expect_fail(t, "void plastic m 0 0 -1\n", 1, "negative");
    expect_fail(t, "void plastic m 0 0 1 1e999\n", 1, "out of range");
}

TEST(rad_record_errors)
{
    expect_fail(t, "void plastic m 0 0 3 1 2\n", 1, "end of input after 2 of 3 reals");
    expect_fail(t, "void plastic m\n0\n0\n3 1 2 3\nm sphear s 0 0 4 0 0 0 1\n", 5,
                "unknown type 'sphear'");
    expect_fail(t, "\n\nnone sphere s 0 0 4 0 0 0 1\n", 3, "undefined modifier 'none'");
    expect_fail(t, "inherit sphere s 0 0 4 0 0 0 1\n", 1, "inherit");
    expect_fail(t, "void plastic void 0 0 0\n", 1, "may not be named 'void'");
    expect_fail(t, "void plastic inherit 0 0 0\n", 1, "may not be named 'inherit'");
    expect_fail(t, "void plastic 'a\tb' 0 0 0\n", 1, "tab");
    expect_fail(t, "void plastic m 0 0 0\nvoid sphere 's 0 0 4 0 0 0 1\n", 2,
                "unterminated quote");
    expect_fail(t, "void plastic m 0 0 9999999999 1\n", 1, "too large");
    expect_fail(t, "void plastic m 99999 a b\n", 1, "left");
    expect_fail(t, "void alias a nothing\n", 1, "bad reference");
    expect_fail(t, "void plastic\n", 1, "identifier missing");
    expect_fail(t, "void\n", 1, "type missing");
    {
        static const char bin[] = "void plastic m 0 0 0\n\0junk";
        RadScene *sc = rad_scene_new(NULL);
        RcErr err;
        CHECK(rad_read_text(sc, "t.rad", ".", bin, sizeof bin - 1, &err) < 0
              && err.line == 2 && strstr(err.msg, "NUL"));
        rad_scene_free(sc);
    }
}

/* Modifiers in spec §1.5: an equivalent redefinition does not move the name. */
TEST(rad_modifier_equivalence)
{
    RcErr err;
    RadScene *sc = scene_of(
        "void plastic red 0 0 5 .5 .1 .1 0 0\n"              /* 0 */
        "red sphere a 0 0 4 0 0 0 1\n"                       /* 1 */
        "void plastic red 0 0 5 0.5 0.1 0.1 0 0\n"           /* 2: equivalent */
        "red sphere b 0 0 4 0 0 0 1\n"                       /* 3 */
        "void plastic red 0 0 5 .6 .1 .1 0 0\n"              /* 4: different */
        "red sphere c 0 0 4 0 0 0 1\n"                       /* 5 */
        "void plastic red 0 0 5 .5000001 .1 .1 0 0\n"        /* 6: within 1e-6 of 0 only */
        "red sphere d 0 0 4 0 0 0 1\n", NULL, &err);
    CHECK(sc != NULL);
    if (!sc)
        return;
    CHECK_EQ_INT(sc->nobj, 8);
    CHECK_EQ_INT(sc->obj[1].mod, 0);
    CHECK_EQ_INT(sc->obj[3].mod, 0);
    CHECK_EQ_INT(sc->obj[5].mod, 4);
    CHECK_EQ_INT(sc->obj[7].mod, 6);      /* compared with 4 (the current entry) */
    /* the final entry (6) is not < k: the latest definition before k */
    CHECK_EQ_INT(rad_lookup_before(sc, "red", 4), 2);
    CHECK_EQ_INT(rad_lookup_before(sc, "red", 6), 4);
    CHECK_EQ_INT(rad_lookup_before(sc, "red", 99), 6);
    CHECK_EQ_INT(rad_lookup_before(sc, "red", 0), RAD_VOID);
    rad_scene_free(sc);
}

/* The confirmed alias example of spec §1.5. */
TEST(rad_alias_examples)
{
    RcErr err;
    RadScene *sc = scene_of(
        "void plastic red 0 0 5 .5 .1 .1 0 0\n"      /* 0 */
        "void plastic blue 0 0 5 .1 .1 .5 0 0\n"     /* 1 */
        "void alias red2 red\n"                      /* 2 */
        "red alias red3 red\n"                       /* 3 */
        "blue alias red4 red\n"                      /* 4 */
        "inherit alias red5 red4\n"                  /* 5 */
        "void alias red6 red2\n"                     /* 6 */
        "red5 sphere s 0 0 4 0 0 0 1\n", NULL, &err);
    CHECK(sc != NULL);
    if (!sc)
        return;
    CHECK_EQ_INT(sc->obj[2].mod, 0);
    CHECK_EQ_INT(sc->obj[2].nsargs, 0);
    CHECK_EQ_INT(sc->obj[3].mod, 0);
    CHECK(sc->obj[3].nsargs == 1 && strcmp(sc->obj[3].sargs[0], "red") == 0);
    CHECK_EQ_INT(sc->obj[4].mod, 1);
    CHECK(sc->obj[4].nsargs == 1 && strcmp(sc->obj[4].sargs[0], "red") == 0);
    CHECK_EQ_INT(sc->obj[5].mod, 4);
    CHECK_EQ_INT(sc->obj[5].nsargs, 0);
    CHECK_EQ_INT(sc->obj[6].mod, 0);
    CHECK_EQ_INT(sc->obj[6].nsargs, 0);
    /* material of the sphere: red5 -> red4, an alias naming red -> red (0) */
    CHECK_EQ_INT(rad_material(sc, 7), 0);
    rad_scene_free(sc);
}

TEST(rad_material_and_transparency)
{
    RcErr err;
    RadScene *sc = scene_of(
        "void glass g 0 0 3 .9 .9 .9\n"                              /* 0 */
        "void brightfunc pat 2 f f.cal 0 0\n"                        /* 1 */
        "pat plastic p 0 0 5 .5 .5 .5 0 0\n"                         /* 2 */
        "void mixfunc mx 4 g p v f.cal 0 0\n"                        /* 3 */
        "pat sphere s1 0 0 4 0 0 0 1\n"                              /* 4: no material */
        "p sphere s2 0 0 4 0 0 0 1\n"                                /* 5 */
        "mx sphere s3 0 0 4 0 0 0 1\n"                               /* 6 */
        "void BRTDfunc b1 10 0 0 0 0 0 0 0 0 0 . 0 9 0 0 0 0 0 0 0 0 0\n"  /* 7 */
        "void BRTDfunc b2 10 0 0 0 0 tr 0 0 0 0 . 0 9 0 0 0 0 0 0 0 0 0\n" /* 8 */
        "void WGMDfunc w 13 0 0 0 0 0 x 0 0 0 0 0 0 . 0 0\n",              /* 9 */
        NULL, &err);
    CHECK(sc != NULL);
    if (!sc) {
        FAILF("%s", err.msg);
        return;
    }
    CHECK_EQ_INT(rad_material(sc, 4), RAD_VOID);
    CHECK_EQ_INT(rad_material(sc, 5), 2);
    CHECK_EQ_INT(rad_material(sc, 6), 3);           /* a void-modified mixture */
    CHECK(rad_is_transparent(sc, 0));
    CHECK(!rad_is_transparent(sc, 2));
    CHECK(!rad_is_transparent(sc, 7));
    CHECK(rad_is_transparent(sc, 8));
    CHECK(rad_is_transparent(sc, 9));
    rad_scene_free(sc);
}

/* rad_add_object (the frozen reader's way in) applies the same rule. */
TEST(rad_add_object_rule)
{
    RadScene *sc = rad_scene_new(NULL);
    RcErr err;
    double r1[5] = { .5, .1, .1, 0, 0 }, r2[5] = { 0.5, 0.1, 0.1, 0, 0 }, r3[5] = { 1, 1, 1, 0, 0 };
    char *s[1] = { "red" };
    CHECK(rad_add_object(sc, RAD_PLASTIC, RAD_VOID, "red", 0, NULL, 5, r1, &err) == 0);
    CHECK(rad_add_object(sc, RAD_PLASTIC, RAD_VOID, "red", 0, NULL, 5, r2, &err) == 1);
    CHECK_EQ_INT(rad_lookup(sc, "red"), 0);
    CHECK(rad_add_object(sc, RAD_PLASTIC, RAD_VOID, "red", 0, NULL, 5, r3, &err) == 2);
    CHECK_EQ_INT(rad_lookup(sc, "red"), 2);
    CHECK(rad_add_object(sc, RAD_ALIAS, 2, "red7", 1, s, 0, NULL, &err) == 3);
    CHECK(strcmp(sc->obj[3].sargs[0], "red") == 0 && sc->obj[3].sargs[0] != s[0]);
    CHECK(rad_add_object(sc, RAD_SPHERE, 9, "bad", 0, NULL, 0, NULL, &err) < 0);
    CHECK(rad_add_object(sc, 77, RAD_VOID, "bad", 0, NULL, 0, NULL, &err) < 0);
    CHECK_EQ_INT(sc->nobj, 4);
    rad_scene_free(sc);
}

TEST(rad_limits)
{
    RadOptions opt = { 0, 0, 3 };
    RcErr err;
    RadScene *sc;
    size_t old = rc_mem_limit();
    char *big;
    size_t i, n = 200000;
    sc = scene_of("void plastic a 0 0 0\nvoid plastic b 0 0 0\nvoid plastic c 0 0 0\n"
                  "void plastic d 0 0 0\n", &opt, &err);
    CHECK(sc == NULL && err.line == 4 && strstr(err.msg, "too many objects"));
    /* memory ceiling: a scene far larger than the limit fails cleanly */
    big = malloc(n * 24 + 1);
    for (i = 0; i < n; i++)
        memcpy(big + i * 24, "void plastic m 0 0 1 1\n ", 24);
    big[n * 24] = '\0';
    rc_set_mem_limit(rc_mem_used() + 2000000);
    sc = scene_of(big, NULL, &err);
    rc_set_mem_limit(old);
    CHECK(sc == NULL && strstr(err.msg, "memory limit reached"));
    rad_scene_free(sc);
    free(big);
}

/* ---- fixture scenes against the frozen octrees ------------------------------ */

/* What a frozen octree says about its objects: count and count per type. */
typedef struct OctCounts {
    long nobj;
    long ntype[RAD_NTYPES];
    long nlisted;           /* object records in the scene section */
    long *mod;              /* per object: modifier index (malloc'ed) */
    int *nsargs;            /* per object: string count */
    long *rec;              /* per object: offset of its record in data */
    char *data;             /* the whole file */
    size_t len;
    int objsize;
    int map[256];           /* octree type byte -> our type (-1 unknown) */
} OctCounts;

static void oc_free(OctCounts *oc)
{
    free(oc->mod);
    free(oc->nsargs);
    free(oc->rec);
    free(oc->data);
    oc->mod = NULL;
    oc->nsargs = NULL;
    oc->rec = NULL;
    oc->data = NULL;
}

typedef struct Rd { const unsigned char *p, *end; int bad; } Rd;

static long rd_int(Rd *r, int n)
{
    long v = 0;
    int i;
    if (r->end - r->p < n) {
        r->bad = 1;
        return 0;
    }
    for (i = 0; i < n; i++)
        v = v << 8 | *r->p++;
    if (n < 8 && (v & (1L << (8 * n - 1))))
        v -= 1L << (8 * n);             /* sign-extend */
    return v;
}

static const char *rd_str(Rd *r)
{
    const unsigned char *s = r->p;
    while (r->p < r->end && *r->p)
        r->p++;
    if (r->p >= r->end) {
        r->bad = 1;
        return "";
    }
    r->p++;
    return (const char *)s;
}

/* Minimal reader of spec §3: header, magic, cube, names, count, tree
** (skipped), type table, object records.  Returns 0 or -1. */
static int oct_counts(const char *path, OctCounts *oc)
{
    size_t len;
    char *data = tst_slurp(path, &len);
    Rd r;
    int objsize, map[256], k;
    long pending = 1;
    memset(oc, 0, sizeof *oc);
    if (data == NULL)
        return -1;
    r.p = (const unsigned char *)data;
    r.end = r.p + len;
    r.bad = 0;
    for (;;) {                          /* header lines up to the blank one */
        const unsigned char *nl = memchr(r.p, '\n', (size_t)(r.end - r.p));
        if (nl == NULL) { free(data); return -1; }
        if (nl == r.p) { r.p++; break; }
        r.p = nl + 1;
    }
    objsize = (int)rd_int(&r, 2) - 283;
    for (k = 0; k < 4; k++)
        rd_str(&r);
    while (*rd_str(&r) && !r.bad)
        ;
    oc->nobj = rd_int(&r, objsize);
    if (r.bad || oc->nobj < 0 || oc->nobj > (long)len) {
        free(data);
        return -1;
    }
    oc->mod = calloc((size_t)oc->nobj + 1, sizeof(long));
    oc->nsargs = calloc((size_t)oc->nobj + 1, sizeof(int));
    oc->rec = calloc((size_t)oc->nobj + 1, sizeof(long));
    oc->data = data;
    oc->len = len;
    oc->objsize = objsize;
    while (pending > 0 && !r.bad) {     /* pre-order tree */
        int b = (int)rd_int(&r, 1);
        pending--;
        if (b == 2)
            pending += 8;
        else if (b == 1)
            r.p += objsize * rd_int(&r, objsize);
        else if (b != 0)
            r.bad = 1;
    }
    for (k = 0; k < 256; k++)
        map[k] = -1;
    for (k = 0; !r.bad; k++) {
        const char *n = rd_str(&r);
        if (!*n)
            break;
        if (k < 256)
            map[k] = rad_type_index(n);
    }
    memcpy(oc->map, map, sizeof map);
    while (!r.bad) {
        long at = (long)(r.p - (const unsigned char *)data);
        int ty = (int)(rd_int(&r, 1) & 0xff), ns, nr;
        if (ty == 0xff)
            break;
        if (oc->nlisted < oc->nobj) {
            oc->rec[oc->nlisted] = at;
            oc->mod[oc->nlisted] = rd_int(&r, objsize);
        } else
            r.bad = 1;
        rd_str(&r);
        ns = (int)rd_int(&r, 2);
        if (!r.bad)
            oc->nsargs[oc->nlisted] = ns;
        while (ns-- > 0)
            rd_str(&r);
        nr = (int)rd_int(&r, 2);
        r.p += 5L * nr;
        if (r.p > r.end || map[ty] < 0)
            r.bad = 1;
        else
            oc->ntype[map[ty]]++;
        oc->nlisted++;
    }
    return r.bad ? -1 : 0;
}

/* The type an object has after oconv's checks (spec §1.8), which is what
** a frozen octree stores: negative radii flip, equal-radius cones become
** cylinders. */
static int frozen_type(const RadObj *o)
{
    const double T = RC_FTINY;
    switch (o->type) {
    case RAD_SPHERE: case RAD_BUBBLE:
        if (o->nfargs == 4 && o->fargs[3] < -T)
            return o->type == RAD_SPHERE ? RAD_BUBBLE : RAD_SPHERE;
        return o->type;
    case RAD_CYLINDER: case RAD_TUBE:
        if (o->nfargs == 7 && o->fargs[6] < -T)
            return o->type == RAD_CYLINDER ? RAD_TUBE : RAD_CYLINDER;
        return o->type;
    case RAD_CONE: case RAD_CUP: {
        int ty = o->type, s0, s1;
        double r0, r1;
        if (o->nfargs != 8)
            return ty;
        s0 = o->fargs[6] > T ? 1 : o->fargs[6] < -T ? -1 : 0;
        s1 = o->fargs[7] > T ? 1 : o->fargs[7] < -T ? -1 : 0;
        if (s0 + s1 == 0)
            return ty;
        if (s0 < 0 || s1 < 0)
            ty = ty == RAD_CONE ? RAD_CUP : RAD_CONE;
        r0 = o->fargs[6] * s0;
        r1 = o->fargs[7] * s1;
        if (!(r1 - r0 > T) && !(r0 - r1 > T))
            ty = ty == RAD_CONE ? RAD_CYLINDER : RAD_TUBE;
        return ty;
    }
    default:
        return o->type;
    }
}

/* A real as a frozen octree writes it (spec §3.2). */
static void encode_real(double x, unsigned char out[5])
{
    int e;
    double m = frexp(x, &e);
    long M = (long)(m * 2147483647.0);
    if (e > 127) {
        M = M < 0 ? -2147483647L : 2147483647L;
        e = 127;
    } else if (e < -128) {
        M = 0;
        e = 0;
    }
    out[0] = (unsigned char)((unsigned long)M >> 24);
    out[1] = (unsigned char)((unsigned long)M >> 16);
    out[2] = (unsigned char)((unsigned long)M >> 8);
    out[3] = (unsigned char)M;
    out[4] = (unsigned char)e;
}

/* Does the object carry reals that oconv's checks may alter (§1.8)? */
static int reals_may_change(const RadObj *o)
{
    int i;
    if (frozen_type(o) != o->type)
        return 1;
    switch (o->type) {
    case RAD_SPHERE: case RAD_BUBBLE: case RAD_CONE: case RAD_CUP:
    case RAD_CYLINDER: case RAD_TUBE: case RAD_RING:
        for (i = 3; i < o->nfargs; i++)
            if (o->fargs[i] < 0)
                return 1;
        return 0;
    default:
        return 0;
    }
}

/* Compare object i with its frozen record: identifier, strings, and the
** reals byte for byte (unless oconv may have altered them).  Returns 0
** or -1 after a FAILF. */
static int same_record(Tst *t, const char *name, const OctCounts *oc, const RadObj *o,
                       long i, long *skipped)
{
    Rd r;
    const char *id;
    int ns, nr, k;
    r.p = (const unsigned char *)oc->data + oc->rec[i];
    r.end = (const unsigned char *)oc->data + oc->len;
    r.bad = 0;
    k = oc->map[rd_int(&r, 1) & 0xff];
    if (k != frozen_type(o)) {
        FAILF("%s: object %ld '%s': type %s, octree has %s", name, i, o->id,
              rad_type_name(frozen_type(o)), k >= 0 ? rad_type_name(k) : "?");
        return -1;
    }
    rd_int(&r, oc->objsize);
    id = rd_str(&r);
    if (strcmp(id, o->id) != 0) {
        FAILF("%s: object %ld: id '%s', octree has '%s'", name, i, o->id, id);
        return -1;
    }
    ns = (int)rd_int(&r, 2);
    for (k = 0; k < ns; k++) {
        const char *sa = rd_str(&r);
        if (k < o->nsargs && strcmp(sa, o->sargs[k]) != 0) {
            FAILF("%s: object %ld '%s': string %d '%s', octree has '%s'", name, i, o->id,
                  k + 1, o->sargs[k], sa);
            return -1;
        }
    }
    nr = (int)rd_int(&r, 2);
    if (reals_may_change(o)) {
        (*skipped)++;
        return 0;
    }
    if (nr != o->nfargs) {
        FAILF("%s: object %ld '%s': %d reals, octree has %d", name, i, o->id, o->nfargs, nr);
        return -1;
    }
    for (k = 0; k < nr; k++) {
        unsigned char b[5];
        encode_real(o->fargs[k], b);
        if (r.end - r.p < 5 || memcmp(b, r.p, 5) != 0) {
            FAILF("%s: object %ld '%s': real %d (%.17g) differs from the octree", name, i,
                  o->id, k + 1, o->fargs[k]);
            return -1;
        }
        r.p += 5;
    }
    return 0;
}

/* chdir into the directory of a fixture scene (its commands run there)
** and back. */
static int enter_scenes(Tst *t, const char *rel, char *old, size_t n)
{
    const char *p = tst_fixture(rel);
    char dir[4096], *slash;
    if (p == NULL) {
        tst_skip(t, "fixture %s not found", rel);
        return -1;
    }
    snprintf(dir, sizeof dir, "%s", p);
    if ((slash = strrchr(dir, '/')) != NULL)
        *slash = '\0';
    if (getcwd(old, n) == NULL || chdir(dir) != 0) {
        FAILF("cannot enter %s", dir);
        return -1;
    }
    return 0;
}

static void scene_vs_octree_in(Tst *t, const char *name, const char *sdir, const char *odir)
{
    char rad[64], oct[64], old[4096], octpath[4096];
    const char *p;
    OctCounts oc;
    RadScene *sc;
    RcErr err;
    long mine[RAD_NTYPES], skipped = 0;
    int32_t i;
    int k, same = 1;
    snprintf(rad, sizeof rad, "%s/%s.rad", sdir, name);
    snprintf(oct, sizeof oct, "%s/%s.oct", odir, name);
    if ((p = tst_fixture(oct)) == NULL) {
        tst_skip(t, "fixture %s not found", oct);
        return;
    }
    snprintf(octpath, sizeof octpath, "%s", p);
    if (tst_fixture(rad) == NULL) {
        tst_skip(t, "fixture %s not found", rad);
        return;
    }
    if (oct_counts(octpath, &oc) < 0) {
        FAILF("cannot parse %s", octpath);
        oc_free(&oc);
        return;
    }
    CHECK_EQ_INT(oc.nlisted, oc.nobj);
    if (enter_scenes(t, rad, old, sizeof old) < 0)
        return;
    snprintf(rad, sizeof rad, "%s.rad", name);
    sc = rad_scene_new(NULL);
    if (rad_read_input(sc, rad, &err) < 0) {
        char buf[2048];
        FAILF("%s: %s", name, rc_err_text(&err, buf, sizeof buf));
    } else {
        CHECK_EQ_INT(sc->nobj, oc.nobj);
        memset(mine, 0, sizeof mine);
        for (i = 0; i < sc->nobj; i++)
            mine[frozen_type(&sc->obj[i])]++;
        for (k = 0; k < RAD_NTYPES; k++)
            if (mine[k] != oc.ntype[k]) {
                FAILF("%s: %s: read %ld, octree has %ld", name, rad_type_name(k),
                      mine[k], oc.ntype[k]);
                same = 0;
            }
        /* modifier resolution (§1.5) and alias arguments, object by object */
        for (i = 0; i < sc->nobj && i < oc.nobj && same; i++)
            if (sc->obj[i].mod != oc.mod[i] || sc->obj[i].nsargs != oc.nsargs[i]) {
                FAILF("%s: object %ld '%s': modifier %ld, %d strings; octree has %ld, %d",
                      name, (long)i, sc->obj[i].id, (long)sc->obj[i].mod,
                      sc->obj[i].nsargs, oc.mod[i], oc.nsargs[i]);
                same = 0;
            }
        for (i = 0; i < sc->nobj && i < oc.nobj && same; i++)
            if (same_record(t, name, &oc, &sc->obj[i], (long)i, &skipped) < 0)
                same = 0;
        if (same)
            tst_note(t, "%s: %ld objects; types, modifiers, ids, strings and reals as in %s "
                     "(reals of %ld altered objects not compared)", name, (long)sc->nobj,
                     oct, skipped);
    }
    rad_scene_free(sc);
    oc_free(&oc);
    if (chdir(old) != 0)
        FAILF("cannot return to %s", old);
}

static void scene_vs_octree(Tst *t, const char *name)
{
    scene_vs_octree_in(t, name, "scenes", "octrees");
}

TEST(rad_scene_meshes)  { scene_vs_octree_in(t, "meshes", "meshes", "meshes"); }
TEST(rad_scene_prims)   { scene_vs_octree(t, "prims"); }
TEST(rad_scene_chair)   { scene_vs_octree(t, "chair"); }
TEST(rad_scene_inst)    { scene_vs_octree(t, "inst"); }
TEST(rad_scene_office)  { scene_vs_octree(t, "office"); }
TEST(rad_scene_balls)   { scene_vs_octree(t, "balls"); }
TEST(rad_scene_terrain) { scene_vs_octree(t, "terrain"); }

TEST(rad_scene_cmds)
{
    char *argv[] = { "genbox", "m", "b", "1", "1", "1", NULL };
    RcBuf b = {0};
    RcErr err;
    /* needs the built-in genbox and xform (rad/genbox.c, rad/xform.c) */
    if (rad_genbox_main(6, argv, &b, &err) < 0 && strstr(err.msg, "not available")) {
        tst_skip(t, "built-in xform/genbox not available yet");
        rc_buf_free(&b);
        return;
    }
    rc_buf_free(&b);
    scene_vs_octree(t, "cmds");
}

TEST(rad_scene_chairpart)
{
    char old[4096];
    RadScene *sc;
    RcErr err;
    /* a part made to be included: give it the materials its includer has */
    static const char mats[] = "void plastic fabric 0 0 5 .2 .2 .5 0 0\n"
        "void plastic black 0 0 5 .04 .04 .04 0 0\nvoid metal steel 0 0 5 .6 .6 .6 .9 0\n"
        "void plastic wood 0 0 5 .4 .3 .1 0 0\n";
    if (enter_scenes(t, "scenes/chairpart.rad", old, sizeof old) < 0)
        return;
    sc = rad_scene_new(NULL);
    if (rad_read_text(sc, "materials", ".", mats, strlen(mats), &err) < 0
        || rad_read_input(sc, "chairpart.rad", &err) < 0) {
        char buf[2048];
        FAILF("%s", rc_err_text(&err, buf, sizeof buf));
    }
    CHECK(sc->nobj > 4 + 9);    /* nine records and a !genbox box */
    rad_scene_free(sc);
    if (chdir(old) != 0)
        FAILF("cannot return to %s", old);
}

/* ---- raycost check ------------------------------------------------------- */

static void write_file(const char *dir, const char *name, const char *text)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    tst_write_file(path, text);
}

/* Run `raycost check [opts] name` in dir; return status, stderr in *err. */
static int run_check(const char *dir, const char *opts, const char *name, char **out,
                     char **err)
{
    char cmd[9000];
    snprintf(cmd, sizeof cmd, "cd '%s' && timeout 60 '%s' check %s %s", dir, tst_raycost(),
             opts, name);
    return tst_run(cmd, out, NULL, err);
}

/* The file must make check fail, with stderr holding `where` (file:line:)
** followed somewhere by `what`. */
static void bad_scene(Tst *t, const char *name, const char *text, const char *opts,
                      const char *where, const char *what)
{
    const char *dir = tst_tmpdir();
    char *out = NULL, *err = NULL;
    int st;
    if (text)
        write_file(dir, name, text);
    st = run_check(dir, opts, name, &out, &err);
    if (st == 0 || st == -1 || st >= 124)
        FAILF("%s: exit status %d (want 1)", name, st);
    if (!err || !strstr(err, where) || !strstr(strstr(err, where), what))
        FAILF("%s: stderr '%s' lacks '%s ... %s'", name, err ? err : "", where, what);
    free(out);
    free(err);
}

TEST(rad_check_bad_inputs)
{
    bad_scene(t, "quote.rad", "void plastic red\n0\n0\n5 .5 .5 .5 0 0\n\n"
              "red sphere \"s1 0 0 4 0 0 0 1\n", "", "quote.rad:6:", "unterminated quote");
    bad_scene(t, "few.rad", "void plastic red\n0\n0\n5 .5 .5 .5\n0\n", "",
              "few.rad:5:", "end of input after 4 of 5 reals");
    bad_scene(t, "nonnum.rad", "void plastic red\n0\n0\n5 .5 .5 x5 0 0\n", "",
              "nonnum.rad:4:", "'x5' is not a number");
    bad_scene(t, "unkmod.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
              "blue sphere s 0 0 4 0 0 0 1\n", "", "unkmod.rad:2:", "undefined modifier 'blue'");
    bad_scene(t, "unktype.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
              "red sphear s 0 0 4 0 0 0 1\n", "", "unktype.rad:2:", "unknown type 'sphear'");
    bad_scene(t, "missing.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n\n!xform nothere.rad\n",
              "", "missing.rad:3:", "nothere.rad");
    bad_scene(t, "nothere.rad", NULL, "", "nothere.rad", "cannot open");
    bad_scene(t, "self.rad", "# includes itself\n!xform -t 1 0 0 self.rad\n", "",
              "self.rad:2:", "nested deeper than 32");
    bad_scene(t, "hostile.rad", "void plastic red 0 0 9999999999 1 2 3\n", "",
              "hostile.rad:1:", "too large");
    bad_scene(t, "hostile2.rad", "void polygon p 0 0 2000000 1 2 3\n", "",
              "hostile2.rad:1:", "left");
    bad_scene(t, "hostile3.rad", "void plastic red 99999999999999999999999 a\n", "",
              "hostile3.rad:1:", "too large");
    bad_scene(t, "genblinds.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
              "!genblinds red s .1 1 1 20 0\n", "", "genblinds.rad:2: command 'genblinds red",
              "not run; pass --allow-commands to run shell commands from scene files");
    write_file(tst_tmpdir(), "tri.rad", "void polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n");
    bad_scene(t, "big.rad", "void plastic m 0 0 0\n!xform -a 20000 -t 1 0 0 tri.rad\n",
              "-M 1M", "big.rad:2:", "memory limit reached");
    bad_scene(t, "cmdquote.rad", "!xform -n \"abc chair.rad\n", "",
              "cmdquote.rad:1: command 'xform -n \"abc", "unterminated quote");
    bad_scene(t, "degen.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
              "red polygon p 0 0 6 0 0 0 1 0 0\n", "", "degen.rad:2:", "3 or more vertices");
    bad_scene(t, "matargs.rad", "void plastic red 0 0 3 .5 .5 .5\n"
              "red sphere s 0 0 4 0 0 0 1\n", "", "matargs.rad:1:", "plastic 'red' needs 5 reals");
    bad_scene(t, "noinst.rad", "void instance i 1 nothere.oct 0 0\n", "",
              "noinst.rad:1:", "cannot find octree 'nothere.oct'");
    write_file(tst_tmpdir(), "part.rad", "# a part\n\nred sphear s 0 0 4 0 0 0 1\n");
    bad_scene(t, "nested.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
              "!xform -a 2 -t 1 0 0 part.rad\n", "", "nested.rad:2: in '!xform -a 2 -t 1 0 0 "
              "part.rad': part.rad:3:", "sphear");
}

/* Each fixture scene: check exits 0 and lists as many objects as the
** frozen octree holds. */
TEST(rad_check_fixture_scenes)
{
    static const char *names[] = { "prims", "chair", "inst", "cmds", "office", "balls",
                                   "terrain", "meshes" };
    size_t k;
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        const char *sdir = strcmp(names[k], "meshes") ? "scenes" : "meshes";
        const char *odir = strcmp(names[k], "meshes") ? "octrees" : "meshes";
        char rad[64], oct[64], dir[4096], want[64], *slash, *out = NULL, *err = NULL;
        OctCounts oc;
        const char *p;
        int st;
        snprintf(oct, sizeof oct, "%s/%s.oct", odir, names[k]);
        snprintf(rad, sizeof rad, "%s/%s.rad", sdir, names[k]);
        memset(&oc, 0, sizeof oc);
        if ((p = tst_fixture(oct)) == NULL || oct_counts(p, &oc) < 0) {
            tst_note(t, "%s: octree missing, skipped", names[k]);
            oc_free(&oc);
            continue;
        }
        oc_free(&oc);
        if ((p = tst_fixture(rad)) == NULL) {
            tst_note(t, "%s: scene missing, skipped", names[k]);
            continue;
        }
        snprintf(dir, sizeof dir, "%s", p);
        slash = strrchr(dir, '/');
        *slash = '\0';
        snprintf(rad, sizeof rad, "%s.rad", names[k]);
        if (!strcmp(names[k], "meshes")) {
            char rtm[4200];
            snprintf(rtm, sizeof rtm, "%s/land.rtm", dir);
            if (access(rtm, R_OK) != 0) {
                tst_note(t, "meshes: %s lacks land.rtm (incomplete copy), skipped", dir);
                continue;
            }
        }
        st = run_check(dir, "", rad, &out, &err);
        snprintf(want, sizeof want, "objects: %ld\n", oc.nobj);
        if (st != 0 || !out || !strstr(out, want) || !strstr(out, ": usable"))
            FAILF("%s: status %d, stdout '%.300s', stderr '%.300s'", names[k], st,
                  out ? out : "", err ? err : "");
        free(out);
        free(err);
        out = err = NULL;
        st = run_check(dir, "--json", rad, &out, &err);
        snprintf(want, sizeof want, "\"objects\": %ld,", oc.nobj);
        if (st != 0 || !out || !strstr(out, want) || !strstr(out, "\"usable\": true"))
            FAILF("%s --json: status %d, stdout '%.300s'", names[k], st, out ? out : "");
        free(out);
        free(err);
    }
}

/* What Radiance accepts gives warnings and exit 0. */
TEST(rad_check_warnings)
{
    const char *dir = tst_tmpdir();
    char *out = NULL, *err = NULL;
    int st;
    write_file(dir, "warn.rad",
               "void plastic red 0 0 5 .5 .5 .5 0 0\n"
               "void plastic spare 0 0 5 .5 .5 .5 0 0\n"
               "red polygon flat 0 0 9 0 0 0 1 0 0 2 0 0\n"                   /* 3 */
               "red polygon bent 0 0 12 0 0 0 1 0 0 1 1 0 0 1 .5\n"           /* 4 */
               "red sphere zero 0 0 4 0 0 0 0\n"                              /* 5 */
               "red sphere neg 0 0 4 0 0 0 -1\n"                              /* 6 */
               "red cone c 0 0 8 1 1 1 1 1 1 1 .5\n"                          /* 7 */
               "red cylinder cy 0 0 7 0 0 0 0 0 1 0\n"                        /* 8 */
               "void sphere nomat 0 0 4 0 0 0 1\n"                            /* 9 */
               "void colorpict pic 7 r g b nothere.hdr picture.cal u v 0 0\n");
    st = run_check(dir, "", "warn.rad", &out, &err);
    CHECK_EQ_INT(st, 0);
    CHECK(err && strstr(err, "warn.rad:3: warning: polygon 'flat' has zero area"));
    CHECK(err && strstr(err, "warn.rad:4: warning: polygon 'bent' is badly non-planar"));
    CHECK(err && strstr(err, "warn.rad:5: warning: sphere 'zero' has zero radius"));
    CHECK(err && strstr(err, "warn.rad:6: warning: sphere 'neg' has negative radius"));
    CHECK(err && strstr(err, "warn.rad:7: warning: cone 'c' has a zero-length axis"));
    CHECK(err && strstr(err, "warn.rad:8: warning: cylinder 'cy'"));
    CHECK(err && strstr(err, "warn.rad:9: warning: sphere 'nomat' has modifier void"));
    CHECK(err && strstr(err, "warn.rad:10: warning: colorpict 'pic': file 'nothere.hdr'"));
    CHECK(out && strstr(out, "materials unused: 1\n  spare"));
    CHECK(out && strstr(out, "9 warnings: usable"));
    free(out);
    free(err);
    /* many of one kind: the first ten, then a count */
    {
        char text[20000];
        size_t n = 0;
        int k;
        for (k = 0; k < 30; k++)
            n += (size_t)snprintf(text + n, sizeof text - n,
                                  "void sphere s%d 0 0 4 0 0 0 1\n", k);
        write_file(dir, "many.rad", text);
    }
    st = run_check(dir, "", "many.rad", &out, &err);
    CHECK_EQ_INT(st, 0);
    CHECK(err && strstr(err, "many.rad:10: warning: sphere 's9'")
          && !strstr(err, "'s10'") && strstr(err, "... and 20 more warnings like"));
    CHECK(out && strstr(out, "30 warnings: usable"));
    free(out);
    free(err);
    st = run_check(dir, "--json", "warn.rad", &out, &err);
    CHECK_EQ_INT(st, 0);
    CHECK(out && strstr(out, "\"usable\": true") && strstr(out, "\"sphere\": 3")
          && strstr(out, "{\"file\": \"warn.rad\", \"line\": 3, \"message\": \"polygon 'flat'"));
    free(out);
    free(err);
}

/* With --allow-commands other commands run through sh, in place. */
TEST(rad_check_shell_commands)
{
    const char *dir = tst_tmpdir();
    char *out = NULL, *err = NULL;
    int st;
    write_file(dir, "sh.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
               "!echo red sphere s1 0 0 4 1 2 3 \\\n  4\n"
               "!printf 'red sphere s2 0 0 4 1 2 3 4\\n' | cat | xform -t 1 0 0\n"
               "red sphere s3 0 0 4 0 0 0 1\n");
    st = run_check(dir, "--allow-commands", "sh.rad", &out, &err);
    CHECK_EQ_INT(st, 0);
    CHECK(out && strstr(out, "objects: 4\n") && strstr(out, "sphere              3"));
    free(out);
    free(err);
    write_file(dir, "shbad.rad", "void plastic red 0 0 5 .5 .5 .5 0 0\n"
               "!echo red sphere s1 0 0 4 1 2 3 q\n");
    bad_scene(t, "shbad.rad", NULL, "--allow-commands", "shbad.rad:2: in '!echo red sphere",
              "line 1 of its output: bad arguments for sphere 's1'");
    bad_scene(t, "shbad.rad", NULL, "", "shbad.rad:2: command 'echo red sphere", "not run");
}

/* Command lines are split the way sh would split them. */
TEST(rad_command_split)
{
    RadOptions opt = { 0, 0, 0 };
    static const struct { const char *cmd; int ok; const char *want; } c[] = {
        { "genbox m 'b'x 1 1 1", 1, "m polygon bx.1540" },
        { "genbox m \"b\"\\.y 1 1 1 | xform -n \"p\"'q'", 1, "m polygon pq.b.y.1540" },
        { "genbox m b 1 1 1 \\\n -i", 1, "# genbox m b 1 1 1 -i" },
        { "genbox m b 1 1 1 # a comment", 1, "# genbox m b 1 1 1\n" },
        { "/usr/local/bin/genbox m b 1 1 1", 1, "m polygon b.1540" },
        { "genbox m b 1 1 1 > out.rad", 0, "not run" },
        { "genbox m b 1 1 1; rm -rf x", 0, "not run" },
        { "genbox m b $HOME 1 1", 0, "not run" },
        { "genbox m b 1 1 1 | ", 0, "empty command" },
        { "genbox m 'b 1 1 1", 0, "unterminated quote" },
    };
    size_t k;
    for (k = 0; k < sizeof c / sizeof c[0]; k++) {
        RcBuf out = {0};
        RcErr err;
        int rc;
        memset(&err, 0, sizeof err);
        rc = rad_run_command(&opt, ".", c[k].cmd, NULL, 0, &out, 1, &err);
        if (c[k].ok && (rc != 0 || !out.s || !strstr(out.s, c[k].want)))
            FAILF("'%s': rc %d, %s, output '%.200s'", c[k].cmd, rc, err.msg,
                  out.s ? out.s : "");
        if (!c[k].ok && (rc == 0 || !strstr(err.msg, c[k].want)))
            FAILF("'%s': rc %d, message '%s' (want '%s')", c[k].cmd, rc, err.msg, c[k].want);
        rc_buf_free(&out);
    }
}

TEST(rad_lex_long_command)
{
    /* a !line takes at most 2047 characters; the rest is scene text */
    size_t n = 2047 + 10;
    char *text = malloc(n + 1);
    RadLex lx;
    RcBuf b = {0};
    char w[LEX_WORDMAX + 1];
    memset(text, 'c', n);
    text[0] = '!';
    memcpy(text + 2047, " rest\\\nx\n", 10);
    lex_init(&lx, "t", text, n);
    lex_command_line(&lx, &b);
    CHECK_EQ_INT(b.len, 2047);
    CHECK(lex_word(&lx, w) && strcmp(w, "rest\\") == 0);
    CHECK(lex_word(&lx, w) && strcmp(w, "x") == 0 && lx.word_line == 2);
    rc_buf_free(&b);
    free(text);
}
