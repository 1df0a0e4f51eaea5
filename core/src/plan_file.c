/* Writing and reading plan files (amplan-plan/1). */
#include "plan_file.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "robot_words.h"
#include "simplify.h"
#include "tree.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

void am_yaml_quote(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\x%02x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

/* Numbers: enough digits to be exact for what we compare, no more. */
static void num(FILE *f, double v)
{
    if (fabs(v) < 1e-12)
        v = 0; /* no "-0", no rounding dust like 6.1e-18 */
    fprintf(f, "%.9g", v);
}

void am_plan_write_params(FILE *f, const am_plugin *p)
{
    const am_plugin_header *h = p->header;
    fprintf(f, "{name: ");
    am_yaml_quote(f, h->name);
    for (uint32_t i = 0; i < h->n_params; i++) {
        fprintf(f, ", %s: ", h->params[i].name);
        if (h->params[i].type == AM_PARAM_STRING)
            am_yaml_quote(f, p->values[i].str ? p->values[i].str : "");
        else if (h->params[i].type == AM_PARAM_BOOL)
            fputs(p->values[i].num != 0 ? "true" : "false", f);
        else
            num(f, p->values[i].num);
    }
    fputc('}', f);
}

static void point(FILE *f, const double p[2])
{
    fputc('[', f);
    num(f, p[0]);
    fputs(", ", f);
    num(f, p[1]);
    fputc(']', f);
}

/* A state in the robot's words (robot_words.h); without torques (ABI 1.6's
 * AM_ROBOT_NO_TORQUES) no torque keys. */
static void state(FILE *f, const am_state_desc *d, const am_words *w)
{
    fprintf(f, "    body: {x: ");
    num(f, d->body.x);
    fprintf(f, ", y: ");
    num(f, d->body.y);
    fprintf(f, ", theta: ");
    num(f, d->body.theta * RAD2DEG);
    fprintf(f, "}\n    %s:\n", w->limbs);
    for (uint32_t l = 0; l < d->n_limbs; l++) {
        const am_limb_desc *ld = &d->limb[l];
        fprintf(f, "      - {%s: %u, %s: ", w->limb, l + 1, w->contact);
        if (ld->contact >= 0)
            fprintf(f, "%d", ld->contact_id);
        else
            fputc('~', f);
        for (uint32_t k = 0; k < ld->n_points; k++) {
            if (k < AM_LIMB_MAX_POINTS && w->point[k])
                fprintf(f, ", %s: ", w->point[k]);
            else
                fprintf(f, ", p%u: ", k);
            point(f, ld->point[k]);
        }
        fprintf(f, ", q: [");
        for (uint32_t j = 0; j < ld->n_joints; j++) {
            if (j)
                fputs(", ", f);
            num(f, ld->q[j] * RAD2DEG);
        }
        fputc(']', f);
        if (w->torques) {
            fprintf(f, ", torque: [");
            for (uint32_t j = 0; j < ld->n_joints; j++) {
                if (j)
                    fputs(", ", f);
                num(f, ld->torque[j]);
            }
            fputc(']', f);
        }
        fprintf(f, "}\n");
    }
    if (w->torques) {
        fprintf(f, "    peak_torque: ");
        num(f, d->peak_torque);
        fputc('\n', f);
    }
}

/* State k's dynamic figures, if the replay measured them: angles in deg,
 * as the file's units say. */
static void dynamic_entry(FILE *f, const am_plan_meta *m, size_t k)
{
    if (!m->dynamic || k >= m->n_dynamic)
        return;
    static const char *const why[] = {"grasp", "unsettled", "place", "angle", "saturated"};
    const am_dynamic_state *d = &m->dynamic[k];
    fprintf(f, "    dynamic: {peak_torque: ");
    num(f, d->peak);
    fprintf(f, ", held: %s, why: [", d->held ? "true" : "false");
    for (unsigned b = 0, n = 0; b < sizeof why / sizeof why[0]; b++)
        if (d->fails >> b & 1u)
            fprintf(f, "%s%s", n++ ? ", " : "", why[b]);
    fprintf(f, "], grasp_drift: ");
    num(f, d->grasp_drift);
    fprintf(f, ", settle_motion: ");
    num(f, d->settle_motion);
    fprintf(f, ", place_error: ");
    num(f, d->place_error);
    fprintf(f, ", angle_error: ");
    num(f, d->angle_error * 180.0 / M_PI);
    fprintf(f, ", saturated_time: ");
    num(f, d->saturated_time);
    fprintf(f, "}\n");
}

/* simplify: what the simplifier made of the search's plan (tasks/README.md). */
static void write_simplify(FILE *f, const am_simplify_result *r)
{
    if (!r->done) {
        fprintf(f, "simplify: {done: false, why: ");
        am_yaml_quote(f, r->why);
        fprintf(f, "}\n");
        return;
    }
    fprintf(f, "simplify: {from: %zu, to: %zu, loops: %zu, loop_modules: %zu, shortcuts: %zu, "
               "shortcut_modules: %zu, canonical_grabs: %zu, refused: %zu, budget_spent: %s, "
               "robot_steps: %llu, peak_torque_from: ",
            r->from, r->to, r->loops, r->loop_modules, r->shortcuts, r->shortcut_modules,
            r->canonical, r->refused, r->budget_spent ? "true" : "false",
            (unsigned long long)r->steps);
    num(f, r->peak_from);
    fprintf(f, ", power_from: ");
    num(f, r->power_from);
    fprintf(f, "}\n");
}

static void write_body(FILE *f, const am_session *ses, const am_search *s,
                       const am_plan_meta *m, const am_trace *t)
{
    fprintf(f, "# amplan plan file; the format is documented in tasks/README.md.\n");
    fprintf(f, "format: %s\nrobot: ", AM_PLAN_FORMAT);
    am_yaml_quote(f, ses->robot_def->header.name);
    fprintf(f, "\ntask: ");
    am_yaml_quote(f, ses->task->name);
    fprintf(f, "\ntask_file: ");
    am_yaml_quote(f, ses->task->path);
    fputc('\n', f);
    if (m->replay) {
        fprintf(f, "replay_of: ");
        am_yaml_quote(f, m->replayed_from ? m->replayed_from : "");
        fputc('\n', f);
    } else {
        fprintf(f, "planner: ");
        am_plan_write_params(f, ses->planner_plugin);
        fprintf(f, "\nseed: %llu\n", (unsigned long long)m->seed);
    }
    if (ses->fitness_plugin) {
        fprintf(f, "fitness: ");
        am_plan_write_params(f, ses->fitness_plugin);
        fputc('\n', f);
    }
    fprintf(f, "filters: [");
    for (size_t i = 0; i < ses->n_filters; i++) {
        if (i)
            fputs(", ", f);
        am_plan_write_params(f, ses->filter_plugin[i]);
    }
    fprintf(f, "]\n");
    if (ses->sim_plugin) {
        fprintf(f, "sim: ");
        am_plan_write_params(f, ses->sim_plugin);
        fputc('\n', f);
    }
    fprintf(f, "robot_params: ");
    am_plan_write_params(f, ses->robot_plugin);
    fprintf(f, "\nunits: {length: m, angle: deg, torque: N*m, power: W}\n");

    const am_trace_step *last = t->n ? &t->step[t->n - 1] : NULL;
    fprintf(f, "result: {reached: %s, failed_step: ", t->reached ? "true" : "false");
    if (t->failed)
        fprintf(f, "%zu, failure: ", t->n);
    else
        fprintf(f, "~, failure: ~");
    if (t->failed)
        am_yaml_quote(f, last->step.reason);
    fprintf(f, ", length: %zu, fitness: ", t->failed ? t->n - 1 : t->n);
    num(f, t->fitness);
    fprintf(f, ", peak_torque: ");
    num(f, t->peak_torque);
    fprintf(f, ", power: ");
    num(f, t->power);
    fprintf(f, ", stages_reached: %zu, stages: %zu", t->terms.stage, t->terms.n_stages);
    if (!m->replay)
        fprintf(f, ", evaluations: %llu, generations: %llu, goal_generation: %llu, "
                   "goal_evaluations: %llu",
                (unsigned long long)m->evaluations, (unsigned long long)m->generations,
                (unsigned long long)m->goal_generation, (unsigned long long)m->goal_evaluations);
    fprintf(f, "}\n");
    if (m->outcome) {
        fprintf(f, "outcome: ");
        am_yaml_quote(f, m->outcome);
        fputc('\n', f);
    }
    if (m->simplify)
        write_simplify(f, m->simplify);
    fprintf(f, "terms: {d_body: ");
    num(f, t->terms.d_body);
    fprintf(f, ", d_limbs: ");
    num(f, t->terms.d_limbs);
    fprintf(f, ", power: ");
    num(f, t->terms.power);
    fprintf(f, ", reached: ");
    num(f, t->terms.reached);
    fprintf(f, ", length: ");
    num(f, t->terms.length);
    fprintf(f, ", stability: ");
    num(f, t->terms.stability);
    fprintf(f, "}\n");

    fprintf(f, "modules: [");
    for (size_t i = 0; i < t->n; i++) {
        fputs(i ? ", " : "", f);
        am_yaml_quote(f, ses->modules[t->step[i].module].id);
    }
    fprintf(f, "]\n");

    am_words w;
    am_robot_words(ses->robot_def, &w);
    fprintf(f, "trace:\n  - step: 0\n    module: ~\n");
    state(f, &t->start, &w);
    dynamic_entry(f, m, 0);
    for (size_t i = 0; i < t->n; i++) {
        const am_trace_step *ts = &t->step[i];
        fprintf(f, "  - step: %zu\n    module: ", i + 1);
        am_yaml_quote(f, ses->modules[ts->module].id);
        fprintf(f, "\n    name: ");
        am_yaml_quote(f, ses->modules[ts->module].name);
        fputc('\n', f);
        const am_macro *mac = ts->macro >= 0 ? am_search_slot_macro(s, (uint32_t)ts->macro) : NULL;
        if (mac) {
            fprintf(f, "    macro: ");
            am_yaml_quote(f, mac->id);
            fputc('\n', f);
        }
        if (!ts->step.ok) {
            fprintf(f, "    ok: false\n    failure: ");
            am_yaml_quote(f, ts->step.reason);
            fputc('\n', f);
            continue;
        }
        state(f, &ts->desc, &w);
        if (w.torques) {
            fprintf(f, "    torque_ratio: ");
            num(f, ts->step.torque_ratio);
            fputc('\n', f);
        }
        fprintf(f, "    power: ");
        num(f, ts->step.power);
        fprintf(f, "\n    stability: ");
        num(f, ts->step.stability);
        fprintf(f, "\n    stage: %zu\n", ts->stage);
        dynamic_entry(f, m, i + 1);
    }
    fprintf(f, "# What measures the machine, not the plan: leave it out of comparisons.\n");
    fprintf(f, "run: {amplan: \"%s\", jobs: %u, wall_s: ", AM_VERSION, m->jobs);
    num(f, m->wall_s);
    if (m->goal_wall_s > 0) {
        fprintf(f, ", goal_wall_s: ");
        num(f, m->goal_wall_s);
    }
    fprintf(f, ", robot_steps: %llu, cached_steps: %llu", (unsigned long long)m->steps,
            (unsigned long long)m->cached_steps);
    if (m->simplify && m->simplify->done) {
        fprintf(f, ", simplify_s: ");
        num(f, m->simplify->seconds);
    }
    if (m->peak_rss_kib > 0)
        fprintf(f, ", peak_rss_kib: %ld", m->peak_rss_kib);
    fprintf(f, "}\n");
}

typedef struct plan_body {
    const am_session *ses;
    const am_search *s;
    const am_plan_meta *meta;
    const am_trace *t;
} plan_body;

static void write_plan_body(FILE *f, void *ctx)
{
    const plan_body *b = ctx;
    write_body(f, b->ses, b->s, b->meta, b->t);
}

am_status am_plan_write(const char *path, const am_session *ses, const am_search *s,
                        const am_plan_meta *meta, const am_trace *t, am_error *err)
{
    plan_body b = {ses, s, meta, t};
    return am_write_atomic(path, "plan file", write_plan_body, &b, err);
}

/* ---- reading ------------------------------------------------------------------ */

static am_status plan_check(am_doc *doc, const am_session *ses, am_plan_in *out,
                            am_error *err);

am_status am_plan_read(const char *path, const am_session *ses, am_plan_in *out, am_error *err)
{
    memset(out, 0, sizeof *out);
    am_doc *doc = NULL;
    am_status st = am_doc_load(path, &doc, err);
    return st != AM_OK ? st : plan_check(doc, ses, out, err);
}

am_status am_plan_parse(const char *name, const char *text, size_t len, const am_session *ses,
                        am_plan_in *out, am_error *err)
{
    memset(out, 0, sizeof *out);
    am_doc *doc = NULL;
    am_status st = am_doc_parse(name, text ? text : "", len, &doc, err);
    return st != AM_OK ? st : plan_check(doc, ses, out, err);
}

/* Check doc as a plan file for ses's task; frees doc. */
static am_status plan_check(am_doc *doc, const am_session *ses, am_plan_in *out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    am_status st = AM_OK;
    const am_node *root = am_doc_root(doc);
    const am_node *fmt = t->get(root, "format"), *robot = t->get(root, "robot"),
                  *task = t->get(root, "task"), *mods = t->get(root, "modules");
    if (t->type(root) != AM_NODE_MAP)
        st = t->fail(root, err, "a plan file is a map (format: %s)", AM_PLAN_FORMAT);
    else if (!fmt || t->type(fmt) != AM_NODE_SCALAR || strcmp(t->text(fmt), AM_PLAN_FORMAT) != 0)
        st = t->fail(fmt ? fmt : root, err, "not a plan file: expected 'format: %s'",
                     AM_PLAN_FORMAT);
    else if (!robot || t->type(robot) != AM_NODE_SCALAR)
        st = t->fail(root, err, "missing required key 'robot'");
    else if (strcmp(t->text(robot), ses->robot_def->header.name) != 0)
        st = t->fail(robot, err, "the plan is for robot '%s', this run's robot is '%s'",
                     t->text(robot), ses->robot_def->header.name);
    else if (!mods || t->type(mods) != AM_NODE_SEQ)
        st = t->fail(mods ? mods : root, err, "'modules' must be a sequence of module ids");
    if (st == AM_OK && task && t->type(task) == AM_NODE_SCALAR)
        snprintf(out->task, sizeof out->task, "%s", t->text(task));
    size_t n = st == AM_OK ? t->length(mods) : 0;
    if (st == AM_OK && !(out->module = calloc(n ? n : 1, sizeof *out->module)))
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n && st == AM_OK; i++) {
        const am_node *m = t->item(mods, i);
        const char *id = t->type(m) == AM_NODE_SCALAR ? t->text(m) : NULL;
        size_t hit = ses->n_modules;
        for (size_t k = 0; id && k < ses->n_modules; k++)
            if (strcmp(ses->modules[k].id, id) == 0)
                hit = k;
        if (!id)
            st = t->fail(m, err, "a module id must be a scalar, e.g. \"003\"");
        else if (hit == ses->n_modules)
            st = t->fail(m, err,
                         "module '%s' is not in the inventory of task '%s' (robot %s; see "
                         "--list-modules)",
                         id, ses->task->name, ses->robot_def->header.name);
        else if (!ses->keep[hit] && ses->removed_by[hit] &&
                 strcmp(ses->removed_by[hit], "exclude") == 0)
            st = t->fail(m, err, "module '%s' is %s", id, ses->why[hit]);
        else
            out->module[out->n++] = (uint32_t)hit;
    }
    am_doc_free(doc);
    if (st != AM_OK)
        am_plan_in_free(out);
    return st;
}

void am_plan_in_free(am_plan_in *p)
{
    free(p->module);
    p->module = NULL;
    p->n = 0;
}
