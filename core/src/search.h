/* The core's side of a search: the search modules a planner sees (the
 * task-filtered inventory, then macro modules), the evaluator that simulates
 * and scores plans on --jobs threads with a prefix cache, the configuration
 * filters per state, and the budget (time limit, signals).
 *
 * A search state is the robot's state followed by the index of the goal
 * stage being worked on (sub-goals in order, then the goal).
 */
#ifndef AMPLAN_CORE_SEARCH_H
#define AMPLAN_CORE_SEARCH_H

#include <amplan/fitness.h>
#include <amplan/planner.h>
#include <signal.h>
#include <stdio.h>

#include "events.h"
#include "session.h"

#define AM_MACRO_MAX_LENGTH 64

/* A macro module: a named sequence of inventory modules (at most
 * AM_MACRO_MAX_LENGTH of them). */
typedef struct am_macro {
    char id[AM_MODULE_ID_MAX];
    char name[AM_MODULE_NAME_MAX];
    size_t n;
    uint32_t *module; /* inventory indices, n of them; owned by whoever made it */
} am_macro;

/* A run resumed (--resume): the counters to count on from and the
 * planner's saved state (checkpoint.h reads them from a file). */
typedef struct am_search_resume {
    am_search_counters counters;
    unsigned char *blob; /* size bytes; owned by whoever read it */
    size_t size;
} am_search_resume;

typedef struct am_search_config {
    unsigned jobs;                       /* evaluation threads, >= 1 */
    uint64_t seed;
    double time_limit;                   /* s; 0: none */
    volatile sig_atomic_t *stop;         /* set by a signal handler, or NULL */
    size_t n_macros;
    const am_macro *macros;              /* borrowed for the search's life */
    /* The run's consumers (events.h): every progress report and checkpoint
     * goes to them; NULL: none. Borrowed. */
    am_events *events;
    /* --checkpoint: ask the planner for its state every how many
     * generations (0: never); the CHECKPOINT event carries it. */
    uint64_t checkpoint_every;
    /* --resume: the state read back (its counters are restored by
     * am_search_new; the planner gets its blob), or NULL. Borrowed. */
    const am_search_resume *resume;
    /* --islands (amplan-mpi): the planner's migrate calls go here (the
     * search API's migrate, planner.h); NULL: no islands. */
    size_t (*migrate)(void *ctx, uint64_t generation, const uint32_t *best, size_t best_len,
                      uint32_t *in, size_t cap);
    void *migrate_ctx;
    /* The search API's simplify (ABI 1.6): --simplify-window,
     * --simplify-budget, canonical grabs, and --no-simplify (off). */
    size_t simplify_window;
    uint64_t simplify_budget;
    int simplify_canonical, simplify_off;
} am_search_config;

/* Build a search on an open session whose planner and fitness plugins are
 * loaded: makes one robot instance per job beyond the session's, and the
 * fitness instance. Macros naming a module the task filters removed are
 * dropped (reported through *n_dropped, which may be NULL). */
am_status am_search_new(am_session *ses, const am_search_config *cfg, am_search **out,
                        size_t *n_dropped, am_error *err);
void am_search_free(am_search *s); /* NULL is a no-op */

/* The table a planner receives. */
const am_search_api *am_search_table(void);

/* Search modules: the first am_search_n_primitive() are the kept inventory
 * modules in inventory order, the rest are macros. */
size_t am_search_n_primitive(const am_search *s);
/* Inventory index of kept primitive slot i, or of the slot for inventory
 * module m (returns -1 if m was removed). */
uint32_t am_search_slot_module(const am_search *s, uint32_t slot);
long am_search_module_slot(const am_search *s, uint32_t module);
/* The inventory modules of slot, into out (cap entries; NULL when cap is 0); returns how many
 * (may exceed cap, then out holds the first cap). */
size_t am_search_slot_expand(const am_search *s, uint32_t slot, uint32_t *out, size_t cap);
/* The macro of slot, or NULL for a primitive slot. */
const am_macro *am_search_slot_macro(const am_search *s, uint32_t slot);

/* Figures for the summary. */
uint64_t am_search_evaluations(const am_search *s);
uint64_t am_search_steps(const am_search *s);       /* robot applications made */
uint64_t am_search_cached_steps(const am_search *s); /* applications saved by the cache */
uint64_t am_search_generations(const am_search *s);  /* from the last report */
/* The first report whose best plan reached the goal: its generation and the
 * evaluations counted then (0, 0 if none did). */
uint64_t am_search_goal_generation(const am_search *s);
/* The start state already reaches every stage: the empty plan is the plan. */
int am_search_start_is_goal(const am_search *s);
uint64_t am_search_goal_evaluations(const am_search *s);
double am_search_elapsed(const am_search *s);        /* s since am_search_new */
/* am_search_elapsed at the first report reaching the goal (0 if none did). */
double am_search_goal_elapsed(const am_search *s);
int am_search_interrupted(const am_search *s);       /* a signal asked to stop */
int am_search_timed_out(const am_search *s);

/* One simulated step of a trace. */
typedef struct am_trace_step {
    uint32_t module;   /* inventory index */
    long macro;        /* the search slot of the macro it came from, or -1 */
    am_step step;      /* the robot's record; step.ok == 0 for the failing one */
    am_state_desc desc;/* the state after it (the unchanged state if it failed) */
    size_t stage;      /* stage worked on after it */
} am_trace_step;

/* A plan simulated step by step, for outputs and replays. */
typedef struct am_trace {
    am_state_desc start;
    size_t n;              /* steps simulated, including a failing one */
    am_trace_step *step;   /* n of them; owned, freed by am_trace_free */
    int reached;           /* every stage reached (the plan stops there) */
    int failed;            /* step[n-1] was infeasible */
    am_fitness_terms terms;
    double fitness;
    double peak_torque;    /* N*m over the feasible steps */
    double power;          /* W*step, summed */
    /* The robot's states: the start, then the state after each feasible
     * step (n_states of them, robot state_size() bytes each); owned. */
    size_t n_states, state_size;
    unsigned char *states;
} am_trace;

/* Simulate inventory modules modules[0..n) from the start, recording every
 * step; slot_of[i] (or NULL) gives the macro slot each came from. */
am_status am_search_trace(am_search *s, const uint32_t *modules, const long *slot_of, size_t n,
                          am_trace *out, am_error *err);
void am_trace_free(am_trace *t);

#endif /* AMPLAN_CORE_SEARCH_H */
