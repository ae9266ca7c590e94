#!/usr/bin/python3
"""The long cases of the stiff and extreme suite: each scene of tests/extreme at the paper's N (or
the extreme N itself), sheared to a fixed strain with `thicken run`, and checked at every output.
A driver that prints a table, not a test: the short versions run in the test suite.

    /usr/bin/python3 tests/extreme/long_cases.py --out DIR [--thicken build/thicken]
        [--only NAME,...] [--jobs 2] [--scale 1]

Every case must finish (exit 0) or, where the scene is past jamming, be reported as shear-jammed
(exit 3); any other exit fails it. Checks on the outputs (timeseries.csv and the contact snapshot
written at every output):
- every number finite;
- stress control exact: |sigma_xz / target - 1| <= 1e-8 at every output;
- the largest overlap within the case's bound at every output (the run itself stops at
  run.max_overlap = 2 bounds, so a breach is reported either way);
- the Coulomb bound: |F_t| <= mu F_n (1 + 1e-9) at every contact of every snapshot.
DIR/long_cases.csv gets one row per case (status, checks, strain reached, CPU seconds, steps, rhs,
restarts, events); DIR/long_cases.md the same as a Markdown table. --scale multiplies every strain
(0.2 for a smoke run); --report only checks the runs already in DIR (after a case was rerun with
--only) and writes the table. The exit code is 1 if any case fails.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
N500 = os.path.join(ROOT, "bench", "configs", "paper_n500_xi0.2.xyz")
sys.path.insert(0, os.path.join(ROOT, "bench"))
from tile_configuration import tile  # noqa: E402

# The paper's scene (N = 500 from its stored warmed start unless a case generates its own).
PAPER = {
    "particles": {"file": N500},
    "control": {"mode": "stress", "shear_stress": 1.0},
    "terms.stokes_drag": {},
    "terms.contact_spring": {"normal_stiffness": 1e4},
    "terms.lubrication": {"delta": 1e-3, "max_gap": 0.5},
    "terms.friction": {"mu": 1.0, "critical_load": 1.0},
    "integrator": {"method": "bdf", "rtol": 1e-3},
}


EULER = {"integrator": {"method": "euler", "disp_max": 1e-3}}


def generated(count, phi, alpha=0.25, xi=0.2):
    return {"count": count, "volume_fraction": phi, "size_ratio": alpha, "small_fraction": xi,
            "seed": 1}


def case(name, what, strain, overlap_bound, changes, jam_allowed=False):
    scene = {k: dict(v) for k, v in PAPER.items()}
    for key, value in changes.items():
        if value is None:
            scene.pop(key, None)
        elif key == "particles":
            scene[key] = value
        else:
            scene.setdefault(key, {}).update(value)
    return {"name": name, "what": what, "strain": strain, "bound": overlap_bound,
            "scene": scene, "jam_allowed": jam_allowed}


def cases():
    s = lambda v: {"control": {"shear_stress": v}}
    return [
        case("kn_1e2", "k_n = 1e2 F*/a, sigma/sigma0 = 10", 0.5, 0.5,
             {"terms.contact_spring": {"normal_stiffness": 1e2}, **s(10)}),
        case("kn_1e6", "k_n = 1e6 F*/a, sigma/sigma0 = 10", 0.2, 0.01,
             {"terms.contact_spring": {"normal_stiffness": 1e6}, **s(10)}),
        case("delta_1e-2", "delta = 1e-2", 0.5, 0.05, {"terms.lubrication": {"delta": 1e-2}}),
        case("delta_1e-5", "delta = 1e-5", 0.5, 0.05, {"terms.lubrication": {"delta": 1e-5}}),
        case("stress_1e-3", "sigma/sigma0 = 1e-3", 0.5, 0.05, s(1e-3)),
        case("stress_1e3", "sigma/sigma0 = 1e3", 0.5, 0.5, s(1e3)),
        case("phi_0.05", "phi = 0.05 (generated), sigma/sigma0 = 10", 1.0, 0.5,
             {"particles": generated(500, 0.05), **s(10)}),
        case("phi_0.40", "phi = 0.40 (generated), sigma/sigma0 = 10", 1.0, 0.5,
             {"particles": generated(500, 0.40), **s(10)}),
        case("phi_0.58", "phi = 0.58 (generated), sigma/sigma0 = 10", 0.2, 0.5,
             {"particles": generated(500, 0.58), **s(10)}, jam_allowed=True),
        case("phi_0.62", "phi = 0.62 (generated), sigma/sigma0 = 10: past frictional jamming", 0.2,
             0.5, {"particles": generated(500, 0.62), **s(10)}, jam_allowed=True),
        # The box must hold twice the lubrication cutoff of two large spheres (radius 10): phi 0.2.
        case("alpha_0.1", "alpha = 0.1, xi = 0.6, phi = 0.2, N = 4000 (generated)", 0.1, 0.05,
             {"particles": generated(4000, 0.2, alpha=0.1, xi=0.6)}),
        case("alpha_1", "alpha = 1 (one size), phi = 0.53, N = 500 (generated)", 0.2, 0.05,
             {"particles": generated(500, 0.53, alpha=1.0, xi=1.0)}),
        case("n_2", "N = 2 (generated, phi = 0.01: the box must hold two cutoffs)", 1.0, 0.05,
             {"particles": generated(2, 0.01, alpha=1.0, xi=1.0)}),
        # Eight copies of the stored N = 500 state (strain 1: the Lees-Edwards offset is a whole
        # box, so the copies tile): a dense sheared N = 4000 start, not a contact-free generated
        # one that takes strain 0.3 to build its contacts.
        case("n_4000", "N = 4000, the paper's composition (8 copies of the sheared N = 500)", 0.05,
             0.05, {"particles": {"file": "REPLICATED_N500"}}),
        # The fixed-step baseline at LF-DEM's disp_max on the stiffest scenes, beside CVODE's.
        case("kn_1e6_euler", "k_n = 1e6 F*/a, sigma/sigma0 = 10, Euler disp_max 1e-3", 0.2, 0.01,
             {"terms.contact_spring": {"normal_stiffness": 1e6}, **s(10), **EULER}),
        case("delta_1e-5_euler", "delta = 1e-5, Euler disp_max 1e-3", 0.5, 0.05,
             {"terms.lubrication": {"delta": 1e-5}, **EULER}),
        case("stress_1e3_euler", "sigma/sigma0 = 1e3, Euler disp_max 1e-3", 0.5, 0.5,
             {**s(1e3), **EULER}),
    ]


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def scene_text(c, strain):
    interval = strain / 10
    run = {"strain": strain, "output_interval": interval, "average_from": 0.0,
           "average_to": strain, "contact_strains": [min(strain, interval * k) for k in range(1, 11)],
           "max_overlap": 2 * c["bound"], "checkpoint_interval": strain}
    lines = []
    for table, keys in list(c["scene"].items()) + [("run", run)]:
        lines.append(f"[{table}]")
        lines += [f"{k} = {toml_value(v)}" for k, v in keys.items()]
    return "\n".join(lines) + "\n"


def finite(rows):
    for row in rows:
        for v in row.values():
            try:
                if not math.isfinite(float(v)):
                    return False
            except ValueError:
                pass  # names: type, state
    return True


def check(c, d, exit_code):
    out = {"name": c["name"], "exit": exit_code}
    summary_path = os.path.join(d, "o", "summary.json")
    if not os.path.exists(summary_path):
        out["result"] = "FAIL: no summary"
        return out
    s = json.load(open(summary_path))
    status = s.get("status")
    rows = list(csv.DictReader(open(os.path.join(d, "o", "timeseries.csv"))))
    target = c["scene"]["control"]["shear_stress"]
    stress_err = max((abs(float(r["sigma_xz"]) / target - 1) for r in rows), default=0.0)
    overlap = max((float(r["largest_overlap"]) for r in rows), default=0.0)
    mu = c["scene"]["terms.friction"]["mu"]
    coulomb, contacts_seen, all_finite = 0.0, 0, finite(rows)
    for k in range(1, 11):
        p = os.path.join(d, "o", f"contacts_{k}.csv")
        if not os.path.exists(p):
            continue
        snap = list(csv.DictReader(open(p)))
        all_finite = all_finite and finite(snap)
        for r in snap:
            contacts_seen += 1
            fn, ft = float(r["normal_force"]), float(r["tangential_force"])
            if fn > 0:
                coulomb = max(coulomb, ft / (mu * fn))
            elif ft > 0:
                coulomb = math.inf
    solver, events = s.get("solver", {}), s.get("events", {})
    out.update({
        "status": status,
        "strain": s.get("final_strain", 0) - s.get("initial_configuration", {}).get("strain", 0),
        "eta_r": s.get("eta_r", {}).get("mean") if isinstance(s.get("eta_r"), dict) else None,
        "eta_r_sem": s.get("eta_r", {}).get("sem") if isinstance(s.get("eta_r"), dict) else None,
        "f": s.get("f", {}).get("mean") if isinstance(s.get("f"), dict) else None,
        "stress_error": stress_err, "largest_overlap": overlap, "overlap_bound": c["bound"],
        "coulomb_ratio": coulomb, "contacts_checked": contacts_seen, "finite": all_finite,
        "steps": solver.get("steps"), "rhs": solver.get("rhs_evals"),
        "restarts": events.get("restarts"), "switches": (events.get("friction_on", 0) +
                                                         events.get("friction_off", 0)),
        "relayouts": events.get("relayouts"), "wall_seconds": s.get("wall_seconds"),
    })
    ok_exit = exit_code == 0 or (exit_code == 3 and c["jam_allowed"] and status == "jammed")
    problems = []
    if not ok_exit:
        problems.append(f"exit {exit_code} status {status}")
    if not all_finite:
        problems.append("non-finite output")
    if stress_err > 1e-8:
        problems.append(f"stress error {stress_err:.1e}")
    if overlap > c["bound"]:
        problems.append(f"overlap {overlap:.3g} > {c['bound']}")
    if coulomb > 1 + 1e-9:
        problems.append(f"|F_t|/(mu F_n) = {coulomb:.6g}")
    if problems:
        out["result"] = "FAIL: " + "; ".join(problems)
    else:
        out["result"] = "shear-jammed (reported)" if status == "jammed" else "passes"
    return out


def exit_code_of(d):
    """The exit code a case's run left in exit.txt (or, for runs without one, its status's)."""
    try:
        return int(open(os.path.join(d, "exit.txt")).read())
    except (OSError, ValueError):
        try:
            status = json.load(open(os.path.join(d, "o", "summary.json"))).get("status")
        except (OSError, ValueError):
            return None
        return {"complete": 0, "jammed": 3, "stopped": 130}.get(status, 1)


def run_case(c, args):
    d = os.path.join(args.out, c["name"])
    strain = c["strain"] * args.scale
    if args.report:  # the table from the runs already in DIR
        r = check(c, d, exit_code_of(d))
        r["what"], r["asked_strain"] = c["what"], strain
        add_cpu(r, d)
        return r
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    if c["scene"]["particles"].get("file") == "REPLICATED_N500":
        c["scene"]["particles"]["file"] = os.path.abspath(os.path.join(d, "n4000.xyz"))
        tile(N500, c["scene"]["particles"]["file"])
    with open(os.path.join(d, "scene.toml"), "w") as f:
        f.write(scene_text(c, strain))
    cmd = [args.thicken, "run", os.path.join(d, "scene.toml"), "-q", "--out", os.path.join(d, "o")]
    with open(os.path.join(d, "log.txt"), "w") as log:
        p = subprocess.run(["/usr/bin/time", "-f", "%U %S %M", "-o", os.path.join(d, "time.txt")]
                           + cmd, stdout=log, stderr=subprocess.STDOUT)
    with open(os.path.join(d, "exit.txt"), "w") as f:
        f.write(f"{p.returncode}\n")
    r = check(c, d, p.returncode)
    add_cpu(r, d)
    r["what"], r["asked_strain"] = c["what"], strain
    print(f"{c['name']:12s} {r['result']}  strain {r.get('strain')}  "
          f"cpu {r.get('cpu_seconds', 0):.1f} s", flush=True)
    return r


def add_cpu(r, d):
    try:
        user, system, rss = open(os.path.join(d, "time.txt")).read().split()[-3:]
        r["cpu_seconds"] = float(user) + float(system)
        r["peak_rss_mb"] = int(rss) / 1024
    except (OSError, ValueError):
        pass


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--only", help="comma-separated case names")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--scale", type=float, default=1.0, help="multiplies every case's strain")
    p.add_argument("--report", action="store_true",
                   help="run nothing: check the runs already in DIR and write the table")
    args = p.parse_args()
    todo = cases()
    if args.only:
        names = args.only.split(",")
        unknown = set(names) - {c["name"] for c in todo}
        if unknown:
            sys.exit(f"long_cases.py: --only: unknown case(s) {sorted(unknown)}; the cases are "
                     + ", ".join(c["name"] for c in todo))
        todo = [c for c in todo if c["name"] in names]
    os.makedirs(args.out, exist_ok=True)
    # The costly cases first, so that the job slots finish together.
    size = lambda c: c["scene"]["particles"].get("count", 4000 if c["name"] == "n_4000" else 500)
    order = sorted(todo, key=lambda c: -c["strain"] * size(c))
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = {r["name"]: r for r in pool.map(lambda c: run_case(c, args), order)}
    rows = [results[c["name"]] for c in todo]
    fields = ["name", "what", "result", "status", "exit", "asked_strain", "strain", "eta_r",
              "eta_r_sem", "f",
              "stress_error", "largest_overlap", "overlap_bound", "coulomb_ratio",
              "contacts_checked", "finite", "cpu_seconds", "wall_seconds", "peak_rss_mb", "steps",
              "rhs", "restarts", "switches", "relayouts"]
    with open(os.path.join(args.out, "long_cases.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    g = lambda v, fmt: "–" if v is None else format(v, fmt)
    with open(os.path.join(args.out, "long_cases.md"), "w") as f:
        f.write("| case | strain | result | eta_r | f | largest overlap (bound) | max \\|F_t\\|/(mu F_n) "
                "| stress error | CPU s | steps | rhs | restarts | friction switches |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['what']} | {g(r.get('strain'), '.3g')} | {r['result']} | "
                    f"{g(r.get('eta_r'), '.3g')} ± {g(r.get('eta_r_sem'), '.2g')} | "
                    f"{g(r.get('f'), '.3f')} | "
                    f"{g(r.get('largest_overlap'), '.2e')} ({r.get('overlap_bound')}) | "
                    f"{g(r.get('coulomb_ratio'), '.6f')} | {g(r.get('stress_error'), '.1e')} | "
                    f"{g(r.get('cpu_seconds'), '.1f')} | {r.get('steps')} | {r.get('rhs')} | "
                    f"{r.get('restarts')} | {r.get('switches')} |\n")
    print(open(os.path.join(args.out, "long_cases.md")).read())
    sys.exit(0 if all(r["result"].startswith(("passes", "shear")) for r in rows) else 1)


if __name__ == "__main__":
    main()
