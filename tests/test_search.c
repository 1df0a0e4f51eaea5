/* The core's search on LIBRA: the prefix cache changes speed, never results;
 * the thread count changes nothing; stages, states and admitted modules; the
 * repeated-sequence finder behind learned modules. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "macros.h"
#include "search.h"
#include "session.h"
#include "support/rng.h"
#include "support/open_session.h"
#include "tree.h"

#define N_PLANS 60
#define MAX_LEN 40

typedef struct fx {
    am_session s;
} fx;

static void open_task(fx *f, const char *task)
{
    am_test_open_session(&f->s, task, 1);
}

static am_search *new_search(fx *f, unsigned jobs)
{
    am_search_config cfg = {0};
    cfg.jobs = jobs;
    cfg.seed = 1;
    am_search *s = NULL;
    am_error err = {0};
    am_status st = am_search_new(&f->s, &cfg, &s, NULL, &err);
    if (st != AM_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(st, AM_OK);
    return s;
}

/* Random plans that mostly survive a while: each entry is drawn from the
 * modules admitted where the walk is, so prefixes are long and feasible. */
static void random_plans(am_search *s, uint64_t seed, uint32_t plans[N_PLANS][MAX_LEN],
                         size_t *lengths)
{
    const am_search_api *api = am_search_table();
    size_t ss = api->state_size(s);
    void *a = malloc(ss), *b = malloc(ss);
    uint32_t *adm = malloc(api->n_modules(s) * sizeof *adm);
    am_error err;
    for (size_t p = 0; p < N_PLANS; p++) {
        assert_int_equal(api->start(s, a, &err), AM_OK);
        lengths[p] = 1 + splitmix64(&seed) % MAX_LEN;
        for (size_t i = 0; i < lengths[p]; i++) {
            size_t n = api->admitted(s, a, adm);
            assert_true(n > 0);
            plans[p][i] = adm[splitmix64(&seed) % n];
            int ok, goal;
            assert_int_equal(api->step(s, a, plans[p][i], b, &ok, &goal, &err), AM_OK);
            if (ok)
                memcpy(a, b, ss);
        }
    }
    free(a);
    free(b);
    free(adm);
}

static void eval_all(am_search *s, uint32_t plans[N_PLANS][MAX_LEN], const size_t *lengths,
                     am_eval *out)
{
    const uint32_t *ptr[N_PLANS];
    for (size_t p = 0; p < N_PLANS; p++)
        ptr[p] = plans[p];
    am_error err = {0};
    assert_int_equal(am_search_table()->evaluate(s, N_PLANS, ptr, lengths, out, &err), AM_OK);
}

static void assert_same(const am_eval *a, const am_eval *b)
{
    /* Bit for bit: the cache must repeat the same arithmetic. */
    assert_memory_equal(&a->fitness, &b->fitness, sizeof a->fitness);
    assert_int_equal(a->used, b->used);
    assert_int_equal(a->failed, b->failed);
    assert_int_equal(a->reached, b->reached);
    assert_memory_equal(&a->peak_torque, &b->peak_torque, sizeof a->peak_torque);
    assert_memory_equal(&a->terms.d_body, &b->terms.d_body, sizeof(double));
    assert_memory_equal(&a->terms.power, &b->terms.power, sizeof(double));
    assert_memory_equal(&a->terms.stability, &b->terms.stability, sizeof(double));
}

/* Children built like tail crossover (a parent's head, another's tail) are
 * evaluated from cached heads; a fresh search without a cache agrees. */
static void test_cache_gives_the_same_results(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *warm = new_search(&f, 1);
    static uint32_t parents[N_PLANS][MAX_LEN], kids[N_PLANS][MAX_LEN];
    size_t plen[N_PLANS], klen[N_PLANS];
    random_plans(warm, 7, parents, plen);
    am_eval pe[N_PLANS], ke[N_PLANS], cold[N_PLANS];
    eval_all(warm, parents, plen, pe);
    uint64_t rng = 11;
    for (size_t p = 0; p < N_PLANS; p++) {
        size_t a = p, b = splitmix64(&rng) % N_PLANS;
        size_t c1 = splitmix64(&rng) % (plen[a] + 1);
        size_t c2 = splitmix64(&rng) % (plen[b] + 1);
        klen[p] = 0;
        for (size_t i = 0; i < c1; i++)
            kids[p][klen[p]++] = parents[a][i];
        for (size_t i = c2; i < plen[b] && klen[p] < MAX_LEN; i++)
            kids[p][klen[p]++] = parents[b][i];
        if (klen[p] == 0)
            kids[p][klen[p]++] = parents[a][0];
    }
    uint64_t steps_before = am_search_steps(warm);
    eval_all(warm, kids, klen, ke);
    uint64_t warm_steps = am_search_steps(warm) - steps_before;
    assert_true(am_search_cached_steps(warm) > 0);

    am_search *fresh = new_search(&f, 1);
    eval_all(fresh, kids, klen, cold);
    uint64_t cold_steps = am_search_steps(fresh);
    for (size_t p = 0; p < N_PLANS; p++)
        assert_same(&ke[p], &cold[p]);
    print_message("children: %llu robot steps with the cache, %llu without\n",
                  (unsigned long long)warm_steps, (unsigned long long)cold_steps);
    assert_true(warm_steps < cold_steps);
    am_search_free(warm);
    am_search_free(fresh);
    am_session_close(&f.s);
}

static void test_jobs_do_not_change_results(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *one = new_search(&f, 1);
    static uint32_t plans[N_PLANS][MAX_LEN];
    size_t len[N_PLANS];
    random_plans(one, 3, plans, len);
    am_eval e1[N_PLANS], e2[N_PLANS];
    eval_all(one, plans, len, e1);
    am_search_free(one);
    am_search *two = new_search(&f, 2);
    eval_all(two, plans, len, e2);
    for (size_t p = 0; p < N_PLANS; p++)
        assert_same(&e1[p], &e2[p]);
    am_search_free(two);
    am_session_close(&f.s);
}

/* Evaluation agrees with a step-by-step trace of the same modules. */
static void test_evaluate_agrees_with_trace(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *s = new_search(&f, 1);
    static uint32_t plans[N_PLANS][MAX_LEN];
    size_t len[N_PLANS];
    random_plans(s, 5, plans, len);
    am_eval e[N_PLANS];
    eval_all(s, plans, len, e);
    for (size_t p = 0; p < N_PLANS; p++) {
        uint32_t mods[MAX_LEN];
        for (size_t i = 0; i < len[p]; i++)
            mods[i] = am_search_slot_module(s, plans[p][i]);
        am_trace t;
        am_error err;
        assert_int_equal(am_search_trace(s, mods, NULL, len[p], &t, &err), AM_OK);
        assert_int_equal(t.failed, e[p].failed);
        assert_int_equal(t.reached, e[p].reached);
        assert_int_equal(t.n, e[p].used);
        assert_memory_equal(&t.fitness, &e[p].fitness, sizeof t.fitness);
        am_trace_free(&t);
    }
    am_search_free(s);
    am_session_close(&f.s);
}

/* A plan asking for a module the planner cannot have is an internal error. */
static void test_evaluate_refuses_unknown_slot(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *s = new_search(&f, 1);
    const am_search_api *api = am_search_table();
    uint32_t bad = (uint32_t)api->n_modules(s);
    const uint32_t *plans[1] = {&bad};
    size_t len = 1;
    am_eval e;
    am_error err = {0};
    assert_int_equal(api->evaluate(s, 1, plans, &len, &e, &err), AM_ERR_INTERNAL);
    assert_non_null(strstr(err.msg, "module"));
    am_search_free(s);
    am_session_close(&f.s);
}

/* Every admitted module at the start is kept by the task filters, and the
 * configuration filters remove only modules that fail. */
static void test_admitted_are_kept_and_removed_fail(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *s = new_search(&f, 1);
    const am_search_api *api = am_search_table();
    size_t n = api->n_modules(s), ss = api->state_size(s);
    void *a = malloc(ss), *b = malloc(ss);
    uint32_t *adm = malloc(n * sizeof *adm);
    am_error err;
    assert_int_equal(api->start(s, a, &err), AM_OK);
    size_t k = api->admitted(s, a, adm);
    assert_true(k > 0 && k < n);
    size_t j = 0, removed = 0;
    for (uint32_t m = 0; m < n; m++) {
        if (j < k && adm[j] == m) {
            j++;
            continue;
        }
        int ok, goal;
        assert_int_equal(api->step(s, a, m, b, &ok, &goal, &err), AM_OK);
        assert_false(ok);
        removed++;
    }
    print_message("start state: %zu of %zu modules admitted, %zu removed, all infeasible\n", k, n,
                  removed);
    free(a);
    free(b);
    free(adm);
    am_search_free(s);
    am_session_close(&f.s);
}

static void test_macro_find_cycle(void **state)
{
    (void)state;
    /* A start, four cycles of (3 1 4 1), a tail. */
    const uint32_t plan[] = {9, 8, 3, 1, 4, 1, 3, 1, 4, 1, 3, 1, 4, 1, 3, 1, 4, 1, 7};
    size_t starts[4], lengths[4];
    size_t n = am_macro_find(plan, sizeof plan / sizeof *plan, 4, starts, lengths);
    assert_true(n >= 1);
    assert_int_equal(lengths[0], 4);
    assert_int_equal(plan[starts[0]], 3);
    assert_int_equal(plan[starts[0] + 2], 4);
    /* No repetition, no macro. */
    const uint32_t once[] = {1, 2, 3, 4, 5, 6};
    assert_int_equal(am_macro_find(once, 6, 4, starts, lengths), 0);
}

/* Counting a macro's modules (out NULL, cap 0), as the plan table does
 * before it allocates: no memcpy to NULL (UBSan stopped every run whose best
 * plan held a macro). */
static void test_macro_slot_count(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    uint32_t mods[3] = {0, 1, 0};
    am_macro mac = {"M1", "three steps", 3, mods};
    am_search_config cfg = {0};
    cfg.jobs = 1;
    cfg.seed = 1;
    cfg.n_macros = 1;
    cfg.macros = &mac;
    am_search *s = NULL;
    am_error err = {0};
    assert_int_equal(am_search_new(&f.s, &cfg, &s, NULL, &err), AM_OK);
    uint32_t slot = (uint32_t)am_search_n_primitive(s);
    assert_non_null(am_search_slot_macro(s, slot));
    assert_int_equal(am_search_slot_expand(s, slot, NULL, 0), 3);
    uint32_t out[2];
    assert_int_equal(am_search_slot_expand(s, slot, out, 2), 3);
    assert_int_equal(out[0], 0);
    assert_int_equal(out[1], 1);
    am_search_free(s);
    am_session_close(&f.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cache_gives_the_same_results),
        cmocka_unit_test(test_jobs_do_not_change_results),
        cmocka_unit_test(test_evaluate_agrees_with_trace),
        cmocka_unit_test(test_evaluate_refuses_unknown_slot),
        cmocka_unit_test(test_admitted_are_kept_and_removed_fail),
        cmocka_unit_test(test_macro_find_cycle),
        cmocka_unit_test(test_macro_slot_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
