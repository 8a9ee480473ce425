"""fieldtrack.run and read_run: the same run directory as the command line, the same structures
from a run and from its directory."""

import filecmp
import json

import numpy as np

import fieldtrack
from conftest import run_cli

# Wall-clock values: never equal between two runs.
WALL_CLOCK = ("realtime_factor", "timing_us", "fieldtrack_version")


def deterministic(summary):
    return {k: v for k, v in summary.items() if k not in WALL_CLOCK}


def values(scenario_yaml):
    """The lines of a scenario.yaml without their comments."""
    lines = [line.split("#", 1)[0].rstrip() for line in scenario_yaml.read_text().splitlines()]
    return [line for line in lines if line]


def assert_samples_equal(a, b):
    assert list(a) == list(b)
    for name in a:
        assert a[name].dtype == b[name].dtype, name
        assert np.array_equal(a[name], b[name], equal_nan=a[name].dtype.kind == "f"), name


def test_samples_have_every_column_of_the_table_with_its_unit_in_the_docstring():
    run = fieldtrack.run(preset="kinematic", seed=1, set={"duration_s": 5})
    assert list(run.samples) == [c[0] for c in fieldtrack.SAMPLE_COLUMNS]
    assert run.samples["segment"].dtype.kind == "U"
    assert run.samples["gps_valid"].dtype == np.int64
    assert len(run.samples["t_s"]) == run.summary["samples"] == 26
    for name, unit, _meaning, _fmt in fieldtrack.SAMPLE_COLUMNS:
        assert "%s [%s]" % (name, unit or "-") in fieldtrack.Run.__doc__


def test_run_writes_the_cli_run_directory_and_read_run_gives_the_same_structures(fieldtrack_exe, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    status, _out, err = run_cli(fieldtrack_exe, "run", "--preset", "paper", "--seed", "1",
                                "--set", "nmpc.horizon=20", "--out", str(cli_dir))
    assert status == 0, err
    run = fieldtrack.run(preset="paper", seed=1, set={"nmpc.horizon": 20}, out=py_dir)
    assert filecmp.cmp(cli_dir / "samples.csv", py_dir / "samples.csv", shallow=False)
    # The same values; the comments list the registered components, Python ones included.
    assert values(cli_dir / "scenario.yaml") == values(py_dir / "scenario.yaml")

    from_cli = fieldtrack.read_run(cli_dir)
    assert_samples_equal(run.samples, from_cli.samples)
    assert deterministic(run.summary) == deterministic(from_cli.summary)
    assert deterministic(run.summary) == deterministic(json.loads((py_dir / "summary.json").read_text()))
    assert run.summary["scenario"]["nmpc"]["horizon"] == 20
    assert list(from_cli.timing) == list(run.timing)


def test_a_scenario_object_runs_like_its_keywords():
    sc = fieldtrack.Scenario(preset="kinematic", set={"duration_s": 10, "kinematic.kappa": 0.9})
    assert sc["kinematic.kappa"] == 0.9
    a = fieldtrack.run(sc, seed=3)
    b = fieldtrack.run(preset="kinematic", seed=3, set={"duration_s": 10, "kinematic.kappa": 0.9})
    assert_samples_equal(a.samples, b.samples)
    assert a.summary["seed"] == 3


def test_to_pandas_holds_the_samples():
    import pytest

    pandas = pytest.importorskip("pandas")
    run = fieldtrack.run(preset="kinematic", set={"duration_s": 2})
    df = run.to_pandas()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == list(run.samples)
    assert np.array_equal(df["t_s"].to_numpy(), run.samples["t_s"])
