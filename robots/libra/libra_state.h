/* A LIBRA state, the opaque block the core copies (robot.h's state_size):
 * shared by the module semantics (libra_plugin.c) and the dynamic replay
 * (libra_dynamic.c), which must read the same layout. */
#ifndef LIBRA_STATE_H
#define LIBRA_STATE_H

#include <amplan/sim.h> /* am_pose */
#include <stdint.h>

#include "libra_model.h"

/* A state: the body pose, which peg each leg holds, every joint angle. */
typedef struct libra_state {
    am_pose body;
    int32_t peg[LIBRA_N_LEGS]; /* index into the task's pegs, -1: free */
    double q[LIBRA_N_LEGS][LIBRA_N_JOINTS];
} libra_state;

#endif /* LIBRA_STATE_H */
