/* Unit tables: the factor that turns a value written in a task file's unit
 * into SI. One spelling per unit, so a file reads the same everywhere. */
#include "tree.h"

#include <assert.h>
#include <math.h>
#include <string.h>

typedef struct unit_def {
    const char *name;
    double factor;
} unit_def;

#define LBF_N 4.4482216152605 /* exact: 0.45359237 kg * 9.80665 m/s^2 */
#define OZF_N (LBF_N / 16.0)  /* 0.27801385... N */
#define INCH_M 0.0254

/* Unit names per quantity, NULL-terminated, first the SI unit. The names
 * arrays exist separately so am_closest() and the "known:" list can use them. */
static const unit_def *unit_table(am_quantity q, size_t *n)
{
    static const unit_def none[] = {{"", 1.0}};
    static const unit_def length[] = {
        {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", INCH_M}, {"ft", 0.3048}};
    static const unit_def angle[] = {{"rad", 1.0}, {"deg", M_PI / 180.0}};
    static const unit_def torque[] = {{"N*m", 1.0},
                                      {"N*mm", 0.001},
                                      {"oz-in", OZF_N * INCH_M},
                                      {"lbf-in", LBF_N * INCH_M}};
    static const unit_def force[] = {{"N", 1.0}, {"lbf", LBF_N}, {"ozf", OZF_N}};
    static const unit_def mass[] = {{"kg", 1.0}, {"g", 0.001}, {"lb", 0.45359237}};
    static const unit_def time[] = {{"s", 1.0}, {"ms", 0.001}};
#define TABLE(t) (*n = sizeof(t) / sizeof((t)[0]), (t))
    switch (q) {
    case AM_Q_NONE: return TABLE(none);
    case AM_Q_LENGTH: return TABLE(length);
    case AM_Q_ANGLE: return TABLE(angle);
    case AM_Q_TORQUE: return TABLE(torque);
    case AM_Q_FORCE: return TABLE(force);
    case AM_Q_MASS: return TABLE(mass);
    case AM_Q_TIME: return TABLE(time);
    }
#undef TABLE
    *n = 0;
    return NULL;
}

const char *const *am_units_names(am_quantity q)
{
    static const char *const none[] = {NULL};
    static const char *const length[] = {"m", "cm", "mm", "in", "ft", NULL};
    static const char *const angle[] = {"deg", "rad", NULL};
    static const char *const torque[] = {"N*m", "N*mm", "oz-in", "lbf-in", NULL};
    static const char *const force[] = {"N", "lbf", "ozf", NULL};
    static const char *const mass[] = {"kg", "g", "lb", NULL};
    static const char *const time[] = {"s", "ms", NULL};
    switch (q) {
    case AM_Q_NONE: return none;
    case AM_Q_LENGTH: return length;
    case AM_Q_ANGLE: return angle;
    case AM_Q_TORQUE: return torque;
    case AM_Q_FORCE: return force;
    case AM_Q_MASS: return mass;
    case AM_Q_TIME: return time;
    }
    return none;
}

const char *am_quantity_name(am_quantity q)
{
    static const char *const names[] = {"", "length", "angle", "torque", "force", "mass", "time"};
    return (unsigned)q < sizeof(names) / sizeof(names[0]) ? names[q] : "";
}

void am_units_si(am_units *u)
{
    assert(u);
    for (int q = AM_Q_NONE; q <= AM_Q_TIME; q++) {
        size_t n;
        const unit_def *t = unit_table((am_quantity)q, &n);
        u->factor[q] = t[0].factor;
        u->name[q] = t[0].name;
    }
}

void am_units_default(am_units *u)
{
    am_units_si(u);
    am_status st = am_units_set(u, AM_Q_ANGLE, "deg");
    assert(st == AM_OK);
    (void)st;
}

am_status am_units_set(am_units *u, am_quantity q, const char *unit)
{
    assert(u);
    size_t n;
    const unit_def *t = unit_table(q, &n);
    if (!unit || q == AM_Q_NONE)
        return AM_ERR_INPUT;
    for (size_t i = 0; i < n; i++) {
        if (strcmp(t[i].name, unit) == 0) {
            u->factor[q] = t[i].factor;
            u->name[q] = t[i].name; /* static: the units outlive the file */
            return AM_OK;
        }
    }
    return AM_ERR_INPUT;
}

am_status am_units_read(am_units *u, const am_node *map, am_error *err)
{
    static const char *const keys[] = {"length", "angle", "torque", "force", "mass", "time", NULL};
    const am_tree *t = am_tree_reader();
    am_status st = t->check_keys(map, keys, err);
    if (st != AM_OK)
        return st;
    for (size_t i = 0; i < t->length(map); i++) {
        const char *qname = t->text(t->key(map, i));
        const am_node *v = t->item(map, i);
        am_quantity q = AM_Q_NONE;
        for (int k = AM_Q_LENGTH; k <= AM_Q_TIME; k++)
            if (strcmp(qname, am_quantity_name((am_quantity)k)) == 0)
                q = (am_quantity)k;
        assert(q != AM_Q_NONE); /* check_keys let only these through */
        if (t->type(v) != AM_NODE_SCALAR)
            return t->fail(v, err, "'units.%s' must be a scalar", qname);
        const char *unit = t->text(v);
        if (am_units_set(u, q, unit) == AM_OK)
            continue;
        const char *const *known = am_units_names(q);
        const char *close = am_closest(unit, known);
        if (close)
            return t->fail(v, err, "unknown %s unit '%s' (did you mean '%s'?)", qname, unit,
                           close);
        char list[256] = "";
        for (size_t k = 0; known[k]; k++) {
            if (k)
                strncat(list, ", ", sizeof(list) - strlen(list) - 1);
            strncat(list, known[k], sizeof(list) - strlen(list) - 1);
        }
        return t->fail(v, err, "unknown %s unit '%s' (known: %s)", qname, unit, list);
    }
    return AM_OK;
}
