/* Checking the outputs before the search (output_check.h). */
#include "output_check.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "tree.h"

/* Refuse an output that is the same file as input. */
static am_status not_input(const char *path, const char *what, const am_output *t,
                           const char *input, const char *as, am_error *err)
{
    struct stat st;
    if (!input || t->kind == AM_OUTPUT_NEW || t->kind == AM_OUTPUT_THROUGH ||
        stat(input, &st) != 0 || st.st_dev != t->dev || st.st_ino != t->ino)
        return AM_OK;
    return am_fail(err, AM_ERR_INPUT,
                   "%s: cannot write the %s: it is the %s this run reads (%s); name another "
                   "file",
                   path, what, as, input);
}

static am_status check_one(const am_session *ses, const am_options *o, const char *path,
                           const char *plan_path, const char *what, am_error *err)
{
    if (!path)
        return AM_OK;
    am_output t;
    am_status st = am_output_target(path, what, &t, err);
    if (st != AM_OK)
        return st;
    const char *dest = t.real ? t.real : path;
    if (t.kind != AM_OUTPUT_THROUGH)
        st = am_output_probe(dest, what, err);
    if (st == AM_OK)
        st = not_input(path, what, &t, ses->task ? ses->task->path : o->task, "task file", err);
    /* --replay P --out P is fine: the plan is read whole before its trace
     * replaces it. */
    if (st == AM_OK && path != plan_path)
        st = not_input(path, what, &t, o->replay, "plan file (--replay)", err);
    if (st == AM_OK)
        st = not_input(path, what, &t, o->compare, "plan file (--compare)", err);
    if (st == AM_OK && path != o->checkpoint)
        st = not_input(path, what, &t, o->resume, "checkpoint (--resume)", err);
    for (size_t i = 0; st == AM_OK && path != o->learn && i < o->n_libraries; i++)
        st = not_input(path, what, &t, o->libraries[i], "module library (--modules)", err);
    am_output_free(&t);
    return st;
}

/* --report DIR: an existing folder takes the files; else its parent must
 * take the new folder. */
static am_status check_report(const char *dir, am_error *err)
{
    struct stat st;
    size_t n = strlen(dir) + 16;
    char *page = malloc(n);
    if (!page)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    am_status rc;
    if (stat(dir, &st) == 0) {
        snprintf(page, n, "%s/index.html", dir);
        rc = S_ISDIR(st.st_mode)
                 ? am_output_probe(page, "report", err)
                 : am_fail(err, AM_ERR_IO, "%s: cannot make the report folder: it is not a folder",
                           dir);
    } else {
        snprintf(page, n, "%s", dir);
        while (n > 1 && page[strlen(page) - 1] == '/')
            page[strlen(page) - 1] = '\0';
        rc = am_output_probe(page, "report folder", err);
    }
    free(page);
    return rc;
}

am_status am_outputs_check(const am_session *ses, const am_options *o, const char *plan_path,
                           am_error *err)
{
    am_status st =
        check_one(ses, o, plan_path, plan_path, o->replay ? "trace file" : "plan file", err);
    if (st == AM_OK && !o->replay)
        st = check_one(ses, o, o->checkpoint, plan_path, "checkpoint", err);
    if (st == AM_OK && !o->replay)
        st = check_one(ses, o, o->learn, plan_path, "module library", err);
    if (st == AM_OK && !o->replay)
        st = check_one(ses, o, o->progress_csv, plan_path, "progress CSV", err);
    if (st == AM_OK && o->report)
        st = check_report(o->report, err);
    return st;
}
