/* Files that are replaced whole or not at all: written to a hidden
 * temporary file in the same folder, flushed to disk, then renamed over the
 * target. A run killed at any moment leaves the previous file or the new
 * one, never half a file. A kill between open and commit leaves the
 * temporary file, named ".<name>.tmp.<pid>" beside the target; nothing
 * reads it, and the next write by the same pid replaces it.
 */
#ifndef AMPLAN_CORE_ATOMIC_FILE_H
#define AMPLAN_CORE_ATOMIC_FILE_H

#include <amplan/plugin.h>
#include <stdio.h>

typedef struct am_atomic_file {
    FILE *f;    /* write here between open and commit/abort */
    char *path; /* the target; owned */
    char *tmp;  /* the temporary file; owned */
    const char *what; /* "the plan file", for messages; borrowed */
} am_atomic_file;

/* Start replacing path. what names the file in messages ("the plan file").
 * Fails with AM_ERR_IO "PATH: cannot write WHAT: why" (af is then empty). */
am_status am_atomic_open(am_atomic_file *af, const char *path, const char *what, am_error *err);

/* Flush, sync and rename the temporary file over the target, then free af.
 * On failure (AM_ERR_IO, with the path) the target is untouched and the
 * temporary file removed. */
am_status am_atomic_commit(am_atomic_file *af, am_error *err);

/* Drop the temporary file; the target stays as it was. af empty is a no-op. */
void am_atomic_abort(am_atomic_file *af);

#endif /* AMPLAN_CORE_ATOMIC_FILE_H */
