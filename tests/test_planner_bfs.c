/* The bfs planner on a mock search: a grid world of 8 x 6 cells drawn below,
 * four moves (N, E, S, W), a "noop" that is admitted but always fails and a
 * "teleport" to the goal that is never admitted. Checks shortest plans, the
 * exhaustion proof and its count, the budget, depth and interrupt messages,
 * duplicate detection by key (8-byte keys, and 64-byte keys that share their
 * first 56 bytes), the key set itself, admission, reports and error paths. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include <amplan/planner.h>

#include "../plugins/shared/key_set.h"

const am_plugin_header *amplan_plugin(uint32_t index);

#define W 8
#define H 6
enum { MOD_N, MOD_E, MOD_S, MOD_W, MOD_NOOP, MOD_TELEPORT, N_MODS };
static const int mod_dx[4] = {0, 1, 0, -1};
static const int mod_dy[4] = {1, 0, -1, 0};

/* Rows from y = 5 (top) down to y = 0; x grows to the right.
 * S start, G goal, # wall. */

/* The only way to G (7,0) is down column 7, reached along the top row; the
 * dead ends (5,0), (5,2) and (6,3) lead nowhere. By hand, the one shortest
 * path: N x5 up column 0, E x2 to (2,5), S x2 to (2,3), E x2 to (4,3),
 * N x2 to (4,5), E x3 to (7,5), S x5 to (7,0): 21 moves. */
static const char *const maze[H] = {
    "...#....",
    ".#.#.##.",
    ".#...#..",
    ".####.#.",
    "......#.",
    "S####.#G",
};
#define MAZE_DIST 21

/* G (2,3) is walled in by (1,3), (3,3), (2,4), (2,2); the free cell (7,5)
 * is walled in by (6,5), (7,4). Reachable from S, by hand: 48 cells - 7
 * walls - G - (7,5) = 39 (the start included). */
static const char *const walled[H] = {
    "......#.",
    ".##....#",
    ".#G#....",
    "..#.....",
    "........",
    "S.......",
};
#define WALLED_REACHABLE 39

/* An open grid: many shortest plans, so many duplicate states. */
static const char *const open_grid[H] = {
    "........",
    "........",
    "...G....",
    "........",
    "........",
    "S.......",
};

/* The search state: a cell, plus a step count that differs between paths
 * to the same cell. The key is the cell only, so duplicates can be found by
 * key but not by comparing state bytes. */
typedef struct cell_state {
    int32_t x, y;
    uint32_t steps;
} cell_state;

typedef struct cell_key {
    int32_t x, y;
} cell_key;

#define MAX_REPORTS 64

struct am_search {
    const char *const *map;
    size_t key_size;        /* what key_size() answers */
    int long_keys;          /* keys of LONG_KEY bytes: a common prefix, then the cell */
    int stop_after;         /* should_stop() is true from call stop_after + 1; -1: never */
    int fail_step_at_call;  /* step() fails on this call (1-based); 0: never */
    /* What the planner did. */
    int stop_calls;
    int admitted_calls;
    int step_calls;
    int noop_steps;
    int not_admitted_steps;
    int bad_states;         /* step() or admitted() given a state that is no free cell */
    int evaluate_calls;
    int expanded[W * H];    /* admitted() calls per cell */
    size_t n_reports;
    int bad_reports;        /* reports whose generation is not the count before */
    am_progress_report reports[MAX_REPORTS];
    uint32_t report_plan[MAX_REPORTS][64];
};

static char cell_at(const char *const *map, int x, int y) { return map[H - 1 - y][x]; }

/* With map NULL the world is an empty BIG x BIG square without a goal: big
 * enough that the planner's tables must grow many times. */
#define BIG 300

static int is_free(const char *const *map, int x, int y)
{
    if (!map)
        return x >= 0 && x < BIG && y >= 0 && y < BIG;
    return x >= 0 && x < W && y >= 0 && y < H && cell_at(map, x, y) != '#';
}

static void find_cell(const char *const *map, char c, int *x, int *y)
{
    for (int yy = 0; yy < H; yy++)
        for (int xx = 0; xx < W; xx++)
            if (cell_at(map, xx, yy) == c) {
                *x = xx;
                *y = yy;
                return;
            }
    fail_msg("no '%c' in the map", c);
}

static size_t mock_n_modules(am_search *s)
{
    (void)s;
    return N_MODS;
}

static void mock_module_info(am_search *s, uint32_t m, am_module_info *out)
{
    (void)s;
    static const char *const ids[N_MODS] = {"N", "E", "S", "W", "noop", "teleport"};
    memset(out, 0, sizeof *out);
    snprintf(out->id, sizeof out->id, "%s", ids[m]);
    snprintf(out->name, sizeof out->name, "%s", ids[m]);
}

static uint64_t mock_seed(am_search *s)
{
    (void)s;
    return 1;
}

static am_status mock_evaluate(am_search *s, size_t n, const uint32_t *const *plans,
                               const size_t *lengths, am_eval *out, am_error *err)
{
    (void)n, (void)plans, (void)lengths, (void)out;
    s->evaluate_calls++;
    snprintf(err->msg, sizeof err->msg, "the mock evaluates nothing");
    return err->code = AM_ERR_INTERNAL;
}

static size_t mock_state_size(am_search *s)
{
    (void)s;
    return sizeof(cell_state);
}

static size_t mock_key_size(am_search *s) { return s->key_size; }

static am_status mock_start(am_search *s, void *state, am_error *err)
{
    (void)err;
    cell_state c = {0, 0, 0};
    int x = 0, y = 0;
    if (s->map)
        find_cell(s->map, 'S', &x, &y);
    c.x = x;
    c.y = y;
    memcpy(state, &c, sizeof c);
    return AM_OK;
}

static size_t mock_admitted(am_search *s, const void *state, uint32_t *out)
{
    cell_state c;
    memcpy(&c, state, sizeof c);
    s->admitted_calls++;
    if (!is_free(s->map, c.x, c.y))
        s->bad_states++;
    else if (s->map)
        s->expanded[c.y * W + c.x]++;
    /* Every module but the teleport, ascending. */
    for (uint32_t m = 0; m < MOD_TELEPORT; m++)
        out[m] = m;
    return MOD_TELEPORT;
}

/* The cell a move leads to, with the mock's rules (walls and the border
 * stop a move); 0 when the move fails. */
static int mock_move(const char *const *map, const cell_state *c, uint32_t m, cell_state *n)
{
    *n = *c;
    if (m >= 4)
        return 0;
    int x = c->x + mod_dx[m], y = c->y + mod_dy[m];
    if (!is_free(map, x, y))
        return 0;
    n->x = x;
    n->y = y;
    n->steps = c->steps + 1;
    return 1;
}

static am_status mock_step(am_search *s, const void *state, uint32_t module, void *next, int *ok,
                           int *goal, am_error *err)
{
    cell_state c, n;
    memcpy(&c, state, sizeof c);
    s->step_calls++;
    if (s->fail_step_at_call && s->step_calls == s->fail_step_at_call) {
        snprintf(err->msg, sizeof err->msg, "mock: the simulation broke");
        return err->code = AM_ERR_PLUGIN;
    }
    if (!is_free(s->map, c.x, c.y))
        s->bad_states++;
    if (module >= MOD_TELEPORT)
        s->not_admitted_steps++; /* admitted() never lists it */
    *ok = 0;
    *goal = 0;
    if (module == MOD_NOOP) {
        s->noop_steps++;
        memcpy(next, state, sizeof c);
        return AM_OK;
    }
    if (module == MOD_TELEPORT) {
        int gx = BIG, gy = BIG;
        if (s->map)
            find_cell(s->map, 'G', &gx, &gy);
        n = c;
        n.x = gx;
        n.y = gy;
        *ok = *goal = 1;
    } else {
        *ok = mock_move(s->map, &c, module, &n);
        *goal = *ok && s->map && cell_at(s->map, n.x, n.y) == 'G';
    }
    memcpy(next, &n, sizeof n);
    return AM_OK;
}

/* Long keys: LONG_KEY bytes that agree in all but their last 8 (the cell),
 * as a robot's key whose leading fields rarely change would. */
#define LONG_KEY 64

static void mock_key(am_search *s, const void *state, void *key)
{
    cell_state c;
    memcpy(&c, state, sizeof c);
    cell_key k = {c.x, c.y};
    if (s->long_keys) {
        memset(key, 0xa5, LONG_KEY - sizeof k);
        memcpy((unsigned char *)key + LONG_KEY - sizeof k, &k, sizeof k);
        return;
    }
    memcpy(key, &k, s->key_size < sizeof k ? s->key_size : sizeof k);
}

static void mock_report(am_search *s, const am_progress_report *r)
{
    /* Only the first MAX_REPORTS are kept; all are counted. */
    if (s->n_reports < MAX_REPORTS) {
        s->reports[s->n_reports] = *r;
        if (r->best_length && r->best_length <= 64)
            memcpy(s->report_plan[s->n_reports], r->best_plan,
                   r->best_length * sizeof *r->best_plan);
    }
    if (r->generation != s->n_reports)
        s->bad_reports++;
    s->n_reports++;
}

static int mock_should_stop(am_search *s)
{
    s->stop_calls++;
    return s->stop_after >= 0 && s->stop_calls > s->stop_after;
}

static uint64_t mock_evaluations(am_search *s) { return (uint64_t)s->step_calls; }

/* Designated, so fields appended to the table later stay NULL: the planner
 * uses none of them. */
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
};

static void mock_init(am_search *s, const char *const *map)
{
    memset(s, 0, sizeof *s);
    s->map = map;
    s->key_size = sizeof(cell_key);
    s->stop_after = -1;
}

/* Replay plan on map from S; returns the number of feasible moves before the
 * first failure, the final cell in *end. */
static size_t replay(const char *const *map, const uint32_t *plan, size_t n, cell_state *end)
{
    cell_state c = {0, 0, 0};
    int x, y;
    find_cell(map, 'S', &x, &y);
    c.x = x;
    c.y = y;
    size_t i = 0;
    for (; i < n; i++) {
        cell_state next;
        if (!mock_move(map, &c, plan[i], &next))
            break;
        c = next;
    }
    *end = c;
    return i;
}

static const am_planner_def *bfs_def(void)
{
    const am_plugin_header *h = amplan_plugin(0);
    assert_non_null(h);
    assert_int_equal(h->kind, AM_KIND_PLANNER);
    assert_true(h->size >= sizeof(am_planner_def));
    return (const am_planner_def *)h;
}

typedef struct outcome {
    am_status st;
    size_t length;
    uint32_t plan[1024];
    am_error err;
} outcome;

/* Create a bfs instance with the given parameters, run it on s, destroy it. */
static void run_bfs(am_search *s, double max_states, double max_depth, size_t cap, outcome *o)
{
    const am_planner_def *d = bfs_def();
    am_param_value v[2] = {{max_states, NULL}, {max_depth, NULL}};
    am_params p = {2, v};
    am_error err;
    memset(&err, 0, sizeof err);
    void *inst = NULL;
    assert_int_equal(d->create(NULL, &p, &inst, &err), AM_OK);
    memset(o, 0, sizeof *o);
    o->length = 999;
    assert_true(cap <= 1024);
    o->st = d->run(inst, &mock_api, s, o->plan, cap, &o->length, &o->err);
    d->destroy(inst);
}

/* ---- tests ------------------------------------------------------------------------- */

static void test_descriptor(void **state)
{
    (void)state;
    const am_planner_def *d = bfs_def();
    assert_string_equal(d->header.name, "bfs");
    assert_int_equal(d->header.abi_major, AM_ABI_MAJOR);
    assert_int_equal(d->header.n_params, 2);
    assert_string_equal(d->header.params[0].name, "max_states");
    assert_int_equal(d->header.params[0].type, AM_PARAM_INT);
    assert_true(d->header.params[0].def == 2000000);
    assert_string_equal(d->header.params[1].name, "max_depth");
    assert_int_equal(d->header.params[1].type, AM_PARAM_INT);
    assert_true(d->header.params[1].def == 0);
    assert_null(amplan_plugin(1));
    d->destroy(NULL);

    /* A bad value is refused with the parameter's name. */
    am_param_value v[2] = {{0.5, NULL}, {0, NULL}};
    am_params p = {2, v};
    am_error err;
    memset(&err, 0, sizeof err);
    void *inst = (void *)1;
    assert_int_equal(d->create(NULL, &p, &inst, &err), AM_ERR_INPUT);
    assert_null(inst);
    assert_non_null(strstr(err.msg, "max_states"));
}

static void test_shortest_plan(void **state)
{
    (void)state;
    am_search s;
    mock_init(&s, maze);
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_OK);
    assert_int_equal(o.length, MAZE_DIST);
    const uint32_t want[MAZE_DIST] = {
        MOD_N, MOD_N, MOD_N, MOD_N, MOD_N, MOD_E, MOD_E, MOD_S, MOD_S, MOD_E, MOD_E,
        MOD_N, MOD_N, MOD_E, MOD_E, MOD_E, MOD_S, MOD_S, MOD_S, MOD_S, MOD_S,
    };
    assert_memory_equal(o.plan, want, sizeof want);
    cell_state end;
    assert_int_equal(replay(maze, o.plan, o.length, &end), MAZE_DIST);
    assert_int_equal(cell_at(maze, end.x, end.y), 'G');
    assert_int_equal(s.bad_states, 0);
    assert_int_equal(s.evaluate_calls, 0);

    /* One report per level, depths 0..21 in order, each with a feasible
     * plan of that many modules; the last one is the plan found. */
    assert_int_equal(s.n_reports, MAZE_DIST + 1);
    assert_int_equal(s.bad_reports, 0);
    for (size_t i = 0; i < s.n_reports; i++) {
        const am_progress_report *r = &s.reports[i];
        assert_int_equal(r->generation, i);
        assert_int_equal(r->best_length, i);
        assert_true(r->best == 0 && r->mean == 0 && r->worst == 0);
        assert_int_equal(r->best_eval.used, i);
        assert_int_equal(r->best_eval.failed, 0);
        assert_int_equal(r->best_eval.reached, i == MAZE_DIST);
        assert_int_equal(replay(maze, s.report_plan[i], i, &end), i);
    }
    assert_memory_equal(s.report_plan[MAZE_DIST], want, sizeof want);
}

static void test_open_grid_shortest_and_repeatable(void **state)
{
    (void)state;
    /* S (0,0) to G (3,3): Manhattan distance 6, no walls in the way. */
    am_search s;
    mock_init(&s, open_grid);
    outcome a, b;
    run_bfs(&s, 2000000, 0, 64, &a);
    assert_int_equal(a.st, AM_OK);
    assert_int_equal(a.length, 6);
    cell_state end;
    assert_int_equal(replay(open_grid, a.plan, a.length, &end), 6);
    assert_int_equal(cell_at(open_grid, end.x, end.y), 'G');
    mock_init(&s, open_grid);
    run_bfs(&s, 2000000, 0, 64, &b);
    assert_int_equal(b.st, AM_OK);
    assert_int_equal(b.length, a.length);
    assert_memory_equal(a.plan, b.plan, a.length * sizeof a.plan[0]);
}

static void test_unreachable_goal(void **state)
{
    (void)state;
    am_search s;
    mock_init(&s, walled);
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_int_equal(o.err.code, AM_NO_PLAN);
    assert_string_equal(o.err.msg, "no plan: 39 states explored, none reaches the goal");
    assert_int_equal(o.length, 0); /* the empty plan, documented */
    assert_int_equal(s.bad_states, 0);
}

static void test_duplicates_detected(void **state)
{
    (void)state;
    am_search s;
    mock_init(&s, walled);
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    /* Every reachable cell expanded exactly once, though states reaching it
     * by different paths differ in their bytes (steps); no other cell. */
    assert_int_equal(s.admitted_calls, WALLED_REACHABLE);
    int reached = 0;
    for (int i = 0; i < W * H; i++) {
        assert_true(s.expanded[i] <= 1);
        reached += s.expanded[i];
    }
    assert_int_equal(reached, WALLED_REACHABLE);
    assert_int_equal(s.expanded[5 * W + 7], 0); /* the walled-in free cell */

    /* The open grid, where many paths meet: no cell expanded twice. */
    mock_init(&s, open_grid);
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_OK);
    for (int i = 0; i < W * H; i++)
        assert_true(s.expanded[i] <= 1);
}

static void long_key_init(am_search *s, const char *const *map)
{
    mock_init(s, map);
    s->long_keys = 1;
    s->key_size = LONG_KEY;
}

/* Keys longer than 8 bytes that share their first LONG_KEY - 8: every
 * distinct key is a distinct state (a set comparing a prefix would merge
 * them), and equal keys are still found. */
static void test_long_keys_sharing_a_prefix(void **state)
{
    (void)state;
    am_search s;
    outcome o;
    long_key_init(&s, walled);
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_string_equal(o.err.msg, "no plan: 39 states explored, none reaches the goal");
    int reached = 0;
    for (int i = 0; i < W * H; i++) {
        assert_true(s.expanded[i] <= 1);
        reached += s.expanded[i];
    }
    assert_int_equal(reached, WALLED_REACHABLE);

    long_key_init(&s, maze);
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_OK);
    assert_int_equal(o.length, MAZE_DIST);

    /* 90000 cells: the table grows and fills, so probes pass many keys that
     * agree with the one sought in all but their last bytes. */
    long_key_init(&s, NULL);
    run_bfs(&s, 2000000, 0, 1024, &o);
    assert_string_equal(o.err.msg, "no plan: 90000 states explored, none reaches the goal");
    assert_int_equal(s.admitted_calls, BIG * BIG);
}

/* The key set itself: keys that differ only in their last byte are all
 * distinct, each found at its own index; one never added is not found. */
static void test_key_set_compares_whole_keys(void **state)
{
    (void)state;
    enum { N = 4000, K = 48 };
    key_set set;
    assert_int_equal(key_set_init(&set, K), 0);
    unsigned char key[K];
    memset(key, 0x3c, sizeof key);
    for (uint32_t i = 0; i < N; i++) {
        memcpy(key + K - sizeof i, &i, sizeof i);
        assert_int_equal(key_set_reserve(&set), 0);
        size_t slot;
        assert_int_equal(key_set_find(&set, key, &slot), KEY_SET_NONE);
        assert_int_equal(key_set_put(&set, slot, key), i);
    }
    for (uint32_t i = 0; i < N; i++) {
        memcpy(key + K - sizeof i, &i, sizeof i);
        size_t slot;
        assert_int_equal(key_set_find(&set, key, &slot), i);
    }
    uint32_t absent = N + 7;
    memcpy(key + K - sizeof absent, &absent, sizeof absent);
    size_t slot;
    assert_int_equal(key_set_find(&set, key, &slot), KEY_SET_NONE);
    /* The first byte alone differs: also a different key. */
    uint32_t zero = 0;
    memcpy(key + K - sizeof zero, &zero, sizeof zero);
    key[0] ^= 1;
    assert_int_equal(key_set_find(&set, key, &slot), KEY_SET_NONE);
    assert_int_equal(set.count, N);
    key_set_free(&set);
}

static void test_budget_is_no_proof(void **state)
{
    (void)state;
    /* From (0,0) on the walled map, depths 0..3 hold 1 + 2 + 3 + 4 = 10
     * states ((3,0), (2,1), (1,2), (0,3) are free): the 11th state, at depth
     * 4, does not fit a budget of 10. */
    am_search s;
    mock_init(&s, walled);
    outcome o;
    run_bfs(&s, 10, 0, 64, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_string_equal(o.err.msg,
                        "no plan found: the budget of 10 states ran out at depth 4; longer plans "
                        "were not searched, so this is no proof that none exists");
    assert_null(strstr(o.err.msg, "none reaches the goal"));
    assert_int_equal(o.length, 0);

    /* A budget exactly the reachable set is enough to prove it. */
    mock_init(&s, walled);
    run_bfs(&s, WALLED_REACHABLE, 0, 64, &o);
    assert_string_equal(o.err.msg, "no plan: 39 states explored, none reaches the goal");
    mock_init(&s, walled);
    run_bfs(&s, WALLED_REACHABLE - 1, 0, 64, &o);
    assert_non_null(strstr(o.err.msg, "the budget of 38 states ran out"));
}

static void test_depth_bounds(void **state)
{
    (void)state;
    am_search s;
    outcome o;
    /* max_depth one short of the shortest plan: no plan within it. Only G
     * is deeper than 20 (see the maze): 29 states explored, by hand, are
     * the maze's 30 free cells but G. */
    mock_init(&s, maze);
    run_bfs(&s, 2000000, MAZE_DIST - 1, 64, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_string_equal(o.err.msg, "no plan: 29 states explored, none within depth 20 reaches "
                                   "the goal (max_depth); deeper plans were not searched");
    assert_int_equal(o.length, 0);
    /* Exactly the shortest plan's length is enough. */
    mock_init(&s, maze);
    run_bfs(&s, 2000000, MAZE_DIST, 64, &o);
    assert_int_equal(o.st, AM_OK);
    assert_int_equal(o.length, MAZE_DIST);
    /* The caller's buffer bounds the depth as well. Within depth 10, by
     * hand: S, 10 cells up column 0 and along to (3,3), (1,1)..(5,1),
     * (5,0), (5,2): 18 states. */
    mock_init(&s, maze);
    run_bfs(&s, 2000000, 0, 10, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_string_equal(o.err.msg, "no plan: 18 states explored, none within depth 10 reaches "
                                   "the goal (the plan buffer holds 10 modules); deeper plans "
                                   "were not searched");
}

static void test_only_admitted_modules_stepped(void **state)
{
    (void)state;
    am_search s;
    mock_init(&s, walled);
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    /* The teleport would reach the walled-in goal in one step. */
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_int_equal(s.not_admitted_steps, 0);
    /* The admitted noop is stepped once per expanded state, and fails. */
    assert_int_equal(s.noop_steps, WALLED_REACHABLE);
    assert_int_equal(s.step_calls, 5 * WALLED_REACHABLE);
}

static void test_should_stop(void **state)
{
    (void)state;
    am_search s;
    mock_init(&s, walled);
    s.stop_after = 5;
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_non_null(strstr(o.err.msg, "interrupted"));
    assert_null(strstr(o.err.msg, "none reaches the goal"));
    assert_int_equal(o.length, 0);
    /* Five states expanded, then the sixth call said stop and nothing more
     * was stepped. By hand, in N, E, S, W order: depth 0 (0,0) finds (0,1),
     * (1,0); depth 1 (0,1) finds (0,2), (1,1), and (1,0) finds (2,0); depth
     * 2 (0,2) finds (0,3), (1,2), and (1,1) finds (2,1): 9 states, and the
     * stop comes before (2,0) is expanded. */
    assert_int_equal(s.admitted_calls, 5);
    assert_int_equal(s.stop_calls, 6);
    assert_string_equal(o.err.msg, "no plan found: interrupted at depth 2 after 9 states explored");
}

static void test_large_space_grows_tables(void **state)
{
    (void)state;
    /* 300 x 300 = 90000 states, no goal: the key set, the node table and the
     * level buffers all grow many times past their first sizes, and every
     * state is still found once. Depths run 0..598 (from (0,0) to
     * (299,299)), one report each. */
    am_search s;
    mock_init(&s, NULL);
    outcome o;
    run_bfs(&s, 2000000, 0, 1024, &o);
    assert_int_equal(o.st, AM_NO_PLAN);
    assert_string_equal(o.err.msg, "no plan: 90000 states explored, none reaches the goal");
    assert_int_equal(s.admitted_calls, BIG * BIG);
    assert_int_equal(s.bad_states, 0);
    assert_int_equal(s.n_reports, 599);
    assert_int_equal(s.bad_reports, 0);
}

static void test_step_error_propagates(void **state)
{
    (void)state;
    am_search s;
    mock_init(&s, maze);
    s.fail_step_at_call = 7;
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_ERR_PLUGIN);
    assert_string_equal(o.err.msg, "mock: the simulation broke");
    assert_int_equal(o.length, 0);
    assert_int_equal(s.step_calls, 7);
}

static void test_out_of_memory(void **state)
{
    (void)state;
    /* Keys too large to hold even the first block: refused cleanly. */
    am_search s;
    mock_init(&s, maze);
    s.key_size = SIZE_MAX / 4;
    outcome o;
    run_bfs(&s, 2000000, 0, 64, &o);
    assert_int_equal(o.st, AM_ERR_NOMEM);
    assert_int_equal(o.err.code, AM_ERR_NOMEM);
    assert_non_null(strstr(o.err.msg, "out of memory"));
    assert_int_equal(o.length, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptor),
        cmocka_unit_test(test_shortest_plan),
        cmocka_unit_test(test_open_grid_shortest_and_repeatable),
        cmocka_unit_test(test_unreachable_goal),
        cmocka_unit_test(test_duplicates_detected),
        cmocka_unit_test(test_long_keys_sharing_a_prefix),
        cmocka_unit_test(test_key_set_compares_whole_keys),
        cmocka_unit_test(test_budget_is_no_proof),
        cmocka_unit_test(test_depth_bounds),
        cmocka_unit_test(test_only_admitted_modules_stepped),
        cmocka_unit_test(test_should_stop),
        cmocka_unit_test(test_large_space_grows_tables),
        cmocka_unit_test(test_step_error_propagates),
        cmocka_unit_test(test_out_of_memory),
    };
    return cmocka_run_group_tests_name("planner_bfs", tests, NULL, NULL);
}
