/* The run's events and the consumers that subscribe to them.
 *
 * The search produces events (a progress report, a better plan, a stage
 * reached, a checkpoint), and the run around it adds its start and its
 * finish with the result; every output is a consumer: the terminal, the LCM
 * broadcaster, the progress CSV, the checkpoint file, the plan file, the
 * report, the learned macros. Adding an output means adding a consumer, not
 * editing the search.
 *
 * The include rule (DESIGN.md, "Data flow"): this header and search.h
 * belong to the search side; outputs include them, and nothing on the search
 * side (search.c, evaluate.c, simplify.c, this file) includes an output's
 * header.
 */
#ifndef AMPLAN_CORE_EVENTS_H
#define AMPLAN_CORE_EVENTS_H

#include <amplan/planner.h>
#include <amplan/sim.h>
#include <stdint.h>

#include "session.h"

struct am_trace;
struct am_simplify_result;

/* The core's counters of a search, as a checkpoint saves and a resume
 * restores them. */
typedef struct am_search_counters {
    uint64_t generation; /* the planner's, when it saved */
    uint64_t evaluations, generations, goal_generation, goal_evaluations; /* the core's */
} am_search_counters;

/* What the run says about how the plan was made (the plan file's header and
 * run: section, the report's tables). */
typedef struct am_plan_meta {
    const char *planner;   /* NULL for a replay */
    uint64_t seed;
    int replay;            /* the plan was replayed, not searched for */
    const char *replayed_from; /* the plan file replayed, or NULL */
    uint64_t evaluations, generations;
    uint64_t goal_generation, goal_evaluations; /* when the goal was first reached; 0: never */
    const char *outcome;   /* the planner's one line, or NULL */
    const struct am_simplify_result *simplify; /* what the simplifier did, or NULL */
    /* run: */
    double wall_s;
    double goal_wall_s;    /* wall_s when the goal was first reached; 0: never */
    long peak_rss_kib;     /* the process's peak resident memory; 0: unknown */
    unsigned jobs;
    uint64_t steps, cached_steps;
    /* --dynamic: state i's dynamic figures (n_dynamic of them, the trace's
     * states in order), written with its trace entry; NULL: none. Borrowed. */
    const am_dynamic_state *dynamic;
    size_t n_dynamic;
} am_plan_meta;

/* AM_EVENT_START: the search is built and the planner is about to run. */
typedef struct am_run_start {
    am_session *ses;
    const char *planner;       /* its name */
    uint64_t seed;
    unsigned jobs;
    double time_limit;         /* s; 0: none */
    size_t n_macros;           /* macro modules in the inventory */
    size_t n_dropped;          /* macros dropped (they use removed modules) */
    size_t n_libraries;        /* --modules files */
    const char *resumed_from;  /* the checkpoint resumed, or NULL */
    uint64_t resume_generation;
    int start_is_goal;         /* the empty plan is the plan: no search */
} am_run_start;

/* AM_EVENT_FINISHED: the plan found (or replayed), traced. */
typedef struct am_run_result {
    const am_session *ses;
    am_search *search;           /* for replays (the report's --compare) */
    const struct am_trace *trace;
    const am_plan_meta *meta;
    const char *plan_path;       /* where the plan (or trace) file goes */
    size_t plan_slots;           /* the plan's length in search modules */
    uint64_t planner_evaluations;/* before the simplifier's */
    size_t raw_length;           /* the search's plan before simplifying; 0: not simplified */
} am_run_result;

typedef enum am_event_kind {
    AM_EVENT_START,      /* start */
    AM_EVENT_PROGRESS,   /* report: every progress report of the planner */
    AM_EVENT_IMPROVED,   /* report: its best plan differs from the last one reported */
    AM_EVENT_STAGE,      /* report, stage: the best plan reaches more stages than any before */
    AM_EVENT_CHECKPOINT, /* counters, blob, size: the planner's state to save */
    AM_EVENT_STOPPED,    /* the planner has returned (the simplifier comes next) */
    AM_EVENT_FINISHED,   /* result */
} am_event_kind;

typedef struct am_event {
    am_event_kind kind;
    am_search *search;                  /* every event (the LCM broadcaster traces plans) */
    const am_progress_report *report;   /* PROGRESS, IMPROVED, STAGE */
    size_t stage;                       /* STAGE: stages reached (n_stages: the goal) */
    const am_search_counters *counters; /* CHECKPOINT */
    const void *blob;                   /* CHECKPOINT: size bytes, the planner's format */
    size_t size;
    const am_run_start *start;          /* START */
    const am_run_result *result;        /* FINISHED */
} am_event;

/* A consumer: on_event(ctx, e, err) for every event, in the order they
 * happen; it ignores the kinds it does not want. Everything e points to is
 * borrowed for the call. A failure (with err filled) matters only for
 * FINISHED, where it ends the run with that error; during the search a
 * consumer keeps its own failure (and says so at its end). */
typedef struct am_consumer {
    const char *name;
    am_status (*on_event)(void *ctx, const am_event *e, am_error *err);
    void *ctx;
} am_consumer;

#define AM_EVENTS_MAX 16

/* The subscribers of a run, and what IMPROVED and STAGE compare against. */
typedef struct am_events {
    size_t n;
    am_consumer consumer[AM_EVENTS_MAX];
    uint32_t *last;        /* the last best plan reported; owned */
    size_t last_len, last_cap;
    int have_last;
    size_t best_stage;
} am_events;

void am_events_init(am_events *ev);
void am_events_free(am_events *ev); /* the consumers are their owners' */
/* Subscribe c (after those already there). AM_ERR_INTERNAL when full. */
am_status am_events_add(am_events *ev, am_consumer c, am_error *err);
/* e to every consumer in order; stops at the first that fails and returns
 * its status (AM_OK if none did). ev NULL: nothing. */
am_status am_events_emit(am_events *ev, const am_event *e, am_error *err);

/* The search's hooks: a progress report becomes PROGRESS, then IMPROVED if
 * its best plan changed, then STAGE if it reaches further; a planner's
 * saved state becomes CHECKPOINT. ev NULL: nothing. */
void am_events_report(am_events *ev, am_search *s, const am_progress_report *r);
void am_events_checkpoint(am_events *ev, am_search *s, const am_search_counters *c,
                          const void *blob, size_t size);

#endif /* AMPLAN_CORE_EVENTS_H */
