#!/usr/bin/env python3
"""Before/after table of two `gvdtg bench` output folders (their results.csv).

Usage: scripts/compare-runs.py BEFORE_DIR AFTER_DIR [--planners a,b,...]

Per map and planner, over the seeds both folders hold: successes, median time (a failed run
counts with its time limit, as in docs/bench.md), the after/before ratio of the median times,
and the median distance. A last row per planner gives the geometric mean of the per-map ratios.
Prints Markdown; exit 2 on a missing or malformed results.csv.
"""
import csv
import math
import statistics
import sys


def load(folder):
    path = f"{folder}/results.csv"
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"error: {path}: {e.strerror}")
    runs = {}
    for i, r in enumerate(rows, start=2):
        try:
            ok = r["success"] == "1"
            t = float(r["time_s"]) if ok else float(r["time_limit_s"])
            runs[(r["map"], r["planner"], r["seed"])] = (ok, t, float(r["distance_m"]))
        except (KeyError, ValueError) as e:
            sys.exit(f"error: {path}:{i}: bad row ({e})")
    return runs


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 2 or "-h" in argv or "--help" in argv:
        print(__doc__.strip())
        return 0 if ("-h" in argv or "--help" in argv) else 2
    only = None
    for a in argv:
        if a.startswith("--planners="):
            only = a.split("=", 1)[1].split(",")
    before, after = load(args[0]), load(args[1])
    keys = sorted(set(before) & set(after))
    if not keys:
        sys.exit("error: the two folders share no (map, planner, seed) run")
    maps = sorted({k[0] for k in keys})
    planners = [p for p in dict.fromkeys(k[1] for k in keys) if only is None or p in only]
    print("| map | planner | successes before → after | median time before → after [s] | ratio | median distance before → after [m] |")
    print("|---|---|---|---|---|---|")
    logs = {p: [] for p in planners}
    for p in planners:
        for m in maps:
            seeds = sorted({k[2] for k in keys if k[0] == m and k[1] == p}, key=int)
            if not seeds:
                continue
            b = [before[(m, p, s)] for s in seeds]
            a = [after[(m, p, s)] for s in seeds]
            tb, ta = statistics.median(x[1] for x in b), statistics.median(x[1] for x in a)
            db, da = statistics.median(x[2] for x in b), statistics.median(x[2] for x in a)
            ratio = ta / tb if tb > 0 else float("nan")
            if tb > 0:
                logs[p].append(math.log(ratio))
            print(f"| {m} | {p} | {sum(x[0] for x in b)}/{len(b)} → {sum(x[0] for x in a)}/{len(a)} "
                  f"| {tb:.1f} → {ta:.1f} | {ratio:.3f} | {db:.1f} → {da:.1f} |")
    for p in planners:
        if logs[p]:
            print(f"| **all** | {p} | | | **{math.exp(statistics.mean(logs[p])):.3f}** (geomean) | |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
