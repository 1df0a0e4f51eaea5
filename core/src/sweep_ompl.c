/* A sweep's results as OMPL benchmark logs (sweep.h): one log per task, in
 * the format OMPL's Benchmark class writes and ompl_benchmark_statistics
 * reads into SQLite (the database Planner Arena plots). Each planner
 * configuration is one planner of the log, each of its seeds one run; a
 * run's progress CSV becomes its progress properties over time. */
#include "sweep.h"

#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "tree.h"

typedef struct log_ctx {
    const am_sweep *sw;
    const char *dir;
    size_t task;
    am_sweep_result *results; /* of every run, indexed as sw->runs */
} log_ctx;

/* Run properties: the name (words, OMPL joins them with '_' into the
 * column name) and SQLite type. */
static const char *const run_props[] = {
    "time REAL",           "solved BOOLEAN",         "plan length INTEGER",
    "peak torque REAL",    "power REAL",             "fitness REAL",
    "evaluations INTEGER", "generations INTEGER",    "states explored INTEGER",
    "memory REAL",         "seed INTEGER",           "time to goal REAL",
    "goal generation INTEGER", "goal evaluations INTEGER", "stages reached INTEGER",
    "robot steps INTEGER", NULL};

/* The progress CSV's columns, as OMPL progress properties; time first. */
static const char *const progress_props[] = {
    "time REAL",         "generation INTEGER",  "evaluations INTEGER", "best fitness REAL",
    "mean fitness REAL", "worst fitness REAL",  "best length INTEGER", "best reached BOOLEAN",
    NULL};

static size_t count(const char *const *list)
{
    size_t n = 0;
    while (list[n])
        n++;
    return n;
}

static void write_run(FILE *f, const am_sweep_run *run, const am_sweep_result *r)
{
    /* An empty value is NULL in the database: unknown, or not reached. */
    fprintf(f, "%.9g; %d; %ld; %.9g; %.9g; %.9g; %llu; %llu; ", r->wall_s, r->reached, r->length,
            r->peak_torque, r->power, r->fitness, (unsigned long long)r->evaluations,
            (unsigned long long)r->generations);
    if (r->states >= 0)
        fprintf(f, "%ld", r->states);
    fprintf(f, "; %.6g; %llu; ", r->peak_rss_kib / 1024.0, (unsigned long long)run->seed);
    if (r->reached)
        fprintf(f, "%.9g; %llu; %llu; ", r->goal_wall_s, (unsigned long long)r->goal_generation,
                (unsigned long long)r->goal_evaluations);
    else
        fprintf(f, "; ; ; ");
    fprintf(f, "%ld; %llu; \n", r->stages_reached, (unsigned long long)r->robot_steps);
}

/* One run's progress line: its CSV rows as "t,g,e,b,m,w,l,r,;" samples. */
static void write_progress(FILE *f, const char *dir, const am_sweep_run *run)
{
    char path[4096], runs[4096];
    snprintf(runs, sizeof runs, "%s/runs", dir);
    FILE *in = am_sweep_path(path, sizeof path, runs, run->name, ".csv") ? fopen(path, "r") : NULL;
    char line[512];
    if (in && fgets(line, sizeof line, in)) /* the header */
        while (fgets(line, sizeof line, in)) {
            char g[32], e[32], b[32], m[32], w[32], l[32], rr[8], t[32];
            if (sscanf(line, "%31[^,],%31[^,],%31[^,],%31[^,],%31[^,],%31[^,],%7[^,],%31[^,\n]", g,
                       e, b, m, w, l, rr, t) == 8)
                fprintf(f, "%s,%s,%s,%s,%s,%s,%s,%s,;", t, g, e, b, m, w, l, rr);
        }
    if (in)
        fclose(in);
    fputc('\n', f);
}

static void cpu_model(char *out, size_t size)
{
    snprintf(out, size, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    while (f && fgets(line, sizeof line, f))
        if (!strncmp(line, "model name", 10) && strchr(line, ':')) {
            char *v = strchr(line, ':') + 1;
            v += strspn(v, " \t");
            v[strcspn(v, "\n")] = '\0';
            snprintf(out, size, "%s", v);
            break;
        }
    if (f)
        fclose(f);
}

static void write_log(FILE *f, void *vctx)
{
    const log_ctx *c = vctx;
    const am_sweep *sw = c->sw;
    char host[256] = "unknown", cpu[256], date[64];
    gethostname(host, sizeof host - 1);
    for (char *p = host; *p; p++)
        if (*p == ' ' || (unsigned char)*p < 0x20)
            *p = '_';
    cpu_model(cpu, sizeof cpu);
    time_t now = time(NULL);
    struct tm tm;
    strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S", gmtime_r(&now, &tm));
    double limit = 0;
    size_t runs_per = 0;
    int same_runs = 1;
    for (size_t k = 0; k < sw->n_configs; k++) {
        if (!sw->configs[k].on_task[c->task])
            continue;
        if (sw->configs[k].time_limit > limit)
            limit = sw->configs[k].time_limit;
        if (runs_per && sw->configs[k].n_seeds != runs_per)
            same_runs = 0;
        runs_per = sw->configs[k].n_seeds;
    }
    fprintf(f, "amplan version %s\n", AM_VERSION);
    fprintf(f, "Experiment %s\n", sw->task_names[c->task]);
    fprintf(f, "3 experiment properties\n");
    fprintf(f, "sweep VARCHAR(512) = %s\n", sw->name);
    fprintf(f, "task_file VARCHAR(1024) = %s\n", sw->tasks[c->task]);
    fprintf(f, "robot VARCHAR(128) = %s\n", sw->robot ? sw->robot : "(the task's)");
    fprintf(f, "Running on %s\n", host);
    fprintf(f, "Starting at %s\n", date);
    fprintf(f, "<<<|\namplan sweep %s: task %s, %zu planner configurations, --jobs %d per run\n|>>>\n",
            sw->file, sw->tasks[c->task], sw->n_configs, sw->jobs);
    fprintf(f, "<<<|\n%s, %ld cores\n|>>>\n", cpu, sysconf(_SC_NPROCESSORS_ONLN));
    /* OMPL's log has one seed; ours has one per run (the seed property). */
    fprintf(f, "%llu is the random seed\n",
            (unsigned long long)(sw->n_configs ? sw->configs[0].seeds[0] : 0));
    fprintf(f, "%.9g seconds per run\n", limit);
    fprintf(f, "0 MB per run\n");
    if (same_runs)
        fprintf(f, "%zu runs per planner\n", runs_per);
    /* The runs' own times, summed: the same however many processes ran
     * them and however many sessions it took. */
    double total = 0;
    for (size_t i = 0; i < sw->n_runs; i++)
        if (sw->runs[i].task == c->task)
            total += c->results[i].wall_s;
    fprintf(f, "%.9g seconds spent to collect the data\n", total);
    size_t n_planners = 0;
    for (size_t k = 0; k < sw->n_configs; k++)
        n_planners += sw->configs[k].on_task[c->task];
    fprintf(f, "%zu planners\n", n_planners);
    for (size_t k = 0; k < sw->n_configs; k++) {
        const am_sweep_config *cf = &sw->configs[k];
        if (!cf->on_task[c->task])
            continue;
        fprintf(f, "%s\n", cf->label);
        fprintf(f, "%zu common properties\n", cf->n_params + 3);
        fprintf(f, "planner = %s\n", cf->planner);
        fprintf(f, "time_limit = %.9g\n", cf->time_limit);
        fprintf(f, "jobs = %d\n", sw->jobs);
        for (size_t p = 0; p < cf->n_params; p++) {
            const char *eq = strchr(cf->params[p], '=');
            fprintf(f, "%.*s = %s\n", (int)(eq - cf->params[p]), cf->params[p], eq + 1);
        }
        fprintf(f, "%zu properties\n", count(run_props));
        for (size_t p = 0; run_props[p]; p++)
            fprintf(f, "%s\n", run_props[p]);
        /* The runs of this task and configuration, in seed order. */
        size_t n = 0;
        for (size_t i = 0; i < sw->n_runs; i++)
            n += sw->runs[i].task == c->task && sw->runs[i].config == k;
        fprintf(f, "%zu runs\n", n);
        for (size_t i = 0; i < sw->n_runs; i++)
            if (sw->runs[i].task == c->task && sw->runs[i].config == k)
                write_run(f, &sw->runs[i], &c->results[i]);
        fprintf(f, "%zu progress properties\n", count(progress_props));
        for (size_t p = 0; progress_props[p]; p++)
            fprintf(f, "%s\n", progress_props[p]);
        fprintf(f, "%zu runs\n", n);
        for (size_t i = 0; i < sw->n_runs; i++)
            if (sw->runs[i].task == c->task && sw->runs[i].config == k)
                write_progress(f, c->dir, &sw->runs[i]);
        fprintf(f, ".\n");
    }
}

am_status am_sweep_write_ompl(const am_sweep *sw, const char *dir, am_error *err)
{
    am_sweep_result *results = calloc(sw->n_runs ? sw->n_runs : 1, sizeof *results);
    if (!results)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    am_status st = AM_OK;
    for (size_t i = 0; st == AM_OK && i < sw->n_runs; i++)
        st = am_sweep_read(sw, i, dir, &results[i], err);
    char path[4096];
    snprintf(path, sizeof path, "%s/ompl", dir);
    if (st == AM_OK)
        st = am_sweep_mkdirs(path, err);
    for (size_t k = 0; st == AM_OK && k < sw->n_tasks; k++) {
        log_ctx c = {sw, dir, k, results};
        snprintf(path, sizeof path, "%s/ompl/%s.log", dir, sw->task_names[k]);
        st = am_write_atomic(path, "OMPL benchmark log", write_log, &c, err);
    }
    free(results);
    return st;
}
