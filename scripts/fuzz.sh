#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each one.
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60 s; targets calib poses times config image)
# Each target starts from a scratch copy of tests/fuzz/corpus/<target>/ under build-fuzz/ (the
# repository's corpus is never written). Crash reproducers land in build-fuzz/fuzz/<target>/.
# Prints one line per target: executions and crashes. Non-zero when any target crashed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  targets=(calib poses times config image)
fi
build_dir=${BUILD_DIR:-$root/build-fuzz}
jobs=${JOBS:-2}

"$root/scripts/setup.sh" --fuzz
CC=clang CXX=clang++ cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSTEREOVO_BUILD_FUZZERS=ON -DSTEREOVO_BUILD_TESTS=OFF -DSTEREOVO_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build_dir" -j "$jobs" --target "${targets[@]/%/_fuzzer}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
summary=()
failed=0
for t in "${targets[@]}"; do
  work="$build_dir/fuzz/$t"
  rm -rf "$work/corpus" "$work/artifacts"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp "$root/tests/fuzz/corpus/$t/"* "$work/corpus/"
  log="$work/fuzz.log"
  echo "fuzz: $t for ${seconds}s (log $log)" >&2
  status=0
  (cd "$work" && "$build_dir/bin/${t}_fuzzer" -max_total_time="$seconds" -jobs=1 -workers=1 \
    -max_len=4096 -timeout=10 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    corpus >"$log" 2>&1) || status=$?
  # With -jobs the job writes fuzz-0.log, which the parent copies into $log when the job ends.
  rm -f "$work/fuzz-0.log"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s += $2} END {print s + 0}')
  crashes=$(find "$work/artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
    -o -name 'oom-*' \) | wc -l)
  if [[ $status -ne 0 || $crashes -ne 0 ]]; then
    failed=1
  fi
  summary+=("$(printf '%-8s executions %-10s crashes %s (exit %s)' "$t" "$execs" "$crashes" "$status")")
done
printf '%s\n' "${summary[@]}"
exit $failed
