/* amplan fitness plugins: score a simulated plan from robot-neutral terms.
 *
 * The robot reports per-step terms (robot.h: am_step, am_progress); the core
 * evaluator sums them into am_fitness_terms and the fitness plugin turns them
 * into one number, larger is better. Weights come from the task's `fitness:`
 * section as the plugin's parameters.
 */
#ifndef AMPLAN_FITNESS_H
#define AMPLAN_FITNESS_H

#include "plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The terms of one evaluated plan (paper, equation 2). */
typedef struct am_fitness_terms {
    double d_body;    /* m, distance the body moved toward the current target */
    double d_limbs;   /* m, distance the limbs moved toward the current target */
    double power;     /* W*step, power summed over the steps */
    double reached;   /* stages reached (d; sub-goals count in order) */
    double length;    /* modules in the plan up to its end or failure */
    double stability; /* the robot's stability factor, summed */
    size_t stage;     /* index of the stage being worked on */
    size_t n_stages;
    int failed;       /* the plan stopped at an infeasible module */
} am_fitness_terms;

typedef struct am_fitness_def {
    am_plugin_header header; /* kind AM_KIND_FITNESS */

    am_status (*create)(const am_host *host, const am_params *params, void **out,
                        am_error *err);
    void (*destroy)(void *inst);
    /* Larger is better. Must be a pure function of terms. */
    double (*score)(void *inst, const am_fitness_terms *terms);
} am_fitness_def;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_FITNESS_H */
