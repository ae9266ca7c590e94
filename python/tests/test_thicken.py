"""The Python module against the CLI on the same scenes (run by ctest: python.pytest)."""
import json
import os
import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest

import thicken

SOURCE = Path(os.environ.get("THICKEN_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("THICKEN_CLI", str(SOURCE / "build" / "thicken"))

# A small frictional scene of a few seconds: 80 spheres, drag and contacts, stress control.
SMALL = {
    "particles": {"count": 80, "volume_fraction": 0.5, "size_ratio": 0.5, "small_fraction": 0.5,
                  "seed": 3},
    "control": {"mode": "stress", "shear_stress": 5.0},
    "terms": {"stokes_drag": {}, "contact_spring": {"normal_stiffness": 1000}, "friction": {}},
    "run": {"strain": 0.2, "output_interval": 0.01, "average_from": 0.0},
}


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def test_a_scene_from_a_dict_a_string_and_a_file_is_the_same_scene(tmp_path):
    from_dict = thicken.Scene.from_dict(SMALL)
    path = tmp_path / "scene.toml"
    path.write_text(from_dict.text)
    from_file = thicken.Scene.from_file(path)
    from_string = thicken.Scene.from_string(from_dict.text)
    assert from_dict.settings == from_file.settings == from_string.settings
    assert from_dict.settings["particles"]["count"] == 80
    assert from_dict.settings["terms"]["friction"]["mu"] == 1.0  # the default filled in


def test_bad_input_raises_the_clis_message(tmp_path):
    bad = json.loads(json.dumps(SMALL))
    bad["particles"]["volume_fraction"] = 1.2
    scene = tmp_path / "bad.toml"
    scene.write_text(thicken.Scene.from_dict(SMALL).text.replace("0.5\n", "1.2\n", 1))
    with pytest.raises(thicken.InputError) as python:
        thicken.Scene.from_file(scene)
    assert isinstance(python.value, ValueError)
    result = cli("run", str(scene), "--out", str(tmp_path / "out"), "-q")
    assert result.returncode == 2
    assert result.stderr.strip() == "thicken: error: " + str(python.value)
    assert "particles.volume_fraction = 1.2 is not allowed" in str(python.value)
    with pytest.raises(thicken.InputError, match="particles.volume_fraction = 1.2"):
        thicken.Scene.from_dict(bad)


def test_a_run_gives_the_clis_results_and_reports_progress(tmp_path):
    scene = thicken.Scene.from_dict(SMALL)
    calls = []
    run = thicken.run(scene, tmp_path / "py", progress=lambda *p: calls.append(p))
    assert run.status == "complete"
    assert calls and calls[-1][0] == pytest.approx(0.2) and calls[-1][1] == pytest.approx(0.2)
    (tmp_path / "scene.toml").write_text(scene.text)
    assert cli("run", str(tmp_path / "scene.toml"), "--out", str(tmp_path / "cli"),
               "-q").returncode == 0
    other = thicken.read_run(tmp_path / "cli")
    # The same library code: the same numbers, to the last digit, in every column but the
    # wall time.
    assert run.summary["eta_r"] == other.summary["eta_r"]
    assert sorted(run.timeseries) == sorted(other.timeseries)
    for column, values in run.timeseries.items():
        if column != "wall_seconds":
            assert np.array_equal(values, other.timeseries[column], equal_nan=True), column
    assert run.timeseries["strain"][-1] == pytest.approx(0.2)
    # The window mean is the summary's (every sample of the window, equally spaced in strain).
    assert run.summary["eta_r"]["mean"] > 1.0


def test_results_are_never_overwritten_unless_asked(tmp_path):
    scene = thicken.Scene.from_dict(SMALL)
    thicken.run(scene, tmp_path / "out")
    with pytest.raises(thicken.InputError, match="directory"):
        thicken.run(scene, tmp_path / "out")
    again = thicken.run(scene, tmp_path / "out", start="resume_or_start")
    assert again.status == "complete"  # complete already: nothing to do


def test_ctrl_c_stops_a_run_cleanly_and_it_resumes(tmp_path):
    # Strain 4 takes about 1.5 s, and progress reports come every 0.5 s: the first comes mid-run,
    # and the SIGINT it sends stops the run at its next step.
    scene = dict(SMALL, run=dict(SMALL["run"], strain=4.0, checkpoint_interval=0.1))
    sent = []

    def interrupt(done, total, seconds):
        if done < total and not sent:
            sent.append(done)
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        thicken.run(thicken.Scene.from_dict(scene), tmp_path / "out", progress=interrupt)
    stopped = thicken.read_run(tmp_path / "out")
    assert stopped.status == "stopped"
    assert sent[0] <= stopped.summary["final_strain"] < 4.0
    resumed = thicken.run(None, tmp_path / "out", start="resume")
    assert resumed.status == "complete"


def test_a_sweep_directory_reads_as_its_flow_curve_and_runs(tmp_path):
    (tmp_path / "scene.toml").write_text(thicken.Scene.from_dict(SMALL).text)
    (tmp_path / "sweep.toml").write_text(
        'base = "scene.toml"\njobs = 2\n[vary]\nshear_stress = [2, 5]\n')
    assert cli("sweep", str(tmp_path / "sweep.toml")).returncode == 0
    sweep = thicken.read_sweep(tmp_path / "sweep")
    assert sorted(sweep.runs) == ["stress2", "stress5"]
    assert sorted(sweep.flow_curve["control_value"]) == [2.0, 5.0]
    assert all(r.status == "complete" for r in sweep.runs.values())
    five = list(sweep.flow_curve["run"]).index("stress5")
    assert sweep.flow_curve["eta_r"][five] == sweep.runs["stress5"].summary["eta_r"]["mean"]
    with pytest.raises(thicken.InputError, match="a sweep directory"):
        thicken.read_sweep(tmp_path)


def test_with_values_sets_keys_by_dotted_name_and_validates():
    scene = thicken.Scene.from_dict(SMALL).with_values({"control.shear_stress": 7.5,
                                                        "terms.friction.mu": 0.5})
    assert scene.settings["control"]["shear_stress"] == 7.5
    assert scene.settings["terms"]["friction"]["mu"] == 0.5
    assert scene.settings["particles"]["count"] == 80
    with pytest.raises(thicken.InputError, match="terms.friction.mu = -1"):
        scene.with_values({"terms.friction.mu": -1.0})


def test_the_readers_work_without_the_compiled_core(tmp_path):
    # The package's sources alone (python/, no _thicken built): a run made by the CLI reads,
    # and a scene says what it needs.
    (tmp_path / "scene.toml").write_text(thicken.Scene.from_dict(SMALL).text)
    assert cli("run", str(tmp_path / "scene.toml"), "--out", str(tmp_path / "run"),
               "-q").returncode == 0
    script = (
        "import thicken, json, sys\n"
        "run = thicken.read_run(sys.argv[1])\n"
        "print(json.dumps([run.status, run.summary['eta_r']['mean'], len(run.timeseries['strain'])]))\n"
        "try:\n"
        "    thicken.Scene.from_string('')\n"
        "except ImportError as e:\n"
        "    print(e)\n"
        "try:\n"
        "    thicken.read_run(sys.argv[1] + '/nothing')\n"
        "except thicken.InputError as e:\n"
        "    print(type(e).__name__, isinstance(e, ValueError), isinstance(e, thicken.Error))\n")
    result = subprocess.run(["/usr/bin/python3", "-c", script, str(tmp_path / "run")],
                            capture_output=True, text=True, cwd=tmp_path,
                            env=dict(os.environ, PYTHONPATH=str(SOURCE / "python")))
    assert result.returncode == 0, result.stderr
    first, second, third = result.stdout.splitlines()
    status, eta_r, rows = json.loads(first)
    with_core = thicken.read_run(tmp_path / "run")
    assert (status, eta_r, rows) == ("complete", with_core.summary["eta_r"]["mean"],
                                     len(with_core.timeseries["strain"]))
    assert "compiled core (_thicken) is not importable" in second
    assert third == "InputError True True"


def test_the_cores_errors_are_the_packages_classes():
    with pytest.raises(thicken.InputError) as error:
        thicken.run(thicken.Scene.from_dict(SMALL), "unused", start="sideways")
    assert type(error.value) is thicken.errors.InputError
    assert isinstance(error.value, thicken.Error) and isinstance(error.value, ValueError)
    assert 'start = "sideways" is not allowed' in str(error.value)


def test_a_protocol_run_reads_as_its_stages(tmp_path):
    # Two stresses in one run: stages.csv by column, one row per stage, each holding its stress.
    scene = json.loads(json.dumps(SMALL))
    del scene["control"]["shear_stress"]
    scene["control"]["stage"] = [{"shear_stress": [2.0, 8.0], "steps": 2, "strain": 0.1}]
    del scene["run"]["strain"], scene["run"]["average_from"]
    run = thicken.run(thicken.Scene.from_dict(scene), tmp_path / "out")
    assert list(run.stages["control_value"]) == [2.0, 8.0]
    assert np.allclose(run.stages["sigma_xz"], [2.0, 8.0], rtol=1e-8)
    assert list(np.unique(run.timeseries["stage"])) == [0.0, 1.0]
    assert run.summary["stages"][1]["means"]["eta_r"]["mean"] == run.stages["eta_r"][1]
