/* The planner plugin "ga": its operators (cuts near the failure point, tail
 * children, mutation rate, roulette selection, initial plans) and whole runs
 * on a mock search: a 1-D walker that must reach position 12. */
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

#include "../plugins/planner_ga/ga_extend.h"
#include "../plugins/planner_ga/ga_ops.h"
#include "../plugins/planner_ga/ga_rng.h"

const am_plugin_header *amplan_plugin(uint32_t index);

/* ---- the mock search: a walker at 0..20 -------------------------------- */

enum { W_PLUS1, W_MINUS1, W_PLUS2, W_NOOP, W_N_MODULES };
#define W_MAX_POS 20
#define W_MAX_CALLS 4096

typedef struct walker {
    int pos;
    int reached;
} walker;

struct am_search {
    /* set by the test */
    uint64_t seed;
    int goal;              /* position to reach; > W_MAX_POS: unreachable */
    long stop_after;       /* should_stop() says stop from call stop_after+1; <0 never */
    size_t max_length;     /* plans longer than this are a planner bug */
    int admit_none;        /* admitted() returns nothing */
    int reward_failure;    /* fitness +1 for a plan that fails */
    int subgoal;           /* > 0: a sub-goal at this position (terms.reached counts it) */
    int plateau;           /* > 0: progress past this position earns nothing */
    double length_cost;    /* fitness per module (0: the default 0.01) */
    /* every plan of the evaluate batches of two or more plans, in order,
     * with the number of reports made before its batch (record_plans) */
    int record_plans;
    uint32_t *rec;
    size_t *rec_off, *rec_len, *rec_reports, n_rec, rec_cap, rec_mod;
    size_t heuristic_calls, simplify_calls;
    /* counted by the mock */
    size_t eval_calls, evaluated, stop_calls, reports, state_after_calls;
    size_t batch[W_MAX_CALLS];
    uint64_t gen[W_MAX_CALLS];
    double best[W_MAX_CALLS];
    int best_reached[W_MAX_CALLS];
    uint64_t hash; /* over every plan evaluated, in order */
    /* checkpoints: save once at generation ckpt_at (0: never), into saved;
     * resume from resume[0..resume_size) if set */
    uint64_t ckpt_at, saved_at;
    unsigned char *saved;
    size_t saved_size;
    const void *resume;
    size_t resume_size;
    /* islands: migrate() calls counted; migrant[0..migrant_len) handed in
     * at every call if migrant_len > 0 */
    size_t migrate_calls, migrate_with_best;
    /* ABI 1.6's grow (only in grow_api): calls, the first call's requests */
    size_t grow_calls, grow_first_n;
    uint32_t migrant[8];
    size_t migrant_len;
};

/* One module applied; 0 if infeasible (out of bounds, +2 from an odd position). */
static int w_apply(int pos, uint32_t m, int *out)
{
    int next = pos;
    switch (m) {
    case W_PLUS1: next = pos + 1; break;
    case W_MINUS1: next = pos - 1; break;
    case W_PLUS2:
        if (pos % 2)
            return 0;
        next = pos + 2;
        break;
    case W_NOOP: break;
    default: fail_msg("module %u out of range", (unsigned)m);
    }
    if (next < 0 || next > W_MAX_POS)
        return 0;
    *out = next;
    return 1;
}

/* Fitness = progress - 0.01 * length + 10 * (stages reached). Progress is
 * capped at the plateau's position when there is one. */
static void w_eval(const am_search *s, const uint32_t *plan, size_t len, am_eval *e)
{
    memset(e, 0, sizeof *e);
    int pos = 0, sub = 0;
    size_t i = 0;
    for (; i < len; i++) {
        if (!w_apply(pos, plan[i], &pos)) {
            e->failed = 1;
            i++;
            break;
        }
        sub = sub || (s->subgoal > 0 && pos == s->subgoal);
        if (pos == s->goal) {
            e->reached = 1;
            i++;
            break;
        }
    }
    e->used = i;
    e->terms.reached = sub + e->reached;
    double progress = s->plateau > 0 && pos > s->plateau ? s->plateau : pos;
    double per = s->length_cost > 0 ? s->length_cost : 0.01;
    e->fitness = progress - per * (double)i + 10.0 * (sub + e->reached) +
                 s->reward_failure * e->failed;
    e->terms.d_body = pos;
    e->terms.length = (double)i;
    e->terms.failed = e->failed;
    e->terms.goal = e->reached;
}

static void record_plan(am_search *s, const uint32_t *plan, size_t len)
{
    if (s->n_rec == s->rec_cap) {
        s->rec_cap = s->rec_cap ? 2 * s->rec_cap : 1024;
        s->rec_off = realloc(s->rec_off, s->rec_cap * sizeof *s->rec_off);
        s->rec_len = realloc(s->rec_len, s->rec_cap * sizeof *s->rec_len);
        s->rec_reports = realloc(s->rec_reports, s->rec_cap * sizeof *s->rec_reports);
        assert_true(s->rec_off && s->rec_len && s->rec_reports);
    }
    size_t off = s->n_rec ? s->rec_off[s->n_rec - 1] + s->rec_len[s->n_rec - 1] : 0;
    if (off + len > s->rec_mod) {
        s->rec_mod = 2 * (off + len);
        s->rec = realloc(s->rec, s->rec_mod * sizeof *s->rec);
        assert_non_null(s->rec);
    }
    memcpy(s->rec + off, plan, len * sizeof *plan);
    s->rec_off[s->n_rec] = off;
    s->rec_len[s->n_rec] = len;
    s->rec_reports[s->n_rec] = s->reports;
    s->n_rec++;
}

static size_t m_n_modules(am_search *s) { (void)s; return W_N_MODULES; }

static void m_module_info(am_search *s, uint32_t m, am_module_info *out)
{
    (void)s;
    static const char *const names[] = {"+1", "-1", "+2", "noop"};
    snprintf(out->id, sizeof out->id, "%03u", (unsigned)m);
    snprintf(out->name, sizeof out->name, "%s", names[m % W_N_MODULES]);
}

static uint64_t m_seed(am_search *s) { return s->seed; }

static am_status m_evaluate(am_search *s, size_t n, const uint32_t *const *plans,
                            const size_t *lengths, am_eval *out, am_error *err)
{
    (void)err;
    assert_true(s->eval_calls < W_MAX_CALLS);
    s->batch[s->eval_calls++] = n;
    for (size_t i = 0; i < n; i++) {
        assert_true(lengths[i] >= 1);
        assert_true(lengths[i] <= s->max_length);
        for (size_t j = 0; j < lengths[i]; j++) {
            assert_true(plans[i][j] < W_N_MODULES);
            s->hash = (s->hash ^ plans[i][j]) * 0x100000001b3ULL;
        }
        s->hash = (s->hash ^ 0xff) * 0x100000001b3ULL;
        w_eval(s, plans[i], lengths[i], &out[i]);
        if (s->record_plans && n > 1)
            record_plan(s, plans[i], lengths[i]);
    }
    s->evaluated += n;
    return AM_OK;
}

static size_t m_state_size(am_search *s) { (void)s; return sizeof(walker); }
static size_t m_key_size(am_search *s) { (void)s; return sizeof(int); }

static am_status m_start(am_search *s, void *state, am_error *err)
{
    (void)s, (void)err;
    walker w = {0, 0};
    memcpy(state, &w, sizeof w);
    return AM_OK;
}

static am_status m_step(am_search *s, const void *state, uint32_t module, void *next, int *ok,
                        int *goal, am_error *err)
{
    (void)err;
    walker w;
    memcpy(&w, state, sizeof w);
    *ok = w_apply(w.pos, module, &w.pos);
    w.reached = w.reached || (*ok && w.pos == s->goal);
    *goal = w.reached;
    memcpy(next, *ok ? (const void *)&w : state, sizeof w);
    return AM_OK;
}

static void m_key(am_search *s, const void *state, void *key)
{
    (void)s;
    memcpy(key, state, sizeof(int));
}

/* The configuration filter: never step below 0. +2 stays admitted at odd
 * positions so initial plans meet infeasible tries. */
static size_t m_admitted(am_search *s, const void *state, uint32_t *out)
{
    if (s->admit_none)
        return 0;
    walker w;
    memcpy(&w, state, sizeof w);
    size_t n = 0;
    for (uint32_t m = 0; m < W_N_MODULES; m++)
        if (!(m == W_MINUS1 && w.pos == 0))
            out[n++] = m;
    return n;
}

static void m_report(am_search *s, const am_progress_report *r)
{
    assert_true(s->reports < W_MAX_CALLS);
    assert_non_null(r->best_plan);
    assert_true(r->best >= r->mean - 1e-9 && r->mean >= r->worst - 1e-9);
    assert_true(r->best_eval.fitness == r->best);
    s->gen[s->reports] = r->generation;
    s->best[s->reports] = r->best;
    s->best_reached[s->reports] = r->best_eval.reached;
    s->reports++;
}

static int m_should_stop(am_search *s)
{
    s->stop_calls++;
    return s->stop_after >= 0 && (long)s->stop_calls > s->stop_after;
}

static uint64_t m_evaluations(am_search *s) { return s->evaluated; }

/* The walker after plan[0..len): stepped from the start (the mock has no
 * cache); stops before the first infeasible entry. */
static am_status m_state_after(am_search *s, const uint32_t *plan, size_t len, void *state,
                               int *ok, am_error *err)
{
    s->state_after_calls++;
    m_start(s, state, err);
    *ok = 1;
    for (size_t i = 0; i < len && *ok; i++) {
        walker next;
        int goal;
        m_step(s, state, plan[i], &next, ok, &goal, err);
        if (*ok)
            memcpy(state, &next, sizeof next);
    }
    return AM_OK;
}

static int m_checkpoint_due(am_search *s, uint64_t generation)
{
    return s->ckpt_at && generation == s->ckpt_at;
}

static am_status m_checkpoint(am_search *s, uint64_t generation, const void *blob, size_t size,
                              am_error *err)
{
    (void)err;
    free(s->saved);
    s->saved = malloc(size);
    assert_non_null(s->saved);
    memcpy(s->saved, blob, size);
    s->saved_size = size;
    s->saved_at = generation;
    return AM_OK;
}

static const void *m_resume_blob(am_search *s, size_t *size)
{
    *size = s->resume_size;
    return s->resume;
}

static size_t m_migrate(am_search *s, uint64_t generation, const uint32_t *best,
                        size_t best_len, uint32_t *in, size_t cap)
{
    (void)generation;
    s->migrate_calls++;
    s->migrate_with_best += best_len > 0 && best != NULL;
    assert_true(best_len <= s->max_length && s->migrant_len <= cap);
    memcpy(in, s->migrant, s->migrant_len * sizeof *in);
    return s->migrant_len;
}

/* Half the way left, rounded up: +2 is the longest step. */
static double m_heuristic(am_search *s, const void *state)
{
    walker w;
    memcpy(&w, state, sizeof w);
    s->heuristic_calls++;
    return w.reached || w.pos >= s->goal ? 0 : ceil((s->goal - w.pos) / 2.0);
}

/* The mock's table with the ABI 1.3 heuristic (step_peak: the GA uses none)
 * and ABI 1.6's grow and simplify as given. */
#define MOCK_API(heuristic_, grow_, simplify_)                                                  \
    {sizeof(am_search_api), m_n_modules, m_module_info, m_seed,        m_evaluate,              \
     m_state_size,          m_key_size,  m_start,       m_step,        m_key,                   \
     m_admitted,            m_report,    m_should_stop, m_evaluations, m_state_after,           \
     m_checkpoint_due,      m_checkpoint, m_resume_blob, heuristic_,   NULL,                    \
     m_migrate,             grow_,       simplify_}

/* Without them, as from an older core: the GA grows one by one, has no
 * extension search and no memetic step. */
static const am_search_api mock_api = MOCK_API(NULL, NULL, NULL);

/* The memetic step's simplifier: drops every no-op of a plan that reaches
 * the goal (a loop of one module). */
static am_status m_simplify(am_search *s, uint32_t *plan, size_t *len, size_t cap, int *changed,
                            am_error *err)
{
    (void)cap, (void)err;
    s->simplify_calls++;
    am_eval e;
    w_eval(s, plan, *len, &e);
    *changed = 0;
    if (!e.reached)
        return AM_OK;
    size_t n = 0;
    for (size_t i = 0; i < *len; i++)
        if (plan[i] != W_NOOP)
            plan[n++] = plan[i];
    *changed = n != *len;
    *len = n;
    return AM_OK;
}

/* With the heuristic: the GA's extension search runs. */
static const am_search_api informed_api = MOCK_API(m_heuristic, NULL, NULL);

/* With the simplifier too: the memetic step runs. */
static const am_search_api memetic_api = MOCK_API(m_heuristic, NULL, m_simplify);

/* ABI 1.6's grow on the walker: out = head, then up to max_tail modules,
 * each the first feasible of three drawn from the request's seed; no tail
 * after a head that fails or reaches the goal. */
static am_status m_grow(am_search *s, size_t n, am_grow_request *req, am_error *err)
{
    (void)err;
    if (s->grow_calls++ == 0)
        s->grow_first_n = n;
    for (size_t i = 0; i < n; i++) {
        am_grow_request *r = &req[i];
        assert_true(r->head_len + r->max_tail <= s->max_length);
        if (r->head_len)
            memcpy(r->out, r->head, r->head_len * sizeof *r->out);
        size_t len = r->head_len;
        int pos = 0, ok = 1;
        for (size_t k = 0; k < len && ok && pos != s->goal; k++)
            ok = w_apply(pos, r->out[k], &pos);
        uint64_t x = r->seed;
        while (ok && pos != s->goal && len < r->head_len + r->max_tail) {
            ok = 0;
            for (int t = 0; t < 3 && !ok; t++) {
                uint32_t m = (uint32_t)(ga_splitmix64(&x) % W_N_MODULES);
                if ((ok = w_apply(pos, m, &pos)))
                    r->out[len++] = m;
            }
        }
        r->out_len = len;
        w_eval(s, r->out, len, &r->eval);
    }
    return AM_OK;
}

static am_search *mock_new(uint64_t seed, int goal)
{
    am_search *s = calloc(1, sizeof *s);
    assert_non_null(s);
    s->seed = seed;
    s->goal = goal;
    s->stop_after = -1;
    s->max_length = 300; /* the GA's default max_length */
    return s;
}

/* Replay plan on the walker: index of the first infeasible entry (or len),
 * the final position, and whether (and at which entry) it reached the goal. */
static size_t replay(const uint32_t *plan, size_t len, int goal, int *pos, size_t *goal_at)
{
    *pos = 0;
    *goal_at = SIZE_MAX;
    for (size_t i = 0; i < len; i++) {
        if (!w_apply(*pos, plan[i], pos))
            return i;
        if (*pos == goal && *goal_at == SIZE_MAX)
            *goal_at = i;
    }
    return len;
}

/* ---- the plugin through its descriptor --------------------------------- */

#define MAX_PARAMS 24

typedef struct ga_setup {
    const am_planner_def *def;
    am_param_value v[MAX_PARAMS];
    am_params params;
} ga_setup;

static void setup_defaults(ga_setup *g)
{
    const am_plugin_header *h = amplan_plugin(0);
    assert_non_null(h);
    g->def = (const am_planner_def *)h;
    assert_true(h->n_params <= MAX_PARAMS);
    for (uint32_t i = 0; i < h->n_params; i++) {
        g->v[i].num = h->params[i].def;
        g->v[i].str = NULL;
    }
    g->params.count = h->n_params;
    g->params.value = g->v;
}

static void set_param(ga_setup *g, const char *name, double value)
{
    const am_plugin_header *h = &g->def->header;
    for (uint32_t i = 0; i < h->n_params; i++)
        if (strcmp(h->params[i].name, name) == 0) {
            g->v[i].num = value;
            return;
        }
    fail_msg("no parameter %s", name);
}

typedef struct ga_result {
    am_status st;
    uint32_t plan[256];
    size_t len;
    am_error err;
} ga_result;

static void run_ga_on(ga_setup *g, const am_search_api *api, am_search *s, ga_result *r);

static void run_ga(ga_setup *g, am_search *s, ga_result *r) { run_ga_on(g, &mock_api, s, r); }

static void run_ga_on(ga_setup *g, const am_search_api *api, am_search *s, ga_result *r)
{
    void *inst = NULL;
    am_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(g->def->create(NULL, &g->params, &inst, &err), AM_OK);
    memset(r, 0, sizeof *r);
    r->st = g->def->run(inst, api, s, r->plan, sizeof r->plan / sizeof r->plan[0], &r->len,
                        &r->err);
    g->def->destroy(inst);
}


/* ---- tests ------------------------------------------------------------- */

/* The rule for the plan a run returns, on hand-made evaluations: reaching
 * the goal comes first, whatever the scores; between two plans that both
 * reach it, or both do not, the higher fitness wins, and a tie is no gain. */
static void test_reached_first(void **state)
{
    (void)state;
    am_eval reached_low = {.fitness = -1000, .used = 50, .reached = 1};
    am_eval reached_high = {.fitness = 5, .used = 12, .reached = 1};
    am_eval short_high = {.fitness = 1e9, .used = 3, .failed = 1};
    am_eval short_low = {.fitness = -2, .used = 3};
    /* A plan that reaches the goal is never given up for one that does not. */
    assert_true(ga_better(&reached_low, &short_high));
    assert_false(ga_better(&short_high, &reached_low));
    assert_true(ga_better(&reached_low, &short_low));
    assert_false(ga_better(&short_low, &reached_low));
    /* The same side: fitness decides, both ways. */
    assert_true(ga_better(&reached_high, &reached_low));
    assert_false(ga_better(&reached_low, &reached_high));
    assert_true(ga_better(&short_high, &short_low));
    assert_false(ga_better(&short_low, &short_high));
    /* Equal: neither beats the other (the earlier best stays). */
    assert_false(ga_better(&reached_high, &reached_high));
    assert_false(ga_better(&short_low, &short_low));
    /* reached is a flag: any nonzero value counts as reaching. */
    am_eval reached_two = {.fitness = -5000, .reached = 2};
    assert_true(ga_better(&reached_two, &short_high));
    assert_false(ga_better(&reached_two, &reached_low));
}

static void test_descriptor(void **state)
{
    (void)state;
    const am_plugin_header *h = amplan_plugin(0);
    assert_non_null(h);
    assert_null(amplan_plugin(1));
    assert_int_equal(h->kind, AM_KIND_PLANNER);
    assert_string_equal(h->name, "ga");
    assert_int_equal(h->size, sizeof(am_planner_def));
    assert_int_equal(((const am_planner_def *)h)->caps, AM_PLANNER_CHECKPOINTS);
    static const char *const names[] = {"population", "generations", "evaluations",
                                        "max_length", "init_length", "init_tries",
                                        "elite",      "mutation",    "window",
                                        "p_anywhere", "patience",    "p_grow",
                                        "grow_length", "restart",     "deletion",
                                        "polish",     "floors",      "extend_after",
                                        "extend_budget", "extend_weight", "memetic"};
    assert_int_equal(h->n_params, sizeof names / sizeof names[0]);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *p = &h->params[i];
        assert_string_equal(p->name, names[i]);
        assert_true(p->min <= p->def && p->def <= p->max);
        assert_non_null(p->unit);
        assert_true(p->help && *p->help);
    }
    ga_setup g;
    setup_defaults(&g);
    void *inst = NULL;
    am_error err;
    memset(&err, 0, sizeof err);
    assert_int_equal(g.def->create(NULL, &g.params, &inst, &err), AM_OK);
    assert_non_null(inst);
    g.def->destroy(inst);
    g.def->destroy(NULL);
    /* The elite must leave room for children. */
    set_param(&g, "population", 4);
    set_param(&g, "elite", 4);
    inst = NULL;
    assert_int_equal(g.def->create(NULL, &g.params, &inst, &err), AM_ERR_INPUT);
    assert_null(inst);
    assert_string_equal(err.msg, "planner ga: elite (4) must be less than population (4)");
}

/* The failure point as the brief defines it, derived here independently. */
static size_t expected_f(size_t len, const am_eval *e)
{
    if (e->failed)
        return e->used - 1;
    if (e->reached)
        return e->used;
    return len;
}

static void random_eval(ga_rng *r, size_t len, am_eval *e)
{
    memset(e, 0, sizeof *e);
    switch (ga_rng_below(r, 3)) {
    case 0: /* failed at some entry */
        e->failed = 1;
        e->used = 1 + (size_t)ga_rng_below(r, len);
        break;
    case 1: /* reached at the last entry (plans are trimmed to used) */
        e->reached = 1;
        e->used = len;
        break;
    default: /* ran out */
        e->used = len;
        break;
    }
}

static void test_cuts_near_failure(void **state)
{
    (void)state;
    ga_rng r;
    ga_rng_seed(&r, 1);
    const size_t window = 3;
    /* Random plans: every cut in its window. */
    for (int t = 0; t < 20000; t++) {
        size_t la = 1 + (size_t)ga_rng_below(&r, 30), lb = 1 + (size_t)ga_rng_below(&r, 30);
        am_eval ea, eb;
        random_eval(&r, la, &ea);
        random_eval(&r, lb, &eb);
        size_t fa = expected_f(la, &ea), fb = expected_f(lb, &eb);
        size_t c1, c2;
        ga_cut_points(&r, la, &ea, lb, &eb, window, 0.0, &c1, &c2);
        assert_true(c1 <= fa && c1 + window >= fa);
        assert_true(c2 + window >= fb && c2 <= fb + window && c2 <= lb);
    }
    /* Fixed cases: the window is covered, the failing entry is never kept. */
    struct {
        size_t la, used_a;
        int failed_a, reached_a;
        size_t lb, used_b;
        int failed_b, reached_b;
        size_t c1_lo, c1_hi, c2_lo, c2_hi;
    } cases[] = {
        {10, 6, 1, 0, 10, 4, 1, 0, 2, 5, 0, 6}, /* both failed: F_A 5, F_B 3 */
        {7, 7, 0, 1, 8, 8, 0, 0, 4, 7, 5, 8},   /* A reached (F 7), B ran out (F 8) */
        {12, 2, 1, 0, 20, 15, 1, 0, 0, 1, 11, 17}, /* F_A 1: window clipped at 0 */
        {5, 5, 0, 0, 3, 1, 1, 0, 2, 5, 0, 3},   /* B failed at its first entry */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        am_eval ea = {0}, eb = {0};
        ea.used = cases[k].used_a, ea.failed = cases[k].failed_a, ea.reached = cases[k].reached_a;
        eb.used = cases[k].used_b, eb.failed = cases[k].failed_b, eb.reached = cases[k].reached_b;
        size_t hit1[64] = {0}, hit2[64] = {0};
        for (int t = 0; t < 4000; t++) {
            size_t c1, c2;
            ga_cut_points(&r, cases[k].la, &ea, cases[k].lb, &eb, window, 0.0, &c1, &c2);
            assert_in_range(c1, cases[k].c1_lo, cases[k].c1_hi);
            assert_in_range(c2, cases[k].c2_lo, cases[k].c2_hi);
            hit1[c1]++;
            hit2[c2]++;
        }
        for (size_t c = cases[k].c1_lo; c <= cases[k].c1_hi; c++)
            assert_true(hit1[c] > 0);
        for (size_t c = cases[k].c2_lo; c <= cases[k].c2_hi; c++)
            assert_true(hit2[c] > 0);
    }
    /* p_anywhere: with 0.5, C1 leaves A's window [36, 39] (of 0..40) in
     * 0.5 * 37/41 of the draws. */
    am_eval ea = {0}, eb = {0};
    ea.used = 40, ea.failed = 1;
    eb.used = 40;
    const int n = 20000;
    int outside = 0, zero = 0;
    for (int t = 0; t < n; t++) {
        size_t c1, c2;
        ga_cut_points(&r, 40, &ea, 40, &eb, window, 0.5, &c1, &c2);
        assert_true(c1 <= 40 && c2 <= 40);
        outside += c1 < 36;
        zero += c1 == 0;
    }
    double p = 0.5 * 37.0 / 41.0, sigma = sqrt(n * p * (1 - p));
    assert_true(fabs(outside - n * p) < 4 * sigma);
    assert_true(zero > 0);
}

/* The growth operator keeps the head and adds a feasible walk of 1..grow
 * modules from where the head ends. */
static void test_grow_child(void **state)
{
    (void)state;
    am_search *s = mock_new(5, 100);
    ga_rng r;
    ga_rng_seed(&r, 17);
    walker st[2];
    uint32_t adm[W_N_MODULES], child[64];
    ga_init_buffers buf = {&st[0], &st[1], adm};
    const uint32_t a[] = {W_PLUS1, W_PLUS1, W_PLUS1, W_MINUS1, W_PLUS2};
    size_t seen[8] = {0};
    for (int i = 0; i < 2000; i++) {
        size_t c1 = (size_t)ga_rng_below(&r, 6), len = 0;
        am_error err = {0};
        assert_int_equal(ga_grow_child(&r, &mock_api, s, a, c1, 6, 4, 64, &buf, child, &len,
                                       &err),
                         AM_OK);
        assert_memory_equal(child, a, c1 * sizeof *a);
        assert_true(len >= c1 + 1 && len <= c1 + 6);
        seen[len - c1]++;
        int pos;
        size_t goal_at;
        /* a's head is feasible up to c1 = 4 (+2 from 3 fails at entry 4). */
        size_t failed = replay(child, len, 100, &pos, &goal_at);
        if (c1 <= 4)
            assert_int_equal(failed, len);
    }
    for (size_t k = 1; k <= 6; k++)
        assert_true(seen[k] > 0);
    assert_int_equal(s->state_after_calls, 2000);
    free(s);
}

static void test_tail_child(void **state)
{
    (void)state;
    ga_rng r;
    ga_rng_seed(&r, 2);
    const uint32_t a[] = {0, 1, 2, 3, 0, 1};
    const uint32_t b[] = {3, 3, 2, 2, 1, 1, 0};
    uint32_t child[32];
    /* a[0:3] ++ b[2:7] */
    size_t n = ga_tail_child(&r, a, 3, b, 7, 2, 3, 4, 32, child);
    const uint32_t want[] = {0, 1, 2, 2, 2, 1, 1, 0};
    assert_int_equal(n, 8);
    assert_memory_equal(child, want, sizeof want);
    /* Truncated to max_len. */
    n = ga_tail_child(&r, a, 3, b, 7, 2, 3, 4, 5, child);
    assert_int_equal(n, 5);
    assert_memory_equal(child, want, 5 * sizeof *want);
    /* B's tail empty: A's head plus 1..window random modules, all lengths seen. */
    int seen[4] = {0};
    for (int t = 0; t < 300; t++) {
        n = ga_tail_child(&r, a, 4, b, 7, 7, 3, 4, 32, child);
        assert_in_range(n, 5, 7);
        assert_memory_equal(child, a, 4 * sizeof *a);
        for (size_t i = 4; i < n; i++)
            assert_true(child[i] < 4);
        seen[n - 4] = 1;
    }
    assert_true(seen[1] && seen[2] && seen[3]);
    /* Empty child: never returned empty. */
    for (int t = 0; t < 100; t++) {
        n = ga_tail_child(&r, a, 0, b, 7, 7, 3, 4, 32, child);
        assert_in_range(n, 1, 3);
    }
}

static void test_mutation_rate(void **state)
{
    (void)state;
    ga_rng r;
    ga_rng_seed(&r, 3);
    enum { GENS = 200, PLANS = 98, LEN = 40 };
    static uint32_t store[PLANS][LEN], before[PLANS][LEN];
    uint32_t *plans[PLANS];
    size_t lens[PLANS];
    size_t total = 0, changed = 0;
    for (int g = 0; g < GENS; g++) {
        for (int i = 0; i < PLANS; i++) {
            lens[i] = 1 + (size_t)ga_rng_below(&r, LEN);
            for (size_t j = 0; j < lens[i]; j++)
                store[i][j] = (uint32_t)ga_rng_below(&r, W_N_MODULES);
            plans[i] = store[i];
        }
        memcpy(before, store, sizeof store);
        size_t said = ga_mutate(&r, plans, lens, PLANS, 0.05, W_N_MODULES);
        size_t seen = 0;
        for (int i = 0; i < PLANS; i++) {
            size_t diff = 0;
            for (size_t j = 0; j < lens[i]; j++) {
                assert_true(store[i][j] < W_N_MODULES);
                diff += store[i][j] != before[i][j];
            }
            assert_true(diff <= 1); /* one position, at most */
            seen += diff;
        }
        assert_int_equal(said, seen);
        changed += seen;
        total += PLANS;
    }
    double p = 0.05, mean = (double)total * p, sigma = sqrt((double)total * p * (1 - p));
    assert_true(fabs((double)changed - mean) < 4 * sigma);
    /* The extremes. */
    for (int i = 0; i < PLANS; i++)
        lens[i] = 5;
    assert_int_equal(ga_mutate(&r, plans, lens, PLANS, 0.0, W_N_MODULES), 0);
    assert_int_equal(ga_mutate(&r, plans, lens, PLANS, 1.0, W_N_MODULES), PLANS);
}

static void test_selection_rises_with_fitness(void **state)
{
    (void)state;
    ga_rng r;
    ga_rng_seed(&r, 4);
    const double fit[] = {3, 1, 4, 2};
    double cum[4];
    double total = ga_roulette_prepare(fit, 4, cum);
    const int n = 100000;
    size_t count[4] = {0};
    for (int t = 0; t < n; t++)
        count[ga_roulette_pick(&r, cum, 4)]++;
    /* By fitness 1, 2, 3, 4: indices 1, 3, 0, 2. */
    assert_true(count[1] < count[3] && count[3] < count[0] && count[0] < count[2]);
    assert_true(count[1] > 0); /* the worst can still mate */
    /* Proportional to w = f - 1 + 0.05 * 3, within 4 sigma. */
    double eps = GA_ROULETTE_EPS * 3.0;
    assert_true(fabs(total - (6.0 + 4 * eps)) < 1e-12);
    for (int i = 0; i < 4; i++) {
        double p = (fit[i] - 1 + eps) / total, sigma = sqrt(n * p * (1 - p));
        assert_true(fabs((double)count[i] - n * p) < 4 * sigma);
    }
    /* Equal fitness: uniform. */
    const double same[] = {7, 7, 7, 7, 7};
    double cum5[5];
    ga_roulette_prepare(same, 5, cum5);
    size_t c5[5] = {0};
    for (int t = 0; t < n; t++)
        c5[ga_roulette_pick(&r, cum5, 5)]++;
    for (int i = 0; i < 5; i++) {
        double p = 0.2, sigma = sqrt(n * p * (1 - p));
        assert_true(fabs((double)c5[i] - n * p) < 4 * sigma);
    }
    /* A NaN fitness weighs like the worst plan, never more. */
    const double odd[] = {1, NAN, 2};
    double cum3[3];
    ga_roulette_prepare(odd, 3, cum3);
    assert_true(isfinite(cum3[2]));
    assert_true(cum3[1] - cum3[0] <= cum3[0] + 1e-12);
}

static void test_initial_plans(void **state)
{
    (void)state;
    am_search *s = mock_new(5, 12);
    ga_rng r;
    ga_rng_seed(&r, 5);
    walker a, b;
    uint32_t adm[W_N_MODULES], plan[10];
    ga_init_buffers buf = {&a, &b, adm};
    int seen[11] = {0}, reached = 0;
    for (int t = 0; t < 2000; t++) {
        size_t len = 0;
        am_error err;
        assert_int_equal(ga_init_plan(&r, &mock_api, s, 10, 8, &buf, plan, &len, &err), AM_OK);
        assert_in_range(len, 1, 10);
        seen[len] = 1;
        int pos;
        size_t goal_at;
        /* Built from feasible steps only, and ends at the goal if it meets it. */
        assert_int_equal(replay(plan, len, 12, &pos, &goal_at), len);
        if (goal_at != SIZE_MAX) {
            assert_int_equal(goal_at, len - 1);
            reached++;
        }
    }
    for (int l = 1; l <= 10; l++)
        assert_true(seen[l]);
    assert_true(reached > 0);
    /* Nothing admitted: one random module, never an empty chromosome. */
    s->admit_none = 1;
    size_t len = 0;
    am_error err;
    assert_int_equal(ga_init_plan(&r, &mock_api, s, 10, 8, &buf, plan, &len, &err), AM_OK);
    assert_int_equal(len, 1);
    assert_true(plan[0] < W_N_MODULES);
    free(s);
}

static void test_same_seed_same_plan(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 30);
    set_param(&g, "generations", 40);
    set_param(&g, "init_length", 4);
    ga_result r1, r2, r3;
    am_search *s1 = mock_new(11, 12), *s2 = mock_new(11, 12), *s3 = mock_new(12, 12);
    run_ga(&g, s1, &r1);
    run_ga(&g, s2, &r2);
    run_ga(&g, s3, &r3);
    assert_int_equal(r1.st, r2.st);
    assert_int_equal(r1.len, r2.len);
    assert_memory_equal(r1.plan, r2.plan, r1.len * sizeof r1.plan[0]);
    /* The whole search, not just its answer: every plan evaluated, in order. */
    assert_int_equal(s1->evaluated, s2->evaluated);
    assert_true(s1->hash == s2->hash);
    assert_int_equal(s1->reports, s2->reports);
    assert_memory_equal(s1->best, s2->best, s1->reports * sizeof s1->best[0]);
    /* Another seed searches differently. */
    assert_true(s1->hash != s3->hash);
    free(s1);
    free(s2);
    free(s3);
}

/* Islands (ABI 1.5): migrate is called once per bred generation with the
 * best plan; a migrant handed back is evaluated, so the search changes. */
static void test_islands_migrate(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 30);
    set_param(&g, "generations", 20);
    set_param(&g, "init_length", 4);
    set_param(&g, "polish", 0);
    ga_result r1, r2;
    am_search *s1 = mock_new(11, W_MAX_POS + 1), *s2 = mock_new(11, W_MAX_POS + 1);
    s2->migrant_len = 3; /* three of module 0 */
    run_ga(&g, s1, &r1);
    run_ga(&g, s2, &r2);
    /* 20 generations evaluated, 19 bred between them. */
    assert_int_equal(s1->migrate_calls, 19);
    assert_int_equal(s1->migrate_with_best, 19);
    assert_int_equal(s2->migrate_calls, 19);
    assert_true(s1->hash != s2->hash);
    free(s1);
    free(s2);
}

static void test_solves_walker(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 40);
    set_param(&g, "generations", 300);
    set_param(&g, "max_length", 60);
    /* Initial plans of at most 2 modules: the GA itself has to grow them. */
    set_param(&g, "init_length", 2);
    set_param(&g, "patience", 20);
    set_param(&g, "polish", 0); /* test_polish covers it; here patience ends the run */
    for (uint64_t seed = 1; seed <= 5; seed++) {
        am_search *s = mock_new(seed, 12);
        s->max_length = 60;
        ga_result r;
        run_ga(&g, s, &r);
        assert_int_equal(r.st, AM_OK);
        int pos;
        size_t goal_at;
        assert_int_equal(replay(r.plan, r.len, 12, &pos, &goal_at), r.len);
        assert_int_equal(pos, 12);
        assert_int_equal(goal_at, r.len - 1); /* trimmed at the goal */
        /* Patience: the last 20 generations found nothing better. */
        assert_true(s->reports > 20 && s->reports < 300);
        size_t last = s->reports - 1;
        assert_true(s->best_reached[last - 20]);
        for (size_t i = last - 20; i <= last; i++)
            assert_true(s->best[i] == s->best[last]);
        free(s);
    }
}

/* With polish, the returned plan is a local optimum of single deletions: no
 * plan with one module fewer reaches the goal with a higher fitness. On the
 * walker (+2 needs an even position) that means no detour is left. */
static void test_polish(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 40);
    set_param(&g, "generations", 60);
    set_param(&g, "max_length", 60);
    set_param(&g, "patience", 5);
    for (uint64_t seed = 1; seed <= 5; seed++) {
        am_search *s = mock_new(seed, 12);
        s->max_length = 60;
        ga_result r;
        run_ga(&g, s, &r);
        assert_int_equal(r.st, AM_OK);
        am_eval best, e;
        w_eval(s, r.plan, r.len, &best);
        assert_true(best.reached);
        uint32_t shorter[64];
        for (size_t i = 0; i < r.len; i++) {
            memcpy(shorter, r.plan, i * sizeof *shorter);
            memcpy(shorter + i, r.plan + i + 1, (r.len - i - 1) * sizeof *shorter);
            w_eval(s, shorter, r.len - 1, &e);
            assert_false(e.reached && e.fitness > best.fitness);
        }
        free(s);
    }
}

/* Deletion shortens about rate of the plans by exactly one module. */
static void test_deletion(void **state)
{
    (void)state;
    ga_rng r;
    ga_rng_seed(&r, 3);
    enum { N = 20000 };
    static uint32_t buf[N][4];
    static uint32_t *plans[N];
    static size_t lens[N];
    for (size_t i = 0; i < N; i++) {
        plans[i] = buf[i];
        lens[i] = i % 4 + 1; /* a quarter have one module and are left alone */
        for (size_t k = 0; k < lens[i]; k++)
            buf[i][k] = (uint32_t)(10 * i + k);
    }
    size_t n = ga_delete(&r, plans, lens, N, 0.2);
    size_t shortened = 0;
    for (size_t i = 0; i < N; i++) {
        size_t was = i % 4 + 1;
        assert_true(lens[i] == was || (was >= 2 && lens[i] == was - 1));
        shortened += lens[i] != was;
        /* What is left keeps its order. */
        for (size_t k = 1; k < lens[i]; k++)
            assert_true(buf[i][k] > buf[i][k - 1]);
    }
    assert_int_equal(n, shortened);
    /* 15000 eligible plans at 0.2: 3000 expected, sd 49. */
    assert_true(shortened > 3000 - 4 * 49 && shortened < 3000 + 4 * 49);
}

static void test_should_stop(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 20);
    /* Asked to stop while building the initial population: after 4 plans. */
    am_search *s = mock_new(21, 99);
    s->stop_after = 3;
    ga_result r;
    run_ga(&g, s, &r);
    assert_int_equal(r.st, AM_NO_PLAN);
    assert_true(r.len >= 1);
    assert_int_equal(s->eval_calls, 1);
    assert_int_equal(s->batch[0], 4);
    assert_int_equal(r.err.code, AM_NO_PLAN);
    assert_string_equal(r.err.msg, "stopped while building the initial population (4 of 20 "
                                   "plans; time limit or signal); the best plan does not "
                                   "reach the goal");
    free(s);
    /* Asked to stop after 6 generations (19 calls during the initial
     * population, one after each generation). */
    s = mock_new(21, 99);
    s->stop_after = 19 + 5;
    run_ga(&g, s, &r);
    assert_int_equal(r.st, AM_NO_PLAN);
    assert_true(r.len >= 1);
    assert_int_equal(s->eval_calls, 6);
    assert_string_equal(r.err.msg, "stopped after 6 generations (time limit or signal); the "
                                   "best plan does not reach the goal");
    free(s);
}

static void test_one_evaluate_per_generation(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 25);
    set_param(&g, "elite", 3);
    set_param(&g, "generations", 20);
    am_search *s = mock_new(31, 99);
    ga_result r;
    run_ga(&g, s, &r);
    assert_int_equal(r.st, AM_NO_PLAN);
    assert_int_equal(s->eval_calls, 20);
    assert_int_equal(s->reports, 20);
    assert_int_equal(s->batch[0], 25);
    for (size_t i = 1; i < s->eval_calls; i++)
        assert_int_equal(s->batch[i], 25 - 3); /* the elites are not re-evaluated */
    for (size_t i = 0; i < s->reports; i++)
        assert_int_equal(s->gen[i], i + 1);
    char want[256];
    snprintf(want, sizeof want, "no plan reaches the goal after 20 generations (%zu evaluations)",
             (size_t)(25 + 19 * 22));
    assert_string_equal(r.err.msg, want);
    /* With elitism the best never drops. */
    for (size_t i = 1; i < s->reports; i++)
        assert_true(s->best[i] >= s->best[i - 1]);
    free(s);
}

/* When the best plan fails, the plan returned ends at its failing entry:
 * what followed was never simulated. */
static void test_best_plan_ends_at_failure(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 30);
    set_param(&g, "generations", 30);
    am_search *s = mock_new(51, 99);
    s->reward_failure = 1;
    ga_result r;
    run_ga(&g, s, &r);
    assert_int_equal(r.st, AM_NO_PLAN);
    int pos;
    size_t goal_at;
    assert_true(r.len >= 1);
    assert_int_equal(replay(r.plan, r.len, 99, &pos, &goal_at), r.len - 1);
    free(s);
}

static void test_evaluation_budget(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 50);
    set_param(&g, "evaluations", 500);
    am_search *s = mock_new(41, 99);
    ga_result r;
    run_ga(&g, s, &r);
    /* 50, then 48 a generation: 530 >= 500 after 11 generations. */
    assert_int_equal(r.st, AM_NO_PLAN);
    assert_int_equal(s->eval_calls, 11);
    assert_int_equal(s->evaluated, 530);
    assert_string_equal(r.err.msg, "no plan reaches the goal within the evaluation budget "
                                   "(530 evaluations, 11 generations)");
    free(s);
}

/* A run resumed from the blob it saved at generation 6 goes on exactly as
 * the uninterrupted run: the same reports after 6, the same plan. A blob
 * cut short or of another planner is refused. */
static void test_checkpoint_resume(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 20);
    set_param(&g, "patience", 30);
    am_search *a = mock_new(11, 17);
    a->ckpt_at = 6;
    ga_result ra;
    run_ga(&g, a, &ra);
    assert_int_equal(ra.st, AM_OK);
    assert_int_equal(a->saved_at, 6);
    assert_true(a->reports > 6);

    am_search *b = mock_new(11, 17);
    b->resume = a->saved;
    b->resume_size = a->saved_size;
    ga_result rb;
    run_ga(&g, b, &rb);
    assert_int_equal(rb.st, AM_OK);
    assert_int_equal(rb.len, ra.len);
    assert_memory_equal(rb.plan, ra.plan, ra.len * sizeof ra.plan[0]);
    assert_int_equal(b->reports, a->reports - 6);
    for (size_t i = 0; i < b->reports; i++) {
        assert_int_equal(b->gen[i], a->gen[i + 6]);
        assert_true(b->best[i] == a->best[i + 6]);
    }

    am_search *c = mock_new(11, 17);
    c->resume = a->saved;
    c->resume_size = a->saved_size - 1;
    ga_result rc;
    run_ga(&g, c, &rc);
    assert_int_equal(rc.st, AM_ERR_INPUT);
    assert_non_null(strstr(rc.err.msg, "planner ga: the checkpoint's population is damaged"));
    a->saved[0] ^= 1;
    c->resume_size = a->saved_size;
    run_ga(&g, c, &rc);
    assert_int_equal(rc.st, AM_ERR_INPUT);
    assert_non_null(strstr(rc.err.msg, "was not saved by this planner ga"));
    free(a->saved);
    free(a);
    free(b);
    free(c);
}


/* The extension search on the walker: with the budget to finish and weight
 * 1 it is A* and finds a shortest way (0 -> 12 by +2 in 6 modules); with a
 * budget of 2 states it stops at the state nearest the goal it found, and
 * what it returns replays to that state. */
static void test_extend_search(void **state)
{
    (void)state;
    am_search *s = mock_new(1, 12);
    walker start = {0, 0};
    uint32_t out[64];
    ga_extend_result r;
    am_error err = {0};
    assert_int_equal(ga_extend(&informed_api, s, &start, 1000, 1, out, 64, &r, &err), AM_OK);
    assert_true(r.goal);
    assert_int_equal(r.len, 6);
    int pos;
    size_t goal_at;
    assert_int_equal(replay(out, r.len, 12, &pos, &goal_at), r.len);
    assert_int_equal(pos, 12);
    assert_int_equal(goal_at, 5);
    assert_true(r.h_from == 6 && r.h_to == 0);

    assert_int_equal(ga_extend(&informed_api, s, &start, 2, 3, out, 64, &r, &err), AM_OK);
    assert_false(r.goal);
    assert_int_equal(r.expanded, 2);
    assert_true(r.len >= 1 && r.h_to < r.h_from);
    assert_int_equal(replay(out, r.len, 12, &pos, &goal_at), r.len);
    assert_true(pos > 0 && ceil((12 - pos) / 2.0) == r.h_to);
    free(s);
}

/* A plateau: progress past position 2 earns nothing and every module costs
 * 0.3, so the paper's operators keep short plans near the start and never
 * reach the goal at 16 in 150 generations. The extension search, run after 5
 * generations without a better plan, carries the best plan to the goal. */
static void test_extension_crosses_plateau(void **state)
{
    (void)state;
    for (int with = 0; with <= 1; with++) {
        ga_setup g;
        setup_defaults(&g);
        set_param(&g, "population", 20);
        set_param(&g, "generations", 150);
        set_param(&g, "init_length", 2);
        set_param(&g, "grow_length", 2);
        set_param(&g, "extend_after", with ? 5 : 0);
        am_search *s = mock_new(7, 16);
        s->plateau = 2;
        s->length_cost = 0.3;
        ga_result r;
        run_ga_on(&g, &informed_api, s, &r);
        int pos;
        size_t goal_at;
        if (with) {
            assert_int_equal(r.st, AM_OK);
            assert_int_equal(replay(r.plan, r.len, 16, &pos, &goal_at), r.len);
            assert_int_equal(goal_at, r.len - 1);
            assert_true(s->heuristic_calls > 0);
        } else {
            assert_int_equal(r.st, AM_NO_PLAN);
            assert_int_equal(s->heuristic_calls, 0);
        }
        free(s);
    }
}

/* Sub-goal floors: once the best plan reaches the sub-goal at 6, every plan
 * of every later generation starts with the floor, the shortest prefix of
 * that plan reaching 6, and the final plan does too. Without floors some
 * later plan does not. */
static void test_floor_kept(void **state)
{
    (void)state;
    for (int floors = 1; floors >= 0; floors--) {
        ga_setup g;
        setup_defaults(&g);
        set_param(&g, "population", 30);
        set_param(&g, "generations", 40);
        set_param(&g, "polish", 0);
        set_param(&g, "floors", floors);
        am_search *s = mock_new(3, 99); /* the goal is out of reach: the floor stays */
        s->subgoal = 6;
        s->record_plans = 1;
        ga_result r;
        run_ga(&g, s, &r);
        /* The first report whose best plan reached the sub-goal. */
        size_t first = SIZE_MAX;
        for (size_t i = 0; i < s->reports && first == SIZE_MAX; i++)
            if (s->best[i] >= 10)
                first = i;
        assert_true(first != SIZE_MAX && first + 2 < s->reports);
        /* The floor: the final plan's shortest prefix reaching 6. */
        int pos = 0;
        size_t f = 0;
        while (f < r.len && pos != 6)
            assert_true(w_apply(pos, r.plan[f++], &pos));
        assert_int_equal(pos, 6);
        size_t later = 0, kept = 0;
        for (size_t k = 0; k < s->n_rec; k++) {
            if (s->rec_reports[k] <= first)
                continue;
            later++;
            kept += s->rec_len[k] >= f &&
                    memcmp(s->rec + s->rec_off[k], r.plan, f * sizeof *r.plan) == 0;
        }
        assert_true(later > 100);
        if (floors)
            assert_int_equal(kept, later);
        else
            assert_true(kept < later);
        free(s->rec), free(s->rec_off), free(s->rec_len), free(s->rec_reports);
        free(s);
    }
}

/* The memetic step after a floor: the simplified plan (no-ops dropped, some
 * of them in the floor: no-ops cost next to nothing here) replaces the best,
 * the run goes on from whole plans and ends with a plan reaching the goal.
 * Once only, at the first plan that reaches the goal. */
static void test_memetic_after_floor(void **state)
{
    (void)state;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 30);
    set_param(&g, "generations", 200);
    set_param(&g, "patience", 20);
    set_param(&g, "init_length", 3);
    set_param(&g, "grow_length", 3);
    set_param(&g, "extend_after", 0);
    am_search *s = mock_new(5, 20);
    s->subgoal = 6;
    s->length_cost = 1e-6;
    ga_result r;
    run_ga_on(&g, &memetic_api, s, &r);
    assert_int_equal(r.st, AM_OK);
    assert_int_equal(s->simplify_calls, 1);
    int pos;
    size_t goal_at;
    assert_int_equal(replay(r.plan, r.len, 20, &pos, &goal_at), r.len);
    assert_int_equal(goal_at, r.len - 1);
    free(s);
}

/* With the core's growth call (ABI 1.6) the GA builds its initial
 * population in one call and grows each generation's children in one more,
 * never walking on its own thread (no state_after); the run reaches the goal
 * and repeats itself exactly. */
static void test_grow_through_the_core(void **state)
{
    (void)state;
    am_search_api api = mock_api;
    api.grow = m_grow;
    ga_setup g;
    setup_defaults(&g);
    set_param(&g, "population", 20);
    set_param(&g, "generations", 60);
    ga_result r1, r2;
    am_search *s = mock_new(3, 12);
    run_ga_on(&g, &api, s, &r1);
    assert_int_equal(r1.st, AM_OK);
    assert_int_equal(s->grow_first_n, 20);
    assert_true(s->grow_calls >= 2);
    assert_true(s->grow_calls <= 2 * s->eval_calls + 1); /* init, then one a generation (and restarts) */
    assert_int_equal(s->state_after_calls, 0);
    am_search *t = mock_new(3, 12);
    run_ga_on(&g, &api, t, &r2);
    assert_int_equal(r2.len, r1.len);
    assert_memory_equal(r2.plan, r1.plan, r1.len * sizeof *r1.plan);
    assert_int_equal(t->hash, s->hash);
    free(s);
    free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptor),
        cmocka_unit_test(test_reached_first),
        cmocka_unit_test(test_cuts_near_failure),
        cmocka_unit_test(test_tail_child),
        cmocka_unit_test(test_grow_child),
        cmocka_unit_test(test_grow_through_the_core),
        cmocka_unit_test(test_polish),
        cmocka_unit_test(test_deletion),
        cmocka_unit_test(test_mutation_rate),
        cmocka_unit_test(test_selection_rises_with_fitness),
        cmocka_unit_test(test_initial_plans),
        cmocka_unit_test(test_same_seed_same_plan),
        cmocka_unit_test(test_solves_walker),
        cmocka_unit_test(test_islands_migrate),
        cmocka_unit_test(test_checkpoint_resume),
        cmocka_unit_test(test_should_stop),
        cmocka_unit_test(test_one_evaluate_per_generation),
        cmocka_unit_test(test_evaluation_budget),
        cmocka_unit_test(test_best_plan_ends_at_failure),
        cmocka_unit_test(test_extend_search),
        cmocka_unit_test(test_extension_crosses_plateau),
        cmocka_unit_test(test_floor_kept),
        cmocka_unit_test(test_memetic_after_floor),
    };
    return cmocka_run_group_tests_name("planner_ga", tests, NULL, NULL);
}
