/* Test support: see plan_check.h. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "support/plan_check.h"
#include "../robots/libra/libra_model_file.h"
#include "tree.h"

#define POSE_EPS 1e-6  /* m and deg: moves are whole steps of at least 1 mm or 1 deg */
#define ANGLE_EPS 1e-6 /* deg: the plan file's 9 digits of a limit */

static double num(const am_tree *t, const am_node *n)
{
    assert_non_null(n);
    const char *text = t->text(n);
    assert_non_null(text);
    char *end;
    double v = strtod(text, &end);
    if (*end)
        fail_msg("%s:%d:%d: '%s' is not a number", t->file(n), t->line(n), t->col(n), text);
    return v;
}

void am_test_libra_ranges(const char *model, double range[AM_TEST_LEGS][2][2])
{
    /* The plugin's rule for what a value names, from the source tree. */
    char named[128], path[1024];
    am_error err = {0};
    const char *file = libra_model_file(model ? model : AM_TEST_LIBRA_DEFAULT_MODEL, named,
                                        sizeof named, &err);
    if (!file)
        fail_msg("%s", err.msg);
    snprintf(path, sizeof path, "%s%s", file[0] == '/' ? "" : AM_SRC_DIR "/", file);
    am_doc *doc = NULL;
    if (am_doc_load(path, &doc, &err) != AM_OK)
        fail_msg("%s: %s", path, err.msg);
    const am_tree *t = am_tree_reader();
    const am_node *legs = t->get(am_doc_root(doc), "legs");
    assert_non_null(legs);
    assert_int_equal(t->length(legs), AM_TEST_LEGS);
    const am_node *units = t->get(am_doc_root(doc), "units");
    assert_string_equal(t->text(t->get(units, "angle")), "deg");
    static const char *const keys[2] = {"hip_range", "knee_range"};
    for (size_t l = 0; l < AM_TEST_LEGS; l++)
        for (int j = 0; j < 2; j++) {
            const am_node *r = t->get(t->item(legs, l), keys[j]);
            range[l][j][0] = num(t, t->item(r, 0));
            range[l][j][1] = num(t, t->item(r, 1));
        }
    am_doc_free(doc);
}

typedef struct seen_state {
    double x, y, theta;
    char pegs[AM_TEST_LEGS][16];
} seen_state;

void am_test_plan_facts_of(const char *path, double torque_limit, am_test_plan_facts *out)
{
    memset(out, 0, sizeof *out);
    out->over_step = -1;
    am_doc *doc = NULL;
    am_error err = {0};
    if (am_doc_load(path, &doc, &err) != AM_OK)
        fail_msg("%s: %s", path, err.msg);
    const am_tree *t = am_tree_reader();
    const am_node *root = am_doc_root(doc);
    /* The ranges of the model the plan was made with (its robot_params). */
    const am_node *rp = t->get(root, "robot_params");
    const am_node *model = rp ? t->get(rp, "model") : NULL;
    double range[AM_TEST_LEGS][2][2];
    am_test_libra_ranges(model ? t->text(model) : NULL, range);
    assert_string_equal(t->text(t->get(root, "format")), "amplan-plan/1");
    assert_string_equal(t->text(t->get(root, "robot")), "libra");
    const am_node *res = t->get(root, "result");
    assert_non_null(res);
    out->reached = strcmp(t->text(t->get(res, "reached")), "true") == 0;
    const char *fs = t->text(t->get(res, "failed_step"));
    out->failed_step = fs && strcmp(fs, "~") && *fs ? strtol(fs, NULL, 10) : -1;
    const char *why = t->text(t->get(res, "failure"));
    snprintf(out->failure, sizeof out->failure, "%s", why && strcmp(why, "~") ? why : "");
    out->length = (long)num(t, t->get(res, "length"));
    out->result_peak = num(t, t->get(res, "peak_torque"));
    out->modules = t->length(t->get(root, "modules"));

    const am_node *trace = t->get(root, "trace");
    assert_non_null(trace);
    size_t n = t->length(trace);
    assert_true(n >= 1);
    out->steps = n - 1;
    seen_state *seen = calloc(n, sizeof *seen);
    assert_non_null(seen);
    static const char *const joint[2] = {"hip", "knee"};
    for (size_t i = 0; i < n; i++) {
        const am_node *step = t->item(trace, i);
        const am_node *ok = t->get(step, "ok");
        if (ok && strcmp(t->text(ok), "false") == 0)
            continue; /* a failing step: its reason, no state */
        const am_node *body = t->get(step, "body"), *legs = t->get(step, "legs");
        assert_non_null(body);
        assert_non_null(legs);
        assert_int_equal(t->length(legs), AM_TEST_LEGS);
        seen_state *s = &seen[out->states];
        s->x = num(t, t->get(body, "x"));
        s->y = num(t, t->get(body, "y"));
        s->theta = num(t, t->get(body, "theta"));
        out->held_last = 0;
        for (size_t l = 0; l < AM_TEST_LEGS; l++) {
            const am_node *leg = t->item(legs, l);
            const char *peg = t->text(t->get(leg, "peg"));
            snprintf(s->pegs[l], sizeof s->pegs[l], "%s", peg ? peg : "~");
            out->held_last += peg && *peg && strcmp(peg, "~") != 0;
            const am_node *q = t->get(leg, "q"), *tq = t->get(leg, "torque");
            for (int j = 0; j < 2; j++) {
                double a = num(t, t->item(q, (size_t)j)), tau = fabs(num(t, t->item(tq, (size_t)j)));
                if (a < range[l][j][0] - ANGLE_EPS || a > range[l][j][1] + ANGLE_EPS)
                    out->outside_limits++;
                if (tau > out->peak_torque)
                    out->peak_torque = tau;
                if (torque_limit > 0 && tau > torque_limit && out->over_step < 0) {
                    out->over_step = (long)i;
                    out->over_leg = (int)l + 1;
                    out->over_joint = joint[j];
                }
            }
        }
        for (size_t k = 0; k < out->states; k++) {
            const seen_state *e = &seen[k];
            if (fabs(e->x - s->x) < POSE_EPS && fabs(e->y - s->y) < POSE_EPS &&
                fabs(remainder(e->theta - s->theta, 360.0)) < POSE_EPS &&
                memcmp(e->pegs, s->pegs, sizeof s->pegs) == 0) {
                out->repeated++;
                break;
            }
        }
        out->states++;
    }
    free(seen);
    am_doc_free(doc);
}
