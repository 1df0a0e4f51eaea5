/* SVG line plots. */
#include "report_plot.h"

#include <math.h>
#include <string.h>

double am_nice_step(double range, int n)
{
    if (!(range > 0) || n < 1)
        return 1;
    double raw = range / n, mag = pow(10, floor(log10(raw))), r = raw / mag;
    return (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * mag;
}

void am_xml_text(FILE *f, const char *s)
{
    for (; s && *s; s++)
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
}

/* A tick label: integers plainly, others with as few digits as the step
 * needs. */
static void tick_label(FILE *f, double v, double step)
{
    if (fabs(v) < 1e-9 * step)
        v = 0;
    int digits = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    fprintf(f, "%.*f", digits, v);
}

typedef struct frame {
    double x0, x1, y0, y1;     /* data range */
    double l, r, t, b;         /* plot area in px */
} frame;

static double fx(const frame *fr, double x)
{
    return fr->l + (x - fr->x0) / (fr->x1 - fr->x0) * (fr->r - fr->l);
}

static double fy(const frame *fr, double y)
{
    return fr->b - (y - fr->y0) / (fr->y1 - fr->y0) * (fr->b - fr->t);
}

static void range_of(const am_plot *p, frame *fr)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t s = 0; s < p->n_series; s++)
        for (size_t i = 0; i < p->series[s].n; i++) {
            x0 = fmin(x0, p->series[s].x[i]);
            x1 = fmax(x1, p->series[s].x[i]);
            y0 = fmin(y0, p->series[s].y[i]);
            y1 = fmax(y1, p->series[s].y[i]);
        }
    for (size_t s = 0; s < p->n_series; s++)
        if (p->series[s].fail) {
            x0 = fmin(x0, p->series[s].fail_x);
            x1 = fmax(x1, p->series[s].fail_x);
            y0 = fmin(y0, p->series[s].fail_y);
            y1 = fmax(y1, p->series[s].fail_y);
        }
    if (p->has_limit) {
        y0 = fmin(y0, p->limit);
        y1 = fmax(y1, p->limit);
    }
    if (!isfinite(x0)) {
        x0 = 0;
        x1 = 1;
        y0 = 0;
        y1 = 1;
    }
    if (p->y_from_zero && y0 > 0)
        y0 = 0;
    if (x1 <= x0)
        x1 = x0 + 1;
    if (y1 <= y0)
        y1 = y0 + (y0 != 0 ? fabs(y0) * 0.1 : 1);
    /* Round the y range out to ticks, with a little headroom. */
    double sy = am_nice_step(y1 - y0, 6);
    fr->y0 = floor(y0 / sy) * sy;
    fr->y1 = ceil((y1 + 0.02 * (y1 - y0)) / sy) * sy;
    /* x starts on a tick (0 for generations and steps counted from 1). */
    double sx = am_nice_step(x1 - x0, 8);
    fr->x0 = x0 >= 0 && x0 < sx ? 0 : x0;
    fr->x1 = x1;
}

/* The failing point: a dotted line from the series' last point, a red
 * cross, and its label beside it (left of it near the right edge). */
static void fail_mark(FILE *f, const frame *fr, const am_plot_series *ps)
{
    const double x = fx(fr, ps->fail_x), y = fy(fr, ps->fail_y);
    fprintf(f, "<g class=\"fail\" data-x=\"%g\" data-y=\"%g\">", ps->fail_x, ps->fail_y);
    if (ps->n)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                   "stroke-width=\"1.5\" stroke-dasharray=\"2 3\"/>",
                fx(fr, ps->x[ps->n - 1]), fy(fr, ps->y[ps->n - 1]), x, y, ps->colour);
    fprintf(f, "<path d=\"M%.1f %.1f L%.1f %.1f M%.1f %.1f L%.1f %.1f\" stroke=\"#c00\" "
               "stroke-width=\"2.5\"/>",
            x - 5, y - 5, x + 5, y + 5, x - 5, y + 5, x + 5, y - 5);
    const int left = x > (fr->l + fr->r) / 2;
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\" fill=\"#c00\">", left ? x - 9 : x + 9,
            y + (y < fr->t + 14 ? 16 : -7), left ? "end" : "start");
    am_xml_text(f, ps->fail_label);
    fprintf(f, "</text></g>\n");
}

void am_plot_svg(FILE *f, const am_plot *p)
{
    frame fr;
    range_of(p, &fr);
    fr.l = 78;
    fr.r = p->width - 20;
    fr.t = 58;
    fr.b = p->height - 52;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\"");
    if (p->id)
        fprintf(f, " id=\"%s\"", p->id);
    fprintf(f, " viewBox=\"0 0 %.0f %.0f\" width=\"%.0f\" height=\"%.0f\" "
               "font-family=\"sans-serif\" font-size=\"13\">\n",
            p->width, p->height, p->width, p->height);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"#fff\"/>\n");
    fprintf(f, "<text x=\"%.1f\" y=\"20\" font-size=\"15\" font-weight=\"bold\">", fr.l);
    am_xml_text(f, p->title);
    fprintf(f, "</text>\n");

    /* Grid and ticks. */
    double sy = am_nice_step(fr.y1 - fr.y0, 6), sx = am_nice_step(fr.x1 - fr.x0, 8);
    if (sx < 1 && fr.x1 - fr.x0 >= 1)
        sx = 1; /* steps and generations are whole numbers */
    fprintf(f, "<g stroke=\"#ddd\">\n");
    for (double y = fr.y0; y <= fr.y1 + 1e-9 * sy; y += sy)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", fr.l, fy(&fr, y),
                fr.r, fy(&fr, y));
    fprintf(f, "</g>\n<g fill=\"#333\">\n");
    for (double y = fr.y0; y <= fr.y1 + 1e-9 * sy; y += sy) {
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">", fr.l - 6, fy(&fr, y) + 4);
        tick_label(f, y, sy);
        fprintf(f, "</text>\n");
    }
    for (double x = ceil(fr.x0 / sx) * sx; x <= fr.x1 + 1e-9 * sx; x += sx) {
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\"/>",
                fx(&fr, x), fr.b, fx(&fr, x), fr.b + 5);
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", fx(&fr, x), fr.b + 19);
        tick_label(f, x, sx);
        fprintf(f, "</text>\n");
    }
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", (fr.l + fr.r) / 2,
            p->height - 12);
    am_xml_text(f, p->xlabel);
    fprintf(f, "</text>\n<text transform=\"translate(18 %.1f) rotate(-90)\" "
               "text-anchor=\"middle\">",
            (fr.t + fr.b) / 2);
    am_xml_text(f, p->ylabel);
    fprintf(f, "</text>\n</g>\n");
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
               "stroke=\"#999\"/>\n",
            fr.l, fr.t, fr.r - fr.l, fr.b - fr.t);

    if (p->has_limit) {
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#c00\" "
                   "stroke-width=\"1.5\" stroke-dasharray=\"8 4\"/>\n",
                fr.l, fy(&fr, p->limit), fr.r, fy(&fr, p->limit));
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\" fill=\"#c00\">", fr.r - 4,
                fy(&fr, p->limit) - 5);
        am_xml_text(f, p->limit_label);
        fprintf(f, "</text>\n");
    }
    for (size_t s = 0; s < p->n_series; s++) {
        const am_plot_series *ps = &p->series[s];
        if (!ps->n)
            continue;
        fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"2\"%s d=\"", ps->colour,
                ps->dashed ? " stroke-dasharray=\"6 3\"" : "");
        for (size_t i = 0; i < ps->n; i++) {
            if (i && ps->steps)
                fprintf(f, " L%.1f %.1f", fx(&fr, ps->x[i]), fy(&fr, ps->y[i - 1]));
            fprintf(f, "%s%.1f %.1f", i ? " L" : "M", fx(&fr, ps->x[i]), fy(&fr, ps->y[i]));
        }
        fprintf(f, "\"/>\n");
        if (ps->n == 1)
            fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                    fx(&fr, ps->x[0]), fy(&fr, ps->y[0]), ps->colour);
        if (ps->fail)
            fail_mark(f, &fr, ps);
    }
    if (p->cursor && p->id)
        fprintf(f, "<line id=\"%s-cursor\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                   "stroke=\"#444\" stroke-dasharray=\"2 3\" data-x0=\"%g\" data-x1=\"%g\" "
                   "data-l=\"%.1f\" data-r=\"%.1f\"/>\n",
                p->id, fx(&fr, p->cursor_x), fr.t, fx(&fr, p->cursor_x), fr.b, fr.x0, fr.x1, fr.l,
                fr.r);
    /* The legend, in a row above the plot area so it never hides a curve. */
    double lx = fr.l;
    for (size_t s = 0; s < p->n_series; s++) {
        const am_plot_series *ps = &p->series[s];
        fprintf(f, "<line x1=\"%.1f\" y1=\"40\" x2=\"%.1f\" y2=\"40\" stroke=\"%s\" "
                   "stroke-width=\"2\"%s/>",
                lx, lx + 24, ps->colour, ps->dashed ? " stroke-dasharray=\"6 3\"" : "");
        fprintf(f, "<text x=\"%.1f\" y=\"44\">", lx + 30);
        am_xml_text(f, ps->label);
        fprintf(f, "</text>\n");
        lx += 30 + 7.5 * (double)strlen(ps->label ? ps->label : "") + 24;
    }
    fprintf(f, "</svg>\n");
}
