#!/usr/bin/python3
"""Two thicken binaries on one scene, run in turn (A B A B ...), and their CPU ratio pair by pair.

    /usr/bin/python3 bench/interleaved_runs.py SCENE.toml --a NEW/thicken --b OLD/thicken
        [--runs 5] [--cpu 0] [--csv OUT.csv]

Each run is `thicken run SCENE --out DIR` in a fresh temporary directory, pinned to one processor
(--cpu). CPU seconds are the child's user + system time and peak memory its maximum resident set,
both from the operating system's accounting of the finished child (os.wait4). Pairing keeps the
ratio meaningful while the machine's speed drifts: quote the median of the paired ratios
(docs/performance.md, "How the figures are taken"). One unmeasured run of each goes first. A figure
printer, not a test: it judges nothing.
"""

import argparse
import csv
import os
import shutil
import statistics
import subprocess
import sys
import tempfile


def run_once(binary, scene, cpu):
    out = tempfile.mkdtemp(prefix="thicken_interleaved_")
    shutil.rmtree(out)  # thicken run makes the directory and refuses an existing one
    try:
        process = subprocess.Popen(
            [binary, "run", scene, "--out", out],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            preexec_fn=(lambda: os.sched_setaffinity(0, {cpu})) if cpu is not None else None,
        )
        _, status, usage = os.wait4(process.pid, 0)
        code = os.waitstatus_to_exitcode(status)
        if code != 0:
            sys.exit(f"interleaved_runs: {binary} run {scene} exited with {code}")
        return usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--a", required=True, help="the binary measured")
    parser.add_argument("--b", required=True, help="the baseline binary")
    parser.add_argument("--runs", type=int, default=5, help="pairs of runs (default 5)")
    parser.add_argument("--cpu", type=int, default=0, help="processor to pin to; -1: none")
    parser.add_argument("--csv", help="write every run's figures here")
    args = parser.parse_args()
    if args.runs < 1:
        sys.exit(f"interleaved_runs: --runs = {args.runs}; at least 1 is allowed")
    if args.csv and os.path.exists(args.csv):
        sys.exit(f"interleaved_runs: --csv {args.csv} exists; it is never written over")
    cpu = None if args.cpu < 0 else args.cpu
    for binary in (args.a, args.b):
        if not os.access(binary, os.X_OK):
            sys.exit(f"interleaved_runs: {binary} is not an executable file")
        run_once(binary, args.scene, cpu)
    rows = []
    for k in range(args.runs):
        a_cpu, a_peak = run_once(args.a, args.scene, cpu)
        b_cpu, b_peak = run_once(args.b, args.scene, cpu)
        rows.append({"pair": k, "a_cpu_s": a_cpu, "b_cpu_s": b_cpu, "a_peak_mib": a_peak,
                     "b_peak_mib": b_peak, "ratio": a_cpu / b_cpu})
        print(f"pair {k}: A {a_cpu:.3f} s, B {b_cpu:.3f} s, A/B {a_cpu / b_cpu:.4f}", flush=True)
    ratios = [r["ratio"] for r in rows]
    for name, key in (("A cpu s", "a_cpu_s"), ("B cpu s", "b_cpu_s"), ("A peak MiB", "a_peak_mib"),
                      ("B peak MiB", "b_peak_mib")):
        values = [r[key] for r in rows]
        print(f"{name:11s} median {statistics.median(values):.3f}  "
              f"(min {min(values):.3f}, max {max(values):.3f})")
    print(f"A/B cpu     median {statistics.median(ratios):.4f}  "
          f"(min {min(ratios):.4f}, max {max(ratios):.4f})")
    if args.csv:
        with open(args.csv, "x", newline="") as f:  # never over an earlier result
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)


if __name__ == "__main__":
    main()
