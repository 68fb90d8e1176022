/*
** t_textmap.c — scene files read through a mapping (rad/textmap.c): a file
** cut short while mapped fails with a message instead of SIGBUS; a NUL
** byte is reported as for a file read the ordinary way; what is read is
** the file.
*/
#include "test/tst.h"
#include "rad/rad.h"
#include "rad/textmap.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *scratch_file(const char *name, const char *text, size_t len)
{
    static char path[1024];
    FILE *fp;
    snprintf(path, sizeof path, "%s/%s", tst_tmpdir(), name);
    if ((fp = fopen(path, "wb")) == NULL)
        return NULL;
    fwrite(text, 1, len, fp);
    fclose(fp);
    return path;
}

TEST(rad_textmap_cut_short)
{
    size_t len = 5 * 4096 + 100, i;
    char *text = malloc(len);
    const char *path;
    RadText m;
    RcErr err;
    int sum = 0;
    memset(&err, 0, sizeof err);
    for (i = 0; i < len; i++)
        text[i] = (char)('a' + i % 26);
    path = scratch_file("cut.rad", text, len);
    free(text);
    CHECK(path != NULL);
    if (path == NULL || rad_text_map(&m, path, &err) != 1) {
        FAILF("no mapping of %s", path ? path : "?");
        return;
    }
    CHECK(m.len == len && m.s[0] == 'a' && m.s[len - 1] == (char)('a' + (len - 1) % 26));
    CHECK(truncate(path, 4096) == 0);
    for (i = 0; i < m.len; i++)          /* past the new end: zeros, no signal */
        sum += m.s[i] == '\0';
    CHECK(sum >= (int)(len - 2 * 4096));
    CHECK(rad_text_unmap(&m, path, &err) == -1);
    CHECK(strstr(err.msg, "cut short") != NULL);
    /* the next mapping starts clean; a second one meanwhile is not made */
    CHECK(rad_text_map(&m, path, &err) == 1 && m.len == 4096);
    {
        RadText m2;
        CHECK(rad_text_map(&m2, path, &err) == 0 && m2.s == NULL);
        CHECK(rad_text_unmap(&m2, path, &err) == 0);
    }
    CHECK(rad_text_unmap(&m, path, &err) == 0);
}

TEST(rad_textmap_nul_and_empty)
{
    static const char nul[] = "void\0plastic m 0 0 5 1 1 1 0 0\n";
    const char *path = scratch_file("nul.rad", nul, sizeof nul - 1);
    RadText m;
    RcErr err;
    RadScene *sc;
    memset(&err, 0, sizeof err);
    CHECK(path && rad_text_map(&m, path, &err) == -1);
    CHECK(strstr(err.msg, "not a text file (NUL byte at offset 4)") != NULL);
    path = scratch_file("empty.rad", "", 0);
    CHECK(path && rad_text_map(&m, path, &err) == 0);      /* read the ordinary way */
    CHECK(rad_text_map(&m, "-", &err) == 0);
    CHECK(rad_text_map(&m, "/dev/null", &err) == 0);
    /* a scene read through the mapping: the objects of the file */
    static const char two[] = "void plastic m 0 0 5 .5 .5 .5 0 0\n"
                              "m sphere s 0 0 4 1 2 3 0.25";   /* no newline at the end */
    path = scratch_file("two.rad", two, strlen(two));
    sc = rad_scene_new(NULL);
    CHECK(path && sc && rad_read_input(sc, path, &err) == 0);
    CHECK(sc && sc->nobj == 2 && sc->obj[1].nfargs == 4 && sc->obj[1].fargs[3] == 0.25);
    rad_scene_free(sc);
}
