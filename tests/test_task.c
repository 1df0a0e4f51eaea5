/* The task-file loader (core/src/task.c): good fixtures read back in SI, and
 * every bad fixture fails with its exact message. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "session.h"
#include "task.h"

#define FIXTURES AM_SRC_DIR "/tests/fixtures/tasks/"

/* 1 oz-in in N*m from its definition: (1 lbf / 16) * 1 in. */
#define OZ_IN (4.4482216152605 / 16.0 * 0.0254)

static const am_tree *T(void) { return am_tree_reader(); }

static am_task *load_ok(const char *name)
{
    char path[1024];
    snprintf(path, sizeof(path), "%s%s", FIXTURES, name);
    am_task *task = NULL;
    am_error err;
    memset(&err, 0, sizeof(err));
    if (am_task_load(path, &task, &err) != AM_OK) {
        char buf[2048];
        fail_msg("%s: unexpected error: %s", name, am_error_format(&err, buf, sizeof(buf)));
    }
    assert_non_null(task);
    assert_string_equal(task->path, path);
    return task;
}

static double num(const am_node *n, am_quantity q)
{
    double v = NAN;
    am_error err;
    if (T()->number(n, q, &v, &err) != AM_OK) {
        char buf[2048];
        fail_msg("number: %s", am_error_format(&err, buf, sizeof(buf)));
    }
    return v;
}

static void assert_rel(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol * fabs(want)))
        fail_msg("%.17g is not within %g (relative) of %.17g", got, tol, want);
}

/* ---- good fixtures ---------------------------------------------------------------- */

static void test_good_ladder(void **state)
{
    (void)state;
    am_task *task = load_ok("good_ladder.yaml");
    assert_string_equal(task->name, "fixture_ladder");
    assert_string_equal(task->view.name, "fixture_ladder");
    assert_string_equal(task->description, "Two pegs, climb to the top");
    assert_string_equal(task->robot, "libra");
    assert_int_equal(T()->line(task->robot_node), 5);
    assert_int_equal(T()->col(task->robot_node), 8);
    assert_string_equal(task->units.name[AM_Q_LENGTH], "in");
    assert_string_equal(task->units.name[AM_Q_ANGLE], "deg");
    assert_string_equal(task->units.name[AM_Q_TORQUE], "oz-in");
    assert_string_equal(task->units.name[AM_Q_FORCE], "N");

    /* A peg at [-5, 0] in is at -0.127 m. */
    const am_node *pegs = T()->get(task->view.world, "pegs");
    assert_int_equal(T()->length(pegs), 2);
    const am_node *at = T()->get(T()->item(pegs, 0), "at");
    assert_rel(num(T()->item(at, 0), AM_Q_LENGTH), -0.127, 1e-12);
    assert_true(num(T()->item(at, 1), AM_Q_LENGTH) == 0.0);
    assert_int_equal(T()->line(at), 9);
    assert_int_equal(T()->col(at), 19);
    const am_node *at2 = T()->get(T()->item(pegs, 1), "at");
    assert_rel(num(T()->item(at2, 0), AM_Q_LENGTH), 0.127, 1e-12);

    /* theta 90 deg is pi/2 rad. */
    const am_node *body = T()->get(task->view.start, "body");
    assert_rel(num(T()->get(body, "theta"), AM_Q_ANGLE), M_PI / 2, 1e-15);
    const am_node *legs = T()->get(task->view.start, "legs");
    assert_int_equal(T()->length(legs), 3);
    assert_string_equal(T()->text(T()->get(legs, "1")), "1");
    assert_int_equal(T()->type(T()->get(legs, "3")), AM_NODE_NULL);
    assert_rel(num(T()->get(T()->get(task->view.goal, "body"), "tolerance"), AM_Q_LENGTH),
               0.0254, 1e-12);

    /* 1500 oz-in is 10.5923 N*m. */
    assert_rel(task->joint_torque, 1500.0 * OZ_IN, 1e-9);
    assert_true(fabs(task->joint_torque - 10.5923) < 1e-4);
    assert_non_null(task->view.limits);

    assert_int_equal(T()->type(task->view.subgoals), AM_NODE_SEQ);
    assert_int_equal(T()->length(task->view.subgoals), 1);
    assert_int_equal(T()->type(task->view.inventory), AM_NODE_MAP);
    assert_string_equal(T()->text(T()->get(task->view.inventory, "extra_peg_modules")), "true");
    assert_int_equal(task->n_exclude, 2);
    assert_string_equal(task->exclude[0], "005");
    assert_string_equal(task->exclude[1], "006");
    assert_int_equal(T()->line(task->exclude_node[1]), 19);

    assert_string_equal(task->planner, "ga");
    long seed = 0;
    am_error err;
    assert_int_equal(T()->integer(T()->get(task->planner_node, "seed"), 0, 1000, &seed, &err),
                     AM_OK);
    assert_int_equal(seed, 1);
    assert_string_equal(task->fitness, "weighted");
    assert_non_null(T()->get(task->fitness_node, "torque"));
    assert_rel(num(T()->get(task->sim_node, "step"), AM_Q_TIME), 0.01, 1e-15);
    am_task_free(task);
}

static void test_good_minimal_defaults(void **state)
{
    (void)state;
    am_task *task = load_ok("good_minimal.yaml");
    assert_string_equal(task->name, "minimal");
    assert_string_equal(task->description, "");
    assert_string_equal(task->units.name[AM_Q_LENGTH], "m");
    assert_string_equal(task->units.name[AM_Q_ANGLE], "deg");
    assert_string_equal(task->units.name[AM_Q_TORQUE], "N*m");
    const am_node *peg = T()->item(T()->get(task->view.world, "pegs"), 0);
    assert_true(num(T()->item(T()->get(peg, "at"), 0), AM_Q_LENGTH) == 0.5);
    /* Angles in task files default to degrees. */
    const am_node *body = T()->get(task->view.start, "body");
    assert_rel(num(T()->get(body, "theta"), AM_Q_ANGLE), M_PI / 2, 1e-15);
    const am_node *legs = T()->get(task->view.start, "legs");
    assert_int_equal(T()->type(T()->get(legs, "2")), AM_NODE_NULL);
    assert_int_equal(T()->type(T()->get(legs, "3")), AM_NODE_NULL);
    assert_non_null(T()->get(legs, "3"));

    assert_true(task->joint_torque == 0.0);
    assert_null(task->view.subgoals);
    assert_null(task->view.inventory);
    assert_null(task->view.limits);
    assert_int_equal(task->n_exclude, 0);
    assert_null(task->planner);
    assert_null(task->planner_node);
    assert_null(task->fitness);
    assert_null(task->fitness_node);
    assert_null(task->sim_node);
    am_task_free(task);
}

static void test_good_flow(void **state)
{
    (void)state;
    am_task *task = load_ok("good_flow.yaml");
    assert_string_equal(task->name, "flow");
    const am_node *peg = T()->item(T()->get(task->view.world, "pegs"), 0);
    assert_rel(num(T()->item(T()->get(peg, "at"), 0), AM_Q_LENGTH), -0.127, 1e-12);
    const am_node *body = T()->get(task->view.start, "body");
    assert_true(num(T()->get(body, "theta"), AM_Q_ANGLE) == 1.5); /* rad */
    const am_node *legs = T()->get(task->view.start, "legs");
    assert_int_equal(T()->type(T()->get(legs, "2")), AM_NODE_SCALAR); /* "~" quoted */
    assert_string_equal(T()->text(T()->get(legs, "2")), "~");
    assert_int_equal(T()->type(T()->get(legs, "3")), AM_NODE_NULL);
    assert_rel(task->joint_torque, 2.5, 1e-12); /* 2500 N*mm */
    assert_string_equal(task->planner, "bfs");
    assert_null(task->fitness);
    assert_int_equal(T()->type(task->view.subgoals), AM_NODE_SEQ);
    assert_int_equal(T()->length(task->view.subgoals), 0);
    assert_int_equal(T()->type(task->sim_node), AM_NODE_MAP);
    am_task_free(task);
}

/* The robot plugin, not the core, refuses these: they must load here. */
static void test_robot_specific_fixtures_load(void **state)
{
    (void)state;
    am_task *task = load_ok("bad_duplicate_peg.yaml");
    assert_int_equal(T()->length(T()->get(task->view.world, "pegs")), 2);
    am_task_free(task);
    task = load_ok("bad_start_unknown_peg.yaml");
    assert_string_equal(T()->text(T()->get(T()->get(task->view.start, "legs"), "2")), "7");
    am_task_free(task);
    am_task_free(NULL);
}

static void test_missing_file(void **state)
{
    (void)state;
    am_task *task = (am_task *)1;
    am_error err;
    char buf[2048];
    assert_int_equal(am_task_load(FIXTURES "does_not_exist.yaml", &task, &err), AM_ERR_IO);
    assert_null(task);
    assert_int_equal(err.code, AM_ERR_IO);
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)),
                        FIXTURES "does_not_exist.yaml: cannot open: No such file or directory");
}

/* ---- bad fixtures: one error each, exact message ------------------------------------ */

typedef struct bad_case {
    const char *file;
    const char *msg; /* everything after the path */
} bad_case;

static const bad_case bad_cases[] = {
    {"bad_syntax.yaml", ":10:7: did not find expected ',' or '}'"},
    {"bad_missing_robot.yaml", ":1:1: missing required key 'robot'"},
    {"bad_task_not_scalar.yaml", ":1:7: 'task' must be a scalar"},
    {"bad_subgoals_not_sequence.yaml", ":13:11: 'subgoals' must be a sequence"},
    {"bad_joint_torque_negative.yaml",
     ":13:24: 'limits.joint_torque' must be > 0, got -5 oz-in"},
    {"bad_joint_torque_not_number.yaml", ":14:17: expected a number, got 'lots'"},
    {"bad_limits_unknown_key.yaml",
     ":13:10: unknown key 'joint_torq' (did you mean 'joint_torque'?)"},
    {"bad_unknown_key.yaml", ":13:1: unknown key 'plannr' (did you mean 'planner'?)"},
    {"bad_unknown_key_no_suggestion.yaml", ":13:1: unknown key 'zzz'"},
    {"bad_unknown_unit.yaml", ":3:41: unknown torque unit 'oz-inch' (did you mean 'oz-in'?)"},
    {"bad_unknown_unit_no_suggestion.yaml",
     ":4:11: unknown length unit 'furlong' (known: m, cm, mm, in, ft)"},
    {"bad_units_unknown_quantity.yaml", ":3:9: unknown key 'lenght' (did you mean 'length'?)"},
    {"bad_duplicate_key.yaml", ":13:1: duplicate key 'goal' (first at line 11)"},
    {"bad_empty.yaml", ": empty file"},
    {"bad_only_comments.yaml", ": empty file"},
    {"bad_alias.yaml", ":6:7: aliases are not supported (anchor '&left')"},
    {"bad_duplicate_exclude.yaml", ":17:7: duplicate exclude id '005' (first at line 15)"},
    {"bad_planner_no_name.yaml", ":13:10: missing required key 'planner.name'"},
    {"bad_two_documents.yaml", ":13:1: only one YAML document is supported"},
    {"bad_not_mapping.yaml", ":1:1: expected a mapping"},
    {"bad_world_empty.yaml", ":4:7: 'world' must not be empty"},
    {"bad_robot_path.yaml", ":3:8: 'robot' must be a plugin name, not a path ('./evil.so'); "
                            "tasks name plugins, and only -r on the command line takes a path"},
    {"bad_planner_path.yaml", ":14:17: 'planner.name' must be a plugin name, not a path "
                              "('../../tmp/ga'); tasks name plugins, and only -r on the command "
                              "line takes a path"},
    {"bad_filter_path.yaml", ":12:22: 'filters' must be a plugin name, not a path "
                             "('/tmp/evil/filter.so'); tasks name plugins, and only -r on the "
                             "command line takes a path"},
};

static void test_bad_fixture(void **state)
{
    const bad_case *c = *state;
    char path[1024], want[2048], buf[2048];
    snprintf(path, sizeof(path), "%s%s", FIXTURES, c->file);
    snprintf(want, sizeof(want), "%s%s", path, c->msg);
    am_task *task = (am_task *)1;
    am_error err;
    memset(&err, 0, sizeof(err));
    assert_int_equal(am_task_load(path, &task, &err), AM_ERR_INPUT);
    assert_null(task);
    assert_int_equal(err.code, AM_ERR_INPUT);
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), want);
}

/* Every bad_*.yaml fixture that the core refuses is in the table (the two
 * robot-specific ones load; see above). */
static void test_bad_table_complete(void **state)
{
    (void)state;
    static const char *const robot_specific[] = {"bad_duplicate_peg.yaml",
                                                 "bad_start_unknown_peg.yaml",
                                                 "bad_model_units.yaml",
                                                 "bad_huge_coordinate.yaml", NULL};
    size_t n = sizeof(bad_cases) / sizeof(bad_cases[0]);
    DIR *dir = opendir(FIXTURES);
    assert_non_null(dir);
    size_t seen = 0;
    for (struct dirent *e; (e = readdir(dir));) {
        const char *line = e->d_name;
        if (strncmp(line, "bad_", 4) != 0)
            continue;
        int skip = 0;
        for (size_t i = 0; robot_specific[i]; i++)
            skip |= strcmp(line, robot_specific[i]) == 0;
        if (skip)
            continue;
        size_t i = 0;
        while (i < n && strcmp(bad_cases[i].file, line) != 0)
            i++;
        if (i == n)
            fail_msg("fixture %s has no expected message in bad_cases", line);
        seen++;
    }
    closedir(dir);
    assert_int_equal(seen, n);
}

/* -t NAME falls through to tasks/NAME only when nothing is at NAME: a link
 * loop (or an unreadable file, which root cannot make) is reported as it is,
 * not silently swapped for the tree's task of that name. */
static void test_task_lookup_falls_through_only_when_missing(void **state)
{
    (void)state;
    char here[4096], dir[256];
    assert_non_null(getcwd(here, sizeof here));
    snprintf(dir, sizeof dir, "%s/amplan-lookup-XXXXXX", P_tmpdir);
    assert_non_null(mkdtemp(dir));
    assert_int_equal(chdir(dir), 0);

    char buf[4096];
    assert_int_equal(am_find_task_file("ladder.yaml", buf, sizeof buf), 1);
    assert_string_equal(buf, AM_SRC_DIR "/tasks/ladder.yaml"); /* nothing here */

    assert_int_equal(symlink("ladder.yaml", "ladder.yaml"), 0); /* a loop */
    assert_int_equal(am_find_task_file("ladder.yaml", buf, sizeof buf), 1);
    assert_string_equal(buf, "ladder.yaml");
    am_task *task = NULL;
    am_error err;
    char msg[2048];
    assert_int_equal(am_task_load(buf, &task, &err), AM_ERR_IO);
    assert_string_equal(am_error_format(&err, msg, sizeof msg),
                        "ladder.yaml: cannot open: Too many levels of symbolic links");
    unlink("ladder.yaml");
    assert_int_equal(chdir(here), 0);
    rmdir(dir);
}

int main(void)
{
    enum { N_BAD = sizeof(bad_cases) / sizeof(bad_cases[0]) };
    const struct CMUnitTest fixed[] = {
        cmocka_unit_test(test_good_ladder),
        cmocka_unit_test(test_good_minimal_defaults),
        cmocka_unit_test(test_good_flow),
        cmocka_unit_test(test_robot_specific_fixtures_load),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_task_lookup_falls_through_only_when_missing),
        cmocka_unit_test(test_bad_table_complete),
    };
    enum { N_FIXED = sizeof(fixed) / sizeof(fixed[0]) };
    /* One test per bad fixture, named after the file, so a failure says which. */
    struct CMUnitTest tests[N_FIXED + N_BAD];
    memcpy(tests, fixed, sizeof(fixed));
    for (size_t i = 0; i < N_BAD; i++)
        tests[N_FIXED + i] = (struct CMUnitTest){bad_cases[i].file, test_bad_fixture, NULL, NULL,
                                                 (void *)&bad_cases[i]};
    return _cmocka_run_group_tests("test_task", tests, N_FIXED + N_BAD, NULL, NULL);
}
