/* amplan planner plugins: assemble a plan from the filtered inventory.
 *
 * A planner knows nothing of the robot, of LCM or of files. It sees the
 * search modules 0..n_modules()-1 (the robot's inventory after the task
 * filters, then any macro modules a --modules library adds) and asks the
 * core (through am_search_api) to evaluate candidate plans, to step search
 * states, for the configuration-filtered modules of a state, and whether it
 * should stop. It reports progress, which the core prints and broadcasts.
 *
 * A plan is an array of search-module indices (uint32_t). The core expands
 * macros, simulates, scores with the fitness plugin, and writes the plan file.
 */
#ifndef AMPLAN_PLANNER_H
#define AMPLAN_PLANNER_H

#include "fitness.h"
#include "plugin.h"
#include "robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The core's search context; opaque. */
typedef struct am_search am_search;

/* The result of evaluating one plan. */
typedef struct am_eval {
    double fitness;      /* the fitness plugin's score, larger is better */
    size_t used;         /* plan entries simulated: up to and including the
                            failing one or the one that reached the goal;
                            the plan's length otherwise */
    int failed;          /* entry used-1 was infeasible */
    int reached;         /* entry used-1 reached the final goal */
    double peak_torque;  /* N*m, over the simulated steps */
    am_fitness_terms terms;
} am_eval;

typedef struct am_progress_report {
    uint64_t generation;       /* a GA's generation, a search's depth */
    double best, mean, worst;  /* fitness over the generation */
    const uint32_t *best_plan; /* borrowed for the call */
    size_t best_length;
    am_eval best_eval;
} am_progress_report;

/* A growth request (ABI 1.6, am_search_api.grow): the caller fills the
 * first five fields, grow() the last two. */
typedef struct am_grow_request {
    const uint32_t *head; /* the plan's head, head_len search modules (borrowed;
                             NULL when head_len is 0: a walk from the start) */
    size_t head_len;
    uint64_t seed;        /* the walk's random stream; the planner draws it */
    size_t max_tail;      /* at most this many modules are appended */
    size_t tries;         /* admitted modules tried at each position */
    uint32_t *out;        /* head_len + max_tail entries: the grown plan */
    size_t out_len;       /* set by grow(): head_len plus the tail appended */
    am_eval eval;         /* set by grow(): out's evaluation */
} am_grow_request;

typedef struct am_search_api {
    uint32_t size; /* sizeof(am_search_api); grows only at the end */

    /* The search modules, and how each is printed. */
    size_t (*n_modules)(am_search *s);
    void (*module_info)(am_search *s, uint32_t module, am_module_info *out);
    /* The run's seed (--seed): the planner's only source of randomness. */
    uint64_t (*seed)(am_search *s);

    /* Evaluate n plans: plans[i] has lengths[i] entries, its result goes to
     * out[i]. Runs on the run's --jobs threads and reuses the simulated
     * states of prefixes evaluated before, so a plan's cost follows its new
     * tail. The results are a function of the plans only. Fails on an
     * internal error or a plugin failure (err says which). */
    am_status (*evaluate)(am_search *s, size_t n, const uint32_t *const *plans,
                          const size_t *lengths, am_eval *out, am_error *err);

    /* Search states: the robot's state and the goal stage reached, in
     * state_size() bytes, copyable with memcpy; key() writes key_size() bytes
     * that identify the state within the task's discretisation. */
    size_t (*state_size)(am_search *s);
    size_t (*key_size)(am_search *s);
    am_status (*start)(am_search *s, void *state, am_error *err);
    /* Apply module to state into next (no aliasing). *ok: it was feasible
     * (else next is state); *goal: every stage is reached in next. */
    am_status (*step)(am_search *s, const void *state, uint32_t module, void *next,
                      int *ok, int *goal, am_error *err);
    void (*key)(am_search *s, const void *state, void *key);
    /* The modules the configuration filters admit in state, ascending, into
     * out (n_modules() entries, caller-owned); returns how many. */
    size_t (*admitted)(am_search *s, const void *state, uint32_t *out);

    /* Progress: printed on a terminal, broadcast over LCM. */
    void (*report)(am_search *s, const am_progress_report *r);
    /* Nonzero once --time-limit is spent or SIGINT/SIGTERM asked to stop. */
    int (*should_stop)(am_search *s);
    /* Evaluations and steps so far (the core counts them). */
    uint64_t (*evaluations)(am_search *s);
    /* The search state after plan[0..length), from the evaluator's cache
     * where it can (cheap for a prefix of a plan evaluated in the last two
     * evaluate calls). *ok: every entry was feasible; if not, state is the
     * state before the first infeasible one. */
    am_status (*state_after)(am_search *s, const uint32_t *plan, size_t length, void *state,
                             int *ok, am_error *err);

    /* ---- ABI 1.2: checkpoints (a planner checks size before using them) --
     * A planner with AM_PLANNER_CHECKPOINTS in its caps asks, between two
     * generations, whether a checkpoint is due; if so it hands the core a
     * blob in its own format holding all it needs to continue exactly as it
     * would have (population, random-number state, counters). The core
     * writes it, with its own counters and what identifies the run, to the
     * --checkpoint file. */
    /* Nonzero when a checkpoint is due after this many generations. */
    int (*checkpoint_due)(am_search *s, uint64_t generation);
    /* Save blob[0..size) (borrowed for the call). A file that cannot be
     * written is the core's warning, not the planner's failure: returns
     * AM_OK then too; another status only on an internal error. */
    am_status (*checkpoint)(am_search *s, uint64_t generation, const void *blob, size_t size,
                            am_error *err);
    /* With --resume: the blob the planner saved (borrowed until run()
     * returns; the core has restored its own counters), else NULL. *size
     * gets its length. The blob comes from a file: the planner checks it
     * and fails with AM_ERR_INPUT if it does not fit this run. */
    const void *(*resume_blob)(am_search *s, size_t *size);

    /* ---- ABI 1.3: informed search (a planner checks size before using
     * them) ---- */
    /* A lower bound on the search modules any plan needs from state to the
     * goal: the robot's heuristic hook for the state's stage (it adds the
     * later stages' legs), divided by the longest macro's length when
     * --modules adds macros (a search module covers at most that many
     * inventory modules), rounded up. 0 for a state at the goal and for a
     * robot without the hook (uniform cost). */
    double (*heuristic)(am_search *s, const void *state);
    /* step(), and also *peak: the largest peak joint torque (N*m,
     * am_step.peak_torque) of the states module passed through (every
     * inventory module of a macro); 0 when !*ok. What a least-peak search
     * needs, since a path's peak is the largest of its states'. */
    am_status (*step_peak)(am_search *s, const void *state, uint32_t module, void *next,
                           int *ok, int *goal, double *peak, am_error *err);

    /* ---- ABI 1.5: islands (a planner checks size before using it) -------
     * `--islands` under mpirun runs one search per MPI rank, an island, in a
     * ring. A planner that keeps a population may call migrate between two
     * generations (after breeding, before the next evaluation) with its best
     * plan so far (best_len 0: none yet); every --migrate-every generations
     * the core sends it to the next island and returns the plan the previous
     * one sent, copied into in (cap entries), which the planner takes in
     * place of one plan that is not an elite. Returns the migrant's length,
     * 0 when there is none (no islands, or not a migration generation). The
     * exchange is synchronous, so the result is a function of the seed and
     * the number of islands. */
    size_t (*migrate)(am_search *s, uint64_t generation, const uint32_t *best, size_t best_len,
                      uint32_t *in, size_t cap);

    /* ---- ABI 1.6: parallel growth (a planner checks size before using it)
     * Grow n plans by feasible random walks on the run's --jobs threads.
     * Request i: req[i].out = head[0..head_len) followed by at most max_tail
     * modules, each chosen in the state the plan has reached: the modules
     * admitted() gives there are tried in an order drawn from a generator
     * seeded with req[i].seed, each at most once and at most tries of them,
     * and the first feasible one is appended. The walk stops at the goal,
     * after max_tail modules, or where no try is feasible; a head that fails
     * or reaches the goal gets no tail. Sets out_len and eval (out's
     * evaluation, bit for bit what evaluate() gives; not counted in
     * evaluations()). The walks' states enter the evaluator's cache, so
     * evaluating out in the next evaluate() call simulates nothing new.
     * Results are a function of the requests only (never of --jobs). out
     * holds head_len + max_tail entries (caller-owned) and overlaps no head.
     * Fails on an internal error (a module out of range) or a plugin
     * failure, err says which. */
    am_status (*grow)(am_search *s, size_t n, am_grow_request *req, am_error *err);

    /* ---- ABI 1.6: the memetic GA's local search (a planner checks size
     * before using it) ----
     * The core's plan simplifier (the one that runs on every plan that
     * reaches the goal, README "The plan simplifier") on plan[0..*len), in
     * place, cap entries of room, with the run's --simplify-window,
     * --simplify-budget and canonical-grab settings: loops cut, detours
     * shortcut, never a longer plan or a higher peak torque or power. A plan
     * that does not reach the goal, or a run with --no-simplify, is left
     * alone (*changed 0). On the planner's thread, between evaluate calls.
     * Fails only when the robot or the memory fails; the plan is then
     * unchanged. */
    am_status (*simplify)(am_search *s, uint32_t *plan, size_t *len, size_t cap, int *changed,
                          am_error *err);
} am_search_api;

/* am_planner_def.caps (ABI 1.2): what a planner can do beyond run(). */
#define AM_PLANNER_CHECKPOINTS 1u /* saves checkpoints and resumes from them */

typedef struct am_planner_def {
    am_plugin_header header; /* kind AM_KIND_PLANNER */

    am_status (*create)(const am_host *host, const am_params *params, void **out,
                        am_error *err);
    void (*destroy)(void *inst); /* NULL is a no-op */
    /* Search. Writes the best plan found (search-module indices, into the
     * caller-owned plan[cap]) and its length, whatever the outcome: also
     * when stopped early. Returns AM_OK if the plan reaches the goal,
     * AM_NO_PLAN if it does not (err says why in one line, e.g.
     * "no plan: 812344 states explored, none reaches the goal" or "budget
     * spent: 500 generations"), another status on an error. On AM_OK
     * err->msg may hold one line about the result, which the core prints
     * (e.g. "a shortest plan: 46 modules; 12345 states explored"), or be
     * empty. */
    am_status (*run)(void *inst, const am_search_api *api, am_search *s, uint32_t *plan,
                     size_t cap, size_t *length, am_error *err);

    /* ABI 1.2; absent (an older descriptor is shorter) means 0. */
    uint32_t caps; /* AM_PLANNER_* flags */
} am_planner_def;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_PLANNER_H */
