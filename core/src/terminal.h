/* What a run says on the terminal: the inventory and settings at its start,
 * the progress line on stderr, the plan table, summary and search figures at
 * its end. A consumer of the run's events (events.h); the replay prints its
 * table with the same functions. */
#ifndef AMPLAN_CORE_TERMINAL_H
#define AMPLAN_CORE_TERMINAL_H

#include <stdio.h>

#include "events.h"
#include "search.h"
#include "session.h"

typedef struct am_terminal {
    FILE *out;          /* the tables and summaries (stdout) */
    int progress_line;  /* draw the progress line on stderr (a terminal, not --quiet) */
    double time_limit;  /* from START, for "s left" */
    double last_print;  /* when the progress line was last drawn */
} am_terminal;

/* The consumer of every event; t is borrowed for the run. */
am_consumer am_terminal_consumer(am_terminal *t);

/* The plan table of trace tr, and its summary (a torque in the task's unit,
 * e.g. oz-in, and N*m). */
void am_terminal_trace(FILE *f, const am_session *ses, const am_search *s, const am_trace *tr);
void am_terminal_summary(FILE *f, const am_session *ses, const am_trace *tr);

#endif /* AMPLAN_CORE_TERMINAL_H */
