/* Where amplan finds its own files: the build tree for the amplan built
 * there (and the tests), the installed folders for an installed amplan, so
 * an installed amplan needs nothing of the source tree. */
#ifndef AMPLAN_CORE_PATHS_H
#define AMPLAN_CORE_PATHS_H

#include <stddef.h>

/* 1 if this process is an installed program: its executable lies in the
 * bindir it was built for (make install's $(bindir)/amplan, or
 * amplan-conformance beside it). */
int am_paths_installed(void);

/* The folder of amplan's data: robot model files (robots/<name>/...) and the
 * example tasks (tasks/...). The installed $(datadir)/amplan for an installed
 * amplan, else the source tree. A static string. */
const char *am_paths_data_dir(void);

/* A data file named relative to the data folder ("robots/libra/models/premises.yaml"):
 * path itself if it is absolute or names a file from the current folder, else
 * the data folder's file of that name if there is one, else path. Writes
 * into buf (size bytes) when it returns anything but path; returns the name
 * to open. */
const char *am_paths_data_file(const char *path, char *buf, size_t size);

#endif /* AMPLAN_CORE_PATHS_H */
