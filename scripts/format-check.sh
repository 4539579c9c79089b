#!/usr/bin/env bash
# Checks that every C++ source and header is formatted as .clang-format says (clang-format
# --dry-run --Werror); lists the files that are not, with the command that formats them.
#   scripts/format-check.sh [FILE...]   (default: every tracked *.cc and *.h)
# Exit 0 when all are formatted, 1 when some are not, 2 when clang-format is missing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
"$root/scripts/setup.sh" --format
command -v clang-format >/dev/null || { echo "format-check: clang-format not found" >&2; exit 2; }
if [[ $# -gt 0 ]]; then
  files=("$@")
elif git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h')
else
  mapfile -t files < <(find core synth frontend backend apps tests -name '*.cc' -o -name '*.h' | sort)
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "format-check: ${#bad[@]} of ${#files[@]} files are not formatted as .clang-format says:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "format-check: run clang-format -i on them ($(clang-format --version | head -n 1))" >&2
  exit 1
fi
echo "format-check: ${#files[@]} files formatted"
