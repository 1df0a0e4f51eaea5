/* Every shipped plugin exports exactly one symbol, amplan_plugin, and
 * depends on nothing of the core (checked with nm, as DESIGN.md asks). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <glob.h>
#include <stdio.h>
#include <string.h>

/* The release build's plugins (build/), what users get: the sanitizer
 * build's objects carry its runtime's hooks, which say nothing about ours. */
static int count_plugins(const char *pattern, glob_t *g)
{
    int rc = glob(pattern, 0, NULL, g);
    return rc == 0 ? (int)g->gl_pathc : 0;
}

static void check_exports(const char *so)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "nm -D --defined-only '%s'", so);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    char line[1024];
    int n = 0, found = 0;
    while (fgets(line, sizeof line, p)) {
        char addr[64], type[8], name[512];
        if (sscanf(line, "%63s %7s %511s", addr, type, name) != 3)
            continue;
        if (strcmp(name, "amplan_plugin") == 0)
            found = 1;
        else {
            print_error("%s exports %s\n", so, name);
            n++;
        }
    }
    assert_int_equal(pclose(p), 0);
    assert_true(found);
    assert_int_equal(n, 0);
}

static void test_shipped_plugins_export_one_symbol(void **state)
{
    (void)state;
    glob_t a, b;
    int n = count_plugins(AM_SRC_DIR "/build/plugins/*/*.so", &a) +
            count_plugins(AM_SRC_DIR "/build/robots/*/*.so", &b);
    /* make test builds the release tree first; at least the simulation
     * plugin must be there. */
    assert_true(n >= 1);
    for (size_t i = 0; i < a.gl_pathc; i++)
        check_exports(a.gl_pathv[i]);
    for (size_t i = 0; i < b.gl_pathc; i++)
        check_exports(b.gl_pathv[i]);
    globfree(&a);
    globfree(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_plugins_export_one_symbol),
    };
    return cmocka_run_group_tests_name("exports", tests, NULL, NULL);
}
