/* LIBRA's geometry as the simulation plugin sees it: the model description
 * (a triangular body, six capsule links, revolute hips and knees, circular
 * pegs) and the interference check of a configuration through the sim's
 * overlap query. Item numbering: body 0, leg i link j at 1 + 2 i + j, peg k at
 * LIBRA_N_BODIES + k.
 */
#ifndef LIBRA_GEOMETRY_H
#define LIBRA_GEOMETRY_H

#include <amplan/sim.h>

#include "libra_kinematics.h"
#include "libra_task.h"

#define LIBRA_N_BODIES (1 + 2 * LIBRA_N_LEGS)
#define LIBRA_LINK_ITEM(leg, j) (1u + 2u * (unsigned)(leg) + (unsigned)(j))

typedef struct libra_geometry {
    am_sim_body bodies[LIBRA_N_BODIES];
    am_sim_joint joints[2 * LIBRA_N_LEGS];
    am_sim_obstacle pegs[LIBRA_MAX_PEGS];
    char peg_names[LIBRA_MAX_PEGS][16];
    am_sim_model model;
} libra_geometry;

/* Fill g (which must not move afterwards: the model points into it). */
void libra_geometry_init(libra_geometry *g, const libra_model *m, const libra_task *task);

/* Poses of the seven bodies for the body at pose and joint angles q. */
void libra_geometry_poses(const libra_model *m, const am_pose *body,
                          double q[LIBRA_N_LEGS][LIBRA_N_JOINTS],
                          am_pose poses[LIBRA_N_BODIES]);

/* libra_geometry_poses with the legs' forward kinematics given: pt[leg]
 * must be libra_fk_legs(m, body, q) (the same bits). */
void libra_geometry_poses_fk(const libra_model *m, const am_pose *body,
                             const double q[LIBRA_N_LEGS][LIBRA_N_JOINTS],
                             const libra_leg_points pt[LIBRA_N_LEGS],
                             am_pose poses[LIBRA_N_BODIES]);

/* Name item for a person: "body", "leg 2 link 1", "peg 17". */
const char *libra_item_name(const libra_task *task, uint32_t item, char *buf, size_t size);

#endif /* LIBRA_GEOMETRY_H */
