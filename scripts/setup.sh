#!/usr/bin/env bash
# Installs the Debian packages the build needs, only those that are missing.
# Idempotent: when everything is present it returns at once without touching apt.
set -euo pipefail

packages=(cmake g++ make libceres-dev libeigen3-dev libopencv-dev libsuitesparse-dev
          libpng-dev pkg-config libturbojpeg0-dev
          libgoogle-glog-dev libgflags-dev libgtest-dev libbenchmark-dev
          zlib1g-dev
          nlohmann-json3-dev libyaml-cpp-dev
          libcli11-dev)
if [[ "${1:-}" == "--sanitize" || "${1:-}" == "--fuzz" ]]; then
  packages+=(clang libclang-rt-14-dev)
fi
if [[ "${1:-}" == "--format" ]]; then
  packages=(clang-format)  # scripts/format-check.sh
fi
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(time python3)  # scripts/bench.sh: /usr/bin/time -v for peak RSS, python3 for the table
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null; then
    echo "setup: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
