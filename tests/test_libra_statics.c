/* LIBRA statics (robots/libra/libra_statics.c): hand-computed stances, the
 * fast force-distribution solver against GLPK's LP optimum, three legs never
 * worse than two, free-leg torques from link weights.
 *
 * Sign conventions under test (libra_statics.h): force = the peg's force on
 * the foot; torque = the motor's torque on the part beyond its joint, ccw
 * positive: tau_j = g sum_k m_k (x_k - x_j) - (p - c_j) x f. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <glpk.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../robots/libra/libra_statics.h"

#define DEG (M_PI / 180.0)
#define G 9.81
#define LINK_M 0.25
#define L 0.16
#define LIM 21.18

#include "libra_fixture.h"


static void solve_ok(const libra_model *m, const libra_stance *s, libra_statics *st)
{
    assert_int_equal(libra_statics_solve(m, s, st), AM_OK);
}

#define NEAR(a, b, tol) assert_true(fabs((a) - (b)) <= (tol))

/* ---- hand-computed stances -------------------------------------------------------- */

/* Body at the origin, upright. Leg 1: link 1 along -x (q1 = 30 deg), link 2
 * straight up (q2 = -90 deg); leg 2 its mirror image: link 1 along +x
 * (q1 = -30), link 2 up (q2 = +90). Leg 3 hangs straight down (q = 0, 0;
 * statics does not check ranges), so the centre of mass is on the axis. */
static libra_stance symmetric_stance(void)
{
    libra_stance s;
    memset(&s, 0, sizeof(s));
    s.q[0][0] = 30 * DEG;
    s.q[0][1] = -90 * DEG;
    s.q[1][0] = -30 * DEG;
    s.q[1][1] = 90 * DEG;
    s.grasp[0] = s.grasp[1] = 1;
    return s;
}

/* Legs 1 and 2 on pegs, by hand. Leg 2's foot is (0.16, 0.16) from its hip
 * and (0, 0.16) from its knee. The feet are level, so the moment balance
 * gives each foot half the weight, f_y = 20 N, whatever the horizontal
 * squeeze h = f2_x = -f1_x. Leg 2's torques:
 *   hip:  g m (0.08 + 0.16) - (0.16 * 20 - 0.16 h) = -2.6114 + 0.16 h
 *   knee: g m * 0                  - (0 * 20 - 0.16 h) =  0.16 h
 * The largest |.| is least where they are opposite: h = 2.6114 / 0.32
 * = 8.1606 N, tau = (-1.3057, +1.3057) N*m; leg 1 mirrors with the signs
 * flipped. Ratio 1.3057 / 21.18; power 4 (1.3057 / (200 * 0.03))^2 * 2. */
static void test_two_legs_by_hand(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    libra_stance s = symmetric_stance();
    libra_statics st;
    solve_ok(&m, &s, &st);
    assert_true(st.supported);
    assert_true(st.within_limits);
    assert_int_equal(st.n_grasp, 2);
    const double h = 2.6114 / 0.32, tau = 1.3057;
    NEAR(st.force[1][0], h, 1e-9);
    NEAR(st.force[1][1], 20.0, 1e-9);
    NEAR(st.force[0][0], -h, 1e-9);
    NEAR(st.force[0][1], 20.0, 1e-9);
    NEAR(st.force[2][0], 0.0, 0.0);
    NEAR(st.torque[1][0], -tau, 1e-9);
    NEAR(st.torque[1][1], tau, 1e-9);
    NEAR(st.torque[0][0], tau, 1e-9);
    NEAR(st.torque[0][1], -tau, 1e-9);
    NEAR(st.torque[2][0], 0.0, 1e-12); /* hangs straight down */
    NEAR(st.torque[2][1], 0.0, 1e-12);
    NEAR(st.ratio, tau / LIM, 1e-11);
    NEAR(st.peak_torque, tau, 1e-9);
    NEAR(st.power, 4 * pow(tau / 6.0, 2) * 2.0, 1e-9);
    NEAR(st.com[0], 0.0, 1e-12);
}

/* Symmetric stances share the weight equally: any mirror pair of leg 1 and
 * 2 poses (q -> -q mirrors about the vertical axis) with leg 3 straight down. */
static void test_symmetric_stances_share_weight(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    uint64_t seed = 7;
    for (int n = 0; n < 200; n++) {
        libra_stance s;
        memset(&s, 0, sizeof(s));
        s.q[1][0] = uniform(&seed, -55 * DEG, 55 * DEG);
        s.q[1][1] = uniform(&seed, 10 * DEG, 120 * DEG);
        s.q[0][0] = -s.q[1][0];
        s.q[0][1] = -s.q[1][1];
        s.grasp[0] = s.grasp[1] = 1;
        libra_statics st;
        solve_ok(&m, &s, &st);
        assert_true(st.supported);
        NEAR(st.force[0][1], 20.0, 1e-9);
        NEAR(st.force[1][1], 20.0, 1e-9);
        NEAR(st.force[0][0], -st.force[1][0], 1e-9);
        for (int j = 0; j < LIBRA_N_JOINTS; j++)
            NEAR(st.torque[0][j], -st.torque[1][j], 1e-9);
    }
}

/* Legs 2 and 3 on pegs, leg 1 free; body at the origin, upright.
 *   leg 1: link 1 along -x, link 2 up (free)       q = (30, -90) deg
 *   leg 2: link 1 along +x, link 2 up, foot (0.2466, 0.21)   q = (-30, 90)
 *   leg 3: link 1 down, link 2 along +x, foot (0.16, -0.26)  q = (0, 90)
 * sum m x over the links = 0.25 * 0.08 = 0.02 kg m (legs 1 and 2 cancel).
 * With u = f2_x: f3 = (-u, 40 - f2_y) and the moment balance about the
 * origin, p2 x f2 + p3 x f3 = g sum m x, gives
 *   f2_y = (0.47 u - 6.2038) / 0.0866025.
 * Leg 2's knee: tau = 0.16 u; leg 3's knee: tau = 0.1962 - 0.16 f3_y; the
 * optimum sets them opposite: u = 17.178695 N, both 2.748591 N*m, while the
 * hips stay below (-0.118018 and 0). Checked independently by a ternary
 * search on u (a convex function) in a separate script. */
static void test_two_legs_asymmetric_by_hand(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    libra_stance s;
    memset(&s, 0, sizeof(s));
    s.q[0][0] = 30 * DEG;
    s.q[0][1] = -90 * DEG;
    s.q[1][0] = -30 * DEG;
    s.q[1][1] = 90 * DEG;
    s.q[2][0] = 0;
    s.q[2][1] = 90 * DEG;
    s.grasp[1] = s.grasp[2] = 1;
    libra_statics st;
    solve_ok(&m, &s, &st);
    assert_true(st.supported);
    NEAR(st.com[0], 0.02 / (40 / G), 1e-12);
    NEAR(st.force[1][0], 17.17869495, 1e-7);
    NEAR(st.force[1][1], 21.59505505, 1e-7);
    NEAR(st.force[2][0], -17.17869495, 1e-7);
    NEAR(st.force[2][1], 18.40494495, 1e-7);
    NEAR(st.torque[1][0], -0.11801762, 1e-7);
    NEAR(st.torque[1][1], 2.74859119, 1e-7);
    NEAR(st.torque[2][0], 0.0, 1e-9);
    NEAR(st.torque[2][1], -2.74859119, 1e-7);
    NEAR(st.torque[0][0], -0.5886, 1e-12); /* free: g m (-0.08 - 0.16) */
    NEAR(st.torque[0][1], 0.0, 1e-12);
    NEAR(st.ratio, 0.12977295525, 1e-9);
    assert_int_equal(st.ratio_joint, LIBRA_KNEE);
}

/* A free leg hangs from its hip: its torques come from its own links. */
static void test_free_leg_torques(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    libra_stance s;
    memset(&s, 0, sizeof(s));
    /* Body turned 30 deg. Leg 2: link 1 along 60 deg, link 2 bent +90 to
     * 150 deg. Link centres, x from the hip: 0.08 cos 60 = 0.04 and
     * 0.16 cos 60 + 0.08 cos 150 = 0.010718; from the knee: 0.08 cos 150.
     *   hip:  g m (0.04 + 0.010718)  =  0.124386 N*m
     *   knee: g m (0.08 cos 150)     = -0.169914 N*m */
    s.body = (am_pose){0.5, 1.0, 30 * DEG};
    s.q[1][0] = 0;
    s.q[1][1] = 90 * DEG;
    s.grasp[0] = s.grasp[2] = 1;
    libra_statics st;
    solve_ok(&m, &s, &st);
    const double gm = G * LINK_M;
    NEAR(st.torque[1][0], gm * (0.08 * cos(60 * DEG) + 0.16 * cos(60 * DEG) + 0.08 * cos(150 * DEG)),
         1e-12);
    NEAR(st.torque[1][0], 0.124386, 1e-6);
    NEAR(st.torque[1][1], gm * 0.08 * cos(150 * DEG), 1e-12);
    NEAR(st.torque[1][1], -0.169914, 1e-6);
    NEAR(st.force[1][0], 0.0, 0.0);

    /* Held straight out to the right the hip lifts it: a ccw (positive)
     * torque g m (0.08 + 0.24) = 0.7848 N*m. Unsupported states still
     * report the free legs. */
    memset(&s, 0, sizeof(s));
    s.body.theta = -30 * DEG;
    s.grasp[0] = 1;
    solve_ok(&m, &s, &st);
    assert_false(st.supported);
    assert_false(st.within_limits);
    assert_true(isinf(st.ratio));
    NEAR(st.torque[1][0], gm * 0.32, 1e-12);
    NEAR(st.torque[1][1], gm * 0.08, 1e-12);
    NEAR(st.torque[0][0], 0.0, 0.0); /* undefined for the lone grasping leg */
}

static void test_unsupported(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    libra_stance s;
    memset(&s, 0, sizeof(s));
    libra_statics st;
    solve_ok(&m, &s, &st);
    assert_int_equal(st.n_grasp, 0);
    assert_false(st.supported);
    assert_int_equal(st.ratio_leg, -1);

    /* Two feet at one point cannot balance a moment about it. */
    am_pose body = {0, 0, 0};
    const double peg[2] = {0.0, 0.25};
    libra_ik_result r;
    libra_ik(&m, 0, &body, peg, &r);
    s.q[0][0] = r.q1;
    s.q[0][1] = r.q2;
    libra_ik(&m, 1, &body, peg, &r);
    s.q[1][0] = r.q1;
    s.q[1][1] = r.q2;
    s.grasp[0] = s.grasp[1] = 1;
    solve_ok(&m, &s, &st);
    assert_false(st.supported);
    /* ... but a third leg on another peg can. */
    s.q[2][1] = 60 * DEG;
    s.grasp[2] = 1;
    solve_ok(&m, &s, &st);
    assert_true(st.supported);
    assert_true(st.ratio < 1);
}

/* ---- the oracle: the same LP in the contact forces, solved by GLPK ---------------- */

/* Everything computed here from forward kinematics alone, independently of
 * libra_statics.c. */
typedef struct oracle_geom {
    libra_leg_points pt[LIBRA_N_LEGS];
    double grav[LIBRA_N_LEGS][2]; /* weight torques */
    double sum_mx;                /* sum m x over body and links */
} oracle_geom;

static void oracle_geometry(const libra_model *m, const libra_stance *s, oracle_geom *o)
{
    const double body_mass = m->total_weight / G - 6 * LINK_M;
    o->sum_mx = body_mass * s->body.x;
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        libra_leg_points *p = &o->pt[i];
        libra_fk(m, i, &s->body, s->q[i][0], s->q[i][1], p);
        double x1 = (p->hip[0] + p->knee[0]) / 2, x2 = (p->knee[0] + p->foot[0]) / 2;
        o->grav[i][0] = G * LINK_M * ((x1 - p->hip[0]) + (x2 - p->hip[0]));
        o->grav[i][1] = G * LINK_M * (x2 - p->knee[0]);
        o->sum_mx += LINK_M * (x1 + x2);
    }
}

/* The torque of joint j of leg i under force f, by the definition. */
static double oracle_torque(const oracle_geom *o, int i, int j, const double f[2])
{
    const double *c = j == 0 ? o->pt[i].hip : o->pt[i].knee, *p = o->pt[i].foot;
    double lx = p[0] - c[0], ly = p[1] - c[1];
    return o->grav[i][j] - (lx * f[1] - ly * f[0]);
}

/* min t over forces f (2 per grasping leg) and t subject to the
 * equilibrium and -t <= tau_j / limit <= t on every grasping joint; the
 * largest free-leg ratio is a floor. Returns that optimum. */
static double glpk_ratio(const libra_model *m, const libra_stance *s)
{
    oracle_geom o;
    oracle_geometry(m, s, &o);
    int legs[3], k = 0;
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        if (s->grasp[i])
            legs[k++] = i;
    const int nf = 2 * k, tcol = nf + 1;
    glp_prob *lp = glp_create_prob();
    glp_set_obj_dir(lp, GLP_MIN);
    glp_add_cols(lp, nf + 1);
    for (int c = 1; c <= nf; c++)
        glp_set_col_bnds(lp, c, GLP_FR, 0, 0);
    glp_set_col_bnds(lp, tcol, GLP_LO, 0, 0);
    glp_set_obj_coef(lp, tcol, 1.0);
    glp_add_rows(lp, 3 + 4 * k);
    int ia[1 + 64], ja[1 + 64], ne = 0;
    double ar[1 + 64];
#define PUT(r, c, v) (ne++, ia[ne] = (r), ja[ne] = (c), ar[ne] = (v))
    /* sum f = (0, W); sum p x f = g sum m x (the weight's moment). */
    glp_set_row_bnds(lp, 1, GLP_FX, 0, 0);
    const double w = m->total_weight;
    glp_set_row_bnds(lp, 2, GLP_FX, w, w);
    glp_set_row_bnds(lp, 3, GLP_FX, G * o.sum_mx, G * o.sum_mx);
    for (int a = 0; a < k; a++) {
        const double *p = o.pt[legs[a]].foot;
        PUT(1, 2 * a + 1, 1.0);
        PUT(2, 2 * a + 2, 1.0);
        PUT(3, 2 * a + 1, -p[1]);
        PUT(3, 2 * a + 2, p[0]);
    }
    int row = 4;
    for (int a = 0; a < k; a++)
        for (int j = 0; j < 2; j++) {
            const double zero[2] = {0, 0}, ex[2] = {1, 0}, ey[2] = {0, 1};
            double b = oracle_torque(&o, legs[a], j, zero);
            double cx = oracle_torque(&o, legs[a], j, ex) - b;
            double cy = oracle_torque(&o, legs[a], j, ey) - b;
            const double lim = m->actuator[j].torque_limit;
            /* (c.f + b) / lim - t <= 0  and  (c.f + b) / lim + t >= 0 */
            glp_set_row_bnds(lp, row, GLP_UP, 0, -b / lim);
            PUT(row, 2 * a + 1, cx / lim);
            PUT(row, 2 * a + 2, cy / lim);
            PUT(row, tcol, -1.0);
            row++;
            glp_set_row_bnds(lp, row, GLP_LO, -b / lim, 0);
            PUT(row, 2 * a + 1, cx / lim);
            PUT(row, 2 * a + 2, cy / lim);
            PUT(row, tcol, 1.0);
            row++;
        }
#undef PUT
    glp_load_matrix(lp, ne, ia, ja, ar);
    glp_term_out(GLP_OFF); /* scaling reports otherwise */
    glp_scale_prob(lp, GLP_SF_AUTO);
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    assert_int_equal(glp_simplex(lp, &parm), 0);
    assert_int_equal(glp_get_status(lp), GLP_OPT);
    double t = glp_get_obj_val(lp);
    glp_delete_prob(lp);
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        if (!s->grasp[i])
            for (int j = 0; j < 2; j++)
                t = fmax(t, fabs(o.grav[i][j]) / m->actuator[j].torque_limit);
    return t;
}

/* A random stance: pose anywhere, every joint inside its range. */
static void random_stance(const libra_model *m, uint64_t *seed, int n_grasp, libra_stance *s)
{
    memset(s, 0, sizeof(*s));
    s->body = (am_pose){uniform(seed, -1, 1), uniform(seed, -1, 1), uniform(seed, -M_PI, M_PI)};
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++)
            s->q[i][j] = uniform(seed, m->leg[i].range[j].lo, m->leg[i].range[j].hi);
    int free_leg = n_grasp == 3 ? -1 : (int)(splitmix64(seed) % 3);
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        s->grasp[i] = i != free_leg;
}

/* The solver's forces balance the robot and its torques follow from them. */
static void check_solution(const libra_model *m, const libra_stance *s, const libra_statics *st)
{
    oracle_geom o;
    oracle_geometry(m, s, &o);
    const double w = m->total_weight;
    double fx = 0, fy = 0, mo = 0, big = w;
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        const double *f = st->force[i], *p = o.pt[i].foot;
        if (!s->grasp[i])
            assert_true(f[0] == 0 && f[1] == 0);
        fx += f[0];
        fy += f[1];
        mo += p[0] * f[1] - p[1] * f[0];
        big = fmax(big, fmax(fabs(f[0]), fabs(f[1])));
        for (int j = 0; j < 2; j++) {
            double tq = oracle_torque(&o, i, j, f);
            assert_true(fabs(tq - st->torque[i][j]) <= 1e-9 * (1 + fabs(tq)));
        }
    }
    assert_true(fabs(fx) <= 1e-9 * big);
    assert_true(fabs(fy - w) <= 1e-9 * big);
    assert_true(fabs(mo - G * o.sum_mx) <= 1e-9 * big);
}

/* 1000 random stances with n_grasp legs on pegs; heavy: a variant model
 * (100 N, hips weaker than knees) that loads the joints unevenly. */
static void compare_with_glpk(int n_grasp, int heavy, uint64_t seed)
{
    libra_model m;
    build_model(&m);
    if (heavy) {
        m.total_weight = 100;
        m.actuator[LIBRA_HIP].torque_limit = 5;
        m.actuator[LIBRA_KNEE].torque_limit = 15;
        am_error err;
        assert_int_equal(libra_model_finish(&m, &err), AM_OK);
    }
    int over = 0;
    double worst = 0, lo = INFINITY, hi = 0;
    for (int n = 0; n < 1000; n++) {
        libra_stance s;
        random_stance(&m, &seed, n_grasp, &s);
        libra_statics st;
        solve_ok(&m, &s, &st);
        assert_true(st.supported);
        check_solution(&m, &s, &st);
        double want = glpk_ratio(&m, &s);
        double e = fabs(st.ratio - want) / fmax(1.0, want);
        worst = fmax(worst, e);
        if (e > 1e-6)
            fail_msg("stance %d: solver %.12g, GLPK %.12g", n, st.ratio, want);
        assert_int_equal(st.within_limits, st.ratio <= 1.0);
        over += st.ratio > 1.0;
        lo = fmin(lo, st.ratio);
        hi = fmax(hi, st.ratio);
    }
    /* The sample is not trivial: the ratios spread, and stances land on
     * both sides of the limit (the standard model holds every 3-leg one). */
    assert_true(hi > 2 * lo);
    if (n_grasp == 2 || heavy)
        assert_true(over > 0 && over < 1000);
    (void)worst;
}

static void test_two_legs_match_glpk(void **state)
{
    (void)state;
    compare_with_glpk(2, 0, 0x2e9a11ULL);
    compare_with_glpk(2, 1, 0x2e9a12ULL);
}

static void test_three_legs_match_glpk(void **state)
{
    (void)state;
    compare_with_glpk(3, 0, 0x3e9a11ULL);
    compare_with_glpk(3, 1, 0x3e9a12ULL);
}

/* Three feet on one horizontal line: still three equations of rank 3. */
static void test_three_collinear_feet_match_glpk(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    am_pose body = {0, 0, 0};
    const double peg[3][2] = {{-0.25, -0.2}, {0.25, -0.2}, {0.05, -0.2}};
    libra_stance s;
    memset(&s, 0, sizeof(s));
    s.body = body;
    for (int i = 0; i < 3; i++) {
        libra_ik_result r;
        libra_ik(&m, i, &body, peg[i], &r);
        s.q[i][0] = r.q1;
        s.q[i][1] = r.q2;
        s.grasp[i] = 1;
    }
    libra_statics st;
    solve_ok(&m, &s, &st);
    check_solution(&m, &s, &st);
    NEAR(st.ratio, glpk_ratio(&m, &s), 1e-6);
}

/* With f3 = 0 any two-leg distribution is a three-leg one. */
static void test_three_legs_never_worse(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    uint64_t seed = 0x3b3b3bULL;
    int strictly_better = 0;
    for (int n = 0; n < 1000; n++) {
        libra_stance s;
        random_stance(&m, &seed, 3, &s);
        libra_statics three;
        solve_ok(&m, &s, &three);
        double best_two = INFINITY;
        for (int free_leg = 0; free_leg < 3; free_leg++) {
            libra_stance two = s;
            two.grasp[free_leg] = 0;
            libra_statics st;
            solve_ok(&m, &two, &st);
            best_two = fmin(best_two, st.ratio);
        }
        if (three.ratio > best_two + 1e-9 * fmax(1.0, best_two))
            fail_msg("stance %d: three legs %.12g, best two %.12g", n, three.ratio, best_two);
        strictly_better += three.ratio < best_two - 1e-6;
    }
    assert_true(strictly_better > 0); /* the third leg does help somewhere */
}

/* The power formula on the solver's torques. */
static void test_power(void **state)
{
    (void)state;
    libra_model m;
    build_model(&m);
    m.actuator[LIBRA_KNEE].gear_ratio = 100; /* hips and knees differ */
    uint64_t seed = 99;
    libra_stance s;
    random_stance(&m, &seed, 3, &s);
    libra_statics st;
    solve_ok(&m, &s, &st);
    double p = 0;
    for (int i = 0; i < 3; i++) {
        p += pow(st.torque[i][0] / (200 * 0.03), 2) * 2.0;
        p += pow(st.torque[i][1] / (100 * 0.03), 2) * 2.0;
    }
    NEAR(st.power, p, 1e-12 * (1 + p));
    NEAR(libra_statics_power(&m, &st.torque[0][0]), p, 1e-12 * (1 + p));
    double t[LIBRA_N_LEGS][LIBRA_N_JOINTS];
    libra_statics_torques(&m, &s, &st.force[0][0], t);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 2; j++)
            NEAR(t[i][j], st.torque[i][j], 1e-12);
}

static int teardown_glpk(void **state)
{
    (void)state;
    glp_free_env(); /* GLPK keeps a global environment */
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_legs_by_hand),
        cmocka_unit_test(test_symmetric_stances_share_weight),
        cmocka_unit_test(test_two_legs_asymmetric_by_hand),
        cmocka_unit_test(test_free_leg_torques),
        cmocka_unit_test(test_unsupported),
        cmocka_unit_test(test_two_legs_match_glpk),
        cmocka_unit_test(test_three_legs_match_glpk),
        cmocka_unit_test(test_three_collinear_feet_match_glpk),
        cmocka_unit_test(test_three_legs_never_worse),
        cmocka_unit_test(test_power),
    };
    return cmocka_run_group_tests(tests, NULL, teardown_glpk);
}
