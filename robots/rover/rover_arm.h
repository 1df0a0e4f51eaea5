/* The sampling arm's kinematics and the rover's statics: joint hold torques,
 * centre of mass, tip-over, power. */
#ifndef ROVER_ARM_H
#define ROVER_ARM_H

#include "rover_model.h"
#include "rover_terrain.h"

typedef struct rover_arm_points {
    double shoulder[2], elbow[2], tip[2]; /* m, world */
} rover_arm_points;

void rover_arm_fk(const rover_model *m, const am_pose *body, const double q[2],
                  rover_arm_points *out);

typedef enum rover_ik_status {
    ROVER_IK_OK = 0,
    ROVER_IK_TOO_FAR,   /* beyond link1 + link2 */
    ROVER_IK_TOO_CLOSE, /* inside |link1 - link2| */
    ROVER_IK_RANGE      /* reachable only outside a joint's range */
} rover_ik_status;

/* Joint angles putting the gripper tip at target (world) with the elbow up
 * (q2 < 0). On ROVER_IK_RANGE *joint names the joint out of range and q
 * holds the angles found. */
rover_ik_status rover_arm_ik(const rover_model *m, const am_pose *body, const double target[2],
                             double q[2], int *joint);

/* Static load of one configuration. */
typedef struct rover_statics {
    double torque[ROVER_N_JOINTS]; /* N*m the motors hold against gravity */
    double ratio;                  /* largest |torque| / limit */
    int ratio_joint;
    double com[2];                 /* m, world, whole rover with what it carries */
    double mass;                   /* kg, likewise */
    double tip;                    /* |com x - mid contact x| / half the contact span */
    int tips;                      /* com within tip_margin of a contact, or outside */
    double hold_power;             /* W, the arm motors' copper losses */
} rover_statics;

/* Statics of the rover at stance with arm angles q, payload kg in the
 * gripper and stored kg in the sample bin (at the chassis' centre). limit
 * holds the joints' torque limits. */
void rover_statics_solve(const rover_model *m, const rover_stance *st, const double q[2],
                         double payload, double stored, const double limit[2],
                         rover_statics *out);

/* Electrical power to drive the mass from body position a to b at the
 * model's speed, wheels only (W; 0 when the slope does the work). */
double rover_drive_power(const rover_model *m, double mass, const am_pose *a, const am_pose *b);

#endif /* ROVER_ARM_H */
