"""thicken from Python: scenes, runs and their results.

    import thicken
    scene = thicken.Scene.from_file("examples/default/scene.toml")
    run = thicken.run(scene, "out", progress=lambda done, total, seconds: print(done, total))
    run.summary["eta_r"]["mean"], run.timeseries["eta_r"]   # a dict, numpy arrays

A run goes through the same library code as `thicken run` (the output directory's lock, no
overwriting unless asked, checkpoints, summary.json); bad input raises InputError with the CLI's
message, and Ctrl-C stops a run as it stops the CLI's: its checkpoint and summary are written,
then KeyboardInterrupt is raised. Results are read from the run's directory, so any run or sweep
directory made by the CLI reads the same way (read_run, read_sweep).
"""
import csv
import json
import math
import os
from pathlib import Path

import numpy as np

from ._thicken import Error, InputError, RunFailure, __version__
from . import _thicken

__all__ = ["Scene", "Run", "Sweep", "run", "read_run", "read_sweep", "read_table", "Error", "InputError", "RunFailure",
           "__version__"]


def _toml_value(value, key):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError(f"{key} = {value} is not allowed: a finite number")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string is a JSON string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, key) for v in value) + "]"
    raise InputError(f"{key} = {value!r} is not allowed: a number, string, boolean or list")


def _toml_text(tables, prefix=""):
    """TOML text of nested dicts: values first, then one [table] per nested dict."""
    lines, nested = [], []
    for key, value in tables.items():
        if isinstance(value, dict):
            nested.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value, prefix + key)}")
    text = "\n".join(lines) + ("\n" if lines else "")
    for key, value in nested:
        name = prefix + key
        text += f"\n[{name}]\n" + _toml_text(value, name + ".")
    return text


class Scene:
    """A validated scene: its TOML text, where it came from, and the directory its relative
    paths (a particles file) are resolved against."""

    def __init__(self, text, origin="<string>", base_directory="."):
        self.text = text
        self.origin = origin
        self.base_directory = str(base_directory)
        # Every setting with its default filled in, as summary.json's "scene" echoes it.
        self.settings = json.loads(_thicken.validate_scene(text, origin, self.base_directory))

    @classmethod
    def from_file(cls, path):
        path = Path(path)
        return cls(path.read_text(), str(path), path.parent)

    @classmethod
    def from_string(cls, text, base_directory="."):
        return cls(text, "<string>", base_directory)

    @classmethod
    def from_dict(cls, tables, base_directory="."):
        """A scene from nested dicts, e.g. {"particles": {"count": 300, ...}, "control": ...}."""
        return cls(_toml_text(tables), "<dict>", base_directory)

    def with_values(self, values):
        """This scene with some keys set, by dotted name: {"control.shear_stress": 30}."""
        import tomllib
        tables = tomllib.loads(self.text)
        for key, value in values.items():
            *path, last = key.split(".")
            table = tables
            for part in path:
                table = table.setdefault(part, {})
            table[last] = value
        return Scene(_toml_text(tables), f"{self.origin} with {values}", self.base_directory)

    @classmethod
    def default(cls):
        """The scene `thicken run` runs with none given (examples/default/scene.toml)."""
        return cls(_thicken.default_scene_text(), "<default scene>")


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
    by column (a pandas DataFrame from to_pandas() where python3-pandas is installed)."""

    def __init__(self, directory):
        self.directory = Path(directory)
        path = self.directory / "summary.json"
        if not path.is_file():
            raise InputError(f"directory = \"{directory}\" is not allowed: a run directory "
                             "(it has no summary.json)")
        self.summary = json.loads(path.read_text())
        series = self.directory / "timeseries.csv"
        self.timeseries = _read_columns(series) if series.is_file() else {}

    @property
    def status(self):
        return self.summary.get("status")

    def to_pandas(self):
        import pandas
        return pandas.read_csv(self.directory / "timeseries.csv")

    def __repr__(self):
        return f"Run({str(self.directory)!r}, status={self.status!r})"


def run(scene, directory, *, progress=None, start="fresh"):
    """Runs scene (a Scene, or a path to a scene file) into directory and returns its Run.

    start: "fresh" (a new or empty directory), "overwrite" (the CLI's --force),
    "resume_or_start" (continue a checkpoint of this scene there, else overwrite; what a sweep
    runs), or "resume" (scene None: continue the directory's run with its own scene).
    progress(strain_done, strain_total, wall_seconds) is called a few times per second."""
    if start == "resume":
        if scene is not None:
            raise InputError('start = "resume" is not allowed with a scene: the run continues '
                             "with the scene stored in its checkpoint (give scene=None)")
        text, origin, base = None, "", "."
    else:
        if not isinstance(scene, Scene):
            scene = Scene.from_file(scene)
        text, origin, base = scene.text, scene.origin, scene.base_directory
    _, log = _thicken.run(text, origin, base, os.fspath(directory), start, progress)
    result = Run(directory)  # summary.json holds what the run returned
    result.log = log  # what the CLI writes to stderr before a run: a resume, a fresh start
    return result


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
