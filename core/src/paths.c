/* Where amplan's files are (paths.h). AM_BIN_DIR, AM_DATA_DIR and
 * AM_SRC_DIR come from the Makefile. */
#include "paths.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int am_paths_installed(void)
{
    /* Compared through realpath, so a bindir reached by a symbolic link or a
     * relative PREFIX still matches; an amplan run from the build tree or a
     * test program never does. */
    char self[PATH_MAX], want[PATH_MAX];
    if (!realpath("/proc/self/exe", self) || !realpath(AM_BIN_DIR, want))
        return 0;
    char *slash = strrchr(self, '/');
    if (!slash)
        return 0;
    *slash = '\0';
    return strcmp(self, want) == 0;
}

const char *am_paths_data_dir(void)
{
    return am_paths_installed() ? AM_DATA_DIR : AM_SRC_DIR;
}

const char *am_paths_data_file(const char *path, char *buf, size_t size)
{
    if (!path || !*path || path[0] == '/' || access(path, F_OK) == 0)
        return path;
    int n = snprintf(buf, size, "%s/%s", am_paths_data_dir(), path);
    if (n < 0 || (size_t)n >= size || access(buf, F_OK) != 0)
        return path;
    return buf;
}
