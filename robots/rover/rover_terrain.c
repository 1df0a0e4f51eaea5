/* Terrain geometry: a wheel of radius r rests where the terrain grown by r
 * (its Minkowski sum with a disc) is highest; the rover's two wheel centres
 * lie on that curve one wheel base apart. */
#include "rover_terrain.h"

#include <math.h>

double rover_terrain_top(const rover_terrain *t, double x, double r)
{
    if (t->n < 2 || x < t->p[0][0] || x > t->p[t->n - 1][0])
        return -INFINITY;
    double top = -INFINITY;
    for (size_t i = 0; i + 1 < t->n; i++) {
        const double *a = t->p[i], *b = t->p[i + 1];
        double dx = b[0] - a[0], dy = b[1] - a[1], len = hypot(dx, dy);
        /* The segment moved r along its upward normal (-dy, dx) / len. */
        double nx = -dy / len * r, ny = dx / len * r;
        double x0 = a[0] + nx, x1 = b[0] + nx;
        if (x >= x0 && x <= x1)
            top = fmax(top, a[1] + ny + (x - x0) / (x1 - x0) * dy);
    }
    for (size_t i = 0; i < t->n; i++) {
        double d = x - t->p[i][0];
        if (fabs(d) <= r)
            top = fmax(top, t->p[i][1] + sqrt(r * r - d * d));
    }
    return top;
}

void rover_terrain_nearest(const rover_terrain *t, const double p[2], double out[2])
{
    double best = INFINITY;
    for (size_t i = 0; i + 1 < t->n; i++) {
        const double *a = t->p[i], *b = t->p[i + 1];
        double dx = b[0] - a[0], dy = b[1] - a[1];
        double s = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy);
        s = fmin(fmax(s, 0), 1);
        double q[2] = {a[0] + s * dx, a[1] + s * dy};
        double d = hypot(p[0] - q[0], p[1] - q[1]);
        if (d < best) {
            best = d;
            out[0] = q[0];
            out[1] = q[1];
        }
    }
}

void rover_to_world(const am_pose *body, const double local[2], double out[2])
{
    double c = cos(body->theta), s = sin(body->theta);
    out[0] = body->x + c * local[0] - s * local[1];
    out[1] = body->y + s * local[0] + c * local[1];
}

int rover_place(const rover_terrain *t, const rover_model *m, double x_rear, rover_stance *out)
{
    const double r = m->wheel_radius, base = m->wheel_base;
    double yr = rover_terrain_top(t, x_rear, r);
    if (!isfinite(yr))
        return 0;
    /* The front wheel centre: on the grown terrain, base from the rear one.
     * The gap grows from 0 at x_rear to at least base at x_rear + base, so
     * bisection finds where it equals base. */
    double lo = x_rear, hi = x_rear + base;
    if (!isfinite(rover_terrain_top(t, hi, r)))
        return 0;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        double gap = hypot(mid - x_rear, rover_terrain_top(t, mid, r) - yr);
        if (gap < base)
            lo = mid;
        else
            hi = mid;
    }
    double xf = 0.5 * (lo + hi), yf = rover_terrain_top(t, xf, r);
    out->wheel[0][0] = x_rear;
    out->wheel[0][1] = yr;
    out->wheel[1][0] = xf;
    out->wheel[1][1] = yf;
    for (int w = 0; w < 2; w++)
        rover_terrain_nearest(t, out->wheel[w], out->contact[w]);
    out->slope = atan2(yf - yr, xf - x_rear);
    out->body = (am_pose){0.5 * (x_rear + xf), 0.5 * (yr + yf), out->slope};
    return 1;
}
