/* The GA's operators (initial plans, tail crossover, mutation, roulette
 * selection), apart from the run loop so tests can drive each one with a
 * fixed seed. Every random draw goes through the caller's ga_rng. */
#ifndef PLANNER_GA_OPS_H
#define PLANNER_GA_OPS_H

#include <amplan/planner.h>

#include <stddef.h>
#include <stdint.h>

#include "ga_rng.h"

/* The worst plan's roulette weight, as a fraction of the generation's
 * fitness range: positive so it can still mate, small so the best mate
 * more often. */
#define GA_ROULETTE_EPS 0.05

/* The run's ranking of the plan it returns, by (reaches the goal, fitness):
 * 1 if a beats b. A plan that reaches the goal beats every one that does not,
 * whatever their scores, so the best plan is never given up for a higher
 * score that does not reach the goal. */
int ga_better(const am_eval *a, const am_eval *b);

/* Where a plan stops being useful: the index of its failing entry if it
 * failed (that entry is cut off), else its length (it ran out, or it reached
 * the goal at its last entry). Never more than len. */
size_t ga_failure_point(size_t len, const am_eval *e);

/* Draw the tail-crossover cuts. With probability p_anywhere both are uniform
 * over the whole plans, c1 in [0, len_a], c2 in [0, len_b]; otherwise c1 in
 * [max(0, F_a - window), F_a] and c2 in [max(0, F_b - window),
 * min(len_b, F_b + window)]. */
void ga_cut_points(ga_rng *r, size_t len_a, const am_eval *ea, size_t len_b,
                   const am_eval *eb, size_t window, double p_anywhere, size_t *c1,
                   size_t *c2);

/* child = a[0:c1] ++ b[c2:len_b], truncated to max_len. If that is empty or
 * b's tail is empty (c2 == len_b), 1..window uniformly random modules of
 * 0..n_modules-1 are appended so the child tries something new. child holds
 * max_len entries; returns its length (>= 1 when max_len >= 1). */
size_t ga_tail_child(ga_rng *r, const uint32_t *a, size_t c1, const uint32_t *b,
                     size_t len_b, size_t c2, size_t window, size_t n_modules,
                     size_t max_len, uint32_t *child);

/* Cuts then child, as above. */
size_t ga_crossover(ga_rng *r, const uint32_t *a, size_t len_a, const am_eval *ea,
                    const uint32_t *b, size_t len_b, const am_eval *eb, size_t window,
                    double p_anywhere, size_t n_modules, size_t max_len, uint32_t *child);

/* Each of the n plans, with probability rate, gets one uniformly chosen
 * position replaced by a different module (uniform over the other
 * n_modules-1; nothing changes when there is only one module). Plans of
 * length 0 are left alone. Returns how many plans were mutated. */
size_t ga_mutate(ga_rng *r, uint32_t *const *plans, const size_t *lens, size_t n,
                 double rate, size_t n_modules);

/* Each of the n plans of two or more modules, with probability rate, loses
 * one uniformly chosen position (lens[i] shrinks by one): the way a plan
 * that already works gets shorter. Returns how many plans lost a module. */
/* The search API has the ABI 1.6 growth call (am_search_api.grow). */
int ga_api_grow(const am_search_api *api);

/* The growth operator through the core's growth call: the request for
 * child = a[0:c1] ++ a feasible walk of 1..grow_length modules (truncated
 * to max_len), up to tries admitted modules per position. Draws the tail's
 * length, then the walk's seed, from r. child holds max_len entries. */
void ga_grow_request(ga_rng *r, const uint32_t *a, size_t c1, size_t grow_length, size_t tries,
                     size_t max_len, uint32_t *child, am_grow_request *req);

/* Grow the n requests in one call (on the core's threads), then, in request
 * order, give a child that is still empty one uniformly random module of
 * n_modules drawn from r, as ga_grow_child does. len[i] gets child i's
 * length. */
am_status ga_grow_batch(ga_rng *r, const am_search_api *api, am_search *s, am_grow_request *req,
                        size_t n, size_t n_modules, size_t *len, am_error *err);

size_t ga_delete(ga_rng *r, uint32_t *const *plans, size_t *lens, size_t n, double rate);

/* Roulette weights w_i = f_i - f_min + eps, eps = GA_ROULETTE_EPS * (f_max -
 * f_min) or 1e-9 when every fitness is equal; a non-finite fitness gets eps.
 * Writes the running sums to cum[0..n-1] (n >= 1) and returns the total. */
double ga_roulette_prepare(const double *fitness, size_t n, double *cum);

/* An index drawn with probability w_i / total from ga_roulette_prepare's
 * running sums. */
size_t ga_roulette_pick(ga_rng *r, const double *cum, size_t n);

/* Work buffers for ga_init_plan, owned by the caller: two search states of
 * api->state_size() bytes and n_modules() admitted entries. */
typedef struct ga_init_buffers {
    void *state, *next;
    uint32_t *admitted;
} ga_init_buffers;

/* Build one initial plan from the start state, module by module: a target
 * length is drawn in [1, init_length]; at each position up to init_tries
 * distinct admitted modules are tried in random order until one is feasible.
 * Stops at the goal, at the target length, or when no try succeeds. A plan
 * that could not take a single feasible step gets one uniformly random
 * module so no chromosome is empty. plan holds init_length entries. */
am_status ga_init_plan(ga_rng *r, const am_search_api *api, am_search *s,
                       size_t init_length, size_t init_tries, const ga_init_buffers *buf,
                       uint32_t *plan, size_t *len, am_error *err);

/* The growth operator: child = a[0:c1] ++ a feasible random walk of
 * 1..grow_length modules (drawn like an initial plan's, up to tries admitted
 * modules per position) from the state after a[0:c1], which the core's
 * cache usually holds. Truncated to max_len; never empty. */
am_status ga_grow_child(ga_rng *r, const am_search_api *api, am_search *s, const uint32_t *a,
                        size_t c1, size_t grow_length, size_t tries, size_t max_len,
                        const ga_init_buffers *buf, uint32_t *child, size_t *len,
                        am_error *err);

#endif
