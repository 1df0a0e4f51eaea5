/* make bench (first part): LIBRA module applications per second on one core,
 * beside the cost of the bare work one application needs: the simulation's
 * overlap query and the statics solve. Prints a table; timing only, never a
 * test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../robots/libra/libra_geometry.h"
#include "../../robots/libra/libra_statics.h"
#include "support/rng.h"
#include "session.h"
#include "tree.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *task = argc > 1 ? argv[1] : "tasks/ladder.yaml";
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    am_session s;
    am_error err = {0};
    if (am_session_open(&s, &o, &err) != AM_OK) {
        char line[2048];
        fprintf(stderr, "bench: %s\n", am_error_format(&err, line, sizeof line));
        return 2;
    }
    const am_robot_def *d = s.robot_def;
    size_t size = d->state_size(s.robot);
    unsigned char *a = malloc(size), *b = malloc(size), *start = malloc(size);
    d->start_state(s.robot, start, &err);

    /* A random walk: apply random modules; a feasible one moves the walk,
     * an infeasible one is counted too (the planner pays for both). Every
     * 64 steps the walk restarts, so it stays near reachable states. */
    uint64_t rng = 1;
    const long n = 400000;
    long ok = 0;
    am_step step;
    memcpy(a, start, size);
    double t0 = now();
    for (long i = 0; i < n; i++) {
        if (i % 64 == 0)
            memcpy(a, start, size);
        d->apply(s.robot, a, splitmix64(&rng) % s.n_modules, b, &step);
        if (step.ok) {
            memcpy(a, b, size);
            ok++;
        }
    }
    double t_apply = (now() - t0) / (double)n;

    /* Feasible applications alone: these run every check (IK, interference,
     * statics), where most random ones stop at the first. */
    enum { NF = 20000 };
    unsigned char *fs = malloc(NF * size);
    size_t *fm = malloc(NF * sizeof *fm), nf = 0;
    memcpy(a, start, size);
    for (long i = 0; nf < NF && i < 50 * (long)NF; i++) {
        if (i % 64 == 0)
            memcpy(a, start, size);
        size_t mod = splitmix64(&rng) % s.n_modules;
        d->apply(s.robot, a, mod, b, &step);
        if (step.ok) {
            memcpy(fs + nf * size, a, size);
            fm[nf++] = mod;
            memcpy(a, b, size);
        }
    }
    t0 = now();
    const int reps = 20;
    for (int r = 0; r < reps; r++)
        for (size_t i = 0; i < nf; i++)
            d->apply(s.robot, fs + i * size, fm[i], b, &step);
    double t_feasible = (now() - t0) / (double)(reps * (long)nf);
    free(fs);
    free(fm);

    /* The bare statics solve and overlap query, on the start stance. */
    libra_model m;
    const am_tree *t = am_tree_reader();
    const am_node *root;
    if (t->load(AM_SRC_DIR "/robots/libra/libra.yaml", &root, &err) != AM_OK ||
        libra_model_load(t, root, &m, &err) != AM_OK)
        return 3;
    t->release(root);
    libra_stance st;
    memset(&st, 0, sizeof st);
    am_state_desc desc;
    d->describe(s.robot, start, &desc);
    st.body = desc.body;
    for (int leg = 0; leg < 3; leg++) {
        st.q[leg][0] = desc.limb[leg].q[0];
        st.q[leg][1] = desc.limb[leg].q[1];
        st.grasp[leg] = desc.limb[leg].contact >= 0;
    }
    libra_statics out;
    const long ns = 400000;
    t0 = now();
    for (long i = 0; i < ns; i++) {
        st.body.x = desc.body.x + 1e-9 * (double)(i & 7);
        libra_statics_solve(&m, &st, &out);
    }
    double t_statics = (now() - t0) / (double)ns;

    libra_task lt;
    memset(&lt, 0, sizeof lt);
    if (libra_task_read(t, &s.task->view, &lt, &err) != AM_OK)
        return 3;
    libra_geometry g;
    libra_geometry_init(&g, &m, &lt);
    void *sim;
    if (s.sim_api.def->create(NULL, NULL, &g.model, &sim, &err) != AM_OK)
        return 3;
    am_pose poses[LIBRA_N_BODIES];
    libra_geometry_poses(&m, &st.body, st.q, poses);
    am_sim_pair hit[64];
    size_t n_hit;
    t0 = now();
    for (long i = 0; i < ns; i++) {
        poses[0].x = desc.body.x + 1e-9 * (double)(i & 7);
        s.sim_api.def->overlaps(sim, poses, NULL, 0, hit, 64, &n_hit);
    }
    double t_overlap = (now() - t0) / (double)ns;
    s.sim_api.def->destroy(sim);

    printf("LIBRA on %s, one core (%ld random module applications, %.0f%% feasible)\n", task, n,
           100.0 * (double)ok / (double)n);
    printf("  %-44s %10.0f /s  %8.3f us\n", "module applications", 1 / t_apply, 1e6 * t_apply);
    printf("  %-44s %10.0f /s  %8.3f us\n", "feasible module applications (every check)",
           1 / t_feasible, 1e6 * t_feasible);
    printf("  %-44s %10.0f /s  %8.3f us\n", "bare statics solve (start stance)", 1 / t_statics,
           1e6 * t_statics);
    printf("  %-44s %10.0f /s  %8.3f us\n", "bare Box2D overlap query (7 bodies + pegs)",
           1 / t_overlap, 1e6 * t_overlap);
    printf("  a feasible application costs %.2f x (one statics solve + one overlap query)\n",
           t_feasible / (t_statics + t_overlap));
    free(a);
    free(b);
    free(start);
    am_session_close(&s);
    return 0;
}
