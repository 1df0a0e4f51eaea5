/* LIBRA's dynamic replay (robot.h's dynamic_replay): a plan's states driven
 * through the simulation plugin's dynamic world, one module at a time, with
 * the peak joint torque and "held" measured while each state is held.
 */
#ifndef LIBRA_DYNAMIC_H
#define LIBRA_DYNAMIC_H

#include <amplan/sim.h>

#include "libra_model.h"
#include "libra_task.h"

/* What the replay needs of a LIBRA instance; all borrowed. sim_inst must
 * have been created from libra_geometry_init's model of model and task. */
typedef struct libra_dynamic_world {
    const libra_model *model;
    const libra_task *task;
    const am_sim_def *sim;
    void *sim_inst;
} libra_dynamic_world;

/* Replay states[0..n) (libra_state blocks; states[0] the start, each next
 * one the result of one module) and write, for each state i, the largest
 * |joint torque| measured while holding it to peak[i] (N*m) and whether
 * every grasp held and the robot stayed where the joints put it to held[i].
 * Between states the grasps change in the module's order: a leg leaving a
 * peg lets go first, every joint is driven to the next state's angles (the
 * body moves as the pinned legs move it), and a leg taking a peg grabs it
 * at the end of its swing. Returns AM_OK, or the simulation's error (in err,
 * naming the state). */
am_status libra_dynamic_replay(const libra_dynamic_world *w, const void *const *states,
                               size_t n, double *peak, int *held, am_error *err);

#endif /* LIBRA_DYNAMIC_H */
