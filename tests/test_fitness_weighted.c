/* The weighted fitness plugin (plugins/fitness_weighted), loaded by name:
 * hand-computed scores of equation (2), the sign of each weight, and that
 * with the defaults reaching a stage outweighs every length and power
 * penalty of a 200-module plan. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <amplan/fitness.h>

#include "loader.h"
#include "session.h"
#include "tree.h"

typedef struct fx {
    am_loader *l;
    am_plugin *p;
    const am_fitness_def *d;
    void *inst;
    am_host_ctx ctx;
    am_host host;
} fx;

static const char *const names[6] = {"w_body",    "w_limbs",  "w_power",
                                     "w_reached", "w_length", "w_stability"};

/* Open "weighted" with the given weights ("NAME=VALUE" pairs, NULL-ended). */
static void open_weighted(fx *f, const char *const *set)
{
    memset(f, 0, sizeof *f);
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &f->l, &err), AM_OK);
    am_status st = am_loader_find(f->l, AM_KIND_FITNESS, "weighted", &f->p, &err);
    if (st != AM_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(st, AM_OK);
    for (; set && *set; set++) {
        char buf[128];
        snprintf(buf, sizeof buf, "%s", *set);
        char *eq = strchr(buf, '=');
        *eq = 0;
        assert_int_equal(am_plugin_set_param(f->p, buf, eq + 1, "test", &err), AM_OK);
    }
    f->d = (const am_fitness_def *)f->p->header;
    f->ctx = (am_host_ctx){"weighted", 1};
    f->host = (am_host){sizeof(am_host), AM_ABI_MAJOR, AM_ABI_MINOR, &f->ctx, am_host_log,
                        am_tree_reader(), NULL};
    am_params params = am_plugin_params(f->p);
    assert_int_equal(f->d->create(&f->host, &params, &f->inst, &err), AM_OK);
}

static void close_weighted(fx *f)
{
    f->d->destroy(f->inst);
    f->d->destroy(NULL);
    am_plugin_release(f->p);
    am_loader_free(f->l);
}

static void test_descriptor(void **state)
{
    (void)state;
    fx f;
    open_weighted(&f, NULL);
    const am_plugin_header *h = &f.d->header;
    assert_string_equal(h->name, "weighted");
    assert_int_equal(h->kind, AM_KIND_FITNESS);
    assert_int_equal(h->n_params, 6);
    const char *units[6] = {"1/m", "1/m", "1/(W*step)", "per stage", "per module",
                            "per unit of the stability factor"};
    for (int i = 0; i < 6; i++) {
        assert_string_equal(h->params[i].name, names[i]);
        assert_int_equal(h->params[i].type, AM_PARAM_REAL);
        assert_string_equal(h->params[i].unit, units[i]);
        assert_true(strlen(h->params[i].help) > 10);
        assert_true(h->params[i].def > 0);
        assert_true(h->params[i].min <= h->params[i].def && h->params[i].def <= h->params[i].max);
    }
    /* The help says the progress is signed, not the paper's |D_body|. */
    assert_non_null(strstr(h->params[0].help, "signed"));
    close_weighted(&f);
}

static void test_hand_computed(void **state)
{
    (void)state;
    const char *w[] = {"w_body=2", "w_limbs=3", "w_power=0.5", "w_reached=7", "w_length=0.25",
                       "w_stability=4", NULL};
    fx f;
    open_weighted(&f, w);
    am_fitness_terms t;
    memset(&t, 0, sizeof t);
    t.d_body = 0.5;
    t.d_limbs = -0.2;
    t.power = 3;
    t.reached = 1;
    t.length = 8;
    t.stability = 0.25;
    /* 2*0.5 + 3*(-0.2) - 0.5*3 + 7*1 - 0.25*8 - 4*0.25 = 1 - 0.6 - 1.5 + 7 - 2 - 1 */
    assert_true(fabs(f.d->score(f.inst, &t) - 2.9) < 1e-12);
    memset(&t, 0, sizeof t);
    assert_true(f.d->score(f.inst, &t) == 0);
    /* The flags and stage counters do not enter the score. */
    t.failed = 1;
    t.goal = 1;
    t.stage = 3;
    t.n_stages = 4;
    assert_true(f.d->score(f.inst, &t) == 0);
    close_weighted(&f);

    /* The defaults (README.md): 10, 10, 0.002, 100, 0.05, 1. */
    open_weighted(&f, NULL);
    memset(&t, 0, sizeof t);
    t.d_body = 0.6;
    t.d_limbs = 1.5;
    t.power = 45;
    t.reached = 1;
    t.length = 60;
    t.stability = 0.2;
    /* 6 + 15 - 0.09 + 100 - 3 - 0.2 */
    assert_true(fabs(f.d->score(f.inst, &t) - 117.71) < 1e-9);
    close_weighted(&f);
}

/* Raising each term by one unit changes the score by +w or -w. */
static void test_each_weight_sign(void **state)
{
    (void)state;
    fx f;
    open_weighted(&f, NULL);
    const int sign[6] = {+1, +1, -1, +1, -1, -1};
    am_fitness_terms base;
    memset(&base, 0, sizeof base);
    base.d_body = 0.1;
    base.d_limbs = 0.2;
    base.power = 10;
    base.length = 20;
    base.stability = 0.3;
    double s0 = f.d->score(f.inst, &base);
    for (int i = 0; i < 6; i++) {
        am_fitness_terms t = base;
        double *term[6] = {&t.d_body, &t.d_limbs, &t.power, &t.reached, &t.length, &t.stability};
        *term[i] += 1;
        double delta = f.d->score(f.inst, &t) - s0;
        double w = f.d->header.params[i].def;
        if (fabs(delta - sign[i] * w) > 1e-9 * (1 + w))
            print_error("%s: score moved by %g, expected %g\n", names[i], delta, sign[i] * w);
        assert_true(fabs(delta - sign[i] * w) <= 1e-9 * (1 + w));
    }
    /* Signed progress: moving away from the target scores below staying. */
    am_fitness_terms away = base;
    away.d_body = -0.1;
    assert_true(f.d->score(f.inst, &away) < f.d->score(f.inst, &base));
    close_weighted(&f);

    /* A zero weight switches its term off. */
    for (int i = 0; i < 6; i++) {
        char set[64];
        snprintf(set, sizeof set, "%s=0", names[i]);
        const char *w[] = {set, NULL};
        open_weighted(&f, w);
        am_fitness_terms t = base;
        double before = f.d->score(f.inst, &t);
        double *term[6] = {&t.d_body, &t.d_limbs, &t.power, &t.reached, &t.length, &t.stability};
        *term[i] += 5;
        assert_true(fabs(f.d->score(f.inst, &t) - before) < 1e-12);
        close_weighted(&f);
    }
}

/* With the defaults, a 200-module plan that reaches one stage at the worst
 * holding power a feasible LIBRA state can need (all six joints at the 21.18
 * N*m saturation: 6 * (21.18 / (200 * 0.03))^2 * 2 ohm = 149.5 W) and the
 * worst stability (ratio 1) still beats an empty plan that made the same
 * progress without reaching it. */
static void test_goal_dominates(void **state)
{
    (void)state;
    fx f;
    open_weighted(&f, NULL);
    const double worst_power = 6 * pow(21.18 / (200 * 0.03), 2) * 2.0;
    am_fitness_terms reach;
    memset(&reach, 0, sizeof reach);
    reach.d_body = 0.6;
    reach.reached = 1;
    reach.length = 200;
    reach.power = 200 * worst_power;
    reach.stability = 1;
    am_fitness_terms none;
    memset(&none, 0, sizeof none);
    none.d_body = 0.6;
    assert_true(f.d->score(f.inst, &reach) > f.d->score(f.inst, &none));
    close_weighted(&f);
}

static void test_bad_weight_refused(void **state)
{
    (void)state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    am_plugin *p;
    assert_int_equal(am_loader_find(l, AM_KIND_FITNESS, "weighted", &p, &err), AM_OK);
    assert_int_equal(am_plugin_set_param(p, "w_body", "-1", "test", &err), AM_ERR_INPUT);
    assert_int_equal(am_plugin_set_param(p, "w_bdy", "1", "test", &err), AM_ERR_INPUT);
    am_plugin_release(p);
    am_loader_free(l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptor),
        cmocka_unit_test(test_hand_computed),
        cmocka_unit_test(test_each_weight_sign),
        cmocka_unit_test(test_goal_dominates),
        cmocka_unit_test(test_bad_weight_refused),
    };
    return cmocka_run_group_tests_name("fitness_weighted", tests, NULL, NULL);
}
