#!/usr/bin/env python3
"""A campaign's flow curve with some of its points replaced by runs made again.

    /usr/bin/python3 tools/merge_flowcurves.py BASE.csv REPLACEMENT.csv [REPLACEMENT.csv ...] OUT.csv

BASE and each REPLACEMENT are `thicken sweep ... --collect` flow curves (flowcurve.csv). Every row
of BASE whose run name is in a REPLACEMENT is replaced by that row, the later REPLACEMENT winning;
a REPLACEMENT's other rows are added. OUT has the last REPLACEMENT's columns (a newer thicken's
extra ones are left empty in older rows). OUT must not exist; `thicken analyze OUT.csv --out DIR`
then fits the merged curve.
"""
import csv
import os
import sys


def read(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        return list(reader.fieldnames or []), list(reader)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    base_path, replacement_paths, out_path = sys.argv[1], sys.argv[2:-1], sys.argv[-1]
    if os.path.exists(out_path):
        sys.exit(f"merge_flowcurves: {out_path} exists; name a new file")
    fields, rows = read(base_path)
    base_runs, replaced = {row["run"] for row in rows}, set()
    for path in replacement_paths:
        new_fields, new_rows = read(path)
        if set(fields) - set(new_fields):
            sys.exit(f"merge_flowcurves: {path} lacks columns of the rows before it: "
                     f"{sorted(set(fields) - set(new_fields))}")
        fields = new_fields
        replacement = {row["run"]: row for row in new_rows}
        replaced |= base_runs & replacement.keys()
        rows = [replacement.pop(row["run"], row) for row in rows] + list(replacement.values())
    # A newer thicken may write more columns (left empty in older rows).
    for row in rows:
        for field in fields:
            row.setdefault(field, "")
    with open(out_path, "x", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(f"merge_flowcurves: {out_path}: {len(rows)} runs, {len(replaced)} of {base_path}'s replaced")


if __name__ == "__main__":
    main()
