/* amplan plugin SDK: header-only helpers for filter plugins, for the loop
 * every filter runs over the inventory (a kept module's action; whether it
 * grasps a named contact; how many limbs a state's description gives).
 * static inline only, like plugin_util.h: a filter that includes it links
 * nothing of amplan. */
#ifndef AMPLAN_SDK_FILTER_UTIL_H
#define AMPLAN_SDK_FILTER_UTIL_H

#include "../filter.h"
#include "plugin_util.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 and module i's action in *a if keep[i] is set (the robot must have
 * module_action); 0 for a module already removed, *a then untouched. */
static inline int am_sdk_kept_action(const am_robot_view *robot, const uint8_t *keep, size_t i,
                                     am_module_action *a)
{
    if (!keep[i])
        return 0;
    robot->def->module_action(robot->inst, i, a);
    return 1;
}

/* Whether a is a grasp of a named contact below n_contacts (not one the
 * robot chooses when applying it). */
static inline int am_sdk_named_grasp(const am_module_action *a, size_t n_contacts)
{
    return a->kind == AM_ACTION_GRASP && a->contact >= 0 && (size_t)a->contact < n_contacts;
}

/* The limbs of desc a filter may index: n_limbs, at most cap and
 * AM_ROBOT_MAX_LIMBS. */
static inline uint32_t am_sdk_limbs(const am_state_desc *desc, uint32_t cap)
{
    uint32_t n = desc->n_limbs < cap ? desc->n_limbs : cap;
    return n < AM_ROBOT_MAX_LIMBS ? n : AM_ROBOT_MAX_LIMBS;
}

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_SDK_FILTER_UTIL_H */
