"""thicken from Python: scenes, runs and their results.

    import thicken
    scene = thicken.Scene.from_file("examples/default/scene.toml")
    run = thicken.run(scene, "out", progress=lambda done, total, seconds: print(done, total))
    run.summary["eta_r"]["mean"], run.timeseries["eta_r"]   # a dict, numpy arrays

A run goes through the same library code as `thicken run` (the output directory's lock, no
overwriting unless asked, checkpoints, summary.json); bad input raises InputError with the CLI's
message, and Ctrl-C stops a run as it stops the CLI's: its checkpoint and summary are written,
then KeyboardInterrupt is raised. Results are read from the run's directory, so any run or sweep
directory made by the CLI reads the same way (read_run, read_sweep). The readers are pure Python
(thicken.results) and work where the compiled core is not built.
"""
import os

from ._core import core
from .errors import Error, InputError, RunFailure
from .results import Run, Sweep, read_run, read_sweep, read_table
from .scene import Scene

__all__ = ["Scene", "Run", "Sweep", "run", "read_run", "read_sweep", "read_table", "Error", "InputError", "RunFailure",
           "__version__"]


def __getattr__(name):
    if name == "__version__":  # from the compiled core, the version the CLI prints
        return core().__version__
    raise AttributeError(f"module 'thicken' has no attribute {name!r}")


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
    _, log = core().run(text, origin, base, os.fspath(directory), start, progress)
    result = Run(directory)  # summary.json holds what the run returned
    result.log = log  # what the CLI writes to stderr before a run: a resume, a fresh start
    return result
