/* The plan evaluator: simulate plans on --jobs threads and score them, with
 * a cache of the simulated states of every prefix evaluated recently.
 *
 * Tail crossover keeps a parent's head, so most of a child was simulated
 * when its parent was: the evaluator finds the longest cached prefix of each
 * plan and simulates only the rest. A cached prefix holds the state and the
 * running sums (am_acc) after it, so continuing from it gives bit for bit
 * the result of simulating from the start: the cache changes speed, never
 * results. Records live while they are used: those of the last two batches
 * and any hit in the current one.
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "search_internal.h"

#define AM_CACHE_KEEP_BATCHES 2

typedef struct cache_rec {
    uint32_t *plan;     /* the plan's first n entries */
    size_t n;           /* checkpoints for positions 1..n */
    size_t from;        /* positions 1..from came from the cache when it was made */
    unsigned char *cps; /* n checkpoints of cp_size bytes */
    atomic_uint_fast64_t last_batch;
} cache_rec;

typedef struct cache_entry {
    uint64_t hash; /* of the prefix of length pos; 0: empty */
    uint32_t rec, pos;
} cache_entry;

struct am_cache {
    cache_rec **rec;
    size_t n_rec, cap_rec;
    cache_entry *table;
    size_t table_mask; /* capacity - 1, a power of two minus one; table NULL when empty */
    size_t n_unique;   /* entries in the table: the distinct prefixes */
};

am_status am_cache_new(am_cache **out)
{
    *out = calloc(1, sizeof **out);
    return *out ? AM_OK : AM_ERR_NOMEM;
}

static void rec_free(cache_rec *r)
{
    if (!r)
        return;
    free(r->plan);
    free(r->cps);
    free(r);
}

void am_cache_free(am_cache *c)
{
    if (!c)
        return;
    for (size_t i = 0; i < c->n_rec; i++)
        rec_free(c->rec[i]);
    free(c->rec);
    free(c->table);
    free(c);
}

static uint64_t mix(uint64_t h, uint32_t v)
{
    uint64_t z = h ^ ((uint64_t)v + 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return z ? z : 1; /* 0 marks an empty entry */
}

static size_t cp_size(const am_search *s)
{
    return (sizeof(am_acc) + s->robot_size + 7) / 8 * 8;
}

/* Enter the records' prefixes into a zeroed table of cap entries (a power
 * of two). Children share their parents' heads, so most prefixes occur in
 * many records: each is entered once, for the first record holding it (the
 * one a lookup would find first anyway), else the probe chains grow with the
 * number of copies and the rebuild becomes quadratic. A record's prefixes go
 * in longest first and stop at the first already entered: its shorter
 * prefixes were entered with it. Returns the entries made, or 0 if the table
 * would be more than half full (or out of memory). */
static size_t cache_fill(am_cache *c, cache_entry *table, size_t cap)
{
    size_t mask = cap - 1, made = 0, hash_cap = 0;
    uint64_t *hash = NULL;
    for (size_t i = 0; i < c->n_rec; i++) {
        const cache_rec *r = c->rec[i];
        if (r->n > hash_cap) {
            free(hash);
            hash_cap = 2 * r->n;
            if (!(hash = malloc((hash_cap + 1) * sizeof *hash)))
                return 0;
        }
        uint64_t h = 0;
        for (size_t p = 1; p <= r->n; p++)
            hash[p] = h = mix(h, r->plan[p - 1]);
        for (size_t p = r->n; p >= 1; p--) {
            size_t k = hash[p] & mask;
            int dup = 0;
            for (; table[k].hash; k = (k + 1) & mask) {
                const cache_entry *e = &table[k];
                if (e->hash == hash[p] && e->pos == p &&
                    memcmp(c->rec[e->rec]->plan, r->plan, p * sizeof *r->plan) == 0) {
                    dup = 1;
                    break;
                }
            }
            if (dup)
                break;
            if (2 * ++made > cap) {
                free(hash);
                return 0;
            }
            table[k] = (cache_entry){hash[p], (uint32_t)i, (uint32_t)p};
        }
    }
    free(hash);
    return made;
}

/* Rebuild the table from the records still in use. Single-threaded. */
static void cache_commit(am_cache *c, cache_rec **fresh, size_t n_fresh, uint64_t batch)
{
    size_t kept = 0;
    for (size_t i = 0; i < c->n_rec; i++) {
        if (atomic_load(&c->rec[i]->last_batch) + AM_CACHE_KEEP_BATCHES > batch)
            c->rec[kept++] = c->rec[i];
        else
            rec_free(c->rec[i]);
    }
    c->n_rec = kept;
    if (c->n_rec + n_fresh > c->cap_rec) {
        size_t cap = (c->n_rec + n_fresh) * 2;
        cache_rec **r = realloc(c->rec, cap * sizeof *r);
        if (!r) {
            for (size_t i = 0; i < n_fresh; i++)
                rec_free(fresh[i]);
            n_fresh = 0;
        } else {
            c->rec = r;
            c->cap_rec = cap;
        }
    }
    /* The distinct prefixes are at most those of the last table (the kept
     * records were all in it) and each fresh record's past the cached prefix
     * it continued (that prefix is in the last table too). */
    size_t bound = c->n_unique;
    for (size_t i = 0; i < n_fresh; i++)
        if (fresh[i]) {
            c->rec[c->n_rec++] = fresh[i];
            bound += fresh[i]->n - fresh[i]->from;
        }
    size_t entries = 0;
    for (size_t i = 0; i < c->n_rec; i++)
        entries += c->rec[i]->n;
    if (bound > entries)
        bound = entries;
    free(c->table);
    c->table = NULL;
    c->n_unique = 0;
    /* The bound holds by the argument above; should it not, the table is
     * sized for every entry of every record, which always fits. */
    for (int attempt = 0; attempt < 2 && entries > 0; attempt++) {
        size_t want = attempt ? entries : bound, cap = 16;
        while (cap < 2 * want)
            cap *= 2;
        cache_entry *t = calloc(cap, sizeof *t);
        if (!t)
            return; /* an empty cache is still correct */
        size_t made = cache_fill(c, t, cap);
        if (made) {
            c->table = t;
            c->table_mask = cap - 1;
            c->n_unique = made;
            return;
        }
        free(t);
    }
}

/* The longest cached prefix of plan: its record and length (0 if none).
 * hash[p] receives the hash of the prefix of length p, for p = 1..len. */
static size_t cache_find(const am_cache *c, const uint32_t *plan, size_t len, uint64_t *hash,
                         const cache_rec **rec)
{
    uint64_t h = 0;
    for (size_t p = 1; p <= len; p++)
        hash[p] = h = mix(h, plan[p - 1]);
    *rec = NULL;
    if (!c->table)
        return 0;
    for (size_t p = len; p >= 1; p--) {
        for (size_t k = hash[p] & c->table_mask; c->table[k].hash;
             k = (k + 1) & c->table_mask) {
            const cache_entry *e = &c->table[k];
            if (e->hash != hash[p] || e->pos != p)
                continue;
            const cache_rec *r = c->rec[e->rec];
            if (memcmp(r->plan, plan, p * sizeof *plan) == 0) {
                *rec = r;
                return p;
            }
        }
    }
    return 0;
}

/* ---- one plan ---------------------------------------------------------------- */

typedef struct worker_scratch {
    uint64_t *hash;        /* max_len + 1 */
    unsigned char *a, *b;  /* robot states */
} worker_scratch;

static am_status eval_one(am_search *s, unsigned w, const uint32_t *plan, size_t len,
                          worker_scratch *ws, am_eval *out, cache_rec **rec_out, uint64_t batch,
                          am_error *err)
{
    void *robot = s->robot[w];
    size_t cps = cp_size(s);
    const cache_rec *hit = NULL;
    size_t from = cache_find(s->cache, plan, len, ws->hash, &hit);
    am_acc acc;
    if (hit) {
        atomic_store(&((cache_rec *)hit)->last_batch, batch);
        const unsigned char *cp = hit->cps + (from - 1) * cps;
        memcpy(&acc, cp, sizeof acc);
        memcpy(ws->a, cp + sizeof(am_acc), s->robot_size);
        atomic_fetch_add(&s->cached_steps, acc.steps);
    } else {
        acc = s->start_acc;
        memcpy(ws->a, s->start, s->robot_size);
    }

    /* The new record holds a checkpoint for every feasible position. */
    cache_rec *rec = calloc(1, sizeof *rec);
    if (rec) {
        rec->plan = malloc((len ? len : 1) * sizeof *rec->plan);
        rec->cps = malloc((len ? len : 1) * cps);
        if (!rec->plan || !rec->cps) {
            rec_free(rec);
            rec = NULL;
        } else {
            memcpy(rec->plan, plan, len * sizeof *plan);
            if (hit)
                memcpy(rec->cps, hit->cps, from * cps);
            rec->n = rec->from = from;
            atomic_store(&rec->last_batch, batch);
        }
    }

    int failed = 0;
    size_t used = from;
    am_status st = AM_OK;
    for (size_t i = from; i < len && !acc.goal && !failed; i++) {
        if ((st = am_search_apply_slot(s, robot, plan[i], ws->a, ws->b, &acc, &failed, err)) !=
            AM_OK)
            goto done;
        used = i + 1;
        if (!failed && rec) {
            unsigned char *cp = rec->cps + i * cps;
            memcpy(cp, &acc, sizeof acc);
            memcpy(cp + sizeof(am_acc), ws->a, s->robot_size);
            rec->n = i + 1;
        }
    }

    memset(out, 0, sizeof *out);
    am_search_terms(s, robot, ws->a, &acc, failed, &out->terms);
    out->fitness = s->fitness_def->score(s->fitness, &out->terms);
    out->used = used; /* through the failing or goal-reaching entry, else len */
    out->failed = failed;
    out->reached = (int)acc.goal;
    out->peak_torque = acc.peak;
done:
    if (rec && rec->n == 0) {
        rec_free(rec);
        rec = NULL;
    }
    *rec_out = rec;
    return st;
}

/* ---- a batch on threads --------------------------------------------------------- */

typedef struct batch {
    am_search *s;
    size_t n;
    const uint32_t *const *plans;
    const size_t *lengths;
    am_eval *out;
    cache_rec **recs;
    uint64_t batch;
    size_t max_len;
    atomic_size_t next;
    am_status *status; /* per plan */
    am_error *errors;  /* per plan, only where status != AM_OK */
} batch;

typedef struct worker_arg {
    batch *b;
    unsigned w;
} worker_arg;

static void *worker(void *varg)
{
    worker_arg *wa = varg;
    batch *b = wa->b;
    am_search *s = b->s;
    worker_scratch ws;
    ws.hash = malloc((b->max_len + 1) * sizeof *ws.hash);
    ws.a = malloc(s->robot_size);
    ws.b = malloc(s->robot_size);
    for (;;) {
        size_t i = atomic_fetch_add(&b->next, 1);
        if (i >= b->n)
            break;
        if (!ws.hash || !ws.a || !ws.b) {
            b->status[i] = am_fail(&b->errors[i], AM_ERR_NOMEM, "out of memory");
            continue;
        }
        b->status[i] = eval_one(s, wa->w, b->plans[i], b->lengths[i], &ws, &b->out[i],
                                &b->recs[i], b->batch, &b->errors[i]);
    }
    free(ws.hash);
    free(ws.a);
    free(ws.b);
    return NULL;
}

am_status am_search_evaluate(am_search *s, size_t n, const uint32_t *const *plans,
                             const size_t *lengths, am_eval *out, am_error *err)
{
    size_t max_len = 0;
    for (size_t i = 0; i < n; i++) {
        for (size_t k = 0; k < lengths[i]; k++)
            if (plans[i][k] >= s->n_slots)
                return am_fail(err, AM_ERR_INTERNAL,
                               "the planner asked to evaluate module %u of %zu", plans[i][k],
                               s->n_slots);
        if (lengths[i] > max_len)
            max_len = lengths[i];
    }
    if (n == 0)
        return AM_OK;
    batch b = {.s = s, .n = n, .plans = plans, .lengths = lengths, .out = out,
               .batch = ++s->batches, .max_len = max_len};
    atomic_init(&b.next, 0);
    b.recs = calloc(n, sizeof *b.recs);
    b.status = calloc(n, sizeof *b.status);
    b.errors = calloc(n, sizeof *b.errors);
    unsigned jobs = s->jobs < n ? s->jobs : (unsigned)n;
    pthread_t *tid = calloc(jobs, sizeof *tid);
    worker_arg *args = calloc(jobs, sizeof *args);
    if (!b.recs || !b.status || !b.errors || !tid || !args) {
        free(b.recs), free(b.status), free(b.errors), free(tid), free(args);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    unsigned started = 1;
    for (unsigned w = 0; w < jobs; w++)
        args[w] = (worker_arg){&b, w};
    for (unsigned w = 1; w < jobs; w++, started++)
        if (pthread_create(&tid[w], NULL, worker, &args[w]) != 0)
            break;
    worker(&args[0]);
    for (unsigned w = 1; w < started; w++)
        pthread_join(tid[w], NULL);

    am_status st = AM_OK;
    for (size_t i = 0; i < n && st == AM_OK; i++)
        if (b.status[i] != AM_OK) {
            st = b.status[i];
            *err = b.errors[i];
        }
    cache_commit(s->cache, b.recs, n, b.batch);
    atomic_fetch_add(&s->evaluations, n);
    free(b.recs), free(b.status), free(b.errors), free(tid), free(args);
    return st;
}

/* ---- the state after a prefix --------------------------------------------------- */

am_status am_search_state_after(am_search *s, const uint32_t *plan, size_t len, void *state,
                                int *ok, am_error *err)
{
    *ok = 1;
    for (size_t i = 0; i < len; i++)
        if (plan[i] >= s->n_slots)
            return am_fail(err, AM_ERR_INTERNAL, "the planner asked for module %u of %zu",
                           plan[i], s->n_slots);
    uint64_t *hash = malloc((len + 1) * sizeof *hash);
    if (!hash)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    unsigned char *a = s->work_a;
    const cache_rec *hit = NULL;
    size_t from = cache_find(s->cache, plan, len, hash, &hit);
    free(hash);
    am_acc acc;
    if (hit) {
        const unsigned char *cp = hit->cps + (from - 1) * cp_size(s);
        memcpy(&acc, cp, sizeof acc);
        memcpy(a, cp + sizeof(am_acc), s->robot_size);
    } else {
        acc = s->start_acc;
        memcpy(a, s->start, s->robot_size);
    }
    am_status st = AM_OK;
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
