"""The compiled core `_thicken`, imported when first needed: the readers (thicken.results) work
without it, scenes and runs do not."""


def core():
    try:
        from . import _thicken
    except ImportError as e:
        raise ImportError("thicken's compiled core (_thicken) is not importable: Scene and run() "
                          "need it, the readers (read_run, read_sweep, read_table) do not. It is "
                          f"built into build/python by scripts/build.sh ({e})") from e
    return _thicken
