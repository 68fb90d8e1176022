/*
** gen.h — private to rad/: what the built-in gensurf, genrev and genworm
** share (gencommon.c): the evaluator set up as they set it up, their -e
** and -f options, the "# command line" header, and counts read with eval.
*/
#ifndef RAD_GEN_H
#define RAD_GEN_H

#include "rad/rad.h"
#include "rad/calc.h"

/* A new evaluator with PI and the hermite, bezier and bspline functions. */
Calc *gen_calc_new(RcErr *err);

/* argv[*i] is -e or -f: compile its value and step *i past it.
** Returns 1 if handled, 0 if argv[*i] is neither, -1 on error. */
int gen_calc_option(Calc *c, const char *dir, int argc, char **argv, int *i, RcErr *err);

/* Compile "<fname>(<params>)=<expr>;" as the programs do; errors point
** into expr, named by `what` (e.g. "x(s,t)"). */
int gen_define(Calc *c, const char *fname, const char *params, const char *what,
               const char *expr, RcErr *err);

/* eval(expr) + .5 truncated, as the programs read m, n and nseg: 1 and
** *n set if it is in 1..max, 0 if below 1 (usage error), -1 on an
** evaluation error or when it passes max (err filled). */
int gen_count(Calc *c, const char *what, const char *expr, long max, long *n, RcErr *err);

/* "# prog args...\n" with Radiance's quoting, prog without its directory. */
void gen_header(RcBuf *out, int argc, char **argv);

/* Radiance's DOT and normalize as the stock (-mfma) binaries compute
** them: rc_fdot and rc_fnormalize (rad/rc.h). */

/* The programs.  argv[0] is the name as typed; `dir` is where relative
** files are read from; `in` is standard input (gensurf's "-" data). */
int rad_gensurf_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                     const char *in, size_t inlen, RcBuf *out, RcErr *err);
int rad_genrev_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                    RcBuf *out, RcErr *err);
int rad_genworm_main(const RadOptions *opt, const char *dir, int argc, char **argv,
                     RcBuf *out, RcErr *err);

#endif
