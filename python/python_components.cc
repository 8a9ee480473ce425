#include "python/python_components.h"

#include <pybind11/numpy.h>

#include <memory>

#include "controller/controller_registry.h"
#include "estimator/estimator_registry.h"
#include "experiments/scenario.h"

namespace py = pybind11;

namespace ft::python {
namespace {

/// Holds a Python object; takes the GIL to let it go, as the loop's owner may not hold it. A
/// registry entry outlives the interpreter (static destruction runs after Python has finalized):
/// then the reference is left, not dropped.
class PyHandle {
 public:
  explicit PyHandle(py::object o) : o_(std::move(o)) {}
  PyHandle(const PyHandle&) = delete;
  PyHandle& operator=(const PyHandle&) = delete;
  ~PyHandle() {
    if (!Py_IsInitialized()) {
      o_.release();
      return;
    }
    py::gil_scoped_acquire gil;
    o_ = py::object();
  }
  const py::object& get() const { return o_; }

 private:
  py::object o_;
};

py::object componentContext(const KinematicModel& model, const Reference* reference,
                            bool fixed_params) {
  py::object ctx = py::module_::import("fieldtrack").attr("ComponentContext")();
  ctx.attr("wheelbase_m") = model.wheelbase_m();
  ctx.attr("antenna_offset_m") = model.antenna_offset_m();
  ctx.attr("fixed_params") = fixed_params;
  if (reference != nullptr) {
    const auto& pts = reference->points();
    const auto n = static_cast<py::ssize_t>(pts.size());
    py::dict ref;
    const auto column = [&](const char* name, double ReferencePoint::*field) {
      py::array_t<double> a(n);
      auto m = a.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) m(i) = pts[static_cast<std::size_t>(i)].*field;
      ref[name] = a;
    };
    column("t_s", &ReferencePoint::t_s);
    column("s_m", &ReferencePoint::s_m);
    column("x_m", &ReferencePoint::x_m);
    column("y_m", &ReferencePoint::y_m);
    column("heading_rad", &ReferencePoint::heading_rad);
    column("curvature_1pm", &ReferencePoint::curvature_1pm);
    column("speed_mps", &ReferencePoint::speed_mps);
    ctx.attr("reference") = ref;
  }
  return ctx;
}

/// The object the factory made; a factory that returns None is an error of the component.
std::unique_ptr<PyHandle> make(const py::object& factory, const ScenarioReader& sc,
                               py::object context, const std::string& kind,
                               const std::string& name, const char* method) {
  py::object o = factory(scenarioDict(sc), context);
  if (!py::hasattr(o, method)) {
    throw py::type_error("the factory of Python " + kind + " '" + name +
                         "' returned an object without a " + method + "() method");
  }
  return std::make_unique<PyHandle>(std::move(o));
}

Command toCommand(const py::handle& r, const std::string& name) {
  if (py::isinstance<Command>(r)) return r.cast<Command>();
  if (py::isinstance<py::tuple>(r) || py::isinstance<py::list>(r)) {
    const py::sequence s = r.cast<py::sequence>();
    if (s.size() == 2) return Command{s[0].cast<double>(), s[1].cast<double>(), false};
  }
  throw py::type_error("Python controller '" + name +
                       "': feedback() must return a fieldtrack.Command or (u1_mps, u2_radps), "
                       "found " +
                       py::repr(r).cast<std::string>());
}

class PyController final : public Controller {
 public:
  PyController(std::string name, std::unique_ptr<PyHandle> obj)
      : name_(std::move(name)), obj_(std::move(obj)) {
    py::gil_scoped_acquire gil;
    feedback_ = obj_->get().attr("feedback");
    if (py::hasattr(obj_->get(), "prepare")) prepare_ = obj_->get().attr("prepare");
  }
  ~PyController() override {
    py::gil_scoped_acquire gil;
    feedback_ = py::object();
    prepare_ = py::object();
  }
  std::string name() const override { return name_; }
  Command feedback(const Estimate& estimate, double t_s) override {
    py::gil_scoped_acquire gil;
    return toCommand(feedback_(estimate, t_s), name_);
  }
  void prepare(double t_next_s) override {
    if (!prepare_) return;
    py::gil_scoped_acquire gil;
    prepare_(t_next_s);
  }

 private:
  std::string name_;
  std::unique_ptr<PyHandle> obj_;
  py::object feedback_, prepare_;
};

class PyEstimator final : public Estimator {
 public:
  PyEstimator(std::string name, std::unique_ptr<PyHandle> obj)
      : name_(std::move(name)), obj_(std::move(obj)) {
    py::gil_scoped_acquire gil;
    estimate_ = obj_->get().attr("estimate");
    if (py::hasattr(obj_->get(), "prepare")) prepare_ = obj_->get().attr("prepare");
  }
  ~PyEstimator() override {
    py::gil_scoped_acquire gil;
    estimate_ = py::object();
    prepare_ = py::object();
  }
  std::string name() const override { return name_; }
  Estimate estimate(const Measurement& y) override {
    py::gil_scoped_acquire gil;
    const py::object r = estimate_(y);
    if (!py::isinstance<Estimate>(r)) {
      throw py::type_error("Python estimator '" + name_ +
                           "': estimate() must return a fieldtrack.Estimate, found " +
                           py::repr(r).cast<std::string>());
    }
    return r.cast<Estimate>();
  }
  void prepare(const Command& issued) override {
    if (!prepare_) return;
    py::gil_scoped_acquire gil;
    prepare_(issued);
  }

 private:
  std::string name_;
  std::unique_ptr<PyHandle> obj_;
  py::object estimate_, prepare_;
};

/// A C++ controller as trivial as the benchmark's Python one: the same command every sample.
class ConstantController final : public Controller {
 public:
  ConstantController(std::string name, Command c) : name_(std::move(name)), c_(c) {}
  std::string name() const override { return name_; }
  Command feedback(const Estimate&, double) override { return c_; }
  void prepare(double) override {}

 private:
  std::string name_;
  Command c_;
};

}  // namespace

void registerConstantController(const std::string& name, double u1_mps, double u2_radps) {
  ControllerComponent c;
  c.name = name;
  c.description = "constant command in C++ (the Python overhead benchmark's baseline)";
  c.origin = "python benchmark";
  c.make = [name, u1_mps, u2_radps](const ScenarioReader&, const ControllerContext&) {
    return std::make_unique<ConstantController>(name, Command{u1_mps, u2_radps, false});
  };
  controllerRegistry().add(std::move(c));
}

py::dict scenarioDict(const ScenarioReader& sc) {
  py::dict d;
  for (const KeySpec& k : scenarioKeys()) {
    const char* key = k.name.c_str();
    switch (k.type) {
      case KeyType::kBool:
        d[key] = sc.getBool(k.name);
        break;
      case KeyType::kInt:
        d[key] = sc.getInt(k.name);
        break;
      case KeyType::kDouble:
        d[key] = sc.getDouble(k.name);
        break;
      case KeyType::kString:
      case KeyType::kPath:
      case KeyType::kEnum:
        d[key] = sc.getString(k.name);
        break;
    }
  }
  return d;
}

void registerController(const std::string& name, const std::string& description,
                        py::object factory, const std::string& origin) {
  auto shared = std::make_shared<PyHandle>(std::move(factory));
  ControllerComponent c;
  c.name = name;
  c.description = description;
  c.origin = origin;
  c.make = [shared, name](const ScenarioReader& sc, const ControllerContext& ctx) {
    py::gil_scoped_acquire gil;
    return std::make_unique<PyController>(
        name, make(shared->get(), sc, componentContext(ctx.model, &ctx.reference, ctx.fixed_params),
                   "controller", name, "feedback"));
  };
  controllerRegistry().add(std::move(c));
}

void registerEstimator(const std::string& name, const std::string& description,
                       py::object factory, const std::string& origin) {
  auto shared = std::make_shared<PyHandle>(std::move(factory));
  EstimatorComponent c;
  c.name = name;
  c.description = description;
  c.origin = origin;
  c.make = [shared, name](const ScenarioReader& sc, const EstimatorContext& ctx) {
    py::gil_scoped_acquire gil;
    return std::make_unique<PyEstimator>(
        name, make(shared->get(), sc, componentContext(ctx.model, nullptr, ctx.fixed_params),
                   "estimator", name, "estimate"));
  };
  estimatorRegistry().add(std::move(c));
}

}  // namespace ft::python
