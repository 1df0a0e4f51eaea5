/* The LIBRA plugin's modules on the real simulation plugin: the inventory,
 * what each module does to a hand-built state, and the failures each check
 * reports (reach, joint limit, interference, saturation, support). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../robots/libra/libra_state.h"
#include "session.h"
#include "support/open_session.h"
#include "task.h"
#include "support/plan_check.h"
#include "tree.h"

#define IN 0.0254

typedef struct fx {
    am_session s;
    const am_robot_def *d;
    void *r;
    size_t size;
} fx;

/* The reconstruction model: the hand values here are its round numbers
 * (tests/libra_fixture.h), and the libra_* fixtures are its layouts. */
static void open_task(fx *f, const char *task)
{
    am_test_open_session_param(&f->s, task, 0, "libra.model=reconstruction");
    f->d = f->s.robot_def;
    f->r = f->s.robot;
    f->size = f->d->state_size(f->r);
}

static size_t module(fx *f, const char *id)
{
    for (size_t m = 0; m < f->s.n_modules; m++)
        if (strcmp(f->s.modules[m].id, id) == 0)
            return m;
    fail_msg("no module %s", id);
    return 0;
}

/* Apply ids in order from the start; returns the 0-based index of the first
 * failing step (or n), the final state in out, the last step in step. */
static size_t run_plan(fx *f, const char *const *ids, size_t n, void *out, am_step *step)
{
    void *a = calloc(1, f->size), *b = calloc(1, f->size);
    am_error err;
    assert_int_equal(f->d->start_state(f->r, a, &err), AM_OK);
    size_t i = 0;
    for (; i < n; i++) {
        assert_int_equal(f->d->apply(f->r, a, module(f, ids[i]), b, step), AM_OK);
        if (!step->ok)
            break;
        memcpy(a, b, f->size);
    }
    memcpy(out, a, f->size);
    free(a);
    free(b);
    return i;
}

/* The lattice's turn count stays within one turn: 72 steps of 5 deg are the
 * same pose, so they must be the same cell (and key). */
static void test_lattice_wrap(void **state)
{
    (void)state;
    libra_lattice l = {{0, 0}, 0.0254, 5 * M_PI / 180, 0, 72};
    const int32_t in[] = {0, 1, 36, 37, -35, -36, 72, 73, -72, 144 + 5, -1};
    const int32_t out[] = {0, 1, 36, -35, -35, 36, 0, 1, 0, 5, -1};
    for (size_t i = 0; i < sizeof in / sizeof in[0]; i++) {
        int32_t c[3] = {3, -2, in[i]};
        libra_lattice_wrap(&l, c);
        assert_int_equal(c[2], out[i]);
        assert_int_equal(c[0], 3);
        assert_int_equal(c[1], -2);
    }
    l.turn = 5; /* odd: (-2.5, 2.5] */
    const int32_t in5[] = {2, 3, -2, -3, 5};
    const int32_t out5[] = {2, -2, -2, 2, 0};
    for (size_t i = 0; i < sizeof in5 / sizeof in5[0]; i++) {
        int32_t c[3] = {0, 0, in5[i]};
        libra_lattice_wrap(&l, c);
        assert_int_equal(c[2], out5[i]);
    }
    l.turn = 0; /* a turn that is no whole number of steps: counted as they come */
    int32_t c[3] = {0, 0, 1000};
    libra_lattice_wrap(&l, c);
    assert_int_equal(c[2], 1000);
}

/* The robot applies it: a rotation from a state turned once round lands on
 * the key of the same rotation from the unturned state. Without it the
 * lattice is infinite in the turn count, and a search exploring every state
 * of equal cost (astar's least peak on the H task) never ends. */
static void test_whole_turn_same_key(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tasks/reconstruction/modified_ladder.yaml");
    assert_int_equal(f.size, sizeof(libra_state));
    libra_state a, turned, b, b2;
    am_error err;
    assert_int_equal(f.d->start_state(f.r, &a, &err), AM_OK);
    turned = a;
    turned.cell[2] += 72; /* 72 x 5 deg: the same pose */
    am_step step;
    assert_int_equal(f.d->apply(f.r, &a, module(&f, "005"), &b, &step), AM_OK);
    assert_true(step.ok);
    assert_int_equal(f.d->apply(f.r, &turned, module(&f, "005"), &b2, &step), AM_OK);
    assert_true(step.ok);
    assert_int_equal(b2.cell[2], b.cell[2]);
    size_t ks = f.d->key_size(f.r);
    unsigned char k1[256], k2[256];
    assert_true(ks <= sizeof k1);
    f.d->state_key(f.r, &b, k1);
    f.d->state_key(f.r, &b2, k2);
    assert_memory_equal(k1, k2, ks);
    am_session_close(&f.s);
}

static void test_inventory(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    /* 18 pegs: 21 + 3 * 18 modules, in the paper's order and ids. */
    assert_int_equal(f.s.n_modules, 21 + 3 * 18);
    const char *first[] = {"001", "002", "003", "004", "005", "006", "100", "191", "192",
                           "193", "199", "200", "291", "292", "293", "299", "300", "391",
                           "392", "393", "399", "101", "102"};
    for (size_t i = 0; i < sizeof first / sizeof first[0]; i++)
        assert_string_equal(f.s.modules[i].id, first[i]);
    assert_string_equal(f.s.modules[f.s.n_modules - 1].id, "318");
    assert_string_equal(f.s.modules[f.s.n_modules - 1].name, "leg 3 grab peg 18");
    am_session_close(&f.s);
}

static void test_move_keeps_feet_on_pegs(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    am_state_desc before, after;
    void *s = calloc(1, f.size);
    am_step step;
    const char *plan[] = {"003", "003", "001"};
    assert_int_equal(run_plan(&f, plan, 0, s, &step), 0);
    f.d->describe(f.r, s, &before);
    assert_int_equal(run_plan(&f, plan, 3, s, &step), 3);
    f.d->describe(f.r, s, &after);
    assert_true(fabs(after.body.x - (before.body.x + 1 * IN)) < 1e-12);
    assert_true(fabs(after.body.y - (before.body.y + 2 * IN)) < 1e-12);
    for (int leg = 0; leg < 3; leg++) {
        assert_int_equal(after.limb[leg].contact, before.limb[leg].contact);
        if (after.limb[leg].contact >= 0)
            for (int k = 0; k < 2; k++)
                assert_true(fabs(after.limb[leg].point[2][k] - before.limb[leg].point[2][k]) <
                            1e-9);
    }
    assert_true(step.peak_torque > 0);
    assert_true(step.torque_ratio > 0 && step.torque_ratio <= 1);
    assert_true(step.power > 0);
    free(s);
    am_session_close(&f.s);
}

/* One plan, the step where it must stop (its length if none) and why. */
typedef struct plan_case {
    const char *ids[4];
    size_t repeat;     /* >0: ids[0] repeated this many times */
    size_t stops_at;   /* 0-based failing step */
    const char *reason;
} plan_case;

/* What a joint-limit reason says, checked apart from its numbers against
 * the state before the failing step (s) and the model file: the angle is
 * outside the named leg's range for the named joint, that range is the
 * model's, and every joint of s is inside its range. */
static void reason_holds(fx *f, const void *s, const char *reason)
{
    int leg;
    char joint[16];
    double at, lo, hi;
    if (sscanf(reason, "leg %d %15s torque %lf N*m exceeds the limit %lf N*m", &leg, joint, &at,
               &lo) == 4) {
        /* A saturation: the torque named is past the limit named, which is
         * the task's (within the 0.01 N*m printed), for a leg and joint. */
        assert_true(leg >= 1 && leg <= AM_TEST_LEGS);
        assert_true(strcmp(joint, "hip") == 0 || strcmp(joint, "knee") == 0);
        assert_true(at > lo);
        assert_true(f->s.task->joint_torque > 0);
        assert_true(fabs(lo - f->s.task->joint_torque) < 0.005);
        return;
    }
    if (sscanf(reason, "leg %d %15s would be at %lf deg for peg %*d, outside [%lf, %lf] deg", &leg,
               joint, &at, &lo, &hi) != 5)
        return; /* not a joint-limit reason */
    double range[AM_TEST_LEGS][2][2];
    am_test_libra_ranges("reconstruction", range);
    assert_true(leg >= 1 && leg <= AM_TEST_LEGS);
    int j = strcmp(joint, "hip") == 0 ? 0 : 1;
    if (j == 1)
        assert_string_equal(joint, "knee");
    assert_true(fabs(lo - range[leg - 1][j][0]) < 0.05 && fabs(hi - range[leg - 1][j][1]) < 0.05);
    assert_true(at < lo || at > hi);
    am_state_desc d;
    f->d->describe(f->r, s, &d);
    for (uint32_t l = 0; l < d.n_limbs && l < AM_TEST_LEGS; l++)
        for (int k = 0; k < 2; k++) {
            double q = d.limb[l].q[k] * 180 / M_PI;
            assert_true(q >= range[l][k][0] - 1e-6 && q <= range[l][k][1] + 1e-6);
        }
}

static void check_cases(const char *task, const plan_case *cases, size_t n)
{
    fx f;
    open_task(&f, task);
    void *s = calloc(1, f.size);
    for (size_t c = 0; c < n; c++) {
        const char *plan[64];
        size_t len = 0;
        if (cases[c].repeat)
            for (; len < cases[c].repeat; len++)
                plan[len] = cases[c].ids[0];
        else
            for (; len < 4 && cases[c].ids[len]; len++)
                plan[len] = cases[c].ids[len];
        am_step step;
        size_t at = run_plan(&f, plan, len, s, &step);
        if (at != cases[c].stops_at || (at < len && strcmp(step.reason, cases[c].reason)))
            print_error("case %zu (%s...): stopped at %zu: %s\n", c, plan[0], at,
                        at < len ? step.reason : "ok");
        assert_int_equal(at, cases[c].stops_at);
        if (at < len) {
            assert_string_equal(step.reason, cases[c].reason);
            reason_holds(&f, s, step.reason);
        }
    }
    free(s);
    am_session_close(&f.s);
}

/* Start: body at (0, 6) in, legs 1, 2, 3 on pegs 7 (-6, 18), 8 (6, 18) and
 * 2 (6, 0). Leg 3's hip is 0.161 m from peg 2, just past the 0.160 m that
 * its knee's 120 deg fold allows, so moving the body sideways or down folds
 * it past the limit at once. */
static void test_joint_limit_failures(void **state)
{
    (void)state;
    const plan_case cases[] = {
        {{"004"}, 1, 0, "leg 3 knee would be at 122.1 deg for peg 2, outside [10.0, 120.0] deg"},
        {{"001"}, 1, 0, "leg 3 knee would be at 129.1 deg for peg 2, outside [10.0, 120.0] deg"},
        {{"006"}, 40, 5, "leg 2 hip would be at 65.4 deg for peg 8, outside [-55.0, 55.0] deg"},
        {{"191"}, 1, 0, "leg 1 knee would be at -150.1 deg for peg 3, outside [-120.0, -10.0] deg"},
        {{"393"}, 1, 0, "leg 3 hip would be at 68.0 deg for peg 4, outside [-55.0, 55.0] deg"},
    };
    check_cases("tests/fixtures/tasks/libra_ladder12.yaml", cases, sizeof cases / sizeof cases[0]);
}

static void test_reach_failure(void **state)
{
    (void)state;
    /* N99's peg is a fixed function of the plan-relative state (the lattice
     * cell, which legs hold): here peg 9 (-6, 24) in. */
    const plan_case cases[] = {
        {{"399"}, 1, 0, "leg 3 cannot reach peg 9: 0.578 m > 0.320 m"},
    };
    check_cases("tests/fixtures/tasks/libra_ladder12.yaml", cases, sizeof cases / sizeof cases[0]);
}

static void test_interference_failures(void **state)
{
    (void)state;
    const plan_case cases[] = {
        /* Climbing with every foot fixed drags leg 1's thigh over peg 5. */
        {{"003"}, 40, 2, "leg 1 link 1 hits peg 5"},
        {{"002"}, 40, 1, "leg 2 link 1 hits peg 6"},
    };
    check_cases("tests/fixtures/tasks/libra_ladder12.yaml", cases, sizeof cases / sizeof cases[0]);

    /* A link through another leg: leg 1 takes peg 81 (1, 18) in, right of
     * the body's centre line; leg 2's swing to peg 82 (-2, 15) in then
     * crosses leg 1's shin. */
    const plan_case legs[] = {
        {{"181", "282", NULL}, 0, 1,
         "during leg 2's swing to peg 82, leg 1 link 2 hits leg 2 link 2"},
    };
    check_cases("tests/fixtures/tasks/libra_crossing.yaml", legs, sizeof legs / sizeof legs[0]);
}

static void test_release_grab_and_support(void **state)
{
    (void)state;
    const plan_case cases[] = {
        {{"300", "392", NULL}, 0, 2, NULL}, /* let go of peg 2, take it again */
        {{"300", "300", NULL}, 0, 1, "leg 3 holds no peg to release"},
        {{"300", "200", NULL}, 0, 1, "only 1 leg on pegs; at least two must hold the robot"},
        {{"300", "302", NULL}, 0, 2, NULL},
        {{"302", NULL}, 0, 0, "leg 3 already holds peg 2"},
        {{"307", NULL}, 0, 0, "peg 7 is held by another leg"},
    };
    check_cases("tests/fixtures/tasks/libra_ladder12.yaml", cases, sizeof cases / sizeof cases[0]);

    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    void *s = calloc(1, f.size);
    am_step step;
    am_state_desc d;
    const char *plan[] = {"300", "302"};
    assert_int_equal(run_plan(&f, plan, 1, s, &step), 1);
    f.d->describe(f.r, s, &d);
    assert_int_equal(d.limb[2].contact, -1);
    assert_int_equal(d.limb[2].contact_id, -1);
    assert_int_equal(run_plan(&f, plan, 2, s, &step), 2);
    f.d->describe(f.r, s, &d);
    assert_int_equal(d.limb[2].contact_id, 2);
    assert_int_equal(d.limb[2].contact, 1); /* peg 2 is the task's second peg */
    assert_true(fabs(d.limb[2].point[2][0] - 6 * IN) < 1e-9); /* the foot on peg 2 */
    assert_true(fabs(d.limb[2].point[2][1]) < 1e-9);
    free(s);
    am_session_close(&f.s);
}

/* With a 130 oz-in (0.918 N*m) limit the start holds (peak 0.860 N*m), but
 * hanging from legs 1 and 2 alone does not. */
static void test_saturation_failure(void **state)
{
    (void)state;
    const plan_case cases[] = {
        {{"300", NULL}, 0, 0, "leg 2 hip torque 1.03 N*m exceeds the limit 0.92 N*m"},
    };
    check_cases("tests/fixtures/tasks/libra_ladder_weak.yaml", cases,
                sizeof cases / sizeof cases[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lattice_wrap),
        cmocka_unit_test(test_whole_turn_same_key),
        cmocka_unit_test(test_inventory),
        cmocka_unit_test(test_move_keeps_feet_on_pegs),
        cmocka_unit_test(test_joint_limit_failures),
        cmocka_unit_test(test_reach_failure),
        cmocka_unit_test(test_interference_failures),
        cmocka_unit_test(test_release_grab_and_support),
        cmocka_unit_test(test_saturation_failure),
    };
    return cmocka_run_group_tests_name("libra_modules", tests, NULL, NULL);
}
