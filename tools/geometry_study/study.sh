#!/bin/sh
# make geometry-study (robots/libra/README.md, "The geometry study"): N sampled
# LIBRA geometries, each asked the paper's questions by the informed search
# (astar, sound filters, a state budget per search) as one sweep.
# Usage: tools/geometry_study/study.sh [BUILD] [OUT] [N]. Deterministic apart from
# the times; run again, it resumes (the sweep redoes only runs without a record).
set -eu
build=${1:-build}
out=${2:-results/geometry_study}
n=${3:-512}
here=$(dirname "$0")
mkdir -p "$out"
echo "geometry study: $n samples under $out; load: $(uptime | sed 's/.*load average: //')"
start=$(date +%s)
python3 "$here/generate.py" "$build/amplan" "$n" "$out"
posed=$(date +%s)
rc=0
"$build/amplan" --sweep "$out/study_sweep.yaml" --out "$out/sweep" --quiet > "$out/sweep.txt" 2>&1 || rc=$?
end=$(date +%s)
if [ "$rc" -ne 0 ]; then
    echo "geometry study: the sweep ended with exit $rc (its last lines:)"
    tail -3 "$out/sweep.txt"
fi
# The OMPL-style database (README, "Sweeps"), where OMPL's script is installed.
if [ "$rc" -eq 0 ] && command -v ompl_benchmark_statistics >/dev/null 2>&1; then
    rm -f "$out/study.db"
    ompl_benchmark_statistics "$out"/sweep/ompl/*.log -d "$out/study.db" > "$out/ompl.txt" 2>&1 &&
        echo "geometry study: OMPL database $out/study.db"
fi
python3 "$here/analyse.py" "$out" "$build/tools/study_plot"
echo "geometry study: $n samples, posing $((posed - start)) s, searches $((end - posed)) s" \
     "($(( (end - start) * 1000 / n )) ms a sample); load: $(uptime | sed 's/.*load average: //')"
exit "$rc"
