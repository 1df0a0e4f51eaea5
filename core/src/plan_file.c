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

void am_plan_emit_params(am_yaml_out *y, const am_plugin *p)
{
    const am_plugin_header *h = p->header;
    am_yaml_map(y, 1);
    am_yaml_kstr(y, "name", h->name);
    for (uint32_t i = 0; i < h->n_params; i++) {
        am_yaml_plain(y, h->params[i].name);
        if (h->params[i].type == AM_PARAM_STRING)
            am_yaml_str(y, p->values[i].str ? p->values[i].str : "");
        else if (h->params[i].type == AM_PARAM_BOOL)
            am_yaml_bool(y, p->values[i].num != 0);
        else
            am_yaml_num(y, p->values[i].num);
    }
    am_yaml_end(y);
}

static void point(am_yaml_out *y, const char *key, const double p[2])
{
    am_yaml_plain(y, key);
    am_yaml_seq(y, 1);
    am_yaml_num(y, p[0]);
    am_yaml_num(y, p[1]);
    am_yaml_end(y);
}

/* A state in the robot's words (robot_words.h); without torques (ABI 1.6's
 * AM_ROBOT_NO_TORQUES) no torque keys. */
static void state(am_yaml_out *y, const am_state_desc *d, const am_words *w)
{
    am_yaml_plain(y, "body");
    am_yaml_map(y, 1);
    am_yaml_knum(y, "x", d->body.x);
    am_yaml_knum(y, "y", d->body.y);
    am_yaml_knum(y, "theta", d->body.theta * RAD2DEG);
    am_yaml_end(y);
    am_yaml_plain(y, w->limbs);
    am_yaml_seq(y, 0);
    for (uint32_t l = 0; l < d->n_limbs; l++) {
        const am_limb_desc *ld = &d->limb[l];
        am_yaml_map(y, 1);
        am_yaml_kuint(y, w->limb, l + 1);
        am_yaml_plain(y, w->contact);
        if (ld->contact >= 0)
            am_yaml_int(y, ld->contact_id);
        else
            am_yaml_null(y);
        for (uint32_t k = 0; k < ld->n_points; k++) {
            char pk[16];
            snprintf(pk, sizeof pk, "p%u", k);
            point(y, k < AM_LIMB_MAX_POINTS && w->point[k] ? w->point[k] : pk, ld->point[k]);
        }
        am_yaml_plain(y, "q");
        am_yaml_seq(y, 1);
        for (uint32_t j = 0; j < ld->n_joints; j++)
            am_yaml_num(y, ld->q[j] * RAD2DEG);
        am_yaml_end(y);
        if (w->torques) {
            am_yaml_plain(y, "torque");
            am_yaml_seq(y, 1);
            for (uint32_t j = 0; j < ld->n_joints; j++)
                am_yaml_num(y, ld->torque[j]);
            am_yaml_end(y);
        }
        am_yaml_end(y);
    }
    am_yaml_end(y);
    if (w->torques)
        am_yaml_knum(y, "peak_torque", d->peak_torque);
}

/* State k's dynamic figures, if the replay measured them: angles in deg,
 * as the file's units say. */
static void dynamic_entry(am_yaml_out *y, const am_plan_meta *m, size_t k)
{
    if (!m->dynamic || k >= m->n_dynamic)
        return;
    static const char *const why[] = {"grasp", "unsettled", "place", "angle", "saturated"};
    const am_dynamic_state *d = &m->dynamic[k];
    am_yaml_plain(y, "dynamic");
    am_yaml_map(y, 1);
    am_yaml_knum(y, "peak_torque", d->peak);
    am_yaml_kbool(y, "held", d->held);
    am_yaml_plain(y, "why");
    am_yaml_seq(y, 1);
    for (unsigned b = 0; b < sizeof why / sizeof why[0]; b++)
        if (d->fails >> b & 1u)
            am_yaml_plain(y, why[b]);
    am_yaml_end(y);
    am_yaml_knum(y, "grasp_drift", d->grasp_drift);
    am_yaml_knum(y, "settle_motion", d->settle_motion);
    am_yaml_knum(y, "place_error", d->place_error);
    am_yaml_knum(y, "angle_error", d->angle_error * 180.0 / M_PI);
    am_yaml_knum(y, "saturated_time", d->saturated_time);
    am_yaml_end(y);
}

/* simplify: what the simplifier made of the search's plan (tasks/README.md). */
static void write_simplify(am_yaml_out *y, const am_simplify_result *r)
{
    am_yaml_plain(y, "simplify");
    am_yaml_map(y, 1);
    if (!r->done) {
        am_yaml_kbool(y, "done", 0);
        am_yaml_kstr(y, "why", r->why);
        am_yaml_end(y);
        return;
    }
    am_yaml_kuint(y, "from", r->from);
    am_yaml_kuint(y, "to", r->to);
    am_yaml_kuint(y, "loops", r->loops);
    am_yaml_kuint(y, "loop_modules", r->loop_modules);
    am_yaml_kuint(y, "shortcuts", r->shortcuts);
    am_yaml_kuint(y, "shortcut_modules", r->shortcut_modules);
    am_yaml_kuint(y, "canonical_grabs", r->canonical);
    am_yaml_kuint(y, "refused", r->refused);
    am_yaml_kbool(y, "budget_spent", r->budget_spent);
    am_yaml_kuint(y, "robot_steps", r->steps);
    am_yaml_knum(y, "peak_torque_from", r->peak_from);
    am_yaml_knum(y, "power_from", r->power_from);
    am_yaml_end(y);
}

static void plugin_entry(am_yaml_out *y, const char *key, const am_plugin *p)
{
    am_yaml_plain(y, key);
    am_plan_emit_params(y, p);
}

static void write_result(am_yaml_out *y, const am_plan_meta *m, const am_trace *t)
{
    am_yaml_plain(y, "result");
    am_yaml_map(y, 1);
    am_yaml_kbool(y, "reached", t->reached);
    am_yaml_plain(y, "failed_step");
    if (t->failed)
        am_yaml_uint(y, t->n);
    else
        am_yaml_null(y);
    am_yaml_plain(y, "failure");
    if (t->failed)
        am_yaml_str(y, t->step[t->n - 1].step.reason);
    else
        am_yaml_null(y);
    am_yaml_kuint(y, "length", t->failed ? t->n - 1 : t->n);
    am_yaml_knum(y, "fitness", t->fitness);
    am_yaml_knum(y, "peak_torque", t->peak_torque);
    am_yaml_knum(y, "power", t->power);
    am_yaml_kuint(y, "stages_reached", t->terms.stage);
    am_yaml_kuint(y, "stages", t->terms.n_stages);
    if (!m->replay) {
        am_yaml_kuint(y, "evaluations", m->evaluations);
        am_yaml_kuint(y, "generations", m->generations);
        am_yaml_kuint(y, "goal_generation", m->goal_generation);
        am_yaml_kuint(y, "goal_evaluations", m->goal_evaluations);
    }
    am_yaml_end(y);
}

static void write_trace(am_yaml_out *y, const am_session *ses, const am_search *s,
                        const am_plan_meta *m, const am_trace *t)
{
    am_words w;
    am_robot_words(ses->robot_def, &w);
    am_yaml_plain(y, "trace");
    am_yaml_seq(y, 0);
    am_yaml_map(y, 0);
    am_yaml_kuint(y, "step", 0);
    am_yaml_plain(y, "module");
    am_yaml_null(y);
    state(y, &t->start, &w);
    dynamic_entry(y, m, 0);
    am_yaml_end(y);
    for (size_t i = 0; i < t->n; i++) {
        const am_trace_step *ts = &t->step[i];
        am_yaml_map(y, 0);
        am_yaml_kuint(y, "step", i + 1);
        am_yaml_kstr(y, "module", ses->modules[ts->module].id);
        am_yaml_kstr(y, "name", ses->modules[ts->module].name);
        const am_macro *mac = ts->macro >= 0 ? am_search_slot_macro(s, (uint32_t)ts->macro) : NULL;
        if (mac)
            am_yaml_kstr(y, "macro", mac->id);
        if (!ts->step.ok) {
            am_yaml_kbool(y, "ok", 0);
            am_yaml_kstr(y, "failure", ts->step.reason);
        } else {
            state(y, &ts->desc, &w);
            if (w.torques)
                am_yaml_knum(y, "torque_ratio", ts->step.torque_ratio);
            am_yaml_knum(y, "power", ts->step.power);
            am_yaml_knum(y, "stability", ts->step.stability);
            am_yaml_kuint(y, "stage", ts->stage);
            dynamic_entry(y, m, i + 1);
        }
        am_yaml_end(y);
    }
    am_yaml_end(y);
}

static void write_body(am_yaml_out *y, const am_session *ses, const am_search *s,
                       const am_plan_meta *m, const am_trace *t)
{
    am_yaml_comment(y, "amplan plan file; the format is documented in tasks/README.md.");
    am_yaml_map(y, 0);
    am_yaml_plain(y, "format");
    am_yaml_plain(y, AM_PLAN_FORMAT);
    am_yaml_kstr(y, "robot", ses->robot_def->header.name);
    am_yaml_kstr(y, "task", ses->task->name);
    am_yaml_kstr(y, "task_file", ses->task->path);
    if (m->replay) {
        am_yaml_kstr(y, "replay_of", m->replayed_from ? m->replayed_from : "");
    } else {
        plugin_entry(y, "planner", ses->planner_plugin);
        am_yaml_kuint(y, "seed", m->seed);
    }
    if (ses->fitness_plugin)
        plugin_entry(y, "fitness", ses->fitness_plugin);
    am_yaml_plain(y, "filters");
    am_yaml_seq(y, 1);
    for (size_t i = 0; i < ses->n_filters; i++)
        am_plan_emit_params(y, ses->filter_plugin[i]);
    am_yaml_end(y);
    if (ses->sim_plugin)
        plugin_entry(y, "sim", ses->sim_plugin);
    plugin_entry(y, "robot_params", ses->robot_plugin);
    am_yaml_plain(y, "units");
    am_yaml_map(y, 1);
    static const char *const units[][2] = {
        {"length", "m"}, {"angle", "deg"}, {"torque", "N*m"}, {"power", "W"}};
    for (size_t i = 0; i < sizeof units / sizeof *units; i++) {
        am_yaml_plain(y, units[i][0]);
        am_yaml_plain(y, units[i][1]);
    }
    am_yaml_end(y);
    write_result(y, m, t);
    if (m->outcome)
        am_yaml_kstr(y, "outcome", m->outcome);
    if (m->simplify)
        write_simplify(y, m->simplify);
    am_yaml_plain(y, "terms");
    am_yaml_map(y, 1);
    am_yaml_knum(y, "d_body", t->terms.d_body);
    am_yaml_knum(y, "d_limbs", t->terms.d_limbs);
    am_yaml_knum(y, "power", t->terms.power);
    am_yaml_knum(y, "reached", t->terms.reached);
    am_yaml_knum(y, "length", t->terms.length);
    am_yaml_knum(y, "stability", t->terms.stability);
    am_yaml_end(y);

    am_yaml_plain(y, "modules");
    am_yaml_seq(y, 1);
    for (size_t i = 0; i < t->n; i++)
        am_yaml_str(y, ses->modules[t->step[i].module].id);
    am_yaml_end(y);
    write_trace(y, ses, s, m, t);

    am_yaml_comment(y, "What measures the machine, not the plan: leave it out of comparisons.");
    am_yaml_plain(y, "run");
    am_yaml_map(y, 1);
    am_yaml_kstr(y, "amplan", AM_VERSION);
    am_yaml_kuint(y, "jobs", m->jobs);
    am_yaml_knum(y, "wall_s", m->wall_s);
    if (m->goal_wall_s > 0)
        am_yaml_knum(y, "goal_wall_s", m->goal_wall_s);
    am_yaml_kuint(y, "robot_steps", m->steps);
    am_yaml_kuint(y, "cached_steps", m->cached_steps);
    if (m->simplify && m->simplify->done)
        am_yaml_knum(y, "simplify_s", m->simplify->seconds);
    if (m->peak_rss_kib > 0) {
        am_yaml_plain(y, "peak_rss_kib");
        am_yaml_int(y, m->peak_rss_kib);
    }
    am_yaml_end(y);
    am_yaml_end(y);
}

am_status am_plan_text(const am_session *ses, const am_search *s, const am_plan_meta *meta,
                       const am_trace *t, char **text, size_t *len, am_error *err)
{
    am_yaml_out y;
    am_status st = am_yaml_out_start(&y, err);
    if (st != AM_OK)
        return st;
    write_body(&y, ses, s, meta, t);
    return am_yaml_out_finish(&y, text, len, err);
}

am_status am_plan_write(const char *path, const am_session *ses, const am_search *s,
                        const am_plan_meta *meta, const am_trace *t, am_error *err)
{
    char *text;
    size_t len;
    am_status st = am_plan_text(ses, s, meta, t, &text, &len, err);
    if (st != AM_OK)
        return st;
    st = am_write_atomic_bytes(path, "plan file", text, len, err);
    free(text);
    return st;
}

static am_status plan_file_event(void *ctx, const am_event *e, am_error *err)
{
    FILE *out = ctx;
    if (e->kind != AM_EVENT_FINISHED)
        return AM_OK;
    const am_run_result *r = e->result;
    am_status st = am_plan_write(r->plan_path, r->ses, r->search, r->meta, r->trace, err);
    if (st == AM_OK)
        fprintf(out, "%s file: %s\n", r->meta->replay ? "trace" : "plan", r->plan_path);
    return st;
}

am_consumer am_plan_file_consumer(FILE *out)
{
    return (am_consumer){"plan file", plan_file_event, out};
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
