/* Test support: facts about a LIBRA plan file that do not depend on which
 * plan a planner found, for checks beside the numbers tests pin: does it
 * repeat a state, do its joints stay within the model's ranges, which joint
 * carries the most torque and where a limit is first passed. */
#ifndef AMPLAN_TEST_PLAN_CHECK_H
#define AMPLAN_TEST_PLAN_CHECK_H

#include <stddef.h>

#define AM_TEST_LEGS 3

typedef struct am_test_plan_facts {
    size_t steps;          /* trace steps after the start (a failing one included) */
    size_t states;         /* states in the trace: the start and each feasible step */
    int reached;           /* result: reached */
    long failed_step;      /* result: failed_step, -1 when ~ */
    char failure[256];     /* result: failure, "" when ~ */
    long length;           /* result: length */
    size_t modules;        /* ids in modules: [...] */
    size_t repeated;       /* states equal to an earlier one (pegs, body pose within 1e-6) */
    int held_last;         /* legs holding a peg in the trace's last state */
    size_t outside_limits; /* joint angles outside the plan's model's ranges */
    double peak_torque;    /* N*m: the largest |torque| of any joint in any state */
    double result_peak;    /* N*m: result: peak_torque */
    /* The first state (trace step) where some |torque| exceeds the limit
     * given, its 1-based leg and its joint ("hip", "knee"); step -1: none. */
    long over_step;
    int over_leg;
    const char *over_joint;
} am_test_plan_facts;

/* Read the plan file path (amplan-plan/1, robot libra) through the core's
 * YAML reader and fill *out; torque_limit in N*m (0: no limit check). Fails
 * the calling cmocka test if the file cannot be read or is malformed. */
void am_test_plan_facts_of(const char *path, double torque_limit, am_test_plan_facts *out);

/* The LIBRA plugin's default libra.model. */
#define AM_TEST_LIBRA_DEFAULT_MODEL "premises"

/* The joint ranges the LIBRA model file gives, deg: model is a libra.model
 * value (a name, robots/libra/models/NAME.yaml, or a path, relative to the
 * source tree unless absolute), NULL for the default;
 * range[leg][joint][0 lo, 1 hi], joint 0 the hip, 1 the knee. */
void am_test_libra_ranges(const char *model, double range[AM_TEST_LEGS][2][2]);

#endif
