"""examples/python: the Python pure pursuit tracks like the built-in one; fig8.py writes its PNG."""

import os
import subprocess
import sys

import fieldtrack
from conftest import SOURCE_DIR

sys.path.insert(0, os.path.join(SOURCE_DIR, "examples", "python"))
import pure_pursuit  # noqa: E402,F401  (registers py_pure_pursuit)


def mean_error(run, segment):
    return run.summary["tracking"]["time_error_true_m"][segment]["mean"]


def test_python_pure_pursuit_tracks_the_bullet_tractor_like_the_built_in_one():
    for seed in (1,):  # five seeds: docs/results.md, Python module
        py = fieldtrack.run(preset="paper", seed=seed, set={"controller": "py_pure_pursuit"})
        cpp = fieldtrack.run(preset="paper", seed=seed, set={"controller": "pure_pursuit"})
        assert py.summary["plant"] == "bullet"
        for segment in ("strips", "headlands", "all"):
            # "the same range": within a factor 1.5 of the built-in tracker on the same seed
            assert mean_error(py, segment) < 1.5 * mean_error(cpp, segment), (seed, segment)
        assert py.summary["solver"]["safe_stop"] is False


def test_fig8_example_writes_its_png_with_one_seed(tmp_path):
    out = tmp_path / "fig8.png"
    p = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "fig8.py"),
                        "--seeds", "1", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 20000
    assert p.stdout.count("mean true error per seed") == 3
