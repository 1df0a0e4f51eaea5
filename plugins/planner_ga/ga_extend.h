/* The GA's extension search: the local search of the memetic GA that carries
 * a stalled best plan across a plateau of its fitness.
 *
 * The paper's fitness rewards the body's and the feet's progress toward the
 * stage's target. Where the way on first needs modules that earn nothing
 * (LIBRA's H task: the body turns some 100 degrees at SG1 before it can move
 * along the cross bar), no operator of the paper's GA is rewarded for the
 * first of them, and the population stays at the plateau's edge
 * (plugins/planner_ga/README.md, "Departures", has the numbers). This search
 * starts where the best plan stops and expands states best first by
 * f = g + weight * h (the search API's heuristic: a lower bound on the
 * modules to the goal through every later stage), never twice the same state
 * (by key), until it reaches the goal or has expanded budget states. */
#ifndef PLANNER_GA_EXTEND_H
#define PLANNER_GA_EXTEND_H

#include <amplan/planner.h>

#include <stddef.h>
#include <stdint.h>

typedef struct ga_extend_result {
    size_t len;       /* modules written to out */
    int goal;         /* out reaches the goal */
    size_t expanded;  /* states expanded */
    double h_from, h_to; /* the heuristic at the start and at the end of out */
} ga_extend_result;

/* From search state start (api->state_size() bytes), search as above and
 * write to out (cap entries) the modules to the goal, or, when the budget
 * runs out first, to the state of least heuristic found (ties: the fewest
 * modules, then the first found), which may be start itself (len 0). Needs
 * the ABI 1.3 heuristic (the caller checks api->size). Deterministic: a
 * function of start and the search. Fails on a plugin failure or when out of
 * memory. */
am_status ga_extend(const am_search_api *api, am_search *s, const void *start, size_t budget,
                    double weight, uint32_t *out, size_t cap, ga_extend_result *res,
                    am_error *err);

#endif
