/*
** cli_obj2mesh.c — `raycost obj2mesh [options] [in.obj [out.rtm]]`:
** Radiance's obj2mesh (mesh.md §2.1, §2.2).  Writes the same .rtm bytes.
** Errors: "obj2mesh: file:line: message" on stderr; exit 1 for bad input,
** 2 for files that cannot be found, opened or written, 3 for obj2mesh's
** internal errors (set overflow, patch limits).
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "octree/meshint.h"

static int usage(void)
{
    printf("usage: raycost obj2mesh [-a matfile] [-l libfile] [-n objlim] [-r maxres]\n"
           "                        [-w] [-v] [input.obj [output.rtm]]\n"
           "Radiance's obj2mesh, built in: Wavefront OBJ -> Radiance mesh (.rtm).\n"
           "  -a f  read materials (scene text) from f; usemtl / g names refer to them\n"
           "  -l f  as -a, f found along RAYPATH\n"
           "  -n N  set size before a mesh octree cell splits (default 9)\n"
           "  -r N  octree resolution (default 16384)\n"
           "  -w    no warnings;  -v  mesh statistics on stderr\n"
           "No input: standard input; no output: standard output.\n");
    return 0;
}

static int report(const RcErr *e, int status)
{
    char buf[2048];
    fprintf(stderr, "obj2mesh: %s\n", rc_err_text(e, buf, sizeof buf));
    return status;
}

/* obj2mesh would insert a polygon of a material file into the mesh octree
** and then abort or misbehave (mesh.md §2.6): refuse it up front. */
static int no_polygons(const MeshBuild *mb, const char *name, RcErr *err)
{
    int32_t i;
    for (i = 0; i < mb->mats->nobj; i++)
        if (mb->mats->obj[i].type == RAD_POLYGON)
            return rc_fail(err, mb->mats->obj[i].file ? mb->mats->obj[i].file : name,
                           mb->mats->obj[i].line, "polygon \"%s\" in a material file: "
                           "obj2mesh cannot mesh it", mb->mats->obj[i].id);
    return 0;
}

static int read_matfile(MeshBuild *mb, const char *name, int lib, RcErr *err)
{
    char *path = NULL;
    int rc;
    if (!mb->mats && !(mb->mats = rad_scene_new(NULL)))
        return rc_fail(err, NULL, 0, "memory limit reached");
    if (lib && !(path = oct_find_file(name)))
        return rc_fail(err, NULL, 0, "cannot find library material: '%s'", name);
    rc = rad_read_input(mb->mats, path ? path : name, err);
    rc_free(path);
    mb->nmatobj = mb->mats->nobj;
    return rc ? rc : no_polygons(mb, name, err);
}

/* The header's command line: "obj2mesh" and the arguments up to the
** input file (all of them when reading standard input), quoted. */
static void header_cmdline(RcBuf *b, int argc, char **argv, int last)
{
    int i;
    rc_buf_puts(b, "obj2mesh");
    for (i = 1; i < argc && i <= last; i++) {
        rc_buf_putc(b, ' ');
        rad_quote_word(b, argv[i]);
    }
}

/* Everything after the OBJ is read: cube, output, octree, patches. */
static int make_mesh(MeshBuild *mb, const char *inname, const char *outname,
                     const char *cmdline, int stats, RcErr *err, int *status)
{
    FILE *fp = stdout;
    int rc = -1;
    *status = 1;
    if (mb->ntri == 0) return rc_fail(err, inname, 0, "no polygons in mesh");
    if (mesh_bounds(mb, err)) return -1;
    if (outname && !(fp = fopen(outname, "wb"))) {
        *status = 2;
        return rc_fail(err, outname, 0, "cannot open for writing");
    }
    if (mesh_write_header(fp, cmdline, err)) { *status = 2; goto done; }
    if (mesh_make_octree(mb, err) || mesh_make_patches(mb, err) || mesh_validate(mb, err)) {
        if (mb->internal) *status = 3;
        goto done;
    }
    if (mesh_write_body(mb, fp, err)) { *status = 2; goto done; }
    if (stats) mesh_print_stats(mb, stderr);
    rc = 0;
done:
    if (fp != stdout) {
        if (fclose(fp) && rc == 0) {
            *status = 2;
            rc = rc_fail(err, outname, 0, "write error");
        }
    } else {
        fflush(fp);
    }
    return rc;
}

int cmd_obj2mesh_main(int argc, char **argv)
{
    MeshBuild mb;
    RcErr err;
    RcBuf text = {0}, cmd = {0};
    const char *in = NULL, *out = NULL;
    int i, rc, stats = 0, status = 1, last;

    memset(&err, 0, sizeof err);
    mesh_build_init(&mb);
    for (i = 1; i < argc && argv[i][0] == '-'; i++) {
        int opt = argv[i][1];
        if (opt == 'h' || !strcmp(argv[i], "--help")) { mesh_build_free(&mb); return usage(); }
        if ((opt == 'a' || opt == 'l' || opt == 'n' || opt == 'r') && i + 1 >= argc) {
            rc_fail(&err, NULL, 0, "option '%s' needs a value", argv[i]);
            goto fail;
        }
        switch (opt) {
        case 'a': case 'l':
            if (read_matfile(&mb, argv[++i], opt == 'l', &err)) {
                if (!strncmp(err.msg, "cannot find", 11)) status = 2;
                goto fail;
            }
            break;
        case 'n': mb.objlim = atoi(argv[++i]); break;
        case 'r': mb.resolu = atoi(argv[++i]); break;
        case 'w': rc_set_warnings(0); break;
        case 'v': stats = 1; break;
        default:
            rc_fail(&err, NULL, 0, "unknown option: '%s'", argv[i]);
            goto fail;
        }
    }
    if (mb.resolu <= 0) {
        rc_fail(&err, NULL, 0, "bad resolution -r %d (must be positive)", mb.resolu);
        goto fail;
    }
    if (argc - i > 2) {
        rc_fail(&err, NULL, 0, "too many file arguments");
        goto fail;
    }
    if (i < argc) in = argv[i];
    if (i + 1 < argc) out = argv[i + 1];
    last = in ? i : argc - 1;
    header_cmdline(&cmd, argc, argv, last);
    if (rc_buf_read_file(&text, in ? in : "-", &err)) { status = 2; goto fail; }
    rc = mesh_read_obj(&mb, in ? in : "<stdin>", text.s ? text.s : "", text.len, &err);
    rc_buf_free(&text);
    if (rc) goto fail;
    if (cmd.oom) { rc_fail(&err, NULL, 0, "memory limit reached"); goto fail; }
    if (make_mesh(&mb, in ? in : "<stdin>", out, cmd.s, stats, &err, &status)) goto fail;
    rc_buf_free(&cmd);
    mesh_build_free(&mb);
    return 0;
fail:
    rc_buf_free(&text);
    rc_buf_free(&cmd);
    mesh_build_free(&mb);
    return report(&err, status);
}
