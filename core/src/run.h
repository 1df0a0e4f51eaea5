/* A run of the command: search for a plan, or replay one, and say what
 * came of it on stdout and in the plan file. */
#ifndef AMPLAN_CORE_RUN_H
#define AMPLAN_CORE_RUN_H

#include <signal.h>

#include "cli.h"
#include "events.h"
#include "session.h"

/* Search with the session's planner (am_session_planner done), print the
 * plan table and summary, write the plan file (and the learned macros with
 * --learn): the outputs o asks for, each a consumer of the run's events. Returns AM_OK if the plan reaches the goal, AM_NO_PLAN if not
 * (the best plan is still written), another status on an error. stop is
 * the flag SIGINT/SIGTERM set. */
am_status am_run_search(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                        am_error *err);

/* The same as one GA island (amplan-mpi --islands): the planner's migrate
 * calls go to migrate(ctx, ...) (search.h's am_search_config). */
am_status am_run_search_island(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                               size_t (*migrate)(void *ctx, uint64_t generation,
                                                 const uint32_t *best, size_t best_len,
                                                 uint32_t *in, size_t cap),
                               void *ctx, am_error *err);

/* The same with more outputs: consumers extra[0..n_extra) hear every event
 * of the run (events.h) after the command's own outputs, in order. */
am_status am_run_search_with(am_session *ses, const am_options *o, volatile sig_atomic_t *stop,
                             const am_consumer *extra, size_t n_extra, am_error *err);

/* --replay: evaluate the plan file o->replay on the session's task, print
 * its trace and write it (to --out, else <task>.replay.plan.yaml). Returns
 * AM_OK if it reaches the goal, AM_NO_PLAN if it fails or falls short,
 * AM_ERR_INPUT if it cannot be replayed on this task. */
am_status am_run_replay(am_session *ses, const am_options *o, am_error *err);

#endif /* AMPLAN_CORE_RUN_H */
