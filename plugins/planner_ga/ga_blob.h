/* Bytes in and out of a checkpoint blob: a growing buffer to write, a
 * bounded cursor to read. A failure (out of memory, reading past the end)
 * is sticky, so a sequence of calls is checked once at its end. */
#ifndef PLANNER_GA_BLOB_H
#define PLANNER_GA_BLOB_H

#include <stddef.h>

typedef struct ga_blob {
    unsigned char *data; /* owned; free() it */
    size_t size, cap;
    int failed;          /* out of memory */
} ga_blob;

void ga_blob_put(ga_blob *b, const void *p, size_t n);

typedef struct ga_cursor {
    const unsigned char *p;
    size_t left;
    int failed; /* a read went past the end; what it read is zeros */
} ga_cursor;

void ga_cursor_get(ga_cursor *c, void *out, size_t n);

#endif
