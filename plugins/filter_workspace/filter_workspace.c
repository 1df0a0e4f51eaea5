/* Task filter "workspace": remove grasps of contacts no limb can reach from
 * anywhere the body can be during the task (paper, section 2.1: "plans need
 * only consider pegs within the kinematic reach of LIBRA at any time").
 *
 * Where the body can be: the bounding box of the start body point and every
 * stage's target, grown by `margin`. A limb holds a contact only within
 * root_radius + max of the body point (robot.h, am_limb_reach), so a contact
 * farther than the largest such sum from that box is never held.
 */
#include <amplan/filter.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { WS_MARGIN, WS_N_PARAMS };

static const am_param_spec workspace_params[WS_N_PARAMS] = {
    {"margin", AM_PARAM_REAL, 0.15, NULL, 0, 100, "m",
     "how far the body may stray outside the box around its start and the stage targets"},
};

typedef struct workspace {
    double margin; /* m */
} workspace;

static am_status workspace_create(const am_host *host, const am_params *params,
                                  const am_task_view *task, void **out, am_error *err)
{
    (void)host, (void)task;
    workspace *w = malloc(sizeof *w);
    if (!w) {
        snprintf(err->msg, sizeof err->msg, "workspace filter: out of memory");
        return err->code = AM_ERR_NOMEM;
    }
    w->margin = params->value[WS_MARGIN].num;
    *out = w;
    return AM_OK;
}

static void workspace_destroy(void *inst) { free(inst); }

/* Distance from p to the box [lo, hi] (0 inside). */
static double workspace_box_distance(const double lo[2], const double hi[2], const double p[2])
{
    double dx = fmax(fmax(lo[0] - p[0], p[0] - hi[0]), 0.0);
    double dy = fmax(fmax(lo[1] - p[1], p[1] - hi[1]), 0.0);
    return hypot(dx, dy);
}

static am_status workspace_task(void *inst, const am_robot_view *robot, uint8_t *keep,
                                char (*why)[AM_REASON_MAX], am_error *err)
{
    (void)err;
    const workspace *w = inst;
    const am_robot_def *d = robot->def;
    /* Without the queries nothing can be said: remove nothing. */
    if (!d->module_action || !d->n_contacts || !d->contact_at || !d->reach ||
        !d->stage_target || !robot->start)
        return AM_OK;

    am_robot_reach reach;
    d->reach(robot->inst, &reach);
    double limit = -INFINITY;
    for (uint32_t l = 0; l < reach.n_limbs && l < AM_ROBOT_MAX_LIMBS; l++)
        limit = fmax(limit, reach.limb[l].root_radius + reach.limb[l].max);
    if (!(limit >= 0))
        return AM_OK; /* no limbs declared: nothing is known */

    am_state_desc start;
    d->describe(robot->inst, robot->start, &start);
    double lo[2] = {start.body.x, start.body.y}, hi[2] = {start.body.x, start.body.y};
    size_t n_stages = d->n_stages(robot->inst);
    for (size_t s = 0; s < n_stages; s++) {
        double t[2];
        d->stage_target(robot->inst, s, t);
        for (int k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], t[k]);
            hi[k] = fmax(hi[k], t[k]);
        }
    }
    for (int k = 0; k < 2; k++) {
        lo[k] -= w->margin;
        hi[k] += w->margin;
    }

    size_t n_contacts = d->n_contacts(robot->inst);
    size_t n = d->n_modules(robot->inst);
    for (size_t i = 0; i < n; i++) {
        if (!keep[i])
            continue;
        am_module_action a;
        d->module_action(robot->inst, i, &a);
        if (a.kind != AM_ACTION_GRASP || a.contact < 0 || (size_t)a.contact >= n_contacts)
            continue;
        double at[2];
        d->contact_at(robot->inst, (size_t)a.contact, at);
        double dist = workspace_box_distance(lo, hi, at);
        if (dist <= limit)
            continue;
        keep[i] = 0;
        snprintf(why[i], AM_REASON_MAX,
                 "its contact at (%.3f, %.3f) m is %.3f m from where the body can be; "
                 "no limb reaches beyond %.3f m",
                 at[0], at[1], dist, limit);
    }
    return AM_OK;
}

static const am_filter_def workspace_def = {
    AM_PLUGIN_HEADER(AM_KIND_FILTER, am_filter_def, "workspace", "0.1.0",
                     "task filter: drop grasps of contacts out of reach of the body's region",
                     workspace_params, WS_N_PARAMS),
    AM_FILTER_TASK,
    workspace_create,
    workspace_destroy,
    workspace_task,
    NULL,
    0, /* reads: a task filter has no configure */
};

AM_PLUGIN_EXPORT const am_plugin_header *amplan_plugin(uint32_t index)
{
    return index == 0 ? &workspace_def.header : NULL;
}
