/*
** names.h — private to rad/: the modifier name table (names.c), and the
** origin of a running !command (cmd.c).
*/
#ifndef RAD_NAMES_H
#define RAD_NAMES_H

#include "rad/rad.h"

RadNames *rad_names_new(void);
void      rad_names_free(RadNames *t);
/* Enter object i (already appended) with the equivalence rule of §1.5;
** non-modifiers are only given an empty chain link.  -1 on out of memory. */
int       rad_names_enter(RadScene *sc, int32_t i);

/* cmd.c: the file and line of the !command now running, for warnings. */
void      rad_cmd_origin(const char *file, int line);

#endif
