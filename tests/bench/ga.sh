#!/bin/bash
# make bench, the GA's targets of issue 17 that bench.sh does not measure:
# the H task with sub-goals on seeds 1..10, the ladders 4 and 8 times taller
# on seeds 1..3, and a whole default run (modified ladder) on --jobs 1 against
# --jobs 2. Prints a Markdown table (stdout) and writes it to OUT_DIR/ga.md;
# plan files and logs go to OUT_DIR/ga/. Timing only: it asserts nothing;
# the header and the end give the load average.
#
#   tests/bench/ga.sh BUILD OUT_DIR
#
# Knobs (environment):
#   GA_H_SEEDS      H task seeds (default 10)
#   GA_TALL_SEEDS   seeds of ladder_k4 and ladder_k8 (default 3)
#   GA_JOBS_SEEDS   modified-ladder seeds run at --jobs 1 and 2 (default 5)
#   GA_LIMIT        --time-limit of each run, s (default 120)
set -u
BUILD=${1:?usage: ga.sh BUILD OUT_DIR}
OUT=${2:?usage: ga.sh BUILD OUT_DIR}
H_SEEDS=${GA_H_SEEDS:-10}
TALL_SEEDS=${GA_TALL_SEEDS:-3}
JOBS_SEEDS=${GA_JOBS_SEEDS:-5}
LIMIT=${GA_LIMIT:-120}
AMPLAN=$BUILD/amplan
RUNS=$OUT/ga
mkdir -p "$RUNS" || exit 2

field() { # plan-file key: the value of key on its run: or result: line
    sed -n "s/^\(run\|result\): {.*[{ ]$2: \([^,}]*\).*/\2/p" "$1" | head -1
}
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
max() { sort -g | tail -1; }

# One GA run: plan file NAME.plan.yaml, stdout NAME.out, and NAME.time with
# "wall user system" seconds (GNU time) for the whole process.
run() { # name task jobs seed
    local name=$1 task=$2 jobs=$3 seed=$4
    /usr/bin/time -f "%e %U %S" -o "$RUNS/$name.time" \
        "$AMPLAN" -r libra -t "tasks/$task.yaml" --seed "$seed" --jobs "$jobs" --no-lcm --quiet \
        --time-limit "$LIMIT" --out "$RUNS/$name.plan.yaml" >"$RUNS/$name.out" 2>&1
}
reached() { grep -q '^plan reaches the goal' "$RUNS/$1.out"; }

load0=$(cut -d' ' -f1-3 /proc/loadavg)

# ---- the H task, seeds 1..H_SEEDS ---------------------------------------------------
echo "ga: H task, seeds 1..$H_SEEDS" >&2
h_ok=0 h_walls="" h_peaks="" h_lens=""
for s in $(seq 1 "$H_SEEDS"); do
    run "h_task-s$s" h_task 1 "$s"
    w=$(field "$RUNS/h_task-s$s.plan.yaml" wall_s)
    h_walls="$h_walls $w"
    if reached "h_task-s$s"; then
        h_ok=$((h_ok + 1))
        h_peaks="$h_peaks $(sed -n 's/^peak joint torque: \([0-9.]*\) oz-in.*/\1/p' "$RUNS/h_task-s$s.out")"
        h_lens="$h_lens $(field "$RUNS/h_task-s$s.plan.yaml" length)"
    fi
done
h_wall_med=$(echo $h_walls | tr ' ' '\n' | median)
h_peak_max=$(echo $h_peaks | tr ' ' '\n' | max)
h_peak_rng="$(echo $h_peaks | tr ' ' '\n' | sort -g | head -1)..$h_peak_max"
h_len_rng="$(echo $h_lens | tr ' ' '\n' | sort -g | head -1)..$(echo $h_lens | tr ' ' '\n' | max)"

# ---- the tall ladders ---------------------------------------------------------------
tall_rows=""
for k in 4 8; do
    echo "ga: ladder_k$k, seeds 1..$TALL_SEEDS" >&2
    ok=0 rss="" walls="" lens=""
    for s in $(seq 1 "$TALL_SEEDS"); do
        run "ladder_k$k-s$s" "ladder_k$k" 1 "$s"
        rss="$rss $(field "$RUNS/ladder_k$k-s$s.plan.yaml" peak_rss_kib)"
        walls="$walls $(field "$RUNS/ladder_k$k-s$s.plan.yaml" wall_s)"
        if reached "ladder_k$k-s$s"; then
            ok=$((ok + 1))
            lens="$lens $(field "$RUNS/ladder_k$k-s$s.plan.yaml" length)"
        fi
    done
    mib=$(echo $rss | tr ' ' '\n' | max | awk '{ printf "%.1f", $1 / 1024 }')
    tall_rows="$tall_rows$(printf '| ladder %s times taller, seeds 1..%s: reached; lengths; wall median; peak memory (largest) | %s of %s; %s; %s s; %s MiB | all; < 64 MiB | %s |' \
        "$k" "$TALL_SEEDS" "$ok" "$TALL_SEEDS" "$(echo $lens | tr ' ' ',')" \
        "$(echo $walls | tr ' ' '\n' | median | xargs printf '%.2f')" "$mib" \
        "$(awk -v o="$ok" -v n="$TALL_SEEDS" -v m="$mib" 'BEGIN { print (o == n && m < 64) ? "yes" : "no" }')")
"
done

# ---- --jobs 1 against --jobs 2, whole default runs ---------------------------------
echo "ga: modified ladder, seeds 1..$JOBS_SEEDS, --jobs 1 and 2" >&2
w1="" w2="" c1="" c2="" same=yes
for s in $(seq 1 "$JOBS_SEEDS"); do
    for j in 1 2; do
        run "modified_ladder-j$j-s$s" modified_ladder "$j" "$s"
    done
    read -r a u1 y1 <"$RUNS/modified_ladder-j1-s$s.time"
    read -r b u2 y2 <"$RUNS/modified_ladder-j2-s$s.time"
    w1="$w1 $a" w2="$w2 $b"
    c1="$c1 $(awk -v u="$u1" -v y="$y1" 'BEGIN { print u + y }')"
    c2="$c2 $(awk -v u="$u2" -v y="$y2" 'BEGIN { print u + y }')"
    cmp -s <(grep -v '^run:' "$RUNS/modified_ladder-j1-s$s.plan.yaml") \
        <(grep -v '^run:' "$RUNS/modified_ladder-j2-s$s.plan.yaml") || same=no
done
w1m=$(echo $w1 | tr ' ' '\n' | median) w2m=$(echo $w2 | tr ' ' '\n' | median)
c1m=$(echo $c1 | tr ' ' '\n' | median) c2m=$(echo $c2 | tr ' ' '\n' | median)
ratio=$(awk -v a="$w1m" -v b="$w2m" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')

{
    echo "GA targets (issue 17), $(date -u +%F), $(nproc) cores, --time-limit $LIMIT s; load average at the start: $load0"
    echo
    echo "| figure | measured | target | met |"
    echo "| --- | --- | --- | --- |"
    printf '| H task with sub-goals, seeds 1..%s (--jobs 1): B reached within 1500 oz-in | %s of %s | >= 8 of 10 | %s |\n' \
        "$H_SEEDS" "$h_ok" "$H_SEEDS" "$([ "$h_ok" -ge 8 ] && echo yes || echo no)"
    printf '| H task: wall median (all seeds); peaks of the plans reaching B; their lengths | %.2f s; %s oz-in; %s | median < 30 s | %s |\n' \
        "$h_wall_med" "$h_peak_rng" "$h_len_rng" "$(awk -v m="$h_wall_med" 'BEGIN { print (m < 30) ? "yes" : "no" }')"
    printf '%s' "$tall_rows"
    printf '| modified ladder seeds 1..%s, whole run: wall median --jobs 1 / --jobs 2 (ratio); CPU median (user+sys) | %.2f s / %.2f s (%s x); %.2f s / %.2f s | 1.8 x | %s |\n' \
        "$JOBS_SEEDS" "$w1m" "$w2m" "$ratio" "$c1m" "$c2m" "$(awk -v r="$ratio" 'BEGIN { print (r >= 1.8) ? "yes" : "no" }')"
    printf '| plan files of --jobs 1 and --jobs 2 identical outside run: | %s | yes | %s |\n' "$same" "$same"
    echo
    echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$OUT/ga.md"
