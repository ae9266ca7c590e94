"""BDF at several rtol against the fixed-step baseline (Euler at LF-DEM's disp_max = 1e-3) at the
campaign points where the default is the dearer: the protocol of bench/default_against_euler.py
(each point from its final state under its own scene, a short strain, a run's fixed cost taken
off), one row per point and setting, the settings of a point in turn. A figure printer, not a test
(docs/performance.md, "Against the fixed-step baseline over the campaign grid").

    /usr/bin/python3 bench/looser_rtol_against_euler.py \\
        --where-dearer docs/data/default_against_euler_campaign_grid.csv \\
        [--thicken build/thicken] [--rtol 1e-3 3e-3 1e-2] [--strain 0.02] [--csv OUT.csv]

--where-dearer takes the points whose cpu_ratio exceeds 1 in a table of
bench/default_against_euler.py.
"""
import argparse
import csv
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import default_against_euler as grid_run  # noqa: E402


def dearer_points(path):
    """(xi, stress) of the rows of a default-against-Euler table whose cpu_ratio exceeds 1."""
    with open(path) as f:
        return {(float(r["xi"]), float(r["stress"])) for r in csv.DictReader(f)
                if float(r["cpu_ratio"]) > 1.0}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--where-dearer", required=True, help="a table of default_against_euler.py")
    p.add_argument("--thicken", default=os.path.join(grid_run.ROOT, "build", "thicken"))
    p.add_argument("--rtol", nargs="+", default=["1e-3", "3e-3", "1e-2"])
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--csv", help="also write the table here (must not exist)")
    args = p.parse_args()
    if args.csv and os.path.exists(args.csv):
        sys.exit(f"looser_rtol_against_euler: --csv {args.csv} exists; pick a new file")
    for r in args.rtol:
        try:
            if not 0.0 < float(r) < 1.0:
                raise ValueError
        except ValueError:
            sys.exit(f"looser_rtol_against_euler: --rtol {r}; a number in (0, 1) is allowed")
    points = dearer_points(args.where_dearer)
    if not points:
        sys.exit(f"looser_rtol_against_euler: no row of {args.where_dearer} has cpu_ratio > 1")
    sides = {f"bdf_{r}": f'[integrator]\nmethod = "bdf"\nrtol = {float(r):g}' for r in args.rtol}
    sides["euler"] = '[integrator]\nmethod = "euler"\ndisp_max = 1e-3'
    table = grid_run.Table(["xi", "stress", "side", "cpu_per_strain", "steps", "eta_r",
                            "eta_r_sem", "f", "f_sem"])
    with tempfile.TemporaryDirectory(prefix="looser_rtol_against_euler.") as tmp:
        for k, (xi, stress, scene, final) in enumerate(grid_run.grid({x for x, _ in points})):
            if (xi, stress) not in points:
                continue
            for side, integrator in sides.items():
                text = grid_run.scene_text(scene, final, args.strain, integrator)
                cpu, summary = grid_run.run(args.thicken, text, os.path.join(tmp, f"{k}_{side}"))
                text = grid_run.scene_text(scene, final, grid_run.FIXED_STRAIN, integrator)
                fixed, _ = grid_run.run(args.thicken, text, os.path.join(tmp, f"{k}_{side}_fixed"))
                table.add({"xi": xi, "stress": stress, "side": side,
                           "cpu_per_strain": f"{(cpu - fixed) / (args.strain - grid_run.FIXED_STRAIN):.4g}",
                           "steps": summary["solver"]["steps"],
                           "eta_r": f"{summary['eta_r']['mean']:.5g}",
                           "eta_r_sem": f"{summary['eta_r']['sem']:.3g}",
                           "f": f"{summary['f']['mean']:.5g}", "f_sem": f"{summary['f']['sem']:.3g}"})
    table.save(args.csv)


if __name__ == "__main__":
    main()
