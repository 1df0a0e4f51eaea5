/* A sweep on one machine (sweep.h): the pending runs over a pool of child
 * processes, progress on the terminal and on LCM, then the logs and tables.
 * A run is redone unless its result record exists, so a stopped sweep
 * restarted with the same file and folder does only what is missing. */
#include "sweep.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "broadcast.h"
#include "tree.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

am_status am_sweep_mkdirs(const char *dir, am_error *err)
{
    char path[4096];
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path)
        return am_fail(err, AM_ERR_IO, "%s: folder name too long", dir);
    for (char *p = path + 1;; p++) {
        if (*p && *p != '/')
            continue;
        char c = *p;
        *p = '\0';
        if (mkdir(path, 0777) != 0 && errno != EEXIST)
            return am_fail(err, AM_ERR_IO, "%s: cannot make the folder: %s", path, strerror(errno));
        *p = c;
        if (!c)
            break;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return am_fail(err, AM_ERR_IO, "%s: not a folder", dir);
    return AM_OK;
}

/* ---- progress ------------------------------------------------------------- */

struct am_sweep_progress {
    const am_sweep *sw;
    int quiet, tty;
    am_broadcast *bc;
    double t0;
    size_t done, before, failed, total;
};

am_sweep_progress *am_sweep_progress_new(const am_sweep *sw, const am_sweep_opts *o,
                                         size_t done_before)
{
    am_sweep_progress *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->sw = sw;
    p->quiet = o->quiet;
    p->tty = isatty(STDERR_FILENO);
    p->t0 = now_s();
    p->done = p->before = done_before;
    p->total = sw->n_runs;
    if (!o->no_lcm) {
        am_error err = {0};
        if (am_broadcast_open(o->lcm_url, o->lcm_prefix, 0, &p->bc, &err) != AM_OK) {
            char line[AM_ERROR_MSG_MAX + 64];
            fprintf(stderr, "amplan: warning: %s; the sweep goes on without broadcasting\n",
                    am_error_format(&err, line, sizeof line));
        }
    }
    if (!p->quiet)
        fprintf(stderr, "sweep %s: %zu runs, %zu complete already\n", sw->name, sw->n_runs,
                done_before);
    if (p->bc)
        am_broadcast_sweep(p->bc, &(am_sweep_news){sw->name, "start", "", 0, (int32_t)p->done,
                                                   (int32_t)p->total, 0, 0, -1});
    return p;
}

double am_sweep_progress_elapsed(const am_sweep_progress *p) { return now_s() - p->t0; }
size_t am_sweep_progress_failed(const am_sweep_progress *p) { return p->failed; }

static double estimate(const am_sweep_progress *p)
{
    size_t ran = p->done - p->before + p->failed;
    if (!ran)
        return -1;
    size_t left = p->total - p->done - p->failed;
    return am_sweep_progress_elapsed(p) / (double)ran * (double)left;
}

static void show(const am_sweep_progress *p, const char *name, const char *what)
{
    if (p->quiet)
        return;
    double left = estimate(p);
    char eta[48] = "";
    if (left >= 0)
        snprintf(eta, sizeof eta, ", about %.0f s left", left);
    /* A terminal gets one line rewritten; a log, a line per run. */
    if (p->tty)
        fprintf(stderr, "\r\033[Ksweep: %zu/%zu done, %zu failed, %.0f s%s", p->done, p->total,
                p->failed, am_sweep_progress_elapsed(p), eta);
    else
        fprintf(stderr, "sweep: %zu/%zu done, %zu failed, %.0f s%s: %s%s%s\n", p->done,
                p->total, p->failed, am_sweep_progress_elapsed(p), eta, name ? name : what,
                name ? " " : "", name ? "complete" : "");
}

void am_sweep_progress_run(am_sweep_progress *p, const char *name, int ok, const char *what)
{
    if (ok)
        p->done++;
    else
        p->failed++;
    if (!ok && !p->quiet && p->tty)
        fprintf(stderr, "\r\033[Kamplan: run %s failed: %s\n", name, what);
    show(p, ok ? name : NULL, what);
    if (p->bc)
        am_broadcast_sweep(p->bc, &(am_sweep_news){p->sw->name, "run", name, ok,
                                                   (int32_t)p->done, (int32_t)p->total,
                                                   (int32_t)p->failed,
                                                   am_sweep_progress_elapsed(p), estimate(p)});
}

void am_sweep_progress_end(am_sweep_progress *p, int interrupted)
{
    if (!p->quiet && p->tty)
        fputc('\n', stderr);
    if (p->bc)
        am_broadcast_sweep(p->bc, &(am_sweep_news){p->sw->name, interrupted ? "stopped" : "end",
                                                   "", 0, (int32_t)p->done, (int32_t)p->total,
                                                   (int32_t)p->failed,
                                                   am_sweep_progress_elapsed(p), 0});
}

void am_sweep_progress_free(am_sweep_progress *p)
{
    if (!p)
        return;
    am_broadcast_free(p->bc);
    free(p);
}

/* ---- the end ---------------------------------------------------------------- */

static int fail_line(const am_error *err)
{
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    fprintf(stderr, "amplan: %s\n", am_error_format(err, line, sizeof line));
    return err->code == AM_ERR_INPUT ? 2 : 3;
}

int am_sweep_finish(const am_sweep *sw, const am_sweep_opts *o, size_t failed)
{
    am_error err = {0};
    if (failed) {
        fprintf(stderr,
                "amplan: %zu runs failed (their logs are under %s/runs/); they have no result, so "
                "the same command again retries them; no tables or logs written\n",
                failed, o->out);
        return 3;
    }
    if (am_sweep_write_tables(sw, o->out, stdout, &err) != AM_OK ||
        am_sweep_write_ompl(sw, o->out, &err) != AM_OK)
        return fail_line(&err);
    fflush(stdout);
    if (!o->quiet)
        fprintf(stderr,
                "sweep: results under %s/: runs/, summary.txt, summary.md, summary.tsv, "
                "results.tsv, ompl/*.log (ompl_benchmark_statistics reads them)\n",
                o->out);
    return 0;
}

/* ---- the pool ---------------------------------------------------------------- */

typedef struct slot {
    long pid; /* 0: free */
    size_t run;
} slot;

static void ended(const am_sweep *sw, const am_sweep_opts *o, am_sweep_progress *p, size_t i,
                  const char *work, int status)
{
    am_error err = {0};
    char *record = NULL;
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    am_status st = am_sweep_collect(sw, i, work, status, &record, &err);
    if (st == AM_OK)
        st = am_sweep_commit(sw, i, o->out, record, &err);
    free(record);
    am_sweep_progress_run(p, sw->runs[i].name, st == AM_OK,
                          st == AM_OK ? "complete" : am_error_format(&err, line, sizeof line));
}

int am_sweep_main(const am_sweep_opts *o, volatile sig_atomic_t *stop)
{
    am_sweep sw;
    am_error err = {0};
    if (am_sweep_load(o->file, &sw, &err) != AM_OK)
        return fail_line(&err);
    char work[4096];
    snprintf(work, sizeof work, "%s/runs", o->out);
    if (am_sweep_mkdirs(work, &err) != AM_OK) {
        am_sweep_free(&sw);
        return fail_line(&err);
    }
    size_t *pending = malloc((sw.n_runs ? sw.n_runs : 1) * sizeof *pending);
    int procs = o->procs > 0 ? o->procs : (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (procs < 1)
        procs = 1;
    slot *slots = calloc((size_t)procs, sizeof *slots);
    if (!pending || !slots) {
        free(pending);
        free(slots);
        am_sweep_free(&sw);
        fprintf(stderr, "amplan: out of memory\n");
        return 3;
    }
    size_t n_pending = 0;
    for (size_t i = 0; i < sw.n_runs; i++)
        if (!am_sweep_complete(&sw, i, o->out))
            pending[n_pending++] = i;
    am_sweep_progress *p = am_sweep_progress_new(&sw, o, sw.n_runs - n_pending);
    if (!p) {
        free(pending);
        free(slots);
        am_sweep_free(&sw);
        fprintf(stderr, "amplan: out of memory\n");
        return 3;
    }
    size_t next = 0, active = 0;
    int passed_on = 0, rc = 0;
    for (;;) {
        if (*stop && !passed_on) {
            /* Runs stopped now write no record: the next session redoes them. */
            for (int k = 0; k < procs; k++)
                if (slots[k].pid)
                    kill((pid_t)slots[k].pid, SIGINT);
            passed_on = 1;
        }
        for (int k = 0; k < procs && !*stop && next < n_pending; k++) {
            if (slots[k].pid)
                continue;
            long pid = am_sweep_spawn(&sw, pending[next], o->amplan, work, &err);
            if (pid < 0) {
                rc = fail_line(&err);
                *stop = SIGTERM;
                break;
            }
            slots[k] = (slot){pid, pending[next++]};
            active++;
        }
        if (!active)
            break;
        int status;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int k = 0; k < procs; k++) {
            if (slots[k].pid != pid)
                continue;
            slots[k].pid = 0;
            active--;
            /* Once stopping, only a run that finished on its own counts. */
            if (!*stop || (WIFEXITED(status) && WEXITSTATUS(status) <= 1))
                ended(&sw, o, p, slots[k].run, work, status);
        }
    }
    am_sweep_progress_end(p, *stop != 0);
    if (*stop && !rc) {
        size_t done = 0;
        for (size_t i = 0; i < sw.n_runs; i++)
            done += (size_t)am_sweep_complete(&sw, i, o->out);
        fprintf(stderr,
                "amplan: sweep stopped by %s; %zu of %zu runs complete; the same command again "
                "does the rest\n",
                *stop == SIGINT ? "SIGINT" : "SIGTERM", done, sw.n_runs);
        rc = 128 + *stop;
    } else if (!rc) {
        rc = am_sweep_finish(&sw, o, am_sweep_progress_failed(p));
    }
    am_sweep_progress_free(p);
    free(pending);
    free(slots);
    am_sweep_free(&sw);
    return rc;
}
