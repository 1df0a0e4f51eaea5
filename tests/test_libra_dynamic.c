/* LIBRA's dynamic replay (robots/libra/libra_dynamic.c) on the real box2d
 * plugin. Feedforward (the default): held stances measure the planned
 * squeeze, every joint within 5 % of the statics; the default plan and the
 * bfs plans of both ladders hold every state with peaks within 5 %; a
 * statically feasible but dynamically marginal plan is caught, with its
 * reason. Velocity motors (the first round's): held stances measure an
 * equilibrium of the quasi-static model whose squeeze is Box2D's, so the
 * peak is only a bound; the mode is the one a 1.0 simulation gives. Both:
 * a fall reads as not held, also mid-module; `amplan --replay --dynamic`
 * prints the table with the reasons. */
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

#include "plan_file.h"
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
/* The hand-built worlds are the reconstruction's (libra_fixture.h's round
 * numbers) on its ladder, with its shortest ladder plan (bfs). */
#define LADDER_R "tasks/reconstruction/ladder.yaml"
#define PLAN_R "tests/fixtures/plans/reconstruction/ladder_bfs.plan.yaml"
/* The default model's: the ladder's shortest plan, the default plan
 * (`amplan -t modified_ladder.yaml`, seed 1, as planned on this branch) and
 * the shortest plan of the modified ladder (bfs). */
#define LADDER "tasks/ladder.yaml"
#define PLAN "tests/fixtures/plans/ladder_bfs.plan.yaml"
#define MODIFIED "tasks/modified_ladder.yaml"
#define DEFAULT_PLAN "tests/fixtures/plans/modified_ladder_ga1.plan.yaml"
#define MODIFIED_BFS "tests/fixtures/plans/modified_ladder_bfs.plan.yaml"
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

/* The world with controller c, the actuators' limit lowered to limit (N*m,
 * 0: the model's) and the motions' pace rate (rad/s, 0: the default). */
static world *world_open_with(libra_dyn_controller c, double limit, double rate)
{
    world *W = calloc(1, sizeof *W);
    assert_non_null(W);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = LADDER_R;
    o.quiet = 1;
    o.params[o.n_params++] = "libra.model=reconstruction";
    am_error err = {0};
    am_status st = am_session_open(&W->s, &o, &err);
    if (st != AM_OK) {
        char line[2048];
        print_error("%s\n", am_error_format(&err, line, sizeof line));
    }
    assert_int_equal(st, AM_OK);
    build_model(&W->model);
    for (int j = 0; limit > 0 && j < LIBRA_N_JOINTS; j++)
        W->model.actuator[j].torque_limit = limit;
    /* tasks/reconstruction/ladder.yaml: peg 2r+1 at (-10, 6r) in, peg 2r+2 at (10, 6r) in. */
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
    W->w = (libra_dynamic_world){&W->model, &W->task, sim, W->sim_inst, c, rate};
    return W;
}

static world *world_open(libra_dyn_controller c) { return world_open_with(c, 0, 0); }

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
 * equilibria, every joint having the same limit), within TOL. With
 * feedforward, also the planned squeeze: every joint's torque within TOL
 * (of the peak) of the statics', so the peak within TOL too. Reports the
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
    if (W->w.controller != LIBRA_DYN_FEEDFORWARD)
        return;
    for (int j = 0; j < NJ; j++)
        assert_true(fabs(torque[0][j] - fabs(qs.torque[j / 2][j % 2])) <= TOL * qs.peak_torque);
    assert_true(peak <= (1 + TOL) * qs.peak_torque);
}

static void held_stances(libra_dyn_controller c)
{
    world *W = world_open(c);
    /* Legs 1 and 2 on pegs 7 and 8, level with each other, the body centred
     * under them, leg 3 free: symmetric but for the stowed leg 3. */
    check_hold(W, "symmetric two-leg stance", stance(W, 0, 7, 0, (const int[3]){7, 8, 0}));
    check_hold(W, "the ladder's start (three legs)", stance(W, 0, 7, 0, (const int[3]){7, 8, 2}));
    check_hold(W, "legs 1 and 3 (asymmetric)", stance(W, 0, 7, 0, (const int[3]){7, 0, 2}));
    check_hold(W, "rotated 15 deg, three legs", stance(W, 0, 8, 15, (const int[3]){7, 8, 2}));
    check_hold(W, "legs 2 and 3 (asymmetric)", stance(W, 1, 6, 0, (const int[3]){0, 8, 2}));
    world_close(W);
}

static void test_held_stances(void **state)
{
    (void)state;
    held_stances(LIBRA_DYN_FEEDFORWARD);
}

static void test_held_stances_velocity(void **state)
{
    (void)state;
    held_stances(LIBRA_DYN_VELOCITY);
}

/* The torque drive applies the squeeze it is given: the symmetric two-leg
 * stance held with the statics' torques plus a squeeze of z N between the
 * feet (an equilibrium too) measures those torques, every joint within TOL
 * of the commanded peak. (A compliant PD alone, started at the plan's
 * poses, happens to pick nearly the statics' squeeze on such a stance; it
 * cannot pick this one.) */
static void test_commanded_squeeze(void **state)
{
    (void)state;
    world *W = world_open(LIBRA_DYN_FEEDFORWARD);
    libra_state s = stance(W, 0, 7, 0, (const int[3]){7, 8, 0});
    libra_stance st = libra_stance_of(&s);
    libra_statics qs = quasi_static(W, &s);
    libra_leg_points pa, pb;
    libra_fk(&W->model, 0, &st.body, st.q[0][0], st.q[0][1], &pa);
    libra_fk(&W->model, 1, &st.body, st.q[1][0], st.q[1][1], &pb);
    double u[2] = {pb.foot[0] - pa.foot[0], pb.foot[1] - pa.foot[1]}, len = hypot(u[0], u[1]);
    am_pose poses[LIBRA_N_BODIES];
    libra_geometry_poses(&W->model, &s.body, s.q, poses);
    am_sim_grasp g[2];
    for (int leg = 0; leg < 2; leg++) {
        g[leg].body = LIBRA_LINK_ITEM(leg, 1);
        g[leg].local[0] = W->model.link_length[1];
        g[leg].local[1] = 0;
        g[leg].at[0] = W->task.peg[s.peg[leg]].at[0];
        g[leg].at[1] = W->task.peg[s.peg[leg]].at[1];
    }
    const am_sim_def *sim = W->w.sim;
    for (double z = 0; z <= 10; z += 5) { /* N, pulling the feet together */
        double f[6], t[LIBRA_N_LEGS][LIBRA_N_JOINTS], ff[NJ], meas[NJ], peak = 0;
        memcpy(f, &qs.force[0][0], sizeof f);
        f[0] += z * u[0] / len, f[1] += z * u[1] / len;
        f[2] -= z * u[0] / len, f[3] -= z * u[1] / len;
        libra_statics_torques(&W->model, &st, f, t);
        memcpy(ff, &t[0][0], sizeof ff);
        for (int j = 0; j < NJ; j++)
            peak = fmax(peak, fabs(ff[j]));
        void *rp = NULL;
        am_error err = {0};
        assert_int_equal(sim->replay_begin(W->sim_inst, poses, g, 2, &rp, &err), AM_OK);
        am_sim_drive in = {&s.q[0][0], ff, ff, 0.1, -1};
        am_sim_drive_out out;
        memset(&out, 0, sizeof out);
        out.torque = meas;
        assert_int_equal(am_sim_drive_ff_of(sim)(rp, &in, &out, &err), AM_OK);
        sim->replay_end(rp);
        double worst = 0;
        for (int j = 0; j < NJ; j++)
            worst = fmax(worst, fabs(meas[j] - fabs(ff[j])));
        print_message("squeeze %+.0f N: commanded peak %.3f N*m (statics' %.3f), largest joint "
                      "difference %.4f N*m, fails %u\n",
                      z, peak, qs.peak_torque, worst, out.fails);
        assert_int_equal(out.fails, 0);
        assert_true(worst <= TOL * peak);
    }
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
static void falls(libra_dyn_controller c)
{
    world *W = world_open(c);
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

static void test_falls(void **state)
{
    (void)state;
    falls(LIBRA_DYN_FEEDFORWARD);
    falls(LIBRA_DYN_VELOCITY);
}

static void test_errors(void **state)
{
    (void)state;
    world *W = world_open(LIBRA_DYN_FEEDFORWARD);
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

/* A plan file's states on ses's robot: the start and the state after each
 * module (all feasible), with their quasi-static peaks; *n states. */
static libra_state *plan_states(am_session *ses, const char *plan, double **qs, size_t *n)
{
    am_plan_in in = {0};
    am_error err = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", AM_SRC_DIR, plan);
    assert_int_equal(am_plan_read(path, ses, &in, &err), AM_OK);
    const am_robot_def *d = ses->robot_def;
    assert_int_equal(d->state_size(ses->robot), sizeof(libra_state));
    libra_state *s = calloc(in.n + 1, sizeof *s);
    *qs = calloc(in.n + 1, sizeof **qs);
    assert_true(s && *qs);
    assert_int_equal(d->start_state(ses->robot, &s[0], &err), AM_OK);
    am_state_desc desc;
    d->describe(ses->robot, &s[0], &desc);
    (*qs)[0] = desc.peak_torque;
    for (size_t i = 0; i < in.n; i++) {
        am_step step;
        assert_int_equal(d->apply(ses->robot, &s[i], in.module[i], &s[i + 1], &step), AM_OK);
        assert_true(step.ok);
        (*qs)[i + 1] = step.peak_torque;
    }
    *n = in.n + 1;
    am_plan_in_free(&in);
    return s;
}

/* The robot keeps its states in the start frame (libra_state.h); a
 * hand-built world is in the task's frame: the same states moved there. */
static void to_task_frame(am_session *ses, libra_state *s, size_t n)
{
    am_state_desc desc;
    ses->robot_def->describe(ses->robot, &s[0], &desc);
    const double origin[2] = {desc.body.x - s[0].body.x, desc.body.y - s[0].body.y};
    for (size_t i = 0; i < n; i++) {
        s[i].body.x += origin[0];
        s[i].body.y += origin[1];
    }
}

#define LADDER_STEPS 20

/* Velocity motors, the first 20 modules of the ladder's shortest plan: the
 * first round's verdict (every state held, no peak below the quasi-static
 * one, every state's torques an equilibrium of the model), and the same
 * numbers as a simulation without replay_drive_ff (ABI < 1.4) gives, which
 * only has the velocity motors. */
static void test_ladder_plan_velocity(void **state)
{
    (void)state;
    world *W = world_open(LIBRA_DYN_VELOCITY);
    double *qs;
    size_t n;
    libra_state *s = plan_states(&W->s, PLAN_R, &qs, &n);
    assert_int_equal(n, 47);
    to_task_frame(&W->s, s, n);
    n = LADDER_STEPS + 1;
    const void *states[LADDER_STEPS + 1];
    for (size_t i = 0; i < n; i++)
        states[i] = &s[i];
    double torque[LADDER_STEPS + 1][NJ], torque_old[LADDER_STEPS + 1][NJ];
    int held[LADDER_STEPS + 1], held_old[LADDER_STEPS + 1];
    am_error err = {0};
    assert_int_equal(libra_dynamic_replay_joints(&W->w, states, n, torque, held, &err), AM_OK);
    /* The descriptor as a 1.2 plugin's: it ends before replay_drive_ff. */
    am_sim_def old = *W->w.sim;
    old.header.size = (uint32_t)offsetof(am_sim_def, replay_drive_ff);
    assert_null(am_sim_drive_ff_of(&old));
    libra_dynamic_world wo = W->w;
    wo.sim = &old;
    assert_int_equal(libra_dynamic_replay_joints(&wo, states, n, torque_old, held_old, &err),
                     AM_OK);
    /* ... on which the feedforward controller is refused, with the fix. */
    wo.controller = LIBRA_DYN_FEEDFORWARD;
    assert_int_equal(libra_dynamic_replay_joints(&wo, states, n, torque_old, held_old, &err),
                     AM_ERR_PLUGIN);
    print_message("1.2 simulation, feedforward: %s\n", err.msg);
    assert_non_null(strstr(err.msg, "libra.feedforward=0"));
    wo.controller = LIBRA_DYN_VELOCITY;
    assert_int_equal(libra_dynamic_replay_joints(&wo, states, n, torque_old, held_old, &err),
                     AM_OK);
    for (size_t i = 0; i < n; i++) {
        double z[3], peak = 0;
        int nz;
        for (int j = 0; j < NJ; j++) {
            peak = fmax(peak, torque[i][j]);
            assert_true(torque[i][j] == torque_old[i][j]);
        }
        assert_int_equal(held[i], held_old[i]);
        double gap = equilibrium_gap(W, &s[i], torque[i], z, &nz);
        print_message("step %2zu quasi-static %.3f velocity motors %.3f N*m (%+6.1f %%) held %d, "
                      "equilibrium gap %.2f %%\n",
                      i, qs[i], peak, 100 * (peak - qs[i]) / qs[i], held[i], 100 * gap / qs[i]);
        assert_int_equal(held[i], 1);
        assert_true(peak >= (1 - TOL) * qs[i]);
        assert_true(gap <= TOL * qs[i]);
    }
    free(s);
    free(qs);
    world_close(W);
}

/* Feedforward, through the robot's own dynamic_replay_detail: every state
 * of task's plan held, its peak within TOL of the quasi-static one. */
static void plan_held(const char *task, const char *plan)
{
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    am_session ses;
    am_error err = {0};
    assert_int_equal(am_session_open(&ses, &o, &err), AM_OK);
    double *qs;
    size_t n;
    libra_state *s = plan_states(&ses, plan, &qs, &n);
    const void **states = calloc(n, sizeof *states);
    am_dynamic_state *out = calloc(n, sizeof *out);
    assert_true(states && out);
    for (size_t i = 0; i < n; i++)
        states[i] = &s[i];
    const am_robot_def *d = ses.robot_def;
    assert_non_null(d->dynamic_replay_detail);
    assert_int_equal(d->dynamic_replay_detail(ses.robot, states, n, out, &err), AM_OK);
    double worst = 0, worst_angle = 0;
    size_t lost = 0, at = 0;
    for (size_t i = 0; i < n; i++) {
        double diff = (out[i].peak - qs[i]) / qs[i];
        if (fabs(diff) > fabs(worst)) {
            worst = diff;
            at = i;
        }
        worst_angle = fmax(worst_angle, out[i].angle_error);
        lost += !out[i].held;
        if (!out[i].held || fabs(diff) > TOL)
            print_error("%s step %zu: quasi-static %.3f dynamic %.3f N*m, held %d (fails %u)\n",
                        plan, i, qs[i], out[i].peak, out[i].held, out[i].fails);
    }
    print_message("%s: %zu states, %zu not held, largest difference %+.2f %% (step %zu), largest "
                  "angle error %.2f deg\n",
                  plan, n, lost, 100 * worst, at, worst_angle / DEG);
    assert_int_equal(lost, 0);
    assert_true(fabs(worst) <= TOL);
    free(states);
    free(out);
    free(s);
    free(qs);
    am_session_close(&ses);
}

static void test_default_plan_held(void **state)
{
    (void)state;
    plan_held(MODIFIED, DEFAULT_PLAN);
}

static void test_bfs_plans_held(void **state)
{
    (void)state;
    plan_held(LADDER, PLAN);
    plan_held(MODIFIED, MODIFIED_BFS);
}

/* Replay s[0..n) on W, the reasons into out. */
static void replay_detail(world *W, const libra_state *s, size_t n, am_dynamic_state *out)
{
    const void *states[8];
    assert_true(n <= 8);
    for (size_t i = 0; i < n; i++)
        states[i] = &s[i];
    am_error err = {0};
    assert_int_equal(libra_dynamic_replay_detail(&W->w, states, n, NULL, out, &err), AM_OK);
}

#define MARGIN 1.05 /* the actuators' limit, over the plan's largest quasi-static peak */
#define FAST 20.0   /* rad/s, the fast swing's pace (the default: LIBRA_DYN_RATE) */

/* A plan that is statically feasible but dynamically marginal: leg 3 lets go
 * of peg 2 and takes it again, the actuators limited to MARGIN times the
 * largest quasi-static peak along it (a stance near saturation), the leg
 * swung at FAST rad/s. Held at the default pace; the fast swing is not,
 * and the verdict says it saturated. */
static void test_marginal_plan(void **state)
{
    (void)state;
    world *W = world_open(LIBRA_DYN_FEEDFORWARD);
    libra_state s[3] = {stance(W, 0, 7, 0, (const int[3]){7, 8, 2}),
                        stance(W, 0, 7, 0, (const int[3]){7, 8, 0}),
                        stance(W, 0, 7, 0, (const int[3]){7, 8, 2})};
    /* The largest quasi-static peak along the plan: its states and the
     * swing between them (the body still, leg 3's joints moving linearly
     * between its angles, legs 1 and 2 on their pegs). */
    double peak = 0;
    for (int i = 0; i < 3; i++)
        peak = fmax(peak, quasi_static(W, &s[i]).peak_torque);
    for (int k = 0; k <= 64; k++) {
        libra_state mid = s[1];
        for (int j = 0; j < LIBRA_N_JOINTS; j++)
            mid.q[2][j] = s[0].q[2][j] + k / 64.0 * libra_wrap(s[1].q[2][j] - s[0].q[2][j]);
        peak = fmax(peak, quasi_static(W, &mid).peak_torque);
    }
    world_close(W);
    const double limit = MARGIN * peak;
    print_message("marginal plan: largest quasi-static peak along it %.3f N*m, actuators limited "
                  "to %.3f N*m\n",
                  peak, limit);
    am_dynamic_state out[3];
    for (int fast = 0; fast < 2; fast++) {
        W = world_open_with(LIBRA_DYN_FEEDFORWARD, limit, fast ? FAST : 0);
        for (int i = 0; i < 3; i++) /* statically feasible under the lowered limit */
            assert_true(quasi_static(W, &s[i]).peak_torque < limit);
        replay_detail(W, s, 3, out);
        size_t lost = 0;
        for (int i = 0; i < 3; i++) {
            print_message("  %s swing, state %d: dynamic peak %.3f N*m, held %d, fails %u, "
                          "saturated %.3f s, angle error %.2f deg\n",
                          fast ? "fast" : "default", i, out[i].peak, out[i].held, out[i].fails,
                          out[i].saturated_time, out[i].angle_error / DEG);
            lost += !out[i].held;
        }
        if (!fast) {
            assert_int_equal(lost, 0);
        } else {
            assert_int_equal(out[0].held, 1); /* the start is the same stance */
            assert_true(lost > 0);
            for (int i = 0; i < 3; i++)
                if (!out[i].held)
                    assert_true(out[i].fails & AM_SIM_FAIL_SATURATE);
        }
        world_close(W);
    }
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
               " step  module  quasi-static   dynamic      difference  held  why not\n");
    assert_non_null(t);
    size_t rows = 0;
    for (const char *p = strchr(t + 1, '\n') + 1; (p = strchr(p, '\n')) && p[1] == ' '; p++)
        rows++;
    assert_int_equal(rows, 42); /* states 0..41 */
    assert_non_null(strstr(t, "\n    0  start "));
    assert_non_null(strstr(t, "\n   41  002  "));
    const char *sum = strstr(t, "\ndynamic replay: 42 states, largest difference +");
    assert_non_null(sum);
    assert_non_null(strstr(sum, " %, 0 states not held\n"));
    const char *end = strchr(sum + 1, '\n');
    print_message("%.*s\n", (int)(end - sum - 1), sum + 1);
    /* The trace file records every state's dynamic figures. */
    FILE *tf = fopen(out, "r");
    assert_non_null(tf);
    char line[1024];
    size_t dyn = 0, held = 0;
    while (fgets(line, sizeof line, tf)) {
        dyn += strncmp(line, "  dynamic: {peak_torque: ", 25) == 0;
        held += strstr(line, "  dynamic: ") && strstr(line, ", held: true, why: [], ");
    }
    fclose(tf);
    assert_int_equal(dyn, 42);
    assert_int_equal(held, 42);
    assert_int_equal(unlink(out), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_held_stances),
        cmocka_unit_test(test_commanded_squeeze),
        cmocka_unit_test(test_falls),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_held_stances_velocity),
        cmocka_unit_test(test_ladder_plan_velocity),
        cmocka_unit_test(test_default_plan_held),
        cmocka_unit_test(test_bfs_plans_held),
        cmocka_unit_test(test_marginal_plan),
        cmocka_unit_test(test_command),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
