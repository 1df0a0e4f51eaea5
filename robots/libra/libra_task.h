/* A LIBRA task: the pegboard, the start, the goals, the module steps and the
 * torque limit, read from the task's world/start/goal/subgoals/inventory/
 * limits nodes through the host's tree reader (so errors say file:line:col).
 */
#ifndef LIBRA_TASK_H
#define LIBRA_TASK_H

#include <amplan/robot.h>

#include "libra_model.h"

/* Pegs a task may have, and the largest peg id. Leg N's grab of peg XX is
 * module NXX for ids up to LIBRA_PEG_ID_SHORT (01..90; N91..N93 and N99 are
 * the grabs whose peg the robot picks); past it, Np<id> ("1p91", "3p140"),
 * which no three-digit id can be. */
#define LIBRA_MAX_PEGS 999
#define LIBRA_PEG_ID_SHORT 90
#define LIBRA_MAX_STAGES 32

typedef struct libra_peg {
    int id;        /* 1..LIBRA_MAX_PEGS */
    double at[2];  /* m, world */
} libra_peg;

typedef struct libra_goal {
    double at[2];      /* m, target of the body's centroid */
    double tolerance;  /* m, reached within this distance */
} libra_goal;

typedef struct libra_task {
    size_t n_pegs;
    libra_peg peg[LIBRA_MAX_PEGS]; /* sorted by id */
    am_pose start;
    int start_peg[LIBRA_N_LEGS];   /* index into peg[], -1: free */
    const am_node *start_node;     /* for errors about the start state */
    size_t n_stages;               /* sub-goals, then the goal */
    libra_goal stage[LIBRA_MAX_STAGES];
    double body_step;              /* m, modules 001..004 */
    double rotate_step;            /* rad, modules 005, 006 */
    double joint_torque;           /* N*m, the task's limit, 0 if none */
} libra_task;

/* Read task into *out with the host's tree reader t. Returns AM_OK or
 * AM_ERR_INPUT with the offending node's position in err. */
am_status libra_task_read(const am_tree *t, const am_task_view *task, libra_task *out,
                          am_error *err);

/* Index of the peg with id, or -1. */
int libra_task_peg_index(const libra_task *task, int id);

#endif /* LIBRA_TASK_H */
