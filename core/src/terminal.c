/* The terminal's view of a run (terminal.h). */
#include "terminal.h"

#include "robot_words.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
void am_terminal_trace(FILE *f, const am_session *ses, const am_search *s, const am_trace *t)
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

void am_terminal_summary(FILE *f, const am_session *ses, const am_trace *t)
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

static void print_start(am_terminal *term, const am_run_start *r)
{
    FILE *f = term->out;
    term->time_limit = r->time_limit;
    print_filters(r->ses, f);
    if (r->n_macros + r->n_dropped)
        fprintf(f, "  macro modules: %zu from %zu librar%s%s\n", r->n_macros, r->n_libraries,
                r->n_libraries == 1 ? "y" : "ies",
                r->n_dropped ? " (some dropped: they use modules this task removes)" : "");
    fprintf(f, "planner %s, fitness %s, seed %llu, %u evaluation thread%s\n", r->planner,
            r->ses->fitness_plugin->header->name, (unsigned long long)r->seed, r->jobs,
            r->jobs == 1 ? "" : "s");
    if (r->resumed_from)
        fprintf(f, "resuming %s from generation %llu\n", r->resumed_from,
                (unsigned long long)r->resume_generation);
    fflush(f);
    if (r->start_is_goal)
        fprintf(f, "the start state already reaches the goal: the plan is empty\n");
}

static void print_progress(am_terminal *term, const am_search *s, const am_progress_report *r)
{
    double t = am_search_elapsed(s);
    if (t - term->last_print < 0.2)
        return;
    term->last_print = t;
    const uint64_t evals = am_search_evaluations(s);
    char left[32] = "", stages[48] = "", speed[48];
    if (term->time_limit > 0)
        snprintf(left, sizeof left, ", %.0f s left",
                 term->time_limit > t ? term->time_limit - t : 0.0);
    if (r->best_eval.terms.n_stages > 1)
        snprintf(stages, sizeof stages, " (%zu of %zu stages)",
                 r->best_eval.reached ? r->best_eval.terms.n_stages : r->best_eval.terms.stage,
                 r->best_eval.terms.n_stages);
    /* A planner that steps states evaluates no plans: show its step rate. */
    if (evals > 0)
        snprintf(speed, sizeof speed, "%.0f evaluations/s", t > 0 ? (double)evals / t : 0);
    else
        snprintf(speed, sizeof speed, "%.0f robot steps/s",
                 t > 0 ? (double)am_search_steps(s) / t : 0);
    fprintf(stderr, "\r\033[K%.1f s, %s %llu: best %.4g, length %zu, %s%s, %s%s", t,
            evals > 0 ? "generation" : "depth", (unsigned long long)r->generation, r->best,
            r->best_length, r->best_eval.reached ? "reaches the goal" : "short of the goal",
            stages, speed, left);
    fflush(stderr);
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

/* The search's figures: evaluations or robot steps, when the goal was
 * reached, the planner's last word, the size of the search space. */
static void print_figures(FILE *f, const am_run_result *r)
{
    am_search *s = r->search;
    double wall = r->meta->wall_s;
    uint64_t evals = r->meta->evaluations;
    const char *why_stopped =
        am_search_interrupted(s) ? "; interrupted" : am_search_timed_out(s) ? "; time limit" : "";
    if (r->planner_evaluations > 0) {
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
    if (r->meta->outcome)
        fprintf(f, "planner: %s\n", r->meta->outcome);
    size_t kept = am_search_n_primitive(s), len = r->plan_slots;
    if (len > 0 && kept > 1) {
        fprintf(f, "search space for this plan: D = N^m = %zu^%zu = 10^%.1f", kept, len,
                (double)len * log10((double)kept));
        double mean = mean_admitted(s, r->trace);
        if (mean > 0)
            fprintf(f, "; the configuration filters admit %.1f modules per state along it "
                       "(mean), so N^m = 10^%.1f",
                    mean, (double)len * log10(mean));
        fputc('\n', f);
    }
}

static am_status on_event(void *ctx, const am_event *e, am_error *err)
{
    (void)err;
    am_terminal *t = ctx;
    switch (e->kind) {
    case AM_EVENT_START:
        print_start(t, e->start);
        break;
    case AM_EVENT_PROGRESS:
        if (t->progress_line)
            print_progress(t, e->search, e->report);
        break;
    case AM_EVENT_STOPPED:
        if (t->progress_line)
            fputc('\n', stderr); /* the progress line stays, the rest goes below it */
        break;
    case AM_EVENT_FINISHED:
        if (e->result->meta->replay)
            break; /* the replay prints its own table */
        am_terminal_trace(t->out, e->result->ses, e->result->search, e->result->trace);
        am_terminal_summary(t->out, e->result->ses, e->result->trace);
        print_figures(t->out, e->result);
        break;
    default:
        break;
    }
    return AM_OK;
}

am_consumer am_terminal_consumer(am_terminal *t)
{
    return (am_consumer){"terminal", on_event, t};
}
