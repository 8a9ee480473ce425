// The component registries (engine/component_registry.h): the scenario's key table, its choices,
// tune's gains and the phase names all come from the registrations.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "controller/controller_registry.h"
#include "controller/nmpc_controller.h"
#include "controller/reference_registry.h"
#include "estimator/estimator_registry.h"
#include "estimator/truth_estimator.h"
#include "experiments/components.h"
#include "experiments/run.h"
#include "experiments/run_directory.h"
#include "experiments/tune.h"
#include "terrain/soil.h"
#include "vehicle/plant_registry.h"

namespace ft {
namespace {

TEST(Registry, TheChoiceKeysListExactlyTheRegisteredComponents) {
  EXPECT_EQ(findScenarioKey("plant")->choices, plantRegistry().names());
  EXPECT_EQ(findScenarioKey("estimator")->choices, estimatorRegistry().names());
  EXPECT_EQ(findScenarioKey("controller")->choices, controllerRegistry().names());
  EXPECT_EQ(findScenarioKey("reference.kind")->choices, referenceRegistry().names());
  EXPECT_EQ(findScenarioKey("soil")->choices, soilRegistry().names());
  EXPECT_EQ(findScenarioKey("terrain.patch_soil")->choices, soilRegistry().names());
}

TEST(Registry, EveryKeyAComponentDeclaresIsInTheTable) {
  int checked = 0;
  for (const ControllerComponent& c : controllerRegistry().entries()) {
    for (const KeySpec& k : c.keys) {
      ASSERT_NE(findScenarioKey(k.name), nullptr) << c.name << ": " << k.name;
      ++checked;
    }
  }
  for (const EstimatorComponent& c : estimatorRegistry().entries()) {
    for (const KeySpec& k : c.keys) ASSERT_NE(findScenarioKey(k.name), nullptr) << k.name;
  }
  for (const SoilComponent& c : soilRegistry().entries()) {
    for (const KeySpec& k : c.keys) ASSERT_NE(findScenarioKey(k.name), nullptr) << k.name;
  }
  EXPECT_GT(checked, 20);
}

class Fixed final : public Controller {
 public:
  std::string name() const override { return "fixed"; }
  Command feedback(const Estimate&, double) override { return Command{0.5, 0.0, false}; }
  void prepare(double) override {}
};

ControllerComponent fixedComponent(const std::string& name, double default_speed) {
  ControllerComponent c;
  c.name = name;
  c.description = "test: a fixed command";
  c.keys = {keys::real("fixed.speed_mps", "m/s", default_speed, keys::closed(0, 2), "test key")};
  c.make = [](const ScenarioReader&, const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<Fixed>();
  };
  return c;
}

TEST(Registry, AControllerRegisteredLaterIsSelectableWithItsKeys) {
  controllerRegistry().add(fixedComponent("fixed", 0.5));
  EXPECT_NE(Scenario::keysTable().find("fixed.speed_mps"), std::string::npos);
  Scenario sc = Scenario::defaults();
  sc.set("controller=fixed");
  sc.set("fixed.speed_mps=1.5");
  sc.set("plant=kinematic");
  sc.set("duration_s=2");
  const RunResult r = runScenario(sc);
  EXPECT_EQ(r.controller_name, "fixed");
  EXPECT_EQ(r.recorder.samples().back().command.u1_mps, 0.5);
}

TEST(Registry, ANameRegisteredTwiceIsAProgrammingError) {
  EXPECT_THROW(controllerRegistry().add(nmpcComponent()), std::logic_error);
}

TEST(Registry, AKeyTwoComponentsDeclareDifferentlyIsAProgrammingError) {
  ControllerComponent one = fixedComponent("fixed_one", 0.5),
                      two = fixedComponent("fixed_two", 0.7);
  one.origin = two.origin = "registry_test";
  controllerRegistry().add(one);
  controllerRegistry().add(two);
  EXPECT_THROW(scenarioKeys(), std::logic_error);
  controllerRegistry().removeOrigin("registry_test");  // the table works again without them
  EXPECT_NO_THROW(scenarioKeys());
}

TEST(Registry, TuneSearchesTheGainsTheControllerRegisters) {
  std::vector<std::string> lqr;
  for (const KeySpec& k : controllerRegistry().find("lqr")->keys) lqr.push_back(k.name);
  EXPECT_EQ(tunedKeys("lqr"), lqr);
  EXPECT_EQ(tunedKeys("pure_pursuit"),
            (std::vector<std::string>{"tracker.steer_gain_1ps", "tracker.progress_gain_1ps",
                                      "tracker.lookahead_m", "tracker.lookahead_gain_s"}));
  // The NMPC's input weights and its path frame's lateral factor against its position weights,
  // x and y kept equal.
  EXPECT_EQ(tunedKeys("nmpc"), (std::vector<std::string>{"nmpc.weight_u1", "nmpc.weight_u2",
                                                         "nmpc.lateral_weight_factor"}));
  EXPECT_THROW(tunedKeys("no_such_controller"), std::exception);
}

class FakeTruth final : public TruthSource {
 public:
  Truth truth() const override { return t; }
  Truth t;
};

TEST(Registry, TheTruthEstimatorReadsItsOwnSourceNotTheMeasurement) {
  FakeTruth source;
  source.t.x = StateVec(3.0, 4.0, 0.5, 0.1);
  source.t.kappa = 0.9;
  source.t.mu = 0.8;
  TruthEstimator est(source, false);
  Measurement y;
  y.gps_W_m = Eigen::Vector2d(-100.0, -100.0);
  const Estimate e = est.estimate(y);
  EXPECT_EQ(e.x, source.t.x);
  EXPECT_EQ(e.p, ParamVec(0.9, 0.8));
}

TEST(Registry, SoilKeysReachTheTerrainAndDefaultToThePresets) {
  Scenario sc = Scenario::defaults();
  const Reference ref = referenceFrom(sc);
  const TerrainOptions defaults = fieldTerrainOptions(sc, ref);
  for (int i = 0; i < kSoilTypes; ++i) {
    const SoilParams a = defaults.soils[i], b = soilPreset(static_cast<SoilType>(i));
    EXPECT_EQ(a.cohesion_pa, b.cohesion_pa);
    EXPECT_EQ(a.friction_angle_rad, b.friction_angle_rad);
    EXPECT_EQ(a.shear_modulus_m, b.shear_modulus_m);
    EXPECT_EQ(a.friction_coefficient, b.friction_coefficient);
    EXPECT_EQ(a.rolling_resistance, b.rolling_resistance);
    EXPECT_EQ(a.draft_factor, b.draft_factor);
  }
  sc.set("soils.wet.shear_modulus_m=0.015");
  sc.set("soils.mud.friction_angle_deg=12");
  const TerrainOptions o = fieldTerrainOptions(sc, ref);
  EXPECT_EQ(o.soils[static_cast<int>(SoilType::kWetGrass)].shear_modulus_m, 0.015);
  EXPECT_DOUBLE_EQ(o.soils[static_cast<int>(SoilType::kMud)].friction_angle_rad,
                   12.0 * M_PI / 180.0);
}

TEST(Registry, AReferenceFileNeedsTheFileKind) {
  const std::filesystem::path csv = std::filesystem::path(::testing::TempDir()) / "ref_kind.csv";
  std::ofstream(csv) << "x,y\n0,0\n0,10\n0,20\n";
  Scenario sc = Scenario::defaults();
  sc.set("reference.file", csv.string(), "test");
  try {
    referenceFrom(sc);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("reference.kind=file"), std::string::npos) << e.what();
  }
  sc.set("reference.kind=file");
  EXPECT_NEAR(referenceFrom(sc).length_m(), 20.0, 1e-9);
}

TEST(Registry, PhaseNamesAreTheRegisteredComponentsNames) {
  Scenario sc = Scenario::defaults();
  sc.set("plant=kinematic");
  sc.set("duration_s=4");
  sc.set("estimator=ekf");
  const auto ekf = summaryJson(sc, runScenario(sc));
  EXPECT_FALSE(ekf["timing_us"].contains("mhe_preparation")) << ekf["timing_us"].dump();
  EXPECT_TRUE(ekf["timing_us"].contains("nmpc_feedback"));
  sc.set("estimator=mhe");
  const auto mhe = summaryJson(sc, runScenario(sc));
  EXPECT_TRUE(mhe["timing_us"].contains("mhe_estimation"));
}

}  // namespace
}  // namespace ft
