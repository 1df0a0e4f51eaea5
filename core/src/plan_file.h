/* The plan file, format amplan-plan/1 (documented in tasks/README.md): what
 * plan was found, how it was searched for, its full trace, and, in `run:`
 * alone, what measures the machine. Everything outside `run:` is a function
 * of the task, the plugins, their parameters and the seed.
 */
#ifndef AMPLAN_CORE_PLAN_FILE_H
#define AMPLAN_CORE_PLAN_FILE_H

#include <stdio.h>

#include "search.h"
#include "session.h"

#define AM_PLAN_FORMAT "amplan-plan/1"

/* What the run says about how the plan was made. */
typedef struct am_plan_meta {
    const char *planner;   /* NULL for a replay */
    uint64_t seed;
    int replay;            /* the plan was replayed, not searched for */
    const char *replayed_from; /* the plan file replayed, or NULL */
    uint64_t evaluations, generations;
    uint64_t goal_generation, goal_evaluations; /* when the goal was first reached; 0: never */
    const char *outcome;   /* the planner's one line, or NULL */
    /* run: */
    double wall_s;
    double goal_wall_s;    /* wall_s when the goal was first reached; 0: never */
    long peak_rss_kib;     /* the process's peak resident memory; 0: unknown */
    unsigned jobs;
    uint64_t steps, cached_steps;
    /* --dynamic: state i's dynamic figures (n_dynamic of them, the trace's
     * states in order), written with its trace entry; NULL: none. Borrowed. */
    const am_dynamic_state *dynamic;
    size_t n_dynamic;
} am_plan_meta;

/* Write the plan file for trace t to path, atomically (a temporary file in
 * the same folder, renamed over path). AM_ERR_IO with the path on failure. */
am_status am_plan_write(const char *path, const am_session *ses, const am_search *s,
                        const am_plan_meta *meta, const am_trace *t, am_error *err);

/* A plan file read back: its modules as inventory indices of ses's task. */
typedef struct am_plan_in {
    size_t n;
    uint32_t *module; /* owned; free with am_plan_in_free */
    char task[128];   /* the task it says it was made for */
} am_plan_in;

/* Read path and map its module ids onto ses's inventory. Refuses (AM_ERR_INPUT,
 * file:line:col) a file of another format or robot, a module id the task's
 * inventory does not have, and one the task excludes. */
am_status am_plan_read(const char *path, const am_session *ses, am_plan_in *out, am_error *err);
/* The same on text[0..len) in memory, as if it were the file name. */
am_status am_plan_parse(const char *name, const char *text, size_t len, const am_session *ses,
                        am_plan_in *out, am_error *err);
void am_plan_in_free(am_plan_in *p);

/* Write plugin p's name and parameter values as a YAML flow map, as the
 * plan file records them: {name: "ga", population: 100, ...}. */
void am_plan_write_params(FILE *f, const am_plugin *p);

/* Write a YAML double-quoted scalar. */
void am_yaml_quote(FILE *f, const char *s);

#endif /* AMPLAN_CORE_PLAN_FILE_H */
