#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the synthetic world:
# renders a sequence, runs the odometry, evaluates it against the exact ground truth.
#   scripts/demo.sh [stereovo demo options, e.g. --output DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
cd "$root"
exec "${BUILD_DIR:-$root/build}/bin/stereovo" demo "$@"
