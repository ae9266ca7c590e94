#!/usr/bin/python3
"""The model-variant table at xi = 1, 30 sigma0, N = 500 (docs/results.md, The remaining gap).

    /usr/bin/python3 tools/model_variants_table.py [--out docs/data/model_variants_xi1_n500.csv]

Reads the complete runs of results/model_variants/n500/runs_n500/runs/seed<S>_<VARIANT>/ (the
default is seed<S>_stress30), combines the seeds of each variant (tools/seed_statistics.py), and
gives each variant's difference from the default in combined standard errors. phi_J is WC's Eq. 1
for the measured viscosity (phi_m on the plateau). Prints a markdown table, writes the CSV.
"""
import argparse
import json
import math
import re
from pathlib import Path

from seed_statistics import combine, jamming_fraction, mean_sem, write_csv

ROOT = Path(__file__).resolve().parent.parent
RUNS = ROOT / "results" / "model_variants" / "n500" / "runs_n500" / "runs"
PHI = 0.53
LABELS = {
    "stress30": "default",
    "hysteresis1e-06": "no hysteresis band (1e-6 for 1e-2)",
    "tangential_stiffness10000": "k_t = k_n (for 0.5 k_n)",
    "delta0.01": "lubrication delta 1e-2 (for 1e-3)",
    "max_gap0.25": "lubrication cutoff 0.25 (for 0.5)",
    "tangential_stiffness2857.142857142857": "k_t = 2/7 k_n (LAMMPS's gran/hooke default)",
    "contact_relaxation_time0.001": "LF-DEM's contact dashpot in contact (relaxation time 1e-3)",
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs" / "data" / "model_variants_xi1_n500.csv"))
    args = parser.parse_args()
    groups = {}
    for run in sorted(RUNS.glob("seed*_*")):
        m = re.fullmatch(r"seed(\d+)_(.+)", run.name)
        path = run / "summary.json"
        if not m or not path.is_file():
            continue
        s = json.loads(path.read_text())
        if s.get("status") == "complete":
            groups.setdefault(m.group(2), []).append(s)
    if "stress30" not in groups:
        raise SystemExit(f"model_variants_table: no complete default run in {RUNS}")
    rows = []
    for variant in [v for v in LABELS if v in groups] + sorted(set(groups) - set(LABELS)):
        summaries = groups[variant]
        row = {"variant": variant, "label": LABELS.get(variant, variant), "seeds": len(summaries)}
        for key in ("eta_r", "f", "Z"):
            row[key], row[key + "_sem"] = combine([mean_sem(s, key) for s in summaries])
        row["phi_J"], row["phi_J_sem"] = jamming_fraction(PHI, row["eta_r"], row["eta_r_sem"])
        row["steady_runs"] = sum(1 for s in summaries if s.get("steady_state", {}).get("steady"))
        rows.append(row)
    default = rows[0]
    for r in rows:
        r["eta_r_change_in_errors"] = (r["eta_r"] - default["eta_r"]) / math.hypot(
            r["eta_r_sem"], default["eta_r_sem"]) if r is not default else 0.0
    print("| variant | seeds | eta_r | against the default | f | Z | phi_J | steady |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        change = "–" if r is default else f"{r['eta_r_change_in_errors']:+.1f} se"
        print(f"| {r['label']} | {r['seeds']} | {r['eta_r']:.1f} ± {r['eta_r_sem']:.1f} | {change}"
              f" | {r['f']:.3f} ± {r['f_sem']:.3f} | {r['Z']:.2f} ± {r['Z_sem']:.2f}"
              f" | {r['phi_J']:.4f} ± {r['phi_J_sem']:.4f} | {r['steady_runs']} of {r['seeds']} |")
    write_csv(args.out, rows)


if __name__ == "__main__":
    main()
