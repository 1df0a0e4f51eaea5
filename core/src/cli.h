/* The amplan command line: options, their defaults, and the help text. */
#ifndef AMPLAN_CORE_CLI_H
#define AMPLAN_CORE_CLI_H

#include <amplan/plugin.h>
#include <stdio.h>

#define AM_CLI_MAX_PARAMS 64
#define AM_CLI_MAX_LIBRARIES 16
/* The plan simplifier's defaults (--simplify-window, --simplify-budget),
 * chosen on held-out seeds 101..120 (README, "The plan simplifier"). */
#define AM_SIMPLIFY_WINDOW 10
#define AM_SIMPLIFY_BUDGET 60000

typedef struct am_options {
    const char *robot;       /* -r: a name, or a path to a .so (contains '/') */
    const char *task;        /* -t */
    const char *planner;     /* --planner NAME; NULL: the task's, else "ga" */
    long seed;               /* --seed; -1: the task's or the planner's default */
    int jobs;                /* --jobs; 0: the number of cores */
    double time_limit;       /* --time-limit s; 0: none */
    const char *out;         /* --out FILE */
    const char *report;      /* --report DIR */
    const char *compare;     /* --compare PLAN (with --report) */
    const char *replay;      /* --replay PLAN */
    const char *lcm_url;     /* --lcm-url; NULL: LCM's default */
    int no_lcm;              /* --no-lcm */
    const char *lcm_prefix;  /* --lcm-channel-prefix; NULL: AMPLAN_ */
    double lcm_rate;         /* --lcm-rate Hz; progress messages; 0: no limit */
    int lcm_rate_given;      /* --lcm-rate was given: a replay paces its states at it */
    int quiet;               /* --quiet */
    int list_plugins;        /* --list-plugins */
    int list_modules;        /* --list-modules */
    int help;                /* --help */
    int version;             /* --version */
    int dynamic;             /* --dynamic (with --replay) */
    const char *learn;       /* --learn FILE */
    const char *progress_csv; /* --progress-csv FILE */
    const char *checkpoint;  /* --checkpoint FILE */
    long checkpoint_every;   /* --checkpoint-every K generations; default 10 */
    const char *resume;      /* --resume FILE */
    const char *sweep;       /* --sweep FILE (with --out DIR; --jobs: runs at once) */
    int islands;             /* --islands: one GA island per MPI rank (amplan-mpi) */
    long migrate_every;      /* --migrate-every K generations; default 10 */
    int no_simplify;         /* --no-simplify */
    int simplify;            /* --simplify (with --replay) */
    long simplify_window;    /* --simplify-window N modules */
    long simplify_budget;    /* --simplify-budget N robot steps; 0: no limit */
    int no_canonical;        /* --no-canonical-grabs */
    size_t n_libraries;
    const char *libraries[AM_CLI_MAX_LIBRARIES]; /* --modules FILE, in order */
    size_t n_params;
    const char *params[AM_CLI_MAX_PARAMS]; /* --param PLUGIN.NAME=VALUE, as given */
} am_options;

/* Parse argv into opts (strings borrowed from argv). On a usage error returns
 * AM_ERR_INPUT with a one-line message. */
am_status am_cli_parse(int argc, char **argv, am_options *opts, am_error *err);

/* Print the help text (every option with its default) to f. */
void am_cli_help(FILE *f);

/* Split "PLUGIN.NAME=VALUE" into its three parts (written into buf, which
 * holds size bytes). Returns AM_ERR_INPUT with a message if malformed. */
am_status am_cli_split_param(const char *arg, char *buf, size_t size, const char **plugin,
                             const char **name, const char **value, am_error *err);

#endif /* AMPLAN_CORE_CLI_H */
