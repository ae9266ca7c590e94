#!/usr/bin/env python3
"""A campaign's flow curve with some of its points replaced by runs made again.

    /usr/bin/python3 tools/merge_flowcurves.py BASE.csv REPLACEMENT.csv OUT.csv

BASE and REPLACEMENT are `thicken sweep ... --collect` flow curves (flowcurve.csv). Every row of
BASE whose run name is in REPLACEMENT is replaced by that row; REPLACEMENT's other rows are
added. OUT has REPLACEMENT's columns (a newer thicken's extra ones are empty in BASE's rows). OUT must not exist; `thicken analyze OUT.csv --out DIR` then fits the merged curve.
"""
import csv
import os
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    base_path, replacement_path, out_path = sys.argv[1:]
    if os.path.exists(out_path):
        sys.exit(f"merge_flowcurves: {out_path} exists; name a new file")
    with open(base_path, newline="") as f:
        base = list(csv.DictReader(f))
    with open(replacement_path, newline="") as f:
        reader = csv.DictReader(f)
        fields = reader.fieldnames
        replacement = {row["run"]: row for row in reader}
    base_fields = list(base[0].keys()) if base else []
    if set(base_fields) - set(fields):
        sys.exit(f"merge_flowcurves: {base_path} has columns {replacement_path} lacks: "
                 f"{sorted(set(base_fields) - set(fields))}")
    # A newer thicken may write more columns (left empty in BASE's rows).
    for row in base:
        for field in fields:
            row.setdefault(field, "")
    replaced = sum(1 for row in base if row["run"] in replacement)
    rows = [replacement.pop(row["run"], row) for row in base] + list(replacement.values())
    with open(out_path, "x", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(f"merge_flowcurves: {out_path}: {len(rows)} runs, {replaced} of {base_path}'s replaced")


if __name__ == "__main__":
    main()
