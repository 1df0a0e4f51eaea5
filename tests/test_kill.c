/* Outputs survive faults: runs killed with SIGKILL at random moments leave
 * the plan file and the learned-module library either as they were or as a
 * complete run writes them, never half a file, and no stray file a user
 * would trip on (a temporary file left by a kill is hidden: ".NAME.tmp.PID").
 * The kill moments are drawn from a fixed seed around the end of a run,
 * where the files are written; any moment must pass, so the test does not
 * depend on the timing it happens to get. The first kill comes at once and
 * the last run finishes, so both outcomes (the old file kept, the new one
 * written) happen and are asserted. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "support/rng.h"
#include "support/run.h"

#define KILLS 6

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static char *slurp(const char *path)
{
    char *text = am_test_slurp(path);
    assert_non_null(text);
    return text;
}

/* The complete run the killed ones would make: bfs on the ladder (quick and
 * deterministic), learning its repeated sequences. */
#define RUN_ARGS(out, lib)                                                                 \
    {"-t", "tasks/ladder.yaml", "--planner", "bfs", "--jobs", "1", "--quiet", "--no-lcm",  \
     "--out", (out), "--learn", (lib), NULL}

static void test_sigkill_leaves_whole_files(void **state)
{
    (void)state;
    char dir[256], ref_dir[256], out[300], lib[300], ref_out[300], ref_lib[300];
    snprintf(dir, sizeof dir, "%s/amplan-kill-XXXXXX", P_tmpdir);
    snprintf(ref_dir, sizeof ref_dir, "%s/amplan-kill-ref-XXXXXX", P_tmpdir);
    assert_non_null(mkdtemp(dir));
    assert_non_null(mkdtemp(ref_dir));
    snprintf(out, sizeof out, "%s/ladder.plan.yaml", dir);
    snprintf(lib, sizeof lib, "%s/learned.yaml", dir);
    snprintf(ref_out, sizeof ref_out, "%s/ladder.plan.yaml", ref_dir);
    snprintf(ref_lib, sizeof ref_lib, "%s/learned.yaml", ref_dir);

    am_test_result *r = malloc(sizeof *r);
    assert_non_null(r);
    const char *ref_args[] = RUN_ARGS(ref_out, ref_lib);
    double t0 = now();
    assert_int_equal(am_test_amplan_run(ref_args, r), 0);
    double span = now() - t0;
    char *ref_body = am_test_plan_body(ref_out);
    assert_non_null(ref_body);
    char *ref_lib_text = slurp(ref_lib);

    /* The previous plan file: another planner's, so it differs. */
    const char *old_args[] = {"-t", "tasks/ladder.yaml", "--param", "ga.generations=2",
                              "--param", "ga.population=10", "--jobs", "1", "--quiet",
                              "--no-lcm", "--out", out, NULL};
    int st = am_test_amplan_run(old_args, r);
    assert_int_equal(st, am_test_plan_exit(out));
    char *previous = slurp(out);
    assert_null(strstr(previous, "name: \"bfs\""));

    uint64_t rng = 10;
    int kept_old = 0, got_new = 0;
    /* The first kill comes at once, before the run can have written
     * anything, and the last run is left to finish: whatever the timing of
     * those between, both outcomes occur, and the test asserts both. */
    for (int k = 0; k < KILLS; k++) {
        const char *args[] = RUN_ARGS(out, lib);
        double delay = k == 0 ? 0 : uniform(&rng, 0.3 * span, 1.2 * span);
        int pid = am_test_amplan_spawn(args);
        assert_true(pid > 0);
        if (k < KILLS - 1) {
            struct timespec ts = {(time_t)delay, (long)((delay - (double)(time_t)delay) * 1e9)};
            nanosleep(&ts, NULL);
            kill(pid, SIGKILL);
        }
        int ws = am_test_wait(pid);
        if (k == 0)
            assert_int_equal(ws, 128 + SIGKILL);
        else if (k == KILLS - 1)
            assert_int_equal(ws, 0);
        else
            assert_true(ws == 0 || ws == 128 + SIGKILL);

        char *text = slurp(out);
        if (strcmp(text, previous) == 0) {
            kept_old++;
        } else {
            char *body = am_test_plan_body(out);
            if (!body || strcmp(body, ref_body) != 0)
                fail_msg("kill %d after %.2f s: %s is neither the previous plan file nor the "
                         "complete run's",
                         k, delay, out);
            free(body);
            got_new++;
        }
        free(previous);
        previous = text;
        /* The library: absent until a run completes, then whole. */
        if (access(lib, F_OK) == 0) {
            char *l = slurp(lib);
            assert_string_equal(l, ref_lib_text);
            free(l);
        }
    }
    print_message("%d runs (a kill at once, %d in [%.2f, %.2f] s, one left to finish): %d left "
                  "the previous plan file, %d the new one\n",
                  KILLS, KILLS - 2, 0.3 * span, 1.2 * span, kept_old, got_new);
    assert_true(kept_old >= 1);
    assert_true(got_new >= 1);

    /* Nothing else beside the outputs but hidden temporary files. */
    DIR *d = opendir(dir);
    assert_non_null(d);
    char path[600];
    for (struct dirent *e; (e = readdir(d));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (strcmp(e->d_name, "ladder.plan.yaml") && strcmp(e->d_name, "learned.yaml")) {
            if (e->d_name[0] != '.' || !strstr(e->d_name, ".tmp."))
                fail_msg("stray file %s", path);
            print_message("a kill left the hidden temporary file %s\n", e->d_name);
        }
        unlink(path);
    }
    closedir(d);
    rmdir(dir);
    unlink(ref_out);
    unlink(ref_lib);
    rmdir(ref_dir);
    free(previous);
    free(ref_body);
    free(ref_lib_text);
    free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sigkill_leaves_whole_files),
    };
    return cmocka_run_group_tests_name("kill", tests, NULL, NULL);
}
