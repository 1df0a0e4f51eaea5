/* The plugin SDK's header-only helpers (the headers in core/include/amplan/sdk): what
 * the shipped plugins now rely on for their errors, instances, parameters,
 * table sizes and entry points. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <amplan/planner.h>
#include <amplan/sdk/filter_util.h>
#include <amplan/sdk/plugin_util.h>
#include <amplan/sdk/robot_util.h>

#include <math.h>
#include <string.h>

static const am_param_spec specs[] = {
    {"count", AM_PARAM_INT, 3, NULL, 1, 4294967294.0, "", "an integer"},
    {"gain", AM_PARAM_REAL, 0.5, NULL, 0.001, 10, "", "a real"},
    {"label", AM_PARAM_STRING, 0, "x", 0, 0, "", "a string"},
};
static const am_plugin_header header = {AM_ABI_MAJOR, AM_ABI_MINOR, 0, AM_KIND_PLANNER, "probe",
                                        "1", "", specs, 3};

static void test_read_params(void **state)
{
    (void)state;
    double v[3] = {-1, -1, -1};
    am_error err = {0};
    assert_int_equal(am_sdk_read_params(&header, NULL, v, &err), AM_OK); /* the defaults */
    assert_true(v[0] == 3 && v[1] == 0.5 && v[2] == 0);
    am_param_value val[3] = {{7, NULL}, {2.5, NULL}, {0, "y"}};
    am_params p = {3, val};
    assert_int_equal(am_sdk_read_params(&header, &p, v, &err), AM_OK);
    assert_true(v[0] == 7 && v[1] == 2.5);
    val[0].num = 0;
    assert_int_equal(am_sdk_read_params(&header, &p, v, &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "probe: parameter count = 0 is outside [1, 4294967294]");
    assert_int_equal(err.code, AM_ERR_INPUT);
    val[0].num = 2.5;
    assert_int_equal(am_sdk_read_params(&header, &p, v, &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "probe: parameter count = 2.5 is not an integer");
    val[0].num = 2;
    val[1].num = NAN;
    assert_int_equal(am_sdk_read_params(&header, &p, v, &err), AM_ERR_INPUT);
    assert_non_null(strstr(err.msg, "parameter gain = "));
    p.count = 2;
    assert_int_equal(am_sdk_read_params(&header, &p, v, &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "probe: expected 3 parameter values, got 2");
}

static void test_fail_new_and_sizes(void **state)
{
    (void)state;
    am_error err = {0};
    err.line = 3;
    assert_int_equal(am_sdk_fail(&err, AM_ERR_PLUGIN, "x %d", 4), AM_ERR_PLUGIN);
    assert_string_equal(err.msg, "x 4");
    assert_int_equal(err.line, 0);
    assert_int_equal(am_sdk_fail(NULL, AM_ERR_NOMEM, "no record"), AM_ERR_NOMEM);
    void *inst = NULL;
    assert_int_equal(am_sdk_new(0, &inst, &err, "probe"), AM_OK);
    assert_non_null(inst); /* even without settings */
    am_sdk_free(inst);
    am_sdk_free(NULL);
    am_search_api api;
    memset(&api, 0, sizeof api);
    api.size = (uint32_t)offsetof(am_search_api, step_peak);
    assert_false(AM_SDK_HAS(&api, am_search_api, step_peak));
    api.size = (uint32_t)(offsetof(am_search_api, step_peak) + sizeof api.step_peak);
    assert_true(AM_SDK_HAS(&api, am_search_api, step_peak));
    am_host host;
    memset(&host, 0, sizeof host);
    assert_int_equal(am_sdk_need_sim(&host, "probe", "box2d", &err), AM_ERR_PLUGIN);
    assert_string_equal(err.msg, "probe needs a simulation plugin (box2d)");
}

static void test_filter_helpers(void **state)
{
    (void)state;
    am_module_action a = {AM_ACTION_GRASP, 0, 2};
    assert_true(am_sdk_named_grasp(&a, 3));
    assert_false(am_sdk_named_grasp(&a, 2));
    a.contact = -1;
    assert_false(am_sdk_named_grasp(&a, 3));
    am_state_desc d;
    memset(&d, 0, sizeof d);
    d.n_limbs = 40;
    assert_int_equal(am_sdk_limbs(&d, 100), AM_ROBOT_MAX_LIMBS);
    assert_int_equal(am_sdk_limbs(&d, 2), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_params),
        cmocka_unit_test(test_fail_new_and_sizes),
        cmocka_unit_test(test_filter_helpers),
    };
    return cmocka_run_group_tests_name("sdk", tests, NULL, NULL);
}
