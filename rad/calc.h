/*
** calc.h — private to rad/: Radiance's expression language (.cal files,
** -e expressions) as gensurf, genrev and genworm use it.
**
** The language: statements `name = expr;`, `name : expr;` (a constant),
** `f(a,b) = expr;`; operators + - * / ^ with unary minus binding tighter
** than ^; the library acos asin atan atan2 ceil cos exp floor if log
** log10 max min rand select sin sqrt tan, plus what a program adds.
** Variables are bound by name at run time, arguments are evaluated
** lazily (so recursive definitions end), and the compile-time rewrites
** Radiance makes (constant folding, x/c into x*(1/c), flattened sums and
** products) are made the same way, because they change the last bits of
** the results and the generators' output is compared byte for byte.
**
** Errors carry "source:line:column" in RcErr.file (line 0).  A division
** by zero, an undefined name, a missing argument or recursion past the
** depth limit stops the evaluation with such an error; Radiance warns and
** goes on with 0 for the first, and aborts or crashes for the others.
** Domain errors of the library (sqrt(-1), log(0), overflow) give 0 as in
** Radiance, with one warning per evaluator.
*/
#ifndef RAD_CALC_H
#define RAD_CALC_H

#include "rad/rc.h"

typedef struct Calc Calc;

/* Limits, each reported with its own message. */
#define CALC_MAX_NODES     1000000  /* expression nodes made by one evaluator */
#define CALC_MAX_HEIGHT    1000     /* nesting of one expression */
#define CALC_MAX_DEPTH     10000    /* nested evaluation (recursive definitions) */
#define CALC_MAX_STEPS     10000000L /* node evaluations in one call (f(n)=f(n-1)+f(n-1)) */
#define CALC_MAX_TOTAL_STEPS 50000000L /* in all the calls of one evaluator */
#define CALC_MAX_NAME      127      /* Radiance keeps this much of a name */

/* A library function: it reads its arguments with calc_arg(). */
typedef double (*CalcLibFn)(Calc *c, void *ud);

Calc *calc_new(void);                   /* NULL when out of memory */
void  calc_free(Calc *c);

/* Lower the evaluation budget of one call (default CALC_MAX_STEPS). */
void calc_set_step_limit(Calc *c, long steps);

/* Set constant `name` (a ':' definition), as Radiance's varset. */
int calc_set_const(Calc *c, const char *name, double v, RcErr *err);
/* Add or replace a library function with nargs arguments; `constant`
** means calls with constant arguments are folded when parsed. */
int calc_set_lib(Calc *c, const char *name, int nargs, int constant,
                 CalcLibFn fn, void *ud, RcErr *err);

/* Compile statements from text.  `src` names the text in messages;
** line numbers start at `line`, columns of the first line are shifted by
** -colshift (so a prefix the program added is not counted). */
int calc_compile(Calc *c, const char *src, int line, int colshift,
                 const char *text, size_t len, RcErr *err);
/* Compile the file found as Radiance's -f finds it: as given when it
** starts with '/' or '.', else along RAYPATH (default ":/usr/local/lib/ray"),
** relative to directory `dir`.  Read only. */
int calc_compile_file(Calc *c, const char *dir, const char *name, RcErr *err);

/* Evaluate one expression as Radiance's eval(): no constant folding. */
int calc_eval_string(Calc *c, const char *src, const char *expr, double *v, RcErr *err);

/* Turn on the optimizations Radiance's doptimize(1) makes to every
** definition, and start the value clock (eclock++). */
void calc_optimize(Calc *c);

/* How many arguments function `name` takes (its definition's, or the
** library's); 0 if it is not a function. */
int calc_fun_nargs(const Calc *c, const char *name);
/* Call function `name` with n given arguments (funvalue). */
int calc_call(Calc *c, const char *name, int n, const double *a, double *v, RcErr *err);

/* For library functions: argument i (1-based) of the active call, and
** how many there are. */
double calc_arg(Calc *c, int i);
int    calc_nargs(Calc *c);

#endif
