/* Loading rover.yaml into a rover_model. */
#include "rover_model.h"
#include "rover_read.h"

#include <math.h>
#include <string.h>


/* Shorthand: the model reads many numbers. */
static am_status num(const am_tree *t, const am_node *map, const char *key, am_quantity q,
                     rover_check c, double *out, am_error *err)
{
    return rover_num(t, map, key, q, c, out, err);
}

/* A pair [a, b] under key, each converted from the file's units of q. */
static am_status pair(const am_tree *t, const am_node *map, const char *key, am_quantity q,
                      double out[2], am_error *err)
{
    const am_node *n = t->get(map, key);
    if (!n)
        return t->fail(map, err, "missing key '%s'", key);
    if (t->type(n) != AM_NODE_SEQ || t->length(n) != 2)
        return t->fail(n, err, "'%s' must be a pair [a, b]", key);
    am_status st = t->number(t->item(n, 0), q, &out[0], err);
    return st != AM_OK ? st : t->number(t->item(n, 1), q, &out[1], err);
}

/* A section: a map with exactly the keys allowed. */
static am_status section(const am_tree *t, const am_node *parent, const char *key,
                         const char *const *allowed, const am_node **out, am_error *err)
{
    *out = t->get(parent, key);
    if (!*out)
        return t->fail(parent, err, "missing key '%s'", key);
    return t->check_keys(*out, allowed, err);
}

static am_status read_link(const am_tree *t, const am_node *arm, int j, rover_model *m,
                           am_error *err)
{
    static const char *const keys[] = {"length", "mass", "com", "range", "torque_limit", NULL};
    const am_node *l;
    double r[2];
    am_status st;
    if ((st = section(t, arm, j == 0 ? "link1" : "link2", keys, &l, err)) != AM_OK ||
        (st = num(t, l, "length", AM_Q_LENGTH, ROVER_POSITIVE, &m->link_length[j], err)) !=
            AM_OK ||
        (st = num(t, l, "mass", AM_Q_MASS, ROVER_NONNEGATIVE, &m->link_mass[j], err)) != AM_OK ||
        (st = num(t, l, "com", AM_Q_NONE, ROVER_FRACTION, &m->link_com[j], err)) != AM_OK ||
        (st = num(t, l, "torque_limit", AM_Q_TORQUE, ROVER_POSITIVE, &m->torque_limit[j],
                  err)) != AM_OK ||
        (st = pair(t, l, "range", AM_Q_ANGLE, r, err)) != AM_OK)
        return st;
    if (!(r[0] < r[1]) || r[1] - r[0] >= 2 * M_PI)
        return t->fail(t->get(l, "range"), err,
                       "'range' must be [lo, hi] with lo < hi, under 360 deg");
    m->range[j] = (rover_range){r[0], r[1]};
    return AM_OK;
}

static am_status read_arm(const am_tree *t, const am_node *root, rover_model *m, am_error *err)
{
    static const char *const keys[] = {"shoulder", "radius", "link1", "link2",
                                       "stowed",   "motor",  NULL};
    static const char *const motor_keys[] = {"torque_constant", "gear_ratio",
                                             "winding_resistance", NULL};
    const am_node *arm, *motor;
    am_status st;
    if ((st = section(t, root, "arm", keys, &arm, err)) != AM_OK ||
        (st = pair(t, arm, "shoulder", AM_Q_LENGTH, m->shoulder, err)) != AM_OK ||
        (st = num(t, arm, "radius", AM_Q_LENGTH, ROVER_NONNEGATIVE, &m->link_radius, err)) !=
            AM_OK ||
        (st = read_link(t, arm, 0, m, err)) != AM_OK ||
        (st = read_link(t, arm, 1, m, err)) != AM_OK ||
        (st = pair(t, arm, "stowed", AM_Q_ANGLE, m->stowed, err)) != AM_OK ||
        (st = section(t, arm, "motor", motor_keys, &motor, err)) != AM_OK ||
        (st = num(t, motor, "torque_constant", AM_Q_NONE, ROVER_POSITIVE, &m->torque_constant,
                  err)) != AM_OK ||
        (st = num(t, motor, "gear_ratio", AM_Q_NONE, ROVER_POSITIVE, &m->gear_ratio, err)) !=
            AM_OK ||
        (st = num(t, motor, "winding_resistance", AM_Q_NONE, ROVER_NONNEGATIVE, &m->resistance,
                  err)) != AM_OK)
        return st;
    for (int j = 0; j < ROVER_N_JOINTS; j++)
        if (m->stowed[j] < m->range[j].lo || m->stowed[j] > m->range[j].hi)
            return t->fail(t->get(arm, "stowed"), err,
                           "the stowed %s angle is outside link%d's range",
                           j == 0 ? "shoulder" : "elbow", j + 1);
    return AM_OK;
}

static am_status read_power(const am_tree *t, const am_node *root, rover_model *m, am_error *err)
{
    static const char *const keys[] = {"limit", "idle", "drive_speed", "drive_efficiency",
                                       "rolling_resistance", "gripper", NULL};
    const am_node *p;
    am_status st;
    if ((st = section(t, root, "power", keys, &p, err)) != AM_OK ||
        (st = num(t, p, "limit", AM_Q_NONE, ROVER_POSITIVE, &m->power_limit, err)) != AM_OK ||
        (st = num(t, p, "idle", AM_Q_NONE, ROVER_NONNEGATIVE, &m->idle_power, err)) != AM_OK ||
        (st = num(t, p, "drive_speed", AM_Q_NONE, ROVER_POSITIVE, &m->drive_speed, err)) !=
            AM_OK ||
        (st = num(t, p, "drive_efficiency", AM_Q_NONE, ROVER_FRACTION, &m->drive_efficiency,
                  err)) != AM_OK ||
        (st = num(t, p, "rolling_resistance", AM_Q_NONE, ROVER_NONNEGATIVE,
                  &m->rolling_resistance, err)) != AM_OK ||
        (st = num(t, p, "gripper", AM_Q_NONE, ROVER_NONNEGATIVE, &m->gripper_power, err)) !=
            AM_OK)
        return st;
    if (!(m->drive_efficiency > 0))
        return t->fail(t->get(p, "drive_efficiency"), err, "'drive_efficiency' must be > 0");
    return AM_OK;
}

am_status rover_model_load(const am_tree *t, const am_node *root, rover_model *m, am_error *err)
{
    static const char *const keys[] = {"units", "gravity", "chassis", "wheels",
                                       "arm",   "stability", "power",  NULL};
    static const char *const chassis_keys[] = {"length", "height", "clearance", "mass", NULL};
    static const char *const wheel_keys[] = {"radius", "base", "mass", NULL};
    static const char *const stab_keys[] = {"tip_margin", NULL};
    memset(m, 0, sizeof *m);
    const am_node *c, *w, *s;
    am_status st;
    if ((st = t->check_keys(root, keys, err)) != AM_OK ||
        (st = num(t, root, "gravity", AM_Q_NONE, ROVER_POSITIVE, &m->gravity, err)) != AM_OK ||
        (st = section(t, root, "chassis", chassis_keys, &c, err)) != AM_OK ||
        (st = num(t, c, "length", AM_Q_LENGTH, ROVER_POSITIVE, &m->chassis_length, err)) != AM_OK ||
        (st = num(t, c, "height", AM_Q_LENGTH, ROVER_POSITIVE, &m->chassis_height, err)) != AM_OK ||
        (st = num(t, c, "clearance", AM_Q_LENGTH, ROVER_ANY, &m->clearance, err)) != AM_OK ||
        (st = num(t, c, "mass", AM_Q_MASS, ROVER_POSITIVE, &m->chassis_mass, err)) != AM_OK ||
        (st = section(t, root, "wheels", wheel_keys, &w, err)) != AM_OK ||
        (st = num(t, w, "radius", AM_Q_LENGTH, ROVER_POSITIVE, &m->wheel_radius, err)) != AM_OK ||
        (st = num(t, w, "base", AM_Q_LENGTH, ROVER_POSITIVE, &m->wheel_base, err)) != AM_OK ||
        (st = num(t, w, "mass", AM_Q_MASS, ROVER_POSITIVE, &m->wheel_mass, err)) != AM_OK ||
        (st = read_arm(t, root, m, err)) != AM_OK ||
        (st = section(t, root, "stability", stab_keys, &s, err)) != AM_OK ||
        (st = num(t, s, "tip_margin", AM_Q_LENGTH, ROVER_NONNEGATIVE, &m->tip_margin, err)) !=
            AM_OK ||
        (st = read_power(t, root, m, err)) != AM_OK)
        return st;
    if (!(m->wheel_base > 2 * m->tip_margin))
        return t->fail(t->get(w, "base"), err, "the wheel base must exceed twice the tip margin");
    m->total_mass = m->chassis_mass + 2 * m->wheel_mass + m->link_mass[0] + m->link_mass[1];
    return AM_OK;
}
