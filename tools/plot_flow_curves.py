#!/usr/bin/python3
"""Figures of a sweep: the paper's Figs. 3a-c, 4a-d, 6, 7 and 8 (Guy et al. 2020) from a sweep
directory holding flowcurve.csv and, after `thicken analyze`, analysis.json and predictions.csv.

    /usr/bin/python3 tools/plot_flow_curves.py SWEEP_DIR [--alpha 0.25] [--out DIR]

Writes PNG and SVG files into SWEEP_DIR/figures (or --out):
  flow_curves        eta_r(sigma/sigma0) for every xi; right: xi = 0 and 1 with the all-large
                     curve's stress divided by alpha^2 (the paper's collapse)       [Fig. 3a]
  plateaus           eta_0 and eta_m, and phi_0 and phi_m, against xi              [Figs. 3b, 3c]
  contact_fractions  f(sigma) for every xi, and f_11, f_12, f_22 per xi             [Figs. 4a, 6a]
  wc_predictions     data against WC and extended-WC predictions, and phi_J^WC(sigma) from f
                     (Eq. 2), per xi                                                [Figs. 4b-d, 6c]
  kappa_delta        kappa_ij (fitted, and predicted from the forces), f_ij^inf and Delta_ij
                     against xi                                                     [Figs. 7a, 7b, 8]
  contact_types      per xi: each type's share of the frictional contact stress, and its
                     fabric anisotropy, against sigma (with the contact-type columns)
Needs Debian's python3-matplotlib and numpy; it reads through the package's pure-Python readers
(python/thicken/results.py), so no build is needed.
"""
import argparse
import json
import math
import re
import os
import sys

import matplotlib

try:
    import thicken
except ImportError:  # the package as the build assembles it, else its sources: the readers are
    # pure Python (python/README.md)
    ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    sys.path[:0] = [os.path.join(ROOT, "build", "python"), os.path.join(ROOT, "python")]
    import thicken

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The contact types, as the flow curve's f_ij columns name them (main reads them): the paper's
# three for two size classes, 11, 12, 22, 13, 23, 33, ... for more.
TYPES = ("11", "12", "22")
TYPE_COLOURS = {"11": "tab:red", "12": "tab:green", "22": "tab:blue", "13": "tab:orange",
                "23": "tab:purple", "33": "tab:brown", "14": "tab:pink", "24": "tab:gray",
                "34": "tab:olive", "44": "tab:cyan"}


def contact_types(row):
    """The types whose f_ij (or, without friction, Z_ij) columns the row has, in column order."""
    names = [k[2:] for k in row if re.fullmatch(r"f_\d\d", k)]
    return tuple(names or (k[2:] for k in row if re.fullmatch(r"Z_\d\d", k))) or TYPES


def read_csv(path):
    """The table's rows as dicts, read by the thicken package's reader."""
    columns = thicken.read_table(path)
    names = list(columns)
    count = len(columns[names[0]]) if names else 0
    return [{k: (float(columns[k][n]) if columns[k].dtype.kind == "f" else columns[k][n])
             for k in names} for n in range(count)]


# What tells the curves apart: xi, or for lognormal radii the polydispersity (main sets it).
KEY = "xi"


def by_xi(rows):
    # A run started from a file reports the composition it holds (0.1995 for a nominal 0.2 at
    # N = 2000): compositions are grouped to two decimals.
    groups = {}
    for r in rows:
        groups.setdefault(round(r[KEY], 2), []).append(r)
    for g in groups.values():
        g.sort(key=lambda r: r["sigma"])
    return dict(sorted(groups.items()))


def colour(xi, all_xi):
    values = sorted(all_xi)
    k = values.index(xi)
    return plt.cm.viridis(k / max(1, len(values) - 1))


def save(fig, out, name):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=150, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {os.path.join(out, name)}.png/.svg")


def errorbars(ax, rows, key, **kw):
    xs = [r["sigma"] for r in rows]
    ys = [r[key] for r in rows]
    es = [r.get(key + "_sem", math.nan) for r in rows]
    es = [0.0 if math.isnan(e) else e for e in es]
    ax.errorbar(xs, ys, yerr=es, marker="o", ms=4, capsize=2, **kw)


def plot_flow_curves(groups, alpha, out):
    # The collapse panel only where there is a one-species curve to collapse.
    one_species = KEY == "xi" and (0.0 in groups or 1.0 in groups)
    fig, axes = plt.subplots(1, 2 if one_species else 1, figsize=(10 if one_species else 5.5, 4),
                             squeeze=False)
    a = axes[0][0]
    for xi, rows in groups.items():
        errorbars(a, rows, "eta_r", color=colour(xi, groups), label=f"{KEY} = {xi:g}")
    a.set(xscale="log", yscale="log", xlabel="sigma / sigma0", ylabel="eta_r",
          title="Flow curves (Fig. 3a)")
    a.legend(fontsize=8)
    if not one_species:
        save(fig, out, "flow_curves")
        return
    b = axes[0][1]
    for xi, scale, name in ((1.0, 1.0, "xi = 1 (all small)"),
                            (0.0, alpha ** 2, f"xi = 0, sigma / alpha^2 (alpha = {alpha:g})")):
        if xi in groups:
            rows = groups[xi]
            b.errorbar([r["sigma"] / scale for r in rows], [r["eta_r"] for r in rows],
                       yerr=[0.0 if math.isnan(r["eta_r_sem"]) else r["eta_r_sem"] for r in rows],
                       marker="o", ms=4, capsize=2, label=name)
    b.set(xscale="log", yscale="log", xlabel="sigma / (sigma0 of the particle size)",
          ylabel="eta_r", title="One species: collapse by alpha^2")
    b.legend(fontsize=8)
    save(fig, out, "flow_curves")


def plot_contact_fractions(groups, out):
    n = len(groups)
    fig, axes = plt.subplots(1, n + 1, figsize=(3.2 * (n + 1), 3.2), sharey=True)
    for xi, rows in groups.items():
        errorbars(axes[0], rows, "f", color=colour(xi, groups), label=f"{KEY} = {xi:g}")
    axes[0].set(xscale="log", xlabel="sigma / sigma0", ylabel="fraction of contacts",
                title="f (Fig. 4a)")
    axes[0].legend(fontsize=7)
    for ax, (xi, rows) in zip(axes[1:], groups.items()):
        for t in TYPES:
            errorbars(ax, rows, "f_" + t, color=TYPE_COLOURS[t], label="f_" + t)
        ax.set(xscale="log", xlabel="sigma / sigma0", title=f"f_ij, {KEY} = {xi:g} (Fig. 6a)")
        ax.legend(fontsize=7)
    save(fig, out, "contact_fractions")


def plot_predictions(pred_groups, out):
    n = len(pred_groups)
    fig, axes = plt.subplots(2, n, figsize=(3.4 * n, 6.4), squeeze=False)
    for k, (xi, rows) in enumerate(pred_groups.items()):
        s = [r["sigma"] for r in rows]
        ax = axes[0][k]
        ax.errorbar(s, [r["eta_r"] for r in rows],
                    yerr=[0.0 if math.isnan(r["eta_r_sem"]) else r["eta_r_sem"] for r in rows],
                    fmt="o", ms=4, capsize=2, color="k", label="simulation")
        ax.plot(s, [r["eta_wc"] for r in rows], "--", color="tab:orange", label="WC (f)")
        ax.plot(s, [r["eta_extended"] for r in rows], "-", color="tab:purple",
                label="extended (f_poly)")
        ax.set(xscale="log", yscale="log", xlabel="sigma / sigma0", ylabel="eta_r",
               title=f"{KEY} = {xi:g} (Figs. 4d, 6c)")
        ax.legend(fontsize=7)
        ax = axes[1][k]
        ax.plot(s, [r["phi_jamming_wc"] for r in rows], "o-", ms=3, label="phi_J from f")
        ax.set(xscale="log", xlabel="sigma / sigma0", ylabel="phi_J^WC",
               title="phi_J^WC(sigma) (Fig. 4c)")
    save(fig, out, "wc_predictions")


def by_type_values(analysis, key, t, missing):
    return [a[key][t] if key in a and a[key].get(t) is not None else missing for a in analysis]


def plot_kappa_delta(analysis, out):
    xs = [a[KEY] for a in analysis]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for t in TYPES:
        for ax, key in zip(axes, ("kappa", "f_infinity", "delta")):
            ys = by_type_values(analysis, key, t, math.nan)
            es = by_type_values(analysis, key + "_error", t, 0.0)
            ax.errorbar(xs, ys, yerr=es, marker="s", capsize=2, color=TYPE_COLOURS[t],
                        label=t)
        # The weights predicted from the forces (thicken analyze: each type's share of the
        # frictional contact stress at the highest stress), beside the fitted ones.
        predicted = by_type_values(analysis, "kappa_predicted", t, math.nan)
        if any(not math.isnan(v) for v in predicted):
            axes[0].errorbar(xs, predicted,
                             yerr=by_type_values(analysis, "kappa_predicted_error", t, 0.0),
                             marker="o", mfc="none", ls="--", capsize=2, color=TYPE_COLOURS[t],
                             label=f"{t} predicted")
    axes[0].set(xlabel=KEY, ylabel="kappa_ij",
                title="Fitted (squares, Fig. 7a), predicted (circles)")
    axes[1].set(xlabel=KEY, ylabel="f_ij^inf", title="WC weights (Fig. 7b)")
    axes[2].set(xlabel=KEY, ylabel="Delta_ij = kappa_ij / f_ij^inf", yscale="log",
                title="Per-contact weight (Fig. 8)")
    axes[2].axhline(1.0, ls="--", color="grey")
    for ax in axes:
        ax.legend(fontsize=7)
    save(fig, out, "kappa_delta")


def plot_plateaus(analysis, out):
    """The plateaus' viscosities and jamming fractions against xi; an open symbol marks a plateau
    `thicken analyze` flags as not reached."""
    xs = [a[KEY] for a in analysis]
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.4))
    for key, flag, colour_name, label in (("eta_0", "low_plateau_reached", "tab:blue", "eta_0"),
                                          ("eta_m", "high_plateau_reached", "tab:red", "eta_m")):
        axes[0].plot(xs, [a[key] for a in analysis], "--", color=colour_name, label=label)
        for x, a in zip(xs, analysis):
            axes[0].plot(x, a[key], "s", color=colour_name, mfc=colour_name if a[flag] else "none")
    for key, colour_name in (("phi_0", "tab:blue"), ("phi_m", "tab:red")):
        axes[1].errorbar(xs, [a[key] for a in analysis], yerr=[a[key + "_error"] for a in analysis],
                         marker="s", ls="--", capsize=2, color=colour_name, label=key)
    axes[0].set(xlabel=KEY, ylabel="eta_r", yscale="log",
                title="Plateau viscosities (Fig. 3b; open: not reached)")
    axes[1].set(xlabel=KEY, ylabel="jamming volume fraction", title="phi_0, phi_m (Fig. 3c)")
    for ax in axes:
        ax.legend(fontsize=7)
    save(fig, out, "plateaus")


def plot_contact_types(groups, out):
    """Per composition: each type's share of the frictional contacts' contact stress, and each
    type's fabric anisotropy, against the stress."""
    fig, axes = plt.subplots(2, len(groups), figsize=(2.6 * len(groups) + 1, 5.2), squeeze=False,
                             sharex=True)
    for k, (xi, rows) in enumerate(groups.items()):
        sigma = [r["sigma"] for r in rows]
        total = [sum(r.get(f"sigma_xz_contact_normal_frictional_{t}", 0.0) +
                     r.get(f"sigma_xz_contact_tangential_{t}", 0.0) for t in TYPES) for r in rows]
        for t in TYPES:
            share = [(r.get(f"sigma_xz_contact_normal_frictional_{t}", 0.0) +
                      r.get(f"sigma_xz_contact_tangential_{t}", 0.0)) / s if s > 0 else math.nan
                     for r, s in zip(rows, total)]
            axes[0][k].plot(sigma, share, marker="o", ms=4, color=TYPE_COLOURS[t], label=t)
            errorbars(axes[1][k], rows, f"fabric_xz_{t}", color=TYPE_COLOURS[t], label=t)
        axes[0][k].set(xscale="log", ylim=(-0.05, 1.05), title=f"{KEY} = {xi:g}")
        axes[1][k].set(xscale="log", xlabel="sigma / sigma0")
    axes[0][0].set_ylabel("share of frictional contact stress")
    axes[1][0].set_ylabel("fabric <n_x n_z>")
    axes[0][0].legend(fontsize=7)
    save(fig, out, "contact_types")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("sweep_dir")
    p.add_argument("--alpha", type=float, default=0.25, help="size ratio d_small / d_large")
    p.add_argument("--out", help="figure directory (default SWEEP_DIR/figures)")
    args = p.parse_args()
    flow = os.path.join(args.sweep_dir, "flowcurve.csv")
    if not os.path.exists(flow):
        sys.exit(f"plot_flow_curves: no {flow} (run thicken sweep first)")
    out = args.out or os.path.join(args.sweep_dir, "figures")
    os.makedirs(out, exist_ok=True)
    rows = read_csv(flow)
    # Lognormal radii: one curve per polydispersity, and the analysis's compositions (by xi, the
    # small class's volume share) named by theirs.
    global KEY, TYPES
    if rows:
        TYPES = contact_types(rows[0])
    p_of_xi = {round(r["xi"], 2): r["polydispersity"] for r in rows
               if not math.isnan(r.get("polydispersity", math.nan))}
    if rows and len(p_of_xi) == len({round(r["xi"], 2) for r in rows}):
        KEY = "polydispersity"
    groups = by_xi(rows)
    plot_flow_curves(groups, args.alpha, out)
    if any(not math.isnan(r.get("f", math.nan)) for g in groups.values() for r in g):
        plot_contact_fractions(groups, out)
    if any("fabric_xz_11" in r and not math.isnan(r["fabric_xz_11"])
           for g in groups.values() for r in g):
        plot_contact_types(groups, out)
    pred = os.path.join(args.sweep_dir, "predictions.csv")
    if os.path.exists(pred):
        pred_rows = read_csv(pred)
        for r in pred_rows:
            r["polydispersity"] = p_of_xi.get(round(r["xi"], 2), math.nan)
        plot_predictions(by_xi(pred_rows), out)
    ana = os.path.join(args.sweep_dir, "analysis.json")
    if os.path.exists(ana):
        with open(ana) as f:
            analysis = json.load(f)
        for a in analysis:
            a["polydispersity"] = p_of_xi.get(round(a["xi"], 2), math.nan)
        plot_plateaus(analysis, out)
        plot_kappa_delta(analysis, out)


if __name__ == "__main__":
    main()
