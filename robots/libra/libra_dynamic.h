/* LIBRA's dynamic replay (robot.h's dynamic_replay): a plan's states driven
 * through the simulation plugin's dynamic world, one module at a time, with
 * the joint torques and "held" measured while each state is held.
 */
#ifndef LIBRA_DYNAMIC_H
#define LIBRA_DYNAMIC_H

#include <amplan/robot.h>

#include "libra_model.h"
#include "libra_task.h"

#define LIBRA_DYN_N_JOINTS (LIBRA_N_LEGS * LIBRA_N_JOINTS)

/* How the joints are driven. */
typedef enum libra_dyn_controller {
    /* The default: each joint's torque is the statics' minimax torque of the
     * configuration being moved to or held (interpolated along the motion),
     * plus the simulation's PD term, clamped at the actuator (sim.h's
     * replay_drive_ff; ABI 1.4). The world carries over from state to state. */
    LIBRA_DYN_FEEDFORWARD = 0,
    /* The first round's: velocity motors on a P-law, each state held in a
     * fresh world (for comparison; the squeeze is Box2D's). */
    LIBRA_DYN_VELOCITY = 1
} libra_dyn_controller;

/* What the replay needs of a LIBRA instance; all borrowed. sim_inst must
 * have been created from libra_geometry_init's model of model and task.
 * rate is the joints' pace along a motion (rad/s; 0: LIBRA_DYN_RATE). */
typedef struct libra_dynamic_world {
    const libra_model *model;
    const libra_task *task;
    const am_sim_def *sim;
    void *sim_inst;
    libra_dyn_controller controller;
    double rate;
} libra_dynamic_world;

#define LIBRA_DYN_RATE 1.0 /* rad/s, the default pace of a motion */

/* The full replay: out[i] (robot.h's am_dynamic_state) for state i, and, if
 * torque is not NULL, torque[i][2 leg + j] the largest |torque| of leg's
 * joint j while holding (N*m). Under LIBRA_DYN_VELOCITY held means what it
 * meant in the first round (grasps, settled, place), and fails holds only
 * those bits. Fails with AM_ERR_PLUGIN if the feedforward controller is
 * asked of a simulation without replay_drive_ff, else as below. */
am_status libra_dynamic_replay_detail(const libra_dynamic_world *w, const void *const *states,
                                      size_t n, double (*torque)[LIBRA_DYN_N_JOINTS],
                                      am_dynamic_state *out, am_error *err);

/* Replay states[0..n) (libra_state blocks; states[0] the start, each next
 * one the result of one module). Per module: a leg leaving a peg lets go
 * (with feedforward, unloaded first), every joint is driven to the next
 * state's angles (a pinned leg following the body by inverse kinematics, so
 * the joints move the body), a leg taking a peg grabs it at the end of its
 * swing; then the state is held (with feedforward in the same world, with
 * velocity motors in a fresh one at the poses reached; at the plan's poses
 * if the robot fell). For each state i, torque[i][2 leg + j] is the largest
 * |torque| of leg's joint j (0 hip, 1 knee) measured while holding (N*m),
 * and held[i] whether it held through the motion and the hold (see
 * libra_dynamic_replay_detail). Returns AM_OK, or the simulation's error in
 * err (naming the state). */
am_status libra_dynamic_replay_joints(const libra_dynamic_world *w, const void *const *states,
                                      size_t n, double (*torque)[LIBRA_DYN_N_JOINTS], int *held,
                                      am_error *err);

/* The same, with peak[i] = the largest of torque[i][*]: robot.h's
 * dynamic_replay. */
am_status libra_dynamic_replay(const libra_dynamic_world *w, const void *const *states,
                               size_t n, double *peak, int *held, am_error *err);

#endif /* LIBRA_DYNAMIC_H */
