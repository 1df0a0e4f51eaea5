/* Reading a LIBRA task from the task file's robot-specific nodes. */
#include "libra_task.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static am_status read_point(const am_tree *t, const am_node *parent, const am_node *n,
                            const char *what, double out[2], am_error *err)
{
    if (!n)
        return t->fail(parent, err, "missing '%s' (a point [x, y])", what);
    if (t->type(n) != AM_NODE_SEQ || t->length(n) != 2)
        return t->fail(n, err, "'%s' must be a point [x, y]", what);
    am_status st = t->number(t->item(n, 0), AM_Q_LENGTH, &out[0], err);
    return st != AM_OK ? st : t->number(t->item(n, 1), AM_Q_LENGTH, &out[1], err);
}

static am_status read_positive(const am_tree *t, const am_node *parent, const char *key,
                               am_quantity q, double *out, am_error *err)
{
    const am_node *n = t->get(parent, key);
    if (!n)
        return t->fail(parent, err, "missing '%s'", key);
    am_status st = t->number(n, q, out, err);
    if (st == AM_OK && !(*out > 0))
        return t->fail(n, err, "'%s' must be > 0, got %s", key, t->text(n));
    return st;
}

static int cmp_peg(const void *a, const void *b)
{
    return ((const libra_peg *)a)->id - ((const libra_peg *)b)->id;
}

int libra_task_peg_index(const libra_task *task, int id)
{
    for (size_t i = 0; i < task->n_pegs; i++)
        if (task->peg[i].id == id)
            return (int)i;
    return -1;
}

static am_status read_world(const am_tree *t, const am_node *world, libra_task *out,
                            am_error *err)
{
    static const char *const keys[] = {"pegs", NULL};
    static const char *const peg_keys[] = {"id", "at", NULL};
    am_status st = t->check_keys(world, keys, err);
    if (st != AM_OK)
        return st;
    const am_node *pegs = t->get(world, "pegs");
    if (t->type(pegs) != AM_NODE_SEQ)
        return t->fail(pegs ? pegs : world, err, "'world.pegs' must be a sequence of pegs");
    if (t->length(pegs) > LIBRA_MAX_PEGS)
        return t->fail(pegs, err, "at most %d pegs (ids 1..%d)", LIBRA_MAX_PEGS, LIBRA_MAX_PEGS);
    const am_node *id_node[LIBRA_MAX_PEGS];
    for (size_t i = 0; i < t->length(pegs); i++) {
        const am_node *p = t->item(pegs, i);
        if ((st = t->check_keys(p, peg_keys, err)) != AM_OK)
            return st;
        long id;
        const am_node *idn = t->get(p, "id");
        if (!idn)
            return t->fail(p, err, "peg without 'id'");
        if ((st = t->integer(idn, 1, LIBRA_MAX_PEGS, &id, err)) != AM_OK)
            return st;
        for (size_t k = 0; k < i; k++)
            if (out->peg[k].id == id)
                return t->fail(idn, err, "duplicate peg id %ld (first at line %d)", id,
                               t->line(id_node[k]));
        id_node[i] = idn;
        out->peg[i].id = (int)id;
        if ((st = read_point(t, p, t->get(p, "at"), "at", out->peg[i].at, err)) != AM_OK)
            return st;
        out->n_pegs = i + 1;
    }
    qsort(out->peg, out->n_pegs, sizeof out->peg[0], cmp_peg);
    return AM_OK;
}

static am_status read_goal(const am_tree *t, const am_node *g, libra_goal *out, am_error *err)
{
    static const char *const keys[] = {"body", NULL};
    static const char *const body_keys[] = {"at", "tolerance", NULL};
    am_status st = t->check_keys(g, keys, err);
    if (st != AM_OK)
        return st;
    const am_node *body = t->get(g, "body");
    if (!body)
        return t->fail(g, err, "missing 'body' (the body's target: {at: [x, y], tolerance: d})");
    if ((st = t->check_keys(body, body_keys, err)) != AM_OK ||
        (st = read_point(t, body, t->get(body, "at"), "at", out->at, err)) != AM_OK)
        return st;
    return read_positive(t, body, "tolerance", AM_Q_LENGTH, &out->tolerance, err);
}

static am_status read_start(const am_tree *t, const am_node *start, libra_task *out,
                            am_error *err)
{
    static const char *const keys[] = {"body", "legs", NULL};
    static const char *const body_keys[] = {"at", "theta", NULL};
    am_status st = t->check_keys(start, keys, err);
    if (st != AM_OK)
        return st;
    const am_node *body = t->get(start, "body");
    if (!body)
        return t->fail(start, err, "missing 'body' ({at: [x, y], theta: angle})");
    double at[2];
    if ((st = t->check_keys(body, body_keys, err)) != AM_OK ||
        (st = read_point(t, body, t->get(body, "at"), "at", at, err)) != AM_OK)
        return st;
    out->start.x = at[0];
    out->start.y = at[1];
    out->start.theta = 0;
    if (t->get(body, "theta") &&
        (st = t->number(t->get(body, "theta"), AM_Q_ANGLE, &out->start.theta, err)) != AM_OK)
        return st;
    const am_node *legs = t->get(start, "legs");
    if (t->type(legs) != AM_NODE_MAP)
        return t->fail(legs ? legs : start, err,
                       "'legs' must map each leg 1..3 to a peg id, or ~ for a free leg");
    int seen[LIBRA_N_LEGS] = {0};
    for (size_t i = 0; i < t->length(legs); i++) {
        long leg, id;
        const am_node *k = t->key(legs, i), *v = t->item(legs, i);
        if ((st = t->integer(k, 1, LIBRA_N_LEGS, &leg, err)) != AM_OK)
            return st;
        seen[leg - 1] = 1;
        out->start_peg[leg - 1] = -1;
        if (t->type(v) == AM_NODE_NULL)
            continue;
        if ((st = t->integer(v, 1, LIBRA_MAX_PEGS, &id, err)) != AM_OK)
            return st;
        int p = libra_task_peg_index(out, (int)id);
        if (p < 0)
            return t->fail(v, err, "start leg %ld is on peg %ld, which the world does not have",
                           leg, id);
        for (int other = 0; other < LIBRA_N_LEGS; other++)
            if (other != leg - 1 && seen[other] && out->start_peg[other] == p)
                return t->fail(v, err, "start legs %d and %ld are both on peg %ld", other + 1,
                               leg, id);
        out->start_peg[leg - 1] = p;
    }
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        if (!seen[leg])
            return t->fail(legs, err, "start leg %d is missing (give its peg id, or ~ if free)",
                           leg + 1);
    out->start_node = start;
    return AM_OK;
}

am_status libra_task_read(const am_tree *t, const am_task_view *task, libra_task *out,
                          am_error *err)
{
    memset(out, 0, sizeof *out);
    am_status st;
    if ((st = read_world(t, task->world, out, err)) != AM_OK ||
        (st = read_start(t, task->start, out, err)) != AM_OK)
        return st;

    size_t n_sub = t->length(task->subgoals);
    if (n_sub + 1 > LIBRA_MAX_STAGES)
        return t->fail(task->subgoals, err, "at most %d sub-goals", LIBRA_MAX_STAGES - 1);
    for (size_t i = 0; i < n_sub; i++)
        if ((st = read_goal(t, t->item(task->subgoals, i), &out->stage[i], err)) != AM_OK)
            return st;
    if ((st = read_goal(t, task->goal, &out->stage[n_sub], err)) != AM_OK)
        return st;
    out->n_stages = n_sub + 1;

    static const char *const inv_keys[] = {"exclude", "body_step", "rotate_step", NULL};
    if (!task->inventory)
        return t->fail(task->goal, err,
                       "robot libra needs 'inventory: {body_step: d, rotate_step: angle}'");
    if ((st = t->check_keys(task->inventory, inv_keys, err)) != AM_OK ||
        (st = read_positive(t, task->inventory, "body_step", AM_Q_LENGTH, &out->body_step,
                            err)) != AM_OK ||
        (st = read_positive(t, task->inventory, "rotate_step", AM_Q_ANGLE, &out->rotate_step,
                            err)) != AM_OK)
        return st;
    const am_node *jt = t->get(task->limits, "joint_torque");
    if (jt && (st = t->number(jt, AM_Q_TORQUE, &out->joint_torque, err)) != AM_OK)
        return st;
    return AM_OK;
}
