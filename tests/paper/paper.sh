#!/bin/sh
# make paper: the paper's section 3 findings as experiments (issue: the paper's
# tasks and findings). Runs them with fixed seeds as one sweep (amplan --sweep,
# one run at a time, one thread each; its plan files, CSVs, logs, tables and
# OMPL benchmark logs under OUT/sweep/), plus the runs a sweep does not make
# (learning macros, replaying the human plan), and prints the table
#   finding | paper | amplan | holds
# Usage: tests/paper/paper.sh [AMPLAN] [OUT]. Deterministic apart from times.
set -eu
amplan=${1:-build/amplan}
out=${2:-results}
mkdir -p "$out"
# Runs broadcast nowhere: these are experiments, not monitored runs.
run() { "$amplan" --no-lcm --quiet --jobs 1 "$@" 2>&1; }
# result FILE KEY: a field of a plan file's result line (the runs outside the sweep).
result() { grep '^result:' "$1" | sed -n "s/.*[{ ]$2: \([^,}]*\).*/\1/p"; }
ozin() { awk -v t="$1" 'BEGIN { printf "%.0f", t * 141.6119 }'; }
rows=""
add() { rows="$rows| $1 | $2 | $3 | $4 |
"; }

# Finding 4's tasks: the modified ladder with coarser body steps, sound filters only.
steps="6 5 4 3 2 1"
step_tasks=""
for st in $steps; do
    t=$out/modified_ladder_step$st.yaml
    sed "s/^task: modified_ladder\$/task: modified_ladder_step$st/; s/^  body_step: 1\$/  body_step: $st/; s/^fitness: {name: weighted}\$/fitness: {name: weighted}\nfilters: [reach, support]/" \
        tasks/modified_ladder.yaml > "$t"
    step_tasks="$step_tasks${step_tasks:+, }$t"
done

# Finding 6 compares the GA with a plan made without looking at torques (the
# paper's "human" plan). The default model's is tasks/h_task_human.plan.yaml
# when one exists; the first reconstruction's comparison plan
# (tasks/reconstruction/h_task_human.plan.yaml) is replayed on its own model
# beside it. Both are measured against the actuators' saturation.
human_replay() { # NAME MODEL TASK3000 PLAN
    run --param "libra.model=$2" -t "$3" --replay "$4" --out "$out/$1.replay.yaml" > "$out/$1.txt" || true
}
rh=false rhr=false
if [ -f tasks/h_task_human.plan.yaml ]; then
    human_replay h_task_human premises tests/fixtures/tasks/h_task_3000.yaml tasks/h_task_human.plan.yaml
    ph=$(result "$out/h_task_human.replay.yaml" peak_torque)
    rh=$(result "$out/h_task_human.replay.yaml" reached)
fi
if [ -f tasks/reconstruction/h_task_human.plan.yaml ]; then
    human_replay h_task_human_reconstruction reconstruction tests/fixtures/tasks/reconstruction/h_task_3000.yaml \
        tasks/reconstruction/h_task_human.plan.yaml
    phr=$(result "$out/h_task_human_reconstruction.replay.yaml" peak_torque)
    rhr=$(result "$out/h_task_human_reconstruction.replay.yaml" reached)
fi
h_tasks=", tasks/h_task.yaml, tasks/h_task_nosub.yaml"
# Beside the GA's: the least-peak plan (planner astar, objective peak),
# certified least over this inventory and discretisation.
h_planners="  - {name: ga, seeds: {from: 1, to: 5}, tasks: [tasks/h_task.yaml]}
  - {name: ga, seeds: [1], tasks: [tasks/h_task_nosub.yaml]}
  - {name: astar, seeds: [1], time_limit: 900, params: {astar.objective: peak, astar.max_states: 6000000}, tasks: [tasks/h_task.yaml]}"

cat > "$out/paper_sweep.yaml" <<EOF
# make paper's runs (tests/paper/paper.sh writes this file).
sweep: paper
robot: libra
jobs: 1
tasks: [tasks/ladder.yaml, tasks/ladder_norot.yaml, tasks/modified_ladder_norot.yaml, tasks/modified_ladder.yaml, $step_tasks$h_tasks]
planners:
  - {name: ga, seeds: [1], tasks: [tasks/ladder.yaml, tasks/modified_ladder_norot.yaml, tasks/modified_ladder.yaml]}
  - {name: bfs, tasks: [tasks/ladder.yaml, tasks/modified_ladder_norot.yaml, tasks/modified_ladder.yaml]}
  - {name: astar, seeds: [1], tasks: [tasks/ladder_norot.yaml]}
  - {name: bfs, params: {bfs.max_states: 4000000}, tasks: [$step_tasks]}
$h_planners
EOF
"$amplan" --sweep "$out/paper_sweep.yaml" --out "$out/sweep" --jobs 1 --no-lcm --quiet \
    > "$out/sweep.txt" 2>&1 || { cat "$out/sweep.txt" >&2; exit 3; }
S=$out/sweep
# A field of a run of the sweep (its results.tsv, by column name); reached
# reads true or false, as the plan files write it.
field() { # run-name column
    awk -F'\t' -v n="$1" -v k="$2" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        $1 == n { v = $(col[k]); if (k == "reached") v = v ? "true" : "false"; print v }' "$S/results.tsv"
}
# bfs's one line about its search, from the run's log.
said() { grep '^planner: ' "$S/runs/$1.log" | sed 's/^planner: //'; }

# 1. The ladder's nominal periodic gait; the macros are learned from the same
# two runs again (a sweep does not learn).
run -t tasks/ladder.yaml --seed 1 --out "$out/ladder.plan.yaml" \
    --learn "$out/ladder.macros.yaml" > "$out/ladder.txt" || true
run -t tasks/ladder.yaml --planner bfs --out "$out/ladder_bfs.plan.yaml" \
    --learn "$out/ladder_bfs.macros.yaml" > "$out/ladder_bfs.txt" || true
l1=$(field ladder-ga-s1 length)
r1=$(field ladder-ga-s1 reached)
lb=$(field ladder-bfs-s1 length)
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

# 2. Modified ladder without 005/006: no plan; and the paper's reason for it,
# that the plain ladder needs no rotation (astar's proven-shortest plan
# without 005/006, and whether its grabs keep one cyclic order of the legs,
# a leg's consecutive re-grips counted once: the geometry study's check).
proof=$(said modified_ladder_norot-bfs-s1)
r2=$(field modified_ladder_norot-ga-s1 reached)
rl=$(field ladder_norot-astar-s1 reached)
ll=$(field ladder_norot-astar-s1 length)
legs=$(sed -n 's/^modules: \[\(.*\)\]/\1/p' "$S/runs/ladder_norot-astar-s1.plan.yaml" | tr -d '" ' | tr ',' '\n' |
       awk '/^[123]/ && !/^[123]00$/ { l = substr($0, 1, 1); if (l != last) printf "%s", l; last = l }')
per=no
case "$legs" in
???*) per=$(echo "$legs" | awk '{ p = substr($0, 1, 3); if (p ~ /1/ && p ~ /2/ && p ~ /3/) { ok = "yes"; for (i = 4; i <= length($0); i++) if (substr($0, i, 1) != substr($0, i - 3, 1)) ok = "no" } else ok = "no"; print ok }') ;;
esac
h2=no
case "$proof" in "no plan: "*" states explored, none reaches the goal")
    [ "$r2" = false ] && { h2=partly; [ "$rl" = true ] && [ "$per" = yes ] && h2=yes; } ;;
esac
add "2 modified ladder, no 005/006: no plan" "no plan found" \
    "bfs: $proof; GA seed 1 (2000 generations): reached $r2. The paper's reason: the plain ladder without 005/006 is climbed: $rl, astar's proven shortest $ll modules, legs re-gripping in the order $legs (periodic: $per)" "$h2"

# 3. Modified ladder with 005/006: a plan (the paper's has 60 steps).
r3=$(field modified_ladder-ga-s1 reached)
l3=$(field modified_ladder-ga-s1 length)
g3=$(field modified_ladder-ga-s1 generations)
e3=$(field modified_ladder-ga-s1 evaluations)
p3=$(field modified_ladder-ga-s1 peak_torque)
w3=$(field modified_ladder-ga-s1 wall_s)
l3b=$(field modified_ladder-bfs-s1 length)
h3=no
[ "$r3" = true ] && h3=yes
raw3=$(grep '^simplify:' "$S/runs/modified_ladder-ga-s1.plan.yaml" | sed -n 's/.*[{ ]from: \([^,}]*\).*/\1/p')
add "3 modified ladder with 005/006: a plan" "found, 60 steps (Table 2)" \
    "GA seed 1: reached $r3, $l3 modules after the simplifier ($raw3 before), $g3 generations, $e3 evaluations, $(printf '%.1f' "$w3") s, peak $(ozin "$p3") oz-in; shortest (bfs) $l3b" "$h3"

# 4. A 6-inch body step finds no plan; a finer one does.
first=""
found=""
for st in $steps; do
    name=modified_ladder_step$st-bfs-s1
    if [ "$(field "$name" reached)" = true ]; then
        found="$found $st in: plan ($(field "$name" length));"
        [ -n "$first" ] || first=$st
    else
        found="$found $st in: $(said "$name" | sed -n 's/^no plan: \([0-9]*\) states.*/none (\1 states)/p');"
    fi
done
h4=no
case "$found" in " 6 in: none"*) [ -n "$first" ] && h4=yes ;; esac
add "4 6-in body step: no plan; finer: a plan" "none with 6 in; found with a finer step" \
    "bfs (sound filters only):$found largest step with a plan: ${first:-none} in" "$h4"

# 5. The fitness curve: a long flat section, then large jumps.
csv=$out/modified_ladder.fitness.csv
cp "$S/runs/modified_ladder-ga-s1.csv" "$csv"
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

# 6. The H task. The GA with sub-goals on seeds 1..5, then without
# sub-goals on seed 1, against the comparison plans.
reached=0; best=""
for seed in 1 2 3 4 5; do
    [ "$(field h_task-ga-s$seed reached)" = true ] && reached=$((reached + 1))
    best="$best; seed $seed: $(field h_task-ga-s$seed stages_reached) of 3 stages, peak $(ozin "$(field h_task-ga-s$seed peak_torque)") oz-in"
done
best=${best#; }
rn=$(field h_task_nosub-ga-s1 reached)
sn=$(field h_task_nosub-ga-s1 stages_reached)
if [ "$rh" = true ]; then
    cmp="comparison plan (hand-written; 3000 oz-in limit): reaches B, peak $(ozin "$ph") oz-in"
else
    cmp="no hand-written comparison plan on this model (tests/paper/human_plan/README.md)"
fi
[ "$rhr" = true ] && cmp="$cmp; the first reconstruction's (hand-written to SG1, torque-blind search after; on its own model): reaches B, peak $(ozin "$phr") oz-in"
h6=no
if [ "$reached" -gt 0 ]; then
    h6=partly
    [ "$rh" = true ] && [ "$(ozin "$ph")" -gt 1500 ] && h6=yes
fi
add "6 H task: human ~1900 oz-in, GA with sub-goals < 1500" "human ~1900, GA < 1500" \
    "$cmp; GA with sub-goals (1500 oz-in limit) reaches B on $reached of 5 seeds ($best); without sub-goals, seed 1: reached $rn, $sn of 1 stage" "$h6"
rp=$(field h_task-astar-s1 reached)
pp=$(ozin "$(field h_task-astar-s1 peak_torque)")
lp=$(field h_task-astar-s1 length)
case "$(said h_task-astar-s1)" in
*", certified:"*) cp="certified least over this inventory and discretisation (sound filters only)" ;;
*) cp="not certified (the search stopped first)" ;;
esac
fp="the fewest at that peak not proved"
said h_task-astar-s1 | grep -q '(proved)' && fp="the fewest at that peak"
h6p=no
[ "$rp" = true ] && [ "$pp" -lt 1500 ] && h6p=yes
add "6 H task: the least-peak plan, next to the GA's" "GA < 1500" \
    "astar, objective peak (1500 oz-in limit): reaches B: $rp, peak $pp oz-in, $cp; $lp modules, $fp" "$h6p"

# The robustness column: the share of plausible sampled geometries in which
# each finding holds, from the committed geometry study
# (robots/libra/geometry_study/findings.tsv, written by make geometry-study;
# robots/libra/README.md, "The geometry study"), not from this run.
study=robots/libra/geometry_study/findings.tsv
robust() { # study-finding-id: "X % (decided most by P)", or "not in the study"
    [ -f "$study" ] || { echo "no study (make geometry-study)"; return; }
    awk -F'\t' -v id="$1" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $1 == id { r = $(c["holds_pct"]) " %";
                   if ($(c["low_pct"]) != $(c["holds_pct"]) || $(c["high_pct"]) != $(c["holds_pct"]))
                       r = r " (" $(c["low_pct"]) "-" $(c["high_pct"]) " % with the unknowns either way)";
                   print r " of " $(c["holds"]) + $(c["no"]) + $(c["unknown"]) " plausible; decided most by " $(c["first"]); found = 1 }
        END { if (!found) print "not in the study" }' "$study"
}
echo "| finding | paper | amplan | holds | holds in X % of plausible geometries |"
echo "| --- | --- | --- | --- | --- |"
printf '%s' "$rows" | while IFS= read -r row; do
    case "$row" in
    "| 1 "*) id=F1 ;;
    "| 2 "*) id=F2 ;;
    "| 3 "*) id=F3 ;;
    "| 4 "*) id=F4 ;;
    "| 6 H task: human"*) id=F6 ;;
    *) id=- ;;
    esac
    case "$id" in
    -) printf '%s - |\n' "$row" ;;
    F1) printf '%s %s; the premise, the plain ladder climbed without rotation by a periodic gait: %s |\n' \
            "$row" "$(robust F1)" "$(robust P)" ;;
    F2) printf "%s %s; with the paper's logic (the plain ladder climbable without 005/006): %s |\n" \
            "$row" "$(robust F2)" "$(robust "F2'")" ;;
    *) printf '%s %s |\n' "$row" "$(robust "$id")" ;;
    esac
done
echo
echo "model: the default, premises (robots/libra/README.md, \"Named models\"); machine: $(uname -m), $(nproc) cores; $("$amplan" --version); files under $out/"
