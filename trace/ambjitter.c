/*
** ambjitter.c — where in its cell each hemisphere sample falls, as
** Radiance places it (ambcomp.c's ambsample, spec rpict.md §5.2).
**
** Two things decide it beside plain random numbers:
**
** 1. rpict samples quasi-randomly (-u-, its default): a cell's position
**    comes from urand(), Schlick's anticorrelated table of 2048 entries,
**    indexed by a hash of the ray number, the cell and the pixel.  Within
**    one hemisphere the ray and the pixel are fixed, so the index is
**    (cell * 96289 ^ K) + n over 11 bits with one K a hemisphere: the
**    cells' positions are a fixed pattern, not independent draws.  It
**    matters for counts: the hits of such a hemisphere on a nearby wall
**    lie closer together than independent ones would, so fewer cache
**    records cover them (fixture chair at -ab 2: rpict makes about 15 %
**    fewer second-bounce records with -u- than with -u+, and so did we
**    before this pattern was followed).  K stands for the hash of the ray
**    number and the pixel, which we do not have: a random 11 bits.
**    rtrace's default -u+ draws plain random positions.
**
** 2. A sample too close to a neighbour's is traded for a position from a
**    "used car lot" of 512 earlier ones (trade_patchsamp), grouped by the
**    cell corner they sit in, so the rejected positions are used again
**    elsewhere and the overall spread stays uniform; after 20 trades it
**    is put away from the cell's edges.
*/
#include "trace/ambint.h"

#include <string.h>

#define URBITS   11                 /* rpict's initurand(2048) */
#define URSIZE   (1 << URBITS)
#define LOTSIZE  AMB_LOTSIZE
#define COTHER   4                  /* class of positions not in a corner */
#define CMAXTARGET ((int)(LOTSIZE*AMB_MINSDIST/(1 - AMB_MINSDIST)))

static int below(TrcRng *rng, int m)    /* uniform in 0..m-1; 0 if m <= 0 */
{
    if (m <= 0)
        return 0;
    int x = (int)(trc_rng_uniform(rng) * m);
    return x < m ? x : m - 1;
}

/* Schlick's table: each doubling splits every entry e into 2e and 2e+1,
** one going to each half at random, so neighbours in the table are far
** apart in value. */
int amb_jitter_init(TrcAmb *a, int quasi, uint64_t seed)
{
    TrcRng rng;
    trc_rng_seed(&rng, seed, 0x616d626a);       /* its own stream */
    memset(a->gterm, 0, sizeof a->gterm);
    a->lotrng = rng;
    if (!quasi)
        return 0;
    a->urperm = rc_alloc(URSIZE * sizeof *a->urperm);
    if (!a->urperm)
        return -1;
    a->urperm[0] = 0;
    for (int off = 1; off < URSIZE; off <<= 1)
        for (int i = off; i--; ) {
            a->urperm[i + off] = a->urperm[i] = (uint16_t)(a->urperm[i] << 1);
            if (trc_rng_uniform(&rng) < 0.5)
                a->urperm[i]++;
            else
                a->urperm[i + off]++;
        }
    return 0;
}

unsigned amb_jitter_key(const TrcAmb *a, TrcRng *rng)
{
    return a->urperm ? (unsigned)below(rng, URSIZE) : 0;
}

/* Radiance's multisamp for two dimensions: the digits of r in base 4
** dealt out bit by bit, 8 bits each, the rest random. */
static void split2(double ss[2], double r, TrcRng *rng)
{
    int t0 = 0, t1 = 0;
    for (int d = 0; d < 8; d++) {
        double s = r * 4;
        int k = (int)s;
        r = s - k;
        t1 = 2*t1 + (k >> 1 & 1);
        t0 = 2*t0 + (k & 1);
    }
    ss[0] = (t0 + trc_rng_uniform(rng)) / 256.;
    ss[1] = (t1 + trc_rng_uniform(rng)) / 256.;
}

void amb_cell_position(const TrcAmb *a, TrcRng *rng, unsigned key, int cell, int n,
                       double ss[2])
{
    if (!a->urperm) {
        ss[0] = trc_rng_uniform(rng);
        ss[1] = trc_rng_uniform(rng);
        return;
    }
    unsigned idx = ((((unsigned)cell * 96289u) ^ key) + (unsigned)n) & (URSIZE - 1);
    split2(ss, (a->urperm[idx] + trc_rng_uniform(rng)) / URSIZE, rng);
}

/* Which corner of the cell a position is in (0-3), else COTHER. */
static int corner_class(const double ss[2])
{
    const double lo = AMB_MINSDIST, hi = 1 - AMB_MINSDIST;
    if (ss[0] < lo)
        return ss[1] < lo ? 0 : ss[1] > hi ? 2 : COTHER;
    if (ss[0] > hi)
        return ss[1] < lo ? 1 : ss[1] > hi ? 3 : COTHER;
    return COTHER;
}

/* The lot holds the corner classes in order: class k in
** [gterm[k-1], gterm[k]) (from 0 for k = 0), the rest up to LOTSIZE. */
void amb_trade_position(TrcAmb *a, double ss[2])
{
    TrcRng *rng = &a->lotrng;
    int *gt = a->gterm, x, sc, rc;
    for (;;) {
        while (gt[COTHER] < LOTSIZE) {          /* fill the lot */
            a->lot[gt[COTHER]][0] = (float)trc_rng_uniform(rng);
            a->lot[gt[COTHER]][1] = (float)trc_rng_uniform(rng);
            gt[COTHER]++;
        }
        sc = corner_class(ss);
        if (sc == COTHER)           /* mid-edge: prefer a corner one */
            x = below(rng, gt[COTHER-1] > CMAXTARGET ? gt[COTHER-1] : LOTSIZE);
        else if (sc == 0)           /* anything but the first corner */
            x = gt[0] + below(rng, LOTSIZE - gt[0]);
        else {                      /* anything but its own corner */
            int own = gt[sc] - gt[sc-1];
            x = below(rng, LOTSIZE - own);
            x += (x >= gt[sc-1]) * own;
        }
        if (x < LOTSIZE)
            break;
        memset(gt, 0, sizeof a->gterm); /* every one in one corner: start over */
    }
    double repl[2] = { a->lot[x][0], a->lot[x][1] };
    for (rc = 0; rc < COTHER; rc++)     /* the class group x is in */
        if (x < gt[rc])
            break;
    while (rc > sc) {                   /* move the hole down to sc's group */
        a->lot[x][0] = a->lot[gt[rc-1]][0];
        a->lot[x][1] = a->lot[gt[rc-1]][1];
        x = gt[--rc]++;
    }
    while (rc < sc) {                   /* or up to it */
        --gt[rc];
        a->lot[x][0] = a->lot[gt[rc]][0];
        a->lot[x][1] = a->lot[gt[rc]][1];
        x = gt[rc++];
    }
    a->lot[x][0] = (float)ss[0];
    a->lot[x][1] = (float)ss[1];
    ss[0] = repl[0];
    ss[1] = repl[1];
}
