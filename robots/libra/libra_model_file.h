/* The file a `libra.model` value names: header-only, so that the tests'
 * plan checks (tests/support/plan_check.c, linked into every test, without
 * the LIBRA plugin) apply the plugin's own rule. */
#ifndef AMPLAN_LIBRA_MODEL_FILE_H
#define AMPLAN_LIBRA_MODEL_FILE_H

#include <stdio.h>
#include <string.h>

#include <amplan/plugin.h>

/* A name (1 to 64 letters, digits, '_' or '-': no '/', no '.') is a named
 * geometry, robots/libra/models/NAME.yaml (the data folder's, README.md beside
 * this file, "Named models"); anything else is a path, returned as it is.
 * Writes into buf (size bytes) for a name; returns the path to load, or NULL
 * when value is empty or a name too long for buf, with a one-line message in
 * err (AM_ERR_INPUT). */
static inline const char *libra_model_file(const char *value, char *buf, size_t size,
                                           am_error *err)
{
    size_t n = strlen(value);
    if (n == 0) {
        snprintf(err->msg, sizeof err->msg, "libra.model is empty: give a model name or a file");
        err->code = AM_ERR_INPUT;
        return NULL;
    }
    if (strspn(value, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") < n)
        return value; /* a path: a '/' or a '.' (or anything else) is not a name */
    if (n > 64 || snprintf(buf, size, "robots/libra/models/%s.yaml", value) >= (int)size) {
        snprintf(err->msg, sizeof err->msg, "libra.model: a model name has at most 64 characters");
        err->code = AM_ERR_INPUT;
        return NULL;
    }
    return buf;
}

#endif
