/*
** xf.c — the transform grammar of xform, instance and mesh (spec §7.2).
**
** Options are read left to right while a word starts with '-'.  Each
** ordinary option is multiplied into the current group; "-i n" closes
** the group (applying it k times, k being the previous repeat count) and
** opens a new one to be applied n times.  The inverse walk uses each
** option's inverse and multiplies on the other side, so that
** inverse = forward^-1 up to rounding.  Anything the grammar does not
** know, or an option with missing or non-numeric arguments, ends the
** list at that word (the caller decides whether that is an error).
*/
#include "rad/rad.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Repeat counts adding up to more than this end the list: a group is
** multiplied in one product at a time (bit-exactness), so hostile counts
** would hang. */
#define RAD_XF_MAXREPS 1000000L

typedef double Mat4[4][4];

static void mat_ident(Mat4 m)
{
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            m[i][j] = i == j ? 1.0 : 0.0;
}

/* c = a x b; c may alias a or b.  Each element is formed the way the
** stock (FMA-contracted) binaries form it (mesh.md §7):
** fma(a3,b3, fma(a2,b2, fma(a0,b0, a1*b1))).  This is what makes the
** confirmed example of spec §7.2 come out exactly; the strict sum
** reproduces the fixtures as well, but not that example. */
static void mat_mul(Mat4 c, Mat4 a, Mat4 b)
{
    Mat4 t;
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            t[i][j] = fma(a[i][3], b[3][j], fma(a[i][2], b[2][j],
                          fma(a[i][0], b[0][j], a[i][1]*b[1][j])));
    memcpy(c, t, sizeof t);
}

/* A number word as the transform grammar accepts it: leading white
** space, the number (§1.4), then end of word or a space/tab/CR/LF
** followed by anything. */
static int num_word(const char *s, int want_int)
{
    char buf[512];
    size_t n;
    while (isspace((unsigned char)*s))
        s++;
    n = strcspn(s, " \t\r\n");
    if (n >= sizeof buf)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    return want_int ? rc_is_int_word(buf) : rc_is_real_word(buf);
}

/* Does option argv[i] (exactly `name`) have `kinds` ('f' real, 'i'
** integer) as its following words? */
static int opt_ok(int argc, char *const *argv, int i, const char *name,
                  const char *kinds)
{
    int k, n = (int)strlen(kinds);
    if (strcmp(argv[i], name) != 0 || i + n >= argc)
        return 0;
    for (k = 0; k < n; k++)
        if (!num_word(argv[i + 1 + k], kinds[k] == 'i'))
            return 0;
    return 1;
}

/* Is a repeat count acceptable, given the products already promised? */
static int reps_ok(const char *s, long *total)
{
    long v = strtol(s, NULL, 10);
    if (v > RAD_XF_MAXREPS || v < -RAD_XF_MAXREPS
        || *total + (v > 0 ? v : 0) > RAD_XF_MAXREPS)
        return 0;
    *total += v > 0 ? v : 0;
    return 1;
}

/* One walk.  inverse=0: forward (G := G x op, M := M x G);
** inverse=1: G := op^-1 x G, M := G x M. */
/* ret <- ret * grp^reps (grp^reps * ret when inverse), the scale by
** gsca^reps.  xform's -a copy k applies its group k times, so a long
** array costs k^2/2 products; the last product is remembered, and a call
** that starts from the same matrices with more repetitions continues
** from it: the same multiplications in the same order, the same bits.
** A product that changes nothing (an empty group) ends the loop: the
** rest would change nothing either. */
#define XF_MEMOS 8                  /* groups remembered per walk direction */

static void repeat(RadXf *ret, Mat4 grp, double gsca, long reps, int inverse, int group)
{
    static _Thread_local struct {
        int  valid, inverse;
        Mat4 start, grp, result;
        double sstart, gsca, sresult;
        long reps;
    } memos[2][XF_MEMOS];               /* per direction, per group of the walk */
    long done = 0;
    {                                   /* an empty group changes nothing */
        Mat4 t;
        if (inverse)
            mat_mul(t, grp, ret->m);
        else
            mat_mul(t, ret->m, grp);
        if (ret->sca * gsca == ret->sca && !memcmp(t, ret->m, sizeof(Mat4)))
            return;
    }
#define memo memos[inverse != 0][group % XF_MEMOS]
    if (memo.valid && memo.inverse == inverse && memo.reps <= reps &&
        memo.sstart == ret->sca && memo.gsca == gsca &&
        !memcmp(memo.start, ret->m, sizeof(Mat4)) && !memcmp(memo.grp, grp, sizeof(Mat4))) {
        memcpy(ret->m, memo.result, sizeof(Mat4));
        ret->sca = memo.sresult;
        done = memo.reps;
    } else {
        memcpy(memo.start, ret->m, sizeof(Mat4));
        memcpy(memo.grp, grp, sizeof(Mat4));
        memo.sstart = ret->sca;
        memo.gsca = gsca;
        memo.inverse = inverse;
    }
    for (; done < reps; done++) {
        Mat4 before;
        double sbefore = ret->sca;
        memcpy(before, ret->m, sizeof(Mat4));
        if (inverse)
            mat_mul(ret->m, grp, ret->m);
        else
            mat_mul(ret->m, ret->m, grp);
        ret->sca *= gsca;
        if (ret->sca == sbefore && !memcmp(before, ret->m, sizeof(Mat4)))
            break;                      /* a fixed point (an empty group): done */
    }
    memcpy(memo.result, ret->m, sizeof(Mat4));
    memo.sresult = ret->sca;
    memo.reps = reps;
    memo.valid = 1;
#undef memo
}

static int walk(RadXf *ret, int argc, char *const *argv, int inverse)
{
    Mat4 grp, op;
    double gsca = 1.0, d;
    long reps = 1, total = 1;
    int i, group = 0;

    mat_ident(ret->m);
    ret->sca = 1.0;
    mat_ident(grp);
    for (i = 0; i < argc && argv[i][0] == '-'; i++) {
        const char *w = argv[i];
        mat_ident(op);
        if (opt_ok(argc, argv, i, "-t", "fff")) {
            op[3][0] = atof(argv[i + 1]);
            op[3][1] = atof(argv[i + 2]);
            op[3][2] = atof(argv[i + 3]);
            if (inverse)
                op[3][0] = -op[3][0], op[3][1] = -op[3][1], op[3][2] = -op[3][2];
            i += 3;
        } else if (w[1] == 'r' && (w[2] == 'x' || w[2] == 'y' || w[2] == 'z')
                   && opt_ok(argc, argv, i, w, "f") && w[3] == '\0') {
            /* the axis a -r option turns about; the other two are (p, q) */
            int p = w[2] == 'x' ? 1 : w[2] == 'y' ? 2 : 0;
            int q = w[2] == 'x' ? 2 : w[2] == 'y' ? 0 : 1;
            d = (M_PI / 180.0) * atof(argv[++i]);
            if (inverse)
                d = -d;
            op[p][p] = op[q][q] = cos(d);
            op[p][q] = sin(d);
            op[q][p] = -op[p][q];
        } else if (opt_ok(argc, argv, i, "-s", "f")) {
            d = atof(argv[i + 1]);
            if (d == 0.0)
                break;              /* "-s 0" ends the list, 0 not consumed */
            i++;
            if (inverse)
                d = 1.0 / d;
            gsca *= d;
            op[0][0] = op[1][1] = op[2][2] = d;
        } else if (w[1] == 'm' && (w[2] == 'x' || w[2] == 'y' || w[2] == 'z')
                   && w[3] == '\0') {
            int a = w[2] - 'x';
            gsca *= -1.0;
            op[a][a] = -1.0;
        } else if (opt_ok(argc, argv, i, "-i", "i")
                   && reps_ok(argv[i + 1], &total)) {
            if (reps > 0)
                repeat(ret, grp, gsca, reps, inverse, group++);
            reps = strtol(argv[++i], NULL, 10);
            mat_ident(grp);
            gsca = 1.0;
            continue;
        } else {
            break;
        }
        if (inverse)
            mat_mul(grp, op, grp);
        else
            mat_mul(grp, grp, op);
    }
    if (reps > 0)
        repeat(ret, grp, gsca, reps, inverse, group);
    return i;
}

int rad_xf_parse(RadXf *fwd, RadXf *inv, int argc, char *const *argv)
{
    int n = 0;
    RadXf scratch;
    n = walk(fwd ? fwd : &scratch, argc, argv, 0);
    if (inv)
        n = walk(inv, argc, argv, 1);
    return n;
}

/* Points and vectors: out_j = fma(p2, M2j, fma(p0, M0j, p1*M1j)) (+ M3j
** for points, a separate addition), again the stock form (mesh.md §7). */
void rad_xf_point(const RadXf *x, const double p[3], double out[3])
{
    double r[3];
    int j;
    for (j = 0; j < 3; j++)
        r[j] = fma(p[2], x->m[2][j], fma(p[0], x->m[0][j], p[1]*x->m[1][j]))
               + x->m[3][j];
    memcpy(out, r, sizeof r);
}

void rad_xf_vector(const RadXf *x, const double v[3], double out[3])
{
    double r[3];
    int j;
    for (j = 0; j < 3; j++)
        r[j] = fma(v[2], x->m[2][j], fma(v[0], x->m[0][j], v[1]*x->m[1][j]));
    memcpy(out, r, sizeof r);
}
