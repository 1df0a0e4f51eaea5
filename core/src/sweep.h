/* Sweeps: every combination of tasks, planners, parameter settings and seeds
 * a sweep file names (format in tasks/README.md, "Sweep files"), each run a
 * separate amplan process, results under an output folder.
 *
 * The pieces, one file each: sweep.c reads the sweep file into the ordered
 * list of runs; sweep_run.c starts one run and turns its outputs into a
 * result record (the run is complete once that record is written, which is
 * atomic); sweep_pool.c runs the pending runs over a pool of local processes;
 * sweep_ompl.c and sweep_table.c write the OMPL benchmark logs and the
 * summary tables from the records, in run order, so nothing depends on how
 * many processes ran them or in which order they finished. The MPI driver
 * (sweep_mpi.c, built into amplan-mpi only where mpicc exists) uses the same
 * functions. */
#ifndef AMPLAN_CORE_SWEEP_H
#define AMPLAN_CORE_SWEEP_H

#include <amplan/plugin.h>
#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define AM_SWEEP_NAME_MAX 200
#define AM_SWEEP_MAX_RUNS 100000

/* One planner configuration: a planner with one setting of the parameter
 * grid. It is one "planner" of the OMPL logs. */
typedef struct am_sweep_config {
    char *label;       /* "ga", or "ga[population=50,mutation=0.1]": the settings that vary */
    char *planner;
    double time_limit; /* s; 0: none */
    size_t n_seeds;
    uint64_t *seeds;
    size_t n_params;
    char **params;     /* "PLUGIN.NAME=VALUE", as passed to --param */
    unsigned char *on_task; /* n_tasks flags: the tasks it runs on (its entry's tasks:) */
} am_sweep_config;

typedef struct am_sweep_run {
    char name[AM_SWEEP_NAME_MAX]; /* file stem under DIR/runs/ */
    size_t task;                  /* index into tasks */
    size_t config;                /* index into configs */
    uint64_t seed;
} am_sweep_run;

typedef struct am_sweep {
    char *file;        /* the sweep file as given */
    char *name;        /* its `sweep:` */
    char *robot;       /* -r for every run, or NULL (the task's) */
    int jobs;          /* --jobs of each run */
    size_t n_tasks;
    char **tasks;      /* as written: found as given, then under tasks/ */
    char **task_names; /* file name without folder and .yaml: the OMPL experiment */
    size_t n_configs;
    am_sweep_config *configs;
    size_t n_runs;
    am_sweep_run *runs; /* task-major, then configuration, then seed */
} am_sweep;

/* Read a sweep file. Errors are AM_ERR_INPUT "file:line:col: what", or
 * AM_ERR_IO if it cannot be read. *sw is the caller's: am_sweep_free. */
am_status am_sweep_load(const char *path, am_sweep *sw, am_error *err);
void am_sweep_free(am_sweep *sw);

/* The argument vector for run i, starting with amplan and writing its plan
 * file, progress CSV into folder dir as NAME.plan.yaml and NAME.csv. Returns
 * a NULL-terminated, malloc'd array of malloc'd strings (free with
 * am_sweep_argv_free), or NULL when out of memory. */
char **am_sweep_argv(const am_sweep *sw, size_t i, const char *amplan, const char *dir);
void am_sweep_argv_free(char **argv);

/* "FOLDER/NAME.SUFFIX" into buf; returns buf, or NULL if it does not fit. */
char *am_sweep_path(char *buf, size_t size, const char *folder, const char *name,
                    const char *suffix);

/* ---- one run (sweep_run.c) ------------------------------------------------- */

/* Start run i as a child process with its outputs in folder work (stdout and
 * stderr to NAME.log). Returns its pid, or -1 with err set. */
long am_sweep_spawn(const am_sweep *sw, size_t i, const char *amplan, const char *work,
                    am_error *err);

/* After the child of run i ended with waitpid status `status`: its result
 * record (text, malloc'd, *record) when it finished (exit 0: reached, 1: not
 * reached). Any other end is a failure: *record NULL and err says why (the
 * log's last line). AM_OK only with a record. */
am_status am_sweep_collect(const am_sweep *sw, size_t i, const char *work, int status,
                           char **record, am_error *err);

/* Write record as DIR/runs/NAME.result.yaml, atomically: from then on the
 * run is complete. */
am_status am_sweep_commit(const am_sweep *sw, size_t i, const char *dir, const char *record,
                          am_error *err);

/* Whether run i has a complete, readable record under dir. */
int am_sweep_complete(const am_sweep *sw, size_t i, const char *dir);

/* The fields of a record, read back for the logs and tables. */
typedef struct am_sweep_result {
    int exit_code;            /* 0 reached, 1 not reached */
    int reached;
    long length, stages_reached, stages;
    double fitness, peak_torque, power;
    uint64_t evaluations, generations, goal_generation, goal_evaluations;
    long states;              /* states explored (bfs), -1 unknown */
    /* What measures the machine (the record's run: line). */
    double wall_s, goal_wall_s;
    long peak_rss_kib;
    uint64_t robot_steps;
} am_sweep_result;

/* Read run i's record. AM_ERR_INPUT/IO if it is missing or malformed. */
am_status am_sweep_read(const am_sweep *sw, size_t i, const char *dir, am_sweep_result *r,
                        am_error *err);

/* ---- outputs (sweep_ompl.c, sweep_table.c) -------------------------------- */

/* DIR/ompl/<task>.log for every task: OMPL's benchmark log format, which
 * ompl_benchmark_statistics reads. Needs every run complete. */
am_status am_sweep_write_ompl(const am_sweep *sw, const char *dir, am_error *err);

/* DIR/summary.txt, DIR/summary.md and DIR/results.tsv (one row per run, in
 * run order); the text table also goes to out if it is not NULL. */
am_status am_sweep_write_tables(const am_sweep *sw, const char *dir, FILE *out, am_error *err);

/* ---- the whole sweep (sweep_pool.c) ---------------------------------------- */

typedef struct am_sweep_opts {
    const char *file, *out;
    int procs;                 /* runs at once; 0: the number of cores */
    const char *amplan;        /* the amplan executable to start */
    int quiet;
    int no_lcm;
    const char *lcm_url, *lcm_prefix;
} am_sweep_opts;

/* Progress, shown on stderr and published on LCM (<prefix>SWEEP). */
typedef struct am_sweep_progress am_sweep_progress;
am_sweep_progress *am_sweep_progress_new(const am_sweep *sw, const am_sweep_opts *o,
                                         size_t done_before);
/* A run ended: ok (a record) or failed; name for the line shown. */
void am_sweep_progress_run(am_sweep_progress *p, const char *name, int ok, const char *what);
void am_sweep_progress_end(am_sweep_progress *p, int interrupted);
double am_sweep_progress_elapsed(const am_sweep_progress *p);
size_t am_sweep_progress_failed(const am_sweep_progress *p);
void am_sweep_progress_free(am_sweep_progress *p);

/* Make DIR and DIR/runs. */
am_status am_sweep_mkdirs(const char *dir, am_error *err);

/* After all runs: the logs and tables, and the exit status: 0 every run
 * complete, 3 some failed (they have no record; rerun to retry them). */
int am_sweep_finish(const am_sweep *sw, const am_sweep_opts *o, size_t failed);

/* The command `amplan --sweep FILE --out DIR [--jobs N]` on one machine:
 * runs every run without a complete record, at most procs at once. stop is
 * the signal handler's flag: it stops handing out runs and passes the
 * signal on to the runs going. Returns the exit status (2 input error,
 * 128 + signal when stopped). */
int am_sweep_main(const am_sweep_opts *o, volatile sig_atomic_t *stop);

#endif /* AMPLAN_CORE_SWEEP_H */
