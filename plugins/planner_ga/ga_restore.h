/* The GA's checkpoint blob reader on its own, for the fuzz_checkpoint harness
 * (and its check in make test): what a resume does with a blob, without a
 * search around it. Linked from the plugin's static library; not exported
 * from planner_ga.so. */
#ifndef PLANNER_GA_RESTORE_H
#define PLANNER_GA_RESTORE_H

#include <amplan/plugin.h>
#include <stddef.h>

/* Restore blob (size bytes) into a run of pop_n plans of at most max_len of
 * n_modules modules, as --resume does, and free it again. AM_OK, or
 * AM_ERR_INPUT with the reason a resume gives, or AM_ERR_NOMEM. */
am_status ga_restore_blob(const void *blob, size_t size, size_t pop_n, size_t max_len,
                          size_t n_modules, am_error *err);

#endif
