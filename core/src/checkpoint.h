/* Checkpoints (--checkpoint FILE, --resume FILE): a planner's opaque state
 * between two generations, with the core's counters and what identifies the
 * run, so that a resumed run ends with the plan file an uninterrupted run
 * with the same seed writes (outside `run:`).
 *
 * The file (format amplan-checkpoint/2) is text lines, then the blob:
 *
 *   amplan-checkpoint/2
 *   task_sha256: ...      \
 *   seed: 1                |  the identity: the task file's bytes, the
 *   robot: {name: ...}     |  seed, every plugin with its parameters (as
 *   sim: ... filters: ...  |  the plan file records them), the --modules
 *   planner: ... fitness:  |  libraries' bytes; a resume must match it line
 *   modules_sha256: ...    |  for line
 *   versions: amplan 0.1.0, libra 0.1.0, ...  /  (amplan's and each plugin's)
 *   generation: G            the planner's generations when saved
 *   evaluations: E           the core's counters then
 *   generations: G
 *   goal_generation: 0
 *   goal_evaluations: 0
 *   blob: N
 *   sha256: H                of every byte above this line and of the blob
 *   <N bytes, the planner's own format>
 *
 * A reader refuses a checksum that does not match (any flipped bit) and
 * counters no run writes (a goal after the last generation, or after more
 * evaluations than were made).
 * It is written atomically (atomic_file.h), so a kill leaves the previous
 * checkpoint or the new one. The evaluator's prefix cache is not saved:
 * results are identical with or without it.
 */
#ifndef AMPLAN_CORE_CHECKPOINT_H
#define AMPLAN_CORE_CHECKPOINT_H

#include <amplan/plugin.h>
#include <stdint.h>

#include "events.h"
#include "search.h"
#include "session.h"

#define AM_CHECKPOINT_FORMAT "amplan-checkpoint/2"
#define AM_CHECKPOINT_FORMAT_1 "amplan-checkpoint/1" /* older: refused, named */

/* The counters a checkpoint holds: the search's (events.h). */
typedef am_search_counters am_checkpoint_counters;

/* The identity lines of this run (newline-terminated) into *out, malloc'ed,
 * the caller's to free. Fails with AM_ERR_IO if the task file or a library
 * cannot be read. */
am_status am_checkpoint_identity(const am_session *ses, uint64_t seed,
                                 const char *const *libraries, size_t n_libraries, char **out,
                                 am_error *err);

/* The whole checkpoint file for these parts, malloc'ed into *out (*len
 * bytes, the caller's to free). AM_ERR_NOMEM only. */
am_status am_checkpoint_text(const char *identity, const am_checkpoint_counters *c,
                             const void *blob, size_t size, char **out, size_t *len,
                             am_error *err);

/* Write a checkpoint to path atomically. AM_ERR_IO with the path on failure. */
am_status am_checkpoint_write(const char *path, const char *identity,
                              const am_checkpoint_counters *c, const void *blob, size_t size,
                              am_error *err);

/* A checkpoint read back: what a search resumes from (search.h); its blob
 * is owned, freed with am_checkpoint_free. */
typedef am_search_resume am_checkpoint;

/* Read path and check it against this run's identity. Fails (AM_ERR_INPUT,
 * "file:line:1: ...") on another format, a line of the identity that
 * differs (naming both), a malformed or impossible counter, a truncated blob
 * or a checksum that does not match;
 * AM_ERR_IO if the file cannot be read. */
am_status am_checkpoint_read(const char *path, const char *identity, am_checkpoint *out,
                             am_error *err);
/* The same on text[0..len) already in memory (name is for messages). */
am_status am_checkpoint_parse(const char *name, const char *text, size_t len,
                              const char *identity, am_checkpoint *out, am_error *err);
void am_checkpoint_free(am_checkpoint *c); /* an empty one is a no-op */

/* --checkpoint: the consumer that writes each CHECKPOINT event to path
 * atomically. A checkpoint helps a run, so failing to write one does not end
 * it: the first failure is one warning on stderr (after a newline if a
 * progress line is showing). path and identity are borrowed. */
typedef struct am_checkpoint_writer {
    const char *path;
    const char *identity;
    int progress_line; /* a progress line may be on stderr */
    int warned;
} am_checkpoint_writer;
am_consumer am_checkpoint_consumer(am_checkpoint_writer *w);

#endif /* AMPLAN_CORE_CHECKPOINT_H */
