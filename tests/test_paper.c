/* The paper's findings (section 3) as end-to-end checks of what amplan
 * shows; `make paper` (tests/paper/paper.sh) runs the same experiments and
 * prints the table. Where a finding does not hold in our model, the test
 * asserts what we measured, and tasks/README.md and the README say so. The GA
 * runs of findings 1, 3 and 5 are in tests/test_plans.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "support/plan_check.h"
#include "support/run.h"

static am_test_result r;

/* One oz-in in N*m (an ounce-force of 4.4482216152605 / 16 N at an inch). */
#define OZ_IN (4.4482216152605 / 16 * 0.0254)

#define RECON "libra.model=reconstruction"

#define RUN(...) am_test_amplan_run((const char *const[]){__VA_ARGS__, NULL}, &r)

/* Finding 2: without 005/006 no plan climbs the modified ladder, and the
 * complete search (sound filters only) proves it; on the default model
 * ("premises") that is for the paper's reason, tested below: the plain ladder
 * needs no rotation. */
static void test_no_plan_without_rotation(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "norot.plan.yaml");
    assert_int_equal(RUN("-t", "tasks/modified_ladder_norot.yaml", "--planner", "bfs", "--out", out,
                         "--quiet", "--no-lcm"),
                     1);
    assert_non_null(
        strstr(r.out, "planner: no plan: 162 states explored, none reaches the goal\n"));
    /* The modules are gone from the inventory, not merely unused. */
    assert_int_equal(RUN("-t", "tasks/modified_ladder_norot.yaml", "--list-modules"), 0);
    assert_non_null(strstr(r.out, "  005    rotate body +                    removed by filter "
                                  "'exclude'"));
    unlink(out);
}

/* The legs of plan file path's grabs (a module "N.." other than "N00"), a
 * leg's consecutive re-grips counted once, into legs (at most max). */
static size_t grab_legs(const char *path, int *legs, size_t max)
{
    char *text = am_test_slurp(path);
    assert_non_null(text);
    char *p = strstr(text, "\nmodules: [");
    assert_non_null(p);
    char *end = strchr(p, ']');
    assert_non_null(end);
    size_t n = 0;
    for (p = strchr(p, '"'); p && p < end; p = strchr(strchr(p + 1, '"') + 1, '"')) {
        int leg = p[1] - '0';
        if (leg < 1 || leg > 3 || strncmp(p + 2, "00\"", 3) == 0)
            continue;
        if (n == 0 || legs[n - 1] != leg) {
            assert_true(n < max);
            legs[n++] = leg;
        }
    }
    free(text);
    return n;
}

/* The premise the default model was chosen by (robots/libra/README.md, "The
 * geometry study"): the plain ladder is climbable without rotation, with a
 * periodic gait, which is why the paper needed rotation only once four pegs
 * were removed. The informed search's proven-shortest plan without 005/006
 * (the geometry study's check) repeats one cyclic order of the three legs. */
static void test_ladder_without_rotation(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "ladder_norot.plan.yaml");
    assert_int_equal(RUN("-t", "tasks/ladder_norot.yaml", "--planner", "astar", "--out", out,
                         "--quiet", "--no-lcm"),
                     0);
    assert_non_null(strstr(r.out, "planner: a shortest plan: 41 modules (proved by the search at "
                                  "w = 1); 461 states\n"));
    int legs[64];
    size_t n = grab_legs(out, legs, 64);
    /* Whatever its length: every leg re-grips at least twice, and the grabs
     * keep one cyclic order (each the same as three grabs before). */
    assert_true(n >= 6);
    for (size_t i = 3; i < n; i++)
        assert_int_equal(legs[i], legs[i - 3]);
    assert_true(legs[0] != legs[1] && legs[1] != legs[2] && legs[0] != legs[2]);
    am_test_plan_facts pf;
    am_test_plan_facts_of(out, 0, &pf);
    assert_true(pf.reached);
    assert_int_equal(pf.repeated, 0);
    assert_int_equal(pf.outside_limits, 0);
    unlink(out);
}

/* Finding 4: with 6-in body steps the complete search proves there is no
 * plan; with 2-in steps (the largest that works on the default model, see
 * `make paper`; 3 in on the first reconstruction) there is one. */
static void test_body_step(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "step.plan.yaml");
    assert_int_equal(RUN("-t", "tests/fixtures/tasks/modified_ladder_step6.yaml", "--planner",
                         "bfs", "--out", out, "--quiet", "--no-lcm"),
                     1);
    assert_non_null(
        strstr(r.out, "planner: no plan: 1075 states explored, none reaches the goal\n"));
    assert_int_equal(RUN("-t", "tests/fixtures/tasks/modified_ladder_step2.yaml", "--planner",
                         "bfs", "--out", out, "--quiet", "--no-lcm"),
                     0);
    assert_non_null(strstr(r.out, "plan reaches the goal: 52 modules\n"));
    /* Whatever its length: a shortest plan visits no state twice, keeps
     * every joint within the model's ranges, and replays to the goal. */
    am_test_plan_facts pf, rf;
    am_test_plan_facts_of(out, 0, &pf);
    assert_true(pf.reached);
    assert_int_equal(pf.repeated, 0);
    assert_int_equal(pf.outside_limits, 0);
    assert_int_equal(pf.modules, (size_t)pf.length);
    assert_int_equal(pf.steps, (size_t)pf.length);
    char again[256];
    am_test_tmp_path(again, sizeof again, "step.replay.yaml");
    assert_int_equal(RUN("-t", "tests/fixtures/tasks/modified_ladder_step2.yaml", "--replay", out,
                         "--out", again, "--quiet", "--no-lcm"),
                     0);
    am_test_plan_facts_of(again, 0, &rf);
    assert_true(rf.reached);
    assert_int_equal(rf.length, pf.length);
    unlink(again);
    unlink(out);
}

/* The facts both comparison plans are checked for: replayed on task_low
 * (the task's own 1500 oz-in) the plan fails at the first state whose
 * torque passes the limit, the failure naming that joint; replayed on
 * task_high (the 3000 oz-in saturation) it reaches B within every joint
 * range, and its first state over 1500 oz-in is that state. param: the
 * --param naming the plan's model. */
static void check_comparison_plan(const char *param, const char *task_low, const char *task_high,
                                  const char *plan)
{
    char out[256];
    am_test_tmp_path(out, sizeof out, "comparison.replay.yaml");
    assert_int_equal(RUN("-t", task_low, "--param", param, "--replay", plan, "--out", out,
                         "--quiet", "--no-lcm"),
                     1);
    am_test_plan_facts low, high;
    am_test_plan_facts_of(out, 0, &low);
    assert_false(low.reached);
    int leg;
    char joint[16];
    double tau, limit;
    if (sscanf(low.failure, "leg %d %15s torque %lf N*m exceeds the limit %lf N*m", &leg, joint,
               &tau, &limit) != 4)
        fail_msg("the failure '%s' names no joint torque", low.failure);
    assert_true(tau > limit);
    /* The task's limit (1500 oz-in), which the message prints to 0.01 N*m. */
    assert_true(fabs(limit - 1500 * OZ_IN) < 0.005);
    assert_int_equal(RUN("-t", task_high, "--param", param, "--replay", plan, "--out", out,
                         "--quiet", "--no-lcm"),
                     0);
    am_test_plan_facts_of(out, 1500 * OZ_IN, &high);
    assert_true(high.reached);
    assert_int_equal(high.outside_limits, 0);
    assert_int_equal(high.over_step, low.failed_step);
    assert_int_equal(high.over_leg, leg);
    assert_string_equal(high.over_joint, joint);
    unlink(out);
}

/* A comparison plan's pinned replays: on task_high (the saturation) it
 * prints reached and peak; on task_low (the task's 1500 oz-in) it exits 1
 * printing fails. Then check_comparison_plan's facts, whatever the numbers.
 * param: the --param naming the plan's model. */
static void check_pinned_replays(const char *param, const char *task_high, const char *task_low,
                                 const char *plan, const char *reached, const char *peak,
                                 const char *fails)
{
    char out[256];
    am_test_tmp_path(out, sizeof out, "pinned.replay.yaml");
    assert_int_equal(RUN("-t", task_high, "--param", param, "--replay", plan, "--out", out,
                         "--quiet", "--no-lcm"),
                     0);
    assert_non_null(strstr(r.out, reached));
    assert_non_null(strstr(r.out, peak));
    assert_int_equal(RUN("-t", task_low, "--param", param, "--replay", plan, "--out", out,
                         "--quiet", "--no-lcm"),
                     1);
    assert_non_null(strstr(r.out, fails));
    unlink(out);
    check_comparison_plan(param, task_low, task_high, plan);
}

/* Finding 6, the comparison plan's side, on the default model: the
 * hand-written H plan (tasks/h_task_human.plan.yaml, written re-grip by
 * re-grip without looking at torques; tests/paper/human_plan/README.md)
 * reaches B under the actuators' saturation with the peak `make paper`
 * reports, over the task's 1500 oz-in as the paper's human plan (about
 * 1900) is; its cross bar alone (tasks/h_crossbar_human.plan.yaml) too. */
static void test_h_task_hand_written_plan(void **state)
{
    (void)state;
    check_pinned_replays("libra.model=premises", "tests/fixtures/tasks/h_task_3000.yaml",
                         "tasks/h_task.yaml", "tasks/h_task_human.plan.yaml",
                         "plan reaches the goal: 314 modules, 3 of 3 stages reached\n",
                         "peak joint torque: 2001 oz-in (14.130 N*m)",
                         "1 of 3 stages reached; step 250 (001) fails: leg 2 hip torque 11.82 N*m "
                         "exceeds the limit 10.59 N*m\n");
    check_pinned_replays("libra.model=premises", "tests/fixtures/tasks/h_crossbar_3000.yaml",
                         "tasks/h_crossbar.yaml", "tasks/h_crossbar_human.plan.yaml",
                         "plan reaches the goal: 172 modules\n",
                         "peak joint torque: 2001 oz-in (14.130 N*m)",
                         "step 154 (001) fails: leg 2 hip torque 11.82 N*m exceeds the limit "
                         "10.59 N*m\n");
}

/* Finding 6, the comparison plan's side, on the first reconstruction (the
 * model it was written for): the H task's comparison plan
 * (tasks/reconstruction/h_task_human.plan.yaml, hand-written to SG1, a
 * torque-blind re-grip search after it) replays to B with the peak torque
 * `make paper` reports, measured against the actuators' saturation, and
 * fails the task's own 1500 oz-in limit at the first state that needs more. */
static void test_h_task_human_plan(void **state)
{
    (void)state;
    check_pinned_replays(RECON, "tests/fixtures/tasks/reconstruction/h_task_3000.yaml",
                         "tasks/reconstruction/h_task.yaml",
                         "tasks/reconstruction/h_task_human.plan.yaml",
                         "plan reaches the goal: 273 modules, 3 of 3 stages reached\n",
                         "peak joint torque: 2338 oz-in (16.509 N*m)",
                         "1 of 3 stages reached; step 88 (300) fails: leg 1 hip torque 16.51 N*m "
                         "exceeds the limit 10.59 N*m\n");
}

/* Finding 6, the GA's side, as measured: with sub-goals and the 1500 oz-in
 * limit, the GA (seed 1, defaults) reaches B, its plan within the limit.
 * Before the memetic GA (issue 17) it stopped at SG1 on every seed. */
static void test_h_task_ga_subgoals(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "h_task.plan.yaml");
    /* The memetic GA (sub-goal floors, the extension search; issue 17)
     * crosses the H to B, where the paper's operators alone stopped at SG1. */
    assert_int_equal(RUN("-t", "tasks/h_task.yaml", "--seed", "1", "--out", out, "--quiet",
                         "--no-lcm"),
                     0);
    assert_non_null(strstr(r.out, "plan reaches the goal: 209 modules, 3 of 3 stages reached\n"));
    assert_non_null(strstr(r.out, "peak joint torque: 1180 oz-in (8.329 N*m)"));
    /* Whatever the GA finds: its plan keeps every joint within its range
     * and every torque within the task's 1500 oz-in, and replays to the
     * same end. */
    am_test_plan_facts pf, rf;
    am_test_plan_facts_of(out, 0, &pf);
    assert_true(pf.reached);
    assert_int_equal(pf.outside_limits, 0);
    assert_true(pf.peak_torque <= 1500 * OZ_IN * (1 + 1e-8));
    assert_true(pf.result_peak <= 1500 * OZ_IN * (1 + 1e-8));
    char again[256];
    am_test_tmp_path(again, sizeof again, "h_task.replay.yaml");
    assert_int_equal(RUN("-t", "tasks/h_task.yaml", "--replay", out, "--out", again, "--quiet",
                         "--no-lcm"),
                     0);
    am_test_plan_facts_of(again, 0, &rf);
    assert_int_equal(rf.length, pf.length);
    assert_int_equal(rf.failed_step, pf.failed_step);
    assert_int_equal(rf.reached, pf.reached);
    unlink(again);
    unlink(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_plan_without_rotation),
        cmocka_unit_test(test_ladder_without_rotation),
        cmocka_unit_test(test_body_step),
        cmocka_unit_test(test_h_task_hand_written_plan),
        cmocka_unit_test(test_h_task_human_plan),
        cmocka_unit_test(test_h_task_ga_subgoals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
