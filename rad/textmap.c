/*
** textmap.c — a scene file's text mapped from the page cache instead of
** copied into fresh memory.
**
** Why: on a virtual machine every new page of memory costs several
** microseconds when first touched, and a copy of a 1.7 MB scene touches
** 400 of them before reading begins (a few per cent of oconv's time).  A
** mapping of the file reuses the page cache's pages.
**
** The one hazard of a mapping: a file cut short by another program while
** it is being read turns the access past its new end into SIGBUS.  For the
** time of the reading a handler maps zero pages over the lost part (the
** reader then sees NUL bytes, harmless) and notes it, and the reading
** fails with a message instead of the program dying.
*/
#include "rad/textmap.h"

#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

/* The mapping being read.  One at a time: scene files are read one after
** another (what a !command writes is never mapped), and a second one asked
** for meanwhile is read the ordinary way. */
static char *map_lo, *map_hi;
static uintptr_t page_mask;
static volatile sig_atomic_t map_shrunk;
static struct sigaction old_bus;

static void on_bus(int sig, siginfo_t *si, void *uc)
{
    char *a = si->si_addr;
    (void)sig; (void)uc;
    if (a >= map_lo && a < map_hi) {
        char *p = (char *)((uintptr_t)a & ~page_mask);
        if (mmap(p, (size_t)(map_hi - p), PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED,
                 -1, 0) != MAP_FAILED) {
            map_shrunk = 1;
            return;             /* the access is made again, on a zero page */
        }
    }
    sigaction(SIGBUS, &old_bus, NULL);   /* not ours: the fault comes again, as before */
}

static void guard(const RadText *t)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = on_bus;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    page_mask = (uintptr_t)sysconf(_SC_PAGESIZE) - 1;
    map_lo = (char *)t->s;
    map_hi = (char *)t->s + t->len;
    map_shrunk = 0;
    sigaction(SIGBUS, &sa, &old_bus);
}

int rad_text_map(RadText *t, const char *path, RcErr *err)
{
    struct stat st;
    int fd;
    void *m;
    const char *nul;
    memset(t, 0, sizeof *t);
    if (map_lo != NULL)         /* one mapping at a time: this one is read */
        return 0;
    if (strcmp(path, "-") == 0 || (fd = open(path, O_RDONLY)) < 0)
        return 0;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0
        || (uintmax_t)st.st_size > SIZE_MAX / 2) {
        close(fd);
        return 0;
    }
    m = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    close(fd);
    if (m == MAP_FAILED)
        return 0;
    t->s = m;
    t->len = (size_t)st.st_size;
    guard(t);
    if ((nul = memchr(t->s, '\0', t->len)) != NULL) {   /* as rc_buf_read_file says it */
        size_t at = (size_t)(nul - t->s);
        if (rad_text_unmap(t, path, err) == 0)
            rc_fail(err, path, 0, "not a text file (NUL byte at offset %zu)", at);
        return -1;
    }
    return 1;
}

int rad_text_unmap(RadText *t, const char *path, RcErr *err)
{
    int shrunk;
    if (t->s == NULL)
        return 0;
    sigaction(SIGBUS, &old_bus, NULL);
    shrunk = map_shrunk;
    map_lo = map_hi = NULL;
    munmap((void *)t->s, t->len);
    memset(t, 0, sizeof *t);
    if (shrunk)
        return rc_fail(err, path, 0, "the file was cut short while being read");
    return 0;
}
