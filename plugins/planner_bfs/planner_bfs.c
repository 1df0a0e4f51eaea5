/* The "bfs" planner: a complete breadth-first search over search states, to
 * certify what the GA finds (shortest plan in modules) or to prove that no
 * plan reaches the goal within the task's discretisation.
 *
 * Nodes are numbered in the order they are first generated, which is BFS
 * order, so a level is a range of node numbers and no queue is needed. Every
 * node keeps its key (for duplicate detection), its parent and the module
 * that led to it; full states are kept only for the level being expanded and
 * the level being generated, since keys are what must outlive a level.
 */
#include <amplan/planner.h>
#include <amplan/sdk/plugin_util.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "key_set.h"

enum { PARAM_MAX_STATES, PARAM_MAX_DEPTH, N_PARAMS };

static const am_param_spec bfs_params[N_PARAMS] = {
    {"max_states", AM_PARAM_INT, 2000000, NULL, 1, KEY_SET_MAX, "",
     "distinct states the search may hold, the start included; running out is no proof"},
    {"max_depth", AM_PARAM_INT, 0, NULL, 0, KEY_SET_MAX, "",
     "longest plan searched, in search modules (0: no bound)"},
};

typedef struct bfs {
    size_t max_states;
    size_t max_depth; /* 0: none */
} bfs;

typedef struct bfs_node {
    uint32_t parent; /* KEY_SET_NONE for the start */
    uint32_t module; /* the module that led here from parent */
} bfs_node;

/* A growing array of fixed-size states: one BFS level. */
typedef struct bfs_level {
    unsigned char *state;
    size_t n, cap;
} bfs_level;

/* Working memory of one run; the instance itself stays read-only so that
 * several runs may share it. */
typedef struct bfs_run {
    const am_search_api *api;
    am_search *s;
    size_t state_size, key_size;
    key_set set;
    bfs_node *node;
    size_t node_cap;
    bfs_level cur, next;
    unsigned char *key;
    uint32_t *admitted;
} bfs_run;

static const am_planner_def bfs_def;

static am_status bfs_create(const am_host *host, const am_params *params, void **out,
                            am_error *err)
{
    (void)host;
    *out = NULL;
    double v[N_PARAMS] = {0}; /* checked against bfs_params' integral ranges */
    am_status st = am_sdk_read_params(&bfs_def.header, params, v, err);
    if (st == AM_OK && (st = am_sdk_new(sizeof(bfs), out, err, "bfs")) == AM_OK) {
        bfs *b = *out;
        b->max_states = (size_t)v[PARAM_MAX_STATES];
        b->max_depth = (size_t)v[PARAM_MAX_DEPTH];
    }
    return st;
}

/* Room for one more state at the end of lv; 0 or -1. */
static int bfs_level_reserve(bfs_level *lv, size_t state_size)
{
    if (lv->n < lv->cap)
        return 0;
    size_t per = state_size ? state_size : 1;
    size_t cap = lv->cap ? lv->cap * 2 : 64;
    if (cap < lv->cap || cap > SIZE_MAX / per)
        return -1;
    unsigned char *p = realloc(lv->state, cap * per);
    if (!p)
        return -1;
    lv->state = p;
    lv->cap = cap;
    return 0;
}

static int bfs_node_reserve(bfs_run *r)
{
    if (r->set.count < r->node_cap)
        return 0;
    size_t cap = r->node_cap ? r->node_cap * 2 : 1024;
    if (cap > SIZE_MAX / sizeof(bfs_node))
        return -1;
    bfs_node *p = realloc(r->node, cap * sizeof *p);
    if (!p)
        return -1;
    r->node = p;
    r->node_cap = cap;
    return 0;
}

static void bfs_run_free(bfs_run *r)
{
    key_set_free(&r->set);
    free(r->node);
    free(r->cur.state);
    free(r->next.state);
    free(r->key);
    free(r->admitted);
}

/* The modules from the start to node i, which is at depth depth, into plan. */
static void bfs_path(const bfs_run *r, uint32_t i, size_t depth, uint32_t *plan)
{
    for (size_t d = depth; d > 0; d--) {
        plan[d - 1] = r->node[i].module;
        i = r->node[i].parent;
    }
}

/* A complete search evaluates nothing: fitness, torque and terms are 0. The
 * plan is the one to the level's first node, feasible throughout, so used is
 * its length; reached says whether it is the goal's. */
static void bfs_report(const bfs_run *r, size_t depth, const uint32_t *plan, int reached)
{
    am_progress_report rep;
    memset(&rep, 0, sizeof rep);
    rep.generation = depth;
    rep.best_plan = plan;
    rep.best_length = depth;
    rep.best_eval.used = depth;
    rep.best_eval.reached = reached;
    r->api->report(r->s, &rep);
}

static am_status bfs_nomem(const bfs_run *r, size_t depth, am_error *err)
{
    snprintf(err->msg, sizeof err->msg, "bfs: out of memory with %llu states at depth %zu",
             (unsigned long long)r->set.count, depth);
    return err->code = AM_ERR_NOMEM;
}

static am_status bfs_no_plan(am_error *err)
{
    return err->code = AM_NO_PLAN;
}

/* Allocate the run's memory and add the start state as node 0. */
static am_status bfs_begin(bfs_run *r, am_error *err)
{
    const am_search_api *api = r->api;
    size_t n_modules = api->n_modules(r->s);
    r->state_size = api->state_size(r->s);
    r->key_size = api->key_size(r->s);
    if (n_modules > (size_t)UINT32_MAX) {
        snprintf(err->msg, sizeof err->msg, "bfs: %zu search modules do not fit 32-bit indices",
                 n_modules);
        return err->code = AM_ERR_INTERNAL;
    }
    if (key_set_init(&r->set, r->key_size) != 0)
        return bfs_nomem(r, 0, err);
    r->key = malloc(r->key_size ? r->key_size : 1);
    r->admitted = malloc((n_modules ? n_modules : 1) * sizeof *r->admitted);
    if (!r->key || !r->admitted || bfs_node_reserve(r) != 0 ||
        bfs_level_reserve(&r->cur, r->state_size) != 0)
        return bfs_nomem(r, 0, err);
    am_status st = api->start(r->s, r->cur.state, err);
    if (st != AM_OK)
        return st;
    r->cur.n = 1;
    api->key(r->s, r->cur.state, r->key);
    size_t slot;
    if (key_set_reserve(&r->set) != 0)
        return bfs_nomem(r, 0, err);
    (void)key_set_find(&r->set, r->key, &slot);
    uint32_t i = key_set_put(&r->set, slot, r->key);
    r->node[i].parent = KEY_SET_NONE;
    r->node[i].module = KEY_SET_NONE;
    return AM_OK;
}

static am_status bfs_search(const bfs *b, bfs_run *r, uint32_t *plan, size_t cap,
                            size_t *length, am_error *err)
{
    const am_search_api *api = r->api;
    am_search *s = r->s;
    am_status st = bfs_begin(r, err);
    if (st != AM_OK)
        return st;
    /* A plan longer than the caller's buffer could not be returned, so the
     * buffer bounds the depth too. */
    const int by_param = b->max_depth && b->max_depth <= cap;
    const size_t bound = by_param ? b->max_depth : cap;
    const size_t n_modules = api->n_modules(s);

    size_t first = 0; /* node number of cur's first state */
    for (size_t depth = 0;; depth++) {
        if (r->cur.n == 0) {
            snprintf(err->msg, sizeof err->msg, "no plan: %llu states explored, none reaches the goal",
                     (unsigned long long)r->set.count);
            return bfs_no_plan(err);
        }
        bfs_path(r, (uint32_t)first, depth, plan);
        bfs_report(r, depth, plan, 0);
        if (depth == bound) {
            if (by_param)
                snprintf(err->msg, sizeof err->msg,
                         "no plan: %llu states explored, none within depth %zu reaches the goal "
                         "(max_depth); deeper plans were not searched",
                         (unsigned long long)r->set.count, bound);
            else
                snprintf(err->msg, sizeof err->msg,
                         "no plan: %llu states explored, none within depth %zu reaches the goal "
                         "(the plan buffer holds %zu modules); deeper plans were not searched",
                         (unsigned long long)r->set.count, bound, cap);
            return bfs_no_plan(err);
        }
        r->next.n = 0;
        for (size_t k = 0; k < r->cur.n; k++) {
            if (api->should_stop(s)) {
                snprintf(err->msg, sizeof err->msg,
                         "no plan found: interrupted at depth %zu after %llu states explored",
                         depth, (unsigned long long)r->set.count);
                return bfs_no_plan(err);
            }
            const uint32_t from = (uint32_t)(first + k);
            const unsigned char *state = r->cur.state + k * r->state_size;
            size_t n_adm = api->admitted(s, state, r->admitted);
            if (n_adm > n_modules) {
                snprintf(err->msg, sizeof err->msg,
                         "bfs: the search admitted %zu of %zu modules", n_adm, n_modules);
                return err->code = AM_ERR_INTERNAL;
            }
            for (size_t j = 0; j < n_adm; j++) {
                const uint32_t m = r->admitted[j];
                /* Step straight into the next level's free slot: no copy
                 * when the state turns out new. */
                if (bfs_level_reserve(&r->next, r->state_size) != 0)
                    return bfs_nomem(r, depth + 1, err);
                unsigned char *next = r->next.state + r->next.n * r->state_size;
                int ok = 0, goal = 0;
                st = api->step(s, state, m, next, &ok, &goal, err);
                if (st != AM_OK)
                    return st;
                if (!ok)
                    continue;
                if (goal) {
                    /* Generated states are goal-tested, so the first goal
                     * met is at the least depth: a shortest plan. */
                    bfs_path(r, from, depth, plan);
                    plan[depth] = m;
                    *length = depth + 1;
                    snprintf(err->msg, sizeof err->msg,
                             "a shortest plan: %zu modules; %llu states explored", depth + 1,
                             (unsigned long long)r->set.count);
                    bfs_report(r, depth + 1, plan, 1);
                    return AM_OK;
                }
                api->key(s, next, r->key);
                if (key_set_reserve(&r->set) != 0 || bfs_node_reserve(r) != 0)
                    return bfs_nomem(r, depth + 1, err);
                size_t slot;
                if (key_set_find(&r->set, r->key, &slot) != KEY_SET_NONE)
                    continue;
                if (r->set.count >= b->max_states) {
                    snprintf(err->msg, sizeof err->msg,
                             "no plan found: the budget of %llu states ran out at depth %zu; "
                             "longer plans were not searched, so this is no proof that none "
                             "exists",
                             (unsigned long long)b->max_states, depth + 1);
                    return bfs_no_plan(err);
                }
                uint32_t i = key_set_put(&r->set, slot, r->key);
                r->node[i].parent = from;
                r->node[i].module = m;
                r->next.n++;
            }
        }
        first += r->cur.n;
        bfs_level t = r->cur;
        r->cur = r->next;
        r->next = t;
    }
}

/* On AM_NO_PLAN the plan written is the empty one: the search sees no
 * distances, so it cannot say which explored state is closest to the goal. */
static am_status bfs_run_search(void *inst, const am_search_api *api, am_search *s,
                                uint32_t *plan, size_t cap, size_t *length, am_error *err)
{
    const bfs *b = inst;
    *length = 0;
    if (!AM_SDK_HAS(api, am_search_api, should_stop))
        return am_sdk_fail(err, AM_ERR_PLUGIN, "bfs: the search API table is too old (%u bytes, needs %zu)",
                           (unsigned)api->size,
                           offsetof(am_search_api, should_stop) + sizeof api->should_stop);
    bfs_run r;
    memset(&r, 0, sizeof r);
    r.api = api;
    r.s = s;
    am_status st = bfs_search(b, &r, plan, cap, length, err);
    if (st != AM_OK)
        *length = 0;
    bfs_run_free(&r);
    return st;
}

/* caps 0: a breadth-first frontier is not saved */
AM_SDK_PLANNER(bfs_def, "bfs", "0.1.0",
               "breadth-first search: a shortest plan, or proof that none exists", bfs_params,
               N_PARAMS, bfs_create, bfs_run_search, 0)
