/* The amplan command. */
#include <limits.h>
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

/* SIGINT and SIGTERM stop the search (or the sweep); a second one ends
 * amplan at once, which the atomic outputs make safe. */
static void catch_signals(void) { am_catch_signals(on_signal); }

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
    am_options o;
    am_error err = {0};
    if (am_cli_parse(argc, argv, &o, &err) != AM_OK)
        return fail(&err);
    if (o.help) {
        am_cli_help(stdout);
        return 0;
    }
    if (o.version) {
        printf("amplan %s (plugin ABI %d.%d)\n", AM_VERSION, AM_ABI_MAJOR, AM_ABI_MINOR);
        return 0;
    }
    if (o.list_plugins)
        return exit_code(am_list_plugins(stdout));
    if (o.sweep || o.islands)
        return sweep(argv, &o);

    am_session s;
    am_status st = am_session_open(&s, &o, &err);
    if (st == AM_OK && o.list_modules) {
        st = am_session_check_params(&s, &o, &err);
        if (st == AM_OK)
            am_list_modules(&s, stdout);
        am_session_close(&s);
        return st == AM_OK ? 0 : fail(&err);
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
    /* Stopped by a signal with the best plan written: the shell's status
     * for that signal, 130 for SIGINT and 143 for SIGTERM. */
    if (stop_requested && (st == AM_OK || st == AM_NO_PLAN)) {
        fprintf(stderr, "amplan: stopped by %s; %s\n", stop_requested == SIGINT ? "SIGINT" : "SIGTERM",
                st == AM_OK ? "the best plan so far reaches the goal" : err.msg);
        return 128 + stop_requested;
    }
    if (st == AM_NO_PLAN) {
        fprintf(stderr, "amplan: %s\n", err.msg);
        return exit_code(st);
    }
    return st == AM_OK ? 0 : fail(&err);
}
