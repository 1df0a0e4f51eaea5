/* What a run of the plan simplifier did (simplify.h), apart so the search's
 * insides (search_internal.h) can hold one without including the
 * simplifier. */
#ifndef AMPLAN_CORE_SIMPLIFY_RESULT_H
#define AMPLAN_CORE_SIMPLIFY_RESULT_H

#include <stddef.h>
#include <stdint.h>

/* What a run of the simplifier did; lengths in modules (macros expanded). */
typedef struct am_simplify_result {
    int done;               /* 0: the plan was left alone (why says why) */
    char why[128];
    size_t from, to;
    size_t loops, loop_modules;         /* stretches cut, modules they held */
    size_t shortcuts, shortcut_modules; /* segments replaced, modules saved */
    size_t refused;                     /* candidates refused as worse */
    size_t canonical;                   /* grasps rewritten */
    int budget_spent;
    uint64_t steps;                     /* modules the simplifier applied (its evaluations aside) */
    double seconds;
    double peak_from, peak_to;          /* N*m */
    double power_from, power_to;        /* W*step */
} am_simplify_result;

#endif /* AMPLAN_CORE_SIMPLIFY_RESULT_H */
