/* study_plot: one SVG line plot from a small text file, through the HTML
 * report's plotting code (core/src/report_plot.c), for the geometry study's
 * report (tools/geometry_study/analyse.py writes the input).
 *
 *   study_plot IN.txt OUT.svg
 *
 * IN.txt: lines "title T", "xlabel T", "ylabel T", then for each series a
 * line "series LABEL" followed by "x y" lines. Exit 0, or 2 with one line on
 * stderr (file:line: what is wrong). */
#include "report_plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_SERIES = 8, MAX_POINTS = 64, MAX_TEXT = 160 };

typedef struct {
    char title[MAX_TEXT], xlabel[MAX_TEXT], ylabel[MAX_TEXT];
    char label[MAX_SERIES][MAX_TEXT];
    double x[MAX_SERIES][MAX_POINTS], y[MAX_SERIES][MAX_POINTS];
    size_t n[MAX_SERIES], n_series;
} input;

static int keyed(const char *line, const char *key, char *out)
{
    size_t k = strlen(key);
    if (strncmp(line, key, k) || line[k] != ' ')
        return 0;
    snprintf(out, MAX_TEXT, "%s", line + k + 1);
    out[strcspn(out, "\r\n")] = '\0';
    return 1;
}

static int read_input(FILE *f, const char *path, input *in)
{
    char line[512];
    int no = 0;
    while (fgets(line, sizeof line, f)) {
        no++;
        double x, y;
        if (keyed(line, "title", in->title) || keyed(line, "xlabel", in->xlabel) ||
            keyed(line, "ylabel", in->ylabel))
            continue;
        if (!strncmp(line, "series ", 7)) {
            if (in->n_series == MAX_SERIES) {
                fprintf(stderr, "%s:%d: at most %d series\n", path, no, MAX_SERIES);
                return 2;
            }
            keyed(line, "series", in->label[in->n_series++]);
        } else if (sscanf(line, "%lf %lf", &x, &y) == 2 && in->n_series) {
            size_t s = in->n_series - 1;
            if (in->n[s] == MAX_POINTS) {
                fprintf(stderr, "%s:%d: at most %d points a series\n", path, no, MAX_POINTS);
                return 2;
            }
            in->x[s][in->n[s]] = x;
            in->y[s][in->n[s]++] = y;
        } else if (strspn(line, " \t\r\n") != strlen(line)) {
            fprintf(stderr, "%s:%d: expected title, xlabel, ylabel, series or 'x y'\n", path, no);
            return 2;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: study_plot IN.txt OUT.svg\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        fprintf(stderr, "%s: cannot open\n", argv[1]);
        return 2;
    }
    static input in;
    int rc = read_input(f, argv[1], &in);
    fclose(f);
    if (rc)
        return rc;
    static const char *const colours[MAX_SERIES] = {"#1f5fbf", "#d9531e", "#2e8b3a", "#8e44ad",
                                                    "#b8860b", "#555555", "#c0392b", "#16a085"};
    am_plot_series series[MAX_SERIES];
    memset(series, 0, sizeof series);
    for (size_t s = 0; s < in.n_series; s++)
        series[s] = (am_plot_series){.label = in.label[s], .n = in.n[s], .x = in.x[s],
                                     .y = in.y[s], .colour = colours[s]};
    am_plot p = {.title = in.title, .xlabel = in.xlabel, .ylabel = in.ylabel, .width = 640,
                 .height = 360, .n_series = in.n_series, .series = series, .y_from_zero = 1};
    FILE *o = fopen(argv[2], "w");
    if (!o) {
        fprintf(stderr, "%s: cannot write\n", argv[2]);
        return 2;
    }
    am_plot_svg(o, &p);
    return fclose(o) == 0 ? 0 : 2;
}
