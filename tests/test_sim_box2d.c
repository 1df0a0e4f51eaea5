/* Tests of plugins/sim_box2d: descriptor, interference queries, dynamic
 * replay and drawing. The plugin is loaded straight from the build tree with
 * dlopen, as the core would. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <dlfcn.h>
#include <math.h>
#include <string.h>

#include "amplan/sim.h"

#define PLUGIN_PATH AM_BUILD_DIR "/plugins/sim_box2d/sim_box2d.so"
#define PEG_R 0.00635 /* 0.25 in */
#define G 9.81

typedef struct fixture {
    void *lib;
    const am_sim_def *def;
} fixture;

static int group_setup(void **state)
{
    static fixture f;
    f.lib = dlopen(PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
    if (!f.lib) {
        print_error("dlopen %s: %s\n", PLUGIN_PATH, dlerror());
        return -1;
    }
    am_plugin_entry_fn entry;
    *(void **)&entry = dlsym(f.lib, AM_PLUGIN_ENTRY_NAME);
    if (!entry)
        return -1;
    f.def = (const am_sim_def *)entry(0);
    if (!f.def)
        return -1;
    *state = &f;
    return 0;
}

static int group_teardown(void **state)
{
    fixture *f = *state;
    dlclose(f->lib);
    return 0;
}

/* cmocka 1.1.5 has no assert_double_equal. */
static void assert_near_at(double got, double want, double tol, const char *expr,
                           const char *file, int line)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s = %.9g, want %.9g +- %g\n", expr, got, want, tol);
        _fail(file, line);
    }
}
#define assert_near(got, want, tol) assert_near_at((got), (want), (tol), #got, __FILE__, __LINE__)

static const am_sim_def *def_of(void **state) { return ((fixture *)*state)->def; }

/* Parameter values at their defaults, with one optional override. */
typedef struct params_buf {
    am_param_value v[32];
    am_params p;
} params_buf;

static const am_params *params_default(const am_sim_def *d, params_buf *b, const char *name,
                                       double value)
{
    assert_true(d->header.n_params <= 32);
    for (uint32_t i = 0; i < d->header.n_params; i++) {
        b->v[i].num = d->header.params[i].def;
        b->v[i].str = NULL;
        if (name && strcmp(d->header.params[i].name, name) == 0)
            b->v[i].num = value;
    }
    b->p.count = d->header.n_params;
    b->p.value = b->v;
    return &b->p;
}

static void *create_ok(const am_sim_def *d, const am_sim_model *m)
{
    params_buf pb;
    am_error err;
    memset(&err, 0, sizeof err);
    void *inst = NULL;
    am_status st = d->create(NULL, params_default(d, &pb, NULL, 0), m, &inst, &err);
    if (st != AM_OK)
        print_error("create: %s\n", err.msg);
    assert_int_equal(st, AM_OK);
    assert_non_null(inst);
    return inst;
}

static am_shape capsule(double x0, double y0, double x1, double y1, double r)
{
    am_shape s;
    memset(&s, 0, sizeof s);
    s.type = AM_SHAPE_CAPSULE;
    s.radius = r;
    s.n = 2;
    s.v[0][0] = x0;
    s.v[0][1] = y0;
    s.v[1][0] = x1;
    s.v[1][1] = y1;
    return s;
}

static am_shape circle(double x, double y, double r)
{
    am_shape s;
    memset(&s, 0, sizeof s);
    s.type = AM_SHAPE_CIRCLE;
    s.radius = r;
    s.n = 1;
    s.v[0][0] = x;
    s.v[0][1] = y;
    return s;
}

static am_shape box(double hx, double hy)
{
    am_shape s;
    memset(&s, 0, sizeof s);
    s.type = AM_SHAPE_POLYGON;
    s.n = 4;
    const double v[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    memcpy(s.v, v, sizeof v);
    return s;
}

static am_sim_body link_body(const char *name, double len, double r, double mass)
{
    am_sim_body b;
    memset(&b, 0, sizeof b);
    b.name = name;
    b.shape = capsule(0, 0, len, 0, r);
    b.mass = mass;
    b.com[0] = len / 2;
    b.inertia = mass * len * len / 12;
    return b;
}

static am_sim_body box_body(const char *name, double h, double mass)
{
    am_sim_body b;
    memset(&b, 0, sizeof b);
    b.name = name;
    b.shape = box(h, h);
    b.mass = mass;
    b.inertia = mass * (4 * h * h + 4 * h * h) / 12;
    return b;
}

static am_sim_joint joint(uint32_t a, uint32_t b, double ax, double ay, double bx, double by,
                          double lower, double upper, double max_torque)
{
    am_sim_joint j;
    memset(&j, 0, sizeof j);
    j.body_a = a;
    j.body_b = b;
    j.anchor_a[0] = ax;
    j.anchor_a[1] = ay;
    j.anchor_b[0] = bx;
    j.anchor_b[1] = by;
    j.lower = lower;
    j.upper = upper;
    j.max_torque = max_torque;
    return j;
}

static int has_pair(const am_sim_pair *p, size_t n, uint32_t a, uint32_t b)
{
    for (size_t i = 0; i < n; i++)
        if (p[i].a == a && p[i].b == b)
            return 1;
    return 0;
}

/* ---- descriptor ------------------------------------------------------------- */

static void test_descriptor(void **state)
{
    const am_sim_def *d = def_of(state);
    const am_plugin_header *h = &d->header;
    assert_int_equal(h->abi_major, AM_ABI_MAJOR);
    assert_true(h->abi_minor <= AM_ABI_MINOR);
    assert_int_equal(h->kind, AM_KIND_SIM);
    assert_true(h->size >= sizeof(am_sim_def));
    assert_string_equal(h->name, "box2d");
    assert_string_equal(h->version, "0.1.0");
    assert_non_null(h->description);
    assert_true(strlen(h->description) > 0);
    assert_null(strchr(h->description, '\n'));
    assert_true(h->n_params >= 5);
    assert_non_null(h->params);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *s = &h->params[i];
        assert_non_null(s->name);
        assert_non_null(s->unit);
        assert_non_null(s->help);
        assert_true(strlen(s->help) > 0);
        assert_true(s->type == AM_PARAM_INT || s->type == AM_PARAM_REAL);
        assert_true(s->min <= s->def && s->def <= s->max);
        if (s->type == AM_PARAM_INT)
            assert_true(s->def == floor(s->def));
        for (uint32_t j = 0; j < i; j++)
            assert_string_not_equal(s->name, h->params[j].name);
    }
    assert_non_null(d->create);
    assert_non_null(d->destroy);
    assert_non_null(d->overlaps);
    assert_non_null(d->distance);
    assert_non_null(d->replay_begin);
    assert_non_null(d->replay_drive);
    assert_non_null(d->replay_grasps);
    assert_non_null(d->replay_poses);
    assert_non_null(d->replay_end);
    assert_non_null(d->draw);

    am_plugin_entry_fn entry;
    *(void **)&entry = dlsym(((fixture *)*state)->lib, AM_PLUGIN_ENTRY_NAME);
    assert_ptr_equal(entry(0), h);
    assert_null(entry(1));
    assert_null(entry(1000));
}

/* ---- the interference model ---------------------------------------------------- */

/* Bodies: 0 "a", 1 "b" (jointed to a), 2 "c", three 0.2 m capsules of radius
 * 10 mm, and 3 "box", a 0.1 m square. Obstacles: 0 peg at (0, 1), 1 peg at
 * (0.005, 1) overlapping peg 0, 2 a floor chain at y = -1. Parked poses keep
 * every body clear of everything. */
enum { NB = 4, NO = 3, PEG0 = NB, PEG1 = NB + 1, FLOOR = NB + 2 };
static const double floor_pts[3][2] = {{-2, -1}, {0, -1}, {2, -1}};

typedef struct imodel {
    am_sim_body bodies[NB];
    am_sim_joint joints[1];
    am_sim_obstacle obstacles[NO];
    am_sim_model m;
    am_pose park[NB];
} imodel;

static void imodel_init(imodel *im)
{
    memset(im, 0, sizeof *im);
    im->bodies[0] = link_body("a", 0.2, 0.01, 0.25);
    im->bodies[1] = link_body("b", 0.2, 0.01, 0.25);
    im->bodies[2] = link_body("c", 0.2, 0.01, 0.25);
    im->bodies[3] = box_body("box", 0.05, 1.0);
    im->joints[0] = joint(0, 1, 0.2, 0, 0, 0, -2, 2, 10);
    im->obstacles[0].name = "peg 0";
    im->obstacles[0].shape = circle(0, 1, PEG_R);
    im->obstacles[1].name = "peg 1";
    im->obstacles[1].shape = circle(0.005, 1, PEG_R);
    im->obstacles[2].name = "floor";
    im->obstacles[2].shape.type = AM_SHAPE_CHAIN;
    im->obstacles[2].shape.n = 3;
    im->obstacles[2].shape.chain = floor_pts;
    im->m.n_bodies = NB;
    im->m.bodies = im->bodies;
    im->m.n_joints = 1;
    im->m.joints = im->joints;
    im->m.n_obstacles = NO;
    im->m.obstacles = im->obstacles;
    im->m.gravity[1] = -G;
    for (int i = 0; i < NB; i++)
        im->park[i] = (am_pose){3.0 + i, 3.0, 0.0};
}

static size_t overlaps(const am_sim_def *d, void *inst, const am_pose *poses,
                       const am_sim_pair *ignore, size_t n_ignore, am_sim_pair *out, size_t cap)
{
    size_t n = 12345;
    assert_int_equal(d->overlaps(inst, poses, ignore, n_ignore, out, cap, &n), AM_OK);
    return n;
}

static double distance(const am_sim_def *d, void *inst, const am_pose *poses, uint32_t a,
                       uint32_t b)
{
    double x = -1;
    assert_int_equal(d->distance(inst, poses, a, b, &x), AM_OK);
    return x;
}

static void test_create_destroy(void **state)
{
    const am_sim_def *d = def_of(state);
    imodel im;
    imodel_init(&im);
    for (int k = 0; k < 2; k++) {
        void *inst = create_ok(d, &im.m);
        am_pose p[NB];
        memcpy(p, im.park, sizeof p);
        am_sim_pair out[4];
        assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 4), 0);
        d->destroy(inst);
    }
    d->destroy(NULL);
}

static void test_create_refuses(void **state)
{
    const am_sim_def *d = def_of(state);
    imodel im;
    params_buf pb;
    am_error err;
    void *inst = (void *)&err;

    /* a bad parameter */
    imodel_init(&im);
    memset(&err, 0, sizeof err);
    assert_int_equal(d->create(NULL, params_default(d, &pb, "time_step", 5.0), &im.m, &inst, &err),
                     AM_ERR_INPUT);
    assert_null(inst);
    assert_int_equal(err.code, AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "time_step"));
    assert_int_equal(d->create(NULL, params_default(d, &pb, "velocity_iterations", 2.5), &im.m,
                               &inst, &err),
                     AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "velocity_iterations"));

    /* a concave polygon, named in the message */
    imodel_init(&im);
    im.bodies[3].shape.v[2][0] = 0.0;
    im.bodies[3].shape.v[2][1] = -0.04; /* pulls a vertex inside */
    assert_int_equal(d->create(NULL, params_default(d, &pb, NULL, 0), &im.m, &inst, &err),
                     AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "box"));
    assert_non_null(strstr(err.msg, "convex"));

    /* a joint naming a missing body */
    imodel_init(&im);
    im.joints[0].body_b = 9;
    assert_int_equal(d->create(NULL, params_default(d, &pb, NULL, 0), &im.m, &inst, &err),
                     AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "joint 0"));

    /* a chain on a body */
    imodel_init(&im);
    im.bodies[2].shape = im.obstacles[2].shape;
    assert_int_equal(d->create(NULL, params_default(d, &pb, NULL, 0), &im.m, &inst, &err),
                     AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "'c'"));

    /* no inertia */
    imodel_init(&im);
    im.bodies[0].inertia = 0;
    assert_int_equal(d->create(NULL, params_default(d, &pb, NULL, 0), &im.m, &inst, &err),
                     AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "inertia"));
}

static void test_capsule_peg(void **state)
{
    const am_sim_def *d = def_of(state);
    imodel im;
    imodel_init(&im);
    void *inst = create_ok(d, &im.m);
    am_pose p[NB];
    am_sim_pair out[8];
    memcpy(p, im.park, sizeof p);

    /* through both pegs; the two overlapping pegs are never a pair */
    p[0] = (am_pose){-0.1, 1.0, 0.0};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 2);
    assert_true(has_pair(out, 2, 0, PEG0));
    assert_true(has_pair(out, 2, 0, PEG1));
    assert_int_equal(out[0].a, 0);
    assert_int_equal(out[0].b, PEG0); /* sorted */
    assert_near(distance(d, inst, p, 0, PEG0), 0.0, 0.0);
    assert_near(distance(d, inst, p, PEG0, PEG1), 0.0, 0.0);

    /* 1 mm clear of both pegs */
    const double gap = 0.001;
    p[0] = (am_pose){-0.1, 1.0 - (0.01 + PEG_R + gap), 0.0};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    assert_near(distance(d, inst, p, 0, PEG0), gap, 1e-6);
    assert_near(distance(d, inst, p, PEG0, 0), gap, 1e-6);
    /* a 0.5 mm gap is clear too, a -0.5 mm one is not */
    p[0].y = 1.0 - (0.01 + PEG_R + 0.0005);
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    p[0].y = 1.0 - (0.01 + PEG_R - 0.0005);
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 2);

    /* rotated: pointing down through peg 0 */
    p[0] = (am_pose){0.0, 1.05, -M_PI / 2};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 2);
    /* rotated, vertical, 8 mm right of peg 1 and 13 mm right of peg 0 */
    p[0] = (am_pose){0.005 + PEG_R + 0.01 + 0.008, 0.9, M_PI / 2};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    assert_near(distance(d, inst, p, 0, PEG1), 0.008, 1e-6);
    assert_near(distance(d, inst, p, 0, PEG0), 0.013, 1e-6);
    /* beyond the capsule's end: the gap is to the end cap */
    p[0] = (am_pose){-0.2 - 0.01 - PEG_R - 0.002, 1.0, 0.0};
    assert_near(distance(d, inst, p, 0, PEG0), 0.002, 1e-6);

    /* the floor chain */
    p[2] = (am_pose){0.5, -1.0 + 0.009, 0.0};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 1);
    assert_int_equal(out[0].a, 2);
    assert_int_equal(out[0].b, FLOOR);
    p[2].y = -1.0 + 0.0105;
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    assert_near(distance(d, inst, p, 2, FLOOR), 0.0005, 1e-6);
    d->destroy(inst);
}

static void test_capsule_radius(void **state)
{
    const am_sim_def *d = def_of(state);
    imodel im;
    imodel_init(&im);
    void *inst = create_ok(d, &im.m);
    am_pose p[NB];
    am_sim_pair out[8];
    memcpy(p, im.park, sizeof p);

    /* axes 15 mm apart, radius 10 mm: they touch */
    p[0] = (am_pose){0.5, -0.5, 0.0};
    p[2] = (am_pose){0.55, -0.485, 0.0};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 1);
    assert_int_equal(out[0].a, 0);
    assert_int_equal(out[0].b, 2);
    assert_near(distance(d, inst, p, 0, 2), 0.0, 0.0);
    /* 25 mm apart: a 5 mm gap */
    p[2].y = -0.475;
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    assert_near(distance(d, inst, p, 0, 2), 0.005, 1e-6);
    assert_near(distance(d, inst, p, 2, 0), 0.005, 1e-6);

    /* the polygon has no Box2D skin: 5 mm under both pegs is clear */
    p[3] = (am_pose){0.0, 1.0 - PEG_R - 0.005 - 0.05, 0.0};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    assert_near(distance(d, inst, p, 3, PEG0), 0.005, 1e-6);
    p[3].theta = M_PI / 2; /* a square looks the same turned by 90 deg */
    assert_near(distance(d, inst, p, 3, PEG0), 0.005, 1e-6);
    p[3].y += 0.006;
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 2);
    d->destroy(inst);
}

static void test_joint_and_ignore(void **state)
{
    const am_sim_def *d = def_of(state);
    imodel im;
    imodel_init(&im);
    void *inst = create_ok(d, &im.m);
    am_pose p[NB];
    am_sim_pair out[8];
    memcpy(p, im.park, sizeof p);

    /* a and b (jointed) lie on top of each other: not reported */
    p[0] = (am_pose){0.5, -0.5, 0.0};
    p[1] = (am_pose){0.5, -0.5, 0.3};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 0);
    assert_near(distance(d, inst, p, 0, 1), 0.0, 0.0);
    /* c joins them: (0,2) and (1,2) are reported, in order */
    p[2] = (am_pose){0.5, -0.49, 0.0};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, out, 8), 2);
    assert_int_equal(out[0].a, 0);
    assert_int_equal(out[0].b, 2);
    assert_int_equal(out[1].a, 1);
    assert_int_equal(out[1].b, 2);
    /* the ignore list, in either order */
    const am_sim_pair ign[] = {{2, 0}};
    assert_int_equal(overlaps(d, inst, p, ign, 1, out, 8), 1);
    assert_int_equal(out[0].a, 1);
    assert_int_equal(out[0].b, 2);
    const am_sim_pair ign2[] = {{1, 2}, {0, 2}};
    assert_int_equal(overlaps(d, inst, p, ign2, 2, out, 8), 0);

    /* a body-peg pair ignored (the grasped peg at the foot) */
    memcpy(p, im.park, sizeof p);
    p[0] = (am_pose){-0.1, 1.0, 0.0};
    const am_sim_pair ign3[] = {{PEG0, 0}};
    assert_int_equal(overlaps(d, inst, p, ign3, 1, out, 8), 1);
    assert_int_equal(out[0].a, 0);
    assert_int_equal(out[0].b, PEG1);

    /* cap: the count is still the total, the first pairs are written */
    p[2] = (am_pose){-0.1, 1.0, 0.0};
    am_sim_pair one[1] = {{99, 99}};
    assert_int_equal(overlaps(d, inst, p, NULL, 0, one, 1), 5); /* 0-2, 0-p0, 0-p1, 2-p0, 2-p1 */
    assert_int_equal(one[0].a, 0);
    assert_int_equal(one[0].b, 2);
    assert_int_equal(overlaps(d, inst, p, NULL, 0, NULL, 0), 5);

    /* bad arguments */
    size_t n;
    double x;
    assert_int_equal(d->overlaps(inst, NULL, NULL, 0, out, 8, &n), AM_ERR_INPUT);
    assert_int_equal(d->distance(inst, p, 0, NB + NO, &x), AM_ERR_INPUT);
    p[1].x = NAN;
    assert_int_equal(d->overlaps(inst, p, NULL, 0, out, 8, &n), AM_ERR_INPUT);
    d->destroy(inst);
}

/* ---- dynamic replay ------------------------------------------------------------- */

/* A fixed base (a square pinned at two points) carrying a two-link arm:
 * link 1 (0.2 m, 0.5 kg), link 2 (0.15 m, 0.3 kg). */
#define L1 0.2
#define L2 0.15
#define M1 0.5
#define M2 0.3

typedef struct arm {
    am_sim_body bodies[3];
    am_sim_joint joints[2];
    am_sim_model m;
    am_pose p[3];
    am_sim_grasp grasps[2];
} arm;

static void arm_init(arm *a, double shoulder_max)
{
    memset(a, 0, sizeof *a);
    a->bodies[0] = box_body("base", 0.05, 2.0);
    a->bodies[1] = link_body("link1", L1, 0.01, M1);
    a->bodies[2] = link_body("link2", L2, 0.01, M2);
    a->joints[0] = joint(0, 1, 0, 0, 0, 0, -2, 2, shoulder_max);
    a->joints[1] = joint(1, 2, L1, 0, 0, 0, -2, 2, 50);
    a->m.n_bodies = 3;
    a->m.bodies = a->bodies;
    a->m.n_joints = 2;
    a->m.joints = a->joints;
    a->m.gravity[1] = -G;
    a->p[0] = (am_pose){0, 0, 0};
    a->p[1] = (am_pose){0, 0, 0};
    a->p[2] = (am_pose){L1, 0, 0};
    a->grasps[0] = (am_sim_grasp){0, {-0.04, 0}, {-0.04, 0}};
    a->grasps[1] = (am_sim_grasp){0, {0.04, 0}, {0.04, 0}};
}

static void test_replay_arm(void **state)
{
    const am_sim_def *d = def_of(state);
    arm a;
    arm_init(&a, 50);
    void *inst = create_ok(d, &a.m);
    am_error err;
    void *r = NULL;
    assert_int_equal(d->replay_begin(inst, a.p, a.grasps, 2, &r, &err), AM_OK);
    assert_non_null(r);

    const double q[2] = {0.3, -0.5};
    double torque[2] = {-1, -1};
    am_sim_replay_out out = {torque, -1, -1, -1};
    assert_int_equal(d->replay_drive(r, q, 0.25, 0.5, &out, &err), AM_OK);
    assert_true(out.held);
    assert_near(out.sim_time, 0.75, 0.01);

    /* static torques at the target: link 1 at 0.3 rad, link 2 at -0.2 rad */
    const double a1 = 0.3, a2 = 0.3 - 0.5;
    const double t2 = M2 * G * (L2 / 2) * cos(a2);
    const double t1 = M1 * G * (L1 / 2) * cos(a1) + M2 * G * (L1 * cos(a1) + (L2 / 2) * cos(a2));
    print_message("arm torques: shoulder %.5f (hand %.5f), elbow %.5f (hand %.5f) N*m\n",
                  torque[0], t1, torque[1], t2);
    assert_near(torque[0], t1, 0.05 * t1);
    assert_near(torque[1], t2, 0.05 * t2);
    /* the base carries its weight and the arm's */
    assert_true(out.max_grasp_force > 0.5 * (2.0 + M1 + M2) * G * 0.9);
    assert_true(isfinite(out.max_grasp_force));

    /* the poses are where the joints put them */
    am_pose now[3];
    assert_int_equal(d->replay_poses(r, now), AM_OK);
    assert_near(now[0].x, 0, 1e-3);
    assert_near(now[0].theta, 0, 1e-3);
    assert_near(now[1].theta, a1, 0.01);
    assert_near(now[2].theta, a2, 0.01);
    assert_near(now[2].x, L1 * cos(a1), 2e-3);
    assert_near(now[2].y, L1 * sin(a1), 2e-3);

    /* a second segment continues from there: back to straight */
    const double q0[2] = {0, 0};
    assert_int_equal(d->replay_drive(r, q0, 0.2, 0.3, &out, &err), AM_OK);
    assert_true(out.held);
    const double s1 = M1 * G * L1 / 2 + M2 * G * (L1 + L2 / 2), s2 = M2 * G * L2 / 2;
    assert_near(torque[0], s1, 0.05 * s1);
    assert_near(torque[1], s2, 0.05 * s2);

    /* bad input */
    const double qbad[2] = {NAN, 0};
    assert_int_equal(d->replay_drive(r, qbad, 0.1, 0.1, &out, &err), AM_ERR_INPUT);
    assert_int_equal(d->replay_drive(r, q0, -1, 0.1, &out, &err), AM_ERR_INPUT);
    d->replay_end(r);
    d->replay_end(NULL);
    d->destroy(inst);
}

static void test_replay_not_held(void **state)
{
    const am_sim_def *d = def_of(state);
    am_error err;
    void *r;
    double torque[2];
    am_sim_replay_out out = {torque, 0, 0, 0};
    const double q[2] = {0, 0};

    /* a shoulder too weak for the arm: it saturates and sags */
    arm a;
    arm_init(&a, 0.2);
    void *inst = create_ok(d, &a.m);
    assert_int_equal(d->replay_begin(inst, a.p, a.grasps, 2, &r, &err), AM_OK);
    assert_int_equal(d->replay_drive(r, q, 0.0, 0.4, &out, &err), AM_OK);
    assert_false(out.held);
    assert_near(torque[0], 0.2, 0.2 * 1e-3);
    d->replay_end(r);

    /* no grasps: the whole thing falls */
    assert_int_equal(d->replay_begin(inst, a.p, NULL, 0, &r, &err), AM_OK);
    assert_int_equal(d->replay_drive(r, q, 0.0, 0.2, &out, &err), AM_OK);
    assert_false(out.held);
    assert_near(out.max_grasp_force, 0.0, 0.0);
    d->replay_end(r);

    /* a grasp naming a missing body */
    am_sim_grasp bad = {7, {0, 0}, {0, 0}};
    r = &err;
    assert_int_equal(d->replay_begin(inst, a.p, &bad, 1, &r, &err), AM_ERR_INPUT);
    assert_null(r);
    d->destroy(inst);
}

/* A body hung symmetrically between two pinned two-link legs (0.16 m links):
 * bodies 0 body, 1/2 left link 1/2, 3/4 right link 1/2. */
static void test_replay_stance(void **state)
{
    const am_sim_def *d = def_of(state);
    am_sim_body b[5];
    b[0] = box_body("body", 0.05, 3.0);
    b[1] = link_body("left.link1", 0.16, 0.01, 0.25);
    b[2] = link_body("left.link2", 0.16, 0.01, 0.25);
    b[3] = link_body("right.link1", 0.16, 0.01, 0.25);
    b[4] = link_body("right.link2", 0.16, 0.01, 0.25);
    const double d30 = M_PI / 6, d150 = 5 * M_PI / 6;
    const double q[4] = {d150, d30, d30, -d30};
    am_sim_joint j[4];
    j[0] = joint(0, 1, -0.05, 0, 0, 0, q[0] - 1, q[0] + 1, 20);
    j[1] = joint(1, 2, 0.16, 0, 0, 0, q[1] - 1, q[1] + 1, 20);
    j[2] = joint(0, 3, 0.05, 0, 0, 0, q[2] - 1, q[2] + 1, 20);
    j[3] = joint(3, 4, 0.16, 0, 0, 0, q[3] - 1, q[3] + 1, 20);
    am_sim_model m = {5, b, 4, j, 0, NULL, {0, -G}};
    void *inst = create_ok(d, &m);

    const double kx = 0.05 + 0.16 * cos(d30), ky = 0.16 * sin(d30);
    am_pose p[5] = {
        {0, 0, 0},
        {-0.05, 0, d150},
        {-kx, ky, -M_PI}, /* pi, given wrapped the other way */
        {0.05, 0, d30},
        {kx, ky, 0},
    };
    am_sim_grasp g[2] = {
        {2, {0.16, 0}, {-kx - 0.16, ky}},
        {4, {0.16, 0}, {kx + 0.16, ky}},
    };
    am_error err;
    void *r;
    assert_int_equal(d->replay_begin(inst, p, g, 2, &r, &err), AM_OK);
    double torque[4];
    am_sim_replay_out out = {torque, 0, 0, 0};
    assert_int_equal(d->replay_drive(r, q, 0.0, 0.4, &out, &err), AM_OK);
    assert_true(out.held);
    const double weight = (3.0 + 4 * 0.25) * G;
    assert_true(out.max_grasp_force >= 0.5 * weight * 0.95);
    for (int i = 0; i < 4; i++)
        assert_true(isfinite(torque[i]) && torque[i] > 0 && torque[i] < 20);
    am_pose now[5];
    assert_int_equal(d->replay_poses(r, now), AM_OK);
    assert_near(now[0].x, 0, 2e-3);
    assert_near(now[0].y, 0, 2e-3);
    assert_near(now[2].theta, M_PI, 0.01);
    /* the same targets wrapped by 2*pi hold the same stance */
    const double qw[4] = {d150 - 2 * M_PI, d30, d30 + 2 * M_PI, -d30};
    assert_int_equal(d->replay_drive(r, qw, 0.1, 0.2, &out, &err), AM_OK);
    assert_true(out.held);
    assert_int_equal(d->replay_poses(r, now), AM_OK);
    assert_near(now[0].y, 0, 2e-3);

    /* let go of the right foot: it swings about the left peg */
    assert_int_equal(d->replay_grasps(r, g, 1, &err), AM_OK);
    assert_int_equal(d->replay_drive(r, q, 0.0, 0.3, &out, &err), AM_OK);
    assert_false(out.held);
    am_sim_grasp bad = {5, {0, 0}, {0, 0}};
    assert_int_equal(d->replay_grasps(r, &bad, 1, &err), AM_ERR_INPUT);
    d->replay_end(r);
    d->destroy(inst);
}

/* ---- drawing ----------------------------------------------------------------------- */

typedef struct counts {
    int polygons, circles, segments;
    double circle_c[8][2];
    double poly_min[8][2], poly_max[8][2];
    int filled;
} counts;

static void count_polygon(void *ctx, const double (*v)[2], uint32_t n, uint32_t colour, int filled)
{
    counts *c = ctx;
    (void)colour;
    assert_true(n >= 3);
    if (c->polygons < 8) {
        double *lo = c->poly_min[c->polygons], *hi = c->poly_max[c->polygons];
        lo[0] = hi[0] = v[0][0];
        lo[1] = hi[1] = v[0][1];
        for (uint32_t i = 1; i < n; i++)
            for (int k = 0; k < 2; k++) {
                lo[k] = fmin(lo[k], v[i][k]);
                hi[k] = fmax(hi[k], v[i][k]);
            }
    }
    c->filled += filled;
    c->polygons++;
}

static void count_circle(void *ctx, const double ctr[2], double r, uint32_t colour, int filled)
{
    counts *c = ctx;
    (void)colour;
    assert_true(r > 0);
    if (c->circles < 8) {
        c->circle_c[c->circles][0] = ctr[0];
        c->circle_c[c->circles][1] = ctr[1];
    }
    c->filled += filled;
    c->circles++;
}

static void count_segment(void *ctx, const double a[2], const double b[2], uint32_t colour)
{
    counts *c = ctx;
    (void)colour;
    assert_true(a[0] != b[0] || a[1] != b[1]);
    c->segments++;
}

static void test_draw(void **state)
{
    const am_sim_def *d = def_of(state);
    imodel im;
    imodel_init(&im);
    im.bodies[1].shape = circle(0.1, 0, 0.02); /* one circle body */
    void *inst = create_ok(d, &im.m);
    am_pose p[NB];
    memcpy(p, im.park, sizeof p);
    p[0] = (am_pose){0.5, 0.5, M_PI / 2};
    p[1] = (am_pose){1.0, 0.0, M_PI / 2};
    counts c;
    memset(&c, 0, sizeof c);
    am_draw_sink sink = {&c, count_polygon, count_circle, count_segment};
    assert_int_equal(d->draw(inst, p, &sink), AM_OK);
    /* obstacles: two peg circles and two floor segments; bodies: one circle,
     * two capsules and a square as filled polygons */
    assert_int_equal(c.circles, 3);
    assert_int_equal(c.segments, 2);
    assert_int_equal(c.polygons, 3);
    assert_int_equal(c.filled, 6);
    /* pegs first, then the circle body at its pose: centre (1, 0.1) */
    assert_near(c.circle_c[0][1], 1.0, 1e-6);
    assert_near(c.circle_c[2][0], 1.0, 1e-6);
    assert_near(c.circle_c[2][1], 0.1, 1e-6);
    /* capsule a, turned up: x in 0.5 +- 0.01, y in -0.01 .. 0.21 from 0.5 */
    assert_near(c.poly_min[0][0], 0.49, 1e-5);
    assert_near(c.poly_max[0][0], 0.51, 1e-5);
    assert_near(c.poly_min[0][1], 0.49, 1e-5);
    assert_near(c.poly_max[0][1], 0.71, 1e-5);

    /* a sink without some callbacks is fine */
    am_draw_sink partial = {&c, NULL, count_circle, NULL};
    memset(&c, 0, sizeof c);
    assert_int_equal(d->draw(inst, p, &partial), AM_OK);
    assert_int_equal(c.circles, 3);
    assert_int_equal(d->draw(inst, p, NULL), AM_ERR_INPUT);
    d->destroy(inst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptor),
        cmocka_unit_test(test_create_destroy),
        cmocka_unit_test(test_create_refuses),
        cmocka_unit_test(test_capsule_peg),
        cmocka_unit_test(test_capsule_radius),
        cmocka_unit_test(test_joint_and_ignore),
        cmocka_unit_test(test_replay_arm),
        cmocka_unit_test(test_replay_not_held),
        cmocka_unit_test(test_replay_stance),
        cmocka_unit_test(test_draw),
    };
    return cmocka_run_group_tests_name("sim_box2d", tests, group_setup, group_teardown);
}
