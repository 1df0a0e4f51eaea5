/* The plugin loader: fixture plugins refused with their exact messages,
 * name resolution on the search path, parameters, reference counts. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

#include <amplan/filter.h>
#include <amplan/robot.h>

#include "loader.h"
#include "tree.h"

#define FIXTURES AM_BUILD_DIR "/tests/fixtures/plugins"

static const char *formatted(const am_error *err)
{
    static char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    return am_error_format(err, line, sizeof line);
}

/* Open fixture file as a robot and return the refusal, rendered. */
static const char *refusal_of(const char *file, am_status *st)
{
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    am_plugin *p = NULL;
    *st = am_loader_open(l, file, AM_KIND_ROBOT, &p, &err);
    assert_null(p);
    am_loader_free(l);
    return formatted(&err);
}

static void test_no_entry_symbol(void **state)
{
    (void)state;
    am_status st;
    const char *msg = refusal_of(FIXTURES "/no_entry.so", &st);
    assert_int_equal(st, AM_ERR_PLUGIN);
    assert_string_equal(msg, FIXTURES "/no_entry.so: no 'amplan_plugin' symbol: not an amplan plugin");
}

/* Fixture file, a robot called name built for ABI major.minor, is refused
 * because majors must match. */
static void refused_for_major(const char *file, const char *name, int major, int minor)
{
    am_status st;
    const char *msg = refusal_of(file, &st);
    char want[1024];
    snprintf(want, sizeof want,
             "%s: robot plugin '%s' (descriptor 0) was built for amplan ABI %d.%d; this amplan "
             "has ABI %d.%d (major versions must match)",
             file, name, major, minor, AM_ABI_MAJOR, AM_ABI_MINOR);
    assert_int_equal(st, AM_ERR_PLUGIN);
    assert_string_equal(msg, want);
}

static void test_future_major_abi(void **state)
{
    (void)state;
    refused_for_major(FIXTURES "/future_abi.so", "future", AM_ABI_MAJOR + 1, 0);
}

static void test_past_major_abi(void **state)
{
    (void)state;
    refused_for_major(FIXTURES "/past_abi.so", "past", AM_ABI_MAJOR - 1, AM_ABI_MINOR);
}

static void test_future_minor_abi(void **state)
{
    (void)state;
    am_status st;
    const char *msg = refusal_of(FIXTURES "/future_minor.so", &st);
    char want[1024];
    snprintf(want, sizeof want,
             "%s: robot plugin 'newer' (descriptor 0) was built for amplan ABI %d.%d; this amplan "
             "has ABI %d.%d (the plugin needs a newer amplan)",
             FIXTURES "/future_minor.so", AM_ABI_MAJOR, AM_ABI_MINOR + 1, AM_ABI_MAJOR,
             AM_ABI_MINOR);
    assert_string_equal(msg, want);
}

/* Fixture file, a robot called name with a header-sized descriptor, is
 * refused for its size. */
static void refused_as_too_small(const char *file, const char *name)
{
    am_status st;
    const char *msg = refusal_of(file, &st);
    char want[1024];
    snprintf(want, sizeof want,
             "%s: robot plugin '%s': descriptor size %zu is smaller than the %zu bytes an ABI "
             "%d.%d robot descriptor needs",
             file, name, sizeof(am_plugin_header), offsetof(am_robot_def, draw), AM_ABI_MAJOR,
             AM_ABI_MINOR);
    assert_int_equal(st, AM_ERR_PLUGIN);
    assert_string_equal(msg, want);
}

static void test_descriptor_too_small(void **state)
{
    (void)state;
    refused_as_too_small(FIXTURES "/small_descriptor.so", "small");
}

/* An ABI x.0 descriptor is held to the x.0 size: an older minor version
 * excuses only the fields added after it. */
static void test_descriptor_too_small_for_minor_0(void **state)
{
    (void)state;
    refused_as_too_small(FIXTURES "/small_abi10.so", "small10");
}

static void test_default_outside_range(void **state)
{
    (void)state;
    am_status st;
    const char *msg = refusal_of(FIXTURES "/bad_default.so", &st);
    assert_int_equal(st, AM_ERR_PLUGIN);
    assert_string_equal(msg, FIXTURES "/bad_default.so: robot plugin 'baddefault' parameter "
                                      "'reach' default 0.5 m is outside its range [0, 0.32]");
}

/* An ABI 1.0 robot: a minor version older, its descriptor shorter. */
static void test_older_minor_abi(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    am_plugin *p = NULL;
    assert_int_equal(am_loader_open(l, FIXTURES "/abi10_robot.so", AM_KIND_ROBOT, &p, &err),
                     AM_OK);
    assert_int_equal(p->header->abi_minor, 0);
    assert_true(p->header->size < sizeof(am_robot_def));
    am_plugin_release(p);
    /* A 1.2 simulation, without 1.4's replay_drive_ff. */
    assert_int_equal(am_loader_open(l, FIXTURES "/abi12_sim.so", AM_KIND_SIM, &p, &err), AM_OK);
    assert_int_equal(p->header->abi_minor, 2);
    assert_null(am_sim_drive_ff_of((const am_sim_def *)p->header));
    am_plugin_release(p);
    /* A 1.5 configuration filter, without 1.6's `reads`: it loads, and reads
     * as "everything", whatever lies past its descriptor. */
    assert_int_equal(am_loader_open(l, FIXTURES "/abi15_filter.so", AM_KIND_FILTER, &p, &err),
                     AM_OK);
    assert_int_equal(p->header->abi_minor, 5);
    assert_true(p->header->size < sizeof(am_filter_def));
    assert_int_equal(am_filter_reads((const am_filter_def *)p->header), 0);
    am_plugin_release(p);
    am_loader_free(l);
}

static void test_create_fails(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    am_plugin *p = NULL;
    assert_int_equal(am_loader_open(l, FIXTURES "/create_fails.so", AM_KIND_ROBOT, &p, &err),
                     AM_OK);
    const am_robot_def *d = (const am_robot_def *)p->header;
    am_params params = am_plugin_params(p);
    void *inst = (void *)1;
    am_error cerr = {0};
    assert_int_equal(d->create(NULL, &params, NULL, &inst, &cerr), AM_ERR_PLUGIN);
    assert_null(inst);
    assert_string_equal(cerr.msg, "the motor controller did not answer");
    am_plugin_release(p);
    am_loader_free(l);
}

static void test_find_by_name(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(FIXTURES, &l, &err), AM_OK);
    assert_string_equal(am_loader_dirs(l)[0], FIXTURES);
    am_plugin *p = NULL;
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "toy", &p, &err), AM_OK);
    assert_string_equal(p->header->name, "toy");
    assert_string_equal(p->path, FIXTURES "/toy_robot.so");
    am_plugin_release(p);

    /* A name offered only by a refused file: the refusal, not "not found". */
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "future", &p, &err), AM_ERR_PLUGIN);
    assert_non_null(strstr(formatted(&err), "future_abi.so: robot plugin 'future' (descriptor 0) "
                                            "was built for amplan ABI"));

    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "nosuch", &p, &err), AM_ERR_PLUGIN);
    assert_non_null(strstr(err.msg, "no robot plugin named 'nosuch' (found: "));
    assert_non_null(strstr(err.msg, "toy"));
    assert_int_equal(am_loader_find(l, AM_KIND_PLANNER, "nosuch", &p, &err), AM_ERR_PLUGIN);
    char want[256];
    snprintf(want, sizeof want, "no planner plugin named 'nosuch' (found: fixplan");
    assert_memory_equal(err.msg, want, strlen(want));
    assert_non_null(strstr(err.msg, "; search path: " FIXTURES ":"));
    am_loader_free(l);
}

static void test_search_path_order(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new("/nonexistent/a:" FIXTURES, &l, &err), AM_OK);
    const char *const *d = am_loader_dirs(l);
    assert_string_equal(d[0], "/nonexistent/a");
    assert_string_equal(d[1], FIXTURES);
    assert_string_equal(d[2], AM_BUILD_DIR "/plugins");
    assert_string_equal(d[3], AM_BUILD_DIR "/robots");
    assert_string_equal(d[4], AM_PLUGIN_INSTALL_DIR);
    assert_null(d[5]);
    am_loader_free(l);
}

static void test_parameters(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(FIXTURES, &l, &err), AM_OK);
    am_plugin *p;
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "toy", &p, &err), AM_OK);
    am_params v = am_plugin_params(p);
    assert_int_equal(v.count, 6);
    assert_true(v.value[0].num == 0.1); /* the declared default */
    assert_string_equal(v.value[1].str, "toy");

    assert_int_equal(am_plugin_set_param(p, "step", "0.25", "--param toy.step=0.25", &err), AM_OK);
    assert_true(v.value[0].num == 0.25);
    assert_int_equal(am_plugin_set_param(p, "label", "climber", "x", &err), AM_OK);
    assert_string_equal(v.value[1].str, "climber");
    assert_int_equal(am_plugin_set_param(p, "verbose", "true", "x", &err), AM_OK);
    assert_true(v.value[2].num == 1);

    assert_int_equal(am_plugin_set_param(p, "step", "2", "--param toy.step=2", &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "--param toy.step=2: parameter 'step' of robot 'toy' must be in "
                                 "[0.001, 1] m, got 2");
    assert_true(v.value[0].num == 0.25); /* a refused value changes nothing */
    assert_int_equal(am_plugin_set_param(p, "legs", "2.5", "f.yaml:3:9", &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "f.yaml:3:9: parameter 'legs' of robot 'toy' must be an integer "
                                 "in [2, 3], got '2.5'");
    assert_int_equal(am_plugin_set_param(p, "step", "fast", "w", &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "w: parameter 'step' of robot 'toy' must be a number in "
                                 "[0.001, 1] m, got 'fast'");
    assert_int_equal(am_plugin_set_param(p, "verbose", "maybe", "w", &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "w: parameter 'verbose' of robot 'toy' must be a boolean (true "
                                 "or false) in [0, 1], got 'maybe'");
    assert_int_equal(am_plugin_set_param(p, "stpe", "1", "w", &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "w: robot 'toy' has no parameter 'stpe' (did you mean 'step'?)");
    assert_int_equal(am_plugin_set_param(p, "zzzzzz", "1", "w", &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "w: robot 'toy' has no parameter 'zzzzzz'");
    am_plugin_release(p);
    am_loader_free(l);
}

/* Two handles share one library, which stays open until the last goes. */
static void test_reference_counts(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(FIXTURES, &l, &err), AM_OK);
    am_plugin *a, *b;
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "toy", &a, &err), AM_OK);
    assert_int_equal(am_loader_open(l, FIXTURES "/toy_robot.so", AM_KIND_ROBOT, &b, &err), AM_OK);
    assert_ptr_equal(a->lib, b->lib);
    assert_ptr_equal(a->header, b->header);
    am_plugin_release(a);
    void *still = dlopen(FIXTURES "/toy_robot.so", RTLD_NOW | RTLD_NOLOAD);
    assert_non_null(still); /* b keeps it open */
    dlclose(still);
    am_plugin_release(b);
    assert_null(dlopen(FIXTURES "/toy_robot.so", RTLD_NOW | RTLD_NOLOAD));
    am_plugin_release(NULL); /* a no-op */
    am_loader_free(l);
    am_loader_free(NULL);
}

/* The scan sees every fixture once, good or refused. */
typedef struct scan_count {
    int good, refused;
} scan_count;

static void count_visit(void *ctx, const char *path, am_plugin *p, const am_error *refusal)
{
    scan_count *c = ctx;
    (void)path;
    if (p)
        c->good++;
    else if (refusal)
        c->refused++;
}

static void test_scan(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(FIXTURES, &l, &err), AM_OK);
    scan_count c = {0, 0};
    /* Only the fixture folder: compare against a loader whose other
     * folders hold the shipped plugins by scanning twice. */
    am_loader_scan(l, count_visit, &c);
    am_loader *l2;
    assert_int_equal(am_loader_new(NULL, &l2, &err), AM_OK);
    scan_count base = {0, 0};
    am_loader_scan(l2, count_visit, &base);
    /* toy, failing, fixplan, fixfit, older, oldsim, older12, older15, worded, older15f */
    assert_int_equal(c.good - base.good, 10);
    assert_int_equal(c.refused - base.refused, 7); /* the seven broken fixtures */
    am_loader_free(l2);
    am_loader_free(l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_entry_symbol),      cmocka_unit_test(test_future_major_abi),
        cmocka_unit_test(test_future_minor_abi),
        cmocka_unit_test(test_past_major_abi),     cmocka_unit_test(test_descriptor_too_small),
        cmocka_unit_test(test_descriptor_too_small_for_minor_0),
        cmocka_unit_test(test_default_outside_range), cmocka_unit_test(test_create_fails),
        cmocka_unit_test(test_find_by_name),         cmocka_unit_test(test_search_path_order),
        cmocka_unit_test(test_parameters),           cmocka_unit_test(test_reference_counts),
        cmocka_unit_test(test_scan),                 cmocka_unit_test(test_older_minor_abi),
    };
    return cmocka_run_group_tests_name("loader", tests, NULL, NULL);
}
