/* A parameter's number as people read it: integers (and booleans) in full,
 * never as %g's "2e+06", reals as %g. */
#ifndef AMPLAN_CORE_PARAM_TEXT_H
#define AMPLAN_CORE_PARAM_TEXT_H

#include <stddef.h>

#include <amplan/plugin.h>

/* Write v, a value of a parameter of type t, into buf (size bytes, always
 * NUL-terminated); returns buf. */
const char *am_param_text(char *buf, size_t size, am_param_type t, double v);

#endif /* AMPLAN_CORE_PARAM_TEXT_H */
