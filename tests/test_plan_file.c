/* The plan file's numbers against the trace they were written from: a plan
 * is traced in process, written with am_plan_write, read back with the
 * core's YAML reader, and every number of the trace (body pose, every leg's
 * points, angles and torques, the step records, the result and terms) must
 * equal the double it was written from to the file's 9 significant digits
 * (tasks/README.md, "Plan files"). The oracle is the relative error, not
 * the writer's format string. */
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

#include "macros.h"
#include "plan_file.h"
#include "search.h"
#include "session.h"
#include "support/open_session.h"
#include "support/run.h"
#include "tree.h"

#define RAD2DEG (180.0 / M_PI)

typedef struct checker {
    const am_tree *t;
    size_t numbers;      /* compared */
    size_t fine;         /* whose 6-significant-digit rounding is off by more than 9 digits allow */
    double worst;        /* largest relative error seen */
} checker;

/* 9 significant digits: the number read is within half a unit of the 9th
 * digit of the one written, |read - want| <= 5e-9 |want|; a magnitude under
 * 1e-12 may be written as 0 (no "-0", no rounding dust). */
static void same_number(checker *c, const am_node *n, double want, const char *what)
{
    assert_non_null(n);
    const char *text = c->t->text(n);
    assert_non_null(text);
    char *end;
    double got = strtod(text, &end);
    if (*end)
        fail_msg("%s: '%s' is not a number", what, text);
    double tol = fabs(want) < 1e-12 ? 1e-12 : 5e-9 * fabs(want);
    double e = fabs(got - want);
    if (!(e <= tol))
        fail_msg("%s at %d:%d: the file says %s, the trace %.17g (relative error %.3g, more "
                 "than 9 significant digits allow)",
                 what, c->t->line(n), c->t->col(n), text, want, fabs(want) > 0 ? e / fabs(want) : e);
    if (fabs(want) >= 1e-12 && e / fabs(want) > c->worst)
        c->worst = e / fabs(want);
    /* Would 6 digits have done? Counts the numbers that tell 6 from 9. */
    char six[64];
    snprintf(six, sizeof six, "%.6g", want);
    if (fabs(strtod(six, NULL) - want) > tol)
        c->fine++;
    c->numbers++;
}

static void same_pair(checker *c, const am_node *seq, const double want[2], const char *what)
{
    assert_non_null(seq);
    assert_int_equal(c->t->length(seq), 2);
    same_number(c, c->t->item(seq, 0), want[0], what);
    same_number(c, c->t->item(seq, 1), want[1], what);
}

static void same_state(checker *c, const am_node *step, const am_state_desc *d)
{
    const am_tree *t = c->t;
    const am_node *body = t->get(step, "body");
    assert_non_null(body);
    same_number(c, t->get(body, "x"), d->body.x, "body x");
    same_number(c, t->get(body, "y"), d->body.y, "body y");
    same_number(c, t->get(body, "theta"), d->body.theta * RAD2DEG, "body theta");
    const am_node *legs = t->get(step, "legs");
    assert_non_null(legs);
    assert_int_equal(t->length(legs), d->n_limbs);
    static const char *const names[] = {"hip", "knee", "foot"};
    for (uint32_t l = 0; l < d->n_limbs; l++) {
        const am_node *leg = t->item(legs, l);
        const am_limb_desc *ld = &d->limb[l];
        for (uint32_t k = 0; k < ld->n_points && k < 3; k++)
            same_pair(c, t->get(leg, names[k]), ld->point[k], names[k]);
        const am_node *q = t->get(leg, "q"), *tq = t->get(leg, "torque");
        assert_int_equal(t->length(q), ld->n_joints);
        assert_int_equal(t->length(tq), ld->n_joints);
        for (uint32_t j = 0; j < ld->n_joints; j++) {
            same_number(c, t->item(q, j), ld->q[j] * RAD2DEG, "joint angle");
            same_number(c, t->item(tq, j), ld->torque[j], "joint torque");
        }
    }
    same_number(c, t->get(step, "peak_torque"), d->peak_torque, "peak_torque");
}

/* A one-thread search on a session opened on task. */
static am_search *open_search(am_session *ses, const char *task)
{
    am_test_open_session(ses, task, 1);
    am_search_config cfg = {0};
    cfg.jobs = 1;
    cfg.seed = 1;
    am_search *s = NULL;
    am_error err = {0};
    assert_int_equal(am_search_new(ses, &cfg, &s, NULL, &err), AM_OK);
    return s;
}

/* Trace plan (a plan file) on task, write it, read it back, compare. */
static void check_plan(const char *task, const char *plan, size_t *numbers, size_t *fine)
{
    am_session ses;
    am_search *s = open_search(&ses, task);
    am_error err = {0};
    am_plan_in in;
    assert_int_equal(am_plan_read(plan, &ses, &in, &err), AM_OK);
    am_trace tr;
    assert_int_equal(am_search_trace(s, in.module, NULL, in.n, &tr, &err), AM_OK);
    assert_true(tr.n > 0);

    char path[256];
    am_test_tmp_path(path, sizeof path, "numbers.plan.yaml");
    am_plan_meta meta = {0};
    meta.replay = 1;
    meta.replayed_from = plan;
    assert_int_equal(am_plan_write(path, &ses, s, &meta, &tr, &err), AM_OK);

    am_doc *doc = NULL;
    assert_int_equal(am_doc_load(path, &doc, &err), AM_OK);
    checker c = {am_tree_reader(), 0, 0, 0};
    const am_tree *t = c.t;
    const am_node *root = am_doc_root(doc);

    const am_node *res = t->get(root, "result");
    assert_non_null(res);
    same_number(&c, t->get(res, "fitness"), tr.fitness, "fitness");
    same_number(&c, t->get(res, "peak_torque"), tr.peak_torque, "result peak_torque");
    same_number(&c, t->get(res, "power"), tr.power, "result power");
    const am_node *terms = t->get(root, "terms");
    assert_non_null(terms);
    same_number(&c, t->get(terms, "d_body"), tr.terms.d_body, "d_body");
    same_number(&c, t->get(terms, "d_limbs"), tr.terms.d_limbs, "d_limbs");
    same_number(&c, t->get(terms, "power"), tr.terms.power, "terms power");
    same_number(&c, t->get(terms, "stability"), tr.terms.stability, "stability");

    const am_node *trace = t->get(root, "trace");
    assert_non_null(trace);
    assert_int_equal(t->length(trace), tr.n + 1);
    same_state(&c, t->item(trace, 0), &tr.start);
    for (size_t i = 0; i < tr.n; i++) {
        const am_node *step = t->item(trace, i + 1);
        const am_trace_step *ts = &tr.step[i];
        assert_string_equal(t->text(t->get(step, "module")), ses.modules[ts->module].id);
        if (!ts->step.ok)
            continue; /* a failing step records its reason, not a state */
        same_state(&c, step, &ts->desc);
        same_number(&c, t->get(step, "torque_ratio"), ts->step.torque_ratio, "torque_ratio");
        same_number(&c, t->get(step, "power"), ts->step.power, "step power");
        same_number(&c, t->get(step, "stability"), ts->step.stability, "step stability");
    }
    print_message("%s: %zu numbers of %zu steps within 9 significant digits (worst relative "
                  "error %.2g); %zu of them need more than 6\n",
                  plan, c.numbers, tr.n, c.worst, c.fine);
    *numbers = c.numbers;
    *fine = c.fine;

    am_doc_free(doc);
    unlink(path);
    am_trace_free(&tr);
    am_plan_in_free(&in);
    am_search_free(s);
    am_session_close(&ses);
}

static void test_numbers_read_back(void **state)
{
    (void)state;
    size_t numbers, fine;
    /* The ladder's bfs plan: rotations, releases and grasps. */
    check_plan("tasks/ladder.yaml", "tests/fixtures/plans/ladder_bfs.plan.yaml", &numbers, &fine);
    assert_true(numbers > 1000);
    /* The check can tell 9 digits from 6: most numbers need more. */
    assert_true(fine > numbers / 2);
    /* A plan that fails: its steps up to the failing one. */
    check_plan("tasks/ladder.yaml", "tests/fixtures/plans/release_all.plan.yaml", &numbers, &fine);
    assert_true(numbers > 0);
}

/* Names with every kind of awkward byte come back as they were written:
 * DEL (0x7F, which the hand-written quoting let through raw), C0 controls,
 * quotes, backslashes, a line break, UTF-8; a byte that is not UTF-8 comes
 * back as U+FFFD (libyaml writes only UTF-8), never as a file the reader
 * refuses. Plan file and macro-module library alike. */
static void test_strings_round_trip(void **state)
{
    (void)state;
    static const char nasty[] = "a\x7f" "b\x01\x1b[2J\t\"q\" \\ n\nx \xc3\xa9 \x7f";
    static const char bad_utf8[] = "ok \xff\xfe end";
    am_session ses;
    am_search *s = open_search(&ses, "tasks/ladder.yaml");
    am_error err = {0};
    uint32_t mods[3] = {0, 1, 2};
    am_trace tr;
    assert_int_equal(am_search_trace(s, mods, NULL, 3, &tr, &err), AM_OK);
    const char *task_name = ses.task->name;
    ses.task->name = nasty;
    am_plan_meta meta = {0};
    meta.replay = 1;
    meta.replayed_from = nasty;
    meta.outcome = bad_utf8;
    char *text = NULL;
    size_t len = 0;
    assert_int_equal(am_plan_text(&ses, s, &meta, &tr, &text, &len, &err), AM_OK);
    for (size_t i = 0; i < len; i++) /* every control byte is escaped */
        assert_true(text[i] == '\n' || ((unsigned char)text[i] >= 0x20 && text[i] != 0x7f));
    am_doc *doc = NULL;
    assert_int_equal(am_doc_parse("nasty.plan.yaml", text, len, &doc, &err), AM_OK);
    const am_tree *t = am_tree_reader();
    const am_node *root = am_doc_root(doc);
    assert_string_equal(t->text(t->get(root, "task")), nasty);
    assert_string_equal(t->text(t->get(root, "replay_of")), nasty);
    assert_string_equal(t->text(t->get(root, "outcome")), "ok \xef\xbf\xbd\xef\xbf\xbd end");
    am_doc_free(doc);
    am_plan_in in;
    assert_int_equal(am_plan_parse("nasty.plan.yaml", text, len, &ses, &in, &err), AM_OK);
    assert_int_equal(in.n, tr.n);
    assert_string_equal(in.task, nasty);
    am_plan_in_free(&in);
    free(text);

    /* The macro library: learned_from is the task's name. */
    char lib[256];
    am_test_tmp_path(lib, sizeof lib, "nasty.modules.yaml");
    unlink(lib);
    uint32_t rep[4] = {0, 1, 0, 1};
    size_t added = 0;
    assert_int_equal(am_macro_learn(lib, &ses, rep, 4, &added, &err), AM_OK);
    assert_int_equal(added, 1);
    assert_int_equal(am_doc_load(lib, &doc, &err), AM_OK);
    root = am_doc_root(doc);
    const am_node *m = t->item(t->get(root, "modules"), 0);
    assert_string_equal(t->text(t->get(m, "learned_from")), nasty);
    am_doc_free(doc);
    am_macro_lib ml;
    assert_int_equal(am_macro_lib_load(&ml, &ses, (const char *const[]){lib}, 1, &err), AM_OK);
    assert_int_equal(ml.n, 1);
    assert_int_equal(ml.macro[0].n, 2);
    am_macro_lib_free(&ml);
    unlink(lib);

    /* am_yaml_quote (the sweep records) writes what libyaml reads back. */
    char *q = NULL;
    size_t qn = 0;
    FILE *f = open_memstream(&q, &qn);
    fputs("k: ", f);
    am_yaml_quote(f, nasty);
    fclose(f);
    assert_null(strchr(q, 0x7f));
    assert_int_equal(am_doc_parse("quoted", q, qn, &doc, &err), AM_OK);
    assert_string_equal(t->text(t->get(am_doc_root(doc), "k")), nasty);
    am_doc_free(doc);
    free(q);

    ses.task->name = task_name;
    am_trace_free(&tr);
    am_search_free(s);
    am_session_close(&ses);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers_read_back),
        cmocka_unit_test(test_strings_round_trip),
    };
    return cmocka_run_group_tests_name("plan_file", tests, NULL, NULL);
}
