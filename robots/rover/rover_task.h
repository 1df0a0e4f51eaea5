/* A rover task: the terrain, the rocks, the start, the samples to collect
 * and where to return, read from the task's world/start/goal/inventory/
 * limits nodes through the host's tree reader (errors say file:line:col). */
#ifndef ROVER_TASK_H
#define ROVER_TASK_H

#include <amplan/robot.h>

#include "rover_terrain.h"

#define ROVER_MAX_ROCKS 32 /* a state keeps one bit per rock */
#define ROVER_MAX_ROCK_ID 90 /* module ids 1XX address rocks 01..90 */

typedef struct rover_rock {
    int id;
    double x;       /* m, where it lies */
    double radius;  /* m */
    double mass;    /* kg, of the sample taken from it */
    double at[2];   /* m, its centre resting on the terrain (derived) */
} rover_rock;

typedef struct rover_task {
    rover_terrain terrain;
    size_t n_rocks;
    rover_rock rock[ROVER_MAX_ROCKS]; /* sorted by id */
    double start_x;            /* m, the rear wheel centre's x */
    const am_node *start_node; /* for errors about the start state */
    size_t n_samples;          /* the goal's samples, in order: rock indices */
    int sample[ROVER_MAX_ROCKS];
    double home_x, home_tolerance; /* m, the rear wheel's x to return to */
    double drive_step;         /* m, modules 001 and 002 */
    double joint_torque;       /* N*m, the task's limit, 0 if none */
} rover_task;

am_status rover_task_read(const am_tree *t, const am_task_view *task, rover_task *out,
                          am_error *err);

/* Index of the rock with id, or -1. */
int rover_task_rock_index(const rover_task *task, int id);

#endif /* ROVER_TASK_H */
