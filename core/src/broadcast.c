/* The LCM broadcaster (broadcast.h). */
#include "broadcast.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "amplan_plan_t.h"
#include "amplan_progress_t.h"
#include "amplan_state_t.h"
#include "amplan_summary_t.h"
#include "amplan_sweep_t.h"
#include "tree.h"

#define BC_CHANNEL_MAX 128
#define BC_PLAN_CAP 4096

struct am_broadcast {
    lcm_t *lcm;
    double rate_hz;
    char ch_progress[BC_CHANNEL_MAX], ch_plan[BC_CHANNEL_MAX], ch_state[BC_CHANNEL_MAX],
        ch_plan_state[BC_CHANNEL_MAX], ch_summary[BC_CHANNEL_MAX], ch_sweep[BC_CHANNEL_MAX];
    int64_t run_id;
    am_session *ses;
    am_search *s;
    const char *planner;
    /* Rate limit: the last progress published, and the newest one held back. */
    int published_any;
    double last_progress;
    int pending;
    amplan_progress_t held;
    /* What summary_t "start" said, for "end" too. */
    uint64_t seed;
    unsigned jobs;
    size_t n_macros;
    char failure[AM_ERROR_MSG_MAX];
    /* The inventory modules of the last plan_t sent: the plan file's plan
     * goes out at the end when it differs (the simplifier's). */
    uint32_t *sent;
    size_t n_sent;
    int sent_any;
};

/* The inventory's filter figures as print_filters shows them: the exclude
 * list first, then each task filter; the configuration filters by name. */
typedef struct bc_filters {
    char *tname[AM_TASK_MAX_FILTERS + 1], *cname[AM_TASK_MAX_FILTERS + 1];
    int32_t removed[AM_TASK_MAX_FILTERS + 1], left[AM_TASK_MAX_FILTERS + 1];
    int32_t nt, nc;
} bc_filters;

/* Storage behind one state_t's arrays (LCM's 2-D arrays are row pointers). */
typedef struct bc_state_buf {
    int32_t peg[AM_ROBOT_MAX_LIMBS], nj[AM_ROBOT_MAX_LIMBS], np[AM_ROBOT_MAX_LIMBS];
    double q[AM_ROBOT_MAX_LIMBS][4], tq[AM_ROBOT_MAX_LIMBS][4];
    double px[AM_ROBOT_MAX_LIMBS][6], py[AM_ROBOT_MAX_LIMBS][6];
    double *qr[AM_ROBOT_MAX_LIMBS], *tqr[AM_ROBOT_MAX_LIMBS];
    double *pxr[AM_ROBOT_MAX_LIMBS], *pyr[AM_ROBOT_MAX_LIMBS];
} bc_state_buf;

_Static_assert(AM_LIMB_MAX_JOINTS == 4 && AM_LIMB_MAX_POINTS == 6,
               "core/lcm/state_t.lcm sizes its arrays by these");

static int64_t broadcast_utime(void)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    return (int64_t)t.tv_sec * 1000000 + t.tv_nsec / 1000;
}

static double broadcast_mono(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Remember the first failure and stop publishing: a viewer is optional. */
static void broadcast_check(am_broadcast *b, int rc, const char *what)
{
    if (rc >= 0 || !b->lcm)
        return;
    snprintf(b->failure, sizeof b->failure, "publishing %s failed; broadcasting stopped", what);
    lcm_destroy(b->lcm);
    b->lcm = NULL;
}

/* lcm_create says why it failed on stderr; catch that so the run can warn
 * once in its own words. */
static lcm_t *broadcast_create(const char *url, char *why, size_t size)
{
    why[0] = '\0';
    FILE *tmp = tmpfile();
    int saved = tmp ? dup(STDERR_FILENO) : -1;
    if (saved >= 0) {
        fflush(stderr);
        dup2(fileno(tmp), STDERR_FILENO);
    }
    lcm_t *l = lcm_create(url);
    if (saved >= 0) {
        fflush(stderr);
        dup2(saved, STDERR_FILENO);
        close(saved);
        rewind(tmp);
        size_t n = fread(why, 1, size - 1, tmp);
        why[n] = '\0';
        for (char *p = why; *p; p++)
            if (*p == '\n')
                *p = *(p + 1) ? ' ' : '\0';
    }
    if (tmp)
        fclose(tmp);
    return l;
}

am_status am_broadcast_open(const char *url, const char *prefix, double rate_hz,
                            am_broadcast **out, am_error *err)
{
    *out = NULL;
    if (!prefix)
        prefix = AM_LCM_PREFIX_DEFAULT;
    if (strlen(prefix) > BC_CHANNEL_MAX - 16)
        return am_fail(err, AM_ERR_INPUT, "--lcm-channel-prefix: longer than %d characters",
                       BC_CHANNEL_MAX - 16);
    am_broadcast *b = calloc(1, sizeof *b);
    if (!b)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    char why[512];
    b->lcm = broadcast_create(url, why, sizeof why);
    if (!b->lcm) {
        free(b);
        return am_fail(err, AM_ERR_IO, "LCM could not start on %s%s%s",
                       url ? url : "its default URL", why[0] ? ": " : "", why);
    }
    b->rate_hz = rate_hz;
    snprintf(b->ch_progress, sizeof b->ch_progress, "%sPROGRESS", prefix);
    snprintf(b->ch_plan, sizeof b->ch_plan, "%sPLAN", prefix);
    snprintf(b->ch_state, sizeof b->ch_state, "%sSTATE", prefix);
    snprintf(b->ch_plan_state, sizeof b->ch_plan_state, "%sPLAN_STATE", prefix);
    snprintf(b->ch_summary, sizeof b->ch_summary, "%sSUMMARY", prefix);
    snprintf(b->ch_sweep, sizeof b->ch_sweep, "%sSWEEP", prefix);
    b->run_id = broadcast_utime() ^ ((int64_t)getpid() << 44);
    *out = b;
    return AM_OK;
}

void am_broadcast_free(am_broadcast *b)
{
    if (!b)
        return;
    if (b->lcm)
        lcm_destroy(b->lcm);
    free(b->sent);
    free(b);
}

void *am_broadcast_lcm(am_broadcast *b) { return b->lcm; }

const char *am_broadcast_failure(const am_broadcast *b)
{
    return b->failure[0] ? b->failure : NULL;
}

void am_broadcast_bind(am_broadcast *b, am_session *ses, am_search *s, const char *planner)
{
    b->ses = ses;
    b->s = s;
    b->planner = planner;
}

static void broadcast_fill_state(amplan_state_t *m, bc_state_buf *buf, const am_state_desc *d)
{
    m->body_x = d->body.x;
    m->body_y = d->body.y;
    m->body_theta = d->body.theta;
    m->peak_torque = d->peak_torque;
    uint32_t nl = d->n_limbs < AM_ROBOT_MAX_LIMBS ? d->n_limbs : AM_ROBOT_MAX_LIMBS;
    m->n_limbs = (int32_t)nl;
    for (uint32_t l = 0; l < nl; l++) {
        const am_limb_desc *ld = &d->limb[l];
        buf->peg[l] = ld->contact_id;
        buf->nj[l] = (int32_t)ld->n_joints;
        buf->np[l] = (int32_t)ld->n_points;
        for (int k = 0; k < 4; k++) {
            buf->q[l][k] = k < (int)ld->n_joints ? ld->q[k] : 0;
            buf->tq[l][k] = k < (int)ld->n_joints ? ld->torque[k] : 0;
        }
        for (int k = 0; k < 6; k++) {
            buf->px[l][k] = k < (int)ld->n_points ? ld->point[k][0] : 0;
            buf->py[l][k] = k < (int)ld->n_points ? ld->point[k][1] : 0;
        }
        buf->qr[l] = buf->q[l];
        buf->tqr[l] = buf->tq[l];
        buf->pxr[l] = buf->px[l];
        buf->pyr[l] = buf->py[l];
    }
    m->peg = buf->peg;
    m->n_joints = buf->nj;
    m->n_points = buf->np;
    m->q = buf->qr;
    m->torque = buf->tqr;
    m->point_x = buf->pxr;
    m->point_y = buf->pyr;
}

/* Remember trace t's modules as the last plan sent. */
static void broadcast_sent(am_broadcast *b, const am_trace *t)
{
    uint32_t *m = realloc(b->sent, (t->n + 1) * sizeof *m);
    if (!m)
        return;
    for (size_t i = 0; i < t->n; i++)
        m[i] = t->step[i].module;
    b->sent = m;
    b->n_sent = t->n;
    b->sent_any = 1;
}

/* plan_t, then each state on PLAN_STATE, for trace t. */
static void broadcast_trace(am_broadcast *b, const am_trace *t, uint64_t generation)
{
    size_t ns = t->n_states; /* the start, then one per feasible step */
    char **ids = calloc(t->n + 1, sizeof *ids);
    int8_t *ok = calloc(t->n + 1, sizeof *ok);
    double *fig = calloc(4 * (ns + 1), sizeof *fig); /* x, y, theta, peak per state */
    if (ids && ok && fig) {
        int64_t now = broadcast_utime();
        size_t k = 0;
        for (size_t i = 0; i <= t->n && k < ns; i++) {
            if (i > 0 && !t->step[i - 1].step.ok)
                break;
            const am_state_desc *d = i == 0 ? &t->start : &t->step[i - 1].desc;
            fig[k] = d->body.x;
            fig[ns + k] = d->body.y;
            fig[2 * ns + k] = d->body.theta;
            fig[3 * ns + k] = d->peak_torque;
            k++;
        }
        for (size_t i = 0; i < t->n; i++) {
            ids[i] = b->ses->modules[t->step[i].module].id;
            ok[i] = (int8_t)(t->step[i].step.ok != 0);
        }
        amplan_plan_t m = {0};
        m.utime = now;
        m.run_id = b->run_id;
        m.generation = (int64_t)generation;
        m.fitness = t->fitness;
        m.reached = (int8_t)t->reached;
        m.failed = (int8_t)t->failed;
        m.peak_torque = t->peak_torque;
        m.n_modules = (int32_t)t->n;
        m.module = ids;
        m.ok = ok;
        m.n_states = (int32_t)k;
        m.body_x = fig;
        m.body_y = fig + ns;
        m.body_theta = fig + 2 * ns;
        m.state_peak_torque = fig + 3 * ns;
        broadcast_check(b, amplan_plan_t_publish(b->lcm, b->ch_plan, &m), b->ch_plan);
        broadcast_sent(b, t);
        /* Then each state whole, on its own channel (a nested array of
         * structs is what lcm-spy cannot show). */
        for (size_t i = 0; i < k && b->lcm; i++) {
            amplan_state_t sm = {0};
            bc_state_buf sb;
            sm.utime = now;
            sm.run_id = b->run_id;
            sm.generation = (int64_t)generation;
            sm.index = (int32_t)i;
            sm.n_states = (int32_t)k;
            sm.module = i == 0 ? "" : b->ses->modules[t->step[i - 1].module].id;
            broadcast_fill_state(&sm, &sb, i == 0 ? &t->start : &t->step[i - 1].desc);
            broadcast_check(b, amplan_state_t_publish(b->lcm, b->ch_plan_state, &sm),
                            b->ch_plan_state);
        }
    }
    free(ids);
    free(ok);
    free(fig);
}

/* plan_t for the best plan of report r, traced from the start. */
static void broadcast_plan(am_broadcast *b, const am_progress_report *r)
{
    am_search *s = b->s;
    size_t total = 0;
    for (size_t i = 0; i < r->best_length; i++)
        total += am_search_slot_expand(s, r->best_plan[i], NULL, 0);
    uint32_t *mods = calloc(total + 1, sizeof *mods);
    long *slot_of = calloc(total + 1, sizeof *slot_of);
    am_trace t = {0};
    am_error terr = {0};
    size_t n = 0;
    if (!mods || !slot_of)
        goto out;
    for (size_t i = 0; i < r->best_length; i++) {
        size_t k = am_search_slot_expand(s, r->best_plan[i], mods + n, total - n);
        int macro = am_search_slot_macro(s, r->best_plan[i]) != NULL;
        for (size_t j = 0; j < k; j++)
            slot_of[n + j] = macro ? (long)r->best_plan[i] : -1;
        n += k;
    }
    if (am_search_trace(s, mods, slot_of, n, &t, &terr) == AM_OK)
        broadcast_trace(b, &t, r->generation);
out:
    am_trace_free(&t);
    free(mods);
    free(slot_of);
}

/* At the end: the plan file's plan, if it is not the last plan sent (the
 * plan simplifier changed it, or no report carried it). */
static void broadcast_final_plan(am_broadcast *b, const am_trace *t)
{
    if (!b->lcm || !b->ses || !t)
        return;
    int same = b->sent_any && b->n_sent == t->n;
    for (size_t i = 0; same && i < t->n; i++)
        same = b->sent[i] == t->step[i].module;
    if (!same && (t->n > 0 || b->sent_any))
        broadcast_trace(b, t, am_search_generations(b->s));
}

/* progress_t for report r, at most rate_hz a second (the newest held back
 * goes out at the end). */
static void broadcast_progress(am_broadcast *b, const am_search *s, const am_progress_report *r)
{
    if (!b->lcm || !b->ses)
        return;
    double elapsed = am_search_elapsed(s);
    uint64_t evals = am_search_evaluations(s);
    amplan_progress_t *m = &b->held;
    m->utime = broadcast_utime();
    m->run_id = b->run_id;
    m->robot = (char *)b->ses->robot_def->header.name;
    m->task = (char *)b->ses->task->name;
    m->planner = (char *)(b->planner ? b->planner : "");
    m->generation = (int64_t)r->generation;
    m->evaluations = (int64_t)evals;
    m->best_fitness = r->best;
    m->mean_fitness = r->mean;
    m->worst_fitness = r->worst;
    m->best_length = (int32_t)r->best_length;
    m->best_failing_step = r->best_eval.failed ? (int32_t)r->best_eval.used : 0;
    m->best_reached = (int8_t)(r->best_eval.reached != 0);
    m->best_peak_torque = r->best_eval.peak_torque;
    m->evaluations_per_s = elapsed > 0 ? (double)evals / elapsed : 0;
    m->elapsed_s = elapsed;
    b->pending = 1;
    if (!b->published_any || b->rate_hz <= 0 || elapsed - b->last_progress >= 1.0 / b->rate_hz) {
        b->published_any = 1;
        b->last_progress = elapsed;
        b->pending = 0;
        broadcast_check(b, amplan_progress_t_publish(b->lcm, b->ch_progress, m), b->ch_progress);
    }
}

static void broadcast_filters(const am_session *ses, bc_filters *f)
{
    f->nt = f->nc = 0;
    f->tname[f->nt] = "exclude";
    f->removed[f->nt] = (int32_t)(ses->n_modules - ses->kept_after_excludes);
    f->left[f->nt++] = (int32_t)ses->kept_after_excludes;
    size_t before = ses->kept_after_excludes;
    for (size_t i = 0; i < ses->n_filters; i++) {
        if (ses->filter_def[i]->stage == AM_FILTER_TASK) {
            f->tname[f->nt] = (char *)ses->filter_def[i]->header.name;
            f->removed[f->nt] = (int32_t)(before - ses->kept_after[i]);
            f->left[f->nt++] = (int32_t)ses->kept_after[i];
            before = ses->kept_after[i];
        } else if (ses->filter_def[i]->stage == AM_FILTER_CONFIG) {
            f->cname[f->nc++] = (char *)ses->filter_def[i]->header.name;
        }
    }
}

/* The fields both summaries share: who, the run's settings, the inventory
 * and filters. f must outlive the publish. */
static void broadcast_summary_head(am_broadcast *b, amplan_summary_t *m, const char *phase,
                                   bc_filters *f)
{
    const am_session *ses = b->ses;
    m->utime = broadcast_utime();
    m->run_id = b->run_id;
    m->phase = (char *)phase;
    m->robot = (char *)ses->robot_def->header.name;
    m->task = (char *)ses->task->name;
    m->planner = (char *)(b->planner ? b->planner : "");
    m->fitness_plugin = (char *)(ses->fitness_plugin ? ses->fitness_plugin->header->name : "");
    m->seed = (int64_t)b->seed;
    m->jobs = (int32_t)b->jobs;
    m->n_macros = (int32_t)b->n_macros;
    m->n_inventory = (int32_t)ses->n_modules;
    broadcast_filters(ses, f);
    m->n_task_filters = f->nt;
    m->task_filter = f->tname;
    m->removed = f->removed;
    m->left = f->left;
    m->n_config_filters = f->nc;
    m->config_filter = f->cname;
}

void am_broadcast_start(am_broadcast *b, uint64_t seed, unsigned jobs, size_t n_macros)
{
    if (!b || !b->lcm || !b->ses)
        return;
    b->seed = seed;
    b->jobs = jobs;
    b->n_macros = n_macros;
    amplan_summary_t m = {0};
    bc_filters f;
    broadcast_summary_head(b, &m, "start", &f);
    broadcast_check(b, amplan_summary_t_publish(b->lcm, b->ch_summary, &m), b->ch_summary);
}

void am_broadcast_end(am_broadcast *b, const am_trace *t, size_t raw_length)
{
    if (!b || !b->lcm || !b->ses)
        return;
    if (b->pending) {
        b->pending = 0;
        broadcast_check(b, amplan_progress_t_publish(b->lcm, b->ch_progress, &b->held),
                        b->ch_progress);
        if (!b->lcm)
            return;
    }
    const am_search *s = b->s;
    amplan_summary_t m = {0};
    bc_filters f;
    broadcast_summary_head(b, &m, "end", &f);
    m.reached = (int8_t)t->reached;
    m.length = (int32_t)(t->failed ? t->n - 1 : t->n);
    m.failed_step = t->failed ? (int32_t)t->n : 0;
    m.raw_length = raw_length ? (int32_t)raw_length : m.length;
    m.stages_reached = (int32_t)t->terms.stage;
    m.stages = (int32_t)t->terms.n_stages;
    m.fitness = t->fitness;
    m.peak_torque = t->peak_torque;
    m.power = t->power;
    m.evaluations = (int64_t)am_search_evaluations(s);
    m.generations = (int64_t)am_search_generations(s);
    m.goal_generation = (int64_t)am_search_goal_generation(s);
    m.goal_evaluations = (int64_t)am_search_goal_evaluations(s);
    m.elapsed_s = am_search_elapsed(s);
    broadcast_check(b, amplan_summary_t_publish(b->lcm, b->ch_summary, &m), b->ch_summary);
}

/* Wait until `at` (monotonic seconds); a viewer animates at this pace. */
static void broadcast_wait_until(double at)
{
    for (;;) {
        double left = at - broadcast_mono();
        if (left <= 0)
            return;
        struct timespec ts = {(time_t)left, (long)((left - floor(left)) * 1e9)};
        if (nanosleep(&ts, NULL) == 0 || errno != EINTR)
            return;
    }
}

void am_broadcast_replay(am_broadcast *b, const am_session *ses, const am_trace *t,
                         double pace_hz)
{
    if (!b || !b->lcm)
        return;
    int32_t n = (int32_t)t->n_states;
    double next = broadcast_mono();
    int32_t k = 0;
    for (size_t i = 0; i <= t->n && k < n && b->lcm; i++) {
        if (i > 0 && !t->step[i - 1].step.ok)
            break;
        if (pace_hz > 0 && k > 0) {
            next += 1.0 / pace_hz;
            broadcast_wait_until(next);
        }
        amplan_state_t m = {0};
        bc_state_buf buf;
        m.utime = broadcast_utime();
        m.run_id = b->run_id;
        m.index = (int32_t)i;
        m.n_states = n;
        m.module = i == 0 ? "" : ses->modules[t->step[i - 1].module].id;
        broadcast_fill_state(&m, &buf, i == 0 ? &t->start : &t->step[i - 1].desc);
        broadcast_check(b, amplan_state_t_publish(b->lcm, b->ch_state, &m), b->ch_state);
        k++;
    }
}

void am_broadcast_sweep(am_broadcast *b, const am_sweep_news *n)
{
    if (!b->lcm)
        return;
    amplan_sweep_t m = {0};
    m.utime = broadcast_utime();
    m.sweep_id = b->run_id;
    m.sweep = (char *)n->sweep;
    m.phase = (char *)n->phase;
    m.run = (char *)(n->run ? n->run : "");
    m.run_ok = n->run_ok ? 1 : 0;
    m.done = n->done;
    m.total = n->total;
    m.failed = n->failed;
    m.elapsed_s = n->elapsed_s;
    m.estimate_s = n->estimate_s;
    broadcast_check(b, amplan_sweep_t_publish(b->lcm, b->ch_sweep, &m), b->ch_sweep);
}

/* ---- the consumer ----------------------------------------------------------- */

static am_status on_event(void *ctx, const am_event *e, am_error *err)
{
    (void)err;
    am_broadcast *b = ctx;
    switch (e->kind) {
    case AM_EVENT_START:
        am_broadcast_bind(b, e->start->ses, e->search, e->start->planner);
        am_broadcast_start(b, e->start->seed, e->start->jobs, e->start->n_macros);
        break;
    case AM_EVENT_PROGRESS:
        broadcast_progress(b, e->search, e->report);
        break;
    case AM_EVENT_IMPROVED: /* whatever the planner's notion of better: bfs's fitness stays 0 */
        if (b->lcm && b->ses)
            broadcast_plan(b, e->report);
        break;
    case AM_EVENT_FINISHED:
        broadcast_final_plan(b, e->result->trace);
        am_broadcast_end(b, e->result->trace, e->result->raw_length);
        break;
    default:
        break;
    }
    return AM_OK;
}

am_consumer am_broadcast_consumer(am_broadcast *b)
{
    return (am_consumer){"LCM", on_event, b};
}
