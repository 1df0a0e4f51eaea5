/* The filter plugins (plugins/filter_*) on the LIBRA robot, loaded by name
 * through the core loader: every removal of the configuration filters is
 * checked against the robot's own apply() on random reachable states, the
 * workspace filter on a task with pegs beyond reach, and exact removals at
 * the ladder's start. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <amplan/filter.h>

#include "session.h"
#include "support/rng.h"
#include "support/open_session.h"
#include "tree.h"

#define IN 0.0254

typedef struct fx {
    am_session s;
    const am_robot_def *d;
    void *r;
    size_t size;
    void *start;
    am_robot_view view;
} fx;

/* One loaded filter instance. */
typedef struct flt {
    am_plugin *p;
    const am_filter_def *d;
    void *inst;
    am_host_ctx ctx;
    am_host host;
} flt;

/* The reconstruction model: the hand values here are its round numbers
 * (tests/libra_fixture.h), and the libra_* fixtures are its layouts. */
static void open_task(fx *f, const char *task)
{
    am_error err = {0};
    am_test_open_session_param(&f->s, task, 0, "libra.model=reconstruction");
    f->d = f->s.robot_def;
    f->r = f->s.robot;
    f->size = f->d->state_size(f->r);
    f->start = calloc(1, f->size);
    assert_int_equal(f->d->start_state(f->r, f->start, &err), AM_OK);
    f->view = (am_robot_view){f->d, f->r, f->start};
}

static void close_task(fx *f)
{
    free(f->start);
    am_session_close(&f->s);
}

/* Load filter name by its descriptor name; param "NAME=VALUE" or NULL. */
static void open_filter(fx *f, const char *name, const char *param, flt *out)
{
    memset(out, 0, sizeof *out);
    am_error err = {0};
    am_status st = am_loader_find(f->s.loader, AM_KIND_FILTER, name, &out->p, &err);
    if (st != AM_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(st, AM_OK);
    if (param) {
        char buf[128];
        snprintf(buf, sizeof buf, "%s", param);
        char *eq = strchr(buf, '=');
        assert_non_null(eq);
        *eq = 0;
        assert_int_equal(am_plugin_set_param(out->p, buf, eq + 1, "test", &err), AM_OK);
    }
    out->d = (const am_filter_def *)out->p->header;
    out->ctx = (am_host_ctx){name, 1};
    out->host = (am_host){sizeof(am_host), AM_ABI_MAJOR, AM_ABI_MINOR, &out->ctx, am_host_log,
                          am_tree_reader(), NULL};
    am_params params = am_plugin_params(out->p);
    assert_int_equal(out->d->create(&out->host, &params, &f->s.task->view, &out->inst, &err),
                     AM_OK);
}

static void close_filter(flt *x)
{
    x->d->destroy(x->inst);
    x->d->destroy(NULL); /* a no-op */
    am_plugin_release(x->p);
}

static size_t module(fx *f, const char *id)
{
    for (size_t m = 0; m < f->s.n_modules; m++)
        if (strcmp(f->s.modules[m].id, id) == 0)
            return m;
    fail_msg("no module %s", id);
    return 0;
}

/* Run a configuration filter on state: keep starts all ones. */
static void configure(fx *f, const flt *x, const am_robot_view *view, const void *state,
                      uint8_t *keep)
{
    am_state_desc desc;
    f->d->describe(f->r, state, &desc);
    memset(keep, 1, f->s.n_modules);
    x->d->configure(x->inst, view, state, &desc, keep);
}

/* ---- (a) soundness: a removed module really fails ------------------------------ */

/* Step cur on with a random feasible module (next is scratch); 0 if none
 * of 500 tries was feasible. */
static int step_on(fx *f, void *cur, void *next, uint64_t *seed)
{
    for (int tries = 0; tries < 500; tries++) {
        am_step st;
        size_t m = splitmix64(seed) % f->s.n_modules;
        assert_int_equal(f->d->apply(f->r, cur, m, next, &st), AM_OK);
        if (st.ok) {
            memcpy(cur, next, f->size);
            return 1;
        }
    }
    return 0;
}

static void test_config_filters_remove_only_failures(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    flt reach, support;
    open_filter(&f, "reach", NULL, &reach);
    open_filter(&f, "support", NULL, &support);
    assert_int_equal(reach.d->stage, AM_FILTER_CONFIG);
    assert_int_equal(support.d->stage, AM_FILTER_CONFIG);
    assert_null(reach.d->task);
    assert_null(support.d->task);

    const size_t n = f.s.n_modules, want_states = 2000;
    uint8_t *kr = malloc(n), *ks = malloc(n);
    void *cur = calloc(1, f.size), *next = calloc(1, f.size);
    uint64_t seed = 20240601;
    size_t states = 0, removed[2] = {0, 0}, kept_failing = 0, kept = 0;
    while (states < want_states) {
        memcpy(cur, f.start, f.size);
        /* A random feasible walk from the start; every state on it is checked. */
        for (int step_no = 0; step_no < 60 && states < want_states; step_no++) {
            configure(&f, &reach, &f.view, cur, kr);
            configure(&f, &support, &f.view, cur, ks);
            for (size_t m = 0; m < n; m++) {
                am_step st;
                assert_int_equal(f.d->apply(f.r, cur, m, next, &st), AM_OK);
                if (!kr[m] || !ks[m]) {
                    if (st.ok)
                        print_error("state %zu: filter '%s' removed module %s, which succeeds\n",
                                    states, !kr[m] ? "reach" : "support", f.s.modules[m].id);
                    assert_false(st.ok);
                    removed[0] += !kr[m];
                    removed[1] += !ks[m];
                } else {
                    kept++;
                    kept_failing += !st.ok;
                }
            }
            states++;
            if (!step_on(&f, cur, next, &seed))
                break;
        }
    }
    print_message("%zu states: %zu removals by 'reach' and %zu by 'support' checked, all fail; "
                  "%zu of the %zu kept modules fail too\n",
                  states, removed[0], removed[1], kept_failing, kept);
    /* The check is not vacuous: both filters removed plenty. */
    assert_true(removed[0] > 20 * want_states);
    assert_true(removed[1] > want_states / 10);
    free(kr);
    free(ks);
    free(cur);
    free(next);
    close_filter(&reach);
    close_filter(&support);
    close_task(&f);
}

/* ---- (a2) the hot path's cheaper calls (ABI 1.6) --------------------------------- */

/* On random reachable states: describe_geometry is describe without the
 * torques; reach and support, which say they read only geometry, remove the
 * same modules from either description; apply_quiet gives apply's next
 * state, verdict and figures bit for bit, with an empty reason. */
static void test_geometry_description_and_quiet_apply(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    flt reach, support;
    open_filter(&f, "reach", NULL, &reach);
    open_filter(&f, "support", NULL, &support);
    assert_int_equal(am_filter_reads(reach.d), AM_FILTER_READS_GEOMETRY);
    assert_int_equal(am_filter_reads(support.d), AM_FILTER_READS_GEOMETRY);
    assert_true(f.d->header.size >= offsetof(am_robot_def, describe_geometry) +
                                        sizeof f.d->describe_geometry);
    assert_non_null(f.d->apply_quiet);
    assert_non_null(f.d->describe_geometry);

    const size_t n = f.s.n_modules;
    uint8_t *k_full = malloc(n), *k_geom = malloc(n);
    void *cur = calloc(1, f.size), *na = calloc(1, f.size), *nq = calloc(1, f.size);
    uint64_t seed = 20261217;
    size_t states = 0, torqued = 0, failures = 0;
    while (states < 300) {
        memcpy(cur, f.start, f.size);
        for (int step_no = 0; step_no < 40 && states < 300; step_no++, states++) {
            am_state_desc full, geom;
            f.d->describe(f.r, cur, &full);
            f.d->describe_geometry(f.r, cur, &geom);
            torqued += full.peak_torque > 0;
            assert_true(geom.peak_torque == 0);
            for (uint32_t l = 0; l < full.n_limbs; l++)
                for (uint32_t j = 0; j < full.limb[l].n_joints; j++) {
                    assert_true(geom.limb[l].torque[j] == 0);
                    full.limb[l].torque[j] = 0;
                }
            full.peak_torque = 0;
            assert_memory_equal(&full, &geom, sizeof full);
            const flt *fl[2] = {&reach, &support};
            for (int k = 0; k < 2; k++) {
                f.d->describe(f.r, cur, &full);
                memset(k_full, 1, n);
                memset(k_geom, 1, n);
                fl[k]->d->configure(fl[k]->inst, &f.view, cur, &full, k_full);
                fl[k]->d->configure(fl[k]->inst, &f.view, cur, &geom, k_geom);
                assert_memory_equal(k_full, k_geom, n);
            }
            for (size_t m = 0; m < n; m++) {
                am_step sa, sq;
                memset(&sq, 0x5a, sizeof sq); /* whatever was there goes */
                assert_int_equal(f.d->apply(f.r, cur, m, na, &sa), AM_OK);
                assert_int_equal(f.d->apply_quiet(f.r, cur, m, nq, &sq), AM_OK);
                assert_memory_equal(na, nq, f.size);
                assert_int_equal(sa.ok, sq.ok);
                assert_string_equal(sq.reason, "");
                assert_memory_equal(&sa.peak_torque, &sq.peak_torque, sizeof sa.peak_torque);
                assert_memory_equal(&sa.torque_ratio, &sq.torque_ratio, sizeof sa.torque_ratio);
                assert_memory_equal(&sa.power, &sq.power, sizeof sa.power);
                assert_memory_equal(&sa.stability, &sq.stability, sizeof sa.stability);
                if (!sa.ok) {
                    assert_true(sa.reason[0] != '\0');
                    failures++;
                }
            }
            if (!step_on(&f, cur, na, &seed))
                break;
        }
    }
    /* Not vacuous: the states bear torques, and most tries fail. */
    assert_true(torqued > states / 2);
    assert_true(failures > states * n / 2);
    free(k_full);
    free(k_geom);
    free(cur);
    free(na);
    free(nq);
    close_filter(&reach);
    close_filter(&support);
    close_task(&f);
}

/* ---- (b) workspace -------------------------------------------------------------- */

static void check_workspace(const char *margin, const char *const *removed_pegs,
                            size_t n_removed)
{
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_far_peg.yaml");
    flt w;
    open_filter(&f, "workspace", margin, &w);
    assert_int_equal(w.d->stage, AM_FILTER_TASK);
    assert_null(w.d->configure);
    const size_t n = f.s.n_modules;
    uint8_t *keep = malloc(n);
    char(*why)[AM_REASON_MAX] = calloc(n, sizeof *why);
    memset(keep, 1, n);
    /* A module removed earlier stays removed, its reason untouched. */
    size_t pre = module(&f, "001");
    keep[pre] = 0;
    snprintf(why[pre], sizeof why[pre], "excluded earlier");
    am_error err = {0};
    assert_int_equal(w.d->task(w.inst, &f.view, keep, why, &err), AM_OK);
    assert_int_equal(keep[pre], 0);
    assert_string_equal(why[pre], "excluded earlier");
    keep[pre] = 1;
    why[pre][0] = 0;

    for (size_t m = 0; m < n; m++) {
        const char *id = f.s.modules[m].id;
        int should_go = 0;
        /* NXX grasps of the listed pegs, for every leg. */
        for (size_t k = 0; k < n_removed; k++)
            should_go |= id[0] >= '1' && id[0] <= '3' && strcmp(id + 1, removed_pegs[k]) == 0;
        if (keep[m] == should_go)
            print_error("module %s: kept %d, expected %d (%s)\n", id, keep[m], !should_go,
                        why[m]);
        assert_int_equal(keep[m], !should_go);
        if (!should_go)
            assert_string_equal(why[m], "");
    }
    free(keep);
    free(why);
    close_filter(&w);
    close_task(&f);
}

static void test_workspace_removes_far_pegs(void **state)
{
    (void)state;
    const char *far[] = {"89", "90"};
    check_workspace(NULL, far, 2);

    /* The reason, in numbers: peg 90 at (60, 20) in; the body's region is
     * x in [-0.15, 0.15] m, y in [6 in - 0.15, 30 in + 0.15] m; LIBRA's
     * legs reach 0.10 + 2 * 0.16 cos(5 deg) = 0.4188 m from the body. */
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_far_peg.yaml");
    flt w;
    open_filter(&f, "workspace", NULL, &w);
    uint8_t *keep = malloc(f.s.n_modules);
    char(*why)[AM_REASON_MAX] = calloc(f.s.n_modules, sizeof *why);
    memset(keep, 1, f.s.n_modules);
    am_error err = {0};
    assert_int_equal(w.d->task(w.inst, &f.view, keep, why, &err), AM_OK);
    assert_string_equal(why[module(&f, "290")],
                        "its contact at (1.524, 0.508) m is 1.374 m from where the body can be; "
                        "no limb reaches beyond 0.419 m");
    assert_string_equal(why[module(&f, "189")],
                        "its contact at (0.584, 0.508) m is 0.434 m from where the body can be; "
                        "no limb reaches beyond 0.419 m");
    free(keep);
    free(why);
    close_filter(&w);
    close_task(&f);
}

static void test_workspace_margin(void **state)
{
    (void)state;
    /* No margin: the region is the segment x = 0, y in [6, 30] in; pegs 17
     * and 18 at y = 48 in are 0.48 m from it, peg 88 0.56 m. */
    const char *far[] = {"17", "18", "88", "89", "90"};
    check_workspace("margin=0", far, 5);
    /* A wide margin keeps every peg. */
    check_workspace("margin=2", NULL, 0);
}

/* ---- queries missing: nothing is removed --------------------------------------- */

static void test_filters_without_queries_remove_nothing(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_far_peg.yaml");
    flt w, reach, support;
    open_filter(&f, "workspace", NULL, &w);
    open_filter(&f, "reach", NULL, &reach);
    open_filter(&f, "support", NULL, &support);
    const size_t n = f.s.n_modules;
    uint8_t *keep = malloc(n);
    char(*why)[AM_REASON_MAX] = calloc(n, sizeof *why);
    void *s = calloc(1, f.size);
    am_step st;
    assert_int_equal(f.d->apply(f.r, f.start, module(&f, "300"), s, &st), AM_OK);
    assert_true(st.ok); /* on two legs: support would remove plenty */

    for (int q = 0; q < 5; q++) {
        am_robot_def d = *f.d;
        switch (q) {
        case 0: d.module_action = NULL; break;
        case 1: d.reach = NULL; break;
        case 2: d.contact_at = NULL; break;
        case 3: d.n_contacts = NULL; break;
        case 4: d.stage_target = NULL; break;
        }
        am_robot_view v = {&d, f.r, f.start};
        memset(keep, 1, n);
        am_error err = {0};
        assert_int_equal(w.d->task(w.inst, &v, keep, why, &err), AM_OK);
        for (size_t m = 0; m < n; m++) {
            assert_int_equal(keep[m], 1);
            assert_string_equal(why[m], "");
        }
        configure(&f, &reach, &v, s, keep);
        size_t k = 0;
        for (size_t m = 0; m < n; m++)
            k += keep[m];
        /* reach needs module_action, reach, contact_at and n_contacts. */
        assert_int_equal(k == n, q <= 3);
        configure(&f, &support, &v, s, keep);
        k = 0;
        for (size_t m = 0; m < n; m++)
            k += keep[m];
        /* support needs module_action and reach only. */
        assert_int_equal(k == n, q <= 1);
    }
    free(s);
    free(keep);
    free(why);
    close_filter(&w);
    close_filter(&reach);
    close_filter(&support);
    close_task(&f);
}

/* ---- (c) exact cases at the ladder's start --------------------------------------- */

/* keep must clear exactly the listed ids among all modules. */
static void expect_removed(fx *f, const uint8_t *keep, const char *const *ids, size_t n_ids,
                           const char *what)
{
    for (size_t m = 0; m < f->s.n_modules; m++) {
        int listed = 0;
        for (size_t k = 0; k < n_ids; k++)
            listed |= strcmp(f->s.modules[m].id, ids[k]) == 0;
        if (keep[m] == listed)
            print_error("%s: module %s %s\n", what, f->s.modules[m].id,
                        listed ? "kept, expected removed" : "removed, expected kept");
        assert_int_equal(keep[m], !listed);
    }
}

/* Start: body at (0, 6) in, legs 1, 2, 3 on pegs 7, 8, 2. Hips (m): leg 1
 * (-0.0866, 0.2024), leg 2 (0.0866, 0.2024), leg 3 (0, 0.0524); each leg
 * reaches [0.16, 0.3188] m. Leg 1 reaches pegs 1 (0.213), 2 (0.313),
 * 4 (0.244), 6 (0.260), 7 (0.263); peg 3 (0.083) and 5 (0.122) are too close.
 * Leg 2 mirrors it. Leg 3 reaches pegs 1..4 (0.161, 0.182) and 5, 6 (0.295). */
static void test_reach_at_start(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    flt reach;
    open_filter(&f, "reach", NULL, &reach);
    uint8_t *keep = malloc(f.s.n_modules);
    configure(&f, &reach, &f.view, f.start, keep);
    /* Held pegs 7, 8, 2 for every leg; out of reach: the rest but the kept. */
    const char *removed[] = {
        "102", "103", "105", "107", "108", "109", "110", "111", "112", "113", "114", "115",
        "116", "117", "118", "202", "204", "206", "207", "208", "209", "210", "211", "212",
        "213", "214", "215", "216", "217", "218", "302", "307", "308", "309", "310", "311",
        "312", "313", "314", "315", "316", "317", "318"};
    expect_removed(&f, keep, removed, sizeof removed / sizeof removed[0], "reach at start");
    free(keep);
    close_filter(&reach);
    close_task(&f);
}

static void test_support_at_start_and_on_two_legs(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    flt support;
    open_filter(&f, "support", NULL, &support);
    uint8_t *keep = malloc(f.s.n_modules);
    /* Three legs hold: any one may let go. */
    configure(&f, &support, &f.view, f.start, keep);
    expect_removed(&f, keep, NULL, 0, "support at start");

    /* After 300 (leg 3 lets go), legs 1 and 2 must stay: no release, no
     * regrasp by them; leg 3 has nothing to release but may grasp. */
    void *s = calloc(1, f.size);
    am_step st;
    assert_int_equal(f.d->apply(f.r, f.start, module(&f, "300"), s, &st), AM_OK);
    assert_true(st.ok);
    configure(&f, &support, &f.view, s, keep);
    const char *removed[64];
    size_t n = 0;
    static const char *const fixed[] = {"100", "191", "192", "193", "199", "200",
                                        "291", "292", "293", "299", "300"};
    for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
        removed[n++] = fixed[k];
    for (size_t m = 0; m < f.s.n_modules; m++) {
        const char *id = f.s.modules[m].id;
        if ((id[0] == '1' || id[0] == '2') && strcmp(id + 1, "00") != 0 && id[1] != '9')
            removed[n++] = id; /* 1XX, 2XX */
    }
    assert_int_equal(n, 11 + 2 * 18);
    expect_removed(&f, keep, removed, n, "support on legs 1 and 2");
    free(s);
    free(keep);
    close_filter(&support);
    close_task(&f);
}

/* Config filters only clear: an all-removed keep stays all removed. */
static void test_config_filters_only_clear(void **state)
{
    (void)state;
    fx f;
    open_task(&f, "tests/fixtures/tasks/libra_ladder12.yaml");
    flt reach, support;
    open_filter(&f, "reach", NULL, &reach);
    open_filter(&f, "support", NULL, &support);
    am_state_desc desc;
    f.d->describe(f.r, f.start, &desc);
    uint8_t *keep = calloc(f.s.n_modules, 1);
    reach.d->configure(reach.inst, &f.view, f.start, &desc, keep);
    support.d->configure(support.inst, &f.view, f.start, &desc, keep);
    for (size_t m = 0; m < f.s.n_modules; m++)
        assert_int_equal(keep[m], 0);
    free(keep);
    close_filter(&reach);
    close_filter(&support);
    close_task(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_filters_remove_only_failures),
        cmocka_unit_test(test_geometry_description_and_quiet_apply),
        cmocka_unit_test(test_workspace_removes_far_pegs),
        cmocka_unit_test(test_workspace_margin),
        cmocka_unit_test(test_filters_without_queries_remove_nothing),
        cmocka_unit_test(test_reach_at_start),
        cmocka_unit_test(test_support_at_start_and_on_two_legs),
        cmocka_unit_test(test_config_filters_only_clear),
    };
    return cmocka_run_group_tests_name("filters", tests, NULL, NULL);
}
