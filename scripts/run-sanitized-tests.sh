#!/usr/bin/env bash
# Runs the gtest executables of a sanitizer build (make test-sanitize), one process per
# executable, $JOBS at a time, with leak detection and UBSan halting on the first report.
# Left out (docs/RELIABILITY.md, "Sanitizers"): gvdtg_integration_tests (whole simulated
# explorations of S1-S4, 4-6 min each under ASan) and the CLI tests that run episodes; the CLI
# bad-input matrix, help and print-params tests do run. GVDTG_SAN_FULL=1 runs everything.
# Usage: scripts/run-sanitized-tests.sh [build-dir]
set -euo pipefail
build=${1:-build-san}
jobs=${JOBS:-$(nproc)}
logs="$build/sanitize-logs"
rm -rf "$logs"
mkdir -p "$logs"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cli_filter='CliTest.Bad*:CliTest.Unreadable*:CliTest.MoreBad*:CliTest.Unwritable*:CliTest.HelpOnEvery*:CliTest.PrintParams*'

runs=()
for exe in "$build"/tests/gvdtg_*_tests; do
  name=$(basename "$exe")
  if [[ "${GVDTG_SAN_FULL:-0}" != 1 ]]; then
    [[ "$name" == gvdtg_integration_tests ]] && continue
    [[ "$name" == gvdtg_cli_tests ]] && { runs+=("$exe --gtest_filter=$cli_filter"); continue; }
  fi
  runs+=("$exe")
done

start=$(date +%s)
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -I{} sh -c \
  'set -- {}; log="'"$logs"'/$(basename "$1").log"; if "$@" >"$log" 2>&1; then echo "ok   $(basename "$1") ($(grep -o "ran. ([0-9]* ms" "$log" | grep -o "[0-9]*") ms)"; else echo "FAIL $(basename "$1") (log: $log)"; fi' \
  | tee "$logs/summary.txt"
echo "sanitized tests: $(( $(date +%s) - start )) s wall"
if grep -q '^FAIL' "$logs/summary.txt"; then
  for f in $(grep '^FAIL' "$logs/summary.txt" | sed 's/.*log: \(.*\))/\1/'); do
    echo "---- $f"; grep -E 'ERROR: |runtime error|FAILED|Failure' -A20 "$f" | head -80
  done
  exit 1
fi
