/* The rover robot (robots/rover) end to end: the shipped planners plan its
 * tasks to the goal and --replay confirms the plans; tip-over, power and bad
 * task files fail with their messages; the draw hook draws the world and the
 * rover (directly, and in a --report page). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "session.h"
#include "support/open_session.h"
#include "support/run.h"

static am_test_result r; /* large: static */

/* Run amplan with args (NULL-terminated), --quiet and --out plan. */
static int amplan(const char *plan, const char *const *args)
{
    const char *argv[32];
    size_t n = 0;
    for (; args[n]; n++)
        argv[n] = args[n];
    argv[n++] = "--quiet";
    argv[n++] = "--out";
    argv[n++] = plan;
    argv[n] = NULL;
    return am_test_amplan_run(argv, &r);
}

/* Plan task with the planner args, check the plan file reaches the goal and
 * that replaying it reaches the goal too. */
static void plan_and_replay(const char *task, const char *const *planner, const char *name)
{
    char plan[512], replay[600];
    am_test_tmp_path(plan, sizeof plan, name);
    snprintf(replay, sizeof replay, "%s.replay", plan);
    const char *args[24] = {"-t", task};
    size_t n = 2;
    for (size_t i = 0; planner[i]; i++)
        args[n++] = planner[i];
    args[n] = NULL;
    int rc = amplan(plan, args);
    if (rc != 0)
        fail_msg("%s: exit %d: %s", task, rc, r.err);
    char *text = am_test_slurp(plan);
    assert_non_null(text);
    assert_non_null(strstr(text, "robot: \"rover\""));
    assert_non_null(strstr(text, "result: {reached: true, failed_step: ~"));
    /* Every sample went in the bin and the rover came home: all stages. */
    const char *st = strstr(text, "stages_reached: ");
    int reached = -1, stages = -2;
    assert_non_null(st);
    assert_int_equal(sscanf(st, "stages_reached: %d, stages: %d", &reached, &stages), 2);
    assert_int_equal(reached, stages);
    free(text);

    const char *again[] = {"-t", task, "--replay", plan, NULL};
    assert_int_equal(amplan(replay, again), 0);
    text = am_test_slurp(replay);
    assert_non_null(text);
    assert_non_null(strstr(text, "replay_of: "));
    assert_non_null(strstr(text, "result: {reached: true, failed_step: ~"));
    free(text);
    remove(plan);
    remove(replay);
}

static void test_bfs_plans_one_sample(void **state)
{
    (void)state;
    const char *bfs[] = {"--planner", "bfs", NULL};
    plan_and_replay("tasks/rover_one_sample.yaml", bfs, "rover1_bfs.plan.yaml");
}

static void test_bfs_plans_two_samples_on_the_slope(void **state)
{
    (void)state;
    const char *bfs[] = {"--planner", "bfs", NULL};
    plan_and_replay("tasks/rover_slope_two_samples.yaml", bfs, "rover2_bfs.plan.yaml");
}

static void test_ga_plans_one_sample(void **state)
{
    (void)state;
    /* A small GA run: on this task the goal is first reached within a few
     * generations (seed 1). */
    const char *ga[] = {"--planner", "ga", "--seed", "1", "--param", "ga.population=40",
                        "--param", "ga.generations=60", NULL};
    plan_and_replay("tasks/rover_one_sample.yaml", ga, "rover1_ga.plan.yaml");
}

/* The trace's first failure, or "" if none. */
static const char *failure_of(const char *plan, char *buf, size_t size)
{
    char *text = am_test_slurp(plan);
    assert_non_null(text);
    const char *f = strstr(text, "failure: \"");
    buf[0] = '\0';
    if (f) {
        f += strlen("failure: \"");
        size_t n = strcspn(f, "\"");
        snprintf(buf, size, "%.*s", (int)(n < size ? n : size - 1), f);
    }
    free(text);
    return buf;
}

static void test_heavy_sample_at_full_reach_tips_the_rover(void **state)
{
    (void)state;
    char out[512], why[512];
    am_test_tmp_path(out, sizeof out, "rover_tips.plan.yaml");
    const char *args[] = {"-t", "tasks/rover_slope_two_samples.yaml", "--replay",
                          "tests/fixtures/plans/rover_tips.plan.yaml", NULL};
    assert_int_equal(amplan(out, args), 1);
    failure_of(out, why, sizeof why);
    assert_non_null(strstr(why, "the rover tips over: its centre of mass is at x = "));
    char *text = am_test_slurp(out);
    assert_non_null(strstr(text, "failed_step: 12,")); /* the grab, not the reach */
    free(text);
    remove(out);
}

/* The 38-degree climb holds on the shipped 40 W power system and fails on
 * a 30 W one (the model file with only power.limit changed). */
static void test_power_limits_the_climb(void **state)
{
    (void)state;
    char out[512], model[512], why[512], param[700];
    am_test_tmp_path(out, sizeof out, "rover_climb.plan.yaml");
    am_test_tmp_path(model, sizeof model, "rover_30W.yaml");
    const char *climb[] = {"-t", "tests/fixtures/tasks/rover_steep.yaml", "--replay",
                           "tests/fixtures/plans/rover_climb.plan.yaml", NULL, NULL, NULL};
    assert_int_equal(amplan(out, climb), 1); /* short of the goal, but no failure */
    assert_string_equal(failure_of(out, why, sizeof why), "");

    char *text = am_test_slurp(AM_SRC_DIR "/robots/rover/rover.yaml");
    assert_non_null(text);
    char *limit = strstr(text, "  limit: 40 ");
    assert_non_null(limit);
    memcpy(limit, "  limit: 30 ", strlen("  limit: 30 "));
    FILE *f = fopen(model, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    free(text);
    snprintf(param, sizeof param, "rover.model=%s", model);
    climb[4] = "--param";
    climb[5] = param;
    assert_int_equal(amplan(out, climb), 1);
    failure_of(out, why, sizeof why);
    assert_non_null(strstr(why, "W, more than the 30.0 W the power system gives"));
    remove(out);
    remove(model);
}

static const struct {
    const char *file, *want;
} bad_tasks[] = {
    {"rover_bad_unknown_sample.yaml",
     ":11:16: the goal samples rock 7, which the world does not have"},
    {"rover_bad_terrain_order.yaml",
     ":4:30: terrain x must increase by more than 5 mm from point to point"},
    {"rover_bad_duplicate_rock.yaml", ":7:12: duplicate rock id 1 (first at line 6)"},
    {"rover_bad_rock_off_terrain.yaml", ":7:18: rock 2 lies off the terrain"},
    {"rover_bad_inventory_key.yaml", ":14:3: unknown key 'drive_stp' (did you mean 'drive_step'?)"},
    {"rover_bad_start_off_terrain.yaml",
     ":9:3: the start state is not valid: the rover would leave the terrain (rear wheel at x = "
     "-1.500 m)"},
};

static void test_bad_tasks_say_file_line_col(void **state)
{
    (void)state;
    char out[512];
    am_test_tmp_path(out, sizeof out, "rover_bad.plan.yaml");
    for (size_t i = 0; i < sizeof bad_tasks / sizeof bad_tasks[0]; i++) {
        char task[256], want[512];
        snprintf(task, sizeof task, "tests/fixtures/tasks/%s", bad_tasks[i].file);
        snprintf(want, sizeof want, "amplan: %s%s\n", task, bad_tasks[i].want);
        const char *args[] = {"-t", task, NULL};
        assert_int_equal(amplan(out, args), 2);
        assert_string_equal(r.err, want);
    }
}

/* ---- drawing ------------------------------------------------------------------ */

#define MAX_DRAWN 64

typedef enum { DRAWN_POLYGON, DRAWN_CIRCLE, DRAWN_SEGMENT } drawn_kind;

/* One shape a sink received: its kind, colour and a digest of its points. */
typedef struct drawn_shape {
    drawn_kind kind;
    uint32_t n, colour;
    double sum[2], r;
} drawn_shape;

typedef struct drawing {
    size_t n, polygons, circles, segments;
    drawn_shape shape[MAX_DRAWN];
} drawing;

static drawn_shape *add(drawing *d, drawn_kind kind, const double (*v)[2], uint32_t n,
                        uint32_t colour)
{
    assert_true(d->n < MAX_DRAWN);
    drawn_shape *s = &d->shape[d->n++];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->n = n;
    s->colour = colour;
    for (uint32_t k = 0; k < n; k++) {
        assert_true(isfinite(v[k][0]) && isfinite(v[k][1]));
        s->sum[0] += v[k][0];
        s->sum[1] += v[k][1];
    }
    return s;
}

static void on_polygon(void *ctx, const double (*v)[2], uint32_t n, uint32_t colour, int filled)
{
    (void)filled;
    drawing *d = ctx;
    d->polygons++;
    add(d, DRAWN_POLYGON, v, n, colour);
}

static void on_circle(void *ctx, const double c[2], double r, uint32_t colour, int filled)
{
    (void)filled;
    drawing *d = ctx;
    d->circles++;
    add(d, DRAWN_CIRCLE, (const double(*)[2])c, 1, colour)->r = r;
}

static void on_segment(void *ctx, const double a[2], const double b[2], uint32_t colour)
{
    drawing *d = ctx;
    double v[2][2] = {{a[0], a[1]}, {b[0], b[1]}};
    d->segments++;
    add(d, DRAWN_SEGMENT, (const double(*)[2])v, 2, colour);
}

static int same(const drawn_shape *a, const drawn_shape *b)
{
    return a->kind == b->kind && a->n == b->n && fabs(a->sum[0] - b->sum[0]) < 1e-9 &&
           fabs(a->sum[1] - b->sum[1]) < 1e-9 && fabs(a->r - b->r) < 1e-12;
}

static void draw(const am_session *s, const void *state, drawing *out)
{
    memset(out, 0, sizeof *out);
    am_draw_sink sink = {out, on_polygon, on_circle, on_segment};
    assert_int_equal(s->robot_def->draw(s->robot, state, &sink), AM_OK);
}

static size_t module_index(const am_session *s, const char *id)
{
    for (size_t m = 0; m < s->n_modules; m++)
        if (strcmp(s->modules[m].id, id) == 0)
            return m;
    fail_msg("no module %s", id);
    return 0;
}

/* The draw hook draws the ground, the terrain's 6 segments, the 3 rocks and
 * the rover's 5 bodies (chassis, 2 wheels, 2 arm links as outlines); with
 * the body still, deploying the arm changes the arm links' drawing and
 * nothing else. */
static void test_draw_hook(void **state)
{
    (void)state;
    am_session s;
    am_test_open_session(&s, "tasks/rover_one_sample.yaml", 0);
    const am_robot_def *d = s.robot_def;
    assert_true(d->header.size >= offsetof(am_robot_def, draw) + sizeof d->draw);
    assert_non_null(d->draw);
    size_t ss = d->state_size(s.robot);
    char *a = calloc(1, ss), *b = calloc(1, ss);
    assert_non_null(a);
    assert_non_null(b);
    am_error err = {0};
    assert_int_equal(d->start_state(s.robot, a, &err), AM_OK);
    drawing start, stowed, deployed;
    draw(&s, a, &start);
    assert_int_equal(start.segments, 6);      /* the terrain chain */
    assert_int_equal(start.circles, 3 + 2);   /* rocks, wheels */
    assert_int_equal(start.polygons, 1 + 3);  /* the ground; chassis, two links */
    /* Drive forward until the arm can be deployed to rock 3 (13 steps on
     * this task), then deploy it there. */
    size_t fwd = module_index(&s, "001"), to3 = module_index(&s, "103");
    am_step step = {0};
    int steps = 0;
    for (;;) {
        assert_true(++steps < 30);
        assert_int_equal(d->apply(s.robot, a, to3, b, &step), AM_OK);
        if (step.ok)
            break;
        assert_int_equal(d->apply(s.robot, a, fwd, b, &step), AM_OK);
        assert_true(step.ok);
        memcpy(a, b, ss);
    }
    draw(&s, a, &stowed);
    draw(&s, b, &deployed);
    assert_int_equal(deployed.n, stowed.n);
    size_t changed = 0;
    for (size_t i = 0; i < stowed.n; i++)
        if (!same(&stowed.shape[i], &deployed.shape[i])) {
            changed++;
            assert_true(i >= stowed.n - 2); /* the arm links, drawn last */
        }
    assert_int_equal(changed, 2);
    /* And the drive moved the rover: the chassis (after the wheels) moved. */
    size_t chassis = start.n - 5;
    assert_int_equal(start.shape[chassis].kind, DRAWN_POLYGON);
    assert_false(same(&start.shape[chassis], &stowed.shape[chassis]));
    free(a);
    free(b);
    am_session_close(&s);
}

/* The text between the first `open` and the next `close` after it. */
static char *between(const char *text, const char *open, const char *close)
{
    const char *p = strstr(text, open);
    if (!p)
        fail_msg("no %s", open);
    p += strlen(open);
    const char *e = strstr(p, close);
    assert_non_null(e);
    char *out = malloc((size_t)(e - p) + 1);
    assert_non_null(out);
    memcpy(out, p, (size_t)(e - p));
    out[e - p] = '\0';
    return out;
}

static size_t count(const char *text, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(text, needle); p; p = strstr(p + 1, needle))
        n++;
    return n;
}

/* --report on a rover plan draws the scene: plan.svg, the world (ground,
 * terrain, rocks) drawn once and the rover in the robot group, the page's
 * width for the flat world. */
static void test_report_draws_the_rover(void **state)
{
    (void)state;
    char plan[512], dir[512], path[600];
    am_test_tmp_path(plan, sizeof plan, "rover_report.plan.yaml");
    am_test_tmp_path(dir, sizeof dir, "rover_report");
    const char *args[] = {"-t", "tasks/rover_one_sample.yaml", "--planner", "bfs", "--no-lcm",
                          "--report", dir, NULL};
    if (amplan(plan, args) != 0)
        fail_msg("amplan: %s", r.err);
    snprintf(path, sizeof path, "%s/plan.svg", dir);
    char *svg = am_test_slurp(path);
    assert_non_null(svg);
    assert_true(strncmp(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"strobe\"", 51) == 0);
    free(svg);
    snprintf(path, sizeof path, "%s/index.html", dir);
    char *html = am_test_slurp(path);
    assert_non_null(html);
    assert_null(strstr(html, "id=\"no-scene\""));
    char *world = between(html, "<g id=\"world\">", "</g>");
    assert_int_equal(count(world, "<line"), 6);   /* the terrain */
    assert_int_equal(count(world, "<circle"), 3); /* the rocks */
    assert_int_equal(count(world, "<path"), 1);   /* the ground */
    char *robot = between(html, "<g id=\"robot\" data-step=\"0\">", "</g>");
    assert_int_equal(count(robot, "<path"), 3);   /* chassis, two arm links */
    assert_int_equal(count(robot, "<circle"), 2); /* wheels */
    /* 5 m by 0.6 m: wider than the 560 px a tall world gets. */
    char *head = between(html, "id=\"scene\" viewBox=\"0 0 ", "\"");
    double w = 0, h = 0;
    assert_int_equal(sscanf(head, "%lf %lf", &w, &h), 2);
    assert_true(w > 1000 && h > 150);
    free(head);
    free(world);
    free(robot);
    free(html);
    const char *const files[] = {"index.html", "plan.svg", "torque.svg", "fitness.svg"};
    for (size_t i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        remove(path);
    }
    rmdir(dir);
    remove(plan);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bfs_plans_one_sample),
        cmocka_unit_test(test_bfs_plans_two_samples_on_the_slope),
        cmocka_unit_test(test_ga_plans_one_sample),
        cmocka_unit_test(test_heavy_sample_at_full_reach_tips_the_rover),
        cmocka_unit_test(test_power_limits_the_climb),
        cmocka_unit_test(test_bad_tasks_say_file_line_col),
        cmocka_unit_test(test_draw_hook),
        cmocka_unit_test(test_report_draws_the_rover),
    };
    return cmocka_run_group_tests_name("rover", tests, NULL, NULL);
}
