// fieldtrack._core: the C++ side of the Python module (docs/python.md). The Python package
// (python/fieldtrack/) builds the public API on these functions.
//
// Every C++ exception becomes a Python exception: ScenarioError as fieldtrack.ScenarioError (a
// ValueError), PluginError as fieldtrack.PluginError, anything else as RuntimeError; a Python
// component's own exception comes back as itself. Nothing here exits or aborts the interpreter.
// The closed loop, the batch and the command line run with the GIL released.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/component_registry.h"
#include "experiments/batch.h"
#include "experiments/cli.h"
#include "experiments/plugin.h"
#include "experiments/run.h"
#include "experiments/run_directory.h"
#include "experiments/scenario.h"
#include "python/python_components.h"

namespace py = pybind11;

namespace ft::python {
namespace {

/// What a run hands to Python: the texts of its files, parsed there by the same code that reads a
/// run directory (fieldtrack.read_run), so a run and its directory give equal structures.
py::dict runTexts(const Scenario& sc, const RunResult& r) {
  py::dict d;
  d["samples_csv"] = samplesCsv(r);
  d["timing_csv"] = timingCsv(r);
  d["summary_json"] = summaryJson(sc, r).dump(2);
  return d;
}

const char* formatName(SampleColumn::Format f) {
  switch (f) {
    case SampleColumn::Format::kTime:
      return "time";
    case SampleColumn::Format::kSegment:
      return "segment";
    case SampleColumn::Format::kReal:
      return "real";
    case SampleColumn::Format::kInt:
      return "int";
  }
  return "real";
}

py::dict runScenarioTexts(const Scenario& sc, const std::optional<std::string>& out) {
  RunResult r;
  {
    py::gil_scoped_release release;
    r = runScenario(sc);
    if (out) writeRunDirectory(*out, sc, r);
  }
  return runTexts(sc, r);
}

/// A closed loop the caller advances one sample at a time (fieldtrack.Simulation). After an
/// exception inside a step the loop's state is undefined: every later call refuses.
class Simulation {
 public:
  explicit Simulation(const Scenario& sc)
      : scenario_(sc), loop_(std::make_unique<ClosedLoop>(scenario_)) {
    guarded([&] { loop_->simulator().start(); });
  }

  bool finished() const { return loop_->simulator().finished(); }
  const SampleRecord& current() const {
    check();
    return loop_->simulator().current();
  }
  Command feedback() {
    Command c;
    guarded([&] { c = loop_->simulator().feedback(); });
    return c;
  }
  void issue(const Command& c) {
    guarded([&] { loop_->simulator().issue(c); });
  }
  void step(const std::optional<Command>& command) {
    guarded([&] {
      Simulator& s = loop_->simulator();
      s.issue(command ? *command : s.feedback());
    });
  }
  py::dict result(const std::optional<std::string>& out) {
    check();
    if (done_) throw std::runtime_error("Simulation.result(): the result was taken already");
    done_ = true;
    const double wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
    const RunResult r = loop_->finish(wall_s);
    if (out) writeRunDirectory(*out, scenario_, r);
    return runTexts(scenario_, r);
  }

 private:
  using Clock = std::chrono::steady_clock;
  void check() const {
    if (failed_) throw std::runtime_error("the simulation failed in an earlier step; make it anew");
    if (done_) throw std::runtime_error("the simulation's result was taken; make it anew");
  }
  template <class F>
  void guarded(F&& f) {
    check();
    try {
      py::gil_scoped_release release;
      f();
    } catch (...) {
      failed_ = true;
      throw;
    }
  }

  const Scenario scenario_;
  std::unique_ptr<ClosedLoop> loop_;
  Clock::time_point start_ = Clock::now();
  bool failed_ = false, done_ = false;
};

int cliMainFrom(const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  int status = 0;
  {
    py::gil_scoped_release release;
    status = cliMain(static_cast<int>(a.size()), argv.data());
    std::fflush(stdout);
    std::fflush(stderr);
  }
  return status;
}

int batchFrom(const Scenario& sc, int runs, const std::vector<std::string>& vary, int jobs,
              const std::string& shard, const std::string& out) {
  BatchOptions o;
  o.runs = runs;
  o.vary = vary;
  o.jobs = jobs;
  o.shard = shard;
  o.out_dir = out;
  for (const LoadedPlugin& p : loadedPlugins()) o.plugins.push_back(p.path);
  int status = 0;
  {
    py::gil_scoped_release release;
    status = runBatch(sc, o);
    std::fflush(stdout);
  }
  return status;
}

}  // namespace
}  // namespace ft::python

PYBIND11_MODULE(_core, m) {
  using namespace ft;
  using ft::python::Simulation;
  m.doc() = "fieldtrack's C++ core; use the package fieldtrack, not this module";

  // Handles, not objects: they must outlive the interpreter's finalization (the module holds them).
  static const py::handle scenario_error =
      py::exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError).release();
  static const py::handle plugin_error =
      py::exception<PluginError>(m, "PluginError", PyExc_RuntimeError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      // The key at fault and where the input came from, as attributes beside the CLI's message.
      py::object error = scenario_error(e.what());
      error.attr("key") = e.key();
      error.attr("where") = e.where();
      PyErr_SetObject(scenario_error.ptr(), error.ptr());
    } catch (const PluginError& e) {
      PyErr_SetString(plugin_error.ptr(), e.what());
    }
  });

  py::class_<Command>(m, "Command", "A command for the actuators.")
      .def(py::init([](double u1, double u2, bool brake) { return Command{u1, u2, brake}; }),
           py::arg("u1_mps") = 0.0, py::arg("u2_radps") = 0.0, py::arg("brake") = false)
      .def_readwrite("u1_mps", &Command::u1_mps, "wheel-speed command [m/s]")
      .def_readwrite("u2_radps", &Command::u2_radps, "steering-rate command [rad/s]")
      .def_readwrite("brake", &Command::brake, "lock the wheels (safe stop)")
      .def("__repr__", [](const Command& c) {
        return "Command(u1_mps=" + py::repr(py::float_(c.u1_mps)).cast<std::string>() +
               ", u2_radps=" + py::repr(py::float_(c.u2_radps)).cast<std::string>() + ")";
      });

  py::class_<Estimate>(m, "Estimate", "What an estimator hands to the controller.")
      .def(py::init([](double x, double y, double beta, double delta, double kappa, double mu,
                       double u1, bool valid) {
             Estimate e;
             e.x << x, y, beta, delta;
             e.p << kappa, mu;
             e.u1_hat_mps = u1;
             e.valid = valid;
             return e;
           }),
           py::arg("x_m") = 0.0, py::arg("y_m") = 0.0, py::arg("heading_rad") = 0.0,
           py::arg("delta_rad") = 0.0, py::arg("kappa") = 1.0, py::arg("mu") = 1.0,
           py::arg("u1_hat_mps") = 0.0, py::arg("valid") = true)
      .def_property_readonly("x_m", [](const Estimate& e) { return e.x(Ix::x); },
                             "rear-axle centre, east [m]")
      .def_property_readonly("y_m", [](const Estimate& e) { return e.x(Ix::y); },
                             "rear-axle centre, north [m]")
      .def_property_readonly("heading_rad", [](const Estimate& e) { return e.x(Ix::beta); },
                             "heading beta, from east towards north [rad]")
      .def_property_readonly("delta_rad", [](const Estimate& e) { return e.x(Ix::delta); },
                             "steering angle [rad]")
      .def_property_readonly("kappa", [](const Estimate& e) { return e.p(Ix::p_kappa); },
                             "longitudinal slip factor [-]")
      .def_property_readonly("mu", [](const Estimate& e) { return e.p(Ix::p_mu); },
                             "steering slip factor [-]")
      .def_readonly("u1_hat_mps", &Estimate::u1_hat_mps, "wheel-speed estimate [m/s]")
      .def_readonly("valid", &Estimate::valid, "false until the estimator has a heading");

  py::class_<Measurement>(m, "Measurement", "One sensor sample.")
      .def_readonly("t_s", &Measurement::t_s, "sample time [s]")
      .def_property_readonly("gps_x_m", [](const Measurement& y) { return y.gps_W_m(0); },
                             "GPS antenna fix, east [m]")
      .def_property_readonly("gps_y_m", [](const Measurement& y) { return y.gps_W_m(1); },
                             "GPS antenna fix, north [m]")
      .def_readonly("gps_valid", &Measurement::gps_valid, "false in a dropout")
      .def_readonly("delta_rad", &Measurement::delta_rad, "steering potentiometer [rad]")
      .def_readonly("u1_mps", &Measurement::u1_mps, "wheel speed over the last interval [m/s]")
      .def_readonly("u2_radps", &Measurement::u2_radps,
                    "steering rate over the last interval [rad/s]");

  py::class_<Truth>(m, "Truth", "The plant's ground truth at a sample.")
      .def_readonly("t_s", &Truth::t_s, "sample time [s]")
      .def_property_readonly("x_m", [](const Truth& t) { return t.x(Ix::x); },
                             "rear-axle centre, east [m]")
      .def_property_readonly("y_m", [](const Truth& t) { return t.x(Ix::y); },
                             "rear-axle centre, north [m]")
      .def_property_readonly("heading_rad", [](const Truth& t) { return t.x(Ix::beta); },
                             "heading [rad], unwrapped")
      .def_property_readonly("delta_rad", [](const Truth& t) { return t.x(Ix::delta); },
                             "steering angle [rad]")
      .def_readonly("kappa", &Truth::kappa, "longitudinal slip factor over the last interval")
      .def_readonly("mu", &Truth::mu, "steering slip factor (nan where undefined)")
      .def_readonly("u1_mps", &Truth::u1_mps, "realized wheel speed [m/s]")
      .def_readonly("u2_radps", &Truth::u2_radps, "realized steering rate [rad/s]")
      .def_readonly("z_m", &Truth::z_m, "rear-axle centre height [m]")
      .def_readonly("roll_rad", &Truth::roll_rad, "chassis roll [rad]")
      .def_readonly("pitch_rad", &Truth::pitch_rad, "chassis pitch [rad]");

  py::class_<Scenario>(m, "CoreScenario")
      .def(py::init([](const std::string& preset) {
             return preset.empty() ? Scenario::defaults() : Scenario::fromPreset(preset);
           }),
           py::arg("preset") = "")
      .def("merge_yaml_file", &Scenario::mergeYamlFile)
      .def("set", py::overload_cast<const std::string&>(&Scenario::set))
      .def("set_where",
           py::overload_cast<const std::string&, const std::string&, const std::string&>(
               &Scenario::set))
      .def("text", &Scenario::text)
      .def("to_yaml", &Scenario::toYaml)
      .def("to_dict", [](const Scenario& sc) { return ft::python::scenarioDict(sc); });

  py::class_<Simulation>(m, "CoreSimulation")
      .def(py::init<const Scenario&>())
      .def_property_readonly("finished", &Simulation::finished)
      .def_property_readonly("t_s", [](const Simulation& s) { return s.current().t_s; })
      .def_property_readonly("measurement", [](const Simulation& s) { return s.current().y; })
      .def_property_readonly("estimate", [](const Simulation& s) { return s.current().estimate; })
      .def_property_readonly("truth", [](const Simulation& s) { return s.current().truth; })
      .def("feedback", &Simulation::feedback)
      .def("issue", &Simulation::issue)
      .def("step", &Simulation::step, py::arg("command") = py::none())
      .def("result", &Simulation::result, py::arg("out") = py::none());

  m.def("run", &ft::python::runScenarioTexts, py::arg("scenario"), py::arg("out") = py::none());
  m.def("batch", &ft::python::batchFrom);
  m.def("cli_main", &ft::python::cliMainFrom);
  m.def("set_batch_child_program", &setBatchChildProgram);
  m.def("register_controller", &ft::python::registerController);
  m.def("register_estimator", &ft::python::registerEstimator);
  m.def("register_cpp_constant_controller", &ft::python::registerConstantController);
  m.def("load_plugin", [](const std::string& path) { loadPlugin(path); });
  m.def("component_generation", [] { return componentGeneration(); });
  m.def("keys_table", &Scenario::keysTable);
  m.def("components_table", &componentsTable);
  m.def("version", &versionString);
  m.def("sample_columns", [] {
    py::list out;
    for (const SampleColumn& c : sampleColumns()) {
      out.append(py::make_tuple(c.name, c.unit, c.meaning, ft::python::formatName(c.format)));
    }
    return out;
  });
}
