/* amplan fitness plugins: score a simulated plan from robot-neutral terms.
 *
 * The robot reports per-step terms (robot.h: am_step, am_progress); the core
 * evaluator sums them into am_fitness_terms and the fitness plugin turns them
 * into one number, larger is better. Weights come from the task's `fitness:`
 * section as the plugin's parameters. The plugin knows nothing of the robot.
 */
#ifndef AMPLAN_FITNESS_H
#define AMPLAN_FITNESS_H

#include "plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The terms of one evaluated plan (paper, equation 2). A plan is simulated
 * up to its end, its first infeasible module, or the step that reaches the
 * final goal, whichever comes first; the terms cover those steps. */
typedef struct am_fitness_terms {
    double d_body;    /* m: for each stage worked on (sub-goals in order, then
                         the goal), the body's distance to the stage's target
                         when the stage began minus its distance when it was
                         reached or the plan ended; summed */
    double d_limbs;   /* m: the same for the limbs' summed distances */
    double power;     /* W*step: the robot's holding power, summed over steps */
    double reached;   /* stages reached, in order (d of equation 2) */
    double length;    /* modules simulated (macros expanded) */
    double stability; /* mean of the robot's per-step stability factor */
    size_t stage;     /* the stage being worked on at the end (n_stages: done) */
    size_t n_stages;
    int failed;       /* the plan stopped at an infeasible module */
    int goal;         /* every stage was reached */
} am_fitness_terms;

typedef struct am_fitness_def {
    am_plugin_header header; /* kind AM_KIND_FITNESS */

    am_status (*create)(const am_host *host, const am_params *params, void **out,
                        am_error *err);
    void (*destroy)(void *inst); /* NULL is a no-op */
    /* Larger is better. Must be a pure function of terms: it is called from
     * several threads at once, with one instance. */
    double (*score)(void *inst, const am_fitness_terms *terms);
} am_fitness_def;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_FITNESS_H */
