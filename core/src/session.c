/* Opening a run: task, plugins, parameters, robot instance, excludes. */
#include "session.h"
#include "paths.h"

#include <stdarg.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tree.h"

void am_host_log(void *vctx, am_log_level level, const char *fmt, ...)
{
    const am_host_ctx *ctx = vctx;
    if (level < AM_LOG_WARN && (ctx->quiet || level < AM_LOG_INFO))
        return;
    char line[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    am_escape_controls(line, sizeof line);
    fprintf(stderr, "amplan: %s: %s%s\n", ctx->plugin, level == AM_LOG_WARN ? "warning: " : "",
            line);
}

int am_find_task_file(const char *name, char *buf, size_t size)
{
    /* As given, under ./tasks, then among amplan's own example tasks. */
    const char *dirs[] = {"", "tasks/", am_paths_data_dir()};
    for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        if (i > 0 && name[0] == '/')
            break;
        snprintf(buf, size, i == 2 ? "%s/tasks/%s" : "%s%s", dirs[i], name);
        /* Only a name with nothing there falls through: a file that is
         * there but cannot be read (its mode, a link loop) is the answer,
         * and reading it then says why. */
        struct stat st;
        if (lstat(buf, &st) == 0 || (errno != ENOENT && errno != ENOTDIR))
            return 1;
    }
    return 0;
}

/* Set every key of section (but `name`, and the planner's `seed`, which the
 * task reader takes) as a parameter of p, at its node: a stray key is an
 * unknown parameter, never ignored. */
static am_status params_from_task(am_plugin *p, const am_node *section, am_error *err)
{
    const am_tree *t = am_tree_reader();
    int planner = p->header->kind == AM_KIND_PLANNER;
    for (size_t i = 0; i < t->length(section); i++) {
        const am_node *k = t->key(section, i), *v = t->item(section, i);
        const char *key = t->text(k);
        if (!key || strcmp(key, "name") == 0 || (planner && strcmp(key, "seed") == 0))
            continue;
        if (t->type(v) != AM_NODE_SCALAR)
            return t->fail(v, err, "parameter '%s' must be a scalar", key);
        /* An unknown name is wrong at its key; a bad value at the value. */
        const am_node *at = am_plugin_param_index(p, key) < 0 ? k : v;
        char where[AM_ERROR_FILE_MAX + 32];
        snprintf(where, sizeof where, "%s:%d:%d", t->file(at), t->line(at), t->col(at));
        am_status st = am_plugin_set_param(p, key, t->text(v), where, err);
        if (st != AM_OK)
            return st;
    }
    return AM_OK;
}

/* Apply the --param options addressed to p. */
static am_status params_from_cli(am_plugin *p, const am_options *o, am_error *err)
{
    for (size_t i = 0; i < o->n_params; i++) {
        char buf[1024];
        const char *plugin, *name, *value;
        am_status st = am_cli_split_param(o->params[i], buf, sizeof buf, &plugin, &name, &value,
                                          err);
        if (st != AM_OK)
            return st;
        if (strcmp(plugin, p->header->name) != 0)
            continue;
        char where[1100];
        snprintf(where, sizeof where, "--param %s", o->params[i]);
        st = am_plugin_set_param(p, name, value, where, err);
        if (st != AM_OK)
            return st;
    }
    return AM_OK;
}

/* Every --param must address a plugin of this run. */
am_status am_session_check_params(const am_session *s, const am_options *o, am_error *err)
{
    const am_plugin *run[4 + AM_TASK_MAX_FILTERS] = {s->robot_plugin, s->sim_plugin,
                                                      s->planner_plugin, s->fitness_plugin};
    for (size_t f = 0; f < s->n_filters; f++)
        run[4 + f] = s->filter_plugin[f];
    for (size_t i = 0; i < o->n_params; i++) {
        char buf[1024];
        const char *plugin, *name, *value;
        am_status st = am_cli_split_param(o->params[i], buf, sizeof buf, &plugin, &name, &value,
                                          err);
        if (st != AM_OK)
            return st;
        int found = 0;
        char names[512] = "";
        for (size_t k = 0; k < sizeof run / sizeof run[0]; k++) {
            if (!run[k])
                continue;
            found |= strcmp(run[k]->header->name, plugin) == 0;
            size_t used = strlen(names);
            snprintf(names + used, sizeof names - used, "%s%s %s", used ? ", " : "",
                     am_kind_name(run[k]->header->kind), run[k]->header->name);
        }
        if (!found)
            return am_fail(err, AM_ERR_INPUT, "--param %s: no plugin '%s' in this run (%s)",
                           o->params[i], plugin, names);
    }
    return AM_OK;
}

static void host_init(am_host *h, am_host_ctx *ctx, const char *plugin, int quiet,
                      const am_sim_api *sim)
{
    ctx->plugin = plugin;
    ctx->quiet = quiet;
    memset(h, 0, sizeof *h);
    h->size = sizeof *h;
    h->abi_major = AM_ABI_MAJOR;
    h->abi_minor = AM_ABI_MINOR;
    h->ctx = ctx;
    h->log = am_host_log;
    h->tree = am_tree_reader();
    h->sim = sim;
}

/* The task's excludes: each must name a module of the inventory. */
static am_status apply_excludes(am_session *s, am_error *err)
{
    const am_tree *t = am_tree_reader();
    for (size_t e = 0; e < s->task->n_exclude; e++) {
        const char *id = s->task->exclude[e];
        size_t hit = s->n_modules;
        for (size_t m = 0; m < s->n_modules; m++)
            if (strcmp(s->modules[m].id, id) == 0)
                hit = m;
        /* Module ids are codes, not words: edit distance would suggest
         * nonsense ('007' -> '001'), so point at the listing instead. */
        if (hit == s->n_modules)
            return t->fail(s->task->exclude_node[e], err,
                           "unknown module id '%s' for robot '%s' (see --list-modules)", id,
                           s->robot_plugin->header->name);
        s->keep[hit] = 0;
        s->removed_by[hit] = "exclude";
        snprintf(s->why[hit], sizeof s->why[hit], "excluded by the task (%s:%d)",
                 t->file(s->task->exclude_node[e]), t->line(s->task->exclude_node[e]));
    }
    return AM_OK;
}

static size_t count_kept(const am_session *s)
{
    size_t n = 0;
    for (size_t m = 0; m < s->n_modules; m++)
        n += s->keep[m];
    return n;
}

am_robot_view am_session_robot_view(const am_session *s)
{
    return (am_robot_view){s->robot_def, s->robot, s->start};
}

am_status am_session_robot_create(am_session *s, void **robot, am_error *err)
{
    am_params rp = am_plugin_params(s->robot_plugin);
    am_error cerr = {0};
    am_status st = s->robot_def->create(&s->robot_host, &rp, &s->task->view, robot, &cerr);
    if (st != AM_OK) {
        *robot = NULL;
        char why[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 32];
        return am_fail(err, AM_ERR_PLUGIN, "robot plugin '%s' could not start: %s",
                       s->robot_def->header.name, am_error_format(&cerr, why, sizeof why));
    }
    return AM_OK;
}

/* The filter chain: load each filter, set its parameters, run the task
 * filters on the inventory in order. */
static am_status open_filters(am_session *s, const am_options *o, am_error *err)
{
    static const char *const default_chain[] = {"workspace", "reach", "support"};
    const am_tree *t = am_tree_reader();
    const am_task *task = s->task;
    size_t n = task->filters_given ? task->n_filters : sizeof default_chain / sizeof *default_chain;
    am_robot_view view = am_session_robot_view(s);
    for (size_t f = 0; f < n; f++) {
        const char *name = task->filters_given ? task->filter[f] : default_chain[f];
        am_status st = am_loader_find(s->loader, AM_KIND_FILTER, name, &s->filter_plugin[f], err);
        if (st != AM_OK) {
            if (task->filters_given) {
                am_error e2 = *err;
                return t->fail(task->filter_name_node[f], err, "%s", e2.msg);
            }
            return st;
        }
        s->n_filters = f + 1;
        if (task->filters_given && task->filter_node[f] &&
            (st = params_from_task(s->filter_plugin[f], task->filter_node[f], err)) != AM_OK)
            return st;
        if ((st = params_from_cli(s->filter_plugin[f], o, err)) != AM_OK)
            return st;
        const am_filter_def *d = (const am_filter_def *)s->filter_plugin[f]->header;
        s->filter_def[f] = d;
        host_init(&s->filter_host[f], &s->filter_host_ctx[f], d->header.name, o->quiet,
                  s->sim_plugin ? &s->sim_api : NULL);
        am_params fp = am_plugin_params(s->filter_plugin[f]);
        am_error cerr = {0};
        st = d->create(&s->filter_host[f], &fp, &task->view, &s->filter[f], &cerr);
        if (st != AM_OK) {
            s->filter[f] = NULL;
            return am_fail(err, st == AM_ERR_INPUT ? AM_ERR_INPUT : AM_ERR_PLUGIN,
                           "filter '%s' could not start: %s", d->header.name, cerr.msg);
        }
        if (d->stage != AM_FILTER_TASK)
            continue;
        uint8_t *keep = malloc(s->n_modules ? s->n_modules : 1);
        if (!keep)
            return am_fail(err, AM_ERR_NOMEM, "out of memory");
        memcpy(keep, s->keep, s->n_modules);
        st = d->task(s->filter[f], &view, keep, s->why, &cerr);
        if (st != AM_OK) {
            free(keep);
            return am_fail(err, AM_ERR_PLUGIN, "filter '%s' failed: %s", d->header.name,
                           cerr.msg);
        }
        for (size_t m = 0; m < s->n_modules; m++)
            if (s->keep[m] && !keep[m]) {
                s->keep[m] = 0;
                s->removed_by[m] = d->header.name;
            }
        free(keep);
        s->kept_after[f] = count_kept(s);
    }
    return AM_OK;
}

am_status am_session_open(am_session *s, const am_options *o, am_error *err)
{
    memset(s, 0, sizeof *s);
    am_status st = am_loader_new(getenv("AMPLAN_PLUGIN_PATH"), &s->loader, err);
    if (st != AM_OK)
        return st;

    char path[4096];
    if (!o->task)
        return am_fail(err, AM_ERR_INPUT, "no task given: use -t TASK (see --help)");
    if (!am_find_task_file(o->task, path, sizeof path))
        return am_fail(err, AM_ERR_INPUT, "%s: no such task file (looked here and under tasks/)",
                       o->task);
    st = am_task_load(path, &s->task, err);
    if (st != AM_OK)
        return st;

    /* The robot: by name, or by an explicit path given on the command line. */
    const char *robot = o->robot ? o->robot : s->task->robot;
    if (!strchr(robot, '/') && strcmp(robot, s->task->robot) != 0)
        return am_tree_reader()->fail(s->task->robot_node, err,
                                      "the task is for robot '%s', but -r gives robot '%s'",
                                      s->task->robot, robot);
    if (strchr(robot, '/'))
        st = am_loader_open(s->loader, robot, AM_KIND_ROBOT, &s->robot_plugin, err);
    else
        st = am_loader_find(s->loader, AM_KIND_ROBOT, robot, &s->robot_plugin, err);
    if (st != AM_OK)
        return st;
    s->robot_def = (const am_robot_def *)s->robot_plugin->header;
    if (strcmp(s->robot_def->header.name, s->task->robot) != 0)
        return am_tree_reader()->fail(s->task->robot_node, err,
                                      "the task is for robot '%s', but -r gives robot '%s'",
                                      s->task->robot, s->robot_def->header.name);

    if (s->task->sim_node && !s->robot_def->sim)
        return am_tree_reader()->fail(s->task->sim_node, err,
                                      "robot '%s' uses no simulation plugin; remove 'sim:'",
                                      s->robot_def->header.name);
    if (s->robot_def->sim) {
        st = am_loader_find(s->loader, AM_KIND_SIM, s->robot_def->sim, &s->sim_plugin, err);
        if (st != AM_OK)
            return st;
        /* The robot chooses its simulation; a `sim: {name: ...}` naming
         * another is a mistake, not a choice to ignore. */
        const am_tree *t = am_tree_reader();
        const am_node *name = s->task->sim_node ? t->get(s->task->sim_node, "name") : NULL;
        if (name && (!t->text(name) || strcmp(t->text(name), s->robot_def->sim) != 0))
            return t->fail(name, err,
                           "robot '%s' runs on sim '%s'; 'sim.name' names '%s' (leave it out "
                           "or write '%s')",
                           s->robot_def->header.name, s->robot_def->sim,
                           t->text(name) ? t->text(name) : "", s->robot_def->sim);
        if ((st = params_from_task(s->sim_plugin, s->task->sim_node, err)) != AM_OK ||
            (st = params_from_cli(s->sim_plugin, o, err)) != AM_OK)
            return st;
        s->sim_params = am_plugin_params(s->sim_plugin);
        s->sim_api.def = (const am_sim_def *)s->sim_plugin->header;
        s->sim_api.params = &s->sim_params;
    }

    if ((st = params_from_cli(s->robot_plugin, o, err)) != AM_OK)
        return st;
    host_init(&s->robot_host, &s->robot_host_ctx, s->robot_def->header.name, o->quiet,
              s->sim_plugin ? &s->sim_api : NULL);
    am_params rp = am_plugin_params(s->robot_plugin);
    am_error cerr = {0};
    st = s->robot_def->create(&s->robot_host, &rp, &s->task->view, &s->robot, &cerr);
    if (st != AM_OK) {
        s->robot = NULL;
        /* Input errors keep their position; anything else is the plugin's. */
        if (st == AM_ERR_INPUT) {
            *err = cerr;
            return st;
        }
        /* The file it could not use is named too (cerr.file). */
        char why[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 32];
        return am_fail(err, AM_ERR_PLUGIN, "%s: robot plugin '%s' could not start: %s",
                       s->robot_plugin->path, s->robot_def->header.name,
                       am_error_format(&cerr, why, sizeof why));
    }

    /* A start the robot cannot stand in is the task's error, found now. */
    s->start = calloc(1, s->robot_def->state_size(s->robot));
    if (!s->start)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    st = s->robot_def->start_state(s->robot, s->start, err);
    if (st != AM_OK)
        return st;

    s->n_modules = s->robot_def->n_modules(s->robot);
    s->modules = calloc(s->n_modules ? s->n_modules : 1, sizeof *s->modules);
    s->keep = malloc(s->n_modules ? s->n_modules : 1);
    s->why = calloc(s->n_modules ? s->n_modules : 1, sizeof *s->why);
    s->removed_by = calloc(s->n_modules ? s->n_modules : 1, sizeof *s->removed_by);
    if (!s->modules || !s->keep || !s->why || !s->removed_by)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    for (size_t m = 0; m < s->n_modules; m++) {
        s->robot_def->module_info(s->robot, m, &s->modules[m]);
        s->keep[m] = 1;
    }
    if ((st = apply_excludes(s, err)) != AM_OK)
        return st;
    s->kept_after_excludes = count_kept(s);
    return open_filters(s, o, err);
}

am_status am_session_planner(am_session *s, const am_options *o, am_error *err)
{
    const char *planner = o->planner ? o->planner : s->task->planner ? s->task->planner : "ga";
    const char *fitness = s->task->fitness ? s->task->fitness : "weighted";
    am_status st = am_loader_find(s->loader, AM_KIND_PLANNER, planner, &s->planner_plugin, err);
    if (st != AM_OK)
        return st;
    /* The task's planner section belongs to the planner it names. */
    const am_node *section =
        s->task->planner && strcmp(s->task->planner, planner) == 0 ? s->task->planner_node : NULL;
    if ((st = params_from_task(s->planner_plugin, section, err)) != AM_OK ||
        (st = params_from_cli(s->planner_plugin, o, err)) != AM_OK)
        return st;
    st = am_loader_find(s->loader, AM_KIND_FITNESS, fitness, &s->fitness_plugin, err);
    if (st != AM_OK)
        return st;
    if ((st = params_from_task(s->fitness_plugin, s->task->fitness_node, err)) != AM_OK ||
        (st = params_from_cli(s->fitness_plugin, o, err)) != AM_OK)
        return st;
    return AM_OK;
}

void am_session_close(am_session *s)
{
    for (size_t f = s->n_filters; f-- > 0;) {
        if (s->filter[f])
            s->filter_def[f]->destroy(s->filter[f]);
        am_plugin_release(s->filter_plugin[f]);
    }
    if (s->robot)
        s->robot_def->destroy(s->robot);
    free(s->start);
    free(s->modules);
    free(s->keep);
    free(s->why);
    free(s->removed_by);
    am_plugin_release(s->fitness_plugin);
    am_plugin_release(s->planner_plugin);
    am_plugin_release(s->sim_plugin);
    am_plugin_release(s->robot_plugin);
    am_task_free(s->task);
    am_loader_free(s->loader);
    memset(s, 0, sizeof *s);
}
