/* amplan planner plugins: assemble a plan from the filtered inventory.
 *
 * A planner knows nothing of the robot, of LCM or of files. It asks the core
 * (through am_search_api) how many modules there are, to evaluate candidate
 * plans, and whether it should stop; it reports progress, which the core
 * prints and broadcasts.
 *
 * Status: the descriptor below is the ABI 1.0 draft; the planners issue fills
 * in its use.
 */
#ifndef AMPLAN_PLANNER_H
#define AMPLAN_PLANNER_H

#include "plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The core's search context; opaque. */
typedef struct am_search am_search;

/* The result of evaluating one plan. */
typedef struct am_eval {
    double fitness;
    size_t failed_step; /* index of the first infeasible module, or length */
    int reached;        /* the final goal is reached */
    double peak_torque; /* N*m */
} am_eval;

typedef struct am_progress_report {
    uint64_t generation;
    uint64_t evaluations;
    double best;
    double mean;
    double worst;
    const uint32_t *best_plan; /* module indices, borrowed for the call */
    size_t best_length;
    am_eval best_eval;
} am_progress_report;

typedef struct am_search_api {
    uint32_t size;
    /* Modules left after the task filters, and the inventory index of each. */
    size_t (*n_modules)(am_search *s);
    /* Evaluate plan (module indices into the full inventory). */
    am_status (*evaluate)(am_search *s, const uint32_t *plan, size_t length,
                          am_eval *out);
    void (*report)(am_search *s, const am_progress_report *r);
    /* Nonzero once the budget is spent or a signal asked to stop. */
    int (*should_stop)(am_search *s);
} am_search_api;

typedef struct am_planner_def {
    am_plugin_header header; /* kind AM_KIND_PLANNER */

    am_status (*create)(const am_host *host, const am_params *params, void **out,
                        am_error *err);
    void (*destroy)(void *inst);
    /* Search; write the best plan found (module indices, caller-owned
     * buffer of cap entries) and its length. */
    am_status (*run)(void *inst, const am_search_api *api, am_search *s,
                     uint32_t *plan, size_t cap, size_t *length, am_error *err);
} am_planner_def;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_PLANNER_H */
