/* The GA's extension search; see ga_extend.h. */
#include "ga_extend.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ga_fail.h"
#include "key_set.h"
#include "open_list.h"

/* A state reached: how, and its place in the order of expansion. */
typedef struct ext_node {
    uint32_t parent, slot, g;
    double h;
} ext_node;

typedef struct ext_run {
    const am_search_api *api;
    am_search *s;
    size_t state_size;
    key_set set;
    ext_node *node;
    unsigned char *states; /* one search state per node */
    size_t cap;            /* nodes (and states) allocated */
    open_list open; /* f = g + weight * h first, then h, then the older node */
    unsigned char *key, *next;
    uint32_t *admitted;
} ext_run;

/* Room for node number n. */
static int node_reserve(ext_run *r, size_t n)
{
    if (n < r->cap)
        return 0;
    size_t cap = r->cap ? 2 * r->cap : 1024;
    ext_node *nd = realloc(r->node, cap * sizeof *nd);
    if (!nd)
        return -1;
    r->node = nd;
    unsigned char *st = realloc(r->states, cap * r->state_size);
    if (!st)
        return -1;
    r->states = st;
    r->cap = cap;
    return 0;
}

/* Enter state (not yet in the set) as a new node; returns its number, or
 * KEY_SET_NONE when out of memory. */
static uint32_t add_node(ext_run *r, const void *state, uint32_t parent, uint32_t slot,
                         uint32_t g, double weight)
{
    r->api->key(r->s, state, r->key);
    size_t at;
    if (key_set_reserve(&r->set) != 0 || node_reserve(r, r->set.count) != 0)
        return KEY_SET_NONE;
    (void)key_set_find(&r->set, r->key, &at);
    uint32_t i = key_set_put(&r->set, at, r->key);
    double h = r->api->heuristic(r->s, state);
    r->node[i] = (ext_node){parent, slot, g, h};
    memcpy(r->states + (size_t)i * r->state_size, state, r->state_size);
    open_entry e = {g + weight * h, h, i, g};
    if (open_list_push(&r->open, &e) != 0)
        return KEY_SET_NONE;
    return i;
}

static void run_free(ext_run *r)
{
    key_set_free(&r->set);
    free(r->node);
    free(r->states);
    open_list_free(&r->open);
    free(r->key);
    free(r->next);
    free(r->admitted);
}

/* node's modules from the start, into out (cap entries); returns how many
 * (nodes deeper than cap are cut at cap). */
static size_t path_of(const ext_run *r, uint32_t node, uint32_t *out, size_t cap)
{
    size_t n = r->node[node].g;
    size_t len = n < cap ? n : cap;
    for (uint32_t i = node; i != 0; i = r->node[i].parent, n--)
        if (n <= len)
            out[n - 1] = r->node[i].slot;
    return len;
}

am_status ga_extend(const am_search_api *api, am_search *s, const void *start, size_t budget,
                    double weight, uint32_t *out, size_t cap, ga_extend_result *res,
                    am_error *err)
{
    memset(res, 0, sizeof *res);
    ext_run r = {.api = api, .s = s, .state_size = api->state_size(s)};
    size_t n_modules = api->n_modules(s), ks = api->key_size(s);
    am_status st = AM_OK;
    if (key_set_init(&r.set, ks) != 0 || !(r.key = malloc(ks ? ks : 1)) ||
        !(r.next = malloc(r.state_size)) || !(r.admitted = malloc(n_modules * sizeof *r.admitted)) ||
        add_node(&r, start, 0, 0, 0, weight) == KEY_SET_NONE) {
        st = ga_fail(err, AM_ERR_NOMEM, "planner ga: out of memory");
        goto out;
    }
    res->h_from = r.node[0].h;
    uint32_t best = 0, goal = KEY_SET_NONE;
    while (r.open.n > 0 && res->expanded < budget && goal == KEY_SET_NONE &&
           !api->should_stop(s)) {
        open_entry e = open_list_pop(&r.open);
        res->expanded++;
        const ext_node here = r.node[e.node];
        size_t n_adm = api->admitted(s, r.states + (size_t)e.node * r.state_size, r.admitted);
        for (size_t k = 0; k < n_adm && goal == KEY_SET_NONE; k++) {
            int ok = 0, at_goal = 0;
            /* The state may move when the arena grows: address it afresh. */
            const void *from = r.states + (size_t)e.node * r.state_size;
            if ((st = api->step(s, from, r.admitted[k], r.next, &ok, &at_goal, err)) != AM_OK)
                goto out;
            if (!ok)
                continue;
            api->key(s, r.next, r.key);
            size_t at;
            if (key_set_find(&r.set, r.key, &at) != KEY_SET_NONE)
                continue;
            uint32_t i = add_node(&r, r.next, e.node, r.admitted[k], here.g + 1, weight);
            if (i == KEY_SET_NONE) {
                st = ga_fail(err, AM_ERR_NOMEM, "planner ga: out of memory");
                goto out;
            }
            if (at_goal)
                goal = i;
            else if (r.node[i].h < r.node[best].h ||
                     (r.node[i].h == r.node[best].h && r.node[i].g < r.node[best].g))
                best = i;
        }
    }
    uint32_t end = goal != KEY_SET_NONE ? goal : best;
    res->goal = goal != KEY_SET_NONE;
    res->len = path_of(&r, end, out, cap);
    res->h_to = res->goal ? 0 : r.node[end].h;
out:
    run_free(&r);
    return st;
}
