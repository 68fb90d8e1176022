/*
** check.h — the model check a render service runs on a scene
** (`raycost check`), private to rad/ (check.c, cli_check.c).
*/
#ifndef RAD_CHECK_H
#define RAD_CHECK_H

#include "rad/rad.h"

typedef struct RadMsg {
    int   error;            /* 1 = makes the scene unusable, 0 = warning */
    const char *file;       /* may be NULL */
    int   line;
    char *text;
} RadMsg;

typedef struct RadCheck {
    const RadScene *sc;
    long   ntype[RAD_NTYPES];
    int32_t *uses;          /* per object: surfaces whose material it is */
    char  *reached;         /* per object: modifier reachable from geometry */
    RadMsg *msg;
    size_t nmsg, capmsg;
    int    nerr, nwarn;
    int    oom;
    struct RadMsgKind { const char *fmt; long n; int error; char first[100]; } kind[64];
    int    nkind;           /* messages of one kind past the first few are only counted */
} RadCheck;

/* Examine a scene that was read without a fatal error.  Returns 0, or -1
** when memory ran out (the check is then incomplete). */
int  rad_check(RadCheck *ck, const RadScene *sc);
void rad_check_free(RadCheck *ck);
/* Record a message (error or warning) in the check. */
void rad_check_msg(RadCheck *ck, int error, const char *file, int line,
                   const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/* Locate a file the way Radiance does (spec §4.2): absolute, ./, ../ and
** ~ names as is, else along RAYPATH.  Returns an rc_alloc'ed path or NULL. */
char *rad_find_file(const char *name);

#endif
