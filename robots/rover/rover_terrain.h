/* The terrain profile and where the rover stands on it. */
#ifndef ROVER_TERRAIN_H
#define ROVER_TERRAIN_H

#include <amplan/sim.h>
#include <stddef.h>

#include "rover_model.h"

#define ROVER_MAX_TERRAIN 64

/* A polyline, x strictly increasing, in m (world). */
typedef struct rover_terrain {
    size_t n;
    double p[ROVER_MAX_TERRAIN][2];
} rover_terrain;

/* The top of the terrain grown by r (where the centre of a disc of radius r
 * resting on it is) at x, or -INFINITY if x is outside the terrain's span. */
double rover_terrain_top(const rover_terrain *t, double x, double r);

/* The point of the terrain nearest p. */
void rover_terrain_nearest(const rover_terrain *t, const double p[2], double out[2]);

/* The rover standing on the terrain with its rear wheel centre above x. */
typedef struct rover_stance {
    double wheel[2][2];   /* centres: [0] rear, [1] front */
    double contact[2][2]; /* where each wheel touches the terrain */
    am_pose body;         /* origin: midpoint of the wheel centres */
    double slope;         /* rad, body theta: positive when the front is higher */
} rover_stance;

/* Place the rover; returns 0 (and leaves *out unset) when a wheel would be
 * off the terrain's span. */
int rover_place(const rover_terrain *t, const rover_model *m, double x_rear, rover_stance *out);

/* A body-frame point in the world. */
void rover_to_world(const am_pose *body, const double local[2], double out[2]);

#endif /* ROVER_TERRAIN_H */
