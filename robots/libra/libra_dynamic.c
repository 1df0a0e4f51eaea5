/* LIBRA's dynamic replay through the simulation plugin's replay API. */
#include "libra_dynamic.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "libra_geometry.h"
#include "libra_kinematics.h"
#include <stdlib.h>
#include "libra_state.h"

/* Joint angles are interpolated at this rate (rad/s), well under the box2d
 * plugin's default motor speed clamp (3 rad/s) so the P-law keeps up. */
#define LIBRA_DYN_RATE 1.0
#define LIBRA_DYN_MIN_DRIVE 0.1 /* s, the shortest move */
/* A swinging foot settles this long (s) at its peg before it grabs, so the
 * grasp pins it where it is rather than snapping it there. */
#define LIBRA_DYN_SWING_SETTLE 0.2
#define LIBRA_DYN_SETTLE (-1.0) /* the sim's own settle_time */
#define LIBRA_DYN_KNOTS 8

/* The grasps of legs whose peg in a equals their peg in b (a == b: every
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

static am_status libra_dyn_fail(am_error *err, size_t i, const char *what, const am_error *serr,
                                am_status st)
{
    snprintf(err->msg, sizeof err->msg, "state %zu: %s: %.900s", i, what, serr->msg);
    err->code = st;
    return st;
}

#ifdef LIBRA_DYN_EXPERIMENT
#include <stdlib.h>
static int exp_counter;
#endif
/* Drive to s's angles over duration, settle, and measure. */
static am_status libra_dyn_drive(const libra_dynamic_world *w, void *rp, const libra_state *s,
                                 double duration, double settle, double *peak, int *held,
                                 am_error *serr)
{
    double torque[LIBRA_N_LEGS * LIBRA_N_JOINTS];
    am_sim_replay_out out = {torque, 0, 0, 0};
#ifdef LIBRA_DYN_EXPERIMENT
    if (settle < 0 && getenv("EXP_SPLIT")) {
        int k = atoi(getenv("EXP_SPLIT"));
        am_status st = w->sim->replay_drive(rp, &s->q[0][0], duration, 0.0, &out, serr);
        for (int i = 0; i < k && st == AM_OK; i++) {
            st = w->sim->replay_drive(rp, &s->q[0][0], 0, 0.5 / k, &out, serr);
            fprintf(stderr, "exp %d seg %d:", exp_counter, i);
            for (int j = 0; j < 6; j++) fprintf(stderr, " %7.3f", torque[j]);
            fprintf(stderr, "  F %.2f held %d\n", out.max_grasp_force, out.held);
        }
        exp_counter++;
        if (st != AM_OK) return st;
    } else {
#endif
    am_status st = w->sim->replay_drive(rp, &s->q[0][0], duration, settle, &out, serr);
    if (st != AM_OK)
        return st;
#ifdef LIBRA_DYN_EXPERIMENT
    }
#endif
    *peak = 0;
    for (size_t j = 0; j < LIBRA_N_LEGS * LIBRA_N_JOINTS; j++)
        *peak = fmax(*peak, torque[j]);
    *held = out.held;
    return AM_OK;
}

/* Drive from prev to cur over duration through knots: the body pose moves
 * linearly, legs that stay on their pegs follow it by inverse kinematics and
 * the others move their joints linearly. Linear joint targets for the pinned
 * legs would leave the closed loop no way to follow them: the motors would
 * fight each other and wind the squeeze between the pegs up. */
static am_status libra_dyn_path(const libra_dynamic_world *w, void *rp, const libra_state *prev,
                                const libra_state *cur, double duration, double settle,
                                double *peak, int *held, am_error *serr)
{
    int knots = getenv("EXP_KNOTS") ? atoi(getenv("EXP_KNOTS")) : LIBRA_DYN_KNOTS;
    for (int k = 1; k < knots; k++) {
        double s = (double)k / knots;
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
                mid.q[leg][j] =
                    prev->q[leg][j] + s * libra_wrap(cur->q[leg][j] - prev->q[leg][j]);
        }
        am_status st = libra_dyn_drive(w, rp, &mid, duration / knots, 0, peak, held, serr);
        if (st != AM_OK)
            return st;
    }
    return libra_dyn_drive(w, rp, cur, duration / knots, settle, peak, held, serr);
}

/* From prev to cur, the module's way: let go, drive (swing or move the
 * body), grab, hold. */
static am_status libra_dyn_step(const libra_dynamic_world *w, void *rp, const libra_state *prev,
                                const libra_state *cur, double *peak, int *held,
                                am_error *serr)
{
    am_sim_grasp g[LIBRA_N_LEGS];
    int lets_go = 0, grabs = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        lets_go |= prev->peg[leg] >= 0 && prev->peg[leg] != cur->peg[leg];
        grabs |= cur->peg[leg] >= 0 && prev->peg[leg] != cur->peg[leg];
    }
    am_status st;
    if (lets_go &&
        (st = w->sim->replay_grasps(rp, g, libra_dyn_grasps(w, prev, cur, g), serr)) != AM_OK)
        return st;
    double duration = libra_dyn_duration(prev, cur);
    if (!grabs)
        return libra_dyn_path(w, rp, prev, cur, duration, LIBRA_DYN_SETTLE, peak, held, serr);
    int swung = 0;
    if ((st = libra_dyn_path(w, rp, prev, cur, duration, LIBRA_DYN_SWING_SETTLE, peak, &swung,
                             serr)) != AM_OK ||
        (st = w->sim->replay_grasps(rp, g, libra_dyn_grasps(w, cur, cur, g), serr)) != AM_OK ||
        (st = libra_dyn_drive(w, rp, cur, 0, LIBRA_DYN_SETTLE, peak, held, serr)) != AM_OK)
        return st;
    /* The others must have held the robot through the swing too. */
    *held = *held && swung;
    return AM_OK;
}

am_status libra_dynamic_replay(const libra_dynamic_world *w, const void *const *states,
                               size_t n, double *peak, int *held, am_error *err)
{
    if (n == 0)
        return AM_OK;
    am_error serr;
    memset(&serr, 0, sizeof serr);
    libra_state prev, cur;
    memcpy(&cur, states[0], sizeof cur);
    am_pose poses[LIBRA_N_BODIES];
    libra_geometry_poses(w->model, &cur.body, cur.q, poses);
    am_sim_grasp g[LIBRA_N_LEGS];
    void *rp = NULL;
    am_status st = w->sim->replay_begin(w->sim_inst, poses, g, libra_dyn_grasps(w, &cur, &cur, g),
                                        &rp, &serr);
    if (st != AM_OK)
        return libra_dyn_fail(err, 0, "the replay could not start", &serr, st);
    size_t i = 0;
    st = libra_dyn_drive(w, rp, &cur, 0, LIBRA_DYN_SETTLE, &peak[0], &held[0], &serr);
    while (st == AM_OK && ++i < n) {
        prev = cur;
        memcpy(&cur, states[i], sizeof cur);
        st = libra_dyn_step(w, rp, &prev, &cur, &peak[i], &held[i], &serr);
    }
    w->sim->replay_end(rp);
    return st == AM_OK ? AM_OK : libra_dyn_fail(err, i, "the simulation failed", &serr, st);
}
