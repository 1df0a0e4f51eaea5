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
# CPU seconds (user + sys, the children included) beside the wall time: under a
# shared machine's load they are the figure that does not depend on it.
cpu() { f=$1; shift; if [ -x /usr/bin/time ]; then /usr/bin/time -f "%U %S" -o "$f" "$@"; else "$@"; fi; }
cpu "$out/generate.cpu" python3 "$here/generate.py" "$build/amplan" "$n" "$out"
posed=$(date +%s)
rc=0
cpu "$out/sweep.cpu" "$build/amplan" --sweep "$out/study_sweep.yaml" --out "$out/sweep" --quiet \
    > "$out/sweep.txt" 2>&1 || rc=$?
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
cpu_of() { [ -f "$1" ] && tail -1 "$1" | awk '{ printf "%.0f", $1 + $2 }' || echo "?"; }
echo "geometry study: $n samples, posing $((posed - start)) s wall ($(cpu_of "$out/generate.cpu") s CPU)," \
     "searches $((end - posed)) s wall ($(cpu_of "$out/sweep.cpu") s CPU);" \
     "$(( (end - start) * 1000 / n )) ms wall a sample; load: $(uptime | sed 's/.*load average: //')"
exit "$rc"
