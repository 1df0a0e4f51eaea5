/* amplan plugin SDK: header-only helpers for what every plugin repeats (an
 * error with a formatted message, a plain instance allocated and freed, its
 * numeric parameters read and checked against its own spec, a table size
 * checked, the one exported entry point).
 *
 * Everything here is a static inline function or a macro, as LV2's utility
 * headers are: a plugin that includes this header links nothing of amplan
 * (only the C library), so it still links with -z defs. It includes
 * plugin.h and the C standard library only; C and C++ alike.
 */
#ifndef AMPLAN_SDK_PLUGIN_UTIL_H
#define AMPLAN_SDK_PLUGIN_UTIL_H

#include "../plugin.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Fill err (may be NULL) with a one-line message without a position and
 * return code. For errors that do not come from a task node; those go
 * through host->tree->fail, which adds file:line:col. */
static inline am_status am_sdk_fail(am_error *err, am_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static inline am_status am_sdk_fail(am_error *err, am_status code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->file[0] = '\0';
        err->line = err->col = 0;
        err->code = code;
    }
    return code;
}

/* A zeroed instance of size bytes (at least 1, so an instance without
 * settings is still distinct from "not created") into *out. Fails with
 * AM_ERR_NOMEM and "WHO: out of memory"; *out is then NULL. Free it with
 * free() or am_sdk_free. */
static inline am_status am_sdk_new(size_t size, void **out, am_error *err, const char *who)
{
    *out = calloc(1, size ? size : 1);
    if (!*out)
        return am_sdk_fail(err, AM_ERR_NOMEM, "%s: out of memory", who);
    return AM_OK;
}

/* A destroy for an instance that is one allocation; NULL is a no-op. */
static inline void am_sdk_free(void *inst) { free(inst); }

/* The numeric value of each of h's parameters into v[0..h->n_params), in
 * the spec's order (a STRING parameter's slot gets 0: read its .str). With
 * params NULL, the spec's defaults. The core has already checked every value
 * against the spec; this checks again for a plugin created by other code
 * (tests, another host). Fails with AM_ERR_INPUT, "NAME: ..." (the
 * descriptor's name), on a count other than n_params, a value outside
 * [min, max] or not finite, or an INT that is not integral. */
static inline am_status am_sdk_read_params(const am_plugin_header *h, const am_params *params,
                                           double *v, am_error *err)
{
    if (params && (params->count != h->n_params || (!params->value && params->count)))
        return am_sdk_fail(err, AM_ERR_INPUT, "%s: expected %u parameter values, got %zu",
                           h->name, (unsigned)h->n_params, params->count);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *s = &h->params[i];
        if (s->type == AM_PARAM_STRING) {
            v[i] = 0;
            continue;
        }
        double x = params ? params->value[i].num : s->def;
        /* x == x is false for NaN; the range test then rejects infinities. */
        if (!(x == x) || x < s->min || x > s->max)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: parameter %s = %g is outside [%.15g, %.15g]",
                               h->name, s->name, x, s->min, s->max);
        /* In range, so it fits a long long if the range does (every INT
         * parameter's does); no libm needed. */
        if (s->type == AM_PARAM_INT && x != (double)(long long)x)
            return am_sdk_fail(err, AM_ERR_INPUT, "%s: parameter %s = %g is not an integer",
                               h->name, s->name, x);
        v[i] = x;
    }
    return AM_OK;
}

/* Whether a size-prefixed table (the host table, am_search_api, a
 * descriptor) handed to the plugin is new enough to hold member: its size
 * field reaches past the member's end. */
#define AM_SDK_HAS(table, type, member) \
    ((size_t)(table)->size >= offsetof(type, member) + sizeof((table)->member))

#ifdef __cplusplus
#define AM_SDK_EXTERN_C extern "C"
#else
#define AM_SDK_EXTERN_C
#endif

/* The one exported entry point of a plugin with one descriptor def (any
 * kind: its first member is the am_plugin_header): index 0 gives it, any
 * other NULL. Write it once at file scope, after the descriptor. */
#define AM_SDK_ENTRY(def)                                                           \
    AM_SDK_EXTERN_C AM_PLUGIN_EXPORT const am_plugin_header *amplan_plugin(uint32_t index) \
    {                                                                               \
        return index == 0 ? &(def).header : NULL;                                   \
    }

/* A filter's, fitness's or planner's whole descriptor var (static const,
 * its header from AM_PLUGIN_HEADER with the rest of the arguments, destroy
 * am_sdk_free: an instance of one allocation) and the entry point giving
 * it, in one go. Designated initializers: a field a later ABI appends is
 * left 0 (NULL), its documented "absent". Expand at file scope after the
 * kind's header (filter.h, fitness.h, planner.h) and the functions; declare
 * `static const am_filter_def var;` first to name it earlier (for
 * am_sdk_read_params in create). */
#define AM_SDK_FILTER(var, name, version, desc, params, n_params, stage_, create_, task_,      \
                      configure_)                                                            \
    static const am_filter_def var = {                                                       \
        .header = AM_PLUGIN_HEADER(AM_KIND_FILTER, am_filter_def, name, version, desc, params, \
                                   n_params),                                                \
        .stage = (stage_), .create = (create_), .destroy = am_sdk_free, .task = (task_),      \
        .configure = (configure_)};                                                           \
    AM_SDK_ENTRY(var)

#define AM_SDK_FITNESS(var, name, version, desc, params, n_params, create_, score_)              \
    static const am_fitness_def var = {                                                          \
        .header = AM_PLUGIN_HEADER(AM_KIND_FITNESS, am_fitness_def, name, version, desc, params, \
                                   n_params),                                                    \
        .create = (create_), .destroy = am_sdk_free, .score = (score_)};                         \
    AM_SDK_ENTRY(var)

#define AM_SDK_PLANNER(var, name, version, desc, params, n_params, create_, run_, caps_)         \
    static const am_planner_def var = {                                                          \
        .header = AM_PLUGIN_HEADER(AM_KIND_PLANNER, am_planner_def, name, version, desc, params, \
                                   n_params),                                                    \
        .create = (create_), .destroy = am_sdk_free, .run = (run_), .caps = (caps_)};            \
    AM_SDK_ENTRY(var)

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_SDK_PLUGIN_UTIL_H */
