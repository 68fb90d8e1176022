/*
** ambset.c — rpict's and rtrace's ambient include/exclude list (-ai,
** -ae, -aI, -aE; spec rpict.md §5.1 rule 1): which surfaces compute
** indirect light.  The names are kept sorted so that the test made at
** every ambient call is a binary search, not a scan of up to 512 names.
**
** How the renderers read the options: one kind at a time, -ai/-aI
** (include) or -ae/-aE (exclude); names of the same kind add up, and
** the other kind throws what was listed away and starts over.  Nothing
** warns about the switch, so a command line mixing the two means its
** last kind.  The test is made on the name of the hit record's own
** modifier (a pattern, texture or alias when the surface names one, not
** the material behind it); any modifier of that name counts, in the
** scene or in an instanced octree.
*/
#include "trace/trace.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define LISTFILE_MAX (1 << 20)      /* bytes of an -aI/-aE file */
#define DEFAULT_RAYPATH ":/usr/local/lib/ray"

/* Where name lands among the sorted names: its index if present
** (*found = 1), else the index it would take. */
static int position(const TrcAmbList *l, const char *name, int *found)
{
    int lo = 0, hi = l->n;
    *found = 0;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        int c = strcmp(name, l->text + l->sorted[mid]);
        if (c == 0) {
            *found = 1;
            return mid;
        }
        if (c < 0)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

static int add_name(TrcAmbList *l, const char *opt, const char *name, size_t len, RcErr *err)
{
    char word[1024];
    int found, at;
    if (len >= sizeof word)
        return rc_fail(err, NULL, 0, "%s: modifier name '%.40s...' longer than %d bytes",
                       opt, name, (int)sizeof word - 1);
    memcpy(word, name, len);
    word[len] = '\0';
    at = position(l, word, &found);
    if (found)
        return 0;           /* listed twice: the set holds it once */
    if (l->n >= TRC_AMBLIST_MAX)
        return rc_fail(err, NULL, 0, "%s: more than %d names in the ambient list",
                       opt, TRC_AMBLIST_MAX);
    if ((size_t)l->used + len + 1 > sizeof l->text)
        return rc_fail(err, NULL, 0, "%s: the ambient list's names pass %d bytes",
                       opt, TRC_AMBLIST_TEXT);
    memmove(l->sorted + at + 1, l->sorted + at, (size_t)(l->n - at) * sizeof *l->sorted);
    l->sorted[at] = l->used;
    memcpy(l->text + l->used, word, len + 1);
    l->used += (int32_t)(len + 1);
    l->n++;
    return 0;
}

/* Radiance's getpath(name, RAYPATH, R_OK): as given when it starts with
** '/' or '.', else the first directory of RAYPATH that has it. */
static int find_file(const char *name, char *path, size_t size)
{
    const char *rp = getenv("RAYPATH"), *e;
    if (name[0] == '/' || name[0] == '.') {
        snprintf(path, size, "%s", name);
        return access(path, R_OK) == 0 ? 0 : -1;
    }
    for (e = rp ? rp : DEFAULT_RAYPATH;; e++) {
        size_t n = strcspn(e, ":");
        int w = n ? snprintf(path, size, "%.*s%s%s", (int)n, e, e[n - 1] == '/' ? "" : "/", name)
                  : snprintf(path, size, "%s", name);
        if (w > 0 && (size_t)w < size && access(path, R_OK) == 0)
            return 0;
        e += n;
        if (*e != ':')
            return -1;
    }
}

/* The words of file `name` (white space between them) added to l. */
static int add_file(TrcAmbList *l, const char *opt, const char *name, RcErr *err)
{
    const char *what = opt[2] == 'I' ? "include" : "exclude";
    char path[4096];
    FILE *fp;
    char *buf;
    size_t len;
    int rc = 0;
    if (find_file(name, path, sizeof path) < 0 || !(fp = fopen(path, "rb")))
        return rc_fail(err, NULL, 0, "%s %s: cannot open ambient %s file%s", opt, name, what,
                       name[0] == '/' || name[0] == '.' ? "" : " (searched RAYPATH)");
    if (!(buf = rc_alloc(LISTFILE_MAX + 1))) {
        fclose(fp);
        return rc_fail(err, NULL, 0, "%s %s: out of memory", opt, name);
    }
    len = fread(buf, 1, LISTFILE_MAX + 1, fp);
    if (ferror(fp))
        rc = rc_fail(err, path, 0, "read error");
    else if (len > LISTFILE_MAX)
        rc = rc_fail(err, path, 0, "ambient %s file larger than %d bytes", what, LISTFILE_MAX);
    else if (memchr(buf, '\0', len))
        rc = rc_fail(err, path, 0, "ambient %s file holds a NUL byte (not a list of names)",
                     what);
    fclose(fp);
    for (size_t i = 0; rc == 0 && i < len; ) {
        size_t j = i;
        while (j < len && !isspace((unsigned char)buf[j]))
            j++;
        if (j > i)
            rc = add_name(l, opt, buf + i, j - i, err);
        i = j + 1;
    }
    rc_free(buf);
    return rc;
}

int trc_amblist_option(TrcAmbList *l, int argc, char **argv, RcErr *err)
{
    const char *a = argv[0];
    int mode, file;
    if (strncmp(a, "-a", 2) || !a[2] || a[3] || !strchr("ieIE", a[2]))
        return 0;
    mode = a[2] == 'i' || a[2] == 'I' ? TRC_AMB_INCLUDE : TRC_AMB_EXCLUDE;
    file = a[2] == 'I' || a[2] == 'E';
    if (argc < 2 || !argv[1][0])
        return rc_fail(err, NULL, 0, "%s needs %s", a,
                       file ? "a file of modifier names" : "a modifier name");
    if (l->mode != mode) {      /* the other kind: a new list */
        l->mode = mode;
        l->n = 0;
        l->used = 0;
    }
    if (file ? add_file(l, a, argv[1], err) : add_name(l, a, argv[1], strlen(argv[1]), err))
        return -1;
    return 2;
}

int trc_amblist_has(const TrcAmbList *l, const char *name)
{
    int found;
    position(l, name, &found);
    return found;
}
