#!/usr/bin/python3
"""Why one species of large spheres costs more than one of small spheres at the same scaled
stress: runs the campaign's one-species points in matched pairs (xi = 0 at sigma, xi = 1 at
sigma / alpha^2, the same sigma a^2 / F*) from each point's final state, first at the campaign's
k_n and then with k_n scaled so that both species have the same dimensionless stiffness
k_n a / F*. Prints CPU seconds and steps per unit strain and the window means, as CSV. A figure
printer, not a test (docs/performance.md, "Why large spheres cost more").

    /usr/bin/python3 bench/matched_stress_cost.py [--thicken build/thicken]
        [--scaled-stress 1 10 100] [--strain 0.02] [--repeat 1] [--csv OUT.csv]

The two species differ only in radius (4 and 1 in units of the small radius) and the paper's k_n
is the same for all pairs, so at a matched scaled stress the one remaining dimensionless group is
k_n a / F*. A run's fixed cost (a run of strain 1e-4 from the same state) is taken off.
"""
import argparse
import os
import re
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CAMPAIGN = os.path.join(ROOT, "results", "guy2020")
FIXED_STRAIN = 1e-4
sys.path.insert(0, HERE)
from default_against_euler import Table, run, scene_text  # noqa: E402
from paper_scene import switches  # noqa: E402

SIZE_RATIO = 0.25  # the campaign's alpha = d_small / d_large
LARGE_RADIUS = 1 / SIZE_RATIO  # in units of the small radius


def point(xi, stress):
    """(scene, final state) of a finished campaign point."""
    name = f"xi{xi:g}_stress{stress:g}"
    scene = os.path.join(CAMPAIGN, "scenes", name + ".toml")
    final = os.path.join(CAMPAIGN, "runs", name, "final.xyz")
    if not (os.path.exists(scene) and os.path.exists(final)):
        sys.exit(f"matched_stress_cost: no finished campaign point {name} (--scaled-stress must be "
                 f"a stress of xi = 1's grid)")
    return scene, final


def with_stiffness(text, factor):
    """The scene with its normal stiffness multiplied by factor."""
    m = re.search(r"^normal_stiffness = (.*)$", text, flags=re.M)
    if not m:
        sys.exit("matched_stress_cost: the scene sets no [terms.contact_spring] normal_stiffness")
    return text.replace(m.group(0), f"normal_stiffness = {float(m.group(1)) * factor:g}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--scaled-stress", type=float, nargs="+", default=[1.0, 10.0, 100.0],
                   help="sigma a_small^2 / F* in units of sigma0 (xi = 1's stresses)")
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--csv", help="also write the table here (must not exist)")
    args = p.parse_args()
    if args.csv and os.path.exists(args.csv):
        sys.exit(f"matched_stress_cost: --csv {args.csv} exists; pick a new file")
    fields = ["scaled_stress", "xi", "stress", "radius", "normal_stiffness", "stiffness_k_n_a",
              "repeat", "cpu_per_strain", "steps_per_strain", "rhs_per_strain", "switches_per_strain",
              "eta_r", "f"]
    table = Table(fields)
    with tempfile.TemporaryDirectory(prefix="matched_stress_cost.") as tmp:
        for scaled in args.scaled_stress:
            # xi = 0 at the paper's k_n, then at k_n / 4 (the small spheres' k_n a); xi = 1 at
            # the paper's k_n, then at 4 k_n (the large spheres' k_n a).
            cases = [(0.0, scaled * SIZE_RATIO**2, LARGE_RADIUS, 1.0),
                     (0.0, scaled * SIZE_RATIO**2, LARGE_RADIUS, SIZE_RATIO),
                     (1.0, scaled, 1.0, 1.0), (1.0, scaled, 1.0, LARGE_RADIUS)]
            for xi, stress, radius, factor in cases:
                scene, final = point(xi, stress)
                for rep in range(args.repeat):
                    work = os.path.join(tmp, f"{scaled:g}_{xi:g}_{factor:g}_{rep}")
                    text = with_stiffness(scene_text(scene, final, args.strain, None), factor)
                    cpu, summary = run(args.thicken, text, work)
                    fixed, _ = run(args.thicken,
                                   with_stiffness(scene_text(scene, final, FIXED_STRAIN, None),
                                                  factor), work + "_fixed")
                    k_n = float(re.search(r"^normal_stiffness = (.*)$", text, flags=re.M).group(1))
                    strain = args.strain
                    row = {"scaled_stress": f"{scaled:g}", "xi": f"{xi:g}", "stress": f"{stress:g}",
                           "radius": f"{radius:g}", "normal_stiffness": f"{k_n:g}",
                           "stiffness_k_n_a": f"{k_n * radius:g}", "repeat": rep,
                           "cpu_per_strain": f"{(cpu - fixed) / (strain - FIXED_STRAIN):.4g}",
                           "steps_per_strain": f"{summary['solver']['steps'] / strain:.4g}",
                           "rhs_per_strain": f"{summary['solver']['rhs_evals'] / strain:.4g}",
                           "switches_per_strain": f"{switches(summary) / strain:.4g}",
                           "eta_r": f"{summary['eta_r']['mean']:.4g}",
                           "f": f"{summary['f']['mean']:.3g}"}
                    table.add(row)
    table.save(args.csv)


if __name__ == "__main__":
    main()
