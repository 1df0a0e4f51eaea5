/* The plan simplifier (simplify.h): loops, shortcuts, canonical grasps. */
#include "simplify.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "search_internal.h"

void am_simplify_defaults(am_simplify_config *cfg)
{
    cfg->window = AM_SIMPLIFY_WINDOW;
    cfg->nodes = AM_SIMPLIFY_NODES;
    cfg->budget = AM_SIMPLIFY_BUDGET;
    cfg->canonical = 1;
}

/* ---- a map from state keys to plan indices (open addressing) ------------- */

typedef struct key_map {
    size_t ks, cap, n;
    unsigned char *keys; /* cap keys of ks bytes */
    long *val;           /* -1: empty slot */
} key_map;

static uint64_t hash_key(const unsigned char *k, size_t n)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a */
    for (size_t i = 0; i < n; i++)
        h = (h ^ k[i]) * 1099511628211ull;
    return h ^ (h >> 29);
}

static int map_init(key_map *m, size_t ks, size_t want)
{
    size_t cap = 64;
    while (cap < 2 * want + 2)
        cap *= 2;
    m->ks = ks;
    m->cap = cap;
    m->n = 0;
    m->keys = malloc(cap * ks);
    m->val = malloc(cap * sizeof *m->val);
    if (!m->keys || !m->val)
        return 0;
    for (size_t i = 0; i < cap; i++)
        m->val[i] = -1;
    return 1;
}

static void map_clear(key_map *m)
{
    for (size_t i = 0; i < m->cap; i++)
        m->val[i] = -1;
    m->n = 0;
}

static void map_free(key_map *m)
{
    free(m->keys);
    free(m->val);
}

/* The slot holding key, or the empty slot where it would go. */
static size_t map_find(const key_map *m, const unsigned char *key)
{
    size_t i = (size_t)hash_key(key, m->ks) & (m->cap - 1);
    while (m->val[i] >= 0 && memcmp(m->keys + i * m->ks, key, m->ks) != 0)
        i = (i + 1) & (m->cap - 1);
    return i;
}

static long map_get(const key_map *m, const unsigned char *key)
{
    return m->val[map_find(m, key)];
}

/* Set key's value (v >= 0); the caller keeps n below cap / 2. */
static void map_put(key_map *m, const unsigned char *key, long v)
{
    size_t i = map_find(m, key);
    if (m->val[i] < 0) {
        memcpy(m->keys + i * m->ks, key, m->ks);
        m->n++;
    }
    m->val[i] = v;
}

/* ---- the plan being simplified ----------------------------------------- */

typedef struct simp {
    am_search *s;
    const am_search_api *api;
    const am_simplify_config *cfg;
    am_simplify_result *res;
    size_t ss, ks;
    uint64_t steps0;
    /* The plan (slots), its states (n + 1), their keys, and the modules
     * spent up to each entry (pc[k]: modules of plan[0..k)). */
    uint32_t *plan, *scratch;
    size_t n, cap;
    unsigned char *states, *keys;
    size_t *pc;
    double peak0, power0;
} simp;

static size_t slot_cost(const am_search *s, uint32_t slot)
{
    return am_search_slot_expand(s, slot, NULL, 0);
}

static uint64_t spent(const simp *p)
{
    return am_search_steps(p->s) - p->steps0;
}

static int over_budget(const simp *p)
{
    return p->cfg->budget && spent(p) >= p->cfg->budget;
}

/* Step plan[0..n) from the start into p's states, keys and costs. *ok: each
 * entry was feasible; the plan is cut after the entry that reaches the goal
 * (*goal). */
static am_status walk(simp *p, int *ok, int *goal, am_error *err)
{
    am_status st = p->api->start(p->s, p->states, err);
    *ok = 1;
    *goal = 0;
    p->pc[0] = 0;
    if (st != AM_OK)
        return st;
    p->api->key(p->s, p->states, p->keys);
    for (size_t k = 0; k < p->n; k++) {
        unsigned char *a = p->states + k * p->ss, *b = a + p->ss;
        int sok = 0, sgoal = 0;
        if ((st = p->api->step(p->s, a, p->plan[k], b, &sok, &sgoal, err)) != AM_OK)
            return st;
        if (!sok) {
            *ok = 0;
            p->n = k;
            return AM_OK;
        }
        p->api->key(p->s, b, p->keys + (k + 1) * p->ks);
        p->pc[k + 1] = p->pc[k] + slot_cost(p->s, p->plan[k]);
        if (sgoal) {
            *goal = 1;
            p->n = k + 1;
            return AM_OK;
        }
    }
    return AM_OK;
}

/* Evaluate cand[0..n): does it reach the goal with a peak torque and a power
 * no higher than the input's? */
static am_status acceptable(simp *p, const uint32_t *cand, size_t n, int *yes, am_error *err)
{
    const uint32_t *plans[1] = {cand};
    am_eval e;
    *yes = 0;
    am_status st = p->api->evaluate(p->s, 1, plans, &n, &e, err);
    if (st != AM_OK)
        return st;
    *yes = e.reached && !e.failed && e.peak_torque <= p->peak0 && e.terms.power <= p->power0;
    return AM_OK;
}

/* Take cand[0..n) as the plan and step it again. A plan that no longer
 * reaches the goal (a key that did not pin the whole state) is an internal
 * error: acceptable() said it did. */
static am_status adopt(simp *p, const uint32_t *cand, size_t n, am_error *err)
{
    if (cand != p->plan)
        memmove(p->plan, cand, n * sizeof *cand);
    p->n = n;
    int ok, goal;
    am_status st = walk(p, &ok, &goal, err);
    if (st == AM_OK && (!ok || !goal))
        st = am_fail(err, AM_ERR_INTERNAL, "simplify: an accepted plan does not replay");
    return st;
}

/* ---- 1. loops ------------------------------------------------------------ */

static am_status cut_loops(simp *p, am_error *err)
{
    key_map m;
    if (!map_init(&m, p->ks, p->n + 1)) {
        map_free(&m);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    for (size_t k = 0; k <= p->n; k++)
        map_put(&m, p->keys + k * p->ks, (long)k);
    size_t out = 0, loops = 0, cut = 0;
    for (size_t i = 0; i < p->n;) {
        size_t j = (size_t)map_get(&m, p->keys + i * p->ks);
        if (j > i) {
            loops++;
            cut += p->pc[j] - p->pc[i];
            i = j;
            continue;
        }
        p->scratch[out++] = p->plan[i++];
    }
    map_free(&m);
    if (!loops)
        return AM_OK;
    int yes;
    am_status st = acceptable(p, p->scratch, out, &yes, err);
    if (st != AM_OK || !yes) {
        p->res->refused += st == AM_OK;
        return st;
    }
    p->res->loops += loops;
    p->res->loop_modules += cut;
    return adopt(p, p->scratch, out, err);
}

/* ---- 2. shortcuts ------------------------------------------------------------ */

typedef struct bfs_node {
    long parent; /* node index, -1: the search's root (plan state i) */
    uint32_t slot;
    uint32_t depth;
    int goal; /* reaches every stage: a plan ends there, never expanded */
} bfs_node;

#define AM_SIMPLIFY_CANDIDATES 4

typedef struct shortcut {
    long node;   /* the search node that matches */
    size_t j;    /* the plan state it matches */
    size_t gain; /* modules saved */
} shortcut;

/* Keep the best candidates, at most one per plan state j. */
static void offer(shortcut *c, size_t *nc, long node, size_t j, size_t gain)
{
    for (size_t k = 0; k < *nc; k++)
        if (c[k].j == j)
            return; /* found at a smaller depth already */
    size_t at = *nc;
    if (*nc == AM_SIMPLIFY_CANDIDATES) {
        if (c[*nc - 1].gain >= gain)
            return;
        at = *nc - 1;
    } else {
        (*nc)++;
    }
    c[at] = (shortcut){node, j, gain};
    for (size_t k = at; k > 0 && c[k].gain > c[k - 1].gain; k--) {
        shortcut t = c[k];
        c[k] = c[k - 1];
        c[k - 1] = t;
    }
}

typedef struct bfs_space {
    bfs_node *node;
    unsigned char *state, *key;
    uint32_t *admitted, *path;
    key_map seen, target;
} bfs_space;

/* A bounded breadth-first search from plan state i for any later plan state
 * (or the goal) in fewer modules than the plan spends to get there; the
 * best candidates go to c. */
static am_status search_from(simp *p, bfs_space *w, size_t i, size_t window, shortcut *c,
                             size_t *nc, am_error *err)
{
    const am_search_api *api = p->api;
    const size_t ss = p->ss, ks = p->ks, rest = p->pc[p->n] - p->pc[i];
    *nc = 0;
    if (rest < 2)
        return AM_OK;
    map_clear(&w->target);
    for (size_t j = i + 1; j <= p->n; j++)
        map_put(&w->target, p->keys + j * ks, (long)j); /* the latest j wins */
    map_clear(&w->seen);
    for (size_t j = 0; j <= i; j++)
        map_put(&w->seen, p->keys + j * ks, 0); /* no way back to where the plan was */
    size_t n_nodes = 0, level_start = 0, level_end = 0;
    size_t n_prim = am_search_n_primitive(p->s);
    for (uint32_t depth = 1; depth <= window && depth < rest; depth++) {
        if (*nc && c[0].gain + depth >= rest)
            break; /* nothing deeper can beat the best found */
        size_t from_lo = depth == 1 ? 0 : level_start, from_hi = depth == 1 ? 1 : level_end;
        level_start = n_nodes;
        for (size_t f = from_lo; f < from_hi; f++) {
            if (depth > 1 && w->node[f].goal)
                continue;
            const unsigned char *src =
                depth == 1 ? p->states + i * ss : w->state + f * ss;
            size_t na = api->admitted(p->s, src, w->admitted);
            for (size_t a = 0; a < na; a++) {
                uint32_t slot = w->admitted[a];
                if (slot >= n_prim)
                    continue; /* macros have their own lengths; primitives suffice */
                if (n_nodes >= p->cfg->nodes || over_budget(p))
                    goto done;
                unsigned char *dst = w->state + n_nodes * ss;
                int ok = 0, goal = 0;
                am_status st = api->step(p->s, src, slot, dst, &ok, &goal, err);
                if (st != AM_OK)
                    return st;
                if (!ok)
                    continue;
                api->key(p->s, dst, w->key);
                if (map_get(&w->seen, w->key) >= 0)
                    continue;
                map_put(&w->seen, w->key, 1);
                w->node[n_nodes] = (bfs_node){depth == 1 ? -1 : (long)f, slot, depth, goal};
                long j = goal ? (long)p->n : map_get(&w->target, w->key);
                if (j > (long)i && p->pc[j] - p->pc[i] > depth)
                    offer(c, nc, (long)n_nodes, (size_t)j, p->pc[j] - p->pc[i] - depth);
                n_nodes++;
            }
        }
        level_end = n_nodes;
        if (level_end == level_start)
            break;
    }
done:
    return AM_OK;
}

static am_status shortcuts(simp *p, am_error *err)
{
    bfs_space w = {0};
    am_status st = AM_OK;
    size_t nodes = p->cfg->nodes + 1;
    w.node = malloc(nodes * sizeof *w.node);
    w.state = malloc(nodes * p->ss);
    w.key = malloc(p->ks);
    w.admitted = malloc((p->api->n_modules(p->s) + 1) * sizeof *w.admitted);
    w.path = malloc((p->cfg->window + 1) * sizeof *w.path);
    int maps = map_init(&w.seen, p->ks, nodes + p->cap) && map_init(&w.target, p->ks, p->cap + 1);
    if (!w.node || !w.state || !w.key || !w.admitted || !w.path || !maps) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    /* Shallow searches everywhere first, then deeper ones: the budget goes
     * to the cheap shortcuts of the whole plan before the dear ones. */
    for (size_t window = 2; window <= p->cfg->window && !over_budget(p); window++)
    for (int changed = 1; changed && !over_budget(p);) {
        changed = 0;
        for (size_t i = 0; i < p->n && !over_budget(p); i++) {
            shortcut c[AM_SIMPLIFY_CANDIDATES];
            size_t nc = 0;
            if ((st = search_from(p, &w, i, window, c, &nc, err)) != AM_OK)
                goto out;
            for (size_t k = 0; k < nc; k++) {
                size_t plen = 0;
                for (long v = c[k].node; v >= 0; v = w.node[v].parent)
                    w.path[plen++] = w.node[v].slot;
                size_t m = 0;
                memcpy(p->scratch, p->plan, i * sizeof *p->plan);
                m = i;
                for (size_t q = plen; q > 0; q--)
                    p->scratch[m++] = w.path[q - 1];
                memcpy(p->scratch + m, p->plan + c[k].j, (p->n - c[k].j) * sizeof *p->plan);
                m += p->n - c[k].j;
                if (m > p->cap)
                    continue; /* longer in entries (a macro replaced): no room */
                int yes;
                if ((st = acceptable(p, p->scratch, m, &yes, err)) != AM_OK)
                    goto out;
                if (!yes) {
                    p->res->refused++;
                    continue;
                }
                p->res->shortcuts++;
                p->res->shortcut_modules += c[k].gain;
                if ((st = adopt(p, p->scratch, m, err)) != AM_OK)
                    goto out;
                changed = 1;
                break;
            }
        }
    }
out:
    p->res->budget_spent = over_budget(p);
    free(w.node);
    free(w.state);
    free(w.key);
    free(w.admitted);
    free(w.path);
    map_free(&w.seen);
    map_free(&w.target);
    return st;
}

/* ---- 3. canonical grasps ---------------------------------------------------- */

static am_status canonical(simp *p, am_error *err)
{
    const am_robot_def *d = p->s->def;
    void *robot = p->s->robot[0];
    if (!d->module_action)
        return AM_OK;
    size_t n_prim = am_search_n_primitive(p->s);
    am_module_action *act = malloc((n_prim + 1) * sizeof *act);
    unsigned char *next = malloc(p->ss), *key = malloc(p->ks);
    am_status st = AM_OK;
    if (!act || !next || !key) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (size_t k = 0; k < n_prim; k++)
        d->module_action(robot, am_search_slot_module(p->s, (uint32_t)k), &act[k]);
    memcpy(p->scratch, p->plan, p->n * sizeof *p->plan);
    size_t changed = 0;
    for (size_t k = 0; k < p->n; k++) {
        uint32_t slot = p->plan[k];
        if (slot >= n_prim || act[slot].kind != AM_ACTION_GRASP || act[slot].contact < 0)
            continue;
        for (uint32_t c = 0; c < n_prim; c++) {
            if (act[c].kind != AM_ACTION_GRASP || act[c].contact >= 0 ||
                act[c].limb != act[slot].limb)
                continue;
            int ok = 0, goal = 0;
            if ((st = p->api->step(p->s, p->states + k * p->ss, c, next, &ok, &goal, err)) !=
                AM_OK)
                goto out;
            if (!ok)
                continue;
            p->api->key(p->s, next, key);
            if (memcmp(key, p->keys + (k + 1) * p->ks, p->ks) == 0) {
                p->scratch[k] = c;
                changed++;
                break;
            }
        }
    }
    if (changed) {
        int yes;
        if ((st = acceptable(p, p->scratch, p->n, &yes, err)) != AM_OK)
            goto out;
        if (yes) {
            p->res->canonical += changed;
            st = adopt(p, p->scratch, p->n, err);
        } else {
            p->res->refused++;
        }
    }
out:
    free(act);
    free(next);
    free(key);
    return st;
}

/* ---- the whole ---------------------------------------------------------------- */

static double seconds_since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

am_status am_simplify(am_search *s, const am_simplify_config *cfg, uint32_t *plan, size_t *len,
                      size_t cap, am_simplify_result *out, am_error *err)
{
    memset(out, 0, sizeof *out);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    simp p = {0};
    p.s = s;
    p.api = am_search_table();
    p.cfg = cfg;
    p.res = out;
    p.ss = p.api->state_size(s);
    p.ks = p.api->key_size(s);
    p.steps0 = am_search_steps(s);
    p.cap = *len > cap ? cap : *len;
    p.n = p.cap;
    p.plan = malloc((p.cap + cfg->window + 1) * sizeof *p.plan);
    p.scratch = malloc((p.cap + cfg->window + 1) * sizeof *p.scratch);
    p.states = malloc((p.cap + 1) * p.ss);
    p.keys = malloc((p.cap + 1) * p.ks);
    p.pc = malloc((p.cap + 1) * sizeof *p.pc);
    am_status st = AM_OK;
    if (!p.plan || !p.scratch || !p.states || !p.keys || !p.pc) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    memcpy(p.plan, plan, p.n * sizeof *plan);
    const uint32_t *plans[1] = {p.plan};
    am_eval e;
    if ((st = p.api->evaluate(s, 1, plans, &p.n, &e, err)) != AM_OK)
        goto out;
    if (!e.reached) {
        snprintf(out->why, sizeof out->why, "the plan does not reach the goal");
        goto out;
    }
    p.peak0 = out->peak_from = out->peak_to = e.peak_torque;
    p.power0 = out->power_from = out->power_to = e.terms.power;
    out->from = out->to = (size_t)e.terms.length;
    int ok, goal;
    if ((st = walk(&p, &ok, &goal, err)) != AM_OK)
        goto out;
    if (!ok || !goal) {
        snprintf(out->why, sizeof out->why, "stepping the plan does not reach the goal");
        goto out;
    }
    if ((st = cut_loops(&p, err)) != AM_OK || (st = shortcuts(&p, err)) != AM_OK ||
        (cfg->canonical && (st = canonical(&p, err)) != AM_OK))
        goto out;
    /* The whole result once more, as the plan file will have it. */
    plans[0] = p.plan;
    if ((st = p.api->evaluate(s, 1, plans, &p.n, &e, err)) != AM_OK)
        goto out;
    if (!e.reached || e.peak_torque > p.peak0 || e.terms.power > p.power0 ||
        (size_t)e.terms.length > out->from) {
        st = am_fail(err, AM_ERR_INTERNAL, "simplify: the result is worse than the input");
        goto out;
    }
    out->done = 1;
    out->to = (size_t)e.terms.length;
    out->peak_to = e.peak_torque;
    out->power_to = e.terms.power;
    memcpy(plan, p.plan, p.n * sizeof *plan);
    *len = p.n;
out:
    out->steps = am_search_steps(s) - p.steps0;
    out->seconds = seconds_since(&t0);
    free(p.plan);
    free(p.scratch);
    free(p.states);
    free(p.keys);
    free(p.pc);
    return st;
}
