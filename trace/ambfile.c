/*
** ambfile.c — Radiance's ambient file (-af): the records a render left
** behind are loaded at start, so a render reusing the file makes fewer
** new records (often none), exactly the cost difference raycost must
** see.  Writing new records back is possible but off unless asked for:
** raycost's sample values are only as good as its shading, and a render
** that reused them would show them.
**
** The file (Radiance's ambio.c, 3 colour channels):
**
**     text header, lines up to an empty one: "#?RADIANCE", the command,
**         ..., NCOMP=3, FORMAT=Radiance_ambval
**     magic      2 bytes   561, big-endian
**     records, 67 bytes each:
**       OFFSET SIZE  FIELD
**        0      1    level
**        1      5    weight      (portable float: 4-byte signed mantissa
**        6     15    position x3  scaled by 2^31-1, then 1 exponent byte)
**       21      4    normal, direction code (below)
**       25      4    u axis, direction code
**       29     10    radii x2
**       39     10    position gradient x2
**       49     10    direction gradient x2
**       59      4    leak flags
**       63      4    value, RGBE
**     Integers are big-endian, two's complement.
**
** A direction code packs a unit vector in 32 bits: the signs (bits 0-2),
** which component is largest (bits 3-4), and two 13-bit magnitudes
** scaled by (2^13 - .5) sqrt(2); the largest component is implied.
*/
#include "trace/ambint.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#define AMB_MAGIC    561
#define AMB_RECSIZE  67
#define AMB_FORMAT   "Radiance_ambval"
#define DC_SCALE     11584.5        /* ((1 << 13) - .5) * sqrt(2) */
#define DC_XNEG      01
#define DC_YNEG      02
#define DC_ZNEG      04
#define DC_1X        010
#define DC_2Z        020
#define DC_1SHIFT    5
#define DC_2SHIFT    18
#define DC_MASK      0x1fff
#define AMB_MAXHEAD  100000         /* header lines at most */

int32_t amb_dir_encode(const double v[3])
{
    uint32_t dc = 0, cd[3], cm;
    for (int i = 0; i < 3; i++) {
        double m = v[i] < 0 ? -v[i] : v[i];
        cd[i] = (uint32_t)(m * DC_SCALE + .5);
        if (cd[i] > DC_MASK) cd[i] = DC_MASK;
        if (v[i] < 0)
            dc |= DC_XNEG << i;
    }
    if (!(cd[0] | cd[1] | cd[2]))
        return 0;
    if (cd[0] <= cd[1]) {
        dc |= DC_1X | cd[0] << DC_1SHIFT;
        cm = cd[1];
    } else {
        dc |= cd[1] << DC_1SHIFT;
        cm = cd[0];
    }
    if (cd[2] <= cm)
        dc |= DC_2Z | cd[2] << DC_2SHIFT;
    else
        dc |= cm << DC_2SHIFT;
    return dc ? (int32_t)dc : DC_1X;
}

void amb_dir_decode(double v[3], int32_t code)
{
    static const int where[4][3] = { {1,0,2}, {0,1,2}, {1,2,0}, {0,2,1} };
    uint32_t dc = (uint32_t)code;
    if (!dc) {
        v[0] = v[1] = v[2] = 0;
        return;
    }
    int w = ((dc & DC_2Z) != 0) << 1 | ((dc & DC_1X) != 0);
    double d1 = (dc >> DC_1SHIFT & DC_MASK) * (1./DC_SCALE);
    double d2 = (dc >> DC_2SHIFT & DC_MASK) * (1./DC_SCALE);
    double rest = 1. - d1*d1 - d2*d2;
    v[where[w][0]] = d1;
    v[where[w][1]] = d2;
    v[where[w][2]] = rest > 0 ? sqrt(rest) : 0;
    for (int i = 0; i < 3; i++)
        if (dc & (DC_XNEG << i))
            v[i] = -v[i];
}

/* ---- reading ------------------------------------------------------------ */

typedef struct Reader {
    const unsigned char *b;
    size_t n, at;
} Reader;

static long get_int(Reader *r, int size)
{
    long v = (signed char)r->b[r->at++];
    while (--size > 0)
        v = v * 256 + r->b[r->at++];
    return v;
}

static double get_flt(Reader *r)
{
    long m = get_int(r, 4);
    int e = (int)get_int(r, 1);
    return oct_real_decode(m, e);
}

static int atoi_len(const char *s, size_t n)
{
    size_t k = 0;
    int v = 0;
    while (k < n && (s[k] == ' ' || s[k] == '\t'))
        k++;
    if (k == n || s[k] < '0' || s[k] > '9')
        return -1;
    for (; k < n && s[k] >= '0' && s[k] <= '9' && v < 100000; k++)
        v = v*10 + (s[k] - '0');
    return v;
}

static int bad_flt(double x) { return !(x >= -RC_FHUGE && x <= RC_FHUGE); }

/* One record at r (AMB_RECSIZE bytes there); 0 if it fails Radiance's
** consistency checks. */
static int read_record(Reader *r, AmbRec *rec)
{
    memset(rec, 0, sizeof *rec);
    rec->lvl = (int)(get_int(r, 1) & 0xff);
    double w = get_flt(r), v[3];
    rec->weight = (float)w;
    for (int k = 0; k < 3; k++)
        rec->pos[k] = (float)(v[k] = get_flt(r));
    int32_t nd = (int32_t)get_int(r, 4), ud = (int32_t)get_int(r, 4);
    double ra[2], gp[2], gd[2];
    for (int k = 0; k < 2; k++) ra[k] = get_flt(r);
    for (int k = 0; k < 2; k++) gp[k] = get_flt(r);
    for (int k = 0; k < 2; k++) gd[k] = get_flt(r);
    rec->corral = (uint32_t)get_int(r, 4);
    unsigned char rgbe[4];
    float col[3];
    memcpy(rgbe, r->b + r->at, 4);
    r->at += 4;
    trc_color_from_rgbe(rgbe, col);
    for (int k = 0; k < 2; k++) {
        rec->rad[k] = (float)ra[k];
        rec->gpos[k] = (float)gp[k];
        rec->gdir[k] = (float)gd[k];
    }
    for (int k = 0; k < 3; k++)
        rec->val[k] = col[k];
    amb_dir_decode(rec->ndir, nd);
    amb_dir_decode(rec->udir, ud);
    if (bad_flt(v[0]) || bad_flt(v[1]) || bad_flt(v[2]) || !nd || !ud)
        return 0;
    if (!(w > 0 && w <= 1))
        return 0;
    if (!(rec->rad[0] > 0 && ra[0] < RC_FHUGE) || !(rec->rad[1] > 0 && ra[1] < RC_FHUGE) ||
        rec->rad[0] > rec->rad[1] + RC_FTINY)   /* float radii: no underflow to 0 */
        return 0;
    if (bad_flt(gp[0]) || bad_flt(gp[1]) || bad_flt(gd[0]) || bad_flt(gd[1]))
        return 0;
    return 1;
}

/* The header: up to an empty line.  Only FORMAT= and NCOMP= matter. */
static int read_header(Reader *r, const char *path, RcErr *err)
{
    int nlines = 0, format_ok = 0;
    for (;;) {
        size_t beg = r->at;
        while (r->at < r->n && r->b[r->at] != '\n')
            r->at++;
        if (r->at >= r->n)
            return rc_fail(err, path, 0, "bad ambient file: its header does not end");
        size_t len = r->at++ - beg;
        const char *line = (const char *)r->b + beg;
        if (len == 0 || (len == 1 && line[0] == '\r'))
            break;
        if (++nlines > AMB_MAXHEAD)
            return rc_fail(err, path, 0, "bad ambient file: header over %d lines", AMB_MAXHEAD);
        if (len >= 7 && !memcmp(line, "FORMAT=", 7)) {
            size_t k = 7;
            while (k < len && (line[k] == ' ' || line[k] == '\t'))
                k++;
            size_t e = len;
            while (e > k && (line[e-1] == ' ' || line[e-1] == '\t' || line[e-1] == '\r'))
                e--;
            if (e - k != strlen(AMB_FORMAT) || memcmp(line + k, AMB_FORMAT, e - k))
                return rc_fail(err, path, 0, "not an ambient file (FORMAT=%.*s)",
                               (int)(e - k > 64 ? 64 : e - k), line + k);
            format_ok = 1;
        } else if (len >= 6 && !memcmp(line, "NCOMP=", 6)) {
            int nc = atoi_len(line + 6, len - 6);
            if (nc != 3)
                return rc_fail(err, path, 0,
                               "ambient file with %d colour channels: only 3 are supported", nc);
        }
    }
    (void)format_ok;            /* Radiance accepts a file without FORMAT= too */
    if (r->n - r->at < 2 || get_int(r, 2) != AMB_MAGIC)
        return rc_fail(err, path, 0, "bad ambient file: no magic number after the header");
    return 0;
}

/* The whole file into memory (a binary file: no text reader).  1 with
** *data, 0 if the file does not exist, -1 with err. */
static int slurp(const char *path, unsigned char **data, size_t *len, RcErr *err)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        if (errno == ENOENT)
            return 0;               /* Radiance would start a new file */
        return rc_fail(err, path, 0, "cannot open ambient file: %s", strerror(errno));
    }
    size_t cap = 0, n = 0;
    unsigned char *b = NULL;
    for (;;) {
        if (rc_grow((void **)&b, &cap, n + 65536, 1) < 0) {
            fclose(fp);
            rc_free(b);
            return rc_fail(err, path, 0, "out of memory reading the ambient file");
        }
        size_t got = fread(b + n, 1, cap - n, fp);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        rc_free(b);
        return rc_fail(err, path, 0, "error reading the ambient file");
    }
    *data = b;
    *len = n;
    return 1;
}

int amb_file_load(TrcAmb *a, const char *path, RcErr *err)
{
    unsigned char *data = NULL;
    size_t len = 0;
    int got = slurp(path, &data, &len, err);
    if (got <= 0)
        return got;
    Reader r = { data, len, 0 };
    if (read_header(&r, path, err) < 0) {
        rc_free(data);
        return -1;
    }
    long n = 0;
    while (r.n - r.at >= AMB_RECSIZE) {
        AmbRec rec;
        if (!read_record(&r, &rec)) {
            r.at -= AMB_RECSIZE;
            break;
        }
        if (amb_cache_insert(a, &rec) < 0) {
            rc_free(data);
            return rc_fail(err, path, 0, "out of memory loading the ambient file (%ld records)", n);
        }
        n++;
    }
    if (r.at != r.n)        /* as Radiance: warn, keep what was good */
        rc_warn(path, 0, "ignoring the last %zu values of the ambient file (corrupted)",
                (r.n - r.at + AMB_RECSIZE - 1) / AMB_RECSIZE);
    rc_free(data);
    a->nloaded = (size_t)n;
    return 0;
}

/* ---- writing ------------------------------------------------------------ */

static void put_int(FILE *fp, long v, int size)
{
    while (size-- > 0)
        putc((int)((unsigned long)v >> (8*size) & 0xff), fp);
}

static void put_flt(FILE *fp, double f)
{
    long m;
    int e;
    oct_real_encode(f, &m, &e);
    put_int(fp, m, 4);
    put_int(fp, e, 1);
}

static void write_record(FILE *fp, const AmbRec *r)
{
    put_int(fp, r->lvl, 1);
    put_flt(fp, r->weight);
    for (int k = 0; k < 3; k++)
        put_flt(fp, r->pos[k]);
    put_int(fp, amb_dir_encode(r->ndir), 4);
    put_int(fp, amb_dir_encode(r->udir), 4);
    for (int k = 0; k < 2; k++) put_flt(fp, r->rad[k]);
    for (int k = 0; k < 2; k++) put_flt(fp, r->gpos[k]);
    for (int k = 0; k < 2; k++) put_flt(fp, r->gdir[k]);
    put_int(fp, (long)r->corral, 4);
    unsigned char rgbe[4];
    trc_rgbe_from_color(r->val, rgbe);
    fwrite(rgbe, 1, 4, fp);
}

static void write_header(FILE *fp, const TrcAmb *a)
{
    fputs("#?RADIANCE\n", fp);
    fprintf(fp, "raycost -av %g %g %g -aw %d -ab %d -aa %g -ad %d -as %d -ar %d\n",
            a->av[0], a->av[1], a->av[2], a->aw, a->ab, a->aa, a->ad, a->as, a->ar);
    fputs("SOFTWARE= raycost\n", fp);
    fputs("WAVELENGTH_SPLITS= 780 588 480 380\nNCOMP=3\n", fp);
    fputs("FORMAT=" AMB_FORMAT "\n\n", fp);
    put_int(fp, AMB_MAGIC, 2);
}

int amb_file_append(const TrcAmb *a, const char *path, RcErr *err)
{
    if (a->nrec <= a->nloaded)
        return 0;
    FILE *fp = fopen(path, "ab");
    if (!fp)
        return rc_fail(err, path, 0, "cannot write the ambient file: %s", strerror(errno));
    if (ftell(fp) == 0)
        write_header(fp, a);
    for (size_t i = a->nloaded; i < a->nrec; i++)
        write_record(fp, &a->rec[i]);
    if (ferror(fp) | (fclose(fp) != 0))
        return rc_fail(err, path, 0, "error writing the ambient file");
    return 0;
}
