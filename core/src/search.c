/* The search: slots, states, configuration filters, budget and progress. */
#include "search_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tree.h"

static double now_since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

/* ---- stages and terms ------------------------------------------------------ */

void am_search_acc_init(const am_search *s, void *robot, const void *rs, am_acc *acc)
{
    memset(acc, 0, sizeof *acc);
    am_progress p;
    s->def->progress(robot, rs, 0, &p);
    acc->body0 = p.body;
    acc->limbs0 = p.limbs;
    am_search_advance(s, robot, rs, acc);
}

void am_search_advance(const am_search *s, void *robot, const void *rs, am_acc *acc)
{
    while (acc->stage < s->n_stages) {
        am_progress p;
        s->def->progress(robot, rs, acc->stage, &p);
        if (!p.reached)
            return;
        acc->d_body_done += acc->body0 - p.body;
        acc->d_limbs_done += acc->limbs0 - p.limbs;
        if (++acc->stage == s->n_stages) {
            acc->goal = 1;
            return;
        }
        s->def->progress(robot, rs, acc->stage, &p);
        acc->body0 = p.body;
        acc->limbs0 = p.limbs;
    }
}

void am_search_add_step(const am_search *s, void *robot, const void *rs, const am_step *step,
                        am_acc *acc)
{
    acc->steps++;
    acc->power += step->power;
    acc->stability += step->stability;
    if (step->peak_torque > acc->peak)
        acc->peak = step->peak_torque;
    am_search_advance(s, robot, rs, acc);
}

/* A field of an ABI 1.6 robot descriptor, or NULL in an older one. */
#define AM_ROBOT_HOOK(d, field)                                                                \
    ((d)->header.size >= offsetof(am_robot_def, field) + sizeof(d)->field ? (d)->field : NULL)

am_status am_search_apply_slot(am_search *s, void *robot, uint32_t slot, unsigned char *a,
                               unsigned char *b, am_acc *acc, int *failed, am_error *err)
{
    uint32_t mods[AM_MACRO_MAX_LENGTH];
    size_t n = am_search_slot_expand(s, slot, mods, AM_MACRO_MAX_LENGTH);
    *failed = 0;
    if (n > AM_MACRO_MAX_LENGTH)
        return am_fail(err, AM_ERR_INTERNAL, "macro of %zu modules; at most %d", n,
                       AM_MACRO_MAX_LENGTH);
    uint64_t applied = 0;
    am_status st = AM_OK;
    /* The search never reads a failure's reason: the robot may skip it. */
    am_status (*apply)(void *, const void *, size_t, void *, am_step *) =
        AM_ROBOT_HOOK(s->def, apply_quiet);
    if (!apply)
        apply = s->def->apply;
    for (size_t k = 0; k < n && !acc->goal; k++) {
        am_step step;
        applied++;
        if ((st = apply(robot, a, mods[k], b, &step)) != AM_OK) {
            st = am_fail(err, AM_ERR_PLUGIN, "robot '%s' failed applying module %s",
                         s->def->header.name, s->ses->modules[mods[k]].id);
            break;
        }
        if (!step.ok) {
            *failed = 1;
            break;
        }
        memcpy(a, b, s->robot_size);
        am_search_add_step(s, robot, a, &step, acc);
    }
    atomic_fetch_add(&s->steps, applied);
    return st;
}

void am_search_terms(const am_search *s, void *robot, const void *rs, const am_acc *acc,
                     int failed, am_fitness_terms *t)
{
    memset(t, 0, sizeof *t);
    t->d_body = acc->d_body_done;
    t->d_limbs = acc->d_limbs_done;
    if (acc->stage < s->n_stages) {
        am_progress p;
        s->def->progress(robot, rs, acc->stage, &p);
        t->d_body += acc->body0 - p.body;
        t->d_limbs += acc->limbs0 - p.limbs;
    }
    t->power = acc->power;
    t->reached = acc->stage;
    t->length = (double)acc->steps;
    t->stability = acc->steps ? acc->stability / (double)acc->steps : 0;
    t->stage = acc->stage;
    t->n_stages = s->n_stages;
    t->failed = failed;
    t->goal = (int)acc->goal;
}

/* ---- the API table ------------------------------------------------------------ */

static size_t api_n_modules(am_search *s) { return s->n_slots; }

static void api_module_info(am_search *s, uint32_t slot, am_module_info *out)
{
    memset(out, 0, sizeof *out);
    if (slot >= s->n_slots)
        return;
    if (slot < s->n_primitive) {
        *out = s->ses->modules[s->slot_module[slot]];
        return;
    }
    const am_macro *m = s->slot_macro[slot - s->n_primitive];
    snprintf(out->id, sizeof out->id, "%s", m->id);
    snprintf(out->name, sizeof out->name, "%s", m->name);
}

static uint64_t api_seed(am_search *s) { return s->cfg.seed; }

static size_t api_state_size(am_search *s) { return s->state_size; }
static size_t api_key_size(am_search *s) { return s->key_size; }

static am_status api_start(am_search *s, void *state, am_error *err)
{
    (void)err;
    memcpy(state, s->start, s->state_size);
    return AM_OK;
}

/* A step and the largest peak torque of the states it passed through. */
am_status am_search_step_on(am_search *s, void *robot, unsigned char *a, unsigned char *b,
                            const void *state, uint32_t slot, void *next, int *ok, int *goal,
                            double *peak, am_error *err)
{
    *ok = 0;
    *goal = 0;
    *peak = 0;
    if (slot >= s->n_slots)
        return am_fail(err, AM_ERR_INTERNAL, "the planner asked for module %u of %zu", slot,
                       s->n_slots);
    memcpy(a, state, s->state_size);
    am_acc acc;
    memset(&acc, 0, sizeof acc);
    acc.stage = *am_search_stage_of(s, a);
    int failed = 0;
    am_status st = am_search_apply_slot(s, robot, slot, a, b, &acc, &failed, err);
    if (st == AM_OK && !failed) {
        memcpy(next, a, s->state_size);
        *am_search_stage_of(s, next) = acc.stage;
        *ok = 1;
        *goal = acc.stage >= s->n_stages;
        *peak = acc.peak;
    } else {
        memcpy(next, state, s->state_size);
    }
    return st;
}

am_status am_search_step_peak(am_search *s, const void *state, uint32_t slot, void *next,
                              int *ok, int *goal, double *peak, am_error *err)
{
    return am_search_step_on(s, s->robot[0], s->work_a, s->work_b, state, slot, next, ok, goal,
                             peak, err);
}

static am_status api_step(am_search *s, const void *state, uint32_t slot, void *next, int *ok,
                          int *goal, am_error *err)
{
    double peak;
    return am_search_step_peak(s, state, slot, next, ok, goal, &peak, err);
}

/* The robot's bound in inventory modules, in search modules: a macro
 * covers at most longest_macro of them. */
static double api_heuristic(am_search *s, const void *state)
{
    uint32_t stage = *am_search_stage_of(s, (void *)state);
    if (stage >= s->n_stages || !s->heuristic)
        return 0;
    double h = s->heuristic(s->robot[0], state, stage);
    if (!(h > 0)) /* also NaN: 0 is always a lower bound */
        return 0;
    if (s->longest_macro > 1)
        h = ceil(h / (double)s->longest_macro - 1e-9);
    return h;
}

static void api_key(am_search *s, const void *state, void *key)
{
    size_t rk = s->key_size - sizeof(uint32_t);
    s->def->state_key(s->robot[0], state, key);
    uint32_t stage = *am_search_stage_of(s, (void *)state);
    memcpy((unsigned char *)key + rk, &stage, sizeof stage);
}

size_t am_search_admitted(am_search *s, void *robot, uint8_t *keep, const void *state,
                          uint32_t *out)
{
    am_session *ses = s->ses;
    memcpy(keep, ses->keep, ses->n_modules);
    /* Without the statics when no configuration filter reads torques. */
    void (*describe)(void *, const void *, am_state_desc *) =
        AM_ROBOT_HOOK(s->def, describe_geometry);
    for (size_t f = 0; f < ses->n_filters && describe; f++) {
        const am_filter_def *fd = ses->filter_def[f];
        if (fd->stage == AM_FILTER_CONFIG && !(am_filter_reads(fd) & AM_FILTER_READS_GEOMETRY))
            describe = NULL;
    }
    if (!describe)
        describe = s->def->describe;
    am_state_desc desc;
    describe(robot, state, &desc);
    am_robot_view view = {s->def, robot, ses->start};
    for (size_t f = 0; f < ses->n_filters; f++)
        if (ses->filter_def[f]->stage == AM_FILTER_CONFIG)
            ses->filter_def[f]->configure(ses->filter[f], &view, state, &desc, keep);
    size_t n = 0;
    for (uint32_t slot = 0; slot < s->n_slots; slot++) {
        uint32_t first;
        am_search_slot_expand(s, slot, &first, 1);
        if (keep[first])
            out[n++] = slot;
    }
    return n;
}

static size_t api_admitted(am_search *s, const void *state, uint32_t *out)
{
    return am_search_admitted(s, s->robot[0], s->work_keep, state, out);
}

static void api_report(am_search *s, const am_progress_report *r)
{
    s->generations = r->generation;
    if (r->best_eval.reached && !s->goal_generation) {
        s->goal_generation = r->generation ? r->generation : 1;
        s->goal_evaluations = am_search_evaluations(s);
        s->goal_s = am_search_elapsed(s);
    }
    am_events_report(s->cfg.events, s, r); /* the outputs: terminal, LCM, CSV, report */
}

static int api_should_stop(am_search *s)
{
    if (s->cfg.stop && *s->cfg.stop)
        s->interrupted = 1;
    if (s->cfg.time_limit > 0 && am_search_elapsed(s) >= s->cfg.time_limit)
        s->timed_out = 1;
    return s->interrupted || s->timed_out;
}

static uint64_t api_evaluations(am_search *s) { return am_search_evaluations(s); }

/* ---- checkpoints (a CHECKPOINT event; checkpoint.h writes it) ---- */

static int api_checkpoint_due(am_search *s, uint64_t generation)
{
    return s->cfg.checkpoint_every && generation % s->cfg.checkpoint_every == 0;
}

static am_status api_checkpoint(am_search *s, uint64_t generation, const void *blob, size_t size,
                                am_error *err)
{
    (void)err;
    am_search_counters c = {generation, am_search_evaluations(s), s->generations,
                            s->goal_generation, s->goal_evaluations};
    am_events_checkpoint(s->cfg.events, s, &c, blob, size);
    return AM_OK;
}

static const void *api_resume_blob(am_search *s, size_t *size)
{
    *size = s->cfg.resume ? s->cfg.resume->size : 0;
    return s->cfg.resume ? s->cfg.resume->blob : NULL;
}

static size_t api_migrate(am_search *s, uint64_t generation, const uint32_t *best,
                          size_t best_len, uint32_t *in, size_t cap)
{
    if (!s->cfg.migrate)
        return 0;
    return s->cfg.migrate(s->cfg.migrate_ctx, generation, best, best_len, in, cap);
}

static const am_search_api table = {
    sizeof(am_search_api), api_n_modules, api_module_info, api_seed, am_search_evaluate,
    api_state_size,        api_key_size,  api_start,       api_step, api_key,
    api_admitted,          api_report,    api_should_stop, api_evaluations,
    am_search_state_after, api_checkpoint_due, api_checkpoint, api_resume_blob,
    api_heuristic,         am_search_step_peak, api_migrate,
    /* ABI 1.6 */
    am_search_grow,        am_search_api_simplify,
};

const am_search_api *am_search_table(void) { return &table; }

/* ---- building ---------------------------------------------------------------- */

am_status am_search_new(am_session *ses, const am_search_config *cfg, am_search **out,
                        size_t *n_dropped, am_error *err)
{
    *out = NULL;
    if (n_dropped)
        *n_dropped = 0;
    am_search *s = calloc(1, sizeof *s);
    if (!s)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    *out = s;
    clock_gettime(CLOCK_MONOTONIC, &s->t0);
    s->ses = ses;
    s->cfg = *cfg;
    /* A resumed run counts on from where its checkpoint was taken, so its
     * plan file says what an uninterrupted run's says. */
    if (cfg->resume) {
        atomic_store(&s->evaluations, cfg->resume->counters.evaluations);
        s->generations = cfg->resume->counters.generations;
        s->goal_generation = cfg->resume->counters.goal_generation;
        s->goal_evaluations = cfg->resume->counters.goal_evaluations;
    }
    s->def = ses->robot_def;
    s->jobs = cfg->jobs ? cfg->jobs : 1;
    s->robot_size = s->def->state_size(ses->robot);
    /* The stage index sits after the robot's bytes, 4-byte aligned. */
    s->state_size = (s->robot_size + 3) / 4 * 4 + sizeof(uint32_t);
    s->key_size = s->def->key_size(ses->robot) + sizeof(uint32_t);
    s->n_stages = s->def->n_stages(ses->robot);
    /* ABI 1.3's hook; a shorter (older) descriptor ends before it. */
    if (s->def->header.size >= offsetof(am_robot_def, heuristic) + sizeof s->def->heuristic)
        s->heuristic = s->def->heuristic;
    s->longest_macro = 1;

    s->robot = calloc(s->jobs, sizeof *s->robot);
    s->slot_module = calloc(ses->n_modules + 1, sizeof *s->slot_module);
    s->module_slot = calloc(ses->n_modules + 1, sizeof *s->module_slot);
    s->slot_macro = calloc(cfg->n_macros + 1, sizeof *s->slot_macro);
    s->start = calloc(1, s->state_size);
    s->work_a = calloc(1, s->state_size);
    s->work_b = calloc(1, s->state_size);
    s->work_keep = calloc(ses->n_modules + 1, 1);
    if (!s->robot || !s->slot_module || !s->module_slot || !s->slot_macro || !s->start ||
        !s->work_a || !s->work_b || !s->work_keep)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    s->robot[0] = ses->robot;
    for (unsigned j = 1; j < s->jobs; j++) {
        am_status st = am_session_robot_create(ses, &s->robot[j], err);
        if (st != AM_OK)
            return st;
    }
    for (size_t m = 0; m < ses->n_modules; m++) {
        s->module_slot[m] = -1;
        if (ses->keep[m]) {
            s->module_slot[m] = (long)s->n_primitive;
            s->slot_module[s->n_primitive++] = (uint32_t)m;
        }
    }
    s->n_slots = s->n_primitive;
    for (size_t i = 0; i < cfg->n_macros; i++) {
        const am_macro *m = &cfg->macros[i];
        int ok = m->n > 0 && m->n <= AM_MACRO_MAX_LENGTH;
        for (size_t k = 0; k < m->n && ok; k++)
            ok = m->module[k] < ses->n_modules && ses->keep[m->module[k]];
        if (ok) {
            s->slot_macro[s->n_slots++ - s->n_primitive] = m;
            if (m->n > s->longest_macro)
                s->longest_macro = m->n;
        }
        else if (n_dropped)
            (*n_dropped)++;
    }

    memcpy(s->start, ses->start, s->robot_size);
    am_search_acc_init(s, ses->robot, ses->start, &s->start_acc);
    *am_search_stage_of(s, s->start) = s->start_acc.stage;

    s->fitness_def = (const am_fitness_def *)ses->fitness_plugin->header;
    s->fitness_host_ctx.plugin = s->fitness_def->header.name;
    s->fitness_host = ses->robot_host;
    s->fitness_host.ctx = &s->fitness_host_ctx;
    s->fitness_host.sim = NULL;
    am_params fp = am_plugin_params(ses->fitness_plugin);
    am_error cerr = {0};
    am_status st = s->fitness_def->create(&s->fitness_host, &fp, &s->fitness, &cerr);
    if (st != AM_OK) {
        s->fitness = NULL;
        return am_fail(err, AM_ERR_PLUGIN, "fitness plugin '%s' could not start: %s",
                       s->fitness_def->header.name, cerr.msg);
    }
    return am_eval_init(s, err);
}

void am_search_free(am_search *s)
{
    if (!s)
        return;
    if (s->fitness)
        s->fitness_def->destroy(s->fitness);
    /* The threads first: they use the robots. */
    am_eval_free(s);
    if (s->robot)
        for (unsigned j = 1; j < s->jobs; j++)
            if (s->robot[j])
                s->def->destroy(s->robot[j]);
    free(s->simplified);
    free(s->robot);
    free(s->slot_module);
    free(s->module_slot);
    free(s->slot_macro);
    free(s->start);
    free(s->work_a);
    free(s->work_b);
    free(s->work_keep);
    free(s);
}

/* ---- slots and figures ----------------------------------------------------------- */

size_t am_search_n_primitive(const am_search *s) { return s->n_primitive; }

uint32_t am_search_slot_module(const am_search *s, uint32_t slot)
{
    return s->slot_module[slot];
}

long am_search_module_slot(const am_search *s, uint32_t module)
{
    return module < s->ses->n_modules ? s->module_slot[module] : -1;
}

size_t am_search_slot_expand(const am_search *s, uint32_t slot, uint32_t *out, size_t cap)
{
    if (slot < s->n_primitive) {
        if (cap)
            out[0] = s->slot_module[slot];
        return 1;
    }
    const am_macro *m = s->slot_macro[slot - s->n_primitive];
    size_t k = m->n < cap ? m->n : cap;
    if (k) /* out may be NULL when only counting */
        memcpy(out, m->module, k * sizeof *out);
    return m->n;
}

const am_macro *am_search_slot_macro(const am_search *s, uint32_t slot)
{
    return slot >= s->n_primitive && slot < s->n_slots ? s->slot_macro[slot - s->n_primitive]
                                                       : NULL;
}

uint64_t am_search_evaluations(const am_search *s)
{
    return atomic_load(&((am_search *)s)->evaluations);
}
uint64_t am_search_steps(const am_search *s) { return atomic_load(&((am_search *)s)->steps); }
uint64_t am_search_cached_steps(const am_search *s)
{
    return atomic_load(&((am_search *)s)->cached_steps);
}
uint64_t am_search_generations(const am_search *s) { return s->generations; }
uint64_t am_search_goal_generation(const am_search *s) { return s->goal_generation; }
double am_search_goal_elapsed(const am_search *s) { return s->goal_s; }
int am_search_start_is_goal(const am_search *s) { return (int)s->start_acc.goal; }
uint64_t am_search_goal_evaluations(const am_search *s) { return s->goal_evaluations; }
double am_search_elapsed(const am_search *s) { return now_since(&s->t0); }
int am_search_interrupted(const am_search *s) { return s->interrupted; }
int am_search_timed_out(const am_search *s) { return s->timed_out; }

/* ---- traces ---------------------------------------------------------------------- */

am_status am_search_trace(am_search *s, const uint32_t *modules, const long *slot_of, size_t n,
                          am_trace *t, am_error *err)
{
    memset(t, 0, sizeof *t);
    void *robot = s->robot[0];
    t->step = calloc(n ? n : 1, sizeof *t->step);
    t->states = malloc((n + 1) * s->robot_size);
    t->state_size = s->robot_size;
    unsigned char *a = malloc(s->robot_size), *b = malloc(s->robot_size);
    if (!t->step || !t->states || !a || !b) {
        free(a);
        free(b);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    memcpy(a, s->ses->start, s->robot_size);
    s->def->describe(robot, a, &t->start);
    memcpy(t->states, a, s->robot_size);
    t->n_states = 1;
    am_acc acc = s->start_acc;
    am_status st = AM_OK;
    for (size_t i = 0; i < n && !acc.goal; i++) {
        am_trace_step *ts = &t->step[t->n++];
        ts->module = modules[i];
        ts->macro = slot_of ? slot_of[i] : -1;
        if (modules[i] >= s->ses->n_modules) {
            st = am_fail(err, AM_ERR_INTERNAL, "module %u of %zu", modules[i], s->ses->n_modules);
            break;
        }
        if ((st = s->def->apply(robot, a, modules[i], b, &ts->step)) != AM_OK) {
            st = am_fail(err, AM_ERR_PLUGIN, "robot '%s' failed applying module %s",
                         s->def->header.name, s->ses->modules[modules[i]].id);
            break;
        }
        if (!ts->step.ok) {
            t->failed = 1;
            s->def->describe(robot, a, &ts->desc);
            ts->stage = acc.stage;
            break;
        }
        memcpy(a, b, s->robot_size);
        memcpy(t->states + t->n_states++ * s->robot_size, a, s->robot_size);
        am_search_add_step(s, robot, a, &ts->step, &acc);
        s->def->describe(robot, a, &ts->desc);
        ts->stage = acc.stage;
    }
    if (st == AM_OK) {
        t->reached = (int)acc.goal;
        am_search_terms(s, robot, a, &acc, t->failed, &t->terms);
        t->fitness = s->fitness_def->score(s->fitness, &t->terms);
        t->peak_torque = acc.peak;
        t->power = acc.power;
    }
    free(a);
    free(b);
    return st;
}

void am_trace_free(am_trace *t)
{
    if (!t)
        return;
    free(t->step);
    free(t->states);
    memset(t, 0, sizeof *t);
}
