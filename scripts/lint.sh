#!/usr/bin/env bash
# clang-tidy (.clang-tidy: function size <= 80 lines and a few bug-prone checks) on the library's
# sources, and the count of listed function-size exceptions (at most five).
# Usage: scripts/lint.sh [--build DIR] [--since REF]
#   --build DIR   a configured build folder with compile_commands.json (default: build)
#   --since REF   only the src/ files changed since git REF (default: every file under src/)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build since=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --since) since=$2; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -f "$build/compile_commands.json" ]] || { echo "error: $build/compile_commands.json not found (configure first)" >&2; exit 2; }
command -v clang-tidy >/dev/null || { echo "error: clang-tidy not found (apt-get install clang-tidy)" >&2; exit 2; }
if [[ -n "$since" ]]; then
  mapfile -t files < <(git diff --name-only --diff-filter=AMR "$since" -- 'src/*.cpp')
else
  mapfile -t files < <(git ls-files 'src/*.cpp')
fi
exceptions=$({ git grep -c 'NOLINT(readability-function-size)' -- src include || true; } | awk -F: '{s += $2} END {print s + 0}')
if (( exceptions > 5 )); then
  echo "lint: $exceptions function-size exceptions (NOLINT(readability-function-size)); at most 5 are allowed:" >&2
  git grep -n 'NOLINT(readability-function-size)' -- src include >&2
  exit 1
fi
if [[ ${#files[@]} -eq 0 ]]; then echo "lint: no source file to check"; exit 0; fi
echo "lint: clang-tidy on ${#files[@]} files ($exceptions function-size exceptions)" >&2
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 4 clang-tidy -p "$build" --quiet 2>/dev/null
echo "lint: clean"
