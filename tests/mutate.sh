#!/bin/bash
# make mutate: apply each mutation of LIST, one at a time, to a scratch copy
# of the tree, rebuild what its tests need (the ASan+UBSan build make test
# uses), run the tests it names, and print a table: a mutation is caught when
# one of its tests fails. Exit 1 if any mutation survives, does not build, or
# its pattern does not occur exactly once in its file.
#
# LIST (tests/mutations.txt): one mutation a line, fields separated by " @@ ":
#   name @@ file @@ pattern @@ replacement @@ test[,test...]
# pattern and replacement are exact text (no regular expressions) within one
# line of file. Lines starting with # and empty lines are skipped.
#
# The scratch copy lives in SCRATCH (default build/mutate/tree) and is kept
# between runs: files are copied only where they differ from the working
# tree, so a second run rebuilds only what changed. ONLY=name runs one.
# Each mutation's test output is kept in build/mutate/logs/NAME.log.
set -u
list=${1:?usage: mutate.sh LIST}
root=$(pwd)
scratch=${SCRATCH:-build/mutate/tree}
case "$scratch" in /*) ;; *) scratch="$root/$scratch" ;; esac
jobs=${MUTATE_JOBS:-2}
only=${ONLY:-}
# A mutation that makes a test run away (say, a search that no longer finds
# duplicates) is caught when the test outlives this many seconds.
limit=${MUTATE_TIMEOUT:-1200}
case "$list" in /*) ;; *) list="$root/$list" ;; esac

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=0:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LCM_DEFAULT_URL="${LCM_DEFAULT_URL:-file:///dev/null?mode=w}"

start=$(date +%s)
mkdir -p "$scratch"
# The tree as it is now (tracked files and new ones git does not ignore).
git ls-files --cached --others --exclude-standard -z | while IFS= read -r -d '' f; do
    [ -f "$f" ] || continue
    if ! cmp -s "$f" "$scratch/$f"; then
        mkdir -p "$scratch/$(dirname "$f")"
        cp "$f" "$scratch/$f"
    fi
done

build() { # targets...
    make -C "$scratch" -j"$jobs" SAN=1 BUILD=build/san "$@" >"$scratch/build.log" 2>&1
}

run_tests() { # comma-separated tests, log; returns 0 if all pass, else prints the failing one
    for t in $(echo "$1" | tr ',' ' '); do
        if ! (cd "$scratch" && timeout "$limit" "build/san/tests/$t" >"$2" 2>&1); then
            echo "$t"
            return 1
        fi
    done
    return 0
}

targets_for() { # comma-separated tests -> make targets
    printf 'build/san/amplan plugins fixtures'
    for t in $(echo "$1" | tr ',' ' '); do printf ' build/san/tests/%s' "$t"; done
}

fields() { # line -> name, file, pattern, replacement, tests (globals)
    name=$(printf '%s\n' "$1" | awk -F ' @@ ' '{print $1}')
    file=$(printf '%s\n' "$1" | awk -F ' @@ ' '{print $2}')
    pattern=$(printf '%s\n' "$1" | awk -F ' @@ ' '{print $3}')
    replacement=$(printf '%s\n' "$1" | awk -F ' @@ ' '{print $4}')
    tests=$(printf '%s\n' "$1" | awk -F ' @@ ' '{print $5}')
    nf=$(printf '%s\n' "$1" | awk -F ' @@ ' '{print NF}')
}

lines=$(grep -v '^[[:space:]]*#' "$list" | grep -v '^[[:space:]]*$')
if [ -n "$only" ]; then
    lines=$(printf '%s\n' "$lines" | awk -F ' @@ ' -v n="$only" '$1 == n')
    [ -n "$lines" ] || { echo "mutate: no mutation named $only"; exit 1; }
fi

# The unmutated tree must build and pass every test the list names, or a
# "caught" would mean nothing.
all_tests=$(printf '%s\n' "$lines" | awk -F ' @@ ' '{print $5}' | tr ',' '\n' | sort -u | tr '\n' ',')
echo "mutate: building the scratch tree $scratch"
if ! build $(targets_for "$all_tests"); then
    tail -30 "$scratch/build.log"
    echo "mutate: the unmutated tree does not build"
    exit 1
fi
logs="$(dirname "$scratch")/logs"
mkdir -p "$logs"
for t in $(echo "$all_tests" | tr ',' ' '); do
    if ! run_tests "$t" "$logs/unmutated.log" >/dev/null; then
        tail -30 "$logs/unmutated.log"
        echo "mutate: $t fails on the unmutated tree"
        exit 1
    fi
done

table=$(mktemp)
echo "mutate: $(printf '%s\n' "$lines" | wc -l) mutations, one at a time"
printf '%s\n' "$lines" | while IFS= read -r line; do
    fields "$line"
    if [ "$nf" -ne 5 ]; then
        echo "$name | - | BAD LINE (need 5 fields, got $nf) | -" | tee -a "$table"
        continue
    fi
    target="$scratch/$file"
    # Count and replace the exact text with perl (index, not a regex).
    count=$(PAT="$pattern" perl -0777 -ne 'my $p = $ENV{PAT}; my $n = 0; my $i = 0;
        while (($i = index($_, $p, $i)) >= 0) { $n++; $i += length $p } print $n' "$target")
    if [ "$count" != 1 ]; then
        echo "$name | $tests | PATTERN MATCHES $count TIMES | -" | tee -a "$table"
        continue
    fi
    cp "$target" "$target.orig"
    PAT="$pattern" REP="$replacement" perl -0777 -pi -e 'my $p = $ENV{PAT}; my $i = index($_, $p);
        substr($_, $i, length $p) = $ENV{REP}' "$target"
    t0=$(date +%s)
    if ! build $(targets_for "$tests"); then
        result="DOES NOT BUILD"
    elif by=$(run_tests "$tests" "$logs/$name.log"); then
        result="SURVIVED"
    else
        result="caught by $by"
    fi
    echo "$name | $tests | $result | $(($(date +%s) - t0)) s" | tee -a "$table"
    # Restore with a fresh time stamp, so make rebuilds what the mutation built.
    mv "$target.orig" "$target"
    touch "$target"
done
# Put the unmutated build back, so the scratch tree is ready for the next run.
build $(targets_for "$all_tests") || true

echo
echo "mutation | tests | result | time"
echo "--- | --- | --- | ---"
cat "$table"
n=$(wc -l <"$table")
caught=$(grep -c '| caught by ' "$table")
rm -f "$table"
echo
echo "$caught of $n mutations caught in $(($(date +%s) - start)) s (load: $(cut -d' ' -f1-3 /proc/loadavg))"
[ "$caught" -eq "$n" ] && [ "$n" -gt 0 ]
