/* Sweeps (amplan --sweep): the sweep file's errors at their line; the runs
 * a grid makes and the command lines they get; a sweep on a pool of
 * processes stopped by SIGINT and restarted redoes only the runs without a
 * result and ends with the results of an uninterrupted one; its OMPL logs
 * read into SQLite with ompl_benchmark_statistics, a query finds the runs,
 * and the resumed sweep's database has the same rows; a changed sweep file
 * redoes the runs it changed; and under mpirun on 1 and 2 ranks the results
 * are the same. The
 * OMPL and MPI tests skip when those packages are missing (make deps-mpi).
 * Waiting for the sweep to get going polls for its first result (bounded);
 * nothing sleeps a fixed time. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "support/run.h"
#include "sweep.h"
#include "tree.h"

#define TINY "tests/fixtures/sweeps/tiny_sweep.yaml"

static am_test_result r;

static void load_error(const char *file, const char *want)
{
    am_sweep sw;
    am_error err = {0};
    char path[512], line[1024];
    snprintf(path, sizeof path, "%s/tests/fixtures/sweeps/%s", AM_SRC_DIR, file);
    assert_int_equal(am_sweep_load(path, &sw, &err), AM_ERR_INPUT);
    am_error_format(&err, line, sizeof line);
    if (!strstr(line, want))
        fail_msg("%s: got '%s', want '%s'", file, line, want);
    for (const char *p = line; *p; p++)
        assert_true((unsigned char)*p >= 0x20);
}

static void test_sweep_file_errors(void **state)
{
    (void)state;
    load_error("bad_key_sweep.yaml", "bad_key_sweep.yaml:3:1: unknown key 'planers' (did you mean 'planners'?)");
    load_error("bad_seeds_sweep.yaml", "bad_seeds_sweep.yaml:3:");
    load_error("bad_param_sweep.yaml", "bad_param_sweep.yaml:4:3: parameter 'population' must be PLUGIN.NAME");
    load_error("bad_control_sweep.yaml", "bad_control_sweep.yaml:2:9: a task file must not contain control characters");
    /* The command says the same in one line, exit status 2. */
    char path[512];
    snprintf(path, sizeof path, "%s/tests/fixtures/sweeps/bad_key_sweep.yaml", AM_SRC_DIR);
    const char *args[] = {"--sweep", path, "--out", "/nonexistent/never", "--no-lcm", NULL};
    assert_int_equal(am_test_amplan_run(args, &r), 2);
    assert_non_null(strstr(r.err, "unknown key 'planers'"));
    const char *mixed[] = {"--sweep", path, "--out", "x", "-t", "ladder.yaml", NULL};
    assert_int_equal(am_test_amplan_run(mixed, &r), 2);
    assert_non_null(strstr(r.err, "--sweep takes its tasks"));
}

/* The grid: ga's two generation settings x 3 seeds, then bfs on its own
 * seed with its own parameter; task-major, configuration, then seed. */
static void test_sweep_grid(void **state)
{
    (void)state;
    am_sweep sw;
    am_error err = {0};
    char path[512];
    snprintf(path, sizeof path, "%s/%s", AM_SRC_DIR, TINY);
    assert_int_equal(am_sweep_load(path, &sw, &err), AM_OK);
    assert_int_equal(sw.n_configs, 3);
    assert_string_equal(sw.configs[0].label, "ga[generations=8]");
    assert_string_equal(sw.configs[1].label, "ga[generations=12]");
    assert_string_equal(sw.configs[2].label, "bfs");
    assert_int_equal(sw.n_runs, 7);
    assert_string_equal(sw.runs[0].name, "ladder-ga-generations=8-s1");
    assert_string_equal(sw.runs[5].name, "ladder-ga-generations=12-s3");
    assert_string_equal(sw.runs[6].name, "ladder-bfs-s1");
    /* ga's parameters go to ga's runs only; bfs gets its own. */
    assert_int_equal(sw.configs[0].n_params, 2);
    assert_string_equal(sw.configs[0].params[0], "ga.population=40");
    assert_int_equal(sw.configs[2].n_params, 1);
    assert_string_equal(sw.configs[2].params[0], "bfs.max_states=3000");
    char **argv = am_sweep_argv(&sw, 6, "amplan", "D");
    const char *want[] = {"amplan", "-t", "ladder.yaml", "--planner", "bfs", "--seed", "1",
                          "--jobs", "1", "--param", "bfs.max_states=3000", "--no-lcm", "--quiet",
                          "--out", "D/ladder-bfs-s1.plan.yaml", "--progress-csv",
                          "D/ladder-bfs-s1.csv", NULL};
    for (size_t i = 0; want[i] || argv[i]; i++) {
        assert_non_null(argv[i]);
        assert_non_null(want[i]);
        assert_string_equal(argv[i], want[i]);
    }
    am_sweep_argv_free(argv);
    am_sweep_free(&sw);
}

/* Each run's record without its `measured:` line (what measures the
 * machine), concatenated in run order. */
static char *records(const char *dir)
{
    am_sweep sw;
    am_error err = {0};
    char path[512];
    snprintf(path, sizeof path, "%s/%s", AM_SRC_DIR, TINY);
    assert_int_equal(am_sweep_load(path, &sw, &err), AM_OK);
    size_t cap = 1 << 16, n = 0;
    char *all = calloc(1, cap);
    for (size_t i = 0; i < sw.n_runs; i++) {
        snprintf(path, sizeof path, "%s/runs/%s.result.yaml", dir, sw.runs[i].name);
        char *text = am_test_slurp(path);
        if (!text)
            fail_msg("%s is missing", path);
        char *m = strstr(text, "\nmeasured:");
        assert_non_null(m);
        m[1] = '\0';
        size_t len = strlen(text);
        assert_true(n + len < cap);
        memcpy(all + n, text, len + 1);
        n += len;
        free(text);
    }
    am_sweep_free(&sw);
    return all;
}

static int count_records(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "ls %s/runs/*.result.yaml 2>/dev/null | wc -l", dir);
    FILE *p = popen(cmd, "r");
    int n = -1;
    if (p) {
        if (fscanf(p, "%d", &n) != 1)
            n = -1;
        pclose(p);
    }
    return n;
}

static char ref_dir[256], int_dir[256];

static void run_sweep(const char *dir, const char *jobs)
{
    const char *args[] = {"--sweep", TINY, "--out", dir, "--jobs", jobs, "--no-lcm", NULL};
    int st = am_test_amplan_run(args, &r);
    if (st != 0)
        fail_msg("sweep into %s: exit %d\n%s", dir, st, r.err);
}

/* The uninterrupted sweep the other tests compare with, made once. */
static void ensure_reference(void)
{
    if (ref_dir[0])
        return;
    am_test_tmp_path(ref_dir, sizeof ref_dir, "sweep_ref");
    run_sweep(ref_dir, "2");
}

/* Poll until dir holds at least one result record, or the sweep ends. */
static int wait_for_record(const char *dir, int pid, int *status)
{
    struct timespec tick = {0, 5 * 1000 * 1000};
    for (int i = 0; i < 24000; i++) {
        if (count_records(dir) > 0)
            return 1;
        int ws;
        if (waitpid(pid, &ws, WNOHANG) == pid) {
            *status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
            return 0;
        }
        nanosleep(&tick, NULL);
    }
    fail_msg("no run of the sweep in %s completed", dir);
    return 0;
}

static void test_sweep_resume_after_sigint(void **state)
{
    (void)state;
    char *dir = int_dir;
    am_test_tmp_path(ref_dir, sizeof ref_dir, "sweep_ref");
    am_test_tmp_path(int_dir, sizeof int_dir, "sweep_int");
    run_sweep(ref_dir, "2");
    assert_int_equal(count_records(ref_dir), 7);
    assert_non_null(strstr(r.out, "ga[generations=8]"));
    char *want = records(ref_dir);

    /* One run at a time, stopped once the first is complete. */
    const char *args[] = {"--sweep", TINY, "--out", dir, "--jobs", "1", "--no-lcm", NULL};
    int pid = am_test_amplan_spawn(args);
    assert_true(pid > 0);
    int status = -1;
    if (wait_for_record(dir, pid, &status)) {
        kill(pid, SIGINT);
        status = am_test_wait(pid);
    }
    int done = count_records(dir);
    print_message("sweep stopped with %d of 7 runs complete (exit %d)\n", done, status);
    if (status == 130) {
        /* Usually part way; on a loaded machine the last run can end between
         * the first record and the signal, and the sweep still stops before
         * its tables. */
        assert_true(done >= 1 && done <= 7);
        struct stat st;
        char path[512];
        snprintf(path, sizeof path, "%s/summary.txt", dir);
        assert_int_not_equal(stat(path, &st), 0); /* no tables from a stopped sweep */
    } else {
        assert_int_equal(status, 0); /* it finished before the signal: nothing to resume */
    }
    run_sweep(dir, "2");
    char expect[64];
    snprintf(expect, sizeof expect, "7 runs, %d complete already", done);
    assert_non_null(strstr(r.err, expect));
    char *got = records(dir);
    assert_string_equal(got, want);
    free(got);
    free(want);
}

static int have(const char *program)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", program);
    return system(cmd) == 0;
}

/* The sweep in dir read into SQLite by ompl_benchmark_statistics, and
 * queried with python3's sqlite3: the runs' fields that are not times. */
static char *query(const char *dir)
{
    char cmd[2048], db[300];
    snprintf(db, sizeof db, "%s/bench.db", dir);
    unlink(db);
    snprintf(cmd, sizeof cmd, "ompl_benchmark_statistics %s/ompl/ladder.log -d %s >/dev/null 2>&1",
             dir, db);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "python3 -c \"import sqlite3; c = sqlite3.connect('%s'); "
             "print(c.execute('select count(*) from runs').fetchone()[0]); "
             "[print(*row) for row in c.execute('select p.name, r.seed, r.solved, r.plan_length, "
             "r.generations, r.evaluations from runs r join plannerConfigs p on r.plannerid = p.id "
             "order by r.id')]; "
             "print(c.execute('select count(distinct runid) from progress').fetchone()[0]); "
             "print(c.execute('select name, task_file, sweep from experiments').fetchone())\"",
             db);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    char *out = calloc(1, 8192);
    assert_non_null(out);
    size_t n = fread(out, 1, 8191, p);
    out[n] = '\0';
    assert_int_equal(pclose(p), 0);
    return out;
}

/* ompl_benchmark_statistics reads the log; SQLite finds every run with its
 * fields, and the progress rows; the resumed sweep's database has the same
 * rows. */
static void test_sweep_ompl_database(void **state)
{
    (void)state;
    if (!have("ompl_benchmark_statistics") || !have("python3")) {
        print_message("ompl_benchmark_statistics or python3 missing (make deps-mpi): skipped\n");
        skip();
    }
    ensure_reference();
    char *out = query(ref_dir);
    print_message("%s", out);
    assert_true(!strncmp(out, "7\n", 2));
    /* The runs in order with their fields: ga seeds 1..3 with 8 and 12
     * generations (seed 3 reaches the goal in 12, with 45 modules), the bfs
     * run not reaching the goal on its budget. */
    assert_non_null(strstr(out, "\nga[generations=8] 1 0 "));
    assert_non_null(strstr(out, "\nga[generations=12] 3 1 45 12 "));
    assert_non_null(strstr(out, "\nbfs 1 0 "));
    assert_non_null(strstr(out, " 8 "));
    assert_non_null(strstr(out, "\n7\n('ladder', 'ladder.yaml', 'tiny')"));
    if (int_dir[0]) {
        char *resumed = query(int_dir);
        assert_string_equal(resumed, out);
        free(resumed);
    }
    free(out);
}

/* A record made with other arguments is not complete: changing a setting
 * that is not in the runs' names (ga's population) redoes ga's runs only. */
static void test_sweep_changed_file(void **state)
{
    (void)state;
    ensure_reference();
    char path[512], changed[256];
    snprintf(path, sizeof path, "%s/%s", AM_SRC_DIR, TINY);
    char *text = am_test_slurp(path);
    assert_non_null(text);
    char *at = strstr(text, "ga.population: 40");
    assert_non_null(at);
    at[16] = '1';
    am_test_tmp_path(changed, sizeof changed, "changed_sweep.yaml");
    FILE *f = fopen(changed, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    free(text);
    am_sweep sw, same;
    am_error err = {0};
    assert_int_equal(am_sweep_load(changed, &sw, &err), AM_OK);
    assert_int_equal(am_sweep_load(path, &same, &err), AM_OK);
    assert_int_equal(sw.n_runs, 7);
    for (size_t i = 0; i < sw.n_runs; i++) {
        int is_ga = !strcmp(sw.configs[sw.runs[i].config].planner, "ga");
        assert_int_equal(am_sweep_complete(&sw, i, ref_dir), !is_ga);
        assert_int_equal(am_sweep_complete(&same, i, ref_dir), 1);
    }
    am_sweep_free(&sw);
    am_sweep_free(&same);
    unlink(changed);
}

/* Under mpirun on 1 and 2 ranks: the local sweep's results. */
static void test_sweep_mpi_ranks(void **state)
{
    (void)state;
    char mpi[512], amplan[512];
    snprintf(mpi, sizeof mpi, "%s/build/amplan-mpi", AM_SRC_DIR);
    snprintf(amplan, sizeof amplan, "%s/build/amplan", AM_SRC_DIR);
    if (!have("mpirun") || access(mpi, X_OK) != 0) {
        print_message("mpirun or build/amplan-mpi missing (make deps-mpi; make): skipped\n");
        skip();
    }
    ensure_reference();
    char *want = records(ref_dir);
    /* mpirun refuses root unless told; the test machines run as root. */
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    const char *ranks[] = {"1", "2"};
    for (int k = 0; k < 2; k++) {
        char dir[256], name[32];
        snprintf(name, sizeof name, "sweep_mpi%s", ranks[k]);
        am_test_tmp_path(dir, sizeof dir, name);
        /* The release build: MPI's own allocations are not ours to check. */
        const char *argv[] = {"mpirun", "--oversubscribe", "-n", ranks[k], amplan, "--sweep",
                              TINY, "--out", dir, "--no-lcm", NULL};
        char path[64];
        snprintf(path, sizeof path, "/usr/bin/mpirun");
        argv[0] = path;
        assert_int_equal(am_test_run(argv, NULL, &r), 0);
        if (r.status != 0)
            fail_msg("mpirun -n %s: exit %d\n%s", ranks[k], r.status, r.err);
        assert_non_null(strstr(r.out, "ga[generations=12]"));
        char *got = records(dir);
        assert_string_equal(got, want);
        free(got);
    }
    free(want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweep_file_errors),
        cmocka_unit_test(test_sweep_grid),
        cmocka_unit_test(test_sweep_resume_after_sigint),
        cmocka_unit_test(test_sweep_ompl_database),
        cmocka_unit_test(test_sweep_changed_file),
        cmocka_unit_test(test_sweep_mpi_ranks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
