/* The limits on what amplan reads: every input file (task, plan, module
 * library, checkpoint, robot model) is read whole, from a regular file or a
 * pipe only, and at most AM_INPUT_MAX_BYTES of it; YAML nests at most
 * AM_YAML_MAX_DEPTH sequences and mappings deep. Without them /dev/zero
 * fills the memory, a FIFO with no writer blocks forever and deep nesting
 * takes libyaml quadratic time. */
#ifndef AMPLAN_CORE_IO_LIMITS_H
#define AMPLAN_CORE_IO_LIMITS_H

#include <stddef.h>

#define AM_INPUT_MAX_BYTES ((size_t)16 << 20) /* 16 MiB: the largest plan is ~100 KB */
#define AM_INPUT_MAX_TEXT "16 MiB"
#define AM_YAML_MAX_DEPTH 64 /* a task nests 4 deep */

/* Read path whole into *data (malloc'ed, NUL-terminated, the caller's to
 * free) and *len. Returns 0; or 1 if it could not be opened, 2 if it could
 * not be read: not a regular file or a pipe (a folder, a device), larger
 * than the limit, or a read error; why (size bytes) then holds the reason
 * ("No such file or directory", "Is a directory", ...). A FIFO is opened
 * without waiting for a writer: one with none reads as empty. */
int am_read_input(const char *path, char **data, size_t *len, char *why, size_t size);

#endif /* AMPLAN_CORE_IO_LIMITS_H */
