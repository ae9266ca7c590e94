#!/usr/bin/python3
"""The flow curve of a protocol run ([[control.stage]]): each stage's eta_r and f against its
imposed stress (or rate), the stages joined in their order so that a way up and a way down show
as two branches (hysteresis). Reads the run's stages.csv.

    /usr/bin/python3 tools/plot_stages.py RUN_DIR [--out FILE.png]

Writes RUN_DIR/stages.png (and .svg) unless --out names another file.
"""
import argparse
import os
import sys

import matplotlib

try:
    import thicken
except ImportError:  # the package as the build assembles it, else its sources (pure-Python readers)
    ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    sys.path[:0] = [os.path.join(ROOT, "build", "python"), os.path.join(ROOT, "python")]
    import thicken

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="a run directory with stages.csv")
    parser.add_argument("--out", help="the figure's file (PNG; an SVG is written beside it)")
    args = parser.parse_args()
    run = thicken.read_run(args.run)
    if not run.stages:
        sys.exit(f"plot_stages: {args.run} has no stages.csv (no [[control.stage]] in its scene)")
    st = run.stages
    stress = run.summary["scene"]["control"]["mode"] == "stress"
    x = st["control_value"]
    # A branch goes on while the value keeps moving the same way.
    rising = [True] + [x[k] > x[k - 1] for k in range(1, len(x))]
    rising[0] = rising[1] if len(x) > 1 else True
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, column, label in ((axes[0], "eta_r", r"$\eta_r$"), (axes[1], "f", r"$f$")):
        if column not in st:
            ax.set_visible(False)
            continue
        for up, colour, name in ((True, "tab:red", "up"), (False, "tab:blue", "down")):
            ks = [k for k in range(len(x)) if rising[k] == up]
            # Each branch from the stage before its first, so that the branches meet.
            if ks and ks[0] > 0:
                ks = [ks[0] - 1] + ks
            if not ks:
                continue
            ax.errorbar([x[k] for k in ks], [st[column][k] for k in ks],
                        yerr=[st[column + "_sem"][k] for k in ks], marker="o", capsize=3,
                        color=colour, label=name)
        ax.set_xscale("log")
        ax.set_xlabel(r"$\sigma/\sigma_0$" if stress else r"$\dot\gamma$ ($1/t^*$)")
        ax.set_ylabel(label)
        ax.legend()
    unsteady = [k for k in range(len(x)) if not st["steady"][k]]
    fig.suptitle(f"{args.run}: {len(x)} stages" +
                 (f" (not steady: stages {', '.join(str(k) for k in unsteady)})" if unsteady else ""),
                 fontsize=9)
    fig.tight_layout()
    out = args.out or os.path.join(args.run, "stages.png")
    fig.savefig(out, dpi=130)
    fig.savefig(os.path.splitext(out)[0] + ".svg")
    print(f"wrote {out} (and .svg)")


if __name__ == "__main__":
    main()
