"""Simulation: stepping one sample at a time is the simulator's loop, bit for bit."""

import numpy as np

import fieldtrack
import trivial_components  # noqa: F401  (registers test_constant)
from test_run import assert_samples_equal, deterministic


def test_stepping_with_the_scenarios_controller_equals_run_bit_for_bit():
    for preset in ("kinematic", "paper"):
        sim = fieldtrack.Simulation(preset=preset, seed=2, set={"duration_s": 30})
        steps = 0
        while not sim.finished:
            sim.step()
            steps += 1
        stepped = sim.result()
        whole = fieldtrack.run(preset=preset, seed=2, set={"duration_s": 30})
        assert steps == whole.summary["samples"] == 151
        assert_samples_equal(stepped.samples, whole.samples)
        assert deterministic(stepped.summary) == deterministic(whole.summary)


def test_a_command_set_by_the_caller_equals_the_same_controller_in_the_loop():
    # The caller reads the estimate and sets the command that test_constant would give.
    sim = fieldtrack.Simulation(preset="kinematic", seed=1, set={"duration_s": 20})
    seen = []
    while not sim.finished:
        seen.append((sim.t_s, sim.measurement.gps_x_m, sim.estimate.x_m, sim.truth.x_m))
        sim.step(fieldtrack.Command(1.0, 0.0))
    stepped = sim.result()
    whole = fieldtrack.run(preset="kinematic", seed=1, set={"duration_s": 20, "controller": "test_constant"})
    assert_samples_equal(stepped.samples, whole.samples)
    t, gps_x, est_x, true_x = (np.array(c) for c in zip(*seen))
    assert np.allclose(t, whole.samples["t_s"], rtol=0, atol=5e-4)  # written with 3 decimals
    # samples.csv holds 10 significant digits; the live values are the doubles behind them.
    assert np.allclose(true_x, whole.samples["true_x_m"], rtol=1e-9, atol=1e-9)
    assert np.allclose(est_x, whole.samples["est_x_m"], rtol=1e-9, atol=1e-9)
    assert np.allclose(gps_x, whole.samples["meas_gps_x_m"], rtol=1e-9, atol=1e-9)


def test_feedback_then_step_equals_step():
    a = fieldtrack.Simulation(preset="kinematic", seed=4, set={"duration_s": 10})
    while not a.finished:
        a.step(a.feedback())
    b = fieldtrack.run(preset="kinematic", seed=4, set={"duration_s": 10})
    assert_samples_equal(a.result().samples, b.samples)


def test_result_writes_the_run_directory(tmp_path):
    sim = fieldtrack.Simulation(preset="kinematic", set={"duration_s": 4})
    while not sim.finished:
        sim.step((0.5, 0.01))
    run = sim.result(out=tmp_path / "r")
    back = fieldtrack.read_run(tmp_path / "r")
    assert_samples_equal(run.samples, back.samples)
    assert np.all(back.samples["cmd_u1_mps"] == 0.5)
