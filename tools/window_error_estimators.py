#!/usr/bin/python3
"""How well a window's own samples estimate the error of its mean, on AR(1) series.

    /usr/bin/python3 tools/window_error_estimators.py [--series 2000] [--seed 1]

An AR(1) series x_i = rho x_(i-1) + e_i has autocorrelations rho^k, an integrated autocorrelation
time tau = 1/2 + rho / (1 - rho) samples, and an exact variance of its mean. For each (rho, n) the
script prints, as CSV, the median of Sokal's windowed estimate of tau (the sum of the
autocorrelations to the smallest M >= 5 tau(M)), and the mean of two variance estimates over the
exact variance: 2 tau c_0 / n from that estimate, and the spread of 8 block means (thicken's
block_average). 1 is right; below 1 understates the error. docs/model.md M9 quotes the rows of
the one-species window (30 outputs, tau = 4.5) and of a long window (1 024 outputs, tau = 9.5).
"""
import argparse

import numpy as np

CASES = ((0.8, 30), (0.8, 100), (0.8, 150), (0.9, 64), (0.9, 256), (0.9, 1024))


def ar1(rng, rho, n):
    x = rng.standard_normal() / np.sqrt(1.0 - rho * rho)  # started in the stationary state
    out = np.empty(n)
    for i, e in enumerate(rng.standard_normal(n)):
        x = rho * x + e
        out[i] = x
    return out


def sokal(v, window=5.0):
    """(tau, c_0) of a series; tau is NaN where no window fits."""
    n = len(v)
    d = v - v.mean()
    c0 = d @ d / n
    tau = 0.5
    for m in range(1, n):
        tau += (d[:n - m] @ d[m:]) / n / c0
        if m >= window * tau:
            return tau, c0
    return float("nan"), c0


def block_variance(v, blocks=8):
    """The variance of the mean from block means, the oldest remainder left out (as thicken)."""
    length = len(v) // blocks
    means = v[len(v) - blocks * length:].reshape(blocks, length).mean(axis=1)
    return means.var(ddof=1) / blocks


def exact_variance(rho, n):
    k = np.arange(1, n)
    return (1.0 + 2.0 * np.sum((1.0 - k / n) * rho ** k)) / (1.0 - rho * rho) / n


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--series", type=int, default=2000)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    rng = np.random.default_rng(a.seed)
    print("rho,samples,tau,tau_estimate_median,tau_variance_over_exact,block_variance_over_exact")
    for rho, n in CASES:
        taus, tau_var, block_var = [], [], []
        for _ in range(a.series):
            v = ar1(rng, rho, n)
            tau, c0 = sokal(v)
            taus.append(tau)
            tau_var.append(2.0 * tau * c0 / n)
            block_var.append(block_variance(v))
        exact = exact_variance(rho, n)
        print(f"{rho},{n},{0.5 + rho / (1.0 - rho):.2f},{np.nanmedian(taus):.2f},"
              f"{np.nanmean(tau_var) / exact:.2f},{np.mean(block_var) / exact:.2f}")


if __name__ == "__main__":
    main()
