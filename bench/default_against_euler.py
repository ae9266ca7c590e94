#!/usr/bin/python3
"""The default integrator against the fixed-step baseline (Euler at LF-DEM's disp_max = 1e-3) over
the campaign's grid: every stress of results/guy2020 for the compositions asked, each run from
that point's final (steady) state under its own scene, a short strain, one run at a time. Prints
CPU seconds per unit strain of both and their ratio, and the window means of eta_r and f with
their standard errors, as CSV. A figure printer, not a test (docs/performance.md, "Against the
fixed-step baseline over the campaign grid").

    /usr/bin/python3 bench/default_against_euler.py [--thicken build/thicken] [--xi 0 0.2 1]
        [--strain 0.02] [--disp-max 1e-3] [--csv OUT.csv]

A run's fixed cost (start-up, first factorisation) is measured by a run of strain 1e-4 from the
same state and taken off before dividing by the strain.
"""
import argparse
import csv
import json
import os
import re
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CAMPAIGN = os.path.join(ROOT, "results", "guy2020")
FIXED_STRAIN = 1e-4
sys.path.insert(0, HERE)
from campaign_estimate import cpu_run  # noqa: E402


def grid(xis):
    """(xi, stress, scene path, final state) of every finished campaign point, by xi then stress."""
    points = []
    for name in os.listdir(os.path.join(CAMPAIGN, "runs")):
        m = re.fullmatch(r"xi([0-9.]+)_stress([0-9.e-]+)", name)
        final = os.path.join(CAMPAIGN, "runs", name, "final.xyz")
        if not m or float(m.group(1)) not in xis or not os.path.exists(final):
            continue
        points.append((float(m.group(1)), float(m.group(2)),
                       os.path.join(CAMPAIGN, "scenes", name + ".toml"), final))
    return sorted(points)


def scene_text(scene, final, strain, integrator):
    """The point's scene from its final state, a short strain averaged over all of it."""
    with open(scene) as f:
        text = f.read()
    text = re.sub(r'^file = .*$', f'file = "{final}"', text, flags=re.M)
    text = re.sub(r'^strain = .*$', f'strain = {strain:g}', text, flags=re.M)
    text = re.sub(r'^average_from = .*$', 'average_from = 0.0', text, flags=re.M)
    text = re.sub(r'^output_interval = .*$', f'output_interval = {strain / 10:g}', text,
                  flags=re.M)
    if integrator:
        text = re.sub(r'\[integrator\][^\[]*', integrator + "\n\n", text, flags=re.S)
    return text


class Table:
    """Rows (dicts) printed as CSV as they come, and kept to be written to a file at the end."""

    def __init__(self, fields):
        self.fields, self.rows = fields, []
        self.out = csv.DictWriter(sys.stdout, fieldnames=fields, lineterminator="\n")
        self.out.writeheader()

    def add(self, row):
        self.out.writerow(row)
        sys.stdout.flush()
        self.rows.append(row)

    def save(self, path):
        """Writes the rows to path (which must not exist), if one is given."""
        if not path:
            return
        with open(path, "x", newline="") as f:
            out = csv.DictWriter(f, fieldnames=self.fields, lineterminator="\n")
            out.writeheader()
            out.writerows(self.rows)


def run(thicken, text, workdir):
    """(CPU s of the child, its summary) of one scene (bench/campaign_estimate.py runs it)."""
    cpu, out = cpu_run(thicken, text, workdir)
    with open(os.path.join(out, "summary.json")) as f:
        return cpu, json.load(f)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--xi", type=float, nargs="+", default=[0.0, 0.2, 1.0])
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--disp-max", type=float, default=1e-3)
    p.add_argument("--csv", help="also write the table here (must not exist)")
    args = p.parse_args()
    if args.csv and os.path.exists(args.csv):
        sys.exit(f"default_against_euler: --csv {args.csv} exists; pick a new file")
    sides = {"default": None,  # the campaign scene's own integrator
             "euler": f'[integrator]\nmethod = "euler"\ndisp_max = {args.disp_max:g}'}
    fields = ["xi", "stress"]
    for side in sides:
        fields += [f"{side}_cpu_per_strain", f"{side}_steps", f"{side}_eta_r", f"{side}_eta_r_sem",
                   f"{side}_f", f"{side}_f_sem"]
    fields += ["cpu_ratio", "eta_r_difference_in_sem", "f_difference_in_sem"]
    table = Table(fields)
    with tempfile.TemporaryDirectory(prefix="default_against_euler.") as tmp:
        for k, (xi, stress, scene, final) in enumerate(grid(args.xi)):
            row = {"xi": xi, "stress": stress}
            for side, integrator in sides.items():
                cpu, summary = run(args.thicken, scene_text(scene, final, args.strain, integrator),
                                   os.path.join(tmp, f"{k}_{side}"))
                fixed, _ = run(args.thicken, scene_text(scene, final, FIXED_STRAIN, integrator),
                               os.path.join(tmp, f"{k}_{side}_fixed"))
                per_strain = (cpu - fixed) / (args.strain - FIXED_STRAIN)
                row[f"{side}_cpu_per_strain"] = f"{per_strain:.4g}"
                row[f"{side}_steps"] = summary["solver"]["steps"]
                for key in ("eta_r", "f"):
                    row[f"{side}_{key}"] = f"{summary[key]['mean']:.5g}"
                    row[f"{side}_{key}_sem"] = f"{summary[key]['sem']:.3g}"
            ratio = float(row["default_cpu_per_strain"]) / float(row["euler_cpu_per_strain"])
            row["cpu_ratio"] = f"{ratio:.3g}"
            for key in ("eta_r", "f"):
                sem = (float(row[f"default_{key}_sem"]) ** 2 +
                       float(row[f"euler_{key}_sem"]) ** 2) ** 0.5
                diff = float(row[f"default_{key}"]) - float(row[f"euler_{key}"])
                row[f"{key}_difference_in_sem"] = f"{diff / sem:.2g}" if sem > 0 else "nan"
            table.add(row)
    table.save(args.csv)


if __name__ == "__main__":
    main()
