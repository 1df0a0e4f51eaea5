/* Reading a sweep file into its ordered runs (sweep.h; the format is in
 * tasks/README.md, "Sweep files"). */
#include "sweep.h"

#include <stdlib.h>
#include <string.h>

#include "tree.h"

static const char *const top_keys[] = {"sweep",  "robot",  "jobs",    "time_limit",
                                       "tasks",  "seeds",  "params",  "planners", NULL};
static const char *const planner_keys[] = {"name", "seeds", "time_limit", "params", "tasks", NULL};

static am_status nomem(am_error *err) { return am_fail(err, AM_ERR_NOMEM, "out of memory"); }

static char *str_dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* Names and values end up on command lines, in file names and in messages:
 * no control characters, and not empty. */
static am_status plain_scalar(const am_node *n, const char *what, const char **out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    if (t->type(n) != AM_NODE_SCALAR)
        return t->fail(n, err, "%s must be a scalar", what);
    const char *s = t->text(n);
    if (!*s)
        return t->fail(n, err, "%s must not be empty", what);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p < 0x20 || *p == 0x7f)
            return t->fail(n, err, "%s must not contain control characters", what);
    *out = s;
    return AM_OK;
}

/* seeds: [1, 2, 5] or {from: 1, to: 25}. */
static am_status read_seeds(const am_node *n, size_t *count, uint64_t **seeds, am_error *err)
{
    const am_tree *t = am_tree_reader();
    long lo, hi;
    if (t->type(n) == AM_NODE_MAP) {
        static const char *const keys[] = {"from", "to", NULL};
        am_status st = t->check_keys(n, keys, err);
        if (st == AM_OK && !t->get(n, "from"))
            st = t->fail(n, err, "seeds: {from: A, to: B} needs 'from'");
        if (st == AM_OK && !t->get(n, "to"))
            st = t->fail(n, err, "seeds: {from: A, to: B} needs 'to'");
        if (st == AM_OK)
            st = t->integer(t->get(n, "from"), 0, 4294967295L, &lo, err);
        if (st == AM_OK)
            st = t->integer(t->get(n, "to"), lo, 4294967295L, &hi, err);
        if (st != AM_OK)
            return st;
        if ((unsigned long)(hi - lo) >= AM_SWEEP_MAX_RUNS)
            return t->fail(n, err, "seeds: at most %d seeds", AM_SWEEP_MAX_RUNS);
        *count = (size_t)(hi - lo) + 1;
        if (!(*seeds = malloc(*count * sizeof **seeds)))
            return nomem(err);
        for (size_t i = 0; i < *count; i++)
            (*seeds)[i] = (uint64_t)lo + i;
        return AM_OK;
    }
    if (t->type(n) != AM_NODE_SEQ || t->length(n) == 0)
        return t->fail(n, err, "seeds must be a list of integers or {from: A, to: B}");
    *count = t->length(n);
    if (!(*seeds = malloc(*count * sizeof **seeds)))
        return nomem(err);
    for (size_t i = 0; i < *count; i++) {
        am_status st = t->integer(t->item(n, i), 0, 4294967295L, &lo, err);
        if (st != AM_OK) {
            free(*seeds);
            *seeds = NULL;
            return st;
        }
        (*seeds)[i] = (uint64_t)lo;
    }
    return AM_OK;
}

static am_status read_time_limit(const am_node *n, double *out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    am_status st = t->number(n, AM_Q_NONE, out, err);
    if (st == AM_OK && !(*out > 0))
        return t->fail(n, err, "time_limit must be a number of seconds > 0");
    return st;
}

/* One axis of the parameter grid: "PLUGIN.NAME" and its values. */
typedef struct axis {
    const char *key;
    const am_node *values; /* a SEQ, or one SCALAR */
} axis;

static size_t axis_len(const axis *a)
{
    const am_tree *t = am_tree_reader();
    return t->type(a->values) == AM_NODE_SEQ ? t->length(a->values) : 1;
}

static const char *axis_value(const axis *a, size_t i)
{
    const am_tree *t = am_tree_reader();
    return t->text(t->type(a->values) == AM_NODE_SEQ ? t->item(a->values, i) : a->values);
}

static am_status check_axis(const am_node *key, const am_node *values, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const char *k, *v;
    am_status st = plain_scalar(key, "a parameter", &k, err);
    if (st != AM_OK)
        return st;
    const char *dot = strchr(k, '.');
    if (!dot || dot == k || !dot[1] || strchr(k, '='))
        return t->fail(key, err, "parameter '%s' must be PLUGIN.NAME, e.g. ga.population", k);
    if (t->type(values) == AM_NODE_SEQ) {
        if (t->length(values) == 0)
            return t->fail(values, err, "parameter '%s' needs at least one value", k);
        for (size_t i = 0; i < t->length(values); i++)
            if ((st = plain_scalar(t->item(values, i), "a parameter value", &v, err)) != AM_OK)
                return st;
        return AM_OK;
    }
    return plain_scalar(values, "a parameter value", &v, err);
}

/* Whether parameter key ("ga.population") belongs to the planner plugin
 * named by one of the sweep's planners other than planner: then it is not
 * for this planner's runs. */
static int for_other_planner(const char *key, const char *planner, const am_node *planners)
{
    const am_tree *t = am_tree_reader();
    size_t plen = (size_t)(strchr(key, '.') - key);
    for (size_t i = 0; i < t->length(planners); i++) {
        const am_node *p = t->item(planners, i);
        const char *name = t->text(t->type(p) == AM_NODE_MAP ? t->get(p, "name") : p);
        if (name && strlen(name) == plen && !strncmp(name, key, plen))
            return strcmp(name, planner) != 0;
    }
    return 0;
}

/* File-name safe: letters, digits and ._=+- stay, a label's '[' and ','
 * become '-' and its ']' goes, anything else is '_'. */
static void safe_copy(char *dst, size_t size, const char *src)
{
    size_t n = 0;
    for (; *src && n + 1 < size; src++, n++) {
        char c = *src;
        if (c == ']') {
            n--;
            continue;
        }
        if (c == '[' || c == ',') {
            dst[n] = '-';
            continue;
        }
        int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 strchr("._=+-", c);
        dst[n] = ok ? c : '_';
    }
    dst[n] = '\0';
}

static am_status add_config(am_sweep *sw, const char *planner, double time_limit,
                            const uint64_t *seeds, size_t n_seeds, const unsigned char *on_task,
                            const axis *axes, size_t n_axes, const size_t *pick, am_error *err)
{
    am_sweep_config *grown = realloc(sw->configs, (sw->n_configs + 1) * sizeof *grown);
    if (!grown)
        return nomem(err);
    sw->configs = grown;
    am_sweep_config *c = &sw->configs[sw->n_configs++];
    memset(c, 0, sizeof *c);
    if (!(c->planner = str_dup(planner)))
        return nomem(err);
    c->time_limit = time_limit;
    c->n_seeds = n_seeds;
    if (!(c->seeds = malloc(n_seeds * sizeof *c->seeds)))
        return nomem(err);
    memcpy(c->seeds, seeds, n_seeds * sizeof *seeds);
    if (!(c->on_task = malloc(sw->n_tasks)))
        return nomem(err);
    memcpy(c->on_task, on_task, sw->n_tasks);
    size_t label_len = strlen(planner) + 3;
    if (n_axes && !(c->params = calloc(n_axes, sizeof *c->params)))
        return nomem(err);
    for (size_t a = 0; a < n_axes; a++) {
        const char *v = axis_value(&axes[a], pick[a]);
        size_t len = strlen(axes[a].key) + strlen(v) + 2;
        if (!(c->params[a] = malloc(len)))
            return nomem(err);
        snprintf(c->params[a], len, "%s=%s", axes[a].key, v);
        c->n_params++;
        label_len += len;
    }
    if (!(c->label = malloc(label_len)))
        return nomem(err);
    /* The label names the settings that vary (a parameter with one value
     * is a fixed setting), without the planner's own prefix:
     * "ga[population=50,libra.swing_samples=4]". */
    size_t off = (size_t)snprintf(c->label, label_len, "%s", planner);
    int any = 0;
    for (size_t a = 0; a < n_axes; a++) {
        if (axis_len(&axes[a]) < 2)
            continue;
        const char *p = c->params[a];
        size_t plen = strlen(planner);
        if (!strncmp(p, planner, plen) && p[plen] == '.')
            p += plen + 1;
        off += (size_t)snprintf(c->label + off, label_len - off, "%s%s", any ? "," : "[", p);
        any = 1;
    }
    if (any)
        snprintf(c->label + off, label_len - off, "]");
    return AM_OK;
}

/* A planner entry's tasks: [...]: which of the sweep's tasks it runs on. */
static am_status read_on_task(const am_sweep *sw, const am_node *list, unsigned char *on_task,
                              am_error *err)
{
    const am_tree *t = am_tree_reader();
    if (t->type(list) != AM_NODE_SEQ || t->length(list) == 0)
        return t->fail(list, err, "a planner's tasks must be a list of the sweep's task files");
    memset(on_task, 0, sw->n_tasks);
    for (size_t i = 0; i < t->length(list); i++) {
        const char *file;
        am_status st = plain_scalar(t->item(list, i), "a task file", &file, err);
        if (st != AM_OK)
            return st;
        size_t k = 0;
        while (k < sw->n_tasks && strcmp(sw->tasks[k], file) != 0)
            k++;
        if (k == sw->n_tasks)
            return t->fail(t->item(list, i), err, "'%s' is not one of the sweep's tasks", file);
        on_task[k] = 1;
    }
    return AM_OK;
}

/* One planner entry: its configurations, one per point of its grid (the
 * sweep's params that apply to it, then its own). */
static am_status read_planner(am_sweep *sw, const am_node *entry, const am_node *planners,
                              const am_node *params, const uint64_t *seeds, size_t n_seeds,
                              double time_limit, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const char *name;
    const am_node *own = NULL;
    uint64_t *own_seeds = NULL;
    unsigned char *on_task = malloc(sw->n_tasks);
    if (!on_task)
        return nomem(err);
    memset(on_task, 1, sw->n_tasks);
    am_status st = AM_OK;
    if (t->type(entry) == AM_NODE_MAP) {
        if ((st = t->check_keys(entry, planner_keys, err)) != AM_OK)
            goto out;
        if (!t->get(entry, "name")) {
            st = t->fail(entry, err, "a planner entry needs 'name'");
            goto out;
        }
        if ((st = plain_scalar(t->get(entry, "name"), "the planner's name", &name, err)) != AM_OK)
            goto out;
        if (t->get(entry, "seeds")) {
            if ((st = read_seeds(t->get(entry, "seeds"), &n_seeds, &own_seeds, err)) != AM_OK)
                goto out;
            seeds = own_seeds;
        }
        if (t->get(entry, "tasks") && (st = read_on_task(sw, t->get(entry, "tasks"), on_task, err)) != AM_OK)
            goto out;
        if (t->get(entry, "time_limit") &&
            (st = read_time_limit(t->get(entry, "time_limit"), &time_limit, err)) != AM_OK)
            goto out;
        own = t->get(entry, "params");
        if (own && t->type(own) != AM_NODE_MAP) {
            st = t->fail(own, err, "params must be a mapping PLUGIN.NAME: [values]");
            goto out;
        }
    } else if ((st = plain_scalar(entry, "a planner", &name, err)) != AM_OK) {
        goto out;
    }
    if (strchr(name, '/')) {
        st = t->fail(entry, err, "planner '%s' must be a plugin name, not a path", name);
        goto out;
    }
    axis axes[64];
    size_t n_axes = 0;
    const am_node *maps[2] = {params, own};
    for (int m = 0; m < 2; m++)
        for (size_t i = 0; i < t->length(maps[m]); i++) {
            const am_node *k = t->key(maps[m], i), *v = t->item(maps[m], i);
            if ((st = check_axis(k, v, err)) != AM_OK)
                goto out;
            if (m == 0 && for_other_planner(t->text(k), name, planners))
                continue;
            if (n_axes == 64) {
                st = t->fail(k, err, "at most 64 parameters");
                goto out;
            }
            axes[n_axes++] = (axis){t->text(k), v};
        }
    /* Every point of the grid, the first parameter varying slowest. */
    size_t pick[64] = {0};
    for (;;) {
        if ((st = add_config(sw, name, time_limit, seeds, n_seeds, on_task, axes, n_axes, pick,
                             err)) != AM_OK)
            goto out;
        size_t a = n_axes;
        while (a > 0 && ++pick[a - 1] == axis_len(&axes[a - 1]))
            pick[--a] = 0;
        if (a == 0)
            break;
    }
out:
    free(own_seeds);
    free(on_task);
    return st;
}

static am_status read_tasks(am_sweep *sw, const am_node *tasks, am_error *err)
{
    const am_tree *t = am_tree_reader();
    if (t->type(tasks) != AM_NODE_SEQ || t->length(tasks) == 0)
        return t->fail(tasks, err, "tasks must be a list of task files");
    sw->n_tasks = t->length(tasks);
    sw->tasks = calloc(sw->n_tasks, sizeof *sw->tasks);
    sw->task_names = calloc(sw->n_tasks, sizeof *sw->task_names);
    if (!sw->tasks || !sw->task_names)
        return nomem(err);
    for (size_t i = 0; i < sw->n_tasks; i++) {
        const char *path;
        am_status st = plain_scalar(t->item(tasks, i), "a task file", &path, err);
        if (st != AM_OK)
            return st;
        if (!(sw->tasks[i] = str_dup(path)))
            return nomem(err);
        const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
        char stem[AM_SWEEP_NAME_MAX / 2];
        safe_copy(stem, sizeof stem, base);
        size_t len = strlen(stem);
        if (len > 5 && !strcmp(stem + len - 5, ".yaml"))
            stem[len - 5] = '\0';
        for (size_t j = 0; j < i; j++)
            if (!strcmp(sw->task_names[j], stem))
                return t->fail(t->item(tasks, i), err,
                               "two tasks are both named '%s'; a sweep keeps one result per task "
                               "name",
                               stem);
        if (!(sw->task_names[i] = str_dup(stem)))
            return nomem(err);
    }
    return AM_OK;
}

static am_status make_runs(am_sweep *sw, const am_node *where, am_error *err)
{
    const am_tree *t = am_tree_reader();
    size_t total = 0;
    for (size_t k = 0; k < sw->n_tasks; k++)
        for (size_t c = 0; c < sw->n_configs; c++)
            total += sw->configs[c].on_task[k] ? sw->configs[c].n_seeds : 0;
    if (total > AM_SWEEP_MAX_RUNS)
        return t->fail(where, err, "the sweep has %zu runs; at most %d", total, AM_SWEEP_MAX_RUNS);
    if (!total)
        return t->fail(where, err, "the sweep has no runs");
    if (!(sw->runs = calloc(total, sizeof *sw->runs)))
        return nomem(err);
    for (size_t k = 0; k < sw->n_tasks; k++)
        for (size_t c = 0; c < sw->n_configs; c++)
            for (size_t s = 0; s < sw->configs[c].n_seeds && sw->configs[c].on_task[k]; s++) {
                am_sweep_run *r = &sw->runs[sw->n_runs++];
                r->task = k;
                r->config = c;
                r->seed = sw->configs[c].seeds[s];
                char label[AM_SWEEP_NAME_MAX / 2];
                safe_copy(label, sizeof label, sw->configs[c].label);
                snprintf(r->name, sizeof r->name, "%s-%s-s%llu", sw->task_names[k], label,
                         (unsigned long long)r->seed);
            }
    /* Names are file names: two runs must not share one (a grid value that
     * only differs in characters the file name cannot keep). */
    for (size_t i = 0; i < sw->n_runs; i++)
        for (size_t j = i + 1; j < sw->n_runs && sw->runs[j].task == sw->runs[i].task; j++)
            if (!strcmp(sw->runs[i].name, sw->runs[j].name))
                return t->fail(where, err, "two runs would both be named '%s'; make the values "
                                           "differ in letters or digits", sw->runs[i].name);
    return AM_OK;
}

static am_status load(const am_node *root, am_sweep *sw, am_error *err)
{
    const am_tree *t = am_tree_reader();
    am_status st = t->check_keys(root, top_keys, err);
    if (st != AM_OK)
        return st;
    const char *text;
    if (!t->get(root, "sweep"))
        return t->fail(root, err, "missing required key 'sweep' (the sweep's name)");
    if ((st = plain_scalar(t->get(root, "sweep"), "'sweep'", &text, err)) != AM_OK)
        return st;
    if (!(sw->name = str_dup(text)))
        return nomem(err);
    if (t->get(root, "robot")) {
        if ((st = plain_scalar(t->get(root, "robot"), "'robot'", &text, err)) != AM_OK)
            return st;
        if (strchr(text, '/'))
            return t->fail(t->get(root, "robot"), err,
                           "'robot' must be a plugin name, not a path ('%s')", text);
        if (!(sw->robot = str_dup(text)))
            return nomem(err);
    }
    sw->jobs = 1;
    if (t->get(root, "jobs")) {
        long j;
        if ((st = t->integer(t->get(root, "jobs"), 1, 256, &j, err)) != AM_OK)
            return st;
        sw->jobs = (int)j;
    }
    double time_limit = 0;
    if (t->get(root, "time_limit") &&
        (st = read_time_limit(t->get(root, "time_limit"), &time_limit, err)) != AM_OK)
        return st;
    if (!t->get(root, "tasks"))
        return t->fail(root, err, "missing required key 'tasks'");
    if ((st = read_tasks(sw, t->get(root, "tasks"), err)) != AM_OK)
        return st;
    uint64_t one = 1, *seeds = &one;
    size_t n_seeds = 1;
    if (t->get(root, "seeds") &&
        (st = read_seeds(t->get(root, "seeds"), &n_seeds, &seeds, err)) != AM_OK)
        return st;
    const am_node *params = t->get(root, "params");
    const am_node *planners = t->get(root, "planners");
    if (params && t->type(params) != AM_NODE_MAP)
        st = t->fail(params, err, "params must be a mapping PLUGIN.NAME: [values]");
    else if (!planners)
        st = t->fail(root, err, "missing required key 'planners'");
    else if (t->type(planners) != AM_NODE_SEQ || t->length(planners) == 0)
        st = t->fail(planners, err, "planners must be a list of planner names or entries");
    for (size_t i = 0; st == AM_OK && i < t->length(planners); i++)
        st = read_planner(sw, t->item(planners, i), planners, params, seeds, n_seeds, time_limit,
                          err);
    if (seeds != &one)
        free(seeds);
    if (st == AM_OK)
        st = make_runs(sw, root, err);
    return st;
}

am_status am_sweep_load(const char *path, am_sweep *sw, am_error *err)
{
    memset(sw, 0, sizeof *sw);
    am_doc *doc;
    am_status st = am_doc_load(path, &doc, err);
    if (st != AM_OK)
        return st;
    if (!(sw->file = str_dup(path)))
        st = nomem(err);
    if (st == AM_OK)
        st = load(am_doc_root(doc), sw, err);
    am_doc_free(doc);
    if (st != AM_OK)
        am_sweep_free(sw);
    return st;
}

void am_sweep_free(am_sweep *sw)
{
    for (size_t i = 0; i < sw->n_tasks; i++) {
        free(sw->tasks ? sw->tasks[i] : NULL);
        free(sw->task_names ? sw->task_names[i] : NULL);
    }
    for (size_t c = 0; c < sw->n_configs; c++) {
        am_sweep_config *cf = &sw->configs[c];
        for (size_t p = 0; p < cf->n_params; p++)
            free(cf->params[p]);
        free(cf->params);
        free(cf->seeds);
        free(cf->label);
        free(cf->planner);
        free(cf->on_task);
    }
    free(sw->configs);
    free(sw->tasks);
    free(sw->task_names);
    free(sw->runs);
    free(sw->robot);
    free(sw->name);
    free(sw->file);
    memset(sw, 0, sizeof *sw);
}

char *am_sweep_path(char *buf, size_t size, const char *dir, const char *name, const char *suffix)
{
    int n = snprintf(buf, size, "%s/%s%s", dir, name, suffix);
    return n >= 0 && (size_t)n < size ? buf : NULL;
}

void am_sweep_argv_free(char **argv)
{
    for (size_t i = 0; argv && argv[i]; i++)
        free(argv[i]);
    free(argv);
}

char **am_sweep_argv(const am_sweep *sw, size_t i, const char *amplan, const char *dir)
{
    const am_sweep_run *r = &sw->runs[i];
    const am_sweep_config *c = &sw->configs[r->config];
    size_t n = 0, cap = 24 + 2 * c->n_params;
    char **argv = calloc(cap, sizeof *argv);
    if (!argv)
        return NULL;
    char buf[4096];
#define ARG(s)                                                                                     \
    do {                                                                                           \
        if (!(argv[n++] = str_dup(s))) {                                                               \
            am_sweep_argv_free(argv);                                                              \
            return NULL;                                                                           \
        }                                                                                          \
    } while (0)
    ARG(amplan);
    ARG("-t");
    ARG(sw->tasks[r->task]);
    if (sw->robot) {
        ARG("-r");
        ARG(sw->robot);
    }
    ARG("--planner");
    ARG(c->planner);
    ARG("--seed");
    snprintf(buf, sizeof buf, "%llu", (unsigned long long)r->seed);
    ARG(buf);
    ARG("--jobs");
    snprintf(buf, sizeof buf, "%d", sw->jobs);
    ARG(buf);
    if (c->time_limit > 0) {
        ARG("--time-limit");
        snprintf(buf, sizeof buf, "%.17g", c->time_limit);
        ARG(buf);
    }
    for (size_t p = 0; p < c->n_params; p++) {
        ARG("--param");
        ARG(c->params[p]);
    }
    /* The runs are quiet; the sweep shows and broadcasts its own progress. */
    ARG("--no-lcm");
    ARG("--quiet");
    ARG("--out");
    ARG(am_sweep_path(buf, sizeof buf, dir, r->name, ".plan.yaml") ? buf : "");
    ARG("--progress-csv");
    ARG(am_sweep_path(buf, sizeof buf, dir, r->name, ".csv") ? buf : "");
#undef ARG
    return argv;
}
