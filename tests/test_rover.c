/* The rover robot (robots/rover) end to end: the shipped planners plan its
 * tasks to the goal and --replay confirms the plans; tip-over, power and bad
 * task files fail with their messages. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "support/run.h"

static am_test_result r; /* large: static */

/* Run amplan with args (NULL-terminated), --quiet and --out plan. */
static int amplan(const char *plan, const char *const *args)
{
    const char *argv[32];
    size_t n = 0;
    for (; args[n]; n++)
        argv[n] = args[n];
    argv[n++] = "--quiet";
    argv[n++] = "--out";
    argv[n++] = plan;
    argv[n] = NULL;
    return am_test_amplan_run(argv, &r);
}

/* Plan task with the planner args, check the plan file reaches the goal and
 * that replaying it reaches the goal too. */
static void plan_and_replay(const char *task, const char *const *planner, const char *name)
{
    char plan[512], replay[600];
    am_test_tmp_path(plan, sizeof plan, name);
    snprintf(replay, sizeof replay, "%s.replay", plan);
    const char *args[24] = {"-t", task};
    size_t n = 2;
    for (size_t i = 0; planner[i]; i++)
        args[n++] = planner[i];
    args[n] = NULL;
    int rc = amplan(plan, args);
    if (rc != 0)
        fail_msg("%s: exit %d: %s", task, rc, r.err);
    char *text = am_test_slurp(plan);
    assert_non_null(text);
    assert_non_null(strstr(text, "robot: \"rover\""));
    assert_non_null(strstr(text, "result: {reached: true, failed_step: ~"));
    /* Every sample went in the bin and the rover came home: all stages. */
    const char *st = strstr(text, "stages_reached: ");
    int reached = -1, stages = -2;
    assert_non_null(st);
    assert_int_equal(sscanf(st, "stages_reached: %d, stages: %d", &reached, &stages), 2);
    assert_int_equal(reached, stages);
    free(text);

    const char *again[] = {"-t", task, "--replay", plan, NULL};
    assert_int_equal(amplan(replay, again), 0);
    text = am_test_slurp(replay);
    assert_non_null(text);
    assert_non_null(strstr(text, "replay_of: "));
    assert_non_null(strstr(text, "result: {reached: true, failed_step: ~"));
    free(text);
    remove(plan);
    remove(replay);
}

static void test_bfs_plans_one_sample(void **state)
{
    (void)state;
    const char *bfs[] = {"--planner", "bfs", NULL};
    plan_and_replay("tasks/rover_one_sample.yaml", bfs, "rover1_bfs.plan.yaml");
}

static void test_bfs_plans_two_samples_on_the_slope(void **state)
{
    (void)state;
    const char *bfs[] = {"--planner", "bfs", NULL};
    plan_and_replay("tasks/rover_slope_two_samples.yaml", bfs, "rover2_bfs.plan.yaml");
}

static void test_ga_plans_one_sample(void **state)
{
    (void)state;
    /* A small GA run: on this task the goal is first reached within a few
     * generations (seed 1). */
    const char *ga[] = {"--planner", "ga", "--seed", "1", "--param", "ga.population=40",
                        "--param", "ga.generations=60", NULL};
    plan_and_replay("tasks/rover_one_sample.yaml", ga, "rover1_ga.plan.yaml");
}

/* The trace's first failure, or "" if none. */
static const char *failure_of(const char *plan, char *buf, size_t size)
{
    char *text = am_test_slurp(plan);
    assert_non_null(text);
    const char *f = strstr(text, "failure: \"");
    buf[0] = '\0';
    if (f) {
        f += strlen("failure: \"");
        size_t n = strcspn(f, "\"");
        snprintf(buf, size, "%.*s", (int)(n < size ? n : size - 1), f);
    }
    free(text);
    return buf;
}

static void test_heavy_sample_at_full_reach_tips_the_rover(void **state)
{
    (void)state;
    char out[512], why[512];
    am_test_tmp_path(out, sizeof out, "rover_tips.plan.yaml");
    const char *args[] = {"-t", "tasks/rover_slope_two_samples.yaml", "--replay",
                          "tests/fixtures/plans/rover_tips.plan.yaml", NULL};
    assert_int_equal(amplan(out, args), 1);
    failure_of(out, why, sizeof why);
    assert_non_null(strstr(why, "the rover tips over: its centre of mass is at x = "));
    char *text = am_test_slurp(out);
    assert_non_null(strstr(text, "failed_step: 12,")); /* the grab, not the reach */
    free(text);
    remove(out);
}

/* The 38-degree climb holds on the shipped 40 W power system and fails on
 * a 30 W one (the model file with only power.limit changed). */
static void test_power_limits_the_climb(void **state)
{
    (void)state;
    char out[512], model[512], why[512], param[700];
    am_test_tmp_path(out, sizeof out, "rover_climb.plan.yaml");
    am_test_tmp_path(model, sizeof model, "rover_30W.yaml");
    const char *climb[] = {"-t", "tests/fixtures/tasks/rover_steep.yaml", "--replay",
                           "tests/fixtures/plans/rover_climb.plan.yaml", NULL, NULL, NULL};
    assert_int_equal(amplan(out, climb), 1); /* short of the goal, but no failure */
    assert_string_equal(failure_of(out, why, sizeof why), "");

    char *text = am_test_slurp(AM_SRC_DIR "/robots/rover/rover.yaml");
    assert_non_null(text);
    char *limit = strstr(text, "  limit: 40 ");
    assert_non_null(limit);
    memcpy(limit, "  limit: 30 ", strlen("  limit: 30 "));
    FILE *f = fopen(model, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    free(text);
    snprintf(param, sizeof param, "rover.model=%s", model);
    climb[4] = "--param";
    climb[5] = param;
    assert_int_equal(amplan(out, climb), 1);
    failure_of(out, why, sizeof why);
    assert_non_null(strstr(why, "W, more than the 30.0 W the power system gives"));
    remove(out);
    remove(model);
}

static const struct {
    const char *file, *want;
} bad_tasks[] = {
    {"rover_bad_unknown_sample.yaml",
     ":11:16: the goal samples rock 7, which the world does not have"},
    {"rover_bad_terrain_order.yaml",
     ":4:30: terrain x must increase by more than 5 mm from point to point"},
    {"rover_bad_duplicate_rock.yaml", ":7:12: duplicate rock id 1 (first at line 6)"},
    {"rover_bad_rock_off_terrain.yaml", ":7:18: rock 2 lies off the terrain"},
    {"rover_bad_inventory_key.yaml", ":14:3: unknown key 'drive_stp' (did you mean 'drive_step'?)"},
    {"rover_bad_start_off_terrain.yaml",
     ":9:3: the start state is not valid: the rover would leave the terrain (rear wheel at x = "
     "-1.500 m)"},
};

static void test_bad_tasks_say_file_line_col(void **state)
{
    (void)state;
    char out[512];
    am_test_tmp_path(out, sizeof out, "rover_bad.plan.yaml");
    for (size_t i = 0; i < sizeof bad_tasks / sizeof bad_tasks[0]; i++) {
        char task[256], want[512];
        snprintf(task, sizeof task, "tests/fixtures/tasks/%s", bad_tasks[i].file);
        snprintf(want, sizeof want, "amplan: %s%s\n", task, bad_tasks[i].want);
        const char *args[] = {"-t", task, NULL};
        assert_int_equal(amplan(out, args), 2);
        assert_string_equal(r.err, want);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bfs_plans_one_sample),
        cmocka_unit_test(test_bfs_plans_two_samples_on_the_slope),
        cmocka_unit_test(test_ga_plans_one_sample),
        cmocka_unit_test(test_heavy_sample_at_full_reach_tips_the_rover),
        cmocka_unit_test(test_power_limits_the_climb),
        cmocka_unit_test(test_bad_tasks_say_file_line_col),
    };
    return cmocka_run_group_tests_name("rover", tests, NULL, NULL);
}
