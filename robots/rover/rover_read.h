/* Reading numbers from a task or model tree, shared by rover_model.c and
 * rover_task.c: errors carry the node's file:line:col. */
#ifndef ROVER_READ_H
#define ROVER_READ_H

#include <amplan/plugin.h>

typedef enum rover_check {
    ROVER_ANY,
    ROVER_POSITIVE,    /* > 0 */
    ROVER_NONNEGATIVE, /* >= 0 */
    ROVER_FRACTION     /* in [0, 1] */
} rover_check;

/* The number under key in map, converted from the file's units of q to SI
 * and checked; a missing key fails at map. */
am_status rover_num(const am_tree *t, const am_node *map, const char *key,
                            am_quantity q, rover_check c, double *out, am_error *err);

#endif /* ROVER_READ_H */
