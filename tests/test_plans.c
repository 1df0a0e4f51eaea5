/* Planning end to end with the real plugins: the GA solves the ladder for
 * seeds 1..5 and each plan re-checks when replayed; a run is a function of
 * its seed whatever --jobs is; the complete search's ladder plan is no longer
 * than the GA's; the default command solves the modified ladder; SIGINT
 * leaves a valid plan file; replays refuse plans that do not fit the task;
 * learned macros feed a later run, whose plan file has every macro whole.
 * Exit statuses are checked against the plan file each run wrote. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support/plan_check.h"
#include "support/run.h"

#define PLANS "tests/fixtures/plans/"

static am_test_result r;

#define RUN(...) am_test_amplan_run((const char *const[]){__VA_ARGS__, NULL}, &r)

static char *slurp(const char *path)
{
    char *text = am_test_slurp(path);
    assert_non_null(text);
    return text;
}

/* The number after "key: " in the file's result line. */
static long result_field(const char *text, const char *key)
{
    const char *res = strstr(text, "\nresult: {");
    assert_non_null(res);
    char pat[64];
    snprintf(pat, sizeof pat, "%s: ", key);
    const char *at = strstr(res, pat);
    assert_non_null(at);
    return strtol(at + strlen(pat), NULL, 10);
}

/* The run's exit status agrees with the plan file it wrote. */
static void exit_agrees(int st, const char *path)
{
    int want = am_test_plan_exit(path);
    assert_true(want >= 0);
    if (st != want)
        fail_msg("exit status %d, but %s says the plan %s the goal", st, path,
                 want ? "does not reach" : "reaches");
}

/* Seeds 1..5 on the ladder: each reaches the goal, and replaying the plan
 * file on the task re-checks every step and reaches it again. */
static void test_ladder_seeds_and_replay(void **state)
{
    (void)state;
    char out[256], trace[256];
    am_test_tmp_path(out, sizeof out, "ladder.plan.yaml");
    am_test_tmp_path(trace, sizeof trace, "ladder.replay.yaml");
    char learned_lib[256];
    am_test_tmp_path(learned_lib, sizeof learned_lib, "macros.yaml");
    unlink(learned_lib);
    long shortest_ga = -1;
    for (int seed = 1; seed <= 5; seed++) {
        char s[16];
        snprintf(s, sizeof s, "%d", seed);
        /* Seed 2 also learns macros. */
        int st = seed == 2 ? RUN("-t", "tasks/ladder.yaml", "--seed", s, "--out", out, "--quiet",
                                 "--learn", learned_lib)
                           : RUN("-t", "tasks/ladder.yaml", "--seed", s, "--out", out, "--quiet");
        if (st != 0)
            print_error("seed %d:\n%s\n%s\n", seed, r.out, r.err);
        assert_int_equal(st, 0);
        assert_non_null(strstr(r.out, "plan reaches the goal"));
        char *text = slurp(out);
        assert_non_null(strstr(text, "format: amplan-plan/1\n"));
        assert_non_null(strstr(text, "result: {reached: true, failed_step: ~, failure: ~"));
        long length = result_field(text, "length");
        free(text);
        if (shortest_ga < 0 || length < shortest_ga)
            shortest_ga = length;
        if (seed == 2)
            assert_non_null(strstr(r.out, "appended to"));
        assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--replay", out, "--out", trace), 0);
        assert_non_null(strstr(r.out, "plan reaches the goal"));
        text = slurp(trace);
        assert_int_equal(result_field(text, "length"), length);
        free(text);
        /* Whatever plan the GA finds: its joints stay within the model's
         * ranges, its modules are its trace's steps, the replay agrees. */
        am_test_plan_facts pf, rf;
        am_test_plan_facts_of(out, 0, &pf);
        am_test_plan_facts_of(trace, 0, &rf);
        assert_true(pf.reached && rf.reached);
        assert_int_equal(pf.outside_limits, 0);
        assert_int_equal(pf.modules, (size_t)length);
        assert_int_equal(pf.steps, (size_t)length);
        assert_int_equal(rf.states, pf.states);
        assert_true(rf.peak_torque == pf.peak_torque);
        print_message("ladder seed %d: %ld modules\n", seed, length);
    }
    unlink(out);
    unlink(trace);
    unlink(learned_lib);

    /* The complete search certifies the GA's results: its plan is no
     * longer than the shortest of theirs. */
    char b[256];
    am_test_tmp_path(b, sizeof b, "bfs.plan.yaml");
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--planner", "bfs", "--out", b, "--quiet"),
                     0);
    char *tb = slurp(b);
    long lb = result_field(tb, "length");
    print_message("ladder: bfs %ld modules, the GA's shortest (seeds 1..5) %ld\n", lb,
                  shortest_ga);
    assert_true(lb > 0 && lb <= shortest_ga);
    am_test_plan_facts bf;
    am_test_plan_facts_of(b, 0, &bf);
    assert_true(bf.reached);
    assert_int_equal(bf.repeated, 0); /* a shortest plan never comes back to a state */
    assert_int_equal(bf.outside_limits, 0);
    assert_non_null(strstr(r.out, "planner: a shortest plan: 41 modules; "));
    assert_non_null(strstr(tb, "planner: {name: \"bfs\""));
    free(tb);
    unlink(b);
}

/* The same seed gives the same plan file whatever --jobs is, and twice. */
static void test_same_seed_any_jobs(void **state)
{
    (void)state;
    char a[256], b[256], c[256];
    am_test_tmp_path(a, sizeof a, "j1.plan.yaml");
    am_test_tmp_path(b, sizeof b, "j2.plan.yaml");
    am_test_tmp_path(c, sizeof c, "j1b.plan.yaml");
    /* A short budget keeps it quick; the files need not reach the goal. */
    const char *budget = "ga.generations=150";
    int sa = RUN("-t", "tasks/ladder.yaml", "--seed", "7", "--jobs", "1", "--out", a, "--quiet",
                 "--param", budget);
    int sb = RUN("-t", "tasks/ladder.yaml", "--seed", "7", "--jobs", "2", "--out", b, "--quiet",
                 "--param", budget);
    int sc = RUN("-t", "tasks/ladder.yaml", "--seed", "7", "--jobs", "1", "--out", c, "--quiet",
                 "--param", budget);
    exit_agrees(sa, a);
    assert_int_equal(sb, sa);
    assert_int_equal(sc, sa);
    char *ta = am_test_plan_body(a), *tb = am_test_plan_body(b), *tc = am_test_plan_body(c);
    assert_non_null(ta);
    assert_non_null(tb);
    assert_non_null(tc);
    assert_string_equal(ta, tb);
    assert_string_equal(ta, tc);
    free(ta), free(tb), free(tc);
    unlink(a), unlink(b), unlink(c);
}

/* The mission's command: the default plan file reaches the goal. Its
 * per-generation fitness (paper finding 5, Figure 9): the best never falls,
 * and the largest rise is the generation that first reaches the goal. */
static void test_modified_ladder_default_command(void **state)
{
    (void)state;
    char path[256], csv[256];
    am_test_tmp_path(path, sizeof path, "modified_ladder.plan.yaml");
    am_test_tmp_path(csv, sizeof csv, "modified_ladder.csv");
    int st = RUN("-r", "libra", "-t", "tasks/modified_ladder.yaml", "--quiet", "--out", path,
                 "--progress-csv", csv);
    if (st != 0)
        print_error("%s\n%s\n", r.out, r.err);
    assert_int_equal(st, 0);
    char *text = slurp(path);
    assert_non_null(strstr(text, "result: {reached: true"));
    assert_non_null(strstr(text, "task: \"modified_ladder\""));
    long goal_gen = result_field(text, "goal_generation");
    free(text);
    assert_int_equal(RUN("-t", "tasks/modified_ladder.yaml", "--replay", path, "--out", path), 0);

    char *rows = slurp(csv);
    assert_non_null(strstr(rows, "generation,evaluations,best,mean,worst,best_length,best_reached,elapsed_s\n"));
    double prev = -1e300, jump = 0;
    long jump_gen = -1, last_gen = 0;
    for (char *line = strchr(rows, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
        long gen;
        double best, mean, worst;
        assert_int_equal(sscanf(line, "%ld,%*[^,],%lf,%lf,%lf", &gen, &best, &mean, &worst), 4);
        assert_true(gen > last_gen);
        assert_true(best >= prev);
        assert_true(best >= mean && mean >= worst);
        if (prev > -1e300 && best - prev > jump) {
            jump = best - prev;
            jump_gen = gen;
        }
        prev = best;
        last_gen = gen;
    }
    print_message("modified ladder: largest jump +%.1f at generation %ld, goal at %ld\n", jump,
                  jump_gen, goal_gen);
    assert_int_equal(jump_gen, goal_gen);
    free(rows);
    unlink(path);
    unlink(csv);
}

/* Without --out the plan file goes to <task>.plan.yaml in the current folder
 * and the run says so. (A task that fails fast keeps this test quick.) */
static void test_default_plan_file(void **state)
{
    (void)state;
    unlink(AM_SRC_DIR "/ladder12.plan.yaml");
    /* The fixture is the first reconstruction's 12-in ladder. */
    assert_int_equal(RUN("-t", "tests/fixtures/tasks/libra_ladder12.yaml", "--param",
                         "libra.model=reconstruction", "--planner", "bfs", "--quiet"),
                     1);
    assert_non_null(strstr(r.out, "plan file: ladder12.plan.yaml\n"));
    assert_non_null(strstr(r.out, "planner: no plan: 975 states explored, none reaches the goal"));
    char *text = slurp(AM_SRC_DIR "/ladder12.plan.yaml");
    assert_non_null(strstr(text, "result: {reached: false"));
    free(text);
    /* Whatever the count: bfs without a plan writes the empty one. */
    am_test_plan_facts pf;
    am_test_plan_facts_of(AM_SRC_DIR "/ladder12.plan.yaml", 0, &pf);
    assert_false(pf.reached);
    assert_int_equal(pf.modules, 0);
    assert_int_equal(pf.steps, 0);
    unlink(AM_SRC_DIR "/ladder12.plan.yaml");
}

/* A start that already reaches the goal needs no search: the empty plan. */
static void test_start_at_goal(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "at_goal.plan.yaml");
    assert_int_equal(RUN("-t", "tests/fixtures/tasks/libra_at_goal.yaml", "--out", out,
                         "--quiet"),
                     0);
    assert_non_null(strstr(r.out, "the start state already reaches the goal"));
    char *text = slurp(out);
    assert_non_null(strstr(text, "result: {reached: true"));
    assert_int_equal(result_field(text, "length"), 0);
    assert_non_null(strstr(text, "\nmodules: []\n"));
    free(text);
    unlink(out);
}

/* SIGINT while searching: the run stops, writes its best plan so far as a
 * valid plan file, and says it was interrupted. The signal is sent once the
 * run has printed that the search starts (no sleeping). */
static void test_sigint_leaves_a_plan_file(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "int.plan.yaml");
    int po[2];
    assert_int_equal(pipe(po), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        dup2(po[1], 1);
        close(po[0]), close(po[1]);
        int devnull = open("/dev/null", O_WRONLY);
        dup2(devnull, 2);
        if (chdir(AM_SRC_DIR) != 0)
            _exit(126);
        execl(am_test_amplan(), am_test_amplan(), "-t", "tasks/modified_ladder.yaml", "--out",
              out, "--quiet", "--param", "ga.generations=1000000000", (char *)NULL);
        _exit(127);
    }
    close(po[1]);
    static char buf[65536];
    size_t used = 0;
    int sent = 0;
    for (;;) {
        ssize_t n = read(po[0], buf + used, sizeof buf - 1 - used);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        used += (size_t)n;
        buf[used] = '\0';
        if (!sent && strstr(buf, "evaluation thread")) {
            kill(pid, SIGINT);
            sent = 1;
        }
    }
    close(po[0]);
    int ws;
    while (waitpid(pid, &ws, 0) < 0)
        assert_int_equal(errno, EINTR);
    assert_true(sent);
    assert_true(WIFEXITED(ws));
    assert_int_equal(WEXITSTATUS(ws), 130); /* 128 + SIGINT: stopped, the plan written */
    assert_non_null(strstr(buf, "interrupted"));
    char *text = slurp(out);
    assert_non_null(strstr(text, "format: amplan-plan/1\n"));
    assert_non_null(strstr(text, "outcome: \"stopped"));
    assert_non_null(strstr(text, "\nrun: {"));
    free(text);
    /* The file reads back: the replay re-checks the same modules, and its
     * exit status says what its trace file does. */
    text = slurp(out);
    const char *mods = strstr(text, "\nmodules: [");
    assert_non_null(mods);
    char *want = strndup(mods, strcspn(mods + 1, "\n") + 1);
    free(text);
    char again[256];
    am_test_tmp_path(again, sizeof again, "int.replay.yaml");
    int st = RUN("-t", "tasks/modified_ladder.yaml", "--replay", out, "--out", again);
    exit_agrees(st, again);
    text = slurp(again);
    assert_non_null(strstr(text, want));
    free(text);
    free(want);
    unlink(again);
    unlink(out);
}

/* Plans that do not fit the task are refused at their line, with exit 2. */
static void test_replay_refusals(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--replay", PLANS "unknown_module.plan.yaml"),
                     2);
    assert_string_equal(r.err, "amplan: " PLANS "unknown_module.plan.yaml:4:25: module '477' is "
                               "not in the inventory of task 'ladder' (robot libra; see "
                               "--list-modules)\n");
    assert_int_equal(RUN("-t", "tests/fixtures/tasks/libra_no_rotation.yaml", "--replay",
                         PLANS "rotates.plan.yaml"),
                     2);
    assert_string_equal(r.err, "amplan: " PLANS "rotates.plan.yaml:4:11: module '005' is "
                               "excluded by the task (tests/fixtures/tasks/"
                               "libra_no_rotation.yaml:34)\n");
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--replay", PLANS "other_robot.plan.yaml"), 2);
    assert_string_equal(r.err, "amplan: " PLANS "other_robot.plan.yaml:2:8: the plan is for robot "
                               "'toy', this run's robot is 'libra'\n");
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--replay", "tasks/ladder.yaml"), 2);
    assert_non_null(strstr(r.err, "not a plan file: expected 'format: amplan-plan/1'"));
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--dynamic"), 2);
    assert_string_equal(r.err, "amplan: --dynamic needs --replay PLAN\n");
}

/* A plan that fails is replayed to its failing step, which it names, exit 1. */
static void test_replay_failing_plan(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "fail.replay.yaml");
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--replay", PLANS "release_all.plan.yaml",
                         "--out", out),
                     1);
    assert_non_null(strstr(r.out, "step 2 (200) fails: only 1 leg on pegs; at least two must "
                                  "hold the robot"));
    char *text = slurp(out);
    assert_non_null(strstr(text, "result: {reached: false, failed_step: 2, failure: \"only 1 "
                                 "leg on pegs"));
    free(text);
    /* The reason agrees with the trace: the failing step is the last, a
     * release, from a state where two legs hold pegs. */
    am_test_plan_facts pf;
    am_test_plan_facts_of(out, 0, &pf);
    assert_int_equal(pf.failed_step, (long)pf.steps);
    assert_int_equal(pf.held_last, 2);
    assert_non_null(strstr(pf.failure, "only 1 leg on pegs"));
    unlink(out);
}

/* The quoted ids of a flow sequence ["a", "b"] starting at seq, into ids
 * (at most cap of 8 bytes each); returns how many. */
static size_t quoted_ids(const char *seq, char ids[][8], size_t cap)
{
    size_t n = 0;
    const char *end = strchr(seq, ']');
    assert_non_null(end);
    for (const char *q = strchr(seq, '"'); q && q < end && n < cap; q = strchr(q + 1, '"')) {
        const char *close = strchr(q + 1, '"');
        assert_non_null(close);
        snprintf(ids[n++], sizeof ids[0], "%.*s", (int)(close - q - 1), q + 1);
        q = close;
    }
    return n;
}

#define MAX_MACROS 16
#define MAX_MACRO_LEN 64
typedef struct library {
    size_t n;
    char id[MAX_MACROS][8];
    size_t len[MAX_MACROS];
    char module[MAX_MACROS][MAX_MACRO_LEN][8];
} library;

static void read_library(const char *path, library *lib)
{
    char *text = slurp(path);
    assert_non_null(strstr(text, "format: amplan-modules/1\n"));
    memset(lib, 0, sizeof *lib);
    for (const char *at = strstr(text, "\n- id: \""); at && lib->n < MAX_MACROS;
         at = strstr(at + 1, "\n- id: \"")) {
        const char *id = at + strlen("\n- id: \"");
        snprintf(lib->id[lib->n], sizeof lib->id[0], "%.*s", (int)strcspn(id, "\""), id);
        const char *mods = strstr(id, "\n  modules: [");
        assert_non_null(mods);
        lib->len[lib->n] = quoted_ids(mods, lib->module[lib->n], MAX_MACRO_LEN);
        lib->n++;
    }
    free(text);
}

/* Every step the plan file marks as coming from a macro belongs to a whole
 * run of that macro's modules, in order (only the plan's last run may stop
 * short, where it fails or reaches the goal). Returns the steps marked. */
static size_t macro_steps_whole(const char *path, const library *lib)
{
    char *text = slurp(path);
    size_t marked = 0, n_steps = 0;
    const char *cur = NULL; /* the macro of the run in progress */
    size_t cur_len = 0, pos = 0;
    size_t cur_i = 0;
    for (const char *at = strstr(text, "\n- step: "); at; at = strstr(at + 1, "\n- step: ")) {
        n_steps++;
        const char *next = strstr(at + 1, "\n- step: ");
        const char *mod = strstr(at, "\n  module: ");
        assert_non_null(mod);
        mod += strlen("\n  module: ");
        char id[8] = "";
        if (*mod == '"')
            snprintf(id, sizeof id, "%.*s", (int)strcspn(mod + 1, "\""), mod + 1);
        const char *mac = strstr(at, "\n  macro: \"");
        if (mac && next && mac > next)
            mac = NULL;
        if (!mac) {
            if (cur && pos != cur_len)
                fail_msg("%s: macro %s stops after %zu of its %zu modules", path, cur, pos,
                         cur_len);
            cur = NULL;
            continue;
        }
        mac += strlen("\n  macro: \"");
        char mid[8];
        snprintf(mid, sizeof mid, "%.*s", (int)strcspn(mac, "\""), mac);
        if (!cur || pos == cur_len || strcmp(mid, lib->id[cur_i]) != 0) {
            if (cur && pos != cur_len)
                fail_msg("%s: macro %s stops after %zu of its %zu modules", path, cur, pos,
                         cur_len);
            size_t i = 0;
            while (i < lib->n && strcmp(lib->id[i], mid) != 0)
                i++;
            if (i == lib->n)
                fail_msg("%s: a step marked with macro %s, which the library lacks", path, mid);
            cur_i = i;
            cur = lib->id[i];
            cur_len = lib->len[i];
            pos = 0;
        }
        if (strcmp(id, lib->module[cur_i][pos]) != 0)
            fail_msg("%s: step %zu is module %s, but macro %s's module %zu is %s", path,
                     n_steps - 1, id, cur, pos + 1, lib->module[cur_i][pos]);
        pos++;
        marked++;
    }
    free(text);
    return marked; /* a run cut short at the plan's end is allowed */
}

/* --learn writes a library that --modules then adds to the inventory; the
 * run's plan file expands every macro step it took into all of the macro's
 * modules. The library comes from the complete search (quick, and the same
 * whatever the GA does). */
static void test_learn_then_use(void **state)
{
    (void)state;
    char out[256], lib_path[256], learned[256];
    am_test_tmp_path(out, sizeof out, "learn.plan.yaml");
    am_test_tmp_path(lib_path, sizeof lib_path, "learn.lib.yaml");
    am_test_tmp_path(learned, sizeof learned, "learn.bfs.plan.yaml");
    unlink(lib_path);
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--planner", "bfs", "--quiet", "--out",
                         learned, "--learn", lib_path),
                     0);
    assert_non_null(strstr(r.out, "appended to"));
    library lib;
    read_library(lib_path, &lib);
    assert_true(lib.n >= 1);
    assert_string_equal(lib.id[0], "M1");
    for (size_t i = 0; i < lib.n; i++)
        assert_true(lib.len[i] >= 2);

    int st = RUN("-t", "tasks/ladder.yaml", "--seed", "2", "--out", out, "--quiet", "--modules",
                 lib_path, "--param", "ga.generations=100");
    exit_agrees(st, out);
    assert_non_null(strstr(r.out, "macro modules: "));
    size_t marked = macro_steps_whole(out, &lib);
    print_message("%zu macros learned; the GA's plan takes %zu steps from them, each macro "
                  "whole\n",
                  lib.n, marked);
    /* The complete search with the same library takes macros by their own
     * count, so more than one of them whatever the GA does (the GA's plan
     * may take only M1): every marked run is its macro's, by name. */
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--planner", "bfs", "--quiet", "--out", out,
                         "--modules", lib_path),
                     0);
    size_t bfs_marked = macro_steps_whole(out, &lib);
    char *text = am_test_slurp(out);
    assert_non_null(text);
    assert_non_null(strstr(text, "macro: \"M1\""));
    assert_non_null(strstr(text, "macro: \"M2\""));
    free(text);
    assert_true(bfs_marked > 0);
    unlink(out);
    unlink(learned);
    unlink(lib_path);
}

/* A run that learns nothing writes an empty library that reads back (it
 * once wrote `modules:` alone, a null that --modules refused). */
static void test_learn_nothing_reads_back(void **state)
{
    (void)state;
    char out[256], lib[256];
    am_test_tmp_path(out, sizeof out, "nothing.plan.yaml");
    am_test_tmp_path(lib, sizeof lib, "nothing.lib.yaml");
    unlink(lib);
    int st = RUN("-t", "tasks/ladder.yaml", "--seed", "6", "--out", out, "--quiet", "--learn", lib,
                 "--param", "ga.generations=6", "--param", "ga.population=12");
    assert_int_equal(st, 1);
    assert_non_null(strstr(r.out, "learned: 0 macro modules appended"));
    char *text = slurp(lib);
    assert_non_null(strstr(text, "\nmodules: []\n"));
    free(text);
    st = RUN("-t", "tasks/ladder.yaml", "--seed", "6", "--out", out, "--quiet", "--modules", lib,
             "--learn", lib, "--param", "ga.generations=6", "--param", "ga.population=12");
    assert_int_equal(st, 1);
    unlink(out);
    unlink(lib);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_replay_refusals),
        cmocka_unit_test(test_replay_failing_plan),
        cmocka_unit_test(test_default_plan_file),
        cmocka_unit_test(test_start_at_goal),
        cmocka_unit_test(test_sigint_leaves_a_plan_file),
        cmocka_unit_test(test_ladder_seeds_and_replay),
        cmocka_unit_test(test_same_seed_any_jobs),
        cmocka_unit_test(test_modified_ladder_default_command),
        cmocka_unit_test(test_learn_then_use),
        cmocka_unit_test(test_learn_nothing_reads_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
