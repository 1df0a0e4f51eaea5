/* The progress CSV (progress_csv.h). */
#include "progress_csv.h"

#include <errno.h>
#include <string.h>

#include "search.h"
#include "tree.h"

am_status am_progress_csv_open(am_progress_csv *c, const char *path, am_error *err)
{
    c->path = path;
    if (!(c->f = fopen(path, "w")))
        return am_fail(err, AM_ERR_IO, "%s: cannot write the progress CSV: %s", path,
                       strerror(errno));
    fprintf(c->f, "generation,evaluations,best,mean,worst,best_length,best_reached,elapsed_s\n");
    return AM_OK;
}

am_status am_progress_csv_close(am_progress_csv *c, am_error *err)
{
    if (!c->f)
        return AM_OK;
    int lost = ferror(c->f) | (fclose(c->f) != 0);
    c->f = NULL;
    return lost ? am_fail(err, AM_ERR_IO,
                          "%s: cannot write the progress CSV in full: rows were lost", c->path)
                : AM_OK;
}

static am_status on_event(void *ctx, const am_event *e, am_error *err)
{
    (void)err;
    am_progress_csv *c = ctx;
    if (e->kind != AM_EVENT_PROGRESS || !c->f)
        return AM_OK;
    const am_progress_report *r = e->report;
    fprintf(c->f, "%llu,%llu,%.9g,%.9g,%.9g,%zu,%d,%.6f\n", (unsigned long long)r->generation,
            (unsigned long long)am_search_evaluations(e->search), r->best, r->mean, r->worst,
            r->best_length, r->best_eval.reached ? 1 : 0, am_search_elapsed(e->search));
    /* A row at a time, so a watcher (or a test) sees the run's progress. */
    fflush(c->f);
    return AM_OK;
}

am_consumer am_progress_csv_consumer(am_progress_csv *c)
{
    return (am_consumer){"progress CSV", on_event, c};
}
