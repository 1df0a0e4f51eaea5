/* LIBRA leg kinematics (see libra_kinematics.h). */
#include "libra_kinematics.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REACH_EPS 1e-12 /* m: a target this close to a reach limit is on it */

/* The hip with the body's cos and sin of theta given (c, s). */
static void hip_at(const libra_model *m, int leg, const am_pose *body, double c, double s,
                   double out[2])
{
    assert(leg >= 0 && leg < LIBRA_N_LEGS);
    const double *h = m->leg[leg].hip;
    out[0] = body->x + c * h[0] - s * h[1];
    out[1] = body->y + s * h[0] + c * h[1];
}

libra_rot libra_rot_of(const am_pose *body)
{
    return (libra_rot){cos(body->theta), sin(body->theta)};
}

void libra_hip_point(const libra_model *m, int leg, const am_pose *body, double out[2])
{
    libra_rot r = libra_rot_of(body);
    hip_at(m, leg, body, r.c, r.s, out);
}

/* Forward kinematics with the body's cos and sin of theta given. */
static void fk_at(const libra_model *m, int leg, const am_pose *body, double c, double s,
                  double q1, double q2, libra_leg_points *out)
{
    hip_at(m, leg, body, c, s, out->hip);
    double a1 = body->theta + m->leg[leg].hip_direction + q1;
    double a2 = a1 + q2;
    out->knee[0] = out->hip[0] + m->link_length[0] * cos(a1);
    out->knee[1] = out->hip[1] + m->link_length[0] * sin(a1);
    out->foot[0] = out->knee[0] + m->link_length[1] * cos(a2);
    out->foot[1] = out->knee[1] + m->link_length[1] * sin(a2);
}

void libra_fk(const libra_model *m, int leg, const am_pose *body, double q1, double q2,
              libra_leg_points *out)
{
    libra_rot r = libra_rot_of(body);
    fk_at(m, leg, body, r.c, r.s, q1, q2, out);
}

void libra_fk_rot(const libra_model *m, int leg, const am_pose *body, libra_rot rot, double q1,
                  double q2, libra_leg_points *out)
{
    fk_at(m, leg, body, rot.c, rot.s, q1, q2, out);
}

void libra_fk_legs(const libra_model *m, const am_pose *body,
                   const double q[LIBRA_N_LEGS][LIBRA_N_JOINTS], libra_leg_points out[LIBRA_N_LEGS])
{
    /* The same operations as libra_fk leg by leg, so the same bits, with the
     * body's rotation computed once instead of once a leg. */
    libra_rot r = libra_rot_of(body);
    for (int leg = 0; leg < LIBRA_N_LEGS; leg++)
        fk_at(m, leg, body, r.c, r.s, q[leg][0], q[leg][1], &out[leg]);
}

libra_ik_code libra_ik(const libra_model *m, int leg, const am_pose *body,
                       const double foot[2], libra_ik_result *out)
{
    return libra_ik_rot(m, leg, body, libra_rot_of(body), foot, out);
}

libra_ik_code libra_ik_rot(const libra_model *m, int leg, const am_pose *body, libra_rot rot,
                           const double foot[2], libra_ik_result *out)
{
    assert(leg >= 0 && leg < LIBRA_N_LEGS);
    const libra_leg_model *g = &m->leg[leg];
    const double l1 = m->link_length[0], l2 = m->link_length[1];
    double hip[2];
    hip_at(m, leg, body, rot.c, rot.s, hip);
    double dx = foot[0] - hip[0], dy = foot[1] - hip[1];
    double d = hypot(dx, dy);
    *out = (libra_ik_result){.code = LIBRA_IK_OK, .value = d, .lo = m->min_reach,
                             .hi = m->max_reach};
    if (d > m->max_reach + REACH_EPS)
        return out->code = LIBRA_IK_TOO_FAR;
    if (d < m->min_reach - REACH_EPS)
        return out->code = LIBRA_IK_TOO_CLOSE;

    /* Law of cosines for the bend; the leg's side gives its sign. */
    double c = (d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    double q2 = g->bend * acos(c);
    double q1 = libra_wrap(atan2(dy, dx) - atan2(l2 * sin(q2), l1 + l2 * cos(q2)) -
                           (body->theta + g->hip_direction));
    out->q2 = q2;
    const libra_range *rk = &g->range[LIBRA_KNEE], *rh = &g->range[LIBRA_HIP];
    if (!libra_in_range(rk, q2)) {
        out->q1 = q1;
        out->value = q2;
        out->lo = rk->lo;
        out->hi = rk->hi;
        return out->code = LIBRA_IK_KNEE_RANGE;
    }
    out->q1 = q1;
    if (!libra_in_range(rh, q1)) {
        out->value = q1;
        out->lo = rh->lo;
        out->hi = rh->hi;
        return out->code = LIBRA_IK_HIP_RANGE;
    }
    out->value = 0;
    out->lo = out->hi = 0;
    return LIBRA_IK_OK;
}

const char *libra_ik_describe(const libra_ik_result *r, int leg, const char *target, char *buf,
                              size_t size)
{
    /* Called only when someone reads the reason: a search applies its
     * modules with apply_quiet (robot.h), which writes none. */
    const double deg = 180.0 / M_PI;
    if (size == 0)
        return buf;
    switch (r->code) {
    case LIBRA_IK_OK:
        snprintf(buf, size, "leg %d reaches %s (q1 %.1f deg, q2 %.1f deg)", leg + 1, target,
                 r->q1 * deg, r->q2 * deg);
        break;
    case LIBRA_IK_TOO_FAR:
        snprintf(buf, size, "leg %d cannot reach %s: %.3f m > %.3f m", leg + 1, target, r->value,
                 r->hi);
        break;
    case LIBRA_IK_TOO_CLOSE:
        snprintf(buf, size, "leg %d cannot reach %s: %.3f m < %.3f m (too close)", leg + 1,
                 target, r->value, r->lo);
        break;
    case LIBRA_IK_KNEE_RANGE:
    case LIBRA_IK_HIP_RANGE:
        snprintf(buf, size, "leg %d %s would be at %.1f deg for %s, outside [%.1f, %.1f] deg",
                 leg + 1, r->code == LIBRA_IK_KNEE_RANGE ? "knee" : "hip", r->value * deg, target,
                 r->lo * deg, r->hi * deg);
        break;
    default:
        buf[0] = '\0';
    }
    return buf;
}
