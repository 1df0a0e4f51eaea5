/* The report's pictures of the world and the robot: every state of a trace
 * drawn by the robot plugin's draw hook (the simulation plugin's geometry),
 * kept as shapes in m, and written as SVG elements in page pixels.
 */
#ifndef AMPLAN_CORE_REPORT_SCENE_H
#define AMPLAN_CORE_REPORT_SCENE_H

#include <stdio.h>

#include "search.h"
#include "session.h"

typedef enum am_shape_kind { AM_DRAWN_POLYGON, AM_DRAWN_CIRCLE, AM_DRAWN_SEGMENT } am_shape_kind;

/* One shape as the simulation drew it, in m (world). */
typedef struct am_drawn {
    am_shape_kind kind;
    int filled;
    uint32_t colour;    /* 0xRRGGBB */
    uint32_t n;         /* points in v: polygon n, circle 1 (centre), segment 2 */
    double r;           /* circle radius, m */
    double (*v)[2];     /* owned */
} am_drawn;

typedef struct am_scene_frame {
    size_t n;
    am_drawn *shape; /* owned */
} am_scene_frame;

/* The trace's states drawn, and where to put them on the page. */
typedef struct am_scene {
    size_t n_frames;        /* the trace's n_states */
    am_scene_frame *frame;  /* owned */
    /* fixed[i]: shape i is the same in every frame (pegs, obstacles), so it is
     * drawn once, under the robot; n_shapes entries, or NULL when frames
     * differ in their number of shapes (then nothing is fixed). */
    uint8_t *fixed;
    size_t n_shapes;
    double lo[2], hi[2];    /* bounds of every shape and stage target, m */
    /* Page mapping: px = left + (x - lo.x) * k, py = top + (hi.y - y) * k. */
    double k, left, top, width, height;
} am_scene;

/* The robot has a draw hook (ABI 1.1 and not NULL). */
int am_scene_can_draw(const am_robot_def *d);

/* Draw every state of t through the robot's draw hook. Returns AM_ERR_PLUGIN
 * if the robot has no draw hook (ABI 1.0 robots) or drawing fails, with a
 * message saying so. The page mapping fits the scene into width x height
 * pixels (margins included). */
am_status am_scene_capture(const am_session *ses, const am_trace *t, double width, double height,
                           am_scene *out, am_error *err);
/* Fit the captured scene into width x height pixels (margins included),
 * setting its page mapping; x and y keep one scale. */
void am_scene_fit(am_scene *sc, double width, double height);
void am_scene_free(am_scene *sc);

/* Page coordinates of world point p (m). */
void am_scene_px(const am_scene *sc, const double p[2], double out[2]);

/* SVG elements of frame i: the fixed shapes (fixed != 0) or the moving ones.
 * quote is the attribute quote character (' for markup kept in JSON).
 * opacity < 1 draws them translucent (strobe pictures). */
void am_scene_svg(FILE *f, const am_scene *sc, size_t i, int fixed, char quote, double opacity);

/* The axes around the scene in the task's length unit (ticks, labels
 * "x (in)", "y (in)"; x and y share one scale). */
void am_scene_axes_svg(FILE *f, const am_scene *sc, const am_session *ses);

/* The stage targets: sub-goals SG1, SG2, ..., then the goal; drawn last, so
 * the robot never hides them. */
void am_scene_stages_svg(FILE *f, const am_scene *sc, const am_session *ses);

#endif /* AMPLAN_CORE_REPORT_SCENE_H */
