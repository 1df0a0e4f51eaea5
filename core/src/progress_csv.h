/* --progress-csv FILE: one CSV row per progress report (generation,
 * evaluations, best, mean, worst, best_length, best_reached, elapsed_s),
 * flushed a row at a time so a watcher sees the run's progress. A consumer
 * of the run's events (events.h). */
#ifndef AMPLAN_CORE_PROGRESS_CSV_H
#define AMPLAN_CORE_PROGRESS_CSV_H

#include <stdio.h>

#include "events.h"

typedef struct am_progress_csv {
    const char *path; /* borrowed */
    FILE *f;
} am_progress_csv;

/* Create path and write the header row. AM_ERR_IO naming path on failure. */
am_status am_progress_csv_open(am_progress_csv *c, const char *path, am_error *err);
/* Close it: AM_ERR_IO if a row was lost on the way (a full disk), even if
 * the last flush worked. A never-opened one is AM_OK. */
am_status am_progress_csv_close(am_progress_csv *c, am_error *err);
am_consumer am_progress_csv_consumer(am_progress_csv *c);

#endif /* AMPLAN_CORE_PROGRESS_CSV_H */
