#!/usr/bin/python3
"""Estimate what the paper's full campaign (examples/guy2020/full.toml) costs on this machine by
running a sample of it: every composition of the campaign at a few stresses, N = 2000, a short
strain each, two runs at a time as `thicken sweep --jobs 2` runs them. Prints CPU seconds per unit
strain on the grid and the campaign's total, the 15 stresses interpolated log-log between the
sampled ones. A figure printer, not a test (docs/performance.md, "Campaigns").

    /usr/bin/python3 bench/campaign_estimate.py [--thicken build/thicken] [--n 2000]
        [--stress 0.01 0.1 1 10 100 300] [--strain 0.02] [--warmup 0.3] [--jobs 2] [--keep DIR]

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


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--n", type=int, default=2000)
    p.add_argument("--xi", type=float, nargs="+", help="compositions (default: the campaign's)")
    p.add_argument("--stress", type=float, nargs="+", default=[0.01, 0.1, 1, 10, 100, 300])
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--warmup", type=float, default=0.3)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--keep", help="keep the runs in this directory")
    a = p.parse_args()
    if not os.path.exists(a.thicken):
        sys.exit(f"campaign_estimate: no {a.thicken} (build first: scripts/build.sh)")
    with open(os.path.join(ROOT, "examples", "guy2020", "full.toml"), "rb") as f:
        campaign = tomllib.load(f)
    with open(os.path.join(ROOT, "examples", "guy2020", "scene.toml"), "rb") as f:
        run_strain = tomllib.load(f)["run"]["strain"]
    compositions = a.xi or campaign["vary"]["xi"]
    campaign_stresses = campaign["vary"]["shear_stress"]
    stresses = sorted(a.stress)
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
    cases = [(xi, s) for s in stresses for xi in compositions]
    seconds = dict(zip(cases, pool.map(
        lambda c: cpu_run(a.thicken, scene(a.n, c[0], c[1], a.strain, starts[c[0]]),
                          os.path.join(root, f"xi{c[0]:g}_stress{c[1]:g}"))[0], cases)))
    print(f"CPU s per unit strain, N = {a.n}, strain {a.strain:g} from each start; fixed cost per "
          f"run in s; campaign CPU hours ({len(campaign_stresses)} stresses x strain "
          f"{run_strain:g})")
    print("xi     fixed " + " ".join(f"{s:>7g}" for s in stresses) + "   hours")
    total = 0.0
    for xi in compositions:
        costs = [max(seconds[(xi, s)] - fixed[xi], 1e-3) / a.strain for s in stresses]
        hours = sum(fixed[xi] + run_strain * interpolated(stresses, costs, s)
                    for s in campaign_stresses) / 3600
        total += hours
        print(f"{xi:<5g} {fixed[xi]:6.2f} " + " ".join(f"{c:7.0f}" for c in costs) +
              f"   {hours:5.2f}")
    print(f"total {total:.1f} CPU hours: {total / a.jobs:.1f} hours on {a.jobs} cores")
    if not a.keep:
        shutil.rmtree(root)


if __name__ == "__main__":
    main()
