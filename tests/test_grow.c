/* The search API's growth call (ABI 1.6) on LIBRA: a grown tail's states
 * enter the prefix cache, so evaluating the grown plan simulates no robot
 * step again; its evaluation is evaluate()'s, bit for bit; the walk is
 * feasible and admitted step by step; and the result is a function of the
 * requests only (not of --jobs, nor of what the cache held). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <string.h>

#include "search.h"
#include "search_internal.h"
#include "session.h"
#include "support/open_session.h"
#include "support/rng.h"

#define N_REQ 24
#define HEAD_MAX 12
#define TAIL 16
#define TRIES 6

typedef struct grow_set {
    uint32_t head[N_REQ][HEAD_MAX];
    uint32_t out[N_REQ][HEAD_MAX + TAIL];
    am_grow_request req[N_REQ];
} grow_set;

/* Requests from seed: heads of up to HEAD_MAX-1 feasible modules, each the
 * first feasible of a few admitted draws (a head stops early where none
 * is); with fail_every, every fail_every-th head then ends in a module
 * that is infeasible there. Walk seeds; tails of 1..TAIL. */
static void make_requests(am_search *s, uint64_t seed, size_t fail_every, grow_set *g)
{
    const am_search_api *api = am_search_table();
    size_t ss = api->state_size(s), nm = api->n_modules(s);
    void *a = malloc(ss), *b = malloc(ss);
    uint32_t *adm = malloc(nm * sizeof *adm);
    am_error err;
    for (size_t i = 0; i < N_REQ; i++) {
        assert_int_equal(api->start(s, a, &err), AM_OK);
        size_t want = splitmix64(&seed) % HEAD_MAX, n = 0;
        int ok = 1, goal = 0;
        while (n < want && ok && !goal) {
            size_t k = api->admitted(s, a, adm);
            ok = 0;
            uint32_t m = 0;
            for (int t = 0; t < 8 && !ok && k > 0; t++) {
                m = adm[splitmix64(&seed) % k];
                assert_int_equal(api->step(s, a, m, b, &ok, &goal, &err), AM_OK);
            }
            if (ok) {
                g->head[i][n++] = m;
                memcpy(a, b, ss);
            }
        }
        if (fail_every && i % fail_every == fail_every - 1 && n < HEAD_MAX && !goal) {
            for (uint32_t m = 0; m < nm; m++) {
                assert_int_equal(api->step(s, a, m, b, &ok, &goal, &err), AM_OK);
                if (!ok) {
                    g->head[i][n++] = m;
                    break;
                }
            }
        }
        g->req[i] = (am_grow_request){.head = g->head[i], .head_len = n,
                                      .seed = splitmix64(&seed),
                                      .max_tail = 1 + splitmix64(&seed) % TAIL,
                                      .tries = TRIES, .out = g->out[i]};
    }
    free(a);
    free(b);
    free(adm);
}

static void grow_all(am_search *s, grow_set *g)
{
    am_error err = {0};
    am_status st = am_search_table()->grow(s, N_REQ, g->req, &err);
    if (st != AM_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(st, AM_OK);
}

static void evaluate_all(am_search *s, grow_set *g, am_eval *out)
{
    const uint32_t *ptr[N_REQ];
    size_t len[N_REQ];
    for (size_t i = 0; i < N_REQ; i++) {
        ptr[i] = g->req[i].out;
        len[i] = g->req[i].out_len;
    }
    am_error err = {0};
    assert_int_equal(am_search_table()->evaluate(s, N_REQ, ptr, len, out, &err), AM_OK);
}

/* Grow from feasible heads, then evaluate the grown plans: not one robot
 * step is simulated again, and the evaluations are the growth call's. A
 * search that never grew (a cold cache) gives the same evaluations. (A head
 * that fails would simulate its failing entry again: infeasible steps are
 * not cached.) */
static void test_grown_tail_is_not_simulated_twice(void **state)
{
    (void)state;
    am_session ses;
    am_test_open_session(&ses, "tasks/ladder.yaml", 1);
    am_search *s = am_test_new_search(&ses, 1);
    static grow_set g;
    make_requests(s, 5, 0, &g);
    uint64_t evals0 = am_search_evaluations(s);
    grow_all(s, &g);
    assert_int_equal(am_search_evaluations(s), evals0); /* growth is not evaluation */
    size_t tails = 0;
    for (size_t i = 0; i < N_REQ; i++)
        tails += g.req[i].out_len - g.req[i].head_len;
    uint64_t steps0 = am_search_steps(s);
    am_eval e[N_REQ], cold_e[N_REQ];
    evaluate_all(s, &g, e);
    uint64_t again = am_search_steps(s) - steps0;
    print_message("%zu tail modules grown; evaluating the grown plans simulated %llu robot "
                  "steps\n", tails, (unsigned long long)again);
    assert_true(tails > N_REQ); /* the walks did grow */
    assert_int_equal(again, 0);
    am_search *cold = am_test_new_search(&ses, 1);
    evaluate_all(cold, &g, cold_e);
    assert_true(am_search_steps(cold) > 0);
    for (size_t i = 0; i < N_REQ; i++) {
        am_test_assert_same_eval(&g.req[i].eval, &e[i]);
        am_test_assert_same_eval(&cold_e[i], &e[i]);
    }
    am_search_free(cold);
    am_search_free(s);
    am_session_close(&ses);
}

/* Each appended module was admitted where the plan stood and feasible; the
 * tail is at most max_tail; a head that fails or reaches the goal gets no
 * tail; a tail shorter than max_tail ends at the goal or where no try was
 * feasible (it never stops early otherwise). */
static void test_walk_is_admitted_and_feasible(void **state)
{
    (void)state;
    am_session ses;
    am_test_open_session(&ses, "tasks/ladder.yaml", 1);
    am_search *s = am_test_new_search(&ses, 1);
    const am_search_api *api = am_search_table();
    static grow_set g;
    make_requests(s, 9, 4, &g);
    grow_all(s, &g);
    size_t ss = api->state_size(s), nm = api->n_modules(s);
    void *a = malloc(ss), *b = malloc(ss);
    uint32_t *adm = malloc(nm * sizeof *adm);
    am_error err;
    size_t failed_heads = 0, grown = 0;
    for (size_t i = 0; i < N_REQ; i++) {
        const am_grow_request *r = &g.req[i];
        assert_memory_equal(r->out, r->head, r->head_len * sizeof *r->head);
        assert_true(r->out_len >= r->head_len && r->out_len <= r->head_len + r->max_tail);
        if (r->eval.failed || (r->eval.reached && r->eval.used <= r->head_len)) {
            assert_int_equal(r->out_len, r->head_len);
            failed_heads += r->eval.failed;
            continue;
        }
        int ok = 1, goal = 0;
        assert_int_equal(api->state_after(s, r->out, r->head_len, a, &ok, &err), AM_OK);
        assert_true(ok);
        for (size_t p = r->head_len; p < r->out_len; p++, grown++) {
            size_t k = api->admitted(s, a, adm), j = 0;
            while (j < k && adm[j] != r->out[p])
                j++;
            assert_true(j < k);
            assert_int_equal(api->step(s, a, r->out[p], b, &ok, &goal, &err), AM_OK);
            assert_true(ok);
            memcpy(a, b, ss);
        }
        assert_int_equal(r->eval.reached, goal);
        assert_false(r->eval.failed);
    }
    print_message("%zu heads fail, %zu modules grown\n", failed_heads, grown);
    assert_true(failed_heads > 0 && grown > 0); /* both cases are exercised */
    free(a);
    free(b);
    free(adm);
    am_search_free(s);
    am_session_close(&ses);
}

/* The same requests give the same plans and evaluations on one thread and
 * on two, and on a search whose cache already holds other states. */
static void test_grow_is_a_function_of_the_requests(void **state)
{
    (void)state;
    am_session ses;
    am_test_open_session(&ses, "tasks/ladder.yaml", 1);
    static grow_set one, two, warm;
    am_search *s1 = am_test_new_search(&ses, 1);
    make_requests(s1, 3, 4, &one);
    grow_all(s1, &one);
    am_search_free(s1);

    am_search *s2 = am_test_new_search(&ses, 2);
    make_requests(s2, 3, 4, &two);
    grow_all(s2, &two);
    am_search_free(s2);

    am_search *sw = am_test_new_search(&ses, 2);
    static grow_set other;
    make_requests(sw, 4, 4, &other);
    grow_all(sw, &other); /* the cache now holds other walks' states */
    make_requests(sw, 3, 4, &warm);
    grow_all(sw, &warm);
    grow_all(sw, &warm); /* and these walks' own */
    am_search_free(sw);

    for (size_t i = 0; i < N_REQ; i++) {
        assert_int_equal(one.req[i].out_len, two.req[i].out_len);
        assert_int_equal(one.req[i].out_len, warm.req[i].out_len);
        assert_memory_equal(one.out[i], two.out[i], one.req[i].out_len * sizeof *one.out[i]);
        assert_memory_equal(one.out[i], warm.out[i], one.req[i].out_len * sizeof *one.out[i]);
        am_test_assert_same_eval(&one.req[i].eval, &two.req[i].eval);
        am_test_assert_same_eval(&one.req[i].eval, &warm.req[i].eval);
    }
    am_session_close(&ses);
}

/* A module out of range in a head is the planner's bug: an internal error. */
static void test_grow_refuses_unknown_slot(void **state)
{
    (void)state;
    am_session ses;
    am_test_open_session(&ses, "tasks/ladder.yaml", 1);
    am_search *s = am_test_new_search(&ses, 1);
    const am_search_api *api = am_search_table();
    uint32_t bad = (uint32_t)api->n_modules(s), out[4];
    am_grow_request r = {.head = &bad, .head_len = 1, .max_tail = 3, .tries = 2, .out = out};
    am_error err = {0};
    assert_int_equal(api->grow(s, 1, &r, &err), AM_ERR_INTERNAL);
    assert_non_null(strstr(err.msg, "module"));
    am_search_free(s);
    am_session_close(&ses);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grown_tail_is_not_simulated_twice),
        cmocka_unit_test(test_walk_is_admitted_and_feasible),
        cmocka_unit_test(test_grow_is_a_function_of_the_requests),
        cmocka_unit_test(test_grow_refuses_unknown_slot),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
