/* The simplega baseline planner end to end, on the fixture "toy" robot: it
 * reaches a near goal, gives the same plan file whatever --jobs is, says
 * which budget ran out when it finds nothing, and refuses bad parameters.
 * (make bench measures it against ga on LIBRA.) */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "support/run.h"

#define FIXTURES AM_BUILD_DIR "/tests/fixtures/plugins"
#define TASKS "tests/fixtures/tasks/"

static am_test_result r;

static int run_argv(const char **args)
{
    const char *argv[24] = {am_test_amplan()};
    for (size_t i = 0; args[i] && i < 22; i++)
        argv[i + 1] = args[i];
    assert_int_equal(am_test_run(argv, FIXTURES, &r), 0);
    return r.status;
}

#define RUN(...)                                                                              \
    run_argv((const char *[]){"--planner", "simplega", "--no-lcm", "--quiet", __VA_ARGS__, NULL})

/* The plan file without its run: section, malloc'ed. */
static char *plan_without_run(const char *path)
{
    char *text = am_test_plan_body(path);
    assert_non_null(text);
    return text;
}

static void test_reaches_a_near_goal(void **state)
{
    (void)state;
    char out[512];
    am_test_tmp_path(out, sizeof out, "simplega_near.plan.yaml");
    assert_int_equal(RUN("-t", TASKS "toy_near.yaml", "--jobs", "1", "--out", out), 0);
    assert_non_null(strstr(r.out, "plan reaches the goal: "));
    char *text = plan_without_run(out);
    assert_non_null(strstr(text, "planner: {name: \"simplega\", population: 100,"));
    free(text);
}

/* Breeding runs for the whole budget on a goal no plan reaches (toy_good's
 * goal lies between two steps); both thread counts give the same file. */
static void test_budget_and_jobs(void **state)
{
    (void)state;
    char a[512], b[512];
    am_test_tmp_path(a, sizeof a, "simplega_j1.plan.yaml");
    am_test_tmp_path(b, sizeof b, "simplega_j2.plan.yaml");
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "simplega.generations=30",
                         "--seed", "5", "--jobs", "1", "--out", a),
                     1);
    assert_non_null(
        strstr(r.out, "planner: no plan reaches the goal after 30 generations (3000 evaluations)\n"));
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "simplega.generations=30",
                         "--seed", "5", "--jobs", "2", "--out", b),
                     1);
    char *ta = plan_without_run(a), *tb = plan_without_run(b);
    assert_string_equal(ta, tb);
    free(ta);
    free(tb);

    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "simplega.evaluations=450",
                         "--out", a),
                     1);
    assert_non_null(strstr(r.out, "within the evaluation budget (500 evaluations, 5 generations)"));
}

static void test_bad_parameters(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "simplega.population=4",
                         "--param", "simplega.elite=4"),
                     3);
    assert_non_null(strstr(r.err, "planner simplega: elite (4) must be less than population (4)"));
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "simplega.mutation=2"), 2);
    assert_non_null(strstr(r.err, "simplega"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reaches_a_near_goal),
        cmocka_unit_test(test_budget_and_jobs),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
