#!/usr/bin/python3
"""Benchmark driver: the paper's scene (examples/guy2020/scene.toml) at chosen N, xi and stresses,
each sheared by a short strain with `thicken run`; prints wall seconds and right-hand sides per
unit strain and the time split of summary.json. A figure printer, not a test.

    /usr/bin/python3 bench/paper_scene.py [--thicken build/thicken] [--n 500 2000]
        [--xi 0.2 1] [--stress 1 10] [--strain 0.3] [--from CONFIG.xyz] [--baseline]
        [--integrator KEY=VALUE ...] [--friction KEY=VALUE ...] [--repeat 1] [--keep DIR]
        [--warmup STRAIN]

Each case starts from the stored warmed-up configuration bench/configs/paper_n<N>_xi<xi>.xyz when
there is one (the paper's scene sheared at sigma/sigma0 = 1 to strain 1 (N = 500) or 0.4 (N =
2000), springs relaxed), else from a generated one (then the figures include the start-up
transient); --from overrides both, and its particles then fix N and xi. --baseline also runs the
fixed-step Euler baseline at LF-DEM's disp_max = 1e-3 on every case. --integrator sets extra
[integrator] keys (rtol=1e-3), --friction extra [terms.friction] keys of the measured runs, not of
the warm-ups (coulomb_bound='"mu_fn"': the scaling study compares the bounds from one start). CPU
seconds are the child's user + system time; several repeats give the median. --warmup shears a
generated configuration by STRAIN at sigma/sigma0 = 1 first (where no configuration is stored, or
always with --warmup-all) and starts from its end: the scaling study over N uses it, all sizes from
the same kind of start. Peak resident memory comes from /usr/bin/time.
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SPLIT = ("neighbours", "pair_terms", "friction", "assembly", "factorize", "solve", "events",
         "relayout", "integrator_and_outputs")


def stored_configuration(n, xi):
    path = os.path.join(HERE, "configs", f"paper_n{n}_xi{xi:g}.xyz")
    return path if os.path.exists(path) else None


def scene_text(n, xi, stress, strain, start, integrator=None, friction=None):
    with open(os.path.join(ROOT, "examples", "guy2020", "scene.toml")) as f:
        lines = f.read().splitlines()
    extra = {"[integrator]": integrator or {}, "[terms.friction]": friction or {}}
    out, section = [], None
    for line in lines:
        s = line.strip()
        if s.startswith("["):
            section = s
        key = s.split("=")[0].strip() if "=" in s else None
        if section == "[particles]" and start and key is not None:
            continue  # the generator keys give way to the file
        if section == "[particles]" and key == "count":
            line = f"count = {n}"
        elif section == "[particles]" and key == "small_fraction":
            line = f"small_fraction = {xi}"
        elif section == "[control]" and key == "shear_stress":
            line = f"shear_stress = {stress}"
        elif section == "[run]" and key == "strain":
            line = f"strain = {strain}"
        elif section == "[run]" and key == "output_interval":
            line = f"output_interval = {min(0.01, strain):g}"  # the scene's 0.01, or the strain
        elif section == "[run]" and key == "average_from":
            line = "average_from = 0.0"
        elif section == "[run]" and key == "average_to":
            line = f"average_to = {strain}"
        if key in extra.get(section, {}):
            continue
        out.append(line)
        if s == "[particles]" and start:
            out.append(f'file = "{os.path.abspath(start)}"')
        out += [f"{k} = {v}" for k, v in extra.get(s, {}).items()]
    return "\n".join(out) + "\n"


def switches(summary):
    """The friction switches of a run (0 without friction)."""
    events = summary.get("events", {})
    return sum(events.get(k, 0) for k in ("friction_on", "friction_off", "stick_to_slide",
                                           "slide_to_stick"))


def run_case(thicken, text, workdir):
    scene = os.path.join(workdir, "scene.toml")
    with open(scene, "w") as f:
        f.write(text)
    out = os.path.join(workdir, "out")
    timing = os.path.join(workdir, "time.txt")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(["/usr/bin/time", "-f", "%M", "-o", timing, thicken, "run", scene, "--out", out,
                    "--force", "--quiet"], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    summary["cpu_seconds"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(timing) as f:
        summary["peak_rss_mb"] = int(f.read().split()[-1]) / 1024
    return summary


def file_composition(path):
    """N and xi (the small spheres' share of the particle volume) of an extended-XYZ file, whose
    first column is the species: 1 large, 2 small."""
    with open(path) as f:
        n = int(f.readline())
        f.readline()
        rows = [line.split() for _, line in zip(range(n), f)]
    volume = {1: 0.0, 2: 0.0}
    for row in rows:
        volume[int(row[0])] += float(row[-1]) ** 3
    return n, volume[2] / (volume[1] + volume[2])


def warmed_configuration(thicken, n, xi, strain, keep):
    """A generated configuration sheared by `strain` at sigma/sigma0 = 1: its final.xyz."""
    work = tempfile.mkdtemp(prefix=f"thicken_warmup_n{n}_", dir=keep)
    run_case(thicken, scene_text(n, xi, 1.0, strain, None), work)
    return os.path.join(work, "out", "final.xyz")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--thicken", default=os.path.join(ROOT, "build", "thicken"))
    p.add_argument("--n", type=int, nargs="+", default=[500])
    p.add_argument("--xi", type=float, nargs="+", default=[0.2])
    p.add_argument("--stress", type=float, nargs="+", default=[1.0, 10.0])
    p.add_argument("--strain", type=float, default=0.3)
    p.add_argument("--from", dest="start", help="starting configuration (extended XYZ)")
    p.add_argument("--baseline", action="store_true", help="also the Euler baseline")
    p.add_argument("--integrator", nargs="*", default=[], help="extra [integrator] KEY=VALUE")
    p.add_argument("--friction", nargs="*", default=[], help="extra [terms.friction] KEY=VALUE")
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--keep", help="keep the runs in this directory")
    p.add_argument("--warmup", type=float, default=0.0,
                   help="warm up generated configurations by this strain (no stored one)")
    p.add_argument("--warmup-all", action="store_true", help="--warmup even where one is stored")
    a = p.parse_args()
    if a.keep:
        os.makedirs(a.keep, exist_ok=True)  # the runs go in new subdirectories of it
    if not os.path.exists(a.thicken):
        sys.exit(f"paper_scene: no {a.thicken} (build first: scripts/build.sh)")
    extra = dict(kv.split("=", 1) for kv in a.integrator)
    friction = dict(kv.split("=", 1) for kv in a.friction)
    variants = [("cvode", extra)]
    if a.baseline:
        variants.append(("euler", {"method": '"euler"', "disp_max": "1e-3"}))
    print("N     xi    sigma  method  CPU s/strain  wall s/strain  rhs/strain  steps/strain  "
          "switches/strain  eta_r   f      start   RSS MB  split (% of wall)")
    for n in a.n:
        for xi in a.xi:
            start = a.start or (None if a.warmup_all else stored_configuration(n, xi))
            kind = "given" if a.start else "stored" if start else "fresh"
            shown_n, shown_xi = n, xi
            if a.start:  # its particles fix N and xi
                shown_n, shown_xi = file_composition(a.start)
            if start is None and a.warmup > 0:
                start = warmed_configuration(a.thicken, n, xi, a.warmup, a.keep)
                kind = "warmed"
            for stress in a.stress:
                for name, keys in variants:
                    cpus, walls, last = [], [], None
                    for _ in range(a.repeat):
                        work = tempfile.mkdtemp(prefix="thicken_bench_", dir=a.keep)
                        last = run_case(a.thicken,
                                        scene_text(n, xi, stress, a.strain, start, keys, friction),
                                        work)
                        cpus.append(last["cpu_seconds"])
                        walls.append(last["wall_seconds"])
                        if not a.keep:
                            shutil.rmtree(work)
                    strain = a.strain
                    wall = statistics.median(walls)
                    split = last.get("time_split", {})
                    parts = " ".join(f"{k[:6]} {100 * split[k] / last['wall_seconds']:.0f}"
                                     for k in SPLIT if k in split)
                    f = last.get("f", {}).get("mean")
                    print(f"{shown_n:<5d} {shown_xi:<5.3g} {stress:<6g} {name:7s} "
                          f"{statistics.median(cpus) / strain:12.1f}  {wall / strain:13.1f}  "
                          f"{last['solver']['rhs_evals'] / strain:10.0f}  "
                          f"{last['solver']['steps'] / strain:12.0f}  "
                          f"{switches(last) / strain:15.0f}  "
                          f"{last['eta_r']['mean']:6.2f}  "
                          f"{f if f is not None else float('nan'):5.3f}  "
                          f"{kind:6s}  {last['peak_rss_mb']:6.1f}  "
                          f"{parts}", flush=True)


if __name__ == "__main__":
    main()
