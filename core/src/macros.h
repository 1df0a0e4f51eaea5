/* Learned high-level modules (paper, section 2.1): repeated sequences of a
 * found plan become named macro modules, kept in a YAML library
 * (format amplan-modules/1, documented in tasks/README.md) that later runs
 * add to their inventory with --modules.
 */
#ifndef AMPLAN_CORE_MACROS_H
#define AMPLAN_CORE_MACROS_H

#include <stdio.h>

#include "events.h"
#include "search.h"
#include "session.h"

#define AM_MACRO_FORMAT "amplan-modules/1"

typedef struct am_macro_lib {
    size_t n;
    am_macro *macro; /* owned, with their module arrays */
    size_t skipped;  /* macros naming a module this task's inventory lacks */
} am_macro_lib;

/* Load the libraries paths[0..n) for ses's task. A macro whose modules are
 * not all in this task's inventory (e.g. "grab peg 31" on a task without
 * peg 31) is skipped and counted. Fails (AM_ERR_INPUT, file:line:col) on a
 * file of another format or robot, a malformed entry, or a macro id that is
 * also an inventory id. */
am_status am_macro_lib_load(am_macro_lib *lib, const am_session *ses, const char *const *paths,
                            size_t n, am_error *err);
void am_macro_lib_free(am_macro_lib *lib);

/* The repeated sequences of plan (inventory modules, n of them), best
 * first: a sequence of 2..AM_MACRO_MAX_LENGTH modules that occurs at least
 * twice without overlapping, scored by how many modules its occurrences
 * cover. At most max are written to starts/lengths; returns how many. */
size_t am_macro_find(const uint32_t *plan, size_t n, size_t max, size_t *starts, size_t *lengths);

/* Find the repeated sequences of plan and append those the library at path
 * does not hold yet (creating it), atomically. *added says how many. */
am_status am_macro_learn(const char *path, const am_session *ses, const uint32_t *plan, size_t n,
                         size_t *added, am_error *err);

/* --learn FILE as a consumer of the run's events (events.h): at the
 * FINISHED of a search (not a replay), learn from the plan's feasible
 * modules into path and say "learned: N macro modules appended to PATH" on
 * out. Its failure ends the run. path and out are borrowed. */
typedef struct am_macro_learner {
    const char *path;
    FILE *out;
} am_macro_learner;
am_consumer am_macro_learn_consumer(am_macro_learner *l);

#endif /* AMPLAN_CORE_MACROS_H */
