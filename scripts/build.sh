#!/usr/bin/env bash
# Configures and builds (Release by default) into build/ (or $BUILD_DIR).
#   scripts/build.sh [--sanitize] [extra cmake args...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
cmake_args=(-DCMAKE_BUILD_TYPE=${BUILD_TYPE:-Release})
if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  build_dir=${BUILD_DIR:-$root/build-sanitize}
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTEREOVO_SANITIZE=ON -DSTEREOVO_BUILD_BENCHMARKS=OFF)
fi
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
cmake -S "$root" -B "$build_dir" "${cmake_args[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
