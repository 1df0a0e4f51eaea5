/* LIBRA plans do not depend on where the task sits, in what unit it is
 * written, or how its pegs are numbered (robots/libra/README.md, "Exact
 * states"): the same ladder moved by a vector that is not a multiple of the
 * peg pitch, written in cm and in m, and with its peg ids reversed has the
 * same shortest plan length; moved and in other units the GA finds the same
 * plan, module for module (before the lattice, the moved copy gave another
 * GA plan, and its shortest plan had 25 modules against 24). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "support/run.h"

#define TASKS "tests/fixtures/tasks/"

static am_test_result r;

#define RUN(...) am_test_amplan_run((const char *const[]){__VA_ARGS__, NULL}, &r)

static const char *const variants[] = {"frame_in", "frame_moved", "frame_cm", "frame_m",
                                       "frame_perm"};

/* The plan file's modules: line, malloc'ed. */
static char *modules_line(const char *path)
{
    char *text = am_test_slurp(path);
    assert_non_null(text);
    const char *m = strstr(text, "\nmodules: [");
    assert_non_null(m);
    const char *end = strchr(m + 1, '\n');
    char *line = strndup(m + 1, (size_t)(end - m - 1));
    free(text);
    return line;
}

static long result_length(const char *path)
{
    char *text = am_test_slurp(path);
    assert_non_null(text);
    const char *at = strstr(text, "\nresult: {");
    assert_non_null(at);
    at = strstr(at, ", length: ");
    assert_non_null(at);
    long n = strtol(at + strlen(", length: "), NULL, 10);
    free(text);
    return n;
}

static void test_same_shortest_length(void **state)
{
    (void)state;
    long first = -1;
    for (size_t i = 0; i < sizeof variants / sizeof *variants; i++) {
        char task[256], out[256];
        snprintf(task, sizeof task, TASKS "%s.yaml", variants[i]);
        am_test_tmp_path(out, sizeof out, "frame.plan.yaml");
        int st = RUN("-t", task, "--planner", "bfs", "--jobs", "1", "--quiet", "--no-lcm",
                     "--out", out);
        if (st != 0)
            print_error("%s:\n%s\n%s\n", variants[i], r.out, r.err);
        assert_int_equal(st, 0);
        long n = result_length(out);
        if (first < 0)
            first = n;
        if (n != first)
            print_error("%s: %ld modules, frame_in: %ld\n", variants[i], n, first);
        assert_int_equal(n, first);
    }
}

static void test_same_ga_plan(void **state)
{
    (void)state;
    char *first = NULL;
    for (size_t i = 0; i < 4; i++) { /* not frame_perm: other ids, other NXX */
        char task[256], out[256];
        snprintf(task, sizeof task, TASKS "%s.yaml", variants[i]);
        am_test_tmp_path(out, sizeof out, "frame.plan.yaml");
        int st = RUN("-t", task, "--jobs", "2", "--quiet", "--no-lcm", "--param",
                     "ga.generations=80", "--param", "ga.population=40", "--out", out);
        if (st != 0)
            print_error("%s:\n%s\n%s\n", variants[i], r.out, r.err);
        assert_int_equal(st, 0);
        char *line = modules_line(out);
        if (!first)
            first = line;
        else {
            if (strcmp(line, first) != 0)
                print_error("%s: %s\nframe_in: %s\n", variants[i], line, first);
            assert_string_equal(line, first);
            free(line);
        }
    }
    free(first);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_shortest_length),
        cmocka_unit_test(test_same_ga_plan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
