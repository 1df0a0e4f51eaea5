/* The rover model: every number of rover.yaml (README.md beside this file
 * says where each comes from), in SI. */
#ifndef ROVER_MODEL_H
#define ROVER_MODEL_H

#include <amplan/plugin.h>

enum { ROVER_SHOULDER, ROVER_ELBOW, ROVER_N_JOINTS };

typedef struct rover_range {
    double lo, hi; /* rad, lo < hi */
} rover_range;

typedef struct rover_model {
    double gravity;          /* m/s^2, along -y */
    /* Chassis: a box in the body frame, whose origin is the midpoint of the
     * wheel centres and whose x axis runs from the rear wheel to the front. */
    double chassis_length, chassis_height, clearance, chassis_mass;
    double wheel_radius, wheel_base, wheel_mass;
    double shoulder[2];      /* body frame */
    double link_length[ROVER_N_JOINTS], link_mass[ROVER_N_JOINTS];
    double link_com[ROVER_N_JOINTS]; /* fraction of the length from the joint */
    double link_radius;
    rover_range range[ROVER_N_JOINTS];
    double stowed[ROVER_N_JOINTS];
    double torque_limit[ROVER_N_JOINTS];  /* N*m at the joint */
    double torque_constant, gear_ratio, resistance; /* arm motors: N*m/A, 1, ohm */
    double tip_margin;       /* m: the centre of mass stays this far inside the wheels */
    /* The energy model (README.md, "Power"). */
    double power_limit;      /* W, the most the power system delivers */
    double idle_power;       /* W, always drawn */
    double drive_speed;      /* m/s */
    double drive_efficiency; /* 0..1 */
    double rolling_resistance;
    double gripper_power;    /* W, while grabbing */
    /* Derived by rover_model_load. */
    double total_mass;       /* kg, without samples */
} rover_model;

/* Read the model from root (a rover.yaml tree) with the host's reader t.
 * Returns AM_OK, or AM_ERR_INPUT with the offending node's file:line:col. */
am_status rover_model_load(const am_tree *t, const am_node *root, rover_model *out,
                           am_error *err);

#endif /* ROVER_MODEL_H */
