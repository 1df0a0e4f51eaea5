/* amplan plugin SDK: header-only helpers for robot plugins that need a
 * simulation plugin (the host's am_sim_api): check that the run has one,
 * and start an instance of it with the robot's model. static inline only,
 * like plugin_util.h: a robot that includes it links nothing of amplan. */
#ifndef AMPLAN_SDK_ROBOT_UTIL_H
#define AMPLAN_SDK_ROBOT_UTIL_H

#include "../sim.h"
#include "plugin_util.h"

#ifdef __cplusplus
extern "C" {
#endif

/* AM_OK if host hands the robot a simulation plugin; else AM_ERR_PLUGIN
 * and "WHO needs a simulation plugin (SIM)" (SIM: the one the descriptor
 * names). */
static inline am_status am_sdk_need_sim(const am_host *host, const char *who, const char *sim,
                                        am_error *err)
{
    if (host && host->sim && host->sim->def)
        return AM_OK;
    return am_sdk_fail(err, AM_ERR_PLUGIN, "%s needs a simulation plugin (%s)", who, sim);
}

/* Create the host's simulation plugin with its run parameters for model
 * (borrowed: the simulation copies what it keeps) into *inst, which the
 * robot destroys with host->sim->def->destroy. On failure *inst is NULL and
 * err says "the simulation could not start: " and the simulation's reason,
 * with AM_ERR_PLUGIN. host must have a simulation (am_sdk_need_sim). */
static inline am_status am_sdk_sim_start(const am_host *host, const am_sim_model *model,
                                         void **inst, am_error *err)
{
    am_error serr = {AM_OK, 0, 0, {0}, {0}};
    if (host->sim->def->create(host, host->sim->params, model, inst, &serr) == AM_OK)
        return AM_OK;
    *inst = NULL;
    return am_sdk_fail(err, AM_ERR_PLUGIN, "the simulation could not start: %.900s", serr.msg);
}

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_SDK_ROBOT_UTIL_H */
