/* Writing a file so that readers see the old one or the whole new one, never
 * half of it: a hidden temporary file in the same folder, flushed to disk,
 * renamed over the path. A run killed at any moment leaves the previous file
 * or the new one; a kill between the two can leave the temporary file,
 * ".<name>.tmp.<pid>" beside the target, which nothing reads and the next
 * write by the same pid replaces. */
#ifndef AMPLAN_CORE_ATOMIC_FILE_H
#define AMPLAN_CORE_ATOMIC_FILE_H

#include <amplan/plugin.h>
#include <stdio.h>

/* body(f, ctx) writes the content into f. Returns AM_OK once path holds it,
 * else AM_ERR_IO (or AM_ERR_NOMEM) with "PATH: cannot write the WHAT: why";
 * the temporary file is then removed and path is left as it was. */
am_status am_write_atomic(const char *path, const char *what, void (*body)(FILE *f, void *ctx),
                          void *ctx, am_error *err);

/* The same for data[0..n) (borrowed). */
am_status am_write_atomic_bytes(const char *path, const char *what, const void *data, size_t n,
                                am_error *err);

#endif /* AMPLAN_CORE_ATOMIC_FILE_H */
