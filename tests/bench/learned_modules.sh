#!/bin/sh
# The learned-module experiment (issue: planners, section 4): for seeds 1..10,
# learn macros from the GA's plan on tasks/ladder.yaml, then plan
# tasks/ladder_long.yaml with and without them. Prints, per seed, whether the
# long ladder was climbed, when the goal was first reached (generation and
# evaluations) and the plan's length. Usage: tests/bench/learned_modules.sh [AMPLAN] [SEEDS]
set -eu
amplan=${1:-build/amplan}
seeds=${2:-"1 2 3 4 5 6 7 8 9 10"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
field() { grep '^result:' "$1" | sed -n "s/.*[{ ]$2: \([^,}]*\).*/\1/p"; }
printf '%-5s %-28s %-28s %-7s %s\n' seed "without macros (gen/evals/len)" "with macros (gen/evals/len)" macros \
    "a leg's release and grab learned"
for s in $seeds; do
    "$amplan" -t tasks/ladder.yaml --seed "$s" --jobs 1 --quiet --out "$tmp/short.yaml" \
        --learn "$tmp/lib$s.yaml" >/dev/null || true
    n=$(grep -c '^  - id:' "$tmp/lib$s.yaml" 2>/dev/null || echo 0)
    for run in plain macros; do
        extra=""
        [ "$run" = macros ] && extra="--modules $tmp/lib$s.yaml"
        # shellcheck disable=SC2086
        "$amplan" -t tasks/ladder_long.yaml --seed "$s" --jobs 1 --quiet \
            --out "$tmp/$run.yaml" $extra >/dev/null || true
        r=$(field "$tmp/$run.yaml" reached)
        g=$(field "$tmp/$run.yaml" goal_generation)
        e=$(field "$tmp/$run.yaml" goal_evaluations)
        l=$(field "$tmp/$run.yaml" length)
        if [ "$r" = true ]; then eval "out_$run=\"$g/$e/$l\""; else eval "out_$run=\"not reached ($l)\""; fi
    done
    # A macro holding a release (N00) followed by a grab of the same leg: a regrasp.
    rg=$(sed -n 's/^    modules: \[\(.*\)\]/\1/p' "$tmp/lib$s.yaml" 2>/dev/null | tr -d '"' |
         grep -E '(^|, )([123])00, \2(9[1-39]|0[1-9]|[1-8][0-9]|90)(,|$)' | head -n 1)
    printf '%-5s %-28s %-28s %-7s %s\n' "$s" "$out_plain" "$out_macros" "$n" "${rg:--}"
done
