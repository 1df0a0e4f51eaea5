/* A task file, loaded and checked against the schema in tasks/README.md.
 *
 * The core checks and converts what is generic (name, robot, units, limits,
 * inventory.exclude, planner and fitness sections); world, start, goal,
 * subgoals and the robot-specific inventory keys stay as position-annotated
 * nodes for the robot plugin (am_task_view in robot.h).
 */
#ifndef AMPLAN_CORE_TASK_H
#define AMPLAN_CORE_TASK_H

#include <amplan/robot.h>
#include "tree.h"

#define AM_TASK_MAX_EXCLUDE 256
#define AM_TASK_MAX_FILTERS 16

typedef struct am_task {
    am_doc *doc;               /* owns every node and string below */
    const char *path;          /* as opened */
    const char *name;          /* task: (required) */
    const char *description;   /* or "" */
    const char *robot;         /* robot: (required) */
    const am_node *robot_node; /* for "-r disagrees with the task" messages */
    am_units units;

    /* Robot-specific nodes, handed over as am_task_view. */
    am_task_view view;

    /* inventory.exclude: module ids the task leaves out. */
    size_t n_exclude;
    const char *exclude[AM_TASK_MAX_EXCLUDE];
    const am_node *exclude_node[AM_TASK_MAX_EXCLUDE];

    /* limits.joint_torque in N*m, or 0 if the task gives none. */
    double joint_torque;

    /* planner: and fitness: sections; name or NULL, and the whole map so the
     * core can set the plugin's parameters from the other keys. */
    const char *planner;
    const am_node *planner_node;
    long seed; /* planner.seed, or -1 */
    const char *fitness;
    const am_node *fitness_node;
    /* filters: the filter chain in order, if the task gives one (else the
     * core's default chain); a filter's map (for its parameters) or NULL. */
    int filters_given;
    size_t n_filters;
    const char *filter[AM_TASK_MAX_FILTERS];
    const am_node *filter_name_node[AM_TASK_MAX_FILTERS];
    const am_node *filter_node[AM_TASK_MAX_FILTERS];
    /* sim: optional section naming the simulation plugin's parameters. */
    const am_node *sim_node;
} am_task;

/* Load and check path. On any schema violation returns AM_ERR_INPUT with
 * "file:line:col: message"; *out is the caller's to free with am_task_free. */
am_status am_task_load(const char *path, am_task **out, am_error *err);
/* The same on text[0..len) in memory, as if it were the file name (used by
 * the fuzz harnesses; name is also the task's path). */
am_status am_task_parse(const char *name, const char *text, size_t len, am_task **out,
                        am_error *err);
void am_task_free(am_task *task); /* NULL is a no-op */

#endif /* AMPLAN_CORE_TASK_H */
