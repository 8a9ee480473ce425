"""The overhead per sample of a controller written in Python: the same closed loop (the kinematic
plant, the `truth` estimator) with a trivial Python controller and with an equally trivial C++
one, alternated, the difference of their loop wall times per sample; and the median feedback
phase of each (timing.csv), which holds the Python call itself (GIL, arguments, result).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/bench_overhead.py --rounds 10
"""

import argparse

import numpy as np

import fieldtrack
from fieldtrack import _core


class Trivial:
    def __init__(self, scenario, context):
        pass

    def feedback(self, estimate, t_s):
        return 1.0, 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=10, help="runs of each, alternated")
    args = parser.parse_args()
    fieldtrack.register_controller("bench_py_trivial", Trivial)
    _core.register_cpp_constant_controller("bench_cpp_trivial", 1.0, 0.0)
    common = {"estimator": "truth", "duration_s": 200}
    wall = {"bench_py_trivial": [], "bench_cpp_trivial": []}
    feedback = {"bench_py_trivial": [], "bench_cpp_trivial": []}
    samples = 0
    for _ in range(args.rounds):
        for name in wall:
            run = fieldtrack.run(preset="kinematic", set=dict(common, controller=name))
            samples = run.summary["samples"]
            wall[name].append(run.summary["duration_s"] / run.summary["realtime_factor"] / samples * 1e6)
            feedback[name].append(np.median(run.timing[name + "_feedback_us"]))
    py, cpp = (np.array(wall[n]) for n in ("bench_py_trivial", "bench_cpp_trivial"))
    print("%d samples per run, %d rounds, alternated" % (samples, args.rounds))
    print("loop wall time per sample: Python controller %.2f us, C++ controller %.2f us (medians)"
          % (np.median(py), np.median(cpp)))
    print("overhead per sample (median of the paired differences): %.2f us" % np.median(py - cpp))
    print("median feedback phase: Python %.2f us, C++ %.2f us" % (
        np.median(feedback["bench_py_trivial"]), np.median(feedback["bench_cpp_trivial"])))


if __name__ == "__main__":
    main()
