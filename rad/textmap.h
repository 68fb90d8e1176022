/*
** textmap.h — a scene file's text mapped rather than copied (textmap.c).
** Private to rad/ (used by read.c).
*/
#ifndef RAD_TEXTMAP_H
#define RAD_TEXTMAP_H

#include "rad/rc.h"

typedef struct RadText {
    const char *s;              /* the file's bytes (no NUL at the end) */
    size_t      len;
} RadText;

/* Map the regular file at path for reading: 1 (t filled), 0 when it is
** not mapped (standard input, a pipe, an empty or unreadable file: read it
** the ordinary way, which also gives the messages), -1 on a NUL byte
** (err set as rc_buf_read_file sets it).  Until rad_text_unmap a file cut
** short meanwhile reads as NUL bytes instead of killing the program. */
int rad_text_map(RadText *t, const char *path, RcErr *err);
/* Unmap; -1 with err set if the file was cut short while mapped. */
int rad_text_unmap(RadText *t, const char *path, RcErr *err);

#endif
