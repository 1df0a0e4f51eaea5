/* --report DIR: the HTML report of a plan (DIR/index.html, one
 * self-contained file) and its pictures as SVG files (plan.svg, fitness.svg,
 * torque.svg). See README.md, "Reports".
 */
#ifndef AMPLAN_CORE_REPORT_H
#define AMPLAN_CORE_REPORT_H

#include <amplan/planner.h>

#include "events.h"
#include "plan_file.h"
#include "search.h"
#include "session.h"

/* Best and mean fitness per generation, as the planner reported them. */
typedef struct am_fitness_point {
    uint64_t generation;
    double best, mean;
} am_fitness_point;

/* The progress reports of a run, for the fitness curve. */
typedef struct am_fitness_log {
    size_t n, cap;
    am_fitness_point *point; /* owned */
    int nomem;               /* a report could not be recorded */
} am_fitness_log;

/* Record r (a point lost to a full memory sets nomem). */
void am_fitness_log_add(am_fitness_log *log, const am_progress_report *r);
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

/* --report DIR as a consumer of the run's events (events.h): it records
 * every PROGRESS for the fitness curve and writes the report at FINISHED
 * (after the plan file), then says "report: DIR/index.html" on out. Its
 * failure ends the run with am_report_write's error (an AM_ERR_IO one also
 * saying that the plan file was written). dir, compare and out are borrowed;
 * start it zeroed but for those, free it with am_report_writer_free. */
typedef struct am_report_writer {
    const char *dir;
    const char *compare; /* --compare PLAN, or NULL */
    FILE *out;
    am_fitness_log log;
} am_report_writer;
am_consumer am_report_consumer(am_report_writer *w);
void am_report_writer_free(am_report_writer *w);

#endif /* AMPLAN_CORE_REPORT_H */
