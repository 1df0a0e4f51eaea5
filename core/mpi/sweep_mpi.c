/* amplan-mpi: a sweep spread over MPI ranks (below), or GA islands
 * (islands_mpi.c), whichever machines they are on
 * (`mpirun -n N amplan --sweep FILE --out DIR`; amplan hands over to this
 * program when it finds itself under mpirun). Built only where mpicc exists,
 * so amplan itself never links MPI.
 *
 * Rank 0 hands out runs (the sweep's indices) one at a time to whichever
 * rank asks, runs its own share as a child process like the others, and
 * gathers each result: a worker runs in a scratch folder of its own and
 * sends the run's files (log, plan file, progress CSV, result record) back,
 * and rank 0 writes them under DIR/runs/ atomically, the record last. So the
 * results are rank 0's files whether or not the ranks share a file system,
 * and, being written per run and collected in run order, do not depend on N
 * or on the order runs finish. */
#include <mpi.h>

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "cli.h"
#include "islands_mpi.h"
#include "mpi_files.h"
#include "signals.h"
#include "sweep.h"
#include "tree.h"

enum { TAG_ASK = 1, TAG_RUN = 2, TAG_RESULT = 3 };

/* The one mutable global: what a signal handler sets. */
static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) { stop_requested = sig; }

/* The files a run leaves, in the order rank 0 writes them: the record last,
 * since its presence makes the run complete. */
static const char *const suffixes[] = {".log", ".plan.yaml", ".csv", ".result.yaml"};
#define N_FILES 4

/* ---- packing: [u32 run][i32 ok][u32 len of each file or message][bytes] -- */

typedef struct buf {
    char *p;
    size_t n, cap;
} buf;

static int put(buf *b, const void *data, size_t n)
{
    if (b->n + n > b->cap) {
        size_t cap = b->cap ? b->cap * 2 : 65536;
        while (cap < b->n + n)
            cap *= 2;
        char *g = realloc(b->p, cap);
        if (!g)
            return -1;
        b->p = g;
        b->cap = cap;
    }
    memcpy(b->p + b->n, data, n);
    b->n += n;
    return 0;
}

static int put_u32(buf *b, uint32_t v) { return put(b, &v, sizeof v); }

/* A whole file into b, its length first (0 for a missing file). */
static int put_file(buf *b, const char *path)
{
    size_t len = 0;
    char *data = am_mpi_slurp(path, &len);
    if (!data)
        len = 0;
    int rc = put_u32(b, (uint32_t)len) || (len && put(b, data, len));
    free(data);
    return rc;
}

/* ---- a worker (rank > 0) ----------------------------------------------------- */

static int worker(const am_sweep *sw, const char *amplan, const char *out, int rank)
{
    char work[4096];
    snprintf(work, sizeof work, "%s/.rank-%d", out, rank);
    am_error err = {0};
    if (am_sweep_mkdirs(work, &err) != AM_OK) {
        char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
        fprintf(stderr, "amplan-mpi rank %d: %s\n", rank, am_error_format(&err, line, sizeof line));
        work[0] = '\0';
    }
    for (;;) {
        uint32_t ask = 0, run;
        MPI_Send(&ask, 1, MPI_UINT32_T, 0, TAG_ASK, MPI_COMM_WORLD);
        MPI_Recv(&run, 1, MPI_UINT32_T, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (run == UINT32_MAX)
            break;
        buf b = {0};
        char *record = NULL;
        int ok = 0;
        long pid = work[0] ? am_sweep_spawn(sw, run, amplan, work, &err) : -1;
        int status = 0;
        if (pid > 0) {
            while (waitpid((pid_t)pid, &status, 0) < 0 && errno == EINTR)
                if (stop_requested)
                    kill((pid_t)pid, SIGINT);
            ok = am_sweep_collect(sw, run, work, status, &record, &err) == AM_OK;
        }
        put_u32(&b, run);
        put_u32(&b, (uint32_t)ok);
        char path[4096];
        if (ok) {
            for (int k = 0; k < N_FILES - 1; k++)
                put_file(&b, am_sweep_path(path, sizeof path, work, sw->runs[run].name,
                                           suffixes[k]) ? path : "");
            put_u32(&b, (uint32_t)strlen(record));
            put(&b, record, strlen(record));
        } else {
            char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
            am_error_format(&err, line, sizeof line);
            put_u32(&b, (uint32_t)strlen(line));
            put(&b, line, strlen(line));
        }
        MPI_Send(b.p, (int)b.n, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
        free(b.p);
        free(record);
        for (int k = 0; k < N_FILES; k++)
            if (am_sweep_path(path, sizeof path, work, sw->runs[run].name, suffixes[k]))
                unlink(path);
    }
    if (work[0])
        rmdir(work);
    return 0;
}

/* ---- rank 0 ------------------------------------------------------------------- */

/* A worker's result message: its files under DIR/runs/, the record last. */
static void gathered(const am_sweep *sw, const char *out, const char *msg, size_t n,
                     am_sweep_progress *p)
{
    uint32_t run, ok, len;
    if (n < 12)
        return;
    memcpy(&run, msg, 4);
    memcpy(&ok, msg + 4, 4);
    size_t off = 8;
    if (run >= sw->n_runs)
        return;
    char runs[4096], path[4096];
    snprintf(runs, sizeof runs, "%s/runs", out);
    am_error err = {0};
    am_status st = AM_OK;
    if (!ok) {
        memcpy(&len, msg + off, 4);
        off += 4;
        char why[1024];
        snprintf(why, sizeof why, "%.*s", (int)(len < n - off ? len : n - off), msg + off);
        am_sweep_progress_run(p, sw->runs[run].name, 0, why);
        return;
    }
    for (int k = 0; k < N_FILES && st == AM_OK; k++) {
        if (off + 4 > n)
            return;
        memcpy(&len, msg + off, 4);
        off += 4;
        if (off + len > n)
            return;
        const char *data = msg + off;
        off += len;
        if (!am_sweep_path(path, sizeof path, runs, sw->runs[run].name, suffixes[k]))
            continue;
        st = am_write_atomic_bytes(path, "run's file", data, len, &err);
    }
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    am_sweep_progress_run(p, sw->runs[run].name, st == AM_OK,
                          st == AM_OK ? "complete" : am_error_format(&err, line, sizeof line));
}

static void local_ended(const am_sweep *sw, const char *out, size_t run, int status,
                        am_sweep_progress *p)
{
    char work[4096], line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    snprintf(work, sizeof work, "%s/runs", out);
    am_error err = {0};
    char *record = NULL;
    am_status st = am_sweep_collect(sw, run, work, status, &record, &err);
    if (st == AM_OK)
        st = am_sweep_commit(sw, run, out, record, &err);
    free(record);
    am_sweep_progress_run(p, sw->runs[run].name, st == AM_OK,
                          st == AM_OK ? "complete" : am_error_format(&err, line, sizeof line));
}

static int leader(const am_sweep *sw, const am_sweep_opts *o, int size)
{
    char work[4096];
    snprintf(work, sizeof work, "%s/runs", o->out);
    size_t *pending = malloc((sw->n_runs ? sw->n_runs : 1) * sizeof *pending);
    if (!pending)
        MPI_Abort(MPI_COMM_WORLD, 3);
    size_t n_pending = 0, next = 0;
    for (size_t i = 0; i < sw->n_runs; i++)
        if (!am_sweep_complete(sw, i, o->out))
            pending[n_pending++] = i;
    am_sweep_progress *p = am_sweep_progress_new(sw, o, sw->n_runs - n_pending);
    int workers = size - 1, busy = 0; /* workers still asking; runs out at workers */
    long local_pid = 0;
    size_t local_run = 0;
    int passed_on = 0;
    buf msg = {0};
    while (workers > 0 || local_pid || busy || (!stop_requested && next < n_pending)) {
        int idle = 1;
        if (stop_requested && local_pid && !passed_on) {
            kill((pid_t)local_pid, SIGINT);
            passed_on = 1;
        }
        /* Rank 0's own share: one run at a time, as every rank. */
        if (!local_pid && !stop_requested && next < n_pending) {
            am_error err = {0};
            local_run = pending[next++];
            local_pid = am_sweep_spawn(sw, local_run, o->amplan, work, &err);
            if (local_pid < 0) {
                char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
                am_sweep_progress_run(p, sw->runs[local_run].name, 0,
                                      am_error_format(&err, line, sizeof line));
                local_pid = 0;
            }
            idle = 0;
        }
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
        if (flag) {
            idle = 0;
            int count;
            MPI_Get_count(&ms, MPI_BYTE, &count);
            msg.n = 0;
            if ((size_t)count > msg.cap) {
                char *g = realloc(msg.p, (size_t)count);
                if (!g)
                    MPI_Abort(MPI_COMM_WORLD, 3);
                msg.p = g;
                msg.cap = (size_t)count;
            }
            MPI_Recv(msg.p, count, MPI_BYTE, ms.MPI_SOURCE, ms.MPI_TAG, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            if (ms.MPI_TAG == TAG_ASK) {
                uint32_t run = UINT32_MAX;
                if (!stop_requested && next < n_pending) {
                    run = (uint32_t)pending[next++];
                    busy++;
                } else {
                    workers--;
                }
                MPI_Send(&run, 1, MPI_UINT32_T, ms.MPI_SOURCE, TAG_RUN, MPI_COMM_WORLD);
            } else if (ms.MPI_TAG == TAG_RESULT) {
                busy--;
                /* Once stopping, a run stopped by the signal has failed; one
                 * that finished on its own still counts. */
                gathered(sw, o->out, msg.p, (size_t)count, p);
            }
        }
        if (local_pid) {
            int status;
            pid_t w = waitpid((pid_t)local_pid, &status, WNOHANG);
            if (w == (pid_t)local_pid) {
                if (!stop_requested || (WIFEXITED(status) && WEXITSTATUS(status) <= 1))
                    local_ended(sw, o->out, local_run, status, p);
                local_pid = 0;
                idle = 0;
            }
        }
        if (idle)
            nanosleep(&(struct timespec){0, 5000000}, NULL); /* 5 ms: nothing to do yet */
    }
    free(msg.p);
    free(pending);
    am_sweep_progress_end(p, stop_requested != 0);
    int rc;
    if (stop_requested) {
        size_t done = 0;
        for (size_t i = 0; i < sw->n_runs; i++)
            done += (size_t)am_sweep_complete(sw, i, o->out);
        fprintf(stderr,
                "amplan: sweep stopped by %s; %zu of %zu runs complete; the same command again "
                "does the rest\n",
                stop_requested == SIGINT ? "SIGINT" : "SIGTERM", done, sw->n_runs);
        rc = 128 + stop_requested;
    } else {
        rc = am_sweep_finish(sw, o, am_sweep_progress_failed(p));
    }
    am_sweep_progress_free(p);
    return rc;
}

int main(int argc, char **argv)
{
    am_options o;
    am_error err = {0};
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    MPI_Init(&argc, &argv);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int rc = 0;
    int parsed = am_cli_parse(argc, argv, &o, &err) == AM_OK;
    if (!parsed || (!o.sweep && !o.islands)) {
        if (rank == 0)
            fprintf(stderr, "amplan-mpi: %s\n",
                    !parsed ? am_error_format(&err, line, sizeof line)
                            : "usage: mpirun -n N amplan --sweep FILE --out DIR, or mpirun -n "
                              "N amplan -t TASK --islands [options]");
        MPI_Finalize();
        return 2;
    }
    am_catch_signals(on_signal);
    if (o.islands) {
        rc = am_islands_main(&o, rank, size, &stop_requested);
        MPI_Finalize();
        return rc;
    }
    /* The runs are amplan, beside this program. */
    char self[PATH_MAX], amplan[PATH_MAX + 16];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    self[n > 0 ? n : 0] = '\0';
    char *slash = strrchr(self, '/');
    snprintf(amplan, sizeof amplan, "%.*s/amplan", slash ? (int)(slash - self) : 1,
             slash ? self : ".");
    am_sweep sw;
    int loaded = am_sweep_load(o.sweep, &sw, &err) == AM_OK;
    if (rank == 0 && loaded && am_sweep_mkdirs(o.out, &err) == AM_OK) {
        char runs[4096];
        snprintf(runs, sizeof runs, "%s/runs", o.out);
        loaded = am_sweep_mkdirs(runs, &err) == AM_OK;
    }
    /* Every rank read the same file; all stop if any could not. */
    int all = 0;
    MPI_Allreduce(&loaded, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (!all) {
        if (!loaded)
            fprintf(stderr, "amplan: %s%s\n", rank ? "(another rank) " : "",
                    am_error_format(&err, line, sizeof line));
        if (loaded)
            am_sweep_free(&sw);
        MPI_Finalize();
        return 2;
    }
    if (rank == 0) {
        am_sweep_opts so = {o.sweep, o.out, 1, amplan, o.quiet, o.no_lcm, o.lcm_url,
                            o.lcm_prefix};
        rc = leader(&sw, &so, size);
    } else {
        rc = worker(&sw, amplan, o.out, rank);
    }
    am_sweep_free(&sw);
    MPI_Finalize();
    return rc;
}
