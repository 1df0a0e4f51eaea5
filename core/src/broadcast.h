/* The core broadcaster: a run's progress, best plan, summaries and replayed
 * states over LCM (channels <prefix>PROGRESS, PLAN, PLAN_STATE, STATE, SUMMARY; types
 * in core/lcm/). Planners know nothing of it: it is a consumer of the run's
 * events (events.h). A broadcaster that cannot publish stops trying and keeps
 * the reason, so a run plans on whatever LCM does. */
#ifndef AMPLAN_CORE_BROADCAST_H
#define AMPLAN_CORE_BROADCAST_H

#include "events.h"
#include "search.h"
#include "session.h"

#define AM_LCM_PREFIX_DEFAULT "AMPLAN_"
#define AM_LCM_RATE_DEFAULT 10.0

typedef struct am_broadcast am_broadcast;

/* Start LCM on url (NULL: LCM's default, which honours LCM_DEFAULT_URL).
 * rate_hz limits progress messages (and paces replays); 0: no limit.
 * On failure returns AM_ERR_IO with LCM's own complaint in err. */
am_status am_broadcast_open(const char *url, const char *prefix, double rate_hz,
                            am_broadcast **out, am_error *err);
void am_broadcast_free(am_broadcast *b); /* NULL is a no-op */

/* The lcm_t, for in-process (memq://) readers. */
void *am_broadcast_lcm(am_broadcast *b);

/* Attach to a search: s is traced when the reported best plan changes. Call after
 * am_search_new, before the planner runs; planner names it in messages. */
void am_broadcast_bind(am_broadcast *b, am_session *ses, am_search *s, const char *planner);

/* The consumer: START binds and sends summary_t "start", PROGRESS sends
 * progress_t (rate-limited), IMPROVED the best plan (plan_t and its states),
 * FINISHED summary_t "end". b is borrowed for the run. */
am_consumer am_broadcast_consumer(am_broadcast *b);

/* summary_t "start": the inventory and the filters (seed, jobs, macros as
 * the run prints them). */
void am_broadcast_start(am_broadcast *b, uint64_t seed, unsigned jobs, size_t n_macros);

/* The progress report held back by the rate limit, if any, then summary_t
 * "end" with the result t and the search's figures. */
void am_broadcast_end(am_broadcast *b, const am_trace *t, size_t raw_length);

/* --replay: state_t for the start and each feasible step of t, in order,
 * at most pace_hz per second (sleeps between them; 0: no pause, the
 * default: a viewer that wants an animation asks for one with --lcm-rate). */
void am_broadcast_replay(am_broadcast *b, const am_session *ses, const am_trace *t,
                         double pace_hz);

/* A sweep's progress, published as sweep_t on <prefix>SWEEP (no rate
 * limit: one message per run ended). Strings are borrowed. */
typedef struct am_sweep_news {
    const char *sweep, *phase, *run; /* run: NULL or "" outside phase "run" */
    int run_ok;
    int32_t done, total, failed;
    double elapsed_s, estimate_s;
} am_sweep_news;
void am_broadcast_sweep(am_broadcast *b, const am_sweep_news *n);

/* Why publishing stopped, or NULL if it did not. */
const char *am_broadcast_failure(const am_broadcast *b);

#endif /* AMPLAN_CORE_BROADCAST_H */
