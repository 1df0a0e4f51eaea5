/* Test support: run a program and capture what it prints and how it ends. */
#ifndef AMPLAN_TEST_RUN_H
#define AMPLAN_TEST_RUN_H

#include <stddef.h>

typedef struct am_test_result {
    int status;      /* exit code, or 128 + signal */
    char out[65536]; /* stdout, NUL-terminated, truncated if longer */
    char err[65536]; /* stderr, likewise */
} am_test_result;

/* Run argv[0] (a path) with argv, in the source tree as working folder, with
 * AMPLAN_PLUGIN_PATH set to plugin_path (or unset when NULL). Returns 0, or
 * -1 if the program could not be started. */
int am_test_run(const char *const *argv, const char *plugin_path, am_test_result *r);

/* The path of the amplan binary under test. */
const char *am_test_amplan(void);

/* Run the amplan under test with the NULL-terminated args (at most 30),
 * without AMPLAN_PLUGIN_PATH. Returns its exit status, or -1 if it could not
 * be started. */
int am_test_amplan_run(const char *const *args, am_test_result *r);

/* Start the amplan under test with the NULL-terminated args (at most 30),
 * as am_test_amplan_run does, without waiting; its output goes to
 * /dev/null. Returns its pid, or -1. */
int am_test_amplan_spawn(const char *const *args);

/* Wait for child pid; returns its exit status, or 128 + signal, or -1. */
int am_test_wait(int pid);

/* A plan file without its `run:` section (what measures the machine), for
 * byte-for-byte comparisons; malloc'ed, NULL if it cannot be read or has no
 * `run:` section. */
char *am_test_plan_body(const char *path);

/* The exit status the plan file path calls for (README, exit codes): 0 if
 * its result reaches the goal, 1 if not; -1 if it cannot be read or has no
 * result line. */
int am_test_plan_exit(const char *path);

/* A path for a scratch file called name in the temporary folder, unique to
 * this test process, into buf (size bytes). */
void am_test_tmp_path(char *buf, size_t size, const char *name);

/* The whole of file path (at most 4 MiB), malloc'ed and NUL-terminated; NULL
 * if it cannot be read. */
char *am_test_slurp(const char *path);

#endif
