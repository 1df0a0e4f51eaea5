/* The amplan command. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "listing.h"
#include "session.h"
#include "tree.h"

/* DESIGN.md's exit codes: 2 usage or input error, 3 plugin (or internal). */
static int exit_code(am_status st)
{
    switch (st) {
    case AM_OK: return 0;
    case AM_NO_PLAN: return 1;
    case AM_ERR_INPUT:
    case AM_ERR_IO: return 2;
    default: return 3;
    }
}

static int fail(const am_error *err)
{
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    fprintf(stderr, "amplan: %s\n", am_error_format(err, line, sizeof line));
    return exit_code(err->code);
}

int main(int argc, char **argv)
{
    am_options o;
    am_error err = {0};
    if (am_cli_parse(argc, argv, &o, &err) != AM_OK)
        return fail(&err);
    if (o.help) {
        am_cli_help(stdout);
        return 0;
    }
    if (o.version) {
        printf("amplan %s (plugin ABI %d.%d)\n", AM_VERSION, AM_ABI_MAJOR, AM_ABI_MINOR);
        return 0;
    }
    if (o.list_plugins)
        return exit_code(am_list_plugins(stdout));

    am_session s;
    am_status st = am_session_open(&s, &o, &err);
    if (st == AM_OK && o.list_modules) {
        st = am_session_check_params(&s, &o, &err);
        if (st == AM_OK)
            am_list_modules(&s, stdout);
        am_session_close(&s);
        return st == AM_OK ? 0 : fail(&err);
    }
    if (st == AM_OK)
        st = am_session_planner(&s, &o, &err);
    if (st == AM_OK)
        st = am_session_check_params(&s, &o, &err);
    if (st == AM_OK)
        st = am_fail(&err, AM_ERR_PLUGIN,
                     "planner '%s' loaded, but this amplan cannot run planners yet",
                     s.planner_plugin->header->name);
    am_session_close(&s);
    return st == AM_OK ? 0 : fail(&err);
}
