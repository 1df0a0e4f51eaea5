/* Writing a file so that readers see the old one or the whole new one, never
 * half of it: a temporary file in the same folder, renamed over the path. */
#ifndef AMPLAN_CORE_ATOMIC_FILE_H
#define AMPLAN_CORE_ATOMIC_FILE_H

#include <amplan/plugin.h>
#include <stdio.h>

/* body(f, ctx) writes the content into f. Returns AM_OK once path holds it,
 * else AM_ERR_IO (or AM_ERR_NOMEM) with "PATH: cannot write the WHAT: why";
 * the temporary file is then removed and path is left as it was. */
am_status am_write_atomic(const char *path, const char *what, void (*body)(FILE *f, void *ctx),
                          void *ctx, am_error *err);

#endif /* AMPLAN_CORE_ATOMIC_FILE_H */
