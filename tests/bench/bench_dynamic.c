/* make bench, item 6: the dynamic replay's speed, in simulated seconds per
 * wall second. Replays a plan file's states (as `--replay PLAN --dynamic`
 * does) on a robot whose simulation calls go through a counter that sums the
 * simulated time. Median and spread over repeats. Prints a line; with a third
 * argument writes the figures as JSON. Timing only, never a test.
 *
 *   bench_dynamic TASK PLAN [JSON [PLUGIN.NAME=VALUE ...]]
 *
 * The settings after JSON are --param's (JSON "-": none written), e.g.
 * libra.feedforward=0 for the velocity motors, to profile each setting.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/bench_stats.h"
#include "bench/sim_count.h"
#include "plan_file.h"
#include "session.h"

#define REPEATS 3

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_dynamic TASK PLAN [JSON [PLUGIN.NAME=VALUE ...]]\n");
        return 2;
    }
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = argv[1];
    o.quiet = 1;
    for (int a = 4; a < argc && o.n_params < AM_CLI_MAX_PARAMS; a++)
        o.params[o.n_params++] = argv[a];
    am_session s;
    am_error err = {0};
    char buf[2048];
    am_plan_in plan = {0};
    if (am_session_open(&s, &o, &err) != AM_OK || am_plan_read(argv[2], &s, &plan, &err) != AM_OK) {
        fprintf(stderr, "bench: %s\n", am_error_format(&err, buf, sizeof buf));
        return 2;
    }
    bench_counted cr;
    if (bench_counted_robot(&s, &cr, &err) != AM_OK || !s.robot_def->dynamic_replay) {
        fprintf(stderr, "bench: no dynamic replay: %s\n", err.msg);
        return 3;
    }
    const am_robot_def *d = s.robot_def;
    size_t size = d->state_size(cr.robot);
    /* The start and the state after each feasible module, as the replay of
     * a plan file gives them. */
    unsigned char *states = malloc((plan.n + 1) * size);
    const void **ptr = malloc((plan.n + 1) * sizeof *ptr);
    double *peak = malloc((plan.n + 1) * sizeof *peak);
    int *held = malloc((plan.n + 1) * sizeof *held);
    d->start_state(cr.robot, states, &err);
    size_t n = 1;
    am_step step;
    for (size_t i = 0; i < plan.n; i++) {
        d->apply(cr.robot, states + (n - 1) * size, plan.module[i], states + n * size, &step);
        if (!step.ok)
            break;
        n++;
    }
    for (size_t i = 0; i < n; i++)
        ptr[i] = states + i * size;

    double rate[REPEATS], sim_s = 0, wall[REPEATS];
    for (int r = 0; r < REPEATS; r++) {
        cr.counts.sim_time = 0;
        double t0 = bench_now();
        if (d->dynamic_replay(cr.robot, ptr, n, peak, held, &err) != AM_OK) {
            fprintf(stderr, "bench: the dynamic replay failed: %s\n", err.msg);
            return 3;
        }
        wall[r] = bench_now() - t0;
        sim_s = cr.counts.sim_time;
        rate[r] = sim_s / wall[r];
    }
    bench_spread sr = bench_spread_of(rate, REPEATS), sw = bench_spread_of(wall, REPEATS);
    printf("dynamic replay of %s (%zu states), median of %d (min..max)\n", argv[2], n, REPEATS);
    printf("  %.1f simulated s in %.3f s wall: %.1f simulated s per wall s (%.1f..%.1f)\n", sim_s,
           sw.median, sr.median, sr.min, sr.max);

    bench_json j;
    if (!bench_json_open(&j, argc > 3 && strcmp(argv[3], "-") != 0 ? argv[3] : NULL)) {
        fprintf(stderr, "bench: cannot write %s\n", argv[3]);
        return 2;
    }
    bench_json_num(&j, "states", (double)n);
    bench_json_num(&j, "simulated_s", sim_s);
    bench_json_spread(&j, "wall_s", sw, "s");
    bench_json_spread(&j, "simulated_s_per_wall_s", sr, "x");
    if (!bench_json_close(&j)) {
        fprintf(stderr, "bench: cannot write %s\n", argv[3]);
        return 2;
    }
    free(states);
    free(ptr);
    free(peak);
    free(held);
    am_plan_in_free(&plan);
    bench_counted_free(&cr);
    am_session_close(&s);
    return 0;
}
