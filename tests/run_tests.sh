#!/bin/sh
# Run every cmocka test executable in DIR, show each test, and end with one
# summary line "N passed, N failed". Exit status is non-zero on any failure,
# including an executable that crashed before cmocka could count.
set -u
dir=${1:?usage: run_tests.sh DIR}
passed=0
failed=0
crashed=""
# ASan/UBSan: fail loudly; leak checks stay on.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=0:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# The runs the tests start broadcast into /dev/null, not onto this host's LCM
# multicast (a machine without it would warn; a watching lcm-spy would see
# them); test_lcm names its own providers.
export LCM_DEFAULT_URL="${LCM_DEFAULT_URL:-file:///dev/null?mode=w}"
for t in "$dir"/test_*; do
    [ -x "$t" ] || continue
    case "$t" in *.o|*.d) continue ;; esac
    name=$(basename "$t")
    echo "== $name"
    log=$(mktemp)
    "$t" >"$log" 2>&1
    rc=$?
    cat "$log"
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test(s), listed below.*/\1/p' "$log" | tail -1)
    rm -f "$log"
    p=${p:-0}
    f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        # Crashed or a sanitizer stopped it: count the executable as a failure.
        f=1
        crashed="$crashed $name(exit $rc)"
    fi
    passed=$((passed + p))
    failed=$((failed + f))
done
[ -n "$crashed" ] && echo "crashed or stopped by a sanitizer:$crashed"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
