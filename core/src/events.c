/* The run's events (events.h). */
#include "events.h"

#include <stdlib.h>
#include <string.h>

#include "tree.h"

void am_events_init(am_events *ev) { memset(ev, 0, sizeof *ev); }

void am_events_free(am_events *ev)
{
    free(ev->last);
    memset(ev, 0, sizeof *ev);
}

am_status am_events_add(am_events *ev, am_consumer c, am_error *err)
{
    if (ev->n >= AM_EVENTS_MAX)
        return am_fail(err, AM_ERR_INTERNAL, "more than %d consumers of the run's events",
                       AM_EVENTS_MAX);
    ev->consumer[ev->n++] = c;
    return AM_OK;
}

am_status am_events_emit(am_events *ev, const am_event *e, am_error *err)
{
    for (size_t i = 0; ev && i < ev->n; i++) {
        am_status st = ev->consumer[i].on_event(ev->consumer[i].ctx, e, err);
        if (st != AM_OK)
            return st;
    }
    return AM_OK;
}

/* Whether r's best plan differs from the last one reported; if so it becomes
 * the last one (a plan that cannot be remembered counts as new every time). */
static int plan_changed(am_events *ev, const am_progress_report *r)
{
    if (ev->have_last && r->best_length == ev->last_len &&
        (r->best_length == 0 ||
         memcmp(r->best_plan, ev->last, r->best_length * sizeof *ev->last) == 0))
        return 0;
    if (r->best_length > ev->last_cap) {
        uint32_t *p = realloc(ev->last, r->best_length * sizeof *p);
        if (!p) {
            ev->have_last = 0;
            return 1;
        }
        ev->last = p;
        ev->last_cap = r->best_length;
    }
    if (r->best_length)
        memcpy(ev->last, r->best_plan, r->best_length * sizeof *ev->last);
    ev->last_len = r->best_length;
    ev->have_last = 1;
    return 1;
}

/* During the search every consumer hears every event: one that fails keeps
 * its own failure and says so at its end. */
static void emit_all(am_events *ev, const am_event *e)
{
    for (size_t i = 0; i < ev->n; i++) {
        am_error ignored = {0};
        (void)ev->consumer[i].on_event(ev->consumer[i].ctx, e, &ignored);
    }
}

void am_events_report(am_events *ev, am_search *s, const am_progress_report *r)
{
    if (!ev)
        return;
    am_event e = {0};
    e.search = s;
    e.report = r;
    e.kind = AM_EVENT_PROGRESS;
    emit_all(ev, &e);
    /* Whatever the planner's notion of better: a plan it reports that is
     * not the last one is news (bfs's fitness stays 0). */
    if (r->best_plan && plan_changed(ev, r)) {
        e.kind = AM_EVENT_IMPROVED;
        emit_all(ev, &e);
    }
    size_t stage = r->best_eval.reached ? r->best_eval.terms.n_stages : r->best_eval.terms.stage;
    if (stage > ev->best_stage) {
        ev->best_stage = stage;
        e.kind = AM_EVENT_STAGE;
        e.stage = stage;
        emit_all(ev, &e);
    }
}

void am_events_checkpoint(am_events *ev, am_search *s, const am_search_counters *c,
                          const void *blob, size_t size)
{
    if (!ev)
        return;
    am_event e = {0};
    e.kind = AM_EVENT_CHECKPOINT;
    e.search = s;
    e.counters = c;
    e.blob = blob;
    e.size = size;
    emit_all(ev, &e);
}
