"""fieldtrack from Python: scenarios, runs, run directories, step-by-step simulation, Python
controllers and estimators, and Monte-Carlo batches (docs/python.md).

    import fieldtrack
    run = fieldtrack.run(preset="paper", seed=1, set={"nmpc.horizon": 20})
    run.samples["time_error_true_m"].mean(), run.summary["tracking"]

Bad input raises fieldtrack.ScenarioError (a ValueError) with the command line's message; every
other error of the C++ core is a Python exception too.
"""

import os
import sys

from . import _core
from ._core import Command, Estimate, Measurement, PluginError, ScenarioError, Truth
from ._runs import SAMPLE_COLUMNS, Run, read_run

__all__ = [
    "Command", "ComponentContext", "Estimate", "Measurement", "PluginError", "Run", "SAMPLE_COLUMNS",
    "Scenario", "ScenarioError", "Simulation", "Truth", "batch", "components", "keys", "read_run",
    "register_controller", "register_estimator", "run", "version",
]


def version():
    """The fieldtrack version with its commit, as every output records it."""
    return _core.version()


def keys():
    """The table of every scenario key (`fieldtrack keys`)."""
    return _core.keys_table()


def components():
    """The registered components (`fieldtrack components`), Python ones included."""
    return _core.components_table()


def _text(key, value):
    """A Python value as the text of a `--set key=value`."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float, str)):
        return repr(value) if isinstance(value, float) else str(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError("scenario key %r: expected a bool, int, float or str, found %r" % (key, value))


class Scenario:
    """A resolved scenario: the defaults, then `preset`, then the YAML `file`, then each key of
    `set` in order, then `seed`, exactly as `fieldtrack run FILE --preset P --set k=v --seed N`.

    A wrong key, type or range raises ScenarioError with the command line's message (naming the
    key and, for a misspelt one, the suggestion); its .key and .where say which and where.
    """

    def __init__(self, preset=None, file=None, set=None, seed=None):
        self._preset = preset
        self._file = None if file is None else os.path.abspath(os.fspath(file))
        self._sets = [(k, _text(k, v)) for k, v in dict(set or {}).items()]
        self._seed = seed
        self._build()

    def _build(self):
        core = _core.CoreScenario(self._preset or "")
        if self._file is not None:
            core.merge_yaml_file(self._file)
        for key, value in self._sets:
            core.set("%s=%s" % (key, value))
        if self._seed is not None:
            core.set_where("seed", _text("seed", self._seed), "--seed")
        self._core = core
        self._generation = _core.component_generation()

    @property
    def core(self):
        """The C++ scenario; made anew when components were registered since (their names are
        choices of the `controller` and `estimator` keys)."""
        if self._generation != _core.component_generation():
            self._build()
        return self._core

    def with_(self, set=None, seed=None):
        """This scenario with more keys set (and another seed)."""
        s = Scenario.__new__(Scenario)
        s._preset, s._file, s._seed = self._preset, self._file, self._seed if seed is None else seed
        s._sets = self._sets + [(k, _text(k, v)) for k, v in dict(set or {}).items()]
        s._build()
        return s

    def __getitem__(self, key):
        return self.to_dict()[key]

    def to_dict(self):
        """{key: value} of every key."""
        return self.core.to_dict()

    def to_yaml(self):
        """The fully resolved scenario as a scenario file (what scenario.yaml holds)."""
        return self.core.to_yaml(version())

    def __repr__(self):
        return "<fieldtrack.Scenario %s>" % ", ".join(
            ["preset=%s" % self._preset] * bool(self._preset) + ["file=%s" % self._file] * bool(self._file)
            + ["%s=%s" % kv for kv in self._sets] + ["seed=%s" % self._seed] * (self._seed is not None))


def _scenario(scenario, preset, file, set, seed):
    if scenario is None:
        return Scenario(preset=preset, file=file, set=set, seed=seed)
    if not isinstance(scenario, Scenario):
        raise TypeError("scenario: expected a fieldtrack.Scenario, found %r" % (scenario,))
    if preset is not None or file is not None:
        raise TypeError("give either a Scenario or preset/file, not both")
    return scenario.with_(set=set, seed=seed) if (set or seed is not None) else scenario


def run(scenario=None, preset=None, seed=None, set=None, file=None, out=None):
    """Runs one closed loop and returns its Run (samples, summary, timing).

    With out=DIR it also writes the run directory exactly as `fieldtrack run --out DIR` does.
    The closed loop runs with the GIL released.
    """
    sc = _scenario(scenario, preset, file, set, seed)
    directory = None if out is None else os.fspath(out)
    return Run._from_texts(_core.run(sc.core, directory), directory)


class ComponentContext:
    """What a Python component's factory is handed besides the scenario dict.

    reference: dict of NumPy arrays of the reference polyline (t_s [s], s_m [m], x_m [m], y_m [m],
        heading_rad [rad], curvature_1pm [1/m], speed_mps [m/s]); None for estimators.
    wheelbase_m, antenna_offset_m: the model's l and d [m].
    fixed_params: kappa = mu = 1 whatever the estimate says (the no-adaptation ablation).
    """

    def __init__(self):
        self.reference = None
        self.wheelbase_m = 0.0
        self.antenna_offset_m = 0.0
        self.fixed_params = False


#: module (name or file) of every Python component registered here, for a batch's children
_component_modules = []


def _module_of(factory):
    module = sys.modules.get(getattr(factory, "__module__", None) or "")
    if module is None:
        return None
    imported_file = getattr(module, "_fieldtrack_import_path", None)  # python3 -m fieldtrack --import FILE
    if imported_file:
        return imported_file
    if module.__name__ == "__main__":
        path = getattr(module, "__file__", None)
        return os.path.abspath(path) if path else None
    return module.__name__


def _register(kind, name, factory, description):
    if not callable(factory):
        raise TypeError("register_%s(%r): the factory must be callable" % (kind, name))
    module = _module_of(factory)
    origin = "python %s" % (module or "(interactive)")
    register = _core.register_controller if kind == "controller" else _core.register_estimator
    register(name, description or "Python %s %s" % (kind, name), factory, origin)
    if module and module not in _component_modules:
        _component_modules.append(module)


def register_controller(name, factory, description=""):
    """Registers a Python controller: `controller=NAME` then selects it in a scenario.

    factory(scenario: dict, context: ComponentContext) returns an object with
    feedback(estimate: Estimate, t_s: float) -> Command or (u1_mps, u2_radps), and optionally
    prepare(t_next_s: float). A batch's children import the factory's module (register at a
    module's top level; a script's main work under `if __name__ == "__main__":`).
    """
    _register("controller", name, factory, description)


def register_estimator(name, factory, description=""):
    """Registers a Python estimator: `estimator=NAME` then selects it.

    factory(scenario: dict, context: ComponentContext) returns an object with
    estimate(measurement: Measurement) -> Estimate, and optionally prepare(command: Command).
    """
    _register("estimator", name, factory, description)


class Simulation:
    """A closed loop advanced one sample at a time, in the simulator's lockstep order.

    At each sample the plant has been sampled and the estimator's estimation phase has run:
    read .measurement, .estimate and .truth, then step() with the scenario's controller's command
    or step(Command(...)) with your own; step() runs the preparation phases, records the sample
    and advances the physics to the next sample. result() gives the Run (and writes out=DIR).
    Stepping with step() alone gives the same bits as fieldtrack.run.
    """

    def __init__(self, scenario=None, preset=None, seed=None, set=None, file=None):
        self.scenario = _scenario(scenario, preset, file, set, seed)
        self._core = _core.CoreSimulation(self.scenario.core)

    @property
    def finished(self):
        """True once the last sample has been issued."""
        return self._core.finished

    @property
    def t_s(self):
        """Time of the current sample [s]."""
        return self._core.t_s

    @property
    def measurement(self):
        """The current sample's Measurement."""
        return self._core.measurement

    @property
    def estimate(self):
        """The estimator's Estimate for the current sample."""
        return self._core.estimate

    @property
    def truth(self):
        """The plant's Truth at the current sample (never handed to the estimator)."""
        return self._core.truth

    def feedback(self):
        """The scenario's controller's feedback phase for the current sample; returns its Command
        without issuing it (issue it with step(command))."""
        return self._core.feedback()

    def step(self, command=None):
        """Issues `command` (a Command or (u1_mps, u2_radps); None: the scenario's controller's)
        and advances to the next sample."""
        if command is not None and not isinstance(command, Command):
            u1, u2 = command
            command = Command(float(u1), float(u2))
        self._core.step(command)

    def result(self, out=None):
        """The Run of the samples so far (all, once finished); out=DIR also writes the run
        directory. Call once."""
        directory = None if out is None else os.fspath(out)
        return Run._from_texts(self._core.result(directory), directory)


def _child_program(imports):
    """The command every child of a batch runs: this Python, `-m fieldtrack`, the imports."""
    program = [sys.executable, "-m", "fieldtrack"]
    for m in imports:
        program += ["--import", m]
    # The children find this package (and the user's modules by name) on PYTHONPATH.
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    paths = [here, os.getcwd()] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    os.environ["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    return program


def batch(scenario=None, preset=None, set=None, file=None, runs=1, vary=(), jobs=0, shard="",
          out=None, imports=()):
    """Runs a Monte-Carlo batch as `fieldtrack batch` does (a child process per run, resumable,
    progress on the terminal) and returns batch_summary.json as a dict (a shard: None).

    The children run `python3 -m fieldtrack --import MODULE ... run`, importing `imports` and the
    modules of the Python components registered here, so a batch can select them (this package's
    folder and the working folder are put on os.environ["PYTHONPATH"] for them). Ctrl-C stops
    the children as the command line does and raises KeyboardInterrupt.
    """
    if out is None:
        raise TypeError("batch(): out=DIR is required")
    sc = _scenario(scenario, preset, file, set, None)
    modules = list(dict.fromkeys(list(imports) + _component_modules))
    _core.set_batch_child_program(_child_program(modules))
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        status = _core.batch(sc.core, int(runs), list(vary), int(jobs), shard, os.fspath(out))
    finally:
        _core.set_batch_child_program([])
    if status > 128:
        raise KeyboardInterrupt("batch stopped by signal %d; rerun the same call to finish it" % (status - 128))
    if status != 0:
        raise RuntimeError("batch into %s ended with status %d" % (out, status))
    if shard:
        return None
    import json
    with open(os.path.join(os.fspath(out), "batch_summary.json"), encoding="utf-8") as f:
        return json.load(f)
