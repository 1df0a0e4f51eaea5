/* Every output of a run checked before the search starts, so that a path
 * that cannot be written fails at once (exit 2, one line) rather than after
 * the whole search, and an output that is one of the run's inputs (--out
 * naming the task file) is refused instead of overwriting it. */
#ifndef AMPLAN_CORE_OUTPUT_CHECK_H
#define AMPLAN_CORE_OUTPUT_CHECK_H

#include "cli.h"
#include "session.h"

/* Check plan_path (the plan or trace file this run writes), --checkpoint,
 * --learn, --progress-csv and --report DIR: each must be a path whose folder
 * exists and takes a new file (a probe file is made and removed), with room
 * for the temporary suffix, and not be a folder, a block device, a link to
 * nothing, or the same file as the task, --replay (but the trace file may
 * replace the plan it replays), --compare, --resume (but --checkpoint may be
 * the --resume file) or --modules (but --learn may be one of them). Returns AM_OK or AM_ERR_IO / AM_ERR_INPUT with
 * "PATH: cannot write the WHAT: why". Writes nothing that stays. */
am_status am_outputs_check(const am_session *ses, const am_options *o, const char *plan_path,
                           am_error *err);

#endif /* AMPLAN_CORE_OUTPUT_CHECK_H */
