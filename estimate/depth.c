/*
** depth.c — eq 4, the weighted average depth of the leaves.
**
** A leaf at depth h has faces of area 4^-h of the root's; the paper
** weighs each leaf by that area because a ray enters a cell with a
** probability in proportion to its surface.  ldexp makes the weights
** exact powers of two, and the sums run in leaf order.
*/
#include <math.h>

#include "estimate/estimate.h"

void est_depth_add(EstDepth *d, int h)
{
    double w = ldexp(1.0, -2 * h);
    d->w += w;
    d->hw += h * w;
}

double est_depth_avg(const EstDepth *d)
{
    return d->w > 0 ? d->hw / d->w : 0.0;
}
