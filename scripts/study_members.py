"""The finished members of study output folders, grouped by their point (the values of the varied fields).

Shared by the scripts that measure a study's members again from their files (standard library only).
"""
import csv
import json


def study_name(out):
    return json.load(open(out / "study.json"))["name"]


def members_by_point(outs):
    """{point: [(member folder, its job)]} over every finished member of the folders, and the varied fields.

    Members of several studies with the same varied fields and values are pooled (e.g. seeds 1-3 and 4-6).
    """
    groups, fields = {}, []
    for out in outs:
        members = list(csv.DictReader(open(out / "members.csv")))
        fields = [k for k in members[0] if "." in k]  # the varied job fields, e.g. vibration.gamma
        for m in members:
            if m["status"] != "done":
                continue
            folder = out / "members" / m["name"]
            job = json.load(open(folder / "job.json"))
            groups.setdefault(tuple(m[f] for f in fields), []).append((folder, job))
    return groups, fields


def point_order(key):
    """Sort points by their values as numbers where they are numbers."""
    return [float(v) if v.replace(".", "", 1).isdigit() else v for v in key]
