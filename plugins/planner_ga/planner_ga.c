/* The planner plugin "ga": the paper's genetic algorithm (section 2.2).
 * Plans grow module by module from the start state, are scored by the core's
 * evaluator (one batch per generation), mate by fitness-proportional
 * selection and tail crossover near their failure points, and mutate at a
 * low rate; the best plans survive unchanged. See README.md. */
#include <amplan/planner.h>

#include <inttypes.h>
#include <stdarg.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ga_blob.h"
#include "ga_extend.h"
#include "ga_restore.h"
#include "ga_fail.h"
#include "ga_ops.h"
#include "ga_rng.h"

enum {
    P_POPULATION,
    P_GENERATIONS,
    P_EVALUATIONS,
    P_MAX_LENGTH,
    P_INIT_LENGTH,
    P_INIT_TRIES,
    P_ELITE,
    P_MUTATION,
    P_WINDOW,
    P_P_ANYWHERE,
    P_PATIENCE,
    P_P_GROW,
    P_GROW_LENGTH,
    P_RESTART,
    P_DELETION,
    P_POLISH,
    P_FLOORS,
    P_EXTEND_AFTER,
    P_EXTEND_BUDGET,
    P_EXTEND_WEIGHT,
    P_MEMETIC,
    GA_N_PARAMS
};

/* Counts are dimensionless (plugin.h: unit ""); the help says what is
 * counted. */
static const am_param_spec ga_params[GA_N_PARAMS] = {
    {"population", AM_PARAM_INT, 100, NULL, 2, 100000, "", "plans in each generation"},
    {"generations", AM_PARAM_INT, 2000, NULL, 1, 1e9, "",
     "most generations evaluated, the initial population being the first"},
    {"evaluations", AM_PARAM_INT, 0, NULL, 0, 1e15, "",
     "stop once the core has counted this many plan evaluations (0: no limit)"},
    {"max_length", AM_PARAM_INT, 0, NULL, 0, 100000, "",
     "most modules in a plan, longer children being truncated (0: as many as the core's "
     "plan buffer holds, so taller tasks never run into a cap)"},
    {"init_length", AM_PARAM_INT, 60, NULL, 1, 100000, "",
     "initial plans aim for a length drawn in [1, init_length] modules (at most max_length)"},
    {"init_tries", AM_PARAM_INT, 8, NULL, 1, 1000, "",
     "admitted modules tried at each position of an initial plan before it stops growing"},
    {"elite", AM_PARAM_INT, 2, NULL, 0, 99999, "",
     "best plans copied unchanged into the next generation (less than population)"},
    {"mutation", AM_PARAM_REAL, 0.05, NULL, 0, 1, "",
     "share of each generation's new plans that get one module replaced"},
    {"window", AM_PARAM_INT, 3, NULL, 1, 1000, "",
     "crossover cuts fall within this many modules before (and for the second parent "
     "after) a plan's failure point"},
    {"p_anywhere", AM_PARAM_REAL, 0.1, NULL, 0, 1, "",
     "probability that a crossover cuts anywhere in both plans instead of near the "
     "failure points"},
    {"patience", AM_PARAM_INT, 20, NULL, 1, 1e9, "",
     "once the best plan reaches the goal, stop after this many generations without a "
     "better one"},
    {"p_grow", AM_PARAM_REAL, 0.5, NULL, 0, 1, "",
     "probability that a child keeps its first parent's head up to the cut and grows a "
     "new tail by a feasible random walk, instead of taking the second parent's tail"},
    {"grow_length", AM_PARAM_INT, 24, NULL, 1, 100000, "",
     "a grown tail has 1..grow_length modules"},
    {"restart", AM_PARAM_INT, 50, NULL, 0, 1e9, "",
     "while no plan reaches the goal, replace every plan but the elite with new initial "
     "plans after this many generations without a better one (0: never)"},
    {"deletion", AM_PARAM_REAL, 0.0, NULL, 0, 1, "",
     "share of each generation's new plans that lose one module at a random position"},
    {"polish", AM_PARAM_BOOL, 1, NULL, 0, 1, "",
     "once the search stops with a plan that reaches the goal, drop single modules while "
     "that keeps the goal and raises the fitness (hill climbing on deletions)"},
    {"floors", AM_PARAM_BOOL, 1, NULL, 0, 1, "",
     "once the best plan reaches a sub-goal, its prefix to the sub-goal becomes a floor: "
     "every plan starts with it and only the tails after it evolve"},
    {"extend_after", AM_PARAM_INT, 5, NULL, 0, 1e9, "",
     "while no plan reaches the goal, after this many generations without a better plan "
     "run the extension search from where the best plan stops (0: never)"},
    {"extend_budget", AM_PARAM_INT, 4000, NULL, 1, 1e8, "",
     "states the first extension search at a stage expands; doubled after each one that "
     "brings no better plan, up to 64 times"},
    {"extend_weight", AM_PARAM_REAL, 3, NULL, 1, 100, "",
     "the extension search's heuristic weight w: it expands states by g + w*h"},
    {"memetic", AM_PARAM_BOOL, 1, NULL, 0, 1, "",
     "when the best plan first reaches the goal, the core's plan simplifier shortens it and "
     "the shorter plan takes its place in the population"},
};

typedef struct ga_config {
    size_t population, generations, max_length, init_length, init_tries, elite, window;
    uint64_t evaluations, patience;
    double mutation, p_anywhere, p_grow;
    size_t grow_length;
    uint64_t restart;
    double deletion;
    int polish;
    int floors;
    uint64_t extend_after;
    size_t extend_budget;
    double extend_weight;
    int memetic;
} ga_config;

typedef struct planner_ga {
    ga_config cfg;
} planner_ga;

/* One chromosome and, once evaluated, its result. */
typedef struct ga_plan {
    uint32_t *m;
    size_t len;
    am_eval eval;
} ga_plan;

/* The extension search's budget doubles at most this many times a stage. */
#define GA_EXTEND_DOUBLINGS 6

typedef struct ga_rank {
    double f;
    size_t i;
} ga_rank;

/* Everything one run allocates; freed by ga_work_free. */
typedef struct ga_work {
    size_t pop_n, max_len, n_modules;
    uint32_t *genes;      /* 2 * pop_n * max_len: both generations' plans */
    ga_plan *pop, *next;  /* the current generation and the one being bred */
    const uint32_t **ptrs;
    uint32_t **mut_plans;
    size_t *lens;
    am_eval *evals;
    ga_rank *rank;
    double *fit, *cum;
    uint32_t *best;
    size_t best_len;
    am_eval best_eval;
    int has_best;
    void *state, *state_next;
    uint32_t *admitted;
    /* Sub-goal floor: floor[0..floor_len) starts every plan once the best
     * plan has reached floor_stage stages (0: no floor yet). */
    uint32_t *floor;
    size_t floor_len;
    uint64_t floor_stage;
    uint32_t *ext; /* the extension search's result, max_len entries */
    /* A generation's growth requests (ABI 1.6): which child each is, and
     * the lengths grown. */
    am_grow_request *grow_req;
    size_t *grow_k, *grow_len;
} ga_work;

static am_status ga_create(const am_host *host, const am_params *params, void **out,
                           am_error *err)
{
    (void)host;
    *out = NULL;
    if (!params || params->count < GA_N_PARAMS)
        return ga_fail(err, AM_ERR_PLUGIN, "planner ga expects %d parameters, got %zu",
                       GA_N_PARAMS, params ? params->count : (size_t)0);
    const am_param_value *v = params->value;
    ga_config c;
    c.population = (size_t)v[P_POPULATION].num;
    c.generations = (size_t)v[P_GENERATIONS].num;
    c.evaluations = (uint64_t)v[P_EVALUATIONS].num;
    c.max_length = (size_t)v[P_MAX_LENGTH].num;
    c.init_length = (size_t)v[P_INIT_LENGTH].num;
    c.init_tries = (size_t)v[P_INIT_TRIES].num;
    c.elite = (size_t)v[P_ELITE].num;
    c.mutation = v[P_MUTATION].num;
    c.window = (size_t)v[P_WINDOW].num;
    c.p_anywhere = v[P_P_ANYWHERE].num;
    c.patience = (uint64_t)v[P_PATIENCE].num;
    c.p_grow = v[P_P_GROW].num;
    c.grow_length = (size_t)v[P_GROW_LENGTH].num;
    c.restart = (uint64_t)v[P_RESTART].num;
    c.deletion = v[P_DELETION].num;
    c.polish = v[P_POLISH].num != 0;
    c.floors = v[P_FLOORS].num != 0;
    c.extend_after = (uint64_t)v[P_EXTEND_AFTER].num;
    c.extend_budget = (size_t)v[P_EXTEND_BUDGET].num;
    c.extend_weight = v[P_EXTEND_WEIGHT].num;
    c.memetic = v[P_MEMETIC].num != 0;
    if (c.population < 2)
        return ga_fail(err, AM_ERR_INPUT, "planner ga: population must be at least 2, got %zu",
                       c.population);
    if (c.elite >= c.population)
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: elite (%zu) must be less than population (%zu)", c.elite,
                       c.population);
    if (c.init_tries < 1 || c.window < 1 || c.generations < 1 || c.patience < 1)
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: init_tries, window, generations and patience must be at "
                       "least 1");
    if (!(c.mutation >= 0 && c.mutation <= 1 && c.p_anywhere >= 0 && c.p_anywhere <= 1))
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: mutation and p_anywhere must be in [0, 1]");
    planner_ga *g = calloc(1, sizeof *g);
    if (!g)
        return ga_fail(err, AM_ERR_NOMEM, "planner ga: out of memory");
    g->cfg = c;
    *out = g;
    return AM_OK;
}

static void ga_destroy(void *inst) { free(inst); }

static void ga_work_free(ga_work *w)
{
    free(w->genes);
    free(w->pop);
    free(w->next);
    free(w->ptrs);
    free(w->mut_plans);
    free(w->lens);
    free(w->evals);
    free(w->rank);
    free(w->fit);
    free(w->cum);
    free(w->best);
    free(w->state);
    free(w->state_next);
    free(w->admitted);
    free(w->floor);
    free(w->ext);
    free(w->grow_req);
    free(w->grow_k);
    free(w->grow_len);
}

static am_status ga_work_alloc(ga_work *w, size_t pop_n, size_t max_len, size_t n_modules,
                               size_t state_size, am_error *err)
{
    memset(w, 0, sizeof *w);
    w->pop_n = pop_n;
    w->max_len = max_len;
    w->n_modules = n_modules;
    if (max_len > SIZE_MAX / sizeof(uint32_t) / 2 / pop_n)
        return ga_fail(err, AM_ERR_NOMEM, "planner ga: %zu plans of %zu modules do not fit in "
                       "memory", pop_n, max_len);
    w->genes = malloc(2 * pop_n * max_len * sizeof *w->genes);
    w->pop = calloc(pop_n, sizeof *w->pop);
    w->next = calloc(pop_n, sizeof *w->next);
    w->ptrs = calloc(pop_n, sizeof *w->ptrs);
    w->mut_plans = calloc(pop_n, sizeof *w->mut_plans);
    w->lens = calloc(pop_n, sizeof *w->lens);
    w->evals = calloc(pop_n, sizeof *w->evals);
    w->rank = calloc(pop_n, sizeof *w->rank);
    w->fit = calloc(pop_n, sizeof *w->fit);
    w->cum = calloc(pop_n, sizeof *w->cum);
    w->best = calloc(max_len, sizeof *w->best);
    /* calloc(0) may return NULL; a state is at least one byte here. */
    w->state = calloc(state_size ? state_size : 1, 1);
    w->state_next = calloc(state_size ? state_size : 1, 1);
    w->admitted = calloc(n_modules, sizeof *w->admitted);
    w->floor = calloc(max_len, sizeof *w->floor);
    w->ext = calloc(max_len, sizeof *w->ext);
    w->grow_req = calloc(pop_n, sizeof *w->grow_req);
    w->grow_k = calloc(pop_n, sizeof *w->grow_k);
    w->grow_len = calloc(pop_n, sizeof *w->grow_len);
    if (!w->genes || !w->pop || !w->next || !w->ptrs || !w->mut_plans || !w->lens ||
        !w->evals || !w->rank || !w->fit || !w->cum || !w->best || !w->state ||
        !w->state_next || !w->admitted || !w->floor || !w->ext || !w->grow_req || !w->grow_k ||
        !w->grow_len) {
        ga_work_free(w);
        return ga_fail(err, AM_ERR_NOMEM, "planner ga: out of memory");
    }
    for (size_t i = 0; i < pop_n; i++) {
        w->pop[i].m = w->genes + i * max_len;
        w->next[i].m = w->genes + (pop_n + i) * max_len;
    }
    return AM_OK;
}

/* Evaluate pop[from, from + n) in one call: the core parallelises the batch
 * and reuses the simulated prefixes. */
static am_status ga_evaluate(ga_work *w, const am_search_api *api, am_search *s, size_t from,
                             size_t n, am_error *err)
{
    if (n == 0)
        return AM_OK;
    for (size_t i = 0; i < n; i++) {
        w->ptrs[i] = w->pop[from + i].m;
        w->lens[i] = w->pop[from + i].len;
    }
    am_status st = api->evaluate(s, n, w->ptrs, w->lens, w->evals, err);
    if (st != AM_OK)
        return st;
    for (size_t i = 0; i < n; i++) {
        ga_plan *p = &w->pop[from + i];
        p->eval = w->evals[i];
        /* What follows the goal is never simulated: drop it. */
        if (p->eval.reached && p->eval.used >= 1 && p->eval.used < p->len)
            p->len = p->eval.used;
    }
    return AM_OK;
}

/* NaN ranks last so it is never an elite ahead of a real score. */
static double ga_key(double f) { return isnan(f) ? -INFINITY : f; }

static int ga_rank_cmp(const void *pa, const void *pb)
{
    const ga_rank *a = pa, *b = pb;
    if (a->f != b->f)
        return a->f > b->f ? -1 : 1;
    return a->i < b->i ? -1 : a->i > b->i;
}

/* Sort the n plans best first; ties keep their order, so the result is a
 * function of the plans. */
static void ga_rank_pop(ga_work *w, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        w->rank[i].f = ga_key(w->pop[i].eval.fitness);
        w->rank[i].i = i;
    }
    qsort(w->rank, n, sizeof *w->rank, ga_rank_cmp);
}

/* Returns 1 if some plan of the n beats the best so far. */
static int ga_update_best(ga_work *w, size_t n)
{
    int improved = 0;
    for (size_t i = 0; i < n; i++) {
        const ga_plan *p = &w->pop[i];
        if (w->has_best && !ga_better(&p->eval, &w->best_eval))
            continue;
        /* Entries past a failure were never simulated: the plan returned
         * ends at its failing entry, which says why it stops. */
        size_t len = p->eval.used >= 1 && p->eval.used < p->len ? p->eval.used : p->len;
        memcpy(w->best, p->m, len * sizeof *p->m);
        w->best_len = len;
        w->best_eval = p->eval;
        w->has_best = 1;
        improved = 1;
    }
    return improved;
}

static void ga_report(ga_work *w, const am_search_api *api, am_search *s, uint64_t gen,
                      size_t n)
{
    double sum = 0;
    for (size_t i = 0; i < n; i++)
        sum += w->pop[i].eval.fitness;
    const ga_plan *top = &w->pop[w->rank[0].i];
    am_progress_report r;
    memset(&r, 0, sizeof r);
    r.generation = gen;
    r.best = top->eval.fitness;
    r.mean = sum / (double)n;
    r.worst = w->pop[w->rank[n - 1].i].eval.fitness;
    r.best_plan = top->m;
    r.best_length = top->len;
    r.best_eval = top->eval;
    api->report(s, &r);
}

/* Single-module deletions are evaluated this many at a time, so polish
 * needs memory in the plan's length, not its square. */
#define GA_POLISH_CHUNK 64

/* Polish a plan that reaches the goal: evaluate every single-module
 * deletion, keep the best one that still reaches the goal with a higher
 * fitness (the first of equals), and repeat until none does. Each round is
 * reported as a generation after gen. */
static am_status ga_polish(ga_work *w, const am_search_api *api, am_search *s, uint64_t *gen,
                           am_error *err)
{
    size_t cap = w->best_len;
    uint32_t *cand = malloc(GA_POLISH_CHUNK * cap * sizeof *cand + 1);
    uint32_t *pick_plan = malloc(cap * sizeof *pick_plan + 1);
    const uint32_t *ptrs[GA_POLISH_CHUNK];
    size_t lens[GA_POLISH_CHUNK];
    am_eval ev[GA_POLISH_CHUNK];
    am_status st = AM_OK;
    if (!cand || !pick_plan) {
        st = ga_fail(err, AM_ERR_NOMEM, "planner ga: out of memory");
        goto out;
    }
    while (w->best_len >= 2 && !api->should_stop(s)) {
        size_t n = w->best_len, pick_len = 0;
        am_eval pick = {0};
        int found = 0;
        double sum = 0, worst = INFINITY;
        /* A stop (time limit, signal) is honoured between chunks: a round
         * of a long plan is many chunks. */
        for (size_t c0 = 0; c0 < n && !api->should_stop(s); c0 += GA_POLISH_CHUNK) {
            size_t m = n - c0 < GA_POLISH_CHUNK ? n - c0 : GA_POLISH_CHUNK;
            for (size_t j = 0; j < m; j++) {
                size_t i = c0 + j;
                uint32_t *c = cand + j * cap;
                memcpy(c, w->best, i * sizeof *c);
                memcpy(c + i, w->best + i + 1, (n - i - 1) * sizeof *c);
                ptrs[j] = c;
                lens[j] = n - 1;
            }
            if ((st = api->evaluate(s, m, ptrs, lens, ev, err)) != AM_OK)
                goto out;
            for (size_t j = 0; j < m; j++) {
                sum += ev[j].fitness;
                worst = ev[j].fitness < worst ? ev[j].fitness : worst;
                if (ev[j].reached && ev[j].fitness > w->best_eval.fitness &&
                    (!found || ev[j].fitness > pick.fitness)) {
                    found = 1;
                    pick = ev[j];
                    pick_len = pick.used >= 1 && pick.used < lens[j] ? pick.used : lens[j];
                    memcpy(pick_plan, ptrs[j], pick_len * sizeof *pick_plan);
                }
            }
        }
        if (!found)
            break;
        memcpy(w->best, pick_plan, pick_len * sizeof *w->best);
        w->best_len = pick_len;
        w->best_eval = pick;
        am_progress_report r;
        memset(&r, 0, sizeof r);
        r.generation = ++*gen;
        r.best = w->best_eval.fitness;
        r.mean = sum / (double)n;
        r.worst = worst;
        r.best_plan = w->best;
        r.best_length = w->best_len;
        r.best_eval = w->best_eval;
        api->report(s, &r);
    }
out:
    free(cand);
    free(pick_plan);
    return st;
}

/* A plan's evaluation seen from its tail after the floor's f entries. */
static am_eval ga_tail_eval(const am_eval *e, size_t f)
{
    am_eval t = *e;
    t.used = t.used > f ? t.used - f : 0;
    return t;
}

/* Breed the next generation from the n ranked plans of pop: the elite
 * unchanged, the rest children of roulette-selected parents, then mutated.
 * Every plan starts with the floor; the operators see only the tails after
 * it, so the floor is kept. Returns how many elites lead the new
 * generation. */
static am_status ga_breed(ga_work *w, const ga_config *c, ga_rng *rng, size_t n,
                          const am_search_api *api, am_search *s, size_t *n_elite,
                          am_error *err)
{
    size_t elite = c->elite < n ? c->elite : n;
    const size_t f = w->floor_len;
    for (size_t k = 0; k < elite; k++) {
        const ga_plan *src = &w->pop[w->rank[k].i];
        ga_plan *dst = &w->next[k];
        memcpy(dst->m, src->m, src->len * sizeof *src->m);
        dst->len = src->len;
        dst->eval = src->eval;
    }
    for (size_t i = 0; i < n; i++)
        w->fit[i] = w->pop[i].eval.fitness;
    ga_roulette_prepare(w->fit, n, w->cum);
    /* Growth children: requests now, grown in one call on the core's
     * threads after the loop (ABI 1.6); else one by one here. */
    int batch = ga_api_grow(api);
    size_t n_req = 0;
    for (size_t k = elite; k < w->pop_n; k++) {
        const ga_plan *a = &w->pop[ga_roulette_pick(rng, w->cum, n)];
        const ga_plan *b = &w->pop[ga_roulette_pick(rng, w->cum, n)];
        /* Cheap next to simulating the child, and what the tails rely on. */
        if (a->len < f || b->len < f || memcmp(a->m, w->floor, f * sizeof *a->m) != 0 ||
            memcmp(b->m, w->floor, f * sizeof *b->m) != 0)
            return ga_fail(err, AM_ERR_INTERNAL, "planner ga: a plan lost the sub-goal floor");
        const am_eval ea = ga_tail_eval(&a->eval, f), eb = ga_tail_eval(&b->eval, f);
        ga_plan *child = &w->next[k];
        if (ga_rng_unit(rng) < c->p_grow) {
            size_t c1, c2;
            ga_cut_points(rng, a->len - f, &ea, b->len - f, &eb, c->window, c->p_anywhere,
                          &c1, &c2);
            if (batch) {
                w->grow_k[n_req] = k;
                ga_grow_request(rng, a->m, f + c1, c->grow_length, c->init_tries, w->max_len,
                                child->m, &w->grow_req[n_req++]);
            } else {
                ga_init_buffers buf = {w->state, w->state_next, w->admitted};
                am_status st = ga_grow_child(rng, api, s, a->m, f + c1, c->grow_length,
                                             c->init_tries, w->max_len, &buf, child->m,
                                             &child->len, err);
                if (st != AM_OK)
                    return st;
            }
        } else {
            memcpy(child->m, w->floor, f * sizeof *child->m);
            child->len = f + ga_crossover(rng, a->m + f, a->len - f, &ea, b->m + f, b->len - f,
                                          &eb, c->window, c->p_anywhere, w->n_modules,
                                          w->max_len - f, child->m + f);
        }
        memset(&child->eval, 0, sizeof child->eval);
        w->mut_plans[k - elite] = child->m + f;
        w->lens[k - elite] = child->len - f;
    }
    if (n_req) {
        am_status st = ga_grow_batch(rng, api, s, w->grow_req, n_req, w->n_modules, w->grow_len,
                                     err);
        if (st != AM_OK)
            return st;
        for (size_t i = 0; i < n_req; i++)
            w->lens[w->grow_k[i] - elite] = (w->next[w->grow_k[i]].len = w->grow_len[i]) - f;
    }
    ga_mutate(rng, w->mut_plans, w->lens, w->pop_n - elite, c->mutation, w->n_modules);
    ga_delete(rng, w->mut_plans, w->lens, w->pop_n - elite, c->deletion);
    for (size_t k = elite; k < w->pop_n; k++)
        w->next[k].len = f + w->lens[k - elite];
    ga_plan *t = w->pop;
    w->pop = w->next;
    w->next = t;
    *n_elite = elite;
    return AM_OK;
}

/* New plans for pop[from, pop_n): feasible random walks of 1..init_len
 * modules from the start (initial plans and restarts), or once there is a
 * floor, the floor and such a walk after it. Through the core's growth call
 * (ABI 1.6) in one batch, each walk's length and seed drawn in plan order;
 * else one by one (an initial plan as ga_init_plan draws it). */
static am_status ga_refill(ga_work *w, const ga_config *c, ga_rng *rng, size_t from,
                           size_t init_len, const am_search_api *api, am_search *s,
                           am_error *err)
{
    if (ga_api_grow(api)) {
        size_t n = w->pop_n - from;
        for (size_t i = 0; i < n; i++)
            ga_grow_request(rng, w->floor_len ? w->floor : NULL, w->floor_len, init_len,
                            c->init_tries, w->max_len, w->pop[from + i].m, &w->grow_req[i]);
        am_status st = ga_grow_batch(rng, api, s, w->grow_req, n, w->n_modules, w->grow_len,
                                     err);
        for (size_t i = 0; i < n && st == AM_OK; i++)
            w->pop[from + i].len = w->grow_len[i];
        return st;
    }
    ga_init_buffers buf = {w->state, w->state_next, w->admitted};
    for (size_t k = from; k < w->pop_n; k++) {
        ga_plan *p = &w->pop[k];
        am_status st = w->floor_len
                           ? ga_grow_child(rng, api, s, w->floor, w->floor_len, init_len,
                                           c->init_tries, w->max_len, &buf, p->m, &p->len, err)
                           : ga_init_plan(rng, api, s, init_len, c->init_tries, &buf, p->m,
                                          &p->len, err);
        if (st != AM_OK)
            return st;
    }
    return AM_OK;
}

/* The best plan has reached more stages than the floor: its shortest prefix
 * reaching them becomes the floor (found by bisection on evaluations of its
 * prefixes, which the core's cache answers without simulating). The next
 * generation is the best plan and new plans grown from the floor. */
static am_status ga_raise_floor(ga_work *w, const ga_config *c, ga_rng *rng, size_t init_len,
                                const am_search_api *api, am_search *s, size_t *from,
                                am_error *err)
{
    uint64_t want = (uint64_t)w->best_eval.terms.reached;
    size_t lo = w->floor_len + 1, hi = ga_failure_point(w->best_len, &w->best_eval);
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        const uint32_t *plans[1] = {w->best};
        size_t lens[1] = {mid};
        am_eval e;
        am_status st = api->evaluate(s, 1, plans, lens, &e, err);
        if (st != AM_OK)
            return st;
        if ((uint64_t)e.terms.reached >= want)
            hi = mid;
        else
            lo = mid + 1;
    }
    memcpy(w->floor, w->best, hi * sizeof *w->floor);
    w->floor_len = hi;
    w->floor_stage = want;
    ga_plan *top = &w->pop[0];
    memcpy(top->m, w->best, w->best_len * sizeof *top->m);
    top->len = w->best_len;
    top->eval = w->best_eval;
    *from = 1;
    return ga_refill(w, c, rng, 1, init_len, api, s, err);
}

/* The memetic step: the core's simplifier shortens the best plan, which
 * reaches the goal, and the result takes the place of the generation's top
 * plan (pop[rank[0]]), so the elite carries it on. */
static am_status ga_simplify_best(ga_work *w, const am_search_api *api, am_search *s,
                                  am_error *err)
{
    size_t len = w->best_len;
    int changed = 0;
    memcpy(w->ext, w->best, len * sizeof *w->ext);
    am_status st = api->simplify(s, w->ext, &len, w->max_len, &changed, err);
    if (st != AM_OK || !changed)
        return st;
    const uint32_t *plans[1] = {w->ext};
    am_eval e;
    if ((st = api->evaluate(s, 1, plans, &len, &e, err)) != AM_OK)
        return st;
    if (!e.reached || !(e.fitness > w->best_eval.fitness))
        return AM_OK; /* shorter, but not better by the fitness: keep the plan */
    memcpy(w->best, w->ext, len * sizeof *w->best);
    w->best_len = len;
    w->best_eval = e;
    /* The simplified plan may cut into the floor; with the goal reached the
     * floor has done its work, and from here whole plans evolve. */
    w->floor_len = 0;
    ga_plan *top = &w->pop[w->rank[0].i];
    memcpy(top->m, w->ext, len * sizeof *top->m);
    top->len = len;
    top->eval = e;
    return AM_OK;
}

/* The extension search from where the best plan stops; its plan (the best
 * plan's useful prefix and the modules found) takes the place of pop[at], a
 * bred child, and is evaluated with the next generation. */
static am_status ga_extend_best(ga_work *w, const ga_config *c, unsigned level, size_t at,
                                const am_search_api *api, am_search *s, am_error *err)
{
    /* Each retry at a stage starts further back along the best plan, the
     * last one from the floor: the best plan may end in a dead end (ladder
     * 4 times taller, seed 1: 4 states reachable from its end). */
    size_t keep = ga_failure_point(w->best_len, &w->best_eval);
    if (keep > w->floor_len)
        keep -= (keep - w->floor_len) * level / GA_EXTEND_DOUBLINGS;
    int ok = 1;
    am_status st = api->state_after(s, w->best, keep, w->state, &ok, err);
    if (st != AM_OK || !ok)
        return st;
    ga_extend_result r;
    if ((st = ga_extend(api, s, w->state, c->extend_budget << level, c->extend_weight, w->ext,
                        w->max_len - keep, &r, err)) != AM_OK ||
        r.len == 0)
        return st;
    ga_plan *p = &w->pop[at];
    memcpy(p->m, w->best, keep * sizeof *p->m);
    memcpy(p->m + keep, w->ext, r.len * sizeof *p->m);
    p->len = keep + r.len;
    memset(&p->eval, 0, sizeof p->eval);
    return AM_OK;
}

typedef enum ga_stop {
    GA_STOP_NONE,
    GA_STOP_PATIENCE,
    GA_STOP_GENERATIONS,
    GA_STOP_EVALUATIONS,
    GA_STOP_SIGNAL,
    GA_STOP_SIGNAL_INIT
} ga_stop;

static void ga_why(am_error *err, ga_stop why, uint64_t gen, uint64_t evals, size_t built,
                   size_t pop_n)
{
    switch (why) {
    case GA_STOP_SIGNAL_INIT:
        ga_fail(err, AM_NO_PLAN,
                "stopped while building the initial population (%zu of %zu plans; time limit "
                "or signal); the best plan does not reach the goal",
                built, pop_n);
        break;
    case GA_STOP_SIGNAL:
        ga_fail(err, AM_NO_PLAN,
                "stopped after %" PRIu64 " generations (time limit or signal); the best plan "
                "does not reach the goal",
                gen);
        break;
    case GA_STOP_EVALUATIONS:
        ga_fail(err, AM_NO_PLAN,
                "no plan reaches the goal within the evaluation budget (%" PRIu64
                " evaluations, %" PRIu64 " generations)",
                evals, gen);
        break;
    default:
        ga_fail(err, AM_NO_PLAN,
                "no plan reaches the goal after %" PRIu64 " generations (%" PRIu64
                " evaluations)",
                gen, evals);
        break;
    }
}

static void ga_write_plan(const ga_work *w, uint32_t *plan, size_t cap, size_t *length)
{
    size_t n = w->has_best ? w->best_len : 0;
    n = n < cap ? n : cap;
    memcpy(plan, w->best, n * sizeof *plan);
    *length = n;
}

/* ---- checkpoints ----------------------------------------------------------
 * The state between two generations: the population about to be evaluated
 * (from its first not-yet-evaluated plan on), the random-number state, the
 * counters and the best plan. Binary, for the same build of amplan: the
 * magic and sizeof(am_eval) refuse anything else. */

#define GA_BLOB_MAGIC "amplan-ga/2"

typedef struct ga_counters {
    uint64_t gen, stale, from, ext_stale, ext_level, simplified;
} ga_counters;

static void ga_put_u64(ga_blob *b, uint64_t v) { ga_blob_put(b, &v, sizeof v); }

static uint64_t ga_get_u64(ga_cursor *c)
{
    uint64_t v;
    ga_cursor_get(c, &v, sizeof v);
    return v;
}

static void ga_put_plan(ga_blob *b, const uint32_t *m, size_t len, const am_eval *e)
{
    ga_put_u64(b, len);
    ga_blob_put(b, e, sizeof *e);
    ga_blob_put(b, m, len * sizeof *m);
}

/* A plan from the blob: its length and modules must fit this run. */
static int ga_get_plan(ga_cursor *c, const ga_work *w, uint32_t *m, size_t *len, am_eval *e)
{
    uint64_t n = ga_get_u64(c);
    ga_cursor_get(c, e, sizeof *e);
    if (c->failed || n > w->max_len)
        return 0;
    ga_cursor_get(c, m, (size_t)n * sizeof *m);
    for (uint64_t i = 0; i < n; i++)
        if (m[i] >= w->n_modules)
            return 0;
    *len = (size_t)n;
    return !c->failed;
}

static am_status ga_save(const ga_work *w, const ga_rng *rng, const ga_counters *k,
                         const am_search_api *api, am_search *s, am_error *err)
{
    ga_blob b = {0};
    uint32_t eval_size = sizeof(am_eval);
    ga_blob_put(&b, GA_BLOB_MAGIC, sizeof GA_BLOB_MAGIC);
    ga_blob_put(&b, &eval_size, sizeof eval_size);
    ga_put_u64(&b, w->pop_n);
    ga_put_u64(&b, w->max_len);
    ga_put_u64(&b, w->n_modules);
    ga_put_u64(&b, k->gen);
    ga_put_u64(&b, k->stale);
    ga_put_u64(&b, k->from);
    ga_put_u64(&b, k->ext_stale);
    ga_put_u64(&b, k->ext_level);
    ga_put_u64(&b, k->simplified);
    ga_put_u64(&b, w->floor_stage);
    ga_put_u64(&b, w->floor_len);
    ga_blob_put(&b, w->floor, w->floor_len * sizeof *w->floor);
    ga_blob_put(&b, rng->s, sizeof rng->s);
    ga_put_u64(&b, (uint64_t)w->has_best);
    ga_put_plan(&b, w->best, w->has_best ? w->best_len : 0, &w->best_eval);
    for (size_t i = 0; i < w->pop_n; i++)
        ga_put_plan(&b, w->pop[i].m, w->pop[i].len, &w->pop[i].eval);
    am_status st = b.failed ? ga_fail(err, AM_ERR_NOMEM, "planner ga: out of memory")
                            : api->checkpoint(s, k->gen, b.data, b.size, err);
    free(b.data);
    return st;
}

static am_status ga_restore(ga_work *w, ga_rng *rng, ga_counters *k, const void *data,
                            size_t size, am_error *err)
{
    ga_cursor c = {data, size, 0};
    char magic[sizeof GA_BLOB_MAGIC];
    uint32_t eval_size;
    ga_cursor_get(&c, magic, sizeof magic);
    ga_cursor_get(&c, &eval_size, sizeof eval_size);
    if (c.failed || memcmp(magic, GA_BLOB_MAGIC, sizeof magic) != 0 ||
        eval_size != sizeof(am_eval))
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: the checkpoint was not saved by this planner ga (another "
                       "version or build)");
    uint64_t pop_n = ga_get_u64(&c), max_len = ga_get_u64(&c), n_modules = ga_get_u64(&c);
    if (c.failed || pop_n != w->pop_n || max_len != w->max_len || n_modules != w->n_modules)
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: the checkpoint holds %llu plans of at most %llu of %llu "
                       "modules; this run has %zu of at most %zu of %zu",
                       (unsigned long long)pop_n, (unsigned long long)max_len,
                       (unsigned long long)n_modules, w->pop_n, w->max_len, w->n_modules);
    k->gen = ga_get_u64(&c);
    k->stale = ga_get_u64(&c);
    k->from = ga_get_u64(&c);
    k->ext_stale = ga_get_u64(&c);
    k->ext_level = ga_get_u64(&c);
    k->simplified = ga_get_u64(&c);
    w->floor_stage = ga_get_u64(&c);
    uint64_t floor_len = ga_get_u64(&c);
    if (c.failed || floor_len > w->max_len || k->ext_level > GA_EXTEND_DOUBLINGS)
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: the checkpoint's floor or counters are out of range");
    w->floor_len = (size_t)floor_len;
    ga_cursor_get(&c, w->floor, w->floor_len * sizeof *w->floor);
    for (size_t i = 0; i < w->floor_len; i++)
        if (w->floor[i] >= w->n_modules)
            c.failed = 1;
    ga_cursor_get(&c, rng->s, sizeof rng->s);
    w->has_best = ga_get_u64(&c) != 0;
    int ok = !c.failed && k->from <= w->pop_n &&
             ga_get_plan(&c, w, w->best, &w->best_len, &w->best_eval);
    for (size_t i = 0; ok && i < w->pop_n; i++)
        ok = ga_get_plan(&c, w, w->pop[i].m, &w->pop[i].len, &w->pop[i].eval);
    if (!ok || c.left != 0)
        return ga_fail(err, AM_ERR_INPUT,
                       "planner ga: the checkpoint's population is damaged (a length, module "
                       "or count out of range, or bytes missing or left over)");
    return AM_OK;
}

am_status ga_restore_blob(const void *blob, size_t size, size_t pop_n, size_t max_len,
                          size_t n_modules, am_error *err)
{
    ga_work w;
    am_status st = ga_work_alloc(&w, pop_n, max_len, n_modules, 1, err);
    if (st != AM_OK)
        return st;
    ga_rng rng;
    ga_counters k;
    st = ga_restore(&w, &rng, &k, blob, size, err);
    ga_work_free(&w);
    return st;
}

/* The search API has the ABI 1.3 heuristic (the extension search's). */
static int ga_api_heuristic(const am_search_api *api)
{
    return api->size >= offsetof(am_search_api, step_peak) + sizeof api->step_peak &&
           api->heuristic;
}

/* The search API has the ABI 1.6 simplifier. */
static int ga_api_simplify(const am_search_api *api)
{
    return api->size >= offsetof(am_search_api, simplify) + sizeof api->simplify &&
           api->simplify;
}

/* The search API has the ABI 1.5 island migration. */
static int ga_api_islands(const am_search_api *api)
{
    return api->size >= offsetof(am_search_api, migrate) + sizeof api->migrate && api->migrate;
}

/* The search API has the ABI 1.2 checkpoint functions. */
static int ga_api_checkpoints(const am_search_api *api)
{
    return api->size >= offsetof(am_search_api, resume_blob) + sizeof api->resume_blob &&
           api->checkpoint_due && api->checkpoint && api->resume_blob;
}

static am_status ga_run(void *inst, const am_search_api *api, am_search *s, uint32_t *plan,
                        size_t cap, size_t *length, am_error *err)
{
    const ga_config *c = &((const planner_ga *)inst)->cfg;
    *length = 0;
    if (!api || api->size < sizeof *api)
        return ga_fail(err, AM_ERR_PLUGIN,
                       "planner ga needs a search API of %zu bytes, the core offers %u",
                       sizeof *api, api ? (unsigned)api->size : 0u);
    if (cap == 0)
        return ga_fail(err, AM_ERR_INTERNAL, "planner ga: no room for a plan (cap 0)");
    size_t n_modules = api->n_modules(s);
    if (n_modules == 0)
        return ga_fail(err, AM_NO_PLAN, "no plan: there are no search modules");
    /* Plans never outgrow the caller's buffer. */
    size_t max_len = c->max_length && c->max_length < cap ? c->max_length : cap;
    size_t init_len = c->init_length < max_len ? c->init_length : max_len;

    ga_work w;
    am_status st = ga_work_alloc(&w, c->population, max_len, n_modules, api->state_size(s), err);
    if (st != AM_OK)
        return st;
    ga_rng rng;
    ga_rng_seed(&rng, api->seed(s));

    ga_stop why = GA_STOP_NONE;
    size_t built = 0;
    ga_init_buffers buf = {w.state, w.state_next, w.admitted};
    int checkpoints = ga_api_checkpoints(api);
    int islands = ga_api_islands(api);
    size_t blob_size = 0;
    const void *blob = checkpoints ? api->resume_blob(s, &blob_size) : NULL;
    ga_counters k = {0, 0, 0, 0, 0, 0};
    if (blob) {
        /* Resumed: the population saved between two generations. */
        if ((st = ga_restore(&w, &rng, &k, blob, blob_size, err)) != AM_OK)
            goto out;
        built = w.pop_n;
    }
    /* With the core's growth call, every initial plan at once on its
     * threads; else one by one, checking for a stop between them. */
    if (built < w.pop_n && ga_api_grow(api)) {
        if ((st = ga_refill(&w, c, &rng, built, init_len, api, s, err)) != AM_OK)
            goto out;
        built = w.pop_n;
    }
    for (; built < w.pop_n; built++) {
        if (built > 0 && api->should_stop(s)) {
            why = GA_STOP_SIGNAL_INIT;
            break;
        }
        st = ga_init_plan(&rng, api, s, init_len, c->init_tries, &buf, w.pop[built].m,
                          &w.pop[built].len, err);
        if (st != AM_OK)
            goto out;
    }

    size_t n = built, from = (size_t)k.from;
    uint64_t gen = k.gen, stale = k.stale, ext_stale = k.ext_stale;
    unsigned ext_level = (unsigned)k.ext_level;
    int extend = c->extend_after > 0 && ga_api_heuristic(api);
    int memetic = c->memetic && ga_api_simplify(api);
    int simplified = (int)k.simplified;
    for (;;) {
        st = ga_evaluate(&w, api, s, from, n - from, err);
        if (st != AM_OK)
            goto out;
        gen++;
        ga_rank_pop(&w, n);
        stale = ga_update_best(&w, n) ? 0 : stale + 1;
        ga_report(&w, api, s, gen, n);
        /* After the report, so the time the goal was first reached is the
         * search's, not the simplifier's. */
        if (memetic && !simplified && w.best_eval.reached) {
            if ((st = ga_simplify_best(&w, api, s, err)) != AM_OK)
                goto out;
            simplified = 1;
        }
        if (why != GA_STOP_NONE)
            break;
        if (w.best_eval.reached && stale >= c->patience)
            why = GA_STOP_PATIENCE;
        else if (gen >= c->generations)
            why = GA_STOP_GENERATIONS;
        else if (c->evaluations && api->evaluations(s) >= c->evaluations)
            why = GA_STOP_EVALUATIONS;
        else if (api->should_stop(s))
            why = GA_STOP_SIGNAL;
        if (why != GA_STOP_NONE)
            break;
        if ((st = ga_breed(&w, c, &rng, n, api, s, &from, err)) != AM_OK)
            goto out;
        if (c->floors && !w.best_eval.reached && (uint64_t)w.best_eval.terms.reached > w.floor_stage) {
            /* A new sub-goal reached: it becomes the floor. */
            if ((st = ga_raise_floor(&w, c, &rng, init_len, api, s, &from, err)) != AM_OK)
                goto out;
            stale = 0;
            ext_stale = 0;
            ext_level = 0;
        } else if (c->restart && !w.best_eval.reached && stale >= c->restart) {
            /* Stuck short of the goal: keep the elite, start the rest afresh
             * (from the floor). */
            if ((st = ga_refill(&w, c, &rng, from, init_len, api, s, err)) != AM_OK)
                goto out;
            stale = 0;
        }
        ext_stale = stale ? ext_stale + 1 : 0;
        if (extend && !w.best_eval.reached && ext_stale >= c->extend_after &&
            from < w.pop_n) {
            /* On a plateau: the extension search takes the best plan on. */
            size_t at = islands && w.pop_n - 2 >= from ? w.pop_n - 2 : w.pop_n - 1;
            if ((st = ga_extend_best(&w, c, ext_level, at, api, s, err)) != AM_OK)
                goto out;
            ext_level = ext_level < GA_EXTEND_DOUBLINGS ? ext_level + 1 : ext_level;
            ext_stale = 0;
        }
        n = w.pop_n;
        /* Islands: the best plan goes to the next island; the previous
         * island's takes the place of the last plan, a bred child (never an
         * elite), and is evaluated with the next generation. */
        if (islands && from < w.pop_n) {
            size_t got = api->migrate(s, gen, w.best, w.has_best ? w.best_len : 0,
                                      w.pop[w.pop_n - 1].m, w.max_len);
            if (got)
                w.pop[w.pop_n - 1].len = got;
        }
        /* Between two generations: all the next one needs is saved. */
        if (checkpoints && api->checkpoint_due(s, gen)) {
            ga_counters now = {gen, stale, from, ext_stale, ext_level, (uint64_t)simplified};
            if ((st = ga_save(&w, &rng, &now, api, s, err)) != AM_OK)
                goto out;
        }
    }
    if (c->polish && w.has_best && w.best_eval.reached &&
        (st = ga_polish(&w, api, s, &gen, err)) != AM_OK)
        goto out;
    st = w.best_eval.reached ? AM_OK : AM_NO_PLAN;
    if (st == AM_NO_PLAN)
        ga_why(err, why, gen, api->evaluations(s), built, w.pop_n);

out:
    ga_write_plan(&w, plan, cap, length);
    ga_work_free(&w);
    return st;
}

static const am_planner_def ga_def = {
    AM_PLUGIN_HEADER(AM_KIND_PLANNER, am_planner_def, "ga", "0.1.0",
                     "genetic algorithm with tail crossover near the failure point "
                     "(Bevly, Farritor, Dubowsky)",
                     ga_params, GA_N_PARAMS),
    ga_create,
    ga_destroy,
    ga_run,
    AM_PLANNER_CHECKPOINTS,
};

AM_PLUGIN_EXPORT const am_plugin_header *amplan_plugin(uint32_t index)
{
    return index == 0 ? &ga_def.header : NULL;
}
