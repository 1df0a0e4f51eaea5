/* make bench, item 1: LIBRA module applications per second on one core,
 * beside the cost of the bare work those applications make: the Box2D
 * interference queries and the statics solves, counted per application and
 * timed alone on the same states. Median and spread over repeats. Prints a
 * table; with a second argument writes the figures as JSON. Timing only,
 * never a test.
 *
 *   bench_libra [TASK [JSON]]      (default tasks/modified_ladder.yaml)
 *
 * BENCH_REPEATS (environment, 1..25, default 5) sets the repeats: 1 under a
 * profiler such as callgrind.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../robots/libra/libra_geometry.h"
#include "../../robots/libra/libra_statics.h"
#include "bench/bench_stats.h"
#include "bench/sim_count.h"
#include "session.h"
#include "support/rng.h"
#include "tree.h"

#define MAX_REPEATS 25 /* BENCH_REPEATS may ask for up to this many; default 5 */
#define N_RANDOM 200000L /* random applications a repeat */
#define NF 20000         /* feasible applications collected */
#define FEASIBLE_REPS 5  /* passes over them a repeat */

/* A feasible application: the state it starts from, its module, and what
 * the bare checks of its result need. */
typedef struct feasible_set {
    size_t n, size;
    unsigned char *from; /* n states */
    size_t *module;
    libra_stance *stance;                 /* of each result state */
    am_pose (*poses)[LIBRA_N_BODIES];     /* of each result state */
    double statics_per_app;               /* mean statics solves an application makes */
    uint64_t digest;                      /* of every try's outcome (see collect) */
} feasible_set;

/* FNV-1a over n bytes, continuing from h. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 0x100000001b3ull;
    return h;
}

/* A try's whole outcome: feasible or not, the reason, the step's figures
 * and the next state, bit for bit. */
static uint64_t digest_step(uint64_t h, const am_step *st, const void *next, size_t size)
{
    h = fnv(h, &st->ok, sizeof st->ok);
    h = fnv(h, st->reason, strlen(st->reason));
    h = fnv(h, &st->peak_torque, sizeof st->peak_torque);
    h = fnv(h, &st->torque_ratio, sizeof st->torque_ratio);
    h = fnv(h, &st->power, sizeof st->power);
    h = fnv(h, &st->stability, sizeof st->stability);
    return fnv(h, next, size);
}

static void stance_of_desc(const am_state_desc *d, libra_stance *st)
{
    memset(st, 0, sizeof *st);
    st->body = d->body;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        st->q[leg][0] = d->limb[leg].q[0];
        st->q[leg][1] = d->limb[leg].q[1];
        st->grasp[leg] = d->limb[leg].contact >= 0;
    }
}

/* Random walks from the start; every feasible application is kept, and
 * every try (feasible or not) enters fs->digest, so two builds can be shown
 * to give the same results bit for bit. The walk
 * restarts every 64 steps, so it stays near reachable states. A regrasp (a
 * leg moving from one peg to another) solves the statics twice, once with the
 * leg let go (libra_plugin.c, do_grab); every other feasible application
 * once, for its result. */
static void collect(am_session *s, const libra_model *m, uint64_t *rng, feasible_set *fs)
{
    const am_robot_def *d = s->robot_def;
    size_t size = d->state_size(s->robot);
    unsigned char *a = malloc(size), *b = malloc(size);
    am_error err;
    d->start_state(s->robot, a, &err);
    unsigned char *start = malloc(size);
    memcpy(start, a, size);
    fs->size = size;
    fs->from = malloc(NF * size);
    fs->module = malloc(NF * sizeof *fs->module);
    fs->stance = malloc(NF * sizeof *fs->stance);
    fs->poses = malloc(NF * sizeof *fs->poses);
    fs->n = 0;
    size_t solves = 0;
    am_step step;
    fs->digest = 0xcbf29ce484222325ull;
    for (long i = 0; fs->n < NF && i < 50L * NF; i++) {
        if (i % 64 == 0)
            memcpy(a, start, size);
        size_t mod = splitmix64(rng) % s->n_modules;
        d->apply(s->robot, a, mod, b, &step);
        fs->digest = digest_step(fs->digest, &step, b, size);
        if (!step.ok)
            continue;
        am_state_desc before, after;
        d->describe(s->robot, a, &before);
        d->describe(s->robot, b, &after);
        solves++;
        for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
            if (before.limb[leg].contact >= 0 && after.limb[leg].contact >= 0 &&
                before.limb[leg].contact != after.limb[leg].contact)
                solves++;
        memcpy(fs->from + fs->n * size, a, size);
        fs->module[fs->n] = mod;
        stance_of_desc(&after, &fs->stance[fs->n]);
        libra_geometry_poses(m, &after.body, fs->stance[fs->n].q, fs->poses[fs->n]);
        fs->n++;
        memcpy(a, b, size);
    }
    fs->statics_per_app = fs->n ? (double)solves / (double)fs->n : 0;
    free(a);
    free(b);
    free(start);
}

/* Every feasible application once: the loop the "feasible" figure times,
 * apart so that a profiler can count it alone (callgrind
 * --toggle-collect=feasible_pass). */
typedef am_status (*apply_fn)(void *, const void *, size_t, void *, am_step *);

/* The application a search makes: apply_quiet (robot ABI 1.6, no reason
 * text) where the robot has it, as core/src/search.c does. */
static apply_fn search_apply(const am_robot_def *d)
{
    if (d->header.size >= offsetof(am_robot_def, apply_quiet) + sizeof d->apply_quiet &&
        d->apply_quiet)
        return d->apply_quiet;
    return d->apply;
}

__attribute__((noinline)) static void feasible_pass(am_session *s, const feasible_set *fs,
                                                    unsigned char *b)
{
    const apply_fn apply = search_apply(s->robot_def);
    am_step step;
    for (size_t i = 0; i < fs->n; i++)
        apply(s->robot, fs->from + i * fs->size, fs->module[i], b, &step);
}

static void line(const char *what, bench_spread rate)
{
    printf("  %-50s %10.0f /s  %8.3f us  (%.0f..%.0f /s)\n", what, rate.median,
           1e6 / rate.median, rate.min, rate.max);
}

int main(int argc, char **argv)
{
    const char *task = argc > 1 ? argv[1] : "tasks/modified_ladder.yaml";
    const char *json = argc > 2 ? argv[2] : NULL;
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    am_session s;
    am_error err = {0};
    if (am_session_open(&s, &o, &err) != AM_OK) {
        char buf[2048];
        fprintf(stderr, "bench: %s\n", am_error_format(&err, buf, sizeof buf));
        return 2;
    }
    const am_robot_def *d = s.robot_def;
    size_t size = d->state_size(s.robot);
    unsigned char *a = malloc(size), *b = malloc(size), *start = malloc(size);
    d->start_state(s.robot, start, &err);

    libra_model m;
    const am_tree *t = am_tree_reader();
    const am_node *root;
    /* The default model's file: the session above loaded the same. */
    if (t->load(AM_SRC_DIR "/robots/libra/models/premises.yaml", &root, &err) != AM_OK ||
        libra_model_load(t, root, &m, &err) != AM_OK)
        return 3;
    t->release(root);

    uint64_t rng = 1;
    feasible_set fs;
    collect(&s, &m, &rng, &fs);

    /* Interference queries per feasible application, counted by a robot
     * instance whose simulation calls go through a counter. */
    bench_counted cr;
    if (bench_counted_robot(&s, &cr, &err) != AM_OK)
        return 3;
    am_step step;
    for (size_t i = 0; i < fs.n; i++)
        d->apply(cr.robot, fs.from + i * size, fs.module[i], b, &step);
    double overlaps_per_app = (double)cr.counts.overlaps / (double)fs.n;
    bench_counted_free(&cr);

    libra_task lt;
    memset(&lt, 0, sizeof lt);
    if (libra_task_read(t, &s.task->view, &lt, &err) != AM_OK)
        return 3;
    libra_geometry g;
    libra_geometry_init(&g, &m, &lt);
    void *sim;
    if (s.sim_api.def->create(NULL, NULL, &g.model, &sim, &err) != AM_OK)
        return 3;

    const char *rep_env = getenv("BENCH_REPEATS");
    const int REPEATS = rep_env && atoi(rep_env) >= 1 && atoi(rep_env) <= MAX_REPEATS
                            ? atoi(rep_env)
                            : 5;
    double r_random[MAX_REPEATS], r_feasible[MAX_REPEATS], r_statics[MAX_REPEATS],
        r_overlap[MAX_REPEATS], ratio[MAX_REPEATS];
    long ok = 0;
    for (int rep = 0; rep < REPEATS; rep++) {
        /* Random modules: most fail at their first check (inverse
         * kinematics), as in a planner's random tries. */
        memcpy(a, start, size);
        ok = 0;
        double t0 = bench_now();
        for (long i = 0; i < N_RANDOM; i++) {
            if (i % 64 == 0)
                memcpy(a, start, size);
            search_apply(d)(s.robot, a, splitmix64(&rng) % s.n_modules, b, &step);
            if (step.ok) {
                memcpy(a, b, size);
                ok++;
            }
        }
        r_random[rep] = (double)N_RANDOM / (bench_now() - t0);

        /* Feasible ones run every check: IK, interference, statics. */
        t0 = bench_now();
        for (int k = 0; k < FEASIBLE_REPS; k++)
            feasible_pass(&s, &fs, b);
        double t_app = (bench_now() - t0) / (double)(FEASIBLE_REPS * fs.n);
        r_feasible[rep] = 1 / t_app;

        /* The bare work, on the same applications' result states. */
        libra_statics out;
        t0 = bench_now();
        for (int k = 0; k < FEASIBLE_REPS; k++)
            for (size_t i = 0; i < fs.n; i++)
                libra_statics_solve(&m, &fs.stance[i], &out);
        double t_statics = (bench_now() - t0) / (double)(FEASIBLE_REPS * fs.n);
        r_statics[rep] = 1 / t_statics;

        am_sim_pair hit[64];
        size_t n_hit;
        t0 = bench_now();
        for (int k = 0; k < FEASIBLE_REPS; k++)
            for (size_t i = 0; i < fs.n; i++)
                s.sim_api.def->overlaps(sim, fs.poses[i], NULL, 0, hit, 64, &n_hit);
        double t_overlap = (bench_now() - t0) / (double)(FEASIBLE_REPS * fs.n);
        r_overlap[rep] = 1 / t_overlap;
        ratio[rep] = t_app / (overlaps_per_app * t_overlap + fs.statics_per_app * t_statics);
    }
    s.sim_api.def->destroy(sim);

    bench_spread sr = bench_spread_of(r_random, (size_t)REPEATS), sf = bench_spread_of(r_feasible, (size_t)REPEATS),
                 ss = bench_spread_of(r_statics, (size_t)REPEATS), so = bench_spread_of(r_overlap, (size_t)REPEATS),
                 sq = bench_spread_of(ratio, (size_t)REPEATS);
    printf("LIBRA module applications on %s, one core, median of %d (min..max)\n", task,
           REPEATS);
    line("module applications (random modules)", sr);
    printf("  %-50s %9.1f %%\n", "  of which feasible", 100.0 * (double)ok / (double)N_RANDOM);
    line("feasible module applications (every check)", sf);
    line("bare statics solve (feasible results' stances)", ss);
    line("bare Box2D overlap query (same states)", so);
    printf("  a feasible application makes %.2f overlap queries and %.2f statics solves\n",
           overlaps_per_app, fs.statics_per_app);
    printf("  and costs %.2f x (min %.2f, max %.2f) that bare work\n", sq.median, sq.min, sq.max);
    printf("  outcome digest of the %zu feasible applications' walk: %016llx\n", fs.n,
           (unsigned long long)fs.digest);

    bench_json j;
    if (!bench_json_open(&j, json)) {
        fprintf(stderr, "bench: cannot write %s\n", json);
        return 2;
    }
    bench_json_str(&j, "task", task);
    bench_json_spread(&j, "applications_per_s", sr, "1/s");
    bench_json_num(&j, "random_feasible_share", (double)ok / (double)N_RANDOM);
    bench_json_spread(&j, "feasible_applications_per_s", sf, "1/s");
    bench_json_spread(&j, "statics_solves_per_s", ss, "1/s");
    bench_json_spread(&j, "overlap_queries_per_s", so, "1/s");
    bench_json_num(&j, "overlaps_per_feasible_application", overlaps_per_app);
    bench_json_num(&j, "statics_per_feasible_application", fs.statics_per_app);
    bench_json_spread(&j, "feasible_cost_over_bare_work", sq, "x");
    if (!bench_json_close(&j)) {
        fprintf(stderr, "bench: cannot write %s\n", json);
        return 2;
    }
    free(fs.from);
    free(fs.module);
    free(fs.stance);
    free(fs.poses);
    free(a);
    free(b);
    free(start);
    am_session_close(&s);
    return 0;
}
