/* The plan simplifier (core/src/simplify.c) on hand-built plans, for LIBRA,
 * the rover and the toy fixture robot: loops go, detours are shortcut, named
 * grabs become the relative ones that take the same peg, a shortcut that
 * would raise the peak torque is refused, and a shortest plan keeps its
 * length. Every result is stepped again from the start here. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "search.h"
#include "session.h"
#include "simplify.h"
#include "tree.h"

#define FIXTURES AM_BUILD_DIR "/tests/fixtures/plugins"
#define MAX_PLAN 256

/* The shortest ladder plan (tests/fixtures/plans/ladder_bfs.plan.yaml). */
static const char *const ladder_bfs[] = {
    "003", "001", "003", "001", "003", "003", "003", "005", "391", "200", "003", "003",
    "003", "005", "003", "005", "003", "212", "391", "100", "003", "003", "003", "003",
    "003", "003", "192", "391", "200", "003", "003", "003", "003", "003", "003", "216",
    "391", "100", "003", "002", "002", NULL};

typedef struct fx {
    am_session ses;
    am_search *s;
    const am_search_api *api;
} fx;

/* Open task with the --param settings params[] (NULL-terminated, or NULL). */
static void open_fx(fx *f, const char *task, const char *const *params)
{
    memset(f, 0, sizeof *f);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    for (size_t i = 0; params && params[i]; i++)
        o.params[o.n_params++] = params[i];
    am_error err = {0};
    am_status st = am_session_open(&f->ses, &o, &err);
    if (st == AM_OK)
        st = am_session_planner(&f->ses, &o, &err);
    am_search_config cfg = {0};
    cfg.jobs = 1;
    cfg.seed = 1;
    if (st == AM_OK)
        st = am_search_new(&f->ses, &cfg, &f->s, NULL, &err);
    if (st != AM_OK) {
        char line[2048];
        print_error("%s\n", am_error_format(&err, line, sizeof line));
    }
    assert_int_equal(st, AM_OK);
    f->api = am_search_table();
}

static void close_fx(fx *f)
{
    am_search_free(f->s);
    am_session_close(&f->ses);
}

static uint32_t slot_of(fx *f, const char *id)
{
    size_t n = f->api->n_modules(f->s);
    for (uint32_t k = 0; k < n; k++) {
        am_module_info mi;
        f->api->module_info(f->s, k, &mi);
        if (strcmp(mi.id, id) == 0)
            return k;
    }
    fail_msg("no module %s", id);
    return 0;
}

static const char *id_of(fx *f, uint32_t slot, am_module_info *mi)
{
    f->api->module_info(f->s, slot, mi);
    return mi->id;
}

/* The plan of ids[0..n) as slots; returns n. */
static size_t plan_of(fx *f, const char *const *ids, uint32_t *plan)
{
    size_t n = 0;
    for (; ids[n]; n++)
        plan[n] = slot_of(f, ids[n]);
    return n;
}

/* Step plan from the start: it must reach the goal at its last entry and
 * visit no state (key) twice. */
static void check_replays_without_repeats(fx *f, const uint32_t *plan, size_t n)
{
    size_t ss = f->api->state_size(f->s), ks = f->api->key_size(f->s);
    unsigned char *st = malloc(ss), *next = malloc(ss), *keys = malloc((n + 1) * ks);
    am_error err = {0};
    assert_int_equal(f->api->start(f->s, st, &err), AM_OK);
    f->api->key(f->s, st, keys);
    int goal = 0;
    for (size_t k = 0; k < n; k++) {
        int ok = 0;
        assert_false(goal);
        assert_int_equal(f->api->step(f->s, st, plan[k], next, &ok, &goal, &err), AM_OK);
        assert_true(ok);
        memcpy(st, next, ss);
        f->api->key(f->s, st, keys + (k + 1) * ks);
        for (size_t j = 0; j <= k; j++)
            assert_memory_not_equal(keys + j * ks, keys + (k + 1) * ks, ks);
    }
    assert_true(goal);
    free(st);
    free(next);
    free(keys);
}

/* prefix (NULL-terminated), then the shortest plan from its entry skip on,
 * as slots into plan; returns the length. */
static size_t detour_plan(fx *f, const char *const *prefix, size_t skip, uint32_t *plan)
{
    const char *ids[64];
    size_t n = 0;
    for (; prefix[n]; n++)
        ids[n] = prefix[n];
    for (size_t k = skip; ladder_bfs[k]; k++)
        ids[n++] = ladder_bfs[k];
    ids[n] = NULL;
    return plan_of(f, ids, plan);
}

/* am_simplify on plan[0..*n) with the defaults but canonical and budget
 * (robot steps; 0: the default's), checked never to be worse. */
static am_simplify_result simplify_with(fx *f, uint32_t *plan, size_t *n, int canonical,
                                        uint64_t budget)
{
    am_simplify_config c;
    am_simplify_defaults(&c);
    c.canonical = canonical;
    if (budget)
        c.budget = budget;
    am_simplify_result r;
    am_error err = {0};
    am_status st = am_simplify(f->s, &c, plan, n, MAX_PLAN, &r, &err);
    if (st != AM_OK || !r.done)
        print_error("%s%s\n", err.msg, r.why);
    assert_int_equal(st, AM_OK);
    assert_true(r.done);
    assert_int_equal(r.to, *n);
    assert_true(r.to <= r.from);
    assert_true(r.peak_to <= r.peak_from);
    assert_true(r.power_to <= r.power_from);
    check_replays_without_repeats(f, plan, *n);
    return r;
}

static am_simplify_result simplify(fx *f, uint32_t *plan, size_t *n, int canonical)
{
    return simplify_with(f, plan, n, canonical, 0);
}

/* A shortest plan keeps its length (bfs plans go through the simplifier). */
static void test_shortest_plan_keeps_its_length(void **state)
{
    (void)state;
    fx f;
    open_fx(&f, "tasks/ladder.yaml", NULL);
    uint32_t plan[MAX_PLAN];
    size_t n = plan_of(&f, ladder_bfs, plan);
    am_simplify_result r = simplify(&f, plan, &n, 1);
    assert_int_equal(r.from, 41);
    assert_int_equal(n, 41);
    assert_int_equal(r.loops, 0);
    assert_int_equal(r.shortcuts, 0);
    close_fx(&f);
}

/* Returns to a state already visited: a release and a grab of the same peg
 * (200 208), an inverse pair of moves and of turns (at the start, +y before
 * -y and + before -: the other orders leave the reach or the hip's range). One stretch from the
 * start back to it goes; the rest is the shortest plan. */
static void test_libra_loops(void **state)
{
    (void)state;
    fx f;
    open_fx(&f, "tasks/ladder.yaml", NULL);
    uint32_t plan[MAX_PLAN];
    static const char *const detour[] = {"200", "208", "003", "004", "005", "006", NULL};
    size_t n = detour_plan(&f, detour, 0, plan);
    assert_int_equal(n, 47);
    am_simplify_result r = simplify(&f, plan, &n, 0);
    assert_int_equal(r.from, 47);
    assert_int_equal(r.loops, 1);
    assert_int_equal(r.loop_modules, 6);
    assert_int_equal(n, 41);
    am_module_info mi;
    for (size_t k = 0; k < n; k++)
        assert_string_equal(id_of(&f, plan[k], &mi), ladder_bfs[k]);
    close_fx(&f);
}

/* A detour that never comes back to a plan state: turn, +y, turn back where
 * +y alone would do. No loop to cut; a shortcut takes it out. */
static void test_libra_shortcut(void **state)
{
    (void)state;
    fx f;
    open_fx(&f, "tasks/ladder.yaml", NULL);
    uint32_t plan[MAX_PLAN];
    assert_string_equal(ladder_bfs[0], "003");
    size_t n = detour_plan(&f, (const char *const[]){"005", "003", "006", NULL}, 1, plan);
    assert_int_equal(n, 43);
    am_simplify_result r = simplify(&f, plan, &n, 0);
    assert_int_equal(r.loops, 0);
    assert_true(r.shortcuts >= 1);
    assert_int_equal(r.shortcut_modules, 2);
    assert_int_equal(n, 41);
    close_fx(&f);
}

/* The budget is spread along the plan: a detour near the end (turn, +y,
 * turn back for the plan's +y at entry 38 of 41) is found on a budget of
 * 5000 robot steps, a small fraction of what detours around the whole plan
 * cost. Spent breadth-first from the start, the same budget (or 20 000)
 * went to the plan's first part and this detour stayed. */
static void test_libra_late_shortcut_small_budget(void **state)
{
    (void)state;
    fx f;
    open_fx(&f, "tasks/ladder.yaml", NULL);
    const char *ids[64];
    size_t k = 0;
    for (size_t i = 0; ladder_bfs[i]; i++) {
        if (i == 38) {
            assert_string_equal(ladder_bfs[i], "003");
            ids[k++] = "005";
            ids[k++] = "003";
            ids[k++] = "006";
        } else {
            ids[k++] = ladder_bfs[i];
        }
    }
    ids[k] = NULL;
    uint32_t plan[MAX_PLAN];
    size_t n = plan_of(&f, ids, plan);
    assert_int_equal(n, 43);
    am_simplify_result r = simplify_with(&f, plan, &n, 0, 5000);
    assert_int_equal(r.loops, 0);
    assert_true(r.shortcuts >= 1);
    assert_int_equal(n, 41);
    close_fx(&f);
}

/* Each relative grab of the shortest plan written as the named grab of the
 * peg it takes (NXX) comes back as the relative module (N91, N92 or N93),
 * unless canonical grabs are off. */
static void test_libra_canonical_grabs(void **state)
{
    (void)state;
    fx f;
    open_fx(&f, "tasks/ladder.yaml", NULL);
    uint32_t plan[MAX_PLAN], named[MAX_PLAN];
    size_t n = plan_of(&f, ladder_bfs, plan);
    /* Which peg each relative grab takes: the leg's contact after it. */
    size_t ss = f.api->state_size(f.s);
    unsigned char *st = malloc(ss), *next = malloc(ss);
    am_error err = {0};
    assert_int_equal(f.api->start(f.s, st, &err), AM_OK);
    size_t renamed = 0, at[16];
    for (size_t k = 0; k < n; k++) {
        int ok, goal;
        assert_int_equal(f.api->step(f.s, st, plan[k], next, &ok, &goal, &err), AM_OK);
        assert_true(ok);
        am_module_info mi;
        const char *id = id_of(&f, plan[k], &mi);
        named[k] = plan[k];
        if (id[1] == '9') {
            am_state_desc d;
            f.ses.robot_def->describe(f.ses.robot, next, &d);
            int leg = id[0] - '1';
            char nid[8];
            snprintf(nid, sizeof nid, "%d%02d", leg + 1, d.limb[leg].contact_id % 100);
            named[k] = slot_of(&f, nid);
            if (renamed < 16)
                at[renamed] = k;
            renamed++;
        }
        memcpy(st, next, ss);
    }
    free(st);
    free(next);
    assert_int_equal(renamed, 5); /* 391, 391, 192, 391, 391 */
    uint32_t keep[MAX_PLAN];
    memcpy(keep, named, n * sizeof *named);
    size_t m = n;
    am_simplify_result off = simplify(&f, keep, &m, 0);
    assert_int_equal(off.canonical, 0);
    assert_memory_equal(keep, named, n * sizeof *named);
    m = n;
    am_simplify_result on = simplify(&f, named, &m, 1);
    assert_int_equal(m, 41);
    assert_true(on.canonical >= 5);
    am_module_info mi;
    for (size_t k = 0; k < 5; k++)
        assert_string_equal(id_of(&f, named[at[k]], &mi), ladder_bfs[at[k]]);
    close_fx(&f);
}

/* The toy robot has a hot spot on the start's column, 20 steps up. The plan
 * steps aside around it (48 modules); straight up is 46, but through the
 * hot spot: refused, the plan stays 48. Without the load, the same plan
 * becomes the straight one. */
static void test_shortcut_raising_the_peak_is_refused(void **state)
{
    (void)state;
    setenv("AMPLAN_PLUGIN_PATH", FIXTURES, 1);
    const char *ids[64];
    size_t k = 0;
    for (int i = 0; i < 17; i++)
        ids[k++] = "003";
    ids[k++] = "002";
    for (int i = 0; i < 6; i++)
        ids[k++] = "003";
    ids[k++] = "001";
    for (int i = 0; i < 23; i++)
        ids[k++] = "003";
    ids[k] = NULL;
    uint32_t plan[MAX_PLAN];
    fx f;
    open_fx(&f, "tests/fixtures/tasks/toy_simplify.yaml",
            (const char *const[]){"toy.step=0.02", "toy.hot_torque=4", "toy.hot_y=0.4", NULL});
    size_t n = plan_of(&f, ids, plan);
    assert_int_equal(n, 48);
    am_simplify_result r = simplify(&f, plan, &n, 1);
    assert_int_equal(n, 48);
    assert_true(r.peak_to == 0);
    close_fx(&f);

    open_fx(&f, "tests/fixtures/tasks/toy_simplify.yaml",
            (const char *const[]){"toy.step=0.02", "toy.hot_torque=0", "toy.hot_y=0.4", NULL});
    n = plan_of(&f, ids, plan);
    r = simplify(&f, plan, &n, 1);
    assert_int_equal(n, 46);
    close_fx(&f);
    unsetenv("AMPLAN_PLUGIN_PATH");
}

/* The rover: drive too far, deploy to the nearest rock, grab, stow, drive
 * back, with a back-and-forth on the way out. The loop goes; the shortest
 * plan (deploy earlier to the 2nd nearest rock, 29 modules) loads the arm
 * more than this plan does, so it is not taken. */
static void test_rover_loop_and_peak(void **state)
{
    (void)state;
    fx f;
    open_fx(&f, "tasks/rover_one_sample.yaml", NULL);
    const char *ids[80];
    size_t k = 0;
    for (int i = 0; i < 19; i++) {
        ids[k++] = "001";
        if (i == 4)
            ids[k++] = "002", ids[k++] = "001";
    }
    ids[k++] = "091";
    ids[k++] = "020";
    ids[k++] = "010";
    for (int i = 0; i < 19; i++)
        ids[k++] = "002";
    ids[k] = NULL;
    uint32_t plan[MAX_PLAN];
    size_t n = plan_of(&f, ids, plan);
    am_simplify_result r = simplify(&f, plan, &n, 1);
    assert_true(r.loops >= 1);
    assert_int_equal(r.loop_modules, 2);
    assert_true(n > 29);
    assert_true(n <= 41);
    close_fx(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shortest_plan_keeps_its_length),
        cmocka_unit_test(test_libra_loops),
        cmocka_unit_test(test_libra_shortcut),
        cmocka_unit_test(test_libra_late_shortcut_small_budget),
        cmocka_unit_test(test_libra_canonical_grabs),
        cmocka_unit_test(test_shortcut_raising_the_peak_is_refused),
        cmocka_unit_test(test_rover_loop_and_peak),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
