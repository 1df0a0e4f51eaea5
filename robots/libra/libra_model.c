/* The LIBRA model numbers: loading a model file (robots/libra/models/) and checking a model. */
#include "libra_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
/* Angles within this of a range's end count as inside: inverse kinematics
 * at a joint limit lands a few ulps either side of it. */
#define RANGE_EPS 1e-12

double libra_wrap(double a)
{
    double r = remainder(a, 2.0 * M_PI); /* [-pi, pi] */
    if (r <= -M_PI)
        r += 2.0 * M_PI;
    return r;
}

int libra_in_range(const libra_range *r, double q)
{
    double d = fmod(q - r->lo, 2.0 * M_PI);
    if (d < 0)
        d += 2.0 * M_PI;
    return d <= (r->hi - r->lo) + RANGE_EPS || d >= 2.0 * M_PI - RANGE_EPS;
}

/* ---- checking a model built in code ---------------------------------------- */

__attribute__((format(printf, 2, 3))) static am_status model_fail(am_error *err,
                                                                  const char *fmt, ...)
{
    if (err) {
        memset(err, 0, sizeof(*err));
        err->code = AM_ERR_INPUT;
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof(err->msg), fmt, ap);
        va_end(ap);
    }
    return AM_ERR_INPUT;
}

am_status libra_model_finish(libra_model *m, am_error *err)
{
    if (!(m->gravity > 0) || !isfinite(m->gravity))
        return model_fail(err, "libra model: gravity must be positive");
    if (!(m->total_weight > 0) || !isfinite(m->total_weight))
        return model_fail(err, "libra model: total_weight must be positive");
    if (!(m->circumradius > 0))
        return model_fail(err, "libra model: body circumradius must be positive");
    if (!(m->link_radius >= 0) || !(m->peg_radius >= 0))
        return model_fail(err, "libra model: link and peg radii must not be negative");
    double links = 0;
    for (int j = 0; j < LIBRA_N_JOINTS; j++) {
        if (!(m->link_length[j] > 0) || !isfinite(m->link_length[j]))
            return model_fail(err, "libra model: link %d length must be positive", j + 1);
        if (!(m->link_mass[j] >= 0) || !isfinite(m->link_mass[j]))
            return model_fail(err, "libra model: link %d mass must not be negative", j + 1);
        if (!(m->link_com[j] >= 0 && m->link_com[j] <= 1))
            return model_fail(err, "libra model: link %d com must be in [0, 1]", j + 1);
        const libra_actuator *a = &m->actuator[j];
        if (!(a->torque_limit > 0) || !(a->torque_constant > 0) || !(a->gear_ratio > 0) ||
            !(a->resistance >= 0))
            return model_fail(err, "libra model: %s actuator constants must be positive",
                              j == LIBRA_HIP ? "hip" : "knee");
        links += LIBRA_N_LEGS * m->link_mass[j];
    }
    m->total_mass = m->total_weight / m->gravity;
    m->body_mass = m->total_mass - links;
    if (!(m->body_mass > 0))
        return model_fail(err,
                          "libra model: the links (%g kg) weigh at least the whole robot "
                          "(%g kg)", links, m->total_mass);
    m->max_reach = m->link_length[0] + m->link_length[1];
    m->min_reach = fabs(m->link_length[0] - m->link_length[1]);
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        libra_leg_model *g = &m->leg[i];
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            const libra_range *r = &g->range[j];
            if (!(r->lo < r->hi) || !(r->hi - r->lo < 2.0 * M_PI))
                return model_fail(err, "libra model: leg %d %s range is empty or too wide",
                                  i + 1, j == LIBRA_HIP ? "hip" : "knee");
            if (!libra_in_range(r, g->stowed[j]))
                return model_fail(err, "libra model: leg %d stowed %s angle is out of range",
                                  i + 1, j == LIBRA_HIP ? "hip" : "knee");
        }
        if (g->bend != 1 && g->bend != -1)
            return model_fail(err, "libra model: leg %d bend must be +1 or -1", i + 1);
        const libra_range *k = &g->range[LIBRA_KNEE];
        if ((g->bend > 0 && k->lo < 0) || (g->bend < 0 && k->hi > 0) || k->lo < -M_PI ||
            k->hi > M_PI)
            return model_fail(err, "libra model: leg %d knee range is not on its bend side",
                              i + 1);
        g->hip[0] = m->circumradius * cos(g->hip_direction);
        g->hip[1] = m->circumradius * sin(g->hip_direction);
    }
    return AM_OK;
}

/* ---- loading a model file ---------------------------------------------------- */

typedef enum check {
    ANY,
    POSITIVE,     /* > 0 */
    NONNEGATIVE,  /* >= 0 */
    FRACTION      /* in [0, 1] */
} check;

/* The value node of key in map, or a "missing" error at the map. */
static am_status need(const am_tree *t, const am_node *map, const char *key,
                      const am_node **out, am_error *err)
{
    *out = t->get(map, key);
    if (!*out)
        return t->fail(map, err, "missing key '%s'", key);
    return AM_OK;
}

static am_status number(const am_tree *t, const am_node *map, const char *key,
                        am_quantity q, check c, double *out, am_error *err)
{
    const am_node *n;
    am_status st = need(t, map, key, &n, err);
    if (st != AM_OK)
        return st;
    st = t->number(n, q, out, err);
    if (st != AM_OK)
        return st;
    if (!isfinite(*out))
        return t->fail(n, err, "'%s' must be a finite number, got %s", key, t->text(n));
    switch (c) {
    case ANY: break;
    case POSITIVE:
        if (!(*out > 0))
            return t->fail(n, err, "'%s' must be positive, got %s", key, t->text(n));
        break;
    case NONNEGATIVE:
        if (!(*out >= 0))
            return t->fail(n, err, "'%s' must not be negative, got %s", key, t->text(n));
        break;
    case FRACTION:
        if (!(*out >= 0 && *out <= 1))
            return t->fail(n, err, "'%s' must be between 0 and 1, got %s", key, t->text(n));
        break;
    }
    return AM_OK;
}

/* A map value under key, checked against its allowed keys. */
static am_status section(const am_tree *t, const am_node *map, const char *key,
                         const char *const *allowed, const am_node **out, am_error *err)
{
    am_status st = need(t, map, key, out, err);
    if (st != AM_OK)
        return st;
    if (t->type(*out) != AM_NODE_MAP)
        return t->fail(*out, err, "'%s' must be a map", key);
    return t->check_keys(*out, allowed, err);
}

/* A sequence of exactly two angles under key. */
static am_status angle_pair(const am_tree *t, const am_node *map, const char *key,
                            double out[2], const am_node **node, am_error *err)
{
    am_status st = need(t, map, key, node, err);
    if (st != AM_OK)
        return st;
    if (t->type(*node) != AM_NODE_SEQ || t->length(*node) != 2)
        return t->fail(*node, err, "'%s' must be a pair of angles [a, b]", key);
    for (size_t i = 0; i < 2; i++) {
        const am_node *v = t->item(*node, i);
        st = t->number(v, AM_Q_ANGLE, &out[i], err);
        if (st != AM_OK)
            return st;
        if (!isfinite(out[i]) || out[i] < -M_PI - 1e-12 || out[i] > M_PI + 1e-12)
            return t->fail(v, err, "'%s' angle %s is outside [-180, 180] deg", key,
                           t->text(v));
    }
    return AM_OK;
}

static am_status load_range(const am_tree *t, const am_node *map, const char *key,
                            libra_range *r, const am_node **node, am_error *err)
{
    double v[2];
    am_status st = angle_pair(t, map, key, v, node, err);
    if (st != AM_OK)
        return st;
    if (!(v[0] < v[1]))
        return t->fail(*node, err,
                       "'%s' is an empty joint range: [%s, %s] needs its first angle below "
                       "its second", key, t->text(t->item(*node, 0)), t->text(t->item(*node, 1)));
    r->lo = v[0];
    r->hi = v[1];
    return AM_OK;
}

static am_status load_leg(const am_tree *t, const am_node *n, size_t i, libra_leg_model *g,
                          am_error *err)
{
    static const char *const keys[] = {"hip_direction", "hip_range", "knee_bend",
                                       "knee_range",    "stowed",    NULL};
    if (t->type(n) != AM_NODE_MAP)
        return t->fail(n, err, "leg %zu must be a map", i + 1);
    am_status st = t->check_keys(n, keys, err);
    if (st != AM_OK)
        return st;
    if ((st = number(t, n, "hip_direction", AM_Q_ANGLE, ANY, &g->hip_direction, err)))
        return st;
    g->hip_direction = libra_wrap(g->hip_direction);

    const am_node *hip_node, *knee_node, *bend_node, *stow_node;
    if ((st = load_range(t, n, "hip_range", &g->range[LIBRA_HIP], &hip_node, err)))
        return st;
    if ((st = need(t, n, "knee_bend", &bend_node, err)))
        return st;
    const char *bend = t->text(bend_node);
    if (bend && strcmp(bend, "ccw") == 0)
        g->bend = 1;
    else if (bend && strcmp(bend, "cw") == 0)
        g->bend = -1;
    else
        return t->fail(bend_node, err,
                       "'knee_bend' must be ccw (q2 > 0) or cw (q2 < 0), got '%s'",
                       bend ? bend : "");
    if ((st = load_range(t, n, "knee_range", &g->range[LIBRA_KNEE], &knee_node, err)))
        return st;
    const libra_range *k = &g->range[LIBRA_KNEE];
    if (g->bend > 0 && k->lo < 0)
        return t->fail(knee_node, err,
                       "'knee_range' crosses straight to the cw side, but knee_bend is ccw "
                       "(the range must be within [0, 180] deg)");
    if (g->bend < 0 && k->hi > 0)
        return t->fail(knee_node, err,
                       "'knee_range' crosses straight to the ccw side, but knee_bend is cw "
                       "(the range must be within [-180, 0] deg)");

    if ((st = angle_pair(t, n, "stowed", g->stowed, &stow_node, err)))
        return st;
    for (int j = 0; j < LIBRA_N_JOINTS; j++)
        if (!libra_in_range(&g->range[j], g->stowed[j]))
            return t->fail(t->item(stow_node, (size_t)j), err,
                           "stowed %s angle %s is outside the leg's %s",
                           j == LIBRA_HIP ? "hip" : "knee",
                           t->text(t->item(stow_node, (size_t)j)),
                           j == LIBRA_HIP ? "hip_range" : "knee_range");
    return AM_OK;
}

static am_status load_actuator(const am_tree *t, const am_node *map, const char *key,
                               libra_actuator *a, am_error *err)
{
    static const char *const keys[] = {"torque_limit", "torque_constant", "gear_ratio",
                                       "winding_resistance", NULL};
    const am_node *n;
    am_status st = section(t, map, key, keys, &n, err);
    if (st == AM_OK)
        st = number(t, n, "torque_limit", AM_Q_TORQUE, POSITIVE, &a->torque_limit, err);
    if (st == AM_OK) /* N*m/A: no am_quantity, written in SI */
        st = number(t, n, "torque_constant", AM_Q_NONE, POSITIVE, &a->torque_constant, err);
    if (st == AM_OK)
        st = number(t, n, "gear_ratio", AM_Q_NONE, POSITIVE, &a->gear_ratio, err);
    if (st == AM_OK)
        st = number(t, n, "winding_resistance", AM_Q_NONE, NONNEGATIVE, &a->resistance, err);
    return st;
}

static am_status load_link(const am_tree *t, const am_node *map, const char *key,
                           libra_model *m, int j, am_error *err)
{
    static const char *const keys[] = {"length", "mass", "com", NULL};
    const am_node *n;
    am_status st = section(t, map, key, keys, &n, err);
    if (st == AM_OK)
        st = number(t, n, "length", AM_Q_LENGTH, POSITIVE, &m->link_length[j], err);
    if (st == AM_OK)
        st = number(t, n, "mass", AM_Q_MASS, NONNEGATIVE, &m->link_mass[j], err);
    if (st == AM_OK)
        st = number(t, n, "com", AM_Q_NONE, FRACTION, &m->link_com[j], err);
    return st;
}

am_status libra_model_load(const am_tree *t, const am_node *root, libra_model *m,
                           am_error *err)
{
    static const char *const top[] = {"units", "gravity", "total_weight", "body", "links",
                                      "peg",   "actuators", "legs", NULL};
    static const char *const body_keys[] = {"circumradius", NULL};
    static const char *const link_keys[] = {"radius", "link1", "link2", NULL};
    static const char *const peg_keys[] = {"radius", NULL};
    static const char *const act_keys[] = {"hip", "knee", NULL};
    memset(m, 0, sizeof(*m));
    if (t->type(root) != AM_NODE_MAP)
        return t->fail(root, err, "the LIBRA model file must be a map");
    am_status st = t->check_keys(root, top, err);
    if (st != AM_OK)
        return st;
    /* `units:` is applied by the reader itself (am_tree.load). */

    if ((st = number(t, root, "gravity", AM_Q_NONE, POSITIVE, &m->gravity, err)))
        return st;
    if ((st = number(t, root, "total_weight", AM_Q_FORCE, POSITIVE, &m->total_weight, err)))
        return st;

    const am_node *n;
    if ((st = section(t, root, "body", body_keys, &n, err)))
        return st;
    if ((st = number(t, n, "circumradius", AM_Q_LENGTH, POSITIVE, &m->circumradius, err)))
        return st;

    if ((st = section(t, root, "links", link_keys, &n, err)))
        return st;
    if ((st = number(t, n, "radius", AM_Q_LENGTH, NONNEGATIVE, &m->link_radius, err)))
        return st;
    if ((st = load_link(t, n, "link1", m, 0, err)) || (st = load_link(t, n, "link2", m, 1, err)))
        return st;

    if ((st = section(t, root, "peg", peg_keys, &n, err)))
        return st;
    if ((st = number(t, n, "radius", AM_Q_LENGTH, NONNEGATIVE, &m->peg_radius, err)))
        return st;

    if ((st = section(t, root, "actuators", act_keys, &n, err)))
        return st;
    if ((st = load_actuator(t, n, "hip", &m->actuator[LIBRA_HIP], err)) ||
        (st = load_actuator(t, n, "knee", &m->actuator[LIBRA_KNEE], err)))
        return st;

    if ((st = need(t, root, "legs", &n, err)))
        return st;
    if (t->type(n) != AM_NODE_SEQ || t->length(n) != LIBRA_N_LEGS)
        return t->fail(n, err, "'legs' must be a list of exactly %d legs (1, 2, 3)",
                       LIBRA_N_LEGS);
    for (size_t i = 0; i < LIBRA_N_LEGS; i++)
        if ((st = load_leg(t, t->item(n, i), i, &m->leg[i], err)))
            return st;

    /* The body gets the mass the links leave; say where the numbers are. */
    double links = LIBRA_N_LEGS * (m->link_mass[0] + m->link_mass[1]);
    if (!(m->total_weight / m->gravity - links > 0))
        return t->fail(t->get(root, "total_weight"), err,
                       "total_weight %g N is %g kg, but the six links alone weigh %g kg: "
                       "nothing is left for the body", m->total_weight,
                       m->total_weight / m->gravity, links);
    return libra_model_finish(m, err);
}
