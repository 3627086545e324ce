#!/usr/bin/env python3
"""The density of vibrated beds by phase of the vibration, from the members' series.csv.

usage: density_by_phase.py STUDY_OUT [STUDY_OUT ...] [--cycles N] [--bins B]

For every finished member of the study folders (several: their members pooled by the values of the varied
fields, e.g. the seeds 1-3 and 4-6 of a point in two studies), the mean density of its records in each of B
equal parts of the vibration's cycle (default 4), over the last N cycles of the vibration (default 20); then,
for each point, the mean and sample standard deviation over its members. The phase is counted from the first
record of the vibration. Only the standard library is used.
"""
import argparse
import csv
import statistics
from pathlib import Path

from study_members import members_by_point, point_order, study_name


def phase_means(series, frequency, cycles, bins):
    rows = [r for r in csv.DictReader(open(series)) if r["phase"] == "vibrate"]
    if not rows:
        return None
    t0, t_end = float(rows[0]["time"]), float(rows[-1]["time"])
    sums = [[] for _ in range(bins)]
    for r in rows:
        t = float(r["time"])
        if t < t_end - cycles / frequency:
            continue
        sums[int(((t - t0) * frequency) % 1.0 * bins) % bins].append(float(r["density"]))
    return [statistics.mean(b) if b else float("nan") for b in sums]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="+", type=Path, help="study output folders")
    parser.add_argument("--cycles", type=float, default=20)
    parser.add_argument("--bins", type=int, default=4)
    args = parser.parse_args()
    groups, fields = members_by_point(args.out)
    names = [study_name(out) for out in args.out]
    means_by_point = {}
    for key, members in groups.items():
        for folder, job in members:
            means = phase_means(folder / "series.csv", job["vibration"]["frequency"], args.cycles, args.bins)
            if means:
                means_by_point.setdefault(key, []).append(means)
    print(f"{', '.join(names)}: density by phase (last {args.cycles:g} cycles, {args.bins} parts of a cycle)")
    print("\t".join(fields + ["n"] + [f"phase {b}/{args.bins}" for b in range(args.bins)]))
    for key in sorted(means_by_point, key=point_order):
        rows = means_by_point[key]
        cols = []
        for b in range(args.bins):
            values = [r[b] for r in rows]
            sd = statistics.stdev(values) if len(values) > 1 else 0.0
            cols.append(f"{statistics.mean(values):.3f} +- {sd:.3f}")
        print("\t".join(list(key) + [str(len(rows))] + cols))


if __name__ == "__main__":
    main()
