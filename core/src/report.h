/* --report DIR: the HTML report of a plan (DIR/index.html, one
 * self-contained file) and its pictures as SVG files (plan.svg, fitness.svg,
 * torque.svg). See README.md, "Reports".
 */
#ifndef AMPLAN_CORE_REPORT_H
#define AMPLAN_CORE_REPORT_H

#include <amplan/planner.h>

#include "plan_file.h"
#include "search.h"
#include "session.h"

/* Best and mean fitness per generation, as the planner reported them. */
typedef struct am_fitness_point {
    uint64_t generation;
    double best, mean;
} am_fitness_point;

/* Records progress reports and passes each on to next (e.g. the LCM
 * broadcaster), so it can sit in am_search_config.on_report. */
typedef struct am_fitness_log {
    size_t n, cap;
    am_fitness_point *point; /* owned */
    int nomem;               /* a report could not be recorded */
    void (*next)(void *ctx, const am_search *s, const am_progress_report *r);
    void *next_ctx;
} am_fitness_log;

/* The on_report callback; ctx is an am_fitness_log. */
void am_fitness_log_add(void *ctx, const am_search *s, const am_progress_report *r);
void am_fitness_log_free(am_fitness_log *log);

/* What a report shows. */
typedef struct am_report_in {
    const am_session *ses;
    am_search *search;          /* replays the --compare plan */
    const am_trace *trace;
    const am_plan_meta *meta;   /* meta->replay: no fitness curve */
    const am_fitness_log *log;  /* NULL on a replay */
    const char *plan_path;      /* the plan (or trace) file written */
    const char *compare;        /* --compare PLAN, or NULL */
} am_report_in;

/* Check that the --compare plan can be replayed on ses's task, before a
 * long search (am_plan_read's errors). */
am_status am_report_check_compare(const am_session *ses, const char *path, am_error *err);

/* Write the report into dir (created if missing; files in it replaced
 * atomically). Returns AM_OK; AM_ERR_IO naming the file that cannot be
 * written; AM_ERR_INPUT for a --compare plan that does not fit the task;
 * AM_ERR_PLUGIN if the robot cannot draw its states. */
am_status am_report_write(const char *dir, const am_report_in *in, am_error *err);

#endif /* AMPLAN_CORE_REPORT_H */
