/* The simulation model of LIBRA and the poses of its bodies. */
#include "libra_geometry.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void libra_geometry_init(libra_geometry *g, const libra_model *m, const libra_task *task)
{
    memset(g, 0, sizeof *g);
    am_sim_body *body = &g->bodies[0];
    body->name = "body";
    body->shape.type = AM_SHAPE_POLYGON;
    body->shape.n = LIBRA_N_LEGS;
    /* The triangle's vertices are the hips, counter-clockwise: sort by
     * direction so the polygon is convex and ccw whatever the file's order. */
    int order[LIBRA_N_LEGS] = {0, 1, 2};
    for (int a = 0; a < LIBRA_N_LEGS; a++)
        for (int b = a + 1; b < LIBRA_N_LEGS; b++) {
            double da = fmod(m->leg[order[a]].hip_direction + 4 * M_PI, 2 * M_PI);
            double db = fmod(m->leg[order[b]].hip_direction + 4 * M_PI, 2 * M_PI);
            if (db < da) {
                int t = order[a];
                order[a] = order[b];
                order[b] = t;
            }
        }
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        body->shape.v[i][0] = m->leg[order[i]].hip[0];
        body->shape.v[i][1] = m->leg[order[i]].hip[1];
    }
    body->mass = m->body_mass;
    /* Equilateral plate about its centroid: m a^2 / 12 with a = R sqrt 3. */
    body->inertia = m->body_mass * m->circumradius * m->circumradius / 4;

    static const char *const names[LIBRA_N_LEGS][LIBRA_N_JOINTS] = {
        {"leg1.link1", "leg1.link2"}, {"leg2.link1", "leg2.link2"}, {"leg3.link1", "leg3.link2"}};
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            am_sim_body *b = &g->bodies[LIBRA_LINK_ITEM(leg, j)];
            double len = m->link_length[j];
            b->name = names[leg][j];
            b->shape.type = AM_SHAPE_CAPSULE;
            b->shape.radius = m->link_radius;
            b->shape.n = 2;
            b->shape.v[1][0] = len;
            b->mass = m->link_mass[j];
            b->com[0] = m->link_com[j] * len;
            b->inertia = m->link_mass[j] * len * len / 12;

            am_sim_joint *jt = &g->joints[2 * leg + j];
            jt->body_a = j == 0 ? 0 : LIBRA_LINK_ITEM(leg, 0);
            jt->body_b = LIBRA_LINK_ITEM(leg, j);
            if (j == 0) {
                jt->anchor_a[0] = m->leg[leg].hip[0];
                jt->anchor_a[1] = m->leg[leg].hip[1];
                jt->ref = m->leg[leg].hip_direction;
            } else {
                jt->anchor_a[0] = m->link_length[0];
            }
            jt->lower = m->leg[leg].range[j].lo;
            jt->upper = m->leg[leg].range[j].hi;
            jt->max_torque = m->actuator[j].torque_limit;
        }
    for (size_t k = 0; k < task->n_pegs; k++) {
        snprintf(g->peg_names[k], sizeof g->peg_names[k], "peg %d", task->peg[k].id);
        g->pegs[k].name = g->peg_names[k];
        g->pegs[k].shape.type = AM_SHAPE_CIRCLE;
        g->pegs[k].shape.radius = m->peg_radius;
        g->pegs[k].shape.n = 1;
        g->pegs[k].shape.v[0][0] = task->peg[k].at[0];
        g->pegs[k].shape.v[0][1] = task->peg[k].at[1];
    }
    g->model.n_bodies = LIBRA_N_BODIES;
    g->model.bodies = g->bodies;
    g->model.n_joints = 2 * LIBRA_N_LEGS;
    g->model.joints = g->joints;
    g->model.n_obstacles = task->n_pegs;
    g->model.obstacles = g->pegs;
    g->model.gravity[1] = -m->gravity;
}

void libra_geometry_poses(const libra_model *m, const am_pose *body,
                          double q[LIBRA_N_LEGS][LIBRA_N_JOINTS],
                          am_pose poses[LIBRA_N_BODIES])
{
    libra_leg_points pts[LIBRA_N_LEGS];
    libra_fk_legs(m, body, (const double(*)[LIBRA_N_JOINTS])q, pts);
    libra_geometry_poses_fk(m, body, (const double(*)[LIBRA_N_JOINTS])q, pts, poses);
}

void libra_geometry_poses_fk(const libra_model *m, const am_pose *body,
                             const double q[LIBRA_N_LEGS][LIBRA_N_JOINTS],
                             const libra_leg_points pts[LIBRA_N_LEGS],
                             am_pose poses[LIBRA_N_BODIES])
{
    poses[0] = *body;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        const libra_leg_points p = pts[leg];
        double a1 = body->theta + m->leg[leg].hip_direction + q[leg][0];
        poses[LIBRA_LINK_ITEM(leg, 0)] = (am_pose){p.hip[0], p.hip[1], a1};
        poses[LIBRA_LINK_ITEM(leg, 1)] = (am_pose){p.knee[0], p.knee[1], a1 + q[leg][1]};
    }
}

const char *libra_item_name(const libra_task *task, uint32_t item, char *buf, size_t size)
{
    if (item == 0)
        snprintf(buf, size, "the body");
    else if (item < LIBRA_N_BODIES)
        snprintf(buf, size, "leg %u link %u", (item - 1) / 2 + 1, (item - 1) % 2 + 1);
    else if (item - LIBRA_N_BODIES < task->n_pegs)
        snprintf(buf, size, "peg %d", task->peg[item - LIBRA_N_BODIES].id);
    else
        snprintf(buf, size, "item %u", item);
    return buf;
}
