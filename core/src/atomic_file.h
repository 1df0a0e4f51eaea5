/* Writing a file so that readers see the old one or the whole new one, never
 * half of it: a hidden temporary file in the same folder, flushed to disk,
 * renamed over the path. A run killed at any moment leaves the previous file
 * or the new one; a kill between the two can leave the temporary file,
 * ".<name>.tmp.<pid>" beside the target, which nothing reads and the next
 * write by the same pid replaces.
 *
 * What is replaced: a regular file keeps its mode (not its owner, which
 * becomes the writer, nor its hard links, which keep the old content); a
 * symbolic link stays and the file it names is replaced; a character device
 * or FIFO (/dev/null, /dev/stdout on a pipe) is written through, never
 * renamed over; a folder, a block device or a link to nothing is refused.
 */
#ifndef AMPLAN_CORE_ATOMIC_FILE_H
#define AMPLAN_CORE_ATOMIC_FILE_H

#include <amplan/plugin.h>
#include <stdio.h>
#include <sys/types.h>

typedef enum am_output_kind {
    AM_OUTPUT_NEW,     /* nothing there yet: created */
    AM_OUTPUT_REPLACE, /* a regular file: replaced atomically */
    AM_OUTPUT_THROUGH  /* a device or FIFO: written through */
} am_output_kind;

/* What writing path would do. real is the file a symbolic link names (owned,
 * freed by am_output_free), else NULL; dev and ino identify an existing
 * target, to refuse an output that is one of the inputs. */
typedef struct am_output {
    am_output_kind kind;
    char *real;
    mode_t mode;
    dev_t dev;
    ino_t ino;
} am_output;

/* Fill *out for path, or fail (AM_ERR_IO, "PATH: cannot write the WHAT: why")
 * for a folder, a block device, a link to nothing or a path that cannot be
 * looked at. */
am_status am_output_target(const char *path, const char *what, am_output *out, am_error *err);
void am_output_free(am_output *out);

/* Make and remove a file beside path under the longest temporary name a write
 * uses (pid 0-padded to 7 digits), which finds a missing folder, a read-only
 * file system, a folder that may not be written and a name too long. AM_OK
 * or AM_ERR_IO with "PATH: cannot write the WHAT: why". */
am_status am_output_probe(const char *path, const char *what, am_error *err);

/* body(f, ctx) writes the content into f. Returns AM_OK once path holds it,
 * else AM_ERR_IO (or AM_ERR_NOMEM) with "PATH: cannot write the WHAT: why";
 * the temporary file is then removed and path is left as it was. */
am_status am_write_atomic(const char *path, const char *what, void (*body)(FILE *f, void *ctx),
                          void *ctx, am_error *err);

/* The same for data[0..n) (borrowed). */
am_status am_write_atomic_bytes(const char *path, const char *what, const void *data, size_t n,
                                am_error *err);

#endif /* AMPLAN_CORE_ATOMIC_FILE_H */
