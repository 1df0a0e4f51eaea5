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


static am_status support_create(const am_host *host, const am_params *params,
                                const am_task_view *task, void **out, am_error *err)
{
    (void)host, (void)params, (void)task;
    return am_sdk_new(1, out, err, "support filter"); /* no settings */
}

static void support_configure(void *inst, const am_robot_view *robot, const void *state,
                              const am_state_desc *desc, uint8_t *keep)
{
    (void)inst, (void)state;
    const am_robot_def *d = robot->def;
    if (!d->module_action || !d->reach)
        return;
    am_robot_reach reach;
    d->reach(robot->inst, &reach);
    uint32_t n_limbs = am_sdk_limbs(desc, AM_ROBOT_MAX_LIMBS);
    uint32_t held = 0;
    for (uint32_t l = 0; l < n_limbs; l++)
        held += desc->limb[l].contact >= 0;
    size_t n = d->n_modules(robot->inst);
    for (size_t i = 0; i < n; i++) {
        am_module_action a;
        if (!am_sdk_kept_action(robot, keep, i, &a) ||
            (a.kind != AM_ACTION_RELEASE && a.kind != AM_ACTION_GRASP) || a.limb < 0 ||
            (uint32_t)a.limb >= n_limbs)
            continue;
        int holds = desc->limb[a.limb].contact >= 0;
        if (a.kind == AM_ACTION_RELEASE && !holds)
            keep[i] = 0;
        else if (holds && held - 1 < reach.min_support)
            keep[i] = 0; /* a release, or a grasp that lets go first */
    }
}

AM_SDK_FILTER(support_def, "support", "0.1.0",
              "configuration filter: drop releases and regrasps that lose support", NULL, 0,
              AM_FILTER_CONFIG, support_create, NULL, support_configure)
