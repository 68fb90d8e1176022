/*
** genbox.c — Radiance's genbox, plain output (spec §8).
**
** A box is written as polygons (and, with -r, edge cylinders and corner
** spheres).  Every vertex is a 6-bit code: for axis i, bit 3+i says
** "pulled in by the bevel", bit i says "at the far side".  The same code
** names the vertex in the primitive's identifier, so the names are part
** of the output contract and follow from the face tables below.
** The tessellated variants (-o, or rounding finer than one segment) are
** not in the spec; rounding level 2 (-n 3, -n 4) is done as the fixture
** shows (genround.c), the rest is refused rather than guessed.
*/
#include "rad/rad.h"
#include "rad/genmisc.h"
#include "rad/genround.h"

#include <stdlib.h>
#include <string.h>

static const char VNAME[] =
    "0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

/* Plain box: six faces (octal vertex codes). */
static const int PLAIN[6][4] = {
    {01, 05, 04, 00}, {04, 06, 02, 00}, {02, 03, 01, 00},
    {03, 02, 06, 07}, {05, 01, 03, 07}, {06, 04, 05, 07},
};
/* Bevelled or rounded box: the six faces shrunk by the bevel. */
static const int MINOR[6][4] = {
    {051, 055, 054, 050}, {064, 066, 062, 060}, {032, 033, 031, 030},
    {053, 052, 056, 057}, {065, 061, 063, 067}, {036, 034, 035, 037},
};
static const int BEVEL[12][4] = {
    {031, 051, 050, 030}, {060, 062, 032, 030}, {050, 054, 064, 060},
    {034, 036, 066, 064}, {037, 057, 056, 036}, {052, 062, 066, 056},
    {052, 053, 033, 032}, {057, 067, 063, 053}, {061, 031, 033, 063},
    {065, 067, 037, 035}, {055, 051, 061, 065}, {034, 054, 055, 035},
};
static const int CORNER[8][3] = {
    {030, 050, 060}, {051, 031, 061}, {032, 062, 052}, {064, 054, 034},
    {036, 056, 066}, {065, 035, 055}, {053, 063, 033}, {037, 067, 057},
};
static const int EDGE[12][2] = {
    {070, 071}, {070, 074}, {070, 072}, {073, 071}, {073, 072}, {073, 077},
    {075, 071}, {075, 074}, {075, 077}, {076, 072}, {076, 074}, {076, 077},
};

typedef struct Box {
    const char *mat, *name;
    double size[3], bevel;
    int rev;
} Box;

static void vertex(RcBuf *out, const Box *b, int v)
{
    int i;
    for (i = 0; i < 3; i++) {
        int hi = (v >> (3 + i)) & 1, far = ((v >> i) & 1) ^ b->rev;
        double c;
        if (hi)
            c = far ? b->size[i] - b->bevel : b->bevel;
        else
            c = far ? b->size[i] : 0.0;
        rc_buf_printf(out, "\t%18.12g", c);
    }
    rc_buf_putc(out, '\n');
}

static void head(RcBuf *out, const Box *b, const char *type,
                 const int *v, int n, int nreal)
{
    int i;
    rc_buf_printf(out, "\n%s %s %s.", b->mat, type, b->name);
    for (i = 0; i < n; i++)
        rc_buf_putc(out, VNAME[v[i]]);
    rc_buf_printf(out, "\n0\n0\n%d\n", nreal);
}

static void polygon(RcBuf *out, const Box *b, const int *v, int n)
{
    int i;
    head(out, b, "polygon", v, n, 3 * n);
    for (i = 0; i < n; i++)
        vertex(out, b, v[i]);
}

static void write_box(RcBuf *out, const Box *b, int round)
{
    int i;
    if (b->bevel <= 0.0) {
        for (i = 0; i < 6; i++)
            polygon(out, b, PLAIN[i], 4);
        return;
    }
    for (i = 0; i < 6; i++)
        polygon(out, b, MINOR[i], 4);
    if (!round) {
        for (i = 0; i < 12; i++)
            polygon(out, b, BEVEL[i], 4);
        for (i = 0; i < 8; i++)
            polygon(out, b, CORNER[i], 3);
        return;
    }
    for (i = 0; i < 12; i++) {
        head(out, b, "cylinder", EDGE[i], 2, 7);
        vertex(out, b, EDGE[i][0]);
        vertex(out, b, EDGE[i][1]);
        rc_buf_printf(out, "\t%18.12g\n", b->bevel);
    }
    for (i = 0; i < 8; i++) {
        int v = 070 + i;
        head(out, b, "sphere", &v, 1, 4);
        vertex(out, b, v);
        rc_buf_printf(out, "\t%18.12g\n", b->bevel);
    }
}

static int usage(RcErr *err, const char *prog)
{
    return rc_fail(err, NULL, 0, "Usage: %s material name xsize ysize zsize "
                   "[-i] [-r radius [-n nseg][-s] | -b bevel] [-o]", prog);
}

/* The header: "# " + the command line, program basename, §3.1 quoting. */
static void header(RcBuf *out, int argc, char **argv)
{
    rad_gen_header(out, argc, argv);
}

int rad_genbox_main(int argc, char **argv, RcBuf *out, RcErr *err)
{
    const char *prog = argc > 0 ? argv[0] : "genbox";
    Box b;
    int i, round = 0, obj = 0, smooth = 0, nseg = 1, level;

    if (argc < 6)
        return usage(err, prog);
    memset(&b, 0, sizeof b);
    b.mat = argv[1];
    b.name = argv[2];
    for (i = 0; i < 3; i++)
        if ((b.size[i] = atof(argv[3 + i])) <= 0.0)
            return usage(err, prog);
    for (i = 6; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-')
            return usage(err, prog);
        if (!strcmp(a, "-i")) {
            b.rev = 1;
        } else if (!strcmp(a, "-o")) {
            obj = 1;
        } else if (!strcmp(a, "-s")) {
            smooth = 1;     /* only the tessellated output uses it */
        } else if ((!strcmp(a, "-b") || !strcmp(a, "-r")) && i + 1 < argc) {
            if ((b.bevel = atof(argv[i + 1])) <= 0.0)
                return usage(err, prog);
            if (a[1] == 'r')
                round = 1;
            i++;
        } else if (!strcmp(a, "-n") && i + 1 < argc) {
            if ((nseg = atoi(argv[i + 1])) <= 0)
                return usage(err, prog);
            i++;
        } else {
            return usage(err, prog);
        }
    }
    if ((obj || b.rev) && nseg == 1)
        nseg = 32;
    level = 0;
    if (round) {
        int m = nseg - 1;
        level = 1;
        while ((m >>= 1) != 0)
            level++;
    }
    if (obj || (level > 1 && (b.rev || smooth || level != 2)))
        return rc_fail(err, NULL, 0, "genbox: tessellated output (-o, or -r with -i, -s or "
                       "-n > 4) not supported; -r with -n 3 or 4 is");
    header(out, argc, argv);
    if (level > 1)
        genbox_round(out, b.mat, b.name, b.size, b.bevel, level);
    else
        write_box(out, &b, round);
    if (out->oom)
        return rc_fail(err, NULL, 0, "genbox: memory limit reached");
    return 0;
}
