/* Test support: open a run's session on a task file, as the command does. */
#ifndef AMPLAN_TEST_OPEN_SESSION_H
#define AMPLAN_TEST_OPEN_SESSION_H

#include "session.h"

/* Open s on task (a path from the source tree) with default options and no
 * output; with_planner also loads the planner and fitness plugins. Fails
 * the calling cmocka test, printing the error line, if it cannot. Close
 * with am_session_close. */
void am_test_open_session(am_session *s, const char *task, int with_planner);

#endif
