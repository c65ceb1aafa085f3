#!/usr/bin/env bash
# The fault table of docs/RELIABILITY.md: each fault class alone on the `dev` suite, beside a run
# without faults, then the table (runs, successes, static collisions, mover contacts per hour,
# time cost against no faults) written between the fault-table markers of docs/RELIABILITY.md.
#
#   scripts/fault-table.sh [--seeds 1-3] [--planners gvdtg] [--jobs 1] [--out build/fault-table]
#                          [--gvdtg build/apps/gvdtg/gvdtg] [--rerun CLASS,...] [--no-write]
#                          [--contact-planners nearest-frontier,explore-lite]
#
# A second table compares mover contacts per hour: `movers` on the same suite and seeds for
# --planners and each of --contact-planners (empty: none; --rerun movers-others runs them afresh).
#
# A class whose folder under --out exists is not run again (the bench resumes runs by key) unless
# --rerun names it: its folder is deleted and its runs made afresh.
#
# Every run, with or without faults, stands up to 120 s when its planner answers Stuck
# (sim.episode.stuck_wait_s): a closed door or a person may be what blocks the way.
set -euo pipefail
cd "$(dirname "$0")/.."

seeds=1-3
planners=gvdtg
jobs=1
out=build/fault-table
gvdtg=build/apps/gvdtg/gvdtg
write=1
rerun=""
contact_planners=nearest-frontier,explore-lite
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --planners) planners=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --gvdtg) gvdtg=$2; shift 2 ;;
    --rerun) rerun=$2; shift 2 ;;
    --no-write) write=0; shift ;;
    --contact-planners) contact_planners=$2; shift 2 ;;
    *) echo "error: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[[ -x "$gvdtg" ]] || { echo "error: no gvdtg binary at '$gvdtg' (build first, or pass --gvdtg)" >&2; exit 2; }

classes=(none dropouts slow-maps movers doors pose-drift all)
mkdir -p "$out"
config="$out/faults.yaml"
printf 'sim:\n  episode:\n    stuck_wait_s: 120\n' > "$config"
for c in "${classes[@]}"; do
  flags=()
  [[ "$c" != none ]] && flags=(--faults "$c")
  [[ ",$rerun," == *",$c,"* ]] && rm -rf "${out:?}/$c"
  echo "fault-table: $c" >&2
  "$gvdtg" bench --suite dev --planners "$planners" --seeds "$seeds" --jobs "$jobs" --config "$config" \
    --quiet "${flags[@]}" --out "$out/$c" > /dev/null
done

if [[ -n "$contact_planners" ]]; then
  [[ ",$rerun," == *",movers-others,"* ]] && rm -rf "${out:?}/movers-others"
  echo "fault-table: movers for $contact_planners" >&2
  "$gvdtg" bench --suite dev --planners "$contact_planners" --seeds "$seeds" --jobs "$jobs" --config "$config" \
    --quiet --faults movers --out "$out/movers-others" > /dev/null
fi
python3 - "$out" "$write" "$seeds" "$planners" "$contact_planners" "${classes[@]}" <<'PY'
import glob, json, math, os, statistics, sys

out, write, seeds, planners, contact_planners = sys.argv[1], sys.argv[2] == "1", sys.argv[3], sys.argv[4], sys.argv[5]
classes = sys.argv[6:]

def runs(cls):
    rows = {}
    for path in glob.glob(os.path.join(out, cls, "*", "*", "*", "metrics.json")):
        m = json.load(open(path))
        rows[(m["map"], m["planner"], m["seed"])] = m
    return rows

def poisson_interval(k, hours):
    # Exact (Garwood) 95 % bounds by bisection on the Poisson tails: no SciPy needed.
    def cdf(n, mu):
        term, total = math.exp(-mu), 0.0
        for i in range(n + 1):
            if i > 0:
                term *= mu / i
            total += term
        return total
    def solve(go_higher, lo, hi):
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if go_higher(mid) else (lo, mid)
        return 0.5 * (lo + hi)
    lower = 0.0 if k == 0 else solve(lambda mu: 1.0 - cdf(k - 1, mu) < 0.025, 0.0, 10.0 * k + 10)
    upper = solve(lambda mu: cdf(k, mu) > 0.025, 0.0, 10.0 * k + 20)
    return lower / hours, upper / hours

def premature(m):
    return m["end_reason"] in ("stuck", "no_frontier") and not m["success"] and \
        m["exploration_time_s"] < m["time_limit_s"] - 1e-6

base = runs("none")
lines = [
    "| faults | runs | successes | kept (of the no-fault successes) | static collisions | premature ends "
    "| mover contacts / h (95 %) | time vs no faults (median) |",
    "|---|---|---|---|---|---|---|---|",
]
for cls in classes:
    r = runs(cls)
    n = len(r)
    ok = sum(m["success"] for m in r.values())
    base_ok = [k for k, m in base.items() if m["success"]]
    kept = sum(1 for k in base_ok if k in r and r[k]["success"])
    coll = sum(1 for m in r.values() if m["collisions"] > 0)
    prem = sum(1 for m in r.values() if premature(m))
    hours = sum(m["exploration_time_s"] for m in r.values()) / 3600.0
    if cls in ("movers", "all"):
        k = sum(m.get("mover_contacts", 0) for m in r.values())
        lo, hi = poisson_interval(k, hours)
        contacts = f"{k / hours:.2f} ({lo:.2f}-{hi:.2f}), {k} in {hours:.1f} h"
    else:
        contacts = "-"
    ratios = [r[k]["exploration_time_s"] / base[k]["exploration_time_s"]
              for k in base_ok if k in r and r[k]["success"]]
    cost = f"{statistics.median(ratios):.3f} ({len(ratios)} pairs)" if ratios else "-"
    share = f"{kept}/{len(base_ok)} ({100.0 * kept / len(base_ok):.0f} %)" if base_ok else "-"
    lines.append(f"| {cls} | {n} | {ok} | {share} | {coll} | {prem} | {contacts} | {cost} |")
table = "\n".join(lines)
if contact_planners:
    # Mover contacts per planner: the first table's `movers` runs and the other planners' own.
    both = dict(runs("movers"))
    both.update(runs("movers-others"))
    table += ("\n\nMover contacts per planner (`movers`, the same maps and seeds):\n\n"
              "| planner | runs | successes | contacts | hours | contacts / h (95 %) |\n|---|---|---|---|---|---|")
    for name in planners.split(",") + contact_planners.split(","):
        r = [m for (mp, pl, sd), m in both.items() if pl == name]
        if not r:
            continue
        k = sum(m.get("mover_contacts", 0) for m in r)
        hours = sum(m["exploration_time_s"] for m in r) / 3600.0
        lo, hi = poisson_interval(k, hours)
        table += (f"\n| {name} | {len(r)} | {sum(m['success'] for m in r)} | {k} | {hours:.1f} | "
                  f"{k / hours:.2f} ({lo:.2f}-{hi:.2f}) |")
print(table)
if write:
    path = "docs/RELIABILITY.md"
    text = open(path).read()
    begin, end = "<!-- fault-table:begin -->", "<!-- fault-table:end -->"
    block = (f"{begin}\n`scripts/fault-table.sh`: suite `dev`, planners {planners}, seeds {seeds}, "
             f"sim.episode.stuck_wait_s 120 in every row, each class with its defaults.\n\n{table}\n{end}")
    if begin in text:
        text = text[:text.index(begin)] + block + text[text.index(end) + len(end):]
    else:
        text = text.rstrip("\n") + "\n\n## Faults\n\n" + block + "\n"
    open(path, "w").write(text)
    print(f"-> {path}", file=sys.stderr)
PY
