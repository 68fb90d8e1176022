/*
** models.c — the table of models and mdl_generate(): run a generator
** into a body buffer, then write the header (counts, view) and the body.
*/
#include "models/models.h"
#include "models/mdlint.h"

#include <math.h>
#include <string.h>

typedef struct Model {
    const char *name;
    long        paper;          /* the paper's object count (Fig. 2) */
    const char *summary;
    int       (*gen)(MdlOut *);
} Model;

static const Model models[] = {
    { "office", 10929, "computer room: desks, monitors, keyboards, chairs, shelves, "
                       "ceiling lamps, windows", mdl_gen_office },
    { "conference", 23177, "conference room: long table, chairs, a stage, rows of seats, "
                           "ceiling light grid", mdl_gen_conference },
    { "crate", 12668, "a wooden crate of planks and nails on a floor, light from above",
      mdl_gen_crate },
    { "balls", 7385, "sphere flake (9 children per sphere, radius 1/3) on a ground plane, "
                     "three point-like lights", mdl_gen_balls },
    { "teapot", 6420, "the Newell teapot's 32 Bezier patches as triangles, on a tiled floor",
      mdl_gen_teapot },
};
#define NMODELS (sizeof models / sizeof models[0])

static const char *const names[] = { "office", "conference", "crate", "balls", "teapot", NULL };

const char *const *mdl_names(void) { return names; }

static const Model *find(const char *name)
{
    size_t i;
    for (i = 0; name && i < NMODELS; i++)
        if (!strcmp(models[i].name, name))
            return &models[i];
    return NULL;
}

long mdl_paper_count(const char *name)
{
    const Model *m = find(name);
    return m ? m->paper : -1;
}

const char *mdl_summary(const char *name)
{
    const Model *m = find(name);
    return m ? m->summary : NULL;
}

/* Generate into o (body only).  Returns the model or NULL with err. */
static const Model *run(const char *name, double scale, unsigned seed, MdlOut *o, RcErr *err)
{
    const Model *m = find(name);
    memset(o, 0, sizeof *o);
    if (m == NULL) {
        rc_fail(err, NULL, 0, "unknown model '%s' (office, conference, crate, balls, teapot)",
                name ? name : "");
        return NULL;
    }
    if (!(scale >= MDL_MIN_SCALE && scale <= MDL_MAX_SCALE)) {
        rc_fail(err, NULL, 0, "model size %g out of range (%g to %g)", scale,
                MDL_MIN_SCALE, MDL_MAX_SCALE);
        return NULL;
    }
    o->scale = scale;
    mdl_seed(o, seed);
    if (m->gen(o) < 0 || o->bad || o->b.oom) {
        if (o->b.oom)
            rc_fail(err, NULL, 0, "model %s: memory limit reached", name);
        else
            rc_fail(err, NULL, 0, "model %s: %s", name, o->bad ? o->why : "generation failed");
        rc_buf_free(&o->b);
        return NULL;
    }
    return m;
}

int mdl_generate(const char *name, double scale, unsigned seed, RcBuf *out, RcErr *err)
{
    MdlOut o;
    const Model *m = run(name, scale, seed, &o, err);
    if (m == NULL)
        return -1;
    rc_buf_printf(out, "# raycost model %s: %ld surfaces, %ld objects\n",
                  m->name, o.nsurf, o.nobj);
    rc_buf_printf(out, "# %s\n", m->summary);
    rc_buf_printf(out, "# size %g, seed %u; the paper's model has %ld objects\n",
                  scale, seed, m->paper);
    rc_buf_printf(out, "# view: %s\n", o.view);
    rc_buf_add(out, o.b.s, o.b.len);
    rc_buf_free(&o.b);
    if (out->oom)
        return rc_fail(err, NULL, 0, "model %s: memory limit reached", name);
    return 0;
}

int mdl_stats(const char *name, double scale, unsigned seed, MdlStats *st, RcErr *err)
{
    MdlOut o;
    if (run(name, scale, seed, &o, err) == NULL)
        return -1;
    st->nsurf = o.nsurf;
    st->nobj = o.nobj;
    memcpy(st->view, o.view, sizeof st->view);
    rc_buf_free(&o.b);
    return 0;
}
