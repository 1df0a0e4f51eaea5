/* sim_box2d: the amplan simulation plugin (sim.h) on Box2D 2.4.
 *
 * Geometry: each body and obstacle becomes one Box2D shape, built once at
 * create(): circle -> b2CircleShape, capsule -> b2EdgeShape whose m_radius is
 * the capsule radius, polygon -> b2PolygonShape, chain -> b2ChainShape. Box2D
 * gives polygons, edges and chains a default 1 cm skin (b2_polygonRadius);
 * we overwrite m_radius with the model's radius (0 by default), so the
 * queries see exactly the model's geometry.
 *
 * Interference: AABB cull, then b2TestOverlap / b2Distance, both of which
 * honour the proxies' radii (useRadii). No allocation per query: transforms
 * and AABBs go to scratch arrays owned by the instance (one thread per
 * instance, sim.h).
 *
 * Replay: a b2World holding the bodies (masses from the model, no fixtures:
 * the dynamic world has no contacts at all, only joints and gravity; contacts
 * are the quasi-static checks' business), revolute joints with limits, and
 * grasps as motorless revolute joints to a static ground body. Two drives:
 * velocity motors on a P-law (replay_drive), or commanded torques, a
 * feedforward plus a PD term (replay_drive_ff, ABI 1.4).
 *
 * Everything crossing extern "C" is caught: no C++ exception leaves.
 */
#include <amplan/sim.h>
#include <amplan/sdk/plugin_util.h>

#include <box2d/box2d.h>
#include <box2d/b2_distance.h> /* b2Distance; box2d.h does not include it */

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace {

/* ---- parameters ------------------------------------------------------------ */

enum {
    P_TIME_STEP,
    P_VEL_ITERS,
    P_POS_ITERS,
    P_MOTOR_GAIN,
    P_MAX_SPEED,
    P_SETTLE,
    P_MEASURE,
    P_DRIFT,
    P_KP,
    P_KD,
    P_ANGLE_TOL,
    P_SAT_TIME,
    P_FRICTION,
    P_SETTLE_DAMPING,
    P_TQ_TIME_STEP,
    P_TQ_VEL_ITERS,
    P_TQ_POS_ITERS,
    P_COUNT
};

const am_param_spec box2d_param_specs[P_COUNT] = {
    {"time_step", AM_PARAM_REAL, 1.0 / 240.0, nullptr, 1e-4, 0.05, "s",
     "fixed Box2D time step of the dynamic replay"},
    /* Many, because a stance on two or three pegs is a closed loop of six
     * or more joints with light links on a heavy body: with Box2D's usual 8
     * the motors fight through the loop and the squeeze force ratchets up. */
    {"velocity_iterations", AM_PARAM_INT, 50, nullptr, 1, 500, "",
     "Box2D velocity solver iterations per step (closed loops need many)"},
    {"position_iterations", AM_PARAM_INT, 5, nullptr, 1, 200, "",
     "Box2D position solver iterations per step"},
    {"motor_gain", AM_PARAM_REAL, 20.0, nullptr, 0.1, 1000.0, "1/s",
     "P-gain: motor speed = rate of the target + gain * (target - joint angle)"},
    {"max_motor_speed", AM_PARAM_REAL, 3.0, nullptr, 0.01, 100.0, "rad/s",
     "clamp on the commanded joint motor speed"},
    {"settle_time", AM_PARAM_REAL, 0.5, nullptr, 0.0, 10.0, "s",
     "hold time used when replay_drive is given a negative settle"},
    {"measure_fraction", AM_PARAM_REAL, 0.5, nullptr, 0.01, 1.0, "",
     "torques and grasp forces are measured over this final fraction of the settle"},
    {"drift_tolerance", AM_PARAM_REAL, 0.01, nullptr, 1e-5, 1.0, "m",
     "largest drift from the commanded pose (and pin separation) for `held`"},
    /* The torque-commanded drive (replay_drive_ff): feedforward plus this
     * PD term. Defaults chosen on plans other than the tests' (README). */
    {"pd_stiffness", AM_PARAM_REAL, 160.0, nullptr, 0.0, 1e4, "N*m/rad",
     "torque drive: P-gain on the joint angle error"},
    {"pd_damping", AM_PARAM_REAL, 0.1, nullptr, 0.0, 100.0, "N*m*s/rad",
     "torque drive: D-gain on the joint rate error"},
    {"angle_tolerance", AM_PARAM_REAL, 0.035, nullptr, 1e-5, 3.0, "rad",
     "torque drive: largest joint angle error for `held`"},
    {"saturation_time", AM_PARAM_REAL, 0.05, nullptr, 0.0, 10.0, "s",
     "torque drive: longest a joint may stay at its torque limit and still hold"},
    {"joint_friction", AM_PARAM_REAL, 0.05, nullptr, 0.0, 100.0, "N*m",
     "torque drive: largest torque of each joint's damper (a motor at the planned rate)"},
    {"settle_damping", AM_PARAM_REAL, 20.0, nullptr, 0.0, 1000.0, "1/s",
     "torque drive: damping of every body's velocity while settling (none while moving)"},
    /* The torque drive's own solver settings: the velocity motors keep
     * theirs (above), so their numbers stay the first round's. */
    {"torque_time_step", AM_PARAM_REAL, 1.0 / 240.0, nullptr, 1e-4, 0.05, "s",
     "torque drive: fixed Box2D time step"},
    {"torque_velocity_iterations", AM_PARAM_INT, 10, nullptr, 1, 500, "",
     "torque drive: Box2D velocity solver iterations per step"},
    {"torque_position_iterations", AM_PARAM_INT, 5, nullptr, 1, 200, "",
     "torque drive: Box2D position solver iterations per step"},
};

struct box2d_params {
    double dt;
    int vel_iters;
    int pos_iters;
    double gain;
    double max_speed;
    double settle;
    double measure;
    double drift;
    double kp;
    double kd;
    double angle_tol;
    double sat_time;
    double friction;
    double settle_damping;
    double tq_dt;
    int tq_vel_iters;
    int tq_pos_iters;
};

/* ---- geometry ------------------------------------------------------------------ */

/* One body's or obstacle's shape. Only the member named by `shape` is used;
 * the chain, which owns heap memory, lives behind a unique_ptr so the struct
 * can sit in a vector. */
struct box2d_geom {
    b2CircleShape circle;
    b2EdgeShape edge;
    b2PolygonShape poly;
    std::unique_ptr<b2ChainShape> chain;
    const b2Shape *shape = nullptr;
    int32 children = 1;
};

bool box2d_finite(double v) { return std::isfinite(v) && std::fabs(v) < 1e6; }

double box2d_cross(const double o[2], const double a[2], const double b[2])
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Build g from s, or say why not. */
am_status box2d_build_shape(const am_shape &s, bool obstacle, const char *what, box2d_geom &g,
                            am_error *err)
{
    if (!box2d_finite(s.radius) || s.radius < 0.0)
        return am_sdk_fail(err, AM_ERR_INPUT, "%s: radius %g must be finite and >= 0", what,
                           s.radius);
    const float r = (float)s.radius;
    switch (s.type) {
    case AM_SHAPE_CIRCLE:
        if (!box2d_finite(s.v[0][0]) || !box2d_finite(s.v[0][1]))
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: circle centre is not finite", what);
        g.circle.m_p.Set((float)s.v[0][0], (float)s.v[0][1]);
        g.circle.m_radius = r;
        g.shape = &g.circle;
        return AM_OK;
    case AM_SHAPE_CAPSULE: {
        for (int i = 0; i < 2; i++)
            if (!box2d_finite(s.v[i][0]) || !box2d_finite(s.v[i][1]))
                return am_sdk_fail(err, AM_ERR_INPUT, "%s: capsule end %d is not finite", what, i);
        double len = std::hypot(s.v[1][0] - s.v[0][0], s.v[1][1] - s.v[0][1]);
        if (len < 1e-6) { /* a zero-length capsule is a disc */
            g.circle.m_p.Set((float)s.v[0][0], (float)s.v[0][1]);
            g.circle.m_radius = r;
            g.shape = &g.circle;
            return AM_OK;
        }
        g.edge.SetTwoSided(b2Vec2((float)s.v[0][0], (float)s.v[0][1]),
                           b2Vec2((float)s.v[1][0], (float)s.v[1][1]));
        g.edge.m_radius = r; /* the capsule: b2Distance sweeps the edge by m_radius */
        g.shape = &g.edge;
        return AM_OK;
    }
    case AM_SHAPE_POLYGON: {
        const uint32_t n = s.n;
        if (n < 3 || n > AM_SHAPE_MAX_VERTS || n > b2_maxPolygonVertices)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: polygon has %u vertices, need 3..%d", what,
                               n, (int)AM_SHAPE_MAX_VERTS);
        for (uint32_t i = 0; i < n; i++)
            if (!box2d_finite(s.v[i][0]) || !box2d_finite(s.v[i][1]))
                return am_sdk_fail(err, AM_ERR_INPUT, "%s: polygon vertex %u is not finite", what,
                                   i);
        /* Box2D welds vertices closer than half a linear slop and drops
         * collinear ones; refuse such input rather than change it. */
        double area2 = 0.0;
        int sign = 0;
        for (uint32_t i = 0; i < n; i++) {
            const double *a = s.v[i], *b = s.v[(i + 1) % n], *c = s.v[(i + 2) % n];
            if (std::hypot(b[0] - a[0], b[1] - a[1]) < 0.5 * b2_linearSlop)
                return am_sdk_fail(err, AM_ERR_INPUT,
                                   "%s: polygon vertices %u and %u are closer than %g m", what, i,
                                   (i + 1) % n, 0.5 * b2_linearSlop);
            double c2 = box2d_cross(a, b, c);
            int sg = c2 > 1e-12 ? 1 : (c2 < -1e-12 ? -1 : 0);
            if (sg == 0 || (sign != 0 && sg != sign))
                return am_sdk_fail(err, AM_ERR_INPUT, "%s: polygon is not strictly convex at vertex %u",
                                   what, (i + 1) % n);
            sign = sg;
            area2 += s.v[i][0] * b[1] - b[0] * s.v[i][1];
        }
        if (std::fabs(area2) * 0.5 < 10.0 * b2_epsilon)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: polygon area is too small", what);
        b2Vec2 pts[b2_maxPolygonVertices];
        for (uint32_t i = 0; i < n; i++)
            pts[i].Set((float)s.v[i][0], (float)s.v[i][1]);
        g.poly.Set(pts, (int32)n);
        if (g.poly.m_count != (int32)n)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: polygon is degenerate for Box2D", what);
        g.poly.m_radius = r; /* drop Box2D's default skin */
        g.shape = &g.poly;
        return AM_OK;
    }
    case AM_SHAPE_CHAIN: {
        if (!obstacle)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: chain shapes are for obstacles only", what);
        const uint32_t n = s.n;
        if (n < 2 || !s.chain)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: a chain needs at least 2 points", what);
        std::vector<b2Vec2> pts(n);
        for (uint32_t i = 0; i < n; i++) {
            if (!box2d_finite(s.chain[i][0]) || !box2d_finite(s.chain[i][1]))
                return am_sdk_fail(err, AM_ERR_INPUT, "%s: chain point %u is not finite", what, i);
            pts[i].Set((float)s.chain[i][0], (float)s.chain[i][1]);
            if (i > 0 && b2DistanceSquared(pts[i - 1], pts[i]) <= b2_linearSlop * b2_linearSlop)
                return am_sdk_fail(err, AM_ERR_INPUT,
                                   "%s: chain points %u and %u are closer than %g m (Box2D)", what,
                                   i - 1, i, (double)b2_linearSlop);
        }
        g.chain.reset(new b2ChainShape);
        g.chain->CreateChain(pts.data(), (int32)n, pts[0], pts[n - 1]);
        g.chain->m_radius = r;
        g.shape = g.chain.get();
        g.children = g.chain->GetChildCount();
        return AM_OK;
    }
    }
    return am_sdk_fail(err, AM_ERR_INPUT, "%s: unknown shape type %d", what, (int)s.type);
}

b2Transform box2d_xf(const am_pose &p)
{
    return b2Transform(b2Vec2((float)p.x, (float)p.y), b2Rot((float)p.theta));
}

double box2d_wrap(double a)
{
    a = std::remainder(a, 2.0 * M_PI); /* [-pi, pi] */
    return a <= -M_PI ? a + 2.0 * M_PI : a;
}

/* ---- the instance -------------------------------------------------------------- */

struct box2d_body {
    std::string name;
    box2d_geom geom;
    double mass;
    double com[2];
    double inertia;
};

struct box2d_obstacle {
    std::string name;
    box2d_geom geom;
    b2AABB aabb;      /* of the whole obstacle */
    uint32_t part0;   /* first child AABB in box2d_sim::part_aabb */
};

struct box2d_sim {
    box2d_params p;
    b2Vec2 gravity;
    std::vector<box2d_body> bodies;
    std::vector<am_sim_joint> joints;
    std::vector<uint8_t> jointed; /* n_bodies^2: 1 if a joint links the pair */
    /* per joint, the bodies its motor turns: body_b's side of the tree cut
     * at the joint (just body_b if the joints make a loop) */
    std::vector<std::vector<uint32_t>> beyond;
    std::vector<box2d_obstacle> obstacles;
    std::vector<b2AABB> part_aabb; /* per child of multi-child (chain) obstacles */
    /* query scratch, one thread per instance */
    std::vector<b2Transform> xf;
    std::vector<b2AABB> aabb;
    std::vector<uint32_t> near; /* obstacles near the robot; capacity reserved, never grows */
    /* What the last queries computed, reused while a body stays where it
     * was (a robot's checks move a few bodies at a time: a leg's swing is
     * checked at several samples with the rest of the robot still). A body's
     * pose, compared bit for bit, keeps its transform and box; its version
     * changes whenever its pose does, and a pair's narrow-phase verdict
     * (b2TestOverlap, a pure function of the two shapes and transforms)
     * holds while both versions are those it was computed at. */
    std::vector<am_pose> placed;   /* the pose xf and aabb are of */
    std::vector<uint64_t> version; /* per body; 0: not placed yet */
    uint64_t next_version = 1;
    std::vector<uint64_t> moved_at; /* per body: its version if the last placing moved it */
    struct verdict {
        uint64_t va = 0, vb = 0; /* versions it holds for (obstacles: vb unused) */
        uint8_t boxes = 0;       /* body pairs: the two AABBs overlap */
        uint8_t hit = 0;         /* 0, 1, or VERDICT_UNKNOWN: not tested yet */
    };
    bool memo = false;                 /* the tables below exist (small models) */
    std::vector<verdict> body_pair;    /* n_bodies^2, [i * nb + j] for i < j */
    std::vector<verdict> body_obstacle; /* n_bodies * n_obstacles */
    /* Per body, the obstacles whose AABB overlaps its AABB, in index order,
     * as of version near_version[i]: n_near[i] of them at
     * near_of[i * n_obstacles]. */
    std::vector<uint32_t> near_of, n_near;
    std::vector<uint64_t> near_version;
};

extern const am_sim_def box2d_def;

constexpr uint8_t VERDICT_UNKNOWN = 2;

am_status box2d_read_params(const am_params *params, box2d_params &p, am_error *err)
{
    double v[P_COUNT] = {};
    if (am_status st = am_sdk_read_params(&box2d_def.header, params, v, err))
        return st;
    p.dt = v[P_TIME_STEP];
    p.vel_iters = (int)v[P_VEL_ITERS];
    p.pos_iters = (int)v[P_POS_ITERS];
    p.gain = v[P_MOTOR_GAIN];
    p.max_speed = v[P_MAX_SPEED];
    p.settle = v[P_SETTLE];
    p.measure = v[P_MEASURE];
    p.drift = v[P_DRIFT];
    p.kp = v[P_KP];
    p.kd = v[P_KD];
    p.angle_tol = v[P_ANGLE_TOL];
    p.sat_time = v[P_SAT_TIME];
    p.friction = v[P_FRICTION];
    p.settle_damping = v[P_SETTLE_DAMPING];
    p.tq_dt = v[P_TQ_TIME_STEP];
    p.tq_vel_iters = (int)v[P_TQ_VEL_ITERS];
    p.tq_pos_iters = (int)v[P_TQ_POS_ITERS];
    return AM_OK;
}

std::string box2d_name(const char *name, const char *kind, size_t i)
{
    char buf[64];
    if (name && *name)
        return std::string(kind) + " '" + name + "'";
    snprintf(buf, sizeof buf, "%s %zu", kind, i);
    return buf;
}

am_status box2d_build(box2d_sim &s, const am_sim_model *m, am_error *err)
{
    if ((m->n_bodies && !m->bodies) || (m->n_joints && !m->joints) ||
        (m->n_obstacles && !m->obstacles))
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: model has counts without arrays");
    if (m->n_bodies > 4096 || m->n_obstacles > (1u << 20) || m->n_joints > 4096)
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: model is too large");
    if (!box2d_finite(m->gravity[0]) || !box2d_finite(m->gravity[1]))
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: gravity is not finite");
    s.gravity.Set((float)m->gravity[0], (float)m->gravity[1]);

    const size_t nb = m->n_bodies;
    s.bodies.resize(nb);
    for (size_t i = 0; i < nb; i++) {
        const am_sim_body &b = m->bodies[i];
        box2d_body &d = s.bodies[i];
        d.name = box2d_name(b.name, "body", i);
        am_status st = box2d_build_shape(b.shape, false, d.name.c_str(), d.geom, err);
        if (st != AM_OK)
            return st;
        if (!box2d_finite(b.mass) || b.mass <= 0.0 || !box2d_finite(b.inertia) ||
            b.inertia <= 0.0)
            return am_sdk_fail(err, AM_ERR_INPUT,
                               "%s: mass (%g kg) and inertia (%g kg*m^2) must be > 0",
                               d.name.c_str(), b.mass, b.inertia);
        if (!box2d_finite(b.com[0]) || !box2d_finite(b.com[1]))
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: centre of mass is not finite",
                               d.name.c_str());
        d.mass = b.mass;
        d.com[0] = b.com[0];
        d.com[1] = b.com[1];
        d.inertia = b.inertia;
    }

    s.joints.assign(m->joints, m->joints + m->n_joints);
    s.jointed.assign(nb * nb, 0);
    for (size_t j = 0; j < m->n_joints; j++) {
        const am_sim_joint &J = m->joints[j];
        if (J.body_a >= nb || J.body_b >= nb || J.body_a == J.body_b)
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: joint %zu links bodies %u and %u (%zu bodies)",
                               j, J.body_a, J.body_b, nb);
        if (!box2d_finite(J.anchor_a[0]) || !box2d_finite(J.anchor_a[1]) ||
            !box2d_finite(J.anchor_b[0]) || !box2d_finite(J.anchor_b[1]) || !box2d_finite(J.ref))
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: joint %zu has a non-finite anchor or ref", j);
        if (!box2d_finite(J.lower) || !box2d_finite(J.upper) || J.lower > J.upper ||
            J.upper - J.lower >= 2.0 * M_PI)
            return am_sdk_fail(err, AM_ERR_INPUT,
                               "box2d: joint %zu range [%g, %g] rad must be ordered and under 2*pi",
                               j, J.lower, J.upper);
        if (!box2d_finite(J.max_torque) || J.max_torque < 0.0)
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: joint %zu max_torque %g must be >= 0", j,
                               J.max_torque);
        s.jointed[J.body_a * nb + J.body_b] = 1;
        s.jointed[J.body_b * nb + J.body_a] = 1;
    }

    s.beyond.resize(m->n_joints);
    for (size_t j = 0; j < m->n_joints; j++) {
        std::vector<uint8_t> seen(nb, 0);
        std::vector<uint32_t> &side = s.beyond[j];
        side.push_back(m->joints[j].body_b);
        seen[m->joints[j].body_b] = seen[m->joints[j].body_a] = 1;
        bool loop = false;
        for (size_t k = 0; k < side.size(); k++)
            for (size_t i = 0; i < m->n_joints; i++) {
                const am_sim_joint &J = m->joints[i];
                if (i == j || (J.body_a != side[k] && J.body_b != side[k]))
                    continue;
                uint32_t o = J.body_a == side[k] ? J.body_b : J.body_a;
                loop = loop || o == m->joints[j].body_a;
                if (!seen[o]) {
                    seen[o] = 1;
                    side.push_back(o);
                }
            }
        if (loop)
            side.assign(1, m->joints[j].body_b);
    }

    s.obstacles.resize(m->n_obstacles);
    b2Transform id;
    id.SetIdentity();
    for (size_t k = 0; k < m->n_obstacles; k++) {
        box2d_obstacle &o = s.obstacles[k];
        o.name = box2d_name(m->obstacles[k].name, "obstacle", k);
        am_status st = box2d_build_shape(m->obstacles[k].shape, true, o.name.c_str(), o.geom, err);
        if (st != AM_OK)
            return st;
        o.part0 = (uint32_t)s.part_aabb.size();
        o.geom.shape->ComputeAABB(&o.aabb, id, 0);
        if (o.geom.children > 1) {
            for (int32 c = 0; c < o.geom.children; c++) {
                b2AABB a;
                o.geom.shape->ComputeAABB(&a, id, c);
                s.part_aabb.push_back(a);
                o.aabb.Combine(a);
            }
        }
    }
    s.xf.resize(nb);
    s.aabb.resize(nb);
    s.near.reserve(s.obstacles.size()); /* so overlaps() never allocates */
    s.placed.resize(nb);
    s.version.assign(nb, 0);
    s.moved_at.assign(nb, 0);
    /* The verdict tables only where they are small (a robot on a board);
     * a larger model is queried without them, with the same answers. */
    const size_t cells = nb * nb + nb * s.obstacles.size();
    s.memo = cells <= (1u << 16);
    if (s.memo) {
        s.body_pair.resize(nb * nb);
        s.body_obstacle.resize(nb * s.obstacles.size());
        s.near_of.resize(nb * s.obstacles.size());
        s.n_near.assign(nb, 0);
        s.near_version.assign(nb, 0);
    }
    return AM_OK;
}

am_status box2d_create(const am_host *host, const am_params *params, const am_sim_model *model,
                       void **out, am_error *err)
{
    (void)host; /* nothing to log: errors go to err */
    if (!out)
        return am_sdk_fail(err, AM_ERR_INTERNAL, "box2d: create without an output pointer");
    *out = nullptr;
    if (!model)
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: create without a model");
    try {
        std::unique_ptr<box2d_sim> s(new box2d_sim);
        am_status st = box2d_read_params(params, s->p, err);
        if (st == AM_OK)
            st = box2d_build(*s, model, err);
        if (st != AM_OK)
            return st;
        *out = s.release();
        return AM_OK;
    } catch (const std::bad_alloc &) {
        return am_sdk_fail(err, AM_ERR_NOMEM, "box2d: out of memory");
    } catch (...) {
        return am_sdk_fail(err, AM_ERR_INTERNAL, "box2d: unexpected exception in create");
    }
}

void box2d_destroy(void *inst) { delete static_cast<box2d_sim *>(inst); }

/* ---- interference -------------------------------------------------------------- */

bool box2d_ignored(const am_sim_pair *ignore, size_t n, uint32_t a, uint32_t b)
{
    for (size_t i = 0; i < n; i++)
        if ((ignore[i].a == a && ignore[i].b == b) || (ignore[i].a == b && ignore[i].b == a))
            return true;
    return false;
}

/* Transforms and AABBs of every body at poses (kept for a body whose pose
 * is bit for bit the one they were computed at); false if a pose is not
 * finite. */
bool box2d_place(box2d_sim &s, const am_pose *poses)
{
    for (size_t i = 0; i < s.bodies.size(); i++) {
        const am_pose &p = poses[i];
        if (s.version[i] && std::memcmp(&s.placed[i], &p, sizeof p) == 0) {
            s.moved_at[i] = 0; /* stayed */
            continue;
        }
        if (!box2d_finite(p.x) || !box2d_finite(p.y) || !std::isfinite(p.theta))
            return false;
        s.xf[i] = box2d_xf(p);
        s.bodies[i].geom.shape->ComputeAABB(&s.aabb[i], s.xf[i], 0);
        s.placed[i] = p;
        s.version[i] = s.next_version++;
        s.moved_at[i] = s.version[i];
    }
    return true;
}

/* b2TestOverlap of bodies i < j at their placed transforms, or the verdict
 * kept from when both were where they are now. */
bool box2d_bodies_overlap(box2d_sim &s, uint32_t i, uint32_t j)
{
    const uint32_t nb = (uint32_t)s.bodies.size();
    box2d_sim::verdict *v = s.memo ? &s.body_pair[i * nb + j] : nullptr;
    if (v && v->va == s.version[i] && v->vb == s.version[j] && v->hit != VERDICT_UNKNOWN)
        return v->hit;
    bool hit = b2TestOverlap(s.bodies[i].geom.shape, 0, s.bodies[j].geom.shape, 0, s.xf[i],
                             s.xf[j]);
    if (v)
        v->hit = (uint8_t)hit; /* box2d_overlaps_memo set the versions */
    return hit;
}

/* Body i against obstacle k, the part boxes and narrow phase of each child;
 * or the verdict kept from when body i was where it is now. */
bool box2d_body_hits_obstacle(box2d_sim &s, uint32_t i, uint32_t k)
{
    box2d_sim::verdict *v = s.memo ? &s.body_obstacle[(size_t)i * s.obstacles.size() + k] : nullptr;
    if (v && v->va == s.version[i])
        return v->hit;
    const box2d_obstacle &o = s.obstacles[k];
    const b2Shape *si = s.bodies[i].geom.shape;
    const b2AABB &ai = s.aabb[i];
    b2Transform id;
    id.SetIdentity();
    bool hit = false;
    for (int32 c = 0; c < o.geom.children && !hit; c++) {
        if (o.geom.children > 1 && !b2TestOverlap(ai, s.part_aabb[o.part0 + c]))
            continue;
        hit = b2TestOverlap(si, 0, o.geom.shape, c, s.xf[i], id);
    }
    if (v)
        *v = {s.version[i], 0, 0, (uint8_t)hit};
    return hit;
}

/* b2TestOverlap(a, b) for boxes: the same comparisons, without branches. */
inline bool box2d_boxes_overlap(const b2AABB &a, const b2AABB &b)
{
    return !((b.lowerBound.x - a.upperBound.x > 0.0f) | (b.lowerBound.y - a.upperBound.y > 0.0f) |
             (a.lowerBound.x - b.upperBound.x > 0.0f) | (a.lowerBound.y - b.upperBound.y > 0.0f));
}

/* box2d_overlaps on a small model: what a body's last pose gave is kept
 * (its obstacle boxes, its pair boxes, its narrow-phase verdicts), so a
 * query costs the bodies that moved. The same pairs, in the same order, as
 * the plain loop below: a body's box overlaps an obstacle's only if the
 * box around all bodies does, so the near list is only a shortcut. */
size_t box2d_overlaps_memo(box2d_sim &s, const am_sim_pair *ignore, size_t n_ignore,
                           am_sim_pair *out, size_t cap)
{
    const uint32_t nb = (uint32_t)s.bodies.size();
    const uint32_t no = (uint32_t)s.obstacles.size();
    size_t found = 0;
    /* The obstacles near the moved bodies, for their lists. */
    std::vector<uint32_t> &near = s.near;
    near.clear();
    bool moved = false;
    b2AABB all;
    for (uint32_t i = 0; i < nb; i++)
        if (s.near_version[i] != s.version[i]) {
            all = moved ? (all.Combine(s.aabb[i]), all) : s.aabb[i];
            moved = true;
        }
    if (moved)
        for (uint32_t k = 0; k < no; k++)
            if (box2d_boxes_overlap(all, s.obstacles[k].aabb))
                near.push_back(k);
    for (uint32_t i = 0; i < nb; i++) {
        const b2AABB &ai = s.aabb[i];
        uint32_t *list = &s.near_of[(size_t)i * no];
        if (s.near_version[i] != s.version[i]) {
            uint32_t n = 0;
            for (uint32_t k : near)
                if (box2d_boxes_overlap(ai, s.obstacles[k].aabb))
                    list[n++] = k;
            s.n_near[i] = n;
            s.near_version[i] = s.version[i];
        }
        for (uint32_t j = i + 1; j < nb; j++) {
            if (s.jointed[i * nb + j])
                continue;
            box2d_sim::verdict &v = s.body_pair[i * nb + j];
            if (v.va != s.version[i] || v.vb != s.version[j]) {
                v = {s.version[i], s.version[j], (uint8_t)box2d_boxes_overlap(ai, s.aabb[j]),
                     VERDICT_UNKNOWN};
            }
            if (!v.boxes || box2d_ignored(ignore, n_ignore, i, j))
                continue;
            if (box2d_bodies_overlap(s, i, j)) {
                if (found < cap)
                    out[found] = am_sim_pair{i, j};
                found++;
            }
        }
        for (uint32_t e = 0; e < s.n_near[i]; e++) {
            const uint32_t k = list[e];
            if (box2d_ignored(ignore, n_ignore, i, nb + k))
                continue;
            if (box2d_body_hits_obstacle(s, i, k)) {
                if (found < cap)
                    out[found] = am_sim_pair{i, nb + k};
                found++;
            }
        }
    }
    return found;
}

am_status box2d_overlaps(void *inst, const am_pose *poses, const am_sim_pair *ignore,
                         size_t n_ignore, am_sim_pair *out, size_t cap, size_t *n_found)
{
    box2d_sim *s = static_cast<box2d_sim *>(inst);
    if (n_found)
        *n_found = 0;
    if (!s || !n_found || (!poses && !s->bodies.empty()) || (!ignore && n_ignore) ||
        (!out && cap))
        return AM_ERR_INPUT;
    if (!box2d_place(*s, poses))
        return AM_ERR_INPUT;
    /* The kept verdicts pay only when some body stayed where it was (a
     * leg's swing); when every body moved (a body move), keeping them
     * costs more than it saves, and the plain loop gives the same pairs
     * (what it does not keep is keyed to versions that no longer hold). */
    bool some_stayed = false;
    for (size_t i = 0; i < s->bodies.size() && !some_stayed; i++)
        some_stayed = s->version[i] != s->moved_at[i];
    if (s->memo && some_stayed) {
        *n_found = box2d_overlaps_memo(*s, ignore, n_ignore, out, cap);
        return AM_OK;
    }
    const uint32_t nb = (uint32_t)s->bodies.size();
    const uint32_t no = (uint32_t)s->obstacles.size();
    size_t found = 0;
    /* The obstacles near the robot at all: an obstacle whose box misses the
     * box around every body misses each body's box, so the others need no
     * test per body (the pairs found are the same). */
    std::vector<uint32_t> &near = s->near;
    near.clear();
    if (nb > 0) {
        b2AABB all = s->aabb[0];
        for (uint32_t i = 1; i < nb; i++)
            all.Combine(s->aabb[i]);
        for (uint32_t k = 0; k < no; k++)
            if (b2TestOverlap(all, s->obstacles[k].aabb))
                near.push_back(k);
    }
    /* Bodies in index order, partners in index order: pairs come out sorted. */
    for (uint32_t i = 0; i < nb; i++) {
        const b2AABB &ai = s->aabb[i];
        for (uint32_t j = i + 1; j < nb; j++) {
            if (s->jointed[i * nb + j] || !b2TestOverlap(ai, s->aabb[j]) ||
                box2d_ignored(ignore, n_ignore, i, j))
                continue;
            if (box2d_bodies_overlap(*s, i, j)) {
                if (found < cap)
                    out[found] = am_sim_pair{i, j};
                found++;
            }
        }
        for (uint32_t k : near) {
            if (!b2TestOverlap(ai, s->obstacles[k].aabb) ||
                box2d_ignored(ignore, n_ignore, i, nb + k))
                continue;
            if (box2d_body_hits_obstacle(*s, i, k)) {
                if (found < cap)
                    out[found] = am_sim_pair{i, nb + k};
                found++;
            }
        }
    }
    *n_found = found;
    return AM_OK;
}

am_status box2d_distance(void *inst, const am_pose *poses, uint32_t a, uint32_t b, double *out)
{
    box2d_sim *s = static_cast<box2d_sim *>(inst);
    if (!s || !out)
        return AM_ERR_INPUT;
    const size_t nb = s->bodies.size(), n = nb + s->obstacles.size();
    if (a >= n || b >= n || a == b || (!poses && nb))
        return AM_ERR_INPUT;
    const box2d_geom *g[2];
    b2Transform xf[2];
    const uint32_t item[2] = {a, b};
    for (int k = 0; k < 2; k++) {
        if (item[k] < nb) {
            const am_pose &p = poses[item[k]];
            if (!box2d_finite(p.x) || !box2d_finite(p.y) || !std::isfinite(p.theta))
                return AM_ERR_INPUT;
            g[k] = &s->bodies[item[k]].geom;
            xf[k] = box2d_xf(p);
        } else {
            g[k] = &s->obstacles[item[k] - nb].geom;
            xf[k].SetIdentity();
        }
    }
    double best = INFINITY;
    for (int32 ca = 0; ca < g[0]->children; ca++) {
        for (int32 cb = 0; cb < g[1]->children; cb++) {
            b2DistanceInput in;
            in.proxyA.Set(g[0]->shape, ca);
            in.proxyB.Set(g[1]->shape, cb);
            in.transformA = xf[0];
            in.transformB = xf[1];
            in.useRadii = true;
            b2SimplexCache cache;
            cache.count = 0;
            b2DistanceOutput o;
            b2Distance(&o, &cache, &in);
            if (o.distance < best)
                best = o.distance;
        }
    }
    *out = best < 10.0 * b2_epsilon ? 0.0 : best; /* b2TestOverlap's threshold */
    return AM_OK;
}

/* ---- dynamic replay --------------------------------------------------------------- */

struct box2d_replay {
    const box2d_sim *sim = nullptr;
    std::unique_ptr<b2World> world;
    b2Body *ground = nullptr;
    std::vector<b2Body *> body;
    std::vector<b2RevoluteJoint *> joint;
    std::vector<b2RevoluteJoint *> grasp;
    std::vector<am_sim_grasp> grasp_def;
    /* scratch for replay_drive, sized at begin */
    std::vector<double> q0;
    std::vector<double> qt; /* targets brought next to each joint's range */
    std::vector<b2Vec2> com0;
    std::vector<am_pose> fk;
    std::vector<uint8_t> known;
    std::vector<double> applied; /* the torque drive's last command per joint */
    std::vector<double> pd_scale; /* per joint, the implicit PD's gain factor (box2d_drive) */
    std::vector<long> sat_run; /* steps each joint has been at its torque limit, carried over drives */
    bool motors = true;        /* the joints' velocity motors are on */
};

/* Propagate poses along the joints from the bodies already known. With
 * target == nullptr only angles change: each joint angle is brought into the
 * 2*pi window centred on its range (unwrap). With targets, bodies get the
 * pose the joints at target would give them (forward kinematics). */
void box2d_propagate(const box2d_sim &s, std::vector<am_pose> &pose, std::vector<uint8_t> &known,
                     const double *target)
{
    bool changed = true;
    while (changed) {
        changed = false;
        for (size_t j = 0; j < s.joints.size(); j++) {
            const am_sim_joint &J = s.joints[j];
            bool ka = known[J.body_a], kb = known[J.body_b];
            if (ka == kb)
                continue;
            const double mid = 0.5 * (J.lower + J.upper);
            if (ka) {
                const am_pose &A = pose[J.body_a];
                am_pose &B = pose[J.body_b];
                if (target) {
                    B.theta = A.theta + J.ref + target[j];
                    double ca = std::cos(A.theta), sa = std::sin(A.theta);
                    double cb = std::cos(B.theta), sb = std::sin(B.theta);
                    B.x = A.x + ca * J.anchor_a[0] - sa * J.anchor_a[1] -
                          (cb * J.anchor_b[0] - sb * J.anchor_b[1]);
                    B.y = A.y + sa * J.anchor_a[0] + ca * J.anchor_a[1] -
                          (sb * J.anchor_b[0] + cb * J.anchor_b[1]);
                } else {
                    double q = B.theta - A.theta - J.ref;
                    B.theta = A.theta + J.ref + mid + box2d_wrap(q - mid);
                }
                known[J.body_b] = 1;
            } else {
                const am_pose &B = pose[J.body_b];
                am_pose &A = pose[J.body_a];
                if (target) {
                    A.theta = B.theta - J.ref - target[j];
                    double ca = std::cos(A.theta), sa = std::sin(A.theta);
                    double cb = std::cos(B.theta), sb = std::sin(B.theta);
                    A.x = B.x + cb * J.anchor_b[0] - sb * J.anchor_b[1] -
                          (ca * J.anchor_a[0] - sa * J.anchor_a[1]);
                    A.y = B.y + sb * J.anchor_b[0] + cb * J.anchor_b[1] -
                          (sa * J.anchor_a[0] + ca * J.anchor_a[1]);
                } else {
                    double q = B.theta - A.theta - J.ref;
                    A.theta = B.theta - J.ref - mid - box2d_wrap(q - mid);
                }
                known[J.body_a] = 1;
            }
            changed = true;
        }
    }
}

/* Seed from the grasped bodies (in grasp order), then from any body left. */
void box2d_solve_tree(const box2d_sim &s, const std::vector<am_sim_grasp> &grasps,
                      std::vector<am_pose> &pose, std::vector<uint8_t> &known,
                      const double *target)
{
    std::fill(known.begin(), known.end(), 0);
    for (const am_sim_grasp &g : grasps) {
        if (!known[g.body]) {
            known[g.body] = 1;
            box2d_propagate(s, pose, known, target);
        }
    }
    for (size_t i = 0; i < known.size(); i++) {
        if (!known[i]) {
            known[i] = 1;
            box2d_propagate(s, pose, known, target);
        }
    }
}

am_status box2d_check_grasps(const box2d_sim &s, const am_sim_grasp *grasps, size_t n,
                             am_error *err)
{
    if (n && !grasps)
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: %zu grasps without an array", n);
    for (size_t i = 0; i < n; i++) {
        const am_sim_grasp &g = grasps[i];
        if (g.body >= s.bodies.size())
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: grasp %zu names body %u of %zu", i,
                               g.body, s.bodies.size());
        if (!box2d_finite(g.local[0]) || !box2d_finite(g.local[1]) || !box2d_finite(g.at[0]) ||
            !box2d_finite(g.at[1]))
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: grasp %zu has a non-finite point", i);
    }
    return AM_OK;
}

/* Replace the grasp joints. Only the reserves can throw, and they come
 * before any change, so a failure leaves the old grasps in place. */
void box2d_set_grasps(box2d_replay &r, const am_sim_grasp *grasps, size_t n)
{
    r.grasp.reserve(n);
    r.grasp_def.reserve(n);
    for (b2RevoluteJoint *j : r.grasp)
        r.world->DestroyJoint(j);
    r.grasp.clear();
    r.grasp_def.assign(grasps, grasps + n);
    for (size_t i = 0; i < n; i++) {
        b2RevoluteJointDef d;
        d.bodyA = r.ground;
        d.bodyB = r.body[grasps[i].body];
        d.localAnchorA.Set((float)grasps[i].at[0], (float)grasps[i].at[1]);
        d.localAnchorB.Set((float)grasps[i].local[0], (float)grasps[i].local[1]);
        d.collideConnected = false;
        r.grasp.push_back(static_cast<b2RevoluteJoint *>(r.world->CreateJoint(&d)));
    }
}

am_status box2d_replay_begin(void *inst, const am_pose *poses, const am_sim_grasp *grasps,
                             size_t n_grasps, void **out, am_error *err)
{
    const box2d_sim *s = static_cast<const box2d_sim *>(inst);
    if (!out)
        return am_sdk_fail(err, AM_ERR_INTERNAL, "box2d: replay_begin without an output pointer");
    *out = nullptr;
    if (!s || (!poses && !s->bodies.empty()))
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: replay_begin without instance or poses");
    const size_t nb = s->bodies.size(), nj = s->joints.size();
    for (size_t i = 0; i < nb; i++)
        if (!box2d_finite(poses[i].x) || !box2d_finite(poses[i].y) ||
            !box2d_finite(poses[i].theta))
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: pose of %s is not finite",
                               s->bodies[i].name.c_str());
    am_status st = box2d_check_grasps(*s, grasps, n_grasps, err);
    if (st != AM_OK)
        return st;
    try {
        std::unique_ptr<box2d_replay> r(new box2d_replay);
        r->sim = s;
        r->q0.resize(nj);
        r->qt.resize(nj);
        r->com0.resize(nb);
        r->fk.assign(poses, poses + nb);
        r->known.resize(nb);
        r->sat_run.assign(nj, 0);
        r->applied.assign(nj, 0.0);
        r->pd_scale.assign(nj, 1.0);
        /* Poses may carry angles wrapped anywhere; bring each joint angle
         * next to its range so the limits do not fight a 2*pi jump. */
        std::vector<am_sim_grasp> gv(grasps, grasps + n_grasps);
        box2d_solve_tree(*s, gv, r->fk, r->known, nullptr);

        r->world.reset(new b2World(s->gravity));
        r->world->SetAllowSleeping(false); /* a sleeping island stops updating motor impulses */
        r->world->SetContinuousPhysics(false);
        b2BodyDef gd;
        r->ground = r->world->CreateBody(&gd);
        r->body.resize(nb);
        for (size_t i = 0; i < nb; i++) {
            const box2d_body &B = s->bodies[i];
            b2BodyDef bd;
            bd.type = b2_dynamicBody;
            bd.position.Set((float)r->fk[i].x, (float)r->fk[i].y);
            bd.angle = (float)r->fk[i].theta;
            /* No fixture: the dynamic world has no contacts, and a body
             * without shapes costs the broad-phase nothing each step. */
            b2Body *b = r->world->CreateBody(&bd);
            b2MassData md;
            md.mass = (float)B.mass;
            md.center.Set((float)B.com[0], (float)B.com[1]);
            /* Box2D wants the inertia about the body origin */
            md.I = (float)(B.inertia + B.mass * (B.com[0] * B.com[0] + B.com[1] * B.com[1]));
            b->SetMassData(&md);
            r->body[i] = b;
        }
        r->joint.resize(nj);
        for (size_t j = 0; j < nj; j++) {
            const am_sim_joint &J = s->joints[j];
            b2RevoluteJointDef d;
            d.bodyA = r->body[J.body_a];
            d.bodyB = r->body[J.body_b];
            d.localAnchorA.Set((float)J.anchor_a[0], (float)J.anchor_a[1]);
            d.localAnchorB.Set((float)J.anchor_b[0], (float)J.anchor_b[1]);
            d.referenceAngle = (float)J.ref;
            d.enableLimit = true;
            d.lowerAngle = (float)J.lower;
            d.upperAngle = (float)J.upper;
            d.enableMotor = true;
            d.maxMotorTorque = (float)J.max_torque;
            d.motorSpeed = 0.0f;
            d.collideConnected = false;
            r->joint[j] = static_cast<b2RevoluteJoint *>(r->world->CreateJoint(&d));
        }
        box2d_set_grasps(*r, grasps, n_grasps);
        *out = r.release();
        return AM_OK;
    } catch (const std::bad_alloc &) {
        return am_sdk_fail(err, AM_ERR_NOMEM, "box2d: out of memory");
    } catch (...) {
        return am_sdk_fail(err, AM_ERR_INTERNAL, "box2d: unexpected exception in replay_begin");
    }
}

am_status box2d_replay_grasps(void *replay, const am_sim_grasp *grasps, size_t n_grasps,
                              am_error *err)
{
    box2d_replay *r = static_cast<box2d_replay *>(replay);
    if (!r)
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: replay_grasps without a replay");
    am_status st = box2d_check_grasps(*r->sim, grasps, n_grasps, err);
    if (st != AM_OK)
        return st;
    try {
        box2d_set_grasps(*r, grasps, n_grasps);
        return AM_OK;
    } catch (const std::bad_alloc &) {
        return am_sdk_fail(err, AM_ERR_NOMEM, "box2d: out of memory");
    } catch (...) {
        return am_sdk_fail(err, AM_ERR_INTERNAL, "box2d: unexpected exception in replay_grasps");
    }
}

/* One drive, either controller (am_sim_drive): replay_drive is the velocity
 * motors' case of it. */
am_status box2d_drive(box2d_replay *r, const am_sim_drive &in, am_sim_drive_out &out,
                      am_error *err)
{
    const box2d_sim &s = *r->sim;
    const box2d_params &p = s.p;
    const size_t nb = r->body.size(), nj = r->joint.size();
    const double *target = in.target;
    if (nj && (!target || !out.torque))
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: replay_drive needs %zu targets and torques",
                           nj);
    const double *ff0 = in.torque_from, *ff1 = in.torque_to ? in.torque_to : in.torque_from;
    for (size_t j = 0; j < nj; j++) {
        if (!box2d_finite(target[j]))
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: target of joint %zu is not finite", j);
        if (ff0 && (!box2d_finite(ff0[j]) || !box2d_finite(ff1[j])))
            return am_sdk_fail(err, AM_ERR_INPUT, "box2d: feedforward of joint %zu is not finite",
                               j);
    }
    double duration = in.duration, settle = in.settle;
    if (settle < 0.0)
        settle = p.settle;
    const bool torque_mode = ff0 != nullptr;
    const double h = torque_mode ? p.tq_dt : p.dt; /* the step, s */
    const int vel_iters = torque_mode ? p.tq_vel_iters : p.vel_iters;
    const int pos_iters = torque_mode ? p.tq_pos_iters : p.pos_iters;
    if (!std::isfinite(duration) || duration < 0.0 || !std::isfinite(settle) ||
        (duration + settle) / h > 1e7)
        return am_sdk_fail(err, AM_ERR_INPUT,
                           "box2d: replay_drive duration %g s and settle %g s must be >= 0 and "
                           "under 1e7 steps",
                           duration, settle);

    /* Velocity motors: each joint's motor at its limit. Torque drive: the
     * motor is the joint's damper, solved with the constraints (implicitly,
     * so stable at any step), at most joint_friction, at the planned rate. */
    if (torque_mode == r->motors) { /* the controller changes */
        for (size_t j = 0; j < nj; j++)
            r->joint[j]->SetMaxMotorTorque(torque_mode ? (float)std::fmin(p.friction,
                                                                           s.joints[j].max_torque)
                                                       : (float)s.joints[j].max_torque);
        for (b2Body *B : r->body) { /* the velocity motors had no damping */
            B->SetLinearDamping(0.0f);
            B->SetAngularDamping(0.0f);
        }
        r->motors = !torque_mode;
    }
    const float dt = (float)h, inv_dt = 1.0f / dt;
    const long n_drive = (long)std::ceil(duration / h - 1e-9);
    const long n_settle = (long)std::ceil(settle / h - 1e-9);
    const long n_total = n_drive + n_settle > 0 ? n_drive + n_settle : 1;
    long n_meas = (long)std::ceil(p.measure * (double)n_settle);
    if (n_meas < 1)
        n_meas = 1;
    const long meas_from = n_total - n_meas;

    for (size_t j = 0; j < nj; j++) {
        /* the joint angles start in the 2*pi window centred on their range
         * (replay_begin); take the targets there too, so a target given
         * wrapped the other way does not send the joint round the long way */
        const double mid = 0.5 * (s.joints[j].lower + s.joints[j].upper);
        r->qt[j] = mid + box2d_wrap(target[j] - mid);
        r->q0[j] = r->joint[j]->GetJointAngle();
        out.torque[j] = 0.0;
    }
    /* The PD term is explicit (computed before the step), so a stiff or
     * well-damped one makes light links ring. Backward Euler on the joint's
     * relative inertia I scales it by 1 / (1 + (kd dt + kp dt^2) / I), which
     * would make one joint stable at any gains; I is the least the joint can
     * meet, the bodies beyond it against body_a alone, both about the anchor
     * (1/I = 1/I_beyond + 1/I_a). Joints coupled through a closed loop still
     * ring at higher damping: hence the gentle pd_damping and the implicit
     * dampers below. */
    for (size_t j = 0; torque_mode && j < nj; j++) {
        const b2Vec2 a = r->joint[j]->GetAnchorB();
        auto about = [&](const b2Body *B) {
            return (double)B->GetInertia() -
                   (double)B->GetMass() * B->GetLocalCenter().LengthSquared() +
                   (double)B->GetMass() * (B->GetWorldCenter() - a).LengthSquared();
        };
        double Ib = 0.0;
        for (uint32_t k : s.beyond[j])
            Ib += about(r->body[k]);
        const double Ia = about(r->joint[j]->GetBodyA());
        const double I = Ia * Ib / (Ia + Ib);
        r->pd_scale[j] = 1.0 / (1.0 + (p.kd * h + p.kp * h * h) / I);
    }
    const double *qt = r->qt.data();
    double max_force = 0.0;
    long sat_max = 0;
    bool finite = true;
    for (long step = 0; step < n_total; step++) {
        if (torque_mode && (step == 0 || step == n_drive)) {
            /* The joint PD is explicit and must stay gentle to be stable
             * on light links; the settle's damping (Box2D's, implicit) is
             * what a stiffer joint damper would do to a robot whose feet
             * are pinned: slow every body. Zero velocity, zero force: it
             * changes no torque of a still robot. */
            const float c = step < n_drive ? 0.0f : (float)p.settle_damping;
            for (b2Body *B : r->body) {
                B->SetLinearDamping(c);
                B->SetAngularDamping(c);
            }
            /* the joints' dampers only while moving: still, they would
             * hold a torque of their own, which no plan asked for */
            for (size_t j = 0; j < nj; j++)
                r->joint[j]->SetMaxMotorTorque(
                    step < n_drive ? (float)std::fmin(p.friction, s.joints[j].max_torque) : 0.0f);
        }
        const double frac = n_drive > 0 && step + 1 < n_drive ? (double)(step + 1) / n_drive : 1.0;
        for (size_t j = 0; j < nj; j++) {
            b2RevoluteJoint *J = r->joint[j];
            double goal = r->q0[j] + (qt[j] - r->q0[j]) * frac;
            double rate = step < n_drive ? (qt[j] - r->q0[j]) / (n_drive * h) : 0.0;
            if (!torque_mode) {
                double speed = rate + p.gain * (goal - J->GetJointAngle());
                speed = speed > p.max_speed ? p.max_speed
                                            : (speed < -p.max_speed ? -p.max_speed : speed);
                J->SetMotorSpeed((float)speed);
                continue;
            }
            /* feedforward + PD, clamped at the actuator; equal and opposite
             * on the joint's two bodies, as a motor between them would act */
            double tau = ff0[j] + (ff1[j] - ff0[j]) * frac +
                         r->pd_scale[j] * (p.kp * (goal - J->GetJointAngle()) +
                                           p.kd * (rate - J->GetJointSpeed()));
            const double lim = s.joints[j].max_torque;
            if (std::fabs(tau) >= lim) {
                tau = tau > 0 ? lim : -lim;
                r->sat_run[j]++;
            } else {
                r->sat_run[j] = 0;
            }
            if (r->sat_run[j] > sat_max)
                sat_max = r->sat_run[j];
            r->applied[j] = tau;
            J->SetMotorSpeed((float)rate);
            J->GetBodyB()->ApplyTorque((float)tau, false);
            J->GetBodyA()->ApplyTorque((float)-tau, false);
        }
        if (step == meas_from)
            for (size_t i = 0; i < nb; i++)
                r->com0[i] = r->body[i]->GetWorldCenter();
        r->world->Step(dt, vel_iters, pos_iters);
        if (!torque_mode)
            for (size_t j = 0; j < nj; j++) {
                const double lim = s.joints[j].max_torque;
                double t = std::fabs((double)r->joint[j]->GetMotorTorque(inv_dt));
                r->sat_run[j] = t >= 0.999 * lim ? r->sat_run[j] + 1 : 0;
                if (r->sat_run[j] > sat_max)
                    sat_max = r->sat_run[j];
            }
        if (step < meas_from)
            continue;
        for (size_t j = 0; j < nj; j++) {
            /* the motor's torque, or the command plus what a range limit carried */
            double t = torque_mode
                           ? std::fabs(r->applied[j] + (double)r->joint[j]->GetReactionTorque(inv_dt))
                           : std::fabs((double)r->joint[j]->GetMotorTorque(inv_dt));
            if (!std::isfinite(t))
                finite = false;
            else if (t > out.torque[j])
                out.torque[j] = t;
        }
        for (b2RevoluteJoint *g : r->grasp) {
            double f = (double)g->GetReactionForce(inv_dt).Length();
            if (!std::isfinite(f))
                finite = false;
            else if (f > max_force)
                max_force = f;
        }
    }
    out.max_grasp_force = max_force;
    out.sim_time = (double)n_total * h;
    out.fails = 0;
    out.grasp_drift = out.settle_motion = out.place_error = out.angle_error = 0.0;
    out.saturated_time = (double)sat_max * h;

    for (size_t i = 0; i < nb; i++) {
        const b2Vec2 &c = r->body[i]->GetWorldCenter();
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(r->body[i]->GetAngle()))
            return am_sdk_fail(err, AM_ERR_PLUGIN, "box2d: the replay diverged (%s)",
                               s.bodies[i].name.c_str());
    }

    /* Every criterion measured and its bit set on its own, so a caller sees
     * each reason (the old verdict is GRASP | SETTLE | PLACE). */
    const double tol = p.drift;
    double gd = 0.0;
    for (size_t g = 0; g < r->grasp.size(); g++) {
        const am_sim_grasp &G = r->grasp_def[g];
        b2Vec2 w = r->body[G.body]->GetWorldPoint(b2Vec2((float)G.local[0], (float)G.local[1]));
        gd = std::fmax(gd, std::hypot(w.x - G.at[0], w.y - G.at[1]));
    }
    for (size_t j = 0; j < nj; j++)
        gd = std::fmax(gd, (double)(r->joint[j]->GetAnchorA() - r->joint[j]->GetAnchorB()).Length());
    out.grasp_drift = gd;
    if (!finite || gd > tol)
        out.fails |= AM_SIM_FAIL_GRASP;
    for (size_t i = 0; i < nb; i++)
        out.settle_motion =
            std::fmax(out.settle_motion, (double)(r->body[i]->GetWorldCenter() - r->com0[i]).Length());
    if (out.settle_motion > tol)
        out.fails |= AM_SIM_FAIL_SETTLE;
    for (size_t i = 0; i < nb; i++) {
        const b2Vec2 &q = r->body[i]->GetPosition();
        r->fk[i] = am_pose{q.x, q.y, r->body[i]->GetAngle()};
    }
    box2d_solve_tree(s, r->grasp_def, r->fk, r->known, qt);
    for (size_t i = 0; i < nb; i++) {
        const box2d_body &B = s.bodies[i];
        const am_pose &f = r->fk[i];
        double cx = f.x + std::cos(f.theta) * B.com[0] - std::sin(f.theta) * B.com[1];
        double cy = f.y + std::sin(f.theta) * B.com[0] + std::cos(f.theta) * B.com[1];
        const b2Vec2 &c = r->body[i]->GetWorldCenter();
        out.place_error = std::fmax(out.place_error, std::hypot(c.x - cx, c.y - cy));
    }
    if (out.place_error > tol)
        out.fails |= AM_SIM_FAIL_PLACE;
    for (size_t j = 0; j < nj; j++)
        out.angle_error =
            std::fmax(out.angle_error, std::fabs((double)r->joint[j]->GetJointAngle() - qt[j]));
    if (out.angle_error > p.angle_tol)
        out.fails |= AM_SIM_FAIL_ANGLE;
    if (out.saturated_time > p.sat_time)
        out.fails |= AM_SIM_FAIL_SATURATE;
    return AM_OK;
}

am_status box2d_replay_drive(void *replay, const double *target, double duration, double settle,
                             am_sim_replay_out *out, am_error *err)
{
    box2d_replay *r = static_cast<box2d_replay *>(replay);
    if (!r || !out)
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: replay_drive without a replay or output");
    am_sim_drive in = {target, nullptr, nullptr, duration, settle};
    am_sim_drive_out o = {};
    o.torque = out->torque;
    am_status st = box2d_drive(r, in, o, err);
    if (st != AM_OK)
        return st;
    out->max_grasp_force = o.max_grasp_force;
    out->sim_time = o.sim_time;
    /* the 1.0 verdict: pins together, settled, where the joints put it */
    out->held = (o.fails & (AM_SIM_FAIL_GRASP | AM_SIM_FAIL_SETTLE | AM_SIM_FAIL_PLACE)) ? 0 : 1;
    return AM_OK;
}

am_status box2d_replay_drive_ff(void *replay, const am_sim_drive *in, am_sim_drive_out *out,
                                am_error *err)
{
    box2d_replay *r = static_cast<box2d_replay *>(replay);
    if (!r || !in || !out)
        return am_sdk_fail(err, AM_ERR_INPUT, "box2d: replay_drive_ff without a replay or output");
    return box2d_drive(r, *in, *out, err);
}

am_status box2d_replay_poses(void *replay, am_pose *poses)
{
    const box2d_replay *r = static_cast<const box2d_replay *>(replay);
    if (!r || (!poses && !r->body.empty()))
        return AM_ERR_INPUT;
    for (size_t i = 0; i < r->body.size(); i++) {
        const b2Vec2 &q = r->body[i]->GetPosition();
        poses[i] = am_pose{q.x, q.y, box2d_wrap(r->body[i]->GetAngle())};
    }
    return AM_OK;
}

void box2d_replay_end(void *replay) { delete static_cast<box2d_replay *>(replay); }

/* ---- drawing ---------------------------------------------------------------------- */

const uint32_t box2d_body_colour = 0x2f6fbf;
const uint32_t box2d_obstacle_colour = 0x7f7f7f;

uint32_t box2d_rgb(const b2Color &c)
{
    auto ch = [](float v) {
        return (uint32_t)(v <= 0.0f ? 0 : v >= 1.0f ? 255 : (int)(v * 255.0f + 0.5f));
    };
    return ch(c.r) << 16 | ch(c.g) << 8 | ch(c.b);
}

b2Color box2d_color(uint32_t rgb)
{
    return b2Color((float)(rgb >> 16 & 0xff) / 255.0f, (float)(rgb >> 8 & 0xff) / 255.0f,
                   (float)(rgb & 0xff) / 255.0f);
}

/* Forwards Box2D's debug-draw calls to an am_draw_sink. */
class box2d_drawer : public b2Draw {
  public:
    explicit box2d_drawer(const am_draw_sink *sink) : sink_(sink) { SetFlags(e_shapeBit); }

    void DrawPolygon(const b2Vec2 *v, int32 n, const b2Color &c) override { poly(v, n, c, 0); }
    void DrawSolidPolygon(const b2Vec2 *v, int32 n, const b2Color &c) override
    {
        poly(v, n, c, 1);
    }
    void DrawCircle(const b2Vec2 &c, float r, const b2Color &col) override { circle(c, r, col, 0); }
    void DrawSolidCircle(const b2Vec2 &c, float r, const b2Vec2 &axis, const b2Color &col) override
    {
        (void)axis;
        circle(c, r, col, 1);
    }
    void DrawSegment(const b2Vec2 &a, const b2Vec2 &b, const b2Color &c) override
    {
        if (!sink_->segment)
            return;
        const double pa[2] = {a.x, a.y}, pb[2] = {b.x, b.y};
        sink_->segment(sink_->ctx, pa, pb, box2d_rgb(c));
    }
    void DrawTransform(const b2Transform &xf) override { (void)xf; }
    void DrawPoint(const b2Vec2 &p, float size, const b2Color &c) override
    {
        circle(p, 0.5f * size, c, 1);
    }

  private:
    enum { MAX_VERTS = 64 };
    void poly(const b2Vec2 *v, int32 n, const b2Color &c, int filled)
    {
        if (!sink_->polygon || n <= 0 || n > MAX_VERTS)
            return;
        double pts[MAX_VERTS][2];
        for (int32 i = 0; i < n; i++) {
            pts[i][0] = v[i].x;
            pts[i][1] = v[i].y;
        }
        sink_->polygon(sink_->ctx, pts, (uint32_t)n, box2d_rgb(c), filled);
    }
    void circle(const b2Vec2 &c, float r, const b2Color &col, int filled)
    {
        if (!sink_->circle)
            return;
        const double pc[2] = {c.x, c.y};
        sink_->circle(sink_->ctx, pc, r, box2d_rgb(col), filled);
    }
    const am_draw_sink *sink_;
};

/* The outline of a convex polygon (world vertices, counter-clockwise) swept
 * by radius r: each vertex becomes an arc between its edges' outward normals.
 * n == 2 is a capsule (a stadium). Returns the number of points written. */
int32 box2d_rounded(const b2Vec2 *v, int32 n, float r, b2Vec2 *outp, int32 cap)
{
    int32 m = 0;
    for (int32 i = 0; i < n; i++) {
        b2Vec2 prev = v[(i + n - 1) % n], cur = v[i], next = v[(i + 1) % n];
        b2Vec2 e0 = cur - prev, e1 = next - cur;
        /* outward normal of a CCW edge e is (e.y, -e.x), at angle atan2(-e.x, e.y) */
        double a0 = std::atan2(-(double)e0.x, (double)e0.y);
        double a1 = std::atan2(-(double)e1.x, (double)e1.y);
        double sweep = a1 - a0;
        while (sweep < 0.0)
            sweep += 2.0 * M_PI;
        int k = (int)std::ceil(sweep / (M_PI / 8.0));
        for (int t = 0; t <= k && m < cap; t++) {
            double a = a0 + sweep * t / (k > 0 ? k : 1);
            outp[m++] = cur + b2Vec2(r * (float)std::cos(a), r * (float)std::sin(a));
        }
    }
    return m;
}

void box2d_draw_geom(box2d_drawer &d, const box2d_geom &g, const b2Transform &xf, uint32_t rgb)
{
    const b2Color col = box2d_color(rgb);
    b2Vec2 w[b2_maxPolygonVertices];
    b2Vec2 outline[64];
    switch (g.shape->GetType()) {
    case b2Shape::e_circle:
        d.DrawSolidCircle(b2Mul(xf, g.circle.m_p), g.circle.m_radius, xf.q.GetXAxis(), col);
        break;
    case b2Shape::e_edge:
        w[0] = b2Mul(xf, g.edge.m_vertex1);
        w[1] = b2Mul(xf, g.edge.m_vertex2);
        if (g.edge.m_radius > 0.0f)
            d.DrawSolidPolygon(outline, box2d_rounded(w, 2, g.edge.m_radius, outline, 64), col);
        else
            d.DrawSegment(w[0], w[1], col);
        break;
    case b2Shape::e_polygon:
        for (int32 i = 0; i < g.poly.m_count; i++)
            w[i] = b2Mul(xf, g.poly.m_vertices[i]);
        if (g.poly.m_radius > 0.0f)
            d.DrawSolidPolygon(outline,
                               box2d_rounded(w, g.poly.m_count, g.poly.m_radius, outline, 64), col);
        else
            d.DrawSolidPolygon(w, g.poly.m_count, col);
        break;
    case b2Shape::e_chain:
        for (int32 c = 0; c < g.chain->GetChildCount(); c++) {
            w[0] = b2Mul(xf, g.chain->m_vertices[c]);
            w[1] = b2Mul(xf, g.chain->m_vertices[c + 1]);
            if (g.chain->m_radius > 0.0f)
                d.DrawSolidPolygon(outline, box2d_rounded(w, 2, g.chain->m_radius, outline, 64),
                                   col);
            else
                d.DrawSegment(w[0], w[1], col);
        }
        break;
    default:
        break;
    }
}

am_status box2d_draw(void *inst, const am_pose *poses, const am_draw_sink *sink)
{
    const box2d_sim *s = static_cast<const box2d_sim *>(inst);
    if (!s || !sink || (!poses && !s->bodies.empty()))
        return AM_ERR_INPUT;
    for (size_t i = 0; i < s->bodies.size(); i++)
        if (!box2d_finite(poses[i].x) || !box2d_finite(poses[i].y) ||
            !std::isfinite(poses[i].theta))
            return AM_ERR_INPUT;
    box2d_drawer d(sink);
    b2Transform id;
    id.SetIdentity();
    for (const box2d_obstacle &o : s->obstacles)
        box2d_draw_geom(d, o.geom, id, box2d_obstacle_colour);
    for (size_t i = 0; i < s->bodies.size(); i++)
        box2d_draw_geom(d, s->bodies[i].geom, box2d_xf(poses[i]), box2d_body_colour);
    return AM_OK;
}

/* ---- the descriptor --------------------------------------------------------------- */

const am_sim_def box2d_def = {
    AM_PLUGIN_HEADER(AM_KIND_SIM, am_sim_def, "box2d", "0.1.0",
                     "planar multibody geometry and physics on Box2D 2.4", box2d_param_specs,
                     P_COUNT),
    box2d_create,
    box2d_destroy,
    box2d_overlaps,
    box2d_distance,
    box2d_replay_begin,
    box2d_replay_drive,
    box2d_replay_grasps,
    box2d_replay_poses,
    box2d_replay_end,
    box2d_draw,
    box2d_replay_drive_ff,
};

} // namespace

AM_SDK_ENTRY(box2d_def)
