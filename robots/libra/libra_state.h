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

/* A state: the body's place on the module lattice, its pose, which peg each
 * leg holds, every joint angle.
 *
 * The lattice is what the modules move on: cell[0], cell[1] count body_step
 * moves along x and y from the start, cell[2] rotate_step turns; a state's
 * identity (its key) is the cell and the pegs, exactly, whatever the frame.
 * body is the pose the cell stands for, in metres and radians, in the start
 * frame: the world translated so that the start's body centroid is at the
 * origin (the plugin keeps its pegs and goals in that frame too, so no
 * result depends on where the task sits or in what unit it is written).
 * World metres: body.x + origin[0], body.y + origin[1] (libra_lattice). */
typedef struct libra_state {
    am_pose body;              /* start frame: libra_lattice_pose(cell) */
    int32_t cell[3];           /* body_step along x, along y; rotate_step turns */
    int32_t peg[LIBRA_N_LEGS]; /* index into the task's pegs (sorted by id), -1: free */
    double q[LIBRA_N_LEGS][LIBRA_N_JOINTS];
} libra_state;

/* The lattice and its frame: where the start frame's origin is in the
 * world (m), the steps (m, rad) and the start's orientation (rad). */
typedef struct libra_lattice {
    double origin[2];
    double step, rotate_step, theta0;
    int32_t turn; /* rotate steps in a whole turn, or 0 if a turn is no whole number of them */
} libra_lattice;

/* Keep a cell's turn count within one turn, (-turn/2, turn/2], when a whole
 * turn is a whole number of steps: turning round once is the same pose, so
 * it must be the same cell and key, or the lattice (and a search that keeps
 * exploring states of equal cost, such as a least-peak search) never ends. */
static inline void libra_lattice_wrap(const libra_lattice *l, int32_t c[3])
{
    if (l->turn <= 0)
        return;
    int32_t t = c[2] % l->turn;
    if (t > l->turn / 2)
        t -= l->turn;
    else if (t <= -(l->turn - l->turn / 2))
        t += l->turn;
    c[2] = t;
}

/* The pose of lattice cell c, in the start frame: computed from the cell
 * each time, never by adding steps up, so a pose has one value. */
static inline am_pose libra_lattice_pose(const libra_lattice *l, const int32_t c[3])
{
    am_pose p;
    p.x = (double)c[0] * l->step;
    p.y = (double)c[1] * l->step;
    p.theta = libra_wrap(l->theta0 + (double)c[2] * l->rotate_step);
    return p;
}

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
