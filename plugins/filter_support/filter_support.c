/* Configuration filter "support": in a state, remove the releases and grasps
 * that would leave fewer contacts held than the robot's min_support (robot.h,
 * am_robot_reach), and releases by a limb that holds nothing.
 *
 * A grasp by a limb that holds a contact counts as a release first: the limb
 * lets go before it swings, so the other limbs must hold the robot meanwhile
 * (robots/libra/README.md: "a leg still on a peg releases it first").
 */
#include <amplan/filter.h>
#include <amplan/sdk/filter_util.h>


#include "limb_modules.h"

static am_status support_create(const am_host *host, const am_params *params,
                                const am_task_view *task, void **out, am_error *err)
{
    (void)host, (void)params, (void)task;
    /* No settings: the instance holds what the robot says of the task. */
    return limb_modules_new(out, err, "support filter");
}

static void support_configure(void *inst, const am_robot_view *robot, const void *state,
                              const am_state_desc *desc, uint8_t *keep)
{
    (void)state;
    const am_robot_def *d = robot->def;
    if (!d->module_action || !d->reach)
        return;
    /* min_support and the releases and grasps: once per task. */
    const limb_modules *t = limb_modules_get(inst, robot);
    if (!t)
        return;
    uint32_t n_limbs = desc->n_limbs < AM_ROBOT_MAX_LIMBS ? desc->n_limbs : AM_ROBOT_MAX_LIMBS;
    uint32_t held = 0;
    for (uint32_t l = 0; l < n_limbs; l++)
        held += desc->limb[l].contact >= 0;
    for (size_t e = 0; e < t->n; e++) {
        const size_t i = t->m[e].module;
        const am_module_action a = t->m[e].action;
        if (!keep[i] || a.limb < 0 || (uint32_t)a.limb >= n_limbs)
            continue;
        int holds = desc->limb[a.limb].contact >= 0;
        if (a.kind == AM_ACTION_RELEASE && !holds)
            keep[i] = 0;
        else if (holds && held - 1 < t->reach.min_support)
            keep[i] = 0; /* a release, or a grasp that lets go first */
    }
}

static const am_filter_def support_def = {
    .header = AM_PLUGIN_HEADER(AM_KIND_FILTER, am_filter_def, "support", "0.1.0",
                               "configuration filter: drop releases and regrasps that lose "
                               "support",
                               NULL, 0),
    .stage = AM_FILTER_CONFIG,
    .create = support_create,
    .destroy = limb_modules_delete,
    .configure = support_configure,
    .reads = AM_FILTER_READS_GEOMETRY, /* which limbs hold: contacts only */
};

AM_SDK_ENTRY(support_def)
