#!/usr/bin/env bash
# Regenerates docs/RESULTS.md and its figures in docs/img/results/ from a benchmark suite and two sweeps.
#
# Usage: scripts/make-results.sh [--work DIR] [--suite NAME] [--before DIR] [--own-path SEEDS] [GVDTG_BINARY]
#
#   GVDTG_BINARY  the gvdtg command line to run (default: build/apps/gvdtg/gvdtg); nothing is built
#   --work DIR    keep the sweeps' output folders in DIR (default: a temporary folder, removed at
#                 the end). A DIR that already holds runs is resumed, so use a fresh one per commit.
#   --suite NAME  also run the benchmark suite NAME (bench/suites/NAME.yaml, docs/bench.md) and put
#                 its suite figures first (default: dev; "none" skips it)
#   --before DIR  the --work folder of an earlier run of this script: adds a before/after section
#                 (scripts/compare-runs.py, per planner, on the suite and on S1-S4)
#   --own-path SEEDS  also run the suite on SEEDS (e.g. 1, 1-3) with every planner driven along
#                 the simulator's own paths (bench/suites/configs/own-path.yaml) and compare the
#                 two navigation modes on those seeds
#
# Runs, from the repository root:
#   gvdtg bench --suite NAME --jobs 2 --out DIR/suite
#   gvdtg bench --maps maps/S1.yaml,maps/S2.yaml,maps/S3.yaml,maps/S4.yaml \
#     --planners gvdtg,nearest-frontier,explore-lite --seeds 1-10 --jobs 2 --out DIR/sim
#   gvdtg bench --maps maps/houseexpo_0a1b29.yaml,maps/tuw_cave.yaml,maps/aws_small_warehouse.yaml \
#     --planners gvdtg,nearest-frontier,explore-lite --seeds 1-5 --jobs 2 --out DIR/real
# then writes docs/RESULTS.md (the tables, a motion summary from results.csv, and a header with the
# commit, the commands, the machine and the date) and copies the figures. Progress goes to stderr.
set -euo pipefail

usage() { sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; }
work="" bin="" suite=dev before="" own_seeds=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --work) [[ $# -ge 2 ]] || { echo "error: --work needs a folder" >&2; exit 2; }; work=$2; shift 2 ;;
    --suite) [[ $# -ge 2 ]] || { echo "error: --suite needs a name" >&2; exit 2; }; suite=$2; shift 2 ;;
    --before) [[ $# -ge 2 ]] || { echo "error: --before needs a folder" >&2; exit 2; }; before=$2; shift 2 ;;
    --own-path) [[ $# -ge 2 ]] || { echo "error: --own-path needs seeds" >&2; exit 2; }; own_seeds=$2; shift 2 ;;
    -*) echo "error: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [[ -z "$bin" ]] || { echo "error: more than one binary given (see --help)" >&2; exit 2; }; bin=$1; shift ;;
  esac
done

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bin=${bin:-build/apps/gvdtg/gvdtg}
[[ -x "$bin" ]] || { echo "error: gvdtg binary '$bin' not found or not executable (build it: ninja -C build gvdtg_cli)" >&2; exit 2; }
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

cleanup=""
if [[ -z "$work" ]]; then
  work=$(mktemp -d)
  cleanup=$work
fi
mkdir -p "$work"
tmp_md="$root/docs/.RESULTS.md.tmp.$$"  # created only at the end, beside its target (atomic mv)
trap 'rm -f "$tmp_md" "$work/RESULTS.md" "$root"/docs/img/results/.*.png.tmp; [[ -z "$cleanup" ]] || rm -rf "$cleanup"' EXIT

commit=$(git rev-parse --short HEAD)
[[ -z "$(git status --porcelain --untracked-files=no)" ]] || commit="$commit-dirty"
if [[ -n "$before" ]]; then
  for s in sim $([[ "$suite" != none ]] && echo suite); do
    [[ -s "$before/$s/results.csv" ]] || { echo "error: --before '$before' holds no $s/results.csv" >&2; exit 2; }
  done
fi
echo "$commit" > "$work/commit.txt"
started=$(date -u '+%Y-%m-%d %H:%M UTC')
cpu=$(grep -m1 '^model name' /proc/cpuinfo | sed 's/^model name[[:space:]]*:[[:space:]]*//' || echo unknown)
machine="$(uname -m), $(nproc) cores, $cpu"

planners=gvdtg,nearest-frontier,explore-lite
sim_maps=maps/S1.yaml,maps/S2.yaml,maps/S3.yaml,maps/S4.yaml
real_maps=maps/houseexpo_0a1b29.yaml,maps/tuw_cave.yaml,maps/aws_small_warehouse.yaml
sim_cmd="gvdtg bench --maps $sim_maps --planners $planners --seeds 1-10 --jobs 2 --out DIR/sim"
real_cmd="gvdtg bench --maps $real_maps --planners $planners --seeds 1-5 --jobs 2 --out DIR/real"

sweep() {  # name maps seeds
  local t0=$SECONDS
  echo "make-results: sweep '$1' ($2, seeds $3) into $work/$1" >&2
  "$bin" bench --maps "$2" --planners "$planners" --seeds "$3" --jobs 2 --out "$work/$1" >&2
  echo "make-results: sweep '$1' done in $((SECONDS - t0)) s" >&2
  eval "wall_$1=$((SECONDS - t0))"
}
suite_cmd="gvdtg bench --suite $suite --jobs 2 --out DIR/suite"
wall_suite=0
if [[ "$suite" != none ]]; then
  t0=$SECONDS
  echo "make-results: suite '$suite' into $work/suite" >&2
  "$bin" bench --suite "$suite" --jobs 2 --out "$work/suite" >&2
  wall_suite=$((SECONDS - t0))
  for f in table.md suite.json ratios.png coverage_families.png; do
    [[ -s "$work/suite/$f" ]] || { echo "error: the suite run wrote no $f" >&2; exit 1; }
  done
fi
own_cmd="gvdtg bench --suite $suite --config bench/suites/configs/own-path.yaml --seeds $own_seeds --jobs 2 --out DIR/suite-own-path"
if [[ -n "$own_seeds" ]]; then
  [[ "$suite" != none ]] || { echo "error: --own-path needs a suite (--suite NAME)" >&2; exit 2; }
  echo "make-results: suite '$suite' with own paths (seeds $own_seeds) into $work/suite-own-path" >&2
  "$bin" bench --suite "$suite" --config bench/suites/configs/own-path.yaml --seeds "$own_seeds" --jobs 2 \
    --out "$work/suite-own-path" >&2
fi
sweep sim "$sim_maps" 1-10
sweep real "$real_maps" 1-5
for s in sim real; do
  for f in table.md results.csv coverage.png trajectories.png; do
    [[ -s "$work/$s/$f" ]] || { echo "error: the '$s' sweep wrote no $f" >&2; exit 1; }
  done
done

# Motion summary from results.csv (columns looked up by name): per map and planner, over all runs,
# the mean average speed and the mean share of the run's time spent turning in place.
# With ALL=1 the runs of all maps are pooled per planner.
motion() {
  awk -F, -v all="${ALL:-0}" '
    FNR == 1 { delete c; for (i = 1; i <= NF; ++i) c[$i] = i; next }
    { k = (all ? "all maps" : $c["map"]) " | " $c["planner"]
      if (!(k in n)) order[++m] = k
      n[k]++; v[k] += $c["average_speed_mps"]
      if ($c["time_s"] > 0 && $c["turning_in_place_s"] != "") { tn[k]++; t[k] += $c["turning_in_place_s"] / $c["time_s"] } }
    END { for (j = 1; j <= m; ++j) { k = order[j]
            printf "| %s | %d | %.2f | %s |\n", k, n[k], v[k] / n[k], tn[k] ? sprintf("%.1f %%", 100 * t[k] / tn[k]) : "–" } }
  ' "$@"
}
# End reasons per map and planner, over all runs.
ends() {
  awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    { k = $c["map"] " | " $c["planner"]
      if (!(k in n)) order[++m] = k
      n[k]++; e[k, $c["end_reason"]]++ }
    END { split("coverage_reached time_limit stuck no_frontier collision", r, " ")
          for (j = 1; j <= m; ++j) { k = order[j]; printf "| %s |", k
            for (x = 1; x <= 5; ++x) printf " %d |", e[k, r[x]]
            printf "\n" } }
  ' "$1"
}
demote() { sed 's/^### /#### /; s/^## /### /' "$1"; }
# The suite section of the suite run's table.md (from its "## Suite" heading on), one level down.
suite_section() {
  [[ "$suite" != none ]] || return 0
  printf '## Suite `%s` (%s)\n\n' "$suite" "bench/suites/$suite.yaml, definitions in docs/bench.md"
  sed -n '/^## Suite/,$p' "$work/suite/table.md" | tail -n +2 | sed 's/^### /#### /'
  printf '\n![time ratio per map](img/results/suite_ratios.png)\n\n![coverage per family](img/results/suite_coverage_families.png)\n'
}
# Before/after, per planner, against the --before folder.
before_section() {
  [[ -n "$before" ]] || return 0
  local was
  was=$(cat "$before/commit.txt" 2>/dev/null || echo "unknown")
  printf '## Before / after\n\nThe same commands at commit `%s` (before) and `%s` (after); time ratios are after / before of\n' "$was" "$commit"
  printf 'the median time per map (a failed run counts as its time limit), their geometric mean over\nmaps with a bootstrap interval; speed and turning are means over runs, turning in place as the\nmetrics.json of each commit defines it (docs/simulator.md, "Metrics", at that commit).\n\n'
  if [[ "$suite" != none ]]; then
    printf '### Suite `%s`\n\n' "$suite"
    python3 scripts/compare-runs.py "$before/suite" "$work/suite" --summary
    printf '\n'
  fi
  printf '### S1–S4 (seeds 1–10)\n\n'
  python3 scripts/compare-runs.py "$before/sim" "$work/sim" --summary
  printf '\n'
}
# planner_path against own_path on the seeds both suite runs hold.
navigation_section() {
  [[ -n "$own_seeds" ]] || return 0
  printf '## Navigation modes (suite `%s`, seeds %s)\n\n' "$suite" "$own_seeds"
  printf 'Before = every planner drives its own path (`planner_path`, the headline tables); after = the\n'
  printf 'simulator plans its own path to each goal (`own_path`, docs/simulator.md):\n\n```sh\n%s\n```\n\n' "$own_cmd"
  python3 scripts/compare-runs.py "$work/suite" "$work/suite-own-path" --summary
  printf '\n'
}
ratio_col=$(grep -o -m1 'Distance / [a-z]*' "$work/sim/table.md" || echo "Distance / reference")

mkdir -p docs/img/results
if [[ "$suite" != none ]]; then
  cp "$work/suite/ratios.png" docs/img/results/.suite_ratios.png.tmp
  cp "$work/suite/coverage_families.png" docs/img/results/.suite_coverage_families.png.tmp
fi
for s in sim real; do
  for f in coverage trajectories; do
    cp "$work/$s/$f.png" "docs/img/results/.${s}_$f.png.tmp"
  done
done

{
  cat <<EOF
# Results

Generated by \`scripts/make-results.sh\`; do not edit by hand, run the script again.

- commit: \`$commit\`
- machine: $machine
- date: $started; wall time: $wall_suite s (suite $suite), $wall_sim s (S1–S4), $wall_real s (real maps)
- commands (from the repository root; DIR a fresh folder):

\`\`\`sh
$suite_cmd
$sim_cmd
$real_cmd
\`\`\`

Every run is one simulated episode (docs/simulator.md) with default parameters; the seed also
seeds the lidar noise. A run succeeds when it reaches the coverage target (95 % of the reachable
free cells) within the map's time limit without a collision. Time and distance are means over the
successful runs; "$ratio_col" is the mean distance of the successful runs divided by the
length of the known-map reference tour (docs/bench.md), which is a heuristic reference, not a
lower bound. Planning times are wall-clock and depend on the machine;
everything else is deterministic.

$(suite_section)

$(before_section)

$(navigation_section)

## S1–S4 (seeds 1–10)

$(demote "$work/sim/table.md")

![coverage over time, S1–S4](img/results/sim_coverage.png)

![trajectories, seed 1](img/results/sim_trajectories.png)

## Shared real maps (seeds 1–5)

houseexpo_0a1b29, tuw_cave and aws_small_warehouse (maps/SOURCES.md); their time limit is
computed from their free area (docs/bench.md).

$(demote "$work/real/table.md")

![coverage over time, real maps](img/results/real_coverage.png)

![trajectories, seed 1](img/results/real_trajectories.png)

## Motion

Over all runs of both sweeps (failures included), from results.csv: the mean of each run's
average speed (the simulated robot's top speed is 0.30 m/s) and the mean share of each run's time
spent turning in place.

| Map | Planner | Runs | Average speed (m/s) | Time turning in place |
|---|---|---:|---:|---:|
$(motion "$work/sim/results.csv")
$(motion "$work/real/results.csv")
$(ALL=1 motion "$work/sim/results.csv" "$work/real/results.csv")

## End reasons

Over all runs of both sweeps, from results.csv (docs/simulator.md): \`stuck\` means frontiers were
left that the planner could not reach, \`no_frontier\` that it found none left before the
coverage target.

| Map | Planner | coverage_reached | time_limit | stuck | no_frontier | collision |
|---|---|---:|---:|---:|---:|---:|
$(ends "$work/sim/results.csv")
$(ends "$work/real/results.csv")
EOF
} > "$work/RESULTS.md"

if [[ "$suite" != none ]]; then
  mv docs/img/results/.suite_ratios.png.tmp docs/img/results/suite_ratios.png
  mv docs/img/results/.suite_coverage_families.png.tmp docs/img/results/suite_coverage_families.png
fi
for s in sim real; do
  for f in coverage trajectories; do
    mv "docs/img/results/.${s}_$f.png.tmp" "docs/img/results/${s}_$f.png"
  done
done
cp "$work/RESULTS.md" "$tmp_md"
mv "$tmp_md" docs/RESULTS.md
echo "make-results: wrote docs/RESULTS.md and docs/img/results/ (commit $commit)" >&2
