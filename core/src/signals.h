/* SIGINT and SIGTERM for the programs (amplan, amplan-mpi): each keeps the
 * flag its handler sets, the one mutable global a signal handler can talk
 * through. */
#ifndef AMPLAN_CORE_SIGNALS_H
#define AMPLAN_CORE_SIGNALS_H

/* Route SIGINT and SIGTERM to handler, once: a second signal ends the
 * process at once (SA_RESETHAND), which the atomic outputs make safe. */
void am_catch_signals(void (*handler)(int));

#endif /* AMPLAN_CORE_SIGNALS_H */
