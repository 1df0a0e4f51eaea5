/* LIBRA's geometry as a parameter (robots/libra/README.md, "Named models" and
 * "The geometry study"): a model name is robots/libra/models/NAME.yaml and
 * "premises" is the default ("reconstruction" the first reconstruction); a
 * geometry file changes the model (a link split changes the reach and the
 * complete search's shortest plan); bad values are one-line errors, exit 2;
 * and the study's script runs end to end on a 2-sample grid. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "../robots/libra/libra_model.h"
#include "support/run.h"
#include "tree.h"

static am_test_result r;

static void load_model(const char *path, libra_model *m)
{
    const am_tree *t = am_tree_reader();
    const am_node *root = NULL;
    am_error err = {0};
    char buf[2048];
    if (t->load(path, &root, &err) != AM_OK || libra_model_load(t, root, m, &err) != AM_OK)
        fail_msg("%s", am_error_format(&err, buf, sizeof buf));
    t->release(root);
}

/* A copy of the reconstruction model with link 1 and link 2 of the given lengths. */
static void write_split(const char *path, double l1, double l2)
{
    char *text = am_test_slurp(AM_SRC_DIR "/robots/libra/models/reconstruction.yaml");
    assert_non_null(text);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    char *a = strstr(text, "link1: {length: 0.16");
    char *b = strstr(text, "link2: {length: 0.16");
    assert_non_null(a);
    assert_non_null(b);
    *a = *b = '\0';
    fprintf(f, "%slink1: {length: %g%slink2: {length: %g%s", text, l1,
            a + strlen("link1: {length: 0.16"), l2, b + strlen("link2: {length: 0.16"));
    fclose(f);
    free(text);
}

static void test_model_names(void **state)
{
    (void)state;
    char buf[128];
    am_error err = {0};
    assert_string_equal(libra_model_file("reconstruction", buf, sizeof buf, &err),
                        "robots/libra/models/reconstruction.yaml");
    /* Anything with a '/' or a '.' is a path, as before. */
    assert_string_equal(
        libra_model_file("robots/libra/models/premises.yaml", buf, sizeof buf, &err),
        "robots/libra/models/premises.yaml");
    assert_string_equal(libra_model_file("mine.yaml", buf, sizeof buf, &err), "mine.yaml");
    assert_null(libra_model_file("", buf, sizeof buf, &err));
    assert_int_equal(err.code, AM_ERR_INPUT);
    char longname[80];
    memset(longname, 'x', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    assert_null(libra_model_file(longname, buf, sizeof buf, &err));
    assert_non_null(strstr(err.msg, "at most 64 characters"));
}

/* The default (no libra.model) is the named model "premises": the complete
 * search's whole plan file, outside its run: line, is the same. */
static void test_premises_is_the_default(void **state)
{
    (void)state;
    char out_default[512], out_named[512];
    am_test_tmp_path(out_default, sizeof out_default, "default.plan.yaml");
    am_test_tmp_path(out_named, sizeof out_named, "premises.plan.yaml");
    const char *def[] = {"-t", "tests/fixtures/tasks/modified_ladder_step3.yaml", "--planner",
                         "bfs", "--no-lcm", "--quiet", "--out", out_default, NULL};
    const char *named[] = {"-t", "tests/fixtures/tasks/modified_ladder_step3.yaml", "--planner",
                           "bfs", "--param", "libra.model=premises", "--no-lcm", "--quiet", "--out",
                           out_named, NULL};
    int rc = am_test_amplan_run(def, &r);
    assert_int_equal(am_test_amplan_run(named, &r), rc);
    char *a = am_test_plan_body(out_default), *b = am_test_plan_body(out_named);
    assert_non_null(a);
    assert_non_null(b);
    /* The robot's parameters are in the file: the default's name is written. */
    assert_non_null(strstr(a, "model: \"premises\""));
    assert_string_equal(a, b);
    free(a);
    free(b);
}

/* A link split changes the model (its reach) and the complete search's answer
 * on a small task; the named model gives the default's answer. */
static void test_link_split_changes_the_plan(void **state)
{
    (void)state;
    char path[512], out[512];
    am_test_tmp_path(path, sizeof path, "split.yaml");
    am_test_tmp_path(out, sizeof out, "split.plan.yaml");
    write_split(path, 0.15, 0.17);
    libra_model m;
    load_model(path, &m);
    assert_true(m.min_reach > 0.019 && m.min_reach < 0.021);
    assert_true(m.max_reach > 0.319 && m.max_reach < 0.321);
    char model[600], named_out[512];
    snprintf(model, sizeof model, "libra.model=%s", path);
    const char *split[] = {"-t", "tests/fixtures/tasks/reconstruction/modified_ladder_step3.yaml",
                           "--planner", "bfs", "--param", model, "--no-lcm", "--quiet", "--out",
                           out, NULL};
    assert_int_equal(am_test_amplan_run(split, &r), 0);
    char *a = am_test_plan_body(out);
    am_test_tmp_path(named_out, sizeof named_out, "named.plan.yaml");
    const char *named[] = {"-t", "tests/fixtures/tasks/reconstruction/modified_ladder_step3.yaml",
                           "--planner", "bfs", "--param", "libra.model=reconstruction",
                           "--no-lcm", "--quiet", "--out", named_out, NULL};
    assert_int_equal(am_test_amplan_run(named, &r), 0);
    char *b = am_test_plan_body(named_out);
    assert_non_null(a);
    assert_non_null(b);
    char *la = strstr(a, "\nresult:"), *lb = strstr(b, "\nresult:");
    assert_non_null(la);
    assert_non_null(lb);
    la[strcspn(la + 1, "\n") + 1] = lb[strcspn(lb + 1, "\n") + 1] = '\0';
    if (!strcmp(la, lb))
        fail_msg("the split model planned as the default: %s", la);
    free(a);
    free(b);
}

static void one_line(const char *err, const char *want)
{
    if (!strstr(err, want))
        fail_msg("got '%s', want '%s'", err, want);
    const char *nl = strchr(err, '\n');
    assert_true(nl == NULL || nl[1] == '\0');
}

/* Bad values: one line each, exit 2 (a number at its file:line:col). */
static void test_bad_values(void **state)
{
    (void)state;
    char path[512], model[600];
    am_test_tmp_path(path, sizeof path, "bad_split.yaml");
    write_split(path, -0.16, 0.16);
    snprintf(model, sizeof model, "libra.model=%s", path);
    const char *bad[] = {"-t", "tasks/ladder.yaml", "--param", model, "--list-modules", "--no-lcm",
                         NULL};
    assert_int_equal(am_test_amplan_run(bad, &r), 2);
    one_line(r.err, "bad_split.yaml:");
    one_line(r.err, "'length' must be positive, got -0.16");
    const char *empty[] = {"-t", "tasks/ladder.yaml", "--param", "libra.model=", "--list-modules",
                           "--no-lcm", NULL};
    assert_int_equal(am_test_amplan_run(empty, &r), 2);
    one_line(r.err, "libra.model is empty");
}

/* The study's script on a 2-sample grid: sample 0 (today's) answers every
 * question as make paper's searches do; sample 1 cannot be posed (a 24-in,
 * 8-in ladder); the tables, plots and the rule's choice are written. */
static void test_study_two_samples(void **state)
{
    (void)state;
    char out[512], cmd[4096], build[512];
    am_test_tmp_path(out, sizeof out, "study");
    snprintf(build, sizeof build, "%s", am_test_amplan());
    char *slash = strrchr(build, '/');
    assert_non_null(slash);
    *slash = '\0';
    snprintf(cmd, sizeof cmd, "cd %s && rm -rf %s && tools/geometry_study/study.sh %s %s 2 > %s.log 2>&1",
             AM_SRC_DIR, out, build, out, out);
    if (system(cmd) != 0) {
        snprintf(cmd, sizeof cmd, "%s.log", out);
        char *log = am_test_slurp(cmd);
        fail_msg("study.sh failed: %s", log ? log : "(no log)");
    }
    snprintf(cmd, sizeof cmd, "%s/geometries.tsv", out);
    char *tsv = am_test_slurp(cmd);
    assert_non_null(tsv);
    /* sample, 14 parameters, 2 starts, then the questions in generate.py's order. */
    char *row0 = strstr(tsv, "\n0\t");
    char *row1 = strstr(tsv, "\n1\t");
    assert_non_null(row0);
    assert_non_null(row1);
    *row1 = '\0';
    assert_non_null(strstr(row0, "\t7:7,8,2\t7:13,23,20\tplan\tnone\tplan\tnone\tnone\tplan\tplan\t"));
    assert_non_null(strstr(row1 + 1, "\tnone\tnone\tunposed\tunposed\tunposed\tunposed\tunposed\tunposed\tunposed"));
    free(tsv);
    struct stat st;
    snprintf(cmd, sizeof cmd, "%s/plots/F3.svg", out);
    assert_int_equal(stat(cmd, &st), 0);
    snprintf(cmd, sizeof cmd, "%s/choice.md", out);
    char *choice = am_test_slurp(cmd);
    assert_non_null(choice);
    /* Today's climbs the plain ladder only with rotation: the rule finds no sample. */
    assert_non_null(strstr(choice, "none meets the premises"));
    free(choice);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_names),
        cmocka_unit_test(test_premises_is_the_default),
        cmocka_unit_test(test_link_split_changes_the_plan),
        cmocka_unit_test(test_bad_values),
        cmocka_unit_test(test_study_two_samples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
