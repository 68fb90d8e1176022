/*
** xfint.h — private to rad/: the pieces of the built-in xform
** (xform.c: arguments, arrays, -f, files; xfobj.c: the reading loop and
** the per-type transformation of spec §7.3, §7.4).
*/
#ifndef RAD_XFINT_H
#define RAD_XFINT_H

#include "rad/rad.h"

/* Where standard input comes from: given text, or (CLI) the real stdin
** read on first use, once, so every array copy sees the same text. */
typedef struct XfInput {
    const char *text;
    size_t len;
    int lazy;                   /* read the process's stdin when needed */
    int loaded;
    RcBuf buf;
    long nobj;                  /* objects written by all copies so far */
} XfInput;

/* The settings of one xform run (one copy of an array). */
typedef struct XfRun {
    const RadOptions *opt;
    int argc;
    char **argv;
    const char *newmod;         /* -m, NULL = keep */
    char *prefix;               /* -n values joined by '.', NULL = none */
    int expand;                 /* run ! lines (default), else -c copies them */
    int invert;                 /* -I given an odd number of times */
    int reverse;                /* reverse polygon vertex order */
    RadXf xf;                   /* the total transform */
    double sca;                 /* |scale| */
    int tstart, xac;            /* transform words are argv[tstart..xac-1] */
    const char *cflags;         /* cflags[k]: argv[k] is a -c program option */
    XfInput *in;
    RcBuf *out;
} XfRun;

/* Transform scene text; `name` for messages, `dir` where its !commands run. */
int xf_text(XfRun *r, const char *name, const char *dir,
            const char *text, size_t len, int depth, RcErr *err);

int  xf_max_depth(const RadOptions *opt);


/* rad_xform_main with the option of reading the real stdin lazily. */
int xf_main(const RadOptions *opt, const char *dir, int argc, char **argv,
            XfInput *in, RcBuf *out, int depth, RcErr *err);

#endif
