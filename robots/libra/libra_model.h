/* The LIBRA robot model: every number of a model file (robots/libra/models/NAME.yaml), in SI.
 *
 * Frames (robots/libra/README.md, "Conventions"): world x right, y up, gravity along -y; the
 * body frame's origin is the body's centroid. Leg i's hip sits at
 * circumradius * (cos phi_i, sin phi_i) in the body frame. Joint angles:
 *   q1 = angle(link 1) - (body theta + phi_i)
 *   q2 = angle(link 2) - angle(link 1)
 * counter-clockwise positive, radians, wrapped to (-pi, pi].
 *
 * Plugin-internal: nothing here calls the core; the loader reads the tree
 * only through the am_tree function table it is given.
 */
#ifndef LIBRA_MODEL_H
#define LIBRA_MODEL_H

#include <amplan/plugin.h>

#include "libra_model_file.h"

#define LIBRA_N_LEGS 3
#define LIBRA_N_JOINTS 2 /* per leg: 0 hip, 1 knee */
#define LIBRA_HIP 0
#define LIBRA_KNEE 1

/* An inclusive joint range in rad: q is inside when q - lo, wrapped to
 * [0, 2 pi), is at most hi - lo. lo < hi, hi - lo < 2 pi. */
typedef struct libra_range {
    double lo;
    double hi;
} libra_range;

/* A joint's motor and gearbox, for saturation and copper-loss power
 * P = (tau / (gear_ratio * torque_constant))^2 * resistance. */
typedef struct libra_actuator {
    double torque_limit;    /* N*m at the joint, > 0 */
    double torque_constant; /* N*m/A at the motor, > 0 */
    double gear_ratio;      /* joint torque / motor torque, > 0 */
    double resistance;      /* ohm, winding, >= 0 */
} libra_actuator;

typedef struct libra_leg_model {
    double hip_direction;  /* rad, phi_i in the body frame */
    double hip[2];         /* m, body frame: derived, circumradius * (cos, sin) phi_i */
    libra_range range[LIBRA_N_JOINTS]; /* rad: [0] q1, [1] q2 */
    int bend;              /* +1: the knee bends ccw (q2 > 0); -1: cw (q2 < 0) */
    double stowed[LIBRA_N_JOINTS]; /* rad, the free leg's tucked (q1, q2) */
} libra_leg_model;

typedef struct libra_model {
    double gravity;         /* m/s^2, magnitude, along -y */
    double total_weight;    /* N */
    double circumradius;    /* m */
    double link_length[LIBRA_N_JOINTS]; /* m: [0] hip-knee, [1] knee-foot */
    double link_mass[LIBRA_N_JOINTS];   /* kg */
    double link_com[LIBRA_N_JOINTS];    /* fraction of the length from the proximal joint */
    double link_radius;     /* m, capsule */
    double peg_radius;      /* m */
    libra_actuator actuator[LIBRA_N_JOINTS]; /* [0] every hip, [1] every knee */
    libra_leg_model leg[LIBRA_N_LEGS];

    /* Derived by libra_model_finish(). */
    double total_mass;      /* kg, total_weight / gravity */
    double body_mass;       /* kg, total_mass - the six links, > 0 */
    double max_reach;       /* m, link_length[0] + link_length[1] */
    double min_reach;       /* m, |link_length[0] - link_length[1]| */
} libra_model;

/* Check a model whose input fields are set (built in code, or by the
 * loader) and compute the derived fields. Returns AM_OK, or AM_ERR_INPUT with
 * a position-less message in err naming the bad field. */
am_status libra_model_finish(libra_model *m, am_error *err);

/* Read a model file's tree (root is its top-level map) through the reader t
 * into *m and finish it. Numbers are converted by t->number(), so the file's
 * own `units:` map applies when root came from t->load(). gravity,
 * torque_constant (N*m/A), gear_ratio, winding_resistance (ohm) and com are
 * read as plain SI numbers. Unknown keys,
 * missing keys and bad values (a non-positive length, an empty or inverted
 * joint range, a knee range on the wrong side, a stowed pose outside the
 * ranges, links heavier than the whole robot) fail with AM_ERR_INPUT and the
 * offending node's file:line:col in err. *m is undefined on failure. t and
 * root are borrowed. */
am_status libra_model_load(const am_tree *t, const am_node *root, libra_model *m,
                           am_error *err);

/* Wrap an angle to (-pi, pi]. */
double libra_wrap(double a);
/* 1 if q (any real angle) lies in r, 0 otherwise. */
int libra_in_range(const libra_range *r, double q);

#endif /* LIBRA_MODEL_H */
