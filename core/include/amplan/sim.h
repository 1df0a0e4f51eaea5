/* amplan simulation plugins: planar multibody geometry and physics.
 *
 * A robot plugin describes its mechanism as an am_sim_model (bodies with
 * shapes and masses, revolute joints with ranges and torque limits) plus
 * static obstacles, and asks the simulation for interference queries, a
 * dynamic replay and drawing. Nothing here names a particular robot or a
 * particular physics engine; no engine type crosses this header.
 *
 * Units are SI (m, kg, rad, N*m, s). Angles are counter-clockwise positive.
 */
#ifndef AMPLAN_SIM_H
#define AMPLAN_SIM_H

#include "plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AM_SHAPE_MAX_VERTS 8

typedef enum am_shape_type {
    AM_SHAPE_CIRCLE = 1,  /* v[0] is the centre, radius the radius */
    AM_SHAPE_CAPSULE = 2, /* segment v[0]..v[1] swept by radius */
    AM_SHAPE_POLYGON = 3, /* n convex vertices v[0..n-1], counter-clockwise */
    AM_SHAPE_CHAIN = 4    /* open polyline of n points at chain (obstacles only) */
} am_shape_type;

/* A shape in the local frame of its body (or in the world, for obstacles). */
typedef struct am_shape {
    am_shape_type type;
    double radius;
    uint32_t n;
    double v[AM_SHAPE_MAX_VERTS][2];
    const double (*chain)[2]; /* AM_SHAPE_CHAIN only: n points, borrowed */
} am_shape;

typedef struct am_sim_body {
    const char *name;   /* for messages and drawing, e.g. "leg2.link1" */
    am_shape shape;
    double mass;        /* kg */
    double com[2];      /* centre of mass, local frame */
    double inertia;     /* kg*m^2 about the centre of mass */
} am_sim_body;

/* A revolute joint: body_b's anchor_b is pinned to body_a's anchor_a. The
 * joint angle is angle(b) - angle(a) - ref; lower..upper is its range. */
typedef struct am_sim_joint {
    uint32_t body_a;
    uint32_t body_b;
    double anchor_a[2];
    double anchor_b[2];
    double ref;         /* rad */
    double lower;       /* rad */
    double upper;       /* rad */
    double max_torque;  /* N*m */
} am_sim_joint;

typedef struct am_sim_obstacle {
    const char *name;   /* e.g. "peg 17" */
    am_shape shape;     /* in world coordinates */
} am_sim_obstacle;

/* The whole description. Borrowed by create(), which copies what it keeps. */
typedef struct am_sim_model {
    size_t n_bodies;
    const am_sim_body *bodies;
    size_t n_joints;
    const am_sim_joint *joints;
    size_t n_obstacles;
    const am_sim_obstacle *obstacles;
    double gravity[2]; /* m/s^2, e.g. {0, -9.81} */
} am_sim_model;

typedef struct am_pose {
    double x;
    double y;
    double theta;
} am_pose;

/* An item is a body (0 .. n_bodies-1) or an obstacle (n_bodies + k). */
typedef struct am_sim_pair {
    uint32_t a;
    uint32_t b;
} am_sim_pair;

/* A grasp for the dynamic replay: the point `local` of body `body` is pinned
 * to the world point `at` (e.g. a foot on a peg's centre). */
typedef struct am_sim_grasp {
    uint32_t body;
    double local[2];
    double at[2];
} am_sim_grasp;

/* What one replay segment measured. torque has n_joints entries: the largest
 * |motor torque| Box2D (or the engine) measured over the segment, N*m. */
typedef struct am_sim_replay_out {
    double *torque;        /* caller-owned, n_joints entries */
    double max_grasp_force; /* N, largest reaction at a grasp */
    int held;              /* every grasp held and the robot did not fall */
    double sim_time;       /* simulated seconds of the segment */
} am_sim_replay_out;

/* ABI 1.4: a drive with the joint torques commanded (sim.h's replay_drive_ff).
 * With torque_from NULL the joints are driven as by replay_drive (velocity
 * motors); otherwise each joint's torque is the feedforward, interpolated
 * linearly from torque_from to torque_to over duration and torque_to through
 * the settle, plus the plugin's PD term on the angle and rate error against
 * the target (interpolated as in replay_drive), clamped at the joint's
 * max_torque. All arrays borrowed, n_joints entries. */
typedef struct am_sim_drive {
    const double *target;      /* rad, the angles at the end of the motion */
    const double *torque_from; /* N*m, feedforward at the start, or NULL (velocity motors) */
    const double *torque_to;   /* N*m, at the end and through the settle; NULL: torque_from */
    double duration;           /* s, the motion */
    double settle;             /* s, the hold after it; < 0: the plugin's settle_time */
} am_sim_drive;

/* Why a drive did not hold (am_sim_drive_out.fails), each judged at the end
 * of the drive against the plugin's tolerances: */
#define AM_SIM_FAIL_GRASP 1u     /* a grasp or joint pin apart by more than drift_tolerance, or a force not finite */
#define AM_SIM_FAIL_SETTLE 2u    /* a centre of mass moved more than drift_tolerance while measured */
#define AM_SIM_FAIL_PLACE 4u     /* a body away from where the joints at target put it */
#define AM_SIM_FAIL_ANGLE 8u     /* a joint angle off its target by more than angle_tolerance */
#define AM_SIM_FAIL_SATURATE 16u /* a joint at its torque limit for longer than saturation_time */

typedef struct am_sim_drive_out {
    double *torque;          /* caller-owned, n_joints: largest |joint torque| measured, N*m */
    double max_grasp_force;  /* N */
    double sim_time;         /* s, simulated, whole steps */
    uint32_t fails;          /* AM_SIM_FAIL_* bits; 0: held */
    double grasp_drift;      /* m, widest grasp or joint pin separation at the end */
    double settle_motion;    /* m, largest centre-of-mass motion while measured */
    double place_error;      /* m, largest centre-of-mass distance from the target's place */
    double angle_error;      /* rad, largest |joint angle - target| at the end */
    double saturated_time;   /* s, longest run of a joint at its limit, ending in this drive */
} am_sim_drive_out;

/* Drawing sink: the simulation calls these for every shape it draws, in
 * world coordinates. colour is 0xRRGGBB. */
typedef struct am_draw_sink {
    void *ctx;
    void (*polygon)(void *ctx, const double (*v)[2], uint32_t n, uint32_t colour, int filled);
    void (*circle)(void *ctx, const double c[2], double r, uint32_t colour, int filled);
    void (*segment)(void *ctx, const double a[2], const double b[2], uint32_t colour);
} am_draw_sink;

/* The simulation plugin descriptor. Every function with an inst argument
 * takes the pointer create() returned; instances are independent and may be
 * used on different threads at once (one thread per instance). */
typedef struct am_sim_def {
    am_plugin_header header; /* kind AM_KIND_SIM */

    /* Build an instance for model. Returns AM_OK and *out, or an error. */
    am_status (*create)(const am_host *host, const am_params *params,
                        const am_sim_model *model, void **out, am_error *err);
    /* Free an instance; NULL is a no-op. */
    void (*destroy)(void *inst);

    /* Interference: with bodies at poses (n_bodies entries), list the pairs of
     * items whose shapes overlap, skipping pairs joined by a joint and the
     * n_ignore pairs given. Writes at most cap pairs to out and the number
     * found to *n_found (which may exceed cap). Pairs are ordered a < b. */
    am_status (*overlaps)(void *inst, const am_pose *poses,
                          const am_sim_pair *ignore, size_t n_ignore,
                          am_sim_pair *out, size_t cap, size_t *n_found);
    /* Distance between items a and b at poses (0 if they overlap), m. */
    am_status (*distance)(void *inst, const am_pose *poses, uint32_t a, uint32_t b,
                          double *out);

    /* Dynamic replay: start a world with bodies at poses and the grasps
     * given; returns a replay handle in *out, freed with replay_end(). */
    am_status (*replay_begin)(void *inst, const am_pose *poses,
                              const am_sim_grasp *grasps, size_t n_grasps,
                              void **out, am_error *err);
    /* Drive every joint to target (n_joints angles, rad) over duration s,
     * then hold for settle s; fill out. */
    am_status (*replay_drive)(void *replay, const double *target, double duration,
                              double settle, am_sim_replay_out *out, am_error *err);
    /* Change the grasps (a foot lets go, or takes a peg). */
    am_status (*replay_grasps)(void *replay, const am_sim_grasp *grasps, size_t n_grasps,
                               am_error *err);
    /* Current body poses (n_bodies entries). */
    am_status (*replay_poses)(void *replay, am_pose *poses);
    void (*replay_end)(void *replay);

    /* Draw the model at poses and every obstacle into sink. */
    am_status (*draw)(void *inst, const am_pose *poses, const am_draw_sink *sink);

    /* ---- ABI 1.4: optional (NULL, or absent from an older descriptor whose
     * header.size ends before it) ---- */

    /* Drive as in->says (am_sim_drive) and fill out: the torques measured
     * over the settle's measured part, and why the drive did not hold.
     * Fails (AM_ERR_INPUT) on non-finite or missing inputs, AM_ERR_PLUGIN if
     * the world diverged. */
    am_status (*replay_drive_ff)(void *replay, const am_sim_drive *in, am_sim_drive_out *out,
                                 am_error *err);
} am_sim_def;

/* def's replay_drive_ff, or NULL if def is older than ABI 1.4. */
static inline am_status (*am_sim_drive_ff_of(const am_sim_def *def))(void *, const am_sim_drive *,
                                                                     am_sim_drive_out *,
                                                                     am_error *)
{
    return def->header.size >= offsetof(am_sim_def, replay_drive_ff) + sizeof def->replay_drive_ff
               ? def->replay_drive_ff
               : NULL;
}

/* How a robot plugin reaches the simulation the core loaded for it: the
 * host's sim field points at this. */
typedef struct am_sim_api {
    const am_sim_def *def;
    const am_params *params;
} am_sim_api;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_SIM_H */
