/* The astar planner on a mock search: grid worlds with walls, four moves,
 * the Manhattan distance as the heuristic and a peak torque per cell.
 * Checks, against a breadth-first oracle computed here: the shortest plan
 * at w = 1, a plan within its reported bound at w > 1, the anytime plans
 * getting shorter in order, the "no plan" proof and its count, the budget
 * and interrupt messages, the least-peak objective where the shortest plan
 * is not the least-peak one, and an API table older than ABI 1.3. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <amplan/planner.h>

const am_plugin_header *amplan_plugin(uint32_t index);

#define W 10
#define H 7
#define MAX_REPORTS 64

/* Rows from y = H-1 (top) down to y = 0. S start, G goal, # wall; digits
 * 1..9 are free cells whose state peaks at that many N*m (others at 1). */

/* A maze whose straight way is blocked: h (Manhattan) leads into the dead
 * end under the wall, so weighted plans are longer than the shortest. */
static const char *const maze[H] = {
    "..........",
    ".########.",
    ".#......#.",
    ".#.####.#.",
    ".#.#G.#.#.",
    "...#..#...",
    "S..#......",
};

/* G walled in. */
static const char *const walled[H] = {
    "..........",
    "..........",
    "....###...",
    "....#G#...",
    "....###...",
    "..........",
    "S.........",
};

/* The short way (along the bottom) crosses a 9; the way round, over the
 * top row, peaks at 2 and is longer (the oracle says how long). */
static const char *const peaks[H] = {
    "2222222222",
    ".########.",
    ".#......#.",
    ".#......#.",
    ".#......#.",
    ".########.",
    "S...9....G",
};

typedef struct cell {
    int32_t x, y;
} cell;

struct am_search {
    const char *const *map;
    int stop_after;      /* should_stop() true after this many calls; -1 never */
    int stop_calls;
    int evaluate_calls;
    int no_heuristic;    /* heuristic() answers 0 */
    size_t n_reports;
    am_progress_report reports[MAX_REPORTS];
};

static char at(const char *const *m, int x, int y) { return m[H - 1 - y][x]; }

static int is_free(const char *const *m, int x, int y)
{
    return x >= 0 && x < W && y >= 0 && y < H && at(m, x, y) != '#';
}

static void find(const char *const *m, char c, int *x, int *y)
{
    for (int yy = 0; yy < H; yy++)
        for (int xx = 0; xx < W; xx++)
            if (at(m, xx, yy) == c) {
                *x = xx;
                *y = yy;
                return;
            }
    fail_msg("no '%c' in the map", c);
}

static double peak_of(const char *const *m, int x, int y)
{
    char c = at(m, x, y);
    return c >= '1' && c <= '9' ? (double)(c - '0') : 1.0;
}

static const int dx[4] = {0, 1, 0, -1}, dy[4] = {1, 0, -1, 0};

static size_t mock_n_modules(am_search *s) { (void)s; return 4; }
static void mock_module_info(am_search *s, uint32_t m, am_module_info *out)
{
    (void)s;
    memset(out, 0, sizeof *out);
    snprintf(out->id, sizeof out->id, "%c", "NESW"[m]);
    snprintf(out->name, sizeof out->name, "%c", "NESW"[m]);
}
static uint64_t mock_seed(am_search *s) { (void)s; return 1; }
static size_t mock_state_size(am_search *s) { (void)s; return sizeof(cell); }
static size_t mock_key_size(am_search *s) { (void)s; return sizeof(cell); }

static am_status mock_start(am_search *s, void *state, am_error *err)
{
    (void)err;
    cell c;
    find(s->map, 'S', &c.x, &c.y);
    memcpy(state, &c, sizeof c);
    return AM_OK;
}

static am_status mock_step_peak(am_search *s, const void *state, uint32_t m, void *next,
                                int *ok, int *goal, double *peak, am_error *err)
{
    (void)err;
    cell c;
    memcpy(&c, state, sizeof c);
    cell n = {c.x + dx[m], c.y + dy[m]};
    *ok = m < 4 && is_free(s->map, n.x, n.y);
    if (!*ok)
        n = c;
    *goal = *ok && at(s->map, n.x, n.y) == 'G';
    *peak = *ok ? peak_of(s->map, n.x, n.y) : 0;
    memcpy(next, &n, sizeof n);
    return AM_OK;
}

static am_status mock_step(am_search *s, const void *state, uint32_t m, void *next, int *ok,
                           int *goal, am_error *err)
{
    double peak;
    return mock_step_peak(s, state, m, next, ok, goal, &peak, err);
}

static void mock_key(am_search *s, const void *state, void *key)
{
    (void)s;
    memcpy(key, state, sizeof(cell));
}

static size_t mock_admitted(am_search *s, const void *state, uint32_t *out)
{
    (void)s, (void)state;
    for (uint32_t m = 0; m < 4; m++)
        out[m] = m;
    return 4;
}

/* The plan's figures: its length and its peak, walked on the map. */
static am_status mock_evaluate(am_search *s, size_t n, const uint32_t *const *plans,
                               const size_t *lengths, am_eval *out, am_error *err)
{
    s->evaluate_calls++;
    for (size_t i = 0; i < n; i++) {
        memset(&out[i], 0, sizeof out[i]);
        cell c, nx;
        mock_start(s, &c, err);
        for (size_t k = 0; k < lengths[i]; k++) {
            int ok, goal;
            double pk;
            mock_step_peak(s, &c, plans[i][k], &nx, &ok, &goal, &pk, err);
            if (!ok) {
                out[i].failed = 1;
                break;
            }
            c = nx;
            out[i].used = k + 1;
            out[i].reached = goal;
            if (pk > out[i].peak_torque)
                out[i].peak_torque = pk;
        }
    }
    return AM_OK;
}

static void mock_report(am_search *s, const am_progress_report *r)
{
    if (s->n_reports < MAX_REPORTS)
        s->reports[s->n_reports] = *r;
    s->n_reports++;
}

static int mock_should_stop(am_search *s)
{
    return ++s->stop_calls > s->stop_after && s->stop_after >= 0;
}

static uint64_t mock_evaluations(am_search *s) { return (uint64_t)s->evaluate_calls; }

static double mock_heuristic(am_search *s, const void *state)
{
    if (s->no_heuristic)
        return 0;
    cell c;
    memcpy(&c, state, sizeof c);
    int gx, gy;
    find(s->map, 'G', &gx, &gy);
    return fabs((double)(gx - c.x)) + fabs((double)(gy - c.y));
}

static const am_search_api mock_api = {
    .size = sizeof(am_search_api),
    .n_modules = mock_n_modules,
    .module_info = mock_module_info,
    .seed = mock_seed,
    .evaluate = mock_evaluate,
    .state_size = mock_state_size,
    .key_size = mock_key_size,
    .start = mock_start,
    .step = mock_step,
    .key = mock_key,
    .admitted = mock_admitted,
    .report = mock_report,
    .should_stop = mock_should_stop,
    .evaluations = mock_evaluations,
    .heuristic = mock_heuristic,
    .step_peak = mock_step_peak,
};

/* The oracle: breadth-first distances from S over cells whose peak is at
 * most cap; the goal's, or -1 if unreachable. *reachable: cells reached. */
static int oracle(const char *const *m, double cap, int *reachable)
{
    int dist[W * H], queue[W * H], head = 0, tail = 0, sx, sy;
    for (int i = 0; i < W * H; i++)
        dist[i] = -1;
    find(m, 'S', &sx, &sy);
    dist[sy * W + sx] = 0;
    queue[tail++] = sy * W + sx;
    int goal = -1;
    while (head < tail) {
        int c = queue[head++], x = c % W, y = c / W;
        if (at(m, x, y) == 'G' && goal < 0)
            goal = dist[c];
        for (int k = 0; k < 4; k++) {
            int nx = x + dx[k], ny = y + dy[k];
            if (!is_free(m, nx, ny) || dist[ny * W + nx] >= 0 || peak_of(m, nx, ny) > cap)
                continue;
            dist[ny * W + nx] = dist[c] + 1;
            queue[tail++] = ny * W + nx;
        }
    }
    if (reachable)
        *reachable = tail;
    return goal;
}

typedef struct outcome {
    am_status st;
    am_error err;
    uint32_t plan[256];
    size_t length;
} outcome;

/* Run astar with parameters {max_states, weight, weight_step, objective,
 * anytime} on world s. */
static void run(am_search *s, double max_states, double weight, int anytime, const char *objective,
                outcome *o)
{
    const am_plugin_header *h = amplan_plugin(0);
    assert_non_null(h);
    assert_string_equal(h->name, "astar");
    const am_planner_def *d = (const am_planner_def *)h;
    am_param_value v[5] = {{max_states, NULL}, {weight, NULL}, {0.5, NULL}, {0, objective},
                           {anytime, NULL}};
    am_params p = {5, v};
    void *inst = NULL;
    am_error cerr = {0};
    assert_int_equal(d->create(NULL, &p, &inst, &cerr), AM_OK);
    memset(o, 0, sizeof *o);
    o->st = d->run(inst, &mock_api, s, o->plan, 256, &o->length, &o->err);
    d->destroy(inst);
}

static void world(am_search *s, const char *const *map)
{
    memset(s, 0, sizeof *s);
    s->map = map;
    s->stop_after = -1;
}

/* Walk plan on the map: it must reach G; returns its peak. */
static double check_reaches(const char *const *map, const outcome *o)
{
    am_search s;
    world(&s, map);
    const uint32_t *plans[1] = {o->plan};
    am_eval e;
    am_error err;
    mock_evaluate(&s, 1, plans, &o->length, &e, &err);
    assert_false(e.failed);
    assert_true(e.reached);
    assert_int_equal(e.used, o->length);
    return e.peak_torque;
}

static void test_shortest_at_weight_one(void **state)
{
    (void)state;
    am_search s;
    world(&s, maze);
    outcome o;
    run(&s, 1e6, 1, 1, "length", &o);
    assert_int_equal(o.st, AM_OK);
    check_reaches(maze, &o);
    assert_int_equal(o.length, (size_t)oracle(maze, INFINITY, NULL));
    assert_non_null(strstr(o.err.msg, "a shortest plan"));
}

/* Without the heuristic (a robot without the hook): uniform cost, still
 * the shortest. */
static void test_shortest_without_heuristic(void **state)
{
    (void)state;
    am_search s;
    world(&s, maze);
    s.no_heuristic = 1;
    outcome o;
    run(&s, 1e6, 3, 1, "length", &o);
    assert_int_equal(o.st, AM_OK);
    assert_int_equal(o.length, (size_t)oracle(maze, INFINITY, NULL));
}

/* w = 3, not anytime: the first plan, and a bound that holds for it. */
static void test_bound_at_weight_three(void **state)
{
    (void)state;
    am_search s;
    world(&s, maze);
    outcome o;
    run(&s, 1e6, 3, 0, "length", &o);
    assert_int_equal(o.st, AM_OK);
    check_reaches(maze, &o);
    const int shortest = oracle(maze, INFINITY, NULL);
    assert_true((int)o.length >= shortest);
    const char *p = strstr(o.err.msg, "within ");
    assert_non_null(p);
    double bound = 0;
    int least = 0;
    assert_int_equal(sscanf(p, "within %lf x of the shortest (which has at least %d)", &bound,
                            &least), 2);
    assert_true(least <= shortest);                          /* a lower bound */
    assert_true((double)o.length <= bound * shortest + 1e-9); /* the bound holds */
    assert_true(bound >= 1);
}

/* Anytime: every plan reported reaches the goal and is shorter than the
 * one before; the last is the shortest. */
static void test_anytime_improves_in_order(void **state)
{
    (void)state;
    am_search s;
    world(&s, maze);
    outcome o;
    run(&s, 1e6, 3, 1, "length", &o);
    assert_int_equal(o.st, AM_OK);
    size_t prev = SIZE_MAX, n_plans = 0;
    for (size_t i = 0; i < s.n_reports && i < MAX_REPORTS; i++) {
        const am_progress_report *r = &s.reports[i];
        if (!r->best_eval.reached)
            continue;
        assert_true(r->best_length < prev);
        assert_true(r->best == -(double)r->best_length); /* best rises as plans shorten */
        prev = r->best_length;
        n_plans++;
    }
    assert_true(n_plans >= 1);
    assert_int_equal(prev, o.length);
    assert_int_equal(o.length, (size_t)oracle(maze, INFINITY, NULL));
}

static void test_no_plan_proof(void **state)
{
    (void)state;
    am_search s;
    world(&s, walled);
    outcome o;
    run(&s, 1e6, 3, 1, "length", &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_int_equal(o.length, 0);
    int reachable = 0;
    assert_int_equal(oracle(walled, INFINITY, &reachable), -1);
    char want[128];
    snprintf(want, sizeof want, "no plan: %d states explored, none reaches the goal", reachable);
    assert_string_equal(o.err.msg, want);
}

static void test_budget_and_interrupt(void **state)
{
    (void)state;
    am_search s;
    world(&s, walled);
    outcome o;
    run(&s, 10, 1, 1, "length", &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_string_equal(o.err.msg, "no plan found: the budget of 10 states ran out; this is no "
                                   "proof that none exists");
    world(&s, walled);
    s.stop_after = 3;
    run(&s, 1e6, 1, 1, "length", &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_non_null(strstr(o.err.msg, "no plan found: interrupted"));
    /* Interrupted after a first plan (at the last call of a whole run):
     * that plan, with its bound. */
    world(&s, maze);
    run(&s, 1e6, 3, 1, "length", &o);
    const int calls = s.stop_calls;
    world(&s, maze);
    s.stop_after = calls - 1;
    run(&s, 1e6, 3, 1, "length", &o);
    assert_int_equal(o.st, AM_OK);
    check_reaches(maze, &o);
    assert_non_null(strstr(o.err.msg, "was interrupted"));
    /* The budget spent after a first plan (one state short of the whole
     * run's): that plan, with a bound that still holds. */
    world(&s, maze);
    run(&s, 1e6, 3, 1, "length", &o);
    const char *n = strrchr(o.err.msg, ';');
    assert_non_null(n);
    const double total = strtod(n + 1, NULL);
    world(&s, maze);
    run(&s, total - 1, 3, 1, "length", &o);
    assert_int_equal(o.st, AM_OK);
    check_reaches(maze, &o);
    assert_non_null(strstr(o.err.msg, "ran out of its state budget"));
    const char *p = strstr(o.err.msg, "within ");
    if (p) { /* else "a shortest plan": proved before the budget ran out */
        double bound = 0;
        assert_int_equal(sscanf(p, "within %lf x", &bound), 1);
        assert_true((double)o.length <= bound * oracle(maze, INFINITY, NULL) + 1e-9);
    }
}

/* The least peak (2) by the way round, not the shortest way (peak 9); the
 * fewest modules at that peak. */
static void test_peak_objective(void **state)
{
    (void)state;
    am_search s;
    world(&s, peaks);
    outcome shortest;
    run(&s, 1e6, 1, 1, "length", &shortest);
    assert_int_equal(shortest.st, AM_OK);
    assert_true(check_reaches(peaks, &shortest) == 9.0);

    world(&s, peaks);
    outcome o;
    run(&s, 1e6, 3, 1, "peak", &o);
    assert_int_equal(o.st, AM_OK);
    assert_true(check_reaches(peaks, &o) == 2.0);
    assert_int_equal(o.length, (size_t)oracle(peaks, 2.0, NULL));
    assert_true(o.length > shortest.length);
    assert_non_null(strstr(o.err.msg, "least peak torque 2 N*m, certified"));
    assert_non_null(strstr(o.err.msg, "(proved)"));
}

static void test_old_api_and_bad_parameters(void **state)
{
    (void)state;
    const am_planner_def *d = (const am_planner_def *)amplan_plugin(0);
    am_search_api old = mock_api;
    old.size = (uint32_t)offsetof(am_search_api, heuristic);
    am_param_value v[5] = {{100, NULL}, {1, NULL}, {0.5, NULL}, {0, "length"}, {1, NULL}};
    am_params p = {5, v};
    void *inst = NULL;
    am_error err = {0};
    assert_int_equal(d->create(NULL, &p, &inst, &err), AM_OK);
    am_search s;
    world(&s, maze);
    uint32_t plan[8];
    size_t len = 1;
    assert_int_equal(d->run(inst, &old, &s, plan, 8, &len, &err), AM_ERR_PLUGIN);
    assert_non_null(strstr(err.msg, "too old"));
    assert_int_equal(len, 0);
    d->destroy(inst);
    v[3].str = "shortest\x1b";
    assert_int_equal(d->create(NULL, &p, &inst, &err), AM_ERR_INPUT);
    assert_string_equal(err.msg, "astar: objective must be 'length' or 'peak', got 'shortest?'");
    assert_null(inst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shortest_at_weight_one),
        cmocka_unit_test(test_shortest_without_heuristic),
        cmocka_unit_test(test_bound_at_weight_three),
        cmocka_unit_test(test_anytime_improves_in_order),
        cmocka_unit_test(test_no_plan_proof),
        cmocka_unit_test(test_budget_and_interrupt),
        cmocka_unit_test(test_peak_objective),
        cmocka_unit_test(test_old_api_and_bad_parameters),
    };
    return cmocka_run_group_tests_name("planner_astar", tests, NULL, NULL);
}
