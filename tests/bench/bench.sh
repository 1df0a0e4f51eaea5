#!/bin/bash
# make bench: every speed figure of README "Performance" in one run, on one
# machine. Prints a Markdown table (stdout) and writes the same figures as
# JSON; keeps the plan files and logs it made. Timing only: it asserts
# nothing, and the figures say what this machine did while it ran (other
# work on the machine slows them down).
#
#   tests/bench/bench.sh BUILD OUT_DIR
#
# BUILD holds amplan and tests/bench/bench_*; OUT_DIR gets bench.json,
# bench.md and runs/: the bench programs' output and two sweeps (amplan
# --sweep; runs/bench/ and runs/bench_jobs2/ hold their plan files, progress
# CSVs, logs, tables and OMPL benchmark logs). Knobs (environment):
#   BENCH_SEEDS   GA seeds on the modified ladder (default 20: seeds 1..20)
#   BENCH_LIMIT   --time-limit of each GA run, s (default 60); a run stopped
#                 by it counts as not reaching the goal
#   BENCH_BASE_SEEDS  simplega seeds (default 3), BENCH_BASE_LIMIT their
#                 time limit, s (default 20)
set -u
BUILD=${1:?usage: bench.sh BUILD OUT_DIR}
OUT=${2:?usage: bench.sh BUILD OUT_DIR}
SEEDS=${BENCH_SEEDS:-20}
LIMIT=${BENCH_LIMIT:-60}
BASE_SEEDS=${BENCH_BASE_SEEDS:-3}
BASE_LIMIT=${BENCH_BASE_LIMIT:-20}
TASK=tasks/modified_ladder.yaml
AMPLAN=$BUILD/amplan
RUNS=$OUT/runs
mkdir -p "$RUNS" || exit 2
T0=$(date +%s)

# ---- helpers ----------------------------------------------------------------
# A figure of the sweep in folder $1: from summary.tsv (a task and
# configuration's statistics) or results.tsv (one run's), by column name.
summary() { # sweep-folder config column
    awk -F'\t' -v c="$2" -v k="$3" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        $2 == c { print $(col[k]) }' "$1/summary.tsv"
}
result() { # sweep-folder run-name column
    awk -F'\t' -v n="$2" -v k="$3" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        $1 == n { print $(col[k]) }' "$1/results.tsv"
}
fmt() { # number [digits]: "inf" reads "not reached"
    if [ "$1" = inf ] || [ "$1" = - ]; then echo "not reached"; else printf "%.${2:-2}f" "$1"; fi
}
# A sweep of this script's runs (tasks/README.md, "Sweep files") from the
# knobs above, one run at a time so that each has a core to itself, as the
# figures assume: the sweep file's planners: entries come on stdin.
sweep() { # name
    { echo "sweep: $1"; echo "robot: libra"; echo "tasks: [$TASK]"; cat; } >"$RUNS/$1_sweep.yaml"
    "$AMPLAN" --sweep "$RUNS/$1_sweep.yaml" --out "$RUNS/$1" --jobs 1 --no-lcm --quiet \
        >"$RUNS/$1.txt" 2>&1 || { cat "$RUNS/$1.txt" >&2; exit 3; }
}
STEM=$(basename "$TASK" .yaml)

# ---- 1, 2, 4a, 6: the bench programs ----------------------------------------------
echo "bench: module applications (bench_libra)" >&2
"$BUILD/tests/bench/bench_libra" $TASK "$RUNS/libra.json" >"$RUNS/libra.txt" || exit 3
echo "bench: plan evaluations (bench_search)" >&2
"$BUILD/tests/bench/bench_search" $TASK "$RUNS/search.json" >"$RUNS/search.txt" || exit 3

# ---- 3, 5: ga on seeds 1..SEEDS, bfs, the generic GA: one sweep, --jobs 1 -------
echo "bench: sweep: ga seeds 1..$SEEDS (--time-limit $LIMIT), bfs, simplega seeds 1..$BASE_SEEDS (--time-limit $BASE_LIMIT)" >&2
sweep bench <<SWEEP
jobs: 1
planners:
  - {name: ga, seeds: {from: 1, to: $SEEDS}, time_limit: $LIMIT}
  - {name: bfs, seeds: [1], time_limit: $LIMIT}
  - {name: simplega, seeds: {from: 1, to: $BASE_SEEDS}, time_limit: $BASE_LIMIT, params: {simplega.generations: 1000000000}}
SWEEP
S=$RUNS/bench
solved=$(summary "$S" ga reached)
t_med=$(summary "$S" ga goal_s_median) t_p90=$(summary "$S" ga goal_s_p90)
t_min=$(summary "$S" ga goal_s_min) t_max=$(summary "$S" ga goal_s_max)
g_med=$(summary "$S" ga goal_generation_median) g_p90=$(summary "$S" ga goal_generation_p90)
e_med=$(summary "$S" ga goal_evaluations_median) e_p90=$(summary "$S" ga goal_evaluations_p90)
w_med=$(summary "$S" ga wall_s_median) w_p90=$(summary "$S" ga wall_s_p90)
l_med=$(summary "$S" ga length_median) l_min=$(summary "$S" ga length_min)
l_max=$(summary "$S" ga length_max)
rss_max=$(summary "$S" ga peak_rss_kib_max)
rss1=$(result "$S" "$STEM-ga-s1" peak_rss_kib)

# ---- 4b: thread scaling of a whole run (seed 1) -----------------------------------
echo "bench: sweep: ga seed 1, --jobs 2" >&2
sweep bench_jobs2 <<SWEEP
jobs: 2
planners:
  - {name: ga, seeds: [1], time_limit: $LIMIT}
SWEEP
S2=$RUNS/bench_jobs2
f1=$S/runs/$STEM-ga-s1.plan.yaml f2=$S2/runs/$STEM-ga-s1.plan.yaml
rate() { awk -v e="$(result "$1" "$STEM-ga-s1" evaluations)" -v w="$(result "$1" "$STEM-ga-s1" wall_s)" \
    'BEGIN {printf "%.0f", (w > 0 ? e / w : 0)}'; }
r1=$(rate "$S") r2=$(rate "$S2")
scale=$(awk -v a="$r1" -v b="$r2" 'BEGIN {printf "%.2f", (a > 0 ? b / a : 0)}')
same=$(cmp -s <(grep -v '^run:' "$f1") <(grep -v '^run:' "$f2") && echo yes || echo no)
j1_1=$(sed -n 's/.*"evaluations_per_s_jobs1_no_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
j2_1=$(sed -n 's/.*"evaluations_per_s_jobs2_no_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
j1_r=$(sed -n 's/.*"evaluations_per_s_jobs1_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
j2_r=$(sed -n 's/.*"evaluations_per_s_jobs2_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
scale_eval=$(awk -v a="$j1_1" -v b="$j2_1" 'BEGIN {printf "%.2f", (a > 0 ? b / a : 0)}')

# ---- 5: the baselines' figures ---------------------------------------------------
bfs_rc=$([ "$(summary "$S" bfs reached)" = 1 ] && echo 0 || echo 1)
bfs_t=$(summary "$S" bfs wall_s_median)
bfs_len=$(fmt "$(summary "$S" bfs length_median)" 0)
sga_solved=$(summary "$S" simplega reached)
sga_t=$(summary "$S" simplega goal_s_median)
sga_len=$(summary "$S" simplega length_median)
sga_evals=$(summary "$S" simplega evaluations_median)
# The GA's time to a plan against the baseline's: at least BASE_LIMIT / t when
# the baseline reached nothing.
if [ "$sga_t" = inf ]; then
    speedup=">= $(awk -v a="$BASE_LIMIT" -v b="$t_med" 'BEGIN {printf "%.0f", (b > 0 ? a / b : 0)}')"
else
    speedup=$(awk -v a="$sga_t" -v b="$t_med" 'BEGIN {printf "%.1f", (b > 0 && b != "inf" ? a / b : 0)}')
fi

# ---- 6: dynamic replay of the seed-1 plan ------------------------------------------
echo "bench: dynamic replay (bench_dynamic)" >&2
"$BUILD/tests/bench/bench_dynamic" $TASK "$f1" "$RUNS/dynamic.json" >"$RUNS/dynamic.txt" || exit 3
T1=$(date +%s)

# ---- the table --------------------------------------------------------------------
jnum() { sed -n "s/.*\"$2\": {\"median\": \([^,]*\), \"min\": \([^,]*\), \"max\": \([^,]*\),.*/\1 \2 \3/p;s/.*\"$2\": \([0-9.e+-]*\),\{0,1\}$/\1/p" "$1" | head -1; }
read -r app app_lo app_hi < <(jnum "$RUNS/libra.json" applications_per_s)
read -r fapp fapp_lo fapp_hi < <(jnum "$RUNS/libra.json" feasible_applications_per_s)
read -r stat stat_lo stat_hi < <(jnum "$RUNS/libra.json" statics_solves_per_s)
read -r ovl ovl_lo ovl_hi < <(jnum "$RUNS/libra.json" overlap_queries_per_s)
read -r ratio ratio_lo ratio_hi < <(jnum "$RUNS/libra.json" feasible_cost_over_bare_work)
n_ovl=$(jnum "$RUNS/libra.json" overlaps_per_feasible_application)
n_stat=$(jnum "$RUNS/libra.json" statics_per_feasible_application)
read -r dyn dyn_lo dyn_hi < <(jnum "$RUNS/dynamic.json" simulated_s_per_wall_s)
yes_no() { awk "BEGIN {print ($1) ? \"yes\" : \"no\"}"; }
cpu=$(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1)
cores=$(nproc)
load=$(cut -d' ' -f1-3 /proc/loadavg)
{
echo "Measured $(date -u +%Y-%m-%d) on $cpu, $cores cores, $(sed -n 's/^PRETTY_NAME="\(.*\)"/\1/p' /etc/os-release);"
echo "load average at the end ($load); \`make bench\` took $((T1 - T0)) s. Task $TASK."
echo
echo "| # | figure | measured | target | met |"
echo "| --- | --- | --- | --- | --- |"
printf "| 1 | module applications, random modules ($(awk -v x="$(jnum "$RUNS/libra.json" random_feasible_share)" 'BEGIN {printf "%.0f", 100 * x}')%% feasible), one core | %.0f /s (%.0f..%.0f) | 1,000,000 /s | %s |\n" "$app" "$app_lo" "$app_hi" "$(yes_no "$app >= 1e6")"
printf "| 1 | feasible module applications (IK, interference, statics) | %.0f /s (%.0f..%.0f) | 1,000,000 /s | %s |\n" "$fapp" "$fapp_lo" "$fapp_hi" "$(yes_no "$fapp >= 1e6")"
printf "| 1 | bare statics solve / bare Box2D overlap query | %.0f /s / %.0f /s | | |\n" "$stat" "$ovl"
printf "| 1 | a feasible application: %.2f overlap queries + %.2f statics solves; its cost over theirs | %.2f x (%.2f..%.2f) | | |\n" "$n_ovl" "$n_stat" "$ratio" "$ratio_lo" "$ratio_hi"
printf "| 2 | evaluations of 60-module plans, one thread, without / with prefix reuse | %.0f /s / %.0f /s | | |\n" "$j1_1" "$j1_r"
printf "| 3 | modified ladder seeds 1..%s reaching the goal (--jobs 1, --time-limit %s s) | %s of %s | 20 of 20 | %s |\n" "$SEEDS" "$LIMIT" "$solved" "$SEEDS" "$(yes_no "$solved == $SEEDS && $SEEDS >= 20")"
printf "| 3 | time to the first plan reaching the goal, median / p90 (min..max) | %s s / %s s (%s..%s) | median < 0.3 s | %s |\n" "$(fmt "$t_med")" "$(fmt "$t_p90")" "$(fmt "$t_min")" "$(fmt "$t_max")" "$(yes_no "\"$t_med\" != \"inf\" && $t_med < 0.3")"
printf "| 3 | generations / evaluations to it, median (p90) | %s (%s) / %s (%s) | | |\n" "$(fmt "$g_med" 0)" "$(fmt "$g_p90" 0)" "$(fmt "$e_med" 0)" "$(fmt "$e_p90" 0)"
printf "| 3 | whole run (patience, polish, simplifier), median / p90; plan length median (min..max) | %s s / %s s; %s (%s..%s) | median < 1 s | %s |\n" "$(fmt "$w_med")" "$(fmt "$w_p90")" "$(fmt "$l_med" 0)" "$(fmt "$l_min" 0)" "$(fmt "$l_max" 0)" "$(yes_no "$w_med < 1")"
printf "| 3 | peak memory, default run (seed 1) / largest of the seeds | %.1f MiB / %.1f MiB | < 64 MiB | %s |\n" "$(awk -v k="$rss1" 'BEGIN {print k / 1024}')" "$(awk -v k="$rss_max" 'BEGIN {print k / 1024}')" "$(yes_no "$rss1 < 65536")"
printf "| 4 | evaluator, 60-module plans, --jobs 2 over --jobs 1 (no reuse) | %s x (%.0f /s vs %.0f /s) | 1.8 x | %s |\n" "$scale_eval" "$j2_1" "$j1_1" "$(yes_no "$scale_eval >= 1.8")"
printf "| 4 | evaluator with prefix reuse, --jobs 1 / --jobs 2 | %.0f /s / %.0f /s | | |\n" "$j1_r" "$j2_r"
printf "| 4 | whole GA run, seed 1, evaluations/s --jobs 2 over --jobs 1 (plan files identical: %s) | %s x (%s /s vs %s /s) | 1.8 x | %s |\n" "$same" "$scale" "$r2" "$r1" "$(yes_no "$scale >= 1.8")"
printf "| 5 | planner_ga: median time to a plan; plan length median | %s s; %s | | |\n" "$(fmt "$t_med")" "$(fmt "$l_med" 0)"
printf "| 5 | planner_bfs (complete search): time to its plan; length (the shortest) | %s s; %s%s | | |\n" "$(fmt "$bfs_t")" "$bfs_len" "$([ "$bfs_rc" = 0 ] || echo ', not reached')"
printf "| 5 | generic GA (simplega), seeds 1..%s, --time-limit %s s: reached; time; best length; evaluations (median) | %s of %s; %s; %s; %s | | |\n" "$BASE_SEEDS" "$BASE_LIMIT" "$sga_solved" "$BASE_SEEDS" "$( [ "$sga_t" = inf ] && echo "not reached in $BASE_LIMIT s" || echo "$(fmt "$sga_t") s")" "$(fmt "$sga_len" 0)" "$(fmt "$sga_evals" 0)"
printf "| 5 | planner_ga faster to a plan than the generic GA | %s x | 5 x | %s |\n" "$speedup" "$(yes_no "\"${speedup#>= }\" + 0 >= 5")"
printf "| 6 | dynamic replay (seed-1 plan) | %.0f simulated s per wall s (%.0f..%.0f) | | |\n" "$dyn" "$dyn_lo" "$dyn_hi"
} >"$OUT/bench.md"
cat "$OUT/bench.md"

# ---- the JSON ---------------------------------------------------------------------
q() { [ "$1" = inf ] || [ -z "$1" ] && echo null || echo "$1"; }
{
    printf '{\n"machine": {"cpu": "%s", "cores": %s, "load_average_end": "%s", "date": "%s", "bench_s": %s},\n' \
        "$cpu" "$cores" "$load" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$((T1 - T0))"
    printf '"task": "%s",\n' "$TASK"
    printf '"module_applications": '; cat "$RUNS/libra.json"; echo ','
    printf '"plan_evaluations": '; cat "$RUNS/search.json"; echo ','
    printf '"ga_modified_ladder": {"seeds": %s, "time_limit_s": %s, "jobs": 1, "reached": %s,\n' "$SEEDS" "$LIMIT" "$solved"
    printf '  "time_to_goal_s": {"median": %s, "p90": %s, "min": %s, "max": %s},\n' "$(q "$t_med")" "$(q "$t_p90")" "$(q "$t_min")" "$(q "$t_max")"
    printf '  "generations_to_goal": {"median": %s, "p90": %s},\n' "$(q "$g_med")" "$(q "$g_p90")"
    printf '  "evaluations_to_goal": {"median": %s, "p90": %s},\n' "$(q "$e_med")" "$(q "$e_p90")"
    printf '  "run_wall_s": {"median": %s, "p90": %s}, "plan_length_median": %s,\n' "$(q "$w_med")" "$(q "$w_p90")" "$(q "$l_med")"
    printf '  "peak_rss_kib_seed1": %s, "peak_rss_kib_max": %s,\n' "$(q "$rss1")" "$(q "$rss_max")"
    printf '  "per_seed": ['
    awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $(c["config"]) == "ga" {
        r = $(c["reached"]); printf "%s\n    {\"seed\": %s, \"reached\": %s, \"goal_wall_s\": %s, \"goal_generation\": %s, \"goal_evaluations\": %s, \"wall_s\": %s, \"length\": %s, \"peak_rss_kib\": %s, \"evaluations\": %s}", (n++ ? "," : ""), $(c["seed"]), (r ? "true" : "false"), (r ? $(c["goal_wall_s"]) : "null"), (r ? $(c["goal_generation"]) : "null"), (r ? $(c["goal_evaluations"]) : "null"), $(c["wall_s"]), $(c["length"]), $(c["peak_rss_kib"]), $(c["evaluations"])}' "$S/results.tsv"
    printf '\n  ]},\n'
    printf '"thread_scaling": {"ga_seed1_evaluations_per_s_jobs1": %s, "ga_seed1_evaluations_per_s_jobs2": %s, "ga_ratio": %s, "plan_files_identical": %s, "evaluator_ratio_no_reuse": %s},\n' \
        "$r1" "$r2" "$scale" "$([ "$same" = yes ] && echo true || echo false)" "$scale_eval"
    printf '"baselines": {"bfs": {"reached": %s, "wall_s": %s, "length": %s},\n' "$([ "$bfs_rc" = 0 ] && echo true || echo false)" "$(q "$bfs_t")" "$(q "$bfs_len")"
    printf '  "simplega": {"seeds": %s, "time_limit_s": %s, "reached": %s, "time_to_goal_s_median": %s, "best_length_median": %s, "evaluations_median": %s},\n' \
        "$BASE_SEEDS" "$BASE_LIMIT" "$sga_solved" "$(q "$sga_t")" "$(q "$sga_len")" "$(q "$sga_evals")"
    printf '  "ga_speedup_over_simplega": "%s"},\n' "$speedup"
    printf '"dynamic_replay": '; cat "$RUNS/dynamic.json"
    echo '}'
} >"$OUT/bench.json"
echo "bench: wrote $OUT/bench.json and $OUT/bench.md ($((T1 - T0)) s)" >&2
