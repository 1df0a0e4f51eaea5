/* The "astar" planner: an informed, anytime search over search states.
 *
 * Objective length (default): ARA* (Likhachev, Gordon, Thrun 2003). A first
 * plan with f = g + w*h for a large w, then w lowered step by step to 1,
 * each iteration reusing every state found so far (states whose cost fell
 * after they were expanded wait in INCONS and rejoin the open list when w
 * falls). Each better plan is reported with the bound that holds for it:
 * length / min(length, min over OPEN and INCONS of g + h), a lower bound on
 * the shortest plan for any admissible h. The iteration at w = 1 reopens
 * states, so an h that is admissible but not consistent still proves the
 * shortest.
 *
 * Objective peak: the least peak joint torque first, then the fewest
 * modules. A path's peak is the largest of its steps' (max, not a sum), so
 * a bottleneck search, uniform-cost on the path's peak, finds the least
 * peak P exactly: it expands states in order of their path's peak and stops
 * when the open list's least peak reaches the best plan's. Length does not
 * obey the principle of optimality under that order (a longer prefix with a
 * lower peak can end shorter), so the fewest modules at peak P come from a
 * second search, the anytime one above, over the steps whose peak is <= P.
 *
 * Duplicates are found by key (plugins/shared/key_set.h, shared with bfs);
 * every node keeps its full state, since ARA* may expand a node again.
 */
#include <amplan/planner.h>
#include <amplan/sdk/plugin_util.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "open_list.h"
#include "key_set.h"

enum { PARAM_MAX_STATES, PARAM_WEIGHT, PARAM_WEIGHT_STEP, PARAM_OBJECTIVE, PARAM_ANYTIME, N_PARAMS };

static const am_param_spec astar_params[N_PARAMS] = {
    {"max_states", AM_PARAM_INT, 2000000, NULL, 1, KEY_SET_MAX, "",
     "distinct states a search may hold, the start included (each of peak's two searches); "
     "running out is no proof"},
    {"weight", AM_PARAM_REAL, 3, NULL, 1, 1000, "",
     "the first plan's heuristic weight w (f = g + w*h; 1: plain A*, the first plan is a "
     "shortest)"},
    {"weight_step", AM_PARAM_REAL, 0.5, NULL, 0.001, 1000, "",
     "how much w falls after each iteration, down to 1"},
    {"objective", AM_PARAM_STRING, 0, "length", 0, 0, "",
     "length: fewest modules; peak: least peak joint torque, then fewest modules"},
    {"anytime", AM_PARAM_BOOL, 1, NULL, 0, 1, "",
     "after the first plan, lower w and search on to w = 1 (a proven shortest)"},
};

typedef struct astar {
    const am_host *host; /* may be NULL (then nothing is logged) */
    size_t max_states;
    double weight, weight_step;
    int peak;            /* objective peak */
    int anytime;
} astar;

/* One state found. */
typedef struct astar_node {
    uint32_t parent;     /* KEY_SET_NONE for the start */
    uint32_t module;     /* from parent */
    uint32_t g;          /* modules from the start on the best path known */
    uint32_t closed;     /* iteration in which it was last expanded, 0: never */
    uint32_t closed_g;   /* its g then */
    uint32_t incons;     /* waiting in INCONS */
    double h;            /* the heuristic, once */
    double peak;         /* objective peak: the best path's peak */
} astar_node;

/* Working memory of one search. */
typedef struct astar_run {
    const astar *a;
    const am_search_api *api;
    am_search *s;
    size_t state_size, n_modules, cap;
    double peak_cap;     /* steps above it are not taken (second peak search) */
    key_set set;
    astar_node *node;
    unsigned char *state; /* node i's state at i * state_size */
    size_t node_cap;
    open_list open;
    uint32_t *incons;
    size_t n_incons, incons_cap;
    unsigned char *key, *next;
    uint32_t *admitted, *path;
    int cut_by_cap;      /* a state was not kept: its plan would overflow the buffer */
    /* The best plan: its last node and module, length, peak. */
    int have_plan;
    uint32_t plan_parent, plan_module, plan_length;
    double plan_peak;
    uint32_t iteration;
    uint32_t partial;    /* a node whose expansion the budget cut short, or KEY_SET_NONE */
    int bottleneck;      /* the least-peak search is running */
    double w;
    uint64_t expanded;
} astar_run;

static void say(const astar *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void say(const astar *a, const char *fmt, ...)
{
    if (!a->host || !a->host->log)
        return;
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    a->host->log(a->host->ctx, AM_LOG_INFO, "%s", line);
}

static const am_planner_def astar_def;

static am_status astar_create(const am_host *host, const am_params *params, void **out,
                              am_error *err)
{
    *out = NULL;
    double v[N_PARAMS] = {0}; /* checked against astar_params' ranges */
    am_status st = am_sdk_read_params(&astar_def.header, params, v, err);
    if (st != AM_OK)
        return st;
    const char *obj = params ? params->value[PARAM_OBJECTIVE].str : astar_params[PARAM_OBJECTIVE].def_str;
    if (!obj || (strcmp(obj, "length") != 0 && strcmp(obj, "peak") != 0)) {
        /* The value came from a user: no control characters echoed back. */
        char shown[40];
        size_t n = 0;
        for (const char *p = obj ? obj : ""; *p && n + 1 < sizeof shown; p++)
            shown[n++] = (*p >= 0x20 && *p < 0x7f) ? *p : '?';
        shown[n] = '\0';
        return am_sdk_fail(err, AM_ERR_INPUT, "astar: objective must be 'length' or 'peak', got '%s'",
                           shown);
    }
    if ((st = am_sdk_new(sizeof(astar), out, err, "astar")) != AM_OK)
        return st;
    astar *a = *out;
    a->host = host;
    a->max_states = (size_t)v[PARAM_MAX_STATES];
    a->weight = v[PARAM_WEIGHT];
    a->weight_step = v[PARAM_WEIGHT_STEP];
    a->peak = strcmp(obj, "peak") == 0;
    a->anytime = v[PARAM_ANYTIME] != 0;
    return AM_OK;
}

static void run_free(astar_run *r)
{
    key_set_free(&r->set);
    open_list_free(&r->open);
    free(r->node);
    free(r->state);
    free(r->incons);
    free(r->key);
    free(r->next);
    free(r->admitted);
    free(r->path);
    r->node = NULL;
    r->state = NULL;
    r->incons = NULL;
    r->key = r->next = NULL;
    r->admitted = r->path = NULL;
    r->node_cap = r->n_incons = r->incons_cap = 0;
}

static am_status nomem(const astar_run *r, am_error *err)
{
    snprintf(err->msg, sizeof err->msg, "astar: out of memory with %llu states",
             (unsigned long long)r->set.count);
    return err->code = AM_ERR_NOMEM;
}

static int node_reserve(astar_run *r)
{
    if (r->set.count < r->node_cap)
        return 0;
    size_t cap = r->node_cap ? r->node_cap * 2 : 1024;
    size_t per = r->state_size ? r->state_size : 1;
    if (cap > SIZE_MAX / sizeof(astar_node) || cap > SIZE_MAX / per)
        return -1;
    astar_node *n = realloc(r->node, cap * sizeof *n);
    if (!n)
        return -1;
    r->node = n;
    unsigned char *st = realloc(r->state, cap * per);
    if (!st)
        return -1;
    r->state = st;
    r->node_cap = cap;
    return 0;
}

static unsigned char *state_of(const astar_run *r, uint32_t i)
{
    return r->state + (size_t)i * r->state_size;
}

/* The open list's priority of node i. */
static open_entry entry_of(const astar_run *r, uint32_t i, int bottleneck)
{
    const astar_node *n = &r->node[i];
    open_entry e;
    if (bottleneck) {
        e.key = n->peak;
        e.tie = (double)n->g + n->h;
    } else {
        e.key = (double)n->g + r->w * n->h;
        e.tie = n->h;
    }
    e.node = i;
    e.g = n->g;
    return e;
}

static int entry_live(const astar_run *r, const open_entry *e)
{
    const astar_node *n = &r->node[e->node];
    return e->g == n->g && !(n->closed == r->iteration && n->closed_g == n->g);
}

/* Allocate the run's memory and add the start state as node 0. */
static am_status run_begin(astar_run *r, am_error *err)
{
    const am_search_api *api = r->api;
    r->state_size = api->state_size(r->s);
    r->n_modules = api->n_modules(r->s);
    if (r->n_modules > (size_t)UINT32_MAX - 1) {
        snprintf(err->msg, sizeof err->msg, "astar: %zu search modules do not fit 32-bit indices",
                 r->n_modules);
        return err->code = AM_ERR_INTERNAL;
    }
    r->partial = KEY_SET_NONE;
    size_t ks = api->key_size(r->s);
    if (key_set_init(&r->set, ks) != 0)
        return nomem(r, err);
    r->key = malloc(ks ? ks : 1);
    r->next = malloc(r->state_size ? r->state_size : 1);
    r->admitted = malloc((r->n_modules ? r->n_modules : 1) * sizeof *r->admitted);
    r->path = malloc((r->cap ? r->cap : 1) * sizeof *r->path);
    if (!r->key || !r->next || !r->admitted || !r->path || node_reserve(r) != 0 ||
        key_set_reserve(&r->set) != 0)
        return nomem(r, err);
    am_status st = api->start(r->s, state_of(r, 0), err);
    if (st != AM_OK)
        return st;
    api->key(r->s, state_of(r, 0), r->key);
    size_t slot;
    (void)key_set_find(&r->set, r->key, &slot);
    uint32_t i = key_set_put(&r->set, slot, r->key);
    astar_node *n = &r->node[i];
    memset(n, 0, sizeof *n);
    n->parent = n->module = KEY_SET_NONE;
    n->h = api->heuristic(r->s, state_of(r, 0));
    return AM_OK;
}

/* The plan to node i followed by module last (KEY_SET_NONE: none) into out;
 * returns its length. The parents' chain, not g, gives the length: a
 * parent whose cost fell after its child was made leaves the child's g
 * stale until the parent is expanded again, and the chain is then shorter.
 * (The chain has no cycle: a parent's (peak, g) is always below its
 * child's, and only ever falls.) */
static size_t path_to(const astar_run *r, uint32_t i, uint32_t last, uint32_t *out)
{
    size_t len = last != KEY_SET_NONE;
    for (uint32_t j = i; r->node[j].parent != KEY_SET_NONE; j = r->node[j].parent)
        len++;
    size_t k = len;
    if (last != KEY_SET_NONE)
        out[--k] = last;
    while (k > 0) {
        out[--k] = r->node[i].module;
        i = r->node[i].parent;
    }
    return len;
}

/* Report the best plan (or, before there is one, the path to node i, short
 * of the goal). best is minus the plan's length, so it rises with each
 * better plan and the core broadcasts each one. */
static am_status report(astar_run *r, uint32_t i, am_error *err)
{
    am_progress_report rep;
    memset(&rep, 0, sizeof rep);
    rep.generation = r->expanded;
    size_t len;
    if (r->have_plan) {
        len = path_to(r, r->plan_parent, r->plan_module, r->path);
        rep.best = rep.mean = rep.worst = -(double)len;
    } else {
        len = path_to(r, i, KEY_SET_NONE, r->path);
        rep.best = rep.mean = rep.worst = -INFINITY;
    }
    rep.best_plan = r->path;
    rep.best_length = len;
    /* The plan's own figures (peak, terms) from the evaluator: one plan. */
    const uint32_t *plans[1] = {r->path};
    am_status st = r->api->evaluate(r->s, 1, plans, &len, &rep.best_eval, err);
    if (st != AM_OK)
        return st;
    r->api->report(r->s, &rep);
    return AM_OK;
}

/* A lower bound on the shortest plan's length (within the peak cap): the
 * best plan's, or less, over the states whose cost may still fall. cur is
 * a node being expanded, or KEY_SET_NONE (then the node whose expansion the
 * budget cut, if any, stands in for it). */
static double lower_bound(const astar_run *r, uint32_t cur)
{
    double lb = r->have_plan ? (double)r->plan_length : INFINITY;
    for (size_t k = 0; k < r->open.n; k++) {
        const open_entry *e = &r->open.e[k];
        if (!entry_live(r, e))
            continue;
        double f = (double)r->node[e->node].g + r->node[e->node].h;
        if (f < lb)
            lb = f;
    }
    for (size_t k = 0; k < r->n_incons; k++) {
        const astar_node *n = &r->node[r->incons[k]];
        if ((double)n->g + n->h < lb)
            lb = (double)n->g + n->h;
    }
    if (cur == KEY_SET_NONE)
        cur = r->partial;
    if (cur != KEY_SET_NONE && (double)r->node[cur].g + r->node[cur].h < lb)
        lb = (double)r->node[cur].g + r->node[cur].h;
    return lb;
}

static void bound_text(double len, double lb, char *buf, size_t size)
{
    if (lb >= len)
        snprintf(buf, size, "a shortest plan");
    else if (lb > 0)
        snprintf(buf, size, "within %.3g x of the shortest (which has at least %.0f)", len / lb,
                 ceil(lb - 1e-9));
    else
        snprintf(buf, size, "no bound yet on the shortest");
}

/* A new best plan: through node from by module m, length len, peak pk. */
static am_status new_plan(astar_run *r, uint32_t from, uint32_t m, uint32_t len, double pk,
                          am_error *err)
{
    r->have_plan = 1;
    r->plan_parent = from;
    r->plan_module = m;
    r->plan_length = (uint32_t)path_to(r, from, m, r->path); /* <= len: see path_to */
    len = r->plan_length;
    r->plan_peak = pk;
    char b[128];
    if (r->bottleneck)
        snprintf(b, sizeof b, "peak %.6g N*m, the least of the plans found so far", pk);
    else if (r->peak_cap < INFINITY)
        bound_text(len, lower_bound(r, from), b, sizeof b),
            strncat(b, " at that peak", sizeof b - strlen(b) - 1);
    else
        bound_text(len, lower_bound(r, from), b, sizeof b);
    if (r->bottleneck)
        say(r->a, "plan of %u modules, %s; %llu states", len, b,
            (unsigned long long)r->set.count);
    else
        say(r->a, "plan of %u modules at w = %g, %s; %llu states", len, r->w, b,
            (unsigned long long)r->set.count);
    return report(r, from, err);
}

typedef enum { SEARCH_DONE, SEARCH_STOPPED, SEARCH_BUDGET } search_end;

/* Relax node i's successors. bottleneck: the least-peak search's order. */
static am_status expand(astar_run *r, uint32_t i, int bottleneck, search_end *end, am_error *err)
{
    const am_search_api *api = r->api;
    astar_node *n = &r->node[i];
    n->closed = r->iteration;
    n->closed_g = n->g;
    r->expanded++;
    /* States may move when the arena grows: copy the one expanded. */
    size_t n_adm = api->admitted(r->s, state_of(r, i), r->admitted);
    if (n_adm > r->n_modules) {
        snprintf(err->msg, sizeof err->msg, "astar: the search admitted %zu of %zu modules", n_adm,
                 r->n_modules);
        return err->code = AM_ERR_INTERNAL;
    }
    for (size_t j = 0; j < n_adm; j++) {
        const uint32_t m = r->admitted[j];
        int ok = 0, goal = 0;
        double pk = 0;
        am_status st = api->step_peak(r->s, state_of(r, i), m, r->next, &ok, &goal, &pk, err);
        if (st != AM_OK)
            return st;
        if (!ok || pk > r->peak_cap)
            continue;
        const uint32_t g = r->node[i].g + 1;
        const double path_peak = pk > r->node[i].peak ? pk : r->node[i].peak;
        if (goal) {
            int better = !r->have_plan ||
                         (bottleneck ? path_peak < r->plan_peak ||
                                           (path_peak == r->plan_peak && g < r->plan_length)
                                     : g < r->plan_length);
            if (better && (st = new_plan(r, i, m, g, path_peak, err)) != AM_OK)
                return st;
            continue;
        }
        if (g >= r->cap) { /* its plan could not be returned */
            r->cut_by_cap = 1;
            continue;
        }
        api->key(r->s, r->next, r->key);
        if (key_set_reserve(&r->set) != 0 || node_reserve(r) != 0)
            return nomem(r, err);
        size_t slot;
        uint32_t x = key_set_find(&r->set, r->key, &slot);
        if (x == KEY_SET_NONE) {
            if (r->set.count >= r->a->max_states) {
                *end = SEARCH_BUDGET;
                r->partial = i; /* its successors are not all in: it bounds too */
                return AM_OK;
            }
            x = key_set_put(&r->set, slot, r->key);
            astar_node *nx = &r->node[x];
            memset(nx, 0, sizeof *nx);
            nx->parent = i;
            nx->module = m;
            nx->g = g;
            nx->peak = path_peak;
            memcpy(state_of(r, x), r->next, r->state_size);
            nx->h = api->heuristic(r->s, r->next);
        } else {
            astar_node *nx = &r->node[x];
            int improves = bottleneck ? path_peak < nx->peak ||
                                            (path_peak == nx->peak && g < nx->g)
                                      : g < nx->g;
            if (!improves)
                continue;
            nx->parent = i;
            nx->module = m;
            nx->g = g;
            nx->peak = path_peak;
            /* ARA*: a state expanded in this iteration at w > 1 waits. */
            if (!bottleneck && r->w > 1 && nx->closed == r->iteration) {
                if (!nx->incons) {
                    if (r->n_incons == r->incons_cap) {
                        size_t c = r->incons_cap ? 2 * r->incons_cap : 256;
                        uint32_t *p = realloc(r->incons, c * sizeof *p);
                        if (!p)
                            return nomem(r, err);
                        r->incons = p;
                        r->incons_cap = c;
                    }
                    r->incons[r->n_incons++] = x;
                    nx->incons = 1;
                }
                continue;
            }
        }
        open_entry e = entry_of(r, x, bottleneck);
        if (open_list_push(&r->open, &e) != 0)
            return nomem(r, err);
    }
    return AM_OK;
}

/* The best plan's chain may have shortened since it was found. */
static void refresh_plan(astar_run *r)
{
    if (r->have_plan && r->plan_parent != KEY_SET_NONE)
        r->plan_length = (uint32_t)path_to(r, r->plan_parent, r->plan_module, r->path);
}

/* Expand until the open list cannot beat the best plan. */
static am_status improve(astar_run *r, int bottleneck, search_end *end, am_error *err)
{
    *end = SEARCH_DONE;
    while (r->open.n > 0) {
        open_entry top = r->open.e[0];
        if (!entry_live(r, &top)) {
            (void)open_list_pop(&r->open);
            continue;
        }
        if (r->have_plan &&
            (bottleneck ? top.key >= r->plan_peak : top.key >= (double)r->plan_length))
            return AM_OK;
        if (r->api->should_stop(r->s)) {
            *end = SEARCH_STOPPED;
            return AM_OK;
        }
        (void)open_list_pop(&r->open);
        am_status st = expand(r, top.node, bottleneck, end, err);
        if (st != AM_OK || *end != SEARCH_DONE)
            return st;
        if (!r->have_plan && (r->expanded & 4095) == 0 &&
            (st = report(r, top.node, err)) != AM_OK)
            return st;
    }
    return AM_OK;
}

/* INCONS rejoins the open list, and every entry takes the new weight. */
static am_status next_iteration(astar_run *r, am_error *err)
{
    size_t k = 0;
    for (size_t j = 0; j < r->open.n; j++)
        if (entry_live(r, &r->open.e[j]))
            r->open.e[k++] = r->open.e[j];
    r->open.n = k;
    r->iteration++;
    for (size_t j = 0; j < r->open.n; j++)
        r->open.e[j] = entry_of(r, r->open.e[j].node, 0);
    open_list_heapify(&r->open);
    for (size_t j = 0; j < r->n_incons; j++) {
        uint32_t x = r->incons[j];
        r->node[x].incons = 0;
        open_entry e = entry_of(r, x, 0);
        if (open_list_push(&r->open, &e) != 0)
            return nomem(r, err);
    }
    r->n_incons = 0;
    return AM_OK;
}

static void reset(astar_run *r)
{
    key_set_free(&r->set);
    open_list_free(&r->open);
    free(r->key);
    free(r->next);
    free(r->admitted);
    free(r->path);
    r->key = r->next = NULL;
    r->admitted = r->path = NULL;
    r->n_incons = 0;
    r->have_plan = 0;
    r->cut_by_cap = 0;
    r->iteration = 1;
}

/* Write the best plan out and its line; AM_OK. */
static am_status finish(astar_run *r, uint32_t *plan, size_t *length, const char *what,
                        am_error *err)
{
    *length = path_to(r, r->plan_parent, r->plan_module, plan);
    snprintf(err->msg, sizeof err->msg, "%s", what);
    return AM_OK;
}

static am_status no_plan(const astar_run *r, search_end end, am_error *err)
{
    unsigned long long n = r->set.count;
    if (end == SEARCH_STOPPED)
        snprintf(err->msg, sizeof err->msg,
                 "no plan found: interrupted (time limit or signal) after %llu states", n);
    else if (end == SEARCH_BUDGET)
        snprintf(err->msg, sizeof err->msg,
                 "no plan found: the budget of %llu states ran out; this is no proof that none "
                 "exists",
                 (unsigned long long)r->a->max_states);
    else if (r->cut_by_cap)
        snprintf(err->msg, sizeof err->msg,
                 "no plan: %llu states explored, none within %zu modules (the plan buffer) "
                 "reaches the goal; longer plans were not searched",
                 n, r->cap - 1);
    else
        snprintf(err->msg, sizeof err->msg, "no plan: %llu states explored, none reaches the goal",
                 n);
    return err->code = AM_NO_PLAN;
}

/* The anytime search for the fewest modules (under peak_cap). On return
 * with a plan, msg holds the final line. */
static am_status anytime(astar_run *r, search_end *end, char *msg, size_t size, am_error *err)
{
    r->w = r->a->weight;
    for (;;) {
        am_status st = improve(r, 0, end, err);
        if (st != AM_OK)
            return st;
        refresh_plan(r);
        if (*end != SEARCH_DONE || !r->have_plan)
            break;
        if (r->w <= 1) {
            snprintf(msg, size, "a shortest plan: %u modules (proved by the search at w = 1); "
                     "%llu states", r->plan_length, (unsigned long long)r->set.count);
            return AM_OK;
        }
        char b[128];
        double lb = lower_bound(r, KEY_SET_NONE);
        bound_text(r->plan_length, lb, b, sizeof b);
        say(r->a, "w = %g done: the plan of %u modules is %s", r->w, r->plan_length, b);
        if (lb >= r->plan_length) {
            snprintf(msg, size, "a shortest plan: %u modules (proved at w = %g: no state left "
                     "can lead to a shorter one); %llu states", r->plan_length, r->w,
                     (unsigned long long)r->set.count);
            return AM_OK;
        }
        if (!r->a->anytime) {
            snprintf(msg, size, "a plan of %u modules, %s (w = %g, anytime off); %llu states",
                     r->plan_length, b, r->w, (unsigned long long)r->set.count);
            return AM_OK;
        }
        r->w = r->w - r->a->weight_step > 1 ? r->w - r->a->weight_step : 1;
        if ((st = next_iteration(r, err)) != AM_OK)
            return st;
    }
    if (r->have_plan) {
        char b[128];
        bound_text(r->plan_length, lower_bound(r, KEY_SET_NONE), b, sizeof b);
        snprintf(msg, size, "a plan of %u modules, %s; the search at w = %g %s after %llu states",
                 r->plan_length, b, r->w,
                 *end == SEARCH_BUDGET ? "ran out of its state budget" : "was interrupted",
                 (unsigned long long)r->set.count);
    }
    return AM_OK;
}

static am_status search(const astar *a, astar_run *r, uint32_t *plan, size_t *length,
                        am_error *err)
{
    char msg[AM_ERROR_MSG_MAX];
    search_end end = SEARCH_DONE;
    r->peak_cap = INFINITY;
    r->iteration = 1;
    am_status st = run_begin(r, err);
    if (st != AM_OK)
        return st;
    if (!a->peak) {
        open_entry e = entry_of(r, 0, 0);
        if (open_list_push(&r->open, &e) != 0)
            return nomem(r, err);
        if ((st = anytime(r, &end, msg, sizeof msg, err)) != AM_OK)
            return st;
        return r->have_plan ? finish(r, plan, length, msg, err) : no_plan(r, end, err);
    }

    /* Objective peak, first search: the least peak. */
    r->w = 1;
    r->bottleneck = 1;
    open_entry e = entry_of(r, 0, 1);
    if (open_list_push(&r->open, &e) != 0)
        return nomem(r, err);
    if ((st = improve(r, 1, &end, err)) != AM_OK)
        return st;
    refresh_plan(r);
    if (!r->have_plan)
        return no_plan(r, end, err);
    const double least = r->plan_peak;
    const uint32_t len1 = r->plan_length;
    const unsigned long long n1 = r->set.count;
    char cert[512];
    if (end == SEARCH_DONE)
        snprintf(cert, sizeof cert,
                 "least peak torque %.6g N*m, certified: every state reachable with a lower peak "
                 "was explored (%llu states) and none reaches the goal, over this inventory, "
                 "discretisation and configuration filters",
                 least, n1);
    else
        snprintf(cert, sizeof cert,
                 "peak torque %.6g N*m, not certified least: the search %s after %llu states",
                 least, end == SEARCH_BUDGET ? "ran out of its state budget" : "was interrupted",
                 n1);
    say(a, "%s", cert);
    if (end != SEARCH_DONE) {
        *length = path_to(r, r->plan_parent, r->plan_module, plan);
        snprintf(err->msg, sizeof err->msg, "%s; %u modules", cert, len1);
        return AM_OK;
    }
    /* Second search: the fewest modules over steps of peak <= least,
     * starting from the first search's plan. */
    *length = path_to(r, r->plan_parent, r->plan_module, plan);
    reset(r);
    r->bottleneck = 0;
    r->peak_cap = least;
    if ((st = run_begin(r, err)) != AM_OK)
        return st;
    r->have_plan = 1; /* the first search's plan, kept in plan[] */
    r->plan_length = len1;
    r->plan_peak = least;
    r->plan_parent = KEY_SET_NONE;
    e = entry_of(r, 0, 0);
    if (open_list_push(&r->open, &e) != 0)
        return nomem(r, err);
    r->w = a->weight;
    /* Until the second search improves on it, the plan is the first's:
     * plan_parent KEY_SET_NONE says so. */
    for (;;) {
        if ((st = improve(r, 0, &end, err)) != AM_OK)
            return st;
        refresh_plan(r);
        if (end != SEARCH_DONE || r->w <= 1 || !a->anytime)
            break;
        r->w = r->w - a->weight_step > 1 ? r->w - a->weight_step : 1;
        if ((st = next_iteration(r, err)) != AM_OK)
            return st;
    }
    if (r->plan_parent != KEY_SET_NONE)
        *length = path_to(r, r->plan_parent, r->plan_module, plan);
    char b[160];
    if (end == SEARCH_DONE && r->w <= 1)
        snprintf(b, sizeof b, "the fewest modules at that peak: %u (proved)", r->plan_length);
    else
        snprintf(b, sizeof b, "%u modules, the fewest at that peak not proved (%s)",
                 r->plan_length,
                 end == SEARCH_BUDGET ? "budget" : end == SEARCH_STOPPED ? "interrupted"
                                                                          : "anytime off");
    snprintf(err->msg, sizeof err->msg, "%s; %s", cert, b);
    return AM_OK;
}

static am_status astar_run_search(void *inst, const am_search_api *api, am_search *s,
                                  uint32_t *plan, size_t cap, size_t *length, am_error *err)
{
    const astar *a = inst;
    *length = 0;
    if (!AM_SDK_HAS(api, am_search_api, step_peak))
        return am_sdk_fail(err, AM_ERR_PLUGIN,
                           "astar: the search API table is too old (%u bytes, needs %zu: ABI 1.3)",
                           (unsigned)api->size,
                           offsetof(am_search_api, step_peak) + sizeof api->step_peak);
    astar_run r;
    memset(&r, 0, sizeof r);
    r.a = a;
    r.api = api;
    r.s = s;
    r.cap = cap;
    am_status st = search(a, &r, plan, length, err);
    if (st != AM_OK)
        *length = 0;
    run_free(&r);
    return st;
}

/* caps 0: no checkpoints */
AM_SDK_PLANNER(astar_def, "astar", "0.1.0",
               "anytime weighted A* (ARA*): plans with a bound on their length, or the least peak "
               "torque",
               astar_params, N_PARAMS, astar_create, astar_run_search, 0)
