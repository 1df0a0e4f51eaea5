/* LIBRA model loading (robots/libra/libra_model.c) and leg kinematics
 * (libra_kinematics.c): FK hand values, FK/IK round trips, every joint limit
 * of every leg at 1e-9 rad either side, IK failure
^ * reasons and their number formatting, the reconstruction model file through the core's am_tree reader and its errors. */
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
#include "tree.h"

#define DEG (M_PI / 180.0)

#include "libra_fixture.h"


static double dist(const double a[2], const double b[2])
{
    return hypot(a[0] - b[0], a[1] - b[1]);
}

/* ---- angles ---------------------------------------------------------------- */

static void test_wrap_and_range(void **state)
{
    (void)state;
    assert_true(fabs(libra_wrap(M_PI) - M_PI) < 1e-15);
    assert_true(fabs(libra_wrap(-M_PI) - M_PI) < 1e-15); /* (-pi, pi] */
    assert_true(fabs(libra_wrap(3 * M_PI / 2) + M_PI / 2) < 1e-15);
    assert_true(fabs(libra_wrap(-7 * M_PI / 2) - M_PI / 2) < 1e-14);
    libra_range hip = {-55 * DEG, 55 * DEG};
    assert_true(libra_in_range(&hip, 0));
    assert_true(libra_in_range(&hip, 55 * DEG));
    assert_true(libra_in_range(&hip, 2 * M_PI - 55 * DEG)); /* -55 deg, once round */
    assert_false(libra_in_range(&hip, 56 * DEG));
    assert_false(libra_in_range(&hip, M_PI));
    libra_range across = {170 * DEG, 190 * DEG}; /* a range over the +-180 seam */
    assert_true(libra_in_range(&across, -175 * DEG));
    assert_false(libra_in_range(&across, -165 * DEG));
}

/* ---- forward kinematics ---------------------------------------------------------- */

static void test_fk_hand_values(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    /* Body at (1, 2) turned 90 deg: leg 3's hip (270 deg) now points along
     * +x, so it sits at (1.1, 2); link 1 radial (q1 = 0), link 2 bent
     * +90 deg, straight up. */
    am_pose body = {1.0, 2.0, 90 * DEG};
    libra_leg_points p;
    libra_fk(&m, 2, &body, 0.0, 90 * DEG, &p);
    const double hip[2] = {1.1, 2.0}, knee[2] = {1.26, 2.0}, foot[2] = {1.26, 2.16};
    assert_true(dist(p.hip, hip) < 1e-12);
    assert_true(dist(p.knee, knee) < 1e-12);
    assert_true(dist(p.foot, foot) < 1e-12);

    /* Body at the origin: leg 1's hip at 150 deg; q1 = 30 deg puts link 1
     * along 180 deg, q2 = -90 deg puts link 2 along 90 deg. */
    am_pose o = {0, 0, 0};
    libra_fk(&m, 0, &o, 30 * DEG, -90 * DEG, &p);
    const double h1[2] = {-0.1 * cos(30 * DEG), 0.05};
    const double k1[2] = {h1[0] - 0.16, 0.05}, f1[2] = {h1[0] - 0.16, 0.21};
    assert_true(dist(p.hip, h1) < 1e-12);
    assert_true(dist(p.knee, k1) < 1e-12);
    assert_true(dist(p.foot, f1) < 1e-12);
}

/* ---- round trips ---------------------------------------------------------------- */

static void test_fk_ik_round_trip(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    uint64_t seed = 0x4c49425241ULL; /* "LIBRA" */
    double worst = 0, worst_q = 0;
    for (int n = 0; n < 1000; n++) {
        int leg = (int)(splitmix64(&seed) % LIBRA_N_LEGS);
        const libra_leg_model *g = &m.leg[leg];
        am_pose body = {uniform(&seed, -2, 2), uniform(&seed, -2, 2),
                        uniform(&seed, -M_PI, M_PI)};
        double q1 = uniform(&seed, g->range[0].lo, g->range[0].hi);
        double q2 = uniform(&seed, g->range[1].lo, g->range[1].hi);
        libra_leg_points p, back;
        libra_fk(&m, leg, &body, q1, q2, &p);
        libra_ik_result r;
        libra_ik_code code = libra_ik(&m, leg, &body, p.foot, &r);
        if (code != LIBRA_IK_OK) {
            char buf[256];
            fail_msg("sample %d: %s", n,
                     libra_ik_describe(&r, leg, "its own foot", buf, sizeof(buf)));
        }
        libra_fk(&m, leg, &body, r.q1, r.q2, &back);
        double e = dist(back.foot, p.foot);
        worst = e > worst ? e : worst;
        double eq = fmax(fabs(libra_wrap(r.q1 - q1)), fabs(r.q2 - q2));
        worst_q = eq > worst_q ? eq : worst_q;
        assert_true(dist(back.knee, p.knee) < 1e-9); /* the same elbow */
    }
    assert_true(worst < 1e-9);
    assert_true(worst_q < 1e-9);
}

/* The joint limits themselves are reachable. */
static void test_ik_at_range_corners(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    am_pose body = {0.3, -0.2, 0.4};
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        const libra_leg_model *g = &m.leg[leg];
        for (int c = 0; c < 4; c++) {
            double q1 = c & 1 ? g->range[0].hi : g->range[0].lo;
            double q2 = c & 2 ? g->range[1].hi : g->range[1].lo;
            libra_leg_points p;
            libra_fk(&m, leg, &body, q1, q2, &p);
            libra_ik_result r;
            assert_int_equal(libra_ik(&m, leg, &body, p.foot, &r), LIBRA_IK_OK);
            assert_true(fabs(r.q1 - q1) < 1e-9 && fabs(r.q2 - q2) < 1e-9);
        }
    }
}

/* Every joint limit of every leg, just inside and just outside: a foot put
 * by FK with one joint at its limit -+ 1e-9 rad (the other mid-range) is
 * accepted inside and refused outside, naming that joint, against the
 * model's own ranges. */
static void test_ik_at_every_limit(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    const double eps = 1e-9;
    const am_pose bodies[] = {{0, 0, 0}, {0.3, -0.2, 0.4}, {-1.1, 2.5, -2.9}};
    size_t checked = 0;
    for (size_t b = 0; b < sizeof bodies / sizeof *bodies; b++)
        for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
            for (int j = 0; j < LIBRA_N_JOINTS; j++)
                for (int end = 0; end < 2; end++)
                    for (int side = -1; side <= 1; side += 2) {
                        const libra_leg_model *g = &m.leg[leg];
                        const libra_range *r = &g->range[j];
                        const libra_range *o = &g->range[1 - j];
                        double limit = end ? r->hi : r->lo;
                        /* side -1 is inside the range, +1 outside. */
                        double out_dir = end ? 1 : -1;
                        double q[2];
                        q[j] = limit + side * out_dir * eps;
                        q[1 - j] = 0.5 * (o->lo + o->hi);
                        libra_leg_points p;
                        libra_fk(&m, leg, &bodies[b], q[0], q[1], &p);
                        libra_ik_result res;
                        libra_ik_code code = libra_ik(&m, leg, &bodies[b], p.foot, &res);
                        libra_ik_code want = side < 0 ? LIBRA_IK_OK
                                             : j == LIBRA_HIP ? LIBRA_IK_HIP_RANGE
                                                              : LIBRA_IK_KNEE_RANGE;
                        if (code != want)
                            fail_msg("body %zu leg %d %s %s %+g: IK code %d, want %d (q1 %.12f "
                                     "q2 %.12f)",
                                     b, leg + 1, j == LIBRA_HIP ? "hip" : "knee",
                                     end ? "hi" : "lo", side * out_dir * eps, (int)code,
                                     (int)want, res.q1, res.q2);
                        if (code != LIBRA_IK_OK) {
                            assert_true(res.lo == r->lo && res.hi == r->hi);
                            assert_true(fabs(res.value - q[j]) < 1e-10);
                            char buf[256];
                            libra_ik_describe(&res, leg, "x", buf, sizeof buf);
                            char who[32];
                            snprintf(who, sizeof who, "leg %d %s", leg + 1,
                                     j == LIBRA_HIP ? "hip" : "knee");
                            assert_non_null(strstr(buf, who));
                        }
                        checked++;
                    }
    assert_int_equal(checked, 3 * LIBRA_N_LEGS * LIBRA_N_JOINTS * 4);
}

/* ---- failure reasons --------------------------------------------------------- */

/* A target at distance d from leg's hip, in world direction a. */
static void target(const libra_model *m, int leg, const am_pose *body, double d, double a,
                   double out[2])
{
    double hip[2];
    libra_hip_point(m, leg, body, hip);
    out[0] = hip[0] + d * cos(a);
    out[1] = hip[1] + d * sin(a);
}

static void test_ik_too_far(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    am_pose body = {0, 0, 0};
    double t[2];
    target(&m, 1, &body, 0.33, 30 * DEG, t);
    libra_ik_result r;
    assert_int_equal(libra_ik(&m, 1, &body, t, &r), LIBRA_IK_TOO_FAR);
    assert_int_equal(r.code, LIBRA_IK_TOO_FAR);
    assert_true(fabs(r.value - 0.33) < 1e-12);
    assert_true(fabs(r.hi - 0.32) < 1e-12);
    char buf[256];
    assert_string_equal(libra_ik_describe(&r, 1, "the target", buf, sizeof(buf)),
                        "leg 2 cannot reach the target: 0.330 m > 0.320 m");
}

static void test_ik_too_close(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    m.link_length[1] = 0.10; /* unequal links: the foot cannot reach the hip */
    m.leg[2].range[LIBRA_KNEE] = (libra_range){0, 180 * DEG};
    am_error err;
    assert_int_equal(libra_model_finish(&m, &err), AM_OK);
    assert_true(fabs(m.min_reach - 0.06) < 1e-12);
    am_pose body = {0, 0, 0};
    double t[2];
    target(&m, 2, &body, 0.03, -90 * DEG, t);
    libra_ik_result r;
    assert_int_equal(libra_ik(&m, 2, &body, t, &r), LIBRA_IK_TOO_CLOSE);
    assert_true(fabs(r.value - 0.03) < 1e-12);
    assert_true(fabs(r.lo - 0.06) < 1e-12);
    char buf[256];
    assert_string_equal(
        libra_ik_describe(&r, 2, "the target", buf, sizeof(buf)),
        "leg 3 cannot reach the target: 0.030 m < 0.060 m (too close)");
}

static void test_ik_knee_range(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    am_pose body = {0, 0, 0};
    /* Equal links: distance 2 L cos(b / 2) needs a bend b. 130 deg of bend
     * is past the 120 deg limit; leg 1 bends cw, so q2 = -130 deg. */
    double t[2];
    target(&m, 0, &body, 0.32 * cos(65 * DEG), 150 * DEG, t);
    libra_ik_result r;
    assert_int_equal(libra_ik(&m, 0, &body, t, &r), LIBRA_IK_KNEE_RANGE);
    assert_true(fabs(r.value + 130 * DEG) < 1e-9);
    assert_true(fabs(r.lo + 120 * DEG) < 1e-12 && fabs(r.hi + 10 * DEG) < 1e-12);
    char buf[256];
    assert_string_equal(libra_ik_describe(&r, 0, "the target", buf, sizeof(buf)),
                        "leg 1 knee would be at -130.0 deg for the target, outside [-120.0, "
                        "-10.0] deg");
    /* Nearly straight: 6 deg of bend is short of the 10 deg minimum. */
    target(&m, 1, &body, 0.32 * cos(3 * DEG), 30 * DEG, t);
    assert_int_equal(libra_ik(&m, 1, &body, t, &r), LIBRA_IK_KNEE_RANGE);
    assert_true(fabs(r.value - 6 * DEG) < 1e-7);
    assert_true(fabs(r.lo - 10 * DEG) < 1e-12 && fabs(r.hi - 120 * DEG) < 1e-12);
}

static void test_ik_hip_range(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    am_pose body = {0, 0, 0};
    /* Leg 2 (hip direction 30 deg, bends ccw) reaching straight up at
     * 0.25 m: bend b = 2 acos(0.25 / 0.32); the foot lies b / 2 ccw of link
     * 1, so link 1 points at 90 - b / 2 deg: q1 = 60 - b / 2 deg, inside.
     * Reaching straight down instead: q1 = -120 - b / 2 deg, outside. */
    double b = 2 * acos(0.25 / 0.32);
    double t[2];
    libra_ik_result r;
    target(&m, 1, &body, 0.25, 90 * DEG, t);
    assert_int_equal(libra_ik(&m, 1, &body, t, &r), LIBRA_IK_OK);
    assert_true(fabs(r.q1 - (60 * DEG - b / 2)) < 1e-12);
    assert_true(fabs(r.q2 - b) < 1e-12);

    target(&m, 1, &body, 0.25, -90 * DEG, t);
    assert_int_equal(libra_ik(&m, 1, &body, t, &r), LIBRA_IK_HIP_RANGE);
    assert_true(fabs(r.value - libra_wrap(-120 * DEG - b / 2)) < 1e-12);
    assert_true(fabs(r.q2 - b) < 1e-12);
    assert_true(fabs(r.lo + 55 * DEG) < 1e-12 && fabs(r.hi - 55 * DEG) < 1e-12);
    char buf[256], want[256];
    snprintf(want, sizeof(want),
             "leg 2 hip would be at %.1f deg for the target, outside [-55.0, 55.0] deg",
             libra_wrap(-120 * DEG - b / 2) / DEG);
    assert_string_equal(libra_ik_describe(&r, 1, "the target", buf, sizeof(buf)), want);
}

/* ---- checking models built in code ------------------------------------------ */

/* libra_ik_describe writes what the printf formats of its documentation
 * would, truncation included. */
static void test_ik_describe_matches_printf(void **state)
{
    (void)state;
    const double deg = 180.0 / M_PI;
    uint64_t x = 777;
    for (int i = 0; i < 20000; i++) {
        double v[5];
        for (int k = 0; k < 5; k++) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            v[k] = ((double)(x >> 11) * 0x1.0p-53 * 2 - 1) * 3;
        }
        libra_ik_result r = {.code = (libra_ik_code)(i % 5), .q1 = v[0], .q2 = v[1],
                             .value = v[2], .lo = v[3], .hi = v[4]};
        int leg = i % 3;
        const char *target = i % 2 ? "peg 17" : "the body";
        char want[256], got[256];
        switch (r.code) {
        case LIBRA_IK_OK:
            snprintf(want, sizeof want, "leg %d reaches %s (q1 %.1f deg, q2 %.1f deg)", leg + 1,
                     target, r.q1 * deg, r.q2 * deg);
            break;
        case LIBRA_IK_TOO_FAR:
            snprintf(want, sizeof want, "leg %d cannot reach %s: %.3f m > %.3f m", leg + 1, target,
                     r.value, r.hi);
            break;
        case LIBRA_IK_TOO_CLOSE:
            snprintf(want, sizeof want, "leg %d cannot reach %s: %.3f m < %.3f m (too close)",
                     leg + 1, target, r.value, r.lo);
            break;
        default:
            snprintf(want, sizeof want, "leg %d %s would be at %.1f deg for %s, outside [%.1f, "
                     "%.1f] deg", leg + 1, r.code == LIBRA_IK_KNEE_RANGE ? "knee" : "hip",
                     r.value * deg, target, r.lo * deg, r.hi * deg);
        }
        size_t size = i % 7 == 0 ? (size_t)(i % 40) + 1 : sizeof got;
        libra_ik_describe(&r, leg, target, got, size);
        want[size - 1 < strlen(want) ? size - 1 : strlen(want)] = '\0';
        assert_string_equal(got, want);
    }
}

static void test_model_finish_refuses(void **state)
{
    (void)state;
    libra_model m;
    am_error err;
    build_model(&m);
    assert_true(fabs(m.body_mass - (40 / 9.81 - 1.5)) < 1e-12);
    assert_true(fabs(m.leg[2].hip[1] + 0.10) < 1e-12);

    build_model(&m);
    m.link_length[0] = -0.16;
    assert_int_equal(libra_model_finish(&m, &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "libra model: link 1 length must be positive");

    build_model(&m);
    m.leg[1].range[LIBRA_HIP] = (libra_range){0.5, 0.5};
    assert_int_equal(libra_model_finish(&m, &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "libra model: leg 2 hip range is empty or too wide");

    build_model(&m);
    m.link_mass[1] = 1.5; /* 5.25 kg of links in a 4.08 kg robot */
    assert_int_equal(libra_model_finish(&m, &err), AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "weigh at least the whole robot"));
}

/* ---- libra.yaml through the core's tree reader ------------------------------ */

static void assert_model_equal(const libra_model *a, const libra_model *b)
{
    const double e = 1e-12;
    assert_true(fabs(a->gravity - b->gravity) < e);
    assert_true(fabs(a->total_weight - b->total_weight) < e);
    assert_true(fabs(a->circumradius - b->circumradius) < e);
    assert_true(fabs(a->link_radius - b->link_radius) < e);
    assert_true(fabs(a->peg_radius - b->peg_radius) < e);
    assert_true(fabs(a->body_mass - b->body_mass) < e);
    for (int j = 0; j < LIBRA_N_JOINTS; j++) {
        assert_true(fabs(a->link_length[j] - b->link_length[j]) < e);
        assert_true(fabs(a->link_mass[j] - b->link_mass[j]) < e);
        assert_true(fabs(a->link_com[j] - b->link_com[j]) < e);
        assert_true(fabs(a->actuator[j].torque_limit - b->actuator[j].torque_limit) < e);
        assert_true(fabs(a->actuator[j].torque_constant - b->actuator[j].torque_constant) < e);
        assert_true(fabs(a->actuator[j].gear_ratio - b->actuator[j].gear_ratio) < e);
        assert_true(fabs(a->actuator[j].resistance - b->actuator[j].resistance) < e);
    }
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        const libra_leg_model *x = &a->leg[i], *y = &b->leg[i];
        assert_true(fabs(libra_wrap(x->hip_direction - y->hip_direction)) < e);
        assert_true(dist(x->hip, y->hip) < e);
        assert_int_equal(x->bend, y->bend);
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            assert_true(fabs(x->range[j].lo - y->range[j].lo) < e);
            assert_true(fabs(x->range[j].hi - y->range[j].hi) < e);
            assert_true(fabs(x->stowed[j] - y->stowed[j]) < e);
        }
    }
}

static void test_model_file_matches(void **state)
{
    (void)state;
    const am_tree *t = am_tree_reader();
    const am_node *root = NULL;
    am_error err;
    char buf[2048];
    memset(&err, 0, sizeof(err));
    if (t->load(AM_SRC_DIR "/robots/libra/models/reconstruction.yaml", &root, &err) != AM_OK)
        fail_msg("%s", am_error_format(&err, buf, sizeof(buf)));
    libra_model got, want;
    if (libra_model_load(t, root, &got, &err) != AM_OK)
        fail_msg("%s", am_error_format(&err, buf, sizeof(buf)));
    build_model(&want);
    assert_model_equal(&got, &want);
    t->release(root);
}

/* The file's own units apply: the same robot written in inches and oz-in. */
static void test_model_file_units(void **state)
{
    (void)state;
    const char *path = AM_BUILD_DIR "/tests/libra_inches.yaml";
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("units: {length: in, angle: rad, torque: oz-in, mass: g, force: N}\n"
          "gravity: 9.81\n"
          "total_weight: 40\n"
          "body: {circumradius: 3.937007874015748}\n"
          "links:\n"
          "  radius: 0.3937007874015748\n"
          "  link1: {length: 6.299212598425197, mass: 250, com: 0.5}\n"
          "  link2: {length: 6.299212598425197, mass: 250, com: 0.5}\n"
          "peg: {radius: 0.25}\n"
          "actuators:\n"
          "  hip: {torque_limit: 2999.340733764957, torque_constant: 0.03, gear_ratio: 200, "
          "winding_resistance: 2}\n"
          "  knee: {torque_limit: 2999.340733764957, torque_constant: 0.03, gear_ratio: 200, "
          "winding_resistance: 2}\n"
          "legs:\n"
          "  - {hip_direction: 2.6179938779914944, hip_range: [-0.9599310885968813, "
          "0.9599310885968813], knee_bend: cw, knee_range: [-2.0943951023931953, "
          "-0.17453292519943295], stowed: [0, -2.0943951023931953]}\n"
          "  - {hip_direction: 0.5235987755982988, hip_range: [-0.9599310885968813, "
          "0.9599310885968813], knee_bend: ccw, knee_range: [0.17453292519943295, "
          "2.0943951023931953], stowed: [0, 2.0943951023931953]}\n"
          "  - {hip_direction: -1.5707963267948966, hip_range: [-0.9599310885968813, "
          "0.9599310885968813], knee_bend: ccw, knee_range: [0.17453292519943295, "
          "2.0943951023931953], stowed: [0, 2.0943951023931953]}\n",
          f);
    fclose(f);
    const am_tree *t = am_tree_reader();
    const am_node *root = NULL;
    am_error err;
    char buf[2048];
    if (t->load(path, &root, &err) != AM_OK)
        fail_msg("%s", am_error_format(&err, buf, sizeof(buf)));
    libra_model got, want;
    if (libra_model_load(t, root, &got, &err) != AM_OK)
        fail_msg("%s", am_error_format(&err, buf, sizeof(buf)));
    t->release(root);
    remove(path);
    build_model(&want);
    assert_true(fabs(got.peg_radius - 0.00635) < 1e-15);
    /* 2999.340733764957 oz-in is 21.18 N*m to about 1e-12. */
    assert_true(fabs(got.actuator[0].torque_limit - 21.18) < 1e-10);
    got.actuator[0].torque_limit = got.actuator[1].torque_limit = 21.18;
    assert_model_equal(&got, &want);
}

/* A compact libra.yaml; the error tests change one piece of it. */
static const char *const compact =
    "gravity: 9.81\n"
    "total_weight: 40\n"
    "body: {circumradius: 0.10}\n"
    "links:\n"
    "  radius: 0.01\n"
    "  link1: {length: 0.16, mass: 0.25, com: 0.5}\n"
    "  link2: {length: 0.16, mass: 0.25, com: 0.5}\n"
    "peg: {radius: 0.00635}\n"
    "actuators:\n"
    "  hip: {torque_limit: 21.18, torque_constant: 0.03, gear_ratio: 200, "
    "winding_resistance: 2.0}\n"
    "  knee: {torque_limit: 21.18, torque_constant: 0.03, gear_ratio: 200, "
    "winding_resistance: 2.0}\n"
    "legs:\n"
    "  - {hip_direction: 150, hip_range: [-55, 55], knee_bend: cw, knee_range: [-120, -10], "
    "stowed: [0, -120]}\n"
    "  - {hip_direction: 30, hip_range: [-55, 55], knee_bend: ccw, knee_range: [10, 120], "
    "stowed: [0, 120]}\n"
    "  - {hip_direction: 270, hip_range: [-55, 55], knee_bend: ccw, knee_range: [10, 120], "
    "stowed: [0, 120]}\n";

/* Load compact with the first `from` replaced by `to`; return the status and
 * the formatted error in buf. */
static am_status load_changed(const char *from, const char *to, char *buf, size_t size)
{
    char text[4096];
    const char *at = strstr(compact, from);
    assert_non_null(at);
    snprintf(text, sizeof(text), "%.*s%s%s", (int)(at - compact), compact, to,
             at + strlen(from));
    am_doc *doc = NULL;
    am_error err;
    memset(&err, 0, sizeof(err));
    assert_int_equal(am_doc_parse("libra.yaml", text, strlen(text), &doc, &err), AM_OK);
    libra_model m;
    am_status st = libra_model_load(am_tree_reader(), am_doc_root(doc), &m, &err);
    am_error_format(&err, buf, size);
    am_doc_free(doc);
    return st;
}

static void expect_error(const char *from, const char *to, const char *msg)
{
    char buf[2048];
    assert_int_equal(load_changed(from, to, buf, sizeof(buf)), AM_ERR_INPUT);
    assert_string_equal(buf, msg);
}

static void test_model_load_errors(void **state)
{
    (void)state;
    char buf[2048];
    assert_int_equal(load_changed("gravity", "gravity", buf, sizeof(buf)), AM_OK);

    expect_error("link1: {length: 0.16", "link1: {length: -0.16",
                 "libra.yaml:6:19: 'length' must be positive, got -0.16");
    expect_error("link2: {length", "link2: {lenght",
                 "libra.yaml:7:11: unknown key 'lenght' (did you mean 'length'?)");
    expect_error("hip_direction: 30, hip_range: [-55, 55]", "hip_direction: 30, hip_range: [55, -55]",
                 "libra.yaml:14:36: 'hip_range' is an empty joint range: [55, -55] needs its "
                 "first angle below its second");
    expect_error("knee_bend: ccw, knee_range: [10, 120]", "knee_bend: ccw, knee_range: [-120, -10]",
                 "libra.yaml:14:75: 'knee_range' crosses straight to the cw side, but knee_bend "
                 "is ccw (the range must be within [0, 180] deg)");
    expect_error("knee_bend: cw", "knee_bend: left",
                 "libra.yaml:13:59: 'knee_bend' must be ccw (q2 > 0) or cw (q2 < 0), got 'left'");
    expect_error("stowed: [0, 120]}\n  - {hip_direction: 270", "stowed: [0, 130]}\n  - {hip_direction: 270",
                 "libra.yaml:14:98: stowed knee angle 130 is outside the leg's knee_range");
    expect_error("gravity: 9.81\n", "", "libra.yaml:1:1: missing key 'gravity'");
    expect_error("mass: 0.25, com: 0.5}\n  link2", "mass: 2.5, com: 0.5}\n  link2",
                 "libra.yaml:2:15: total_weight 40 N is 4.07747 kg, but the six links alone "
                 "weigh 8.25 kg: nothing is left for the body");
    expect_error("  - {hip_direction: 270, hip_range: [-55, 55], knee_bend: ccw, "
                 "knee_range: [10, 120], stowed: [0, 120]}", "  - [270]",
                 "libra.yaml:15:5: leg 3 must be a map");
    expect_error("com: 0.5}\n  link2", "com: 1.5}\n  link2",
                 "libra.yaml:6:42: 'com' must be between 0 and 1, got 1.5");
    expect_error("peg: {radius: 0.00635}", "peg: {radius: 1 cm}",
                 "libra.yaml:8:15: expected a number, got '1 cm'");
    expect_error("hip_range: [-55, 55], knee_bend: ccw, knee_range: [10, 120], stowed: [0, 120]}\n"
                 "  - {hip_direction: 270",
                 "hip_range: [-55, 55, 60], knee_bend: ccw, knee_range: [10, 120], stowed: [0, 120]}\n"
                 "  - {hip_direction: 270",
                 "libra.yaml:14:36: 'hip_range' must be a pair of angles [a, b]");
}

static void test_model_load_leg_count(void **state)
{
    (void)state;
    char buf[2048];
    const char *third = strstr(compact, "  - {hip_direction: 270");
    assert_non_null(third);
    char text[4096];
    snprintf(text, sizeof(text), "%.*s", (int)(third - compact), compact);
    am_doc *doc = NULL;
    am_error err;
    assert_int_equal(am_doc_parse("libra.yaml", text, strlen(text), &doc, &err), AM_OK);
    libra_model m;
    assert_int_equal(libra_model_load(am_tree_reader(), am_doc_root(doc), &m, &err),
                     AM_ERR_INPUT);
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)),
                        "libra.yaml:13:3: 'legs' must be a list of exactly 3 legs (1, 2, 3)");
    am_doc_free(doc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wrap_and_range),
        cmocka_unit_test(test_fk_hand_values),
        cmocka_unit_test(test_fk_ik_round_trip),
        cmocka_unit_test(test_ik_at_range_corners),
        cmocka_unit_test(test_ik_at_every_limit),
        cmocka_unit_test(test_ik_too_far),
        cmocka_unit_test(test_ik_too_close),
        cmocka_unit_test(test_ik_knee_range),
        cmocka_unit_test(test_ik_hip_range),
        cmocka_unit_test(test_ik_describe_matches_printf),
        cmocka_unit_test(test_model_finish_refuses),
        cmocka_unit_test(test_model_file_matches),
        cmocka_unit_test(test_model_file_units),
        cmocka_unit_test(test_model_load_errors),
        cmocka_unit_test(test_model_load_leg_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
