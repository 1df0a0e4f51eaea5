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
# bench.md and runs/ (plan files, progress CSVs, logs). Knobs (environment):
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
# The value of key in the plan file's `result:` or `run:` line.
field() { # file line key
    sed -n "s/^$2: {.*[{ ]$3: \([^,}]*\).*/\1/p" "$1" | head -1
}
# Median, 90th percentile (nearest rank), min, max of the numbers on stdin;
# "inf" sorts last and stands for a run that did not reach the goal.
stats() {
    sort -g | awk '{v[NR] = $1} END {
        if (NR == 0) { print "- - - -"; exit }
        m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] == "inf" || v[NR / 2 + 1] == "inf") ? "inf" : (v[NR / 2] + v[NR / 2 + 1]) / 2
        k = int(0.9 * NR + 0.999999); if (k < 1) k = 1
        print m, v[k], v[1], v[NR] }'
}
fmt() { # number [digits]: "inf" reads "not reached"
    if [ "$1" = inf ] || [ "$1" = - ]; then echo "not reached"; else printf "%.${2:-2}f" "$1"; fi
}
run_amplan() { # name args...: one run, its plan file runs/name.plan.yaml, log runs/name.log
    local name=$1
    shift
    "$AMPLAN" -r libra -t $TASK --no-lcm --quiet --out "$RUNS/$name.plan.yaml" "$@" \
        >"$RUNS/$name.log" 2>&1
}

# ---- 1, 2, 4a, 6: the bench programs ----------------------------------------------
echo "bench: module applications (bench_libra)" >&2
"$BUILD/tests/bench/bench_libra" $TASK "$RUNS/libra.json" >"$RUNS/libra.txt" || exit 3
echo "bench: plan evaluations (bench_search)" >&2
"$BUILD/tests/bench/bench_search" $TASK "$RUNS/search.json" >"$RUNS/search.txt" || exit 3

# ---- 3: the GA on the modified ladder, seeds 1..SEEDS, one core -------------------
echo "bench: planner ga, seeds 1..$SEEDS, --jobs 1, --time-limit $LIMIT" >&2
: >"$RUNS/ga_seeds.tsv"
for s in $(seq 1 "$SEEDS"); do
    run_amplan "ga_seed$s" --seed "$s" --jobs 1 --time-limit "$LIMIT" \
        --progress-csv "$RUNS/ga_seed$s.csv"
    rc=$?
    f=$RUNS/ga_seed$s.plan.yaml
    reached=$([ $rc = 0 ] && echo 1 || echo 0)
    if [ $reached = 1 ]; then
        gt=$(field "$f" run goal_wall_s)
        gg=$(field "$f" result goal_generation)
        ge=$(field "$f" result goal_evaluations)
    else
        gt=inf gg=inf ge=inf
    fi
    printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n" "$s" "$reached" "$gt" "$gg" "$ge" \
        "$(field "$f" run wall_s)" "$(field "$f" result length)" \
        "$(field "$f" run peak_rss_kib)" "$(field "$f" result evaluations)" >>"$RUNS/ga_seeds.tsv"
done
col() { cut -f"$1" "$RUNS/ga_seeds.tsv"; }
solved=$(col 2 | awk '{n += $1} END {print n + 0}')
read -r t_med t_p90 t_min t_max < <(col 3 | stats)
read -r g_med g_p90 _ _ < <(col 4 | stats)
read -r e_med e_p90 _ _ < <(col 5 | stats)
read -r w_med w_p90 _ _ < <(col 6 | stats)
read -r l_med _ l_min l_max < <(col 7 | stats)
read -r _ _ _ rss_max < <(col 8 | stats)
rss1=$(awk -F'\t' '$1 == 1 {print $8}' "$RUNS/ga_seeds.tsv")

# ---- 4b: thread scaling of a whole run (seed 1) -----------------------------------
echo "bench: planner ga, seed 1, --jobs 2" >&2
run_amplan ga_seed1_jobs2 --seed 1 --jobs 2 --time-limit "$LIMIT"
f1=$RUNS/ga_seed1.plan.yaml f2=$RUNS/ga_seed1_jobs2.plan.yaml
rate() { awk -v e="$(field "$1" result evaluations)" -v w="$(field "$1" run wall_s)" \
    'BEGIN {printf "%.0f", (w > 0 ? e / w : 0)}'; }
r1=$(rate "$f1") r2=$(rate "$f2")
scale=$(awk -v a="$r1" -v b="$r2" 'BEGIN {printf "%.2f", (a > 0 ? b / a : 0)}')
same=$(cmp -s <(grep -v '^run:' "$f1") <(grep -v '^run:' "$f2") && echo yes || echo no)
j1_1=$(sed -n 's/.*"evaluations_per_s_jobs1_no_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
j2_1=$(sed -n 's/.*"evaluations_per_s_jobs2_no_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
j1_r=$(sed -n 's/.*"evaluations_per_s_jobs1_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
j2_r=$(sed -n 's/.*"evaluations_per_s_jobs2_reuse": {"median": \([^,]*\).*/\1/p' "$RUNS/search.json")
scale_eval=$(awk -v a="$j1_1" -v b="$j2_1" 'BEGIN {printf "%.2f", (a > 0 ? b / a : 0)}')

# ---- 5: baselines on the same task ---------------------------------------------
echo "bench: planner bfs" >&2
run_amplan bfs --planner bfs --jobs 1 --time-limit "$LIMIT"
bfs_rc=$?
fb=$RUNS/bfs.plan.yaml
bfs_t=$(field "$fb" run wall_s) bfs_len=$(field "$fb" result length)
echo "bench: planner simplega, seeds 1..$BASE_SEEDS, --time-limit $BASE_LIMIT" >&2
: >"$RUNS/simplega.tsv"
for s in $(seq 1 "$BASE_SEEDS"); do
    run_amplan "simplega_seed$s" --planner simplega --seed "$s" --jobs 1 \
        --time-limit "$BASE_LIMIT" --param simplega.generations=1000000000
    rc=$?
    f=$RUNS/simplega_seed$s.plan.yaml
    if [ $rc = 0 ]; then gt=$(field "$f" run goal_wall_s); else gt=inf; fi
    printf "%s\t%s\t%s\t%s\t%s\t%s\n" "$s" "$([ $rc = 0 ] && echo 1 || echo 0)" "$gt" \
        "$(field "$f" result length)" "$(field "$f" result evaluations)" \
        "$(field "$f" result generations)" >>"$RUNS/simplega.tsv"
done
sga_solved=$(cut -f2 "$RUNS/simplega.tsv" | awk '{n += $1} END {print n + 0}')
read -r sga_t _ _ _ < <(cut -f3 "$RUNS/simplega.tsv" | stats)
read -r sga_len _ _ _ < <(cut -f4 "$RUNS/simplega.tsv" | stats)
read -r sga_evals _ _ _ < <(cut -f5 "$RUNS/simplega.tsv" | stats)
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
printf "| 3 | time to the first plan reaching the goal, median / p90 (min..max) | %s s / %s s (%s..%s) | median < 1 s | %s |\n" "$(fmt "$t_med")" "$(fmt "$t_p90")" "$(fmt "$t_min")" "$(fmt "$t_max")" "$(yes_no "\"$t_med\" != \"inf\" && $t_med < 1")"
printf "| 3 | generations / evaluations to it, median (p90) | %s (%s) / %s (%s) | | |\n" "$(fmt "$g_med" 0)" "$(fmt "$g_p90" 0)" "$(fmt "$e_med" 0)" "$(fmt "$e_p90" 0)"
printf "| 3 | whole run (patience, polish), median / p90; plan length median (min..max) | %s s / %s s; %s (%s..%s) | | |\n" "$(fmt "$w_med")" "$(fmt "$w_p90")" "$(fmt "$l_med" 0)" "$(fmt "$l_min" 0)" "$(fmt "$l_max" 0)"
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
    awk -F'\t' '{printf "%s\n    {\"seed\": %s, \"reached\": %s, \"goal_wall_s\": %s, \"goal_generation\": %s, \"goal_evaluations\": %s, \"wall_s\": %s, \"length\": %s, \"peak_rss_kib\": %s, \"evaluations\": %s}", (NR > 1 ? "," : ""), $1, ($2 ? "true" : "false"), ($3 == "inf" ? "null" : $3), ($4 == "inf" ? "null" : $4), ($5 == "inf" ? "null" : $5), $6, $7, $8, $9}' "$RUNS/ga_seeds.tsv"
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
