/* Test support: open a run's session on a task file, as the command does. */
#ifndef AMPLAN_TEST_OPEN_SESSION_H
#define AMPLAN_TEST_OPEN_SESSION_H

#include "search.h"
#include "session.h"

/* Open s on task (a path from the source tree) with default options and no
 * output; with_planner also loads the planner and fitness plugins. Fails
 * the calling cmocka test, printing the error line, if it cannot. Close
 * with am_session_close. */
void am_test_open_session(am_session *s, const char *task, int with_planner);

/* The same with one --param PLUGIN.NAME=VALUE (param, kept by the caller
 * until the session closes), e.g. "libra.model=reconstruction": the LIBRA
 * unit tests' hand values are the reconstruction's (tests/libra_fixture.h). */
void am_test_open_session_param(am_session *s, const char *task, int with_planner,
                                const char *param);

/* A search on ses with jobs threads and seed 1; fails the calling test if
 * it cannot start. Free with am_search_free. */
am_search *am_test_new_search(am_session *ses, unsigned jobs);

/* Fails the calling test unless a and b are the same bit for bit (the
 * prefix cache and the threads must repeat the same arithmetic). */
void am_test_assert_same_eval(const am_eval *a, const am_eval *b);

#endif
