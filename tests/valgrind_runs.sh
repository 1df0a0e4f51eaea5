#!/bin/sh
# make test-valgrind: the end-to-end runs of amplan (search with each
# planner, checkpoint and resume, learning and using macro modules, replay,
# the HTML report, listings, an input error, LCM broadcasting to a log)
# under valgrind's memcheck on the release build. Every run must end with its usual exit
# status and valgrind must report no error and no leak (definite, indirect
# or possible). Prints one line per run and a summary.
#   usage: valgrind_runs.sh AMPLAN
set -u
amplan=${1:?usage: valgrind_runs.sh AMPLAN}
cd "$(dirname "$0")/.." || exit 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export LCM_DEFAULT_URL="file://$tmp/lcm.log?mode=w"
passed=0
failed=0
# run NAME WANTED-STATUS ARGS...
run() {
    name=$1 want=$2
    shift 2
    valgrind --quiet --leak-check=full --show-leak-kinds=definite,indirect,possible \
        --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=99 \
        --log-file="$tmp/$name.vg" "$amplan" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err"
    rc=$?
    if [ "$rc" -eq "$want" ] && [ ! -s "$tmp/$name.vg" ]; then
        printf 'ok    %-16s exit %d\n' "$name" "$rc"
        passed=$((passed + 1))
    else
        printf 'FAIL  %-16s exit %d (wanted %d)\n' "$name" "$rc" "$want"
        sed 's/^/      /' "$tmp/$name.vg" "$tmp/$name.err" | head -60
        failed=$((failed + 1))
    fi
}
ga="--param ga.population=12 --param ga.generations=6 --seed 2 --jobs 2 --quiet"
run help 0 --help
run version 0 --version
run list-plugins 0 --list-plugins
run list-modules 0 -t ladder.yaml --list-modules --quiet
run bad-task 2 -t tests/fixtures/tasks/bad_syntax.yaml
run bad-plugin 3 -r tests/fixtures/plugins/none.so -t ladder.yaml
run bfs 0 -t ladder.yaml --planner bfs --quiet --out "$tmp/bfs.plan.yaml"
run report 0 -t ladder.yaml --planner bfs --quiet --out "$tmp/rep.plan.yaml" --report "$tmp/rep" \
    --no-lcm
run ga-checkpoint 1 -t ladder.yaml $ga --out "$tmp/ga.plan.yaml" --checkpoint "$tmp/ga.ckpt" \
    --checkpoint-every 3 --learn "$tmp/lib.yaml" --progress-csv "$tmp/p.csv"
run ga-resume 1 -t ladder.yaml $ga --out "$tmp/ga2.plan.yaml" --resume "$tmp/ga.ckpt"
run resume-refused 2 -t ladder.yaml $ga --seed 3 --out "$tmp/ga3.plan.yaml" --resume "$tmp/ga.ckpt"
run ga-modules 1 -t ladder.yaml $ga --out "$tmp/ga4.plan.yaml" --modules "$tmp/lib.yaml" --no-lcm
run replay 0 -t ladder.yaml --replay "$tmp/bfs.plan.yaml" --out "$tmp/replay.plan.yaml" \
    --lcm-rate 0 --quiet
run replay-bad 2 -t ladder.yaml --replay tests/fixtures/plans/unknown_module.plan.yaml --no-lcm
echo "valgrind: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
