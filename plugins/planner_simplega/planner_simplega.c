/* The planner plugin "simplega": a generic genetic algorithm, set up the way a
 * user of a GA library would set one up for this problem, as the baseline
 * `make bench` compares planner_ga with. Chromosomes are arrays of modules
 * drawn uniformly from the whole (task-filtered) inventory; one-point
 * crossover at a uniform random cut in each parent; roulette-wheel selection;
 * per-gene mutation; elitism. It never asks the configuration filters, never
 * grows feasible tails, restarts or polishes. See README.md. */
#include <amplan/planner.h>
#include <amplan/sdk/plugin_util.h>

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The same self-contained PRNG as planner_ga (header-only, no state of its
 * own): both planners draw identical streams for a seed. */
#include "../planner_ga/ga_rng.h"

enum {
    P_POPULATION,
    P_GENERATIONS,
    P_EVALUATIONS,
    P_LENGTH,
    P_MAX_LENGTH,
    P_CROSSOVER,
    P_MUTATION,
    P_ELITE,
    SGA_N_PARAMS
};

static const am_param_spec sga_params[SGA_N_PARAMS] = {
    {"population", AM_PARAM_INT, 100, NULL, 2, 100000, "", "plans in each generation"},
    {"generations", AM_PARAM_INT, 2000, NULL, 1, 1e9, "",
     "most generations evaluated, the initial population being the first"},
    {"evaluations", AM_PARAM_INT, 0, NULL, 0, 1e15, "",
     "stop once the core has counted this many plan evaluations (0: no limit)"},
    {"length", AM_PARAM_INT, 60, NULL, 1, 100000, "",
     "modules in each initial plan, drawn uniformly from the inventory"},
    {"max_length", AM_PARAM_INT, 300, NULL, 1, 100000, "",
     "most modules in a plan; longer children are truncated"},
    {"crossover", AM_PARAM_REAL, 0.9, NULL, 0, 1, "",
     "probability that a child is a one-point crossover of two parents (else a copy of "
     "the first)"},
    {"mutation", AM_PARAM_REAL, 0.01, NULL, 0, 1, "",
     "probability that each module of a child is replaced by another, uniformly drawn"},
    {"elite", AM_PARAM_INT, 1, NULL, 0, 99999, "",
     "best plans copied unchanged into the next generation (less than population)"},
};

typedef struct sga_config {
    size_t population, generations, length, max_length, elite;
    uint64_t evaluations;
    double crossover, mutation;
} sga_config;

static const am_planner_def sga_def;

static am_status sga_create(const am_host *host, const am_params *params, void **out,
                            am_error *err)
{
    (void)host;
    *out = NULL;
    double v[SGA_N_PARAMS] = {0};
    am_status st = am_sdk_read_params(&sga_def.header, params, v, err);
    if (st != AM_OK)
        return st;
    sga_config c;
    c.population = (size_t)v[P_POPULATION];
    c.generations = (size_t)v[P_GENERATIONS];
    c.evaluations = (uint64_t)v[P_EVALUATIONS];
    c.length = (size_t)v[P_LENGTH];
    c.max_length = (size_t)v[P_MAX_LENGTH];
    c.crossover = v[P_CROSSOVER];
    c.mutation = v[P_MUTATION];
    c.elite = (size_t)v[P_ELITE];
    if (c.population < 2 || c.generations < 1 || c.length < 1 || c.max_length < 1)
        return am_sdk_fail(err, AM_ERR_INPUT, "planner simplega: population must be at least 2, "
                            "generations, length and max_length at least 1");
    if (c.elite >= c.population)
        return am_sdk_fail(err, AM_ERR_INPUT,
                            "planner simplega: elite (%zu) must be less than population (%zu)",
                            c.elite, c.population);
    if (!(c.crossover >= 0 && c.crossover <= 1 && c.mutation >= 0 && c.mutation <= 1))
        return am_sdk_fail(err, AM_ERR_INPUT,
                            "planner simplega: crossover and mutation must be in [0, 1]");
    if (c.length > c.max_length)
        c.length = c.max_length;
    if ((st = am_sdk_new(sizeof c, out, err, "planner simplega")) == AM_OK)
        *(sga_config *)*out = c;
    return st;
}

/* Both generations' chromosomes and their results; freed by sga_work_free. */
typedef struct sga_work {
    size_t pop_n, max_len;
    uint32_t *genes;              /* 2 * pop_n * max_len */
    uint32_t **m, **m_next;       /* each plan's genes */
    size_t *len, *len_next;
    am_eval *eval;
    double *cum;                  /* roulette: cumulative weights */
    size_t *order;                /* plans, best first */
    uint32_t *best;
    size_t best_len;
    am_eval best_eval;
    int has_best;
} sga_work;

static void sga_work_free(sga_work *w)
{
    free(w->genes);
    free(w->m);
    free(w->m_next);
    free(w->len);
    free(w->len_next);
    free(w->eval);
    free(w->cum);
    free(w->order);
    free(w->best);
}

static int sga_work_alloc(sga_work *w, size_t pop_n, size_t max_len)
{
    memset(w, 0, sizeof *w);
    w->pop_n = pop_n;
    w->max_len = max_len;
    if (max_len > SIZE_MAX / sizeof(uint32_t) / 2 / pop_n)
        return 0;
    w->genes = malloc(2 * pop_n * max_len * sizeof *w->genes);
    w->m = malloc(pop_n * sizeof *w->m);
    w->m_next = malloc(pop_n * sizeof *w->m_next);
    w->len = calloc(pop_n, sizeof *w->len);
    w->len_next = calloc(pop_n, sizeof *w->len_next);
    w->eval = calloc(pop_n, sizeof *w->eval);
    w->cum = calloc(pop_n, sizeof *w->cum);
    w->order = calloc(pop_n, sizeof *w->order);
    w->best = malloc(max_len * sizeof *w->best);
    if (!w->genes || !w->m || !w->m_next || !w->len || !w->len_next || !w->eval || !w->cum ||
        !w->order || !w->best)
        return 0;
    for (size_t i = 0; i < pop_n; i++) {
        w->m[i] = w->genes + i * max_len;
        w->m_next[i] = w->genes + (pop_n + i) * max_len;
    }
    return 1;
}

/* Better: reaches the goal, then higher fitness (NaN lowest). */
static int sga_better(const am_eval *a, const am_eval *b)
{
    if (a->reached != b->reached)
        return a->reached > b->reached;
    if (isnan(b->fitness))
        return !isnan(a->fitness);
    return a->fitness > b->fitness;
}

/* Sort the plans best first; ties keep index order, so runs repeat. */
static void sga_rank(sga_work *w)
{
    for (size_t i = 0; i < w->pop_n; i++) {
        size_t k = i, x = i;
        while (k > 0 && sga_better(&w->eval[x], &w->eval[w->order[k - 1]])) {
            w->order[k] = w->order[k - 1];
            k--;
        }
        w->order[k] = x;
    }
}

/* Roulette wheel on the fitness shifted by the generation's minimum (so
 * weights are non-negative, as the wheel needs); a non-finite fitness
 * weighs nothing; all weights equal, every plan is equally likely. */
static void sga_wheel(sga_work *w)
{
    double lo = INFINITY;
    for (size_t i = 0; i < w->pop_n; i++)
        if (isfinite(w->eval[i].fitness) && w->eval[i].fitness < lo)
            lo = w->eval[i].fitness;
    double sum = 0;
    for (size_t i = 0; i < w->pop_n; i++) {
        double f = w->eval[i].fitness;
        sum += isfinite(f) ? f - lo + 1e-12 : 0;
        w->cum[i] = sum;
    }
}

static size_t sga_spin(const sga_work *w, ga_rng *rng)
{
    double total = w->cum[w->pop_n - 1];
    if (!(total > 0))
        return (size_t)ga_rng_below(rng, w->pop_n);
    double x = ga_rng_unit(rng) * total;
    size_t lo = 0, hi = w->pop_n - 1;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (w->cum[mid] > x)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

static am_status sga_evaluate(sga_work *w, const am_search_api *api, am_search *s,
                              am_error *err)
{
    am_status st = api->evaluate(s, w->pop_n, (const uint32_t *const *)w->m, w->len, w->eval,
                                 err);
    if (st != AM_OK)
        return st;
    sga_rank(w);
    size_t b = w->order[0];
    if (!w->has_best || sga_better(&w->eval[b], &w->best_eval)) {
        /* Nothing after the failing or goal-reaching entry was simulated. */
        w->best_len = w->eval[b].used ? w->eval[b].used : w->len[b];
        memcpy(w->best, w->m[b], w->best_len * sizeof *w->best);
        w->best_eval = w->eval[b];
        w->has_best = 1;
    }
    return AM_OK;
}

static void sga_report(const sga_work *w, const am_search_api *api, am_search *s,
                       uint64_t gen)
{
    double sum = 0, worst = INFINITY;
    for (size_t i = 0; i < w->pop_n; i++) {
        sum += w->eval[i].fitness;
        if (w->eval[i].fitness < worst)
            worst = w->eval[i].fitness;
    }
    am_progress_report r = {gen,         w->best_eval.fitness, sum / (double)w->pop_n, worst,
                            w->best,     w->best_len,          w->best_eval};
    api->report(s, &r);
}

/* One child: elite copy, one-point crossover or copy, then per-gene mutation. */
static void sga_child(const sga_config *c, sga_work *w, ga_rng *rng, size_t n_modules,
                      uint32_t *out, size_t *out_len)
{
    size_t a = sga_spin(w, rng), len;
    if (ga_rng_unit(rng) < c->crossover) {
        size_t b = sga_spin(w, rng);
        size_t c1 = (size_t)ga_rng_range(rng, 0, w->len[a]);
        size_t c2 = (size_t)ga_rng_range(rng, 0, w->len[b]);
        len = c1;
        memcpy(out, w->m[a], c1 * sizeof *out);
        for (size_t i = c2; i < w->len[b] && len < c->max_length; i++)
            out[len++] = w->m[b][i];
    } else {
        len = w->len[a];
        memcpy(out, w->m[a], len * sizeof *out);
    }
    if (len == 0)
        out[len++] = (uint32_t)ga_rng_below(rng, n_modules);
    if (n_modules > 1)
        for (size_t i = 0; i < len; i++)
            if (ga_rng_unit(rng) < c->mutation) {
                uint32_t m = (uint32_t)ga_rng_below(rng, n_modules - 1);
                out[i] = m >= out[i] ? m + 1 : m;
            }
    *out_len = len;
}

static am_status sga_run(void *inst, const am_search_api *api, am_search *s, uint32_t *plan,
                         size_t cap, size_t *length, am_error *err)
{
    const sga_config *c = inst;
    *length = 0;
    size_t n_modules = api->n_modules(s);
    if (n_modules == 0)
        return am_sdk_fail(err, AM_NO_PLAN, "no plan: the inventory is empty");
    sga_config cc = *c;
    if (cc.max_length > cap)
        cc.max_length = cap;
    if (cc.length > cc.max_length)
        cc.length = cc.max_length;
    sga_work w;
    if (!sga_work_alloc(&w, cc.population, cc.max_length)) {
        sga_work_free(&w);
        return am_sdk_fail(err, AM_ERR_NOMEM, "planner simplega: out of memory");
    }
    ga_rng rng;
    ga_rng_seed(&rng, api->seed(s));
    for (size_t i = 0; i < w.pop_n; i++) {
        w.len[i] = cc.length;
        for (size_t k = 0; k < cc.length; k++)
            w.m[i][k] = (uint32_t)ga_rng_below(&rng, n_modules);
    }
    am_status st;
    uint64_t gen = 1;
    const char *why = "generations";
    for (;; gen++) {
        if ((st = sga_evaluate(&w, api, s, err)) != AM_OK)
            goto out;
        sga_report(&w, api, s, gen);
        /* A user wants a plan: the first that reaches the goal ends the run. */
        if (w.best_eval.reached)
            break;
        if (gen >= cc.generations)
            break;
        if (cc.evaluations && api->evaluations(s) >= cc.evaluations) {
            why = "evaluations";
            break;
        }
        if (api->should_stop(s)) {
            why = "stop";
            break;
        }
        sga_wheel(&w);
        for (size_t i = 0; i < w.pop_n; i++) {
            if (i < cc.elite) {
                size_t e = w.order[i];
                w.len_next[i] = w.len[e];
                memcpy(w.m_next[i], w.m[e], w.len[e] * sizeof **w.m);
            } else {
                sga_child(&cc, &w, &rng, n_modules, w.m_next[i], &w.len_next[i]);
            }
        }
        uint32_t **tm = w.m;
        w.m = w.m_next;
        w.m_next = tm;
        size_t *tl = w.len;
        w.len = w.len_next;
        w.len_next = tl;
    }
    st = w.best_eval.reached ? AM_OK : AM_NO_PLAN;
    if (st == AM_NO_PLAN) {
        unsigned long long e = (unsigned long long)api->evaluations(s);
        if (why[0] == 'g')
            am_sdk_fail(err, AM_NO_PLAN, "no plan reaches the goal after %llu generations (%llu "
                         "evaluations)", (unsigned long long)gen, e);
        else if (why[0] == 'e')
            am_sdk_fail(err, AM_NO_PLAN, "no plan reaches the goal within the evaluation budget "
                         "(%llu evaluations, %llu generations)", e, (unsigned long long)gen);
        else
            am_sdk_fail(err, AM_NO_PLAN, "stopped after %llu generations (time limit or signal); "
                         "the best plan does not reach the goal", (unsigned long long)gen);
    }
out:
    if (w.has_best) {
        *length = w.best_len < cap ? w.best_len : cap;
        memcpy(plan, w.best, *length * sizeof *plan);
    }
    sga_work_free(&w);
    return st;
}

/* caps 0: a baseline, no checkpoints */
AM_SDK_PLANNER(sga_def, "simplega", "0.1.0",
               "generic GA baseline: one-point crossover at uniform cuts, roulette selection, "
               "per-gene mutation, no configuration filters",
               sga_params, SGA_N_PARAMS, sga_create, sga_run, 0)
