/* Capturing a trace's states through the robot's draw hook and writing them
 * as SVG. */
#include "report_scene.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "report_plot.h"
#include "tree.h"

/* The draw sink's context while one frame is drawn. */
typedef struct capture {
    am_scene_frame *fr;
    size_t cap;
    int nomem;
} capture;

static am_drawn *add_shape(capture *c, am_shape_kind kind, uint32_t n, uint32_t colour,
                           int filled)
{
    if (c->nomem)
        return NULL;
    if (c->fr->n == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 32;
        am_drawn *p = realloc(c->fr->shape, cap * sizeof *p);
        if (!p) {
            c->nomem = 1;
            return NULL;
        }
        c->fr->shape = p;
        c->cap = cap;
    }
    am_drawn *d = &c->fr->shape[c->fr->n];
    memset(d, 0, sizeof *d);
    if (!(d->v = calloc(n ? n : 1, sizeof *d->v))) {
        c->nomem = 1;
        return NULL;
    }
    d->kind = kind;
    d->n = n;
    d->colour = colour;
    d->filled = filled;
    c->fr->n++;
    return d;
}

static void sink_polygon(void *ctx, const double (*v)[2], uint32_t n, uint32_t colour, int filled)
{
    am_drawn *d = add_shape(ctx, AM_DRAWN_POLYGON, n, colour, filled);
    if (d)
        memcpy(d->v, v, n * sizeof *v);
}

static void sink_circle(void *ctx, const double c[2], double r, uint32_t colour, int filled)
{
    am_drawn *d = add_shape(ctx, AM_DRAWN_CIRCLE, 1, colour, filled);
    if (d) {
        d->v[0][0] = c[0];
        d->v[0][1] = c[1];
        d->r = r;
    }
}

static void sink_segment(void *ctx, const double a[2], const double b[2], uint32_t colour)
{
    am_drawn *d = add_shape(ctx, AM_DRAWN_SEGMENT, 2, colour, 0);
    if (d) {
        memcpy(d->v[0], a, sizeof d->v[0]);
        memcpy(d->v[1], b, sizeof d->v[1]);
    }
}

static int same_shape(const am_drawn *a, const am_drawn *b)
{
    return a->kind == b->kind && a->filled == b->filled && a->colour == b->colour &&
           a->n == b->n && a->r == b->r && memcmp(a->v, b->v, a->n * sizeof *a->v) == 0;
}

static void grow(am_scene *sc, double x, double y, double r)
{
    sc->lo[0] = fmin(sc->lo[0], x - r);
    sc->lo[1] = fmin(sc->lo[1], y - r);
    sc->hi[0] = fmax(sc->hi[0], x + r);
    sc->hi[1] = fmax(sc->hi[1], y + r);
}

/* The robot's draw hook, or NULL for an ABI 1.0 descriptor (too short to
 * have one) or a robot that offers none. */
static am_status (*draw_hook(const am_robot_def *d))(void *, const void *, const am_draw_sink *)
{
    if (d->header.size < offsetof(am_robot_def, draw) + sizeof d->draw)
        return NULL;
    return d->draw;
}

int am_scene_can_draw(const am_robot_def *d) { return draw_hook(d) != NULL; }

am_status am_scene_capture(const am_session *ses, const am_trace *t, double width, double height,
                           am_scene *sc, am_error *err)
{
    memset(sc, 0, sizeof *sc);
    const am_robot_def *d = ses->robot_def;
    am_status (*draw)(void *, const void *, const am_draw_sink *) = draw_hook(d);
    if (!draw)
        return am_fail(err, AM_ERR_PLUGIN,
                       "--report: robot '%s' cannot draw its states (it has no draw hook, "
                       "ABI 1.1)",
                       d->header.name);
    if (!(sc->frame = calloc(t->n_states ? t->n_states : 1, sizeof *sc->frame)))
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    sc->n_frames = t->n_states;
    for (size_t i = 0; i < t->n_states; i++) {
        capture c = {&sc->frame[i], 0, 0};
        am_draw_sink sink = {&c, sink_polygon, sink_circle, sink_segment};
        if (draw(ses->robot, t->states + i * t->state_size, &sink) != AM_OK)
            return am_fail(err, AM_ERR_PLUGIN, "--report: robot '%s' could not draw state %zu",
                           d->header.name, i);
        if (c.nomem)
            return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    /* What every frame draws alike is the world. */
    int same_count = sc->n_frames > 0;
    for (size_t i = 1; i < sc->n_frames; i++)
        same_count &= sc->frame[i].n == sc->frame[0].n;
    if (same_count) {
        sc->n_shapes = sc->frame[0].n;
        if (!(sc->fixed = calloc(sc->n_shapes ? sc->n_shapes : 1, 1)))
            return am_fail(err, AM_ERR_NOMEM, "out of memory");
        for (size_t j = 0; j < sc->n_shapes; j++) {
            int fixed = 1;
            for (size_t i = 1; i < sc->n_frames && fixed; i++)
                fixed = same_shape(&sc->frame[i].shape[j], &sc->frame[0].shape[j]);
            sc->fixed[j] = (uint8_t)fixed;
        }
    }
    sc->lo[0] = sc->lo[1] = INFINITY;
    sc->hi[0] = sc->hi[1] = -INFINITY;
    for (size_t i = 0; i < sc->n_frames; i++)
        for (size_t j = 0; j < sc->frame[i].n; j++) {
            const am_drawn *s = &sc->frame[i].shape[j];
            for (uint32_t v = 0; v < s->n; v++)
                grow(sc, s->v[v][0], s->v[v][1], s->kind == AM_DRAWN_CIRCLE ? s->r : 0);
        }
    if (d->stage_target)
        for (size_t k = 0; k < d->n_stages(ses->robot); k++) {
            double xy[2];
            d->stage_target(ses->robot, k, xy);
            grow(sc, xy[0], xy[1], 0.02);
        }
    if (!isfinite(sc->lo[0])) {
        sc->lo[0] = sc->lo[1] = -0.5;
        sc->hi[0] = sc->hi[1] = 0.5;
    }
    am_scene_fit(sc, width, height);
    return AM_OK;
}

void am_scene_fit(am_scene *sc, double width, double height)
{
    /* Margins: room for the axes' tick labels and titles. */
    sc->left = 62;
    sc->top = 14;
    double w = sc->hi[0] - sc->lo[0], h = sc->hi[1] - sc->lo[1];
    double kx = (width - sc->left - 14) / (w > 0 ? w : 1);
    double ky = (height - sc->top - 50) / (h > 0 ? h : 1);
    sc->k = fmin(kx, ky);
    sc->width = sc->left + w * sc->k + 14;
    sc->height = sc->top + h * sc->k + 50;
}

void am_scene_free(am_scene *sc)
{
    for (size_t i = 0; sc->frame && i < sc->n_frames; i++) {
        for (size_t j = 0; j < sc->frame[i].n; j++)
            free(sc->frame[i].shape[j].v);
        free(sc->frame[i].shape);
    }
    free(sc->frame);
    free(sc->fixed);
    memset(sc, 0, sizeof *sc);
}

void am_scene_px(const am_scene *sc, const double p[2], double out[2])
{
    out[0] = sc->left + (p[0] - sc->lo[0]) * sc->k;
    out[1] = sc->top + (sc->hi[1] - p[1]) * sc->k;
}

/* A darker shade of colour for outlines. */
static uint32_t darker(uint32_t c)
{
    uint32_t r = (c >> 16 & 0xff) * 3 / 5, g = (c >> 8 & 0xff) * 3 / 5, b = (c & 0xff) * 3 / 5;
    return r << 16 | g << 8 | b;
}

static void shape_svg(FILE *f, const am_scene *sc, const am_drawn *s, char q, double opacity)
{
    double p[2];
    uint32_t line = darker(s->colour);
    char op[40] = "";
    if (opacity < 1)
        snprintf(op, sizeof op, " opacity=%c%.2f%c", q, opacity, q);
    switch (s->kind) {
    case AM_DRAWN_POLYGON:
        fprintf(f, "<path d=%c", q);
        for (uint32_t v = 0; v < s->n; v++) {
            am_scene_px(sc, s->v[v], p);
            fprintf(f, "%s%.1f %.1f", v ? " L" : "M", p[0], p[1]);
        }
        fprintf(f, "Z%c fill=%c", q, q);
        if (s->filled)
            fprintf(f, "#%06x%c", (unsigned)s->colour, q);
        else
            fprintf(f, "none%c", q);
        fprintf(f, " stroke=%c#%06x%c stroke-width=%c1%c%s/>", q, (unsigned)line, q, q, q, op);
        break;
    case AM_DRAWN_CIRCLE:
        am_scene_px(sc, s->v[0], p);
        fprintf(f, "<circle cx=%c%.1f%c cy=%c%.1f%c r=%c%.2f%c fill=%c", q, p[0], q, q, p[1], q, q,
                s->r * sc->k, q, q);
        if (s->filled)
            fprintf(f, "#%06x%c", (unsigned)s->colour, q);
        else
            fprintf(f, "none%c", q);
        fprintf(f, " stroke=%c#%06x%c%s/>", q, (unsigned)line, q, op);
        break;
    case AM_DRAWN_SEGMENT: {
        double b[2];
        am_scene_px(sc, s->v[0], p);
        am_scene_px(sc, s->v[1], b);
        fprintf(f, "<line x1=%c%.1f%c y1=%c%.1f%c x2=%c%.1f%c y2=%c%.1f%c stroke=%c#%06x%c%s/>",
                q, p[0], q, q, p[1], q, q, b[0], q, q, b[1], q, q, (unsigned)s->colour, q, op);
        break;
    }
    }
}

void am_scene_svg(FILE *f, const am_scene *sc, size_t i, int fixed, char quote, double opacity)
{
    if (i >= sc->n_frames)
        return;
    const am_scene_frame *fr = &sc->frame[i];
    for (size_t j = 0; j < fr->n; j++) {
        int is_fixed = sc->fixed && j < sc->n_shapes && sc->fixed[j];
        if (is_fixed == !!fixed)
            shape_svg(f, sc, &fr->shape[j], quote, opacity);
    }
}

/* A length in m in the task's length unit, and that unit's name. */
static double in_task_units(const am_session *ses, double m, const char **unit)
{
    const am_units *u = &ses->task->units;
    double k = u->factor[AM_Q_LENGTH] > 0 ? u->factor[AM_Q_LENGTH] : 1;
    *unit = u->name[AM_Q_LENGTH] ? u->name[AM_Q_LENGTH] : "m";
    return m / k;
}

void am_scene_axes_svg(FILE *f, const am_scene *sc, const am_session *ses)
{
    const char *unit;
    double k = in_task_units(ses, 1.0, &unit); /* task units per m */
    double x0 = sc->left, x1 = sc->left + (sc->hi[0] - sc->lo[0]) * sc->k;
    double y0 = sc->top, y1 = sc->top + (sc->hi[1] - sc->lo[1]) * sc->k;
    fprintf(f, "<g class=\"axes\" font-size=\"12\" fill=\"#333\">\n");
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
               "stroke=\"#999\"/>\n",
            x0, y0, x1 - x0, y1 - y0);
    for (int axis = 0; axis < 2; axis++) {
        double lo = sc->lo[axis] * k, hi = sc->hi[axis] * k;
        /* At most 5 (x) or 8 (y) ticks, fewer when the axis is short in
         * pixels (a flat world), so labels never overlap. */
        double px = (sc->hi[axis] - sc->lo[axis]) * sc->k;
        int most = axis == 0 ? 5 : 8, fit = (int)(px / (axis == 0 ? 70 : 24));
        double step = am_nice_step(hi - lo, fit < 1 ? 1 : fit < most ? fit : most);
        for (double v = ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
            double w[2] = {axis == 0 ? v / k : sc->lo[0], axis == 1 ? v / k : sc->lo[1]}, p[2];
            am_scene_px(sc, w, p);
            if (axis == 0)
                fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\"/>"
                           "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
                        p[0], y1, p[0], y1 + 5, p[0], y1 + 18, fabs(v) < 1e-9 ? 0 : v);
            else
                fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\"/>"
                           "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                        x0 - 5, p[1], x0, p[1], x0 - 8, p[1] + 4, fabs(v) < 1e-9 ? 0 : v);
        }
    }
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">x (%s)</text>\n",
            (x0 + x1) / 2, y1 + 34, unit);
    fprintf(f, "<text transform=\"translate(%.1f %.1f) rotate(-90)\" text-anchor=\"middle\">"
               "y (%s)</text>\n",
            x0 - 44, (y0 + y1) / 2, unit);
    fprintf(f, "</g>\n");
}

void am_scene_stages_svg(FILE *f, const am_scene *sc, const am_session *ses)
{
    const am_robot_def *d = ses->robot_def;
    if (!d->stage_target)
        return;
    size_t n = d->n_stages(ses->robot);
    fprintf(f, "<g class=\"stages\" font-size=\"12\" font-weight=\"bold\">\n");
    for (size_t s = 0; s < n; s++) {
        double xy[2], p[2];
        d->stage_target(ses->robot, s, xy);
        am_scene_px(sc, xy, p);
        int goal = s + 1 == n;
        const char *col = goal ? "#1a8a1a" : "#d2691e";
        char label[32];
        if (goal)
            snprintf(label, sizeof label, "goal");
        else
            snprintf(label, sizeof label, "SG%zu", s + 1);
        /* A white halo under marker and label keeps them readable on the robot. */
        for (int halo = 1; halo >= 0; halo--)
            fprintf(f, "<path d=\"M%.1f %.1fh16M%.1f %.1fv16\" stroke=\"%s\" stroke-width=\"%s\"/>"
                       "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"none\" stroke=\"%s\" "
                       "stroke-width=\"%s\"/>\n",
                    p[0] - 8, p[1], p[0], p[1] - 8, halo ? "#fff" : col, halo ? "5.5" : "2.5",
                    p[0], p[1], halo ? "#fff" : col, halo ? "5" : "2");
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" fill=\"%s\" stroke=\"#fff\" stroke-width=\"3\" "
                   "paint-order=\"stroke\">%s</text>\n",
                p[0] + 9, p[1] - 7, col, label);
    }
    fprintf(f, "</g>\n");
}
