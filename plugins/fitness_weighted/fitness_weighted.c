/* Fitness "weighted": the paper's equation (2),
 *   f = w1 D_body + w2 D_limbs - w3 P + w4 d - w5 LP - w6 S,
 * from the evaluator's am_fitness_terms. D_body and D_limbs are the signed
 * progress toward the stage targets (the paper writes |D_body|; with the
 * absolute value a plan walking away from the target would score), so
 * moving away lowers the score. README.md gives the units and defaults.
 */
#include <amplan/fitness.h>
#include <amplan/sdk/plugin_util.h>

#include <string.h>


enum { W_BODY, W_LIMBS, W_POWER, W_REACHED, W_LENGTH, W_STABILITY, W_N_PARAMS };

static const am_param_spec weighted_params[W_N_PARAMS] = {
    {"w_body", AM_PARAM_REAL, 10, NULL, 0, 1e6, "1/m",
     "reward per m the body moves toward the stage targets (signed: moving away costs)"},
    {"w_limbs", AM_PARAM_REAL, 10, NULL, 0, 1e6, "1/m",
     "reward per m the limbs' summed distance to the stage targets shrinks (signed)"},
    {"w_power", AM_PARAM_REAL, 0.002, NULL, 0, 1e6, "1/(W*step)",
     "penalty per W of holding power, summed over the simulated steps"},
    {"w_reached", AM_PARAM_REAL, 100, NULL, 0, 1e6, "per stage",
     "reward per goal stage reached in order (sub-goals, then the goal)"},
    {"w_length", AM_PARAM_REAL, 0.05, NULL, 0, 1e6, "per module",
     "penalty per module simulated"},
    {"w_stability", AM_PARAM_REAL, 1, NULL, 0, 1e6, "per unit of the stability factor",
     "penalty per unit of the robot's mean stability factor (larger is less stable)"},
};

typedef struct weighted {
    double w[W_N_PARAMS];
} weighted;

static const am_fitness_def weighted_def;

static am_status weighted_create(const am_host *host, const am_params *params, void **out,
                                 am_error *err)
{
    (void)host;
    double w[W_N_PARAMS] = {0};
    am_status st = am_sdk_read_params(&weighted_def.header, params, w, err);
    if (st == AM_OK && (st = am_sdk_new(sizeof(weighted), out, err, "weighted fitness")) == AM_OK)
        memcpy(((weighted *)*out)->w, w, sizeof w);
    return st;
}

static double weighted_score(void *inst, const am_fitness_terms *t)
{
    const double *w = ((const weighted *)inst)->w;
    return w[W_BODY] * t->d_body + w[W_LIMBS] * t->d_limbs - w[W_POWER] * t->power +
           w[W_REACHED] * t->reached - w[W_LENGTH] * t->length -
           w[W_STABILITY] * t->stability;
}

AM_SDK_FITNESS(weighted_def, "weighted", "0.1.0",
               "the paper's weighted sum of progress, power, goal, length and stability",
               weighted_params, W_N_PARAMS, weighted_create, weighted_score)
