/*
** cmd.c — running the !command lines of scene files.
**
** A command line is split into a pipeline on unquoted '|' and each stage
** into words the way sh would (single and double quotes, backslashes,
** backslash-newline).  xform, genbox, gensurf, genrev and genworm stages
** run in-process, each stage reading the previous one's output.  Other
** stages go to /bin/sh (so `genblinds ... | xform ...` works), and a
** line using more shell syntax than pipes goes to /bin/sh whole; both only
** when the user allowed it: scene files come from customers, and running
** their shell commands by default is a hole.
*/
#include "rad/rad.h"
#include "rad/names.h"
#include "rad/gen.h"
#include "rad/genmisc.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct Stage {
    char **argv;
    size_t argc, cap;
    const char *raw;        /* the stage's text in the command line */
    size_t rawlen;
} Stage;

typedef struct Pipeline {
    Stage *st;
    size_t n, cap;
    int needs_shell;        /* shell syntax we do not interpret in-process */
    int open_quote;         /* a quote is not closed */
    RcArena *arena;
} Pipeline;

/* Set when the nesting limit was hit, so every level on the way out can
** replace the long chain of "in '!xform ...'" with one clear message. */
static _Thread_local int depth_hit;

/* Where the command being run comes from, for warnings (set by read.c). */
static _Thread_local const char *origin_file;
static _Thread_local int origin_line;

void rad_cmd_origin(const char *file, int line)
{
    origin_file = file;
    origin_line = line;
}

static int max_depth(const RadOptions *opt)
{
    return opt->max_depth > 0 ? opt->max_depth : 32;
}

static int depth_error(const RadOptions *opt, RcErr *err)
{
    return rc_fail(err, NULL, 0, "commands nested deeper than %d levels "
                   "(does a file run xform on itself?)", max_depth(opt));
}

/* ---- splitting --------------------------------------------------------- */

/* Start a stage whose text begins at raw (the previous one ends before it). */
static int add_stage(Pipeline *pl, const char *raw)
{
    if (rc_grow((void **)&pl->st, &pl->cap, pl->n + 1, sizeof(Stage)) < 0)
        return -1;
    if (pl->n > 0)
        pl->st[pl->n - 1].rawlen = (size_t)(raw - 1 - pl->st[pl->n - 1].raw);
    memset(&pl->st[pl->n], 0, sizeof(Stage));
    pl->st[pl->n++].raw = raw;
    return 0;
}

static int add_word(Pipeline *pl, RcBuf *w)
{
    Stage *s = &pl->st[pl->n - 1];
    char *copy;
    if (w->oom || rc_grow((void **)&s->argv, &s->cap, s->argc + 2, sizeof(char *)) < 0)
        return -1;
    if ((copy = rc_arena_strdup(pl->arena, w->s ? w->s : "")) == NULL)
        return -1;
    s->argv[s->argc++] = copy;
    s->argv[s->argc] = NULL;
    w->len = 0;
    return 0;
}

static int is_shell_special(int c)
{
    return strchr(";&<>$`()*?[{}", c) != NULL;
}

/* Split into stages and words.  Returns 0, or -1 on out of memory. */
static int split(Pipeline *pl, const char *s)
{
    RcBuf w = {0};
    int in_word = 0, rc = -1;
    if (add_stage(pl, s) < 0)
        return -1;
    for (; *s; s++) {
        int c = (unsigned char)*s;
        if (c == '\\' && s[1] == '\n') {            /* continuation: a space */
            s++;
            c = ' ';
        }
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
            if (in_word && add_word(pl, &w) < 0)
                goto out;
            in_word = 0;
        } else if (c == '|') {
            if ((in_word && add_word(pl, &w) < 0) || add_stage(pl, s + 1) < 0)
                goto out;
            in_word = 0;
        } else if (c == '#' && !in_word) {
            break;                                  /* sh comment */
        } else if (c == '\'') {
            const char *e = strchr(s + 1, '\'');
            if (e == NULL) {
                pl->open_quote = '\'';
                e = s + strlen(s);
            }
            rc_buf_add(&w, s + 1, (size_t)(e - s - 1));
            rc_buf_add(&w, "", 0);
            in_word = 1;
            s = *e ? e : e - 1;
        } else if (c == '"') {
            for (s++; *s && *s != '"'; s++) {
                if (*s == '$' || *s == '`')
                    pl->needs_shell = 1;
                if (*s == '\\' && s[1] == '\n') {
                    s++;
                    continue;
                }
                if (*s == '\\' && s[1] && strchr("$`\"\\", s[1]))
                    s++;
                rc_buf_putc(&w, *s);
            }
            if (*s == '\0') {
                pl->open_quote = '"';
                s--;
            }
            rc_buf_add(&w, "", 0);
            in_word = 1;
        } else if (c == '\\') {
            if (s[1])
                s++;
            rc_buf_putc(&w, *s);
            in_word = 1;
        } else {
            if (is_shell_special(c) || (c == '~' && !in_word))
                pl->needs_shell = 1;
            rc_buf_putc(&w, c);
            in_word = 1;
        }
    }
    if (in_word && add_word(pl, &w) < 0)
        goto out;
    pl->st[pl->n - 1].rawlen = strlen(pl->st[pl->n - 1].raw);
    rc = w.oom ? -1 : 0;
out:
    rc_buf_free(&w);
    return rc;
}

static void free_pipeline(Pipeline *pl)
{
    size_t i;
    for (i = 0; i < pl->n; i++)
        rc_free(pl->st[i].argv);
    rc_free(pl->st);
    rc_arena_free(pl->arena);
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static int is_builtin(const Stage *s)
{
    const char *b;
    if (s->argc == 0)
        return 0;
    b = base_name(s->argv[0]);
    return strcmp(b, "xform") == 0 || strcmp(b, "genbox") == 0 ||
           strcmp(b, "gensurf") == 0 || strcmp(b, "genrev") == 0 ||
           strcmp(b, "genworm") == 0 ||
           strcmp(b, "genprism") == 0 || strcmp(b, "gensky") == 0;
}

/* ---- the pipeline ------------------------------------------------------ */

static int run_shell(const char *dir, const char *cmdline, const char *in, size_t inlen,
                     RcBuf *out, RcErr *err);

/* One stage: xform and genbox in-process, anything else (allowed by the
** caller) through sh with the previous stage's output as its input. */
static int run_stage(const RadOptions *opt, const char *dir, const Pipeline *pl,
                     const Stage *s, const char *in, size_t inlen, RcBuf *out, int depth,
                     RcErr *err)
{
    char *text;
    if (!is_builtin(s)) {
        if ((text = rc_arena_alloc(pl->arena, s->rawlen + 1)) == NULL)
            return rc_fail(err, NULL, 0, "memory limit reached");
        memcpy(text, s->raw, s->rawlen);
        text[s->rawlen] = '\0';
        return run_shell(dir, text, in, inlen, out, err);
    }
    if (strcmp(base_name(s->argv[0]), "xform") == 0)
        return rad_xform_main(opt, dir, (int)s->argc, s->argv, in, inlen, out, depth, err);
    if (strcmp(base_name(s->argv[0]), "gensurf") == 0)
        return rad_gensurf_main(opt, dir, (int)s->argc, s->argv, in, inlen, out, err);
    if (strcmp(base_name(s->argv[0]), "genrev") == 0)
        return rad_genrev_main(opt, dir, (int)s->argc, s->argv, out, err);
    if (strcmp(base_name(s->argv[0]), "genworm") == 0)
        return rad_genworm_main(opt, dir, (int)s->argc, s->argv, out, err);
    if (strcmp(base_name(s->argv[0]), "genprism") == 0)
        return rad_genprism_main(dir, (int)s->argc, s->argv, in, inlen, out, err);
    if (strcmp(base_name(s->argv[0]), "gensky") == 0)
        return rad_gensky_main((int)s->argc, s->argv, out, err);
    return rad_genbox_main((int)s->argc, s->argv, out, err);
}

static int run_pipeline(const RadOptions *opt, const char *dir, const Pipeline *pl,
                        const char *in, size_t inlen, RcBuf *out, int depth, RcErr *err)
{
    RcBuf cur = {0}, next = {0};
    size_t i;
    int rc = 0;
    for (i = 0; i < pl->n && rc == 0; i++) {
        RcBuf *dst = i + 1 == pl->n ? out : &next;
        next.len = 0;
        rc = run_stage(opt, dir, pl, &pl->st[i], i ? (cur.s ? cur.s : "") : in,
                       i ? cur.len : inlen, dst, depth, err);
        if (rc == 0 && dst->oom)
            rc = rc_fail(err, NULL, 0, "memory limit reached (output of '%s')",
                         pl->st[i].argv[0]);
        if (i + 1 < pl->n) {
            RcBuf t = cur;
            cur = next;
            next = t;
        }
    }
    rc_buf_free(&cur);
    rc_buf_free(&next);
    return rc < 0 ? -1 : rc;
}

/* ---- /bin/sh --------------------------------------------------------------- */

/* Feed `in` to the child and collect its output, without deadlocking. */
static int pump(int wfd, int rfd, const char *in, size_t inlen, RcBuf *out)
{
    char chunk[65536];
    size_t done = 0;
    if (wfd >= 0 && inlen == 0) {
        close(wfd);
        wfd = -1;
    }
    while (rfd >= 0) {
        struct pollfd pf[2];
        int n = 0, ri;
        pf[n].fd = rfd; pf[n].events = POLLIN; ri = n++;
        if (wfd >= 0) { pf[n].fd = wfd; pf[n].events = POLLOUT; n++; }
        if (poll(pf, (nfds_t)n, -1) < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        if (n > 1 && (pf[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
            ssize_t k = write(wfd, in + done, inlen - done);
            if (k > 0)
                done += (size_t)k;
            if (k < 0 || done == inlen) {
                close(wfd);
                wfd = -1;
            }
        }
        if (pf[ri].revents & (POLLIN | POLLERR | POLLHUP)) {
            ssize_t k = read(rfd, chunk, sizeof chunk);
            if (k > 0) {
                rc_buf_add(out, chunk, (size_t)k);
            } else if (k == 0 || errno != EINTR) {
                close(rfd);
                rfd = -1;
            }
        }
    }
    if (wfd >= 0)
        close(wfd);
    return 0;
}

static int run_shell(const char *dir, const char *cmdline, const char *in, size_t inlen,
                     RcBuf *out, RcErr *err)
{
    int op[2], ip[2] = { -1, -1 }, status;
    struct sigaction ign, old;
    pid_t pid;
    if (pipe(op) < 0 || (in && pipe(ip) < 0))
        return rc_fail(err, NULL, 0, "cannot run '%.200s': %s", cmdline, strerror(errno));
    fflush(NULL);
    if ((pid = fork()) < 0)
        return rc_fail(err, NULL, 0, "cannot run '%.200s': %s", cmdline, strerror(errno));
    if (pid == 0) {
        int nul = in ? ip[0] : open("/dev/null", O_RDONLY);
        dup2(nul, 0);
        dup2(op[1], 1);
        close(op[0]);
        close(op[1]);
        if (in)
            close(ip[1]);
        if (dir && chdir(dir) < 0)
            _exit(127);
        execl("/bin/sh", "sh", "-c", cmdline, (char *)NULL);
        _exit(127);
    }
    close(op[1]);
    if (in)
        close(ip[0]);
    memset(&ign, 0, sizeof ign);
    ign.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ign, &old);
    pump(in ? ip[1] : -1, op[0], in, inlen, out);
    sigaction(SIGPIPE, &old, NULL);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (out->oom)
        return rc_fail(err, NULL, 0, "memory limit reached (output of '%.200s')", cmdline);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        rc_warn(origin_file, origin_line, "bad status from \"!%.200s\"", cmdline);
    return 0;
}

/* ---- entry ------------------------------------------------------------------ */

int rad_run_command(const RadOptions *opt, const char *dir, const char *cmdline,
                    const char *stdin_text, size_t stdin_len, RcBuf *out,
                    int depth, RcErr *err)
{
    Pipeline pl;
    size_t i;
    int builtin = 1, rc;
    static const RadOptions defaults = { 0, 32, 0 };
    if (opt == NULL)
        opt = &defaults;
    if (depth <= 1)
        depth_hit = 0;
    if (depth > max_depth(opt)) {
        depth_hit = 1;
        return depth_error(opt, err);
    }
    memset(&pl, 0, sizeof pl);
    if ((pl.arena = rc_arena_new()) == NULL || split(&pl, cmdline) < 0) {
        free_pipeline(&pl);
        return rc_fail(err, NULL, 0, "memory limit reached");
    }
    if (pl.open_quote) {
        free_pipeline(&pl);
        return rc_fail(err, NULL, 0, "command '%.200s' has an unterminated quote (%c)",
                       cmdline, pl.open_quote);
    }
    for (i = 0; i < pl.n; i++) {
        if (pl.st[i].argc == 0 && (pl.n > 1 || !pl.needs_shell)) {
            free_pipeline(&pl);
            return rc_fail(err, NULL, 0, "empty command in '%.200s'", cmdline);
        }
        builtin &= is_builtin(&pl.st[i]);
    }
    if (!pl.needs_shell && (builtin || opt->allow_commands)) {
        /* stage by stage, so `gensurf ... | xform ...` works without Radiance */
        rc = run_pipeline(opt, dir, &pl, stdin_text, stdin_len, out, depth, err);
        if (rc < 0 && depth_hit)
            depth_error(opt, err);          /* one clear message, not 32 wrappings */
    } else if (!opt->allow_commands) {
        size_t n = strlen(cmdline);
        rc = rc_fail(err, NULL, 0, "command '%.120s%s' not run; pass --allow-commands "
                     "to run shell commands from scene files", cmdline, n > 120 ? "..." : "");
    } else {
        rc = run_shell(dir, cmdline, stdin_text, stdin_len, out, err);
    }
    free_pipeline(&pl);
    return rc;
}
