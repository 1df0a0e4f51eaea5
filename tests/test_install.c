/* `make install` and the out-of-tree plugin path (robots/README.md, step 1):
 * stage an install with DESTDIR, build the installed example robot
 * (examples/cart/cart.c) in a temporary folder with nothing but
 * `cc -shared -fPIC $(pkg-config --cflags amplan)`, and plan with it by name through AMPLAN_PLUGIN_PATH using the
 * installed amplan and the installed plugins.
 *
 * It installs from the release build (build/), which `make test` builds
 * before it runs the tests, so the nested make has nothing to rebuild. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "support/run.h"

#define PREFIX "/usr/local"

static char stage[256]; /* DESTDIR */
static char work[300];  /* the plugin author's folder */

/* Run a shell command line; its output goes to log for failures. */
static int sh(const char *cmd)
{
    char line[16384];
    snprintf(line, sizeof line, "%s >%s/log 2>&1 || { cat %s/log >&2; exit 1; }", cmd, stage,
             stage);
    return system(line);
}

static int setup(void **state)
{
    (void)state;
    snprintf(stage, sizeof stage, "%s/amplan_install_XXXXXX", P_tmpdir);
    if (!mkdtemp(stage))
        return -1;
    snprintf(work, sizeof work, "%s/work", stage);
    char cmd[2048];
    /* A make started by `make test` inherits its jobserver flags; this one
     * is a separate build and must not use them. */
    snprintf(cmd, sizeof cmd,
             "cd '%s' && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s install BUILD=build "
             "SAN=0 DESTDIR='%s' PREFIX=" PREFIX,
             AM_SRC_DIR, stage);
    return sh(cmd) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    /* The real install rebuilt the release amplan for its PREFIX: build it
     * back for the default one. */
    char make[600];
    snprintf(make, sizeof make,
             "cd '%s' && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s all BUILD=build SAN=0",
             AM_SRC_DIR);
    if (sh(make) != 0)
        return -1;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", stage);
    return system(cmd) == 0 ? 0 : -1;
}

static void assert_installed(const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s" PREFIX "/%s", stage, rel);
    if (access(path, R_OK) != 0)
        fail_msg("not installed: %s", path);
}

static void test_install_layout(void **state)
{
    (void)state;
    assert_installed("bin/amplan");
    static const char *const headers[] = {"plugin", "robot",   "sim",
                                          "filter", "fitness", "planner",
                                          "sdk/plugin_util", "sdk/robot_util", "sdk/filter_util"};
    for (size_t i = 0; i < sizeof headers / sizeof headers[0]; i++) {
        char rel[64];
        snprintf(rel, sizeof rel, "include/amplan/%s.h", headers[i]);
        assert_installed(rel);
    }
    static const char *const plugins[] = {"libra", "rover", "sim_box2d", "planner_ga",
                                          "planner_bfs", "fitness_weighted", "filter_reach"};
    for (size_t i = 0; i < sizeof plugins / sizeof plugins[0]; i++) {
        char rel[128];
        snprintf(rel, sizeof rel, "lib/amplan/plugins/%s.so", plugins[i]);
        assert_installed(rel);
    }
    assert_installed("share/amplan/lcm/plan_t.lcm");
    assert_installed("share/amplan/lcm/progress_t.lcm");
    assert_installed("share/amplan/examples/cart/cart.c");
    assert_installed("share/amplan/examples/cart/cart.yaml");
    /* The robot models and example tasks: an installed amplan needs no tree. */
    assert_installed("share/amplan/robots/libra/models/premises.yaml");
    assert_installed("share/amplan/robots/libra/models/reconstruction.yaml");
    assert_installed("share/amplan/robots/rover/rover.yaml");
    assert_installed("share/amplan/tasks/ladder.yaml");
    assert_installed("share/amplan/tasks/modified_ladder.yaml");
    assert_installed("share/amplan/tasks/reconstruction/modified_ladder.yaml");
    assert_installed("share/amplan/tasks/reconstruction/h_task_human.plan.yaml");

    char pc[1024];
    snprintf(pc, sizeof pc, "%s" PREFIX "/lib/pkgconfig/amplan.pc", stage);
    char *text = am_test_slurp(pc);
    assert_non_null(text);
    assert_non_null(strstr(text, "prefix=" PREFIX "\n"));
    /* Folders relative to ${prefix}, so a relocated SDK still resolves. */
    assert_non_null(strstr(text, "plugindir=${prefix}/lib/amplan/plugins\n"));
    assert_non_null(strstr(text, "includedir=${prefix}/include\n"));
    assert_non_null(strstr(text, "Cflags: -I${includedir}\n"));
    free(text);
}

/* The pkg-config environment of a staged install: the .pc file in the stage,
 * and its paths prefixed with the stage (what a packager's sysroot does). */
static void pkg_env(char *buf, size_t size)
{
    snprintf(buf, size, "PKG_CONFIG_PATH='%s" PREFIX "/lib/pkgconfig' PKG_CONFIG_SYSROOT_DIR='%s'",
             stage, stage);
}

static void test_out_of_tree_plugin_builds_loads_and_plans(void **state)
{
    (void)state;
    char env[1024], cmd[4096];
    pkg_env(env, sizeof env);
    /* The author's folder holds only the installed example: its plugin and
     * its task (robots/README.md, step 1). */
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s' && cp '%s" PREFIX "/share/amplan/examples/cart/cart.c' '%s" PREFIX
             "/share/amplan/examples/cart/cart.yaml' '%s'/",
             work, stage, stage, work);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "cd '%s' && cc -shared -fPIC $(%s pkg-config --cflags amplan) cart.c -o cart.so", work,
             env);
    assert_int_equal(sh(cmd), 0);

    char amplan[512], path[1024], task[512], plan[512];
    snprintf(amplan, sizeof amplan, "%s" PREFIX "/bin/amplan", stage);
    snprintf(path, sizeof path, "%s:%s" PREFIX "/lib/amplan/plugins", work, stage);
    snprintf(task, sizeof task, "%s/cart.yaml", work);
    snprintf(plan, sizeof plan, "%s/cart.plan.yaml", work);

    static am_test_result r;
    const char *list[] = {amplan, "--list-plugins", NULL};
    assert_int_equal(am_test_run(list, path, &r), 0);
    assert_int_equal(r.status, 0);
    char want[1200];
    snprintf(want, sizeof want, "%s/cart.so", work);
    assert_non_null(strstr(r.out, want));
    /* The installed folder is compiled in from PREFIX, last on the path. */
    assert_non_null(strstr(r.out, " " PREFIX "/lib/amplan/plugins\n"));
    /* The staged plugins come before the build tree's on the search path. */
    snprintf(want, sizeof want, "file: %s" PREFIX "/lib/amplan/plugins/planner_bfs.so", stage);
    assert_non_null(strstr(r.out, want));

    /* Loaded by name: the task says `robot: cart`. */
    const char *run[] = {amplan, "-t", task, "--out", plan, "--quiet", NULL};
    assert_int_equal(am_test_run(run, path, &r), 0);
    if (r.status != 0)
        fail_msg("amplan exited %d: %s", r.status, r.err);
    char *text = am_test_slurp(plan);
    assert_non_null(text);
    assert_non_null(strstr(text, "robot: \"cart\""));
    assert_non_null(strstr(text, "result: {reached: true"));
    /* The installed planner and fitness were used, by name. */
    assert_non_null(strstr(text, "planner: {name: \"bfs\""));
    free(text);

    const char *replay[] = {amplan, "-t", task, "--replay", plan, "--quiet", NULL};
    assert_int_equal(am_test_run(replay, path, &r), 0);
    assert_int_equal(r.status, 0);
}

/* An installed amplan needs nothing of the source tree: installed for real
 * (no DESTDIR) under a temporary PREFIX, it plans the default task by name,
 * loads its own plugins first and reads its model from share/amplan, while
 * the source tree (and with it the build tree) is hidden under an empty
 * tmpfs in a private mount namespace. A missing model names its file.
 * make uninstall then leaves no file behind. */
static void test_installed_amplan_runs_without_the_tree(void **state)
{
    (void)state;
    if (system("unshare -m true >/dev/null 2>&1") != 0)
        skip(); /* needs root (CI and make test as root have it) */
    char prefix[300], cmd[8192];
    snprintf(prefix, sizeof prefix, "%s/real", stage);
    snprintf(cmd, sizeof cmd,
             "cd '%s' && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s install BUILD=build "
             "SAN=0 PREFIX='%s'",
             AM_SRC_DIR, prefix);
    assert_int_equal(sh(cmd), 0);
    /* A plugin the conformance suite must refuse, out of the tree. */
    snprintf(cmd, sizeof cmd,
             "cc -shared -fPIC -I'%s/core/include' '%s/tests/fixtures/plugins/bad_default.c' "
             "-o '%s/bad_default.so'",
             AM_SRC_DIR, AM_SRC_DIR, stage);
    assert_int_equal(sh(cmd), 0);
    /* From / with the tree hidden: nothing of it can be read. */
    snprintf(cmd, sizeof cmd,
             "unshare -m sh -c \"mount -t tmpfs none '%s' && cd / && test ! -e '%s/Makefile' && "
             "'%s/bin/amplan' --list-plugins > '%s/list.txt' && "
             "'%s/bin/amplan' -t modified_ladder.yaml --planner bfs --no-lcm --quiet "
             "--out '%s/ml.plan.yaml' > '%s/run.txt' && "
             "{ '%s/bin/amplan' -t ladder.yaml --param libra.model=nosuch/libra.yaml --no-lcm "
             "--quiet --out '%s/x.yaml' 2> '%s/err.txt'; test \\$? -eq 3; } && "
             "'%s/bin/amplan-conformance' '%s/lib/amplan/plugins/libra.so' "
             "'%s/share/amplan/tasks/ladder.yaml' > '%s/conformance.txt' 2>&1 && "
             "{ '%s/bin/amplan-conformance' '%s/bad_default.so' '%s/share/amplan/tasks/ladder.yaml' "
             "> '%s/refused.txt' 2>&1; test \\$? -ne 0; }\"",
             AM_SRC_DIR, AM_SRC_DIR, prefix, stage, prefix, stage, stage, prefix, stage, stage,
             prefix, prefix, prefix, stage, prefix, stage, prefix, stage);
    assert_int_equal(sh(cmd), 0);
    char path[600];
    snprintf(path, sizeof path, "%s/list.txt", stage);
    char *list = am_test_slurp(path);
    assert_non_null(list);
    char want[800];
    snprintf(want, sizeof want, "search path: %s/lib/amplan/plugins\n", prefix);
    assert_non_null(strstr(list, want)); /* its own plugins, and no build tree */
    assert_null(strstr(list, AM_SRC_DIR));
    free(list);
    snprintf(path, sizeof path, "%s/ml.plan.yaml", stage);
    char *plan = am_test_slurp(path);
    assert_non_null(plan);
    assert_non_null(strstr(plan, "result: {reached: true"));
    snprintf(want, sizeof want, "%s/share/amplan/tasks/modified_ladder.yaml", prefix);
    assert_non_null(strstr(plan, want));
    free(plan);
    /* The installed conformance suite passes the installed libra and refuses
     * a plugin whose default lies outside its range. */
    snprintf(path, sizeof path, "%s/conformance.txt", stage);
    char *conf = am_test_slurp(path);
    assert_non_null(conf);
    assert_non_null(strstr(conf, "[  PASSED  ] 3 test(s)."));
    assert_non_null(strstr(conf, "libra.so"));
    free(conf);
    snprintf(path, sizeof path, "%s/refused.txt", stage);
    char *refused = am_test_slurp(path);
    assert_non_null(refused);
    assert_non_null(strstr(refused, "FAILED"));
    free(refused);
    snprintf(path, sizeof path, "%s/err.txt", stage);
    char *err = am_test_slurp(path);
    assert_non_null(err);
    assert_non_null(strstr(err, "could not start: nosuch/libra.yaml: cannot open: "));
    free(err);

    snprintf(cmd, sizeof cmd,
             "cd '%s' && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s uninstall BUILD=build "
             "SAN=0 PREFIX='%s' && test -z \"$(find '%s' -type f)\"",
             AM_SRC_DIR, prefix, prefix);
    assert_int_equal(sh(cmd), 0);
}

/* The installed header set stands alone: every public header compiles on
 * its own with only the installed include folder. */
static void test_installed_headers_stand_alone(void **state)
{
    (void)state;
    char env[1024], cmd[4096];
    pkg_env(env, sizeof env);
    static const char *const headers[] = {"plugin", "robot",   "sim",
                                          "filter", "fitness", "planner",
                                          "sdk/plugin_util", "sdk/robot_util", "sdk/filter_util"};
    for (size_t i = 0; i < sizeof headers / sizeof headers[0]; i++) {
        snprintf(cmd, sizeof cmd,
                 "printf '#include <amplan/%s.h>\\nint amplan_probe;\\n' | cc -std=c17 -Wall "
                 "-Wextra -Wpedantic -Werror -fsyntax-only $(%s pkg-config --cflags amplan) -x c -",
                 headers[i], env);
        assert_int_equal(sh(cmd), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_install_layout),
        cmocka_unit_test(test_out_of_tree_plugin_builds_loads_and_plans),
        cmocka_unit_test(test_installed_headers_stand_alone),
        cmocka_unit_test(test_installed_amplan_runs_without_the_tree),
    };
    return cmocka_run_group_tests_name("install", tests, setup, teardown);
}
