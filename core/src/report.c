/* The HTML report: the page, its animation data, and the three pictures
 * (strobe, fitness, torque) also written as SVG files. */
#include "report.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "report_page.h"
#include "report_plot.h"
#include "report_scene.h"
#include "robot_words.h"
#include "simplify.h"
#include "tree.h"

/* The scene's canvas in px: fits beside the summary at 1280x800. */
#define SCENE_W 560.0
#define SCENE_H 600.0
/* A flat world (a rover's terrain) drawn SCENE_W wide would be a strip
 * shorter than this; it gets the page's width instead. */
#define SCENE_FLAT_H 200.0
#define SCENE_WIDE_W 1220.0
#define PLOT_W 620.0
#define PLOT_H 360.0
/* Snapshots in the strobe picture, at most. */
#define STROBE_MAX 12

/* ---- the fitness log ------------------------------------------------------------ */

void am_fitness_log_add(am_fitness_log *log, const am_progress_report *r)
{
    if (log->n == log->cap && !log->nomem) {
        size_t cap = log->cap ? 2 * log->cap : 256;
        am_fitness_point *p = realloc(log->point, cap * sizeof *p);
        if (p) {
            log->point = p;
            log->cap = cap;
        } else {
            log->nomem = 1;
        }
    }
    if (log->n < log->cap)
        log->point[log->n++] = (am_fitness_point){r->generation, r->best, r->mean};
}

void am_fitness_log_free(am_fitness_log *log)
{
    free(log->point);
    log->point = NULL;
    log->n = log->cap = 0;
}

/* ---- units ------------------------------------------------------------------------ */

/* Torque nm (N*m) in the task's torque unit; *unit its name. */
static double task_torque(const am_session *ses, double nm, const char **unit)
{
    const am_units *u = &ses->task->units;
    if (u->name[AM_Q_TORQUE] && u->factor[AM_Q_TORQUE] > 0) {
        *unit = u->name[AM_Q_TORQUE];
        return nm / u->factor[AM_Q_TORQUE];
    }
    *unit = "N*m";
    return nm;
}

/* "1234 oz-in (8.714 N*m)", or "8.714 N*m" for a task in SI. */
static void torque_text(FILE *f, const am_session *ses, double nm)
{
    const char *unit;
    double v = task_torque(ses, nm, &unit);
    if (strcmp(unit, "N*m") != 0)
        fprintf(f, "%.0f %s (%.3f N*m)", v, unit, nm);
    else
        fprintf(f, "%.3f N*m", nm);
}

/* The peak joint torque of state i of trace t, N*m. */
static double state_peak(const am_trace *t, size_t i)
{
    return i == 0 ? t->start.peak_torque : t->step[i - 1].step.peak_torque;
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* ---- what the writers share ---------------------------------------------------------- */

typedef struct report {
    const am_report_in *in;
    am_scene scene;
    am_trace compare;     /* the --compare plan's trace, if any */
    int has_compare;
    int in_page;          /* writing index.html, not a file of its own */
    int drawn;            /* the robot can draw its states: scene and strobe */
    size_t n_strobe;
    size_t strobe[STROBE_MAX];
} report;

/* The states the strobe picture shows: the start, each state whose holds
 * differ from the one before (a foot let go or took a peg), and the last;
 * evenly thinned to STROBE_MAX. */
static void pick_strobe(report *r)
{
    const am_trace *t = r->in->trace;
    size_t n = t->n_states, cand = 0;
    size_t *idx = calloc(n ? n : 1, sizeof *idx);
    if (!idx) {
        r->n_strobe = n ? 1 : 0;
        r->strobe[0] = 0;
        return;
    }
    for (size_t i = 0; i < n; i++) {
        int keep = i == 0 || i + 1 == n;
        if (!keep) {
            const am_state_desc *a = i == 1 ? &t->start : &t->step[i - 2].desc;
            const am_state_desc *b = &t->step[i - 1].desc;
            for (uint32_t l = 0; l < b->n_limbs && !keep; l++)
                keep = a->limb[l].contact != b->limb[l].contact;
        }
        if (keep)
            idx[cand++] = i;
    }
    if (cand <= STROBE_MAX) {
        memcpy(r->strobe, idx, cand * sizeof *idx);
        r->n_strobe = cand;
    } else {
        for (size_t k = 0; k < STROBE_MAX; k++)
            r->strobe[k] = idx[k * (cand - 1) / (STROBE_MAX - 1)];
        r->n_strobe = STROBE_MAX;
    }
    free(idx);
}

/* A state's description: the start's, or the one after step i - 1. */
static const am_state_desc *desc_of(const am_trace *t, size_t i)
{
    return i == 0 ? &t->start : &t->step[i - 1].desc;
}

/* Rings round the contacts state i holds (q: attribute quote). */
static void holds_svg(FILE *f, const report *r, size_t i, char q)
{
    const am_robot_def *d = r->in->ses->robot_def;
    if (!d->contact_at)
        return;
    const am_state_desc *s = desc_of(r->in->trace, i);
    for (uint32_t l = 0; l < s->n_limbs; l++)
        if (s->limb[l].contact >= 0) {
            double xy[2], p[2];
            d->contact_at(r->in->ses->robot, (size_t)s->limb[l].contact, xy);
            am_scene_px(&r->scene, xy, p);
            fprintf(f, "<circle cx=%c%.1f%c cy=%c%.1f%c r=%c7%c fill=%cnone%c stroke=%c#e08000%c "
                       "stroke-width=%c2.5%c/>",
                    q, p[0], q, q, p[1], q, q, q, q, q, q, q, q, q);
        }
}

/* The paths of the body and of each limb's last point (its foot), as in the
 * paper's Figure 7. */
static void paths_svg(FILE *f, const report *r)
{
    const am_trace *t = r->in->trace;
    static const char *const colours[] = {"#b03060", "#2e8b57", "#8a2be2", "#cd853f"};
    for (int which = -1; which < (int)t->start.n_limbs; which++) {
        fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"%s\" d=\"",
                which < 0 ? "#222" : colours[which % 4], which < 0 ? "2" : "1.2");
        int first = 1;
        for (size_t i = 0; i < t->n_states; i++) {
            const am_state_desc *s = desc_of(t, i);
            double w[2], p[2];
            if (which < 0) {
                w[0] = s->body.x;
                w[1] = s->body.y;
            } else {
                const am_limb_desc *l = &s->limb[which];
                if (!l->n_points)
                    continue;
                w[0] = l->point[l->n_points - 1][0];
                w[1] = l->point[l->n_points - 1][1];
            }
            am_scene_px(&r->scene, w, p);
            fprintf(f, "%s%.1f %.1f", first ? "M" : " L", p[0], p[1]);
            first = 0;
        }
        fprintf(f, "\"/>\n");
    }
}

/* ---- the pictures -------------------------------------------------------------------------- */

static void strobe_svg(FILE *f, void *ctx)
{
    const report *r = ctx;
    const am_scene *sc = &r->scene;
    /* Wide enough for the title; the scene centred under it. */
    double w = fmax(sc->width, 470), dx = (w - sc->width) / 2;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"strobe\" viewBox=\"0 0 %.0f %.0f\" "
               "width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" font-size=\"13\">\n",
            w, sc->height + 48, w, sc->height + 48);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"#fff\"/>\n");
    fprintf(f, "<text x=\"10\" y=\"18\" font-size=\"15\" font-weight=\"bold\">The plan: ");
    am_xml_text(f, r->in->ses->task->name);
    fprintf(f, ", %zu of %zu states</text>\n", r->n_strobe, r->in->trace->n_states);
    fprintf(f, "<text x=\"10\" y=\"36\" fill=\"#555\" font-size=\"12\">start, hold changes, "
               "end, faint to solid; body path black, limb ends coloured</text>\n");
    fprintf(f, "<g transform=\"translate(%.1f 48)\">\n", dx);
    am_scene_axes_svg(f, sc, r->in->ses);
    am_scene_svg(f, sc, 0, 1, '"', 1);
    for (size_t k = 0; k < r->n_strobe; k++) {
        double op = r->n_strobe > 1 ? 0.2 + 0.65 * (double)k / (double)(r->n_strobe - 1) : 0.85;
        am_scene_svg(f, sc, r->strobe[k], 0, '"', op);
    }
    paths_svg(f, r);
    am_scene_stages_svg(f, sc, r->in->ses);
    fprintf(f, "</g>\n</svg>\n");
}

static void fitness_svg(FILE *f, void *ctx)
{
    const report *r = ctx;
    const am_fitness_log *log = r->in->log;
    size_t n = log->n ? log->n : 1;
    double *x = calloc(n, sizeof *x), *best = calloc(n, sizeof *best),
           *mean = calloc(n, sizeof *mean);
    if (x && best && mean) {
        for (size_t i = 0; i < log->n; i++) {
            x[i] = (double)log->point[i].generation;
            best[i] = log->point[i].best;
            mean[i] = log->point[i].mean;
        }
        am_plot_series s[2] = {{"best", log->n, x, best, "#1f5fbf", 0, 0, 0, 0, 0, NULL},
                               {"mean", log->n, x, mean, "#e08000", 1, 0, 0, 0, 0, NULL}};
        char xl[128];
        snprintf(xl, sizeof xl, "generation (planner %.60s)", r->in->meta->planner);
        am_plot p = {"fitness", "Fitness per generation", xl,
                     "fitness (dimensionless, larger is better)", PLOT_W, PLOT_H, 2, s, 0, 0, 0,
                     NULL, 0, 0};
        am_plot_svg(f, &p);
    }
    free(x);
    free(best);
    free(mean);
}

static double *trace_torques(const report *r, const am_trace *t, double **x)
{
    size_t n = t->n_states;
    double *y = calloc(n ? n : 1, sizeof *y);
    *x = calloc(n ? n : 1, sizeof **x);
    if (!y || !*x) {
        free(y);
        free(*x);
        *x = NULL;
        return NULL;
    }
    const char *unit;
    for (size_t i = 0; i < n; i++) {
        (*x)[i] = (double)i;
        y[i] = task_torque(r->in->ses, state_peak(t, i), &unit);
    }
    return y;
}

/* A plan that fails: its failing step's torque on the plot, marked (the
 * peak a reader must see is often the very one that fails). */
static void fail_point(const report *r, const am_trace *t, am_plot_series *s, char *label,
                       size_t size)
{
    if (!t->failed || !t->n)
        return;
    const am_step *st = &t->step[t->n - 1].step;
    const char *unit;
    s->fail = 1;
    s->fail_x = (double)t->n;
    if (isfinite(st->peak_torque) && st->peak_torque > 0) {
        s->fail_y = task_torque(r->in->ses, st->peak_torque, &unit);
        snprintf(label, size, "step %zu fails: %.0f %s", t->n, s->fail_y, unit);
    } else {
        /* No torque for this failure (e.g. out of reach): at the last state's. */
        s->fail_y = task_torque(r->in->ses, state_peak(t, t->n_states - 1), &unit);
        snprintf(label, size, "step %zu fails", t->n);
    }
    s->fail_label = label;
}

static void torque_svg(FILE *f, void *ctx)
{
    const report *r = ctx;
    const am_session *ses = r->in->ses;
    double *x0 = NULL, *x1 = NULL;
    double *y0 = trace_torques(r, r->in->trace, &x0);
    double *y1 = r->has_compare ? trace_torques(r, &r->compare, &x1) : NULL;
    const char *unit;
    double limit = task_torque(ses, ses->task->joint_torque, &unit);
    char ylabel[64], limit_label[96], main_label[160], cmp_label[160];
    snprintf(ylabel, sizeof ylabel, "peak joint torque (%s)", unit);
    snprintf(limit_label, sizeof limit_label, "the task's limit, %.0f %s", limit, unit);
    if (r->in->meta->replay)
        snprintf(main_label, sizeof main_label, "%.150s", base_name(r->in->meta->replayed_from));
    else
        snprintf(main_label, sizeof main_label, "this plan (planner %.100s)", r->in->meta->planner);
    char fail_label[2][96];
    if (r->has_compare) {
        if (r->compare.failed)
            snprintf(cmp_label, sizeof cmp_label, "%.120s (fails at step %zu)",
                     base_name(r->in->compare), r->compare.n);
        else
            snprintf(cmp_label, sizeof cmp_label, "%.120s%s", base_name(r->in->compare),
                     !r->compare.reached ? " (falls short of the goal)" : "");
    }
    am_plot_series s[2] = {{main_label, y0 ? r->in->trace->n_states : 0, x0, y0, "#1f5fbf", 0, 1, 0, 0, 0, NULL},
                           {cmp_label, y1 ? r->compare.n_states : 0, x1, y1, "#c05000", 1, 1, 0, 0, 0, NULL}};
    fail_point(r, r->in->trace, &s[0], fail_label[0], sizeof fail_label[0]);
    if (r->has_compare)
        fail_point(r, &r->compare, &s[1], fail_label[1], sizeof fail_label[1]);
    am_plot p = {"torque", "Peak joint torque per step",
                 "step (modules applied; 0: the start state)", ylabel, PLOT_W, PLOT_H,
                 r->has_compare ? 2 : 1, s, 1, ses->task->joint_torque > 0, limit, limit_label,
                 r->in_page && r->drawn, 0};
    am_plot_svg(f, &p);
    free(x0);
    free(y0);
    free(x1);
    free(y1);
}

/* Where and why each failing plan of the torque plot fails. */
static void torque_caption(FILE *f, const report *r)
{
    const am_trace *t[2] = {r->in->trace, r->has_compare ? &r->compare : NULL};
    const char *name[2] = {r->in->meta->replay ? base_name(r->in->meta->replayed_from)
                                               : "This plan",
                           r->has_compare ? base_name(r->in->compare) : NULL};
    int any = 0;
    for (int k = 0; k < 2; k++) {
        if (!t[k] || !t[k]->failed || !t[k]->n)
            continue;
        const am_trace_step *ts = &t[k]->step[t[k]->n - 1];
        fprintf(f, "%s", any ? " " : "<figcaption class=\"fail\">");
        any = 1;
        am_xml_text(f, name[k]);
        fprintf(f, " fails at step %zu (module %s", t[k]->n, r->in->ses->modules[ts->module].id);
        if (isfinite(ts->step.peak_torque) && ts->step.peak_torque > 0) {
            fprintf(f, ", peak joint torque ");
            torque_text(f, r->in->ses, ts->step.peak_torque);
        }
        fprintf(f, "): ");
        am_xml_text(f, ts->step.reason);
        fprintf(f, "; the cross marks that step.");
    }
    if (any)
        fprintf(f, "</figcaption>\n");
}

/* ---- the page -------------------------------------------------------------------------- */

/* s as a JSON string; < written as \u003c so no "</script>" can appear. */
static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20 || c == '<')
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

/* Frame i's moving shapes and holds as markup, or NULL without memory. */
static char *frame_markup(const report *r, size_t i)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return NULL;
    am_scene_svg(m, &r->scene, i, 0, '\'', 1);
    holds_svg(m, r, i, '\'');
    if (fclose(m) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

/* What the page shows under the animation for state i, malloc'ed; NULL
 * without memory. */
static char *frame_text(const report *r, size_t i)
{
    const am_session *ses = r->in->ses;
    const am_trace *t = r->in->trace;
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return NULL;
    if (i == 0) {
        fprintf(m, "start state");
    } else {
        const am_module_info *mi = &ses->modules[t->step[i - 1].module];
        fprintf(m, "module %s: %s", mi->id, mi->name);
    }
    if (am_robot_torques(ses->robot_def)) {
        fprintf(m, "\npeak joint torque ");
        torque_text(m, ses, state_peak(t, i));
    }
    if (fclose(m) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

/* That text as a JSON string (json) or as HTML text. */
static void frame_info(FILE *f, const report *r, size_t i, int json)
{
    char *text = frame_text(r, i);
    if (json)
        json_string(f, text ? text : "");
    else
        am_xml_text(f, text);
    free(text);
}

static void page_data(FILE *f, const report *r)
{
    fprintf(f, "<script type=\"application/json\" id=\"frames\">{\"frames\": [\n");
    for (size_t i = 0; i < r->scene.n_frames; i++) {
        char *mk = frame_markup(r, i);
        json_string(f, mk ? mk : "");
        free(mk);
        fprintf(f, "%s\n", i + 1 < r->scene.n_frames ? "," : "");
    }
    fprintf(f, "], \"info\": [\n");
    for (size_t i = 0; i < r->scene.n_frames; i++) {
        frame_info(f, r, i, 1);
        fprintf(f, "%s\n", i + 1 < r->scene.n_frames ? "," : "");
    }
    fprintf(f, "]}</script>\n");
}

static void scene_svg(FILE *f, const report *r)
{
    const am_scene *sc = &r->scene;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"scene\" viewBox=\"0 0 %.0f %.0f\" "
               "width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" font-size=\"13\">\n",
            sc->width, sc->height, sc->width, sc->height);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"#fff\"/>\n");
    am_scene_axes_svg(f, sc, r->in->ses);
    fprintf(f, "<g id=\"world\">");
    am_scene_svg(f, sc, 0, 1, '"', 1);
    fprintf(f, "</g>\n<g id=\"robot\" data-step=\"0\">");
    /* The start is drawn here too, so the page shows it without scripts
     * and in print. */
    char *mk = frame_markup(r, 0);
    if (mk)
        fputs(mk, f);
    free(mk);
    fprintf(f, "</g>\n");
    am_scene_stages_svg(f, sc, r->in->ses);
    fprintf(f, "</svg>\n");
}

static void row(FILE *f, const char *key)
{
    fprintf(f, "<tr><th>%s</th><td>", key);
}

static void summary_table(FILE *f, const report *r)
{
    const am_session *ses = r->in->ses;
    const am_trace *t = r->in->trace;
    const am_plan_meta *m = r->in->meta;
    size_t length = t->failed ? t->n - 1 : t->n;
    fprintf(f, "<table class=\"kv\">\n");
    row(f, "task");
    am_xml_text(f, ses->task->name);
    if (ses->task->description && *ses->task->description) {
        fprintf(f, ": ");
        am_xml_text(f, ses->task->description);
    }
    fprintf(f, "</td></tr>\n");
    row(f, "robot");
    am_xml_text(f, ses->robot_def->header.name);
    if (ses->sim_plugin) {
        fprintf(f, " (simulation ");
        am_xml_text(f, ses->sim_plugin->header->name);
        fprintf(f, ")");
    }
    fprintf(f, "</td></tr>\n");
    if (m->replay) {
        row(f, "replay of");
        am_xml_text(f, m->replayed_from);
    } else {
        row(f, "planner");
        am_xml_text(f, m->planner);
        fprintf(f, ", fitness ");
        am_xml_text(f, ses->fitness_plugin->header->name);
        fprintf(f, ", seed %llu", (unsigned long long)m->seed);
    }
    fprintf(f, "</td></tr>\n");
    row(f, "outcome");
    fprintf(f, "<b class=\"%s\">%s</b>, %zu module%s", t->reached ? "ok" : "bad",
            t->reached ? "reaches the goal" : "does not reach the goal", length,
            length == 1 ? "" : "s");
    if (t->terms.n_stages > 1)
        fprintf(f, "; %zu of %zu stages reached", t->terms.stage, t->terms.n_stages);
    fprintf(f, "</td></tr>\n");
    if (m->simplify && m->simplify->done) {
        const am_simplify_result *sr = m->simplify;
        row(f, "simplified");
        fprintf(f, "from %zu to %zu modules: %zu loop%s cut, %zu shortcut%s, %zu canonical "
                   "grab%s</td></tr>\n",
                sr->from, sr->to, sr->loops, sr->loops == 1 ? "" : "s", sr->shortcuts,
                sr->shortcuts == 1 ? "" : "s", sr->canonical, sr->canonical == 1 ? "" : "s");
    }
    if (t->failed) {
        row(f, "fails at");
        fprintf(f, "step %zu (%s): ", t->n, ses->modules[t->step[t->n - 1].module].id);
        am_xml_text(f, t->step[t->n - 1].step.reason);
        fprintf(f, "</td></tr>\n");
    }
    if (am_robot_torques(ses->robot_def)) {
        row(f, "peak joint torque");
        torque_text(f, ses, t->peak_torque);
        fprintf(f, "</td></tr>\n");
    }
    row(f, "torque limit");
    if (ses->task->joint_torque > 0)
        torque_text(f, ses, ses->task->joint_torque);
    else
        fprintf(f, "the task sets none (limits.joint_torque)");
    fprintf(f, "</td></tr>\n");
    row(f, "power");
    fprintf(f, "%.2f W&middot;step (summed over the steps)</td></tr>\n", t->power);
    row(f, "fitness");
    fprintf(f, "%.6g</td></tr>\n", t->fitness);
    if (!m->replay) {
        row(f, "search");
        /* A complete search evaluates no plans: it counts states instead. */
        if (m->evaluations)
            fprintf(f, "%llu evaluations, ", (unsigned long long)m->evaluations);
        fprintf(f, "%llu generations", (unsigned long long)m->generations);
        if (m->goal_generation)
            fprintf(f, "; goal first reached in generation %llu",
                    (unsigned long long)m->goal_generation);
        fprintf(f, "</td></tr>\n");
        if (m->outcome) {
            row(f, "planner says");
            am_xml_text(f, m->outcome);
            fprintf(f, "</td></tr>\n");
        }
        row(f, "search time");
        fprintf(f, "%.2f s on %u thread%s (measures this machine)</td></tr>\n", m->wall_s,
                m->jobs, m->jobs == 1 ? "" : "s");
    }
    if (r->in->plan_path) {
        row(f, m->replay ? "trace file" : "plan file");
        am_xml_text(f, r->in->plan_path);
        fprintf(f, "</td></tr>\n");
    }
    fprintf(f, "</table>\n");
}

static void steps_table(FILE *f, const report *r)
{
    const am_session *ses = r->in->ses;
    const am_trace *t = r->in->trace;
    am_words w; /* the last column: torques, or only why a step fails */
    am_robot_words(ses->robot_def, &w);
    fprintf(f, "<table class=\"grid\"><thead><tr><th>step</th><th>module</th><th>name</th>"
               "<th>macro</th><th>%s</th></tr></thead><tbody>\n",
            w.torques ? "peak joint torque" : "fails");
    fprintf(f, "<tr><td>0</td><td></td><td>start state</td><td></td><td>");
    if (w.torques)
        torque_text(f, ses, t->start.peak_torque);
    fprintf(f, "</td></tr>\n");
    for (size_t i = 0; i < t->n; i++) {
        const am_trace_step *ts = &t->step[i];
        const am_module_info *mi = &ses->modules[ts->module];
        const am_macro *mac =
            ts->macro >= 0 ? am_search_slot_macro(r->in->search, (uint32_t)ts->macro) : NULL;
        fprintf(f, "<tr%s><td>%zu</td><td>", ts->step.ok ? "" : " class=\"bad\"", i + 1);
        am_xml_text(f, mi->id);
        fprintf(f, "</td><td>");
        am_xml_text(f, mi->name);
        fprintf(f, "</td><td>");
        if (mac)
            am_xml_text(f, mac->id);
        fprintf(f, "</td><td>");
        if (ts->step.ok) {
            if (w.torques)
                torque_text(f, ses, ts->step.peak_torque);
        } else {
            fprintf(f, "fails: ");
            am_xml_text(f, ts->step.reason);
        }
        fprintf(f, "</td></tr>\n");
    }
    fprintf(f, "</tbody></table>\n");
}

static void filters_table(FILE *f, const report *r)
{
    const am_session *ses = r->in->ses;
    fprintf(f, "<p>%zu modules in the robot's inventory for this task.</p>\n", ses->n_modules);
    fprintf(f, "<table class=\"grid\"><thead><tr><th>filter</th><th>kind</th><th>removes</th>"
               "<th>leaves</th></tr></thead><tbody>\n");
    fprintf(f, "<tr><td>exclude</td><td>the task's inventory.exclude</td><td>%zu</td>"
               "<td>%zu</td></tr>\n",
            ses->n_modules - ses->kept_after_excludes, ses->kept_after_excludes);
    size_t before = ses->kept_after_excludes;
    for (size_t i = 0; i < ses->n_filters; i++) {
        fprintf(f, "<tr><td>");
        am_xml_text(f, ses->filter_def[i]->header.name);
        if (ses->filter_def[i]->stage == AM_FILTER_TASK) {
            fprintf(f, "</td><td>task filter (once)</td><td>%zu</td><td>%zu</td></tr>\n",
                    before - ses->kept_after[i], ses->kept_after[i]);
            before = ses->kept_after[i];
        } else {
            fprintf(f, "</td><td>configuration filter (per state)</td><td colspan=\"2\">"
                       "depends on the state</td></tr>\n");
        }
    }
    fprintf(f, "</tbody></table>\n");
    size_t removed = ses->n_modules - before;
    if (!removed)
        return;
    fprintf(f, "<details><summary>the %zu modules the task filters removed, and why</summary>"
               "<table class=\"grid\"><thead><tr><th>module</th><th>name</th><th>removed by</th>"
               "<th>why</th></tr></thead><tbody>\n",
            removed);
    for (size_t m = 0; m < ses->n_modules; m++) {
        if (ses->keep[m])
            continue;
        fprintf(f, "<tr><td>");
        am_xml_text(f, ses->modules[m].id);
        fprintf(f, "</td><td>");
        am_xml_text(f, ses->modules[m].name);
        fprintf(f, "</td><td>");
        am_xml_text(f, ses->removed_by[m] ? ses->removed_by[m] : "");
        fprintf(f, "</td><td>");
        am_xml_text(f, ses->why[m]);
        fprintf(f, "</td></tr>\n");
    }
    fprintf(f, "</tbody></table></details>\n");
}

/* The scene with its controls. */
static void animation(FILE *f, const report *r)
{
    size_t last = r->scene.n_frames ? r->scene.n_frames - 1 : 0;
    /* As wide as the scene (a tall one is narrow), so the summary sits
     * beside it, but wide enough for the controls. */
    fprintf(f, "<figure class=\"anim\" style=\"width:%.0fpx\">\n", fmax(r->scene.width, 440));
    scene_svg(f, r);
    fprintf(f, "<div class=\"controls\"><button id=\"play\" type=\"button\">&#9654; play</button>"
               "<input id=\"step\" type=\"range\" min=\"0\" max=\"%zu\" value=\"0\" "
               "aria-label=\"step\"><span id=\"stepno\">step 0 of %zu</span></div>\n"
               "<div id=\"info\">",
            last, last);
    frame_info(f, r, 0, 0); /* the start, for a page read without its script */
    fprintf(f, "</div>\n");
    am_words w; /* a robot that names its contacts gets its word */
    am_robot_words(r->in->ses->robot_def, &w);
    fprintf(f, "<figcaption>The world and the robot drawn to scale by the simulation plugin "
               "(the geometry the checks use); orange rings: ");
    if (w.own)
        fprintf(f, "the %s held", w.contacts);
    else
        fprintf(f, "the contacts held (pegs, the rock at the arm)");
    fprintf(f, ". Keys: &larr; &rarr; step, space play/pause.</figcaption>\n</figure>\n");
}

/* In place of a picture of the robot, for a robot without a draw hook. */
static void no_drawing(FILE *f, const report *r)
{
    fprintf(f, "<p class=\"note\" id=\"no-scene\">No picture of the robot: robot plugin '");
    am_xml_text(f, r->in->ses->robot_def->header.name);
    fprintf(f, "' offers no drawing (the optional draw hook of plugin ABI 1.1).</p>\n");
}

static void page(FILE *f, void *ctx)
{
    const report *r = ctx;
    const am_session *ses = r->in->ses;
    am_page_head(f, ses->task->name);
    fprintf(f, "<h1>amplan report: ");
    am_xml_text(f, ses->task->name);
    fprintf(f, "</h1>\n<div id=\"errors\" hidden></div>\n<div class=\"top\">\n");
    if (r->drawn)
        animation(f, r);
    else
        no_drawing(f, r);
    fprintf(f, "<section class=\"summary\"><h2>Summary</h2>\n");
    summary_table(f, r);
    /* A robot without joint torques (robot ABI 1.6) gets no torque plot. */
    const int torques = am_robot_torques(ses->robot_def);
    if (torques) {
        fprintf(f, "<figure>\n");
        torque_svg(f, (void *)r);
        torque_caption(f, r);
        fprintf(f, "</figure>\n");
    }
    const char *files[3];
    size_t n_files = 0;
    if (r->drawn)
        files[n_files++] = "plan";
    if (r->in->log && r->in->log->n)
        files[n_files++] = "fitness";
    if (torques)
        files[n_files++] = "torque";
    if (n_files) {
        fprintf(f, "<p class=\"files\">Pictures as files: ");
        for (size_t i = 0; i < n_files; i++)
            fprintf(f, "%s<a href=\"%s.svg\">%s.svg</a>", i ? ", " : "", files[i], files[i]);
        fprintf(f, ".</p>\n");
    }
    fprintf(f, "</section>\n</div>\n");

    fprintf(f, "<div class=\"plots\">\n<figure class=\"strobe\">\n");
    if (r->drawn) /* else the note at the top says why there is none */
        strobe_svg(f, (void *)r);
    fprintf(f, "</figure>\n<figure>\n");
    if (r->in->log && r->in->log->n) {
        fitness_svg(f, (void *)r);
        if (r->in->log->nomem)
            fprintf(f, "<p class=\"note\">Out of memory while recording: the curve ends at "
                       "generation %llu.</p>\n",
                    (unsigned long long)r->in->log->point[r->in->log->n - 1].generation);
    } else if (r->in->log)
        fprintf(f, "<p class=\"note\" id=\"no-fitness\">No fitness curve: the planner made no "
                   "progress report (the start state already reached the goal, or the "
                   "search stopped at once).</p>\n");
    else
        fprintf(f, "<p class=\"note\" id=\"no-fitness\">No fitness curve: this report is of a "
                   "replay (--replay), which runs no search. A planning run's report shows "
                   "best and mean fitness per generation here.</p>\n");
    fprintf(f, "</figure>\n</div>\n");
    fprintf(f, "<div class=\"tables\"><section><h2>Plan steps</h2>\n");
    steps_table(f, r);
    fprintf(f, "</section>\n<section><h2>Inventory and filters</h2>\n");
    filters_table(f, r);
    fprintf(f, "</section></div>\n");
    if (r->drawn)
        page_data(f, r);
    am_page_tail(f);
}

/* ---- writing -------------------------------------------------------------------------- */

am_status am_report_check_compare(const am_session *ses, const char *path, am_error *err)
{
    am_plan_in in;
    am_status st = am_plan_read(path, ses, &in, err);
    if (st == AM_OK)
        am_plan_in_free(&in);
    return st;
}

/* The report's files, the page last: what a reader opens comes after what
 * it shows. */
static const char *const report_files[] = {"plan.svg", "torque.svg", "fitness.svg", "index.html"};
#define N_REPORT_FILES (sizeof report_files / sizeof *report_files)

/* dir/name, malloc'ed (NULL when out of memory). */
static char *join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    if (path)
        snprintf(path, n, "%s/%s", dir, name);
    return path;
}

/* Write stage/name; a failure names dir/name, the file the user asked for. */
static am_status write_file(const char *stage, const char *dir, const char *name,
                            void (*body)(FILE *, void *), report *r, am_error *err)
{
    char *path = join(stage, name), *final = join(dir, name);
    am_status st = path && final ? am_write_atomic(path, "report", body, r, err)
                                 : am_fail(err, AM_ERR_NOMEM, "out of memory");
    if (st == AM_ERR_IO) {
        const char *why = strstr(err->msg, ": cannot write the report: ");
        char copy[AM_ERROR_MSG_MAX];
        snprintf(copy, sizeof copy, "%s", why ? why + strlen(": cannot write the report: ") : "");
        st = am_fail(err, AM_ERR_IO, "%s: cannot write the report: %s", final, copy);
    }
    free(path);
    free(final);
    return st;
}

/* Remove the staging folder and whatever is left in it. */
static void remove_stage(const char *stage)
{
    for (size_t i = 0; i < N_REPORT_FILES; i++) {
        char *p = join(stage, report_files[i]);
        if (p)
            unlink(p);
        free(p);
    }
    rmdir(stage);
}

/* Move the staged files into dir, the page last; a file this report does
 * not have is removed from dir (an earlier run's would not be this plan's). */
static am_status publish(const char *stage, const char *dir, const int has[], am_error *err)
{
    for (size_t i = 0; i < N_REPORT_FILES; i++) {
        char *from = join(stage, report_files[i]), *to = join(dir, report_files[i]);
        int rc = 0, e = 0;
        if (!from || !to)
            rc = -1, e = ENOMEM;
        else if (has[i] ? rename(from, to) != 0 : unlink(to) != 0 && errno != ENOENT)
            rc = -1, e = errno;
        free(from);
        if (rc) {
            am_status st = am_fail(err, AM_ERR_IO, "%s: cannot write the report: %s",
                                   to ? to : dir, strerror(e));
            free(to);
            return st;
        }
        free(to);
    }
    return AM_OK;
}

am_status am_report_write(const char *dir, const am_report_in *in, am_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return am_fail(err, AM_ERR_IO, "%s: cannot make the report folder: %s", dir,
                       strerror(errno));
    report r = {0};
    r.in = in;
    am_status st = AM_OK;
    char *stage = NULL;
    r.drawn = am_scene_can_draw(in->ses->robot_def);
    if (r.drawn &&
        (st = am_scene_capture(in->ses, in->trace, SCENE_W, SCENE_H, &r.scene, err)) != AM_OK)
        goto out;
    if (r.drawn && r.scene.height < SCENE_FLAT_H)
        am_scene_fit(&r.scene, SCENE_WIDE_W, SCENE_H);
    if (in->compare) {
        am_plan_in plan;
        if ((st = am_plan_read(in->compare, in->ses, &plan, err)) != AM_OK)
            goto out;
        st = am_search_trace(in->search, plan.module, NULL, plan.n, &r.compare, err);
        am_plan_in_free(&plan);
        if (st != AM_OK)
            goto out;
        r.has_compare = 1;
    }
    pick_strobe(&r);
    /* Staged in a hidden folder inside dir, then moved in: a failure while
     * writing (a full disk) leaves dir's earlier report as it was, not new
     * pictures beside an old page. */
    size_t n = strlen(dir) + 48;
    stage = malloc(n);
    if (!stage) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    snprintf(stage, n, "%s/.report.tmp.%ld", dir, (long)getpid());
    remove_stage(stage); /* one a killed run of the same pid left */
    if (mkdir(stage, 0777) != 0) {
        st = am_fail(err, AM_ERR_IO, "%s: cannot write the report: %s", stage, strerror(errno));
        free(stage);
        stage = NULL;
        goto out;
    }
    int has[N_REPORT_FILES] = {r.drawn, am_robot_torques(in->ses->robot_def),
                               in->log && in->log->n, 1};
    void (*const bodies[N_REPORT_FILES])(FILE *, void *) = {strobe_svg, torque_svg,
                                                            fitness_svg, page};
    for (size_t i = 0; i < N_REPORT_FILES && st == AM_OK; i++) {
        r.in_page = bodies[i] == page;
        if (has[i])
            st = write_file(stage, dir, report_files[i], bodies[i], &r, err);
    }
    if (st == AM_OK)
        st = publish(stage, dir, has, err);
out:
    if (stage) {
        remove_stage(stage);
        free(stage);
    }
    if (r.has_compare)
        am_trace_free(&r.compare);
    am_scene_free(&r.scene);
    return st;
}

/* ---- the consumer ----------------------------------------------------------------- */

/* FINISHED: write the report and say where; on a failure to write, say what
 * did succeed (the plan file is written before the report). */
static am_status report_finished(am_report_writer *w, const am_run_result *r, am_error *err)
{
    am_report_in in = {r->ses,       r->search, r->trace, r->meta, r->meta->replay ? NULL : &w->log,
                       r->plan_path, w->compare};
    am_status st = am_report_write(w->dir, &in, err);
    if (st == AM_OK)
        fprintf(w->out, "report: %s/index.html\n", w->dir);
    else if (st == AM_ERR_IO) {
        char why[AM_ERROR_MSG_MAX];
        snprintf(why, sizeof why, "%s", err->msg);
        am_fail(err, st, "%s; the plan file %s was written, and %s keeps its earlier report",
                why, r->plan_path, w->dir);
    }
    return st;
}

static am_status on_event(void *ctx, const am_event *e, am_error *err)
{
    am_report_writer *w = ctx;
    if (e->kind == AM_EVENT_PROGRESS)
        am_fitness_log_add(&w->log, e->report);
    else if (e->kind == AM_EVENT_FINISHED)
        return report_finished(w, e->result, err);
    return AM_OK;
}

am_consumer am_report_consumer(am_report_writer *w)
{
    return (am_consumer){"report", on_event, w};
}

void am_report_writer_free(am_report_writer *w) { am_fitness_log_free(&w->log); }
