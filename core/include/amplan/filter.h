/* amplan filter plugins: shrink the inventory before and during the search.
 *
 * Filters run hierarchically, cheapest first (paper, section 2.1): a task
 * filter once on the whole inventory, a configuration filter for each state a
 * planner expands. Filters know nothing of a particular robot: they ask the
 * robot through the am_robot_view they are given.
 *
 * Status: the descriptor below is the ABI 1.0 draft; the planners issue fills
 * in its use.
 */
#ifndef AMPLAN_FILTER_H
#define AMPLAN_FILTER_H

#include "plugin.h"
#include "robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A robot instance as a filter sees it. */
typedef struct am_robot_view {
    const am_robot_def *def;
    void *inst;
} am_robot_view;

typedef enum am_filter_stage {
    AM_FILTER_TASK = 1,  /* once per task, on the inventory */
    AM_FILTER_CONFIG = 2 /* per state */
} am_filter_stage;

typedef struct am_filter_def {
    am_plugin_header header; /* kind AM_KIND_FILTER */
    am_filter_stage stage;

    am_status (*create)(const am_host *host, const am_params *params,
                        const am_task_view *task, void **out, am_error *err);
    void (*destroy)(void *inst);

    /* AM_FILTER_TASK: clear keep[i] for every module i to remove and write
     * why into why[i] (AM_REASON_MAX bytes each). keep and why have
     * robot->def->n_modules() entries, owned by the caller. */
    am_status (*task)(void *inst, const am_robot_view *robot, uint8_t *keep,
                      char (*why)[AM_REASON_MAX], am_error *err);
    /* AM_FILTER_CONFIG: nonzero if module may be tried in state. */
    int (*admits)(void *inst, const am_robot_view *robot, const void *state, size_t module);
} am_filter_def;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_FILTER_H */
