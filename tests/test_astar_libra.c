/* The informed search on real robots:
 * - LIBRA's heuristic (robots/libra/libra_heuristic.c) is admissible on
 *   real states: every state reachable in two small tasks (one with a
 *   sub-goal) is enumerated through the search API, the exact remaining
 *   length of each is computed backwards from the goal, and h never
 *   exceeds it; h is not trivially 0;
 * - a robot built for ABI 1.2 (no hook in its descriptor, a wrong one in
 *   the bytes after it) is searched with h = 0;
 * - on the ladder, astar at w = 1 plans as short as bfs;
 * - the plan file (outside run:) is the same for --jobs 1 and 2;
 * - the taller ladders' task (130 pegs) loads: pegs past 90 are grabbed by
 *   modules Np<id>, which no N91..N99 can be, and every id is unique. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "../plugins/shared/key_set.h"
#include "search.h"
#include "session.h"
#include "support/open_session.h"
#include "support/run.h"

#define FIXTURES AM_BUILD_DIR "/tests/fixtures/plugins"
#define MAX_STATES 40000u
#define NO_DIST UINT32_MAX

/* Every reachable state of task, its successors, and the exact number of
 * search modules from it to the goal; checks h <= that on each. */
static void check_admissible(const char *task)
{
    am_session ses;
    am_test_open_session(&ses, task, 1);
    am_search *s = am_test_new_search(&ses, 1);
    const am_search_api *api = am_search_table();
    const size_t ss = api->state_size(s), nm = api->n_modules(s);
    unsigned char *states = malloc((size_t)MAX_STATES * ss), *next = malloc(ss);
    unsigned char *key = malloc(api->key_size(s));
    uint32_t *adm = malloc(nm * sizeof *adm);
    /* Edges: successor index, or NO_DIST - 1 for a step reaching the goal. */
    uint32_t *edge = NULL, *first = calloc(MAX_STATES + 1, sizeof *first);
    size_t n_edges = 0, edge_cap = 0;
    key_set set;
    assert_int_equal(key_set_init(&set, api->key_size(s)), 0);
    am_error err = {0};
    assert_int_equal(api->start(s, states, &err), AM_OK);
    api->key(s, states, key);
    size_t slot;
    assert_int_equal(key_set_reserve(&set), 0);
    (void)key_set_find(&set, key, &slot);
    key_set_put(&set, slot, key);
    for (size_t i = 0; i < set.count; i++) {
        first[i] = (uint32_t)n_edges;
        size_t n = api->admitted(s, states + i * ss, adm);
        for (size_t j = 0; j < n; j++) {
            int ok, goal;
            assert_int_equal(api->step(s, states + i * ss, adm[j], next, &ok, &goal, &err), AM_OK);
            if (!ok)
                continue;
            uint32_t to = NO_DIST - 1;
            if (!goal) {
                api->key(s, next, key);
                assert_int_equal(key_set_reserve(&set), 0);
                to = key_set_find(&set, key, &slot);
                if (to == KEY_SET_NONE) {
                    if (set.count >= MAX_STATES)
                        fail_msg("%s: more than %u reachable states", task, MAX_STATES);
                    to = key_set_put(&set, slot, key);
                    memcpy(states + (size_t)to * ss, next, ss);
                }
            }
            if (n_edges == edge_cap) {
                edge_cap = edge_cap ? 2 * edge_cap : 4096;
                edge = realloc(edge, edge_cap * sizeof *edge);
                assert_non_null(edge);
            }
            edge[n_edges++] = to;
        }
    }
    const size_t n = set.count;
    first[n] = (uint32_t)n_edges;
    /* Exact remaining lengths: relax until nothing changes (unit costs). */
    uint32_t *dist = malloc(n * sizeof *dist);
    for (size_t i = 0; i < n; i++)
        dist[i] = NO_DIST;
    for (int changed = 1; changed;) {
        changed = 0;
        for (size_t i = 0; i < n; i++)
            for (uint32_t e = first[i]; e < first[i + 1]; e++) {
                uint32_t d = edge[e] == NO_DIST - 1 ? 1
                             : dist[edge[e]] == NO_DIST ? NO_DIST
                                                        : dist[edge[e]] + 1;
                if (d < dist[i]) {
                    dist[i] = d;
                    changed = 1;
                }
            }
    }
    size_t with_plan = 0, informed = 0, tight = 0;
    double h_start = api->heuristic(s, states);
    for (size_t i = 0; i < n; i++) {
        if (dist[i] == NO_DIST)
            continue;
        with_plan++;
        double h = api->heuristic(s, states + i * ss);
        if (h > dist[i])
            fail_msg("%s: state %zu: h = %g exceeds the true remaining length %u", task, i, h,
                     dist[i]);
        informed += h > 0;
        tight += h == dist[i];
    }
    print_message("%s: %zu states, %zu with a plan; h > 0 on %zu, exact on %zu; start: h = %g, "
                  "shortest %u\n",
                  task, n, with_plan, informed, tight, h_start, dist[0]);
    assert_true(dist[0] != NO_DIST);
    assert_true(with_plan > 100);
    assert_true(informed > with_plan / 2); /* the bound says something */
    free(dist);
    free(edge);
    free(first);
    key_set_free(&set);
    free(states);
    free(next);
    free(key);
    free(adm);
    am_search_free(s);
    am_session_close(&ses);
}

static void test_libra_admissible(void **state)
{
    (void)state;
    check_admissible(AM_SRC_DIR "/tests/fixtures/tasks/modified_ladder_step2.yaml");
}

static void test_libra_admissible_subgoal(void **state)
{
    (void)state;
    check_admissible(AM_SRC_DIR "/tests/fixtures/tasks/modified_ladder_step2_subgoal.yaml");
}

static void test_abi12_robot_gets_zero(void **state)
{
    (void)state;
    setenv("AMPLAN_PLUGIN_PATH", FIXTURES, 1);
    am_session ses;
    am_test_open_session(&ses, AM_SRC_DIR "/tests/fixtures/tasks/abi12_robot.yaml", 1);
    unsetenv("AMPLAN_PLUGIN_PATH");
    assert_int_equal(ses.robot_plugin->header->abi_minor, 2);
    am_search *s = am_test_new_search(&ses, 1);
    const am_search_api *api = am_search_table();
    unsigned char st[64];
    am_error err = {0};
    assert_true(api->state_size(s) <= sizeof st);
    assert_int_equal(api->start(s, st, &err), AM_OK);
    assert_true(api->heuristic(s, st) == 0);
    am_search_free(s);
    am_session_close(&ses);
}

/* The length in "plan reaches the goal: N modules". */
static long plan_length(const char *planner, const char *weight)
{
    char out[512];
    am_test_tmp_path(out, sizeof out, "astar_ladder.plan.yaml");
    const char *args[] = {"-t", "tasks/ladder.yaml", "--planner", planner, "--param", weight,
                          "--jobs", "1", "--no-lcm", "--quiet", "--out", out, NULL};
    const char *bfs_args[] = {"-t", "tasks/ladder.yaml", "--planner", planner, "--jobs", "1",
                              "--no-lcm", "--quiet", "--out", out, NULL};
    static am_test_result r;
    assert_int_equal(am_test_amplan_run(weight ? args : bfs_args, &r), 0);
    assert_int_equal(r.status, 0);
    const char *p = strstr(r.out, "plan reaches the goal: ");
    assert_non_null(p);
    remove(out);
    return strtol(p + strlen("plan reaches the goal: "), NULL, 10);
}

static void test_ladder_as_short_as_bfs(void **state)
{
    (void)state;
    long bfs = plan_length("bfs", NULL);
    long astar = plan_length("astar", "astar.weight=1");
    assert_true(bfs > 0);
    assert_int_equal(astar, bfs);
}

static char *plan_body_with_jobs(const char *jobs)
{
    char out[512];
    am_test_tmp_path(out, sizeof out, "astar_jobs.plan.yaml");
    const char *args[] = {"-t", "tasks/modified_ladder.yaml", "--planner", "astar", "--param",
                          "astar.objective=peak", "--jobs", jobs, "--no-lcm", "--quiet", "--out",
                          out, NULL};
    static am_test_result r;
    assert_int_equal(am_test_amplan_run(args, &r), 0);
    assert_int_equal(r.status, 0);
    char *body = am_test_plan_body(out);
    assert_non_null(body);
    remove(out);
    return body;
}

static void test_same_plan_for_any_jobs(void **state)
{
    (void)state;
    char *one = plan_body_with_jobs("1"), *two = plan_body_with_jobs("2");
    assert_string_equal(one, two);
    free(one);
    free(two);
}

static void test_tall_ladder_module_ids(void **state)
{
    (void)state;
    am_session ses;
    am_test_open_session(&ses, AM_SRC_DIR "/tasks/ladder_k8.yaml", 0);
    size_t n = ses.n_modules, found = 0;
    assert_int_equal(n, 21 + 3 * 130);
    for (size_t i = 0; i < n; i++) {
        const am_module_info *m = &ses.modules[i];
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(m->id, ses.modules[j].id);
        if (strcmp(m->id, "190") == 0) {
            assert_string_equal(m->name, "leg 1 grab peg 90");
            found++;
        } else if (strcmp(m->id, "191") == 0) {
            assert_string_equal(m->name, "leg 1 grab nearest open peg");
            found++;
        } else if (strcmp(m->id, "3p130") == 0) {
            assert_string_equal(m->name, "leg 3 grab peg 130");
            found++;
        }
    }
    assert_int_equal(found, 3);
    am_session_close(&ses);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_libra_admissible),
        cmocka_unit_test(test_libra_admissible_subgoal),
        cmocka_unit_test(test_abi12_robot_gets_zero),
        cmocka_unit_test(test_ladder_as_short_as_bfs),
        cmocka_unit_test(test_same_plan_for_any_jobs),
        cmocka_unit_test(test_tall_ladder_module_ids),
    };
    return cmocka_run_group_tests_name("astar_libra", tests, NULL, NULL);
}
