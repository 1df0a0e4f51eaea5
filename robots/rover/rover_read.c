/* Reading checked numbers through the host's tree reader. */
#include "rover_read.h"

am_status rover_num(const am_tree *t, const am_node *map, const char *key,
                            am_quantity q, rover_check c, double *out, am_error *err)
{
    const am_node *n = t->get(map, key);
    if (!n)
        return t->fail(map, err, "missing '%s'", key);
    am_status st = t->number(n, q, out, err);
    if (st != AM_OK)
        return st;
    if (c == ROVER_POSITIVE && !(*out > 0))
        return t->fail(n, err, "'%s' must be > 0, got %s", key, t->text(n));
    if (c == ROVER_NONNEGATIVE && !(*out >= 0))
        return t->fail(n, err, "'%s' must be >= 0, got %s", key, t->text(n));
    if (c == ROVER_FRACTION && !(*out >= 0 && *out <= 1))
        return t->fail(n, err, "'%s' must be in [0, 1], got %s", key, t->text(n));
    return AM_OK;
}
