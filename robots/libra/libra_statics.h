/* LIBRA statics: joint torques, the contact-force distribution that keeps
 * them furthest from saturation, and the power to hold a state.
 *
 * Model (robots/libra/README.md, "Statics"): a grasp is a pin contact at the peg's centre
 * (any force, no moment); a leg on no peg hangs from its hip. Gravity acts
 * along -y on the body (at the centroid) and on every link (at its com).
 *
 * Sign conventions (used everywhere in this plugin):
 *  - force[i] is the force the peg exerts ON foot i (on the robot), N, world
 *    frame. Equilibrium of the whole robot: sum_i force[i] + total gravity = 0
 *    and the moments balance (about any point).
 *  - torque[i][j] is the torque the motor of joint j supplies to the part
 *    of leg i beyond the joint (link 1 and 2 for the hip, link 2 for the
 *    knee), N*m, counter-clockwise positive. Equilibrium of that part gives
 *        tau_j = -(p - c_j) x f  -  sum_k (r_k - c_j) x (m_k g)
 *    with c_j the joint, p the foot, f its contact force, r_k, m_k the links
 *    beyond the joint and g = (0, -gravity); a x b = a_x b_y - a_y b_x. So a
 *    leg held straight out to the right needs a positive (ccw) hip torque.
 *
 * Which distribution: with k >= 2 legs on pegs the 2k contact forces satisfy
 * 3 equilibrium equations; of all solutions the one minimising
 * max_j |tau_j| / tau_limit_j over the grasping legs' joints is chosen (the
 * free legs' torques do not depend on it). k = 2: a one-parameter problem,
 * solved exactly over the breakpoints of the convex piecewise-linear
 * objective; k = 3: a 4-variable linear program, solved exactly by a small
 * dense simplex on its dual. Nothing is allocated; safe on any thread.
 */
#ifndef LIBRA_STATICS_H
#define LIBRA_STATICS_H

#include "libra_kinematics.h"

/* A state as statics sees it. Joint ranges are not checked here (that is
 * kinematics' job). A grasping leg's foot, at forward kinematics of its q,
 * is taken to be at its peg's centre. */
typedef struct libra_stance {
    am_pose body;
    double q[LIBRA_N_LEGS][LIBRA_N_JOINTS]; /* rad */
    int grasp[LIBRA_N_LEGS];                /* nonzero: the leg holds a peg */
} libra_stance;

typedef struct libra_statics {
    int n_grasp;        /* legs on pegs */
    int supported;      /* n_grasp >= 2 and the feet on pegs are not all at one point */
    int within_limits;  /* supported and ratio <= 1 */
    /* max over every joint of |torque| / torque_limit at the chosen forces:
     * the least achievable, since the free legs' part is fixed. INFINITY
     * when not supported. */
    double ratio;
    int ratio_leg;      /* the joint reaching ratio (0-based), -1 when not supported */
    int ratio_joint;
    double peak_torque; /* N*m, max |torque| over every joint (0 if unsupported) */
    /* N*m. Free legs: from their own links' weight. Grasping legs: weight and
     * contact force; 0 when not supported (undefined). */
    double torque[LIBRA_N_LEGS][LIBRA_N_JOINTS];
    double force[LIBRA_N_LEGS][2]; /* N, peg on foot; 0 for free legs or unsupported */
    /* W, copper losses sum_j (tau_j / (gear_ratio_j k_t,j))^2 R_j over all
     * six joints; INFINITY when not supported. */
    double power;
    double com[2];      /* m, world, the whole robot's centre of mass */
} libra_statics;

/* Solve the statics of stance s for model m into *out (every field set).
 * Returns AM_OK, also for an unsupported state (see out->supported);
 * AM_ERR_INTERNAL only if the linear program failed to converge, which
 * would be a bug (out then holds the unsupported answer). */
am_status libra_statics_solve(const libra_model *m, const libra_stance *s,
                              libra_statics *out);

/* libra_statics_solve with the stance's forward kinematics given: pt[leg]
 * must be libra_fk_legs(m, &s->body, s->q) (the same bits), so a caller
 * that already has them does not compute them again. */
am_status libra_statics_solve_fk(const libra_model *m, const libra_stance *s,
                                 const libra_leg_points pt[LIBRA_N_LEGS], libra_statics *out);

/* Joint torques of every leg of stance s when foot i receives the force
 * (force[2 i], force[2 i + 1]) (pass zeros for free legs; &st.force[0][0]
 * of a libra_statics fits): weight plus contact, in the sign convention
 * above. No equilibrium is imposed. */
void libra_statics_torques(const libra_model *m, const libra_stance *s, const double *force,
                           double torque[LIBRA_N_LEGS][LIBRA_N_JOINTS]);

/* The robot's centre of mass for stance s, world frame, m. */
void libra_statics_com(const libra_model *m, const libra_stance *s, double com[2]);

/* Copper-loss power, W (formula above), of the joint torques torque[2 i + j]
 * (leg i, joint j; &st.torque[0][0] of a libra_statics fits). */
double libra_statics_power(const libra_model *m, const double *torque);

#endif /* LIBRA_STATICS_H */
