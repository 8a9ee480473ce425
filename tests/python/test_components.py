"""Python controllers and estimators in the registries: in a run, in the components table, in a
batch (children through python3 -m fieldtrack), and through the in-process command line."""

import os
import subprocess
import sys

import numpy as np

import fieldtrack
import trivial_components  # noqa: F401  (registers test_constant and test_gps_only)
from conftest import HERE


def test_a_python_controller_and_estimator_close_the_loop():
    run = fieldtrack.run(preset="kinematic", seed=1,
                         set={"duration_s": 10, "controller": "test_constant", "estimator": "test_gps_only"})
    assert run.summary["controller"] == "test_constant"
    assert run.summary["estimator"] == "test_gps_only"
    assert np.all(run.samples["cmd_u1_mps"] == 1.0)
    # The estimate is the GPS fix, as the Python estimator says.
    assert np.array_equal(run.samples["est_x_m"], run.samples["meas_gps_x_m"])
    assert "test_constant" in fieldtrack.components()


def test_a_batch_runs_a_python_controller_in_its_children(tmp_path):
    summary = fieldtrack.batch(preset="kinematic", set={"duration_s": 5, "controller": "test_constant"},
                               runs=2, jobs=2, out=tmp_path / "b")
    runs = [fieldtrack.read_run(tmp_path / "b" / "runs" / d) for d in sorted(os.listdir(tmp_path / "b" / "runs"))]
    assert len(runs) == 2
    for r in runs:
        assert r.summary["controller"] == "test_constant"
        assert np.all(r.samples["cmd_u1_mps"] == 1.0)
    assert summary["complete"] is True
    assert summary["runs"]["ok"] == 2 and summary["runs"]["failed"] == 0


def test_python_m_fieldtrack_imports_a_module_and_runs_the_cli(tmp_path):
    env = dict(os.environ)
    p = subprocess.run([sys.executable, "-m", "fieldtrack", "--import", os.path.join(HERE, "trivial_components.py"),
                        "run", "--preset", "kinematic", "--set", "duration_s=3", "--set", "controller=test_constant",
                        "--out", str(tmp_path / "r")], capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert fieldtrack.read_run(tmp_path / "r").summary["controller"] == "test_constant"
    bad = subprocess.run([sys.executable, "-m", "fieldtrack", "run", "--set", "nmpc.horizn=3", "--out",
                          str(tmp_path / "x")], capture_output=True, text=True, env=env, timeout=120)
    assert bad.returncode == 2
    assert "nmpc.horizon" in bad.stderr
    assert not (tmp_path / "x").exists()
