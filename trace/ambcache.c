/*
** ambcache.c — the ambient cache's records and their octree over the
** scene cube (spec rpict.md §5.3 end, §5.4): insertion at the first node
** no bigger than twice a record's reach, and the lookup that sums the
** records a point may reuse, with their six conditions and the leak
** test.  Nodes and records live in growable arrays and refer to each
** other by index, so growing them never leaves a dangling pointer.
*/
#include "trace/ambint.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

int amb_cache_init(TrcAmb *a)
{
    if (rc_grow((void **)&a->node, &a->capnode, 1, sizeof *a->node) < 0)
        return -1;
    a->node[0].alist = -1;
    a->node[0].kid = -1;
    a->nnode = 1;
    return 0;
}

/* Eight children for node ni, all empty.  0, or -1 on OOM. */
static int split_node(TrcAmb *a, size_t ni)
{
    if (a->nnode > (size_t)INT32_MAX - 8 ||
        rc_grow((void **)&a->node, &a->capnode, a->nnode + 8, sizeof *a->node) < 0)
        return -1;
    a->node[ni].kid = (int32_t)a->nnode;
    for (int k = 0; k < 8; k++) {
        a->node[a->nnode + k].alist = -1;
        a->node[a->nnode + k].kid = -1;
    }
    a->nnode += 8;
    return 0;
}

/* Link record ri into node ni's list: by level, and within a level by
** decreasing weight, so a lookup can stop at the first record it may not
** use. */
static void link_sorted(TrcAmb *a, size_t ni, int32_t ri)
{
    AmbRec *r = &a->rec[ri];
    int32_t *link = &a->node[ni].alist;
    while (*link >= 0) {
        const AmbRec *e = &a->rec[*link];
        if (e->lvl > r->lvl || (e->lvl == r->lvl && e->weight <= r->weight))
            break;
        link = &a->rec[*link].next;
    }
    r->next = *link;
    *link = ri;
}

int amb_cache_insert(TrcAmb *a, const AmbRec *rec)
{
    if (a->nrec >= (size_t)INT32_MAX ||
        rc_grow((void **)&a->rec, &a->caprec, a->nrec + 1, sizeof *a->rec) < 0)
        return -1;
    int32_t ri = (int32_t)a->nrec;
    /* descend while a child would still hold the record's whole reach */
    double c0[3] = { a->cube_org[0], a->cube_org[1], a->cube_org[2] };
    double s = a->cube_size;
    size_t ni = 0;
    while (s*0.5 > rec->rad[1]*a->aa) {
        if (a->node[ni].kid < 0 && split_node(a, ni) < 0)
            return -1;
        s *= 0.5;
        int branch = 0;
        for (int k = 0; k < 3; k++)
            if (rec->pos[k] > c0[k] + s) {
                c0[k] += s;
                branch |= 1 << k;
            }
        ni = (size_t)a->node[ni].kid + branch;
    }
    a->rec[ri] = *rec;
    a->nrec++;
    link_sorted(a, ni, ri);
    double l = amb_lum((double[3]){ rec->val[0], rec->val[1], rec->val[2] });
    if (l > RC_FTINY) {         /* for -aw */
        a->avsum += log(l);
        a->navsum++;
    }
    return 0;
}

/* Radiance's plugaleak: when the record's corral marks the direction
** from the record toward p, cast one shadow ray from p to a point 20
** degrees above the record's plane; 1 if something blocks it. */
static int leak_blocked(TrcAmb *a, const double p[3], const double n[3],
                        const AmbRec *r, double ang, TrcAmbLeakFn leak, void *ctx)
{
    const double cos70sq = 0.1169778;
    ang += 2.*PI*(ang < 0);
    int k = (int)(ang*(16./PI));
    if (k < 0 || k > 31 || !(r->corral >> k & 1))
        return 0;
    double vdif[3], t[2];
    for (int i = 0; i < 3; i++)
        vdif[i] = r->pos[i] - p[i];
    /* the normal's sign drops out of the quadratic, so the oriented
    ** normal does as well as Radiance's unoriented one */
    double normdot = rc_dot(r->ndir, n), ndotd = rc_dot(vdif, n);
    double nadotd = rc_dot(vdif, r->ndir);
    double qa = normdot*normdot - cos70sq;
    double qb = 2.0*(normdot*ndotd - nadotd*cos70sq);
    double qc = ndotd*ndotd - rc_dot(vdif, vdif)*cos70sq;
    if (trc_quadratic(t, qa, qb, qc) != 2)
        return 1;
    if (t[1] <= RC_FTINY)
        return 0;
    double dir[3];
    for (int i = 0; i < 3; i++)
        dir[i] = vdif[i] + r->ndir[i]*t[1];
    double len = rc_normalize(dir);
    if (len <= 0 || !leak)
        return 0;
    a->st.leaktests++;
    return leak(ctx, p, dir, len);
}

/* The record's value moved to p and turned to n with its gradients;
** 0 when the scale falls to the 0.05 floor (the record is not used). */
static int extrapolate(const AmbRec *r, const double p[3], const double n[3],
                       const double vdir[3], double out[3])
{
    double d = 1.0, v1[3];
    for (int i = 3; i--; )
        d += (p[i] - r->pos[i]) * (r->gpos[0]*r->udir[i] + r->gpos[1]*vdir[i]);
    amb_cross(v1, r->ndir, n);
    for (int i = 3; i--; )
        d += v1[i] * (r->gdir[0]*r->udir[i] + r->gdir[1]*vdir[i]);
    if (d < 0.05)
        d = 0.05;
    else if (d > 20.)
        d = 20.;
    for (int k = 0; k < 3; k++)
        out[k] = r->val[k] * d;
    return d > 0.05;
}

typedef struct Query {
    TrcAmb *a;
    const double *p, *n;
    double rweight;
    int al;
    TrcAmbLeakFn leak;
    void *ctx;
    double *acol;
} Query;

/* Conditions 1-6 of spec §5.4 for one node's list. */
static double sum_list(Query *q, int32_t ri)
{
    TrcAmb *a = q->a;
    const double aa = a->aa;
    double maxangle = 10.0*PI/180. + aa, wsum = 0;
    if (ri >= 0 && a->rec[ri].lvl <= q->al && q->rweight < 0.6)
        maxangle = (maxangle - PI/2.)*pow(q->rweight, 0.13) + PI/2.;
    for (; ri >= 0; ri = a->rec[ri].next) {
        const AmbRec *r = &a->rec[ri];
        if (r->lvl > q->al || (r->lvl == q->al && r->weight < 0.9*q->rweight))
            break;                          /* sorted: none further either */
        double d = rc_dot(r->ndir, q->n);
        if (d <= 0.0)
            continue;
        double dr2 = 2.0 - 2.0*d;           /* angle squared, roughly */
        if (dr2 >= maxangle*maxangle)
            continue;
        double ck[3];
        for (int k = 0; k < 3; k++)
            ck[k] = q->p[k] - r->pos[k];
        d = rc_dot(ck, r->ndir);
        if (d < -a->minarad*aa)
            continue;                       /* too far behind its plane */
        d /= r->rad[0];
        double dt2 = d*d;
        if (dt2 >= aa*aa)
            continue;
        double vdir[3];
        amb_cross(vdir, r->ndir, r->udir);
        double u = rc_dot(ck, r->udir), v = rc_dot(ck, vdir);
        d = u / r->rad[0];
        dt2 += d*d;
        d = v / r->rad[1];
        dt2 += d*d;
        if (dt2 >= aa*aa)
            continue;
        if (r->corral && leak_blocked(a, q->p, q->n, r, atan2(v, u), q->leak, q->ctx))
            continue;
        double val[3];
        if (!extrapolate(r, q->p, q->n, vdir, val))
            continue;
        double w = (1.0 - sqrt(dr2)/maxangle) * (1.0 - sqrt(dt2)/aa);
        for (int k = 0; k < 3; k++)
            q->acol[k] += w*val[k];
        wsum += w;
    }
    return wsum;
}

/* Children first (those whose cube, grown by a child's size on every
** side, holds p); the node's own list is skipped when the children
** already gave enough weight at a size still above minarad's reach. */
static double sum_node(Query *q, size_t ni, const double c0[3], double s)
{
    TrcAmb *a = q->a;
    double wsum = 0;
    if (a->node[ni].kid >= 0) {
        s *= 0.5;
        for (int i = 0; i < 8; i++) {
            double ck0[3];
            int j;
            for (j = 0; j < 3; j++) {
                ck0[j] = c0[j] + ((1 << j & i) ? s : 0);
                if (q->p[j] < ck0[j] - s || q->p[j] > ck0[j] + 2.0*s)
                    break;
            }
            if (j == 3)
                wsum += sum_node(q, (size_t)a->node[ni].kid + i, ck0, s);
        }
        if (wsum >= 0.05 && s*a->aa > a->minarad)
            return wsum;
    }
    return wsum + sum_list(q, a->node[ni].alist);
}

double amb_cache_lookup(TrcAmb *a, const double p[3], const double n[3],
                        double rweight, int al, TrcAmbLeakFn leak,
                        void *ctx, double acol[3])
{
    Query q = { a, p, n, rweight, al, leak, ctx, acol };
    a->st.lookups++;
    return sum_node(&q, 0, a->cube_org, a->cube_size);
}
