/* The plan evaluator: simulate plans on the run's --jobs threads and score
 * them, with a cache of the simulated states of the prefixes evaluated
 * recently; and the growth walks (the search API's grow) on the same threads.
 *
 * The cache is a tree (a trie) of states: a node is the state after its
 * parent's plus one search slot, found by hashing (parent, slot), and holds
 * a checkpoint, the robot state and the running sums (am_acc) after it. A
 * plan walks down from the root (the start state) as far as its prefix is
 * cached and is simulated only from there; continuing from a checkpoint
 * performs the same floating-point operations in the same order as
 * simulating from the start, so the cache changes speed, never results.
 * Records share their prefixes, so an evaluation costs its new tail and the
 * memory follows the distinct states, not plan length squared.
 *
 * During a batch the tree is only read (and its nodes' batch stamps set);
 * each plan's new states wait in its own list and enter the tree after the
 * batch, in plan order. A walk stamps every node it passes, so a node is
 * never stamped later than its parent: evicting the nodes no walk passed in
 * the last AM_CACHE_KEEP_BATCHES batches never orphans a kept one.
 */
#include <stdlib.h>
#include <string.h>

#include "search_internal.h"
#include "thread_pool.h"

#define AM_CACHE_KEEP_BATCHES 2
/* The checkpoints the tree may hold, in bytes: it stays useful (a GA's
 * population of tails is far smaller) and the run's memory bounded (the
 * polish of a long plan would otherwise keep every deletion's tail). */
#define AM_CACHE_BYTES ((size_t)16 << 20)
/* New states a plan may add in one batch, at least. */
#define AM_CACHE_MIN_NEW 64
#define NONE UINT32_MAX

typedef struct cache_node {
    uint32_t parent; /* NONE for the root; a free node: the next free one */
    uint32_t slot;   /* the search slot applied after parent; NONE: free */
    atomic_uint_fast64_t last; /* the last batch whose walk passed it */
} cache_node;

/* A table entry holds its key, so a probe reads no node. */
typedef struct cache_entry {
    uint32_t parent, slot;
    uint32_t node; /* node index + 1; 0: an empty entry */
} cache_entry;

struct am_cache {
    size_t cps;              /* checkpoint bytes: am_acc, then the robot state */
    cache_node *node;        /* node 0 is the root, the start state */
    unsigned char *cp;       /* cps bytes per node */
    size_t n_node, cap_node; /* nodes ever used (live or free), room */
    uint32_t free_head;
    size_t n_live, max_live; /* live nodes, root included; the most allowed */
    size_t added;            /* nodes made since the last sweep */
    cache_entry *table;      /* open addressing, linear probing */
    size_t mask;             /* table capacity - 1 */
};

/* What a plan simulated past the cached prefix, waiting to enter the tree. */
typedef struct pending {
    uint32_t hit;          /* the node the new states continue */
    const uint32_t *slots; /* their slots */
    size_t n, cap;
    unsigned char *cps;    /* n checkpoints */
} pending;

struct am_worker {
    unsigned char *a, *b, *t; /* search states (stage at the end) */
    uint8_t *keep;            /* n_modules: the filters' verdict */
    uint32_t *adm;            /* n_slots: admitted slots */
};

static uint64_t mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static size_t home(const am_cache *c, uint32_t parent, uint32_t slot)
{
    return mix(((uint64_t)parent << 32 | slot) + 0x9E3779B97F4A7C15ull) & c->mask;
}

static unsigned char *cp_of(const am_cache *c, uint32_t i) { return c->cp + (size_t)i * c->cps; }

static uint32_t cache_find(const am_cache *c, uint32_t parent, uint32_t slot)
{
    if (!c->table)
        return NONE;
    for (size_t k = home(c, parent, slot); c->table[k].node; k = (k + 1) & c->mask)
        if (c->table[k].parent == parent && c->table[k].slot == slot)
            return c->table[k].node - 1;
    return NONE;
}

static void stamp(am_cache *c, uint32_t i, uint64_t clock)
{
    if (atomic_load_explicit(&c->node[i].last, memory_order_relaxed) != clock)
        atomic_store_explicit(&c->node[i].last, clock, memory_order_relaxed);
}

/* The deepest cached node along plan (0, the root, if none) and its depth;
 * stamps every node passed. Only reads the tree: safe during a batch. */
static uint32_t cache_walk(am_cache *c, const uint32_t *plan, size_t len, uint64_t clock,
                           size_t *depth)
{
    uint32_t at = 0;
    size_t d = 0;
    for (; d < len; d++) {
        uint32_t next = cache_find(c, at, plan[d]);
        if (next == NONE)
            break;
        stamp(c, next, clock);
        at = next;
    }
    *depth = d;
    return at;
}

static void table_put(am_cache *c, uint32_t i)
{
    size_t k = home(c, c->node[i].parent, c->node[i].slot);
    while (c->table[k].node)
        k = (k + 1) & c->mask;
    c->table[k] = (cache_entry){c->node[i].parent, c->node[i].slot, i + 1};
}

static int table_grow(am_cache *c)
{
    size_t cap = c->table ? 2 * (c->mask + 1) : 1024;
    cache_entry *t = calloc(cap, sizeof *t);
    if (!t)
        return 0;
    free(c->table);
    c->table = t;
    c->mask = cap - 1;
    for (uint32_t i = 1; i < c->n_node; i++)
        if (c->node[i].slot != NONE)
            table_put(c, i);
    return 1;
}

/* Remove node i's entry, moving later entries of its probe chain back
 * (linear probing's deletion without tombstones, Knuth's algorithm R). */
static void table_del(am_cache *c, uint32_t i)
{
    size_t h = home(c, c->node[i].parent, c->node[i].slot);
    while (c->table[h].node != i + 1)
        h = (h + 1) & c->mask;
    c->table[h].node = 0;
    for (size_t j = (h + 1) & c->mask; c->table[j].node; j = (j + 1) & c->mask) {
        size_t k = home(c, c->table[j].parent, c->table[j].slot);
        /* The entry at j may fill the hole unless its home is in (h, j]. */
        int stays = h <= j ? (h < k && k <= j) : (h < k || k <= j);
        if (!stays) {
            c->table[h] = c->table[j];
            c->table[j].node = 0;
            h = j;
        }
    }
}

/* A node for (parent, slot) holding checkpoint cp: the one there is, else a
 * new one. NONE when the cache is full or out of memory (it is only speed).
 * Between batches only. */
static uint32_t cache_insert(am_cache *c, uint32_t parent, uint32_t slot, const void *cp,
                             uint64_t clock)
{
    uint32_t i = cache_find(c, parent, slot);
    if (i != NONE) {
        stamp(c, i, clock);
        return i;
    }
    if (c->n_live >= c->max_live)
        return NONE;
    if (2 * (c->n_live + 1) > (c->table ? c->mask + 1 : 0) && !table_grow(c))
        return NONE;
    if (c->free_head != NONE) {
        i = c->free_head;
        c->free_head = c->node[i].parent;
    } else {
        if (c->n_node == c->cap_node) {
            size_t cap = 2 * c->cap_node;
            cache_node *n = realloc(c->node, cap * sizeof *n);
            if (!n)
                return NONE;
            c->node = n;
            unsigned char *p = realloc(c->cp, cap * c->cps);
            if (!p)
                return NONE;
            c->cp = p;
            c->cap_node = cap;
        }
        i = (uint32_t)c->n_node++;
    }
    c->node[i].parent = parent;
    c->node[i].slot = slot;
    atomic_init(&c->node[i].last, clock);
    memcpy(cp_of(c, i), cp, c->cps);
    table_put(c, i);
    c->n_live++;
    c->added++;
    return i;
}

/* Evict the nodes no walk passed in the last AM_CACHE_KEEP_BATCHES batches.
 * A sweep reads every node, so it runs only once the nodes made since the
 * last one are half as many as the live ones, or the tree is nearly full:
 * its cost follows the insertions, and the tree holds at most about 1.5
 * times the states of the last batches. */
static void cache_sweep(am_cache *c, uint64_t clock)
{
    if (2 * c->added < c->n_live && 4 * c->n_live < 3 * c->max_live)
        return;
    c->added = 0;
    for (uint32_t i = 1; i < c->n_node; i++) {
        cache_node *n = &c->node[i];
        if (n->slot == NONE || atomic_load(&n->last) + AM_CACHE_KEEP_BATCHES > clock)
            continue;
        table_del(c, i);
        n->slot = NONE;
        n->parent = c->free_head;
        c->free_head = i;
        c->n_live--;
    }
}

static void cache_free(am_cache *c)
{
    if (!c)
        return;
    free(c->node);
    free(c->cp);
    free(c->table);
    free(c);
}

static am_cache *cache_new(const am_search *s)
{
    am_cache *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->cps = (sizeof(am_acc) + s->robot_size + 7) / 8 * 8;
    c->cap_node = 256;
    c->node = calloc(c->cap_node, sizeof *c->node);
    c->cp = calloc(c->cap_node, c->cps);
    if (!c->node || !c->cp) {
        cache_free(c);
        return NULL;
    }
    c->max_live = AM_CACHE_BYTES / (c->cps + sizeof(cache_node) + 2 * sizeof(cache_entry));
    if (c->max_live < 1024)
        c->max_live = 1024;
    c->free_head = NONE;
    c->node[0].parent = NONE;
    c->node[0].slot = 0;
    atomic_init(&c->node[0].last, UINT64_MAX - AM_CACHE_KEEP_BATCHES);
    memcpy(c->cp, &s->start_acc, sizeof s->start_acc);
    memcpy(c->cp + sizeof(am_acc), s->start, s->robot_size);
    c->n_node = c->n_live = 1;
    return c;
}

static void cache_load(const am_search *s, uint32_t i, am_acc *acc, unsigned char *rs)
{
    const unsigned char *cp = cp_of(s->cache, i);
    memcpy(acc, cp, sizeof *acc);
    memcpy(rs, cp + sizeof(am_acc), s->robot_size);
}

/* ---- set-up ----------------------------------------------------------------- */

static void workers_free(am_search *s)
{
    if (!s->workers)
        return;
    for (unsigned w = 0; w < s->jobs; w++) {
        free(s->workers[w].a);
        free(s->workers[w].b);
        free(s->workers[w].t);
        free(s->workers[w].keep);
        free(s->workers[w].adm);
    }
    free(s->workers);
    s->workers = NULL;
}

am_status am_eval_init(am_search *s, am_error *err)
{
    s->cache = cache_new(s);
    s->workers = calloc(s->jobs, sizeof *s->workers);
    if (!s->cache || !s->workers)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    for (unsigned w = 0; w < s->jobs; w++) {
        am_worker *k = &s->workers[w];
        k->a = calloc(1, s->state_size);
        k->b = calloc(1, s->state_size);
        k->t = calloc(1, s->state_size);
        k->keep = calloc(s->ses->n_modules + 1, 1);
        k->adm = calloc(s->n_slots + 1, sizeof *k->adm);
        if (!k->a || !k->b || !k->t || !k->keep || !k->adm)
            return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    return AM_OK;
}

void am_eval_free(am_search *s)
{
    am_pool_free(s->pool);
    s->pool = NULL;
    workers_free(s);
    cache_free(s->cache);
    s->cache = NULL;
}

/* ---- one plan ------------------------------------------------------------------ */

static int pending_start(const am_search *s, pending *p, uint32_t hit, const uint32_t *slots,
                         size_t most)
{
    p->hit = hit;
    p->slots = slots;
    p->n = 0;
    p->cap = most;
    p->cps = most ? malloc(most * s->cache->cps) : NULL;
    if (most && !p->cps)
        p->cap = 0; /* nothing is cached; the result is the same */
    return 1;
}

static void pending_push(const am_search *s, pending *p, const am_acc *acc,
                         const unsigned char *rs)
{
    if (p->n >= p->cap)
        return;
    unsigned char *cp = p->cps + p->n++ * s->cache->cps;
    memcpy(cp, acc, sizeof *acc);
    memcpy(cp + sizeof(am_acc), rs, s->robot_size);
}

static void finish(am_search *s, void *robot, const unsigned char *rs, const am_acc *acc,
                   int failed, size_t used, am_eval *out)
{
    memset(out, 0, sizeof *out);
    am_search_terms(s, robot, rs, acc, failed, &out->terms);
    out->fitness = s->fitness_def->score(s->fitness, &out->terms);
    out->used = used; /* through the failing or goal-reaching entry, else len */
    out->failed = failed;
    out->reached = (int)acc->goal;
    out->peak_torque = acc->peak;
}

/* Simulate plan[*at..len) on from acc and w's state a, until an entry
 * fails or the goal is reached, the new states going to p. */
static am_status run_entries(am_search *s, unsigned w, const uint32_t *plan, size_t len,
                             size_t *at, am_acc *acc, int *failed, pending *p, am_error *err)
{
    am_worker *k = &s->workers[w];
    for (; *at < len && !acc->goal && !*failed; ++*at) {
        am_status st = am_search_apply_slot(s, s->robot[w], plan[*at], k->a, k->b, acc, failed,
                                            err);
        if (st != AM_OK)
            return st;
        if (!*failed)
            pending_push(s, p, acc, k->a);
    }
    return AM_OK;
}

static am_status eval_one(am_search *s, unsigned w, const uint32_t *plan, size_t len,
                          size_t cap_new, uint64_t clock, pending *p, am_eval *out,
                          am_error *err)
{
    am_worker *k = &s->workers[w];
    size_t from;
    uint32_t hit = cache_walk(s->cache, plan, len, clock, &from);
    am_acc acc;
    cache_load(s, hit, &acc, k->a);
    if (from)
        atomic_fetch_add(&s->cached_steps, acc.steps);
    pending_start(s, p, hit, plan + from, len - from < cap_new ? len - from : cap_new);
    int failed = 0;
    size_t at = from;
    am_status st = run_entries(s, w, plan, len, &at, &acc, &failed, p, err);
    if (st == AM_OK)
        finish(s, s->robot[w], k->a, &acc, failed, at, out);
    return st;
}

/* ---- one growth walk ---------------------------------------------------------- */

/* The walk's random stream: splitmix64 from the request's seed. */
static uint64_t walk_next(uint64_t *x)
{
    *x += 0x9E3779B97F4A7C15ull;
    return mix(*x);
}

/* Uniform in [0, n), n >= 1, by rejection (no modulo bias). */
static uint64_t walk_below(uint64_t *x, uint64_t n)
{
    uint64_t lim = UINT64_MAX - UINT64_MAX % n, v;
    do
        v = walk_next(x);
    while (v >= lim);
    return v % n;
}

static am_status grow_one(am_search *s, unsigned w, am_grow_request *r, size_t cap_new,
                          uint64_t clock, pending *p, am_error *err)
{
    am_worker *k = &s->workers[w];
    am_cache *c = s->cache;
    if (r->head_len) /* head may be NULL then */
        memcpy(r->out, r->head, r->head_len * sizeof *r->out);
    size_t from;
    uint32_t node = cache_walk(c, r->out, r->head_len, clock, &from);
    am_acc acc;
    cache_load(s, node, &acc, k->a);
    if (from)
        atomic_fetch_add(&s->cached_steps, acc.steps);
    size_t most = r->head_len - from + r->max_tail;
    pending_start(s, p, node, r->out + from, most < cap_new ? most : cap_new);
    int failed = 0;
    size_t at = from;
    am_status st = run_entries(s, w, r->out, r->head_len, &at, &acc, &failed, p, err);
    if (st != AM_OK)
        return st;
    size_t len = r->head_len;
    if (!failed && !acc.goal) {
        /* The walk's node in the tree while its states are all cached. */
        uint32_t tn = from == r->head_len ? node : NONE;
        uint64_t x = r->seed;
        while (len < r->head_len + r->max_tail && !acc.goal) {
            *am_search_stage_of(s, k->a) = acc.stage;
            size_t n_adm = am_search_admitted(s, s->robot[w], k->keep, k->a, k->adm);
            size_t tries = n_adm < r->tries ? n_adm : r->tries;
            int ok = 0;
            for (size_t t = 0; t < tries && !ok; t++) {
                /* Partial Fisher-Yates: each try is a module not tried yet. */
                size_t j = t + (size_t)walk_below(&x, n_adm - t);
                uint32_t m = k->adm[j];
                k->adm[j] = k->adm[t];
                k->adm[t] = m;
                uint32_t child = tn != NONE ? cache_find(c, tn, m) : NONE;
                if (child != NONE) {
                    uint64_t before = acc.steps;
                    stamp(c, child, clock);
                    cache_load(s, child, &acc, k->a);
                    atomic_fetch_add(&s->cached_steps, acc.steps - before);
                    tn = child;
                    p->hit = child;
                    p->slots = r->out + len + 1;
                    ok = 1;
                } else {
                    am_acc next = acc;
                    int fl = 0;
                    memcpy(k->t, k->a, s->robot_size);
                    st = am_search_apply_slot(s, s->robot[w], m, k->t, k->b, &next, &fl, err);
                    if (st != AM_OK)
                        return st;
                    if (!fl) {
                        unsigned char *tmp = k->a;
                        k->a = k->t;
                        k->t = tmp;
                        acc = next;
                        tn = NONE;
                        pending_push(s, p, &acc, k->a);
                        ok = 1;
                    }
                }
                if (ok)
                    r->out[len++] = m;
            }
            if (!ok)
                break;
        }
        at = len;
    }
    r->out_len = len;
    finish(s, s->robot[w], k->a, &acc, failed, at, &r->eval);
    return AM_OK;
}

/* ---- a batch on the pool -------------------------------------------------------- */

typedef struct batch {
    am_search *s;
    size_t n;
    const uint32_t *const *plans; /* evaluate, or */
    const size_t *lengths;
    am_eval *out;
    am_grow_request *req;         /* grow */
    pending *pend;
    size_t cap_new;
    uint64_t clock;
    atomic_size_t next;
    am_status *status; /* per item */
    am_error *errors;  /* per item, where status != AM_OK */
} batch;

static void batch_work(void *arg, unsigned w)
{
    batch *b = arg;
    for (;;) {
        size_t i = atomic_fetch_add(&b->next, 1);
        if (i >= b->n)
            break;
        if (b->req)
            b->status[i] = grow_one(b->s, w, &b->req[i], b->cap_new, b->clock, &b->pend[i],
                                    &b->errors[i]);
        else
            b->status[i] = eval_one(b->s, w, b->plans[i], b->lengths[i], b->cap_new, b->clock,
                                    &b->pend[i], &b->out[i], &b->errors[i]);
    }
}

/* Run fn over n items on the pool (made at the first batch that can use two
 * workers) or, for one item or one job, on this thread; then the first
 * item's failure, in item order (status and errors: n entries, errors read
 * only where status is not AM_OK). *ran: the items ran (the pool could be
 * made), whether or not one of them failed. */
static am_status run_items(am_search *s, size_t n, am_pool_fn fn, void *arg,
                           const am_status *status, const am_error *errors, int *ran,
                           am_error *err)
{
    *ran = 0;
    am_status st = AM_OK;
    if (s->jobs > 1 && n > 1 && !s->pool)
        st = am_pool_new(s->jobs, &s->pool, err);
    if (st != AM_OK)
        return st;
    *ran = 1;
    if (s->pool && n > 1)
        am_pool_run(s->pool, fn, arg);
    else
        fn(arg, 0);
    for (size_t i = 0; i < n; i++)
        if (status[i] != AM_OK) {
            *err = errors[i];
            return status[i];
        }
    return AM_OK;
}

/* Run the batch on the pool (made at the first batch that can use two
 * workers), then let its new states into the tree in item order. */
static am_status run_batch(am_search *s, batch *b, am_error *err)
{
    b->clock = ++s->batches;
    size_t cap_new = s->cache->max_live / b->n;
    b->cap_new = cap_new > AM_CACHE_MIN_NEW ? cap_new : AM_CACHE_MIN_NEW;
    atomic_init(&b->next, 0);
    b->pend = calloc(b->n, sizeof *b->pend);
    b->status = calloc(b->n, sizeof *b->status);
    b->errors = malloc(b->n * sizeof *b->errors); /* read only where status != AM_OK */
    am_status st = AM_OK;
    if (!b->pend || !b->status || !b->errors)
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
    int ran = 0;
    if (st == AM_OK)
        st = run_items(s, b->n, batch_work, b, b->status, b->errors, &ran, err);
    if (ran) { /* what the items simulated enters the tree even after a failure */
        am_cache *c = s->cache;
        cache_sweep(c, b->clock);
        for (size_t i = 0; i < b->n; i++) {
            const pending *p = &b->pend[i];
            uint32_t at = p->hit;
            for (size_t k = 0; k < p->n && at != NONE; k++)
                at = cache_insert(c, at, p->slots[k], p->cps + k * c->cps, b->clock);
        }
    }
    if (b->pend)
        for (size_t i = 0; i < b->n; i++)
            free(b->pend[i].cps);
    free(b->pend), free(b->status), free(b->errors);
    return st;
}

static am_status check_slots(const am_search *s, const uint32_t *plan, size_t len,
                             am_error *err)
{
    for (size_t k = 0; k < len; k++)
        if (plan[k] >= s->n_slots)
            return am_fail(err, AM_ERR_INTERNAL, "the planner asked for module %u of %zu",
                           plan[k], s->n_slots);
    return AM_OK;
}

am_status am_search_evaluate(am_search *s, size_t n, const uint32_t *const *plans,
                             const size_t *lengths, am_eval *out, am_error *err)
{
    for (size_t i = 0; i < n; i++) {
        am_status st = check_slots(s, plans[i], lengths[i], err);
        if (st != AM_OK)
            return st;
    }
    if (n == 0)
        return AM_OK;
    batch b = {.s = s, .n = n, .plans = plans, .lengths = lengths, .out = out};
    am_status st = run_batch(s, &b, err);
    atomic_fetch_add(&s->evaluations, n);
    return st;
}

am_status am_search_grow(am_search *s, size_t n, am_grow_request *req, am_error *err)
{
    for (size_t i = 0; i < n; i++) {
        am_status st = check_slots(s, req[i].head, req[i].head_len, err);
        if (st != AM_OK)
            return st;
        if (!req[i].out)
            return am_fail(err, AM_ERR_INTERNAL, "growth request %zu has no output", i);
    }
    if (n == 0)
        return AM_OK;
    batch b = {.s = s, .n = n, .req = req};
    return run_batch(s, &b, err);
}

/* ---- the state after a prefix --------------------------------------------------- */

am_status am_search_state_after(am_search *s, const uint32_t *plan, size_t len, void *state,
                                int *ok, am_error *err)
{
    *ok = 1;
    am_status st = check_slots(s, plan, len, err);
    if (st != AM_OK)
        return st;
    unsigned char *a = s->work_a;
    size_t from;
    uint32_t hit = cache_walk(s->cache, plan, len, s->batches, &from);
    am_acc acc;
    cache_load(s, hit, &acc, a);
    int failed = 0;
    for (size_t i = from; i < len && !failed && !acc.goal; i++)
        if ((st = am_search_apply_slot(s, s->robot[0], plan[i], a, s->work_b, &acc, &failed,
                                       err)) != AM_OK)
            return st;
    *ok = !failed;
    memset(state, 0, s->state_size);
    memcpy(state, a, s->robot_size);
    *am_search_stage_of(s, state) = acc.stage;
    return AM_OK;
}

/* ---- steps and admitted sets on the pool (the simplifier's corridor) ----------- */

typedef struct expand_batch {
    am_search *s;
    size_t n;
    am_expand_item *item;
    atomic_size_t next;
    am_status *status;
    am_error *errors;
} expand_batch;

/* One item on worker w's robot and scratch. */
static am_status expand_one(am_search *s, unsigned w, am_expand_item *it, am_error *err)
{
    am_worker *k = &s->workers[w];
    if (it->admit) {
        it->n_admitted = am_search_admitted(s, s->robot[w], k->keep, it->state, it->admitted);
        return AM_OK;
    }
    return am_search_step_on(s, s->robot[w], k->t, k->b, it->state, it->slot, it->next, &it->ok,
                             &it->goal, &it->peak, err);
}

static void expand_work(void *arg, unsigned w)
{
    expand_batch *b = arg;
    for (;;) {
        size_t i = atomic_fetch_add(&b->next, 1);
        if (i >= b->n)
            break;
        b->status[i] = expand_one(b->s, w, &b->item[i], &b->errors[i]);
    }
}

am_status am_search_expand(am_search *s, size_t n, am_expand_item *item, am_error *err)
{
    if (n == 0)
        return AM_OK;
    expand_batch b = {.s = s, .n = n, .item = item};
    atomic_init(&b.next, 0);
    b.status = calloc(n, sizeof *b.status);
    b.errors = malloc(n * sizeof *b.errors); /* read only where status != AM_OK */
    am_status st = AM_OK;
    if (!b.status || !b.errors)
        st = am_fail(err, AM_ERR_NOMEM, "out of memory");
    int ran;
    if (st == AM_OK)
        st = run_items(s, n, expand_work, &b, b.status, b.errors, &ran, err);
    free(b.status);
    free(b.errors);
    return st;
}
