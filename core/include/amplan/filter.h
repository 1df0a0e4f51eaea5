/* amplan filter plugins: shrink the inventory before and during the search.
 *
 * Filters run hierarchically, cheapest first (paper, section 2.1): task
 * filters once on the whole inventory, configuration filters for each state a
 * planner expands. Filters know nothing of a particular robot: they ask the
 * robot through the am_robot_view they are given, using the robot's
 * describe() and its optional filter queries (robot.h). A filter removes only
 * what cannot work, so that a complete search over the filtered inventory is
 * still complete: each removal must follow from a necessary condition.
 */
#ifndef AMPLAN_FILTER_H
#define AMPLAN_FILTER_H

#include "plugin.h"
#include "robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A robot instance as a filter sees it; borrowed for the call. */
typedef struct am_robot_view {
    const am_robot_def *def;
    void *inst;
    const void *start; /* the task's start state (state_size() bytes) */
} am_robot_view;

typedef enum am_filter_stage {
    AM_FILTER_TASK = 1,  /* once per task, on the inventory */
    AM_FILTER_CONFIG = 2 /* per state */
} am_filter_stage;

typedef struct am_filter_def {
    am_plugin_header header; /* kind AM_KIND_FILTER */
    am_filter_stage stage;

    /* Make an instance; params as declared in the header. */
    am_status (*create)(const am_host *host, const am_params *params,
                        const am_task_view *task, void **out, am_error *err);
    void (*destroy)(void *inst); /* NULL is a no-op */

    /* AM_FILTER_TASK (else NULL): clear keep[i] for every module i to remove
     * and write why into why[i]. keep and why have robot->def->n_modules()
     * entries, owned by the caller; modules already removed (keep[i] == 0)
     * are left as they are. Fails only on an internal error. */
    am_status (*task)(void *inst, const am_robot_view *robot, uint8_t *keep,
                      char (*why)[AM_REASON_MAX], am_error *err);

    /* AM_FILTER_CONFIG (else NULL): clear keep[i] for every module i that
     * cannot succeed in state; desc is robot->def->describe(state), computed
     * once by the caller for all configuration filters (describe_geometry's,
     * torques 0, when every one of them declares AM_FILTER_READS_GEOMETRY). keep has n_modules()
     * entries. Must be a pure function of its inputs (it runs on several
     * threads at once, with one instance). */
    void (*configure)(void *inst, const am_robot_view *robot, const void *state,
                      const am_state_desc *desc, uint8_t *keep);

    /* ---- ABI 1.6 (absent from older descriptors, whose header.size ends
     * before it: read as 0) ---- */

    /* What configure reads of desc: 0, everything; AM_FILTER_READS_GEOMETRY,
     * nothing of limb[].torque and peak_torque, so the caller may hand it
     * the robot's describe_geometry (robot.h) instead of describe. */
    uint32_t reads;
} am_filter_def;

#define AM_FILTER_READS_GEOMETRY 1u

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_FILTER_H */
