/* Interruptions: --checkpoint/--resume give the plan file of an uninterrupted
 * run with the same seed (outside `run:`), also after SIGKILL; a resume that
 * does not match the run is refused with a clear message; SIGINT, SIGTERM and
 * SIGHUP write the best plan so far and exit 130, 143 and 129. Waiting for a run to get
 * going polls for its checkpoint file (bounded), it never sleeps a fixed
 * time. */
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

/* A short GA run on the ladder: quick under the sanitizers, long enough to
 * checkpoint many times (patience past the budget, so every generation
 * runs). */
#define GA_ARGS(gens)                                                                      \
    "-t", "tasks/ladder.yaml", "--param", "ga.population=40", "--param",                \
        "ga.generations=" gens, "--param", "ga.patience=1000", "--seed", "1", "--quiet",   \
        "--no-lcm"

static am_test_result r;

static char *body(const char *path)
{
    char *b = am_test_plan_body(path);
    if (!b)
        fail_msg("%s is not a complete plan file", path);
    return b;
}

static void assert_same_plan(const char *a, const char *b)
{
    char *x = body(a), *y = body(b);
    assert_string_equal(x, y);
    free(x);
    free(y);
}

/* Poll until path exists (1) or child pid ends (0, its status in *status),
 * at most about two minutes. */
static int wait_for_file(const char *path, int pid, int *status)
{
    struct timespec tick = {0, 5 * 1000 * 1000};
    for (int i = 0; i < 24000; i++) {
        if (access(path, F_OK) == 0)
            return 1;
        int ws;
        if (waitpid(pid, &ws, WNOHANG) == pid) {
            *status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
            return 0;
        }
        nanosleep(&tick, NULL);
    }
    fail_msg("%s did not appear", path);
    return 0;
}

static void test_resume_matches_uninterrupted(void **state)
{
    (void)state;
    char ref[256], full[256], resumed[256], ck[256];
    am_test_tmp_path(ref, sizeof ref, "ref.plan.yaml");
    am_test_tmp_path(full, sizeof full, "full.plan.yaml");
    am_test_tmp_path(resumed, sizeof resumed, "resumed.plan.yaml");
    am_test_tmp_path(ck, sizeof ck, "run.ckpt");
    const char *a[] = {GA_ARGS("80"), "--jobs", "2", "--out", ref, NULL};
    assert_int_equal(am_test_amplan_run(a, &r), 0);
    /* Writing checkpoints changes nothing. */
    const char *b[] = {GA_ARGS("80"), "--jobs", "1", "--out", full, "--checkpoint", ck,
                       "--checkpoint-every", "7", NULL};
    assert_int_equal(am_test_amplan_run(b, &r), 0);
    assert_same_plan(ref, full);
    /* The last checkpoint, generation 77 of 80, then polish: the same plan. */
    const char *c[] = {GA_ARGS("80"), "--jobs", "2", "--out", resumed, "--resume", ck, NULL};
    assert_int_equal(am_test_amplan_run(c, &r), 0);
    char want[512];
    snprintf(want, sizeof want, "resuming %s from generation 77\n", ck);
    assert_non_null(strstr(r.out, want));
    assert_same_plan(ref, resumed);
    unlink(ref), unlink(full), unlink(resumed), unlink(ck);
}

/* Killed at whatever moment its first checkpoint appears, then resumed. */
static void test_resume_after_sigkill(void **state)
{
    (void)state;
    char ref[256], out[256], ck[256];
    am_test_tmp_path(ref, sizeof ref, "kref.plan.yaml");
    am_test_tmp_path(out, sizeof out, "kresumed.plan.yaml");
    am_test_tmp_path(ck, sizeof ck, "killed.ckpt");
    unlink(ck);
    const char *a[] = {GA_ARGS("300"), "--jobs", "2", "--out", ref, NULL};
    assert_int_equal(am_test_amplan_run(a, &r), 0);
    const char *b[] = {GA_ARGS("300"), "--jobs", "1", "--out", out, "--checkpoint", ck,
                       "--checkpoint-every", "5", NULL};
    int pid = am_test_amplan_spawn(b);
    assert_true(pid > 0);
    int status = -1;
    if (!wait_for_file(ck, pid, &status))
        fail_msg("the run ended (status %d) before its first checkpoint", status);
    kill(pid, SIGKILL);
    am_test_wait(pid);
    char *text = am_test_slurp(ck);
    assert_non_null(text);
    const char *g = strstr(text, "\ngeneration: ");
    assert_non_null(g);
    print_message("killed; resuming from generation %ld\n", strtol(g + 13, NULL, 10));
    free(text);
    const char *c[] = {GA_ARGS("300"), "--jobs", "2", "--out", out, "--resume", ck, NULL};
    assert_int_equal(am_test_amplan_run(c, &r), 0);
    assert_same_plan(ref, out);
    unlink(ref), unlink(out), unlink(ck);
}

static void expect_refusal(const char *const *args, int status, const char *want)
{
    assert_int_equal(am_test_amplan_run(args, &r), status);
    if (!strstr(r.err, want))
        fail_msg("expected '%s' in: %s", want, r.err);
}

static void test_resume_refusals(void **state)
{
    (void)state;
    char ck[256], cut[256], out[256], want[1024];
    am_test_tmp_path(ck, sizeof ck, "refuse.ckpt");
    am_test_tmp_path(cut, sizeof cut, "cut.ckpt");
    am_test_tmp_path(out, sizeof out, "refuse.plan.yaml");
    const char *a[] = {GA_ARGS("10"), "--out", out, "--checkpoint", ck, "--checkpoint-every",
                       "5", NULL};
    int st = am_test_amplan_run(a, &r);
    assert_true(st == 0 || st == 1);

    const char *seed[] = {GA_ARGS("10"), "--seed", "4", "--out", out, "--resume", ck, NULL};
    snprintf(want, sizeof want,
             "amplan: %s:3:1: the checkpoint was made with 'seed: 1', this run has 'seed: 4'; "
             "resume with the same task file, plugins, parameters, seed and --modules\n",
             ck);
    expect_refusal(seed, 2, want);
    assert_string_equal(r.err, want);

    const char *param[] = {GA_ARGS("10"), "--param", "ga.elite=3", "--out", out, "--resume",
                           ck, NULL};
    snprintf(want, sizeof want, "%s:7:1: the checkpoint was made with 'planner: {name: \"ga\"",
             ck);
    expect_refusal(param, 2, want);
    assert_non_null(strstr(r.err, "elite: 2"));
    assert_non_null(strstr(r.err, "this run has 'planner: {name: \"ga\""));

    const char *task[] = {"-t", "tasks/ladder_long.yaml", "--param", "ga.population=40",
                          "--param", "ga.generations=10", "--quiet", "--no-lcm", "--seed", "5",
                          "--out", out, "--resume", ck, NULL};
    snprintf(want, sizeof want, "%s:2:1: the checkpoint was made with 'task_sha256: ", ck);
    expect_refusal(task, 2, want);

    const char *other[] = {GA_ARGS("10"), "--out", out, "--resume", "tasks/ladder.yaml", NULL};
    expect_refusal(other, 2, "amplan: tasks/ladder.yaml:1:1: not an amplan checkpoint "
                             "(expected 'amplan-checkpoint/2' on its first line)\n");

    char *text = am_test_slurp(ck);
    assert_non_null(text);
    FILE *f = fopen(cut, "wb");
    assert_non_null(f);
    size_t len = strlen(text); /* the blob may hold a NUL: cut before any */
    const char *blob = strstr(text, "\nblob: ");
    assert_non_null(blob);
    size_t full = (size_t)strtoul(blob + 7, NULL, 10);
    const char *sum = strstr(blob, "\nsha256: "); /* the blob follows the checksum */
    assert_non_null(sum);
    size_t head = (size_t)(strchr(sum + 1, '\n') + 1 - text);
    assert_true(len >= head);
    fwrite(text, 1, head + 10, f);
    fclose(f);
    free(text);
    const char *trunc[] = {GA_ARGS("10"), "--out", out, "--resume", cut, NULL};
    snprintf(want, sizeof want,
             ":17:1: the checkpoint is truncated: the blob should have %zu bytes, 10 follow\n",
             full);
    expect_refusal(trunc, 2, want);

    const char *missing[] = {GA_ARGS("10"), "--out", out, "--resume", "/nonexistent/x.ckpt",
                             NULL};
    expect_refusal(missing, 2, "amplan: /nonexistent/x.ckpt: cannot read the checkpoint: No "
                               "such file or directory\n");
    /* A folder says so (it said "Input/output error"); a device is not read. */
    const char *dir[] = {GA_ARGS("10"), "--out", out, "--resume", "tasks", NULL};
    expect_refusal(dir, 2, "amplan: tasks: cannot read the checkpoint: Is a directory\n");
    const char *zero[] = {GA_ARGS("10"), "--out", out, "--resume", "/dev/zero", NULL};
    expect_refusal(zero, 2, "amplan: /dev/zero: cannot read the checkpoint: it is a character "
                            "device; amplan reads only files and pipes\n");

    const char *bfs[] = {"-t", "tasks/ladder.yaml", "--planner", "bfs", "--quiet", "--no-lcm",
                         "--out", out, "--checkpoint", ck, NULL};
    expect_refusal(bfs, 2, "amplan: --checkpoint: planner 'bfs' cannot save or resume "
                           "checkpoints\n");
    unlink(ck), unlink(cut), unlink(out);
}

/* SIGINT and SIGTERM once the search is under way (its first checkpoint
 * written): the best plan so far is written whole, and the status says
 * which signal stopped it. */
static void stop_with(int sig, int want_status)
{
    char ck[256], out[256];
    am_test_tmp_path(ck, sizeof ck, "signal.ckpt");
    am_test_tmp_path(out, sizeof out, "signal.plan.yaml");
    unlink(ck), unlink(out);
    const char *a[] = {GA_ARGS("1000000"), "--param", "ga.patience=1000000", "--jobs", "1",
                       "--out", out, "--checkpoint", ck, "--checkpoint-every", "2", NULL};
    int pid = am_test_amplan_spawn(a);
    assert_true(pid > 0);
    int status = -1;
    if (!wait_for_file(ck, pid, &status))
        fail_msg("the run ended (status %d) before its first checkpoint", status);
    kill(pid, sig);
    assert_int_equal(am_test_wait(pid), want_status);
    char *b = body(out);
    assert_non_null(strstr(b, "format: amplan-plan/1\n"));
    free(b);
    unlink(ck), unlink(out);
}

static void test_sigint_writes_best_plan(void **state)
{
    (void)state;
    stop_with(SIGINT, 130);
}

static void test_sigterm_writes_best_plan(void **state)
{
    (void)state;
    stop_with(SIGTERM, 143);
}

/* The line of text starting with key, malloc'ed. */
static char *line_of(const char *text, const char *key)
{
    const char *at = strstr(text, key);
    assert_non_null(at);
    size_t n = strcspn(at, "\n");
    char *line = malloc(n + 1);
    assert_non_null(line);
    memcpy(line, at, n);
    line[n] = '\0';
    return line;
}

/* A task from a pipe (-t <(cat ...)): the checkpoint identifies the bytes
 * that were parsed, not a second read of the pipe (which gives nothing). */
static void test_identity_of_piped_task(void **state)
{
    (void)state;
    char fifo[256], ck[256], ck2[256], out[256];
    am_test_tmp_path(fifo, sizeof fifo, "task.fifo");
    am_test_tmp_path(ck, sizeof ck, "pipe.ckpt");
    am_test_tmp_path(ck2, sizeof ck2, "file.ckpt");
    am_test_tmp_path(out, sizeof out, "pipe.plan.yaml");
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    char *task = am_test_slurp(AM_SRC_DIR "/tasks/ladder.yaml");
    assert_non_null(task);
    pid_t writer = fork();
    assert_true(writer >= 0);
    if (writer == 0) {
        FILE *f = fopen(fifo, "w"); /* waits for amplan to open it */
        _exit(f && fputs(task, f) >= 0 && fclose(f) == 0 ? 0 : 1);
    }
    const char *a[] = {"-t", fifo, "--param", "ga.population=10", "--param",
                       "ga.generations=2", "--seed", "3", "--quiet", "--no-lcm", "--out", out,
                       "--checkpoint", ck, "--checkpoint-every", "1", NULL};
    int st = am_test_amplan_run(a, &r);
    assert_true(st == 0 || st == 1);
    assert_int_equal(am_test_wait(writer), 0);
    const char *b[] = {"-t", "tasks/ladder.yaml", "--param", "ga.population=10", "--param",
                       "ga.generations=2", "--seed", "3", "--quiet", "--no-lcm", "--out", out,
                       "--checkpoint", ck2, "--checkpoint-every", "1", NULL};
    st = am_test_amplan_run(b, &r);
    assert_true(st == 0 || st == 1);
    char *x = am_test_slurp(ck), *y = am_test_slurp(ck2);
    assert_non_null(x);
    assert_non_null(y);
    char *lx = line_of(x, "task_sha256: "), *ly = line_of(y, "task_sha256: ");
    assert_string_equal(lx, ly);
    free(lx), free(ly), free(x), free(y), free(task);
    unlink(fifo), unlink(ck), unlink(ck2), unlink(out);
}

/* SIGHUP (the terminal closed) like SIGTERM: the run is not lost. */
static void test_sighup_writes_best_plan(void **state)
{
    (void)state;
    stop_with(SIGHUP, 129);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resume_matches_uninterrupted),
        cmocka_unit_test(test_resume_after_sigkill),
        cmocka_unit_test(test_resume_refusals),
        cmocka_unit_test(test_sighup_writes_best_plan),
        cmocka_unit_test(test_identity_of_piped_task),
        cmocka_unit_test(test_sigint_writes_best_plan),
        cmocka_unit_test(test_sigterm_writes_best_plan),
    };
    return cmocka_run_group_tests_name("resume", tests, NULL, NULL);
}
