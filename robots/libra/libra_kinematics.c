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

/* Decimal digits of k into the end of buf (which ends at end); returns the
 * first digit. */
static char *put_digits(unsigned long long k, char *end, int min_digits)
{
    int n = 0;
    do {
        *--end = (char)('0' + k % 10);
        k /= 10;
        n++;
    } while (k || n < min_digits);
    return end;
}

const char *libra_fmt_fixed(double v, int decimals, char out[LIBRA_FMT_FIXED_SIZE])
{
    static const double scale_of[] = {1, 10, 100, 1000};
    if (decimals < 0 || decimals > 3 || !(fabs(v) < 1e9)) {
        snprintf(out, LIBRA_FMT_FIXED_SIZE, "%.*f", decimals, v);
        return out;
    }
    /* printf rounds the exact value to nearest, ties to even: p + e is
     * v * scale exactly (fma gives the product's rounding error), n the
     * integer nearest p, and only an exact half in p lets e decide. */
    const double scale = scale_of[decimals];
    double p = v * scale, e = fma(v, scale, -p), n = nearbyint(p);
    if (p - n == 0.5 && e > 0)
        n += 1;
    else if (p - n == -0.5 && e < 0)
        n -= 1;
    unsigned long long k = (unsigned long long)fabs(n);
    char tmp[LIBRA_FMT_FIXED_SIZE], *end = tmp + sizeof tmp, *at = end;
    at = put_digits(k, at, decimals + 1); /* at least one digit before the point */
    char *o = out;
    if (signbit(v)) /* printf keeps v's sign: -0.0001 gives "-0.000" */
        *o++ = '-';
    size_t whole = (size_t)(end - at) - (size_t)decimals;
    memcpy(o, at, whole);
    o += whole;
    if (decimals) {
        *o++ = '.';
        memcpy(o, at + whole, (size_t)decimals);
        o += decimals;
    }
    *o = '\0';
    return out;
}

/* A message built piece by piece into buf (size bytes, NUL-terminated,
 * truncated like snprintf). */
typedef struct msg {
    char *buf;
    size_t size, len;
} msg;

static void put(msg *m, const char *s)
{
    size_t n = strlen(s);
    if (m->len + 1 < m->size) {
        size_t room = m->size - 1 - m->len;
        memcpy(m->buf + m->len, s, n < room ? n : room);
        m->buf[m->len + (n < room ? n : room)] = '\0';
    }
    m->len += n;
}

static void put_int(msg *m, int v)
{
    char tmp[24], *end = tmp + sizeof tmp - 1;
    *end = '\0';
    char *at = put_digits((unsigned long long)(v < 0 ? -(long long)v : v), end, 1);
    if (v < 0)
        *--at = '-';
    put(m, at);
}

static void put_fixed(msg *m, double v, int decimals)
{
    char tmp[LIBRA_FMT_FIXED_SIZE];
    put(m, libra_fmt_fixed(v, decimals, tmp));
}

const char *libra_ik_describe(const libra_ik_result *r, int leg, const char *target, char *buf,
                              size_t size)
{
    /* Built by hand, not by snprintf: a search describes every failed
     * try, and printf is most of that cost. The same text as
     * "leg %d cannot reach %s: %.3f m > %.3f m" and so on. */
    const double deg = 180.0 / M_PI;
    if (size == 0)
        return buf;
    msg m = {buf, size, 0};
    buf[0] = '\0';
    put(&m, "leg ");
    put_int(&m, leg + 1);
    switch (r->code) {
    case LIBRA_IK_OK:
        put(&m, " reaches ");
        put(&m, target);
        put(&m, " (q1 ");
        put_fixed(&m, r->q1 * deg, 1);
        put(&m, " deg, q2 ");
        put_fixed(&m, r->q2 * deg, 1);
        put(&m, " deg)");
        break;
    case LIBRA_IK_TOO_FAR:
    case LIBRA_IK_TOO_CLOSE:
        put(&m, " cannot reach ");
        put(&m, target);
        put(&m, ": ");
        put_fixed(&m, r->value, 3);
        put(&m, r->code == LIBRA_IK_TOO_FAR ? " m > " : " m < ");
        put_fixed(&m, r->code == LIBRA_IK_TOO_FAR ? r->hi : r->lo, 3);
        put(&m, r->code == LIBRA_IK_TOO_FAR ? " m" : " m (too close)");
        break;
    case LIBRA_IK_KNEE_RANGE:
    case LIBRA_IK_HIP_RANGE:
        put(&m, r->code == LIBRA_IK_KNEE_RANGE ? " knee" : " hip");
        put(&m, " would be at ");
        put_fixed(&m, r->value * deg, 1);
        put(&m, " deg for ");
        put(&m, target);
        put(&m, ", outside [");
        put_fixed(&m, r->lo * deg, 1);
        put(&m, ", ");
        put_fixed(&m, r->hi * deg, 1);
        put(&m, "] deg");
        break;
    }
    return buf;
}
