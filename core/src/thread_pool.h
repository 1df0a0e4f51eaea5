/* A pool of worker threads for the run: created once, woken for each batch,
 * joined when the search ends (not a thread per batch). */
#ifndef AMPLAN_CORE_THREAD_POOL_H
#define AMPLAN_CORE_THREAD_POOL_H

#include <amplan/plugin.h>

typedef struct am_pool am_pool;

/* A batch's work: called once on every worker w = 0..n-1 (w = 0 on the
 * caller's own thread); each takes items from a shared counter. */
typedef void (*am_pool_fn)(void *arg, unsigned w);

/* A pool of n workers: the caller's thread and n - 1 threads. n 0 is 1.
 * Fails only when out of memory or a thread cannot be started. */
am_status am_pool_new(unsigned n, am_pool **out, am_error *err);
/* Run fn(arg, w) on every worker and return when all have returned. */
void am_pool_run(am_pool *p, am_pool_fn fn, void *arg);
/* The workers, the caller's thread included. */
unsigned am_pool_size(const am_pool *p);
/* Stop and join the threads; NULL is a no-op. */
void am_pool_free(am_pool *p);

#endif /* AMPLAN_CORE_THREAD_POOL_H */
