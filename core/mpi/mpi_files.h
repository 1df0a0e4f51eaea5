/* Files as bytes, for sending them between ranks (amplan-mpi). */
#ifndef AMPLAN_MPI_FILES_H
#define AMPLAN_MPI_FILES_H

#include <stddef.h>

/* The whole of file path, malloc'd (the caller frees it), its size in *len;
 * NULL if it cannot be read or memory runs out. */
char *am_mpi_slurp(const char *path, size_t *len);

#endif /* AMPLAN_MPI_FILES_H */
