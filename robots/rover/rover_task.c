/* Reading a rover task. */
#include "rover_task.h"

#include "rover_read.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int rover_task_rock_index(const rover_task *task, int id)
{
    for (size_t i = 0; i < task->n_rocks; i++)
        if (task->rock[i].id == id)
            return (int)i;
    return -1;
}

static am_status read_terrain(const am_tree *t, const am_node *world, rover_terrain *out,
                              am_error *err)
{
    const am_node *seq = t->get(world, "terrain");
    if (t->type(seq) != AM_NODE_SEQ || t->length(seq) < 2)
        return t->fail(seq ? seq : world, err,
                       "'world.terrain' must be a sequence of at least two points [x, y]");
    if (t->length(seq) > ROVER_MAX_TERRAIN)
        return t->fail(seq, err, "at most %d terrain points", ROVER_MAX_TERRAIN);
    for (size_t i = 0; i < t->length(seq); i++) {
        const am_node *p = t->item(seq, i);
        if (t->type(p) != AM_NODE_SEQ || t->length(p) != 2)
            return t->fail(p, err, "a terrain point must be [x, y]");
        am_status st;
        for (size_t k = 0; k < 2; k++)
            if ((st = t->number(t->item(p, k), AM_Q_LENGTH, &out->p[i][k], err)) != AM_OK)
                return st;
        /* Box2D's chain welds points closer than 5 mm. */
        if (i > 0 && !(out->p[i][0] > out->p[i - 1][0] + 0.005))
            return t->fail(p, err, "terrain x must increase by more than 5 mm from point to point");
        out->n = i + 1;
    }
    return AM_OK;
}

static int cmp_rock(const void *a, const void *b)
{
    return ((const rover_rock *)a)->id - ((const rover_rock *)b)->id;
}

static am_status read_rocks(const am_tree *t, const am_node *world, rover_task *out,
                            am_error *err)
{
    static const char *const keys[] = {"id", "x", "radius", "mass", NULL};
    const am_node *seq = t->get(world, "rocks");
    if (t->type(seq) != AM_NODE_SEQ)
        return t->fail(seq ? seq : world, err, "'world.rocks' must be a sequence of rocks");
    if (t->length(seq) > ROVER_MAX_ROCKS)
        return t->fail(seq, err, "at most %d rocks", ROVER_MAX_ROCKS);
    const am_node *id_node[ROVER_MAX_ROCKS];
    am_status st;
    for (size_t i = 0; i < t->length(seq); i++) {
        const am_node *r = t->item(seq, i);
        rover_rock *k = &out->rock[i];
        long id;
        if ((st = t->check_keys(r, keys, err)) != AM_OK)
            return st;
        if (!t->get(r, "id"))
            return t->fail(r, err, "rock without 'id'");
        if ((st = t->integer(t->get(r, "id"), 1, ROVER_MAX_ROCK_ID, &id, err)) != AM_OK)
            return st;
        for (size_t j = 0; j < i; j++)
            if (out->rock[j].id == id)
                return t->fail(t->get(r, "id"), err, "duplicate rock id %ld (first at line %d)",
                               id, t->line(id_node[j]));
        id_node[i] = t->get(r, "id");
        k->id = (int)id;
        if ((st = rover_num(t, r, "x", AM_Q_LENGTH, ROVER_ANY, &k->x, err)) != AM_OK ||
            (st = rover_num(t, r, "radius", AM_Q_LENGTH, ROVER_POSITIVE, &k->radius, err)) !=
                AM_OK ||
            (st = rover_num(t, r, "mass", AM_Q_MASS, ROVER_POSITIVE, &k->mass, err)) != AM_OK)
            return st;
        k->at[0] = k->x;
        k->at[1] = rover_terrain_top(&out->terrain, k->x, k->radius);
        if (!isfinite(k->at[1]))
            return t->fail(t->get(r, "x"), err, "rock %ld lies off the terrain", id);
        out->n_rocks = i + 1;
    }
    qsort(out->rock, out->n_rocks, sizeof out->rock[0], cmp_rock);
    return AM_OK;
}

static am_status read_goal(const am_tree *t, const am_node *goal, rover_task *out, am_error *err)
{
    static const char *const keys[] = {"samples", "home", NULL};
    static const char *const home_keys[] = {"x", "tolerance", NULL};
    am_status st = t->check_keys(goal, keys, err);
    if (st != AM_OK)
        return st;
    const am_node *seq = t->get(goal, "samples");
    if (t->type(seq) != AM_NODE_SEQ || t->length(seq) == 0)
        return t->fail(seq ? seq : goal, err,
                       "'goal.samples' must list the rock ids to sample, in order");
    for (size_t i = 0; i < t->length(seq); i++) {
        long id;
        const am_node *n = t->item(seq, i);
        if ((st = t->integer(n, 1, ROVER_MAX_ROCK_ID, &id, err)) != AM_OK)
            return st;
        int k = rover_task_rock_index(out, (int)id);
        if (k < 0)
            return t->fail(n, err, "the goal samples rock %ld, which the world does not have",
                           id);
        for (size_t j = 0; j < i; j++)
            if (out->sample[j] == k)
                return t->fail(n, err, "rock %ld is sampled twice", id);
        out->sample[i] = k;
        out->n_samples = i + 1;
    }
    const am_node *home = t->get(goal, "home");
    if (!home)
        return t->fail(goal, err, "missing 'home' ({x: where to return, tolerance: d})");
    if ((st = t->check_keys(home, home_keys, err)) != AM_OK ||
        (st = rover_num(t, home, "x", AM_Q_LENGTH, ROVER_ANY, &out->home_x, err)) != AM_OK)
        return st;
    return rover_num(t, home, "tolerance", AM_Q_LENGTH, ROVER_POSITIVE, &out->home_tolerance, err);
}

am_status rover_task_read(const am_tree *t, const am_task_view *task, rover_task *out,
                          am_error *err)
{
    static const char *const world_keys[] = {"terrain", "rocks", NULL};
    static const char *const start_keys[] = {"x", NULL};
    static const char *const inv_keys[] = {"exclude", "drive_step", NULL};
    memset(out, 0, sizeof *out);
    am_status st;
    if ((st = t->check_keys(task->world, world_keys, err)) != AM_OK ||
        (st = read_terrain(t, task->world, &out->terrain, err)) != AM_OK ||
        (st = read_rocks(t, task->world, out, err)) != AM_OK ||
        (st = t->check_keys(task->start, start_keys, err)) != AM_OK ||
        (st = rover_num(t, task->start, "x", AM_Q_LENGTH, ROVER_ANY, &out->start_x, err)) !=
            AM_OK ||
        (st = read_goal(t, task->goal, out, err)) != AM_OK)
        return st;
    out->start_node = task->start;
    if (task->subgoals)
        return t->fail(task->subgoals, err,
                       "robot rover takes no 'subgoals': 'goal.samples' gives the order");
    if (!task->inventory)
        return t->fail(task->goal, err, "robot rover needs 'inventory: {drive_step: d}'");
    if ((st = t->check_keys(task->inventory, inv_keys, err)) != AM_OK ||
        (st = rover_num(t, task->inventory, "drive_step", AM_Q_LENGTH, ROVER_POSITIVE,
                        &out->drive_step, err)) != AM_OK)
        return st;
    const am_node *jt = t->get(task->limits, "joint_torque");
    if (jt && (st = t->number(jt, AM_Q_TORQUE, &out->joint_torque, err)) != AM_OK)
        return st;
    return AM_OK;
}
