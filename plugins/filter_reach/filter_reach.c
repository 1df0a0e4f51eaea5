/* Configuration filter "reach": in a state, remove a limb's grasp of a named
 * contact that cannot succeed: the contact lies outside the limb's reach
 * annulus [min, max] around its root (robot.h, am_limb_reach), another limb
 * holds it, or the limb already holds it.
 */
#include <amplan/filter.h>
#include <amplan/sdk/filter_util.h>

#include <math.h>
#include <stdlib.h>

#include "limb_modules.h"

static am_status reach_create(const am_host *host, const am_params *params,
                              const am_task_view *task, void **out, am_error *err)
{
    (void)host, (void)params, (void)task;
    /* No settings: the instance holds what the robot says of the task. */
    return limb_modules_new(out, err, "reach filter");
}

/* hypot(dx, dy) in [min, max]. The squared distance settles the clear
 * cases first (hypot costs several times more, and this runs for every
 * grasp in every state a planner expands); its margin, 1e-9 relative, is
 * far above either computation's rounding error, so the verdict is always
 * hypot's own. */
static int within_reach(double dx, double dy, const am_limb_reach *r)
{
    const double m = 1e-9;
    double d2 = dx * dx + dy * dy;
    double out_lo = r->min * (1 - m), out_hi = r->max * (1 + m);
    double in_lo = r->min * (1 + m), in_hi = r->max * (1 - m);
    if (d2 < out_lo * out_lo || d2 > out_hi * out_hi)
        return 0;
    if (d2 >= in_lo * in_lo && d2 <= in_hi * in_hi)
        return 1;
    double dist = hypot(dx, dy);
    return !(dist < r->min || dist > r->max);
}

static void reach_configure(void *inst, const am_robot_view *robot, const void *state,
                            const am_state_desc *desc, uint8_t *keep)
{
    (void)state;
    const am_robot_def *d = robot->def;
    if (!d->module_action || !d->n_contacts || !d->contact_at || !d->reach)
        return;
    /* The reach, the grasps and the contacts' places: once per task. */
    const limb_modules *t = limb_modules_get(inst, robot);
    if (!t)
        return;
    const am_robot_reach *rl = &t->reach;
    uint32_t n_limbs = desc->n_limbs < rl->n_limbs ? desc->n_limbs : rl->n_limbs;
    if (n_limbs > AM_ROBOT_MAX_LIMBS)
        n_limbs = AM_ROBOT_MAX_LIMBS;
    for (size_t e = 0; e < t->n; e++) {
        const limb_module *lm = &t->m[e];
        const size_t i = lm->module;
        const am_module_action a = lm->action;
        if (!keep[i] || !lm->has_at || a.limb < 0 || (uint32_t)a.limb >= n_limbs)
            continue;
        /* Held by any limb, this one included: the grasp cannot take it. */
        int held = 0;
        for (uint32_t l = 0; l < desc->n_limbs && l < AM_ROBOT_MAX_LIMBS; l++)
            held |= desc->limb[l].contact == a.contact;
        if (held) {
            keep[i] = 0;
            continue;
        }
        const am_limb_desc *limb = &desc->limb[a.limb];
        if (limb->n_points < 1)
            continue;
        const am_limb_reach *r = &rl->limb[a.limb];
        if (!within_reach(lm->at[0] - limb->point[0][0], lm->at[1] - limb->point[0][1], r))
            keep[i] = 0;
    }
}

static const am_filter_def reach_def = {
    .header = AM_PLUGIN_HEADER(AM_KIND_FILTER, am_filter_def, "reach", "0.1.0",
                               "configuration filter: drop grasps out of a limb's reach or of "
                               "held contacts",
                               NULL, 0),
    .stage = AM_FILTER_CONFIG,
    .create = reach_create,
    .destroy = limb_modules_delete,
    .configure = reach_configure,
    .reads = AM_FILTER_READS_GEOMETRY, /* contacts and limb roots only */
};

AM_SDK_ENTRY(reach_def)
