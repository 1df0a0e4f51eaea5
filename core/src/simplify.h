/* The plan simplifier: takes the detours out of a plan that reaches the goal,
 * for any planner and any robot, after the example of OMPL's PathSimplifier.
 *
 * It sees the robot only through the search API (step, key, admitted,
 * evaluate) plus the robot's module_action query for canonical grasps, so it
 * works for every robot plugin. Three passes, in order:
 *   1. loops: where the search state after entry i has the key of the state
 *      after a later entry j (the key holds the goal stage), entries i+1..j go;
 *   2. shortcuts: one breadth-first search from the start over the plan's own
 *      steps and the primitive modules, whose states may stray at most
 *      `window` modules from a state of the plan: a bounded search from every
 *      plan state at once for any later plan state or the goal, so it finds
 *      the shortest plan made of the input and detours of up to `window`
 *      modules; a step above the input's peak torque is not taken; repeated on
 *      the shorter plan until it finds nothing or the budget is spent. The
 *      budget is spread along the plan: the layer of cost g may spend up to
 *      (g + 1) / (total + 1) of what was left when the pass began, so detours
 *      are tried along the whole plan, not only around its first part;
 *   3. canonical grasps: a grasp of a named contact is written as the first
 *      robot-chosen grasp module of the same limb (LIBRA: N91, N92, N93, N99
 *      in that order) that leads to the same state.
 * Never worse: every change is re-checked by stepping the robot and
 * evaluating the whole plan; one that would raise the peak torque or the
 * summed power, or lose the goal, is refused.
 */
#ifndef AMPLAN_CORE_SIMPLIFY_H
#define AMPLAN_CORE_SIMPLIFY_H

#include <stdint.h>
#include <stdio.h>

#include "cli.h"
#include "search.h"
#include "simplify_result.h"

typedef struct am_simplify_config {
    size_t window;   /* longest detour off the plan searched, in modules (>= 1) */
    uint64_t budget; /* robot steps the shortcut passes may spend; 0: none */
    int canonical;   /* rewrite named grasps as robot-chosen ones */
} am_simplify_config;

/* The defaults (--simplify-window, --simplify-budget) are cli.h's. */

void am_simplify_defaults(am_simplify_config *cfg);

/* Simplify plan[0..*len) (search slots; cap entries of room) in place on
 * search s, which must be idle (no planner running). A plan that does not
 * reach the goal is left alone (out->done = 0). Returns AM_OK, or an error
 * when the robot or the memory fails; the plan is then unchanged. */
am_status am_simplify(am_search *s, const am_simplify_config *cfg, uint32_t *plan, size_t *len,
                      size_t cap, am_simplify_result *out, am_error *err);

/* The command's simplifier: am_simplify with the options' window, budget and
 * canonical setting on plan[0..*len) (search slots, cap entries of room),
 * and one line on f saying what it did (or why not). */
am_status am_simplify_run(const am_options *o, am_search *s, uint32_t *plan, size_t *len,
                          size_t cap, am_simplify_result *r, FILE *f, am_error *err);

/* --replay --simplify: modules[0..*n) (inventory indices, as a plan file
 * reads) simplified in place; *n shrinks. A module the task's filters
 * removed has no search slot: the plan is then left alone (r->why). At most
 * cap modules are looked at. */
am_status am_simplify_replayed(const am_options *o, am_search *s, uint32_t *modules, size_t *n,
                               size_t cap, am_simplify_result *r, FILE *f, am_error *err);

#endif /* AMPLAN_CORE_SIMPLIFY_H */
