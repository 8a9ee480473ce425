#include "controller/reference_registry.h"

namespace ft {
namespace {

using namespace keys;

KeySpec speedKey() {
  return real("reference.speed_mps", "m/s", 1.5, aboveUpTo(0, 10),
              "speed along the reference: the time base of the pattern and of a file without a t "
              "column");
}

ReferenceComponent patternComponent() {
  ReferenceComponent c;
  c.name = "pattern";
  c.description = "the paper's field pattern: slightly curved strips joined by headland U-turns";
  // clang-format off
  c.keys = {
    speedKey(),
    integer("reference.strips", 4, closed(1, 50), "number of strips of the field pattern"),
    real("reference.strip_length_m", "m", 45.0, closed(1, 1000), "length of each strip"),
    real("reference.strip_spacing_m", "m", 10.0, closed(1, 100), "distance between neighbouring strips"),
    real("reference.turn_radius_m", "m", 5.0, closed(2, 100), "radius of the headland U-turns"),
    real("reference.curve_amplitude_m", "m", 1.0, closed(0, 10), "amplitude of the gentle lateral sine along each strip"),
    real("reference.transition_length_m", "m", 3.0, closed(0, 50), "length of the curvature transitions into and out of each turn"),
  };
  // clang-format on
  c.make = [](const ScenarioReader& sc) {
    PaperPatternOptions o;
    o.strips = static_cast<int>(sc.getInt("reference.strips"));
    o.strip_length_m = sc.getDouble("reference.strip_length_m");
    o.strip_spacing_m = sc.getDouble("reference.strip_spacing_m");
    o.turn_radius_m = sc.getDouble("reference.turn_radius_m");
    o.curve_amplitude_m = sc.getDouble("reference.curve_amplitude_m");
    o.transition_length_m = sc.getDouble("reference.transition_length_m");
    o.speed_mps = sc.getDouble("reference.speed_mps");
    return Reference::paperPattern(o);
  };
  return c;
}

ReferenceComponent fileComponent() {
  ReferenceComponent c;
  c.name = "file";
  c.description = "a CSV file of x,y[,t] in m, m, s (reference.file)";
  // clang-format off
  c.keys = {
    speedKey(),
    path("reference.file", "CSV reference with columns x,y[,t] in m, m, s, for reference.kind=file"),
    real("reference.strip_min_radius_m", "m", 15.0, closed(1, 1e6), "a file reference is labelled strip where its curvature radius exceeds this, headland elsewhere"),
  };
  // clang-format on
  c.make = [](const ScenarioReader& sc) {
    const std::string file = sc.getString("reference.file");
    if (file.empty()) {
      throw ScenarioError("scenario", "reference.file",
                          "reference.kind is 'file' but reference.file is empty");
    }
    return Reference::fromCsv(file, sc.getDouble("reference.speed_mps"),
                              sc.getDouble("reference.strip_min_radius_m"));
  };
  return c;
}

}  // namespace

ReferenceRegistry& referenceRegistry() {
  static ReferenceRegistry registry = [] {
    ReferenceRegistry r("reference");
    r.add(patternComponent());
    r.add(fileComponent());
    return r;
  }();
  return registry;
}

Reference referenceFrom(const ScenarioReader& sc) {
  const std::string kind = sc.getString("reference.kind");
  const ReferenceComponent& c = referenceRegistry().get(kind, "reference.kind");
  if (kind != "file" && !sc.getString("reference.file").empty()) {
    throw ScenarioError("scenario", "reference.file",
                        "reference.file is set but reference.kind is '" + kind +
                            "'; add --set reference.kind=file to track the file");
  }
  try {
    const double restart_s = sc.getDouble("reference.restart_s");
    return restart_s >= 0.0 ? c.make(sc).restartedAt(restart_s) : c.make(sc);
  } catch (const ReferenceError& e) {
    throw ScenarioError("scenario", kind == "file" ? "reference.file" : "reference", e.what());
  }
}

}  // namespace ft
