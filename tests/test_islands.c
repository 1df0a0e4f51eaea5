/* GA islands (mpirun -n N amplan ... --islands): one island is the plain
 * run with its seed; two islands give the same plan file every time (the
 * migration is synchronous); their island 0 is not the plain run (the
 * migrants were taken in). Without mpirun, --islands is refused in one
 * line. The mpirun tests skip when Open MPI or build/amplan-mpi is missing
 * (make deps-mpi). They run the release build: MPI's own allocations are
 * not ours to check. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "support/run.h"

static am_test_result r;

/* A short GA on the ladder: a fraction of a second, migrations every 5
 * generations. */
#define GA_ARGS "-t", "tasks/ladder.yaml", "--param", "ga.population=40", "--param", \
        "ga.generations=30", "--seed", "4", "--jobs", "1", "--quiet", "--no-lcm"

static void test_islands_need_mpirun(void **state)
{
    (void)state;
    char out[256];
    am_test_tmp_path(out, sizeof out, "isl.plan.yaml");
    const char *args[] = {GA_ARGS, "--islands", "--out", out, NULL};
    unsetenv("OMPI_COMM_WORLD_SIZE");
    assert_int_equal(am_test_amplan_run(args, &r), 2);
    assert_non_null(strstr(r.err, "--islands runs one GA island per MPI rank"));
    const char *bad[] = {GA_ARGS, "--migrate-every", "5", NULL};
    assert_int_equal(am_test_amplan_run(bad, &r), 2);
    assert_non_null(strstr(r.err, "--migrate-every needs --islands"));
    assert_int_equal(access(out, F_OK), -1);
}

static char release[512], mpirun[64] = "/usr/bin/mpirun";

static int have_mpi(void)
{
    char mpi[512];
    snprintf(release, sizeof release, "%s/build/amplan", AM_SRC_DIR);
    snprintf(mpi, sizeof mpi, "%s/build/amplan-mpi", AM_SRC_DIR);
    if (access(mpirun, X_OK) != 0 || access(mpi, X_OK) != 0) {
        print_message("mpirun or build/amplan-mpi missing (make deps-mpi; make): skipped\n");
        return 0;
    }
    /* mpirun refuses root unless told; the test machines run as root. */
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    return 1;
}

/* mpirun -n N release GA_ARGS --islands --migrate-every 5 --out out. */
static void islands(const char *n, const char *out)
{
    const char *argv[] = {mpirun, "--oversubscribe", "-n", n, release, GA_ARGS, "--islands",
                          "--migrate-every", "5", "--out", out, NULL};
    assert_int_equal(am_test_run(argv, NULL, &r), 0);
    /* 30 generations do not reach the goal: exit 1 from every rank. */
    if (r.status != 1)
        fail_msg("mpirun -n %s --islands: exit %d\n%s\n%s", n, r.status, r.out, r.err);
    assert_non_null(strstr(r.out, "islands: the best plan is island "));
}

static char *body(const char *path)
{
    char *b = am_test_plan_body(path);
    if (!b)
        fail_msg("%s is not a complete plan file", path);
    return b;
}

static void test_islands_deterministic(void **state)
{
    (void)state;
    if (!have_mpi())
        skip();
    char plain[256], one[256], a[256], b[256];
    am_test_tmp_path(plain, sizeof plain, "plain.plan.yaml");
    am_test_tmp_path(one, sizeof one, "isl1.plan.yaml");
    am_test_tmp_path(a, sizeof a, "isl2a.plan.yaml");
    am_test_tmp_path(b, sizeof b, "isl2b.plan.yaml");
    const char *args[] = {release, GA_ARGS, "--out", plain, NULL};
    assert_int_equal(am_test_run(args, NULL, &r), 0);
    assert_int_equal(r.status, 1);

    /* One island: the plain run. */
    islands("1", one);
    char *p = body(plain), *x = body(one);
    assert_string_equal(x, p);
    free(x);

    /* Two islands, twice: the same plan file; not the plain run's. */
    islands("2", a);
    char *island_lines = strdup(r.out);
    islands("2", b);
    char *y = body(a), *z = body(b);
    assert_string_equal(y, z);
    assert_string_not_equal(y, p);
    print_message("%s", strstr(island_lines, "islands: "));
    /* Island 0 alone is not the plain seed-4 run: it took migrants. */
    const char *plain_fit = strstr(p, "\nresult: {");
    assert_non_null(plain_fit);
    plain_fit = strstr(plain_fit, " fitness: ");
    assert_non_null(plain_fit);
    plain_fit++;
    char want[128];
    snprintf(want, sizeof want, "island 0 (seed 4): does not reach the goal, fitness %.6g",
             strtod(plain_fit + 9, NULL));
    assert_null(strstr(island_lines, want));
    free(island_lines);
    free(p);
    free(y);
    free(z);
    unlink(plain);
    unlink(one);
    unlink(a);
    unlink(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_islands_need_mpirun),
        cmocka_unit_test(test_islands_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
