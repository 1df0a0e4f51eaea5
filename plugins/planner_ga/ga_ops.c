/* The GA's operators; see ga_ops.h. */
#include "ga_ops.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

size_t ga_failure_point(size_t len, const am_eval *e)
{
    size_t f;
    if (e->failed)
        f = e->used > 0 ? e->used - 1 : 0;
    else if (e->reached)
        f = e->used;
    else
        f = len;
    return f < len ? f : len;
}

void ga_cut_points(ga_rng *r, size_t len_a, const am_eval *ea, size_t len_b,
                   const am_eval *eb, size_t window, double p_anywhere, size_t *c1,
                   size_t *c2)
{
    /* Draw the coin even when p_anywhere is 0 or 1, so the stream's use does
     * not depend on the parameter's value. */
    if (ga_rng_unit(r) < p_anywhere) {
        *c1 = (size_t)ga_rng_range(r, 0, len_a);
        *c2 = (size_t)ga_rng_range(r, 0, len_b);
        return;
    }
    size_t fa = ga_failure_point(len_a, ea);
    size_t fb = ga_failure_point(len_b, eb);
    *c1 = (size_t)ga_rng_range(r, fa > window ? fa - window : 0, fa);
    size_t hi = fb + window < len_b ? fb + window : len_b;
    *c2 = (size_t)ga_rng_range(r, fb > window ? fb - window : 0, hi);
}

size_t ga_tail_child(ga_rng *r, const uint32_t *a, size_t c1, const uint32_t *b,
                     size_t len_b, size_t c2, size_t window, size_t n_modules,
                     size_t max_len, uint32_t *child)
{
    size_t n = c1 < max_len ? c1 : max_len;
    memcpy(child, a, n * sizeof *child);
    for (size_t i = c2; i < len_b && n < max_len; i++)
        child[n++] = b[i];
    if ((n == 0 || c2 >= len_b) && n_modules > 0) {
        size_t extra = (size_t)ga_rng_range(r, 1, window > 0 ? window : 1);
        for (size_t i = 0; i < extra && n < max_len; i++)
            child[n++] = (uint32_t)ga_rng_below(r, n_modules);
    }
    return n;
}

size_t ga_crossover(ga_rng *r, const uint32_t *a, size_t len_a, const am_eval *ea,
                    const uint32_t *b, size_t len_b, const am_eval *eb, size_t window,
                    double p_anywhere, size_t n_modules, size_t max_len, uint32_t *child)
{
    size_t c1, c2;
    ga_cut_points(r, len_a, ea, len_b, eb, window, p_anywhere, &c1, &c2);
    return ga_tail_child(r, a, c1, b, len_b, c2, window, n_modules, max_len, child);
}

size_t ga_mutate(ga_rng *r, uint32_t *const *plans, const size_t *lens, size_t n,
                 double rate, size_t n_modules)
{
    size_t mutated = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(ga_rng_unit(r) < rate) || lens[i] == 0 || n_modules < 2)
            continue;
        size_t pos = (size_t)ga_rng_below(r, lens[i]);
        /* Uniform over the other modules: skip the current one. */
        uint32_t m = (uint32_t)ga_rng_below(r, n_modules - 1);
        if (m >= plans[i][pos])
            m++;
        plans[i][pos] = m;
        mutated++;
    }
    return mutated;
}

double ga_roulette_prepare(const double *fitness, size_t n, double *cum)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(fitness[i])) {
            lo = fitness[i] < lo ? fitness[i] : lo;
            hi = fitness[i] > hi ? fitness[i] : hi;
        }
    double eps = hi > lo ? GA_ROULETTE_EPS * (hi - lo) : 1e-9;
    double total = 0;
    for (size_t i = 0; i < n; i++) {
        total += isfinite(fitness[i]) ? fitness[i] - lo + eps : eps;
        cum[i] = total;
    }
    return total;
}

size_t ga_roulette_pick(ga_rng *r, const double *cum, size_t n)
{
    double u = ga_rng_unit(r) * cum[n - 1];
    /* First i with cum[i] > u. */
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (cum[mid] > u)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* Extend plan[0..*n) from state by up to target feasible modules, each the
 * first feasible of up to tries distinct admitted modules in random order.
 * state and next are swapped as the walk goes; returns with *goal set when a
 * step reached the goal. */
static am_status ga_walk(ga_rng *r, const am_search_api *api, am_search *s, void *state,
                         void *next, uint32_t *adm, size_t target, size_t tries_max,
                         uint32_t *plan, size_t *n, int *goal, am_error *err)
{
    size_t end = *n + target;
    *goal = 0;
    while (*n < end && !*goal) {
        size_t n_adm = api->admitted(s, state, adm);
        size_t tries = n_adm < tries_max ? n_adm : tries_max;
        int ok = 0;
        for (size_t t = 0; t < tries && !ok; t++) {
            /* Partial Fisher-Yates: each try is a module not tried yet. */
            size_t j = t + (size_t)ga_rng_below(r, n_adm - t);
            uint32_t m = adm[j];
            adm[j] = adm[t];
            adm[t] = m;
            int g = 0;
            am_status st = api->step(s, state, m, next, &ok, &g, err);
            if (st != AM_OK)
                return st;
            if (ok) {
                plan[(*n)++] = m;
                *goal = g;
                void *tmp = state;
                state = next;
                next = tmp;
            }
        }
        if (!ok)
            break;
    }
    return AM_OK;
}

am_status ga_init_plan(ga_rng *r, const am_search_api *api, am_search *s,
                       size_t init_length, size_t init_tries, const ga_init_buffers *buf,
                       uint32_t *plan, size_t *len, am_error *err)
{
    size_t n_modules = api->n_modules(s);
    size_t target = (size_t)ga_rng_range(r, 1, init_length > 0 ? init_length : 1);
    size_t n = 0;
    int goal;
    am_status st = api->start(s, buf->state, err);
    if (st == AM_OK)
        st = ga_walk(r, api, s, buf->state, buf->next, buf->admitted, target, init_tries, plan,
                     &n, &goal, err);
    if (st != AM_OK)
        return st;
    if (n == 0 && n_modules > 0 && init_length > 0)
        plan[n++] = (uint32_t)ga_rng_below(r, n_modules);
    *len = n;
    return AM_OK;
}

am_status ga_grow_child(ga_rng *r, const am_search_api *api, am_search *s, const uint32_t *a,
                        size_t c1, size_t grow_length, size_t tries, size_t max_len,
                        const ga_init_buffers *buf, uint32_t *child, size_t *len, am_error *err)
{
    c1 = c1 < max_len ? c1 : max_len;
    memcpy(child, a, c1 * sizeof *child);
    size_t n = c1;
    int ok = 1, goal = 0;
    am_status st = api->state_after(s, a, c1, buf->state, &ok, err);
    if (st != AM_OK)
        return st;
    size_t room = max_len - n;
    size_t target = (size_t)ga_rng_range(r, 1, grow_length > 0 ? grow_length : 1);
    target = target < room ? target : room;
    if (ok && target > 0)
        st = ga_walk(r, api, s, buf->state, buf->next, buf->admitted, target, tries, child, &n,
                     &goal, err);
    if (st != AM_OK)
        return st;
    if (n == 0)
        child[n++] = (uint32_t)ga_rng_below(r, api->n_modules(s));
    *len = n;
    return AM_OK;
}

int ga_api_grow(const am_search_api *api)
{
    return api->size >= offsetof(am_search_api, grow) + sizeof api->grow && api->grow;
}

void ga_grow_request(ga_rng *r, const uint32_t *a, size_t c1, size_t grow_length, size_t tries,
                     size_t max_len, uint32_t *child, am_grow_request *req)
{
    c1 = c1 < max_len ? c1 : max_len;
    size_t target = (size_t)ga_rng_range(r, 1, grow_length > 0 ? grow_length : 1);
    size_t room = max_len - c1;
    memset(req, 0, sizeof *req);
    req->head = a;
    req->head_len = c1;
    req->max_tail = target < room ? target : room;
    req->seed = ga_rng_next(r);
    req->tries = tries;
    req->out = child;
}

am_status ga_grow_batch(ga_rng *r, const am_search_api *api, am_search *s, am_grow_request *req,
                        size_t n, size_t n_modules, size_t *len, am_error *err)
{
    am_status st = n ? api->grow(s, n, req, err) : AM_OK;
    if (st != AM_OK)
        return st;
    for (size_t i = 0; i < n; i++) {
        len[i] = req[i].out_len;
        if (len[i] == 0)
            req[i].out[len[i]++] = (uint32_t)ga_rng_below(r, n_modules);
    }
    return AM_OK;
}

size_t ga_delete(ga_rng *r, uint32_t *const *plans, size_t *lens, size_t n, double rate)
{
    size_t deleted = 0;
    for (size_t i = 0; i < n; i++) {
        if (ga_rng_unit(r) >= rate || lens[i] < 2)
            continue;
        size_t at = (size_t)ga_rng_below(r, lens[i]);
        memmove(plans[i] + at, plans[i] + at + 1, (lens[i] - at - 1) * sizeof *plans[i]);
        lens[i]--;
        deleted++;
    }
    return deleted;
}

int ga_better(const am_eval *a, const am_eval *b)
{
    if (!!a->reached != !!b->reached)
        return a->reached != 0;
    return a->fitness > b->fitness;
}
