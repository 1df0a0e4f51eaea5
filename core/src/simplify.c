/* The plan simplifier (simplify.h): loops, shortcuts, canonical grasps. */
#include "simplify.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "search_internal.h"

void am_simplify_defaults(am_simplify_config *cfg)
{
    cfg->window = AM_SIMPLIFY_WINDOW;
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

/* Make room for want keys, keeping those held. */
static int map_grow(key_map *m, size_t want)
{
    if (2 * want + 2 <= m->cap)
        return 1;
    key_map g;
    if (!map_init(&g, m->ks, want)) {
        map_free(&g);
        return 0;
    }
    for (size_t i = 0; i < m->cap; i++)
        if (m->val[i] >= 0) {
            size_t at = map_find(&g, m->keys + i * m->ks);
            memcpy(g.keys + at * g.ks, m->keys + i * m->ks, m->ks);
            g.val[at] = m->val[i];
            g.n++;
        }
    map_free(m);
    *m = g;
    return 1;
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
    /* Modules the simplifier applied itself (evaluations not counted: their
     * cache makes their cost depend on the search's history, and the budget
     * must not, or the result would). */
    uint64_t steps;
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
    return p->steps;
}

static int over_budget(const simp *p)
{
    return p->cfg->budget && spent(p) >= p->cfg->budget;
}

/* Within a corridor search that started with `from` steps spent, may the
 * layer of cost g (of the plan's total) still expand detours? The search
 * goes breadth-first from the start, so with the whole budget open to every
 * layer the plan's first part would take it all and the rest would go home
 * untried; each layer may spend up to its share of what was left, the
 * shares growing with g, and what a layer leaves passes on. */
static int layer_over_budget(const simp *p, uint64_t from, size_t g, size_t total)
{
    if (!p->cfg->budget)
        return 0;
    if (over_budget(p))
        return 1;
    const uint64_t left = p->cfg->budget - from;
    const uint64_t share = (uint64_t)((double)left * (double)(g + 1) / (double)(total + 1));
    return spent(p) >= from + share;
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
        p->steps += slot_cost(p->s, p->plan[k]);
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


/* A state the corridor search holds. */
typedef struct cnode {
    long parent;    /* node it was reached from, -1: the start */
    uint32_t slot;  /* the slot that led here */
    uint32_t h;     /* modules since the last plan state (0: a plan state) */
    size_t g;       /* modules from the start */
    long plan_j;    /* the plan state it is, or -1 */
    int closed, goal;
} cnode;

typedef struct centry {
    size_t g;
    uint32_t h;
    size_t seq; /* first in, first out among equals: deterministic */
    long node;
} centry;

static int centry_less(const centry *a, const centry *b)
{
    if (a->g != b->g)
        return a->g < b->g;
    if (a->h != b->h)
        return a->h < b->h;
    return a->seq < b->seq;
}

typedef struct corridor {
    cnode *node;
    unsigned char *state;
    size_t n, cap;
    centry *heap;
    size_t nh, hcap, seq;
    key_map seen, target;
    unsigned char *key, *next;
} corridor;

static int heap_push(corridor *c, size_t g, uint32_t h, long node)
{
    if (c->nh == c->hcap) {
        size_t cap = c->hcap ? 2 * c->hcap : 1024;
        centry *e = realloc(c->heap, cap * sizeof *e);
        if (!e)
            return 0;
        c->heap = e;
        c->hcap = cap;
    }
    size_t i = c->nh++;
    c->heap[i] = (centry){g, h, c->seq++, node};
    while (i > 0 && centry_less(&c->heap[i], &c->heap[(i - 1) / 2])) {
        centry t = c->heap[i];
        c->heap[i] = c->heap[(i - 1) / 2];
        c->heap[(i - 1) / 2] = t;
        i = (i - 1) / 2;
    }
    return 1;
}

static centry heap_pop(corridor *c)
{
    centry top = c->heap[0];
    c->heap[0] = c->heap[--c->nh];
    for (size_t i = 0;;) {
        size_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < c->nh && centry_less(&c->heap[l], &c->heap[m]))
            m = l;
        if (r < c->nh && centry_less(&c->heap[r], &c->heap[m]))
            m = r;
        if (m == i)
            break;
        centry t = c->heap[i];
        c->heap[i] = c->heap[m];
        c->heap[m] = t;
        i = m;
    }
    return top;
}

/* Offer state (its key in c->key) reached from node `from` by slot at cost
 * g, h modules off the plan. Returns 0 when out of room. */
static int reach(simp *p, corridor *c, long from, uint32_t slot, size_t g, uint32_t h,
                 const unsigned char *state, int goal)
{
    long j = map_get(&c->target, c->key);
    if (j >= 0)
        h = 0;
    long v = map_get(&c->seen, c->key);
    if (v < 0) {
        if (c->n == c->cap) {
            size_t cap = 2 * c->cap;
            cnode *nn = realloc(c->node, cap * sizeof *nn);
            if (nn)
                c->node = nn;
            unsigned char *ns = nn ? realloc(c->state, cap * p->ss) : NULL;
            if (!ns)
                return 0;
            c->state = ns;
            c->cap = cap;
            if (!map_grow(&c->seen, cap))
                return 0;
        }
        v = (long)c->n++;
        map_put(&c->seen, c->key, v);
        memcpy(c->state + (size_t)v * p->ss, state, p->ss);
        c->node[v] = (cnode){from, slot, h, g, j, 0, goal};
    } else {
        cnode *x = &c->node[v];
        if (x->closed || x->g < g || (x->g == g && x->h <= h))
            return 1;
        x->parent = from;
        x->slot = slot;
        x->g = g;
        x->h = h;
    }
    return heap_push(c, g, h, v);
}

/* A layer's work space: its nodes, their admitted slots, and the steps to
 * take, each with its result state. */
typedef struct layer {
    long *node;
    size_t n, cap;
    uint32_t *adm;       /* n_slots entries a node */
    am_expand_item *item;
    size_t n_item, cap_item;
    unsigned char *next; /* ss bytes an item */
    int *expands;        /* the node's own modules are tried */
} layer;

static void layer_free(layer *l)
{
    free(l->node);
    free(l->adm);
    free(l->item);
    free(l->next);
    free(l->expands);
}

static int layer_nodes(layer *l, size_t n, size_t n_slots)
{
    if (n <= l->cap)
        return 1;
    size_t cap = 2 * n;
    long *nd = realloc(l->node, cap * sizeof *nd);
    if (nd)
        l->node = nd;
    uint32_t *ad = nd ? realloc(l->adm, cap * n_slots * sizeof *ad) : NULL;
    if (ad)
        l->adm = ad;
    int *ex = ad ? realloc(l->expands, cap * sizeof *ex) : NULL;
    if (!ex)
        return 0;
    l->expands = ex;
    l->cap = cap;
    return 1;
}

static am_expand_item *layer_item(layer *l, size_t ss)
{
    if (l->n_item == l->cap_item) {
        size_t cap = l->cap_item ? 2 * l->cap_item : 256;
        am_expand_item *it = realloc(l->item, cap * sizeof *it);
        if (!it)
            return NULL;
        l->item = it;
        unsigned char *nx = realloc(l->next, cap * ss);
        if (!nx)
            return NULL;
        l->next = nx;
        l->cap_item = cap;
    }
    am_expand_item *it = &l->item[l->n_item++];
    memset(it, 0, sizeof *it);
    return it;
}

/* The shortest plan from the start to the goal that never strays more than
 * window modules from a state of the plan (a bounded breadth-first search
 * from every plan state at once, for any later plan state or the goal; plan
 * steps are edges too) and whose every step keeps the peak torque within
 * the input's. Leaves it in p->scratch[0..*m), or *m = 0 if none shorter
 * was found. Off-plan states stop being expanded once the budget or the
 * memory is spent; the plan's own steps still carry the search home.
 *
 * States leave the open list in (g, h, first in) order, one layer of equal
 * g at a time: a layer's steps (every child has a larger g) run at once on
 * the run's --jobs threads (am_search_expand), and their results are
 * offered in the order the one-at-a-time search would offer them, so the
 * result and the budget's use are the same for any --jobs. */
static am_status corridor_search(simp *p, corridor *c, layer *l, size_t *m, am_error *err)
{
    const am_search_api *api = p->api;
    const size_t ss = p->ss, n_prim = am_search_n_primitive(p->s);
    const size_t n_slots = api->n_modules(p->s);
    *m = 0;
    c->n = c->nh = c->seq = 0;
    map_clear(&c->seen);
    map_clear(&c->target);
    for (size_t j = 0; j <= p->n; j++)
        map_put(&c->target, p->keys + j * p->ks, (long)j);
    memcpy(c->key, p->keys, p->ks);
    if (!reach(p, c, -1, 0, 0, 0, p->states, 0))
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    int room = 1;
    long goal = -1;
    am_status st = AM_OK;
    const uint64_t from = spent(p);
    const size_t total = p->pc[p->n];
    while (c->nh && goal < 0) {
        /* The layer: every live entry of the least g, in pop order. */
        const size_t g = c->heap[0].g;
        l->n = 0;
        while (c->nh && c->heap[0].g == g) {
            centry e = heap_pop(c);
            cnode *x = &c->node[e.node];
            if (x->closed || x->g != e.g || x->h != e.h)
                continue; /* a stale entry */
            x->closed = 1;
            if (x->goal) {
                goal = e.node;
                break;
            }
            if (!layer_nodes(l, l->n + 1, n_slots))
                return am_fail(err, AM_ERR_NOMEM, "out of memory");
            l->node[l->n++] = e.node;
        }
        if (goal >= 0)
            break;
        /* The admitted modules of the nodes that may expand (none once the
         * budget is spent: it only grows). */
        l->n_item = 0;
        if (room && !layer_over_budget(p, from, g, total))
            for (size_t i = 0; i < l->n; i++) {
                if (c->node[l->node[i]].h + 1 > p->cfg->window)
                    continue;
                am_expand_item *it = layer_item(l, ss);
                if (!it)
                    return am_fail(err, AM_ERR_NOMEM, "out of memory");
                it->state = c->state + (size_t)l->node[i] * ss;
                it->admit = 1;
                it->admitted = l->adm + i * n_slots;
                it->node = i;
            }
        if ((st = am_search_expand(p->s, l->n_item, l->item, err)) != AM_OK)
            return st;
        for (size_t i = 0; i < l->n; i++)
            l->expands[i] = -1; /* no admitted set: does not expand */
        for (size_t k = 0; k < l->n_item; k++)
            l->expands[l->item[k].node] = (int)l->item[k].n_admitted;
        /* Which steps the one-at-a-time search would take, with its
         * budget: each node's plan step, then its own modules while the
         * budget lasts. */
        l->n_item = 0;
        for (size_t i = 0; i < l->n; i++) {
            const cnode *x = &c->node[l->node[i]];
            const unsigned char *state = c->state + (size_t)l->node[i] * ss;
            if (x->plan_j >= 0 && (size_t)x->plan_j < p->n) {
                am_expand_item *it = layer_item(l, ss);
                if (!it)
                    return am_fail(err, AM_ERR_NOMEM, "out of memory");
                it->state = state;
                it->slot = p->plan[x->plan_j];
                p->steps += slot_cost(p->s, it->slot);
            }
            if (l->expands[i] < 0 || layer_over_budget(p, from, g, total)) {
                l->expands[i] = 0;
                continue;
            }
            size_t first = l->n_item;
            const uint32_t *adm = l->adm + i * n_slots;
            for (int a = 0; a < l->expands[i]; a++) {
                if (adm[a] >= n_prim)
                    continue; /* macros have their own lengths; primitives suffice */
                am_expand_item *it = layer_item(l, ss);
                if (!it)
                    return am_fail(err, AM_ERR_NOMEM, "out of memory");
                it->state = state;
                it->slot = adm[a];
                p->steps += slot_cost(p->s, it->slot);
            }
            l->expands[i] = (int)(l->n_item - first);
        }
        for (size_t k = 0; k < l->n_item; k++)
            l->item[k].next = l->next + k * ss;
        if ((st = am_search_expand(p->s, l->n_item, l->item, err)) != AM_OK)
            return st;
        /* Offer the results in the same order. */
        size_t k = 0;
        for (size_t i = 0; i < l->n; i++) {
            const long v = l->node[i];
            const size_t gv = c->node[v].g;
            const uint32_t h = c->node[v].h;
            const long plan_j = c->node[v].plan_j;
            if (plan_j >= 0 && (size_t)plan_j < p->n) {
                const am_expand_item *it = &l->item[k++];
                if (it->ok) {
                    api->key(p->s, it->next, c->key);
                    if (!reach(p, c, v, it->slot, gv + slot_cost(p->s, it->slot), 0, it->next,
                               it->goal))
                        room = 0;
                }
            }
            for (int a = 0; a < l->expands[i]; a++) {
                const am_expand_item *it = &l->item[k++];
                if (!room || !it->ok || it->peak > p->peak0)
                    continue;
                api->key(p->s, it->next, c->key);
                long j = map_get(&c->target, c->key);
                if (j < 0 && !it->goal && h + 1 >= p->cfg->window)
                    continue; /* would have to stop off the plan */
                if (!reach(p, c, v, it->slot, gv + 1, h + 1, it->next, it->goal))
                    room = 0;
            }
        }
    }
    if (goal < 0 || c->node[goal].g >= p->pc[p->n])
        return AM_OK;
    size_t len = 0;
    for (long v = goal; v > 0; v = c->node[v].parent)
        len++;
    if (len > p->cap)
        return AM_OK;
    size_t k = len;
    for (long v = goal; v > 0; v = c->node[v].parent)
        p->scratch[--k] = c->node[v].slot;
    *m = len;
    return AM_OK;
}

static am_status shortcuts(simp *p, am_error *err)
{
    corridor c = {0};
    layer l = {0};
    am_status st = AM_OK;
    c.cap = 4096 + p->cap;
    c.node = malloc(c.cap * sizeof *c.node);
    c.state = malloc(c.cap * p->ss);
    c.key = malloc(p->ks);
    c.next = malloc(p->ss);
    int maps = map_init(&c.seen, p->ks, c.cap) && map_init(&c.target, p->ks, p->cap + 1);
    if (!c.node || !c.state || !c.key || !c.next || !maps) {
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        goto out;
    }
    /* Again on the shorter plan (a new corridor) until one changes nothing. */
    while (!over_budget(p)) {
        size_t m = 0, before = p->pc[p->n];
        if ((st = corridor_search(p, &c, &l, &m, err)) != AM_OK)
            goto out;
        if (!m)
            break;
        int yes;
        if ((st = acceptable(p, p->scratch, m, &yes, err)) != AM_OK)
            goto out;
        if (!yes) {
            p->res->refused++;
            break;
        }
        /* Count the segments that changed: runs of the new plan off the old. */
        size_t segs = 0;
        {
            key_map *old = &c.target; /* still the old plan's keys */
            unsigned char *st0 = malloc(p->ss);
            int off = 0;
            if (!st0) {
                st = am_fail(err, AM_ERR_NOMEM, "out of memory");
                goto out;
            }
            p->api->start(p->s, st0, err);
            for (size_t k = 0; k < m; k++) {
                int ok, gl;
                p->steps += slot_cost(p->s, p->scratch[k]);
                p->api->step(p->s, st0, p->scratch[k], c.next, &ok, &gl, err);
                memcpy(st0, c.next, p->ss);
                p->api->key(p->s, st0, c.key);
                int on = map_get(old, c.key) >= 0 || gl;
                if (!on && !off)
                    segs++;
                off = !on;
            }
            free(st0);
        }
        if ((st = adopt(p, p->scratch, m, err)) != AM_OK)
            goto out;
        p->res->shortcuts += segs ? segs : 1;
        p->res->shortcut_modules += before - p->pc[p->n];
    }
out:
    p->res->budget_spent = over_budget(p);
    free(c.node);
    free(c.state);
    free(c.key);
    free(c.next);
    free(c.heap);
    map_free(&c.seen);
    map_free(&c.target);
    layer_free(&l);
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
            p->steps++;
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
    out->steps = p.steps;
    out->seconds = seconds_since(&t0);
    free(p.plan);
    free(p.scratch);
    free(p.states);
    free(p.keys);
    free(p.pc);
    return st;
}

/* ---- the command's use ---------------------------------------------------------- */

am_status am_search_api_simplify(am_search *s, uint32_t *plan, size_t *len, size_t cap,
                                 int *changed, am_error *err)
{
    *changed = 0;
    if (s->cfg.simplify_off || s->cfg.simplify_window < 1)
        return AM_OK;
    am_simplify_config c;
    am_simplify_defaults(&c);
    c.window = s->cfg.simplify_window;
    c.budget = s->cfg.simplify_budget;
    c.canonical = s->cfg.simplify_canonical;
    am_simplify_result r;
    size_t before = *len;
    am_status st = am_simplify(s, &c, plan, len, cap, &r, err);
    *changed = st == AM_OK && r.done && (*len != before || r.canonical > 0);
    if (st == AM_OK && r.done) {
        uint32_t *keep = realloc(s->simplified, (*len ? *len : 1) * sizeof *keep);
        if (keep) {
            memcpy(keep, plan, *len * sizeof *keep);
            s->simplified = keep;
            s->simplified_len = *len;
            s->simplified_res = r;
        }
    }
    return st;
}

/* The planner's plan is the one the search API's simplify returned last:
 * that result stands (searching it again finds what the budget allowed
 * the first time, at the same cost). */
static int already_simplified(const am_search *s, const uint32_t *plan, size_t len)
{
    return s->simplified && s->simplified_len == len &&
           memcmp(s->simplified, plan, len * sizeof *plan) == 0;
}

am_status am_simplify_run(const am_options *o, am_search *s, uint32_t *plan, size_t *len,
                          size_t cap, am_simplify_result *r, FILE *f, am_error *err)
{
    am_simplify_config c;
    am_simplify_defaults(&c);
    c.window = (size_t)o->simplify_window;
    c.budget = (uint64_t)o->simplify_budget;
    c.canonical = !o->no_canonical;
    am_status st = AM_OK;
    if (already_simplified(s, plan, *len))
        *r = s->simplified_res;
    else
        st = am_simplify(s, &c, plan, len, cap, r, err);
    if (st == AM_OK && r->done)
        fprintf(f, "simplified: %zu -> %zu modules (%zu loop%s, %zu shortcut%s, %zu canonical "
                   "grab%s; %llu robot steps, %.2f s%s)\n",
                r->from, r->to, r->loops, r->loops == 1 ? "" : "s", r->shortcuts,
                r->shortcuts == 1 ? "" : "s", r->canonical, r->canonical == 1 ? "" : "s",
                (unsigned long long)r->steps, r->seconds,
                r->budget_spent ? "; budget spent" : "");
    else if (st == AM_OK)
        fprintf(f, "not simplified: %s\n", r->why);
    return st;
}

am_status am_simplify_replayed(const am_options *o, am_search *s, uint32_t *modules, size_t *n,
                               size_t cap, am_simplify_result *r, FILE *f, am_error *err)
{
    size_t len = *n < cap ? *n : cap;
    uint32_t *slots = calloc(len + 1, sizeof *slots);
    if (!slots)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    am_status st = AM_OK;
    for (size_t i = 0; i < len; i++) {
        long slot = am_search_module_slot(s, modules[i]);
        if (slot < 0) {
            snprintf(r->why, sizeof r->why, "module %zu is one the task's filters remove", i + 1);
            fprintf(f, "not simplified: %s\n", r->why);
            goto out;
        }
        slots[i] = (uint32_t)slot;
    }
    if ((st = am_simplify_run(o, s, slots, &len, len, r, f, err)) != AM_OK || !r->done)
        goto out;
    for (size_t i = 0; i < len; i++)
        modules[i] = am_search_slot_module(s, slots[i]);
    *n = len;
out:
    free(slots);
    return st;
}
