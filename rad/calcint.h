/*
** calcint.h — private to the evaluator (calclex.c, calcparse.c,
** calceval.c, calclib.c): expression trees, definitions, activations.
**
** A tree node's kids are a list (kid, then next).  Operators are their
** own character ('+', '-', '*', '/', '^'); a call is CN_FUNC whose first
** kid is the function (CN_VAR, or CN_ARG for a function passed as an
** argument) and whose other kids are the arguments.  Nodes live in the
** evaluator's arena; nothing is freed before calc_free().
*/
#ifndef RAD_CALCINT_H
#define RAD_CALCINT_H

#include "rad/calc.h"

enum { CN_NUM = 1, CN_VAR, CN_ARG, CN_FUNC, CN_NEG };

typedef struct CalcVar CalcVar;

typedef struct CalcNode {
    int type;
    int nkids;
    int height;                 /* 1 + the tallest kid */
    int line, col;              /* where its text starts */
    const char *src;
    struct CalcNode *kid, *next;
    double num;                 /* CN_NUM */
    CalcVar *var;               /* CN_VAR */
    int arg;                    /* CN_ARG: 1-based parameter */
} CalcNode;

/* A definition: variable (nparams < 0) or function. */
typedef struct CalcDef {
    int assign;                 /* '=' or ':' */
    int nparams;
    CalcNode *expr;
    int clocked;                /* a variable whose value is cached */
    unsigned long tick;         /* clock of the cached value (0 = none) */
    double value;
} CalcDef;

struct CalcVar {
    char *name;
    CalcDef *def;               /* NULL: undefined (or a library function) */
    CalcVar *next;              /* hash chain */
};

typedef struct CalcLib {
    char name[CALC_MAX_NAME + 1];
    int nargs, constant;
    CalcLibFn fn;
    void *ud;
} CalcLib;

/* One function call being evaluated (Radiance's activation record). */
typedef struct CalcAct {
    const char *name;
    struct CalcAct *prev;
    double *ap;                 /* argument values */
    unsigned long an;           /* bit i: ap[i] is known */
    const CalcNode *fun;        /* the call, NULL for calc_call() */
} CalcAct;

#define CALC_NHASH  521
#define CALC_MAXLIB 64
#define CALC_ALIST  10          /* argument values kept per call */
#define CALC_CLOCK_MAX (1UL << 31)

/* The scanner: Radiance reads a character at a time and keeps the next
** non-blank one in nextc. */
typedef struct CalcLex {
    const char *src;
    const char *s;
    size_t n, pos;
    int line, col;              /* of the next raw character */
    int colshift;
    int nextc;                  /* -1 at the end */
    int nline, ncol;            /* where nextc is */
} CalcLex;

struct Calc {
    RcArena *arena;
    CalcVar *hash[CALC_NHASH];
    CalcLib lib[CALC_MAXLIB];
    int nlib;
    CalcAct *cur;
    unsigned long eclock;
    int optimized;
    int rconst;                 /* fold constants while parsing */
    int cerrno;                 /* Radiance's cal_errno: EDOM, ERANGE or 0 */
    int depth;                  /* nested evaluations */
    long steps;                 /* evaluations since the last entry point */
    long max_steps;
    long total_steps;           /* evaluations since the evaluator was made:
                                ** a generator calling a slow function on
                                ** many points stops at CALC_MAX_TOTAL_STEPS */
    long nnodes;
    int failed;                 /* sticky: an error is in *err */
    RcErr *err;
    RcErr first;                /* the error that stopped it, for later calls */
    CalcLex lx;
    int pdepth;                 /* parser recursion */
    const char **params;        /* parameters of the function being parsed */
    int nparams;
    int warned_domain;
};

/* -1 with *err set to the stored error when the evaluator has failed. */
int calc_stopped(Calc *c, RcErr *err);

/* calclex.c */
void calc_lex_init(Calc *c, const char *src, int line, int colshift,
                   const char *text, size_t len);
int  calc_scan(Calc *c);            /* advance; returns the raw character passed */
int  calc_syntax(Calc *c, const char *msg);  /* error at nextc; returns -1 */
int  calc_fail_at(Calc *c, const char *src, int line, int col, const char *fmt, ...)
        __attribute__((format(printf, 5, 6)));
char *calc_get_name(Calc *c, char *buf);     /* buf: CALC_MAX_NAME+1 */
double calc_get_num(Calc *c, int *ok);

/* calcparse.c */
int calc_statement(Calc *c);
CalcNode *calc_parse_e1(Calc *c);
CalcNode *calc_node(Calc *c, int type);

/* calceval.c */
double calc_value(Calc *c, const CalcNode *n);
CalcVar *calc_var_find(const Calc *c, const char *name);
CalcVar *calc_var_get(Calc *c, const char *name);
void calc_optimize_node(Calc *c, CalcNode *n);
int calc_is_const_fun(const Calc *c, const CalcNode *n);

/* calclib.c */
const CalcLib *calc_lib_find(const Calc *c, const char *name);
int calc_lib_init(Calc *c);

#endif
