/* make bench: timing, medians and spread over repeats, and the JSON figures
 * each bench program writes for tests/bench/bench.sh. Header-only, bench
 * code only. */
#ifndef AMPLAN_BENCH_STATS_H
#define AMPLAN_BENCH_STATS_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static inline double bench_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static inline int bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median, min and max of n values (n >= 1; v is sorted in place). */
typedef struct bench_spread {
    double median, min, max;
} bench_spread;

static inline bench_spread bench_spread_of(double *v, size_t n)
{
    qsort(v, n, sizeof *v, bench_cmp);
    double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return (bench_spread){med, v[0], v[n - 1]};
}

/* A JSON object of named figures, written as they come: bench_json_open,
 * any number of bench_json_* members, bench_json_close. f may be NULL. */
typedef struct bench_json {
    FILE *f;
    int n;
} bench_json;

static inline void bench_json_key(bench_json *j, const char *key)
{
    fprintf(j->f, "%s\n  \"%s\": ", j->n++ ? "," : "", key);
}

static inline void bench_json_spread(bench_json *j, const char *key, bench_spread s,
                                     const char *unit)
{
    if (!j->f)
        return;
    bench_json_key(j, key);
    fprintf(j->f, "{\"median\": %.6g, \"min\": %.6g, \"max\": %.6g, \"unit\": \"%s\"}", s.median,
            s.min, s.max, unit);
}

static inline void bench_json_num(bench_json *j, const char *key, double v)
{
    if (!j->f)
        return;
    bench_json_key(j, key);
    fprintf(j->f, "%.6g", v);
}

static inline void bench_json_str(bench_json *j, const char *key, const char *v)
{
    if (!j->f)
        return;
    bench_json_key(j, key);
    fprintf(j->f, "\"%s\"", v);
}

static inline int bench_json_open(bench_json *j, const char *path)
{
    j->n = 0;
    j->f = NULL;
    if (!path)
        return 1;
    if (!(j->f = fopen(path, "w")))
        return 0;
    fputc('{', j->f);
    return 1;
}

static inline int bench_json_close(bench_json *j)
{
    if (!j->f)
        return 1;
    fprintf(j->f, "\n}\n");
    return fclose(j->f) == 0;
}

#endif
