/* LIBRA leg kinematics: forward (joint angles to hip, knee and foot points)
 * and inverse (a foot target to joint angles, with the leg's one knee bend
 * side), in world coordinates (m, rad). Angle convention in libra_model.h.
 *
 * All functions are pure: no allocation, no state, safe on any thread.
 */
#ifndef LIBRA_KINEMATICS_H
#define LIBRA_KINEMATICS_H

#include <amplan/sim.h> /* am_pose */
#include <stddef.h>

#include "libra_model.h"

/* The points of one leg, world frame, m. */
typedef struct libra_leg_points {
    double hip[2];
    double knee[2];
    double foot[2];
} libra_leg_points;

/* The cosine and sine of a body's orientation: computed once per pose and
 * handed to the _rot functions below, which give the same bits as their
 * plain versions (these compute exactly this pair themselves). */
typedef struct libra_rot {
    double c, s;
} libra_rot;

libra_rot libra_rot_of(const am_pose *body);

/* Hip of leg (0-based) for the body at pose: world point in out. */
void libra_hip_point(const libra_model *m, int leg, const am_pose *body, double out[2]);

/* Forward kinematics of leg (0-based) at body pose and joint angles q1, q2
 * (rad). Fills *out. Joint ranges are not checked. */
void libra_fk(const libra_model *m, int leg, const am_pose *body, double q1, double q2,
              libra_leg_points *out);
/* libra_fk with the body's rotation given (rot = libra_rot_of(body)). */
void libra_fk_rot(const libra_model *m, int leg, const am_pose *body, libra_rot rot, double q1,
                  double q2, libra_leg_points *out);
/* libra_fk of every leg, q[leg] its joint angles, into out[leg]: the same
 * results, for less work (the body's rotation once). */
void libra_fk_legs(const libra_model *m, const am_pose *body,
                   const double q[LIBRA_N_LEGS][LIBRA_N_JOINTS], libra_leg_points out[LIBRA_N_LEGS]);

/* Why inverse kinematics failed. */
typedef enum libra_ik_code {
    LIBRA_IK_OK = 0,
    LIBRA_IK_TOO_FAR = 1,    /* hip-foot distance > max reach (value: distance; hi: reach) */
    LIBRA_IK_TOO_CLOSE = 2,  /* distance < min reach (value: distance; lo: reach) */
    LIBRA_IK_KNEE_RANGE = 3, /* the bend the distance needs is outside the knee range
                                (value: q2; lo, hi: the range) */
    LIBRA_IK_HIP_RANGE = 4   /* the knee fits, q1 does not (value: q1; lo, hi: range) */
} libra_ik_code;

/* The outcome of libra_ik. Checks run in the order reach, knee, hip; the
 * first failure is reported. q1 and q2 hold the solution for LIBRA_IK_OK and
 * the out-of-range angles for the range failures (q2 also for the hip
 * failure); they are 0 for reach failures. */
typedef struct libra_ik_result {
    libra_ik_code code;
    double q1;       /* rad, wrapped to (-pi, pi] */
    double q2;       /* rad */
    double value;    /* the offending number: m (reach) or rad (range) */
    double lo;       /* the allowed interval, same unit as value */
    double hi;
} libra_ik_result;

/* Inverse kinematics: the joint angles putting leg's foot at the world point
 * foot for the body at pose, bending the knee to the leg's side (the model's
 * bend). Returns out->code. A distance within 1e-12 m of a reach limit is
 * treated as on it. */
libra_ik_code libra_ik(const libra_model *m, int leg, const am_pose *body,
                       const double foot[2], libra_ik_result *out);
/* libra_ik with the body's rotation given (rot = libra_rot_of(body)). */
libra_ik_code libra_ik_rot(const libra_model *m, int leg, const am_pose *body, libra_rot rot,
                           const double foot[2], libra_ik_result *out);

/* A person-readable reason for a failed IK, naming the foot's target (e.g.
 * "peg 17"): "leg 2 cannot reach peg 17: 0.341 m > 0.320 m" or "leg 1 knee
 * would be at -135.2 deg for peg 3, outside [-120.0, -10.0] deg". Writes at
 * most size bytes to buf (always NUL-terminated when size > 0) and returns
 * buf. leg is 0-based (printed 1-based). */
const char *libra_ik_describe(const libra_ik_result *r, int leg, const char *target, char *buf,
                              size_t size);

#endif /* LIBRA_KINEMATICS_H */
