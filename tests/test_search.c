/* The core's search on LIBRA: the prefix cache changes speed, never results
 * (one generation and eight deep, against uncached evaluations); the thread
 * count changes nothing; the search key against describe(); a macro slot
 * against its modules; stages, states and admitted modules; the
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
#include "search_internal.h"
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

/* Random plans that mostly survive a while: each entry is drawn from the
 * modules admitted where the walk is, so prefixes are long and feasible.
 * With feasible set, each entry is the first of up to 8 draws that is
 * feasible and does not reach the goal, and a plan stops where none is (so
 * generations bred from them have long heads to share). */
static void walk_plans(am_search *s, uint64_t seed, int feasible,
                       uint32_t plans[N_PLANS][MAX_LEN], size_t *lengths)
{
    const am_search_api *api = am_search_table();
    size_t ss = api->state_size(s);
    void *a = malloc(ss), *b = malloc(ss);
    uint32_t *adm = malloc(api->n_modules(s) * sizeof *adm);
    am_error err;
    for (size_t p = 0; p < N_PLANS; p++) {
        assert_int_equal(api->start(s, a, &err), AM_OK);
        size_t want = feasible ? MAX_LEN / 2 + splitmix64(&seed) % (MAX_LEN / 2 + 1)
                               : 1 + splitmix64(&seed) % MAX_LEN;
        size_t n = 0;
        while (n < want) {
            size_t k = api->admitted(s, a, adm);
            assert_true(k > 0);
            int ok = 0, goal = 0;
            uint32_t m = 0;
            for (int t = 0; t < (feasible ? 8 : 1) && !(ok && !(feasible && goal)); t++) {
                m = adm[splitmix64(&seed) % k];
                assert_int_equal(api->step(s, a, m, b, &ok, &goal, &err), AM_OK);
            }
            if (feasible && !(ok && !goal))
                break;
            plans[p][n++] = m;
            if (ok)
                memcpy(a, b, ss);
        }
        lengths[p] = n ? n : 1; /* a feasible walk stuck at once: one module, infeasible */
        if (!n)
            plans[p][0] = 0;
    }
    free(a);
    free(b);
    free(adm);
}

#define random_plans(s, seed, plans, lengths) walk_plans(s, seed, 0, plans, lengths)

static void eval_all(am_search *s, uint32_t plans[N_PLANS][MAX_LEN], const size_t *lengths,
                     am_eval *out)
{
    const uint32_t *ptr[N_PLANS];
    for (size_t p = 0; p < N_PLANS; p++)
        ptr[p] = plans[p];
    am_error err = {0};
    assert_int_equal(am_search_table()->evaluate(s, N_PLANS, ptr, lengths, out, &err), AM_OK);
}

/* Children built like tail crossover (a parent's head, another's tail) are
 * evaluated from cached heads; a fresh search without a cache agrees. */
static void test_cache_gives_the_same_results(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *warm = am_test_new_search(&f.s, 1);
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

    am_search *fresh = am_test_new_search(&f.s, 1);
    eval_all(fresh, kids, klen, cold);
    uint64_t cold_steps = am_search_steps(fresh);
    for (size_t p = 0; p < N_PLANS; p++)
        am_test_assert_same_eval(&ke[p], &cold[p]);
    print_message("children: %llu robot steps with the cache, %llu without\n",
                  (unsigned long long)warm_steps, (unsigned long long)cold_steps);
    assert_true(warm_steps < cold_steps);
    am_search_free(warm);
    am_search_free(fresh);
    am_session_close(&f.s);
}

/* Several generations deep, each bred from the one before by tail
 * crossover, so children take heads from records that were themselves made
 * from cached heads (the cache's records copy their parents' checkpoints):
 * every evaluation equals an uncached one, a fresh search per generation. */
#define GENERATIONS 8
static void test_cache_over_generations(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *warm = am_test_new_search(&f.s, 1);
    static uint32_t pop[2][N_PLANS][MAX_LEN];
    size_t len[2][N_PLANS];
    am_eval ev[2][N_PLANS], cold[N_PLANS];
    walk_plans(warm, 23, 1, pop[0], len[0]);
    uint64_t rng = 29;
    size_t compared = 0, cached_heads = 0;
    for (int g = 0; g < GENERATIONS; g++) {
        int cur = g & 1, prev = !cur;
        if (g > 0) {
            /* A child: a parent's head (cut at or before its failure, as
             * the GA cuts), then another's tail. */
            for (size_t p = 0; p < N_PLANS; p++) {
                size_t a = splitmix64(&rng) % N_PLANS, b = splitmix64(&rng) % N_PLANS;
                size_t fa = ev[prev][a].used < len[prev][a] ? ev[prev][a].used : len[prev][a];
                size_t c1 = fa ? 1 + splitmix64(&rng) % fa : 0;
                size_t c2 = splitmix64(&rng) % (len[prev][b] + 1);
                size_t n = 0;
                for (size_t i = 0; i < c1; i++)
                    pop[cur][p][n++] = pop[prev][a][i];
                for (size_t i = c2; i < len[prev][b] && n < MAX_LEN; i++)
                    pop[cur][p][n++] = pop[prev][b][i];
                if (n == 0)
                    pop[cur][p][n++] = pop[prev][a][0];
                len[cur][p] = n;
                cached_heads += c1 > 0;
            }
        }
        eval_all(warm, pop[cur], len[cur], ev[cur]);
        am_search *fresh = am_test_new_search(&f.s, 1);
        eval_all(fresh, pop[cur], len[cur], cold);
        am_search_free(fresh);
        for (size_t p = 0; p < N_PLANS; p++) {
            if (memcmp(&ev[cur][p].fitness, &cold[p].fitness, sizeof cold[p].fitness) != 0 ||
                ev[cur][p].used != cold[p].used)
                fail_msg("generation %d plan %zu: cached fitness %.17g used %zu, uncached "
                         "%.17g used %zu",
                         g, p, ev[cur][p].fitness, ev[cur][p].used, cold[p].fitness,
                         cold[p].used);
            am_test_assert_same_eval(&ev[cur][p], &cold[p]);
            compared++;
        }
    }
    print_message("%zu evaluations over %d generations equal uncached ones; %llu robot steps "
                  "saved by the cache\n",
                  compared, GENERATIONS, (unsigned long long)am_search_cached_steps(warm));
    assert_true(cached_heads > 0 && am_search_cached_steps(warm) > 0);
    am_search_free(warm);
    am_session_close(&f.s);
}

typedef struct key_buf {
    unsigned char b[256];
} key_buf;

static key_buf key_of(am_search *s, const void *state)
{
    key_buf k;
    memset(&k, 0, sizeof k);
    assert_true(am_search_table()->key_size(s) <= sizeof k.b);
    am_search_table()->key(s, state, k.b);
    return k;
}

static int keys_equal(am_search *s, const key_buf *a, const key_buf *b)
{
    return memcmp(a->b, b->b, am_search_table()->key_size(s)) == 0;
}

/* a - b wrapped to (-pi, pi]. */
static double angle_diff(double a, double b)
{
    double d = fmod(a - b, 2 * M_PI);
    if (d > M_PI)
        d -= 2 * M_PI;
    if (d <= -M_PI)
        d += 2 * M_PI;
    return d;
}

/* Two search states are the same state when describe() says so: each limb
 * holds the same contact, the body is at the same pose (moves are whole
 * steps of at least 1 mm or 1 deg, so a distance under 1e-6 is rounding of
 * the same pose), and they work on the same stage. */
static int same_state(am_search *s, const am_state_desc *a, const am_state_desc *b,
                      void *sa, void *sb)
{
    if (*am_search_stage_of(s, sa) != *am_search_stage_of(s, sb) || a->n_limbs != b->n_limbs)
        return 0;
    for (uint32_t l = 0; l < a->n_limbs; l++)
        if (a->limb[l].contact != b->limb[l].contact)
            return 0;
    return fabs(a->body.x - b->body.x) < 1e-6 && fabs(a->body.y - b->body.y) < 1e-6 &&
           fabs(angle_diff(a->body.theta, b->body.theta)) < 1e-6;
}

/* The search key on LIBRA, through the robot's API and the core's table:
 * over the states a breadth-first walk from the start reaches (duplicates
 * and all, reached by different paths), and copies of them on the next
 * stage, two keys are equal exactly when the states are the same state by
 * describe(). Among the pairs are states that differ only in the body
 * angle, only in one peg, and only in the stage. */
#define KEY_STATES 900
#define KEY_EXPAND 30
static void test_state_key_tells_states_apart(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *s = am_test_new_search(&f.s, 1);
    const am_search_api *api = am_search_table();
    size_t ss = api->state_size(s), ks = api->key_size(s), nm = api->n_modules(s);
    unsigned char *st = malloc(KEY_STATES * ss), *keys = malloc(KEY_STATES * ks);
    am_state_desc *desc = malloc(KEY_STATES * sizeof *desc);
    uint32_t *adm = malloc(nm * sizeof *adm);
    assert_true(st && keys && desc && adm);
    am_error err = {0};
    assert_int_equal(api->start(s, st, &err), AM_OK);
    size_t n = 1;
    for (size_t e = 0; e < n && e < KEY_EXPAND && n < KEY_STATES - 1; e++) {
        size_t k = api->admitted(s, st + e * ss, adm);
        for (size_t i = 0; i < k && n < KEY_STATES - 1; i++) {
            int ok = 0, goal = 0;
            assert_int_equal(api->step(s, st + e * ss, adm[i], st + n * ss, &ok, &goal, &err),
                             AM_OK);
            n += ok;
        }
    }
    /* The first states again, one stage on. */
    size_t reached = n;
    for (size_t i = 0; i < reached && n < KEY_STATES; i++, n++) {
        memcpy(st + n * ss, st + i * ss, ss);
        *am_search_stage_of(s, st + n * ss) += 1;
    }
    for (size_t i = 0; i < n; i++) {
        api->key(s, st + i * ss, keys + i * ks);
        f.s.robot_def->describe(f.s.robot, st + i * ss, &desc[i]);
    }
    size_t same = 0, only_theta = 0, only_peg = 0, only_stage = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            const am_state_desc *a = &desc[i], *b = &desc[j];
            void *sa = st + i * ss, *sb = st + j * ss;
            int want = same_state(s, a, b, sa, sb);
            int got = memcmp(keys + i * ks, keys + j * ks, ks) == 0;
            if (want != got)
                fail_msg("states %zu and %zu: %s, but their keys are %s (bodies (%.6f %.6f "
                         "%.6f) and (%.6f %.6f %.6f))",
                         i, j, want ? "the same state" : "different states",
                         got ? "equal" : "different", a->body.x, a->body.y, a->body.theta,
                         b->body.x, b->body.y, b->body.theta);
            same += want;
            int stage_eq = *am_search_stage_of(s, sa) == *am_search_stage_of(s, sb);
            int pose_eq = fabs(a->body.x - b->body.x) < 1e-6 && fabs(a->body.y - b->body.y) < 1e-6;
            int theta_eq = fabs(angle_diff(a->body.theta, b->body.theta)) < 1e-6;
            int pegs_diff = 0;
            for (uint32_t l = 0; l < a->n_limbs; l++)
                pegs_diff += a->limb[l].contact != b->limb[l].contact;
            only_theta += stage_eq && pose_eq && !theta_eq && pegs_diff == 0;
            only_peg += stage_eq && pose_eq && theta_eq && pegs_diff == 1;
            only_stage += !stage_eq && pose_eq && theta_eq && pegs_diff == 0;
        }
    print_message("%zu states: %zu pairs the same state; %zu differ only in the body angle, "
                  "%zu only in one peg, %zu only in the stage\n",
                  n, same, only_theta, only_peg, only_stage);
    assert_true(same > 0 && only_theta > 0 && only_peg > 0 && only_stage > 0);
    free(st), free(keys), free(desc), free(adm);
    am_search_free(s);
    am_session_close(&f.s);
}

/* A macro slot runs every module of its macro, in order: evaluating the
 * macro equals evaluating its modules one slot each (the same fitness,
 * terms and modules counted), and stepping it equals stepping them. */
static void test_macro_runs_all_its_modules(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *plain = am_test_new_search(&f.s, 1);
    const am_search_api *api = am_search_table();
    /* The first MLEN modules of a feasible walk from the start. */
    enum { MLEN = 5 };
    static uint32_t walks[N_PLANS][MAX_LEN];
    size_t wlen[N_PLANS];
    walk_plans(plain, 41, 1, walks, wlen);
    size_t w = 0;
    while (w < N_PLANS && wlen[w] < MLEN)
        w++;
    assert_true(w < N_PLANS);
    size_t ss = api->state_size(plain);
    unsigned char *a = malloc(ss), *b = malloc(ss);
    uint32_t inv[MLEN];
    am_error err = {0};
    assert_int_equal(api->start(plain, a, &err), AM_OK);
    for (size_t i = 0; i < MLEN; i++) {
        int ok, goal;
        assert_int_equal(api->step(plain, a, walks[w][i], b, &ok, &goal, &err), AM_OK);
        assert_true(ok);
        inv[i] = am_search_slot_module(plain, walks[w][i]);
        memcpy(a, b, ss);
    }
    unsigned char *after_walk = malloc(ss);
    memcpy(after_walk, a, ss);
    am_search_free(plain);

    am_macro mac = {.id = "M1", .name = "test macro", .n = MLEN, .module = inv};
    am_search_config cfg = {0};
    cfg.jobs = 1;
    cfg.seed = 1;
    cfg.n_macros = 1;
    cfg.macros = &mac;
    am_search *s = NULL;
    assert_int_equal(am_search_new(&f.s, &cfg, &s, NULL, &err), AM_OK);
    uint32_t mslot = (uint32_t)am_search_n_primitive(s);
    assert_int_equal(api->n_modules(s), mslot + 1);
    uint32_t got[MLEN + 1];
    assert_int_equal(am_search_slot_expand(s, mslot, got, MLEN + 1), MLEN);
    assert_memory_equal(got, inv, sizeof inv);

    /* Evaluated: one macro slot, or its modules slot by slot. */
    uint32_t prim[MLEN];
    for (size_t i = 0; i < MLEN; i++)
        prim[i] = (uint32_t)am_search_module_slot(s, inv[i]);
    const uint32_t *plans[2] = {&mslot, prim};
    size_t lens[2] = {1, MLEN};
    am_eval e[2];
    assert_int_equal(api->evaluate(s, 2, plans, lens, e, &err), AM_OK);
    assert_int_equal(e[0].failed, 0);
    assert_int_equal(e[1].failed, 0);
    assert_int_equal(e[0].used, 1);
    assert_int_equal(e[1].used, MLEN);
    assert_memory_equal(&e[0].fitness, &e[1].fitness, sizeof(double));
    assert_memory_equal(&e[0].terms, &e[1].terms, sizeof e[0].terms);
    assert_true(e[0].terms.length == MLEN);

    /* Stepped: the state after the macro is the state after the walk. */
    assert_int_equal(api->start(s, a, &err), AM_OK);
    int ok, goal;
    assert_int_equal(api->step(s, a, mslot, b, &ok, &goal, &err), AM_OK);
    assert_true(ok);
    key_buf kb = key_of(s, b), kw = key_of(s, after_walk);
    assert_true(keys_equal(s, &kb, &kw));
    assert_memory_equal(b, after_walk, ss);

    /* Traced: the plan file's trace lists every module, each marked. */
    long slot_of_each[MLEN];
    for (size_t i = 0; i < MLEN; i++)
        slot_of_each[i] = (long)mslot;
    am_trace t;
    assert_int_equal(am_search_trace(s, inv, slot_of_each, MLEN, &t, &err), AM_OK);
    assert_int_equal(t.n, MLEN);
    for (size_t i = 0; i < MLEN; i++) {
        assert_int_equal(t.step[i].module, inv[i]);
        assert_int_equal(t.step[i].macro, (long)mslot);
    }
    assert_memory_equal(&t.fitness, &e[0].fitness, sizeof(double));
    am_trace_free(&t);

    free(a), free(b), free(after_walk);
    am_search_free(s);
    am_session_close(&f.s);
}

static void test_jobs_do_not_change_results(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *one = am_test_new_search(&f.s, 1);
    static uint32_t plans[N_PLANS][MAX_LEN];
    size_t len[N_PLANS];
    random_plans(one, 3, plans, len);
    am_eval e1[N_PLANS], e2[N_PLANS];
    eval_all(one, plans, len, e1);
    am_search_free(one);
    am_search *two = am_test_new_search(&f.s, 2);
    eval_all(two, plans, len, e2);
    for (size_t p = 0; p < N_PLANS; p++)
        am_test_assert_same_eval(&e1[p], &e2[p]);
    am_search_free(two);
    am_session_close(&f.s);
}

/* Evaluation agrees with a step-by-step trace of the same modules. */
static void test_evaluate_agrees_with_trace(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/ladder.yaml");
    am_search *s = am_test_new_search(&f.s, 1);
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
    am_search *s = am_test_new_search(&f.s, 1);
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
    am_search *s = am_test_new_search(&f.s, 1);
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
        cmocka_unit_test(test_cache_over_generations),
        cmocka_unit_test(test_state_key_tells_states_apart),
        cmocka_unit_test(test_macro_runs_all_its_modules),
        cmocka_unit_test(test_jobs_do_not_change_results),
        cmocka_unit_test(test_evaluate_agrees_with_trace),
        cmocka_unit_test(test_evaluate_refuses_unknown_slot),
        cmocka_unit_test(test_admitted_are_kept_and_removed_fail),
        cmocka_unit_test(test_macro_find_cycle),
        cmocka_unit_test(test_macro_slot_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
