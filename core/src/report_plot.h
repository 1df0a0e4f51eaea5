/* Line plots as SVG for the report: labelled axes with round ticks, a legend,
 * and an optional horizontal limit line. */
#ifndef AMPLAN_CORE_REPORT_PLOT_H
#define AMPLAN_CORE_REPORT_PLOT_H

#include <stddef.h>
#include <stdio.h>

typedef struct am_plot_series {
    const char *label;
    size_t n;
    const double *x, *y; /* n points each, borrowed */
    const char *colour;  /* an SVG colour, e.g. "#1f5fbf" */
    int dashed;
    int steps;           /* draw as a staircase (value held until the next x) */
    /* A point where the series fails (a plan's infeasible step): drawn as a
     * red cross joined to the series' last point, labelled, and inside the
     * axes' range. */
    int fail;
    double fail_x, fail_y;
    const char *fail_label;
} am_plot_series;

typedef struct am_plot {
    const char *id;      /* the <svg> element's id, or NULL */
    const char *title;
    const char *xlabel, *ylabel; /* with their units, e.g. "step", "torque (oz-in)" */
    double width, height;        /* px */
    size_t n_series;
    const am_plot_series *series;
    int y_from_zero;             /* the y axis starts at 0 */
    int has_limit;               /* draw a horizontal line at limit */
    double limit;
    const char *limit_label;
    /* Draw a vertical cursor at x = cursor_x: <line id="ID-cursor"> with
     * data-x0, data-x1 (the x range) and data-l, data-r (its px), so a
     * script can move it. Needs id. */
    int cursor;
    double cursor_x;
} am_plot;

/* A round tick spacing (1, 2 or 5 times a power of ten) giving about n
 * ticks over range; 1 for a range <= 0. */
double am_nice_step(double range, int n);

/* Write p as one standalone <svg> element (xmlns set, so the same text is a
 * valid .svg file). */
void am_plot_svg(FILE *f, const am_plot *p);

/* Write s with &, <, > and " escaped for HTML/SVG text and attributes. */
void am_xml_text(FILE *f, const char *s);

#endif /* AMPLAN_CORE_REPORT_PLOT_H */
