"""The studies' tables: runs of one setting from several seeds combined, and the CSV written."""
import csv
import math


def mean_sem(summary, key):
    """An observable's window mean and standard error from a summary.json dict."""
    entry = summary.get(key) or {}
    return entry.get("mean"), entry.get("sem") or 0.0


def combine(values):
    """Mean of the seeds' means; its error from theirs (and their scatter when larger)."""
    means = [m for m, _ in values]
    mean = sum(means) / len(means)
    own = math.sqrt(sum(e * e for _, e in values)) / len(values)
    if len(values) > 1:
        scatter = math.sqrt(sum((m - mean) ** 2 for m in means) / (len(means) - 1) / len(means))
        own = max(own, scatter)
    return mean, own


def jamming_fraction(phi, eta, eta_sem):
    """phi_J = phi / (1 - eta_r^-1/2), WC's Eq. 1 for a measured viscosity, with its error."""
    phi_j = phi / (1.0 - eta ** -0.5)
    return phi_j, phi * 0.5 * eta ** -1.5 / (1.0 - eta ** -0.5) ** 2 * eta_sem


def write_csv(path, rows):
    """rows (dicts with the same keys) as a CSV table; says where."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}")
