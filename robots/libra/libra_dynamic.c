/* LIBRA's dynamic replay through the simulation plugin's replay API
 * (sim.h): replay_begin / replay_drive(_ff) / replay_grasps / replay_poses /
 * replay_end, nothing engine-specific.
 *
 * Feedforward (the default). On two or three pegs the squeeze between the
 * feet is statically indeterminate; a controller that only tracks angles
 * (velocity motors) winds up whatever squeeze its tracking errors give, so
 * its torques judge the controller, not the plan. A real controller for
 * such a robot chooses the squeeze: it commands the planned joint torques
 * and corrects position errors with a compliant PD term. So each drive
 * commands the statics' minimax torques of the configuration being moved
 * to (each knot of a motion, then the state), and the world carries over
 * from state to state, as the real robot would. A leg about to let go is
 * first unloaded (the torques of the stance without it, an equilibrium of
 * the stance with it too), and a leg that has just grabbed is loaded over
 * the same time.
 *
 * Velocity (the first round's, for comparison). Each module is replayed in
 * two phases: the motion, then a hold in a world started afresh at the
 * poses the motion reached. Fresh because the velocity motors store the
 * squeeze their tracking errors wound up, step after step (on the ladder
 * plan it climbs to 19-20 N*m against 1-4 N*m quasi-static).
 */
#include "libra_dynamic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libra_geometry.h"
#include "libra_kinematics.h"
#include "libra_state.h"

#define LIBRA_DYN_MIN_DRIVE 0.1 /* s, the shortest motion; also unloading and loading a leg */
/* The motion settles this long (s) before its verdict is judged, so a
 * swinging foot arrives at its peg before it grabs. */
#define LIBRA_DYN_MOTION_SETTLE 0.2
#define LIBRA_DYN_HOLD_SETTLE (-1.0) /* the simulation's own settle_time */
/* Knots of a motion: pinned legs follow the body by inverse kinematics at
 * each, so their targets stay ones the closed loop can take. */
#define LIBRA_DYN_KNOTS 8
/* The first round's verdict: what velocity mode reports. */
#define LIBRA_DYN_VELOCITY_FAILS (AM_SIM_FAIL_GRASP | AM_SIM_FAIL_SETTLE | AM_SIM_FAIL_PLACE)

typedef am_status (*libra_drive_ff_fn)(void *, const am_sim_drive *, am_sim_drive_out *,
                                       am_error *);

typedef struct libra_dyn {
    const libra_dynamic_world *w;
    libra_drive_ff_fn drive_ff; /* the simulation's, or NULL (before ABI 1.4) */
    void *rp;                   /* the replay, or NULL */
    am_error serr;              /* the simulation's last error */
    uint32_t mask;              /* the AM_SIM_FAIL_* bits the verdict counts */
    double ff[LIBRA_DYN_N_JOINTS]; /* the feedforward the last drive ended at, N*m */
} libra_dyn;

/* A phase's worst figures and every reason it failed. */
static void libra_dyn_merge(const libra_dyn *d, am_dynamic_state *acc, const am_sim_drive_out *o,
                            uint32_t mask)
{
    acc->fails |= o->fails & mask & d->mask;
    acc->grasp_drift = fmax(acc->grasp_drift, o->grasp_drift);
    acc->settle_motion = fmax(acc->settle_motion, o->settle_motion);
    acc->place_error = fmax(acc->place_error, o->place_error);
    acc->angle_error = fmax(acc->angle_error, o->angle_error);
    acc->saturated_time = fmax(acc->saturated_time, o->saturated_time);
}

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

/* The minimax joint torques of s's angles with the legs on pegs in both s
 * and on (on == s: s's own grasps), joint 2 leg + j. A stance the statics
 * cannot support (one peg) gives its grasping legs no torque: it falls, and
 * the verdict says so. */
static void libra_dyn_ff(const libra_dynamic_world *w, const libra_state *s, const libra_state *on,
                         double ff[LIBRA_DYN_N_JOINTS])
{
    libra_stance st = libra_stance_of(s);
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        st.grasp[leg] = s->peg[leg] >= 0 && s->peg[leg] == on->peg[leg];
    libra_statics qs;
    libra_statics_solve(w->model, &st, &qs); /* on failure qs is the unsupported answer */
    memcpy(ff, &qs.torque[0][0], sizeof qs.torque);
}

static double libra_dyn_rate(const libra_dynamic_world *w)
{
    return w->rate > 0 ? w->rate : LIBRA_DYN_RATE;
}

static double libra_dyn_duration(const libra_dynamic_world *w, const libra_state *from,
                                 const libra_state *to)
{
    double dq = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++)
            dq = fmax(dq, fabs(libra_wrap(to->q[leg][j] - from->q[leg][j])));
    return fmax(dq / libra_dyn_rate(w), LIBRA_DYN_MIN_DRIVE);
}

/* Drive every joint to s's angles (joint 2 leg + j is q[leg][j], as
 * libra_geometry_init numbers them); with ff, the torques go from d->ff to
 * ff over duration. The figures go to *o. */
static am_status libra_dyn_drive(libra_dyn *d, const libra_state *s, const double *ff,
                                 double duration, double settle,
                                 double torque[LIBRA_DYN_N_JOINTS], am_sim_drive_out *o)
{
    memset(o, 0, sizeof *o);
    o->torque = torque;
    am_status st;
    if (d->drive_ff) {
        am_sim_drive in = {&s->q[0][0], ff ? d->ff : NULL, ff, duration, settle};
        st = d->drive_ff(d->rp, &in, o, &d->serr);
    } else { /* an older simulation: velocity motors and one verdict */
        am_sim_replay_out out = {torque, 0, 0, 0};
        st = d->w->sim->replay_drive(d->rp, &s->q[0][0], duration, settle, &out, &d->serr);
        o->fails = out.held ? 0 : AM_SIM_FAIL_GRASP | AM_SIM_FAIL_SETTLE | AM_SIM_FAIL_PLACE;
    }
    if (st == AM_OK && ff)
        memcpy(d->ff, ff, sizeof d->ff);
    return st;
}

/* The motion from prev to cur through knots: the body pose moves linearly,
 * legs that stay on their pegs follow it by inverse kinematics, the others
 * move their joints linearly. Linear targets for pinned legs would ask the
 * closed loop for configurations it cannot take. With feedforward, each
 * knot commands its own statics (the legs on pegs in both states grasping).
 * The verdict is the last drive's, which settles, plus any saturation or
 * lost grasp along the way. */
static am_status libra_dyn_motion(libra_dyn *d, const libra_state *prev, const libra_state *cur,
                                  int feedforward, double torque[LIBRA_DYN_N_JOINTS],
                                  am_dynamic_state *acc)
{
    const libra_dynamic_world *w = d->w;
    const double dt = libra_dyn_duration(w, prev, cur) / LIBRA_DYN_KNOTS;
    double ff[LIBRA_DYN_N_JOINTS];
    am_sim_drive_out o;
    for (int k = 1; k < LIBRA_DYN_KNOTS; k++) {
        double s = (double)k / LIBRA_DYN_KNOTS;
        if (feedforward) /* ease in and out: the PD need not stop the body at once */
            s = s * s * (3 - 2 * s);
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
        if (feedforward)
            libra_dyn_ff(w, &mid, prev, ff);
        am_status st = libra_dyn_drive(d, &mid, feedforward ? ff : NULL, dt, 0, torque, &o);
        if (st != AM_OK)
            return st;
        if (feedforward) /* the first round judged the last drive only */
            libra_dyn_merge(d, acc, &o, AM_SIM_FAIL_GRASP | AM_SIM_FAIL_SATURATE);
    }
    if (feedforward)
        libra_dyn_ff(w, cur, prev, ff);
    am_status st = libra_dyn_drive(d, cur, feedforward ? ff : NULL, dt, LIBRA_DYN_MOTION_SETTLE,
                                   torque, &o);
    /* With feedforward the world goes on into the hold, which judges
     * settling; the motion's end judges a fall (place, angles). The first
     * round restarted the world, so its motion had to be settled too. */
    if (st == AM_OK)
        libra_dyn_merge(d, acc, &o, feedforward ? ~AM_SIM_FAIL_SETTLE : ~0u);
    return st;
}

/* Start a fresh world at poses with s's grasps; the feedforward starts at
 * s's statics. */
static am_status libra_dyn_restart(libra_dyn *d, const am_pose poses[LIBRA_N_BODIES],
                                   const libra_state *s)
{
    const am_sim_def *sim = d->w->sim;
    if (d->rp)
        sim->replay_end(d->rp);
    d->rp = NULL;
    am_sim_grasp g[LIBRA_N_LEGS];
    am_status st = sim->replay_begin(d->w->sim_inst, poses, g, libra_dyn_grasps(d->w, s, s, g),
                                     &d->rp, &d->serr);
    if (st != AM_OK)
        d->rp = NULL;
    libra_dyn_ff(d->w, s, s, d->ff);
    return st;
}

/* Hold s (its grasps in place), measuring: with feedforward the torques
 * go from the last drive's to s's statics over LIBRA_DYN_MIN_DRIVE first
 * (a leg that has just grabbed takes its load). */
static am_status libra_dyn_hold(libra_dyn *d, const libra_state *s, int feedforward,
                                double torque[LIBRA_DYN_N_JOINTS], am_dynamic_state *acc)
{
    double ff[LIBRA_DYN_N_JOINTS];
    am_sim_drive_out o;
    if (feedforward)
        libra_dyn_ff(d->w, s, s, ff);
    am_status st = libra_dyn_drive(d, s, feedforward ? ff : NULL,
                                   feedforward ? LIBRA_DYN_MIN_DRIVE : 0, LIBRA_DYN_HOLD_SETTLE,
                                   torque, &o);
    if (st == AM_OK)
        libra_dyn_merge(d, acc, &o, ~0u);
    return st;
}

/* From prev to cur the module's way, into *acc. Feedforward: unload a leg
 * that lets go, let go, move, grab, hold, all in one world (a fresh one at
 * the plan's poses only if the motion fell). Velocity: let go, move, grab,
 * hold in a fresh world at the poses reached. */
static am_status libra_dyn_step(libra_dyn *d, const libra_state *prev, const libra_state *cur,
                                double torque[LIBRA_DYN_N_JOINTS], am_dynamic_state *acc)
{
    const libra_dynamic_world *w = d->w;
    const am_sim_def *sim = w->sim;
    const int feedforward = w->controller == LIBRA_DYN_FEEDFORWARD;
    am_status st = AM_OK;
    am_sim_grasp g[LIBRA_N_LEGS];
    size_t ng = libra_dyn_grasps(w, prev, cur, g);
    if (feedforward && ng < libra_dyn_grasps(w, prev, prev, g)) {
        double ff[LIBRA_DYN_N_JOINTS];
        am_sim_drive_out o;
        libra_dyn_ff(w, prev, cur, ff);
        st = libra_dyn_drive(d, prev, ff, LIBRA_DYN_MIN_DRIVE, 0, torque, &o);
        if (st == AM_OK)
            libra_dyn_merge(d, acc, &o, AM_SIM_FAIL_GRASP | AM_SIM_FAIL_SATURATE);
        ng = libra_dyn_grasps(w, prev, cur, g);
    }
    if (st == AM_OK)
        st = sim->replay_grasps(d->rp, g, ng, &d->serr);
    if (st == AM_OK)
        st = libra_dyn_motion(d, prev, cur, feedforward, torque, acc);
    if (st != AM_OK)
        return st;
    const uint32_t motion_fails = acc->fails;
    am_pose poses[LIBRA_N_BODIES];
    if (motion_fails) { /* it fell: measure the state where the plan puts it */
        libra_state at = *cur;
        libra_geometry_poses(w->model, &at.body, at.q, poses);
        st = libra_dyn_restart(d, poses, cur);
    } else if (!feedforward) {
        st = sim->replay_poses(d->rp, poses);
        if (st == AM_OK)
            st = libra_dyn_restart(d, poses, cur);
    } else {
        st = sim->replay_grasps(d->rp, g, libra_dyn_grasps(w, cur, cur, g), &d->serr);
    }
    if (st == AM_OK)
        st = libra_dyn_hold(d, cur, feedforward, torque, acc);
    return st;
}

am_status libra_dynamic_replay_detail(const libra_dynamic_world *w, const void *const *states,
                                      size_t n, double (*torque)[LIBRA_DYN_N_JOINTS],
                                      am_dynamic_state *out, am_error *err)
{
    libra_dyn d;
    memset(&d, 0, sizeof d);
    d.w = w;
    d.drive_ff = am_sim_drive_ff_of(w->sim);
    const int feedforward = w->controller == LIBRA_DYN_FEEDFORWARD;
    if (feedforward && !d.drive_ff) {
        snprintf(err->msg, sizeof err->msg,
                 "simulation '%s' has no torque-commanded drive (sim ABI 1.4); the feedforward "
                 "controller needs it (libra.feedforward=0: velocity motors)",
                 w->sim->header.name);
        return err->code = AM_ERR_PLUGIN;
    }
    d.mask = feedforward ? ~0u : LIBRA_DYN_VELOCITY_FAILS;
    libra_state prev, cur;
    double scratch[LIBRA_DYN_N_JOINTS];
    am_status st = AM_OK;
    size_t i = 0;
    for (; st == AM_OK && i < n; i++) {
        double *t = torque ? torque[i] : scratch;
        am_dynamic_state *o = &out[i];
        memset(o, 0, sizeof *o);
        prev = cur;
        memcpy(&cur, states[i], sizeof cur);
        if (i > 0) {
            st = libra_dyn_step(&d, &prev, &cur, t, o);
        } else {
            am_pose poses[LIBRA_N_BODIES];
            libra_geometry_poses(w->model, &cur.body, cur.q, poses);
            st = libra_dyn_restart(&d, poses, &cur);
            if (st == AM_OK)
                st = libra_dyn_hold(&d, &cur, feedforward, t, o);
        }
        o->held = o->fails == 0;
        o->peak = 0;
        for (int j = 0; j < LIBRA_DYN_N_JOINTS; j++)
            o->peak = fmax(o->peak, t[j]);
    }
    if (d.rp)
        w->sim->replay_end(d.rp);
    if (st != AM_OK) {
        snprintf(err->msg, sizeof err->msg, "state %zu: %.900s", i - 1, d.serr.msg);
        err->code = st;
    }
    return st;
}

am_status libra_dynamic_replay_joints(const libra_dynamic_world *w, const void *const *states,
                                      size_t n, double (*torque)[LIBRA_DYN_N_JOINTS], int *held,
                                      am_error *err)
{
    am_dynamic_state *o = calloc(n ? n : 1, sizeof *o);
    if (!o) {
        snprintf(err->msg, sizeof err->msg, "out of memory");
        return err->code = AM_ERR_NOMEM;
    }
    am_status st = libra_dynamic_replay_detail(w, states, n, torque, o, err);
    for (size_t i = 0; st == AM_OK && i < n; i++)
        held[i] = o[i].held;
    free(o);
    return st;
}

am_status libra_dynamic_replay(const libra_dynamic_world *w, const void *const *states,
                               size_t n, double *peak, int *held, am_error *err)
{
    am_dynamic_state *o = calloc(n ? n : 1, sizeof *o);
    if (!o) {
        snprintf(err->msg, sizeof err->msg, "out of memory");
        return err->code = AM_ERR_NOMEM;
    }
    am_status st = libra_dynamic_replay_detail(w, states, n, NULL, o, err);
    for (size_t i = 0; st == AM_OK && i < n; i++) {
        peak[i] = o[i].peak;
        held[i] = o[i].held;
    }
    free(o);
    return st;
}
