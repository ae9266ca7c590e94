#!/usr/bin/env python3
"""The paper's identity: xi = 0 at sigma against xi = 1 at sigma / alpha^2 (docs/results.md).

    /usr/bin/python3 tools/species_identity_table.py [--out docs/data/species_identity_n2000.csv]
        [--xi0 RUNS] [--xi1 RUNS]

With the same F* for both sizes, a suspension of large spheres (radius a_L = a / alpha) at stress
sigma sees the forces F* sees in one of small spheres at sigma / alpha^2: the two one-species
curves are one curve in sigma / alpha^2 (alpha = 0.25, so 16 sigma). Pairs the complete runs of
results/species_scaling/xi0/runs/stress<X> (N = 2000, xi = 0) with those of
results/coulomb_bound/xi1_mu_fn_minus_fstar/runs/stress<16 X> (N = 2000, xi = 1), both under the
default model with the same protocol: strain 2.5 from a start pre-sheared by strain 1 at
0.1 sigma0 x alpha^2 of their own scale, averaged over [1, 2.5]. For eta_r and f it prints each
value with its standard error and their difference in combined standard errors, and writes the
CSV.
"""
import argparse
import json
import math
from pathlib import Path

from seed_statistics import mean_sem, write_csv

ROOT = Path(__file__).resolve().parent.parent
ALPHA = 0.25
XI0 = ROOT / "results" / "species_scaling" / "xi0" / "runs"
XI1 = ROOT / "results" / "coulomb_bound" / "xi1_mu_fn_minus_fstar" / "runs"


def complete_runs(directory):
    """{stress: summary} of the complete runs under directory."""
    out = {}
    for r in sorted(directory.glob("stress*")):
        path = r / "summary.json"
        if path.is_file():
            s = json.loads(path.read_text())
            if s.get("status") == "complete":
                out[float(r.name[len("stress"):])] = s
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs" / "data" / "species_identity_n2000.csv"))
    parser.add_argument("--xi0", default=str(XI0), help="the xi = 0 runs' directory")
    parser.add_argument("--xi1", default=str(XI1), help="the xi = 1 runs' directory")
    args = parser.parse_args()
    small = complete_runs(Path(args.xi1))
    rows = []
    for stress, large in sorted(complete_runs(Path(args.xi0)).items()):
        scaled = stress / ALPHA ** 2
        match = next((s for x, s in small.items() if math.isclose(x, scaled, rel_tol=1e-9)), None)
        if match is None:
            continue
        row = {"sigma_xi0": stress, "sigma_scaled": scaled}
        for key in ("eta_r", "f"):
            m0, e0 = mean_sem(large, key)
            m1, e1 = mean_sem(match, key)
            combined = math.hypot(e0, e1)
            row.update({f"{key}_xi0": m0, f"{key}_xi0_sem": e0, f"{key}_xi1": m1,
                        f"{key}_xi1_sem": e1,
                        f"{key}_difference_in_sem": (m0 - m1) / combined if combined > 0 else 0.0})
        rows.append(row)
    if not rows:
        print("no xi = 0 run is complete with its xi = 1 partner")
        return
    print("| sigma/sigma0 (xi = 0) | sigma / alpha^2 | eta_r xi = 0 | eta_r xi = 1 | difference |"
          " f xi = 0 | f xi = 1 | difference |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['sigma_xi0']:g} | {r['sigma_scaled']:g}"
              f" | {r['eta_r_xi0']:.1f} ± {r['eta_r_xi0_sem']:.1f}"
              f" | {r['eta_r_xi1']:.1f} ± {r['eta_r_xi1_sem']:.1f}"
              f" | {r['eta_r_difference_in_sem']:+.1f} se"
              f" | {r['f_xi0']:.3f} ± {r['f_xi0_sem']:.3f}"
              f" | {r['f_xi1']:.3f} ± {r['f_xi1_sem']:.3f}"
              f" | {r['f_difference_in_sem']:+.1f} se |")
    write_csv(args.out, rows)


if __name__ == "__main__":
    main()
