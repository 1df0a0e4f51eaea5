#!/bin/sh
# Run each libFuzzer harness for SECONDS (make fuzz: FUZZ_TIME, default 60)
# on its committed seed corpus (tests/fuzz/corpus/NAME) and regression
# fixtures (tests/fixtures/fuzz/NAME), both read only, and a
# working corpus under DIR (what the fuzzer finds stays out of the tree).
# Crashes, leaks and sanitizer reports are saved as DIR/artifacts/NAME/*;
# turn each into a regression fixture (tests/fixtures/fuzz/, README.md).
# Prints one line per harness and exits non-zero if any found something.
#   usage: run_fuzz.sh DIR SECONDS HARNESS...
set -u
dir=${1:?usage: run_fuzz.sh DIR SECONDS HARNESS...}
secs=${2:?usage: run_fuzz.sh DIR SECONDS HARNESS...}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
found=0
printf '%-18s %12s %10s %8s  %s\n' harness executions exec/s crashes artifacts
for name in "$@"; do
    work="$dir/corpus/$name"
    art="$dir/artifacts/$name"
    log="$dir/$name.log"
    mkdir -p "$work" "$art"
    # -detect_leaks: a leak is a finding, as a crash is.
    "$dir/$name" -max_total_time="$secs" -print_final_stats=1 -detect_leaks=1 \
        -timeout=10 -rss_limit_mb=2048 -dict="$here/yaml.dict" \
        -artifact_prefix="$art/" "$work" "$here/corpus/$name" \
        $( [ -d "$here/../fixtures/fuzz/$name" ] && echo "$here/../fixtures/fuzz/$name" ) \
        >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    n=$(find "$art" -type f | wc -l)
    printf '%-18s %12s %10s %8s  %s\n' "$name" "${execs:-?}" "${rate:-?}" "$n" \
        "$( [ "$n" -gt 0 ] && echo "$art" || echo -)"
    if [ "$rc" -ne 0 ] || [ "$n" -gt 0 ]; then
        found=1
        echo "  $name: exit $rc; see $log"
    fi
done
exit $found
