/* Command-line parsing with getopt_long. */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tree.h"

enum {
    OPT_SEED = 256,
    OPT_JOBS,
    OPT_TIME_LIMIT,
    OPT_OUT,
    OPT_REPORT,
    OPT_REPLAY,
    OPT_PARAM,
    OPT_LCM_URL,
    OPT_NO_LCM,
    OPT_LCM_PREFIX,
    OPT_LCM_RATE,
    OPT_QUIET,
    OPT_LIST_PLUGINS,
    OPT_LIST_MODULES,
    OPT_VERSION,
    OPT_DYNAMIC,
    OPT_LEARN,
    OPT_MODULES,
    OPT_PLANNER,
    OPT_PROGRESS_CSV,
    OPT_CHECKPOINT,
    OPT_CHECKPOINT_EVERY,
    OPT_RESUME,
    OPT_COMPARE,
    OPT_SWEEP,
    OPT_ISLANDS,
    OPT_MIGRATE_EVERY,
    OPT_NO_SIMPLIFY,
    OPT_SIMPLIFY,
    OPT_SIMPLIFY_WINDOW,
    OPT_SIMPLIFY_BUDGET,
    OPT_NO_CANONICAL
};

static const struct option long_options[] = {
    {"robot", required_argument, NULL, 'r'},
    {"task", required_argument, NULL, 't'},
    {"seed", required_argument, NULL, OPT_SEED},
    {"jobs", required_argument, NULL, OPT_JOBS},
    {"time-limit", required_argument, NULL, OPT_TIME_LIMIT},
    {"out", required_argument, NULL, OPT_OUT},
    {"report", required_argument, NULL, OPT_REPORT},
    {"replay", required_argument, NULL, OPT_REPLAY},
    {"param", required_argument, NULL, OPT_PARAM},
    {"lcm-url", required_argument, NULL, OPT_LCM_URL},
    {"no-lcm", no_argument, NULL, OPT_NO_LCM},
    {"lcm-channel-prefix", required_argument, NULL, OPT_LCM_PREFIX},
    {"lcm-rate", required_argument, NULL, OPT_LCM_RATE},
    {"quiet", no_argument, NULL, OPT_QUIET},
    {"list-plugins", no_argument, NULL, OPT_LIST_PLUGINS},
    {"list-modules", no_argument, NULL, OPT_LIST_MODULES},
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, OPT_VERSION},
    {"dynamic", no_argument, NULL, OPT_DYNAMIC},
    {"learn", required_argument, NULL, OPT_LEARN},
    {"modules", required_argument, NULL, OPT_MODULES},
    {"planner", required_argument, NULL, OPT_PLANNER},
    {"progress-csv", required_argument, NULL, OPT_PROGRESS_CSV},
    {"checkpoint", required_argument, NULL, OPT_CHECKPOINT},
    {"checkpoint-every", required_argument, NULL, OPT_CHECKPOINT_EVERY},
    {"resume", required_argument, NULL, OPT_RESUME},
    {"compare", required_argument, NULL, OPT_COMPARE},
    {"sweep", required_argument, NULL, OPT_SWEEP},
    {"islands", no_argument, NULL, OPT_ISLANDS},
    {"migrate-every", required_argument, NULL, OPT_MIGRATE_EVERY},
    {"no-simplify", no_argument, NULL, OPT_NO_SIMPLIFY},
    {"simplify", no_argument, NULL, OPT_SIMPLIFY},
    {"simplify-window", required_argument, NULL, OPT_SIMPLIFY_WINDOW},
    {"simplify-budget", required_argument, NULL, OPT_SIMPLIFY_BUDGET},
    {"no-canonical-grabs", no_argument, NULL, OPT_NO_CANONICAL},
    {NULL, 0, NULL, 0},
};

void am_cli_help(FILE *f)
{
    fputs("usage: amplan -r ROBOT -t TASK [options]\n"
          "       amplan --list-plugins\n"
          "       amplan -r ROBOT -t TASK --list-modules\n"
          "       amplan -r ROBOT -t TASK --replay PLAN.yaml\n"
          "       amplan --sweep FILE --out DIR [--jobs N]   (also under mpirun -n N)\n"
          "\n"
          "Plan a task for a multi-limbed robot by assembling action modules.\n"
          "\n"
          "  -r, --robot ROBOT     robot plugin by name (e.g. libra), or an explicit\n"
          "                        path to a .so; default: the task's robot\n"
          "  -t, --task TASK       task file; found as given, then under tasks/\n"
          "      --planner NAME    planner plugin (default: the task's planner.name,\n"
          "                        else ga; bfs is the complete search)\n"
          "      --seed N          random seed (default: the task's planner.seed, else 1)\n"
          "      --jobs N          evaluation threads (default: the number of cores)\n"
          "      --time-limit S    stop searching after S seconds (default: no limit)\n"
          "      --out FILE        plan file (default: <task>.plan.yaml here)\n"
          "      --report DIR      write an HTML/SVG report to DIR (default: none):\n"
          "                        DIR/index.html (animation, strobe, fitness and\n"
          "                        torque plots) and plan.svg, fitness.svg, torque.svg\n"
          "      --compare PLAN    with --report: add plan file PLAN's torque curve\n"
          "                        to torque.svg (e.g. a human plan)\n"
          "      --replay PLAN     evaluate a plan file instead of planning\n"
          "      --dynamic         with --replay: also replay it in the dynamic\n"
          "                        simulation and compare joint torques\n"
          "      --progress-csv FILE  write each generation's best, mean and worst\n"
          "                        fitness as CSV (default: none)\n"
          "      --checkpoint FILE  save the planner's state to FILE every\n"
          "                        --checkpoint-every generations (default: none)\n"
          "      --checkpoint-every K  generations between checkpoints (default: 10)\n"
          "      --resume FILE     continue the run saved in checkpoint FILE; the plan\n"
          "                        is the one the uninterrupted run finds (same task,\n"
          "                        plugins, parameters and seed, or it is refused)\n"
          "      --learn FILE      append the found plan's repeated sequences to the\n"
          "                        macro-module library FILE (created if missing)\n"
          "      --modules FILE    add the macro modules of library FILE to the\n"
          "                        inventory (repeatable)\n"
          "      --no-simplify     print and write the search's plan as it is (default:\n"
          "                        the plan simplifier takes out loops and detours)\n"
          "      --simplify        with --replay: simplify the replayed plan first\n"
          "      --simplify-window N  longest detour off the plan the simplifier's\n"
          "                        shortcut search takes, in modules (default: 10)\n"
          "      --simplify-budget N  robot steps the simplifier's shortcut search may\n"
          "                        spend (default: 60000; 0: no limit)\n"
          "      --no-canonical-grabs  keep named grabs (NXX) where a relative one\n"
          "                        (N91..N93) takes the same peg (default: rewrite)\n"
          "      --param P.N=V     set parameter N of plugin P (repeatable;\n"
          "                        default: the task's value, else the plugin's)\n"
          ,
          f);
    /* Two strings: C17 compilers need only take 4095 bytes in one. */
    fputs("      --lcm-url URL     LCM provider (default: LCM's default, $LCM_DEFAULT_URL)\n"
          "      --no-lcm          do not broadcast over LCM (default: broadcast)\n"
          "      --lcm-channel-prefix P  LCM channel prefix (default: AMPLAN_, so\n"
          "                        AMPLAN_PROGRESS, _PLAN, _PLAN_STATE, _STATE, _SUMMARY)\n"
          "      --lcm-rate HZ     at most HZ progress messages a second (default: 10;\n"
          "                        0: no limit); given with --replay, the pace of its\n"
          "                        states (default: no pause)\n"
          "      --quiet           no progress display (default: shown on a terminal)\n"
          "      --sweep FILE      run every task x planner x parameter x seed of sweep\n"
          "                        file FILE (tasks/README.md), results under --out DIR;\n"
          "                        --jobs N runs at once (default: the number of cores);\n"
          "                        an interrupted sweep goes on where it stopped\n"
          "      --islands         under mpirun -n N: one GA island per rank (seed S+rank),\n"
          "                        ring migration of each island's best plan; the best\n"
          "                        plan of all islands is the result (rank 0 writes it)\n"
          "      --migrate-every K  generations between migrations (default: 10)\n"
          "      --list-plugins    list every plugin on the search path and exit\n"
          "      --list-modules    list the task's inventory and what filters removed\n"
          "  -h, --help            this text\n"
          "      --version         amplan and ABI versions\n"
          "\n"
          "Plugin search path: $AMPLAN_PLUGIN_PATH, then the build tree, then the\n"
          "installed plugin folder.\n"
          "Exit status: 0 a plan reaching the goal; 1 no such plan within the budget;\n"
          "2 usage or input error; 3 plugin error; 130 (SIGINT) or 143 (SIGTERM):\n"
          "stopped by that signal, the best plan so far written (a second signal\n"
          "ends amplan at once).\n",
          f);
}

static am_status parse_long(const char *opt, const char *text, long min, long max, long *out,
                            am_error *err)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (!*text || *end || errno || v < min || v > max)
        return am_fail(err, AM_ERR_INPUT, "%s must be an integer between %ld and %ld, got '%s'",
                       opt, min, max, text);
    *out = v;
    return AM_OK;
}

am_status am_cli_parse(int argc, char **argv, am_options *o, am_error *err)
{
    memset(o, 0, sizeof *o);
    o->seed = -1;
    o->lcm_rate = 10.0;
    o->checkpoint_every = 10;
    o->migrate_every = 10;
    o->simplify_window = AM_SIMPLIFY_WINDOW;
    o->simplify_budget = AM_SIMPLIFY_BUDGET;
    int every_given = 0, migrate_given = 0;
    optind = 1;
    opterr = 0;
    for (;;) {
        int c = getopt_long(argc, argv, ":r:t:h", long_options, NULL);
        if (c == -1)
            break;
        long v;
        am_status st = AM_OK;
        switch (c) {
        case 'r': o->robot = optarg; break;
        case 't': o->task = optarg; break;
        case OPT_SEED:
            st = parse_long("--seed", optarg, 0, 4294967295L, &v, err);
            o->seed = v;
            break;
        case OPT_JOBS:
            st = parse_long("--jobs", optarg, 1, 256, &v, err);
            o->jobs = (int)v;
            break;
        case OPT_TIME_LIMIT: {
            char *end;
            errno = 0;
            double t = strtod(optarg, &end);
            if (!am_is_decimal(optarg) || *end || errno || !isfinite(t) || t <= 0)
                return am_fail(err, AM_ERR_INPUT,
                               "--time-limit must be a number of seconds > 0, got '%s'", optarg);
            o->time_limit = t;
            break;
        }
        case OPT_OUT: o->out = optarg; break;
        case OPT_REPORT: o->report = optarg; break;
        case OPT_COMPARE: o->compare = optarg; break;
        case OPT_REPLAY: o->replay = optarg; break;
        case OPT_PARAM:
            if (o->n_params == AM_CLI_MAX_PARAMS)
                return am_fail(err, AM_ERR_INPUT, "too many --param options (at most %d)",
                               AM_CLI_MAX_PARAMS);
            o->params[o->n_params++] = optarg;
            break;
        case OPT_LCM_URL: o->lcm_url = optarg; break;
        case OPT_NO_LCM: o->no_lcm = 1; break;
        case OPT_LCM_PREFIX:
            if (!*optarg)
                return am_fail(err, AM_ERR_INPUT, "--lcm-channel-prefix must not be empty");
            o->lcm_prefix = optarg;
            break;
        case OPT_LCM_RATE: {
            char *end;
            errno = 0;
            double hz = strtod(optarg, &end);
            if (!am_is_decimal(optarg) || *end || errno || !isfinite(hz) || hz < 0)
                return am_fail(err, AM_ERR_INPUT,
                               "--lcm-rate must be a number of messages per second >= 0, got '%s'",
                               optarg);
            o->lcm_rate = hz;
            o->lcm_rate_given = 1;
            break;
        }
        case OPT_QUIET: o->quiet = 1; break;
        case OPT_LIST_PLUGINS: o->list_plugins = 1; break;
        case OPT_LIST_MODULES: o->list_modules = 1; break;
        case 'h': o->help = 1; break;
        case OPT_VERSION: o->version = 1; break;
        case OPT_DYNAMIC: o->dynamic = 1; break;
        case OPT_PLANNER: o->planner = optarg; break;
        case OPT_PROGRESS_CSV: o->progress_csv = optarg; break;
        case OPT_LEARN: o->learn = optarg; break;
        case OPT_CHECKPOINT: o->checkpoint = optarg; break;
        case OPT_CHECKPOINT_EVERY:
            st = parse_long("--checkpoint-every", optarg, 1, 1000000000L, &v, err);
            o->checkpoint_every = v;
            every_given = 1;
            break;
        case OPT_RESUME: o->resume = optarg; break;
        case OPT_SWEEP: o->sweep = optarg; break;
        case OPT_ISLANDS: o->islands = 1; break;
        case OPT_MIGRATE_EVERY:
            st = parse_long("--migrate-every", optarg, 1, 1000000000L, &v, err);
            o->migrate_every = v;
            migrate_given = 1;
            break;
        case OPT_NO_SIMPLIFY: o->no_simplify = 1; break;
        case OPT_SIMPLIFY: o->simplify = 1; break;
        case OPT_NO_CANONICAL: o->no_canonical = 1; break;
        case OPT_SIMPLIFY_WINDOW:
            st = parse_long("--simplify-window", optarg, 1, 64, &v, err);
            o->simplify_window = v;
            break;
        case OPT_SIMPLIFY_BUDGET:
            st = parse_long("--simplify-budget", optarg, 0, 1000000000000L, &v, err);
            o->simplify_budget = v;
            break;
        case OPT_MODULES:
            if (o->n_libraries == AM_CLI_MAX_LIBRARIES)
                return am_fail(err, AM_ERR_INPUT, "too many --modules options (at most %d)",
                               AM_CLI_MAX_LIBRARIES);
            o->libraries[o->n_libraries++] = optarg;
            break;
        case ':':
            return am_fail(err, AM_ERR_INPUT, "option '%s' needs a value (see --help)",
                           argv[optind - 1]);
        default:
            return am_fail(err, AM_ERR_INPUT, "unknown option '%s' (see --help)",
                           argv[optind - 1]);
        }
        if (st != AM_OK)
            return st;
    }
    if (optind < argc)
        return am_fail(err, AM_ERR_INPUT, "unexpected argument '%s' (see --help)", argv[optind]);
    if (o->sweep) {
        if (!o->out)
            return am_fail(err, AM_ERR_INPUT, "--sweep FILE needs --out DIR, the results folder");
        if (o->task || o->robot || o->replay || o->resume || o->checkpoint || o->report ||
            o->learn || o->planner || o->seed >= 0 || o->n_params || o->n_libraries ||
            o->time_limit > 0 || o->progress_csv || o->list_modules)
            return am_fail(err, AM_ERR_INPUT,
                           "--sweep takes its tasks, planners, seeds and parameters from the "
                           "sweep file; only --out, --jobs, --quiet and the LCM options go with it");
    }
    if (migrate_given && !o->islands)
        return am_fail(err, AM_ERR_INPUT, "--migrate-every needs --islands");
    if (o->islands && (o->sweep || o->replay || o->checkpoint || o->resume || o->learn ||
                       o->report || o->list_modules))
        return am_fail(err, AM_ERR_INPUT,
                       "--islands goes with a search only (not --sweep, --replay, --checkpoint, "
                       "--resume, --learn, --report or --list-modules)");
    if (o->dynamic && !o->replay)
        return am_fail(err, AM_ERR_INPUT, "--dynamic needs --replay PLAN");
    if (every_given && !o->checkpoint)
        return am_fail(err, AM_ERR_INPUT, "--checkpoint-every needs --checkpoint FILE");
    if ((o->checkpoint || o->resume) && o->replay)
        return am_fail(err, AM_ERR_INPUT, "--checkpoint and --resume go with a search, not --replay");
    if (o->compare && !o->report)
        return am_fail(err, AM_ERR_INPUT, "--compare PLAN draws into a report: it needs --report DIR");
    if (o->simplify && !o->replay)
        return am_fail(err, AM_ERR_INPUT, "--simplify goes with --replay PLAN (a search simplifies by default)");
    if (o->simplify && o->no_simplify)
        return am_fail(err, AM_ERR_INPUT, "--simplify and --no-simplify contradict each other");
    if (o->learn && o->replay)
        return am_fail(err, AM_ERR_INPUT, "--learn learns from a search; it cannot go with --replay");
    return AM_OK;
}

am_status am_cli_split_param(const char *arg, char *buf, size_t size, const char **plugin,
                             const char **name, const char **value, am_error *err)
{
    if (strlen(arg) + 1 > size)
        return am_fail(err, AM_ERR_INPUT, "--param %s: too long", arg);
    memcpy(buf, arg, strlen(arg) + 1);
    char *eq = strchr(buf, '=');
    char *dot = eq ? memchr(buf, '.', (size_t)(eq - buf)) : NULL;
    if (!eq || !dot || dot == buf || dot + 1 == eq)
        return am_fail(err, AM_ERR_INPUT,
                       "--param %s: expected PLUGIN.NAME=VALUE, e.g. --param ga.seed=3", arg);
    *dot = '\0';
    *eq = '\0';
    *plugin = buf;
    *name = dot + 1;
    *value = eq + 1;
    return AM_OK;
}
