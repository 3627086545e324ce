#!/usr/bin/env python3
"""The density of vibrated beds by phase of the vibration, from the members' series.csv.

usage: density_by_phase.py STUDY_OUT [CYCLES [BINS]]

For every finished member of the study folder STUDY_OUT, the mean density of its records in each of BINS equal
parts of the vibration's cycle (default 4), over the last CYCLES cycles of the vibration (default 20); then, for
each value of the study's varied field, the mean and sample standard deviation over its members. The phase is
counted from the first record of the vibration. Only the standard library is used.
"""
import csv
import json
import statistics
import sys
from pathlib import Path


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
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    cycles = float(sys.argv[2]) if len(sys.argv) > 2 else 20
    bins = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    study = json.load(open(out / "study.json"))
    members = list(csv.DictReader(open(out / "members.csv")))
    fields = [k for k in members[0] if k not in ("member", "name", "seed", "pour", "status") and "." in k]
    groups = {}
    for m in members:
        folder = out / "members" / m["name"]
        if m["status"] != "done":
            continue
        job = json.load(open(folder / "job.json"))
        means = phase_means(folder / "series.csv", job["vibration"]["frequency"], cycles, bins)
        if means:
            groups.setdefault(tuple(m[f] for f in fields), []).append(means)
    print(f"{study['name']}: density by phase (last {cycles:g} cycles, {bins} parts of a cycle)")
    print("\t".join(fields + ["n"] + [f"phase {b}/{bins}" for b in range(bins)]))
    for key, rows in groups.items():
        cols = []
        for b in range(bins):
            values = [r[b] for r in rows]
            sd = statistics.stdev(values) if len(values) > 1 else 0.0
            cols.append(f"{statistics.mean(values):.3f} +- {sd:.3f}")
        print("\t".join(list(key) + [str(len(rows))] + cols))


if __name__ == "__main__":
    main()
