/* The task-file loader: checks the generic part of the schema (tasks/README.md)
 * and leaves world, start, goal, subgoals and the robot's inventory keys as
 * nodes for the robot plugin. */
#include "task.h"

#include <assert.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const top_keys[] = {"task",     "description", "robot",   "units",  "world",
                                       "start",    "goal",        "subgoals", "inventory",
                                       "limits",   "planner",     "fitness", "sim",    "filters", NULL};

/* A required key must be there; its position is the root's, where it is missing. */
static am_status required(const am_node *root, const char *key, const am_node **out,
                          am_error *err)
{
    const am_tree *t = am_tree_reader();
    *out = t->get(root, key);
    if (!*out)
        return t->fail(root, err, "missing required key '%s'", key);
    return AM_OK;
}

/* A required, non-empty scalar (task:, robot:). */
static am_status required_scalar(const am_node *root, const char *key, const am_node **node,
                                 const char **text, am_error *err)
{
    const am_tree *t = am_tree_reader();
    am_status st = required(root, key, node, err);
    if (st != AM_OK)
        return st;
    if (t->type(*node) != AM_NODE_SCALAR)
        return t->fail(*node, err, "'%s' must be a scalar", key);
    *text = t->text(*node);
    if (!**text)
        return t->fail(*node, err, "'%s' must not be empty", key);
    return AM_OK;
}

/* An optional section of the given type; an empty value (`key:` or `~`)
 * counts as absent, so *out is then NULL. */
static am_status optional(const am_node *map, const char *path, const char *key,
                          am_node_type type, const am_node **out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const am_node *v = t->get(map, key);
    *out = NULL;
    if (!v || t->type(v) == AM_NODE_NULL)
        return AM_OK;
    if (t->type(v) != type)
        return t->fail(v, err, "'%s' must be %s", path,
                       type == AM_NODE_MAP   ? "a mapping"
                       : type == AM_NODE_SEQ ? "a sequence"
                                             : "a scalar");
    *out = v;
    return AM_OK;
}

/* Tasks name plugins, never files: a path in a task would let whoever wrote
 * the task choose the code that runs. Only -r on the command line takes a
 * path (DESIGN.md, "Names are names"). */
static am_status plugin_name(const am_node *n, const char *key, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const char *name = t->text(n);
    if (strchr(name, '/'))
        return t->fail(n, err,
                       "'%s' must be a plugin name, not a path ('%s'); tasks name plugins, "
                       "and only -r on the command line takes a path",
                       key, name);
    return AM_OK;
}

/* planner: and fitness: name a plugin; the other keys are its parameters. */
static am_status plugin_section(const am_node *root, const char *key, const char **name,
                                const am_node **node, am_error *err)
{
    const am_tree *t = am_tree_reader();
    am_status st = optional(root, key, key, AM_NODE_MAP, node, err);
    if (st != AM_OK || !*node)
        return st;
    const am_node *n = t->get(*node, "name");
    if (!n)
        return t->fail(*node, err, "missing required key '%s.name'", key);
    if (t->type(n) != AM_NODE_SCALAR || !t->text(n)[0])
        return t->fail(n, err, "'%s.name' must be a non-empty scalar", key);
    char what[32];
    snprintf(what, sizeof what, "%s.name", key);
    if ((st = plugin_name(n, what, err)) != AM_OK)
        return st;
    *name = t->text(n);
    return AM_OK;
}

/* filters: a sequence; each item a filter's name, or a map with `name` and
 * the filter's parameters. */
static am_status read_filters(am_task *task, const am_node *root, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const am_node *seq;
    am_status st = optional(root, "filters", "filters", AM_NODE_SEQ, &seq, err);
    if (st != AM_OK || !seq)
        return st;
    task->filters_given = 1;
    size_t n = t->length(seq);
    if (n > AM_TASK_MAX_FILTERS)
        return t->fail(seq, err, "'filters' has %zu entries, at most %d are allowed", n,
                       AM_TASK_MAX_FILTERS);
    for (size_t i = 0; i < n; i++) {
        const am_node *f = t->item(seq, i);
        const am_node *name = f;
        if (t->type(f) == AM_NODE_MAP) {
            name = t->get(f, "name");
            if (!name)
                return t->fail(f, err, "missing required key 'name' in a filter");
            task->filter_node[i] = f;
        }
        if (t->type(name) != AM_NODE_SCALAR || !t->text(name)[0])
            return t->fail(name, err, "a filter is a name or a map with 'name' and parameters");
        if ((st = plugin_name(name, "filters", err)) != AM_OK)
            return st;
        task->filter[i] = t->text(name);
        task->filter_name_node[i] = name;
    }
    task->n_filters = n;
    return AM_OK;
}

static am_status read_exclude(am_task *task, const am_node *inventory, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const am_node *seq;
    am_status st = optional(inventory, "inventory.exclude", "exclude", AM_NODE_SEQ, &seq, err);
    if (st != AM_OK || !seq)
        return st;
    size_t n = t->length(seq);
    if (n > AM_TASK_MAX_EXCLUDE)
        return t->fail(seq, err, "'inventory.exclude' has %zu ids, at most %d are allowed", n,
                       AM_TASK_MAX_EXCLUDE);
    for (size_t i = 0; i < n; i++) {
        const am_node *id = t->item(seq, i);
        if (t->type(id) != AM_NODE_SCALAR || !t->text(id)[0])
            return t->fail(id, err, "'inventory.exclude' ids must be non-empty scalars");
        for (size_t j = 0; j < i; j++)
            if (strcmp(task->exclude[j], t->text(id)) == 0)
                return t->fail(id, err, "duplicate exclude id '%s' (first at line %d)",
                               t->text(id), t->line(task->exclude_node[j]));
        task->exclude[i] = t->text(id);
        task->exclude_node[i] = id;
        task->n_exclude = i + 1;
    }
    return AM_OK;
}

static am_status read_limits(am_task *task, const am_node *root, am_error *err)
{
    static const char *const keys[] = {"joint_torque", NULL};
    const am_tree *t = am_tree_reader();
    const am_node *limits;
    am_status st = optional(root, "limits", "limits", AM_NODE_MAP, &limits, err);
    if (st != AM_OK || !limits)
        return st;
    task->view.limits = limits;
    if ((st = t->check_keys(limits, keys, err)) != AM_OK)
        return st;
    const am_node *jt = t->get(limits, "joint_torque");
    if (!jt)
        return AM_OK;
    if ((st = t->number(jt, AM_Q_TORQUE, &task->joint_torque, err)) != AM_OK)
        return st;
    if (!(task->joint_torque > 0.0))
        return t->fail(jt, err, "'limits.joint_torque' must be > 0, got %s %s", t->text(jt),
                       task->units.name[AM_Q_TORQUE]);
    return AM_OK;
}

static am_status check(am_task *task, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const am_node *root = am_doc_root(task->doc);
    const am_node *n;
    am_status st = t->check_keys(root, top_keys, err);
    if (st != AM_OK)
        return st;

    /* Units first: robot plugins read world nodes with number() later. */
    am_units_default(&task->units);
    if ((st = optional(root, "units", "units", AM_NODE_MAP, &n, err)) != AM_OK)
        return st;
    if (n && (st = am_units_read(&task->units, n, err)) != AM_OK)
        return st;
    am_doc_set_units(task->doc, &task->units);

    if ((st = required_scalar(root, "task", &n, &task->name, err)) != AM_OK)
        return st;
    task->view.name = task->name;
    task->description = "";
    if ((st = optional(root, "description", "description", AM_NODE_SCALAR, &n, err)) != AM_OK)
        return st;
    if (n)
        task->description = t->text(n);
    if ((st = required_scalar(root, "robot", &task->robot_node, &task->robot, err)) != AM_OK ||
        (st = plugin_name(task->robot_node, "robot", err)) != AM_OK)
        return st;

    static const char *const parts[] = {"world", "start", "goal"};
    const am_node **views[] = {&task->view.world, &task->view.start, &task->view.goal};
    for (size_t i = 0; i < 3; i++) {
        if ((st = required(root, parts[i], views[i], err)) != AM_OK)
            return st;
        if (t->type(*views[i]) == AM_NODE_NULL)
            return t->fail(*views[i], err, "'%s' must not be empty", parts[i]);
    }

    if ((st = optional(root, "subgoals", "subgoals", AM_NODE_SEQ, &task->view.subgoals, err)) !=
        AM_OK)
        return st;
    if ((st = optional(root, "inventory", "inventory", AM_NODE_MAP, &task->view.inventory,
                       err)) != AM_OK)
        return st;
    if (task->view.inventory && (st = read_exclude(task, task->view.inventory, err)) != AM_OK)
        return st;
    if ((st = read_limits(task, root, err)) != AM_OK)
        return st;
    if ((st = plugin_section(root, "planner", &task->planner, &task->planner_node, err)) !=
        AM_OK)
        return st;
    task->seed = -1;
    const am_node *seed = task->planner_node ? am_tree_reader()->get(task->planner_node, "seed") : NULL;
    if (seed && (st = am_tree_reader()->integer(seed, 0, 4294967295L, &task->seed, err)) != AM_OK)
        return st;
    if ((st = plugin_section(root, "fitness", &task->fitness, &task->fitness_node, err)) !=
        AM_OK)
        return st;
    if ((st = read_filters(task, root, err)) != AM_OK)
        return st;
    return optional(root, "sim", "sim", AM_NODE_MAP, &task->sim_node, err);
}

/* Load path's task, from text[0..len) if text is set, else from the file. */
static am_status task_load(const char *path, const char *text, size_t len, am_task **out,
                           am_error *err)
{
    assert(path && out);
    *out = NULL;
    am_task *task = calloc(1, sizeof(*task));
    char *copy = strdup(path);
    if (!task || !copy) {
        free(task);
        free(copy);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    task->path = copy;
    am_status st = text ? am_doc_parse(path, text, len, &task->doc, err)
                        : am_doc_load(path, &task->doc, err);
    if (st == AM_OK)
        st = check(task, err);
    if (st != AM_OK) {
        am_task_free(task);
        return st;
    }
    *out = task;
    return AM_OK;
}

am_status am_task_load(const char *path, am_task **out, am_error *err)
{
    return task_load(path, NULL, 0, out, err);
}

am_status am_task_parse(const char *name, const char *text, size_t len, am_task **out,
                        am_error *err)
{
    return task_load(name, text ? text : "", len, out, err);
}

void am_task_free(am_task *task)
{
    if (!task)
        return;
    am_doc_free(task->doc);
    free((char *)task->path);
    free(task);
}
