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
#include "yaml_out.h"

#define AM_PLAN_FORMAT "amplan-plan/1"

/* am_plan_meta, what the run says about how the plan was made, is events.h's. */

/* Write the plan file for trace t to path, atomically (a temporary file in
 * the same folder, renamed over path). AM_ERR_IO with the path on failure. */
am_status am_plan_write(const char *path, const am_session *ses, const am_search *s,
                        const am_plan_meta *meta, const am_trace *t, am_error *err);
/* The same file's text, malloc'ed into *text (*len bytes, NUL-terminated),
 * the caller's to free. AM_ERR_NOMEM only. */
am_status am_plan_text(const am_session *ses, const am_search *s, const am_plan_meta *meta,
                       const am_trace *t, char **text, size_t *len, am_error *err);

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

/* Emit plugin p's name and parameter values as a YAML flow map, as the
 * plan file records them: {name: "ga", population: 100, ...}. */
void am_plan_emit_params(am_yaml_out *y, const am_plugin *p);

/* The consumer that writes the plan (or, for a replay, trace) file at
 * FINISHED to the result's plan_path, then says "plan file: PATH" (or
 * "trace file: PATH") on out. Its failure ends the run. */
am_consumer am_plan_file_consumer(FILE *out);

#endif /* AMPLAN_CORE_PLAN_FILE_H */
