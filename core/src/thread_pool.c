/* The run's worker threads; see thread_pool.h. */
#include "thread_pool.h"

#include "tree.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct pool_thread {
    am_pool *p;
    unsigned w;
} pool_thread;

struct am_pool {
    unsigned n;          /* workers, the caller's thread included */
    unsigned started;    /* threads running (n - 1 once built) */
    pthread_t *tid;
    pool_thread *arg;
    pthread_mutex_t mu;
    pthread_cond_t wake, done;
    uint64_t round;      /* batches handed out; a thread waits for the next */
    unsigned busy;       /* threads still in the current batch */
    int quit;
    am_pool_fn fn;
    void *fn_arg;
};

static void *pool_main(void *varg)
{
    pool_thread *t = varg;
    am_pool *p = t->p;
    uint64_t seen = 0;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (p->round == seen && !p->quit)
            pthread_cond_wait(&p->wake, &p->mu);
        if (p->quit)
            break;
        seen = p->round;
        am_pool_fn fn = p->fn;
        void *arg = p->fn_arg;
        pthread_mutex_unlock(&p->mu);
        fn(arg, t->w);
        pthread_mutex_lock(&p->mu);
        if (--p->busy == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

am_status am_pool_new(unsigned n, am_pool **out, am_error *err)
{
    *out = NULL;
    am_pool *p = calloc(1, sizeof *p);
    if (!p)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    p->n = n ? n : 1;
    p->tid = calloc(p->n, sizeof *p->tid);
    p->arg = calloc(p->n, sizeof *p->arg);
    if (!p->tid || !p->arg) {
        free(p->tid), free(p->arg), free(p);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->wake, NULL);
    pthread_cond_init(&p->done, NULL);
    for (unsigned w = 1; w < p->n; w++) {
        p->arg[w] = (pool_thread){p, w};
        if (pthread_create(&p->tid[w], NULL, pool_main, &p->arg[w]) != 0) {
            am_pool_free(p);
            return am_fail(err, AM_ERR_INTERNAL, "could not start worker thread %u of %u", w,
                           n);
        }
        p->started++;
    }
    *out = p;
    return AM_OK;
}

unsigned am_pool_size(const am_pool *p) { return p->n; }

void am_pool_run(am_pool *p, am_pool_fn fn, void *arg)
{
    if (p->started > 0) {
        pthread_mutex_lock(&p->mu);
        p->fn = fn;
        p->fn_arg = arg;
        p->busy = p->started;
        p->round++;
        pthread_cond_broadcast(&p->wake);
        pthread_mutex_unlock(&p->mu);
    }
    fn(arg, 0);
    if (p->started > 0) {
        pthread_mutex_lock(&p->mu);
        while (p->busy > 0)
            pthread_cond_wait(&p->done, &p->mu);
        pthread_mutex_unlock(&p->mu);
    }
}

void am_pool_free(am_pool *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->mu);
    p->quit = 1;
    pthread_cond_broadcast(&p->wake);
    pthread_mutex_unlock(&p->mu);
    for (unsigned w = 1; w <= p->started; w++)
        pthread_join(p->tid[w], NULL);
    pthread_mutex_destroy(&p->mu);
    pthread_cond_destroy(&p->wake);
    pthread_cond_destroy(&p->done);
    free(p->tid);
    free(p->arg);
    free(p);
}
