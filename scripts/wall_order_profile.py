#!/usr/bin/env python3
"""The order at the walls against the distance from them, pooled over the seeds of each point of a study.

usage: wall_order_profile.py STUDY_OUT [STUDY_OUT ...] [--bands 1,2,3]

For every point of the study folders (their finished members pooled by the values of the varied fields), the
fraction of cubes lying with a face within the alignment angle of the wall's plane, in bands of distance of
the cube centres from the side walls and from the floor (in cube sides a; the last band runs to the bed's
top), from each member's `wall_order` in `summary.json`: the cubes of a band are pooled over the members, so
each band's fraction is that of all its cubes. Also printed: the cubes in each band, and the fraction random
orientations give. Only the standard library is used.
"""
import argparse
import json
from pathlib import Path

from study_members import members_by_point, point_order, study_name


def pooled_bands(members, wall, edges):
    """Aligned cubes and cubes in each band [edges[i], edges[i+1]) (in a) over the members."""
    aligned, cubes = [0.0] * (len(edges) - 1), [0] * (len(edges) - 1)
    for folder, job in members:
        profile = json.load(open(folder / "summary.json"))["wall_order"][wall]
        a = job["particle"]["side"]
        for d, fraction, n in zip(profile["distance"], profile["aligned"], profile["cubes"]):
            if not n:
                continue  # an empty layer has no fraction
            for b in range(len(edges) - 1):
                if edges[b] <= d / a < edges[b + 1]:
                    aligned[b] += fraction * n
                    cubes[b] += n
    return aligned, cubes


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="+", type=Path, help="study output folders")
    parser.add_argument("--bands", default="1,2,3", help="band edges in a, after 0 (default 1,2,3)")
    args = parser.parse_args()
    edges = [0.0] + [float(x) for x in args.bands.split(",")] + [float("inf")]
    groups, fields = members_by_point(args.out)
    first = next(iter(groups.values()))[0][0]
    random = json.load(open(first / "summary.json"))["wall_order"]["aligned_random"]
    labels = [f"{edges[b]:g}-{edges[b + 1]:g}a" for b in range(len(edges) - 1)]
    labels[-1] = f">{edges[-2]:g}a"
    print(f"{', '.join(study_name(out) for out in args.out)}: fraction of cubes with a face on the wall's plane "
          f"by distance of their centres from it (random orientations: {random:.3f}); cubes in brackets")
    print("\t".join(fields + ["n", "wall"] + labels))
    for key in sorted(groups, key=point_order):
        for wall in ("side", "floor"):
            aligned, cubes = pooled_bands(groups[key], wall, edges)
            cols = [f"{aligned[b] / cubes[b]:.2f} ({cubes[b]})" if cubes[b] else "-" for b in range(len(cubes))]
            print("\t".join(list(key) + [str(len(groups[key])), wall] + cols))


if __name__ == "__main__":
    main()
