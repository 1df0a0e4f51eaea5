/* The counting simulation wrapper of sim_count.h. */
#include "sim_count.h"

#include <stdlib.h>
#include <string.h>

typedef struct counted_inst {
    void *inner;
    const am_sim_def *def;
    bench_sim_counts *counts;
} counted_inst;

typedef struct counted_replay {
    void *inner;
    const counted_inst *ci;
} counted_replay;

static am_status c_create(const am_host *host, const am_params *params, const am_sim_model *m,
                          void **out, am_error *err)
{
    const struct bench_host_ctx *hc = (const struct bench_host_ctx *)host->ctx;
    counted_inst *ci = calloc(1, sizeof *ci);
    if (!ci)
        return AM_ERR_NOMEM;
    ci->def = hc->inner;
    ci->counts = hc->counts;
    am_status st = ci->def->create(host, params, m, &ci->inner, err);
    if (st != AM_OK) {
        free(ci);
        return st;
    }
    *out = ci;
    return AM_OK;
}

static void c_destroy(void *inst)
{
    counted_inst *ci = inst;
    if (!ci)
        return;
    ci->def->destroy(ci->inner);
    free(ci);
}

static am_status c_overlaps(void *inst, const am_pose *poses, const am_sim_pair *ignore,
                            size_t n_ignore, am_sim_pair *out, size_t cap, size_t *n_found)
{
    counted_inst *ci = inst;
    ci->counts->overlaps++;
    return ci->def->overlaps(ci->inner, poses, ignore, n_ignore, out, cap, n_found);
}

static am_status c_distance(void *inst, const am_pose *poses, uint32_t a, uint32_t b,
                            double *out)
{
    counted_inst *ci = inst;
    ci->counts->distances++;
    return ci->def->distance(ci->inner, poses, a, b, out);
}

static am_status c_replay_begin(void *inst, const am_pose *poses, const am_sim_grasp *g,
                                size_t n, void **out, am_error *err)
{
    counted_inst *ci = inst;
    counted_replay *cr = calloc(1, sizeof *cr);
    if (!cr)
        return AM_ERR_NOMEM;
    cr->ci = ci;
    am_status st = ci->def->replay_begin(ci->inner, poses, g, n, &cr->inner, err);
    if (st != AM_OK) {
        free(cr);
        return st;
    }
    *out = cr;
    return AM_OK;
}

static am_status c_replay_drive(void *replay, const double *target, double duration,
                                double settle, am_sim_replay_out *out, am_error *err)
{
    counted_replay *cr = replay;
    am_status st = cr->ci->def->replay_drive(cr->inner, target, duration, settle, out, err);
    cr->ci->counts->sim_time += out->sim_time;
    return st;
}

static am_status c_replay_drive_ff(void *replay, const am_sim_drive *in, am_sim_drive_out *out,
                                   am_error *err)
{
    counted_replay *cr = replay;
    am_status st = cr->ci->def->replay_drive_ff(cr->inner, in, out, err);
    cr->ci->counts->sim_time += out->sim_time;
    return st;
}

static am_status c_replay_grasps(void *replay, const am_sim_grasp *g, size_t n, am_error *err)
{
    counted_replay *cr = replay;
    return cr->ci->def->replay_grasps(cr->inner, g, n, err);
}

static am_status c_replay_poses(void *replay, am_pose *poses)
{
    counted_replay *cr = replay;
    return cr->ci->def->replay_poses(cr->inner, poses);
}

static void c_replay_end(void *replay)
{
    counted_replay *cr = replay;
    if (!cr)
        return;
    cr->ci->def->replay_end(cr->inner);
    free(cr);
}

static am_status c_draw(void *inst, const am_pose *poses, const am_draw_sink *sink)
{
    counted_inst *ci = inst;
    return ci->def->draw(ci->inner, poses, sink);
}

am_status bench_counted_robot(am_session *s, bench_counted *b, am_error *err)
{
    memset(b, 0, sizeof *b);
    b->robot_def = s->robot_def;
    b->def = *s->sim_api.def;
    b->def.create = c_create;
    b->def.destroy = c_destroy;
    b->def.overlaps = c_overlaps;
    b->def.distance = c_distance;
    b->def.replay_begin = c_replay_begin;
    b->def.replay_drive = c_replay_drive;
    b->def.replay_grasps = c_replay_grasps;
    b->def.replay_poses = c_replay_poses;
    b->def.replay_end = c_replay_end;
    b->def.draw = c_draw;
    if (am_sim_drive_ff_of(s->sim_api.def))
        b->def.replay_drive_ff = c_replay_drive_ff;
    b->api.def = &b->def;
    b->api.params = s->sim_api.params;
    b->hctx.ctx = s->robot_host_ctx;
    b->hctx.inner = s->sim_api.def;
    b->hctx.counts = &b->counts;
    b->host = s->robot_host;
    b->host.ctx = &b->hctx.ctx;
    b->host.sim = &b->api;
    am_params rp = am_plugin_params(s->robot_plugin);
    return s->robot_def->create(&b->host, &rp, &s->task->view, &b->robot, err);
}

void bench_counted_free(bench_counted *b)
{
    if (b->robot)
        b->robot_def->destroy(b->robot);
    b->robot = NULL;
}
