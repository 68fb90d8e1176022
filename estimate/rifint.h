/*
** rifint.h — private to the rif*.c files: the variables of rad's control
** file as rad keeps them, and the state of one `rad -n` pass.
**
** rad's own order matters twice: its table of variables (alphabetical by
** name, upper case before lower) decides which name an abbreviation
** matches and the order `rad -e` prints them in; its main() decides the
** order of the checks and of the commands it prints.  Both are kept.
*/
#ifndef RIFINT_H
#define RIFINT_H

#include <time.h>
#include "estimate/estimate.h"

/* The variables, in rad's table order. */
enum {
    RV_AMBFILE, RV_DETAIL, RV_EXPOSURE, RV_EYESEP, RV_ILLUM, RV_INDIRECT,
    RV_MATERIAL, RV_MKILLUM, RV_MKPMAP, RV_OBJECT, RV_OCONV, RV_OCTREE,
    RV_OPTFILE, RV_PCMAP, RV_PENUMBRAS, RV_PFILT, RV_PGMAP, RV_PICTURE,
    RV_QUALITY, RV_RAWFILE, RV_RENDER, RV_REPORT, RV_RESOLUTION, RV_RPICT,
    RV_RVU, RV_SCENE, RV_UP, RV_VARIABILITY, RV_VIEWS, RV_ZFILE, RV_ZONE,
    RV_N
};

/* How a variable's assignments are checked (rad's fixval functions). */
enum {
    RK_STR,     /* one value, surrounding quotes removed */
    RK_QUAL,    /* one of LOW MEDIUM HIGH, any case-insensitive prefix */
    RK_FLT,     /* one real number */
    RK_CAT,     /* every assignment joined with spaces */
    RK_INT,     /* one integer */
    RK_BOOL,    /* TRUE or FALSE, any prefix */
    RK_ONE,     /* one value, kept as written */
    RK_LIST     /* view: each assignment kept apart */
};

typedef struct RifAss {         /* one assignment */
    char *val;                  /* squeezed as rad squeezes it */
    int   line;                 /* -1: from the command line; 0: a default */
    struct RifAss *next;
} RifAss;

typedef struct RifVar {
    RifAss *first, *last;
    int     nass;
    RifAss *parts;              /* list-valued: the assignments before joining */
} RifVar;

#define RIF_MAXLINE    511      /* rad reads lines into a 512-byte buffer */
#define RIF_MAXASS     20000    /* assignments in all */
#define RIF_MAXVIEWS   1000
#define RIF_MAXSTEPS   (6 * RIF_MAXVIEWS + 16)

typedef struct Rif {
    const char *path;           /* the .rif as named */
    char       *radname;        /* path without its suffix */
    RifVar      v[RV_N];
    int         nass;
    RcArena    *arena;          /* every string above and below */
    const EstRifOptions *opt;
    RcErr      *err;
    /* file dates as rad sees them (0 = no such file) */
    time_t      scenedate, octreedate, matdate, illumdate;
    time_t      oct0date, oct1date, pgmapdate, pcmapdate;
    const char *oct0name, *oct1name, *pgmapname, *pcmapname;
    const char *c_oconv, *c_mkillum, *c_mkpmap, *c_rpict, *c_pfilt;
    int         have_cube;
    double      cube_org[3], cube_size;
    int         cube_from;      /* EST_RIF_CUBE_* */
    int         overture;       /* set by the quality tables, as rad's global */
    EstRif     *out;
    int         capstep, caprun;    /* room in out->step, out->run */
} Rif;

/* rifvars.c */
const char *rif_var_name(int v);
int   rif_var_kind(int v);
const char *rif_val(const Rif *r, int v);          /* last (only) value or NULL */
const char *rif_nval(const Rif *r, int v, int n);  /* n-th assignment or NULL */
int   rif_line(const Rif *r, int v);               /* line of the last assignment */
int   rif_nline(const Rif *r, int v, int n);       /* line of the n-th one */
int   rif_let(const Rif *r, int v);                /* upper-cased first letter */
int   rif_set(Rif *r, int v, const char *val);     /* a default (line 0) */
int   rif_load(Rif *r, RcErr *err);                /* file, then opt->set */
int   rif_check(Rif *r, RcErr *err);               /* rad's checkvalues() */
int   rif_print_vars(const Rif *r, RcBuf *b);      /* rad -e */
int   rif_fail(const Rif *r, int v, const char *fmt, ...)
        __attribute__((format(printf, 3, 4)));

/* rifplan.c */
int   rif_check_files(Rif *r);
int   rif_defaults(Rif *r);
int   rif_cube(Rif *r, double org[3], double *size);
int   rif_oconv(Rif *r);
int   rif_mkpmap(Rif *r);
int   rif_ambfile(Rif *r);
int   rif_report(Rif *r, char *rep, size_t n);     /* " -t N [-e file]" or "" */
int   rif_step(Rif *r, int kind, RcBuf *cmd);      /* takes cmd's text */
char *rif_strdup(Rif *r, const char *s);
time_t rif_fdate(const char *path);

/* rifopts.c */
int   rif_render_opts(Rif *r, RcBuf *op, RcBuf *po);
void  rif_pfilt_opts(Rif *r, RcBuf *po);
void  rif_addarg(RcBuf *b, const char *arg);       /* " arg" */
const char *rif_skip_words(const char *s, int n);  /* rad's sskip2 */
void  rif_first_word(char *dst, size_t n, const char *s);   /* rad's atos */

/* rifview.c */
int   rif_runs(Rif *r, const char *opts, const char *po);
int   rif_split_words(Rif *r, const char *s, int *argc, char ***argv);

#endif
