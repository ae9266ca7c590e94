"""Readers of the directories the CLI, a sweep or thicken.run() write: pure Python and numpy, so
that results read where the compiled core is not built (tools/plot_flow_curves.py)."""
import csv
import json
from pathlib import Path

import numpy as np

from .errors import InputError


def _read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        cells = [r[k] if k < len(r) else "" for r in body]
        try:
            columns[name] = np.array([float(c) if c != "" else np.nan for c in cells])
        except ValueError:
            columns[name] = np.array(cells, dtype=object)
    return columns


class Run:
    """The results in a run directory: summary.json as a dict, timeseries.csv as numpy arrays
    by column (a pandas DataFrame from to_pandas() where python3-pandas is installed), and for a
    protocol ([[control.stage]]) stages.csv by column: one row per stage."""

    def __init__(self, directory):
        self.directory = Path(directory)
        path = self.directory / "summary.json"
        if not path.is_file():
            raise InputError(f"directory = \"{directory}\" is not allowed: a run directory "
                             "(it has no summary.json)")
        self.summary = json.loads(path.read_text())
        series = self.directory / "timeseries.csv"
        self.timeseries = _read_columns(series) if series.is_file() else {}
        stages = self.directory / "stages.csv"
        self.stages = _read_columns(stages) if stages.is_file() else {}

    @property
    def status(self):
        return self.summary.get("status")

    def to_pandas(self):
        import pandas
        return pandas.read_csv(self.directory / "timeseries.csv")

    def __repr__(self):
        return f"Run({str(self.directory)!r}, status={self.status!r})"


def read_run(directory):
    """The Run in a directory made by `thicken run`, a sweep or run()."""
    return Run(directory)


def read_table(path):
    """A CSV table the tools write (flowcurve.csv, predictions.csv) as numpy arrays by column:
    numbers as floats (empty cells NaN), other columns as strings."""
    if not Path(path).is_file():
        raise InputError(f"path = \"{path}\" is not allowed: a CSV table (no such file)")
    return _read_columns(path)


class Sweep:
    """A sweep directory: flow_curve (flowcurve.csv by column, as `thicken sweep --collect`
    writes it), runs ({name: Run} of the runs with a summary), and to_pandas() of the flow curve
    where python3-pandas is installed."""

    def __init__(self, directory):
        self.directory = Path(directory)
        table = self.directory / "flowcurve.csv"
        if not table.is_file():
            raise InputError(f"directory = \"{directory}\" is not allowed: a sweep directory "
                             "with a flowcurve.csv (thicken sweep SWEEP.toml --collect writes it)")
        self.flow_curve = _read_columns(table)
        self.runs = {d.name: Run(d) for d in sorted((self.directory / "runs").glob("*"))
                     if (d / "summary.json").is_file()}

    def to_pandas(self):
        import pandas
        return pandas.read_csv(self.directory / "flowcurve.csv")

    def __repr__(self):
        return f"Sweep({str(self.directory)!r}, {len(self.runs)} runs)"


def read_sweep(directory):
    """The Sweep in a directory made by `thicken sweep`."""
    return Sweep(directory)
