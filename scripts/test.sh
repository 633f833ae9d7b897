#!/usr/bin/env bash
# Set-up + the whole test suite, as CI runs it (.ci/run):
#   1. install missing Debian packages (scripts/setup.sh), check the formatting
#      (scripts/format-check.sh),
#   2. release build of everything and all its tests (ctest, GUI tests under xvfb-run),
#   3. ASan + UBSan build of the engine tests and their run,
#   4. ThreadSanitizer build of the threaded tests and their run: test_runtime, test_io's
#      threaded suites (recorder, UDP drive bus, NatNet client/server) and test_process (the
#      robot backend and dartcatch-sim, built without Qt); a test failing on timing gets a second
#      run there, a ThreadSanitizer report fails the stage.
# Usage: scripts/test.sh [--no-sanitizers]
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

scripts/setup.sh

echo "== formatting (clang-format --dry-run -Werror)"
scripts/format-check.sh

echo "== release build and tests"
scripts/build.sh release
ctest --preset release

if [ "${1:-}" != "--no-sanitizers" ]; then
  echo "== ASan + UBSan build and engine tests"
  scripts/build.sh asan
  ctest --preset asan

  echo "== ThreadSanitizer build and the threaded tests"
  scripts/build.sh tsan
  # The threaded tests run real 8 kHz threads, many times slower under TSan: a test that fails
  # on timing gets a second run here (a second failure fails the stage; the first stays in the
  # log). A data race is not retried away: any ThreadSanitizer report in the log fails the stage.
  tsan_log=$(mktemp)
  ctest --preset tsan --repeat until-pass:2 --output-log "$tsan_log"
  if grep -q "WARNING: ThreadSanitizer" "$tsan_log"; then
    echo "ThreadSanitizer reported (a failed first run that passed its second run):" >&2
    grep -A30 "WARNING: ThreadSanitizer" "$tsan_log" | head -60 >&2
    exit 1
  fi
  rm -f "$tsan_log"
fi

echo "== test suite passed in $(( $(date +%s) - start )) s"
