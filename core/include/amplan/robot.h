/* amplan robot plugins: a robot's inventory of action modules, its state and
 * what applying a module to a state does.
 *
 * The core knows nothing of pegs, legs or wheels. It hands the robot the
 * task's robot-specific parts as a position-annotated tree (am_task_view),
 * keeps states as opaque fixed-size byte blocks (so a planner can copy and
 * cache them), and asks the robot to apply modules one at a time. The robot
 * reports per-step terms (am_step) that the fitness plugin scores without
 * knowing the robot.
 */
#ifndef AMPLAN_ROBOT_H
#define AMPLAN_ROBOT_H

#include "plugin.h"
#include "sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The parts of the task the robot interprets. Nodes are owned by the core
 * and live as long as the task; read them with host->tree. Any may be NULL
 * except world, start and goal. */
typedef struct am_task_view {
    const char *name;          /* the task's `task:` */
    const am_node *world;
    const am_node *start;
    const am_node *goal;
    const am_node *subgoals;   /* a SEQ of goals reached in order, or NULL */
    const am_node *inventory;  /* robot-specific keys; `exclude` is the core's */
    const am_node *limits;
} am_task_view;

#define AM_MODULE_ID_MAX 16
#define AM_MODULE_NAME_MAX 64

typedef struct am_module_info {
    char id[AM_MODULE_ID_MAX];     /* as printed in plans, e.g. "003", "291" */
    char name[AM_MODULE_NAME_MAX]; /* e.g. "move body +y" */
} am_module_info;

#define AM_REASON_MAX 256

/* What applying one module did. The robot fills every field. */
typedef struct am_step {
    int ok;                      /* 0: the module violated a constraint */
    char reason[AM_REASON_MAX];  /* when !ok: what a person can act on */
    double peak_torque;          /* N*m, largest |joint torque| in the new state */
    double torque_ratio;         /* largest |tau_j| / tau_limit_j */
    double power;                /* W, power to hold the new state */
    double stability;            /* robot-defined, >= 0, larger is less stable */
} am_step;

/* Distances to a goal stage, for the fitness terms D_body and D_leg. */
typedef struct am_progress {
    double body;     /* m, body to the stage's target */
    double limbs;    /* m, summed limbs to the stage's target */
    int reached;     /* the stage's target is reached in this state */
} am_progress;

#define AM_LIMB_MAX_POINTS 6
#define AM_LIMB_MAX_JOINTS 4
#define AM_ROBOT_MAX_LIMBS 8

/* A state described for people and for re-checking: plan-file traces, LCM
 * messages, reports. Angles in rad, torques in N*m, points in m (world). */
typedef struct am_limb_desc {
    int contact;         /* id of the held contact (peg), or -1 if free */
    uint32_t n_points;   /* e.g. hip, knee, foot */
    double point[AM_LIMB_MAX_POINTS][2];
    uint32_t n_joints;
    double q[AM_LIMB_MAX_JOINTS];
    double torque[AM_LIMB_MAX_JOINTS];
} am_limb_desc;

typedef struct am_state_desc {
    am_pose body;
    uint32_t n_limbs;
    am_limb_desc limb[AM_ROBOT_MAX_LIMBS];
    double peak_torque;
} am_state_desc;

typedef struct am_robot_def {
    am_plugin_header header; /* kind AM_KIND_ROBOT */
    const char *sim;         /* name of the simulation plugin it needs, or NULL */

    /* Build an instance for a task. host stays valid until destroy. Errors in
     * the task's robot-specific parts are reported at their node. */
    am_status (*create)(const am_host *host, const am_params *params,
                        const am_task_view *task, void **out, am_error *err);
    void (*destroy)(void *inst); /* NULL is a no-op */

    /* The full inventory for this task, before any filter: n_modules() of
     * them, described by module_info(i) for i < n_modules(). */
    size_t (*n_modules)(void *inst);
    void (*module_info)(void *inst, size_t module, am_module_info *out);

    /* States are opaque blocks of state_size() bytes, copyable with memcpy. */
    size_t (*state_size)(void *inst);
    /* The task's start state; fails if it is not physically valid. */
    am_status (*start_state)(void *inst, void *state, am_error *err);
    /* Apply module to state, writing the result to next (which may not alias
     * state). Returns AM_OK whether or not the module is feasible (see
     * step->ok); an error status only for a misuse or an internal failure. */
    am_status (*apply)(void *inst, const void *state, size_t module, void *next,
                       am_step *step);

    /* Goal stages: the sub-goals in order, then the goal. */
    size_t (*n_stages)(void *inst);
    void (*progress)(void *inst, const void *state, size_t stage, am_progress *out);

    /* A key identifying the state within the task's discretisation, for
     * duplicate detection in complete searches: key_size() bytes. */
    size_t (*key_size)(void *inst);
    void (*state_key)(void *inst, const void *state, void *key);

    void (*describe)(void *inst, const void *state, am_state_desc *out);
} am_robot_def;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_ROBOT_H */
