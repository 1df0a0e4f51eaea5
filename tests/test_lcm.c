/* Plan progress over LCM: a short run publishing to a file:// log is read
 * back with LCM's own log reader and every message decoded and checked
 * against what the run printed and wrote (generations increase, the best
 * fitness never falls, the last plan equals the plan file, the summaries
 * say what stdout says); the rate limit holds; --replay publishes each
 * state in order; a URL LCM cannot use costs one warning and changes
 * nothing else; in process over memq://, the broadcaster publishes a plan
 * only when the best improves and holds back progress beyond the rate, and
 * the astar planner's anytime plans arrive in order, each shorter. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "amplan_plan_t.h"
#include "amplan_progress_t.h"
#include "amplan_state_t.h"
#include "amplan_summary_t.h"
#include "broadcast.h"
#include "search.h"
#include "support/open_session.h"
#include "support/run.h"

static am_test_result r;

#define RUN(...) am_test_amplan_run((const char *const[]){__VA_ARGS__, NULL}, &r)

static char *slurp(const char *path)
{
    char *text = am_test_slurp(path);
    assert_non_null(text);
    return text;
}

/* The plan file's `modules: ["005", ...]` as ids, into ids[cap][16]. */
static size_t plan_file_modules(const char *text, char ids[][AM_MODULE_ID_MAX], size_t cap)
{
    const char *p = strstr(text, "\nmodules: [");
    assert_non_null(p);
    p += strlen("\nmodules: [");
    size_t n = 0;
    while (*p && *p != ']') {
        const char *q = strchr(p, '"');
        assert_non_null(q);
        const char *e = strchr(q + 1, '"');
        assert_non_null(e);
        assert_true(n < cap && (size_t)(e - q - 1) < AM_MODULE_ID_MAX);
        memcpy(ids[n], q + 1, (size_t)(e - q - 1));
        ids[n][e - q - 1] = '\0';
        n++;
        p = e + 1;
        while (*p == ',' || *p == ' ')
            p++;
    }
    return n;
}

/* The number after `key` on the first line of text holding it. */
static double printed(const char *text, const char *key)
{
    const char *at = strstr(text, key);
    if (!at)
        print_error("stdout has no '%s'\n", key);
    assert_non_null(at);
    return strtod(at + strlen(key), NULL);
}

/* Every message of a log, decoded; counts and the last of each kind. */
typedef struct log_read {
    size_t n_events, n_progress, n_plan, n_state, n_summary;
    size_t first_progress, last_progress, summary_start_at, summary_end_at;
    int64_t run_id;
    amplan_progress_t last_prog;
    amplan_plan_t *last_plan;   /* copy */
    size_t n_plan_state;        /* PLAN_STATE messages */
    size_t plan_states_seen;    /* of the last plan_t, so far */
    amplan_summary_t *start, *end; /* copies */
    amplan_state_t *states[512]; /* copies, in order */
    double min_gap;              /* smallest elapsed_s between published progress, but the last */
    /* plan_t messages whose fitness did not beat the one before, and
     * whether the last of them was the log's last plan_t: the plan file's
     * plan, sent at the end when the simplifier changed the planner's (its
     * fitness may be lower: a shorter plan's stability term can be worse) */
    size_t n_not_better, not_better_at;
} log_read;

static void same_run(log_read *lr, int64_t run_id)
{
    if (lr->n_events == 1)
        lr->run_id = run_id;
    assert_true(run_id == lr->run_id);
}

/* planner: the run's; a GA's best only improves, so its checks are stricter. */
static void read_log(const char *path, const char *planner, log_read *lr)
{
    const int ga = strcmp(planner, "ga") == 0;
    memset(lr, 0, sizeof *lr);
    lr->min_gap = INFINITY;
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    assert_non_null(log);
    lcm_eventlog_event_t *ev;
    int64_t last_gen = -1;
    double last_best = -INFINITY, last_plan_fitness = -INFINITY, prev_elapsed = -1, gap = INFINITY;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        size_t at = lr->n_events++;
        if (strcmp(ev->channel, "AMPLAN_PROGRESS") == 0) {
            amplan_progress_t m;
            assert_true(amplan_progress_t_decode(ev->data, 0, ev->datalen, &m) == ev->datalen);
            same_run(lr, m.run_id);
            assert_string_equal(m.robot, "libra");
            assert_string_equal(m.task, "ladder");
            assert_string_equal(m.planner, planner);
            assert_true(m.generation > last_gen);          /* generations (depths) increase */
            if (ga) {
                assert_true(m.best_fitness >= last_best);  /* the best never falls */
                assert_true(m.worst_fitness <= m.mean_fitness + 1e-9);
                assert_true(m.mean_fitness <= m.best_fitness + 1e-9);
                assert_true(m.best_length > 0 && m.evaluations > 0);
            }
            if (prev_elapsed >= 0) {
                /* Gaps between published messages; the last one (flushed
                 * at the end) is exempt, so keep one gap in hand. */
                if (gap < lr->min_gap)
                    lr->min_gap = gap;
                gap = m.elapsed_s - prev_elapsed;
            }
            prev_elapsed = m.elapsed_s;
            last_gen = m.generation;
            last_best = m.best_fitness;
            if (!lr->n_progress++)
                lr->first_progress = at;
            lr->last_progress = at;
            amplan_progress_t_decode_cleanup(&lr->last_prog);
            lr->last_prog = m;
        } else if (strcmp(ev->channel, "AMPLAN_PLAN") == 0) {
            amplan_plan_t m;
            assert_true(amplan_plan_t_decode(ev->data, 0, ev->datalen, &m) == ev->datalen);
            same_run(lr, m.run_id);
            if (ga && !(m.fitness > last_plan_fitness)) { /* a GA's best changes when it improves */
                lr->n_not_better++;
                lr->not_better_at = lr->n_plan;
            }
            last_plan_fitness = m.fitness;
            /* The start, then one state per feasible module. */
            int feasible = 0;
            for (int32_t i = 0; i < m.n_modules; i++)
                feasible += m.ok[i] != 0;
            assert_int_equal(m.n_states, feasible + 1);
            assert_int_equal(m.failed, m.n_modules > 0 && !m.ok[m.n_modules - 1]);
            /* The previous plan's states all came before this plan. */
            if (lr->last_plan)
                assert_int_equal(lr->plan_states_seen, lr->last_plan->n_states);
            lr->plan_states_seen = 0;
            lr->n_plan++;
            if (lr->last_plan)
                amplan_plan_t_destroy(lr->last_plan);
            lr->last_plan = amplan_plan_t_copy(&m);
            amplan_plan_t_decode_cleanup(&m);
        } else if (strcmp(ev->channel, "AMPLAN_SUMMARY") == 0) {
            amplan_summary_t m;
            assert_true(amplan_summary_t_decode(ev->data, 0, ev->datalen, &m) == ev->datalen);
            same_run(lr, m.run_id);
            if (strcmp(m.phase, "start") == 0) {
                assert_null(lr->start);
                lr->start = amplan_summary_t_copy(&m);
                lr->summary_start_at = at;
            } else {
                assert_string_equal(m.phase, "end");
                assert_null(lr->end);
                lr->end = amplan_summary_t_copy(&m);
                lr->summary_end_at = at;
            }
            lr->n_summary++;
            amplan_summary_t_decode_cleanup(&m);
        } else if (strcmp(ev->channel, "AMPLAN_PLAN_STATE") == 0) {
            /* The states of the last plan_t, in order, matching its figures. */
            amplan_state_t m;
            assert_true(amplan_state_t_decode(ev->data, 0, ev->datalen, &m) == ev->datalen);
            same_run(lr, m.run_id);
            const amplan_plan_t *p = lr->last_plan;
            assert_non_null(p);
            assert_true(m.generation == p->generation);
            assert_int_equal(m.index, (int32_t)lr->plan_states_seen);
            assert_int_equal(m.n_states, p->n_states);
            assert_true(m.body_x == p->body_x[m.index] && m.body_y == p->body_y[m.index]);
            assert_true(m.body_theta == p->body_theta[m.index]);
            assert_true(m.peak_torque == p->state_peak_torque[m.index]);
            assert_int_equal(m.n_limbs, 3);
            assert_string_equal(m.module, m.index ? p->module[m.index - 1] : "");
            lr->plan_states_seen++;
            lr->n_plan_state++;
            amplan_state_t_decode_cleanup(&m);
        } else if (strcmp(ev->channel, "AMPLAN_STATE") == 0) {
            amplan_state_t m;
            assert_true(amplan_state_t_decode(ev->data, 0, ev->datalen, &m) == ev->datalen);
            same_run(lr, m.run_id);
            assert_true(lr->n_state < 512);
            lr->states[lr->n_state++] = amplan_state_t_copy(&m);
            amplan_state_t_decode_cleanup(&m);
        } else {
            print_error("unexpected channel %s\n", ev->channel);
            fail();
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    /* A GA's plans improve, but for the plan file's plan at the very end. */
    assert_true(lr->n_not_better == 0 ||
                (lr->n_not_better == 1 && lr->not_better_at + 1 == lr->n_plan));
}

static void log_free(log_read *lr)
{
    amplan_progress_t_decode_cleanup(&lr->last_prog);
    if (lr->last_plan)
        amplan_plan_t_destroy(lr->last_plan);
    if (lr->start)
        amplan_summary_t_destroy(lr->start);
    if (lr->end)
        amplan_summary_t_destroy(lr->end);
    for (size_t i = 0; i < lr->n_state; i++)
        amplan_state_t_destroy(lr->states[i]);
}

/* The log's last plan_t lists the modules of the plan file text plan; returns
 * how many. */
static size_t last_plan_is_file(const log_read *lr, const char *plan)
{
    static char ids[4096][AM_MODULE_ID_MAX];
    size_t n = plan_file_modules(plan, ids, 4096);
    assert_non_null(lr->last_plan);
    assert_int_equal(lr->last_plan->n_modules, (int32_t)n);
    for (size_t i = 0; i < n; i++)
        assert_string_equal(lr->last_plan->module[i], ids[i]);
    return n;
}

/* What the run printed about the inventory and filters equals summary_t "start". */
static void check_start_summary(const amplan_summary_t *s, const char *out)
{
    assert_int_equal(s->n_inventory, (int32_t)printed(out, "inventory: "));
    assert_int_equal(s->seed, (int64_t)printed(out, ", seed "));
    assert_string_equal(s->robot, "libra");
    assert_string_equal(s->task, "ladder");
    assert_string_equal(s->planner, "ga");
    assert_string_equal(s->fitness_plugin, "weighted");
    assert_true(s->n_task_filters >= 1);
    for (int32_t i = 0; i < s->n_task_filters; i++) {
        char line[128];
        snprintf(line, sizeof line, "  task filter %-10s removes %3d, leaves %d\n",
                 s->task_filter[i], s->removed[i], s->left[i]);
        if (!strstr(out, line))
            print_error("stdout lacks: %s", line);
        assert_non_null(strstr(out, line));
    }
    char line[256] = "  configuration filters (per state):";
    for (int32_t i = 0; i < s->n_config_filters; i++) {
        strcat(line, " ");
        strcat(line, s->config_filter[i]);
    }
    strcat(line, s->n_config_filters ? "\n" : " none\n");
    assert_non_null(strstr(out, line));
}

/* The result printed (and in the plan file) equals summary_t "end". */
static void check_end_summary(const amplan_summary_t *s, const char *out, const char *plan)
{
    assert_int_equal(s->evaluations, (int64_t)printed(out, "\nsearch: "));
    assert_int_equal(s->generations, (int64_t)printed(out, " evaluations, "));
    char buf[128];
    snprintf(buf, sizeof buf, "fitness: %.6g\n", s->fitness);
    assert_non_null(strstr(out, buf));
    snprintf(buf, sizeof buf, "(%.3f N*m); power", s->peak_torque);
    assert_non_null(strstr(strstr(out, "peak joint torque: "), buf));
    snprintf(buf, sizeof buf, "power: %.2f W*step", s->power);
    assert_non_null(strstr(out, buf));
    snprintf(buf, sizeof buf, "%s: %d module%s", s->reached ? "plan reaches the goal"
                                                            : "plan does not reach the goal",
             s->length, s->length == 1 ? "" : "s");
    assert_non_null(strstr(out, buf));
    if (s->failed_step) {
        snprintf(buf, sizeof buf, "; step %d (", s->failed_step);
        assert_non_null(strstr(out, buf));
    }
    snprintf(buf, sizeof buf, "length: %d, ", s->length);
    assert_non_null(strstr(plan, buf));
}

static void test_file_log_matches_the_run(void **state)
{
    (void)state;
    char log[256], url[300], planf[256];
    am_test_tmp_path(log, sizeof log, "run.log");
    am_test_tmp_path(planf, sizeof planf, "run.plan.yaml");
    snprintf(url, sizeof url, "file://%s?mode=w", log);
    int st = RUN("-t", "tasks/ladder.yaml", "--param", "ga.generations=20", "--seed", "1",
                 "--jobs", "2", "--quiet", "--out", planf, "--lcm-url", url, "--lcm-rate", "0");
    assert_true(st == 0 || st == 1);
    assert_null(strstr(r.err, "warning"));

    log_read lr;
    read_log(log, "ga", &lr);
    /* Summaries bracket the run; with no rate limit every report is sent. */
    assert_int_equal(lr.n_summary, 2);
    assert_non_null(lr.start);
    assert_non_null(lr.end);
    assert_int_equal(lr.summary_start_at, 0);
    assert_int_equal(lr.summary_end_at, lr.n_events - 1);
    assert_true(lr.n_progress >= 20);
    assert_true(lr.first_progress > lr.summary_start_at);
    assert_int_equal(lr.last_prog.generation, (int64_t)printed(r.out, " evaluations, "));
    assert_true(lr.last_prog.evaluations <= lr.end->evaluations);
    assert_true(lr.n_plan >= 1);
    assert_int_equal(lr.n_state, 0);
    /* Every plan's states followed it on PLAN_STATE, the last one's too. */
    assert_true(lr.n_plan_state >= lr.n_plan);
    assert_int_equal(lr.plan_states_seen, lr.last_plan->n_states);

    /* The last plan message is the plan file's plan. */
    char *plan = slurp(planf);
    last_plan_is_file(&lr, plan);
    assert_true(fabs(lr.last_plan->fitness - lr.end->fitness) <= 1e-12 * fabs(lr.end->fitness));
    /* The plan file prints 9 significant digits. */
    assert_true(fabs(lr.last_plan->fitness - printed(strstr(plan, "\nresult: {"), ", fitness: ")) <=
                1e-7 * fabs(lr.end->fitness));
    assert_int_equal(lr.last_plan->reached, lr.end->reached);
    assert_true(lr.last_plan->peak_torque == lr.end->peak_torque);
    /* The last progress carries the last plan's fitness, unless the
     * simplifier changed the planner's plan after it (the plan file's plan
     * then went out at the end). */
    assert_true(lr.last_prog.best_fitness == lr.last_plan->fitness ||
                lr.end->raw_length != lr.end->length);

    check_start_summary(lr.start, r.out);
    check_end_summary(lr.end, r.out, plan);
    free(plan);
    log_free(&lr);
    unlink(log);
    unlink(planf);
}

/* --lcm-rate 20: published progress messages are 1/20 s apart by the
 * run's own clock, the held-back last report still arrives. */
static void test_rate_limits_progress(void **state)
{
    (void)state;
    char log[256], url[300], planf[256];
    am_test_tmp_path(log, sizeof log, "rate.log");
    am_test_tmp_path(planf, sizeof planf, "rate.plan.yaml");
    snprintf(url, sizeof url, "file://%s?mode=w", log);
    int st = RUN("-t", "tasks/ladder.yaml", "--param", "ga.generations=30", "--seed", "2",
                 "--quiet", "--out", planf, "--lcm-url", url, "--lcm-rate", "20");
    assert_true(st == 0 || st == 1);
    log_read lr;
    read_log(log, "ga", &lr);
    print_message("rate 20 Hz: %zu progress messages over %.2f s, smallest gap %.3f s\n",
                  lr.n_progress, lr.last_prog.elapsed_s, lr.min_gap);
    assert_true(lr.n_progress >= 2);
    assert_true(lr.min_gap >= 1.0 / 20 - 1e-9);
    /* At most one at the start, one per 1/20 s, and the flushed last. */
    assert_true((double)lr.n_progress <= 2 + lr.last_prog.elapsed_s * 20 + 1e-9);
    assert_int_equal(lr.last_prog.generation, (int64_t)printed(r.out, " evaluations, "));
    log_free(&lr);
    unlink(log);
    unlink(planf);
}

/* --replay publishes state_t for the start and every feasible step, in order. */
static void test_replay_publishes_states(void **state)
{
    (void)state;
    char log[256], url[300], planf[256], replayf[256];
    am_test_tmp_path(log, sizeof log, "replay.log");
    am_test_tmp_path(planf, sizeof planf, "replay.plan.yaml");
    am_test_tmp_path(replayf, sizeof replayf, "replay.out.yaml");
    snprintf(url, sizeof url, "file://%s?mode=w", log);
    int st = RUN("-t", "tasks/ladder.yaml", "--param", "ga.generations=10", "--quiet", "--out",
                 planf, "--no-lcm");
    assert_true(st == 0 || st == 1);
    st = RUN("-t", "tasks/ladder.yaml", "--replay", planf, "--out", replayf, "--lcm-url", url,
             "--lcm-rate", "0");
    assert_true(st == 0 || st == 1);
    log_read lr;
    read_log(log, "ga", &lr);
    char *plan = slurp(planf);
    static char ids[4096][AM_MODULE_ID_MAX];
    size_t n = plan_file_modules(plan, ids, 4096);
    size_t feasible = strstr(plan, "ok: false") ? n - 1 : n;
    assert_int_equal(lr.n_progress + lr.n_plan + lr.n_summary, 0);
    assert_int_equal(lr.n_state, feasible + 1);
    for (size_t i = 0; i < lr.n_state; i++) {
        assert_int_equal(lr.states[i]->index, (int32_t)i);
        assert_int_equal(lr.states[i]->n_states, (int32_t)lr.n_state);
        assert_string_equal(lr.states[i]->module, i ? ids[i - 1] : "");
        assert_int_equal(lr.states[i]->n_limbs, 3);
    }
    /* The start state is the task's: LIBRA on pegs 7, 8 and 2 in the ladder. */
    assert_int_equal(lr.states[0]->peg[0], 7);
    assert_int_equal(lr.states[0]->peg[1], 8);
    assert_int_equal(lr.states[0]->peg[2], 2);
    free(plan);
    log_free(&lr);
    unlink(log);
    unlink(planf);
    unlink(replayf);
}

static size_t count_lines(const char *text, const char *needle)
{
    size_t n = 0;
    for (const char *p = text; (p = strstr(p, needle)) != NULL; p += strlen(needle))
        n++;
    return n;
}

/* Without the run: section, the plan file of a run. */
static char *plan_body(const char *path)
{
    char *text = am_test_plan_body(path);
    assert_non_null(text);
    return text;
}

/* A URL LCM cannot use: one warning line, then the run as with --no-lcm. */
static void test_bad_url_warns_once(void **state)
{
    (void)state;
    char a[256], b[256];
    am_test_tmp_path(a, sizeof a, "bad.plan.yaml");
    am_test_tmp_path(b, sizeof b, "nolcm.plan.yaml");
    int st_bad = RUN("-t", "tasks/ladder.yaml", "--param", "ga.generations=5", "--seed", "3",
                     "--quiet", "--out", a, "--lcm-url", "nosuch://x");
    char err_bad[sizeof r.err];
    memcpy(err_bad, r.err, sizeof r.err);
    assert_int_equal(count_lines(err_bad, "\n"), count_lines(err_bad, "warning") + (st_bad != 0));
    assert_int_equal(count_lines(err_bad, "warning"), 1);
    assert_non_null(strstr(err_bad, "nosuch://x"));
    int st_no = RUN("-t", "tasks/ladder.yaml", "--param", "ga.generations=5", "--seed", "3",
                    "--quiet", "--out", b, "--no-lcm");
    assert_int_equal(st_bad, st_no);
    assert_null(strstr(r.err, "warning"));
    char *pa = plan_body(a), *pb = plan_body(b);
    assert_string_equal(pa, pb);
    free(pa);
    free(pb);
    unlink(a);
    unlink(b);
}

/* A complete search reports no fitness, yet its plans reach AMPLAN_PLAN: the
 * last plan message is the plan file's shortest plan, reaching the goal, and
 * both summaries say the run's seed and jobs. */
static void test_bfs_plan_reaches_lcm(void **state)
{
    (void)state;
    char log[256], url[300], planf[256];
    am_test_tmp_path(log, sizeof log, "bfs.log");
    am_test_tmp_path(planf, sizeof planf, "bfs.plan.yaml");
    snprintf(url, sizeof url, "file://%s?mode=w", log);
    int st = RUN("-t", "tasks/ladder.yaml", "--planner", "bfs", "--seed", "5", "--jobs", "2",
                 "--quiet", "--out", planf, "--lcm-url", url, "--lcm-rate", "0");
    assert_int_equal(st, 0);
    /* Its summary speaks of depth and robot steps, not of the evaluations and
     * generations it does not have. */
    assert_non_null(strstr(r.out, "\nsearch: "));
    assert_null(strstr(r.out, " evaluations, "));
    assert_non_null(strstr(r.out, "\ngoal first reached: at depth "));
    log_read lr;
    read_log(log, "bfs", &lr);
    assert_non_null(lr.last_plan);
    assert_true(lr.n_plan >= 2); /* a path per depth, then the plan */
    char *plan = slurp(planf);
    size_t n = last_plan_is_file(&lr, plan);
    assert_true(n > 0);
    assert_int_equal(lr.last_plan->reached, 1);
    assert_int_equal(lr.last_prog.best_reached, 1);
    assert_int_equal(lr.last_prog.best_length, (int32_t)n);
    assert_non_null(lr.start);
    assert_non_null(lr.end);
    assert_int_equal(lr.start->seed, 5);
    assert_int_equal(lr.end->seed, 5);
    assert_int_equal(lr.start->jobs, 2);
    assert_int_equal(lr.end->jobs, 2);
    assert_int_equal(lr.end->reached, 1);
    assert_int_equal(lr.end->n_task_filters, lr.start->n_task_filters);
    assert_true(lr.end->n_task_filters >= 1);
    free(plan);
    log_free(&lr);
    unlink(log);
    unlink(planf);
}

/* A replay without --lcm-rate sends its states at once (the old default paced
 * them at 10 a second, 18 s for a long plan, with nothing listening); with
 * --lcm-rate it paces them and says so. */
static void test_replay_paces_only_when_asked(void **state)
{
    (void)state;
    char log[256], url[300], planf[256], replayf[256];
    am_test_tmp_path(log, sizeof log, "pace.log");
    am_test_tmp_path(planf, sizeof planf, "pace.plan.yaml");
    am_test_tmp_path(replayf, sizeof replayf, "pace.out.yaml");
    snprintf(url, sizeof url, "file://%s?mode=w", log);
    int st = RUN("-t", "tasks/ladder.yaml", "--planner", "bfs", "--quiet", "--out", planf,
                 "--no-lcm");
    assert_int_equal(st, 0);
    st = RUN("-t", "tasks/ladder.yaml", "--replay", planf, "--out", replayf, "--lcm-url", url);
    assert_int_equal(st, 0);
    assert_null(strstr(r.out, "publishing the states on LCM at"));
    log_read lr;
    read_log(log, "ga", &lr);
    assert_true(lr.n_state > 20);
    /* Paced at 10 Hz the states would span (n - 1) / 10 s at least. */
    double span = 1e-6 * (double)(lr.states[lr.n_state - 1]->utime - lr.states[0]->utime);
    print_message("%zu states in %.3f s without --lcm-rate\n", lr.n_state, span);
    assert_true(span < 0.1 * (double)(lr.n_state - 1));
    log_free(&lr);
    unlink(log);

    st = RUN("-t", "tasks/ladder.yaml", "--replay", planf, "--out", replayf, "--lcm-url", url,
             "--lcm-rate", "500");
    assert_int_equal(st, 0);
    assert_non_null(strstr(r.out, "publishing the states on LCM at 500 a second (--lcm-rate)\n"));
    read_log(log, "ga", &lr);
    /* Paced: state i leaves no earlier than i / 500 s after the first (after a
     * late one the next waits less, so only the span is sure). */
    span = 1e-6 * (double)(lr.states[lr.n_state - 1]->utime - lr.states[0]->utime);
    assert_true(span >= (double)(lr.n_state - 1) / 500 - 1e-3);
    log_free(&lr);
    unlink(log);
    unlink(planf);
    unlink(replayf);
}

/* ---- in process, memq:// ---------------------------------------------------- */

typedef struct got {
    size_t n_progress, n_plan, n_summary;
    int64_t gen[8];
    amplan_plan_t *plan[8];
    size_t n_plan_state;
    amplan_state_t *plan_start[8]; /* index 0 of each plan's states */
    amplan_summary_t *summary[2];
} got;

static void on_progress(const lcm_recv_buf_t *rb, const char *ch, const amplan_progress_t *m,
                        void *u)
{
    (void)rb;
    (void)ch;
    got *g = u;
    assert_true(g->n_progress < 8);
    g->gen[g->n_progress++] = m->generation;
}

static void on_plan(const lcm_recv_buf_t *rb, const char *ch, const amplan_plan_t *m, void *u)
{
    (void)rb;
    (void)ch;
    got *g = u;
    assert_true(g->n_plan < 8);
    g->plan[g->n_plan++] = amplan_plan_t_copy(m);
}

static void on_plan_state(const lcm_recv_buf_t *rb, const char *ch, const amplan_state_t *m,
                          void *u)
{
    (void)rb;
    (void)ch;
    got *g = u;
    g->n_plan_state++;
    if (m->index == 0) {
        assert_true(g->n_plan >= 1 && g->n_plan <= 8);
        assert_null(g->plan_start[g->n_plan - 1]);
        assert_true(m->generation == g->plan[g->n_plan - 1]->generation);
        g->plan_start[g->n_plan - 1] = amplan_state_t_copy(m);
    }
}

static void on_summary(const lcm_recv_buf_t *rb, const char *ch, const amplan_summary_t *m,
                       void *u)
{
    (void)rb;
    (void)ch;
    got *g = u;
    assert_true(g->n_summary < 2);
    g->summary[g->n_summary++] = amplan_summary_t_copy(m);
}

static void got_free(got *g)
{
    for (size_t i = 0; i < g->n_plan; i++) {
        amplan_plan_t_destroy(g->plan[i]);
        if (g->plan_start[i])
            amplan_state_t_destroy(g->plan_start[i]);
    }
    for (size_t i = 0; i < g->n_summary; i++)
        amplan_summary_t_destroy(g->summary[i]);
}

/* A one-thread search on ses whose reports go to broadcaster b (the one
 * consumer of ev). */
static am_search *memq_search(am_session *ses, am_broadcast *b, const char *planner,
                              am_events *ev)
{
    am_search_config cfg = {0};
    cfg.jobs = 1;
    cfg.seed = 1;
    am_error err = {0};
    am_events_init(ev);
    assert_int_equal(am_events_add(ev, am_broadcast_consumer(b), &err), AM_OK);
    cfg.events = ev;
    am_search *s = NULL;
    assert_int_equal(am_search_new(ses, &cfg, &s, NULL, &err), AM_OK);
    am_broadcast_bind(b, ses, s, planner);
    return s;
}

/* Reports with a fixed best plan: plans go out each time the reported plan
 * changes, whatever its fitness (a complete search reports none);
 * a rate of one message in ~11 days holds back all but the first progress
 * report until the end. */
static void memq_run(double rate, got *g)
{
    memset(g, 0, sizeof *g);
    am_session ses;
    am_test_open_session(&ses, "tasks/ladder.yaml", 1);
    am_broadcast *b = NULL;
    am_error err = {0};
    assert_int_equal(am_broadcast_open("memq://", "T_", rate, &b, &err), AM_OK);
    lcm_t *l = am_broadcast_lcm(b);
    amplan_progress_t_subscription_t *sp =
        amplan_progress_t_subscribe(l, "T_PROGRESS", on_progress, g);
    amplan_plan_t_subscription_t *spl = amplan_plan_t_subscribe(l, "T_PLAN", on_plan, g);
    amplan_state_t_subscription_t *sps =
        amplan_state_t_subscribe(l, "T_PLAN_STATE", on_plan_state, g);
    amplan_summary_t_subscription_t *ss =
        amplan_summary_t_subscribe(l, "T_SUMMARY", on_summary, g);

    am_events ev;
    am_search *s = memq_search(&ses, b, "test", &ev);
    am_broadcast_start(b, 1, 1, 0);

    const am_search_api *api = am_search_table();
    uint32_t plan[3] = {0, 1, 2};
    size_t lens[4] = {1, 1, 2, 3};
    double best[4] = {1.0, 1.0, 2.0, 1.5}; /* the plan changes at reports 0, 2 and 3 */
    for (int i = 0; i < 4; i++) {
        am_progress_report rep = {0};
        rep.generation = (uint64_t)i + 1;
        rep.best = rep.mean = rep.worst = best[i];
        rep.best_plan = plan;
        rep.best_length = lens[i];
        api->report(s, &rep);
    }
    am_trace t = {0};
    uint32_t mods[2] = {am_search_slot_module(s, 0), am_search_slot_module(s, 1)};
    assert_int_equal(am_search_trace(s, mods, NULL, 2, &t, &err), AM_OK);
    am_broadcast_end(b, &t, 0);
    while (lcm_handle_timeout(l, 0) > 0)
        ;
    assert_null(am_broadcast_failure(b));

    assert_int_equal(g->n_plan, 3);
    assert_int_equal(g->plan[0]->generation, 1);
    assert_int_equal(g->plan[1]->generation, 3);
    assert_int_equal(g->plan[2]->generation, 4);
    /* The second plan is slots 0 and 1, traced as the run would. */
    const amplan_plan_t *p = g->plan[1];
    assert_int_equal(p->n_modules, (int32_t)t.n);
    for (size_t i = 0; i < t.n; i++) {
        assert_string_equal(p->module[i], ses.modules[t.step[i].module].id);
        assert_int_equal(p->ok[i], t.step[i].step.ok != 0);
    }
    assert_true(p->fitness == t.fitness);
    assert_true(p->body_x[0] == t.start.body.x && p->body_y[0] == t.start.body.y);
    assert_true(p->state_peak_torque[0] == t.start.peak_torque);
    /* Its states, whole, on their own channel. */
    const amplan_state_t *s0 = g->plan_start[1];
    assert_non_null(s0);
    assert_int_equal(s0->n_states, p->n_states);
    assert_true(s0->body_x == t.start.body.x && s0->body_y == t.start.body.y);
    assert_int_equal(s0->peg[0], t.start.limb[0].contact_id);
    assert_true(s0->q[1][1] == t.start.limb[1].q[1]);
    assert_true(s0->point_x[2][2] == t.start.limb[2].point[2][0]);
    size_t states = 0;
    for (size_t i = 0; i < g->n_plan; i++)
        states += (size_t)g->plan[i]->n_states;
    assert_int_equal(g->n_plan_state, states);

    assert_int_equal(g->n_summary, 2);
    assert_string_equal(g->summary[0]->phase, "start");
    assert_int_equal(g->summary[0]->n_inventory, (int32_t)ses.n_modules);
    assert_string_equal(g->summary[0]->task_filter[0], "exclude");
    assert_int_equal(g->summary[0]->left[0], (int32_t)ses.kept_after_excludes);
    assert_string_equal(g->summary[1]->phase, "end");
    assert_true(g->summary[1]->fitness == t.fitness);
    assert_int_equal(g->summary[1]->generations, 4);
    /* The end repeats the start's settings, inventory and filters. */
    for (size_t k = 0; k < 2; k++) {
        assert_int_equal(g->summary[k]->seed, 1);
        assert_int_equal(g->summary[k]->jobs, 1);
    }
    assert_int_equal(g->summary[1]->n_task_filters, g->summary[0]->n_task_filters);
    for (int32_t i = 0; i < g->summary[0]->n_task_filters; i++) {
        assert_string_equal(g->summary[1]->task_filter[i], g->summary[0]->task_filter[i]);
        assert_int_equal(g->summary[1]->removed[i], g->summary[0]->removed[i]);
        assert_int_equal(g->summary[1]->left[i], g->summary[0]->left[i]);
    }
    assert_int_equal(g->summary[1]->n_config_filters, g->summary[0]->n_config_filters);
    for (int32_t i = 0; i < g->summary[0]->n_config_filters; i++)
        assert_string_equal(g->summary[1]->config_filter[i], g->summary[0]->config_filter[i]);

    amplan_progress_t_unsubscribe(l, sp);
    amplan_plan_t_unsubscribe(l, spl);
    amplan_state_t_unsubscribe(l, sps);
    amplan_summary_t_unsubscribe(l, ss);
    am_trace_free(&t);
    am_search_free(s);
    am_events_free(&ev);
    am_broadcast_free(b);
    am_session_close(&ses);
}

static void test_memq_every_report_without_limit(void **state)
{
    (void)state;
    got g;
    memq_run(0, &g);
    assert_int_equal(g.n_progress, 4);
    for (int i = 0; i < 4; i++)
        assert_int_equal(g.gen[i], i + 1);
    got_free(&g);
}

static void test_memq_rate_holds_back_progress(void **state)
{
    (void)state;
    got g;
    memq_run(1e-6, &g);
    assert_int_equal(g.n_progress, 2); /* the first, and the last at the end */
    assert_int_equal(g.gen[0], 1);
    assert_int_equal(g.gen[1], 4);
    got_free(&g);
}

/* The astar planner in process on the modified ladder: its anytime plans
 * reach T_PLAN in the order found, each reaching the goal and shorter than
 * the one before, the last being the plan it returns. */
static void test_memq_astar_plans_in_order(void **state)
{
    (void)state;
    got g;
    memset(&g, 0, sizeof g);
    am_session ses;
    memset(&ses, 0, sizeof ses);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = "tasks/modified_ladder.yaml";
    o.planner = "astar";
    o.quiet = 1;
    am_error err = {0};
    assert_int_equal(am_session_open(&ses, &o, &err), AM_OK);
    assert_int_equal(am_session_planner(&ses, &o, &err), AM_OK);
    am_broadcast *b = NULL;
    assert_int_equal(am_broadcast_open("memq://", "T_", 0, &b, &err), AM_OK);
    lcm_t *l = am_broadcast_lcm(b);
    amplan_plan_t_subscription_t *spl = amplan_plan_t_subscribe(l, "T_PLAN", on_plan, &g);
    am_events ev;
    am_search *s = memq_search(&ses, b, "astar", &ev);

    const am_planner_def *pd = (const am_planner_def *)ses.planner_plugin->header;
    am_params pp = am_plugin_params(ses.planner_plugin);
    void *planner = NULL;
    assert_int_equal(pd->create(NULL, &pp, &planner, &err), AM_OK);
    static uint32_t plan[4096];
    size_t len = 0;
    assert_int_equal(pd->run(planner, am_search_table(), s, plan, 4096, &len, &err), AM_OK);
    pd->destroy(planner);
    while (lcm_handle_timeout(l, 0) > 0)
        ;
    assert_null(am_broadcast_failure(b));
    assert_true(g.n_plan >= 2); /* w = 3's plan, then shorter ones */
    for (size_t i = 0; i < g.n_plan; i++) {
        assert_true(g.plan[i]->reached);
        if (i)
            assert_true(g.plan[i]->n_modules < g.plan[i - 1]->n_modules);
    }
    const amplan_plan_t *last = g.plan[g.n_plan - 1];
    assert_int_equal(last->n_modules, (int32_t)len);
    for (size_t i = 0; i < len; i++)
        assert_string_equal(last->module[i], ses.modules[am_search_slot_module(s, plan[i])].id);
    amplan_plan_t_unsubscribe(l, spl);
    got_free(&g);
    am_search_free(s);
    am_events_free(&ev);
    am_broadcast_free(b);
    am_session_close(&ses);
}

static void test_bad_urls_refused_in_process(void **state)
{
    (void)state;
    const char *bad[] = {"nosuch://x", "udpm://999.1.1.1:7667",
                         "file:///nonexistent/dir/x.log?mode=w"};
    for (size_t i = 0; i < 3; i++) {
        am_broadcast *b = (am_broadcast *)1;
        am_error err = {0};
        assert_int_equal(am_broadcast_open(bad[i], NULL, 10, &b, &err), AM_ERR_IO);
        assert_null(b);
        assert_non_null(strstr(err.msg, bad[i]));
        assert_null(strchr(err.msg, '\n'));
    }
}

int main(void)
{
    if (chdir(AM_SRC_DIR) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_file_log_matches_the_run),
        cmocka_unit_test(test_rate_limits_progress),
        cmocka_unit_test(test_replay_publishes_states),
        cmocka_unit_test(test_bfs_plan_reaches_lcm),
        cmocka_unit_test(test_replay_paces_only_when_asked),
        cmocka_unit_test(test_bad_url_warns_once),
        cmocka_unit_test(test_memq_every_report_without_limit),
        cmocka_unit_test(test_memq_rate_holds_back_progress),
        cmocka_unit_test(test_memq_astar_plans_in_order),
        cmocka_unit_test(test_bad_urls_refused_in_process),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
