/* The LIBRA plugin's queries for filters (robot.h): module_action for every
 * module, the contacts, the stage targets, describe's contact index and id,
 * and the reach limits, which must be necessary conditions of libra_ik:
 * every foot target the IK reaches lies within them; the draw hook. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../robots/libra/libra_kinematics.h"
#include "session.h"
#include "support/rng.h"
#include "support/open_session.h"
#include "tree.h"

#define IN 0.0254
#define DEG (M_PI / 180.0)

typedef struct fx {
    am_session s;
    const am_robot_def *d;
    void *r;
} fx;

/* The reconstruction model: the hand values here are its round numbers
 * (tests/libra_fixture.h), and the libra_* fixtures are its layouts. */
static void open_task(fx *f, const char *task)
{
    am_test_open_session_param(&f->s, task, 0, "libra.model=reconstruction");
    f->d = f->s.robot_def;
    f->r = f->s.robot;
    assert_non_null(f->d->module_action);
    assert_non_null(f->d->n_contacts);
    assert_non_null(f->d->contact_at);
    assert_non_null(f->d->reach);
    assert_non_null(f->d->stage_target);
}

/* The ladder's pegs: id i at x = -6 in (odd) or 6 in (even), y = 6 in * ((i - 1) / 2). */
static void ladder_peg(int id, double xy[2])
{
    xy[0] = (id % 2 ? -6 : 6) * IN;
    xy[1] = 6 * IN * ((id - 1) / 2);
}

static void test_module_actions(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    assert_int_equal(f.d->n_contacts(f.r), 18);
    size_t n = f.s.n_modules, seen = 0;
    for (size_t m = 0; m < n; m++) {
        const char *id = f.s.modules[m].id;
        am_module_action a;
        memset(&a, 0x55, sizeof a);
        f.d->module_action(f.r, m, &a);
        int leg = id[0] - '1', tail = atoi(id + 1);
        if (id[0] == '0') { /* 001..006 */
            assert_int_equal(a.kind, AM_ACTION_BODY);
            assert_int_equal(a.limb, -1);
            assert_int_equal(a.contact, -1);
        } else if (tail == 0) { /* N00 */
            assert_int_equal(a.kind, AM_ACTION_RELEASE);
            assert_int_equal(a.limb, leg);
            assert_int_equal(a.contact, -1);
        } else if (tail >= 91) { /* N91..N93, N99: the robot picks the peg */
            assert_int_equal(a.kind, AM_ACTION_GRASP);
            assert_int_equal(a.limb, leg);
            assert_int_equal(a.contact, -1);
        } else { /* NXX: peg XX, the (XX-1)-th of the ladder's sorted pegs */
            assert_int_equal(a.kind, AM_ACTION_GRASP);
            assert_int_equal(a.limb, leg);
            assert_int_equal(a.contact, tail - 1);
            double at[2], want[2];
            f.d->contact_at(f.r, (size_t)a.contact, at);
            ladder_peg(tail, want);
            assert_true(fabs(at[0] - want[0]) < 1e-12 && fabs(at[1] - want[1]) < 1e-12);
        }
        seen++;
    }
    assert_int_equal(seen, 21 + 3 * 18);
    am_session_close(&f.s);
}

static void test_stages_and_describe(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    assert_int_equal(f.d->n_stages(f.r), 1);
    double t[2];
    f.d->stage_target(f.r, 0, t);
    assert_true(fabs(t[0]) < 1e-12 && fabs(t[1] - 30 * IN) < 1e-12);
    void *s = calloc(1, f.d->state_size(f.r));
    am_error err;
    assert_int_equal(f.d->start_state(f.r, s, &err), AM_OK);
    am_state_desc d;
    f.d->describe(f.r, s, &d);
    /* Legs 1, 2, 3 on pegs 7, 8, 2: indices 6, 7, 1. */
    const int id[3] = {7, 8, 2};
    for (int leg = 0; leg < 3; leg++) {
        assert_int_equal(d.limb[leg].contact_id, id[leg]);
        assert_int_equal(d.limb[leg].contact, id[leg] - 1);
        double at[2];
        f.d->contact_at(f.r, (size_t)d.limb[leg].contact, at);
        assert_true(hypot(at[0] - d.limb[leg].point[2][0], at[1] - d.limb[leg].point[2][1]) <
                    1e-9); /* the foot holds the peg's centre */
    }
    free(s);
    am_session_close(&f.s);

    /* Peg ids with gaps: peg 11 is the tenth peg of the modified ladder. */
    open_task(&f, "tasks/reconstruction/modified_ladder.yaml");
    size_t m = 0;
    while (m < f.s.n_modules && strcmp(f.s.modules[m].id, "111") != 0)
        m++;
    assert_true(m < f.s.n_modules);
    am_module_action a;
    f.d->module_action(f.r, m, &a);
    assert_int_equal(a.contact, 9);
    f.d->contact_at(f.r, 9, t); /* peg 11 of tasks/modified_ladder.yaml: (-10, 30) in */
    assert_true(fabs(t[0] + 10 * IN) < 1e-12 && fabs(t[1] - 30 * IN) < 1e-12);
    am_session_close(&f.s);

    /* With a sub-goal: its target first, then the goal's. */
    open_task(&f, "tests/fixtures/tasks/libra_far_peg.yaml");
    assert_int_equal(f.d->n_stages(f.r), 2);
    f.d->stage_target(f.r, 0, t);
    assert_true(fabs(t[0]) < 1e-12 && fabs(t[1] - 18 * IN) < 1e-12);
    f.d->stage_target(f.r, 1, t);
    assert_true(fabs(t[0]) < 1e-12 && fabs(t[1] - 30 * IN) < 1e-12);
    am_session_close(&f.s);
}

/* What the draw hook hands a sink, counted. */
typedef struct drawn {
    int polygons, circles, segments;
    double body[2]; /* sums of the first polygon's x and y (the body, drawn first) */
    int seen_polygon;
} drawn;

static void count_polygon(void *ctx, const double (*v)[2], uint32_t n, uint32_t colour, int filled)
{
    (void)colour;
    (void)filled;
    drawn *d = ctx;
    if (!d->seen_polygon++)
        for (uint32_t k = 0; k < n; k++) {
            d->body[0] += v[k][0];
            d->body[1] += v[k][1];
        }
    d->polygons++;
}

static void count_circle(void *ctx, const double c[2], double r, uint32_t colour, int filled)
{
    (void)c;
    (void)colour;
    (void)filled;
    assert_true(fabs(r - 0.00635) < 1e-6); /* the reconstruction's peg radius */
    ((drawn *)ctx)->circles++;
}

static void count_segment(void *ctx, const double a[2], const double b[2], uint32_t colour)
{
    (void)a;
    (void)b;
    (void)colour;
    ((drawn *)ctx)->segments++;
}

/* The draw hook (ABI 1.1) draws every peg and the seven bodies through the
 * simulation plugin, and a body move moves the drawing. */
static void test_draw(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    assert_true(f.d->header.size >= offsetof(am_robot_def, draw) + sizeof f.d->draw);
    assert_non_null(f.d->draw);
    size_t ss = f.d->state_size(f.r);
    void *s = calloc(1, ss), *next = calloc(1, ss);
    am_error err;
    assert_int_equal(f.d->start_state(f.r, s, &err), AM_OK);
    drawn a = {0}, b = {0};
    am_draw_sink sink = {&a, count_polygon, count_circle, count_segment};
    assert_int_equal(f.d->draw(f.r, s, &sink), AM_OK);
    assert_int_equal(a.circles, 18);  /* the pegs */
    assert_int_equal(a.polygons, 7);  /* body and six links (capsules as outlines) */
    /* The first feasible body move (001..004). */
    am_step step = {0};
    size_t m = 0;
    for (; m < 4 && !step.ok; m++)
        assert_int_equal(f.d->apply(f.r, s, m, next, &step), AM_OK);
    assert_true(step.ok);
    sink.ctx = &b;
    assert_int_equal(f.d->draw(f.r, next, &sink), AM_OK);
    assert_int_equal(b.circles, 18);
    assert_int_equal(b.polygons, 7);
    assert_true(fabs(b.body[0] - a.body[0]) + fabs(b.body[1] - a.body[1]) > 1e-3);
    free(s);
    free(next);
    am_session_close(&f.s);
}

/* The reconstruction's numbers: hips 0.10 m from the centroid; the knee bends
 * 10..120 deg, so the foot is 2 * 0.16 cos(60 deg) = 0.16 m to
 * 2 * 0.16 cos(5 deg) = 0.31878 m from the hip. */
static void test_reach_values(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    am_robot_reach r;
    f.d->reach(f.r, &r);
    assert_int_equal(r.n_limbs, 3);
    assert_int_equal(r.min_support, 2);
    for (int leg = 0; leg < 3; leg++) {
        assert_true(fabs(r.limb[leg].root_radius - 0.10) < 1e-12);
        assert_true(fabs(r.limb[leg].min - 0.16) < 1e-8);
        assert_true(fabs(r.limb[leg].max - 0.32 * cos(5 * DEG)) < 1e-8);
    }
    am_session_close(&f.s);
}

/* Necessary: libra_ik success implies the hip-foot distance is within
 * [min, max], and the hip is root_radius from the body point. Targets are
 * drawn all around the hip, half of them within 2e-9 m of a bound, where
 * rounding decides. The bounds are also tight: some IK successes come
 * within 1 mm of each. */
static void test_reach_is_necessary(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    am_robot_reach r;
    f.d->reach(f.r, &r);
    /* The same model the plugin loaded, from the same file. */
    const am_tree *t = am_tree_reader();
    const am_node *root = NULL;
    am_error err = {0};
    assert_int_equal(t->load(AM_SRC_DIR "/robots/libra/models/reconstruction.yaml", &root, &err), AM_OK);
    libra_model m;
    assert_int_equal(libra_model_load(t, root, &m, &err), AM_OK);
    t->release(root);

    uint64_t seed = 99;
    const int n = 200000;
    int ok = 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {0, 0, 0};
    for (int i = 0; i < n; i++) {
        int leg = (int)(splitmix64(&seed) % 3);
        am_pose body = {uniform(&seed, -1, 1), uniform(&seed, -1, 1),
                        uniform(&seed, -M_PI, M_PI)};
        double hip[2];
        libra_hip_point(&m, leg, &body, hip);
        assert_true(fabs(hypot(hip[0] - body.x, hip[1] - body.y) - r.limb[leg].root_radius) <
                    1e-12);
        double rad;
        switch (i % 4) {
        case 0: rad = r.limb[leg].min + uniform(&seed, -2e-9, 2e-9); break;
        case 1: rad = r.limb[leg].max + uniform(&seed, -2e-9, 2e-9); break;
        default: rad = uniform(&seed, 0, 0.4); break;
        }
        double a = uniform(&seed, -M_PI, M_PI);
        double foot[2] = {hip[0] + rad * cos(a), hip[1] + rad * sin(a)};
        libra_ik_result ik;
        if (libra_ik(&m, leg, &body, foot, &ik) != LIBRA_IK_OK)
            continue;
        ok++;
        double d = hypot(foot[0] - hip[0], foot[1] - hip[1]);
        if (d < r.limb[leg].min || d > r.limb[leg].max)
            print_error("leg %d reaches %.15f m, outside [%.15f, %.15f]\n", leg + 1, d,
                        r.limb[leg].min, r.limb[leg].max);
        assert_true(d >= r.limb[leg].min && d <= r.limb[leg].max);
        lo[leg] = fmin(lo[leg], d);
        hi[leg] = fmax(hi[leg], d);
    }
    print_message("%d of %d random targets reached by libra_ik, all within the bounds\n", ok, n);
    assert_true(ok > n / 20); /* not vacuous: about one target in ten is reached */
    for (int leg = 0; leg < 3; leg++) {
        assert_true(lo[leg] - r.limb[leg].min < 1e-3);
        assert_true(r.limb[leg].max - hi[leg] < 1e-3);
    }
    am_session_close(&f.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_module_actions),
        cmocka_unit_test(test_stages_and_describe),
        cmocka_unit_test(test_reach_values),
        cmocka_unit_test(test_reach_is_necessary),
        cmocka_unit_test(test_draw),
    };
    return cmocka_run_group_tests_name("libra_queries", tests, NULL, NULL);
}
