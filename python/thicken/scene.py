"""Scenes: TOML text validated by the compiled core, from a file, a string or nested dicts."""
import json
import math
from pathlib import Path

from ._core import core
from .errors import InputError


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
    if isinstance(value, dict):  # an inline table, e.g. a [[control.stage]] in a list
        return "{" + ", ".join(f"{k} = {_toml_value(v, f'{key}.{k}')}" for k, v in value.items()) + "}"
    raise InputError(f"{key} = {value!r} is not allowed: a number, string, boolean, list or dict")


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
        self.settings = json.loads(core().validate_scene(text, origin, self.base_directory))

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
        return cls(core().default_scene_text(), "<default scene>")
