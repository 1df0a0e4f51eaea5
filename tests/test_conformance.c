/* The conformance suite (DESIGN.md, "Tests and benchmarks"): every plugin the
 * build makes (plugins/<kind>_<name>/, robots/<name>/) and the out-of-tree
 * example robot (examples/cart/cart.c, built here with nothing
 * but the public headers) passes the same checks:
 *
 * - descriptor sanity: ABI, size, name, version, one-line description;
 *   parameters named, typed, with defaults inside their ranges;
 * - the loader accepts it; a bad parameter (out of range, wrong type,
 *   unknown name) is refused and changes nothing;
 * - create/destroy twice (two instances side by side), destroy(NULL);
 * - repeatable results: two instances given the same inputs give the same
 *   outputs, byte for byte (robots: every module from the start and a walk,
 *   and the optional search heuristic, finite and >= 0, at every stage;
 *   simulation: overlaps and distances; filters: task and configuration
 *   verdicts; fitness: scores; planners: the plan file of two runs).
 *
 * A new robot adds its task to robot_tasks[] below; a robot without one
 * fails the suite, so no plugin escapes it. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <ctype.h>
#include <dlfcn.h>
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <amplan/filter.h>
#include <amplan/fitness.h>
#include <amplan/planner.h>
#include <amplan/robot.h>
#include <amplan/sim.h>

#include "loader.h"
#include "session.h"
#include "support/run.h"
#include "tree.h"

#define MAX_PLUGINS 64

static char tmp[256]; /* holds cart.so and cart.yaml */

typedef struct found {
    char path[1024];
    am_kind kind;
    char name[64];
} found;

static found plugins[MAX_PLUGINS];
static size_t n_plugins;

/* Robots and the task each is checked on. */
static const struct {
    const char *robot, *task;
} robot_tasks[] = {
    {"libra", AM_SRC_DIR "/tasks/modified_ladder.yaml"},
    {"rover", AM_SRC_DIR "/tasks/rover_one_sample.yaml"},
    {"cart", NULL}, /* tmp/cart.yaml */
};

static void add_file(const char *path)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "conformance: cannot open %s: %s\n", path, dlerror());
        return;
    }
    am_plugin_entry_fn entry = (am_plugin_entry_fn)(uintptr_t)dlsym(h, AM_PLUGIN_ENTRY_NAME);
    for (uint32_t i = 0; entry && n_plugins < MAX_PLUGINS; i++) {
        const am_plugin_header *hd = entry(i);
        if (!hd)
            break;
        found *f = &plugins[n_plugins++];
        snprintf(f->path, sizeof f->path, "%s", path);
        f->kind = hd->kind;
        snprintf(f->name, sizeof f->name, "%s", hd->name ? hd->name : "");
    }
    dlclose(h);
}

static void add_glob(const char *pattern)
{
    glob_t g;
    if (glob(pattern, 0, NULL, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; i++)
            add_file(g.gl_pathv[i]);
    globfree(&g);
}

static int setup(void **state)
{
    (void)state;
    snprintf(tmp, sizeof tmp, "%s/amplan_conformance_XXXXXX", P_tmpdir);
    if (!mkdtemp(tmp))
        return -1;
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "cp '%s/examples/cart/cart.yaml' '%s/' && cc -shared -fPIC "
             "-I'%s/core/include' '%s/examples/cart/cart.c' -o '%s/cart.so'",
             AM_SRC_DIR, tmp, AM_SRC_DIR, AM_SRC_DIR, tmp);
    if (system(cmd) != 0)
        return -1;
    /* Sessions find the cart by name, like amplan does. */
    setenv("AMPLAN_PLUGIN_PATH", tmp, 1);
    add_glob(AM_BUILD_DIR "/plugins/*/*.so");
    add_glob(AM_BUILD_DIR "/robots/*/*.so");
    char cart[300];
    snprintf(cart, sizeof cart, "%s/cart.so", tmp);
    add_file(cart);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *task_of(const char *robot, char *buf, size_t size)
{
    for (size_t i = 0; i < sizeof robot_tasks / sizeof robot_tasks[0]; i++)
        if (strcmp(robot_tasks[i].robot, robot) == 0) {
            if (robot_tasks[i].task)
                return robot_tasks[i].task;
            snprintf(buf, size, "%s/cart.yaml", tmp);
            return buf;
        }
    return NULL;
}

/* ---- descriptors and parameters ------------------------------------------------ */

static void check_header(const found *f, const am_plugin_header *h)
{
    if (h->abi_major != AM_ABI_MAJOR || h->abi_minor > AM_ABI_MINOR)
        fail_msg("%s: ABI %u.%u", f->path, h->abi_major, h->abi_minor);
    if (h->size < am_kind_min_size(h->kind))
        fail_msg("%s: descriptor size %u", f->path, h->size);
    if (!h->name || !*h->name)
        fail_msg("%s: no name", f->path);
    for (const char *c = h->name; *c; c++)
        if (!islower((unsigned char)*c) && !isdigit((unsigned char)*c) && *c != '_')
            fail_msg("%s: name '%s' is not lower-case snake_case", f->path, h->name);
    if (!h->version || !*h->version)
        fail_msg("%s: no version", f->path);
    if (!h->description || !*h->description || strchr(h->description, '\n'))
        fail_msg("%s: the description must be one non-empty line", f->path);
    if (h->n_params && !h->params)
        fail_msg("%s: %u parameters but no spec", f->path, h->n_params);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *p = &h->params[i];
        if (!p->name || !*p->name || !p->help || !*p->help || !p->unit)
            fail_msg("%s: parameter %u lacks a name, help or unit", f->path, i);
        for (uint32_t k = 0; k < i; k++)
            if (strcmp(h->params[k].name, p->name) == 0)
                fail_msg("%s: parameter '%s' twice", f->path, p->name);
        switch (p->type) {
        case AM_PARAM_STRING:
            if (!p->def_str)
                fail_msg("%s: string parameter '%s' has no default", f->path, p->name);
            break;
        case AM_PARAM_BOOL:
        case AM_PARAM_INT:
        case AM_PARAM_REAL:
            if (!(p->min <= p->def && p->def <= p->max))
                fail_msg("%s: parameter '%s' default %g outside [%g, %g]", f->path, p->name,
                         p->def, p->min, p->max);
            if (p->type != AM_PARAM_REAL && p->def != floor(p->def))
                fail_msg("%s: parameter '%s' default %g is not integral", f->path, p->name,
                         p->def);
            break;
        default:
            fail_msg("%s: parameter '%s' has type %d", f->path, p->name, (int)p->type);
        }
    }
}

/* Bad values are refused and leave the value as it was. */
static void check_bad_params(const found *f, am_plugin *p)
{
    const am_plugin_header *h = p->header;
    am_error err = {0};
    am_params v = am_plugin_params(p);
    assert_int_equal(am_plugin_set_param(p, "no_such_parameter", "1", "conformance", &err),
                     AM_ERR_INPUT);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *s = &h->params[i];
        if (s->type == AM_PARAM_STRING)
            continue;
        double before = v.value[i].num;
        char text[64];
        if (am_plugin_set_param(p, s->name, "not-a-number", "conformance", &err) != AM_ERR_INPUT)
            fail_msg("%s: %s=not-a-number was accepted", f->path, s->name);
        if (s->type != AM_PARAM_BOOL && s->max < 1e300) {
            snprintf(text, sizeof text, "%.17g", s->max + fmax(1.0, fabs(s->max)));
            if (am_plugin_set_param(p, s->name, text, "conformance", &err) != AM_ERR_INPUT)
                fail_msg("%s: %s=%s above the range was accepted", f->path, s->name, text);
        }
        if (s->type != AM_PARAM_BOOL && s->min > -1e300) {
            snprintf(text, sizeof text, "%.17g", s->min - fmax(1.0, fabs(s->min)));
            if (am_plugin_set_param(p, s->name, text, "conformance", &err) != AM_ERR_INPUT)
                fail_msg("%s: %s=%s below the range was accepted", f->path, s->name, text);
        }
        assert_true(v.value[i].num == before);
    }
}

static void test_descriptors_and_parameters(void **state)
{
    (void)state;
    /* The build has the shipped plugins of every kind, and the cart. */
    int kinds[6] = {0}, cart = 0;
    for (size_t i = 0; i < n_plugins; i++) {
        const found *f = &plugins[i];
        am_loader *l;
        am_error err = {0};
        assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
        am_plugin *p = NULL;
        if (am_loader_open(l, f->path, f->kind, &p, &err) != AM_OK) {
            char line[2048];
            fail_msg("refused: %s", am_error_format(&err, line, sizeof line));
        }
        check_header(f, p->header);
        check_bad_params(f, p);
        print_message("%-8s %-10s %s\n", am_kind_name(f->kind), f->name, f->path);
        if (f->kind >= 1 && f->kind <= 5)
            kinds[f->kind]++;
        cart |= strcmp(f->name, "cart") == 0;
        am_plugin_release(p);
        am_loader_free(l);
    }
    for (int k = 1; k <= 5; k++)
        if (!kinds[k])
            fail_msg("no %s plugin found to check", am_kind_name((am_kind)k));
    assert_true(cart);
}

/* ---- robots ---------------------------------------------------------------------- */

/* Two instances apply the same module to the same state alike. */
static void same_step(const am_robot_def *d, void *a, void *b, const void *state, size_t m,
                      void *na, void *nb, size_t size)
{
    am_step sa, sb;
    memset(&sa, 0, sizeof sa);
    memset(&sb, 0, sizeof sb);
    memset(na, 0, size);
    memset(nb, 0, size);
    assert_int_equal(d->apply(a, state, m, na, &sa), AM_OK);
    assert_int_equal(d->apply(b, state, m, nb, &sb), AM_OK);
    assert_memory_equal(na, nb, size);
    assert_memory_equal(&sa, &sb, sizeof sa);
    if (!sa.ok)
        assert_memory_equal(na, state, size); /* a failed module leaves the state */
}

static void same_views(const am_robot_def *d, void *a, void *b, const void *state)
{
    size_t ks = d->key_size(a);
    unsigned char ka[256], kb[256];
    assert_true(ks > 0 && ks <= sizeof ka);
    memset(ka, 0, sizeof ka);
    memset(kb, 0, sizeof kb);
    d->state_key(a, state, ka);
    d->state_key(b, state, kb);
    assert_memory_equal(ka, kb, ks);
    for (size_t st = 0; st < d->n_stages(a); st++) {
        am_progress pa, pb;
        memset(&pa, 0, sizeof pa);
        memset(&pb, 0, sizeof pb);
        d->progress(a, state, st, &pa);
        d->progress(b, state, st, &pb);
        assert_memory_equal(&pa, &pb, sizeof pa);
        assert_true(pa.body >= 0 && pa.limbs >= 0);
        /* ABI 1.3's heuristic, where the descriptor has one: a finite
         * bound >= 0, the same from both instances. */
        if (d->header.size >= offsetof(am_robot_def, heuristic) + sizeof d->heuristic &&
            d->heuristic) {
            double ha = d->heuristic(a, state, st), hb = d->heuristic(b, state, st);
            assert_true(ha == hb);
            assert_true(isfinite(ha) && ha >= 0);
        }
    }
    static am_state_desc da, db;
    memset(&da, 0, sizeof da);
    memset(&db, 0, sizeof db);
    d->describe(a, state, &da);
    d->describe(b, state, &db);
    assert_memory_equal(&da, &db, sizeof da);
    assert_true(da.n_limbs <= AM_ROBOT_MAX_LIMBS);
}

static void check_robot(const found *f)
{
    char buf[512];
    const char *task = task_of(f->name, buf, sizeof buf);
    if (!task)
        fail_msg("robot '%s' (%s) has no conformance task: add it to robot_tasks[]", f->name,
                 f->path);
    am_session s;
    memset(&s, 0, sizeof s);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    am_error err = {0};
    if (am_session_open(&s, &o, &err) != AM_OK) {
        char line[2048];
        fail_msg("%s: %s", f->name, am_error_format(&err, line, sizeof line));
    }
    assert_string_equal(s.robot_plugin->path, f->path);
    const am_robot_def *d = s.robot_def;
    void *a = NULL, *b = NULL;
    assert_int_equal(am_session_robot_create(&s, &a, &err), AM_OK);
    assert_int_equal(am_session_robot_create(&s, &b, &err), AM_OK);
    assert_int_equal(d->n_modules(a), d->n_modules(b));
    assert_true(d->n_modules(a) > 0);
    for (size_t m = 0; m < d->n_modules(a); m++) {
        am_module_info ia, ib;
        d->module_info(a, m, &ia);
        d->module_info(b, m, &ib);
        assert_string_equal(ia.id, ib.id);
        assert_string_equal(ia.name, ib.name);
        assert_true(ia.id[0] && ia.name[0]);
    }
    size_t size = d->state_size(a);
    assert_true(size > 0 && size == d->state_size(b));
    assert_true(d->n_stages(a) >= 1);
    unsigned char *sa = calloc(4, size), *sb = sa + size, *na = sb + size, *nb = na + size;
    assert_non_null(sa);
    assert_int_equal(d->start_state(a, sa, &err), AM_OK);
    assert_int_equal(d->start_state(b, sb, &err), AM_OK);
    assert_memory_equal(sa, sb, size);
    assert_memory_equal(sa, s.start, size);
    same_views(d, a, b, sa);

    /* Every module from the start, then a walk of feasible steps. */
    size_t n = d->n_modules(a);
    for (size_t m = 0; m < n; m++)
        same_step(d, a, b, sa, m, na, nb, size);
    for (size_t i = 0, m = 0; i < 40; i++) {
        for (size_t tries = 0; tries < n; tries++) {
            m = (m * 7 + 3) % n;
            same_step(d, a, b, sa, m, na, nb, size);
            am_step probe;
            memset(&probe, 0, sizeof probe);
            d->apply(a, sa, m, na, &probe);
            if (probe.ok)
                break;
        }
        memcpy(sa, na, size);
        same_views(d, a, b, sa);
    }
    free(sa);
    d->destroy(a);
    d->destroy(b);
    d->destroy(NULL);

    /* An empty world is refused with the place it was written. */
    am_doc *doc = NULL;
    static const char text[] = "world: {}\n";
    assert_int_equal(am_doc_parse("conformance.yaml", text, sizeof text - 1, &doc, &err), AM_OK);
    am_task_view view = s.task->view;
    view.world = am_tree_reader()->get(am_doc_root(doc), "world");
    am_params params = am_plugin_params(s.robot_plugin);
    void *bad = (void *)&view;
    am_error cerr = {0};
    am_status st = d->create(&s.robot_host, &params, &view, &bad, &cerr);
    if (st == AM_OK) {
        d->destroy(bad);
        fail_msg("robot '%s' accepted an empty world", f->name);
    }
    assert_int_equal(st, AM_ERR_INPUT);
    assert_null(bad); /* a failed create leaves no instance */
    assert_string_equal(cerr.file, "conformance.yaml");
    assert_int_equal(cerr.line, 1);
    am_doc_free(doc);
    am_session_close(&s);
}

static void test_robots(void **state)
{
    (void)state;
    size_t n = 0;
    for (size_t i = 0; i < n_plugins; i++)
        if (plugins[i].kind == AM_KIND_ROBOT) {
            check_robot(&plugins[i]);
            n++;
        }
    assert_true(n >= 3); /* libra, rover, cart */
}

/* ---- the simulation --------------------------------------------------------------- */

static void check_sim(am_plugin *p)
{
    const am_sim_def *d = (const am_sim_def *)p->header;
    static const double ground[3][2] = {{-1, 0}, {0, 0.1}, {1, 0}};
    am_sim_body bodies[2];
    memset(bodies, 0, sizeof bodies);
    bodies[0] = (am_sim_body){"disc", {AM_SHAPE_CIRCLE, 0.1, 1, {{0, 0}}, NULL}, 1, {0, 0}, 0.005};
    bodies[1] = (am_sim_body){"stick", {AM_SHAPE_CAPSULE, 0.02, 2, {{0, 0}, {0.5, 0}}, NULL},
                              1, {0.25, 0}, 0.02};
    am_sim_obstacle obstacle = {"ground", {AM_SHAPE_CHAIN, 0, 3, {{0}}, ground}};
    am_sim_model model = {2, bodies, 0, NULL, 1, &obstacle, {0, -9.81}};
    am_host host;
    memset(&host, 0, sizeof host);
    host.size = sizeof host;
    host.abi_major = AM_ABI_MAJOR;
    host.abi_minor = AM_ABI_MINOR;
    host.tree = am_tree_reader();
    am_params params = am_plugin_params(p);
    void *a = NULL, *b = NULL;
    am_error err = {0};
    assert_int_equal(d->create(&host, &params, &model, &a, &err), AM_OK);
    assert_int_equal(d->create(&host, &params, &model, &b, &err), AM_OK);
    for (int k = 0; k < 20; k++) {
        am_pose poses[2] = {{-0.8 + 0.08 * k, 0.12, 0}, {0.1 * k - 1, 0.05 * (k % 3), 0.3 * k}};
        am_sim_pair pa[8], pb[8];
        size_t fa = 0, fb = 0;
        assert_int_equal(d->overlaps(a, poses, NULL, 0, pa, 8, &fa), AM_OK);
        assert_int_equal(d->overlaps(b, poses, NULL, 0, pb, 8, &fb), AM_OK);
        assert_int_equal(fa, fb);
        assert_memory_equal(pa, pb, (fa < 8 ? fa : 8) * sizeof pa[0]);
        double da = -1, db = -2;
        assert_int_equal(d->distance(a, poses, 0, 2, &da), AM_OK);
        assert_int_equal(d->distance(b, poses, 0, 2, &db), AM_OK);
        assert_true(da == db && da >= 0);
    }
    d->destroy(a);
    d->destroy(b);
    d->destroy(NULL);
    /* A body without mass is refused. */
    bodies[1].mass = -1;
    void *bad = NULL;
    assert_int_not_equal(d->create(&host, &params, &model, &bad, &err), AM_OK);
    assert_null(bad);
    assert_true(err.msg[0] != '\0');
}

/* ---- filters, fitness, planners --------------------------------------------------------- */

static void check_filter(am_plugin *p, am_session *s)
{
    const am_filter_def *d = (const am_filter_def *)p->header;
    am_params params = am_plugin_params(p);
    void *a = NULL, *b = NULL;
    am_error err = {0};
    assert_int_equal(d->create(&s->robot_host, &params, &s->task->view, &a, &err), AM_OK);
    assert_int_equal(d->create(&s->robot_host, &params, &s->task->view, &b, &err), AM_OK);
    am_robot_view view = am_session_robot_view(s);
    size_t n = s->robot_def->n_modules(s->robot);
    uint8_t *ka = malloc(2 * n), *kb = ka + n;
    char(*wa)[AM_REASON_MAX] = calloc(2 * n, AM_REASON_MAX), (*wb)[AM_REASON_MAX] = wa + n;
    assert_non_null(ka);
    assert_non_null(wa);
    memset(ka, 1, 2 * n);
    if (d->stage == AM_FILTER_TASK) {
        assert_non_null(d->task);
        assert_int_equal(d->task(a, &view, ka, wa, &err), AM_OK);
        assert_int_equal(d->task(b, &view, kb, wb, &err), AM_OK);
        assert_memory_equal(wa, wb, n * AM_REASON_MAX);
    } else {
        assert_int_equal(d->stage, AM_FILTER_CONFIG);
        assert_non_null(d->configure);
        am_state_desc desc;
        s->robot_def->describe(s->robot, s->start, &desc);
        d->configure(a, &view, s->start, &desc, ka);
        d->configure(b, &view, s->start, &desc, kb);
        d->configure(a, &view, s->start, &desc, kb); /* and again on a */
    }
    assert_memory_equal(ka, kb, n);
    free(ka);
    free(wa);
    d->destroy(a);
    d->destroy(b);
    d->destroy(NULL);
}

static void check_fitness(am_plugin *p)
{
    const am_fitness_def *d = (const am_fitness_def *)p->header;
    am_params params = am_plugin_params(p);
    void *a = NULL, *b = NULL;
    am_error err = {0};
    assert_int_equal(d->create(NULL, &params, &a, &err), AM_OK);
    assert_int_equal(d->create(NULL, &params, &b, &err), AM_OK);
    for (int k = 0; k < 10; k++) {
        am_fitness_terms t = {0.1 * k, -0.2 * k, 3.0 * k, k % 3, 5 + k, 0.05 * k, (size_t)(k % 3),
                              2, k % 2, k % 3 == 2};
        double sa = d->score(a, &t), sb = d->score(b, &t);
        assert_true(isfinite(sa) && sa == sb && sa == d->score(a, &t));
    }
    d->destroy(a);
    d->destroy(b);
    d->destroy(NULL);
}

/* The plan file of a run, without the run: section (what the machine measures). */
static char *plan_without_run(const char *planner, const char *out)
{
    char task[300];
    snprintf(task, sizeof task, "%s/cart.yaml", tmp);
    const char *argv[16] = {am_test_amplan(), "-t", task, "--planner", planner, "--seed", "3",
                            "--quiet", "--out", out};
    size_t n = 10;
    if (strcmp(planner, "ga") == 0) {
        /* A short GA run; ga.* would name a plugin not in other planners' runs. */
        argv[n++] = "--param";
        argv[n++] = "ga.generations=30";
    }
    argv[n] = NULL;
    static am_test_result r;
    assert_int_equal(am_test_run(argv, tmp, &r), 0);
    if (r.status != 0)
        fail_msg("planner %s on the cart: exit %d: %s", planner, r.status, r.err);
    char *text = am_test_plan_body(out);
    assert_non_null(text);
    return text;
}

static void check_planner(am_plugin *p)
{
    const am_planner_def *d = (const am_planner_def *)p->header;
    am_params params = am_plugin_params(p);
    void *a = NULL, *b = NULL;
    am_error err = {0};
    assert_int_equal(d->create(NULL, &params, &a, &err), AM_OK);
    assert_int_equal(d->create(NULL, &params, &b, &err), AM_OK);
    d->destroy(a);
    d->destroy(b);
    d->destroy(NULL);
    char out[400];
    snprintf(out, sizeof out, "%s/plan.yaml", tmp);
    char *first = plan_without_run(p->header->name, out);
    char *second = plan_without_run(p->header->name, out);
    assert_string_equal(first, second);
    assert_non_null(strstr(first, "result: {reached: true"));
    free(first);
    free(second);
}

static void test_other_kinds(void **state)
{
    (void)state;
    am_session s;
    memset(&s, 0, sizeof s);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = AM_SRC_DIR "/tasks/rover_one_sample.yaml"; /* filters need a robot with queries */
    o.quiet = 1;
    am_error err = {0};
    assert_int_equal(am_session_open(&s, &o, &err), AM_OK);
    am_loader *l;
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    for (size_t i = 0; i < n_plugins; i++) {
        const found *f = &plugins[i];
        if (f->kind == AM_KIND_ROBOT)
            continue;
        am_plugin *p = NULL;
        assert_int_equal(am_loader_open(l, f->path, f->kind, &p, &err), AM_OK);
        switch (f->kind) {
        case AM_KIND_SIM:
            check_sim(p);
            break;
        case AM_KIND_FILTER:
            check_filter(p, &s);
            break;
        case AM_KIND_FITNESS:
            check_fitness(p);
            break;
        case AM_KIND_PLANNER:
            check_planner(p);
            break;
        default:
            fail_msg("%s: unknown kind %d", f->path, (int)f->kind);
        }
        am_plugin_release(p);
    }
    am_loader_free(l);
    am_session_close(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptors_and_parameters),
        cmocka_unit_test(test_robots),
        cmocka_unit_test(test_other_kinds),
    };
    return cmocka_run_group_tests_name("conformance", tests, setup, teardown);
}
