/* Outputs never clobber what they should not: a device or FIFO is written
 * through, a symbolic link stays and its file is replaced, a replaced file
 * keeps its mode; and every output path is checked before the search, so a
 * path that cannot be written, or one of the run's inputs, fails at once with
 * one line (exit 2) and no search. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <errno.h>
#include <signal.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/resource.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_file.h"
#include "support/run.h"

static const char CONTENT[] = "plan: written\n";

static void body(FILE *f, void *ctx)
{
    (void)ctx;
    fputs(CONTENT, f);
}

typedef struct scratch {
    char dir[256];
    char path[320];
} scratch;

static int setup(void **state)
{
    scratch *s = calloc(1, sizeof *s);
    if (!s)
        return -1;
    snprintf(s->dir, sizeof s->dir, "%s/amplan-out-XXXXXX", P_tmpdir);
    if (!mkdtemp(s->dir))
        return -1;
    snprintf(s->path, sizeof s->path, "%s/target", s->dir);
    *state = s;
    return 0;
}

static int teardown(void **state)
{
    scratch *s = *state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", s->dir);
    if (system(cmd) != 0)
        return -1;
    free(s);
    return 0;
}

/* A character device (a private /dev/null) stays one: written through. */
static void test_device_written_through(void **state)
{
    scratch *s = *state;
    if (mknod(s->path, S_IFCHR | 0666, makedev(1, 3)) != 0)
        skip(); /* no CAP_MKNOD here */
    am_error err = {0};
    assert_int_equal(am_write_atomic(s->path, "plan file", body, NULL, &err), AM_OK);
    struct stat st;
    assert_int_equal(lstat(s->path, &st), 0);
    assert_true(S_ISCHR(st.st_mode));
}

/* A FIFO with a reader gets the content; nobody reading is one line, not a
 * hang. */
static void test_fifo_written_through(void **state)
{
    scratch *s = *state;
    assert_int_equal(mkfifo(s->path, 0600), 0);
    am_error err = {0};
    assert_int_equal(am_write_atomic(s->path, "plan file", body, NULL, &err), AM_ERR_IO);
    char want[512];
    snprintf(want, sizeof want, "%s: cannot write the plan file: no process reads this FIFO",
             s->path);
    assert_string_equal(err.msg, want);

    int rd = open(s->path, O_RDONLY | O_NONBLOCK);
    assert_true(rd >= 0);
    assert_int_equal(am_write_atomic(s->path, "plan file", body, NULL, &err), AM_OK);
    char buf[64] = {0};
    assert_int_equal(read(rd, buf, sizeof buf - 1), (ssize_t)strlen(CONTENT));
    assert_string_equal(buf, CONTENT);
    close(rd);
    struct stat st;
    assert_int_equal(lstat(s->path, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
}

/* The link stays a link; the file it names gets the content. */
static void test_link_kept(void **state)
{
    scratch *s = *state;
    char real[400];
    snprintf(real, sizeof real, "%s/real", s->dir);
    FILE *f = fopen(real, "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(symlink(real, s->path), 0);
    am_error err = {0};
    assert_int_equal(am_write_atomic(s->path, "plan file", body, NULL, &err), AM_OK);
    struct stat st;
    assert_int_equal(lstat(s->path, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    char *text = am_test_slurp(real);
    assert_non_null(text);
    assert_string_equal(text, CONTENT);
    free(text);
}

static void test_mode_kept(void **state)
{
    scratch *s = *state;
    FILE *f = fopen(s->path, "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(chmod(s->path, 0600), 0);
    am_error err = {0};
    assert_int_equal(am_write_atomic(s->path, "plan file", body, NULL, &err), AM_OK);
    struct stat st;
    assert_int_equal(stat(s->path, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
}

static void test_folder_refused(void **state)
{
    scratch *s = *state;
    am_error err = {0};
    assert_int_equal(am_write_atomic(s->dir, "plan file", body, NULL, &err), AM_ERR_IO);
    char want[512];
    snprintf(want, sizeof want, "%s: cannot write the plan file: it is a folder", s->dir);
    assert_string_equal(err.msg, want);
}

/* ---- checked before the search ------------------------------------------------ */

/* amplan with --out (or another output option) out: exit 2 with want on
 * stderr and nothing on stdout, the search never started. */
static void refused_at(const char *task, const char *option, const char *out, const char *want)
{
    am_test_result *r = malloc(sizeof *r);
    assert_non_null(r);
    const char *args[] = {"-t", task, "--no-lcm", "--quiet", "--param",
                          "ga.generations=2", option, out, NULL};
    assert_int_equal(am_test_amplan_run(args, r), 2);
    char line[2048];
    snprintf(line, sizeof line, "amplan: %s\n", want);
    assert_string_equal(r->err, line);
    assert_string_equal(r->out, ""); /* no inventory line: no search */
    free(r);
}

static void refused_at_once(const char *option, const char *out, const char *want)
{
    refused_at("tasks/ladder.yaml", option, out, want);
}

static void test_missing_folder(void **state)
{
    scratch *s = *state;
    char out[400], want[600];
    snprintf(out, sizeof out, "%s/no/such/folder/plan.yaml", s->dir);
    snprintf(want, sizeof want, "%s: cannot write the plan file: No such file or directory", out);
    refused_at_once("--out", out, want);
    snprintf(out, sizeof out, "%s/no/c.ckpt", s->dir);
    snprintf(want, sizeof want, "%s: cannot write the checkpoint: No such file or directory", out);
    refused_at_once("--checkpoint", out, want);
    snprintf(out, sizeof out, "%s/no/p.csv", s->dir);
    snprintf(want, sizeof want, "%s: cannot write the progress CSV: No such file or directory",
             out);
    refused_at_once("--progress-csv", out, want);
    snprintf(out, sizeof out, "%s/no/report", s->dir);
    snprintf(want, sizeof want, "%s: cannot write the report folder: No such file or directory",
             out);
    refused_at_once("--report", out, want);
}

static void test_output_is_folder(void **state)
{
    scratch *s = *state;
    char want[600];
    snprintf(want, sizeof want, "%s: cannot write the plan file: it is a folder", s->dir);
    refused_at_once("--out", s->dir, want);
}

static void test_name_too_long(void **state)
{
    scratch *s = *state;
    /* 250 characters fit NAME_MAX (255), not with ".NAME.tmp.PID". */
    char out[700], want[900];
    int n = snprintf(out, sizeof out, "%s/", s->dir);
    memset(out + n, 'a', 250);
    out[n + 250] = '\0';
    snprintf(want, sizeof want,
             "%s: cannot write the plan file: the name is too long (with the temporary suffix "
             "amplan writes first)",
             out);
    refused_at_once("--out", out, want);
}

/* --out naming the task file would overwrite the task (a copy here, so that
 * a regression cannot clobber the tree's). */
static void test_output_is_the_task(void **state)
{
    scratch *s = *state;
    char *before = am_test_slurp("tasks/ladder.yaml");
    assert_non_null(before);
    FILE *f = fopen(s->path, "w");
    assert_non_null(f);
    fputs(before, f);
    assert_int_equal(fclose(f), 0);
    char want[900];
    snprintf(want, sizeof want,
             "%s: cannot write the plan file: it is the task file this run reads (%s); name "
             "another file",
             s->path, s->path);
    refused_at(s->path, "--out", s->path, want);
    char *after = am_test_slurp(s->path);
    assert_non_null(after);
    assert_string_equal(before, after);
    free(before);
    free(after);
}

/* ---- standard output closed or full ------------------------------------------------ */

/* Run amplan with args, its stdout on out_fd, its stderr into err (size
 * bytes), files it writes limited to fsize bytes (0: no limit; past it a
 * write fails with EFBIG, as on a full disk); returns the exit status (128 +
 * signal if killed by one). */
static int run_limited(const char *const *args, int out_fd, char *err, size_t size,
                       rlim_t fsize)
{
    char log[256];
    am_test_tmp_path(log, sizeof log, "stderr.txt");
    const char *argv[32];
    size_t n = 0;
    argv[n++] = am_test_amplan();
    for (size_t i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int e = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (e < 0 || dup2(out_fd, 1) < 0 || dup2(e, 2) < 0 || chdir(AM_SRC_DIR) != 0)
            _exit(126);
        signal(SIGPIPE, SIG_DFL); /* as a shell starts it */
        struct rlimit lim = {fsize, fsize};
        if (fsize && (signal(SIGXFSZ, SIG_IGN) == SIG_ERR || setrlimit(RLIMIT_FSIZE, &lim) != 0))
            _exit(125);
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    int status = am_test_wait((int)pid);
    char *text = am_test_slurp(log);
    assert_non_null(text);
    snprintf(err, size, "%s", text);
    free(text);
    unlink(log);
    return status;
}

static int run_with_stdout(const char *const *args, int out_fd, char *err, size_t size)
{
    return run_limited(args, out_fd, err, size, 0);
}

/* `amplan ... | head -1`: the reader is gone before amplan writes; the plan
 * file is still written and the status is the run's, with a warning. */
static void test_closed_stdout(void **state)
{
    scratch *s = *state;
    int p[2];
    assert_int_equal(pipe(p), 0);
    close(p[0]);
    const char *args[] = {"-t", "tasks/ladder.yaml", "--no-lcm", "--quiet", "--param",
                          "ga.generations=2", "--out", s->path, NULL};
    char err[4096];
    int status = run_with_stdout(args, p[1], err, sizeof err);
    close(p[1]);
    assert_int_equal(status, 1); /* two generations do not reach the goal */
    assert_non_null(strstr(err, "amplan: warning: standard output was closed before the end; "
                                "the output files are complete\n"));
    char *plan = am_test_slurp(s->path);
    assert_non_null(plan);
    assert_non_null(strstr(plan, "format: amplan-plan/1\n"));
    free(plan);
}

/* stdout on a full disk: not a silent exit 0. */
static void test_full_stdout(void **state)
{
    scratch *s = *state;
    int full = open("/dev/full", O_WRONLY);
    if (full < 0)
        skip();
    const char *args[] = {"-t", "tasks/ladder.yaml", "--no-lcm", "--list-modules", NULL};
    char err[4096];
    assert_int_equal(run_with_stdout(args, full, err, sizeof err), 2);
    assert_non_null(strstr(err, "amplan: standard output could not be written in full"));
    (void)s;

    /* --progress-csv losing rows is an error, also for a run with no plan. */
    const char *args2[] = {"-t", "tasks/ladder.yaml", "--no-lcm", "--quiet", "--param",
                           "ga.generations=2", "--out", s->path, "--progress-csv", "/dev/full",
                           NULL};
    int null = open("/dev/null", O_WRONLY);
    assert_true(null >= 0);
    assert_int_equal(run_with_stdout(args2, null, err, sizeof err), 2);
    assert_string_equal(err, "amplan: /dev/full: cannot write the progress CSV in full: rows "
                             "were lost\n");
    close(null);
    close(full);
}

/* ---- the report as a unit ---------------------------------------------------------- */

static void put(const char *dir, const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void assert_holds(const char *dir, const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *got = am_test_slurp(path);
    assert_non_null(got);
    assert_string_equal(got, text);
    free(got);
}

/* The page (about 140 KB) does not fit where the plan file and the pictures
 * (under 35 KB each) do: the earlier report stays whole, not new pictures
 * beside an old page, and the message says the plan file was written. */
static void test_report_fails_as_a_unit(void **state)
{
    scratch *s = *state;
    char report[300], plan[300], want[1400];
    snprintf(report, sizeof report, "%s/report", s->dir);
    snprintf(plan, sizeof plan, "%s/plan.yaml", s->dir);
    assert_int_equal(mkdir(report, 0755), 0);
    put(report, "index.html", "old page\n");
    put(report, "plan.svg", "old strobe\n");
    put(report, "torque.svg", "old torque\n");
    const char *args[] = {"-t", "tasks/ladder.yaml", "--no-lcm", "--quiet", "--param",
                          "ga.generations=2", "--out", plan, "--report", report, NULL};
    int null = open("/dev/null", O_WRONLY);
    assert_true(null >= 0);
    char err[4096];
    assert_int_equal(run_limited(args, null, err, sizeof err, 60000), 2);
    close(null);
    snprintf(want, sizeof want,
             "amplan: %s/index.html: cannot write the report: File too large; the plan file %s "
             "was written, and %s keeps its earlier report\n",
             report, plan, report);
    assert_string_equal(err, want);
    assert_holds(report, "index.html", "old page\n");
    assert_holds(report, "plan.svg", "old strobe\n");
    assert_holds(report, "torque.svg", "old torque\n");
    char fitness[450];
    snprintf(fitness, sizeof fitness, "%s/fitness.svg", report);
    assert_int_equal(access(fitness, F_OK), -1);
    char *p = am_test_slurp(plan);
    assert_non_null(p);
    assert_non_null(strstr(p, "format: amplan-plan/1\n"));
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_device_written_through, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fifo_written_through, setup, teardown),
        cmocka_unit_test_setup_teardown(test_link_kept, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mode_kept, setup, teardown),
        cmocka_unit_test_setup_teardown(test_folder_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_missing_folder, setup, teardown),
        cmocka_unit_test_setup_teardown(test_output_is_folder, setup, teardown),
        cmocka_unit_test_setup_teardown(test_name_too_long, setup, teardown),
        cmocka_unit_test_setup_teardown(test_output_is_the_task, setup, teardown),
        cmocka_unit_test_setup_teardown(test_closed_stdout, setup, teardown),
        cmocka_unit_test_setup_teardown(test_full_stdout, setup, teardown),
        cmocka_unit_test_setup_teardown(test_report_fails_as_a_unit, setup, teardown),
    };
    return cmocka_run_group_tests_name("outputs", tests, NULL, NULL);
}
