/* What the configuration filters ask a robot that does not change from
 * state to state, asked once per task: the robot's reach and support
 * (robot.h, am_robot_reach) and the modules that release or grasp, with
 * their limb, contact and the contact's place. Header-only: plugins link
 * nothing shared (-z defs), so each filter that includes it gets its own
 * static copy.
 *
 * Built at a filter's first configure call (create has no robot), under a
 * lock, then read without one: configure runs on several threads at once
 * with one instance. The robot's answers are a function of the task, so
 * every robot instance of a task gives the same table.
 */
#ifndef AMPLAN_PLUGINS_LIMB_MODULES_H
#define AMPLAN_PLUGINS_LIMB_MODULES_H

#include <amplan/filter.h>
#include <amplan/sdk/plugin_util.h>

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>

typedef struct limb_module {
    size_t module;          /* inventory index */
    am_module_action action; /* kind RELEASE or GRASP */
    int has_at;             /* a GRASP of a named contact the robot places */
    double at[2];           /* that contact, m (world) */
} limb_module;

typedef struct limb_modules {
    pthread_mutex_t lock;
    atomic_int state; /* 0: not built; 1: built; -1: not available (see below) */
    am_robot_reach reach;
    size_t n;         /* RELEASE and GRASP modules, in inventory order */
    limb_module *m;
} limb_modules;

/* Returns 0, or -1 if the lock cannot be made. */
static inline int limb_modules_init(limb_modules *t)
{
    atomic_init(&t->state, 0);
    t->n = 0;
    t->m = NULL;
    return pthread_mutex_init(&t->lock, NULL) == 0 ? 0 : -1;
}

static inline void limb_modules_free(limb_modules *t)
{
    free(t->m);
    pthread_mutex_destroy(&t->lock);
}

static inline int limb_modules_build(limb_modules *t, const am_robot_view *robot)
{
    const am_robot_def *d = robot->def;
    if (!d->module_action || !d->reach)
        return -1;
    d->reach(robot->inst, &t->reach);
    const size_t n = d->n_modules(robot->inst);
    const size_t n_contacts = d->n_contacts && d->contact_at ? d->n_contacts(robot->inst) : 0;
    t->m = malloc((n ? n : 1) * sizeof *t->m);
    if (!t->m)
        return -1;
    t->n = 0;
    for (size_t i = 0; i < n; i++) {
        limb_module *e = &t->m[t->n];
        d->module_action(robot->inst, i, &e->action);
        if (e->action.kind != AM_ACTION_RELEASE && e->action.kind != AM_ACTION_GRASP)
            continue;
        e->module = i;
        e->has_at = e->action.kind == AM_ACTION_GRASP && e->action.contact >= 0 &&
                    (size_t)e->action.contact < n_contacts;
        if (e->has_at)
            d->contact_at(robot->inst, (size_t)e->action.contact, e->at);
        t->n++;
    }
    return 1;
}

/* The table for robot's task, built on the first call; NULL when the robot
 * lacks module_action or reach, or memory ran out (the filter then removes
 * nothing, which is always safe). */
static inline const limb_modules *limb_modules_get(limb_modules *t, const am_robot_view *robot)
{
    int st = atomic_load_explicit(&t->state, memory_order_acquire);
    if (st == 0) {
        pthread_mutex_lock(&t->lock);
        st = atomic_load_explicit(&t->state, memory_order_relaxed);
        if (st == 0) {
            st = limb_modules_build(t, robot);
            atomic_store_explicit(&t->state, st, memory_order_release);
        }
        pthread_mutex_unlock(&t->lock);
    }
    return st == 1 ? t : NULL;
}

/* A filter instance that is only the table: create and destroy for a
 * filter with no settings (who names it in the error). */
static inline am_status limb_modules_new(void **out, am_error *err, const char *who)
{
    limb_modules *t = malloc(sizeof *t);
    if (!t || limb_modules_init(t) != 0) {
        free(t);
        return am_sdk_fail(err, AM_ERR_NOMEM, "%s: out of memory", who);
    }
    *out = t;
    return AM_OK;
}

static inline void limb_modules_delete(void *inst)
{
    if (!inst)
        return;
    limb_modules_free(inst);
    free(inst);
}

#endif
