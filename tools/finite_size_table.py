#!/usr/bin/env python3
"""The finite-size table: xi = 1 at sigma0 and 100 sigma0 against N (docs/results.md).

    /usr/bin/python3 tools/finite_size_table.py [--out docs/data/finite_size_xi1.csv]

Reads the complete runs of results/finite_size/n<N>[_seed<S>]/runs/stress<X>/summary.json and,
for N = 2000, results/coulomb_bound/xi1_mu_fn_minus_fstar/runs/stress<X>/summary.json (the same
protocol: strain 2.5 from a start pre-sheared by strain 1 at 0.1 sigma0, averaged over [1, 2.5]).
Seeds of one N are combined: the mean of their means, and the standard error of that mean from
the runs' own errors. phi_J = phi / (1 - eta_r^-1/2) is the jamming fraction WC's Eq. 1 gives
for the measured viscosity (phi_m on the plateau). Prints a markdown table and writes the CSV.
"""
import argparse
import json
import re
from pathlib import Path

from seed_statistics import combine, jamming_fraction, mean_sem, write_csv

ROOT = Path(__file__).resolve().parent.parent
PHI = 0.53


def runs():
    """(N, seed, stress, summary) of every complete run of the protocol."""
    found = []
    for d in sorted((ROOT / "results" / "finite_size").glob("n*")):
        m = re.fullmatch(r"n(\d+)(?:_seed(\d+))?", d.name)
        if not m or not (d / "runs").is_dir():
            continue
        for r in sorted((d / "runs").glob("stress*")):
            found.append((int(m.group(1)), int(m.group(2) or 1), float(r.name[6:]), r))
    n2000 = ROOT / "results" / "coulomb_bound" / "xi1_mu_fn_minus_fstar" / "runs"
    for stress in ("1", "100"):
        found.append((2000, 1, float(stress), n2000 / f"stress{stress}"))
    out = []
    for n, seed, stress, r in found:
        path = r / "summary.json"
        if path.is_file():
            s = json.loads(path.read_text())
            if s.get("status") == "complete":
                out.append((n, seed, stress, s))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs" / "data" / "finite_size_xi1.csv"))
    args = parser.parse_args()
    groups = {}
    for n, seed, stress, s in runs():
        groups.setdefault((stress, n), []).append(s)
    rows = []
    for (stress, n), summaries in sorted(groups.items()):
        eta, eta_sem = combine([mean_sem(s, "eta_r") for s in summaries])
        f, f_sem = combine([mean_sem(s, "f") for s in summaries])
        z, z_sem = combine([mean_sem(s, "Z") for s in summaries])
        phi_j, phi_j_sem = jamming_fraction(PHI, eta, eta_sem)
        rows.append({"sigma": stress, "N": n, "seeds": len(summaries), "eta_r": eta,
                     "eta_r_sem": eta_sem, "f": f, "f_sem": f_sem, "Z": z, "Z_sem": z_sem,
                     "phi_J": phi_j, "phi_J_sem": phi_j_sem})
    print("| sigma/sigma0 | N | seeds | eta_r | f | Z | phi_J |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['sigma']:g} | {r['N']} | {r['seeds']} | {r['eta_r']:.1f} ± {r['eta_r_sem']:.1f}"
              f" | {r['f']:.3f} ± {r['f_sem']:.3f} | {r['Z']:.2f} ± {r['Z_sem']:.2f}"
              f" | {r['phi_J']:.4f} ± {r['phi_J_sem']:.4f} |")
    write_csv(args.out, rows)


if __name__ == "__main__":
    main()
