#!/bin/sh
# make paper: the paper's section 3 findings as experiments (issue: the paper's
# tasks and findings). Runs each one with fixed seeds, writes plan files, CSVs
# and logs under OUT (default results/), and prints the table
#   finding | paper | amplan | holds
# Usage: tests/paper/paper.sh [AMPLAN] [OUT]. Deterministic apart from times.
set -eu
amplan=${1:-build/amplan}
out=${2:-results}
mkdir -p "$out"
# Runs broadcast nowhere: these are experiments, not monitored runs.
run() { "$amplan" --no-lcm --quiet --jobs 1 "$@" 2>&1; }
# result FILE KEY: a field of a plan file's result line.
result() { grep '^result:' "$1" | sed -n "s/.*[{ ]$2: \([^,}]*\).*/\1/p"; }
ozin() { awk -v t="$1" 'BEGIN { printf "%.0f", t * 141.6119 }'; }
rows=""
add() { rows="$rows| $1 | $2 | $3 | $4 |
"; }

# 1. The ladder's nominal periodic gait.
run -t tasks/ladder.yaml --seed 1 --out "$out/ladder.plan.yaml" \
    --learn "$out/ladder.macros.yaml" > "$out/ladder.txt" || true
run -t tasks/ladder.yaml --planner bfs --out "$out/ladder_bfs.plan.yaml" \
    --learn "$out/ladder_bfs.macros.yaml" > "$out/ladder_bfs.txt" || true
l1=$(result "$out/ladder.plan.yaml" length)
r1=$(result "$out/ladder.plan.yaml" reached)
lb=$(result "$out/ladder_bfs.plan.yaml" length)
m1=$(grep -c '^  - id:' "$out/ladder.macros.yaml" || true)
top=$(sed -n 's/^    modules: \[\(.*\)\]/\1/p' "$out/ladder.macros.yaml" | head -n 1 | tr -d '"')
topb=$(sed -n 's/^    modules: \[\(.*\)\]/\1/p' "$out/ladder_bfs.macros.yaml" | head -n 1 | tr -d '"')
raw1=$(grep '^simplify:' "$out/ladder.plan.yaml" | sed -n 's/.*[{ ]from: \([^,}]*\).*/\1/p')
# A regrasp cycle: a learned sequence with a release (N00) and a grab (N9x or NXX).
cyc=$(sed -n 's/^    modules: \[\(.*\)\]/\1/p' "$out/ladder.macros.yaml" | tr -d '"' |
      grep -E '(^|, )[123]00(,|$)' | grep -E '(^|, )[123](9[1-39]|0[1-9]|[1-8][0-9]|90)(,|$)' | head -n 1 || true)
h1=partly
[ "$r1" = true ] || h1=no
if [ -n "$cyc" ]; then
    what="a regrasp cycle is among them: [$cyc]"
    [ "$r1" = true ] && h1=yes
else
    what="none holds both a release and a grab: they are runs of body moves, not a leg cycle"
fi
add "1 ladder: a nominal periodic gait" "a gait (Figure 6)" \
    "GA seed 1 reaches the goal: $r1, $l1 modules after the simplifier ($raw1 before; shortest: $lb, bfs); $m1 repeated sequences learned, the one covering most of the plan [$top], of the shortest plan [$topb]; $what" "$h1"

# 2. Modified ladder without 005/006: no plan.
run -t tasks/modified_ladder_norot.yaml --planner bfs --out "$out/modified_norot_bfs.plan.yaml" \
    > "$out/modified_norot_bfs.txt" || true
run -t tasks/modified_ladder_norot.yaml --seed 1 --out "$out/modified_norot_ga.plan.yaml" \
    > "$out/modified_norot_ga.txt" || true
proof=$(sed -n 's/^planner: \(no plan: .*\)/\1/p' "$out/modified_norot_bfs.txt")
r2=$(result "$out/modified_norot_ga.plan.yaml" reached)
h2=no
case "$proof" in "no plan: "*" states explored, none reaches the goal") [ "$r2" = false ] && h2=yes ;; esac
add "2 modified ladder, no 005/006: no plan" "no plan found" \
    "bfs: $proof; GA seed 1 (2000 generations): reached $r2. Trivially: the plain ladder needs 005/006 too (tasks/README.md)" "$h2"

# 3. Modified ladder with 005/006: a plan (the paper's has 60 steps).
run -t tasks/modified_ladder.yaml --seed 1 --out "$out/modified_ladder.plan.yaml" \
    --progress-csv "$out/modified_ladder.fitness.csv" > "$out/modified_ladder.txt" || true
run -t tasks/modified_ladder.yaml --planner bfs --out "$out/modified_ladder_bfs.plan.yaml" \
    > "$out/modified_ladder_bfs.txt" || true
f=$out/modified_ladder.plan.yaml
r3=$(result "$f" reached)
l3=$(result "$f" length)
g3=$(result "$f" generations)
e3=$(result "$f" evaluations)
p3=$(result "$f" peak_torque)
w3=$(sed -n 's/.*[{ ]wall_s: \([^,}]*\).*/\1/p' "$f")
l3b=$(result "$out/modified_ladder_bfs.plan.yaml" length)
h3=no
[ "$r3" = true ] && h3=yes
raw3=$(grep '^simplify:' "$f" | sed -n 's/.*[{ ]from: \([^,}]*\).*/\1/p')
add "3 modified ladder with 005/006: a plan" "found, 60 steps (Table 2)" \
    "GA seed 1: reached $r3, $l3 modules after the simplifier ($raw3 before), $g3 generations, $e3 evaluations, $(printf '%.1f' "$w3") s, peak $(ozin "$p3") oz-in; shortest (bfs) $l3b" "$h3"

# 4. A 6-inch body step finds no plan; a finer one does.
first=""
steps=""
for st in 6 5 4 3 2 1; do
    t=$out/modified_ladder_step$st.yaml
    sed "s/^task: modified_ladder\$/task: modified_ladder_step$st/; s/^  body_step: 1\$/  body_step: $st/; s/^fitness: {name: weighted}\$/fitness: {name: weighted}\nfilters: [reach, support]/" \
        tasks/modified_ladder.yaml > "$t"
    run -t "$t" --planner bfs --param bfs.max_states=4000000 \
        --out "$out/modified_ladder_step$st.plan.yaml" > "$out/modified_ladder_step$st.txt" || true
    if [ "$(result "$out/modified_ladder_step$st.plan.yaml" reached)" = true ]; then
        steps="$steps $st in: plan ($(result "$out/modified_ladder_step$st.plan.yaml" length));"
        [ -n "$first" ] || first=$st
    else
        steps="$steps $st in: $(sed -n 's/^planner: no plan: \([0-9]*\) states.*/none (\1 states)/p' "$out/modified_ladder_step$st.txt");"
    fi
done
h4=no
case "$steps" in " 6 in: none"*) [ -n "$first" ] && h4=yes ;; esac
add "4 6-in body step: no plan; finer: a plan" "none with 6 in; found with a finer step" \
    "bfs (sound filters only):$steps largest step with a plan: ${first:-none} in" "$h4"

# 5. The fitness curve: a long flat section, then large jumps.
csv=$out/modified_ladder.fitness.csv
shape=$(awk -F, 'NR == 2 { first = $3 } NR > 1 { g[NR] = $1; b[NR] = $3; n = NR; if ($7 == 1 && !reach) reach = $1 }
    END {
        range = b[n] - first; eps = range * 0.001
        # the longest run of generations whose best moves less than 0.1 % of the range
        s = 2; best = 0
        for (i = 3; i <= n; i++) if (b[i] - b[s] > eps) { if (g[i - 1] - g[s] > best) { best = g[i - 1] - g[s]; bs = g[s]; be = g[i - 1] } s = i }
        if (g[n] - g[s] > best) { best = g[n] - g[s]; bs = g[s]; be = g[n] }
        # the largest rise from one generation to the next
        j = 0
        for (i = 3; i <= n; i++) if (b[i] - b[i - 1] > j) { j = b[i] - b[i - 1]; jg = g[i] }
        printf "best %.2f to %.2f over %d generations; longest flat stretch generations %d-%d (%d); largest jump +%.1f at generation %d (the goal first reached at %d)", first, b[n], g[n], bs, be, best, j, jg, reach }' "$csv")
add "5 fitness curve: long flat, then large jumps" "Figure 9" "$shape; CSV: $csv" "partly"

# 6. The H task. The human plan must be finished, and kept as written, before
# any GA run on the H task (the issue's rule), so the GA runs only once the
# human plan reaches the goal.
if [ -f tasks/h_task.yaml ] && [ -f tasks/h_task_human.plan.yaml ]; then
    run -t tests/fixtures/tasks/h_task_3000.yaml --replay tasks/h_task_human.plan.yaml \
        --out "$out/h_task_human.replay.yaml" > "$out/h_task_human.txt" || true
    ph=$(result "$out/h_task_human.replay.yaml" peak_torque)
    rh=$(result "$out/h_task_human.replay.yaml" reached)
    sh=$(result "$out/h_task_human.replay.yaml" stages_reached)
    if [ "$rh" = true ]; then
        # The GA with sub-goals on seeds 1..5, then without sub-goals on seed 1.
        reached=0; best=""
        for seed in 1 2 3 4 5; do
            run -t tasks/h_task.yaml --seed $seed --out "$out/h_task.seed$seed.plan.yaml" \
                > "$out/h_task.seed$seed.txt" || true
            [ "$(result "$out/h_task.seed$seed.plan.yaml" reached)" = true ] && reached=$((reached + 1))
            best="$best; seed $seed: $(result "$out/h_task.seed$seed.plan.yaml" stages_reached) of 3 stages, peak $(ozin "$(result "$out/h_task.seed$seed.plan.yaml" peak_torque)") oz-in"
        done
        best=${best#; }
        run -t tasks/h_task_nosub.yaml --seed 1 --out "$out/h_task_nosub.plan.yaml" \
            > "$out/h_task_nosub.txt" || true
        rn=$(result "$out/h_task_nosub.plan.yaml" reached)
        sn=$(result "$out/h_task_nosub.plan.yaml" stages_reached)
        h6=no
        if [ "$reached" -gt 0 ]; then
            if [ "$(ozin "$ph")" -gt 1500 ]; then h6=yes; else h6=partly; fi
        elif [ "$(ozin "$ph")" -gt 1500 ]; then
            h6=partly
        fi
        add "6 H task: human ~1900 oz-in, GA with sub-goals < 1500" "human ~1900, GA < 1500" \
            "comparison plan (hand-written to SG1, torque-blind search after; 3000 oz-in limit): reaches B, peak $(ozin "$ph") oz-in; GA with sub-goals (1500 oz-in limit) reaches B on $reached of 5 seeds ($best); without sub-goals, seed 1: reached $rn, $sn of 1 stage" "$h6"
    else
        add "6 H task: human ~1900 oz-in, GA with sub-goals < 1500" "human ~1900, GA < 1500" \
            "not measured: the human plan is unfinished (reaches $sh of 3 stages, peak $(ozin "$ph") oz-in so far), so the GA is not run on the H task yet" "not yet"
    fi
else
    add "6 H task" "human ~1900, GA < 1500" "not run: tasks/h_task.yaml or the human plan is missing" "no"
fi

echo "| finding | paper | amplan | holds |"
echo "| --- | --- | --- | --- |"
printf '%s' "$rows"
echo
echo "machine: $(uname -m), $(nproc) cores; $("$amplan" --version); files under $out/"
