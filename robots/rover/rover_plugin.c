/* The rover robot plugin: a planar two-wheeled rover with a two-link
 * sampling arm on a terrain profile, after the rock-sampling rovers of the
 * paper's reference [10]. Modules drive it a step forward or back, deploy
 * the arm to a rock, grab a sample and stow the arm (dropping the sample in
 * the bin). Every resulting state passes: the wheels on the terrain; no
 * interference of the chassis or arm with the terrain or the rocks (the
 * simulation plugin's overlap query, also along the arm's swing); the arm's
 * reach and joint ranges; joint hold torques within limits; static tip-over
 * stability; and the module's electrical power within the power system's.
 */
#include <amplan/robot.h>
#include <amplan/sdk/robot_util.h>

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rover_arm.h"
#include "rover_model.h"
#include "rover_task.h"
#include "rover_terrain.h"

enum { ROVER_CHASSIS, ROVER_REAR, ROVER_FRONT, ROVER_LINK1, ROVER_LINK2, ROVER_N_BODIES };
#define ROVER_N_SIM_JOINTS 4
#define ROVER_TERRAIN_ITEM ROVER_N_BODIES
#define ROVER_ROCK_ITEM(k) (ROVER_N_BODIES + 1 + (uint32_t)(k))
#define ROVER_NEAREST 3 /* modules 091..093 */
#define ROVER_MAX_MODULES (4 + ROVER_NEAREST + ROVER_MAX_ROCKS)
#define ROVER_MAX_PAIRS 32

typedef enum rover_module_kind {
    ROVER_DRIVE,          /* 001 forward (arg +1), 002 back (arg -1) */
    ROVER_STOW,           /* 010 */
    ROVER_GRAB,           /* 020 */
    ROVER_DEPLOY_NEAREST, /* 091..093: arg = 0, 1, 2 (k-th nearest unsampled rock) */
    ROVER_DEPLOY_ROCK     /* 1XX: arg = rock index */
} rover_module_kind;

typedef struct rover_module {
    rover_module_kind kind;
    int arg;
    am_module_info info;
} rover_module;

/* A state: plain data, copied by the core. body and rear follow from cell
 * (kept so progress and describe need not place the rover again). */
typedef struct rover_state {
    int32_t cell;        /* rear wheel x = start + cell * drive_step */
    int32_t rock;        /* the rock (index) the arm is at, -1: stowed */
    int32_t holding;     /* the gripper holds rock's sample */
    uint32_t collected;  /* bit i: rock i's sample is in the bin */
    double q[ROVER_N_JOINTS];
    am_pose body;
    double rear[2];      /* the rear wheel centre */
} rover_state;

typedef struct rover_key {
    int32_t cell, rock, holding;
    uint32_t collected;
} rover_key;

typedef struct rover {
    const am_host *host;
    rover_model model;
    rover_task task;
    double limit[ROVER_N_JOINTS]; /* N*m, the model's, lowered by the task's */
    int swing_samples;
    const am_sim_def *sim;
    void *sim_inst;
    am_sim_body bodies[ROVER_N_BODIES];
    am_sim_joint joints[ROVER_N_SIM_JOINTS];
    am_sim_obstacle obstacles[1 + ROVER_MAX_ROCKS];
    char rock_name[ROVER_MAX_ROCKS][16];
    size_t n_modules;
    rover_module module[ROVER_MAX_MODULES];
} rover;

enum { PARAM_MODEL, PARAM_SWING_SAMPLES, N_PARAMS };

static const am_param_spec rover_params[N_PARAMS] = {
    {"model", AM_PARAM_STRING, 0, "robots/rover/rover.yaml", 0, 0, "",
     "the robot model file (every number of the model)"},
    {"swing_samples", AM_PARAM_INT, 8, NULL, 1, 64, "",
     "configurations checked for interference, torque and tip-over along an arm swing"},
};

/* ---- inventory -------------------------------------------------------------- */

static void add_module(rover *r, rover_module_kind kind, int arg, const char *id,
                       const char *name)
{
    rover_module *m = &r->module[r->n_modules++];
    m->kind = kind;
    m->arg = arg;
    snprintf(m->info.id, sizeof m->info.id, "%.15s", id);
    snprintf(m->info.name, sizeof m->info.name, "%.63s", name);
}

static void build_inventory(rover *r)
{
    static const char *const nth[ROVER_NEAREST] = {"nearest", "2nd nearest", "3rd nearest"};
    char id[32], name[96];
    add_module(r, ROVER_DRIVE, +1, "001", "drive forward");
    add_module(r, ROVER_DRIVE, -1, "002", "drive back");
    add_module(r, ROVER_STOW, 0, "010", "stow the arm");
    add_module(r, ROVER_GRAB, 0, "020", "grab a sample");
    for (int k = 0; k < ROVER_NEAREST; k++) {
        snprintf(id, sizeof id, "09%d", k + 1);
        snprintf(name, sizeof name, "deploy the arm to the %s unsampled rock", nth[k]);
        add_module(r, ROVER_DEPLOY_NEAREST, k, id, name);
    }
    for (size_t i = 0; i < r->task.n_rocks; i++) {
        snprintf(id, sizeof id, "1%02d", r->task.rock[i].id);
        snprintf(name, sizeof name, "deploy the arm to rock %d", r->task.rock[i].id);
        add_module(r, ROVER_DEPLOY_ROCK, (int)i, id, name);
    }
}

/* ---- the simulation model ------------------------------------------------------ */

static void capsule(am_sim_body *b, const char *name, double len, double radius, double mass,
                    double com)
{
    b->name = name;
    b->shape.type = AM_SHAPE_CAPSULE;
    b->shape.radius = radius;
    b->shape.n = 2;
    b->shape.v[1][0] = len;
    b->mass = mass;
    b->com[0] = com * len;
    b->inertia = mass * len * len / 12;
}

static void build_geometry(rover *r, am_sim_model *out)
{
    const rover_model *m = &r->model;
    am_sim_body *c = &r->bodies[ROVER_CHASSIS];
    double x0 = -0.5 * m->chassis_length, x1 = 0.5 * m->chassis_length;
    double y0 = m->clearance, y1 = m->clearance + m->chassis_height;
    c->name = "chassis";
    c->shape.type = AM_SHAPE_POLYGON;
    c->shape.n = 4;
    double box[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    memcpy(c->shape.v, box, sizeof box);
    c->mass = m->chassis_mass;
    c->com[1] = 0.5 * (y0 + y1);
    c->inertia = m->chassis_mass * (m->chassis_length * m->chassis_length +
                                    m->chassis_height * m->chassis_height) / 12;
    for (int w = 0; w < 2; w++) {
        am_sim_body *b = &r->bodies[ROVER_REAR + w];
        b->name = w == 0 ? "rear wheel" : "front wheel";
        b->shape.type = AM_SHAPE_CIRCLE;
        b->shape.radius = m->wheel_radius;
        b->shape.n = 1;
        b->mass = m->wheel_mass;
        b->inertia = 0.5 * m->wheel_mass * m->wheel_radius * m->wheel_radius;
        am_sim_joint *j = &r->joints[w];
        j->body_a = ROVER_CHASSIS;
        j->body_b = ROVER_REAR + (uint32_t)w;
        j->anchor_a[0] = (w == 0 ? -0.5 : 0.5) * m->wheel_base;
        j->lower = -3; /* wheels turn freely; the joint only pins them */
        j->upper = 3;
        j->max_torque = 1;
    }
    capsule(&r->bodies[ROVER_LINK1], "arm link 1", m->link_length[0], m->link_radius,
            m->link_mass[0], m->link_com[0]);
    capsule(&r->bodies[ROVER_LINK2], "arm link 2", m->link_length[1], m->link_radius,
            m->link_mass[1], m->link_com[1]);
    for (int k = 0; k < ROVER_N_JOINTS; k++) {
        am_sim_joint *j = &r->joints[2 + k];
        j->body_a = k == 0 ? ROVER_CHASSIS : ROVER_LINK1;
        j->body_b = k == 0 ? ROVER_LINK1 : ROVER_LINK2;
        if (k == 0)
            memcpy(j->anchor_a, m->shoulder, sizeof j->anchor_a);
        else
            j->anchor_a[0] = m->link_length[0];
        j->lower = m->range[k].lo;
        j->upper = m->range[k].hi;
        j->max_torque = r->limit[k];
    }
    am_sim_obstacle *t = &r->obstacles[0];
    t->name = "terrain";
    t->shape.type = AM_SHAPE_CHAIN;
    t->shape.n = (uint32_t)r->task.terrain.n;
    t->shape.chain = (const double(*)[2])r->task.terrain.p;
    for (size_t k = 0; k < r->task.n_rocks; k++) {
        am_sim_obstacle *o = &r->obstacles[1 + k];
        snprintf(r->rock_name[k], sizeof r->rock_name[k], "rock %d", r->task.rock[k].id);
        o->name = r->rock_name[k];
        o->shape.type = AM_SHAPE_CIRCLE;
        o->shape.radius = r->task.rock[k].radius;
        o->shape.n = 1;
        memcpy(o->shape.v[0], r->task.rock[k].at, sizeof o->shape.v[0]);
    }
    *out = (am_sim_model){ROVER_N_BODIES, r->bodies, ROVER_N_SIM_JOINTS, r->joints,
                          1 + r->task.n_rocks, r->obstacles, {0, -m->gravity}};
}

static void body_poses(const rover *r, const rover_state *s, am_pose poses[ROVER_N_BODIES])
{
    rover_arm_points p;
    rover_arm_fk(&r->model, &s->body, s->q, &p);
    double front[2], local[2] = {0.5 * r->model.wheel_base, 0};
    rover_to_world(&s->body, local, front);
    double a1 = s->body.theta + s->q[0];
    poses[ROVER_CHASSIS] = s->body;
    poses[ROVER_REAR] = (am_pose){s->rear[0], s->rear[1], s->body.theta};
    poses[ROVER_FRONT] = (am_pose){front[0], front[1], s->body.theta};
    poses[ROVER_LINK1] = (am_pose){p.shoulder[0], p.shoulder[1], a1};
    poses[ROVER_LINK2] = (am_pose){p.elbow[0], p.elbow[1], a1 + s->q[1]};
}

static const char *item_name(const rover *r, uint32_t item, char *buf, size_t size)
{
    if (item < ROVER_N_BODIES)
        snprintf(buf, size, "the %s", r->bodies[item].name);
    else if (item == ROVER_TERRAIN_ITEM)
        snprintf(buf, size, "the terrain");
    else if (item - ROVER_ROCK_ITEM(0) < r->task.n_rocks)
        snprintf(buf, size, "rock %d", r->task.rock[item - ROVER_ROCK_ITEM(0)].id);
    else
        snprintf(buf, size, "item %u", item);
    return buf;
}

/* ---- checks --------------------------------------------------------------------- */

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

static double payload(const rover *r, const rover_state *s)
{
    return s->holding ? r->task.rock[s->rock].mass : 0;
}

static double stored(const rover *r, const rover_state *s)
{
    double kg = 0;
    for (size_t k = 0; k < r->task.n_rocks; k++)
        if (s->collected >> k & 1u)
            kg += r->task.rock[k].mass;
    return kg;
}

static int sampled(const rover_state *s, int rock)
{
    return (s->collected >> rock & 1u) || (s->holding && s->rock == rock);
}

/* Place the rover of state s on the terrain (body, rear); 0 if off it. */
static int place(const rover *r, rover_state *s, rover_stance *st)
{
    if (!rover_place(&r->task.terrain, &r->model,
                     r->task.start_x + s->cell * r->task.drive_step, st))
        return 0;
    s->body = st->body;
    memcpy(s->rear, st->wheel[0], sizeof s->rear);
    return 1;
}

/* No part of the rover touches the terrain or a rock, except the wheels
 * (they stand on the terrain and roll over the rocks, which the chassis
 * clears) and the gripper on the rocks in touch[] (-1: none). */
static int check_interference(rover *r, const rover_state *s, const int touch[2],
                              am_step *step, const char *when)
{
    am_pose poses[ROVER_N_BODIES];
    body_poses(r, s, poses);
    am_sim_pair ignore[2 * (1 + ROVER_MAX_ROCKS) + 2];
    size_t n = 0;
    for (uint32_t w = ROVER_REAR; w <= ROVER_FRONT; w++) {
        ignore[n++] = (am_sim_pair){w, ROVER_TERRAIN_ITEM};
        for (size_t k = 0; k < r->task.n_rocks; k++)
            ignore[n++] = (am_sim_pair){w, ROVER_ROCK_ITEM(k)};
    }
    for (int i = 0; i < 2; i++)
        if (touch[i] >= 0)
            ignore[n++] = (am_sim_pair){ROVER_LINK2, ROVER_ROCK_ITEM(touch[i])};
    am_sim_pair hit[ROVER_MAX_PAIRS];
    size_t n_hit = 0;
    if (r->sim->overlaps(r->sim_inst, poses, ignore, n, hit, ROVER_MAX_PAIRS, &n_hit) != AM_OK)
        return fail(step, "the simulation's interference query failed");
    if (n_hit == 0)
        return 1;
    char a[32], b[32];
    return fail(step, "%s%s hits %s", when, item_name(r, hit[0].a, a, sizeof a),
                item_name(r, hit[0].b, b, sizeof b));
}

/* Torques and tip-over of state s (placed at st); fills the step's terms. */
static int check_statics(rover *r, const rover_state *s, const rover_stance *st, am_step *step,
                         const char *when, rover_statics *out)
{
    rover_statics_solve(&r->model, st, s->q, payload(r, s), stored(r, s), r->limit, out);
    if (out->ratio > 1) {
        int j = out->ratio_joint;
        return fail(step, "%sthe %s needs %.2f N*m to hold the arm, more than its %.2f N*m", when,
                    j == ROVER_SHOULDER ? "shoulder" : "elbow", fabs(out->torque[j]),
                    r->limit[j]);
    }
    if (out->tips)
        return fail(step,
                    "%sthe rover tips over: its centre of mass is at x = %.3f m, not within "
                    "[%.3f, %.3f] m between the wheel contacts (%.3f m margin)",
                    when, out->com[0], fmin(st->contact[0][0], st->contact[1][0]),
                    fmax(st->contact[0][0], st->contact[1][0]), r->model.tip_margin);
    return 1;
}

/* The checks of a resulting state; extra is the module's power beyond
 * idling and holding (driving, the gripper). */
static int check_state(rover *r, rover_state *n, double extra, am_step *step)
{
    rover_stance st;
    if (!place(r, n, &st))
        return fail(step, "the rover would leave the terrain (rear wheel at x = %.3f m)",
                    r->task.start_x + n->cell * r->task.drive_step);
    int touch[2] = {n->rock, -1};
    if (!check_interference(r, n, touch, step, ""))
        return 0;
    rover_statics sx;
    if (!check_statics(r, n, &st, step, "", &sx))
        return 0;
    double power = r->model.idle_power + sx.hold_power + extra;
    if (power > r->model.power_limit)
        return fail(step, "the module needs %.1f W, more than the %.1f W the power system gives",
                    power, r->model.power_limit);
    step->peak_torque = fmax(fabs(sx.torque[0]), fabs(sx.torque[1]));
    step->torque_ratio = sx.ratio;
    step->power = power;
    step->stability = sx.tip;
    return 1;
}

/* The arm swings from s's angles to q_to (the body still); touch[] are the
 * rocks the gripper may touch on the way (the one it leaves, the one it
 * goes to). Interference, torque and tip-over are checked along the way. */
static int check_swing(rover *r, const rover_state *s, const double q_to[2], const int touch[2],
                       const char *when, am_step *step)
{
    rover_state mid = *s;
    rover_stance st;
    if (!place(r, &mid, &st))
        return fail(step, "the rover is off the terrain");
    for (int i = 1; i < r->swing_samples; i++) {
        double f = (double)i / r->swing_samples;
        for (int j = 0; j < ROVER_N_JOINTS; j++)
            mid.q[j] = s->q[j] + f * (q_to[j] - s->q[j]);
        rover_statics sx;
        if (!check_interference(r, &mid, touch, step, when) ||
            !check_statics(r, &mid, &st, step, when, &sx))
            return 0;
    }
    return 1;
}

static int deploy(rover *r, const rover_state *s, int rock, rover_state *n, am_step *step)
{
    const rover_rock *k = &r->task.rock[rock];
    double q[2];
    int joint = 0;
    switch (rover_arm_ik(&r->model, &s->body, k->at, q, &joint)) {
    case ROVER_IK_OK:
        break;
    case ROVER_IK_TOO_FAR:
        return fail(step, "rock %d is out of the arm's reach (farther than %.3f m)", k->id,
                    r->model.link_length[0] + r->model.link_length[1]);
    case ROVER_IK_TOO_CLOSE:
        return fail(step, "rock %d is too close to the shoulder for the arm", k->id);
    case ROVER_IK_RANGE:
        return fail(step, "reaching rock %d needs the %s at %.1f deg, outside [%.1f, %.1f] deg",
                    k->id, joint == ROVER_SHOULDER ? "shoulder" : "elbow", q[joint] * 180 / M_PI,
                    r->model.range[joint].lo * 180 / M_PI, r->model.range[joint].hi * 180 / M_PI);
    }
    char when[64];
    snprintf(when, sizeof when, "while the arm swings to rock %d, ", k->id);
    int touch[2] = {s->rock, rock};
    if (!check_swing(r, s, q, touch, when, step))
        return 0;
    n->rock = rock;
    memcpy(n->q, q, sizeof n->q);
    return 1;
}

/* The k-th nearest unsampled rock to the shoulder that the arm is not at. */
static int nth_nearest(const rover *r, const rover_state *s, int k)
{
    double sh[2];
    rover_to_world(&s->body, r->model.shoulder, sh);
    int best[ROVER_NEAREST] = {-1, -1, -1};
    double d[ROVER_NEAREST] = {INFINITY, INFINITY, INFINITY};
    for (size_t i = 0; i < r->task.n_rocks; i++) {
        if (sampled(s, (int)i) || s->rock == (int)i)
            continue;
        double di = hypot(r->task.rock[i].at[0] - sh[0], r->task.rock[i].at[1] - sh[1]);
        for (int a = 0; a < ROVER_NEAREST; a++)
            if (di < d[a]) {
                for (int b = ROVER_NEAREST - 1; b > a; b--)
                    d[b] = d[b - 1], best[b] = best[b - 1];
                d[a] = di;
                best[a] = (int)i;
                break;
            }
    }
    return best[k];
}

/* Apply m to s into n; *extra receives the module's own power. */
static int apply_module(rover *r, const rover_state *s, const rover_module *m, rover_state *n,
                        double *extra, am_step *step)
{
    *n = *s;
    *extra = 0;
    switch (m->kind) {
    case ROVER_DRIVE: {
        if (s->rock >= 0)
            return fail(step, "stow the arm before driving");
        n->cell += m->arg;
        rover_stance st;
        if (!place(r, n, &st))
            return fail(step, "the rover would leave the terrain (rear wheel at x = %.3f m)",
                        r->task.start_x + n->cell * r->task.drive_step);
        double mass = r->model.total_mass + stored(r, s);
        *extra = rover_drive_power(&r->model, mass, &s->body, &n->body);
        return 1;
    }
    case ROVER_STOW: {
        if (s->rock < 0)
            return fail(step, "the arm is already stowed");
        int touch[2] = {s->rock, -1};
        if (!check_swing(r, s, r->model.stowed, touch, "while the arm stows, ", step))
            return 0;
        if (s->holding)
            n->collected |= 1u << s->rock;
        n->holding = 0;
        n->rock = -1;
        memcpy(n->q, r->model.stowed, sizeof n->q);
        return 1;
    }
    case ROVER_GRAB:
        if (s->rock < 0)
            return fail(step, "the arm is stowed: deploy it to a rock first");
        if (s->holding)
            return fail(step, "the gripper already holds rock %d's sample",
                        r->task.rock[s->rock].id);
        if (s->collected >> s->rock & 1u)
            return fail(step, "rock %d was sampled already", r->task.rock[s->rock].id);
        n->holding = 1;
        *extra = r->model.gripper_power;
        return 1;
    case ROVER_DEPLOY_NEAREST: {
        static const char *const nth[ROVER_NEAREST] = {"nearest", "2nd nearest", "3rd nearest"};
        if (s->holding)
            return fail(step, "stow rock %d's sample before deploying the arm",
                        r->task.rock[s->rock].id);
        int k = nth_nearest(r, s, m->arg);
        if (k < 0)
            return fail(step, "there is no %s unsampled rock", nth[m->arg]);
        return deploy(r, s, k, n, step);
    }
    case ROVER_DEPLOY_ROCK: {
        const rover_rock *k = &r->task.rock[m->arg];
        if (s->rock == m->arg)
            return fail(step, "the arm is already at rock %d", k->id);
        if (s->holding)
            return fail(step, "stow rock %d's sample before deploying the arm",
                        r->task.rock[s->rock].id);
        if (sampled(s, m->arg))
            return fail(step, "rock %d was sampled already", k->id);
        return deploy(r, s, m->arg, n, step);
    }
    }
    return fail(step, "unknown module");
}

/* ---- the robot ABI ---------------------------------------------------------------- */

static void rover_destroy(void *inst)
{
    rover *r = inst;
    if (!r)
        return;
    if (r->sim_inst)
        r->sim->destroy(r->sim_inst);
    free(r);
}

static const am_robot_def rover_def;

static am_status rover_create(const am_host *host, const am_params *params,
                              const am_task_view *task, void **out, am_error *err)
{
    *out = NULL;
    void *mem = NULL;
    am_status st = am_sdk_need_sim(host, "rover", rover_def.sim, err);
    if (st != AM_OK || (st = am_sdk_new(sizeof(rover), &mem, err, "rover")) != AM_OK)
        return st;
    rover *r = mem;
    r->host = host;
    r->swing_samples = (int)params->value[PARAM_SWING_SAMPLES].num;
    const am_tree *t = host->tree;
    const am_node *root = NULL;
    st = t->load(params->value[PARAM_MODEL].str, &root, err);
    if (st == AM_OK)
        st = rover_model_load(t, root, &r->model, err);
    t->release(root);
    if (st == AM_OK)
        st = rover_task_read(t, task, &r->task, err);
    if (st != AM_OK) {
        free(r);
        return st;
    }
    /* The task's limit lowers the motors' limits, never raises them. */
    for (int j = 0; j < ROVER_N_JOINTS; j++) {
        r->limit[j] = r->model.torque_limit[j];
        if (r->task.joint_torque > 0 && r->task.joint_torque < r->limit[j])
            r->limit[j] = r->task.joint_torque;
    }
    build_inventory(r);
    am_sim_model model;
    build_geometry(r, &model);
    r->sim = host->sim->def;
    if ((st = am_sdk_sim_start(host, &model, &r->sim_inst, err)) != AM_OK) {
        rover_destroy(r);
        return st;
    }
    *out = r;
    return AM_OK;
}

static size_t rover_n_modules(void *inst) { return ((rover *)inst)->n_modules; }

static void rover_module_info(void *inst, size_t m, am_module_info *out)
{
    *out = ((rover *)inst)->module[m].info;
}

static size_t rover_state_size(void *inst)
{
    (void)inst;
    return sizeof(rover_state);
}

static am_status rover_start_state(void *inst, void *state, am_error *err)
{
    rover *r = inst;
    rover_state s;
    memset(&s, 0, sizeof s);
    s.rock = -1;
    memcpy(s.q, r->model.stowed, sizeof s.q);
    am_step step = {0};
    step.ok = 1;
    if (!check_state(r, &s, 0, &step))
        return r->host->tree->fail(r->task.start_node, err, "the start state is not valid: %s",
                                   step.reason);
    memcpy(state, &s, sizeof s);
    return AM_OK;
}

static am_status rover_apply(void *inst, const void *state, size_t module, void *next,
                             am_step *step)
{
    rover *r = inst;
    if (module >= r->n_modules)
        return AM_ERR_INTERNAL;
    rover_state s, n;
    memcpy(&s, state, sizeof s);
    memset(step, 0, sizeof *step);
    step->ok = 1;
    double extra;
    if (apply_module(r, &s, &r->module[module], &n, &extra, step))
        check_state(r, &n, extra, step);
    if (!step->ok)
        n = s; /* a failed module leaves the state as it was */
    memcpy(next, &n, sizeof n);
    return AM_OK;
}

static size_t rover_n_stages(void *inst) { return ((rover *)inst)->task.n_samples + 1; }

static void rover_stage_target(void *inst, size_t stage, double xy[2])
{
    const rover *r = inst;
    if (stage < r->task.n_samples) {
        memcpy(xy, r->task.rock[r->task.sample[stage]].at, 2 * sizeof xy[0]);
        return;
    }
    xy[0] = r->task.home_x;
    xy[1] = rover_terrain_top(&r->task.terrain, r->task.home_x, r->model.wheel_radius);
}

/* Stages: each sample of the goal in order (reached when it is in the bin),
 * then home (the rear wheel within tolerance of home x, the arm stowed).
 * body is the rear wheel centre's distance to the stage's target, limbs the
 * gripper's. */
static void rover_progress(void *inst, const void *state, size_t stage, am_progress *out)
{
    rover *r = inst;
    rover_state s;
    memcpy(&s, state, sizeof s);
    if (stage > r->task.n_samples)
        stage = r->task.n_samples;
    double target[2];
    rover_stage_target(r, stage, target);
    rover_arm_points p;
    rover_arm_fk(&r->model, &s.body, s.q, &p);
    out->body = hypot(s.rear[0] - target[0], s.rear[1] - target[1]);
    out->limbs = hypot(p.tip[0] - target[0], p.tip[1] - target[1]);
    if (stage < r->task.n_samples)
        out->reached = (int)(s.collected >> r->task.sample[stage] & 1u);
    else
        out->reached = s.rock < 0 && fabs(s.rear[0] - r->task.home_x) <= r->task.home_tolerance;
}

static size_t rover_key_size(void *inst)
{
    (void)inst;
    return sizeof(rover_key);
}

/* The arm's angles follow from the rock it is at (or stowed) and the body
 * from the cell, so these identify a state. */
static void rover_state_key(void *inst, const void *state, void *key)
{
    (void)inst;
    rover_state s;
    memcpy(&s, state, sizeof s);
    rover_key k = {s.cell, s.rock, s.holding, s.collected};
    memcpy(key, &k, sizeof k);
}

static void rover_describe(void *inst, const void *state, am_state_desc *out)
{
    rover *r = inst;
    rover_state s;
    memcpy(&s, state, sizeof s);
    memset(out, 0, sizeof *out);
    out->body = s.body;
    out->n_limbs = 1;
    rover_stance st;
    rover_state placed = s;
    rover_statics sx = {0};
    if (place(r, &placed, &st))
        rover_statics_solve(&r->model, &st, s.q, payload(r, &s), stored(r, &s), r->limit, &sx);
    rover_arm_points p;
    rover_arm_fk(&r->model, &s.body, s.q, &p);
    am_limb_desc *l = &out->limb[0];
    l->contact = s.rock;
    l->contact_id = s.rock >= 0 ? r->task.rock[s.rock].id : -1;
    l->n_points = 3;
    memcpy(l->point[0], p.shoulder, sizeof p.shoulder);
    memcpy(l->point[1], p.elbow, sizeof p.elbow);
    memcpy(l->point[2], p.tip, sizeof p.tip);
    l->n_joints = ROVER_N_JOINTS;
    for (int j = 0; j < ROVER_N_JOINTS; j++) {
        l->q[j] = s.q[j];
        l->torque[j] = sx.torque[j];
    }
    out->peak_torque = fmax(fabs(sx.torque[0]), fabs(sx.torque[1]));
}

/* The ground under the terrain line, filled down to ROVER_GROUND_DEPTH
 * below its lowest point: the simulation draws the terrain (a chain shape)
 * as a bare line, which a reader loses against the axes. */
#define ROVER_GROUND_DEPTH 0.05 /* m */
#define ROVER_GROUND_COLOUR 0xd9ccb0u

static void draw_ground(const rover_terrain *t, const am_draw_sink *sink)
{
    if (!sink->polygon || t->n < 2)
        return;
    double v[ROVER_MAX_TERRAIN + 2][2], low = t->p[0][1];
    for (size_t i = 0; i < t->n; i++)
        low = fmin(low, t->p[i][1]);
    /* Counter-clockwise: along the bottom, then back along the terrain. */
    v[0][0] = t->p[0][0];
    v[1][0] = t->p[t->n - 1][0];
    v[0][1] = v[1][1] = low - ROVER_GROUND_DEPTH;
    for (size_t i = 0; i < t->n; i++)
        memcpy(v[2 + i], t->p[t->n - 1 - i], sizeof v[0]);
    sink->polygon(sink->ctx, (const double(*)[2])v, (uint32_t)t->n + 2, ROVER_GROUND_COLOUR, 1);
}

/* The ground, then the terrain, the rocks and the rover in state s drawn by
 * the simulation plugin from the model and the poses the interference check
 * uses. */
static am_status rover_draw(void *inst, const void *state, const am_draw_sink *sink)
{
    const rover *r = inst;
    rover_state s;
    memcpy(&s, state, sizeof s);
    am_pose poses[ROVER_N_BODIES];
    body_poses(r, &s, poses);
    draw_ground(&r->task.terrain, sink);
    return r->sim->draw(r->sim_inst, poses, sink) == AM_OK ? AM_OK : AM_ERR_PLUGIN;
}

/* ---- queries for filters ------------------------------------------------------ */

static void rover_module_action(void *inst, size_t module, am_module_action *out)
{
    const rover_module *m = &((rover *)inst)->module[module];
    out->limb = -1;
    out->contact = -1;
    switch (m->kind) {
    case ROVER_DRIVE:
        out->kind = AM_ACTION_BODY;
        break;
    case ROVER_STOW:
        out->kind = AM_ACTION_RELEASE;
        out->limb = 0;
        break;
    case ROVER_GRAB:
        out->kind = AM_ACTION_OTHER;
        break;
    case ROVER_DEPLOY_NEAREST:
        out->kind = AM_ACTION_GRASP; /* the rock is chosen when applied */
        out->limb = 0;
        break;
    case ROVER_DEPLOY_ROCK:
        out->kind = AM_ACTION_GRASP;
        out->limb = 0;
        out->contact = m->arg;
        break;
    }
}

static size_t rover_n_contacts(void *inst) { return ((rover *)inst)->task.n_rocks; }

static void rover_contact_at(void *inst, size_t contact, double xy[2])
{
    memcpy(xy, ((rover *)inst)->task.rock[contact].at, 2 * sizeof xy[0]);
}

/* The arm reaches a rock's centre only between |l1 - l2| and l1 + l2 from
 * the shoulder (rover_arm_ik, widened by its tolerance); nothing holds the
 * rover up, so no contact needs to stay held. */
static void rover_reach(void *inst, am_robot_reach *out)
{
    const rover_model *m = &((rover *)inst)->model;
    const double slack = 1e-9;
    memset(out, 0, sizeof *out);
    out->n_limbs = 1;
    out->min_support = 0;
    out->limb[0].root_radius = hypot(m->shoulder[0], m->shoulder[1]);
    out->limb[0].min = fmax(fabs(m->link_length[0] - m->link_length[1]) - slack, 0);
    out->limb[0].max = m->link_length[0] + m->link_length[1] + slack;
}

/* describe()'s points of the arm (ABI 1.6 output words). */
static const char *const rover_point_names[] = {"shoulder", "elbow", "gripper", NULL};

static const am_robot_def rover_def = {
    AM_PLUGIN_HEADER(AM_KIND_ROBOT, am_robot_def, "rover", "0.1.0",
                     "planar two-wheeled rover with a two-link arm, sampling rocks on a terrain",
                     rover_params, N_PARAMS),
    "box2d",
    rover_create,
    rover_destroy,
    rover_n_modules,
    rover_module_info,
    rover_state_size,
    rover_start_state,
    rover_apply,
    rover_n_stages,
    rover_progress,
    rover_key_size,
    rover_state_key,
    rover_describe,
    rover_module_action,
    rover_n_contacts,
    rover_contact_at,
    rover_reach,
    rover_stage_target,
    NULL, /* no dynamic replay */
    rover_draw,
    NULL, /* no search heuristic: astar searches it by uniform cost */
    NULL, /* nor its detail */
    "arm", "arms", "rock", "rocks", rover_point_names, /* output words (ABI 1.6) */
    0,    /* output_flags: it reports its arm's hold torques */
    NULL, /* apply_quiet: apply serves */
    NULL, /* describe_geometry: describe serves */
};

AM_SDK_ENTRY(rover_def)
