/* LIBRA's dynamic replay through the simulation plugin's replay API
 * (sim.h): replay_begin / replay_drive / replay_grasps / replay_poses /
 * replay_end, nothing engine-specific.
 *
 * Each module is replayed in two phases:
 *  - motion: a leg leaving a peg lets go, then every joint is driven to the
 *    next state's angles (a swing, or the body moved by the pinned legs),
 *    then settles briefly; a leg taking a peg grabs it at the end;
 *  - hold: the world is started afresh at the poses the motion reached,
 *    with the state's grasps, and held; torques are measured there.
 * Why afresh: on two or three pegs the robot is a closed loop, and the
 * velocity motors store whatever squeeze between the pegs their tracking
 * errors wound up, step after step (on the ladder plan, carried over, it
 * climbs to 19-20 N*m against 1-4 N*m quasi-static). That stored squeeze is
 * the solver's history, not the state's load; a fresh world measures the
 * state. */
#include "libra_dynamic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libra_geometry.h"
#include "libra_kinematics.h"
#include "libra_state.h"

/* Joint angles are interpolated at this rate (rad/s), well under the box2d
 * plugin's default motor speed clamp (3 rad/s), so the P-law keeps up. */
#define LIBRA_DYN_RATE 1.0
#define LIBRA_DYN_MIN_DRIVE 0.1 /* s, the shortest motion */
/* The motion settles this long (s) before its "held" is judged, so a
 * swinging foot arrives at its peg before it grabs. */
#define LIBRA_DYN_MOTION_SETTLE 0.2
#define LIBRA_DYN_HOLD_SETTLE (-1.0) /* the simulation's own settle_time */
/* Knots of a motion: pinned legs follow the body by inverse kinematics at
 * each, so their targets stay ones the closed loop can take. */
#define LIBRA_DYN_KNOTS 8

typedef struct libra_dyn {
    const libra_dynamic_world *w;
    void *rp;      /* the replay, or NULL */
    am_error serr; /* the simulation's last error */
} libra_dyn;

/* The grasps of legs whose peg in a is their peg in b too (a == b: every
 * held peg): the foot's tip pinned at the peg's centre. */
static size_t libra_dyn_grasps(const libra_dynamic_world *w, const libra_state *a,
                               const libra_state *b, am_sim_grasp g[LIBRA_N_LEGS])
{
    size_t n = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        int p = a->peg[leg];
        if (p < 0 || p != b->peg[leg])
            continue;
        g[n].body = LIBRA_LINK_ITEM(leg, 1);
        g[n].local[0] = w->model->link_length[1];
        g[n].local[1] = 0;
        g[n].at[0] = w->task->peg[p].at[0];
        g[n].at[1] = w->task->peg[p].at[1];
        n++;
    }
    return n;
}

static double libra_dyn_duration(const libra_state *from, const libra_state *to)
{
    double dq = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++)
            dq = fmax(dq, fabs(libra_wrap(to->q[leg][j] - from->q[leg][j])));
    return fmax(dq / LIBRA_DYN_RATE, LIBRA_DYN_MIN_DRIVE);
}

/* Drive every joint to s's angles (joint 2 leg + j is q[leg][j], as
 * libra_geometry_init numbers them). */
static am_status libra_dyn_drive(libra_dyn *d, const libra_state *s, double duration,
                                 double settle, double torque[LIBRA_DYN_N_JOINTS], int *held)
{
    am_sim_replay_out out = {torque, 0, 0, 0};
    am_status st = d->w->sim->replay_drive(d->rp, &s->q[0][0], duration, settle, &out, &d->serr);
    *held = st == AM_OK && out.held;
    return st;
}

/* The motion from prev to cur through knots: the body pose moves linearly,
 * legs that stay on their pegs follow it by inverse kinematics, the others
 * move their joints linearly. Linear targets for pinned legs would ask the
 * closed loop for configurations it cannot take, and the motors would fight
 * each other until they saturate. */
static am_status libra_dyn_motion(libra_dyn *d, const libra_state *prev, const libra_state *cur,
                                  double torque[LIBRA_DYN_N_JOINTS], int *held)
{
    const libra_dynamic_world *w = d->w;
    const double dt = libra_dyn_duration(prev, cur) / LIBRA_DYN_KNOTS;
    for (int k = 1; k < LIBRA_DYN_KNOTS; k++) {
        double s = (double)k / LIBRA_DYN_KNOTS;
        libra_state mid = *cur;
        mid.body.x = prev->body.x + s * (cur->body.x - prev->body.x);
        mid.body.y = prev->body.y + s * (cur->body.y - prev->body.y);
        mid.body.theta = prev->body.theta + s * libra_wrap(cur->body.theta - prev->body.theta);
        for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
            int p = cur->peg[leg];
            libra_ik_result ik;
            if (p >= 0 && p == prev->peg[leg] &&
                libra_ik(w->model, leg, &mid.body, w->task->peg[p].at, &ik) == LIBRA_IK_OK) {
                mid.q[leg][0] = ik.q1;
                mid.q[leg][1] = ik.q2;
                continue;
            }
            for (int j = 0; j < LIBRA_N_JOINTS; j++)
                mid.q[leg][j] = prev->q[leg][j] + s * libra_wrap(cur->q[leg][j] - prev->q[leg][j]);
        }
        am_status st = libra_dyn_drive(d, &mid, dt, 0, torque, held);
        if (st != AM_OK)
            return st;
    }
    return libra_dyn_drive(d, cur, dt, LIBRA_DYN_MOTION_SETTLE, torque, held);
}

/* Start a fresh world at poses with s's grasps and hold s, measuring. */
static am_status libra_dyn_hold(libra_dyn *d, const am_pose poses[LIBRA_N_BODIES],
                                const libra_state *s, double torque[LIBRA_DYN_N_JOINTS],
                                int *held)
{
    const am_sim_def *sim = d->w->sim;
    if (d->rp)
        sim->replay_end(d->rp);
    d->rp = NULL;
    am_sim_grasp g[LIBRA_N_LEGS];
    am_status st = sim->replay_begin(d->w->sim_inst, poses, g, libra_dyn_grasps(d->w, s, s, g),
                                     &d->rp, &d->serr);
    if (st != AM_OK) {
        d->rp = NULL;
        return st;
    }
    return libra_dyn_drive(d, s, 0, LIBRA_DYN_HOLD_SETTLE, torque, held);
}

/* From prev to cur the module's way: let go, move, grab (the fresh world
 * starts with cur's grasps), hold. */
static am_status libra_dyn_step(libra_dyn *d, const libra_state *prev, const libra_state *cur,
                                double torque[LIBRA_DYN_N_JOINTS], int *held)
{
    const am_sim_def *sim = d->w->sim;
    am_sim_grasp g[LIBRA_N_LEGS];
    am_status st = sim->replay_grasps(d->rp, g, libra_dyn_grasps(d->w, prev, cur, g), &d->serr);
    int moved = 0;
    if (st == AM_OK)
        st = libra_dyn_motion(d, prev, cur, torque, &moved);
    am_pose poses[LIBRA_N_BODIES];
    if (st == AM_OK && moved)
        st = sim->replay_poses(d->rp, poses);
    else if (st == AM_OK) { /* it fell: measure the state where the plan puts it */
        libra_state at = *cur;
        libra_geometry_poses(d->w->model, &at.body, at.q, poses);
    }
    if (st == AM_OK)
        st = libra_dyn_hold(d, poses, cur, torque, held);
    *held = *held && moved;
    return st;
}

am_status libra_dynamic_replay_joints(const libra_dynamic_world *w, const void *const *states,
                                      size_t n, double (*torque)[LIBRA_DYN_N_JOINTS], int *held,
                                      am_error *err)
{
    libra_dyn d;
    memset(&d, 0, sizeof d);
    d.w = w;
    libra_state prev, cur;
    am_status st = AM_OK;
    size_t i = 0;
    for (; st == AM_OK && i < n; i++) {
        prev = cur;
        memcpy(&cur, states[i], sizeof cur);
        if (i > 0) {
            st = libra_dyn_step(&d, &prev, &cur, torque[i], &held[i]);
        } else {
            am_pose poses[LIBRA_N_BODIES];
            libra_geometry_poses(w->model, &cur.body, cur.q, poses);
            st = libra_dyn_hold(&d, poses, &cur, torque[0], &held[0]);
        }
    }
    if (d.rp)
        w->sim->replay_end(d.rp);
    if (st != AM_OK) {
        snprintf(err->msg, sizeof err->msg, "state %zu: %.900s", i - 1, d.serr.msg);
        err->code = st;
    }
    return st;
}

am_status libra_dynamic_replay(const libra_dynamic_world *w, const void *const *states,
                               size_t n, double *peak, int *held, am_error *err)
{
    double (*torque)[LIBRA_DYN_N_JOINTS] = calloc(n ? n : 1, sizeof *torque);
    if (!torque) {
        snprintf(err->msg, sizeof err->msg, "out of memory");
        return err->code = AM_ERR_NOMEM;
    }
    am_status st = libra_dynamic_replay_joints(w, states, n, torque, held, err);
    for (size_t i = 0; st == AM_OK && i < n; i++) {
        peak[i] = 0;
        for (int j = 0; j < LIBRA_DYN_N_JOINTS; j++)
            peak[i] = fmax(peak[i], torque[i][j]);
    }
    free(torque);
    return st;
}
