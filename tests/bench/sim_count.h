/* make bench: a robot instance whose simulation calls are counted. The
 * wrapper sits between the robot plugin and the session's simulation plugin
 * and forwards every call, so the robot behaves exactly as in a run; it
 * counts interference queries and sums the simulated time of the dynamic
 * replay. Bench code only, never a test. */
#ifndef AMPLAN_BENCH_SIM_COUNT_H
#define AMPLAN_BENCH_SIM_COUNT_H

#include <amplan/sim.h>
#include <stdint.h>

#include "session.h"

typedef struct bench_sim_counts {
    uint64_t overlaps;  /* overlaps() calls */
    uint64_t distances; /* distance() calls */
    double sim_time;    /* simulated seconds of replay_drive() segments */
} bench_sim_counts;

/* What the counted robot needs to live; filled by bench_counted_robot. */
typedef struct bench_counted {
    bench_sim_counts counts;
    am_sim_def def;   /* the session's sim descriptor with counting calls */
    am_sim_api api;
    am_host host;
    struct bench_host_ctx {
        am_host_ctx ctx; /* first: the core's logging reads the host's ctx as this */
        const am_sim_def *inner;
        bench_sim_counts *counts;
    } hctx;
    void *robot;       /* the robot instance; destroy with bench_counted_free */
    const am_robot_def *robot_def;
} bench_counted;

/* Create a second instance of s's robot (same task and parameters) whose
 * simulation calls go through the counting wrapper into b->counts. b must
 * not move while the robot lives. Fails as the robot's create does. */
am_status bench_counted_robot(am_session *s, bench_counted *b, am_error *err);
void bench_counted_free(bench_counted *b);

#endif
