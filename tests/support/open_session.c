#include "support/open_session.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <string.h>

#include "tree.h"

void am_test_open_session(am_session *s, const char *task, int with_planner)
{
    am_test_open_session_param(s, task, with_planner, NULL);
}

void am_test_open_session_param(am_session *s, const char *task, int with_planner,
                                const char *param)
{
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
    if (param)
        o.params[o.n_params++] = param;
    am_error err = {0};
    am_status st = am_session_open(s, &o, &err);
    if (st == AM_OK && with_planner)
        st = am_session_planner(s, &o, &err);
    if (st != AM_OK) {
        char line[2048];
        print_error("%s\n", am_error_format(&err, line, sizeof line));
    }
    assert_int_equal(st, AM_OK);
}

am_search *am_test_new_search(am_session *ses, unsigned jobs)
{
    am_search_config cfg = {0};
    cfg.jobs = jobs;
    cfg.seed = 1;
    am_search *s = NULL;
    am_error err = {0};
    am_status st = am_search_new(ses, &cfg, &s, NULL, &err);
    if (st != AM_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(st, AM_OK);
    return s;
}

void am_test_assert_same_eval(const am_eval *a, const am_eval *b)
{
    assert_memory_equal(&a->fitness, &b->fitness, sizeof a->fitness);
    assert_int_equal(a->used, b->used);
    assert_int_equal(a->failed, b->failed);
    assert_int_equal(a->reached, b->reached);
    assert_memory_equal(&a->peak_torque, &b->peak_torque, sizeof a->peak_torque);
    assert_memory_equal(&a->terms, &b->terms, sizeof a->terms);
}
