/* LIBRA's search heuristic (the robot ABI 1.3 hook): a lower bound on the
 * modules a plan needs from a state to reach a stage and every later one.
 *
 * Three parts, each counting modules of one kind, so they add:
 * - body moves: only 001..004 move the body's centroid, each by body_step
 *   along x or y, so m moves change it by at most m * body_step in the L1
 *   norm, and a stage is reached within its tolerance (Euclidean);
 * - rotations: 0, since no LIBRA goal fixes the body's orientation;
 * - regrasps: a reached stage is held by at least two legs whose pegs lie
 *   within the leg's reach (hip radius + longest hip-foot span) of the body;
 *   a held peg out of that reach of the target must be let go (one module)
 *   and a leg that ends holding needs a grab per 2 * reach its peg moves.
 * Later stages add their legs from target to target the same way.
 * tests/test_astar_libra.c checks the bound against exact remaining lengths
 * on every state of small complete searches. */
#ifndef LIBRA_HEURISTIC_H
#define LIBRA_HEURISTIC_H

#include <amplan/robot.h>

#include "libra_task.h"

typedef struct libra_heuristic {
    const libra_task *task;          /* borrowed: the instance's task */
    double hold[LIBRA_N_LEGS];       /* m, largest body-peg distance a held leg allows */
    double later[LIBRA_MAX_STAGES];  /* modules from stage i's target on to the goal */
} libra_heuristic;

/* Precompute the bound's constants from the task and the robot's reach
 * (robot.h's am_robot_reach, as the reach filter sees it). task is
 * borrowed for h's life. */
void libra_heuristic_init(libra_heuristic *h, const libra_task *task,
                          const am_robot_reach *reach);

/* The bound for a LIBRA state (libra_state.h) working on stage (< the
 * task's n_stages): an integer >= 0, in inventory modules. */
double libra_heuristic_of(const libra_heuristic *h, const void *state, size_t stage);

#endif /* LIBRA_HEURISTIC_H */
