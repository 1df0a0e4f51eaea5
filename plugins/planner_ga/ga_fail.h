/* The GA planner's error helper: the SDK's am_sdk_fail (a formatted
 * one-line message, no position, and its code). Its messages come from
 * parameters or the search, never from a file. */
#ifndef PLANNER_GA_FAIL_H
#define PLANNER_GA_FAIL_H

#include <amplan/sdk/plugin_util.h>

#define ga_fail am_sdk_fail

#endif
