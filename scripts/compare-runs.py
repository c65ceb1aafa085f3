#!/usr/bin/env python3
"""Before/after table of two `gvdtg bench` output folders (their results.csv).

Usage: scripts/compare-runs.py BEFORE_DIR AFTER_DIR [--planners=a,b,...] [--summary]

Per map and planner, over the seeds both folders hold: successes, median time (a failed run
counts with its time limit, as in docs/bench.md), the after/before ratio of the median times,
and the median distance. A last row per planner gives the geometric mean of the per-map ratios.
With --summary, one row per planner instead: successes, collisions, the geometric mean of the
per-map time ratios with a percentile-bootstrap 95 % interval over maps (10 000 resamples, fixed
seed), mean speed and the share of time turning in place, before and after.
Prints Markdown; exit 2 on a missing or malformed results.csv.
"""
import csv
import math
import random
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
            t_run = float(r["time_s"])
            in_place = float(r["turning_in_place_s"]) / t_run if t_run > 0 and r.get("turning_in_place_s") else 0.0
            speed = float(r["distance_m"]) / t_run if t_run > 0 else 0.0
            runs[(r["map"], r["planner"], r["seed"])] = (ok, t, float(r["distance_m"]), int(r["collisions"]), speed,
                                                       in_place)
        except (KeyError, ValueError) as e:
            sys.exit(f"error: {path}:{i}: bad row ({e})")
    return runs


def geomean(xs):
    return math.exp(statistics.mean(math.log(x) for x in xs))


def bootstrap(xs, stat, resamples=10000, seed=20240601):
    rng = random.Random(seed)
    stats = sorted(stat([xs[rng.randrange(len(xs))] for _ in xs]) for _ in range(resamples))
    return stats[int(0.025 * (resamples - 1))], stats[int(0.975 * (resamples - 1))]


def summary(before, after, keys, planners, maps):
    print("| planner | runs | successes before → after | collisions before → after | time after / before "
          "(geomean over maps) [95 % CI] | mean speed before → after [m/s] | turning in place before → after |")
    print("|---|---|---|---|---|---|---|")
    for p in planners:
        ks = [k for k in keys if k[1] == p]
        ratios = []
        for m in maps:
            seeds = [k for k in ks if k[0] == m]
            if seeds:
                tb = statistics.median(before[k][1] for k in seeds)
                ta = statistics.median(after[k][1] for k in seeds)
                if tb > 0 and ta > 0:
                    ratios.append(ta / tb)
        if not ratios:
            continue
        lo, hi = bootstrap(ratios, geomean)

        def total(runs, i):
            return sum(runs[k][i] for k in ks)

        def mean(runs, i):
            return statistics.mean(runs[k][i] for k in ks)
        print(f"| {p} | {len(ks)} | {total(before, 0)} → {total(after, 0)} | {total(before, 3)} → {total(after, 3)} "
              f"| {geomean(ratios):.3f} [{lo:.3f}, {hi:.3f}] | {mean(before, 4):.3f} → {mean(after, 4):.3f} "
              f"| {100 * mean(before, 5):.1f} % → {100 * mean(after, 5):.1f} % |")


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
    if "--summary" in argv:
        summary(before, after, keys, planners, maps)
        return 0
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
