/*
** cli_rays.c — `raycost rays`: rays from standard input, like rtrace,
** one output line per ray: dist cells fullcells tests [object].
** Rays are read in batches; a batch is split over the threads and
** printed in input order.
*/
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "trace/trace.h"

#define BATCH     65536
#define MAXTHREAD 256

static const char usage[] =
    "usage: raycost rays [-h] [-on] [-t threads] scene.oct < rays\n"
    "  Reads lines 'ox oy oz dx dy dz' and prints for each ray\n"
    "  'dist cells fullcells tests' as Radiance's walk counts them\n"
    "  (dist 1.000000e+10 for a miss).\n"
    "  -on         add the name of the object hit ('*' for a miss)\n"
    "  -t N        trace with N threads (0 = all cores; default 1)\n"
    "  Instance octrees are looked up as Radiance does (RAYPATH, current directory).\n";

typedef struct Res {
    double   dist;
    TrcCount c;
    const char *name;
} Res;

typedef struct Batch {
    const TrcScene *scene;
    const double (*in)[6];
    Res   *out;
    size_t n;
    int    want_names;
} Batch;

typedef struct Job {
    const Batch *b;
    size_t lo, hi;
    long   zero;            /* rays with zero direction */
} Job;

static void trace_range(Job *j)
{
    const Batch *b = j->b;
    for (size_t i = j->lo; i < j->hi; i++) {
        TrcRay r;
        Res *o = &b->out[i];
        memset(&o->c, 0, sizeof o->c);
        o->name = "*";
        double len = trc_ray_init(&r, b->in[i], b->in[i] + 3);
        if (len == 0.0 || !isfinite(len)) {     /* inf: |d|^2 overflowed */
            j->zero++;
            o->dist = RC_FHUGE;
            continue;
        }
        int hit = trc_trace(b->scene, &r, &o->c);
        o->dist = hit ? r.rot : RC_FHUGE;
        if (hit && b->want_names) {
            const RadObj *ob = trc_obj(r.ro);
            o->name = ob && ob->id ? ob->id : "*";
        }
    }
}

static void *thread_main(void *arg)
{
    trace_range(arg);
    return NULL;
}

/* Trace a batch with nthr threads; returns the zero-direction count. */
static long run_batch(const Batch *b, int nthr)
{
    Job job[MAXTHREAD];
    pthread_t tid[MAXTHREAD];
    int started[MAXTHREAD];
    long zero = 0;
    if ((size_t)nthr > b->n)
        nthr = b->n ? (int)b->n : 1;
    for (int k = 0; k < nthr; k++) {
        job[k].b = b;
        job[k].lo = b->n * k / nthr;
        job[k].hi = b->n * (k + 1) / nthr;
        job[k].zero = 0;
        started[k] = k > 0 && pthread_create(&tid[k], NULL, thread_main, &job[k]) == 0;
    }
    trace_range(&job[0]);
    for (int k = 1; k < nthr; k++) {
        if (started[k])
            pthread_join(tid[k], NULL);
        else
            trace_range(&job[k]);       /* could not start: do it here */
    }
    for (int k = 0; k < nthr; k++)
        zero += job[k].zero;
    return zero;
}

/* One input line -> 6 reals.  0 = ray, 1 = blank/comment, -1 = bad. */
static int parse_line(char *s, double v[6])
{
    char *p = s, *e;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p == '\0' || *p == '\n' || *p == '\r' || *p == '#')
        return 1;
    for (int i = 0; i < 6; i++) {
        errno = 0;
        v[i] = strtod(p, &e);
        if (e == p || (*e && !strchr(" \t\r\n", *e)) || !isfinite(v[i]))
            return -1;          /* nan/inf would give nonsense, not an error */
        p = e;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
        p++;
    return *p ? -1 : 0;
}

static int parse_args(int argc, char **argv, int *names, int *nthr, const char **path)
{
    int i;
    for (i = 1; i < argc && argv[i][0] == '-' && argv[i][1]; i++) {
        if (!strcmp(argv[i], "-h")) {
            fputs(usage, stdout);
            return 1;
        } else if (!strcmp(argv[i], "-on")) {
            *names = 1;
        } else if (!strcmp(argv[i], "-t") && i + 1 < argc) {
            char *e;
            long n = strtol(argv[++i], &e, 10);
            if (*e || n < 0 || n > MAXTHREAD) {
                fprintf(stderr, "raycost rays: -t wants 0..%d threads\n", MAXTHREAD);
                return -1;
            }
            if (n == 0) {
                n = sysconf(_SC_NPROCESSORS_ONLN);
                if (n < 1) n = 1;
                if (n > MAXTHREAD) n = MAXTHREAD;
            }
            *nthr = (int)n;
        } else {
            fprintf(stderr, "raycost rays: unknown option '%s'\n%s", argv[i], usage);
            return -1;
        }
    }
    if (i != argc - 1) {
        fprintf(stderr, "%s", usage);
        return -1;
    }
    *path = argv[i];
    return 0;
}

static void print_batch(const Batch *b)
{
    for (size_t i = 0; i < b->n; i++) {
        const Res *o = &b->out[i];
        if (b->want_names)
            printf("%e %ld %ld %ld %s\n", o->dist, o->c.cells, o->c.fullcells,
                   o->c.tests, o->name);
        else
            printf("%e %ld %ld %ld\n", o->dist, o->c.cells, o->c.fullcells, o->c.tests);
    }
}

/* Read, trace and print every ray of fp.  Returns 0 or -1 with err. */
static int run_rays(const TrcScene *sc, FILE *fp, int names, int nthr, RcErr *err)
{
    /* the buffers grow to a batch as rays come: a few rays cost little */
    double (*in)[6] = NULL;
    Res *out = NULL;
    size_t capin = 0, capout = 0;
    char line[1024];
    size_t nray = 0;
    long lineno = 0, zero = 0;
    TrcCount tot = { 0 };
    int rc = 0;
    double ttrace = 0.0;    /* tracing only: reading and printing excluded */
    for (int eof = 0; !eof;) {
        Batch b = { sc, NULL, NULL, 0, names };
        while (b.n < BATCH) {
            if ((b.n == capin || b.n == capout) &&
                (rc_grow((void **)&in, &capin, b.n + 1, sizeof *in) < 0 ||
                 rc_grow((void **)&out, &capout, b.n + 1, sizeof *out) < 0)) {
                rc = rc_fail(err, NULL, 0, "memory limit reached");
                goto done;
            }
            if (!fgets(line, sizeof line, fp)) {
                eof = 1;
                break;
            }
            lineno++;
            if (!strchr(line, '\n') && !feof(fp)) {
                rc = rc_fail(err, "stdin", (int)lineno, "line too long");
                goto done;
            }
            int k = parse_line(line, in[b.n]);
            if (k < 0) {
                rc = rc_fail(err, "stdin", (int)lineno,
                             "expected six finite numbers 'ox oy oz dx dy dz'");
                goto done;
            }
            if (k == 0)
                b.n++;
        }
        b.in = (const double (*)[6])in;
        b.out = out;
        double tb = rc_now();
        zero += run_batch(&b, nthr);
        ttrace += rc_now() - tb;
        print_batch(&b);
        for (size_t i = 0; i < b.n; i++) {
            tot.cells += out[i].c.cells;
            tot.fullcells += out[i].c.fullcells;
            tot.tests += out[i].c.tests;
        }
        nray += b.n;
    }
    if (fflush(stdout) != 0 || ferror(stdout))
        rc = rc_fail(err, NULL, 0, "cannot write the output");
    if (zero)
        rc_warn(NULL, 0, "%ld rays with zero direction (or too long to normalise; "
                "counted as misses)", zero);
    double dt = ttrace, n = nray ? (double)nray : 1.0;
    fprintf(stderr, "raycost rays: %zu rays, %.3f cells/ray, %.3f full cells/ray, "
            "%.3f tests/ray, %.0f rays/s tracing (%d thread%s)\n", nray, tot.cells / n,
            tot.fullcells / n, tot.tests / n, dt > 0 ? nray / dt : 0.0, nthr,
            nthr == 1 ? "" : "s");
done:
    rc_free(in);
    rc_free(out);
    return rc;
}

int cmd_rays_main(int argc, char **argv)
{
    int names = 0, nthr = 1, st;
    const char *path = NULL;
    char buf[2048];
    RcErr err;
    OctTree *t = NULL;
    TrcScene *sc = NULL;
    RadOptions opt = { 0, 32, 50000000L };

    memset(&err, 0, sizeof err);
    if ((st = parse_args(argc, argv, &names, &nthr, &path)) != 0)
        return st > 0 ? 0 : 2;
    if (oct_read(&t, path, 2, &opt, &err) < 0 || !(sc = trc_scene_new(t, &err))
        || run_rays(sc, stdin, names, nthr, &err) < 0) {
        fprintf(stderr, "raycost rays: %s\n", rc_err_text(&err, buf, sizeof buf));
        trc_scene_free(sc);
        oct_free(t);
        return 1;
    }
    trc_scene_free(sc);
    oct_free(t);
    return 0;
}
