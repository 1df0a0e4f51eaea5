/* Searching and replaying: a run as stages (prepare, subscribe the outputs,
 * search, finish), the outputs as consumers of the run's events (events.h). */
#include "run.h"

#include <amplan/planner.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "broadcast.h"
#include "checkpoint.h"
#include "events.h"
#include "loader.h"
#include "macros.h"
#include "output_check.h"
#include "plan_file.h"
#include "progress_csv.h"
#include "report.h"
#include "search.h"
#include "simplify.h"
#include "terminal.h"
#include "tree.h"

#define AM_PLAN_CAP 4096

/* Expand a plan of search slots into inventory modules. */
static am_status expand(const am_search *s, const uint32_t *plan, size_t len, uint32_t **mods,
                        long **slot_of, size_t *n, am_error *err)
{
    size_t total = 0;
    for (size_t i = 0; i < len; i++)
        total += am_search_slot_expand(s, plan[i], NULL, 0);
    *mods = calloc(total ? total : 1, sizeof **mods);
    *slot_of = calloc(total ? total : 1, sizeof **slot_of);
    if (!*mods || !*slot_of)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    *n = 0;
    for (size_t i = 0; i < len; i++) {
        size_t k = am_search_slot_expand(s, plan[i], *mods + *n, total - *n);
        int macro = am_search_slot_macro(s, plan[i]) != NULL;
        for (size_t j = 0; j < k; j++)
            (*slot_of)[*n + j] = macro ? (long)plan[i] : -1;
        *n += k;
    }
    return AM_OK;
}

static const char *default_out(const am_session *ses, const char *suffix, char *buf, size_t size)
{
    snprintf(buf, size, "%s%s", ses->task->name, suffix);
    return buf;
}

/* The LCM broadcaster, or NULL with --no-lcm or when LCM cannot start: a
 * viewer is optional, so that is one warning and the run goes on. */
static am_broadcast *open_broadcast(const am_options *o, const char *doing)
{
    if (o->no_lcm)
        return NULL;
    am_broadcast *b = NULL;
    am_error e = {0};
    if (am_broadcast_open(o->lcm_url, o->lcm_prefix, o->lcm_rate, &b, &e) != AM_OK) {
        fprintf(stderr, "amplan: warning: %s; %s without broadcasting (--no-lcm: no LCM)\n",
                e.msg, doing);
        return NULL;
    }
    return b;
}

/* Say once if publishing stopped part way, then close. */
static void close_broadcast(am_broadcast *b)
{
    if (b && am_broadcast_failure(b))
        fprintf(stderr, "amplan: warning: LCM: %s\n", am_broadcast_failure(b));
    am_broadcast_free(b);
}

/* What the stages of a search run share; run_free frees what they made. */
typedef struct run {
    am_session *ses;
    const am_options *o;
    const am_planner_def *pd;
    am_search_config cfg;
    am_macro_lib lib;
    size_t dropped;
    /* The outputs, and the run's events they subscribe to. */
    am_events events;
    am_terminal term;
    am_broadcast *bc;
    am_progress_csv csv;
    am_checkpoint_writer ckpt;
    am_report_writer report;
    am_macro_learner learn;
    char *identity;
    am_checkpoint resume;
    /* The search and its plan. */
    am_search *s;
    void *planner;
    uint32_t *plan, *mods;
    long *slot_of;
    size_t len;
    am_status planner_st;
    am_error perr; /* the planner's word */
    uint64_t planner_evals;
    am_simplify_result simp;
    am_trace t;
    char path_buf[1024];
    const char *path;
} run;

/* --checkpoint and --resume: the run's identity, and the checkpoint read
 * back and checked against it, into cfg. */
static am_status setup_checkpoints(run *r, am_error *err)
{
    const am_options *o = r->o;
    if (!o->checkpoint && !o->resume)
        return AM_OK;
    const char *planner = r->ses->planner_plugin->header->name;
    if (!(am_planner_caps(r->ses->planner_plugin) & AM_PLANNER_CHECKPOINTS))
        return am_fail(err, AM_ERR_INPUT, "%s: planner '%s' cannot save or resume checkpoints",
                       o->resume ? "--resume" : "--checkpoint", planner);
    am_status st = am_checkpoint_identity(r->ses, r->cfg.seed, o->libraries, o->n_libraries,
                                          &r->identity, err);
    if (st == AM_OK && o->resume &&
        (st = am_checkpoint_read(o->resume, r->identity, &r->resume, err)) == AM_OK)
        r->cfg.resume = &r->resume;
    if (o->checkpoint)
        r->cfg.checkpoint_every = (uint64_t)o->checkpoint_every;
    return st;
}

/* Check every output and load the macro libraries, before a long search. */
static am_status prepare(run *r, am_error *err)
{
    const am_options *o = r->o;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    r->cfg.jobs = o->jobs > 0 ? (unsigned)o->jobs : cores > 0 ? (unsigned)cores : 1;
    r->cfg.seed = o->seed >= 0                ? (uint64_t)o->seed
                  : r->ses->task->seed >= 0 ? (uint64_t)r->ses->task->seed
                                              : 1;
    r->cfg.time_limit = o->time_limit;
    r->cfg.simplify_window = (size_t)o->simplify_window;
    r->cfg.simplify_budget = (uint64_t)o->simplify_budget;
    r->cfg.simplify_canonical = !o->no_canonical;
    r->cfg.simplify_off = o->no_simplify;
    r->path = o->out ? o->out : default_out(r->ses, ".plan.yaml", r->path_buf, sizeof r->path_buf);
    am_status st = am_outputs_check(r->ses, o, r->path, err);
    if (st == AM_OK && o->compare)
        st = am_report_check_compare(r->ses, o->compare, err);
    if (st == AM_OK)
        st = am_macro_lib_load(&r->lib, r->ses, o->libraries, o->n_libraries, err);
    r->cfg.n_macros = r->lib.n;
    r->cfg.macros = r->lib.macro;
    return st;
}

/* The outputs, in the order they hear each event: the terminal, LCM, the
 * progress CSV, the checkpoint file, the plan file, the report (after the
 * plan file it links to), the learned macros. */
static am_status subscribe(run *r, am_error *err)
{
    const am_options *o = r->o;
    am_status st = AM_OK;
    am_events *ev = &r->events;
    r->term.out = stdout;
    r->term.progress_line = !o->quiet && isatty(STDERR_FILENO);
    if (o->progress_csv && (st = am_progress_csv_open(&r->csv, o->progress_csv, err)) != AM_OK)
        return st;
    r->bc = open_broadcast(o, "planning");
    if ((st = setup_checkpoints(r, err)) != AM_OK)
        return st;
    r->ckpt = (am_checkpoint_writer){o->checkpoint, r->identity, r->term.progress_line, 0};
    r->report.dir = o->report;
    r->report.compare = o->compare;
    r->report.out = stdout;
    r->learn = (am_macro_learner){o->learn, stdout};
    am_consumer all[7];
    size_t n = 0;
    all[n++] = am_terminal_consumer(&r->term);
    if (r->bc)
        all[n++] = am_broadcast_consumer(r->bc);
    if (r->csv.f)
        all[n++] = am_progress_csv_consumer(&r->csv);
    if (o->checkpoint)
        all[n++] = am_checkpoint_consumer(&r->ckpt);
    all[n++] = am_plan_file_consumer(stdout);
    if (o->report)
        all[n++] = am_report_consumer(&r->report);
    if (o->learn)
        all[n++] = am_macro_learn_consumer(&r->learn);
    for (size_t i = 0; i < n && st == AM_OK; i++)
        st = am_events_add(ev, all[i], err);
    if (st != AM_OK)
        return st;
    r->cfg.events = ev;
    return AM_OK;
}

/* Build the search, say so (START), run the planner (STOPPED), simplify. */
static am_status search(run *r, am_error *err)
{
    const am_options *o = r->o;
    const char *name = r->pd->header.name;
    am_status st = am_search_new(r->ses, &r->cfg, &r->s, &r->dropped, err);
    if (st != AM_OK)
        return st;
    am_run_start start = {.ses = r->ses,
                          .planner = name,
                          .seed = r->cfg.seed,
                          .jobs = r->cfg.jobs,
                          .time_limit = r->cfg.time_limit,
                          .n_macros = r->lib.n - r->dropped,
                          .n_dropped = r->dropped,
                          .n_libraries = o->n_libraries,
                          .resumed_from = r->cfg.resume ? o->resume : NULL,
                          .resume_generation = r->resume.counters.generation,
                          .start_is_goal = am_search_start_is_goal(r->s)};
    am_event e = {.kind = AM_EVENT_START, .search = r->s, .start = &start};
    if ((st = am_events_emit(&r->events, &e, err)) != AM_OK)
        return st;

    am_host host = r->ses->robot_host;
    am_host_ctx hctx = {name, o->quiet};
    host.ctx = &hctx;
    host.sim = NULL;
    am_params pp = am_plugin_params(r->ses->planner_plugin);
    if ((st = r->pd->create(&host, &pp, &r->planner, &r->perr)) != AM_OK) {
        r->planner = NULL;
        return am_fail(err, AM_ERR_PLUGIN, "planner '%s' could not start: %s", name, r->perr.msg);
    }
    if (!(r->plan = calloc(AM_PLAN_CAP, sizeof *r->plan)))
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    r->planner_st = AM_OK;
    if (!start.start_is_goal)
        r->planner_st = r->pd->run(r->planner, am_search_table(), r->s, r->plan, AM_PLAN_CAP,
                                   &r->len, &r->perr);
    e = (am_event){.kind = AM_EVENT_STOPPED, .search = r->s};
    am_events_emit(&r->events, &e, err);
    if (r->planner_st != AM_OK && r->planner_st != AM_NO_PLAN)
        return am_fail(err, r->planner_st, "planner '%s' failed: %s", name, r->perr.msg);
    if (r->len > AM_PLAN_CAP)
        r->len = AM_PLAN_CAP;
    /* The planner's own count: the simplifier's evaluations come after. */
    r->planner_evals = am_search_evaluations(r->s);
    if (!o->no_simplify && r->planner_st == AM_OK)
        st = am_simplify_run(o, r->s, r->plan, &r->len, AM_PLAN_CAP, &r->simp, stdout, err);
    return st;
}

/* Trace the plan found and hand it to the outputs (FINISHED). */
static am_status finish(run *r, am_error *err)
{
    size_t n = 0;
    am_status st;
    if ((st = expand(r->s, r->plan, r->len, &r->mods, &r->slot_of, &n, err)) != AM_OK ||
        (st = am_search_trace(r->s, r->mods, r->slot_of, n, &r->t, err)) != AM_OK)
        return st;
    if (r->planner_st == AM_OK && !r->t.reached)
        return am_fail(err, AM_ERR_PLUGIN,
                       "planner '%s' says its plan reaches the goal, but replaying it does not",
                       r->pd->header.name);
    am_search *s = r->s;
    am_plan_meta meta = {0};
    meta.planner = r->pd->header.name;
    meta.seed = r->cfg.seed;
    meta.evaluations = am_search_evaluations(s);
    meta.generations = am_search_generations(s);
    meta.goal_generation = am_search_goal_generation(s);
    meta.goal_evaluations = am_search_goal_evaluations(s);
    meta.outcome = r->perr.msg[0] ? r->perr.msg : NULL;
    meta.simplify = r->simp.done || r->simp.why[0] ? &r->simp : NULL;
    meta.wall_s = am_search_elapsed(s);
    meta.goal_wall_s = am_search_goal_elapsed(s);
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0)
        meta.peak_rss_kib = ru.ru_maxrss; /* KiB on Linux */
    meta.jobs = r->cfg.jobs;
    meta.steps = am_search_steps(s);
    meta.cached_steps = am_search_cached_steps(s);
    am_run_result res = {.ses = r->ses,
                         .search = s,
                         .trace = &r->t,
                         .meta = &meta,
                         .plan_path = r->path,
                         .plan_slots = r->len,
                         .planner_evaluations = r->planner_evals,
                         .raw_length = r->simp.done ? r->simp.from : 0};
    am_event e = {.kind = AM_EVENT_FINISHED, .search = s, .result = &res};
    if ((st = am_events_emit(&r->events, &e, err)) != AM_OK)
        return st;
    if (!r->t.reached)
        return am_fail(err, AM_NO_PLAN,
                       "no plan reaching the goal was found; the best plan is in %s", r->path);
    return AM_OK;
}

/* Free what the stages made; a progress CSV that lost a row is an error
 * even if the last flush worked, and even for a run without a plan. */
static am_status run_free(run *r, am_status st, am_error *err)
{
    if (r->planner)
        r->pd->destroy(r->planner);
    am_trace_free(&r->t);
    free(r->plan);
    free(r->mods);
    free(r->slot_of);
    am_search_free(r->s);
    free(r->identity);
    am_checkpoint_free(&r->resume);
    am_macro_lib_free(&r->lib);
    am_report_writer_free(&r->report);
    am_events_free(&r->events);
    close_broadcast(r->bc);
    am_error cerr = {0};
    if (am_progress_csv_close(&r->csv, &cerr) != AM_OK && (st == AM_OK || st == AM_NO_PLAN)) {
        *err = cerr;
        st = cerr.code;
    }
    return st;
}

/* A search run: its stages, with extra consumers after the outputs. */
static am_status run_search(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                            size_t (*migrate)(void *ctx, uint64_t generation,
                                              const uint32_t *best, size_t best_len,
                                              uint32_t *in, size_t cap),
                            void *ctx, const am_consumer *extra, size_t n_extra, am_error *err)
{
    run *r = calloc(1, sizeof *r);
    if (!r)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    r->ses = ses;
    r->o = o;
    r->pd = (const am_planner_def *)ses->planner_plugin->header;
    r->cfg.stop = stop;
    r->cfg.migrate = migrate;
    r->cfg.migrate_ctx = ctx;
    am_events_init(&r->events);
    am_status st = prepare(r, err);
    if (st == AM_OK)
        st = subscribe(r, err);
    for (size_t i = 0; i < n_extra && st == AM_OK; i++)
        st = am_events_add(&r->events, extra[i], err);
    if (st == AM_OK)
        st = search(r, err);
    if (st == AM_OK)
        st = finish(r, err);
    st = run_free(r, st, err);
    free(r);
    return st;
}

am_status am_run_search(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                        am_error *err)
{
    return run_search(ses, o, stop, NULL, NULL, NULL, 0, err);
}

am_status am_run_search_island(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                               size_t (*migrate)(void *ctx, uint64_t generation,
                                                 const uint32_t *best, size_t best_len,
                                                 uint32_t *in, size_t cap),
                               void *ctx, am_error *err)
{
    return run_search(ses, o, stop, migrate, ctx, NULL, 0, err);
}

am_status am_run_search_with(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                             const am_consumer *extra, size_t n_extra, am_error *err)
{
    return run_search(ses, o, stop, NULL, NULL, extra, n_extra, err);
}

/* The reasons a state did not hold, with their figures: "angle 3.1 deg". */
static const char *dynamic_why(const am_dynamic_state *d, char *buf, size_t cap)
{
    size_t n = 0;
    buf[0] = '\0';
#define WHY(bit, ...)                                                                              \
    if ((d->fails & (bit)) && n < cap) {                                                           \
        n += (size_t)snprintf(buf + n, cap - n, "%s", n ? ", " : "");                            \
        if (n < cap)                                                                               \
            n += (size_t)snprintf(buf + n, cap - n, __VA_ARGS__);                                \
    }
    WHY(AM_SIM_FAIL_GRASP, "grasp %.1f mm", 1e3 * d->grasp_drift)
    WHY(AM_SIM_FAIL_SETTLE, "unsettled %.1f mm", 1e3 * d->settle_motion)
    WHY(AM_SIM_FAIL_PLACE, "place %.1f mm", 1e3 * d->place_error)
    WHY(AM_SIM_FAIL_ANGLE, "angle %.1f deg", d->angle_error * 180.0 / M_PI)
    WHY(AM_SIM_FAIL_SATURATE, "saturated %.2f s", d->saturated_time)
#undef WHY
    return buf;
}

/* --dynamic: replay the trace's states in the robot's dynamic world and
 * print quasi-static and dynamic peak torques side by side, with why a
 * state did not hold where the robot says (ABI 1.4's dynamic_replay_detail). */
static am_status print_dynamic(const am_session *ses, const am_trace *t, FILE *f,
                               am_dynamic_state **keep, am_error *err)
{
    const am_robot_def *d = ses->robot_def;
    const int detail = d->header.size >= offsetof(am_robot_def, dynamic_replay_detail) +
                                             sizeof d->dynamic_replay_detail &&
                       d->dynamic_replay_detail;
    size_t n = t->n_states;
    const void **states = calloc(n, sizeof *states);
    am_dynamic_state *ds = calloc(n, sizeof *ds);
    double *peak = calloc(n, sizeof *peak);
    int *held = calloc(n, sizeof *held);
    am_status st = AM_OK;
    if (!states || !ds || !peak || !held) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (size_t i = 0; i < n; i++)
        states[i] = t->states + i * t->state_size;
    am_error derr = {0};
    st = detail ? d->dynamic_replay_detail(ses->robot, states, n, ds, &derr)
                : d->dynamic_replay(ses->robot, states, n, peak, held, &derr);
    if (st != AM_OK) {
        st = am_fail(err, AM_ERR_PLUGIN, "robot '%s': the dynamic replay failed: %s",
                     d->header.name, derr.msg);
        goto out;
    }
    for (size_t i = 0; i < n; i++) {
        if (detail) {
            peak[i] = ds[i].peak;
            held[i] = ds[i].held;
        } else { /* no reasons: the verdict alone */
            ds[i].peak = peak[i];
            ds[i].held = held[i];
        }
    }
    fprintf(f, "\ndynamic replay (%s): peak joint torque per state, quasi-static vs dynamic\n",
            ses->sim_plugin ? ses->sim_plugin->header->name : "simulation");
    fprintf(f, " step  module  quasi-static   dynamic      difference  held%s\n",
            detail ? "  why not" : "");
    size_t lost = 0, by[5] = {0};
    double worst = 0;
    char why[128];
    for (size_t i = 0; i < n; i++) {
        double qs = i == 0 ? t->start.peak_torque : t->step[i - 1].step.peak_torque;
        double diff = qs > 0 ? 100.0 * (peak[i] - qs) / qs : 0;
        fprintf(f, "%5zu  %-6s  %8.3f N*m  %8.3f N*m  %+8.1f %%  %s%s%s\n", i,
                i == 0 ? "start" : ses->modules[t->step[i - 1].module].id, qs, peak[i], diff,
                held[i] ? "yes" : "NO", detail && !held[i] ? "   " : "",
                detail && !held[i] ? dynamic_why(&ds[i], why, sizeof why) : "");
        lost += !held[i];
        for (int k = 0; detail && k < 5; k++)
            by[k] += (ds[i].fails >> k) & 1u;
        if (fabs(diff) > fabs(worst))
            worst = diff;
    }
    fprintf(f, "dynamic replay: %zu states, largest difference %+.1f %%, %zu state%s not held\n",
            n, worst, lost, lost == 1 ? "" : "s");
    if (detail && lost)
        fprintf(f,
                "not held because: grasp %zu, unsettled %zu, place %zu, angle %zu, saturated %zu "
                "(a state may have several reasons)\n",
                by[0], by[1], by[2], by[3], by[4]);
    *keep = ds; /* the trace file records them */
    ds = NULL;
out:
    free(states);
    free(ds);
    free(peak);
    free(held);
    return st;
}

am_status am_run_replay(am_session *ses, const am_options *o, am_error *err)
{
    if (o->dynamic && !ses->robot_def->dynamic_replay)
        return am_fail(err, AM_ERR_INPUT, "--dynamic: robot '%s' offers no dynamic replay",
                       ses->robot_def->header.name);
    char out_buf[1024];
    am_status st = am_outputs_check(
        ses, o, o->out ? o->out : default_out(ses, ".replay.plan.yaml", out_buf, sizeof out_buf),
        err);
    if (st != AM_OK)
        return st;
    am_plan_in in;
    st = am_plan_read(o->replay, ses, &in, err);
    if (st != AM_OK)
        return st;
    am_search_config cfg = {0};
    cfg.jobs = 1;
    am_search *s = NULL;
    am_trace t = {0};
    am_broadcast *bc = NULL;
    am_dynamic_state *dyn = NULL;
    am_simplify_result simp = {0};
    am_events ev;
    am_events_init(&ev);
    am_report_writer report = {0};
    FILE *f = stdout;
    if ((st = am_search_new(ses, &cfg, &s, NULL, err)) != AM_OK ||
        (o->simplify && (st = am_simplify_replayed(o, s, in.module, &in.n, AM_PLAN_CAP, &simp, f, err)) != AM_OK) ||
        (st = am_search_trace(s, in.module, NULL, in.n, &t, err)) != AM_OK)
        goto out;
    fprintf(f, "replay of %s (%zu modules) on task '%s' (robot %s)\n", o->replay, in.n,
            ses->task->name, ses->robot_def->header.name);
    if (in.task[0] && strcmp(in.task, ses->task->name) != 0)
        fprintf(f, "note: the plan was made for task '%s'\n", in.task);
    am_terminal_trace(f, ses, s, &t);
    am_terminal_summary(f, ses, &t);
    if (t.n < in.n && !t.failed)
        fprintf(f, "the goal is reached at step %zu; the plan's %zu later modules are not run\n",
                t.n, in.n - t.n);
    if (o->dynamic && (st = print_dynamic(ses, &t, f, &dyn, err)) != AM_OK)
        goto out;
    fflush(f);
    if ((bc = open_broadcast(o, "replaying")) != NULL) {
        const double pace = o->lcm_rate_given ? o->lcm_rate : 0;
        if (pace > 0) {
            fprintf(f, "publishing the states on LCM at %g a second (--lcm-rate)\n", pace);
            fflush(f);
        }
        am_broadcast_replay(bc, ses, &t, pace);
        if (!am_broadcast_failure(bc))
            fprintf(f, "published %zu states on LCM\n", t.n_states);
    }
    char buf[1024];
    const char *path = o->out ? o->out : default_out(ses, ".replay.plan.yaml", buf, sizeof buf);
    am_plan_meta meta = {0};
    meta.replay = 1;
    meta.replayed_from = o->replay;
    meta.simplify = simp.done || simp.why[0] ? &simp : NULL;
    meta.wall_s = am_search_elapsed(s);
    meta.jobs = 1;
    meta.steps = am_search_steps(s);
    meta.dynamic = dyn;
    meta.n_dynamic = dyn ? t.n_states : 0;
    /* The outputs of a replay: the trace file, then the report. */
    report.dir = o->report;
    report.compare = o->compare;
    report.out = f;
    am_run_result res = {.ses = ses, .search = s, .trace = &t, .meta = &meta, .plan_path = path};
    am_event e = {.kind = AM_EVENT_FINISHED, .search = s, .result = &res};
    if ((st = am_events_add(&ev, am_plan_file_consumer(f), err)) != AM_OK ||
        (o->report && (st = am_events_add(&ev, am_report_consumer(&report), err)) != AM_OK) ||
        (st = am_events_emit(&ev, &e, err)) != AM_OK)
        goto out;
    st = t.reached ? AM_OK : AM_NO_PLAN;
    if (!t.reached)
        am_fail(err, AM_NO_PLAN, "the replayed plan does not reach the goal");
out:
    am_events_free(&ev);
    am_report_writer_free(&report);
    close_broadcast(bc);
    free(dyn);
    am_trace_free(&t);
    am_search_free(s);
    am_plan_in_free(&in);
    return st;
}
