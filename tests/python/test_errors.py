"""Bad input raises Python exceptions carrying the command line's exact messages; nothing on these
paths aborts the interpreter."""

import os

import pytest

import fieldtrack
from conftest import run_cli


def cli_error(exe, *args, tmp):
    status, _out, err = run_cli(exe, "run", *args, "--out", os.path.join(tmp, "cli"))
    assert status == 2, err
    assert err.startswith("fieldtrack: error: ")
    return err[len("fieldtrack: error: "):].strip()


def test_wrong_key_raises_scenario_error_with_the_cli_message_and_suggestion(fieldtrack_exe, tmp_path):
    with pytest.raises(fieldtrack.ScenarioError) as e:
        fieldtrack.Scenario(set={"nmpc.horizn": 20})
    assert isinstance(e.value, ValueError)
    assert e.value.key == "nmpc.horizn"
    assert "nmpc.horizon" in str(e.value)  # the suggestion
    assert str(e.value) == cli_error(fieldtrack_exe, "--set", "nmpc.horizn=20", tmp=str(tmp_path))


def test_out_of_range_and_wrong_type_give_the_cli_messages(fieldtrack_exe, tmp_path):
    for key, value, text in (("nmpc.horizon", 0, "0"), ("nmpc.horizon", 1.5, "1.5"),
                             ("nmpc.fixed_params", "maybe", "maybe")):
        with pytest.raises(fieldtrack.ScenarioError) as e:
            fieldtrack.run(preset="kinematic", set={key: value})
        assert e.value.key == key
        assert str(e.value) == cli_error(fieldtrack_exe, "--preset", "kinematic", "--set",
                                         "%s=%s" % (key, text), tmp=str(tmp_path))


def test_unknown_preset_and_bad_file_line_are_scenario_errors(fieldtrack_exe, tmp_path):
    with pytest.raises(fieldtrack.ScenarioError) as e:
        fieldtrack.Scenario(preset="swamp")
    assert "swamp" in str(e.value) and "paper" in str(e.value)
    bad = tmp_path / "bad.yaml"
    bad.write_text("nmpc:\n  horizon: 20\n  wieght_x: 3\n")
    with pytest.raises(fieldtrack.ScenarioError) as e:
        fieldtrack.Scenario(file=bad)
    assert str(e.value) == cli_error(fieldtrack_exe, str(bad), tmp=str(tmp_path))
    assert ":3:" in str(e.value)  # the line of the wrong key


def test_unknown_controller_names_the_registered_ones():
    with pytest.raises(fieldtrack.ScenarioError) as e:
        fieldtrack.Scenario(set={"controller": "carrot"})
    assert "pure_pursuit" in str(e.value)


def test_a_python_controller_that_raises_gives_its_own_exception_and_writes_nothing(tmp_path):
    class Boom(Exception):
        pass

    class Raising:
        def __init__(self, scenario, context):
            pass

        def feedback(self, estimate, t_s):
            if t_s > 1.0:
                raise Boom("at %.1f s" % t_s)
            return 0.5, 0.0

    fieldtrack.register_controller("test_raising", Raising)
    with pytest.raises(Boom, match="at 1.2 s"):
        fieldtrack.run(preset="kinematic", set={"controller": "test_raising"}, out=tmp_path / "r")
    assert not (tmp_path / "r").exists()


def test_a_controller_returning_nonsense_is_a_type_error():
    class Bad:
        def __init__(self, scenario, context):
            pass

        def feedback(self, estimate, t_s):
            return "fast"

    fieldtrack.register_controller("test_bad_return", Bad)
    with pytest.raises(TypeError, match="test_bad_return"):
        fieldtrack.run(preset="kinematic", set={"controller": "test_bad_return", "duration_s": 1})


def test_registering_a_taken_name_is_an_error_not_an_abort():
    with pytest.raises(RuntimeError, match="registered twice"):
        fieldtrack.register_controller("pure_pursuit", lambda sc, ctx: None)


def test_a_failed_simulation_refuses_further_steps():
    class Raising:
        def __init__(self, scenario, context):
            pass

        def feedback(self, estimate, t_s):
            raise KeyError("no")

    fieldtrack.register_controller("test_raising_step", Raising)
    sim = fieldtrack.Simulation(preset="kinematic", set={"controller": "test_raising_step"})
    with pytest.raises(KeyError):
        sim.step()
    with pytest.raises(RuntimeError, match="failed in an earlier step"):
        sim.step()


def test_a_missing_run_directory_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="summary.json"):
        fieldtrack.read_run(tmp_path)
