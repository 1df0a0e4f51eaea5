/* Searching and replaying: the planner run, the plan table and summary. */
#include "run.h"

#include <amplan/planner.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "broadcast.h"
#include "checkpoint.h"
#include "loader.h"
#include "macros.h"
#include "output_check.h"
#include "plan_file.h"
#include "report.h"
#include "robot_words.h"
#include "search.h"
#include "simplify.h"
#include "tree.h"

#define AM_PLAN_CAP 4096

/* A torque in the task's unit (the paper's tasks say oz-in), and N*m. */
static void torque(FILE *f, const am_session *ses, double nm)
{
    const am_units *u = &ses->task->units;
    const char *name = u->name[AM_Q_TORQUE];
    if (name && strcmp(name, "N*m") != 0 && u->factor[AM_Q_TORQUE] > 0)
        fprintf(f, "%.0f %s (%.3f N*m)", nm / u->factor[AM_Q_TORQUE], name, nm);
    else
        fprintf(f, "%.3f N*m", nm);
}

static void print_filters(const am_session *ses, FILE *f)
{
    fprintf(f, "inventory: %zu modules for task '%s' (robot %s)\n", ses->n_modules,
            ses->task->name, ses->robot_def->header.name);
    fprintf(f, "  task filter %-10s removes %3zu, leaves %zu\n", "exclude",
            ses->n_modules - ses->kept_after_excludes, ses->kept_after_excludes);
    size_t before = ses->kept_after_excludes;
    for (size_t i = 0; i < ses->n_filters; i++)
        if (ses->filter_def[i]->stage == AM_FILTER_TASK) {
            fprintf(f, "  task filter %-10s removes %3zu, leaves %zu\n",
                    ses->filter_def[i]->header.name, before - ses->kept_after[i],
                    ses->kept_after[i]);
            before = ses->kept_after[i];
        }
    fprintf(f, "  configuration filters (per state):");
    int any = 0;
    for (size_t i = 0; i < ses->n_filters; i++)
        if (ses->filter_def[i]->stage == AM_FILTER_CONFIG) {
            fprintf(f, " %s", ses->filter_def[i]->header.name);
            any = 1;
        }
    fprintf(f, "%s\n", any ? "" : " none");
}

/* The plan table; its torque column only for a robot that reports torques
 * (robot_words.h). */
static void print_trace(const am_session *ses, const am_search *s, const am_trace *t, FILE *f)
{
    am_words w;
    am_robot_words(ses->robot_def, &w);
    fprintf(f, "\n step  module  name%s\n",
            w.torques ? "                              peak torque" : "");
    for (size_t i = 0; i < t->n; i++) {
        const am_trace_step *ts = &t->step[i];
        const am_module_info *mi = &ses->modules[ts->module];
        const am_macro *mac = ts->macro >= 0 ? am_search_slot_macro(s, (uint32_t)ts->macro) : NULL;
        int more = w.torques || !ts->step.ok || mac; /* a column after the name */
        fprintf(f, more ? "%5zu  %-6s  %-32s  " : "%5zu  %-6s  %s", i + 1, mi->id, mi->name);
        if (!ts->step.ok)
            fprintf(f, "FAILS: %s", ts->step.reason);
        else if (w.torques)
            torque(f, ses, ts->step.peak_torque);
        if (mac)
            fprintf(f, "%s[%s]", w.torques || !ts->step.ok ? "  " : "", mac->id);
        fputc('\n', f);
    }
}

static void print_summary(const am_session *ses, const am_trace *t, FILE *f)
{
    size_t length = t->failed ? t->n - 1 : t->n;
    fprintf(f, "\n%s: %zu module%s", t->reached ? "plan reaches the goal" : "plan does not reach the goal",
            length, length == 1 ? "" : "s");
    if (t->terms.n_stages > 1)
        fprintf(f, ", %zu of %zu stages reached", t->terms.stage, t->terms.n_stages);
    if (t->failed)
        fprintf(f, "; step %zu (%s) fails: %s", t->n, ses->modules[t->step[t->n - 1].module].id,
                t->step[t->n - 1].step.reason);
    if (am_robot_torques(ses->robot_def)) {
        fprintf(f, "\npeak joint torque: ");
        torque(f, ses, t->peak_torque);
        fprintf(f, "; ");
    } else {
        fputc('\n', f);
    }
    fprintf(f, "power: %.2f W*step; fitness: %.6g\n", t->power, t->fitness);
}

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

/* The mean number of modules the configuration filters admit in the
 * states a trace passes through (0 if it has none). */
static double mean_admitted(am_search *s, const am_trace *t)
{
    const am_search_api *api = am_search_table();
    size_t ss = api->state_size(s);
    uint32_t *adm = malloc(api->n_modules(s) * sizeof *adm + 1);
    unsigned char *state = calloc(1, ss);
    double sum = 0;
    size_t n = t->n_states;
    if (adm && state)
        for (size_t i = 0; i < n; i++) {
            memcpy(state, t->states + i * t->state_size, t->state_size);
            sum += (double)api->admitted(s, state, adm);
        }
    free(adm);
    free(state);
    return n && sum > 0 ? sum / (double)n : 0;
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

/* --checkpoint and --resume: the run's identity, and the checkpoint read
 * back and checked against it, into cfg. */
static am_status setup_checkpoints(const am_session *ses, const am_options *o,
                                   am_search_config *cfg, char **identity, am_checkpoint *resume,
                                   am_error *err)
{
    if (!o->checkpoint && !o->resume)
        return AM_OK;
    const char *planner = ses->planner_plugin->header->name;
    if (!(am_planner_caps(ses->planner_plugin) & AM_PLANNER_CHECKPOINTS))
        return am_fail(err, AM_ERR_INPUT, "%s: planner '%s' cannot save or resume checkpoints",
                       o->resume ? "--resume" : "--checkpoint", planner);
    am_status st = am_checkpoint_identity(ses, cfg->seed, o->libraries, o->n_libraries,
                                          identity, err);
    if (st == AM_OK && o->resume && (st = am_checkpoint_read(o->resume, *identity, resume, err)) == AM_OK)
        cfg->resume = resume;
    cfg->checkpoint_path = o->checkpoint;
    cfg->checkpoint_every = (uint64_t)o->checkpoint_every;
    cfg->checkpoint_identity = *identity;
    return st;
}

/* --report: write it and say where. */
static am_status report(const am_options *o, am_session *ses, am_search *s, const am_trace *t,
                        const am_plan_meta *meta, const am_fitness_log *log, const char *path,
                        FILE *f, am_error *err)
{
    if (!o->report)
        return AM_OK;
    am_report_in in = {ses, s, t, meta, log, path, o->compare};
    am_status st = am_report_write(o->report, &in, err);
    if (st == AM_OK)
        fprintf(f, "report: %s/index.html\n", o->report);
    else if (st == AM_ERR_IO) { /* say what did succeed */
        char why[AM_ERROR_MSG_MAX];
        snprintf(why, sizeof why, "%s", err->msg);
        am_fail(err, st, "%s; the plan file %s was written, and %s keeps its earlier report",
                why, path, o->report);
    }
    return st;
}

am_status am_run_search(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                        am_error *err)
{
    return am_run_search_island(ses, o, stop, NULL, NULL, err);
}

am_status am_run_search_island(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                               size_t (*migrate)(void *ctx, uint64_t generation,
                                                 const uint32_t *best, size_t best_len,
                                                 uint32_t *in, size_t cap),
                               void *ctx, am_error *err)
{
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    am_search_config cfg = {0};
    cfg.migrate = migrate;
    cfg.migrate_ctx = ctx;
    cfg.jobs = o->jobs > 0 ? (unsigned)o->jobs : cores > 0 ? (unsigned)cores : 1;
    cfg.seed = o->seed >= 0 ? (uint64_t)o->seed : ses->task->seed >= 0 ? (uint64_t)ses->task->seed : 1;
    cfg.time_limit = o->time_limit;
    cfg.stop = stop;
    cfg.show_progress = !o->quiet && isatty(STDERR_FILENO);

    char out_buf[1024]; /* every output checked before the search, not after */
    am_status cst = am_outputs_check(
        ses, o, o->out ? o->out : default_out(ses, ".plan.yaml", out_buf, sizeof out_buf), err);
    if (cst != AM_OK)
        return cst;
    if (o->compare) {
        am_status st = am_report_check_compare(ses, o->compare, err);
        if (st != AM_OK)
            return st;
    }
    am_macro_lib lib;
    am_status st = am_macro_lib_load(&lib, ses, o->libraries, o->n_libraries, err);
    if (st != AM_OK)
        return st;
    if (o->progress_csv) {
        if (!(cfg.progress_csv = fopen(o->progress_csv, "w"))) {
            am_macro_lib_free(&lib);
            return am_fail(err, AM_ERR_IO, "%s: cannot write the progress CSV: %s",
                           o->progress_csv, strerror(errno));
        }
        fprintf(cfg.progress_csv,
                "generation,evaluations,best,mean,worst,best_length,best_reached,elapsed_s\n");
    }
    am_broadcast *bc = open_broadcast(o, "planning");
    if (bc) {
        cfg.on_report = am_broadcast_report;
        cfg.on_report_ctx = bc;
    }
    /* The report's fitness curve records every progress report first. */
    am_fitness_log log = {0};
    if (o->report) {
        log.next = cfg.on_report;
        log.next_ctx = cfg.on_report_ctx;
        cfg.on_report = am_fitness_log_add;
        cfg.on_report_ctx = &log;
    }
    cfg.n_macros = lib.n;
    cfg.macros = lib.macro;

    am_search *s = NULL;
    size_t dropped = 0;
    uint32_t *plan = NULL, *mods = NULL;
    long *slot_of = NULL;
    void *planner = NULL;
    am_trace t = {0};
    const am_planner_def *pd = (const am_planner_def *)ses->planner_plugin->header;
    char *identity = NULL;
    am_checkpoint resume = {0};
    if ((st = setup_checkpoints(ses, o, &cfg, &identity, &resume, err)) != AM_OK ||
        (st = am_search_new(ses, &cfg, &s, &dropped, err)) != AM_OK)
        goto out;
    if (bc)
        am_broadcast_bind(bc, ses, s, pd->header.name);

    FILE *f = stdout;
    print_filters(ses, f);
    if (lib.n)
        fprintf(f, "  macro modules: %zu from %zu librar%s%s\n", lib.n - dropped,
                o->n_libraries, o->n_libraries == 1 ? "y" : "ies",
                dropped ? " (some dropped: they use modules this task removes)" : "");
    fprintf(f, "planner %s, fitness %s, seed %llu, %u evaluation thread%s\n",
            pd->header.name, ses->fitness_plugin->header->name, (unsigned long long)cfg.seed,
            cfg.jobs, cfg.jobs == 1 ? "" : "s");
    if (cfg.resume)
        fprintf(f, "resuming %s from generation %llu\n", o->resume,
                (unsigned long long)resume.counters.generation);
    fflush(f);
    am_broadcast_start(bc, cfg.seed, cfg.jobs, lib.n - dropped);

    am_host host = ses->robot_host;
    am_host_ctx hctx = {pd->header.name, o->quiet};
    host.ctx = &hctx;
    host.sim = NULL;
    am_params pp = am_plugin_params(ses->planner_plugin);
    am_error perr = {0};
    if ((st = pd->create(&host, &pp, &planner, &perr)) != AM_OK) {
        planner = NULL;
        st = am_fail(err, AM_ERR_PLUGIN, "planner '%s' could not start: %s", pd->header.name,
                     perr.msg);
        goto out;
    }
    plan = calloc(AM_PLAN_CAP, sizeof *plan);
    if (!plan) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    size_t len = 0;
    am_status pst = AM_OK;
    if (am_search_start_is_goal(s))
        fprintf(f, "the start state already reaches the goal: the plan is empty\n");
    else
        pst = pd->run(planner, am_search_table(), s, plan, AM_PLAN_CAP, &len, &perr);
    if (cfg.show_progress)
        fputc('\n', stderr);
    if (pst != AM_OK && pst != AM_NO_PLAN) {
        st = am_fail(err, pst, "planner '%s' failed: %s", pd->header.name, perr.msg);
        goto out;
    }
    if (len > AM_PLAN_CAP)
        len = AM_PLAN_CAP;
    /* The planner's own count: the simplifier's evaluations come after. */
    const uint64_t planner_evals = am_search_evaluations(s);
    am_simplify_result simp = {0};
    if (!o->no_simplify && pst == AM_OK && (st = am_simplify_run(o, s, plan, &len, AM_PLAN_CAP, &simp, f, err)) != AM_OK)
        goto out;
    size_t n = 0;
    if ((st = expand(s, plan, len, &mods, &slot_of, &n, err)) != AM_OK ||
        (st = am_search_trace(s, mods, slot_of, n, &t, err)) != AM_OK)
        goto out;
    if (pst == AM_OK && !t.reached) {
        st = am_fail(err, AM_ERR_PLUGIN,
                     "planner '%s' says its plan reaches the goal, but replaying it does not",
                     pd->header.name);
        goto out;
    }

    print_trace(ses, s, &t, f);
    print_summary(ses, &t, f);
    am_broadcast_end(bc, &t, simp.done ? simp.from : 0);
    double wall = am_search_elapsed(s);
    uint64_t evals = am_search_evaluations(s);
    const char *why_stopped =
        am_search_interrupted(s) ? "; interrupted" : am_search_timed_out(s) ? "; time limit" : "";
    if (planner_evals > 0) {
        fprintf(f, "search: %llu evaluations, %llu generations, %.2f s (%.0f evaluations/s); "
                   "%llu robot steps simulated, %llu reused from the cache%s\n",
                (unsigned long long)evals, (unsigned long long)am_search_generations(s), wall,
                wall > 0 ? (double)evals / wall : 0.0, (unsigned long long)am_search_steps(s),
                (unsigned long long)am_search_cached_steps(s), why_stopped);
        if (am_search_goal_generation(s))
            fprintf(f, "goal first reached: generation %llu, after %llu evaluations\n",
                    (unsigned long long)am_search_goal_generation(s),
                    (unsigned long long)am_search_goal_evaluations(s));
    } else {
        /* A planner that steps states (bfs) evaluates no plans and has no
         * generations: its progress counter is the depth searched (the
         * simplifier's few evaluations of the plan found do not count). */
        fprintf(f, "search: %llu robot steps simulated, %.2f s (%.0f steps/s), depth %llu%s\n",
                (unsigned long long)am_search_steps(s), wall,
                wall > 0 ? (double)am_search_steps(s) / wall : 0.0,
                (unsigned long long)am_search_generations(s), why_stopped);
        if (am_search_goal_generation(s))
            fprintf(f, "goal first reached: at depth %llu\n",
                    (unsigned long long)am_search_goal_generation(s));
    }
    if (perr.msg[0])
        fprintf(f, "planner: %s\n", perr.msg);
    size_t kept = am_search_n_primitive(s);
    if (len > 0 && kept > 1) {
        fprintf(f, "search space for this plan: D = N^m = %zu^%zu = 10^%.1f", kept, len,
                (double)len * log10((double)kept));
        double mean = mean_admitted(s, &t);
        if (mean > 0)
            fprintf(f, "; the configuration filters admit %.1f modules per state along it "
                       "(mean), so N^m = 10^%.1f",
                    mean, (double)len * log10(mean));
        fputc('\n', f);
    }

    char buf[1024];
    const char *path = o->out ? o->out : default_out(ses, ".plan.yaml", buf, sizeof buf);
    am_plan_meta meta = {0};
    meta.planner = pd->header.name;
    meta.seed = cfg.seed;
    meta.evaluations = evals;
    meta.generations = am_search_generations(s);
    meta.goal_generation = am_search_goal_generation(s);
    meta.goal_evaluations = am_search_goal_evaluations(s);
    meta.outcome = perr.msg[0] ? perr.msg : NULL;
    meta.simplify = simp.done || simp.why[0] ? &simp : NULL;
    meta.wall_s = wall;
    meta.goal_wall_s = am_search_goal_elapsed(s);
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0)
        meta.peak_rss_kib = ru.ru_maxrss; /* KiB on Linux */
    meta.jobs = cfg.jobs;
    meta.steps = am_search_steps(s);
    meta.cached_steps = am_search_cached_steps(s);
    if ((st = am_plan_write(path, ses, s, &meta, &t, err)) != AM_OK)
        goto out;
    fprintf(f, "plan file: %s\n", path);
    if ((st = report(o, ses, s, &t, &meta, &log, path, f, err)) != AM_OK)
        goto out;
    if (o->learn) {
        size_t added = 0;
        if ((st = am_macro_learn(o->learn, ses, mods, t.failed ? t.n - 1 : t.n, &added, err)) !=
            AM_OK)
            goto out;
        fprintf(f, "learned: %zu macro module%s appended to %s\n", added, added == 1 ? "" : "s",
                o->learn);
    }
    st = t.reached ? AM_OK : AM_NO_PLAN;
    if (!t.reached)
        am_fail(err, AM_NO_PLAN, "no plan reaching the goal was found; the best plan is in %s",
                path);
out:
    if (planner)
        pd->destroy(planner);
    am_trace_free(&t);
    free(plan);
    free(mods);
    free(slot_of);
    am_search_free(s);
    free(identity);
    am_checkpoint_free(&resume);
    am_macro_lib_free(&lib);
    am_fitness_log_free(&log);
    close_broadcast(bc);
    /* A row lost part way (a full disk) is an error even if the last flush
     * worked, and even for a run without a plan. */
    if (cfg.progress_csv && (ferror(cfg.progress_csv) | (fclose(cfg.progress_csv) != 0)) &&
        (st == AM_OK || st == AM_NO_PLAN))
        st = am_fail(err, AM_ERR_IO, "%s: cannot write the progress CSV in full: rows were lost",
                     o->progress_csv);
    return st;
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
    FILE *f = stdout;
    if ((st = am_search_new(ses, &cfg, &s, NULL, err)) != AM_OK ||
        (o->simplify && (st = am_simplify_replayed(o, s, in.module, &in.n, AM_PLAN_CAP, &simp, f, err)) != AM_OK) ||
        (st = am_search_trace(s, in.module, NULL, in.n, &t, err)) != AM_OK)
        goto out;
    fprintf(f, "replay of %s (%zu modules) on task '%s' (robot %s)\n", o->replay, in.n,
            ses->task->name, ses->robot_def->header.name);
    if (in.task[0] && strcmp(in.task, ses->task->name) != 0)
        fprintf(f, "note: the plan was made for task '%s'\n", in.task);
    print_trace(ses, s, &t, f);
    print_summary(ses, &t, f);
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
    if ((st = am_plan_write(path, ses, s, &meta, &t, err)) != AM_OK)
        goto out;
    fprintf(f, "trace file: %s\n", path);
    if ((st = report(o, ses, s, &t, &meta, NULL, path, f, err)) != AM_OK)
        goto out;
    st = t.reached ? AM_OK : AM_NO_PLAN;
    if (!t.reached)
        am_fail(err, AM_NO_PLAN, "the replayed plan does not reach the goal");
out:
    close_broadcast(bc);
    free(dyn);
    am_trace_free(&t);
    am_search_free(s);
    am_plan_in_free(&in);
    return st;
}
