#!/usr/bin/env python3
"""Per-stage medians of bench_replay --csv files by explored-area bin (docs/PERFORMANCE.md).

usage: area_bins.py [--bin M2 | --edges E0,E1,...] F.csv [F2.csv ...]
With several files (repeated runs of one binary), each bin shows the least of the runs' bin
medians: on a shared machine a run can only be slowed down by load, never sped up.
Standard library only.
"""
import argparse
import csv
import statistics

STAGES = ["gvd_ms", "clustering_ms", "graph_ms", "frontier_ms", "selection_ms", "plan_ms"]


def bin_medians(path, edges):
    rows = list(csv.DictReader(open(path, newline="")))
    bins = {}
    for r in rows:
        area = float(r["explored_m2"])
        for b in range(len(edges) - 1):
            if edges[b] <= area < edges[b + 1]:
                bins.setdefault(b, []).append(r)
                break
    return {b: [statistics.median(float(r[s]) for r in rs) for s in STAGES] for b, rs in bins.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", type=float, default=500.0, help="bin width [m2] (default 500)")
    ap.add_argument("--edges", help="bin edges [m2], ascending, comma-separated (instead of --bin)")
    ap.add_argument("csv", nargs="+")
    a = ap.parse_args()
    if a.edges:
        edges = [float(e) for e in a.edges.split(",")]
        if len(edges) < 2 or any(x >= y for x, y in zip(edges, edges[1:])):
            ap.error(f"--edges {a.edges}: need two or more ascending values")
    else:
        if not a.bin > 0:
            ap.error(f"--bin {a.bin}: must be > 0")
        top = max(float(r["explored_m2"]) for f in a.csv for r in csv.DictReader(open(f, newline="")))
        edges = [a.bin * k for k in range(int(top // a.bin) + 2)]
    runs = [bin_medians(f, edges) for f in a.csv]
    common = sorted(set.intersection(*(set(r) for r in runs)))
    print("| explored [m²] | " + " | ".join(s[:-3] for s in STAGES) + " |")
    print("|---" * (len(STAGES) + 1) + "|")
    for b in common:
        least = [min(r[b][i] for r in runs) for i in range(len(STAGES))]
        print(f"| {edges[b]:.0f}-{edges[b + 1]:.0f} | " + " | ".join(f"{v:.2f}" for v in least) + " |")
    first, last = common[0], common[-1]
    p = STAGES.index("plan_ms")
    f = min(r[first][p] for r in runs)
    l = min(r[last][p] for r in runs)
    print(f"plan() first -> last bin: {f:.2f} -> {l:.2f} ms ({l / f:.2f}x) over {len(runs)} run(s)")


if __name__ == "__main__":
    main()
