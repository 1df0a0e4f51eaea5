#!/bin/bash
# make bench, the plan simplifier's part (README, "The plan simplifier"):
# GA plans with default parameters on the ladder and the modified ladder,
# seeds 1..20, against the complete search's shortest plan; whether any plan
# repeats a state or holds an adjacent inverse pair; and the simplifier's
# share of each run's time. Prints a Markdown table; writes simplify.json.
# Measures only: it asserts nothing (the targets are in the README).
#
#   tests/bench/simplify.sh BUILD OUT_DIR
#
# Knobs (environment): SIMPLIFY_SEEDS (default 20: seeds 1..20),
# SIMPLIFY_TASKS (default "ladder modified_ladder"), SIMPLIFY_ARGS (more
# amplan options for the GA runs, e.g. "--simplify-window 12"), SIMPLIFY_REUSE.
set -u
BUILD=${1:?usage: simplify.sh BUILD OUT_DIR}
OUT=${2:?usage: simplify.sh BUILD OUT_DIR}
SEEDS=${SIMPLIFY_SEEDS:-20}
TASKS=${SIMPLIFY_TASKS:-ladder modified_ladder}
ARGS=${SIMPLIFY_ARGS:-}
AMPLAN=$BUILD/amplan
RUNS=$OUT/simplify_runs
mkdir -p "$RUNS" || exit 2

# SIMPLIFY_REUSE=1: keep the plan files of an earlier run, only tabulate.
for t in $TASKS; do
    [ "${SIMPLIFY_REUSE:-0}" = 1 ] && continue
    "$AMPLAN" -t "tasks/$t.yaml" --planner bfs --jobs 1 --quiet --no-lcm \
        --out "$RUNS/${t}_bfs.plan.yaml" >"$RUNS/${t}_bfs.log" 2>&1
    for seed in $(seq 1 "$SEEDS"); do
        # shellcheck disable=SC2086 # ARGS are words on purpose
        "$AMPLAN" -t "tasks/$t.yaml" --seed "$seed" --jobs 1 --quiet --no-lcm $ARGS \
            --out "$RUNS/${t}_$seed.plan.yaml" >"$RUNS/${t}_$seed.log" 2>&1
    done
done

# The figures, from the plan files: python3 reads their flow-style lines.
python3 - "$RUNS" "$OUT/simplify.json" "$SEEDS" $TASKS <<'EOF'
import json, re, statistics, sys
runs, out, seeds, tasks = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
INVERSE = {("001", "002"), ("002", "001"), ("003", "004"), ("004", "003"),
           ("005", "006"), ("006", "005")}

def field(text, line, key):
    m = re.search(r"^%s: (\{.*)$" % line, text, re.M)
    m = m and re.search(r"[{ ]%s: ([^,}]*)" % key, m.group(1))
    return m.group(1) if m else None

def states(text):
    """The trace's states as (body, pegs held), the start included."""
    out = []
    for m in re.finditer(r"body: \{x: ([^,]*), y: ([^,]*), theta: ([^}]*)\}\n    legs:\n"
                         r"((?:      - .*\n)+)", text):
        pegs = tuple(re.findall(r"peg: ([^,]*),", m.group(4)))
        out.append((round(float(m.group(1)), 6), round(float(m.group(2)), 6),
                    round(float(m.group(3)), 3), pegs))
    return out

rows, table = [], []
for t in tasks:
    bfs = open("%s/%s_bfs.plan.yaml" % (runs, t)).read()
    shortest = int(field(bfs, "result", "length"))
    lengths, raws, shares, step_shares, repeats, inverses, failed = [], [], [], [], 0, 0, 0
    for seed in range(1, seeds + 1):
        text = open("%s/%s_%d.plan.yaml" % (runs, t, seed)).read()
        if field(text, "result", "reached") != "true":
            failed += 1
            continue
        n = int(field(text, "result", "length"))
        raw = field(text, "simplify", "from")
        wall, simp = field(text, "run", "wall_s"), field(text, "run", "simplify_s")
        mods = re.search(r"^modules: \[(.*)\]$", text, re.M).group(1).replace('"', "").split(", ")
        st = states(text)
        rep = len(st) != len(set(st))
        inv = any((a, b) in INVERSE for a, b in zip(mods, mods[1:]))
        repeats += rep
        inverses += inv
        lengths.append(n)
        raws.append(int(raw) if raw else n)
        if wall and simp:
            # wall_s is the whole run's, the simplifier's time included.
            shares.append(float(simp) / float(wall))
        ssteps, rsteps = field(text, "simplify", "robot_steps"), field(text, "run", "robot_steps")
        if ssteps and rsteps:
            step_shares.append(int(ssteps) / int(rsteps))
        rows.append({"task": t, "seed": seed, "length": n, "raw_length": raws[-1],
                     "ratio": n / shortest, "repeated_state": rep, "inverse_pair": inv,
                     "simplify_share": shares[-1] if shares else None})
    ratios = [n / shortest for n in lengths]
    table.append((t, shortest, len(lengths), failed,
                  statistics.median(raws) if raws else 0,
                  min(lengths) if lengths else 0, statistics.median(lengths) if lengths else 0,
                  max(lengths) if lengths else 0,
                  statistics.median(ratios) if ratios else 0, max(ratios) if ratios else 0,
                  repeats, inverses,
                  statistics.median(shares) if shares else 0, max(shares) if shares else 0,
                  statistics.median(step_shares) if step_shares else 0,
                  max(step_shares) if step_shares else 0))
print("| task | bfs shortest | GA runs reaching | raw median | simplified min / median / max "
      "| median / max x shortest | repeated state | inverse pair | simplifier share of time "
      "median / max | of robot steps median / max |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for (t, s, n, f, rm, lo, med, hi, rmed, rmax, rep, inv, sm, sx, tm, tx) in table:
    print("| %s | %d | %d of %d | %g | %d / %g / %d | %.3f / %.3f | %d | %d | %.1f %% / %.1f %% "
          "| %.1f %% / %.1f %% |" % (t, s, n, n + f, rm, lo, med, hi, rmed, rmax, rep, inv,
                                     100 * sm, 100 * sx, 100 * tm, 100 * tx))
json.dump({"runs": rows, "table": [dict(zip(
    ["task", "shortest", "reaching", "not_reaching", "raw_median", "min", "median", "max",
     "median_ratio", "max_ratio", "repeated_state", "inverse_pair", "share_median",
     "share_max", "step_share_median", "step_share_max"], r)) for r in table]}, open(out, "w"), indent=1)
EOF
