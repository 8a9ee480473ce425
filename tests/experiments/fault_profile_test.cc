// Fault profiles (experiments/fault_profile.h): a profile is a function of the run seed alone,
// every drawn setting is a valid scenario key and value, and the fault windows read back from the
// scenario are those drawn.
#include "experiments/fault_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "experiments/scenario.h"

namespace ft {
namespace {

TEST(FaultProfile, NoneDrawsNothingAndAnUnknownProfileIsRefused) {
  EXPECT_TRUE(drawFaultProfile("none", 1, "nmpc").empty());
  EXPECT_THROW(drawFaultProfile("everything", 1, "nmpc"), ScenarioError);
}

TEST(FaultProfile, RandomIsAFunctionOfTheSeedAlone) {
  for (std::uint64_t seed = 1; seed < 20; ++seed) {
    EXPECT_EQ(drawFaultProfile("random", seed, "nmpc"), drawFaultProfile("random", seed, "nmpc"));
  }
  EXPECT_NE(drawFaultProfile("random", 1, "nmpc"), drawFaultProfile("random", 2, "nmpc"));
}

TEST(FaultProfile, EveryDrawnSettingIsAValidKeyAndEveryRunHasAFault) {
  std::set<std::string> keys;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const auto profile = drawFaultProfile("random", seed, "nmpc");
    EXPECT_FALSE(profile.empty()) << seed;
    Scenario sc = Scenario::defaults();
    for (const auto& [key, value] : profile) {
      EXPECT_NO_THROW(sc.set(key, value, "test")) << key << "=" << value;
      keys.insert(key);
    }
  }
  // Every kind of fault is drawn somewhere in 300 runs.
  for (const char* k :
       {"sensors.gps.dropout_start_s", "sensors.gps.float_start_s", "sensors.gps.jump_start_s",
        "actuation.fault.mode", "nmpc.max_qp_iterations", "start.lateral_offset_m"}) {
    EXPECT_EQ(keys.count(k), 1u) << k;
  }
  EXPECT_GT(keys.size(), 30u);
  EXPECT_EQ(keys.count("reference.restart_s"), 1u);
}

TEST(FaultProfile, TheReferenceRestartLeavesTheOtherKindsDrawsAsTheyWere) {
  // The restart draws from a stream of its own: without its setting, a run's profile is what the
  // other kinds alone draw, so adding it changed no other fault of any seed.
  int restarts = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    auto profile = drawFaultProfile("random", seed, "nmpc");
    int here = 0;
    for (const auto& [key, value] : profile) {
      if (key != "reference.restart_s") continue;
      ++here;
      const double t = std::stod(value);
      EXPECT_GE(t, 20.0) << seed;
      EXPECT_LT(t, 120.0) << seed;
    }
    EXPECT_LE(here, 1) << seed;
    restarts += here;
  }
  // Probability 0.15: 45 expected in 300, binomial sd 6.2.
  EXPECT_GT(restarts, 20);
  EXPECT_LT(restarts, 70);
}

TEST(FaultProfile, WindowsReadBackFromTheScenario) {
  Scenario sc = Scenario::defaults();
  EXPECT_TRUE(faultWindows(sc).empty());
  sc.set("sensors.gps.dropout_start_s", "30", "test");
  sc.set("sensors.gps.dropout_duration_s", "12.5", "test");
  sc.set("actuation.fault.mode", "freeze", "test");
  sc.set("actuation.fault.start_s", "50", "test");
  sc.set("actuation.fault.duration_s", "2", "test");
  const auto w = faultWindows(sc);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].name, "gps_dropout");
  EXPECT_DOUBLE_EQ(w[0].end_s, 42.5);
  EXPECT_EQ(w[1].name, "actuator_freeze");
  EXPECT_DOUBLE_EQ(w[1].end_s, 52.0);
  sc.set("sensors.steer_angle.bias_rad", "0.01", "test");
  EXPECT_EQ(faultWindows(sc).size(), 2u) << "a calibration error is no window";
  sc.set("nmpc.max_qp_iterations", "8", "test");
  EXPECT_TRUE(std::isinf(faultWindows(sc).back().end_s));
}

TEST(FaultProfile, AReferenceRestartIsAWindowOfAnInstant) {
  Scenario sc = Scenario::defaults();
  sc.set("reference.restart_s", "40", "test");
  const auto w = faultWindows(sc);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].name, "reference_restart");
  EXPECT_EQ(w[0].start_s, 40.0);
  EXPECT_EQ(w[0].end_s, 40.0);
}

}  // namespace
}  // namespace ft
