/* The amplan command end to end: options, exit codes and the exact one-line
 * errors a user sees for bad tasks, unknown robots, bad parameters and
 * refused plugins. Runs the built binary with the fixture plugins. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "support/run.h"
#include "task.h"
#include "tree.h"

#define FIXTURES AM_BUILD_DIR "/tests/fixtures/plugins"
#define TASKS "tests/fixtures/tasks/"

static am_test_result r;

/* Run amplan with the NULL-terminated args, fixture plugins first on the path
 * (or no AMPLAN_PLUGIN_PATH when plugin_path is NULL). */
static int run_argv(const char *plugin_path, const char **args)
{
    const char *argv[16] = {am_test_amplan()};
    for (size_t i = 0; args[i] && i < 14; i++)
        argv[i + 1] = args[i];
    assert_int_equal(am_test_run(argv, plugin_path, &r), 0);
    return r.status;
}

#define RUN(...) run_argv(FIXTURES, (const char *[]){__VA_ARGS__, NULL})
#define RUN_BARE(...) run_argv(NULL, (const char *[]){__VA_ARGS__, NULL})

static void test_help_and_version(void **state)
{
    (void)state;
    assert_int_equal(RUN_BARE("--help"), 0);
    const char *options[] = {"--robot", "--task",   "--seed",   "--jobs",        "--time-limit",
                             "--out",   "--report", "--replay", "--param",       "--lcm-url",
                             "--no-lcm", "--quiet", "--list-plugins", "--list-modules",
                             "--help",  "--version", "--compare"};
    for (size_t i = 0; i < sizeof options / sizeof options[0]; i++)
        assert_non_null(strstr(r.out, options[i]));
    assert_int_equal(RUN_BARE("--version"), 0);
    char want[64];
    snprintf(want, sizeof want, "amplan %s (plugin ABI %d.%d)\n", AM_VERSION, AM_ABI_MAJOR,
             AM_ABI_MINOR);
    assert_string_equal(r.out, want);
}

static void test_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(RUN_BARE("--bogus"), 2);
    assert_string_equal(r.err, "amplan: unknown option '--bogus' (see --help)\n");
    assert_int_equal(RUN_BARE("--seed", "x1", "-t", "a"), 2);
    assert_string_equal(r.err, "amplan: --seed must be an integer between 0 and 4294967295, "
                               "got 'x1'\n");
    assert_int_equal(RUN_BARE("--jobs", "0"), 2);
    assert_string_equal(r.err, "amplan: --jobs must be an integer between 1 and 256, got '0'\n");
    assert_int_equal(RUN_BARE("--time-limit", "-3"), 2);
    assert_string_equal(r.err, "amplan: --time-limit must be a number of seconds > 0, got '-3'\n");
    assert_int_equal(RUN_BARE("-t"), 2);
    assert_string_equal(r.err, "amplan: option '-t' needs a value (see --help)\n");
    assert_int_equal(RUN_BARE("-r", "toy", "stray"), 2);
    assert_string_equal(r.err, "amplan: unexpected argument 'stray' (see --help)\n");
    assert_int_equal(RUN_BARE("-r", "toy"), 2);
    assert_string_equal(r.err, "amplan: no task given: use -t TASK (see --help)\n");
    assert_int_equal(RUN_BARE("-t", "no_such_task.yaml"), 2);
    assert_string_equal(r.err, "amplan: no_such_task.yaml: no such task file (looked here and "
                               "under tasks/)\n");
    assert_int_equal(RUN_BARE("-t", "ladder.yaml", "--checkpoint-every", "5"), 2);
    assert_string_equal(r.err, "amplan: --checkpoint-every needs --checkpoint FILE\n");
    assert_int_equal(RUN_BARE("-t", "ladder.yaml", "--checkpoint-every", "0", "--checkpoint", "x"), 2);
    assert_string_equal(r.err, "amplan: --checkpoint-every must be an integer between 1 and "
                               "1000000000, got '0'\n");
    assert_int_equal(RUN_BARE("-t", "ladder.yaml", "--replay", "p", "--resume", "x"), 2);
    assert_string_equal(r.err, "amplan: --checkpoint and --resume go with a search, not --replay\n");
}

/* Every bad task fixture fails through the command exactly as the loader
 * says, with exit code 2. */
static void test_bad_task_files(void **state)
{
    (void)state;
    const char *bad[] = {"bad_syntax",        "bad_unknown_key", "bad_unknown_key_no_suggestion",
                         "bad_missing_robot", "bad_task_not_scalar", "bad_subgoals_not_sequence",
                         "bad_joint_torque_negative", "bad_unknown_unit", "bad_duplicate_key",
                         "bad_empty",         "bad_alias"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char path[256], want[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
        snprintf(path, sizeof path, TASKS "%s.yaml", bad[i]);
        /* The loader's own message for the file, as its tests assert it. */
        am_task *t = NULL;
        am_error err = {0};
        char cwd_path[512];
        snprintf(cwd_path, sizeof cwd_path, "%s/%s", AM_SRC_DIR, path);
        assert_int_equal(am_task_load(cwd_path, &t, &err), AM_ERR_INPUT);
        snprintf(err.file, sizeof err.file, "%s", path); /* the command runs in the tree */
        char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 32];
        snprintf(want, sizeof want, "amplan: %s\n", am_error_format(&err, line, sizeof line));
        assert_int_equal(RUN("-t", path), 2);
        assert_string_equal(r.err, want);
        assert_non_null(strstr(r.err, path)); /* file:line:col names the file */
    }
}

static void test_robot_errors_have_positions(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", TASKS "toy_duplicate_peg.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "toy_duplicate_peg.yaml:7:12: duplicate peg id 1 "
                               "(first at line 5)\n");
    assert_int_equal(RUN("-t", TASKS "toy_start_unknown_peg.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "toy_start_unknown_peg.yaml:9:19: start leg 2 is "
                               "on peg 9, which the world does not have\n");
    assert_int_equal(RUN("-t", TASKS "toy_unknown_exclude.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "toy_unknown_exclude.yaml:12:20: unknown module "
                               "id '007' for robot 'toy' (see --list-modules)\n");
}

/* The same checks in the real robot plugin, on its own fixtures. */
static void test_libra_task_errors(void **state)
{
    (void)state;
    assert_int_equal(RUN_BARE("-t", TASKS "bad_duplicate_peg.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "bad_duplicate_peg.yaml:8:12: duplicate peg id 1 "
                               "(first at line 7)\n");
    assert_int_equal(RUN_BARE("-t", TASKS "bad_start_unknown_peg.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "bad_start_unknown_peg.yaml:12:19: start leg 2 is "
                               "on peg 7, which the world does not have\n");
}

static void test_robot_mismatch_and_missing(void **state)
{
    (void)state;
    assert_int_equal(RUN("-r", "libra", "-t", TASKS "toy_good.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "toy_good.yaml:3:8: the task is for robot 'toy', "
                               "but -r gives robot 'libra'\n");
    assert_int_equal(RUN("-t", TASKS "unknown_robot.yaml"), 3);
    /* The fixture robots, in the folder's order (which the file system
     * chooses). */
    const char want[] = "amplan: no robot plugin named 'walker9' (found: ";
    assert_memory_equal(r.err, want, strlen(want));
    const char *names[] = {" older,", " older12,", " failing,", " toy,"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        assert_non_null(strstr(r.err, names[i]));
}

static void test_refused_plugins_by_path(void **state)
{
    (void)state;
    assert_int_equal(RUN("-r", FIXTURES "/future_abi.so", "-t", TASKS "toy_good.yaml"),
                     3);
    char want[1024];
    snprintf(want, sizeof want,
             "amplan: %s/future_abi.so: robot plugin 'future' (descriptor 0) was built for amplan "
             "ABI %d.0; this amplan has ABI %d.%d (major versions must match)\n",
             FIXTURES, AM_ABI_MAJOR + 1, AM_ABI_MAJOR, AM_ABI_MINOR);
    assert_string_equal(r.err, want);
    assert_int_equal(RUN("-r", FIXTURES "/no_entry.so", "-t", TASKS "toy_good.yaml"), 3);
    assert_string_equal(r.err, "amplan: " FIXTURES "/no_entry.so: no 'amplan_plugin' symbol: not an "
                               "amplan plugin\n");
    assert_int_equal(RUN("-r", FIXTURES "/create_fails.so", "-t", TASKS "failing_robot.yaml"),
                     3);
    assert_string_equal(r.err, "amplan: " FIXTURES "/create_fails.so: robot plugin 'failing' could "
                               "not start: the motor controller did not answer\n");
}

static void test_params_from_command_line(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "toy.step=2"), 2);
    assert_string_equal(r.err, "amplan: --param toy.step=2: parameter 'step' of robot 'toy' must "
                               "be in [0.001, 1] m, got 2\n");
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "toy.legs=2.5"), 2);
    assert_string_equal(r.err, "amplan: --param toy.legs=2.5: parameter 'legs' of robot 'toy' must "
                               "be an integer in [2, 3], got '2.5'\n");
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "toystep=1"), 2);
    assert_string_equal(r.err, "amplan: --param toystep=1: expected PLUGIN.NAME=VALUE, e.g. "
                               "--param ga.seed=3\n");
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "nosuch.x=1", "--list-modules"),
                     2);
    assert_string_equal(r.err, "amplan: --param nosuch.x=1: no plugin 'nosuch' in this run "
                               "(robot toy, filter workspace, filter reach, filter support)\n");
    /* A good value is taken: the toy logs its start when verbose. */
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--param", "toy.verbose=true", "--list-modules"),
                     0);
    assert_non_null(strstr(r.err, "amplan: toy: start at (0, 0.0762) m\n"));
}

static void test_params_from_task_file(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", TASKS "toy_planner_params.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "toy_planner_params.yaml:16:13: parameter "
                               "'mutation' of planner 'fixplan' must be in [0, 1], got 1.5\n");
    assert_int_equal(RUN("-t", TASKS "toy_planner_typo.yaml"), 2);
    assert_string_equal(r.err, "amplan: " TASKS "toy_planner_typo.yaml:11:26: planner 'fixplan' "
                               "has no parameter 'sede' (did you mean 'seed'?)\n");
    /* Good task values pass; a command-line value is then checked too. */
    assert_int_equal(RUN("-t", TASKS "toy_planner_good.yaml", "--param", "fixfit.w_body=-1"), 2);
    assert_string_equal(r.err, "amplan: --param fixfit.w_body=-1: parameter 'w_body' of fitness "
                               "'fixfit' must be in [0, 1000] 1/m, got -1\n");
}

static void test_list_modules(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--list-modules"), 0);
    assert_non_null(strstr(r.out, "task toy_good, robot toy: 4 modules, 3 after the task's filters\n"));
    assert_non_null(strstr(r.out, "  003    move body +y\n"));
    assert_non_null(strstr(r.out, "  004    move body -y                     removed by filter "
                                  "'exclude': excluded by the task (" TASKS "toy_good.yaml:16)\n"));
}

static void test_list_plugins(void **state)
{
    (void)state;
    assert_int_equal(RUN("--list-plugins"), 0);
    assert_non_null(strstr(r.out, "search path: " FIXTURES " "));
    assert_non_null(strstr(r.out, "robot    toy 0.1.0: test fixture: a point body moved in steps\n"
                                  "         file: " FIXTURES "/toy_robot.so\n"
                                  "         --param toy.step (real, default 0.1 m, range [0.001, "
                                  "1]): body step of modules 001..004\n"));
    assert_non_null(strstr(r.out, "refused  " FIXTURES "/small_descriptor.so: robot plugin 'small'"));
    assert_non_null(strstr(r.out, "refused  " FIXTURES "/bad_default.so: robot plugin 'baddefault'"));
}

/* A planner that no plugin provides stops the run with exit 3. */
static void test_no_planner(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", TASKS "toy_good.yaml", "--planner", "nosuch"), 3);
    assert_non_null(strstr(r.err, "no planner plugin named 'nosuch'"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_and_version),
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_bad_task_files),
        cmocka_unit_test(test_robot_errors_have_positions),
        cmocka_unit_test(test_libra_task_errors),
        cmocka_unit_test(test_robot_mismatch_and_missing),
        cmocka_unit_test(test_refused_plugins_by_path),
        cmocka_unit_test(test_params_from_command_line),
        cmocka_unit_test(test_params_from_task_file),
        cmocka_unit_test(test_list_modules),
        cmocka_unit_test(test_list_plugins),
        cmocka_unit_test(test_no_planner),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
