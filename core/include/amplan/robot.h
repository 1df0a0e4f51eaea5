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
    double peak_torque;          /* N*m, largest |joint torque| in the new state; for a
                                  * step that fails on a torque limit, the state's that
                                  * failed (0 where the failure left none, e.g. reach) */
    double torque_ratio;         /* largest |tau_j| / tau_limit_j (likewise) */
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
    int contact;         /* index of the held contact (0..n_contacts-1), -1 if free */
    int contact_id;      /* the contact's id as the task names it (peg 17), -1 if free */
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

/* What a module does, in robot-neutral words, so filters can reason about
 * modules without knowing the robot. */
typedef enum am_action_kind {
    AM_ACTION_OTHER = 0,   /* nothing a filter can say anything about */
    AM_ACTION_BODY = 1,    /* moves the body; contacts stay held */
    AM_ACTION_RELEASE = 2, /* limb lets go of its contact */
    AM_ACTION_GRASP = 3    /* limb takes a contact */
} am_action_kind;

typedef struct am_module_action {
    am_action_kind kind;
    int32_t limb;    /* for RELEASE and GRASP, else -1 */
    int32_t contact; /* GRASP of a named contact: its index; -1 if the robot
                        chooses it when applying (nearest, random) */
} am_module_action;

/* Necessary conditions of reach, for filters: a limb can hold a contact only
 * if the contact lies between min and max from the limb's root (describe's
 * point[0]), and the root lies root_radius from the body's reference point
 * (am_state_desc.body) whatever the body's orientation. */
typedef struct am_limb_reach {
    double root_radius; /* m */
    double min, max;    /* m */
} am_limb_reach;

typedef struct am_robot_reach {
    uint32_t n_limbs;
    uint32_t min_support; /* contacts that must stay held; a release that
                             would leave fewer is infeasible */
    am_limb_reach limb[AM_ROBOT_MAX_LIMBS];
} am_robot_reach;

/* One state of a dynamic replay (dynamic_replay_detail, ABI 1.4): what the
 * dynamics measured while holding it, and why it did not hold. Each figure
 * is the worst over the motion into the state and its hold. */
typedef struct am_dynamic_state {
    double peak;           /* N*m, largest |joint torque| while holding */
    int held;              /* fails == 0 */
    uint32_t fails;        /* sim.h's AM_SIM_FAIL_* bits */
    double grasp_drift;    /* m, widest grasp or joint pin separation */
    double settle_motion;  /* m, largest centre-of-mass motion while measured */
    double place_error;    /* m, largest body distance from where its joints put it */
    double angle_error;    /* rad, largest joint angle error against the plan */
    double saturated_time; /* s, longest run of a joint at its torque limit */
} am_dynamic_state;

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

    /* ---- queries for filters; each may be NULL (filters then remove
     * nothing and say so). ---- */

    /* What module does (see am_module_action). */
    void (*module_action)(void *inst, size_t module, am_module_action *out);
    /* The task's contacts (pegs) and where each one is, in m (world). */
    size_t (*n_contacts)(void *inst);
    void (*contact_at)(void *inst, size_t contact, double xy[2]);
    /* The robot's reach limits. */
    void (*reach)(void *inst, am_robot_reach *out);
    /* Stage's target point for the body, in m (world); stage < n_stages(). */
    void (*stage_target)(void *inst, size_t stage, double xy[2]);

    /* ---- optional: dynamic replay (may be NULL) ---- */

    /* Drive the simulation plugin's dynamic world through states[0..n)
     * (states[0] the start, each the result of one module) and hold each.
     * For each state i write the largest |joint torque| the dynamics
     * measured while holding it (N*m) to peak[i], and whether every grasp held
     * and the robot stayed up to held[i]. peak and held are caller-owned, n
     * entries. Fails on a simulation error. */
    am_status (*dynamic_replay)(void *inst, const void *const *states, size_t n, double *peak,
                                int *held, am_error *err);

    /* ---- ABI 1.1: optional drawing (may be NULL; absent from a 1.0
     * descriptor, whose header.size ends before it) ---- */

    /* Draw the world (contacts, obstacles) and the robot in state into sink,
     * in m (world), through the simulation plugin's draw service, so a
     * picture shows the geometry the checks use. state is borrowed; sink's
     * callbacks run before it returns. Fails (AM_ERR_PLUGIN) if the
     * simulation cannot draw. */
    am_status (*draw)(void *inst, const void *state, const am_draw_sink *sink);

    /* ---- ABI 1.3: optional search heuristic (may be NULL; absent from a
     * 1.0-1.2 descriptor, whose header.size ends before it; the core then
     * uses 0) ---- */

    /* A lower bound on the inventory modules any plan needs from state to
     * reach stage, then every later stage in order (the sub-goals, then the
     * goal): the stage's own leg and the remaining stages' legs. Informed
     * searches (planner astar) rest on it: a value larger than the true
     * remaining length makes their "shortest" and their bounds wrong, so
     * return a bound that is never more (0 is always safe). A finite value
     * >= 0, a function of the state and stage only; stage < n_stages(). */
    double (*heuristic)(void *inst, const void *state, size_t stage);

    /* ---- ABI 1.4: optional (may be NULL; absent from older descriptors) ---- */

    /* dynamic_replay with the verdict explained: out[i] (caller-owned, n
     * entries) for state i. Fails on a simulation error. */
    am_status (*dynamic_replay_detail)(void *inst, const void *const *states, size_t n,
                                       am_dynamic_state *out, am_error *err);

    /* ---- ABI 1.6: optional words for the core's outputs (absent from
     * older descriptors, whose header.size ends before them). Each may be
     * NULL (output_flags 0): the core then writes LIBRA's words, which every
     * output used before 1.6, so an older robot's outputs do not change.
     * They are a plan file's trace keys: 1 to 31 of [a-z0-9_] from a
     * lower-case letter, the keys of one limb's entry all different (the
     * loader refuses a robot whose words are not). ---- */

    const char *limb_name;     /* one limb: "leg" (LIBRA), "arm" (the rover) */
    const char *limbs_name;    /* a trace state's list of limbs: "legs", "arms" */
    const char *contact_name;  /* what a limb holds: "peg", "rock" */
    const char *contacts_name; /* the plural, for captions: "pegs", "rocks" */
    /* describe()'s points of a limb in order, root first, NULL-terminated
     * (at most AM_LIMB_MAX_POINTS names); NULL: "hip", "knee", "foot".
     * Points past the list are written p3, p4, ... */
    const char *const *point_names;
    uint32_t output_flags;     /* AM_ROBOT_NO_TORQUES, or 0 */

    /* ---- ABI 1.6, continued: the hot path's cheaper calls (each may be NULL; absent
     * from older descriptors, whose header.size ends before them; the core
     * then uses apply and describe) ---- */

    /* apply, except that step->reason is left empty: the same next state,
     * ok and figures, bit for bit. For the searches' own applications,
     * which never read the reason; whoever shows one (a plan's trace)
     * applies that step with apply. */
    am_status (*apply_quiet)(void *inst, const void *state, size_t module, void *next,
                             am_step *step);
    /* describe without what the statics give: every field as describe
     * writes it, but limb[].torque and peak_torque are 0. For configuration
     * filters that read only the geometry and the contacts (filter.h,
     * AM_FILTER_READS_GEOMETRY), so a state they look at costs no statics
     * solve. */
    void (*describe_geometry)(void *inst, const void *state, am_state_desc *out);
} am_robot_def;

/* output_flags (ABI 1.6): the robot computes no joint torques (describe's
 * torque[] and am_step's peak_torque and torque_ratio are 0), so outputs
 * leave out their torque columns. */
#define AM_ROBOT_NO_TORQUES 1u

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_ROBOT_H */
