/*
** render.c — the render loop of `raycost trace`: rows handed out to
** threads through one atomic counter, a random stream per pixel (so the
** image and the counts do not depend on the thread count), counters kept
** per thread and added up after the join, a progress line on stderr.
*/
#include "trace/trace.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAXTHREADS 256

const char *const trc_kind_name[TRC_NKINDS] = {
    "primary", "shadow", "diffuse", "specular", "transmitted"
};

void trc_counts_add(TrcCounts *into, const TrcCounts *c)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        into->k[k].rays += c->k[k].rays;
        into->k[k].cells += c->k[k].cells;
        into->k[k].fullcells += c->k[k].fullcells;
        into->k[k].tests += c->k[k].tests;
        for (int o = 0; o < TRC_NOTESTS; o++)
            into->k[k].otests[o] += c->k[k].otests[o];
    }
}

void trc_counts_sub(TrcCounts *from, const TrcCounts *c)
{
    for (int k = 0; k < TRC_NKINDS; k++) {
        from->k[k].rays -= c->k[k].rays;
        from->k[k].cells -= c->k[k].cells;
        from->k[k].fullcells -= c->k[k].fullcells;
        from->k[k].tests -= c->k[k].tests;
        for (int o = 0; o < TRC_NOTESTS; o++)
            from->k[k].otests[o] -= c->k[k].otests[o];
    }
}

void trc_kind_add_walk(TrcKindCount *k, const TrcCount *c)
{
    k->rays++;
    k->cells += c->cells;
    k->fullcells += c->fullcells;
    k->tests += c->tests;
    for (int o = 0; o < TRC_NOTESTS; o++)
        k->otests[o] += c->otests[o];
}

/* ---- random numbers: xoshiro256**, seeded by splitmix64 ------------------ */

static uint64_t splitmix(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

void trc_rng_seed(TrcRng *r, uint64_t seed, uint64_t stream)
{
    uint64_t x = seed ^ (stream * 0xd1b54a32d192ed03ull);
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

double trc_rng_uniform(TrcRng *r)
{
    uint64_t *s = r->s, res = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return (double)(res >> 11) * (1.0 / 9007199254740992.0);
}

/* ---- the loop ------------------------------------------------------------ */

typedef struct Job {
    const TrcStage        *st;
    const TrcRenderParams *p;
    TrcImage              *img;
    atomic_int             next_row;
    atomic_int             rows_done;
    atomic_llong           rays_done;
} Job;

typedef struct Worker {
    Job      *job;
    TrcShader sh;
    pthread_t tid;
} Worker;

static int64_t total_rays(const TrcCounts *c)
{
    int64_t n = 0;
    for (int k = 0; k < TRC_NKINDS; k++)
        n += c->k[k].rays;
    return n;
}

/* What the walk has done for this shader so far: the cost image's unit. */
static int64_t walk_work(const TrcCounts *c)
{
    int64_t n = 0;
    for (int k = 0; k < TRC_NKINDS; k++)
        n += c->k[k].cells + c->k[k].tests;
    return n;
}

void trc_render_row_cost(TrcShader *sh, const TrcRenderParams *p, int y, float *pix,
                         float *cost)
{
    for (int x = 0; x < p->xres; x++) {
        double org[3], dir[3], col[3] = { 0, 0, 0 };
        int64_t before = cost ? walk_work(&sh->cnt) : 0;
        trc_rng_seed(&sh->rng, p->seed, (uint64_t)y * p->xres + x + 1);
        if (trc_view_pixel_ray(&p->view, p->xres, p->yres, x, y, org, dir))
            trc_shade_primary(sh, org, dir, col);
        pix[3 * x] = (float)col[0];
        pix[3 * x + 1] = (float)col[1];
        pix[3 * x + 2] = (float)col[2];
        if (cost)
            cost[x] = (float)(walk_work(&sh->cnt) - before);
    }
}

void trc_render_row(TrcShader *sh, const TrcRenderParams *p, int y, float *pix)
{
    trc_render_row_cost(sh, p, y, pix, NULL);
}

static void *work(void *arg)
{
    Worker *w = arg;
    Job *job = w->job;
    int y;
    int64_t before = 0;
    while ((y = atomic_fetch_add(&job->next_row, 1)) < job->img->yres) {
        float *cost = job->p->cost ? job->p->cost + (size_t)y * job->img->xres : NULL;
        trc_render_row_cost(&w->sh, job->p, y, job->img->pix + 3 * (size_t)y * job->img->xres,
                            cost);
        int64_t now = total_rays(&w->sh.cnt);
        atomic_fetch_add(&job->rays_done, (long long)(now - before));
        before = now;
        atomic_fetch_add(&job->rows_done, 1);
    }
    return NULL;
}

static void progress(Job *job, double t0, int final)
{
    int done = atomic_load(&job->rows_done), n = job->img->yres;
    double el = rc_now() - t0, rays = (double)atomic_load(&job->rays_done);
    double eta = done > 0 ? el * (n - done) / done : 0;
    fprintf(stderr, "\rtrace: %d/%d rows, %.3g rays/s, %s %.1f s   ", done, n,
            el > 0 ? rays / el : 0.0, final ? "took" : "ETA", final ? el : eta);
    if (final)
        fputc('\n', stderr);
    fflush(stderr);
}

static int thread_count(int asked)
{
    long n = asked > 0 ? asked : sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1)
        n = 1;
    if (n > MAXTHREADS)
        n = MAXTHREADS;
    return (int)n;
}

int trc_render(const TrcStage *st, const TrcRenderParams *p, TrcImage *img,
               TrcRenderResult *res, RcErr *err)
{
    Job job;
    Worker *w;
    int nt = thread_count(p->nthreads), started = 0, shown = 0;
    double t0 = rc_now(), c0 = rc_cpu_now();
    memset(res, 0, sizeof *res);
    if (p->xres < 1 || p->yres < 1 || (size_t)p->xres * p->yres > ((size_t)1 << 28))
        return rc_fail(err, NULL, 0, "image size %d x %d out of range", p->xres, p->yres);
    img->xres = p->xres;
    img->yres = p->yres;
    img->pix = rc_calloc((size_t)p->xres * p->yres * 3, sizeof(float));
    w = rc_calloc((size_t)nt, sizeof *w);
    if (!img->pix || !w) {
        rc_free(w);
        trc_image_free(img);
        return rc_fail(err, NULL, 0, "memory limit reached (image)");
    }
    if (nt > p->yres)
        nt = p->yres;
    job.st = st;
    job.p = p;
    job.img = img;
    atomic_init(&job.next_row, 0);
    atomic_init(&job.rows_done, 0);
    atomic_init(&job.rays_done, 0);
    for (int i = 0; i < nt; i++) {
        w[i].job = &job;
        w[i].sh.st = st;
        if (pthread_create(&w[i].tid, NULL, work, &w[i]) != 0)
            break;
        started++;
    }
    if (started == 0)
        work(&w[0]);        /* no threads to be had: do it here */
    while (started > 0 && atomic_load(&job.rows_done) < img->yres) {
        struct timespec ts = { 0, 100 * 1000 * 1000 };
        nanosleep(&ts, NULL);
        if (!p->quiet && rc_now() - t0 > 1.0) {
            progress(&job, t0, 0);
            shown = 1;
        }
    }
    for (int i = 0; i < started; i++)
        pthread_join(w[i].tid, NULL);
    for (int i = 0; i < (started ? started : 1); i++)
        trc_counts_add(&res->cnt, &w[i].sh.cnt);
    res->wall = rc_now() - t0;
    res->cpu = rc_cpu_now() - c0;
    res->nthreads = started ? started : 1;
    if (shown)
        progress(&job, t0, 1);
    rc_free(w);
    return 0;
}

void trc_image_free(TrcImage *img)
{
    rc_free(img->pix);
    img->pix = NULL;
}
