/* Parameter numbers as text (param_text.h). */
#include "param_text.h"

#include <math.h>
#include <stdio.h>

const char *am_param_text(char *buf, size_t size, am_param_type t, double v)
{
    /* Integral values within long long print exactly; anything else (a
     * real, or an integer range's huge bound) keeps %g. */
    if ((t == AM_PARAM_INT || t == AM_PARAM_BOOL) && v == floor(v) && fabs(v) < 9.2e18)
        snprintf(buf, size, "%lld", (long long)v);
    else
        snprintf(buf, size, "%g", v);
    return buf;
}
