/*
** mpi.c — `raycost trace` across processes with MPI (issue 11).  Only
** compiled in with `make MPI=1` (mpicc, -DRAYCOST_MPI); the plain build
** has no MPI dependency and this file is empty there.
**
** Rank 0 deals out rows: every other rank keeps two requests open (so it
** has the next row while its last one travels), rank 0 answers them
** between rows of its own.  Pixels come back with the row; the counters
** are summed once at the end.  Each pixel has its own random stream
** seeded from (seed, pixel), exactly as render.c seeds it, so which
** process renders a row changes nothing: same image, same counts.
*/
#ifdef RAYCOST_MPI

#include "trace/scale.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { TAG_REQ = 1, TAG_ROW = 2, TAG_DEAL = 3 };
#define INFLIGHT 2          /* open requests per worker */

static int under_mpirun(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK");
}

/* A row message: the row number, then its pixels. */
typedef struct RowMsg {
    int32_t y;
    float   pix[];
} RowMsg;

static size_t row_bytes(const TrcRenderParams *p)
{
    return sizeof(RowMsg) + (size_t)p->xres * 3 * sizeof(float);
}

/* ---- rank 0 ---------------------------------------------------------------- */

typedef struct Dealer {
    const TrcRenderParams *p;
    TrcImage *img;
    RowMsg   *msg;
    int       next, done, stops, nstops;
    double    t0, shown;
    int       quiet;
} Dealer;

static void progress(Dealer *d, int final)
{
    if (d->quiet || (!final && rc_now() - d->shown < 1.0))
        return;
    d->shown = rc_now();
    fprintf(stderr, "\rtrace: %d/%d rows, %s %.1f s   ", d->done, d->img->yres,
            final ? "took" : "elapsed", rc_now() - d->t0);
    if (final)
        fputc('\n', stderr);
    fflush(stderr);
}

/* Take the message s announced and answer it with the next row (or -1). */
static void serve(Dealer *d, const MPI_Status *s)
{
    int32_t deal;
    if (s->MPI_TAG == TAG_ROW) {
        MPI_Recv(d->msg, (int)row_bytes(d->p), MPI_BYTE, s->MPI_SOURCE, TAG_ROW,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (d->msg->y >= 0 && d->msg->y < d->img->yres)
            memcpy(d->img->pix + (size_t)d->msg->y * d->img->xres * 3, d->msg->pix,
                   (size_t)d->img->xres * 3 * sizeof(float));
        d->done++;
    } else {
        MPI_Recv(NULL, 0, MPI_BYTE, s->MPI_SOURCE, s->MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
    }
    deal = d->next < d->img->yres ? d->next++ : -1;
    d->stops += deal < 0;
    MPI_Send(&deal, 1, MPI_INT32_T, s->MPI_SOURCE, TAG_DEAL, MPI_COMM_WORLD);
}

static void deal_rows(Dealer *d, TrcShader *sh)
{
    int n = d->img->yres;
    while (d->done < n || d->stops < d->nstops) {
        MPI_Status s;
        int flag = 0;
        if (d->next < n)
            MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &s);
        else {
            MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &s);
            flag = 1;
        }
        if (flag) {
            serve(d, &s);
            continue;
        }
        int y = d->next++;
        trc_render_row(sh, d->p, y, d->img->pix + (size_t)y * d->img->xres * 3);
        d->done++;
        progress(d, 0);
    }
}

/* ---- the other ranks -------------------------------------------------------- */

static void work_rows(const TrcRenderParams *p, TrcShader *sh, RowMsg *buf[INFLIGHT])
{
    MPI_Request pend[INFLIGHT] = { MPI_REQUEST_NULL, MPI_REQUEST_NULL };
    int stops = 0, k = 0;
    for (int i = 0; i < INFLIGHT; i++)
        MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_REQ, MPI_COMM_WORLD);
    while (stops < INFLIGHT) {
        int32_t y;
        MPI_Recv(&y, 1, MPI_INT32_T, 0, TAG_DEAL, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (y < 0) {
            stops++;
            continue;
        }
        MPI_Wait(&pend[k], MPI_STATUS_IGNORE);     /* the buffer is free again */
        buf[k]->y = y;
        trc_render_row(sh, p, y, buf[k]->pix);
        MPI_Isend(buf[k], (int)row_bytes(p), MPI_BYTE, 0, TAG_ROW, MPI_COMM_WORLD, &pend[k]);
        k = (k + 1) % INFLIGHT;
    }
    MPI_Waitall(INFLIGHT, pend, MPI_STATUSES_IGNORE);
}

/* ---- the whole render ---------------------------------------------------------- */

static int fail_all(RcErr *err, const char *what)
{
    /* One rank cannot go on alone and the others would wait for it
    ** forever: MPI's way out is to end the job. */
    fprintf(stderr, "raycost: trace: %s\n", what);
    MPI_Abort(MPI_COMM_WORLD, 1);
    return rc_fail(err, NULL, 0, "%s", what);
}

static int render_mpi(const TrcStage *st, const TrcRenderParams *p, TrcImage *img,
                      TrcRenderResult *res, int rank, int size, RcErr *err)
{
    TrcShader sh;
    double t0 = rc_now(), c0 = rc_cpu_now(), cpu;
    int64_t sum[sizeof(TrcCounts) / sizeof(int64_t)];
    memset(&sh, 0, sizeof sh);
    sh.st = st;
    if (p->xres < 1 || p->yres < 1 || (size_t)p->xres * p->yres > ((size_t)1 << 28))
        return rc_fail(err, NULL, 0, "image size %d x %d out of range", p->xres, p->yres);
    if (rank == 0) {
        Dealer d = { p, img, NULL, 0, 0, 0, INFLIGHT * (size - 1), t0, t0, p->quiet };
        img->xres = p->xres;
        img->yres = p->yres;
        img->pix = rc_calloc((size_t)p->xres * p->yres * 3, sizeof(float));
        d.msg = rc_alloc(row_bytes(p));
        if (!img->pix || !d.msg)
            return fail_all(err, "memory limit reached (image)");
        deal_rows(&d, &sh);
        progress(&d, 1);
        rc_free(d.msg);
    } else {
        RowMsg *buf[INFLIGHT];
        for (int i = 0; i < INFLIGHT; i++)
            if (!(buf[i] = rc_alloc(row_bytes(p))))
                return fail_all(err, "memory limit reached (row buffer)");
        work_rows(p, &sh, buf);
        for (int i = 0; i < INFLIGHT; i++)
            rc_free(buf[i]);
    }
    /* integer sums: the same whatever the order */
    MPI_Reduce(&sh.cnt, sum, (int)(sizeof sum / sizeof sum[0]), MPI_INT64_T, MPI_SUM, 0,
               MPI_COMM_WORLD);
    cpu = rc_cpu_now() - c0;
    MPI_Reduce(rank == 0 ? MPI_IN_PLACE : &cpu, &cpu, 1, MPI_DOUBLE, MPI_SUM, 0,
               MPI_COMM_WORLD);
    if (rank == 0) {
        memcpy(&res->cnt, sum, sizeof res->cnt);
        res->wall = rc_now() - t0;
        res->cpu = cpu;
        res->nthreads = size;
    }
    return 0;
}

int trc_mpi_render(const TrcStage *st, const TrcRenderParams *p, TrcImage *img,
                   TrcRenderResult *res, int *is_root, RcErr *err)
{
    int rank = 0, size = 1, rc, inited = 0;
    *is_root = 1;
    if (!under_mpirun())
        return trc_render(st, p, img, res, err);
    MPI_Initialized(&inited);
    if (!inited && MPI_Init(NULL, NULL) != MPI_SUCCESS)
        return rc_fail(err, NULL, 0, "MPI_Init failed");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    memset(res, 0, sizeof *res);
    *is_root = rank == 0;
    if (size == 1)
        rc = trc_render(st, p, img, res, err);
    else
        rc = render_mpi(st, p, img, res, rank, size, err);
    MPI_Finalize();
    return rc;
}

#else
/* The plain build: nothing here (ISO C wants a declaration in a file). */
typedef int trc_mpi_not_built;
#endif
