/* One run of a sweep (sweep.h): start it, and turn what it wrote into its
 * result record, the file whose presence makes the run complete. */
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_file.h"
#include "plan_file.h"
#include "tree.h"

#define RECORD_FORMAT "amplan-sweep-run/1"

extern char **environ;

long am_sweep_spawn(const am_sweep *sw, size_t i, const char *amplan, const char *work,
                    am_error *err)
{
    char log[4096];
    if (!am_sweep_path(log, sizeof log, work, sw->runs[i].name, ".log"))
        return am_fail(err, AM_ERR_IO, "%s: folder name too long", work), -1;
    char **argv = am_sweep_argv(sw, i, amplan, work);
    if (!argv)
        return am_fail(err, AM_ERR_NOMEM, "out of memory"), -1;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid;
    int e = posix_spawn(&pid, amplan, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    am_sweep_argv_free(argv);
    if (e)
        return am_fail(err, AM_ERR_IO, "%s: cannot start it: %s", amplan, strerror(e)), -1;
    return (long)pid;
}

/* The last non-empty line of the run's log, without control characters:
 * why a failed run failed. */
static void last_line(const char *log, char *out, size_t size)
{
    snprintf(out, size, "no log");
    FILE *f = fopen(log, "r");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        size_t n = strcspn(line, "\r\n");
        line[n] = '\0';
        if (!n)
            continue;
        for (char *p = line; *p; p++)
            if ((unsigned char)*p < 0x20 || *p == 0x7f)
                *p = '?';
        size_t keep = n < size - 1 ? n : size - 1;
        memcpy(out, line, keep);
        out[keep] = '\0';
    }
    fclose(f);
}

/* bfs says how many states it explored in its one line on stdout
 * ("planner: ...; N states explored"); other planners say nothing. */
static long states_explored(const char *log)
{
    FILE *f = fopen(log, "r");
    if (!f)
        return -1;
    char line[1024];
    long states = -1;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "planner: ", 9) != 0)
            continue;
        char *at = strstr(line, " states explored");
        if (!at)
            continue;
        char *p = at;
        while (p > line && p[-1] >= '0' && p[-1] <= '9')
            p--;
        if (p < at)
            states = strtol(p, NULL, 10);
    }
    fclose(f);
    return states;
}

/* What makes run i the run it is: its arguments without the executable
 * and its output files ("-t ladder.yaml --planner ga --seed 3 ..."),
 * malloc'd; NULL when out of memory. A record made with other arguments
 * (the sweep file changed) is not this run's result. */
static char *run_args(const am_sweep *sw, size_t i)
{
    char **argv = am_sweep_argv(sw, i, "amplan", ".");
    if (!argv)
        return NULL;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    for (size_t k = 1; f && argv[k]; k++) {
        if (!strcmp(argv[k], "--out") || !strcmp(argv[k], "--progress-csv")) {
            k += argv[k + 1] != NULL;
            continue;
        }
        fprintf(f, "%s%s", k > 1 ? " " : "", argv[k]);
    }
    if (f)
        fclose(f);
    am_sweep_argv_free(argv);
    return text;
}

typedef struct record_ctx {
    const am_sweep *sw;
    size_t i;
    int code;
    const am_node *result, *run;
    long states;
    char *text;
    size_t len;
} record_ctx;

/* A flow map's values as the plan file wrote them, keys in order. */
static void copy_map(FILE *f, const am_node *map, const char *const *keys)
{
    const am_tree *t = am_tree_reader();
    fputc('{', f);
    for (size_t k = 0; keys[k]; k++) {
        const am_node *v = t->get(map, keys[k]);
        const char *text = v && t->type(v) == AM_NODE_SCALAR ? t->text(v) : NULL;
        fprintf(f, "%s%s: %s", k ? ", " : "", keys[k], text && *text ? text : "~");
    }
    fputc('}', f);
}

static const char *const result_keys[] = {"reached",     "length",          "fitness",
                                          "peak_torque", "power",           "stages_reached",
                                          "stages",      "evaluations",     "generations",
                                          "goal_generation", "goal_evaluations", NULL};
static const char *const run_keys[] = {"wall_s", "goal_wall_s", "peak_rss_kib", "robot_steps",
                                       NULL};

static void write_record(FILE *f, const record_ctx *c)
{
    const am_sweep_run *r = &c->sw->runs[c->i];
    const am_sweep_config *cf = &c->sw->configs[r->config];
    fprintf(f, "# amplan sweep: one run's result; the run is complete once this file exists.\n");
    fprintf(f, "format: %s\nname: ", RECORD_FORMAT);
    am_yaml_quote(f, r->name);
    fprintf(f, "\ntask: ");
    am_yaml_quote(f, c->sw->tasks[r->task]);
    fprintf(f, "\nconfig: ");
    am_yaml_quote(f, cf->label);
    char *args = run_args(c->sw, c->i);
    fprintf(f, "\nargs: ");
    am_yaml_quote(f, args ? args : "");
    free(args);
    fprintf(f, "\nseed: %llu\nexit: %d\nresult: ", (unsigned long long)r->seed, c->code);
    copy_map(f, c->result, result_keys);
    fprintf(f, "\nstates: %ld\n", c->states);
    fprintf(f, "# What measures the machine: leave it out of comparisons.\nmeasured: ");
    copy_map(f, c->run, run_keys);
    fputc('\n', f);
}

am_status am_sweep_collect(const am_sweep *sw, size_t i, const char *work, int status,
                           char **record, am_error *err)
{
    *record = NULL;
    const char *name = sw->runs[i].name;
    char log[4096], plan[4096], why[400];
    if (!am_sweep_path(log, sizeof log, work, name, ".log") ||
        !am_sweep_path(plan, sizeof plan, work, name, ".plan.yaml"))
        return am_fail(err, AM_ERR_IO, "%s: folder name too long", work);
    if (WIFSIGNALED(status))
        return am_fail(err, AM_ERR_PLUGIN, "%s: killed by signal %d", name, WTERMSIG(status));
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code != 0 && code != 1) {
        last_line(log, why, sizeof why);
        return am_fail(err, code == 2 ? AM_ERR_INPUT : AM_ERR_PLUGIN,
                       "%s: exit status %d: %s (log: %s)", name, code, why, log);
    }
    am_doc *doc;
    am_status st = am_doc_load(plan, &doc, err);
    if (st != AM_OK)
        return st;
    const am_tree *t = am_tree_reader();
    record_ctx c = {sw, i, code, t->get(am_doc_root(doc), "result"), t->get(am_doc_root(doc), "run"),
                    states_explored(log), NULL, 0};
    if (t->type(c.result) != AM_NODE_MAP || t->type(c.run) != AM_NODE_MAP) {
        am_doc_free(doc);
        return am_fail(err, AM_ERR_INPUT, "%s: no result: or run: line", plan);
    }
    FILE *f = open_memstream(&c.text, &c.len);
    if (!f) {
        am_doc_free(doc);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    write_record(f, &c);
    int bad = ferror(f);
    fclose(f);
    am_doc_free(doc);
    if (bad) {
        free(c.text);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    *record = c.text;
    return AM_OK;
}

am_status am_sweep_commit(const am_sweep *sw, size_t i, const char *dir, const char *record,
                          am_error *err)
{
    char path[4096], runs[4096];
    snprintf(runs, sizeof runs, "%s/runs", dir);
    if (!am_sweep_path(path, sizeof path, runs, sw->runs[i].name, ".result.yaml"))
        return am_fail(err, AM_ERR_IO, "%s: folder name too long", dir);
    return am_write_atomic_bytes(path, "run's result", record, strlen(record), err);
}

static am_status get_long(const am_node *map, const char *key, long *out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const am_node *v = t->get(map, key);
    if (v && t->type(v) == AM_NODE_NULL) { /* ~: not reached, or not known */
        *out = 0;
        return AM_OK;
    }
    return t->integer(v, -1, 9223372036854775807L, out, err);
}

static am_status get_double(const am_node *map, const char *key, double *out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    const am_node *v = t->get(map, key);
    if (v && t->type(v) == AM_NODE_NULL) { /* ~: not reached, or not known */
        *out = 0;
        return AM_OK;
    }
    return t->number(v, AM_Q_NONE, out, err);
}

am_status am_sweep_read(const am_sweep *sw, size_t i, const char *dir, am_sweep_result *r,
                        am_error *err)
{
    memset(r, 0, sizeof *r);
    char path[4096], runs[4096];
    snprintf(runs, sizeof runs, "%s/runs", dir);
    if (!am_sweep_path(path, sizeof path, runs, sw->runs[i].name, ".result.yaml"))
        return am_fail(err, AM_ERR_IO, "%s: folder name too long", dir);
    am_doc *doc;
    am_status st = am_doc_load(path, &doc, err);
    if (st != AM_OK)
        return st;
    const am_tree *t = am_tree_reader();
    const am_node *root = am_doc_root(doc);
    const am_node *fmt = t->get(root, "format"), *name = t->get(root, "name");
    const am_node *res = t->get(root, "result"), *m = t->get(root, "measured");
    long v;
    if (!fmt || strcmp(t->text(fmt) ? t->text(fmt) : "", RECORD_FORMAT) != 0)
        st = t->fail(root, err, "not a sweep run record (format %s)", RECORD_FORMAT);
    else if (!name || strcmp(t->text(name) ? t->text(name) : "", sw->runs[i].name) != 0)
        st = t->fail(root, err, "the record is not run '%s''s", sw->runs[i].name);
    else if (t->type(res) != AM_NODE_MAP || t->type(m) != AM_NODE_MAP)
        st = t->fail(root, err, "the record has no result: or measured: line");
    if (st == AM_OK) {
        char *want = run_args(sw, i);
        const am_node *args = t->get(root, "args");
        if (!want)
            st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        else if (!args || !t->text(args) || strcmp(t->text(args), want) != 0)
            st = t->fail(args ? args : root, err,
                         "the record was made with other arguments than the sweep file gives "
                         "run '%s' now",
                         sw->runs[i].name);
        free(want);
    }
    if (st == AM_OK && (st = t->integer(t->get(root, "exit"), 0, 1, &v, err)) == AM_OK)
        r->exit_code = (int)v;
    const am_node *reached = t->get(res, "reached");
    if (st == AM_OK)
        r->reached = reached && t->text(reached) && !strcmp(t->text(reached), "true");
    if (st == AM_OK && (st = get_long(res, "length", &r->length, err)) == AM_OK &&
        (st = get_long(res, "stages_reached", &r->stages_reached, err)) == AM_OK &&
        (st = get_long(res, "stages", &r->stages, err)) == AM_OK &&
        (st = get_double(res, "fitness", &r->fitness, err)) == AM_OK &&
        (st = get_double(res, "peak_torque", &r->peak_torque, err)) == AM_OK &&
        (st = get_double(res, "power", &r->power, err)) == AM_OK &&
        (st = get_long(res, "evaluations", &v, err)) == AM_OK) {
        r->evaluations = (uint64_t)v;
        if ((st = get_long(res, "generations", &v, err)) == AM_OK)
            r->generations = (uint64_t)v;
        if (st == AM_OK && (st = get_long(res, "goal_generation", &v, err)) == AM_OK)
            r->goal_generation = (uint64_t)v;
        if (st == AM_OK && (st = get_long(res, "goal_evaluations", &v, err)) == AM_OK)
            r->goal_evaluations = (uint64_t)v;
        if (st == AM_OK)
            st = get_long(root, "states", &r->states, err);
        if (st == AM_OK && (st = get_double(m, "wall_s", &r->wall_s, err)) == AM_OK &&
            (st = get_double(m, "goal_wall_s", &r->goal_wall_s, err)) == AM_OK &&
            (st = get_long(m, "peak_rss_kib", &r->peak_rss_kib, err)) == AM_OK &&
            (st = get_long(m, "robot_steps", &v, err)) == AM_OK)
            r->robot_steps = (uint64_t)v;
    }
    am_doc_free(doc);
    return st;
}

int am_sweep_complete(const am_sweep *sw, size_t i, const char *dir)
{
    am_sweep_result r;
    am_error err = {0};
    return am_sweep_read(sw, i, dir, &r, &err) == AM_OK;
}
