/* make bench, items 2 and 4: plan evaluations per second for 60-module
 * plans on LIBRA, without and with the evaluator's prefix reuse, on one and
 * two threads. Children are built the way tail crossover builds them: a
 * parent's head up to a cut near its end, then a new tail. Prints a table;
 * with a second argument writes the figures as JSON. Timing only, never a
 * test.
 *
 *   bench_search [TASK [JSON]]      (default tasks/modified_ladder.yaml)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/bench_stats.h"
#include "search.h"
#include "session.h"
#include "support/rng.h"
#include "tree.h"

#define N_PLANS 200
#define LEN 60
#define REPEATS 5

/* Random walks: at each step the admitted modules are tried in random
 * order until one is feasible, so a walk is feasible until a dead end. */
static void walks(am_search *s, uint64_t *rng, uint32_t (*plans)[LEN])
{
    const am_search_api *api = am_search_table();
    size_t ss = api->state_size(s);
    void *a = malloc(ss), *b = malloc(ss);
    uint32_t *adm = malloc(api->n_modules(s) * sizeof *adm);
    am_error err;
    for (size_t p = 0; p < N_PLANS; p++) {
        api->start(s, a, &err);
        for (size_t i = 0; i < LEN; i++) {
            size_t n = api->admitted(s, a, adm);
            int ok = 0, goal = 0;
            for (size_t t = 0; t < n && !ok; t++) {
                size_t j = t + splitmix64(rng) % (n - t);
                uint32_t m = adm[j];
                adm[j] = adm[t];
                adm[t] = m;
                plans[p][i] = m;
                api->step(s, a, m, b, &ok, &goal, &err);
            }
            if (ok)
                memcpy(a, b, ss);
        }
    }
    free(a);
    free(b);
    free(adm);
}

static double evaluate(am_search *s, uint32_t (*plans)[LEN], uint64_t *steps)
{
    const uint32_t *ptr[N_PLANS];
    size_t len[N_PLANS];
    for (size_t p = 0; p < N_PLANS; p++) {
        ptr[p] = plans[p];
        len[p] = LEN;
    }
    static am_eval out[N_PLANS];
    am_error err;
    uint64_t before = am_search_steps(s);
    double t0 = bench_now();
    am_search_table()->evaluate(s, N_PLANS, ptr, len, out, &err);
    double t = bench_now() - t0;
    *steps = am_search_steps(s) - before;
    return t;
}

/* Median and spread (min..max) of REPEATS timings, as evaluations per second. */
static bench_spread line(const char *what, const double *t, uint64_t steps)
{
    double v[REPEATS];
    for (int i = 0; i < REPEATS; i++)
        v[i] = N_PLANS / t[i];
    bench_spread r = bench_spread_of(v, REPEATS);
    printf("  %-46s %9.0f /s  (%.0f..%.0f)  %6.1f robot steps a plan\n", what, r.median, r.min,
           r.max, (double)steps / N_PLANS);
    return r;
}

int main(int argc, char **argv)
{
    const char *task = argc > 1 ? argv[1] : "tasks/modified_ladder.yaml";
    bench_json j;
    if (!bench_json_open(&j, argc > 2 ? argv[2] : NULL)) {
        fprintf(stderr, "bench: cannot write %s\n", argv[2]);
        return 2;
    }
    bench_json_str(&j, "task", task);
    bench_json_num(&j, "plan_length", LEN);
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    am_session ses;
    am_error err = {0};
    if (am_session_open(&ses, &o, &err) != AM_OK || am_session_planner(&ses, &o, &err) != AM_OK) {
        char buf[2048];
        fprintf(stderr, "bench: %s\n", am_error_format(&err, buf, sizeof buf));
        return 2;
    }
    static uint32_t parents[N_PLANS][LEN], kids[N_PLANS][LEN];
    uint64_t rng = 1;
    printf("plan evaluations on %s, %d plans of %d modules a batch, median of %d\n", task,
           N_PLANS, LEN, REPEATS);
    for (unsigned jobs = 1; jobs <= 2; jobs++) {
        am_search_config cfg = {0};
        cfg.jobs = jobs;
        am_search *s = NULL;
        if (am_search_new(&ses, &cfg, &s, NULL, &err) != AM_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            return 2;
        }
        walks(s, &rng, parents);
        double cold[REPEATS], warm[REPEATS];
        uint64_t cold_steps = 0, warm_steps = 0;
        for (int r = 0; r < REPEATS; r++) {
            /* Without reuse: a fresh search each time, its cache empty. */
            am_search *fresh = NULL;
            am_search_new(&ses, &cfg, &fresh, NULL, &err);
            cold[r] = evaluate(fresh, parents, &cold_steps);
            am_search_free(fresh);
        }
        evaluate(s, parents, &warm_steps); /* the parents' prefixes, cached */
        for (int r = 0; r < REPEATS; r++) {
            for (size_t p = 0; p < N_PLANS; p++) {
                size_t cut = LEN - 10 + splitmix64(&rng) % 10;
                memcpy(kids[p], parents[p], cut * sizeof **kids);
                for (size_t i = cut; i < LEN; i++)
                    kids[p][i] = parents[splitmix64(&rng) % N_PLANS][i];
            }
            warm[r] = evaluate(s, kids, &warm_steps);
            memcpy(parents, kids, sizeof parents);
        }
        printf(" --jobs %u\n", jobs);
        bench_spread c = line("without prefix reuse (fresh cache)", cold, cold_steps);
        bench_spread w = line("with prefix reuse (children cut in the last 10)", warm, warm_steps);
        char key[64];
        snprintf(key, sizeof key, "evaluations_per_s_jobs%u_no_reuse", jobs);
        bench_json_spread(&j, key, c, "1/s");
        snprintf(key, sizeof key, "evaluations_per_s_jobs%u_reuse", jobs);
        bench_json_spread(&j, key, w, "1/s");
        am_search_free(s);
    }
    am_session_close(&ses);
    if (!bench_json_close(&j)) {
        fprintf(stderr, "bench: cannot write %s\n", argv[2]);
        return 2;
    }
    return 0;
}
