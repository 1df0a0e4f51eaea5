/* The run's events (core/src/events.h): a consumer added to a real run hears
 * START, the planner's reports (PROGRESS, each followed by IMPROVED when the
 * best plan changed and STAGE when it reached further), CHECKPOINT every
 * --checkpoint-every generations, STOPPED and FINISHED, in that order; and the
 * include rule that keeps the search from knowing its outputs. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "checkpoint.h"
#include "cli.h"
#include "events.h"
#include "run.h"
#include "search.h"
#include "session.h"
#include "support/run.h"
#include "tree.h"

#define MAX_SEEN 4096

typedef struct seen {
    size_t n;
    am_event_kind kind[MAX_SEEN];
    /* PROGRESS, IMPROVED, STAGE: the report's generation; CHECKPOINT: the planner's */
    uint64_t generation[MAX_SEEN];
    size_t stage[MAX_SEEN];
    uint32_t first_module[MAX_SEEN]; /* IMPROVED: the best plan's first slot */
    size_t length[MAX_SEEN];
    int reached;                     /* FINISHED: the trace reached the goal */
    int plan_file_there;             /* FINISHED came after the plan file was written */
    const char *plan_path;
    int of_a_search;                 /* every event must name its search */
} seen;

static am_status record(void *ctx, const am_event *e, am_error *err)
{
    (void)err;
    seen *s = ctx;
    assert_true(s->n < MAX_SEEN);
    size_t i = s->n++;
    s->kind[i] = e->kind;
    if (s->of_a_search)
        assert_non_null(e->search);
    if (e->report) {
        s->generation[i] = e->report->generation;
        s->length[i] = e->report->best_length;
        s->first_module[i] = e->report->best_length ? e->report->best_plan[0] : UINT32_MAX;
    }
    if (e->kind == AM_EVENT_STAGE)
        s->stage[i] = e->stage;
    if (e->kind == AM_EVENT_CHECKPOINT) {
        assert_non_null(e->counters);
        assert_true(e->size > 0);
        s->generation[i] = e->counters->generation;
    }
    if (e->kind == AM_EVENT_START)
        assert_string_equal(e->start->planner, "ga");
    if (e->kind == AM_EVENT_FINISHED) {
        s->reached = e->result->trace->reached;
        s->plan_file_there = access(e->result->plan_path, F_OK) == 0;
        s->plan_path = e->result->plan_path;
    }
    return AM_OK;
}

static void test_a_run_in_order(void **state)
{
    (void)state;
    char plan[256], ckpt[256];
    am_test_tmp_path(plan, sizeof plan, "events.plan.yaml");
    am_test_tmp_path(ckpt, sizeof ckpt, "events.ckpt");
    unlink(plan);
    char *argv[] = {"amplan", "-t", "tasks/ladder.yaml", "--planner", "ga", "--seed", "3",
                    "--jobs", "1", "--no-lcm", "--quiet", "--no-simplify", "--out", plan,
                    "--checkpoint", ckpt, "--checkpoint-every", "2",
                    "--param", "ga.population=12", "--param", "ga.generations=6", NULL};
    am_options o;
    am_error err = {0};
    assert_int_equal(am_cli_parse((int)(sizeof argv / sizeof *argv) - 1, argv, &o, &err), AM_OK);
    am_session ses;
    assert_int_equal(am_session_open(&ses, &o, &err), AM_OK);
    assert_int_equal(am_session_planner(&ses, &o, &err), AM_OK);
    seen *s = calloc(1, sizeof *s);
    assert_non_null(s);
    s->of_a_search = 1;
    am_consumer c = {"test", record, s};
    am_status st = am_run_search_with(&ses, &o, NULL, &c, 1, &err);
    assert_true(st == AM_OK || st == AM_NO_PLAN);

    assert_true(s->n >= 4);
    assert_int_equal(s->kind[0], AM_EVENT_START);
    assert_int_equal(s->kind[s->n - 2], AM_EVENT_STOPPED);
    assert_int_equal(s->kind[s->n - 1], AM_EVENT_FINISHED);
    assert_int_equal(s->reached, st == AM_OK);
    assert_true(s->plan_file_there); /* the plan file consumer comes before ours */
    size_t progress = 0, improved = 0, checkpoints = 0, last_stage = 0;
    uint64_t last_gen = 0, last_ckpt = 0;
    for (size_t i = 1; i + 2 < s->n; i++) {
        switch (s->kind[i]) {
        case AM_EVENT_PROGRESS:
            assert_true(progress == 0 || s->generation[i] > last_gen);
            last_gen = s->generation[i];
            progress++;
            break;
        case AM_EVENT_IMPROVED:
            /* right after its report (or its STAGE's), about the same report */
            assert_true(s->kind[i - 1] == AM_EVENT_PROGRESS);
            assert_true(s->generation[i] == s->generation[i - 1]);
            improved++;
            break;
        case AM_EVENT_STAGE:
            assert_true(s->kind[i - 1] == AM_EVENT_PROGRESS || s->kind[i - 1] == AM_EVENT_IMPROVED);
            assert_true(s->stage[i] > last_stage);
            last_stage = s->stage[i];
            break;
        case AM_EVENT_CHECKPOINT:
            assert_true(s->generation[i] % 2 == 0 && s->generation[i] > last_ckpt);
            last_ckpt = s->generation[i];
            checkpoints++;
            break;
        default:
            fail_msg("event %zu: kind %d in the middle of the run", i, (int)s->kind[i]);
        }
    }
    /* Every report of six generations, the first plan is news, checkpoints
     * at even generations the planner went on from (2 and 4 at least). */
    assert_true(progress >= 6);
    assert_true(improved >= 1);
    assert_true(checkpoints >= 2);
    assert_true(last_ckpt >= 4 && last_ckpt <= last_gen);
    free(s);
    unlink(plan);
    unlink(ckpt);
    am_session_close(&ses);
}

/* Reports made by hand: IMPROVED exactly when the reported plan changes
 * (whatever its fitness: bfs reports 0), STAGE when more stages are
 * reached, never for a report that reaches no further. */
static void test_improved_and_stage(void **state)
{
    (void)state;
    am_session ses;
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = "tasks/h_task.yaml"; /* three stages */
    o.quiet = 1;
    am_error err = {0};
    assert_int_equal(am_session_open(&ses, &o, &err), AM_OK);
    assert_int_equal(am_session_planner(&ses, &o, &err), AM_OK);
    seen *s = calloc(1, sizeof *s);
    s->of_a_search = 1;
    am_events ev;
    am_events_init(&ev);
    assert_int_equal(am_events_add(&ev, (am_consumer){"test", record, s}, &err), AM_OK);
    am_search_config cfg = {0};
    cfg.jobs = 1;
    cfg.seed = 1;
    cfg.events = &ev;
    am_search *srch = NULL;
    assert_int_equal(am_search_new(&ses, &cfg, &srch, NULL, &err), AM_OK);
    const am_search_api *api = am_search_table();
    uint32_t plan[3] = {0, 1, 2};
    size_t lens[5] = {1, 1, 2, 2, 3};
    size_t stages[5] = {0, 1, 1, 0, 3};
    for (int i = 0; i < 5; i++) {
        am_progress_report rep = {0};
        rep.generation = (uint64_t)i + 1;
        rep.best_plan = plan;
        rep.best_length = lens[i];
        rep.best_eval.terms.n_stages = 3;
        rep.best_eval.terms.stage = stages[i] < 3 ? stages[i] : 2;
        rep.best_eval.reached = stages[i] == 3;
        api->report(srch, &rep);
    }
    static const am_event_kind want[] = {
        AM_EVENT_PROGRESS, AM_EVENT_IMPROVED,                  /* gen 1: the first plan */
        AM_EVENT_PROGRESS, AM_EVENT_STAGE,                     /* gen 2: same plan, stage 1 */
        AM_EVENT_PROGRESS, AM_EVENT_IMPROVED,                  /* gen 3: longer plan */
        AM_EVENT_PROGRESS,                                     /* gen 4: nothing new */
        AM_EVENT_PROGRESS, AM_EVENT_IMPROVED, AM_EVENT_STAGE}; /* gen 5: the goal */
    assert_int_equal(s->n, sizeof want / sizeof *want);
    for (size_t i = 0; i < s->n; i++)
        assert_int_equal(s->kind[i], want[i]);
    assert_int_equal(s->stage[3], 1);
    assert_int_equal(s->stage[9], 3);
    am_search_free(srch);
    am_events_free(&ev);
    free(s);
    am_session_close(&ses);
}

/* At FINISHED the first consumer that fails ends the run: those after it
 * hear nothing (the report is not written when the plan file was not). */
static am_status fail_finished(void *ctx, const am_event *e, am_error *err)
{
    (void)ctx;
    return e->kind == AM_EVENT_FINISHED ? am_fail(err, AM_ERR_IO, "disk full") : AM_OK;
}

static void test_first_failure_ends(void **state)
{
    (void)state;
    seen *before = calloc(1, sizeof *before), *after = calloc(1, sizeof *after);
    am_events ev;
    am_events_init(&ev);
    am_error err = {0};
    assert_int_equal(am_events_add(&ev, (am_consumer){"before", record, before}, &err), AM_OK);
    assert_int_equal(am_events_add(&ev, (am_consumer){"fails", fail_finished, NULL}, &err), AM_OK);
    assert_int_equal(am_events_add(&ev, (am_consumer){"after", record, after}, &err), AM_OK);
    am_event e = {.kind = AM_EVENT_STOPPED};
    assert_int_equal(am_events_emit(&ev, &e, &err), AM_OK);
    assert_int_equal(after->n, 1);
    am_trace t = {0};
    am_plan_meta meta = {0};
    am_run_result res = {.trace = &t, .meta = &meta, .plan_path = "/nonexistent/x.plan.yaml"};
    e = (am_event){.kind = AM_EVENT_FINISHED, .result = &res};
    assert_int_equal(am_events_emit(&ev, &e, &err), AM_ERR_IO);
    assert_string_equal(err.msg, "disk full");
    assert_int_equal(before->n, 2);
    assert_int_equal(after->n, 1);
    /* Full: an error, not a consumer lost in silence. */
    for (size_t i = ev.n; i < AM_EVENTS_MAX; i++)
        assert_int_equal(am_events_add(&ev, (am_consumer){"x", record, after}, &err), AM_OK);
    assert_int_equal(am_events_add(&ev, (am_consumer){"x", record, after}, &err), AM_ERR_INTERNAL);
    am_events_free(&ev);
    free(before);
    free(after);
}

/* A checkpoint that cannot be written is one warning, and the run goes on
 * (the consumer never fails the search). */
static void test_checkpoint_failure_warns_once(void **state)
{
    (void)state;
    am_checkpoint_writer w = {"/nonexistent/folder/run.ckpt", "seed: 1\n", 0, 0};
    am_consumer c = am_checkpoint_consumer(&w);
    am_search_counters k = {2, 10, 2, 0, 0};
    unsigned char blob[4] = {1, 2, 3, 4};
    am_event e = {.kind = AM_EVENT_CHECKPOINT, .counters = &k, .blob = blob, .size = 4};
    am_error err = {0};
    for (int i = 0; i < 3; i++)
        assert_int_equal(c.on_event(c.ctx, &e, &err), AM_OK);
    assert_int_equal(w.warned, 1);
    /* And one it can write is there, whole, readable. */
    char path[256];
    am_test_tmp_path(path, sizeof path, "events.ckpt");
    w = (am_checkpoint_writer){path, "seed: 1\n", 0, 0};
    assert_int_equal(c.on_event(&w, &e, &err), AM_OK);
    assert_int_equal(w.warned, 0);
    am_checkpoint back;
    assert_int_equal(am_checkpoint_read(path, "seed: 1\n", &back, &err), AM_OK);
    assert_int_equal(back.size, 4);
    assert_int_equal(back.counters.evaluations, 10);
    am_checkpoint_free(&back);
    unlink(path);
}

/* ---- the include rule ----------------------------------------------------------- */

/* The search side: what produces the events. */
static const char *const search_side[] = {"search.h", "search.c", "search_internal.h",
                                          "evaluate.c", "events.h", "events.c",
                                          "simplify.h", "simplify.c", NULL};
/* The outputs: what consumes them. */
static const char *const outputs[] = {
    "broadcast.h", "checkpoint.h", "macros.h", "plan_file.h", "progress_csv.h", "report.h",
    "report_page.h", "report_plot.h", "report_scene.h", "run.h", "terminal.h", "yaml_out.h",
    "atomic_file.h", "output_check.h", NULL};

static int in(const char *const *list, const char *name)
{
    for (size_t i = 0; list[i]; i++)
        if (strcmp(list[i], name) == 0)
            return 1;
    return 0;
}

#define MAX_FILES 128
#define MAX_INC 32

typedef struct graph {
    size_t n;
    char name[MAX_FILES][64];          /* module: the file name without .c/.h */
    size_t n_inc[MAX_FILES];
    char inc[MAX_FILES][MAX_INC][64];  /* modules it includes */
} graph;

static size_t module(graph *g, const char *file)
{
    char m[64];
    snprintf(m, sizeof m, "%s", file);
    char *dot = strrchr(m, '.');
    if (dot)
        *dot = '\0';
    if (strcmp(m, "search_internal") == 0 || strcmp(m, "evaluate") == 0)
        snprintf(m, sizeof m, "search"); /* one module in three files */
    for (size_t i = 0; i < g->n; i++)
        if (strcmp(g->name[i], m) == 0)
            return i;
    assert_true(g->n < MAX_FILES);
    snprintf(g->name[g->n], sizeof g->name[0], "%s", m);
    return g->n++;
}

static int cycle_from(const graph *g, size_t at, int *state, char *path, size_t cap)
{
    state[at] = 1;
    for (size_t k = 0; k < g->n_inc[at]; k++) {
        size_t to = 0;
        while (to < g->n && strcmp(g->name[to], g->inc[at][k]) != 0)
            to++;
        if (to == g->n || to == at)
            continue;
        if (state[to] == 1 ||
            (state[to] == 0 && cycle_from(g, to, state, path, cap))) {
            size_t len = strlen(path);
            snprintf(path + len, cap - len, " <- %s", g->name[at]);
            return 1;
        }
    }
    state[at] = 2;
    return 0;
}

static void test_include_rule(void **state)
{
    (void)state;
    static const char *const files[] = {
        "atomic_file", "broadcast", "checkpoint", "cli", "events", "evaluate", "io_limits",
        "listing", "loader", "macros", "output_check", "paths", "plan_file", "progress_csv",
        "report", "report_page", "report_plot", "report_scene", "run", "search",
        "search_internal", "session", "simplify", "task", "terminal", "tree", "yaml_out", NULL};
    graph *g = calloc(1, sizeof *g);
    assert_non_null(g);
    for (size_t f = 0; files[f]; f++)
        for (int h = 0; h < 2; h++) {
            char path[128], file[64];
            snprintf(file, sizeof file, "%s.%s", files[f], h ? "h" : "c");
            snprintf(path, sizeof path, "core/src/%s", file);
            FILE *fp = fopen(path, "r");
            if (!fp)
                continue;
            size_t m = module(g, file);
            char line[512];
            while (fgets(line, sizeof line, fp)) {
                char inc[64];
                if (sscanf(line, "#include \"%63[^\"]\"", inc) != 1)
                    continue;
                if (in(search_side, file) && in(outputs, inc))
                    fail_msg("core/src/%s includes %s: the search side includes no output "
                             "(DESIGN.md, \"Data flow\")",
                             file, inc);
                char *dot = strrchr(inc, '.');
                if (dot)
                    *dot = '\0';
                if (strcmp(inc, "search_internal") == 0)
                    snprintf(inc, sizeof inc, "search");
                assert_true(g->n_inc[m] < MAX_INC);
                snprintf(g->inc[m][g->n_inc[m]++], sizeof g->inc[0][0], "%s", inc);
            }
            fclose(fp);
        }
    int st[MAX_FILES] = {0};
    char path[1024] = "";
    for (size_t i = 0; i < g->n; i++)
        if (st[i] == 0 && cycle_from(g, i, st, path, sizeof path))
            fail_msg("an include circle:%s", path);
    free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_include_rule),
        cmocka_unit_test(test_improved_and_stage),
        cmocka_unit_test(test_first_failure_ends),
        cmocka_unit_test(test_checkpoint_failure_warns_once),
        cmocka_unit_test(test_a_run_in_order),
    };
    return cmocka_run_group_tests_name("events", tests, NULL, NULL);
}
