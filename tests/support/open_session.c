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
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = task;
    o.quiet = 1;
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
