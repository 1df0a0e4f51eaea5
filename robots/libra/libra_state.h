/* A LIBRA state, the opaque block the core copies (robot.h's state_size):
 * shared by the module semantics (libra_plugin.c) and the dynamic replay
 * (libra_dynamic.c), which must read the same layout. */
#ifndef LIBRA_STATE_H
#define LIBRA_STATE_H

#include <amplan/sim.h> /* am_pose */
#include <stdint.h>
#include <string.h>

#include "libra_model.h"
#include "libra_statics.h"

/* A state: the body pose, which peg each leg holds, every joint angle. */
typedef struct libra_state {
    am_pose body;
    int32_t peg[LIBRA_N_LEGS]; /* index into the task's pegs, -1: free */
    double q[LIBRA_N_LEGS][LIBRA_N_JOINTS];
} libra_state;

/* The statics' view of a state: its pose, its angles, and which legs grasp. */
static inline libra_stance libra_stance_of(const libra_state *s)
{
    libra_stance st;
    st.body = s->body;
    memcpy(st.q, s->q, sizeof st.q);
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        st.grasp[leg] = s->peg[leg] >= 0;
    return st;
}

#endif /* LIBRA_STATE_H */
