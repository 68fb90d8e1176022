/*
** ambprice.c — the ambient cache "priced": a cache that decides, as the
** real one does, where new records are needed, but makes each one without
** sampling its hemisphere — the record takes the shape (radii, axes) and
** value of the nearest record of a model cache made by a real render of
** the same scene at a lower resolution.  The full-resolution prediction
** (calibrate/rpredict.c) counts such records to learn how many the real
** render would make, at the price of its primary rays only.
*/
#include "trace/ambint.h"

#include <math.h>
#include <string.h>

void trc_amb_price_from(TrcAmb *a, const TrcAmb *model)
{
    a->model = model;
}

/* The model's record nearest to p among those facing like n (any, if
** none does); NULL if the model has none. */
static const AmbRec *nearest(const TrcAmb *m, const double p[3], const double n[3])
{
    const AmbRec *best = NULL;
    double bd = 0;
    int bface = 0;
    for (size_t i = 0; i < m->nrec; i++) {
        const AmbRec *r = &m->rec[i];
        double d = 0;
        for (int k = 0; k < 3; k++)
            d += (p[k] - r->pos[k]) * (p[k] - r->pos[k]);
        int face = rc_dot(n, r->ndir) > 0.5;
        if (!best || face > bface || (face == bface && d < bd)) {
            best = r;
            bd = d;
            bface = face;
        }
    }
    return best;
}

int amb_price_record(TrcAmb *a, const double p[3], const double n[3], int al,
                     double rweight, double val[3])
{
    const AmbRec *m = nearest(a->model, p, n);
    AmbRec r;
    double w = 1.0;
    for (int i = al; i-- > 0; )
        w *= AMB_AVGREFL;
    if (rweight < 0.1 * w)
        w = 1.25 * rweight;
    memset(&r, 0, sizeof r);
    for (int k = 0; k < 3; k++) {
        r.pos[k] = (float)p[k];
        r.val[k] = m ? m->val[k] : 0.0f;
        val[k] = r.val[k];
    }
    amb_dir_decode(r.ndir, amb_dir_encode(n));
    if (m && fabs(rc_dot(m->udir, r.ndir)) < 0.9) {
        double u[3], d = rc_dot(m->udir, r.ndir);
        for (int k = 0; k < 3; k++)                 /* the model's axis, in this plane */
            u[k] = m->udir[k] - d * r.ndir[k];
        rc_normalize(u);
        memcpy(r.udir, u, sizeof u);
    } else {
        double t[3] = { 1, 0, 0 };
        if (fabs(r.ndir[0]) > 0.6)
            t[0] = 0, t[1] = 1;
        amb_cross(r.udir, t, r.ndir);
        rc_normalize(r.udir);
    }
    r.lvl = al;
    r.weight = (float)w;
    r.rad[0] = m ? m->rad[0] : (float)a->minarad;
    r.rad[1] = m ? m->rad[1] : (float)a->minarad;
    if (amb_cache_insert(a, &r) < 0) {
        a->oom = 1;
        return 0;
    }
    a->st.records++;
    return 1;
}
