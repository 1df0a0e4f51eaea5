/* A run's loaded pieces: the task, the plugins it names, and the robot
 * instance built for it, with the inventory and what the task removed.
 * Everything is opened in am_session_open and closed in am_session_close,
 * in reverse order, so a plugin library outlives every instance made from it.
 */
#ifndef AMPLAN_CORE_SESSION_H
#define AMPLAN_CORE_SESSION_H

#include <amplan/filter.h>
#include <amplan/robot.h>
#include <amplan/sim.h>

#include "cli.h"
#include "loader.h"
#include "task.h"

/* The context behind each plugin's am_host: whose messages these are. */
typedef struct am_host_ctx {
    const char *plugin; /* the plugin's name, for log lines */
    int quiet;
} am_host_ctx;

typedef struct am_session {
    am_loader *loader;
    am_task *task;

    am_plugin *robot_plugin;
    const am_robot_def *robot_def;
    void *robot;
    am_host_ctx robot_host_ctx;
    am_host robot_host;

    am_plugin *sim_plugin; /* NULL if the robot needs none */
    am_params sim_params;
    am_sim_api sim_api;

    void *start; /* the task's start state (state_size() bytes) */

    /* The inventory as the robot gives it, and the task filters' verdict:
     * keep[m], and for a removed module the filter that removed it and why. */
    size_t n_modules;
    am_module_info *modules;
    uint8_t *keep;
    const char **removed_by;
    char (*why)[AM_REASON_MAX];

    /* The filter chain in order (task filters, then configuration filters
     * as the chain lists them), with the inventory size after each task
     * filter; stage 0 is the task's excludes. */
    size_t n_filters;
    am_plugin *filter_plugin[AM_TASK_MAX_FILTERS];
    const am_filter_def *filter_def[AM_TASK_MAX_FILTERS];
    void *filter[AM_TASK_MAX_FILTERS];
    am_host_ctx filter_host_ctx[AM_TASK_MAX_FILTERS];
    am_host filter_host[AM_TASK_MAX_FILTERS];
    size_t kept_after_excludes;
    size_t kept_after[AM_TASK_MAX_FILTERS]; /* task filters only */

    am_plugin *planner_plugin;
    am_plugin *fitness_plugin;
} am_session;

/* Load the task and the robot (and its simulation) named by opts, set their
 * parameters, create the robot, apply the task's excludes, load the filter
 * chain (the task's `filters:`, else workspace, reach, support) and run its
 * task filters. On failure the
 * session holds whatever was opened; am_session_close() frees it all.
 * Errors: AM_ERR_INPUT (task, parameters, excludes), AM_ERR_PLUGIN. */
am_status am_session_open(am_session *s, const am_options *opts, am_error *err);

/* Find the planner and fitness plugins the task names (defaults "ga" and
 * "weighted") and set their parameters. */
am_status am_session_planner(am_session *s, const am_options *opts, am_error *err);

/* Every --param must address a plugin that this run loaded; refuses one that
 * names another plugin with the list of those in the run. */
am_status am_session_check_params(const am_session *s, const am_options *opts, am_error *err);

void am_session_close(am_session *s);

/* A robot view of the session's robot instance, for filters. */
am_robot_view am_session_robot_view(const am_session *s);

/* Make another robot instance for this task (one per evaluation thread:
 * robot instances are not shared between threads). */
am_status am_session_robot_create(am_session *s, void **robot, am_error *err);

/* Resolve a task argument: as given, then tasks/NAME here, then the source
 * tree's tasks/NAME; only a name with nothing there (not an unreadable file,
 * not a link loop) moves on to the next. Writes the path found into buf;
 * returns 0 if none. */
int am_find_task_file(const char *name, char *buf, size_t size);

/* The host log callback: "amplan: PLUGIN: message" on stderr. */
void am_host_log(void *ctx, am_log_level level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif /* AMPLAN_CORE_SESSION_H */
