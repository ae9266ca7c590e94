#!/usr/bin/python3
"""Estimate what the paper's full campaign (examples/guy2020/full.toml) costs on this machine by
running a sample of it: every composition of the campaign at each of its stresses, N = 2000, a
short strain each, two runs at a time as `thicken sweep --jobs 2` runs them. Prints CPU seconds per
unit strain on the grid and the campaign's total, each composition's runs at that composition's
strain (the [run] strain of its scene). --stress samples every composition at the given stresses
instead, and its campaign stresses are then interpolated log-log between them. A figure printer,
not a test (docs/performance.md, "Campaigns").

    /usr/bin/python3 bench/campaign_estimate.py [--thicken build/thicken] [--n 2000]
        [--stress S ...] [--strain 0.02] [--warmup 0.3] [--jobs 2] [--keep DIR]

Each composition starts from bench/configs/paper_n<N>_xi<xi>.xyz where there is one, else from a
generated configuration sheared by --warmup at sigma/sigma0 = 1 (run once per composition). A
run's fixed cost (start-up, first factorisation) is measured by a run of strain 2e-4 and counted
once per campaign run, not per unit strain. The sample starts early in the flow (strain 0.3-0.4),
where runs cost less than in steady state: docs/performance.md ("Campaigns") gives what the
steady states measured cost.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from paper_scene import scene_text, stored_configuration  # noqa: E402

FIXED_STRAIN = 2e-4


def cpu_run(thicken, text, workdir):
    """Runs one scene; returns (CPU seconds of the child, its out directory)."""
    os.makedirs(workdir, exist_ok=True)
    scene = os.path.join(workdir, "scene.toml")
    with open(scene, "w") as f:
        f.write(text)
    out, timing = os.path.join(workdir, "out"), os.path.join(workdir, "time.txt")
    done = subprocess.run(["/usr/bin/time", "-f", "%U %S", "-o", timing, thicken, "run", scene,
                           "--out", out, "--force", "--quiet"], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1:] or ["(no message)"]
        raise SystemExit(f"{os.path.basename(sys.argv[0])}: {scene} failed: {last[0]}")
    with open(timing) as f:
        user, system = (float(v) for v in f.read().split()[-2:])
    return user + system, out


def scene(n, xi, stress, strain, start):
    """The paper's scene (bench/paper_scene.py) with outputs no further apart than the strain."""
    return re.sub(r"^output_interval = .*$", f"output_interval = {min(0.01, strain):g}",
                  scene_text(n, xi, stress, strain, start), flags=re.M)


def interpolated(stresses, costs, stress):
    """Log-log interpolation (constant beyond the ends)."""
    if stress <= stresses[0]:
        return costs[0]
    for k in range(len(stresses) - 1):
        if stress <= stresses[k + 1]:
            u = math.log(stress / stresses[k]) / math.log(stresses[k + 1] / stresses[k])
            return math.exp((1 - u) * math.log(costs[k]) + u * math.log(costs[k + 1]))
    return costs[-1]


def compositions_of(campaign_file):
    """[(xi, campaign stresses, run strain)] of the campaign's [[vary]] blocks, named xi<X>."""
    with open(campaign_file, "rb") as f:
        campaign = tomllib.load(f)
    out = []
    for block in campaign["vary"]:
        m = re.fullmatch(r"xi([0-9.]+)", block.get("name", ""))
        if not m:
            sys.exit(f"campaign_estimate: {campaign_file}: a [[vary]] block named "
                     f"{block.get('name')!r}, where xi<X> (the composition) is expected")
        with open(os.path.join(os.path.dirname(campaign_file), block["base"]), "rb") as f:
            strain = tomllib.load(f)["run"]["strain"]
        out.append((float(m.group(1)), sorted(block["shear_stress"]), strain))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--n", type=int, default=2000)
    p.add_argument("--xi", type=float, nargs="+", help="compositions (default: the campaign's)")
    p.add_argument("--stress", type=float, nargs="+",
                   help="sampled stresses (default: each composition's own)")
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--warmup", type=float, default=0.3)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--keep", help="keep the runs in this directory")
    a = p.parse_args()
    if not os.path.exists(a.thicken):
        sys.exit(f"campaign_estimate: no {a.thicken} (build first: scripts/build.sh)")
    plan = {xi: (stresses, strain) for xi, stresses, strain in
            compositions_of(os.path.join(ROOT, "examples", "guy2020", "full.toml"))}
    compositions = a.xi or list(plan)
    missing = [xi for xi in compositions if xi not in plan]
    if missing:
        sys.exit(f"campaign_estimate: --xi {missing[0]:g} is not a composition of the campaign "
                 f"({', '.join(f'{xi:g}' for xi in plan)})")
    sampled = {xi: sorted(a.stress) if a.stress else plan[xi][0] for xi in compositions}
    root = tempfile.mkdtemp(prefix="thicken_campaign_", dir=a.keep)
    pool = ThreadPoolExecutor(max_workers=a.jobs)

    def warmed(xi):
        stored = stored_configuration(a.n, xi)
        if stored:
            return stored
        _, out = cpu_run(a.thicken, scene(a.n, xi, 1.0, a.warmup, None),
                         os.path.join(root, f"warmup_xi{xi:g}"))
        return os.path.join(out, "final.xyz")

    starts = dict(zip(compositions, pool.map(warmed, compositions)))
    fixed = dict(zip(compositions, pool.map(
        lambda xi: cpu_run(a.thicken, scene(a.n, xi, 1.0, FIXED_STRAIN, starts[xi]),
                           os.path.join(root, f"fixed_xi{xi:g}"))[0], compositions)))
    cases = [(xi, s) for xi in compositions for s in sampled[xi]]
    seconds = dict(zip(cases, pool.map(
        lambda c: cpu_run(a.thicken, scene(a.n, c[0], c[1], a.strain, starts[c[0]]),
                          os.path.join(root, f"xi{c[0]:g}_stress{c[1]:g}"))[0], cases)))
    print(f"CPU s per unit strain, N = {a.n}, strain {a.strain:g} from each start; fixed cost per "
          f"run in s; campaign CPU hours (each composition's stresses at its strain)")
    total = 0.0
    for xi in compositions:
        stresses, run_strain = plan[xi]
        costs = [max(seconds[(xi, s)] - fixed[xi], 1e-3) / a.strain for s in sampled[xi]]
        hours = sum(fixed[xi] + run_strain * interpolated(sampled[xi], costs, s)
                    for s in stresses) / 3600
        total += hours
        print(f"xi = {xi:g}, {len(stresses)} stresses x strain {run_strain:g}, fixed "
              f"{fixed[xi]:.2f} s: {hours:.2f} CPU hours")
        print("  " + "  ".join(f"{s:g}: {c:.0f}" for s, c in zip(sampled[xi], costs)))
    print(f"total {total:.1f} CPU hours: {total / a.jobs:.1f} hours on {a.jobs} cores")
    if not a.keep:
        shutil.rmtree(root)


if __name__ == "__main__":
    main()
