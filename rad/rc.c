/*
** rc.c — errors, warnings, counted allocation, arenas, buffers.
*/
#include "rad/rc.h"

#include <ctype.h>
#include <errno.h>
#include <unistd.h>
#include <sys/stat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>

long rc_nwarnings = 0;
static int warnings_on = 1;

int rc_fail(RcErr *e, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    if (e == NULL)
        return -1;
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    e->line = line;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return -1;
}

void rc_err_wrap(RcErr *e, const char *file, int line, const char *fmt, ...)
{
    char inner[1200], ctx[512], old[sizeof e->msg];
    va_list ap;
    if (e == NULL)
        return;
    rc_err_text(e, inner, sizeof inner);
    va_start(ap, fmt);
    vsnprintf(ctx, sizeof ctx, fmt, ap);
    va_end(ap);
    snprintf(old, sizeof old, "%.300s: %.700s", ctx, inner);
    memcpy(e->msg, old, sizeof e->msg);
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    e->line = line;
}

const char *rc_err_text(const RcErr *e, char *buf, size_t n)
{
    if (e->file[0] && e->line > 0)
        snprintf(buf, n, "%s:%d: %s", e->file, e->line, e->msg);
    else if (e->file[0])
        snprintf(buf, n, "%s: %s", e->file, e->msg);
    else
        snprintf(buf, n, "%s", e->msg);
    return buf;
}

void rc_set_warnings(int on) { warnings_on = on; }

/* Hostile input can provoke a warning per cell or per object (millions:
** oconv's "set overflow"); past this many only the count goes on. */
#define RC_MAXWARN 200

void rc_warn(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    static long shown;
    rc_nwarnings++;
    if (!warnings_on)
        return;
    if (shown >= RC_MAXWARN) {
        if (shown++ == RC_MAXWARN)
            fprintf(stderr, "raycost: warning: more than %d warnings; the rest are "
                    "not shown\n", RC_MAXWARN);
        return;
    }
    shown++;
    if (file && line > 0)
        fprintf(stderr, "%s:%d: warning: ", file, line);
    else if (file)
        fprintf(stderr, "%s: warning: ", file);
    else
        fprintf(stderr, "raycost: warning: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* ---- counted allocation ------------------------------------------------ */

/* Each block carries its size in a 16-byte prefix so the ceiling can be
** enforced on realloc and free without a side table. */
#define HDR 16
static size_t mem_used, mem_peak, mem_limit;
static int limit_read;

/* Without -M or RAYCOST_MAXMEM the ceiling is three quarters of the
** machine's memory: a hostile scene stops with "memory limit reached"
** before the machine starts to swap.  0 means no ceiling. */
static size_t default_limit(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0 || (size_t)pages > SIZE_MAX / (size_t)page)
        return 0;
    return (size_t)pages / 4 * 3 * (size_t)page;
}

static void read_limit_env(void)
{
    const char *s = getenv("RAYCOST_MAXMEM");
    limit_read = 1;
    /* a malformed value: main() reports it */
    if (s == NULL || !*s || rc_parse_size(s, &mem_limit) < 0)
        mem_limit = default_limit();
}

void rc_set_mem_limit(size_t bytes) { mem_limit = bytes; limit_read = 1; }
size_t rc_mem_limit(void) { if (!limit_read) read_limit_env(); return mem_limit; }
size_t rc_mem_used(void) { return mem_used; }
size_t rc_mem_peak(void) { return mem_peak; }

static int over_limit(size_t add)
{
    if (!limit_read)
        read_limit_env();
    if (add > SIZE_MAX - HDR - mem_used)
        return 1;
    return mem_limit && mem_used + add > mem_limit;
}

static void account(size_t add, size_t sub)
{
    __atomic_add_fetch(&mem_used, add, __ATOMIC_RELAXED);
    __atomic_sub_fetch(&mem_used, sub, __ATOMIC_RELAXED);
    if (mem_used > mem_peak)
        mem_peak = mem_used;
}

void *rc_alloc(size_t n)
{
    char *p;
    if (over_limit(n))
        return NULL;
    p = malloc(n + HDR);
    if (p == NULL)
        return NULL;
    memcpy(p, &n, sizeof n);
    account(n, 0);
    return p + HDR;
}

void *rc_calloc(size_t n, size_t size)
{
    void *p;
    if (size && n > SIZE_MAX / size)
        return NULL;
    p = rc_alloc(n * size);
    if (p)
        memset(p, 0, n * size);
    return p;
}

void *rc_realloc(void *v, size_t n)
{
    char *p, *q;
    size_t old;
    if (v == NULL)
        return rc_alloc(n);
    p = (char *)v - HDR;
    memcpy(&old, p, sizeof old);
    if (n > old && over_limit(n - old))
        return NULL;
    q = realloc(p, n + HDR);
    if (q == NULL)
        return NULL;
    memcpy(q, &n, sizeof n);
    account(n, old);
    return q + HDR;
}

void rc_free(void *v)
{
    char *p;
    size_t old;
    if (v == NULL)
        return;
    p = (char *)v - HDR;
    memcpy(&old, p, sizeof old);
    account(0, old);
    free(p);
}

char *rc_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = rc_alloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

int rc_grow(void **pv, size_t *pcap, size_t need, size_t esz)
{
    size_t cap = *pcap;
    void *p;
    if (need <= cap)
        return 0;
    if (cap < 16)
        cap = 16;
    while (cap < need) {
        if (cap > SIZE_MAX / 2 / esz)   /* doubling must not overflow */
            return -1;
        cap *= 2;
    }
    p = rc_realloc(*pv, cap * esz);
    if (p == NULL)
        return -1;
    *pv = p;
    *pcap = cap;                        /* only after success */
    return 0;
}

/* ---- arena ------------------------------------------------------------- */

typedef struct Block { struct Block *next; size_t used, size; } Block;
struct RcArena { Block *head; };
#define BLOCK_MIN (64 * 1024)

RcArena *rc_arena_new(void) { return rc_calloc(1, sizeof(RcArena)); }

void *rc_arena_alloc(RcArena *a, size_t n)
{
    Block *b = a->head;
    size_t off;
    n = (n + 15) & ~(size_t)15;
    if (b == NULL || b->size - b->used < n) {
        size_t sz = n > BLOCK_MIN ? n : BLOCK_MIN;
        b = rc_alloc(sizeof(Block) + 16 + sz);
        if (b == NULL)
            return NULL;
        b->size = sz;
        b->used = 0;
        b->next = a->head;
        a->head = b;
    }
    off = (sizeof(Block) + 15) & ~(size_t)15;
    b->used += n;
    return (char *)b + off + (b->used - n);
}

char *rc_arena_strdup(RcArena *a, const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = rc_arena_alloc(a, n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void rc_arena_free(RcArena *a)
{
    Block *b, *nx;
    if (a == NULL)
        return;
    for (b = a->head; b; b = nx) {
        nx = b->next;
        rc_free(b);
    }
    rc_free(a);
}

/* ---- buffer ------------------------------------------------------------ */

void rc_buf_add(RcBuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (rc_grow((void **)&b->s, &b->cap, b->len + n + 1, 1) < 0) {
        b->oom = 1;
        return;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

void rc_buf_puts(RcBuf *b, const char *s) { rc_buf_add(b, s, strlen(s)); }
void rc_buf_putc(RcBuf *b, int c) { char ch = (char)c; rc_buf_add(b, &ch, 1); }

void rc_buf_printf(RcBuf *b, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if ((size_t)n < sizeof small) {
        rc_buf_add(b, small, (size_t)n);
        return;
    }
    if (b->oom || rc_grow((void **)&b->s, &b->cap, b->len + n + 1, 1) < 0) {
        b->oom = 1;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

void rc_buf_free(RcBuf *b)
{
    rc_free(b->s);
    b->s = NULL;
    b->len = b->cap = 0;
    b->oom = 0;
}

int rc_buf_read_file(RcBuf *b, const char *path, RcErr *err)
{
    FILE *fp = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    size_t n, total = 0, room = 65536;
    const char *nul = NULL;
    struct stat st;
    if (fp == NULL)
        return rc_fail(err, path, 0, "cannot open: %s", strerror(errno));
    /* A plain file is read straight into the buffer, sized once. */
    if (fstat(fileno(fp), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0)
        room = (size_t)st.st_size + 1;
    /* Every caller reads text: stop at the first NUL byte (binary data,
    ** /dev/zero) or once memory runs out, rather than read on forever. */
    while (!b->oom) {
        if (b->cap - b->len < 2 && rc_grow((void **)&b->s, &b->cap, b->len + room, 1) < 0) {
            b->oom = 1;
            break;
        }
        room = 65536;
        if ((n = fread(b->s + b->len, 1, b->cap - b->len - 1, fp)) == 0)
            break;
        if ((nul = memchr(b->s + b->len, 0, n)) != NULL) {
            total += (size_t)(nul - (b->s + b->len));
            break;
        }
        b->len += n;
        b->s[b->len] = '\0';
        total += n;
    }
    if (b->s != NULL)
        b->s[b->len] = '\0';
    if (nul) {
        if (fp != stdin)
            fclose(fp);
        return rc_fail(err, path, 0, "not a text file (NUL byte at offset %zu)", total);
    }
    if (ferror(fp)) {
        if (fp != stdin)
            fclose(fp);
        return rc_fail(err, path, 0, "read error: %s", strerror(errno));
    }
    if (fp != stdin)
        fclose(fp);
    if (b->oom)
        return rc_fail(err, path, 0, "memory limit reached reading file");
    if (b->s == NULL)
        rc_buf_add(b, "", 0);
    return 0;
}

/* ---- numbers ----------------------------------------------------------- */

/* Past an optional sign and one or more digits; NULL if there are none. */
static const char *skip_int(const char *s)
{
    if (*s == '+' || *s == '-')
        s++;
    if (!isdigit((unsigned char)*s))
        return NULL;
    while (isdigit((unsigned char)*s))
        s++;
    return s;
}

int rc_is_int_word(const char *s)
{
    s = skip_int(s);
    return s && *s == '\0';
}

int rc_is_real_word(const char *s)
{
    int digits = 0;
    if (*s == '+' || *s == '-')
        s++;
    while (isdigit((unsigned char)*s))
        s++, digits++;
    if (*s == '.') {
        s++;
        while (isdigit((unsigned char)*s))
            s++, digits++;
    }
    if (!digits)
        return 0;
    if ((*s == 'e' || *s == 'E') && !(s = skip_int(s + 1)))
        return 0;
    return *s == '\0';
}

/* v of squared length q to unit length; near 1 Radiance takes the length
** as `shortcut` (0.5 + 0.5 q, as the caller rounds it) to save the root. */
static double to_unit(double v[3], double q, double shortcut)
{
    double len, sc;
    if (q == 0.0)
        return 0.0;
    if (q >= 1.0 - RC_FTINY && q <= 1.0 + RC_FTINY) {
        len = shortcut;
        sc = 2.0 - len;
    } else {
        len = sqrt(q);
        sc = 1.0 / len;
    }
    v[0] *= sc;
    v[1] *= sc;
    v[2] *= sc;
    return len;
}

double rc_normalize(double v[3])
{
    double q = rc_dot(v, v);
    return to_unit(v, q, 0.5 + 0.5 * q);
}

double rc_fdot(const double a[3], const double b[3])
{
    return fma(a[2], b[2], fma(a[0], b[0], a[1] * b[1]));
}

double rc_fnormalize(double v[3])
{
    double q = rc_fdot(v, v);
    return to_unit(v, q, fma(0.5, q, 0.5));
}

double rc_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

double rc_cpu_now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int rc_json_number(const char *text, const char *key, double *v)
{
    char pat[80];
    const char *p;
    char *end;
    snprintf(pat, sizeof pat, "\"%s\"", key);
    if (text == NULL || (p = strstr(text, pat)) == NULL)
        return 0;
    p += strlen(pat);
    while (isspace((unsigned char)*p))
        p++;
    if (*p++ != ':')
        return 0;
    *v = strtod(p, &end);
    return end != p;
}

void rc_json_quote(RcBuf *b, const char *s)
{
    rc_buf_putc(b, '"');
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            rc_buf_printf(b, "\\%c", c);
        else if (c == '\n')
            rc_buf_puts(b, "\\n");
        else if (c == '\t')
            rc_buf_puts(b, "\\t");
        else if (c < 0x20)
            rc_buf_printf(b, "\\u%04x", c);
        else
            rc_buf_putc(b, c);
    }
    rc_buf_putc(b, '"');
}

void rc_json_fquote(FILE *fp, const char *s)
{
    RcBuf b = { 0 };
    rc_json_quote(&b, s);
    if (b.oom)
        fputs("\"\"", fp);        /* out of memory: an empty string, still JSON */
    else
        fwrite(b.s, 1, b.len, fp);
    rc_buf_free(&b);
}

int rc_int_option(const char *opt, const char *word, int lo, int hi, int *v, RcErr *err)
{
    char *end;
    long x;
    if (word == NULL)
        return rc_fail(err, NULL, 0, "%s needs a value", opt);
    errno = 0;
    x = strtol(word, &end, 10);
    if (end == word || *end || errno == ERANGE || x < lo || x > hi)
        return rc_fail(err, NULL, 0, "%s %.40s: wants an integer in %d..%d", opt, word, lo, hi);
    *v = (int)x;
    return 0;
}
