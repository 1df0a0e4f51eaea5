/* Fill a caller's am_error with a formatted one-line message and return its
 * code: the GA planners' (ga, simplega) error helper. Their messages come
 * from parameters or the search, never from a file, so no position. */
#ifndef PLANNER_GA_FAIL_H
#define PLANNER_GA_FAIL_H

#include <amplan/plugin.h>

#include <stdarg.h>
#include <stdio.h>

static inline am_status ga_fail(am_error *err, am_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static inline am_status ga_fail(am_error *err, am_status code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->file[0] = '\0';
    err->line = err->col = 0;
    return err->code = code;
}

#endif
