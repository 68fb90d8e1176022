/*
** t_report_png.h — a small PNG reader for the report tests: any 8-bit RGB
** or RGBA PNG (deflate with stored, fixed or dynamic Huffman blocks, all
** five row filters), enough for raycost's own pictures and a browser's
** screenshots.  Test code only; written from RFC 1950/1951 and the PNG
** specification.
*/
#ifndef T_REPORT_PNG_H
#define T_REPORT_PNG_H

#include <stdlib.h>
#include <string.h>

typedef struct TpBits {
    const unsigned char *p;
    size_t n, pos;
    unsigned bit;           /* bits taken from p[pos] */
    int bad;
} TpBits;

static unsigned tp_bits(TpBits *s, int k)
{
    unsigned v = 0;
    for (int i = 0; i < k; i++) {
        if (s->pos >= s->n) {
            s->bad = 1;
            return 0;
        }
        v |= (unsigned)((s->p[s->pos] >> s->bit) & 1) << i;
        if (++s->bit == 8) {
            s->bit = 0;
            s->pos++;
        }
    }
    return v;
}

/* A canonical Huffman code: counts per length, symbols by code. */
typedef struct TpHuff {
    short count[16], sym[320];
} TpHuff;

static void tp_huff(TpHuff *h, const unsigned char *len, int n)
{
    short off[16];
    memset(h->count, 0, sizeof h->count);
    for (int i = 0; i < n; i++)
        h->count[len[i]]++;
    h->count[0] = 0;
    off[1] = 0;
    for (int l = 1; l < 15; l++)
        off[l + 1] = (short)(off[l] + h->count[l]);
    for (int i = 0; i < n; i++)
        if (len[i])
            h->sym[off[len[i]]++] = (short)i;
}

static int tp_decode(TpBits *s, const TpHuff *h)
{
    int code = 0, first = 0, index = 0;
    for (int l = 1; l < 16; l++) {
        code |= (int)tp_bits(s, 1);
        if (code - first < h->count[l])
            return h->sym[index + code - first];
        index += h->count[l];
        first = (first + h->count[l]) << 1;
        code <<= 1;
    }
    s->bad = 1;
    return -1;
}

static const short tp_lbase[29] = { 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31,
    35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258 };
static const short tp_lext[29] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3,
    4, 4, 4, 4, 5, 5, 5, 5, 0 };
static const short tp_dbase[30] = { 1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193,
    257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577 };
static const short tp_dext[30] = { 0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8,
    9, 9, 10, 10, 11, 11, 12, 12, 13, 13 };

static int tp_codes(TpBits *s, const TpHuff *lit, const TpHuff *dist, unsigned char *out,
                    size_t cap, size_t *o)
{
    for (;;) {
        int c = tp_decode(s, lit);
        if (s->bad || c < 0)
            return -1;
        if (c < 256) {
            if (*o >= cap)
                return -1;
            out[(*o)++] = (unsigned char)c;
        } else if (c == 256) {
            return 0;
        } else {
            int len, d;
            c -= 257;
            if (c >= 29)
                return -1;
            len = tp_lbase[c] + (int)tp_bits(s, tp_lext[c]);
            d = tp_decode(s, dist);
            if (d < 0 || d >= 30)
                return -1;
            d = tp_dbase[d] + (int)tp_bits(s, tp_dext[d]);
            if ((size_t)d > *o || *o + (size_t)len > cap)
                return -1;
            for (int i = 0; i < len; i++, (*o)++)
                out[*o] = out[*o - (size_t)d];
        }
    }
}

static int tp_dynamic(TpBits *s, TpHuff *lit, TpHuff *dist)
{
    static const unsigned char order[19] = { 16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3,
                                             13, 2, 14, 1, 15 };
    unsigned char len[320] = { 0 };
    TpHuff lens;
    int nlen = (int)tp_bits(s, 5) + 257, ndist = (int)tp_bits(s, 5) + 1;
    int ncode = (int)tp_bits(s, 4) + 4, i = 0;
    for (int k = 0; k < ncode; k++)
        len[order[k]] = (unsigned char)tp_bits(s, 3);
    tp_huff(&lens, len, 19);
    memset(len, 0, sizeof len);
    while (i < nlen + ndist) {
        int sym = tp_decode(s, &lens), rep = 0, val = 0;
        if (s->bad || sym < 0)
            return -1;
        if (sym < 16) {
            len[i++] = (unsigned char)sym;
            continue;
        }
        if (sym == 16) {
            if (i == 0)
                return -1;
            val = len[i - 1];
            rep = 3 + (int)tp_bits(s, 2);
        } else
            rep = sym == 17 ? 3 + (int)tp_bits(s, 3) : 11 + (int)tp_bits(s, 7);
        if (i + rep > nlen + ndist)
            return -1;
        while (rep--)
            len[i++] = (unsigned char)val;
    }
    tp_huff(lit, len, nlen);
    tp_huff(dist, len + nlen, ndist);
    return 0;
}

/* Inflate a zlib stream into out (cap bytes).  Returns the bytes, -1 if bad. */
static long tp_inflate(const unsigned char *z, size_t n, unsigned char *out, size_t cap)
{
    TpBits s = { z, n, 2, 0, 0 };
    size_t o = 0;
    int last;
    if (n < 2)
        return -1;
    do {
        TpHuff lit, dist;
        last = (int)tp_bits(&s, 1);
        int type = (int)tp_bits(&s, 2);
        if (type == 0) {
            unsigned len;
            if (s.bit) {
                s.bit = 0;
                s.pos++;
            }
            if (s.pos + 4 > n)
                return -1;
            len = s.p[s.pos] | (unsigned)s.p[s.pos + 1] << 8;
            s.pos += 4;
            if (s.pos + len > n || o + len > cap)
                return -1;
            memcpy(out + o, s.p + s.pos, len);
            o += len;
            s.pos += len;
        } else if (type == 1) {
            unsigned char len[320];
            for (int i = 0; i < 288; i++)
                len[i] = i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8;
            tp_huff(&lit, len, 288);
            for (int i = 0; i < 30; i++)
                len[i] = 5;
            tp_huff(&dist, len, 30);
            if (tp_codes(&s, &lit, &dist, out, cap, &o) < 0)
                return -1;
        } else if (type == 2) {
            if (tp_dynamic(&s, &lit, &dist) < 0 || tp_codes(&s, &lit, &dist, out, cap, &o) < 0)
                return -1;
        } else
            return -1;
        if (s.bad)
            return -1;
    } while (!last);
    return (long)o;
}

static unsigned tp_be32(const unsigned char *b)
{
    return (unsigned)b[0] << 24 | (unsigned)b[1] << 16 | (unsigned)b[2] << 8 | b[3];
}

static int tp_paeth(int a, int b, int c)
{
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/* Decode an 8-bit RGB/RGBA PNG held in d[0..n): *rgb gets w*h*3 bytes
** (malloc'ed).  0, or -1 if it is not such a PNG. */
static int tp_png_read(const unsigned char *d, size_t n, unsigned char **rgb, int *w, int *h)
{
    unsigned char *z = NULL, *raw = NULL, *px = NULL;
    size_t nz = 0, pos = 8;
    int ch = 0, rc = -1;
    *rgb = NULL;
    if (n < 8 || memcmp(d, "\x89PNG\r\n\x1a\n", 8))
        return -1;
    *w = *h = 0;
    while (pos + 12 <= n) {
        unsigned len = tp_be32(d + pos);
        const unsigned char *type = d + pos + 4, *body = d + pos + 8;
        if (pos + 12 + len > n)
            goto done;
        if (!memcmp(type, "IHDR", 4) && len >= 13) {
            *w = (int)tp_be32(body);
            *h = (int)tp_be32(body + 4);
            if (body[8] != 8 || (body[9] != 2 && body[9] != 6) || body[12] != 0)
                goto done;
            ch = body[9] == 2 ? 3 : 4;
        } else if (!memcmp(type, "IDAT", 4)) {
            unsigned char *nzp = realloc(z, nz + len + 1);
            if (!nzp)
                goto done;
            z = nzp;
            memcpy(z + nz, body, len);
            nz += len;
        }
        pos += 12 + len;
    }
    if (!ch || *w <= 0 || *h <= 0 || *w > 20000 || *h > 20000)
        goto done;
    {
        size_t stride = (size_t)*w * ch, need = (stride + 1) * *h;
        raw = malloc(need);
        px = malloc(stride * *h);
        *rgb = malloc((size_t)*w * *h * 3);
        if (!raw || !px || !*rgb || tp_inflate(z, nz, raw, need) != (long)need)
            goto done;
        for (int y = 0; y < *h; y++) {
            const unsigned char *in = raw + (stride + 1) * y + 1;
            unsigned char *cur = px + stride * y, *up = y ? cur - stride : NULL;
            int f = in[-1];
            for (size_t i = 0; i < stride; i++) {
                int a = i >= (size_t)ch ? cur[i - ch] : 0, b = up ? up[i] : 0;
                int c = up && i >= (size_t)ch ? up[i - ch] : 0, v = in[i];
                v += f == 1 ? a : f == 2 ? b : f == 3 ? (a + b) / 2 : f == 4 ? tp_paeth(a, b, c) : 0;
                cur[i] = (unsigned char)v;
            }
        }
        for (size_t i = 0; i < (size_t)*w * *h; i++)
            memcpy(*rgb + 3 * i, px + ch * i, 3);
        rc = 0;
    }
done:
    if (rc < 0 && *rgb) {
        free(*rgb);
        *rgb = NULL;
    }
    free(z);
    free(raw);
    free(px);
    return rc;
}

#endif
