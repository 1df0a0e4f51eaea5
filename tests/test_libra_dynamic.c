/* LIBRA's dynamic replay (robots/libra/libra_dynamic.c) on the real box2d
 * plugin: held stances measure torques that are an equilibrium of the
 * quasi-static model; which equilibrium is a free choice on two or three
 * pegs (the squeeze between the feet), so the peak is compared as a bound
 * and its difference reported; a fall reads as not held, also when it
 * happens mid-module; the ladder plan's first 20 modules stay held; and
 * `amplan --replay --dynamic` prints the table. */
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

#include "session.h"
#include "support/run.h"

#define DEG (M_PI / 180.0)
#include "libra_fixture.h"

#include "../robots/libra/libra_dynamic.h"
#include "../robots/libra/libra_geometry.h"
#include "../robots/libra/libra_kinematics.h"
#include "../robots/libra/libra_state.h"
#include "../robots/libra/libra_statics.h"

#define IN 0.0254
#define LADDER "tasks/ladder.yaml"
#define PLAN "tests/fixtures/plans/ladder_bfs.plan.yaml"
#define TOL 0.05 /* the 5 % */
#define NJ LIBRA_DYN_N_JOINTS

/* The ladder task's robot and simulation (a session), and a LIBRA world
 * built here from the same numbers (libra_fixture.h's model, the ladder's
 * pegs), for hand-built states and per-joint torques. */
typedef struct world {
    am_session s;
    libra_model model;
    libra_task task;
    libra_geometry geom;
    void *sim_inst;
    libra_dynamic_world w;
} world;

static world *world_open(void)
{
    world *W = calloc(1, sizeof *W);
    assert_non_null(W);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = LADDER;
    o.quiet = 1;
    am_error err = {0};
    am_status st = am_session_open(&W->s, &o, &err);
    if (st != AM_OK) {
        char line[2048];
        print_error("%s\n", am_error_format(&err, line, sizeof line));
    }
    assert_int_equal(st, AM_OK);
    build_model(&W->model);
    /* tasks/ladder.yaml: peg 2r+1 at (-10, 6r) in, peg 2r+2 at (10, 6r) in. */
    W->task.n_pegs = 18;
    for (int k = 0; k < 18; k++) {
        W->task.peg[k].id = k + 1;
        W->task.peg[k].at[0] = (k % 2 ? 10 : -10) * IN;
        W->task.peg[k].at[1] = 6 * (k / 2) * IN;
    }
    /* ... which are the task's own pegs. */
    const am_robot_def *d = W->s.robot_def;
    assert_int_equal(d->n_contacts(W->s.robot), 18);
    for (size_t k = 0; k < 18; k++) {
        double xy[2];
        d->contact_at(W->s.robot, k, xy);
        assert_true(fabs(xy[0] - W->task.peg[k].at[0]) < 1e-12);
        assert_true(fabs(xy[1] - W->task.peg[k].at[1]) < 1e-12);
    }
    libra_geometry_init(&W->geom, &W->model, &W->task);
    const am_sim_def *sim = W->s.sim_api.def;
    assert_non_null(sim);
    assert_int_equal(sim->create(&W->s.robot_host, W->s.sim_api.params, &W->geom.model,
                                 &W->sim_inst, &err),
                     AM_OK);
    W->w = (libra_dynamic_world){&W->model, &W->task, sim, W->sim_inst};
    return W;
}

static void world_close(world *W)
{
    W->s.sim_api.def->destroy(W->sim_inst);
    am_session_close(&W->s);
    free(W);
}

/* A state with the body at (x, y) in, theta deg, leg i on peg id[i] (0:
 * free and stowed). */
static libra_state stance(const world *W, double x, double y, double theta, const int id[3])
{
    libra_state s;
    memset(&s, 0, sizeof s);
    s.body = (am_pose){x * IN, y * IN, theta * DEG};
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        s.peg[leg] = id[leg] - 1;
        s.q[leg][0] = W->model.leg[leg].stowed[0];
        s.q[leg][1] = W->model.leg[leg].stowed[1];
        if (id[leg] <= 0)
            continue;
        libra_ik_result ik;
        assert_int_equal(libra_ik(&W->model, leg, &s.body, W->task.peg[id[leg] - 1].at, &ik),
                         LIBRA_IK_OK);
        s.q[leg][0] = ik.q1;
        s.q[leg][1] = ik.q2;
    }
    return s;
}

static libra_statics quasi_static(const world *W, const libra_state *s)
{
    libra_stance st = libra_stance_of(s);
    libra_statics out;
    assert_int_equal(libra_statics_solve(&W->model, &st, &out), AM_OK);
    assert_true(out.supported);
    return out;
}

/* Solve the n x n system a z = b (n <= 3) by elimination with pivoting. */
static void solve_small(int n, double a[3][3], double b[3], double z[3])
{
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        for (int k = 0; k < n; k++) {
            double t = a[c][k];
            a[c][k] = a[p][k];
            a[p][k] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        assert_true(fabs(a[c][c]) > 1e-12);
        for (int r = c + 1; r < n; r++) {
            double f = a[r][c] / a[c][c];
            for (int k = c; k < n; k++)
                a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int c = n - 1; c >= 0; c--) {
        z[c] = b[c];
        for (int k = c + 1; k < n; k++)
            z[c] -= a[c][k] * z[k];
        z[c] /= a[c][c];
    }
}

/* How far the measured torque magnitudes m are from an equilibrium of the
 * quasi-static model. Every equilibrium of a stance on k pegs is the solver's
 * one plus squeezes between pairs of feet (equal and opposite forces along
 * the line between them: k = 2 one, k = 3 three). Free legs' torques do not
 * depend on it and are compared as they are; the grasping legs' are fitted
 * with the best squeezes (least squares, for every sign pattern, since the
 * simulation reports magnitudes). Returns the largest |difference| (N*m)
 * and the squeezes (N) in z, their number in *nz. */
static double equilibrium_gap(const world *W, const libra_state *s, const double m[NJ],
                              double z[3], int *nz)
{
    libra_stance st = libra_stance_of(s);
    libra_statics qs = quasi_static(W, s);
    int g[LIBRA_N_LEGS], k = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        if (st.grasp[leg])
            g[k++] = leg;
    /* d tau / d squeeze for each pair: torques of the squeeze alone. */
    double zero[6] = {0}, base[LIBRA_N_LEGS][LIBRA_N_JOINTS];
    libra_statics_torques(&W->model, &st, zero, base);
    double basis[3][NJ];
    int nc = 0;
    for (int a = 0; a < k; a++)
        for (int b = a + 1; b < k; b++) {
            libra_leg_points pa, pb;
            libra_fk(&W->model, g[a], &st.body, st.q[g[a]][0], st.q[g[a]][1], &pa);
            libra_fk(&W->model, g[b], &st.body, st.q[g[b]][0], st.q[g[b]][1], &pb);
            double u[2] = {pb.foot[0] - pa.foot[0], pb.foot[1] - pa.foot[1]};
            double len = hypot(u[0], u[1]);
            double f[6] = {0}, t[LIBRA_N_LEGS][LIBRA_N_JOINTS];
            f[2 * g[a]] = u[0] / len, f[2 * g[a] + 1] = u[1] / len;
            f[2 * g[b]] = -u[0] / len, f[2 * g[b] + 1] = -u[1] / len;
            libra_statics_torques(&W->model, &st, f, t);
            for (int j = 0; j < NJ; j++)
                basis[nc][j] = t[j / 2][j % 2] - base[j / 2][j % 2];
            nc++;
        }
    *nz = nc;
    double gap_free = 0;
    int jg[NJ], n = 0;
    for (int j = 0; j < NJ; j++) {
        if (st.grasp[j / 2])
            jg[n++] = j;
        else
            gap_free = fmax(gap_free, fabs(m[j] - fabs(qs.torque[j / 2][j % 2])));
    }
    double best = INFINITY;
    for (unsigned sign = 0; sign < (1u << n); sign++) {
        double a[3][3] = {{0}}, b[3] = {0}, zz[3] = {0};
        for (int i = 0; i < n; i++) {
            int j = jg[i];
            double t = ((sign >> i) & 1 ? -m[j] : m[j]) - qs.torque[j / 2][j % 2];
            for (int r = 0; r < nc; r++) {
                b[r] += basis[r][j] * t;
                for (int c = 0; c < nc; c++)
                    a[r][c] += basis[r][j] * basis[c][j];
            }
        }
        solve_small(nc, a, b, zz);
        double gap = 0;
        for (int i = 0; i < n; i++) {
            int j = jg[i];
            double tau = qs.torque[j / 2][j % 2];
            for (int c = 0; c < nc; c++)
                tau += zz[c] * basis[c][j];
            gap = fmax(gap, fabs(fabs(tau) - m[j]));
        }
        if (gap < best) {
            best = gap;
            memcpy(z, zz, sizeof zz);
        }
    }
    return fmax(best, gap_free);
}

/* Hold s alone and compare with the quasi-static model: held; the torques
 * an equilibrium of the model within TOL of its peak; the dynamic peak no
 * lower than the quasi-static one (that one is the least peak of all the
 * equilibria, every joint having the same limit), within TOL. Reports the
 * per-joint torques, the squeezes and the peak difference. */
static void check_hold(world *W, const char *what, libra_state held_state)
{
    const libra_state *s = &held_state;
    const void *states[1] = {s};
    double torque[1][NJ];
    int held[1] = {-1};
    am_error err = {0};
    assert_int_equal(libra_dynamic_replay_joints(&W->w, states, 1, torque, held, &err), AM_OK);
    libra_statics qs = quasi_static(W, s);
    double peak = 0, z[3];
    int nz;
    for (int j = 0; j < NJ; j++)
        peak = fmax(peak, torque[0][j]);
    double gap = equilibrium_gap(W, s, torque[0], z, &nz);
    print_message("%s: quasi-static peak %.3f N*m, dynamic %.3f N*m (%+.1f %%), held %d\n", what,
                  qs.peak_torque, peak, 100 * (peak - qs.peak_torque) / qs.peak_torque, held[0]);
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        print_message("  leg %d (%s): hip %7.3f vs |%6.3f|, knee %7.3f vs |%6.3f| N*m\n", leg + 1,
                      s->peg[leg] >= 0 ? "on a peg" : "free", torque[0][2 * leg],
                      qs.torque[leg][0], torque[0][2 * leg + 1], qs.torque[leg][1]);
    print_message("  equilibrium gap %.4f N*m (%.2f %% of the peak) with squeeze%s %+.2f %+.2f "
                  "%+.2f N off the solver's\n",
                  gap, 100 * gap / qs.peak_torque, nz > 1 ? "s" : "", z[0], nz > 1 ? z[1] : 0.0,
                  nz > 2 ? z[2] : 0.0);
    assert_int_equal(held[0], 1);
    assert_true(gap <= TOL * qs.peak_torque);
    assert_true(peak >= (1 - TOL) * qs.peak_torque);
}

static void test_held_stances(void **state)
{
    (void)state;
    world *W = world_open();
    /* Legs 1 and 2 on pegs 7 and 8, level with each other, the body centred
     * under them, leg 3 free: symmetric but for the stowed leg 3. */
    check_hold(W, "symmetric two-leg stance", stance(W, 0, 7, 0, (const int[3]){7, 8, 0}));
    check_hold(W, "the ladder's start (three legs)", stance(W, 0, 7, 0, (const int[3]){7, 8, 2}));
    check_hold(W, "legs 1 and 3 (asymmetric)", stance(W, 0, 7, 0, (const int[3]){7, 0, 2}));
    check_hold(W, "rotated 15 deg, three legs", stance(W, 0, 8, 15, (const int[3]){7, 8, 2}));
    check_hold(W, "legs 2 and 3 (asymmetric)", stance(W, 1, 6, 0, (const int[3]){0, 8, 2}));
    world_close(W);
}

/* Replay a sequence of hand-built states; returns held[] of the last. */
static int replay_held(world *W, const libra_state *s, size_t n, int *held)
{
    const void *states[8];
    double torque[8][NJ];
    assert_true(n <= 8);
    for (size_t i = 0; i < n; i++)
        states[i] = &s[i];
    am_error err = {0};
    am_status st = libra_dynamic_replay_joints(&W->w, states, n, torque, held, &err);
    if (st != AM_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(st, AM_OK);
    return held[n - 1];
}

/* A fall reads as not held: a state on one peg, and a peg-to-peg swing
 * that leaves one leg holding while it swings (the module lets go first),
 * though the state it ends in holds. */
static void test_falls(void **state)
{
    (void)state;
    world *W = world_open();
    int held[8];
    libra_state one[2] = {stance(W, 0, 7, 0, (const int[3]){7, 8, 2}),
                          stance(W, 0, 7, 0, (const int[3]){7, 0, 0})};
    assert_int_equal(replay_held(W, one, 2, held), 0);
    assert_int_equal(held[0], 1);

    /* Leg 2 moves from peg 8 to peg 6. */
    libra_state two[2] = {stance(W, 0, 6, 0, (const int[3]){7, 8, 0}),
                          stance(W, 0, 6, 0, (const int[3]){7, 6, 0})};
    assert_int_equal(replay_held(W, &two[1], 1, held), 1);
    assert_int_equal(replay_held(W, two, 2, held), 0);
    assert_int_equal(held[0], 1);
    /* With leg 3 on peg 2 the same swing is held. */
    libra_state three[2] = {stance(W, 0, 6, 0, (const int[3]){7, 8, 2}),
                            stance(W, 0, 6, 0, (const int[3]){7, 6, 2})};
    assert_int_equal(replay_held(W, three, 2, held), 1);
    assert_int_equal(held[0], 1);
    world_close(W);
}

static void test_errors(void **state)
{
    (void)state;
    world *W = world_open();
    double torque[2][NJ];
    int held[2];
    am_error err = {0};
    assert_int_equal(libra_dynamic_replay_joints(&W->w, NULL, 0, torque, held, &err), AM_OK);
    libra_state s[2] = {stance(W, 0, 7, 0, (const int[3]){7, 8, 2}),
                        stance(W, 0, 7, 0, (const int[3]){7, 8, 2})};
    s[1].q[1][0] = NAN;
    const void *states[2] = {&s[0], &s[1]};
    assert_int_not_equal(libra_dynamic_replay_joints(&W->w, states, 2, torque, held, &err),
                         AM_OK);
    print_message("error: %s\n", err.msg);
    assert_true(strncmp(err.msg, "state 1: ", 9) == 0);
    assert_int_equal(err.code, AM_ERR_INPUT);
    s[0].body.x = NAN;
    assert_int_equal(libra_dynamic_replay(&W->w, states, 2, torque[0], held, &err), AM_ERR_INPUT);
    assert_true(strncmp(err.msg, "state 0: ", 9) == 0);
    world_close(W);
}

/* The module ids of the plan fixture's `modules: [...]` line. */
static size_t plan_ids(char ids[][AM_MODULE_ID_MAX], size_t cap)
{
    FILE *f = fopen(AM_SRC_DIR "/" PLAN, "r");
    assert_non_null(f);
    char line[4096];
    size_t n = 0;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "modules: [", 10) == 0)
            for (char *p = strchr(line, '"'); p && n < cap; p = strchr(p, '"')) {
                char *e = strchr(p + 1, '"');
                assert_non_null(e);
                snprintf(ids[n++], AM_MODULE_ID_MAX, "%.*s", (int)(e - p - 1), p + 1);
                p = e + 1;
            }
    fclose(f);
    return n;
}

#define LADDER_STEPS 20

/* The first 20 modules of the ladder's shortest plan, through the robot's
 * own dynamic_replay: every state held, no peak below the quasi-static
 * one, and every state's torques an equilibrium of the model. */
static void test_ladder_plan_held(void **state)
{
    (void)state;
    world *W = world_open();
    char ids[64][AM_MODULE_ID_MAX];
    assert_int_equal(plan_ids(ids, 64), 46);
    const am_robot_def *d = W->s.robot_def;
    assert_non_null(d->dynamic_replay);
    size_t size = d->state_size(W->s.robot);
    assert_int_equal(size, sizeof(libra_state));
    libra_state s[LADDER_STEPS + 1];
    double qs[LADDER_STEPS + 1];
    am_error err = {0};
    assert_int_equal(d->start_state(W->s.robot, &s[0], &err), AM_OK);
    am_state_desc desc;
    d->describe(W->s.robot, &s[0], &desc);
    qs[0] = desc.peak_torque;
    for (size_t i = 0; i < LADDER_STEPS; i++) {
        size_t m = 0;
        while (m < W->s.n_modules && strcmp(W->s.modules[m].id, ids[i]) != 0)
            m++;
        assert_true(m < W->s.n_modules);
        am_step step;
        assert_int_equal(d->apply(W->s.robot, &s[i], m, &s[i + 1], &step), AM_OK);
        assert_true(step.ok);
        qs[i + 1] = step.peak_torque;
    }
    /* The robot keeps its states in the start frame (libra_state.h); the
     * hand-built world is in the task's frame: the same states moved there. */
    libra_state sw[LADDER_STEPS + 1];
    const void *states[LADDER_STEPS + 1], *states_w[LADDER_STEPS + 1];
    const double origin[2] = {desc.body.x - s[0].body.x, desc.body.y - s[0].body.y};
    assert_true(fabs(origin[1] - 7 * IN) < 1e-12);
    for (size_t i = 0; i <= LADDER_STEPS; i++) {
        states[i] = &s[i];
        sw[i] = s[i];
        sw[i].body.x += origin[0];
        sw[i].body.y += origin[1];
        states_w[i] = &sw[i];
    }
    double peak[LADDER_STEPS + 1], torque[LADDER_STEPS + 1][NJ];
    int held[LADDER_STEPS + 1], held_j[LADDER_STEPS + 1];
    assert_int_equal(d->dynamic_replay(W->s.robot, states, LADDER_STEPS + 1, peak, held, &err),
                     AM_OK);
    /* The same replay through the per-joint entry, for the equilibrium check. */
    assert_int_equal(
        libra_dynamic_replay_joints(&W->w, states_w, LADDER_STEPS + 1, torque, held_j, &err),
        AM_OK);
    for (size_t i = 0; i <= LADDER_STEPS; i++) {
        double z[3], pj = 0;
        int nz;
        for (int j = 0; j < NJ; j++)
            pj = fmax(pj, torque[i][j]);
        double gap = equilibrium_gap(W, &sw[i], torque[i], z, &nz);
        print_message("step %2zu %-5s quasi-static %.3f dynamic %.3f N*m (%+6.1f %%) held %d, "
                      "equilibrium gap %.2f %%\n",
                      i, i ? ids[i - 1] : "start", qs[i], peak[i], 100 * (peak[i] - qs[i]) / qs[i],
                      held[i], 100 * gap / qs[i]);
        assert_int_equal(held[i], 1);
        assert_true(peak[i] >= (1 - TOL) * qs[i]);
        /* The hand-built world is the robot's (float32 Box2D on models read
         * two ways: the same to about 1e-5). */
        assert_true(fabs(pj - peak[i]) <= 1e-3 * peak[i]);
        assert_int_equal(held_j[i], held[i]);
        assert_true(gap <= TOL * qs[i]);
    }
    world_close(W);
}

/* amplan --replay --dynamic end to end: exit 0 and the table. */
static void test_command(void **state)
{
    (void)state;
    char out[256];
    snprintf(out, sizeof out, "%s/amplan_test_%ld_dyn.plan.yaml", P_tmpdir, (long)getpid());
    const char *argv[] = {am_test_amplan(), "-t", LADDER, "--replay", PLAN, "--dynamic",
                          "--out", out, NULL};
    static am_test_result r;
    assert_int_equal(am_test_run(argv, NULL, &r), 0);
    if (r.status != 0)
        print_error("%s\n", r.err);
    assert_int_equal(r.status, 0);
    const char *t = strstr(
        r.out, "\ndynamic replay (box2d): peak joint torque per state, quasi-static vs dynamic\n"
               " step  module  quasi-static   dynamic      difference  held\n");
    assert_non_null(t);
    size_t rows = 0;
    for (const char *p = strchr(t + 1, '\n') + 1; (p = strchr(p, '\n')) && p[1] == ' '; p++)
        rows++;
    assert_int_equal(rows, 47); /* states 0..46 */
    assert_non_null(strstr(t, "\n    0  start "));
    assert_non_null(strstr(t, "\n   46  003  "));
    const char *sum = strstr(t, "\ndynamic replay: 47 states, largest difference +");
    assert_non_null(sum);
    assert_non_null(strstr(sum, " %, 0 states not held\n"));
    const char *end = strchr(sum + 1, '\n');
    print_message("%.*s\n", (int)(end - sum - 1), sum + 1);
    assert_int_equal(unlink(out), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_held_stances),
        cmocka_unit_test(test_falls),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_ladder_plan_held),
        cmocka_unit_test(test_command),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
