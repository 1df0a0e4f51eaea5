/* The words the core's outputs use for a robot's parts (ABI 1.6, robot.h's
 * limb_name .. output_flags; core/src/robot_words.c): a robot's own words
 * in its plan trace and terminal table (the rover; a fixture without
 * torques, which gets no torque columns), LIBRA's words and torques for a
 * robot built before 1.6 (an ABI 1.5 fixture whose bytes past its
 * descriptor hold other words), and words that cannot be a plan file's key
 * refused. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "robot_words.h"
#include "support/run.h"

#define FIXTURES AM_BUILD_DIR "/tests/fixtures/plugins"

static am_test_result r; /* large: static */

/* Replay one module "001" of the fixture robot on task; the trace file's
 * text (malloc'ed), the terminal's in r. */
static char *replay_fixture(const char *robot, const char *task)
{
    char plan[512], out[512];
    am_test_tmp_path(plan, sizeof plan, "words_in.plan.yaml");
    am_test_tmp_path(out, sizeof out, "words_out.plan.yaml");
    FILE *f = fopen(plan, "w");
    assert_non_null(f);
    fprintf(f, "format: amplan-plan/1\nrobot: \"%s\"\nmodules: [\"001\"]\n", robot);
    assert_int_equal(fclose(f), 0);
    const char *argv[] = {am_test_amplan(), "-t", task, "--replay", plan, "--out", out,
                          "--no-lcm", "--quiet", NULL};
    assert_int_equal(am_test_run(argv, FIXTURES, &r), 0);
    if (r.status > 1)
        fail_msg("replay on %s: exit %d: %s", robot, r.status, r.err);
    char *text = am_test_slurp(out);
    assert_non_null(text);
    remove(plan);
    remove(out);
    return text;
}

/* The trace: from "trace:" to the run section. */
static char *trace_of(char *text)
{
    char *t = strstr(text, "\ntrace:\n");
    assert_non_null(t);
    char *end = strstr(t, "\n# What measures the machine");
    assert_non_null(end);
    *end = '\0';
    return t;
}

static void test_abi15_robot_gets_todays_words(void **state)
{
    (void)state;
    char *text = replay_fixture("older15", "tests/fixtures/tasks/abi15_robot.yaml");
    const char *t = trace_of(text);
    assert_non_null(strstr(t, "  legs:\n  - {leg: 1, peg: 7, hip: [0, 0], knee: [0, 0], "
                              "foot: [0.25, 0], q: [0, 0], torque: [1.5, 0]}\n"
                              "  peak_torque: 1.5\n"));
    assert_non_null(strstr(t, "  torque_ratio: "));
    assert_null(strstr(t, "wrong"));
    assert_non_null(strstr(r.out, " step  module  name                              peak torque\n"));
    assert_non_null(strstr(r.out, "\npeak joint torque: "));
    free(text);
}

static void test_robot_without_torques_gets_its_words_and_no_torque_column(void **state)
{
    (void)state;
    char *text = replay_fixture("worded", "tests/fixtures/tasks/words_robot.yaml");
    const char *t = trace_of(text);
    assert_non_null(strstr(t, "  sticks:\n  - {stick: 1, hold: 7, base: [0, 0], tip: [0, 0], "
                              "p2: [0, 0], q: [0]}\n"));
    assert_null(strstr(t, "torque"));
    assert_null(strstr(t, "legs"));
    assert_non_null(strstr(r.out, " step  module  name\n"));
    assert_non_null(strstr(r.out, "\n    1  001     do nothing\n"));
    assert_null(strstr(r.out, "torque"));
    free(text);
}

static void test_rover_trace_in_its_words(void **state)
{
    (void)state;
    char out[512];
    am_test_tmp_path(out, sizeof out, "rover_words.plan.yaml");
    const char *args[] = {"-t", "tasks/rover_slope_two_samples.yaml", "--replay",
                          "tests/fixtures/plans/rover_tips.plan.yaml", "--out", out, "--no-lcm",
                          "--quiet", NULL};
    assert_int_equal(am_test_amplan_run(args, &r), 1); /* it tips over at step 12 */
    char *text = am_test_slurp(out);
    assert_non_null(text);
    const char *t = trace_of(text);
    assert_non_null(strstr(t, "  arms:\n  - {arm: 1, rock: ~, shoulder: ["));
    assert_non_null(strstr(t, "  - {arm: 1, rock: 1, shoulder: ["));
    assert_non_null(strstr(t, "], elbow: ["));
    assert_non_null(strstr(t, "], gripper: ["));
    assert_non_null(strstr(t, "], torque: [")); /* the arm's hold torques */
    static const char *const libra_words[] = {"legs:", "leg:", "peg:", "hip:", "knee:", "foot:"};
    for (size_t i = 0; i < sizeof libra_words / sizeof libra_words[0]; i++)
        if (strstr(t, libra_words[i]))
            fail_msg("the rover's trace says '%s'", libra_words[i]);
    free(text);
    remove(out);
}

/* A descriptor with every 1.6 word given (size: the whole of it). */
static am_robot_def worded(const char *limb, const char *limbs, const char *contact,
                           const char *const *points)
{
    am_robot_def d;
    memset(&d, 0, sizeof d);
    d.header.size = sizeof d;
    d.limb_name = limb;
    d.limbs_name = limbs;
    d.contact_name = contact;
    d.point_names = points;
    return d;
}

static void test_words_that_are_not_keys_are_refused(void **state)
{
    (void)state;
    static const char *const ok[] = {"shoulder", "elbow", "gripper", NULL};
    static const char *const q_point[] = {"base", "q", NULL};
    static const char *const same[] = {"tip", "tip", NULL};
    static const char *const spaced[] = {"the tip", NULL};
    static const char *const seven[] = {"a", "b", "c", "d", "e", "f", "g", NULL};
    static const struct {
        const char *limb, *limbs, *contact;
        const char *const *points;
        const char *why; /* NULL: accepted */
    } cases[] = {
        {"arm", "arms", "rock", ok, NULL},
        {NULL, NULL, NULL, NULL, NULL},
        {"Arm", "arms", "rock", ok, "limb_name must start with a lower-case letter (a plan file's key)"},
        {"arm", "arms: x", "rock", ok, "limbs_name may hold only a-z, 0-9 and _ (a plan file's key)"},
        {"arm", "body", "rock", ok, "limbs_name 'body' is a key of a trace entry already"},
        {"arm", "arms", "arm", ok, "'arm' names two keys of a limb's entry in a plan file's trace"},
        {NULL, NULL, NULL, q_point, "'q' names two keys of a limb's entry in a plan file's trace"},
        {NULL, NULL, NULL, same, "'tip' names two keys of a limb's entry in a plan file's trace"},
        {NULL, NULL, NULL, spaced, "point_names[0] may hold only a-z, 0-9 and _"},
        {NULL, NULL, NULL, seven, "point_names lists more than 6 names"},
    };
    char why[160];
    am_robot_def d;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        d = worded(cases[i].limb, cases[i].limbs, cases[i].contact, cases[i].points);
        why[0] = '\0';
        int st = am_robot_words_check(&d, why, sizeof why);
        assert_int_equal(st, cases[i].why ? AM_ERR_PLUGIN : AM_OK);
        assert_string_equal(why, cases[i].why ? cases[i].why : "");
    }
    /* A 1.5 descriptor ends before the words: nothing to check, the defaults. */
    d = worded("Bad word", NULL, NULL, NULL);
    d.output_flags = AM_ROBOT_NO_TORQUES;
    d.header.size = offsetof(am_robot_def, limb_name);
    assert_int_equal(am_robot_words_check(&d, why, sizeof why), AM_OK);
    am_words w;
    am_robot_words(&d, &w);
    assert_string_equal(w.limb, "leg");
    assert_string_equal(w.point[2], "foot");
    assert_true(w.torques);
    assert_false(w.own);
}

/* Its report has no torque plot: no torque.svg, no torque figure or link in
 * the page; LIBRA's (the same replay on the ladder) has both. */
static void test_report_without_torques_has_no_torque_plot(void **state)
{
    (void)state;
    const char *robots[2] = {"worded", "libra"};
    const char *tasks[2] = {"tests/fixtures/tasks/words_robot.yaml", "tasks/ladder.yaml"};
    for (int k = 0; k < 2; k++) {
        char plan[512], out[512], dir[512], svg[600], index[600];
        am_test_tmp_path(plan, sizeof plan, "words_report_in.plan.yaml");
        am_test_tmp_path(out, sizeof out, "words_report_out.plan.yaml");
        am_test_tmp_path(dir, sizeof dir, "words_report");
        FILE *f = fopen(plan, "w");
        assert_non_null(f);
        fprintf(f, "format: amplan-plan/1\nrobot: \"%s\"\nmodules: [\"%s\"]\n", robots[k],
                k ? "003" : "001");
        assert_int_equal(fclose(f), 0);
        const char *argv[] = {am_test_amplan(), "-t", tasks[k], "--replay", plan, "--out", out,
                              "--report", dir, "--no-lcm", "--quiet", NULL};
        assert_int_equal(am_test_run(argv, FIXTURES, &r), 0);
        if (r.status > 1)
            fail_msg("replay on %s: exit %d: %s", robots[k], r.status, r.err);
        snprintf(svg, sizeof svg, "%s/torque.svg", dir);
        snprintf(index, sizeof index, "%s/index.html", dir);
        char *page = am_test_slurp(index);
        assert_non_null(page);
        if (k == 0) {
            assert_int_equal(access(svg, F_OK), -1);
            assert_null(strstr(page, "torque.svg"));
            assert_null(strstr(page, "Peak joint torque per step"));
        } else {
            assert_int_equal(access(svg, F_OK), 0);
            assert_non_null(strstr(page, "<a href=\"torque.svg\">torque.svg</a>"));
        }
        free(page);
        char cmd[700];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        assert_int_equal(system(cmd), 0);
        remove(plan);
        remove(out);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_abi15_robot_gets_todays_words),
        cmocka_unit_test(test_robot_without_torques_gets_its_words_and_no_torque_column),
        cmocka_unit_test(test_report_without_torques_has_no_torque_plot),
        cmocka_unit_test(test_rover_trace_in_its_words),
        cmocka_unit_test(test_words_that_are_not_keys_are_refused),
    };
    return cmocka_run_group_tests_name("robot_words", tests, NULL, NULL);
}
