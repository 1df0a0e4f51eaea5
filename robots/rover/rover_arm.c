/* Arm kinematics and statics. Gravity acts along -y; a joint's hold torque
 * is the moment about it of everything it carries. */
#include "rover_arm.h"

#include <math.h>

static double wrap(double a)
{
    double r = remainder(a, 2.0 * M_PI);
    return r <= -M_PI ? r + 2.0 * M_PI : r;
}

void rover_arm_fk(const rover_model *m, const am_pose *body, const double q[2],
                  rover_arm_points *out)
{
    rover_to_world(body, m->shoulder, out->shoulder);
    double a1 = body->theta + q[0], a2 = a1 + q[1];
    out->elbow[0] = out->shoulder[0] + m->link_length[0] * cos(a1);
    out->elbow[1] = out->shoulder[1] + m->link_length[0] * sin(a1);
    out->tip[0] = out->elbow[0] + m->link_length[1] * cos(a2);
    out->tip[1] = out->elbow[1] + m->link_length[1] * sin(a2);
}

rover_ik_status rover_arm_ik(const rover_model *m, const am_pose *body, const double target[2],
                             double q[2], int *joint)
{
    const double l1 = m->link_length[0], l2 = m->link_length[1], eps = 1e-12;
    double sh[2];
    rover_to_world(body, m->shoulder, sh);
    double dx = target[0] - sh[0], dy = target[1] - sh[1], d = hypot(dx, dy);
    if (d > l1 + l2 + eps)
        return ROVER_IK_TOO_FAR;
    if (d < fabs(l1 - l2) - eps)
        return ROVER_IK_TOO_CLOSE;
    double c = (d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    q[1] = -acos(fmin(fmax(c, -1.0), 1.0));
    q[0] = wrap(atan2(dy, dx) - atan2(l2 * sin(q[1]), l1 + l2 * cos(q[1])) - body->theta);
    for (int j = 0; j < ROVER_N_JOINTS; j++)
        if (q[j] < m->range[j].lo - eps || q[j] > m->range[j].hi + eps) {
            *joint = j;
            return ROVER_IK_RANGE;
        }
    return ROVER_IK_OK;
}

void rover_statics_solve(const rover_model *m, const rover_stance *st, const double q[2],
                         double payload, double stored, const double limit[2],
                         rover_statics *out)
{
    rover_arm_points p;
    rover_arm_fk(m, &st->body, q, &p);
    double c1[2], c2[2];
    for (int k = 0; k < 2; k++) {
        c1[k] = p.shoulder[k] + m->link_com[0] * (p.elbow[k] - p.shoulder[k]);
        c2[k] = p.elbow[k] + m->link_com[1] * (p.tip[k] - p.elbow[k]);
    }
    const double g = m->gravity;
    /* Moments of the weights each joint carries (counter-clockwise positive:
     * the motor torque that balances weights forward of the joint). */
    out->torque[ROVER_ELBOW] = g * (m->link_mass[1] * (c2[0] - p.elbow[0]) +
                                    payload * (p.tip[0] - p.elbow[0]));
    out->torque[ROVER_SHOULDER] = g * (m->link_mass[0] * (c1[0] - p.shoulder[0]) +
                                       m->link_mass[1] * (c2[0] - p.shoulder[0]) +
                                       payload * (p.tip[0] - p.shoulder[0]));
    out->ratio = 0;
    out->ratio_joint = 0;
    out->hold_power = 0;
    for (int j = 0; j < ROVER_N_JOINTS; j++) {
        double r = fabs(out->torque[j]) / limit[j];
        if (r > out->ratio) {
            out->ratio = r;
            out->ratio_joint = j;
        }
        double amps = out->torque[j] / (m->gear_ratio * m->torque_constant);
        out->hold_power += amps * amps * m->resistance;
    }

    double chassis_local[2] = {0, m->clearance + 0.5 * m->chassis_height}, cc[2];
    rover_to_world(&st->body, chassis_local, cc);
    double mass = m->chassis_mass + stored + 2 * m->wheel_mass + m->link_mass[0] +
                  m->link_mass[1] + payload;
    double mx = (m->chassis_mass + stored) * cc[0] +
                m->wheel_mass * (st->wheel[0][0] + st->wheel[1][0]) +
                m->link_mass[0] * c1[0] + m->link_mass[1] * c2[0] + payload * p.tip[0];
    double my = (m->chassis_mass + stored) * cc[1] +
                m->wheel_mass * (st->wheel[0][1] + st->wheel[1][1]) +
                m->link_mass[0] * c1[1] + m->link_mass[1] * c2[1] + payload * p.tip[1];
    out->mass = mass;
    out->com[0] = mx / mass;
    out->com[1] = my / mass;
    /* Tip-over: the weight's line of action must fall between the contacts. */
    double lo = fmin(st->contact[0][0], st->contact[1][0]);
    double hi = fmax(st->contact[0][0], st->contact[1][0]);
    double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    out->tip = half > 0 ? fabs(out->com[0] - mid) / half : INFINITY;
    out->tips = !(out->com[0] >= lo + m->tip_margin && out->com[0] <= hi - m->tip_margin);
}

double rover_drive_power(const rover_model *m, double mass, const am_pose *a, const am_pose *b)
{
    double dx = b->x - a->x, dy = b->y - a->y, d = hypot(dx, dy);
    if (d == 0)
        return 0;
    /* Along the path: the weight's component plus rolling resistance. */
    double force = mass * m->gravity * (dy / d + m->rolling_resistance * fabs(dx) / d);
    return force > 0 ? force * m->drive_speed / m->drive_efficiency : 0;
}
