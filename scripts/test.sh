#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test. Non-zero on any failure.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  ASan + UBSan build in build-sanitize/
# The Release run also checks the formatting (scripts/format-check.sh), after the tests.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=${1:-}
"$root/scripts/setup.sh" $mode
if [[ "$mode" == "--sanitize" ]]; then
  "$root/scripts/build.sh" --sanitize
  build_dir=${BUILD_DIR:-$root/build-sanitize}
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
else
  "$root/scripts/build.sh"
  build_dir=${BUILD_DIR:-$root/build}
fi
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
cd "$build_dir"
status=0
ctest --output-on-failure -j "$jobs" || status=$?
if [[ "$mode" != "--sanitize" ]]; then
  "$root/scripts/format-check.sh" || status=1
fi
exit "$status"
