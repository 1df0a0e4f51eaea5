/* The LIBRA robot plugin: the paper's Table 1 inventory (21 + 3p modules),
 * what each module does to a state, and the checks every module runs:
 * inverse kinematics within the joint ranges, interference (through the
 * simulation plugin's overlap query, also along a leg's swing), static
 * support on at least two legs, and joint torques within the task's limit.
 */
#include <amplan/robot.h>
#include <amplan/sdk/plugin_util.h>

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libra_dynamic.h"
#include "libra_geometry.h"
#include "libra_heuristic.h"
#include "libra_kinematics.h"
#include "libra_model.h"
#include "libra_state.h"
#include "libra_statics.h"
#include "libra_task.h"

#define LIBRA_MAX_MODULES (21 + 3 * LIBRA_MAX_PEGS)
#define LIBRA_MAX_PAIRS 64

typedef enum libra_module_kind {
    LIBRA_MOVE,          /* 001..004 */
    LIBRA_ROTATE,        /* 005, 006 */
    LIBRA_RELEASE,       /* N00 */
    LIBRA_GRAB_NEAREST,  /* N91..N93: arg = 0, 1, 2 (k-th nearest) */
    LIBRA_GRAB_RANDOM,   /* N99 */
    LIBRA_GRAB_PEG       /* NXX, Np<id> past peg 90 (libra_task.h): arg = peg index */
} libra_module_kind;

typedef struct libra_module {
    libra_module_kind kind;
    int leg;     /* 0-based, for leg modules */
    int arg;
    int32_t dcell[3]; /* moves and turns: the lattice step */
    am_module_info info;
} libra_module;

typedef struct libra {
    const am_host *host;
    libra_model model; /* torque limits already lowered to the task's */
    libra_task task;  /* in the start frame (libra_state.h) */
    libra_lattice lat;
    libra_geometry geom;
    const am_sim_def *sim;
    void *sim_inst;
    int swing_samples;
    libra_dyn_controller controller; /* the dynamic replay's */
    double replay_rate;              /* rad/s, the dynamic replay's pace */
    libra_heuristic heuristic;
    size_t n_modules;
    libra_module module[LIBRA_MAX_MODULES];
} libra;

enum { PARAM_MODEL, PARAM_SWING_SAMPLES, PARAM_FEEDFORWARD, PARAM_REPLAY_RATE, N_PARAMS };

static const am_param_spec libra_params[N_PARAMS] = {
    {"model", AM_PARAM_STRING, 0, "premises", 0, 0, "",
     "the robot model: a file, or a name (robots/libra/models/NAME.yaml)"},
    {"swing_samples", AM_PARAM_INT, 8, NULL, 1, 64, "",
     "configurations checked for interference along a leg's swing to a peg"},
    {"feedforward", AM_PARAM_BOOL, 1, NULL, 0, 1, "",
     "dynamic replay: command the planned joint torques plus PD (1), or velocity motors (0)"},
    {"replay_rate", AM_PARAM_REAL, LIBRA_DYN_RATE, NULL, 0.01, 100, "rad/s",
     "dynamic replay: the joints' pace along a motion"},
};

/* ---- inventory ------------------------------------------------------------ */

static void add_module(libra *r, libra_module_kind kind, int leg, int arg, const char *id,
                       const char *name)
{
    libra_module *m = &r->module[r->n_modules++];
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->leg = leg;
    m->arg = arg;
    snprintf(m->info.id, sizeof m->info.id, "%.15s", id);
    snprintf(m->info.name, sizeof m->info.name, "%.63s", name);
}

static void build_inventory(libra *r)
{
    static const char *const move_names[] = {"move body +x", "move body -x", "move body +y",
                                             "move body -y"};
    static const int32_t dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    /* Generous buffers: ids and names are short, but the compiler cannot
     * see the bounds on leg and peg numbers. */
    char id[32], name[96];
    for (int i = 0; i < 4; i++) {
        snprintf(id, sizeof id, "%03d", i + 1);
        add_module(r, LIBRA_MOVE, -1, 0, id, move_names[i]);
        r->module[r->n_modules - 1].dcell[0] = dir[i][0];
        r->module[r->n_modules - 1].dcell[1] = dir[i][1];
    }
    add_module(r, LIBRA_ROTATE, -1, 0, "005", "rotate body +");
    r->module[r->n_modules - 1].dcell[2] = 1;
    add_module(r, LIBRA_ROTATE, -1, 0, "006", "rotate body -");
    r->module[r->n_modules - 1].dcell[2] = -1;
    static const char *const nth[] = {"nearest", "2nd nearest", "3rd nearest"};
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        snprintf(id, sizeof id, "%d00", leg + 1);
        snprintf(name, sizeof name, "leg %d release peg", leg + 1);
        add_module(r, LIBRA_RELEASE, leg, 0, id, name);
        for (int k = 0; k < 3; k++) {
            snprintf(id, sizeof id, "%d9%d", leg + 1, k + 1);
            snprintf(name, sizeof name, "leg %d grab %s open peg", leg + 1, nth[k]);
            add_module(r, LIBRA_GRAB_NEAREST, leg, k, id, name);
        }
        snprintf(id, sizeof id, "%d99", leg + 1);
        snprintf(name, sizeof name, "leg %d grab a random open peg", leg + 1);
        add_module(r, LIBRA_GRAB_RANDOM, leg, 0, id, name);
    }
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        for (size_t p = 0; p < r->task.n_pegs; p++) {
            const int pid = r->task.peg[p].id;
            if (pid <= LIBRA_PEG_ID_SHORT)
                snprintf(id, sizeof id, "%d%02d", leg + 1, pid);
            else /* cannot read as N91..N99 (libra_task.h) */
                snprintf(id, sizeof id, "%dp%d", leg + 1, pid);
            snprintf(name, sizeof name, "leg %d grab peg %d", leg + 1, r->task.peg[p].id);
            add_module(r, LIBRA_GRAB_PEG, leg, (int)p, id, name);
        }
}

/* ---- checks ------------------------------------------------------------------ */

static int fail(am_step *step, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static int fail(am_step *step, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(step->reason, sizeof step->reason, fmt, ap);
    va_end(ap);
    step->ok = 0;
    return 0;
}

static int fail_quiet(am_step *step)
{
    step->reason[0] = '\0';
    step->ok = 0;
    return 0;
}

/* fail, unless the application is quiet: then the reason's arguments are
 * not even computed (a search makes millions of failed tries). */
#define FAIL(tr, step, ...) ((tr)->quiet ? fail_quiet(step) : fail(step, __VA_ARGS__))

/* When a check runs, for its failure message: in the resulting state, while
 * a leg swings with its peg let go, or during a leg's swing to a peg.
 * Formatted only when the check fails, since most checks pass and a search
 * makes millions of them. */
typedef enum { LIBRA_WHEN_STATE, LIBRA_WHEN_LET_GO, LIBRA_WHEN_SWING } libra_when_kind;
typedef struct libra_when {
    libra_when_kind kind;
    int leg;    /* 0-based */
    int peg_id; /* the swing's target peg, by id */
} libra_when;

static const char *when_text(const libra_when *w, char *buf, size_t size)
{
    switch (w->kind) {
    case LIBRA_WHEN_LET_GO:
        snprintf(buf, size, "while leg %d swings, ", w->leg + 1);
        break;
    case LIBRA_WHEN_SWING:
        snprintf(buf, size, "during leg %d's swing to peg %d, ", w->leg + 1, w->peg_id);
        break;
    default:
        buf[0] = '\0';
    }
    return buf;
}

/* One module application's scratch: whether its reason is wanted (not by
 * apply_quiet), and its trigonometry, computed once: the body's
 * rotation and each leg's forward kinematics, remembered with the pose and
 * angles they are of (compared bit for bit, so a hit gives exactly the bits
 * a fresh computation would). The checks of one application look at the
 * same body again and again (inverse kinematics of every held leg, the
 * interference query, the statics, a swing's samples, which move one leg),
 * and sin and cos were the largest cost of an application. One per apply,
 * on its stack: nothing shared between threads. */
typedef struct libra_try {
    int quiet; /* apply_quiet: a failure leaves step->reason empty */
    int have_rot;
    double rot_theta; /* the angle rot is of */
    libra_rot rot;
    int have_pt[LIBRA_N_LEGS];
    am_pose pt_body[LIBRA_N_LEGS];
    double pt_q[LIBRA_N_LEGS][LIBRA_N_JOINTS];
    libra_leg_points pt[LIBRA_N_LEGS];
} libra_try;

static libra_rot fkc_rot(libra_try *c, const am_pose *body)
{
    if (!c->have_rot || memcmp(&c->rot_theta, &body->theta, sizeof body->theta)) {
        c->rot = libra_rot_of(body);
        c->rot_theta = body->theta;
        c->have_rot = 1;
    }
    return c->rot;
}

/* libra_fk of leg at (body, q1, q2). */
static const libra_leg_points *fkc_leg(const libra *r, libra_try *c, int leg,
                                       const am_pose *body, double q1, double q2)
{
    const double q[2] = {q1, q2};
    if (!c->have_pt[leg] || memcmp(&c->pt_body[leg], body, sizeof *body) ||
        memcmp(c->pt_q[leg], q, sizeof q)) {
        libra_fk_rot(&r->model, leg, body, fkc_rot(c, body), q1, q2, &c->pt[leg]);
        c->pt_body[leg] = *body;
        memcpy(c->pt_q[leg], q, sizeof q);
        c->have_pt[leg] = 1;
    }
    return &c->pt[leg];
}

/* libra_fk_legs of (body, q) into pts. */
static void fkc_legs(const libra *r, libra_try *c, const am_pose *body,
                     const double q[LIBRA_N_LEGS][LIBRA_N_JOINTS],
                     libra_leg_points pts[LIBRA_N_LEGS])
{
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        pts[leg] = *fkc_leg(r, c, leg, body, q[leg][0], q[leg][1]);
}

/* Interference at configuration (body, q) with the legs' held pegs; the
 * swinging leg (or -1) may touch peg_near while its foot is on it. */
static int check_interference(libra *r, libra_try *tr, const am_pose *body,
                              double q[LIBRA_N_LEGS][LIBRA_N_JOINTS],
                              const int32_t peg[LIBRA_N_LEGS], int swing_leg,
                              const int32_t near[2], am_step *step, const libra_when *when)
{
    am_pose poses[LIBRA_N_BODIES];
    libra_leg_points pts[LIBRA_N_LEGS];
    fkc_legs(r, tr, body, (const double(*)[LIBRA_N_JOINTS])q, pts);
    libra_geometry_poses_fk(&r->model, body, (const double(*)[LIBRA_N_JOINTS])q, pts, poses);
    am_sim_pair ignore[LIBRA_N_LEGS + 2];
    size_t n_ignore = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        if (peg[leg] >= 0)
            ignore[n_ignore++] = (am_sim_pair){LIBRA_LINK_ITEM(leg, 1),
                                               LIBRA_N_BODIES + (uint32_t)peg[leg]};
    if (swing_leg >= 0) {
        /* A foot leaving or reaching a peg touches it; that is the grasp,
         * not a collision, while the foot is within the peg's clearance. */
        const libra_leg_points p = pts[swing_leg];
        double clear = r->model.peg_radius + r->model.link_radius;
        for (int k = 0; k < 2; k++)
            if (near[k] >= 0 && hypot(p.foot[0] - r->task.peg[near[k]].at[0],
                                      p.foot[1] - r->task.peg[near[k]].at[1]) <= clear)
                ignore[n_ignore++] = (am_sim_pair){LIBRA_LINK_ITEM(swing_leg, 1),
                                                   LIBRA_N_BODIES + (uint32_t)near[k]};
    }
    am_sim_pair hit[LIBRA_MAX_PAIRS];
    size_t n_hit = 0;
    if (r->sim->overlaps(r->sim_inst, poses, ignore, n_ignore, hit, LIBRA_MAX_PAIRS, &n_hit) !=
        AM_OK)
        return FAIL(tr, step, "the simulation's interference query failed");
    if (n_hit == 0)
        return 1;
    char a[32], b[32], w[64];
    return FAIL(tr, step, "%s%s hits %s", when_text(when, w, sizeof w),
                libra_item_name(&r->task, hit[0].a, a, sizeof a),
                libra_item_name(&r->task, hit[0].b, b, sizeof b));
}

/* Static support and torque limits of state s; fills the step's terms. */
static int check_statics(libra *r, libra_try *tr, const libra_state *s, am_step *step,
                         const libra_when *when)
{
    libra_stance st = libra_stance_of(s);
    libra_statics out;
    char w[64];
    libra_leg_points pts[LIBRA_N_LEGS];
    fkc_legs(r, tr, &s->body, (const double(*)[LIBRA_N_JOINTS])s->q, pts);
    if (libra_statics_solve_fk(&r->model, &st, pts, &out) != AM_OK)
        return FAIL(tr, step, "%sthe statics solver failed", when_text(when, w, sizeof w));
    if (!out.supported)
        return FAIL(tr, step, "%sonly %d leg%s on pegs; at least two must hold the robot",
                    when_text(when, w, sizeof w),
                    out.n_grasp, out.n_grasp == 1 ? "" : "s");
    if (!out.within_limits) {
        int leg = out.ratio_leg, j = out.ratio_joint;
        /* The torque that failed: a report plots it where the plan breaks. */
        step->peak_torque = out.peak_torque;
        step->torque_ratio = out.ratio;
        return FAIL(tr, step, "%sleg %d %s torque %.2f N*m exceeds the limit %.2f N*m",
                    when_text(when, w, sizeof w),
                    leg + 1, j == 0 ? "hip" : "knee", fabs(out.torque[leg][j]),
                    r->model.actuator[j].torque_limit);
    }
    step->peak_torque = out.peak_torque;
    step->torque_ratio = out.ratio;
    step->power = out.power;
    step->stability = out.ratio;
    return 1;
}

/* Solve leg's joint angles to hold peg p with the body at pose. */
static int reach_peg(libra *r, libra_try *tr, int leg, const am_pose *body, int p,
                     double q[2], am_step *step)
{
    libra_ik_result ik;
    if (libra_ik_rot(&r->model, leg, body, fkc_rot(tr, body), r->task.peg[p].at, &ik) ==
        LIBRA_IK_OK) {
        q[0] = ik.q1;
        q[1] = ik.q2;
        return 1;
    }
    if (tr->quiet)
        return fail_quiet(step);
    char target[16];
    snprintf(target, sizeof target, "peg %d", r->task.peg[p].id);
    libra_ik_describe(&ik, leg, target, step->reason, sizeof step->reason);
    step->ok = 0;
    return 0;
}

/* Is peg p open for leg: held by no leg (its own peg is not a target). */
static int peg_open(const libra_state *s, int p)
{
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        if (s->peg[leg] == p)
            return 0;
    return 1;
}

/* Distances from a hip that differ by less than this (m) are a tie. */
#define LIBRA_TIE 1e-12

/* Does peg a (da m from the hip) come before peg b (db m): nearer, and on a
 * tie lower, then further left. Geometry only, never a peg's id or index,
 * so a renumbered or moved copy of the task chooses the same pegs. */
static int peg_before(const libra *r, int a, double da, int b, double db)
{
    const double *pa = r->task.peg[a].at, *pb = r->task.peg[b].at;
    if (fabs(da - db) > LIBRA_TIE)
        return da < db;
    if (pa[1] != pb[1])
        return pa[1] < pb[1];
    return pa[0] < pb[0];
}

/* The open pegs in leg's order of nearness (peg_before), at most cap of
 * them into out; returns how many. */
static int open_by_nearness(libra *r, const libra_state *s, int leg, int *out, int cap)
{
    double hip[2], d[LIBRA_MAX_PEGS];
    libra_hip_point(&r->model, leg, &s->body, hip);
    int n = 0;
    for (size_t p = 0; p < r->task.n_pegs; p++) {
        if (!peg_open(s, (int)p))
            continue;
        double dp = hypot(r->task.peg[p].at[0] - hip[0], r->task.peg[p].at[1] - hip[1]);
        int at = n < cap ? n++ : cap;
        while (at > 0 && peg_before(r, (int)p, dp, out[at - 1], d[at - 1])) {
            if (at < cap)
                out[at] = out[at - 1], d[at] = d[at - 1];
            at--;
        }
        if (at < cap)
            out[at] = (int)p, d[at] = dp;
    }
    return n;
}

/* The k-th nearest open peg to leg's hip (k = 0, 1, 2), or -1. */
static int nth_nearest(libra *r, const libra_state *s, int leg, int k)
{
    int best[3];
    return open_by_nearness(r, s, leg, best, 3) > k ? best[k] : -1;
}

/* N99: a "random" open peg that is a fixed function of the plan-relative
 * state (never absolute coordinates or peg ids): a hash of the lattice cell, the leg and which legs hold
 * picks a rank among the open pegs ordered by nearness. */
static int random_open(libra *r, const libra_state *s, int leg)
{
    uint64_t h = 0x9E3779B97F4A7C15ull * (uint64_t)(leg + 1);
    for (int i = 0; i < 3; i++) {
        h ^= (uint64_t)(uint32_t)s->cell[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
        h ^= (uint64_t)(s->peg[i] >= 0) * 0xBF58476D1CE4E5B9ull * (uint64_t)(i + 1);
    }
    int open[LIBRA_MAX_PEGS];
    int n = open_by_nearness(r, s, leg, open, LIBRA_MAX_PEGS);
    return n ? open[h % (uint64_t)n] : -1;
}

/* Leg swings from its current joint angles to q_to at the fixed body. */
static int check_swing(libra *r, libra_try *tr, const libra_state *from, int leg,
                       int target, const double q_to[2], am_step *step)
{
    double q[LIBRA_N_LEGS][LIBRA_N_JOINTS];
    memcpy(q, from->q, sizeof q);
    int32_t held[LIBRA_N_LEGS];
    memcpy(held, from->peg, sizeof held);
    held[leg] = -1;
    int32_t near[2] = {from->peg[leg], target};
    const libra_when when = {LIBRA_WHEN_SWING, leg, r->task.peg[target].id};
    for (int i = 1; i < r->swing_samples; i++) {
        double s = (double)i / r->swing_samples;
        q[leg][0] = from->q[leg][0] + s * (q_to[0] - from->q[leg][0]);
        q[leg][1] = from->q[leg][1] + s * (q_to[1] - from->q[leg][1]);
        if (!check_interference(r, tr, &from->body, q, held, leg, near, step, &when))
            return 0;
    }
    return 1;
}

static int do_grab(libra *r, libra_try *tr, const libra_state *s, int leg, int target,
                   libra_state *n, am_step *step)
{
    double q_to[2];
    if (!reach_peg(r, tr, leg, &s->body, target, q_to, step))
        return 0;
    if (s->peg[leg] >= 0) {
        /* The leg lets go first: the others hold the robot while it swings. */
        libra_state mid = *s;
        mid.peg[leg] = -1;
        const libra_when when = {LIBRA_WHEN_LET_GO, leg, -1};
        if (!check_statics(r, tr, &mid, step, &when))
            return 0;
    }
    if (!check_swing(r, tr, s, leg, target, q_to, step))
        return 0;
    n->peg[leg] = target;
    n->q[leg][0] = q_to[0];
    n->q[leg][1] = q_to[1];
    return 1;
}

static int apply_module(libra *r, libra_try *tr, const libra_state *s,
                        const libra_module *m, libra_state *n, am_step *step)
{
    *n = *s;
    switch (m->kind) {
    case LIBRA_MOVE:
    case LIBRA_ROTATE:
        for (int i = 0; i < 3; i++)
            n->cell[i] += m->dcell[i];
        libra_lattice_wrap(&r->lat, n->cell);
        n->body = libra_lattice_pose(&r->lat, n->cell);
        for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
            if (n->peg[leg] >= 0 &&
                !reach_peg(r, tr, leg, &n->body, n->peg[leg], n->q[leg], step))
                return 0;
        return 1;
    case LIBRA_RELEASE:
        if (s->peg[m->leg] < 0)
            return FAIL(tr, step, "leg %d holds no peg to release", m->leg + 1);
        n->peg[m->leg] = -1;
        n->q[m->leg][0] = r->model.leg[m->leg].stowed[0];
        n->q[m->leg][1] = r->model.leg[m->leg].stowed[1];
        return 1;
    case LIBRA_GRAB_NEAREST: {
        int p = nth_nearest(r, s, m->leg, m->arg);
        if (p < 0)
            return FAIL(tr, step, "leg %d has no %s open peg", m->leg + 1,
                        m->arg == 0 ? "nearest" : m->arg == 1 ? "2nd nearest" : "3rd nearest");
        return do_grab(r, tr, s, m->leg, p, n, step);
    }
    case LIBRA_GRAB_RANDOM: {
        int p = random_open(r, s, m->leg);
        if (p < 0)
            return FAIL(tr, step, "leg %d has no open peg", m->leg + 1);
        return do_grab(r, tr, s, m->leg, p, n, step);
    }
    case LIBRA_GRAB_PEG:
        if (s->peg[m->leg] == m->arg)
            return FAIL(tr, step, "leg %d already holds peg %d", m->leg + 1,
                        r->task.peg[m->arg].id);
        if (!peg_open(s, m->arg))
            return FAIL(tr, step, "peg %d is held by another leg", r->task.peg[m->arg].id);
        return do_grab(r, tr, s, m->leg, m->arg, n, step);
    }
    return FAIL(tr, step, "unknown module");
}

/* The checks every resulting state passes. */
static int check_state(libra *r, libra_try *tr, const libra_state *n, am_step *step)
{
    static const int32_t none[2] = {-1, -1};
    double q[LIBRA_N_LEGS][LIBRA_N_JOINTS];
    memcpy(q, n->q, sizeof q);
    static const libra_when in_state = {LIBRA_WHEN_STATE, -1, -1};
    if (!check_interference(r, tr, &n->body, q, n->peg, -1, none, step, &in_state))
        return 0;
    return check_statics(r, tr, n, step, &in_state);
}

/* ---- the start frame ------------------------------------------------------------ */

/* Lengths go to the nearest nanometre and angles to the nearest picoradian
 * once read, so that a task moved or written in other units gives the same
 * numbers to the last bit (0.0254 m read as 1 in or as 2.54 cm differs in
 * its last bit otherwise). */
static double snap(double v, double grid) { return nearbyint(v / grid) * grid; }
#define LIBRA_LENGTH_GRID 1e-9
#define LIBRA_ANGLE_GRID 1e-12

/* Move the task into the start frame (libra_state.h) and set the lattice. */
static void to_start_frame(libra *r)
{
    libra_task *t = &r->task;
    libra_lattice *l = &r->lat;
    l->origin[0] = t->start.x;
    l->origin[1] = t->start.y;
    l->step = t->body_step = snap(t->body_step, LIBRA_LENGTH_GRID);
    l->rotate_step = t->rotate_step = snap(t->rotate_step, LIBRA_ANGLE_GRID);
    l->theta0 = snap(t->start.theta, LIBRA_ANGLE_GRID);
    /* A whole turn in whole steps (5 deg: 72) keeps the turn count in one turn. */
    const double turns = l->rotate_step > 0 ? 2 * M_PI / l->rotate_step : 0;
    const long whole = lround(turns);
    l->turn = whole > 0 && whole < INT32_MAX && fabs((double)whole * l->rotate_step - 2 * M_PI) <= 1e-9
                  ? (int32_t)whole
                  : 0;
    for (size_t p = 0; p < t->n_pegs; p++)
        for (int k = 0; k < 2; k++)
            t->peg[p].at[k] = snap(t->peg[p].at[k] - l->origin[k], LIBRA_LENGTH_GRID);
    for (size_t g = 0; g < t->n_stages; g++) {
        for (int k = 0; k < 2; k++)
            t->stage[g].at[k] = snap(t->stage[g].at[k] - l->origin[k], LIBRA_LENGTH_GRID);
        t->stage[g].tolerance = snap(t->stage[g].tolerance, LIBRA_LENGTH_GRID);
    }
    static const int32_t zero[3] = {0, 0, 0};
    t->start = libra_lattice_pose(l, zero);
}

/* ---- the robot ABI ---------------------------------------------------------------- */

static void libra_reach(void *inst, am_robot_reach *out); /* below, with the filters' queries */

static void libra_destroy(void *inst)
{
    libra *r = inst;
    if (!r)
        return;
    if (r->sim_inst)
        r->sim->destroy(r->sim_inst);
    free(r);
}

static am_status libra_create(const am_host *host, const am_params *params,
                              const am_task_view *task, void **out, am_error *err)
{
    *out = NULL;
    if (!host->sim || !host->sim->def) {
        snprintf(err->msg, sizeof err->msg, "libra needs a simulation plugin (box2d)");
        return err->code = AM_ERR_PLUGIN;
    }
    libra *r = calloc(1, sizeof *r);
    if (!r)
        return AM_ERR_NOMEM;
    r->host = host;
    r->swing_samples = (int)params->value[PARAM_SWING_SAMPLES].num;
    r->controller = params->value[PARAM_FEEDFORWARD].num != 0 ? LIBRA_DYN_FEEDFORWARD
                                                              : LIBRA_DYN_VELOCITY;
    r->replay_rate = params->value[PARAM_REPLAY_RATE].num;
    const am_tree *t = host->tree;
    const am_node *root = NULL;
    char named[128];
    const char *model = libra_model_file(params->value[PARAM_MODEL].str, named, sizeof named, err);
    am_status st = model ? t->load(model, &root, err) : err->code;
    if (st == AM_OK)
        st = libra_model_load(t, root, &r->model, err);
    t->release(root);
    if (st == AM_OK)
        st = libra_task_read(t, task, &r->task, err);
    if (st != AM_OK) {
        free(r);
        return st;
    }
    to_start_frame(r);
    /* The task's limit lowers the actuators' saturation, never raises it. */
    for (int j = 0; j < LIBRA_N_JOINTS; j++)
        if (r->task.joint_torque > 0 && r->task.joint_torque < r->model.actuator[j].torque_limit)
            r->model.actuator[j].torque_limit = r->task.joint_torque;
    build_inventory(r);
    am_robot_reach reach;
    libra_reach(r, &reach);
    libra_heuristic_init(&r->heuristic, &r->task, &reach);
    libra_geometry_init(&r->geom, &r->model, &r->task);
    r->sim = host->sim->def;
    am_error serr = {0};
    st = r->sim->create(host, host->sim->params, &r->geom.model, &r->sim_inst, &serr);
    if (st != AM_OK) {
        r->sim_inst = NULL;
        libra_destroy(r);
        snprintf(err->msg, sizeof err->msg, "the simulation could not start: %.900s", serr.msg);
        return err->code = AM_ERR_PLUGIN;
    }
    *out = r;
    return AM_OK;
}

static size_t libra_n_modules(void *inst) { return ((libra *)inst)->n_modules; }

static void libra_module_info(void *inst, size_t m, am_module_info *out)
{
    *out = ((libra *)inst)->module[m].info;
}

static size_t libra_state_size(void *inst)
{
    (void)inst;
    return sizeof(libra_state);
}

static am_status libra_start_state(void *inst, void *state, am_error *err)
{
    libra *r = inst;
    libra_state s;
    memset(&s, 0, sizeof s);
    s.body = r->task.start; /* cell (0, 0, 0) */
    am_step step = {0};
    step.ok = 1;
    libra_try tr;
    memset(&tr, 0, sizeof tr);
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        s.peg[leg] = r->task.start_peg[leg];
        s.q[leg][0] = r->model.leg[leg].stowed[0];
        s.q[leg][1] = r->model.leg[leg].stowed[1];
        if (s.peg[leg] >= 0 && !reach_peg(r, &tr, leg, &s.body, s.peg[leg], s.q[leg], &step))
            break;
    }
    if (step.ok)
        check_state(r, &tr, &s, &step);
    if (!step.ok)
        return r->host->tree->fail(r->task.start_node, err, "the start state is not valid: %s",
                                   step.reason);
    memcpy(state, &s, sizeof s);
    return AM_OK;
}

/* apply and apply_quiet: the same checks; quiet formats no reason. */
static am_status apply_step(libra *r, const void *state, size_t module, void *next,
                            am_step *step, int quiet)
{
    if (module >= r->n_modules)
        return AM_ERR_INTERNAL;
    libra_state s, n;
    memcpy(&s, state, sizeof s);
    *step = (am_step){.ok = 1}; /* zeroes the rest, as the ABI asks */
    libra_try tr;
    tr.quiet = quiet;
    tr.have_rot = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        tr.have_pt[leg] = 0;
    if (apply_module(r, &tr, &s, &r->module[module], &n, step))
        check_state(r, &tr, &n, step);
    if (!step->ok)
        n = s; /* a failed module leaves the state as it was */
    memcpy(next, &n, sizeof n);
    return AM_OK;
}

static am_status libra_apply(void *inst, const void *state, size_t module, void *next,
                             am_step *step)
{
    return apply_step(inst, state, module, next, step, 0);
}

static am_status libra_apply_quiet(void *inst, const void *state, size_t module, void *next,
                                   am_step *step)
{
    return apply_step(inst, state, module, next, step, 1);
}

static size_t libra_n_stages(void *inst) { return ((libra *)inst)->task.n_stages; }

static void libra_progress(void *inst, const void *state, size_t stage, am_progress *out)
{
    libra *r = inst;
    libra_state s;
    memcpy(&s, state, sizeof s);
    const libra_goal *g = &r->task.stage[stage < r->task.n_stages ? stage : r->task.n_stages - 1];
    out->body = hypot(s.body.x - g->at[0], s.body.y - g->at[1]);
    out->limbs = 0;
    libra_leg_points pts[LIBRA_N_LEGS];
    libra_fk_legs(&r->model, &s.body, (const double(*)[LIBRA_N_JOINTS])s.q, pts);
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        out->limbs += hypot(pts[leg].foot[0] - g->at[0], pts[leg].foot[1] - g->at[1]);
    /* Exact up to rounding: a body on the tolerance circle is there, in any
     * frame (the lattice and the goal are the same numbers in all). */
    out->reached = out->body <= g->tolerance * (1 + 1e-9);
}

typedef struct libra_key {
    int32_t x, y, theta;
    int32_t peg[LIBRA_N_LEGS];
} libra_key;

static size_t libra_key_size(void *inst)
{
    (void)inst;
    return sizeof(libra_key);
}

/* Free legs are always stowed and held legs' angles follow from the body
 * and the peg, so the body's lattice cell and the pegs identify a state. */
static void libra_state_key(void *inst, const void *state, void *key)
{
    (void)inst;
    libra_state s;
    memcpy(&s, state, sizeof s);
    libra_key k;
    memset(&k, 0, sizeof k);
    k.x = s.cell[0];
    k.y = s.cell[1];
    k.theta = s.cell[2];
    memcpy(k.peg, s.peg, sizeof k.peg);
    memcpy(key, &k, sizeof k);
}

/* describe, with the statics' torques or (describe_geometry) without. */
static void describe_state(void *inst, const void *state, am_state_desc *out, int statics)
{
    libra *r = inst;
    libra_state s;
    memcpy(&s, state, sizeof s);
    memset(out, 0, sizeof *out);
    const double *o = r->lat.origin; /* described in the world */
    out->body = s.body;
    out->body.x += o[0];
    out->body.y += o[1];
    out->n_limbs = LIBRA_N_LEGS;
    libra_leg_points pts[LIBRA_N_LEGS];
    libra_fk_legs(&r->model, &s.body, (const double(*)[LIBRA_N_JOINTS])s.q, pts);
    libra_statics sx;
    sx.supported = 0;
    if (statics) {
        libra_stance st = libra_stance_of(&s);
        libra_statics_solve_fk(&r->model, &st, pts, &sx);
    }
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        const libra_leg_points p = pts[leg];
        am_limb_desc *l = &out->limb[leg];
        l->contact = s.peg[leg];
        l->contact_id = s.peg[leg] >= 0 ? r->task.peg[s.peg[leg]].id : -1;
        l->n_points = 3;
        for (int k = 0; k < 2; k++) {
            l->point[0][k] = p.hip[k] + o[k];
            l->point[1][k] = p.knee[k] + o[k];
            l->point[2][k] = p.foot[k] + o[k];
        }
        l->n_joints = LIBRA_N_JOINTS;
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            l->q[j] = s.q[leg][j];
            l->torque[j] = sx.supported ? sx.torque[leg][j] : 0;
        }
    }
    out->peak_torque = sx.supported ? sx.peak_torque : 0;
}

static void libra_describe(void *inst, const void *state, am_state_desc *out)
{
    describe_state(inst, state, out, 1);
}

static void libra_describe_geometry(void *inst, const void *state, am_state_desc *out)
{
    describe_state(inst, state, out, 0);
}

/* ---- queries for filters ------------------------------------------------------ */

static void libra_module_action(void *inst, size_t module, am_module_action *out)
{
    const libra_module *m = &((libra *)inst)->module[module];
    out->limb = m->leg;
    out->contact = -1;
    switch (m->kind) {
    case LIBRA_MOVE:
    case LIBRA_ROTATE:
        out->kind = AM_ACTION_BODY;
        break;
    case LIBRA_RELEASE:
        out->kind = AM_ACTION_RELEASE;
        break;
    case LIBRA_GRAB_NEAREST:
    case LIBRA_GRAB_RANDOM:
        out->kind = AM_ACTION_GRASP; /* the peg is chosen when applied */
        break;
    case LIBRA_GRAB_PEG:
        out->kind = AM_ACTION_GRASP;
        out->contact = m->arg;
        break;
    }
}

static size_t libra_n_contacts(void *inst) { return ((libra *)inst)->task.n_pegs; }

static void libra_contact_at(void *inst, size_t contact, double xy[2])
{
    const libra *r = inst;
    xy[0] = r->task.peg[contact].at[0] + r->lat.origin[0];
    xy[1] = r->task.peg[contact].at[1] + r->lat.origin[1];
}

/* Hip-foot distance at knee bend b (rad, |q2|): law of cosines. */
static double libra_span(const libra_model *m, double b)
{
    const double l1 = m->link_length[0], l2 = m->link_length[1];
    double d2 = l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * cos(b);
    return sqrt(d2 > 0 ? d2 : 0);
}

/* The hip-foot distances libra_ik can accept: the knee's range (on its bend
 * side, so |q2| runs over [lo, hi] or [-hi, -lo]) maps monotonically onto
 * distances, cut by the links' reach. Widened by the IK's own tolerances and
 * a rounding slack, so a peg the IK reaches is never outside. */
static void libra_reach(void *inst, am_robot_reach *out)
{
    const libra_model *m = &((libra *)inst)->model;
    /* tol: libra_ik's reach eps and libra_in_range's angle eps; slack: rounding. */
    const double tol = 1e-12, slack = 1e-9;
    memset(out, 0, sizeof *out);
    out->n_limbs = LIBRA_N_LEGS;
    out->min_support = 2; /* check_statics: at least two legs hold the robot */
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        const libra_leg_model *g = &m->leg[leg];
        const libra_range *k = &g->range[LIBRA_KNEE];
        double bmin = g->bend > 0 ? k->lo : -k->hi, bmax = g->bend > 0 ? k->hi : -k->lo;
        bmin = fmax(bmin - tol, 0.0);
        bmax = fmin(bmax + tol, M_PI);
        am_limb_reach *l = &out->limb[leg];
        l->root_radius = hypot(g->hip[0], g->hip[1]);
        l->min = fmax(libra_span(m, bmax), m->min_reach - tol) - slack;
        l->max = fmin(libra_span(m, bmin), m->max_reach + tol) + slack;
        if (l->min < 0)
            l->min = 0;
    }
}

static void libra_stage_target(void *inst, size_t stage, double xy[2])
{
    const libra *r = inst;
    xy[0] = r->task.stage[stage].at[0] + r->lat.origin[0];
    xy[1] = r->task.stage[stage].at[1] + r->lat.origin[1];
}

/* The dynamic replay lives in libra_dynamic.c; it needs these of the instance. */
static am_status libra_dynamic(void *inst, const void *const *states, size_t n, double *peak,
                               int *held, am_error *err)
{
    const libra *r = inst;
    libra_dynamic_world w = {&r->model, &r->task, r->sim, r->sim_inst, r->controller,
                             r->replay_rate};
    return libra_dynamic_replay(&w, states, n, peak, held, err);
}

static am_status libra_dynamic_detail(void *inst, const void *const *states, size_t n,
                                      am_dynamic_state *out, am_error *err)
{
    const libra *r = inst;
    libra_dynamic_world w = {&r->model, &r->task, r->sim, r->sim_inst, r->controller,
                             r->replay_rate};
    return libra_dynamic_replay_detail(&w, states, n, NULL, out, err);
}

/* The simulation draws in the start frame; the sink hears the world. */
typedef struct world_sink {
    const am_draw_sink *to;
    double o[2];
} world_sink;

#define LIBRA_DRAW_MAX_VERTICES 64

static void ws_polygon(void *ctx, const double (*v)[2], uint32_t n, uint32_t colour, int filled)
{
    const world_sink *w = ctx;
    double t[LIBRA_DRAW_MAX_VERTICES][2];
    if (n > LIBRA_DRAW_MAX_VERTICES)
        n = LIBRA_DRAW_MAX_VERTICES;
    for (uint32_t i = 0; i < n; i++)
        t[i][0] = v[i][0] + w->o[0], t[i][1] = v[i][1] + w->o[1];
    w->to->polygon(w->to->ctx, (const double(*)[2])t, n, colour, filled);
}

static void ws_circle(void *ctx, const double c[2], double rad, uint32_t colour, int filled)
{
    const world_sink *w = ctx;
    const double t[2] = {c[0] + w->o[0], c[1] + w->o[1]};
    w->to->circle(w->to->ctx, t, rad, colour, filled);
}

static void ws_segment(void *ctx, const double a[2], const double b[2], uint32_t colour)
{
    const world_sink *w = ctx;
    const double ta[2] = {a[0] + w->o[0], a[1] + w->o[1]};
    const double tb[2] = {b[0] + w->o[0], b[1] + w->o[1]};
    w->to->segment(w->to->ctx, ta, tb, colour);
}

/* The pegs and the robot in a state, drawn by the simulation plugin from
 * the same model its interference query uses. */
static am_status libra_draw(void *inst, const void *state, const am_draw_sink *sink)
{
    libra *r = inst;
    libra_state s;
    memcpy(&s, state, sizeof s);
    am_pose poses[LIBRA_N_BODIES];
    libra_geometry_poses(&r->model, &s.body, s.q, poses);
    world_sink w = {sink, {r->lat.origin[0], r->lat.origin[1]}};
    am_draw_sink ws = {&w, ws_polygon, ws_circle, ws_segment};
    return r->sim->draw(r->sim_inst, poses, &ws) == AM_OK ? AM_OK : AM_ERR_PLUGIN;
}

/* The search heuristic lives in libra_heuristic.c. */
static double libra_heuristic_hook(void *inst, const void *state, size_t stage)
{
    return libra_heuristic_of(&((const libra *)inst)->heuristic, state, stage);
}

/* describe()'s points of a leg (ABI 1.6 output words). */
static const char *const libra_point_names[] = {"hip", "knee", "foot", NULL};

static const am_robot_def libra_def = {
    AM_PLUGIN_HEADER(AM_KIND_ROBOT, am_robot_def, "libra", "0.1.0",
                     "LIBRA: planar three-legged pegboard climber (Bevly, Farritor, Dubowsky)",
                     libra_params, N_PARAMS),
    "box2d",
    libra_create,
    libra_destroy,
    libra_n_modules,
    libra_module_info,
    libra_state_size,
    libra_start_state,
    libra_apply,
    libra_n_stages,
    libra_progress,
    libra_key_size,
    libra_state_key,
    libra_describe,
    libra_module_action,
    libra_n_contacts,
    libra_contact_at,
    libra_reach,
    libra_stage_target,
    libra_dynamic,
    libra_draw,
    libra_heuristic_hook,
    libra_dynamic_detail,
    "leg", "legs", "peg", "pegs", libra_point_names, /* output words (ABI 1.6) */
    0, /* output_flags: it reports joint torques */
    libra_apply_quiet,
    libra_describe_geometry,
};

AM_SDK_ENTRY(libra_def)
