#!/usr/bin/env bash
# Digest of the behaviour an "exact" change must keep: the trajectory.csv of gvdtg (seed 1) and of
# nearest-frontier and explore-lite (seeds 1-3) on S1-S4, and, when bench_replay is built, the
# number of S4 decisions a fresh planner replays identically. Two digests of an exact change are
# equal:  scripts/exact-digest.sh build before.txt; ...; scripts/exact-digest.sh build after.txt;
# diff before.txt after.txt
# Usage: scripts/exact-digest.sh BUILD_DIR OUT_FILE [--jobs N]
set -euo pipefail
if [[ $# -lt 2 || "$1" == "--help" || "$1" == "-h" ]]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  exit $([[ "${1:-}" == --help || "${1:-}" == -h ]] && echo 0 || echo 2)
fi
build=$1 out=$2 jobs=${4:-2}
cli="$build/apps/gvdtg/gvdtg"
[[ -x "$cli" ]] || { echo "error: $cli not found (build first)" >&2; exit 2; }
root="$(cd "$(dirname "$0")/.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=()
for m in S1 S2 S3 S4; do
  runs+=("$m gvdtg 1")
  for p in nearest-frontier explore-lite; do for s in 1 2 3; do runs+=("$m $p $s"); done; done
done
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -L 1 sh -c \
  '"$0" explore --quiet --map "'"$root"'/maps/$1.yaml" --planner "$2" --seed "$3" --out "'"$work"'/$1-$2-$3" >/dev/null' "$cli"
{
  for r in "${runs[@]}"; do
    set -- $r
    printf '%s %s %s %s\n' "$1" "$2" "$3" "$(sha256sum < "$work/$1-$2-$3/trajectory.csv" | cut -c1-16)"
  done
  if [[ -x "$build/bench/bench_replay" ]]; then
    "$build/bench/bench_replay" --map "$root/maps/S4.yaml" --samples 0 2>&1 | grep -E '^(recorded|replay):' | sed 's/^/bench_replay S4 /'
  fi
} > "$out"
echo "exact-digest: $(wc -l < "$out") lines in $out"
