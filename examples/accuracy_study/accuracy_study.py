#!/usr/bin/python3
"""Accuracy study: error against cost for every integrator setting, from one starting configuration.

    /usr/bin/python3 examples/accuracy_study/accuracy_study.py SCENE.toml --out DIR
        [--warmup 0.2 | --start CONFIG.xyz] [--horizon 0.02] [--window 0] [--repeat 1] [--quick]
        [--only LABEL,...] [--also 'LABEL:KEY=VALUE;KEY=VALUE' ...] [--thicken build/thicken]

1. A warm-up run of SCENE (strain --warmup) gives the starting configuration DIR/start.xyz
   (springs start relaxed: the configuration carries positions only). --start uses a stored
   configuration instead (one sheared to steady state, so that the study starts in it).
2. Every setting shears that configuration by --horizon (short-horizon trajectory error) and, if
   --window > 0, by --window as well (steady-state observable error): CVODE BDF and Adams over rtol,
   the restart policies, and the fixed-step baseline (Euler, midpoint) over disp_max. The
   reference is BDF at the tightest rtol. --only keeps the settings whose labels start with one
   of the given prefixes (the reference always runs); --also adds a setting of one's own (TOML
   values for [integrator] keys, e.g. 'bdf 1e-3 on_jumps:method="bdf";rtol=1e-3;restart="on_jumps"', or
   TABLE.KEY for another table's, e.g. force_balance.cg_tolerance=1e-5),
   run after the chosen ones. The window runs skip `every_event`, which
   costs hundreds of times the default on friction scenes.
3. Errors: position_rms (RMS over particles of the distance to the reference at the horizon, in
   a), stress_rms (RMS difference of the eta_r history over the horizon, relative to the
   reference's mean; under stress control sigma_xz is fixed and the rate carries the error), and over the window |eta_r - eta_r_ref| and |f - f_ref| with their standard
   errors.
4. DIR/accuracy.csv (never overwritten: an --out that holds one is refused; one row per setting:
   wall seconds (median of --repeat), right-hand sides, linear solves, steps, restarts, events, the
   errors) and DIR/work_precision.png/.svg (error against wall time and against right-hand sides,
   log-log).

Pick the horizon short enough that converged settings agree with the reference (the trajectories
of a sheared suspension are chaotic); the table shows it: position_rms must fall with the
tolerance down to the reference's own.
"""
import argparse
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def settings(quick):
    """(label, integrator keys) for every setting of the study; the first is the reference."""
    rtols = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6] if quick else [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
    disps = [1e-2, 1e-3, 1e-4] if quick else [1e-2, 1e-3, 1e-4, 1e-5]
    # The reference pins CVODE's own tight Krylov tolerance and a tight force balance, whatever
    # the scene's defaults, and restarts at (so locates) every friction switch that makes a kink.
    out = [("reference bdf 1e-9",
            {"method": '"bdf"', "rtol": "1e-9", "restart": '"on_jumps"', "linear_convergence": "0.05",
             "force_balance.cg_tolerance": "1e-10",
             "force_balance.probe_solve": '"cg"'})]
    out += [(f"bdf {r:g}", {"method": '"bdf"', "rtol": f"{r:g}"}) for r in rtols]
    out += [(f"adams {r:g}", {"method": '"adams"', "rtol": f"{r:g}"}) for r in rtols[:4]]
    for policy in ("on_jumps", "every_event"):
        out.append((f"bdf 1e-4 {policy}",
                    {"method": '"bdf"', "rtol": "1e-4", "restart": f'"{policy}"'}))
    for method in ("euler", "midpoint"):
        out += [(f"{method} {d:g}", {"method": f'"{method}"', "disp_max": f"{d:g}"}) for d in disps]
    return out


def scene_with(base_text, start, integrator, strain, interval):
    """The base scene starting from `start`, with the given integrator keys and run length.
    A key TABLE.KEY goes to [TABLE] instead (e.g. force_balance.cg_tolerance)."""
    other = {}
    for k, v in integrator.items():
        if "." in k:
            table, key = k.rsplit(".", 1)
            other.setdefault(f"[{table}]", []).append(f"{key} = {v}")
    integrator = {k: v for k, v in integrator.items() if "." not in k}
    out, section, skip = [], None, False
    for line in base_text.splitlines():
        s = line.strip()
        if s.startswith("["):
            section = s
            skip = section in ("[integrator]", "[run]")
            if section == "[particles]" and start:
                out.append(line)
                out.append(f'file = "{start}"')
                skip = True
                continue
            if skip:
                continue
            if section in other:
                out.append(line)
                out += other.pop(section)
                continue
        elif section == "[particles]" and start:
            continue
        if not skip:
            out.append(line)
    for table, lines in other.items():
        out += [table] + lines
    out.append("[integrator]")
    out += [f"{k} = {v}" for k, v in integrator.items()]
    out.append("max_steps = 100000000")
    out += ["[run]", f"strain = {strain:g}", f"output_interval = {interval:g}",
            "average_from = 0.0", f"average_to = {strain:g}"]
    return "\n".join(out) + "\n"


def run(thicken, text, directory):
    os.makedirs(directory, exist_ok=True)
    scene = os.path.join(directory, "scene.toml")
    with open(scene, "w") as f:
        f.write(text)
    out = os.path.join(directory, "out")
    subprocess.run([thicken, "run", scene, "--out", out, "--force", "--quiet"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return out, json.load(f)


def read_xyz(path):
    with open(path) as f:
        n = int(f.readline())
        header = f.readline()
        rows = [f.readline().split() for _ in range(n)]
    box = [float(x) for x in header.split('Lattice="')[1].split('"')[0].split()]
    strain = float(header.split("strain=")[1].split()[0])
    return [[float(v) for v in r[1:4]] for r in rows], box[0], strain


def position_rms(a, b):
    pa, edge, strain = read_xyz(a)
    pb, _, _ = read_xyz(b)
    total = 0.0
    for ra, rb in zip(pa, pb):
        d = [rb[k] - ra[k] for k in range(3)]
        if abs(d[2]) > edge / 2:  # Lees-Edwards image across the gradient boundary
            s = math.copysign(1.0, d[2])
            d[2] -= s * edge
            d[0] -= s * strain * edge
        for k in (0, 1):
            d[k] -= edge * round(d[k] / edge)
        total += sum(x * x for x in d)
    return math.sqrt(total / len(pa))


def stress_history(out):
    """The eta_r history (sigma_xz over the rate: under stress control sigma_xz is fixed)."""
    with open(os.path.join(out, "timeseries.csv")) as f:
        return [float(r["eta_r"]) for r in csv.DictReader(f)]


def save(fig, directory, name):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(directory, f"{name}.{ext}"), dpi=150)
    print(f"wrote {os.path.join(directory, name + '.png')}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("scene")
    p.add_argument("--out", required=True)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--warmup", type=float, default=0.2)
    p.add_argument("--horizon", type=float, default=0.02)
    p.add_argument("--window", type=float, default=0.0)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--quick", action="store_true", help="fewer settings")
    p.add_argument("--start", help="a stored starting configuration instead of the warm-up")
    p.add_argument("--only", help="comma-separated label prefixes of the settings to run")
    p.add_argument("--also", action="append", default=[],
                   help="an extra setting, LABEL:KEY=VALUE;KEY=VALUE ([integrator] keys)")
    a = p.parse_args()
    with open(a.scene) as f:
        base = f.read()
    if os.path.exists(os.path.join(a.out, "accuracy.csv")):
        sys.exit(f"accuracy_study: --out {a.out} already holds a study (accuracy.csv); it is never "
                 "overwritten: pick a new directory")
    os.makedirs(a.out, exist_ok=True)
    start = os.path.abspath(os.path.join(a.out, "start.xyz"))
    if a.start:
        shutil.copy(a.start, start)
    if not os.path.exists(start):
        print(f"warm-up: strain {a.warmup}", flush=True)
        out, _ = run(a.thicken, scene_with(base, None, {"method": '"bdf"', "rtol": "1e-6"},
                                           a.warmup, a.warmup / 10), os.path.join(a.out, "warmup"))
        shutil.copy(os.path.join(out, "final.xyz"), start)
    rows, ref = [], None
    chosen = settings(a.quick)
    if a.only:
        prefixes = a.only.split(",")
        chosen = chosen[:1] + [c for c in chosen[1:] if c[0].startswith(tuple(prefixes))]
    for extra in a.also:
        label, sep, pairs = extra.partition(":")
        keys = dict(kv.split("=", 1) for kv in pairs.split(";") if "=" in kv)
        if not sep or not label or not keys:
            p.error(f"--also {extra!r}: expected LABEL:KEY=VALUE;KEY=VALUE")
        chosen.append((label, keys))
    for label, keys in chosen:
        d = os.path.join(a.out, label.replace(" ", "_"))
        walls = []
        for _ in range(a.repeat):
            out, s = run(a.thicken, scene_with(base, start, keys, a.horizon, a.horizon / 20), d)
            walls.append(s["wall_seconds"])
        eta = stress_history(out)
        row = {"setting": label, "wall_seconds": statistics.median(walls),
               "rhs_evals": s["solver"]["rhs_evals"], "steps": s["solver"]["steps"],
               "restarts": s["solver"]["restarts"],
               "linear_solves": s.get("force_balance", {}).get("solves", 0),
               "events": sum(v for k, v in s.get("events", {}).items()
                             if k in ("friction_on", "friction_off", "stick_to_slide",
                                      "slide_to_stick"))}
        if ref is None:
            ref = {"final": os.path.join(out, "final.xyz"), "eta": eta}
            row["position_rms"] = row["stress_rms"] = 0.0
        else:
            row["position_rms"] = position_rms(ref["final"], os.path.join(out, "final.xyz"))
            m = statistics.mean(ref["eta"])
            row["stress_rms"] = math.sqrt(statistics.mean(
                [(x - y) ** 2 for x, y in zip(eta, ref["eta"])])) / m
        if a.window > 0 and "every_event" not in label:
            _, w = run(a.thicken, scene_with(base, start, keys, a.window, a.window / 100),
                       d + "_window")
            row["window_wall_seconds"] = w["wall_seconds"]
            row["window_rhs_evals"] = w["solver"]["rhs_evals"]
            for key in ("eta_r", "f"):
                if key in w:
                    row[key] = w[key]["mean"]
                    row[key + "_sem"] = w[key]["sem"]
        rows.append(row)
        print(f"{label:24s} wall {row['wall_seconds']:8.2f} s  rhs {row['rhs_evals']:8d}  "
              f"position_rms {row['position_rms']:.3e}  stress_rms {row['stress_rms']:.3e}",
              flush=True)
    if a.window > 0:
        for row in rows[1:]:
            for key in ("eta_r", "f"):
                if key in row and key in rows[0]:
                    row[key + "_error"] = abs(row[key] - rows[0][key])
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k != "setting", k))
    with open(os.path.join(a.out, "accuracy.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {os.path.join(a.out, 'accuracy.csv')}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    families = {}
    for r in rows[1:]:
        families.setdefault(" ".join(r["setting"].split()[:1]) +
                            (" " + r["setting"].split()[2] if len(r["setting"].split()) > 2 else ""),
                            []).append(r)
    for name, rs in families.items():
        for ax, x in zip(axes, ("wall_seconds", "rhs_evals")):
            ax.plot([r[x] for r in rs], [max(r["position_rms"], 1e-16) for r in rs], "o-",
                    label=name)
    for ax, x in zip(axes, ("wall seconds", "right-hand sides")):
        ax.set(xscale="log", yscale="log", xlabel=x,
               ylabel=f"position RMS error after strain {a.horizon:g} (a)")
        ax.legend(fontsize=7)
    save(fig, a.out, "work_precision")
    if a.window <= 0 or "eta_r" not in rows[0]:
        return
    # Steady-state observables: the error of the window means, against the window's cost, with
    # the reference's standard error as the floor below which differences are noise.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for name, rs in families.items():
        rs = [r for r in rs if "eta_r_error" in r]
        if not rs:
            continue
        for ax, key in zip(axes, ("eta_r", "f")):
            ax.plot([r["window_wall_seconds"] for r in rs],
                    [max(r[key + "_error"] / rows[0][key], 1e-6) for r in rs], "o-", label=name)
    for ax, key in zip(axes, ("eta_r", "f")):
        ax.axhline(rows[0][key + "_sem"] / rows[0][key], color="k", ls=":",
                   label="reference's sem")
        ax.set(xscale="log", yscale="log", xlabel="wall seconds of the window run",
               ylabel=f"relative error of mean {key} over strain {a.window:g}")
        ax.legend(fontsize=7)
    save(fig, a.out, "work_precision_window")


if __name__ == "__main__":
    sys.exit(main())
