/* fz_view.c — libFuzzer target: the view options of `raycost trace`.
** The input is used twice: split into words and given to
** trc_view_option() as a command line would be (-vf skipped: it names a
** file), and as a view file for trc_view_file().  A view that sets up is
** then used as the tracer uses it: resolution rule, pixel rays, locate. */
#include <stdlib.h>
#include <string.h>
#include "trace/trace.h"
#include "test/fuzz/fzutil.h"

#define MAXW 512

static void use_view(TrcView *v)
{
    RcErr err;
    double org[3], dir[3], x, y;
    int xres = 512, yres = 512;
    RcBuf b = { 0 };
    if (trc_view_setup(v, &err) < 0)
        return;
    trc_view_resolution(v, &xres, &yres);
    if (xres < 1 || yres < 1 || xres > 512 || yres > 512)
        abort();                /* the rule only ever shrinks one side */
    (void)trc_view_pixel_ray(v, xres, yres, 0, 0, org, dir);
    (void)trc_view_pixel_ray(v, xres, yres, xres - 1, yres - 1, org, dir);
    (void)trc_view_pixel_ray(v, xres, yres, xres / 2, yres / 2, org, dir);
    (void)trc_view_locate(v, org, &x, &y);
    trc_view_print(v, &b);
    rc_buf_free(&b);
}

static void as_words(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1), *w[MAXW];
    int n = 0, i, k;
    TrcView v;
    RcErr err;
    if (!s)
        return;
    memcpy(s, data, size);
    s[size] = '\0';
    for (char *p = strtok(s, " \t\r\n"); p && n < MAXW; p = strtok(NULL, " \t\r\n"))
        w[n++] = p;
    trc_view_default(&v);
    for (i = 0; i < n; i += k ? k : 1) {
        if (!strncmp(w[i], "-vf", 3)) {
            k = 1;
            continue;
        }
        k = trc_view_option(&v, n - i, w + i, &err);
        if (k < 0)
            break;
        if (k > n - i)
            abort();            /* consumed more words than there are */
    }
    if (i >= n)
        use_view(&v);
    free(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    TrcView v;
    RcErr err;
    const char *path;
    rc_set_warnings(0);
    rc_set_mem_limit(256u << 20);
    as_words(data, size);
    if ((path = fz_tmpfile("view", data, size)) != NULL) {
        trc_view_default(&v);
        if (trc_view_file(&v, path, &err) == 0)
            use_view(&v);
    }
    return 0;
}
