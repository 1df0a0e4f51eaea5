/* The amplan command. */
#include <errno.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "listing.h"
#include "run.h"
#include "session.h"
#include "signals.h"
#include "sweep.h"
#include "tree.h"

/* The one mutable global: a signal handler can only talk through one. The
 * search polls it and stops with its best plan, which is then written; it
 * holds the signal's number. */
static volatile sig_atomic_t stop_requested;

static void on_signal(int sig) { stop_requested = sig; }

/* SIGINT, SIGTERM and SIGHUP (a closed terminal) stop the search (or the
 * sweep); a second one ends amplan at once, which the atomic outputs make
 * safe. */
static void catch_signals(void) { am_catch_signals(on_signal); }

static const char *signal_name(int sig)
{
    return sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "SIGTERM";
}

/* Standard output closed or short (`| head`, /dev/full): the plan file holds
 * everything, so a reader that left is a warning; a failed write (a full
 * disk) is an error if the run had none. SIGPIPE is ignored for this, so the
 * plan file is written whatever happens to stdout. Returns the exit status. */
static int check_stdout(int status)
{
    errno = 0;
    int flushed = fflush(stdout) == 0;
    int e = errno;
    if (flushed && !ferror(stdout))
        return status;
    struct pollfd p = {STDOUT_FILENO, 0, 0};
    if (e == EPIPE || (poll(&p, 1, 0) == 1 && (p.revents & POLLERR))) {
        fprintf(stderr, "amplan: warning: standard output was closed before the end; the "
                        "output files are complete\n");
        return status;
    }
    fprintf(stderr, "amplan: standard output could not be written in full%s%s; the output "
                    "files are complete\n",
            e ? ": " : "", e ? strerror(e) : "");
    return status == 0 ? 2 : status;
}

/* DESIGN.md's exit codes: 2 usage or input error, 3 plugin (or internal). */
static int exit_code(am_status st)
{
    switch (st) {
    case AM_OK: return 0;
    case AM_NO_PLAN: return 1;
    case AM_ERR_INPUT:
    case AM_ERR_IO: return 2;
    default: return 3;
    }
}

static int fail(const am_error *err)
{
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    fprintf(stderr, "amplan: %s\n", am_error_format(err, line, sizeof line));
    return exit_code(err->code);
}

/* --sweep, and --islands (which only runs under mpirun). Under mpirun (Open MPI sets OMPI_COMM_WORLD_SIZE, MPICH's
 * launcher PMI_SIZE) the sweep is amplan-mpi's, built beside amplan where
 * mpicc exists, so that amplan itself never links MPI. */
static int sweep(char **argv, const am_options *o)
{
    char self[PATH_MAX], mpi[PATH_MAX + 16];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        fprintf(stderr, "amplan: cannot find its own executable to start the runs\n");
        return 3;
    }
    self[n] = '\0';
    if (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE")) {
        char *slash = strrchr(self, '/');
        snprintf(mpi, sizeof mpi, "%.*s/amplan-mpi", (int)(slash - self), self);
        execv(mpi, argv);
        fprintf(stderr,
                "amplan: %s under mpirun needs %s, built by make when mpicc is installed "
                "(make deps-mpi)\n",
                o->sweep ? "--sweep" : "--islands", mpi);
        return 3;
    }
    if (o->islands) {
        fprintf(stderr, "amplan: --islands runs one GA island per MPI rank: start it with "
                        "mpirun -n N amplan ... --islands\n");
        return 2;
    }
    am_sweep_opts so = {o->sweep, o->out, o->jobs, self, o->quiet, o->no_lcm, o->lcm_url,
                        o->lcm_prefix};
    catch_signals();
    return am_sweep_main(&so, &stop_requested);
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN); /* check_stdout says what became of stdout */
    am_options o;
    am_error err = {0};
    if (am_cli_parse(argc, argv, &o, &err) != AM_OK)
        return fail(&err);
    if (o.help) {
        am_cli_help(stdout);
        return check_stdout(0);
    }
    if (o.version) {
        printf("amplan %s (plugin ABI %d.%d)\n", AM_VERSION, AM_ABI_MAJOR, AM_ABI_MINOR);
        return 0;
    }
    if (o.list_plugins)
        return check_stdout(exit_code(am_list_plugins(stdout)));
    if (o.sweep || o.islands)
        return sweep(argv, &o);

    am_session s;
    am_status st = am_session_open(&s, &o, &err);
    if (st == AM_OK && o.list_modules) {
        st = am_session_check_params(&s, &o, &err);
        if (st == AM_OK)
            am_list_modules(&s, stdout);
        am_session_close(&s);
        return check_stdout(st == AM_OK ? 0 : fail(&err));
    }
    if (st == AM_OK)
        st = am_session_planner(&s, &o, &err);
    if (st == AM_OK)
        st = am_session_check_params(&s, &o, &err);
    if (st == AM_OK && o.replay)
        st = am_run_replay(&s, &o, &err);
    else if (st == AM_OK) {
        catch_signals();
        st = am_run_search(&s, &o, &stop_requested, &err);
    }
    am_session_close(&s);
    fflush(stdout); /* the plan table first, then the verdict on stderr */
    int status;
    /* Stopped by a signal with the best plan written: the shell's status
     * for that signal, 130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP. */
    if (stop_requested && (st == AM_OK || st == AM_NO_PLAN)) {
        char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
        fprintf(stderr, "amplan: stopped by %s; %s\n", signal_name(stop_requested),
                st == AM_OK ? "the best plan so far reaches the goal"
                            : am_error_format(&err, line, sizeof line));
        status = 128 + stop_requested;
    } else if (st == AM_NO_PLAN) {
        char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
        fprintf(stderr, "amplan: %s\n", am_error_format(&err, line, sizeof line));
        status = exit_code(st);
    } else {
        status = st == AM_OK ? 0 : fail(&err);
    }
    return check_stdout(status);
}
