/* A sweep's summary tables (sweep.h): per task and planner configuration,
 * how many runs reached the goal and the distributions of their figures, as
 * text, Markdown and TSV; and every run's figures, one TSV row each. A run
 * that did not reach the goal counts as "inf" in the time and effort to it. */
#include "sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "tree.h"

typedef struct stats {
    double med, p90, min, max;
} stats;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median (the mean of the middle two, inf if either is), 90th percentile
 * by nearest rank, min, max; NAN for an empty set. */
static stats stats_of(double *v, size_t n)
{
    stats s = {NAN, NAN, NAN, NAN};
    if (!n)
        return s;
    qsort(v, n, sizeof *v, cmp_double);
    s.med = n % 2 ? v[n / 2] : (isinf(v[n / 2 - 1]) || isinf(v[n / 2])) ? INFINITY
                                                                        : (v[n / 2 - 1] + v[n / 2]) / 2;
    size_t k = (size_t)ceil(0.9 * (double)n);
    s.p90 = v[(k < 1 ? 1 : k) - 1];
    s.min = v[0];
    s.max = v[n - 1];
    return s;
}

/* The figures of one group of runs (a task and a configuration). */
typedef struct group {
    size_t runs, reached;
    stats goal_s, goal_gen, goal_evals, wall, length, evals, torque, rss;
} group;

enum { F_GOAL_S, F_GOAL_GEN, F_GOAL_EVALS, F_WALL, F_LENGTH, F_EVALS, F_TORQUE, F_RSS, F_N };

static group group_of(const am_sweep *sw, const am_sweep_result *res, size_t task, size_t config,
                      double *scratch)
{
    group g = {0};
    double *col[F_N];
    for (int k = 0; k < F_N; k++)
        col[k] = scratch + (size_t)k * sw->n_runs;
    for (size_t i = 0; i < sw->n_runs; i++) {
        if (sw->runs[i].task != task || sw->runs[i].config != config)
            continue;
        const am_sweep_result *r = &res[i];
        size_t n = g.runs++;
        g.reached += (size_t)r->reached;
        col[F_GOAL_S][n] = r->reached ? r->goal_wall_s : INFINITY;
        col[F_GOAL_GEN][n] = r->reached ? (double)r->goal_generation : INFINITY;
        col[F_GOAL_EVALS][n] = r->reached ? (double)r->goal_evaluations : INFINITY;
        col[F_WALL][n] = r->wall_s;
        col[F_LENGTH][n] = (double)r->length;
        col[F_EVALS][n] = (double)r->evaluations;
        col[F_TORQUE][n] = r->peak_torque;
        col[F_RSS][n] = (double)r->peak_rss_kib;
    }
    stats *out[F_N] = {&g.goal_s, &g.goal_gen, &g.goal_evals, &g.wall,
                       &g.length, &g.evals,    &g.torque,     &g.rss};
    for (int k = 0; k < F_N; k++)
        *out[k] = stats_of(col[k], g.runs);
    return g;
}

static void num(FILE *f, double v, int digits)
{
    if (isnan(v))
        fputs("-", f);
    else if (isinf(v))
        fputs("inf", f);
    else
        fprintf(f, "%.*f", digits, v);
}

typedef struct table_ctx {
    const am_sweep *sw;
    const am_sweep_result *res;
    group *groups; /* n_tasks x n_configs */
    int kind;      /* 0 text, 1 Markdown, 2 summary TSV, 3 per-run TSV */
} table_ctx;

static const char *const columns[] = {
    "task", "planner", "reached", "time to goal median / p90 (s)",
    "evaluations to goal median", "plan length median (min..max)",
    "peak torque median (N*m)", "run median (s)", NULL};

static void row_cells(char cells[8][96], const char *task, const char *label, const group *g)
{
    FILE *f;
    snprintf(cells[0], 96, "%s", task);
    snprintf(cells[1], 96, "%s", label);
    snprintf(cells[2], 96, "%zu of %zu", g->reached, g->runs);
    f = fmemopen(cells[3], 96, "w");
    num(f, g->goal_s.med, 2), fputs(" / ", f), num(f, g->goal_s.p90, 2);
    fclose(f);
    f = fmemopen(cells[4], 96, "w");
    num(f, g->goal_evals.med, 0);
    fclose(f);
    f = fmemopen(cells[5], 96, "w");
    num(f, g->length.med, 0), fputs(" (", f), num(f, g->length.min, 0), fputs("..", f);
    num(f, g->length.max, 0), fputs(")", f);
    fclose(f);
    f = fmemopen(cells[6], 96, "w");
    num(f, g->torque.med, 3);
    fclose(f);
    f = fmemopen(cells[7], 96, "w");
    num(f, g->wall.med, 2);
    fclose(f);
}

static void write_summary(FILE *f, const table_ctx *c)
{
    const am_sweep *sw = c->sw;
    size_t n_rows = 0;
    char(*cells)[8][96] = calloc(sw->n_tasks * sw->n_configs + 1, sizeof *cells);
    if (!cells)
        return; /* the write fails with it: ferror is not set, but the table is short */
    size_t width[8] = {0};
    for (int k = 0; k < 8; k++) {
        snprintf(cells[0][k], 96, "%s", columns[k]);
        width[k] = strlen(columns[k]);
    }
    for (size_t t = 0; t < sw->n_tasks; t++)
        for (size_t k = 0; k < sw->n_configs; k++) {
            if (!sw->configs[k].on_task[t])
                continue;
            size_t r = 1 + n_rows++;
            row_cells(cells[r], sw->task_names[t], sw->configs[k].label,
                      &c->groups[t * sw->n_configs + k]);
            for (int j = 0; j < 8; j++)
                if (strlen(cells[r][j]) > width[j])
                    width[j] = strlen(cells[r][j]);
        }
    for (size_t r = 0; r <= n_rows; r++) {
        for (int j = 0; j < 8; j++) {
            if (c->kind == 1)
                fprintf(f, "| %s ", cells[r][j]);
            else
                fprintf(f, "%s%-*s", j ? "  " : "", j == 7 ? 0 : (int)width[j], cells[r][j]);
        }
        fputs(c->kind == 1 ? "|\n" : "\n", f);
        if (r == 0 && c->kind == 1)
            fputs("| --- | --- | --- | --- | --- | --- | --- | --- |\n", f);
    }
    free(cells);
}

/* The summary as TSV, every statistic: what scripts (make bench) read. */
static void write_summary_tsv(FILE *f, const table_ctx *c)
{
    const am_sweep *sw = c->sw;
    fputs("task\tconfig\truns\treached", f);
    static const char *const names[F_N] = {"goal_s", "goal_generation", "goal_evaluations",
                                           "wall_s", "length", "evaluations", "peak_torque",
                                           "peak_rss_kib"};
    for (int k = 0; k < F_N; k++)
        fprintf(f, "\t%s_median\t%s_p90\t%s_min\t%s_max", names[k], names[k], names[k], names[k]);
    fputc('\n', f);
    for (size_t t = 0; t < sw->n_tasks; t++)
        for (size_t k = 0; k < sw->n_configs; k++) {
            const group *g = &c->groups[t * sw->n_configs + k];
            if (!sw->configs[k].on_task[t])
                continue;
            fprintf(f, "%s\t%s\t%zu\t%zu", sw->task_names[t], sw->configs[k].label, g->runs,
                    g->reached);
            const stats *s[F_N] = {&g->goal_s, &g->goal_gen, &g->goal_evals, &g->wall,
                                   &g->length, &g->evals,    &g->torque,     &g->rss};
            for (int j = 0; j < F_N; j++) {
                double v[4] = {s[j]->med, s[j]->p90, s[j]->min, s[j]->max};
                for (int q = 0; q < 4; q++) {
                    fputc('\t', f);
                    num(f, v[q], 6);
                }
            }
            fputc('\n', f);
        }
}

static void write_runs_tsv(FILE *f, const table_ctx *c)
{
    const am_sweep *sw = c->sw;
    fputs("name\ttask\tconfig\tseed\texit\treached\tlength\tfitness\tpeak_torque\tpower\t"
          "evaluations\tgenerations\tgoal_generation\tgoal_evaluations\tstates\tstages_reached\t"
          "stages\twall_s\tgoal_wall_s\tpeak_rss_kib\n",
          f);
    for (size_t i = 0; i < sw->n_runs; i++) {
        const am_sweep_run *run = &sw->runs[i];
        const am_sweep_result *r = &c->res[i];
        fprintf(f, "%s\t%s\t%s\t%llu\t%d\t%d\t%ld\t%.9g\t%.9g\t%.9g\t%llu\t%llu\t%llu\t%llu\t%ld\t"
                   "%ld\t%ld\t%.6f\t%.6f\t%ld\n",
                run->name, sw->task_names[run->task], sw->configs[run->config].label,
                (unsigned long long)run->seed, r->exit_code, r->reached, r->length, r->fitness,
                r->peak_torque, r->power, (unsigned long long)r->evaluations,
                (unsigned long long)r->generations, (unsigned long long)r->goal_generation,
                (unsigned long long)r->goal_evaluations, r->states, r->stages_reached, r->stages,
                r->wall_s, r->goal_wall_s,
                r->peak_rss_kib);
    }
}

static void body(FILE *f, void *ctx)
{
    const table_ctx *c = ctx;
    if (c->kind == 2)
        write_summary_tsv(f, c);
    else if (c->kind == 3)
        write_runs_tsv(f, c);
    else
        write_summary(f, c);
}

am_status am_sweep_write_tables(const am_sweep *sw, const char *dir, FILE *out, am_error *err)
{
    size_t n_groups = sw->n_tasks * sw->n_configs;
    am_sweep_result *res = calloc(sw->n_runs ? sw->n_runs : 1, sizeof *res);
    group *groups = calloc(n_groups ? n_groups : 1, sizeof *groups);
    double *scratch = calloc((size_t)F_N * (sw->n_runs ? sw->n_runs : 1), sizeof *scratch);
    am_status st = res && groups && scratch ? AM_OK : am_fail(err, AM_ERR_NOMEM, "out of memory");
    for (size_t i = 0; st == AM_OK && i < sw->n_runs; i++)
        st = am_sweep_read(sw, i, dir, &res[i], err);
    for (size_t t = 0; st == AM_OK && t < sw->n_tasks; t++)
        for (size_t k = 0; k < sw->n_configs; k++)
            groups[t * sw->n_configs + k] = group_of(sw, res, t, k, scratch);
    static const char *const files[] = {"summary.txt", "summary.md", "summary.tsv", "results.tsv"};
    for (int kind = 0; st == AM_OK && kind < 4; kind++) {
        table_ctx c = {sw, res, groups, kind};
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, files[kind]);
        st = am_write_atomic(path, "sweep table", body, &c, err);
        if (st == AM_OK && kind == 0 && out)
            body(out, &c);
    }
    free(scratch);
    free(groups);
    free(res);
    return st;
}
