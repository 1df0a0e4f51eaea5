#!/bin/bash
# make bench, the planner comparison: ga, bfs, astar and simplega on the
# ladder, the modified ladder, the H task and the ladders made 2, 4 and 8
# times taller, one core each (--jobs 1), plus astar's least-peak objective
# on the modified ladder and the H task. Prints a Markdown table (stdout) and
# writes it to OUT_DIR/planners.md, the rows as tab-separated values to
# OUT_DIR/planners.tsv, plan files and logs to OUT_DIR/planners/. Timing
# only: it asserts nothing; the figures say what this machine did while it
# ran, so the table's header gives the load average.
#
#   tests/bench/planners.sh BUILD OUT_DIR
#
# Columns: reached (the plan reaches the goal), first (s to the first plan
# reaching the goal: the plan file's run: goal_wall_s), best (s to the plan
# written: for astar the time of its last "plan of" line, for the GA the whole
# run, which polishes to its end, for bfs the first), length, peak (the plan's
# peak joint torque, as printed), memory (run: peak_rss_kib), and the
# planner's last line. Knobs (environment):
#   PLANNERS_LIMIT     --time-limit of each run, s (default 30)
#   PLANNERS_BASE_LIMIT  simplega's, s (default 10)
#   PLANNERS_TASKS     the tasks (default: all seven below)
set -u
BUILD=${1:?usage: planners.sh BUILD OUT_DIR}
OUT=${2:?usage: planners.sh BUILD OUT_DIR}
LIMIT=${PLANNERS_LIMIT:-30}
BASE_LIMIT=${PLANNERS_BASE_LIMIT:-10}
TASKS=${PLANNERS_TASKS:-"ladder modified_ladder h_task ladder_k2 ladder_k4 ladder_k8"}
AMPLAN=$BUILD/amplan
RUNS=$OUT/planners
mkdir -p "$RUNS" || exit 2

field() { # file key: the value of key on the plan file's run: or result: line
    sed -n "s/^\(run\|result\): {.*[{ ]$2: \([^,}]*\).*/\2/p" "$1" | head -1
}

# One run: its plan file, its stderr with each line's time (bash's
# EPOCHREALTIME) and stdout; then one table row.
row() { # planner task label limit args...
    local planner=$1 task=$2 label=$3 limit=$4
    shift 4
    local name=$task.$label
    local plan=$RUNS/$name.plan.yaml err=$RUNS/$name.err out=$RUNS/$name.out
    local t0=$EPOCHREALTIME
    "$AMPLAN" -r libra -t "tasks/$task.yaml" --planner "$planner" --jobs 1 --no-lcm \
        --time-limit "$limit" --out "$plan" "$@" 2>&1 >"$out" |
        while IFS= read -r line; do printf '%s %s\n' "$EPOCHREALTIME" "$line"; done >"$err"
    local reached=no first=- best=- length=- peak=- mem=- last
    if grep -q '^plan reaches the goal' "$out"; then
        reached=yes
        first=$(printf '%.2f' "$(field "$plan" goal_wall_s)")
        case $planner in
        astar)
            local tb
            tb=$(grep ' amplan: astar: plan of ' "$err" | tail -1 | cut -d' ' -f1)
            best=$(awk -v a="$t0" -v b="$tb" 'BEGIN { printf "%.2f", b - a }')
            ;;
        bfs) best=$first ;;
        *) best=$(printf '%.2f' "$(field "$plan" wall_s)") ;;
        esac
    fi
    length=$(sed -n 's/^plan \(reaches\|does not reach\) the goal: \([0-9]*\) module.*/\2/p' "$out" |
        head -1)
    peak=$(sed -n 's/^peak joint torque: \([0-9.]* [^ ]*\) .*/\1/p' "$out" | head -1)
    mem=$(awk -v k="$(field "$plan" peak_rss_kib)" 'BEGIN { if (k != "") printf "%.1f MiB", k / 1024 }')
    last=$(sed -n 's/^planner: //p' "$out" | head -1 | cut -c1-160)
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$task" "$label" "$reached" \
        "$first" "$best" "${length:--}" "${peak:--}" "${mem:--}" "${last:--}"
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$task" "$label" "$reached" "$first" "$best" \
        "${length:--}" "${peak:--}" "${mem:--}" >>"$OUT/planners.tsv"
}

{
    echo "Planner comparison, $(date -u +%F), $(nproc) cores, one core a run (--jobs 1), --time-limit $LIMIT s (simplega $BASE_LIMIT s); load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
    echo
    echo "| task | planner | reached | first (s) | best (s) | length | peak | memory | planner's line |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    : >"$OUT/planners.tsv"
    for task in $TASKS; do
        echo "planners: $task" >&2
        bfs_states=()
        [ "$task" = h_task ] && bfs_states=(--param bfs.max_states=3000000)
        row ga "$task" ga "$LIMIT"
        row bfs "$task" bfs "$LIMIT" "${bfs_states[@]}"
        row astar "$task" astar "$LIMIT"
        case $task in
        modified_ladder | h_task) row astar "$task" "astar peak" "$LIMIT" --param astar.objective=peak ;;
        esac
        row simplega "$task" simplega "$BASE_LIMIT"
    done
    echo
    echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$OUT/planners.md"
