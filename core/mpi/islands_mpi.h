/* GA islands over MPI ranks (islands_mpi.c), for amplan-mpi. */
#ifndef AMPLAN_MPI_ISLANDS_H
#define AMPLAN_MPI_ISLANDS_H

#include <signal.h>

#include "cli.h"

/* Run the search o describes (with --islands) as island `rank` of `size`,
 * MPI initialised; rank 0 writes the best island's plan file to --out (or
 * <task>.plan.yaml). Returns the exit status on every rank: 0 the best plan
 * reaches the goal, 1 not, 2 input error, 3 plugin error. */
int am_islands_main(const am_options *o, int rank, int size, volatile sig_atomic_t *stop);

#endif /* AMPLAN_MPI_ISLANDS_H */
