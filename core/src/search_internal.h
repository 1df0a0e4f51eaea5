/* The search's insides, shared by search.c (states, filters, budget) and
 * evaluate.c (the plan evaluator and its prefix cache). */
#ifndef AMPLAN_CORE_SEARCH_INTERNAL_H
#define AMPLAN_CORE_SEARCH_INTERNAL_H

#include <stdatomic.h>
#include <time.h>

#include "search.h"
#include "simplify_result.h"

/* Sums over a simulated prefix, enough to continue it and to give its terms.
 * Continuing from a cached copy performs the same floating-point operations
 * in the same order as simulating from the start, so results are identical. */
typedef struct am_acc {
    double d_body_done, d_limbs_done; /* progress of the stages reached */
    double body0, limbs0;             /* the current stage's distances at its start */
    double power, stability, peak;
    uint64_t steps;                   /* feasible inventory modules simulated */
    uint32_t stage;
    uint32_t goal;                    /* every stage reached */
} am_acc;

typedef struct am_cache am_cache;
typedef struct am_pool am_pool;
typedef struct am_worker am_worker;

struct am_search {
    am_session *ses;
    am_search_config cfg;
    const am_robot_def *def;
    unsigned jobs;
    void **robot;         /* jobs instances; robot[0] is the session's */
    size_t robot_size;    /* robot state bytes */
    size_t state_size;    /* search state: robot state, then uint32 stage */
    size_t key_size;
    size_t n_stages;
    /* The robot's heuristic hook (ABI 1.3), or NULL; the longest macro's
     * inventory modules (1 without macros), which scales it. */
    double (*heuristic)(void *inst, const void *state, size_t stage);
    size_t longest_macro;

    /* Search slots: primitives (kept inventory modules), then macros. */
    size_t n_primitive, n_slots;
    uint32_t *slot_module; /* inventory index of each primitive slot */
    long *module_slot;     /* slot of each inventory module, or -1 */
    const am_macro **slot_macro; /* n_slots - n_primitive macros */

    const am_fitness_def *fitness_def;
    void *fitness;
    am_host fitness_host;
    am_host_ctx fitness_host_ctx;

    unsigned char *start; /* the start search state */
    /* Work space of the planner's thread (step, admitted, state_after run
     * only there, never during an evaluate call): two search states and the
     * configuration filters' verdict. */
    unsigned char *work_a, *work_b;
    uint8_t *work_keep;
    am_acc start_acc;

    am_cache *cache;
    /* The last plan the search API's simplify returned, with its result
     * (simplify.c): the command's simplifier does not search the same plan
     * again. */
    uint32_t *simplified;
    size_t simplified_len;
    am_simplify_result simplified_res;
    /* The evaluator's threads (made at the first batch of two or more
     * plans, joined by am_search_free) and each worker's scratch. */
    am_pool *pool;
    am_worker *workers;
    atomic_uint_fast64_t evaluations, steps, cached_steps;
    uint64_t batches;

    struct timespec t0;
    uint64_t generations;
    uint64_t goal_generation, goal_evaluations; /* first report reaching the goal; 0: none */
    double goal_s;                              /* elapsed then */
    int interrupted, timed_out;
};

/* Advance acc's stage past every stage reached in robot state rs. */
void am_search_advance(const am_search *s, void *robot, const void *rs, am_acc *acc);
/* A fresh accumulator for robot state rs (the start). */
void am_search_acc_init(const am_search *s, void *robot, const void *rs, am_acc *acc);
/* Account for a feasible step that led to robot state rs. */
void am_search_add_step(const am_search *s, void *robot, const void *rs, const am_step *step,
                        am_acc *acc);
/* Apply slot's inventory modules to robot state a (b is scratch of the same
 * size) in order, until one is infeasible or every stage is reached; a is
 * left as the state after the last feasible one, and acc accounts for them.
 * *failed: a module was infeasible. Counts the robot applications in
 * s->steps. The one loop behind evaluation, search steps and state_after.
 * Fails only when the robot plugin does. */
am_status am_search_apply_slot(am_search *s, void *robot, uint32_t slot, unsigned char *a,
                               unsigned char *b, am_acc *acc, int *failed, am_error *err);

/* One slot applied to search state state into next on robot instance robot,
 * with a and b as scratch (state_size bytes each): ok, goal and the largest
 * peak torque of its modules (0 when infeasible; next is then state). The
 * step behind am_search_step_peak (robot[0] and the planner thread's work
 * buffers) and the workers' steps (their own). Fails on a slot out of range
 * or a plugin failure. */
am_status am_search_step_on(am_search *s, void *robot, unsigned char *a, unsigned char *b,
                            const void *state, uint32_t slot, void *next, int *ok, int *goal,
                            double *peak, am_error *err);

/* The search API's step (planner.h), also giving the largest peak torque of
 * the slot's modules (N*m; 0 when infeasible): the simplifier refuses a step
 * over a plan's peak with it. On the planner's thread only. */
am_status am_search_step_peak(am_search *s, const void *state, uint32_t slot, void *next,
                              int *ok, int *goal, double *peak, am_error *err);

/* The goal stage stored at the end of a search state. */
static inline uint32_t *am_search_stage_of(const am_search *s, void *state)
{
    return (uint32_t *)((unsigned char *)state + s->state_size - sizeof(uint32_t));
}

/* The terms of a finished prefix ending in robot state rs. */
void am_search_terms(const am_search *s, void *robot, const void *rs, const am_acc *acc,
                     int failed, am_fitness_terms *t);

/* simplify.c: the search API's simplify (planner.h, ABI 1.6). */
am_status am_search_api_simplify(am_search *s, uint32_t *plan, size_t *len, size_t cap,
                                 int *changed, am_error *err);
/* The modules the configuration filters admit in search state state,
 * ascending, into out (n_slots entries); keep is n_modules bytes of scratch
 * and robot the instance to ask. Returns how many. The search API's
 * admitted() is this with robot[0] and work_keep; the growth walks call it
 * on each worker with that worker's own. */
size_t am_search_admitted(am_search *s, void *robot, uint8_t *keep, const void *state,
                          uint32_t *out);

/* One item of am_search_expand: either step slot from state into next
 * (state_size bytes, caller-owned) with ok, goal and the peak torque as
 * am_search_step_peak gives them, or (admit) the admitted slots of state
 * into admitted (n_slots entries) and their count. */
typedef struct am_expand_item {
    const void *state;
    int admit;
    uint32_t slot;
    void *next;
    int ok, goal;
    double peak;
    uint32_t *admitted;
    size_t n_admitted;
    size_t node; /* the caller's: which of its states the item is for */
} am_expand_item;

/* evaluate.c */
/* The n items on the run's --jobs threads (each worker its own robot and
 * scratch): the results are those of doing them one by one, in any order.
 * The plan simplifier's corridor search expands a layer of states with it.
 * Fails on an internal error or a plugin failure (the first item's). */
am_status am_search_expand(am_search *s, size_t n, am_expand_item *item, am_error *err);
/* The evaluator's cache, threads and worker scratch; am_search_new calls
 * it once the search's sizes are known. Fails only when out of memory. */
am_status am_eval_init(am_search *s, am_error *err);
void am_eval_free(am_search *s);
am_status am_search_grow(am_search *s, size_t n, am_grow_request *req, am_error *err);
am_status am_search_evaluate(am_search *s, size_t n, const uint32_t *const *plans,
                             const size_t *lengths, am_eval *out, am_error *err);
am_status am_search_state_after(am_search *s, const uint32_t *plan, size_t len, void *state,
                                int *ok, am_error *err);

#endif /* AMPLAN_CORE_SEARCH_INTERNAL_H */
