/*
** rc.h — the base every layer of raycost may use: errors that carry
** file:line, checked allocation under a memory ceiling, arenas, a growable
** byte buffer.  Nothing here prints or exits; only main() does that.
*/
#ifndef RC_H
#define RC_H

#include <stddef.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>

/* An error: where in the input it is (line 0 = not about input text) and
** what is wrong.  Functions that can fail take an RcErr* and return -1
** (or NULL) after filling it with rc_fail(). */
typedef struct RcErr {
    int  line;
    char file[512];
    char msg[1024];
} RcErr;

int  rc_fail(RcErr *e, const char *file, int line, const char *fmt, ...)
        __attribute__((format(printf, 4, 5)));
/* Prefix an existing error with context ("in '!xform ...': "). */
void rc_err_wrap(RcErr *e, const char *file, int line, const char *fmt, ...)
        __attribute__((format(printf, 4, 5)));
/* "file:line: msg" (or "file: msg", or "msg") into buf. */
const char *rc_err_text(const RcErr *e, char *buf, size_t n);

/* Warnings go through one hook so -w can silence them and tests can
** count them.  Default: print "raycost: warning: ..." on stderr. */
void rc_warn(const char *file, int line, const char *fmt, ...)
        __attribute__((format(printf, 3, 4)));
void rc_set_warnings(int on);
extern long rc_nwarnings;          /* warnings issued so far */

/* All heap memory goes through these.  The ceiling (bytes, 0 = none) comes
** from -M or the RAYCOST_MAXMEM environment variable; past it an
** allocation returns NULL and callers report "memory limit reached". */
void  *rc_alloc(size_t n);          /* NULL on failure, never exits */
void  *rc_calloc(size_t n, size_t size);
void  *rc_realloc(void *p, size_t n);
void   rc_free(void *p);
char  *rc_strdup(const char *s);
void   rc_set_mem_limit(size_t bytes);
size_t rc_mem_limit(void);
size_t rc_mem_used(void);
size_t rc_mem_peak(void);
/* "123", "64k", "500M", "2G" (powers of 1024) -> *out bytes.  Returns 0,
** or -1 if s is not such a size (rad/rcsize.c). */
int    rc_parse_size(const char *s, size_t *out);

/* Grow *pv (elements of size esz) to hold at least need elements,
** doubling; *pcap is updated only after the allocation succeeded.
** Returns 0, or -1 on overflow or out of memory. */
int rc_grow(void **pv, size_t *pcap, size_t need, size_t esz);

/* Arena: many small allocations freed at once. */
typedef struct RcArena RcArena;
RcArena *rc_arena_new(void);
void    *rc_arena_alloc(RcArena *a, size_t n);   /* 16-aligned, NULL on OOM */
char    *rc_arena_strdup(RcArena *a, const char *s);
void     rc_arena_free(RcArena *a);

/* Growable byte buffer (always NUL-terminated when len > 0 or after add). */
typedef struct RcBuf {
    char  *s;
    size_t len, cap;
    int    oom;                 /* set once an append failed; sticky */
} RcBuf;
void rc_buf_add(RcBuf *b, const char *s, size_t n);
void rc_buf_puts(RcBuf *b, const char *s);
void rc_buf_putc(RcBuf *b, int c);
void rc_buf_printf(RcBuf *b, const char *fmt, ...)
        __attribute__((format(printf, 2, 3)));
void rc_buf_free(RcBuf *b);
/* Read a whole file ("-" = stdin) into b.  Returns 0 or -1 with err. */
int  rc_buf_read_file(RcBuf *b, const char *path, RcErr *err);

/* Numbers as Radiance reads them (spec §1.4). */
int rc_is_int_word(const char *s);
int rc_is_real_word(const char *s);

/* The value of integer option `opt`: all of `word` (NULL when the
** command line ended) as an integer in lo..hi.  0, or -1 with err
** ("-x needs a value", "-x 0: wants an integer in 1..16384"). */
int rc_int_option(const char *opt, const char *word, int lo, int hi, int *v, RcErr *err);

/* Small vector helpers; sums left to right as the spec requires. */
typedef double RcVec[3];
#define RC_FTINY 1e-6
#define RC_FHUGE 1e10
static inline double rc_dot(const double a[3], const double b[3])
{ return (a[0]*b[0] + a[1]*b[1]) + a[2]*b[2]; }
/* A small deterministic generator (xorshift64) for sampling that must
** give the same figures on every run; state must start non-zero. */
static inline double rc_rand_uniform(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return (*x >> 11) * (1.0 / 9007199254740992.0);     /* [0, 1) */
}

/* Radiance's normalize (spec §6.8): returns the length, 0 leaves v alone. */
double rc_normalize(double v[3]);
/* DOT and normalize as the stock (gcc -O3 -mfma) binaries compute them
** where the last bit matters (face set-up, gensurf, genworm): the dot
** fma(a2,b2, fma(a0,b0, a1*b1)), normalize's shortcut fma(0.5,q,0.5). */
double rc_fdot(const double a[3], const double b[3]);
double rc_fnormalize(double v[3]);

/* s as a JSON string, quotes included (NULL = ""): to a buffer, to a file. */
void rc_json_quote(RcBuf *b, const char *s);
void rc_json_fquote(FILE *fp, const char *s);

/* The number after "key": in a flat JSON text; 1 if found (small config
** files only: no nesting is understood). */
int rc_json_number(const char *text, const char *key, double *v);

/* Wall-clock seconds (monotonic), for reports and benchmarks. */
double rc_now(void);
/* CPU seconds of the process, all threads (0 if the clock is missing). */
double rc_cpu_now(void);

#endif
