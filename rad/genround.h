/* genround.h — private to rad/genbox.c: the tessellated rounded box. */
#ifndef RAD_GENROUND_H
#define RAD_GENROUND_H

#include "rad/rc.h"

/* Write the rounded box of genbox -r with rounding level `level` (the
** number of halvings of each corner's octant).  Only level 2 (-n 3 or
** -n 4) is confirmed against Radiance; returns -1 for any other. */
int genbox_round(RcBuf *out, const char *mat, const char *name,
                 const double size[3], double r, int level);

#endif
