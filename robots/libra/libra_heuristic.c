/* LIBRA's search heuristic: see libra_heuristic.h. */
#include "libra_heuristic.h"

#include <math.h>
#include <string.h>

#include "libra_state.h"

/* Rounding slack: a bound that is an integer up to rounding stays that
 * integer, never the next one up. */
#define LIBRA_H_EPS 1e-9

/* The two things the bound reads of a state: the body's centroid and the
 * pegs held (task peg indices, -1 free). The one place that knows the
 * state's layout. */
static void state_view(const void *state, double body[2], int32_t peg[LIBRA_N_LEGS])
{
    libra_state s;
    memcpy(&s, state, sizeof s);
    body[0] = s.body.x;
    body[1] = s.body.y;
    memcpy(peg, s.peg, sizeof s.peg);
}

static double up(double x) { return x > 0 ? ceil(x - LIBRA_H_EPS) : 0; }

/* Body moves from a point within slack (m, Euclidean) of a to a point within
 * the stage's tolerance of b: L1 distance over the step, the L1 norm being
 * at most sqrt(2) times the Euclidean one. */
static double moves_between(const libra_task *t, const double a[2], double slack, size_t stage)
{
    const libra_goal *g = &t->stage[stage];
    double dx = fabs(g->at[0] - a[0]), dy = fabs(g->at[1] - a[1]);
    double tol = slack + g->tolerance;
    double l1 = (dx + dy - M_SQRT2 * tol) / t->body_step;
    double l2 = (hypot(dx, dy) - tol) / t->body_step;
    return up(l1 > l2 ? l1 : l2);
}

void libra_heuristic_init(libra_heuristic *h, const libra_task *task,
                          const am_robot_reach *reach)
{
    memset(h, 0, sizeof *h);
    h->task = task;
    double widest = 0;
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        h->hold[leg] = reach->limb[leg].root_radius + reach->limb[leg].max;
        if (h->hold[leg] > widest)
            widest = h->hold[leg];
    }
    /* Stage i reached, then i + 1: the body moves from within tolerance of
     * one target to within tolerance of the next. Two legs hold at each;
     * when no peg is within reach of both, both legs holding at i + 1 were
     * free or on a peg too far at i: a grab each. */
    size_t n = task->n_stages;
    h->later[n - 1] = 0;
    for (size_t i = n - 1; i-- > 0;) {
        const libra_goal *a = &task->stage[i], *b = &task->stage[i + 1];
        double leg = moves_between(task, a->at, a->tolerance, i + 1);
        double gap = hypot(b->at[0] - a->at[0], b->at[1] - a->at[1]) -
                     (widest + a->tolerance) - (widest + b->tolerance);
        h->later[i] = h->later[i + 1] + leg + (gap > 0 ? 2 : 0);
    }
}

double libra_heuristic_of(const libra_heuristic *h, const void *state, size_t stage)
{
    const libra_task *t = h->task;
    if (stage >= t->n_stages)
        return 0;
    double body[2];
    int32_t peg[LIBRA_N_LEGS];
    state_view(state, body, peg);
    const libra_goal *g = &t->stage[stage];
    double moves = moves_between(t, body, 0, stage);

    /* Each leg's least modules to end the stage holding a peg near the
     * target (hold) or not holding one there (idle). A grab with the peg
     * held lets go and takes a new peg, both within reach of the body, so
     * the peg moves at most 2 * reach; a release and a later grab (2
     * modules) reach any peg. */
    double hold[LIBRA_N_LEGS], idle[LIBRA_N_LEGS];
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++) {
        if (peg[leg] < 0 || (size_t)peg[leg] >= t->n_pegs) {
            hold[leg] = 1;
            idle[leg] = 0;
            continue;
        }
        const double *p = t->peg[peg[leg]].at;
        double far = hypot(p[0] - g->at[0], p[1] - g->at[1]) - (h->hold[leg] + g->tolerance);
        if (far <= 0) {
            hold[leg] = idle[leg] = 0;
        } else {
            double chain = up(far / (2 * h->hold[leg]));
            hold[leg] = chain < 2 ? chain : 2;
            idle[leg] = 1;
        }
    }
    /* At least two legs hold at the stage: the cheapest pair. */
    double regrasps = INFINITY;
    for (int off = 0; off < LIBRA_N_LEGS; off++) {
        double c = idle[off];
        for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
            if (leg != off)
                c += hold[leg];
        if (c < regrasps)
            regrasps = c;
    }
    return moves + regrasps + h->later[stage];
}
