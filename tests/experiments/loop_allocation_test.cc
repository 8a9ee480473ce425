// "No allocation in the solver phases or the physics loop": the whole closed loop — plant ticks
// (Bullet's included), sensors, estimator and controller phases, the recorder — counted from the
// first tick to the last. The solver phases have their own tests; this one covers everything the
// lockstep loop calls, over a whole run.

#include <gtest/gtest.h>

#include <iostream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "experiments/run.h"
#include "tests/support/counting_allocator.h"

namespace ft {
namespace {

long loopAllocations(const std::vector<std::pair<std::string, std::string>>& settings,
                     double duration_s) {
  Scenario sc = Scenario::defaults();
  for (const auto& [key, value] : settings) sc.set(key, value, "test");
  sc.set("duration_s", std::to_string(duration_s), "test");
  long count = -1;
  test::AllocationCounter* counter = nullptr;
  LoopHooks hooks;
  hooks.before_loop = [&] { counter = new test::AllocationCounter; };
  hooks.after_loop = [&] {
    count = counter->stop();
    delete counter;
  };
  runScenario(sc, hooks);
  return count;
}

struct Case {
  const char* name;
  std::vector<std::pair<std::string, std::string>> settings;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class LoopAllocation : public ::testing::TestWithParam<Case> {};

// Counted over a 20 s and a 60 s run: an allocation on some ticks only (a new contact pair, a
// growing array) shows as a difference, one at start-up as a count above the reservation. With
// the chassis as a compound shape, Bullet allocated on every high bump: 42 and 112.
TEST_P(LoopAllocation, TheClosedLoopAllocatesOnlyTheRecordersReservation) {
  const Case& c = GetParam();
  const long short_run = loopAllocations(c.settings, 20.0);
  const long long_run = loopAllocations(c.settings, 60.0);
  std::cout << c.name << ": " << short_run << " allocations in a 20 s loop, " << long_run
            << " in a 60 s loop\n";
  // One allocation: the recorder reserves every sample's record before the first tick.
  EXPECT_EQ(short_run, 1);
  EXPECT_EQ(long_run, 1);
}

INSTANTIATE_TEST_SUITE_P(
    Plants, LoopAllocation,
    ::testing::Values(
        Case{"kinematic_mhe_nmpc", {{"plant", "kinematic"}}},
        Case{"kinematic_ekf_nmpc", {{"plant", "kinematic"}, {"estimator", "ekf"}}},
        Case{"bullet_mhe_nmpc", {{"plant", "bullet"}}},
        Case{"bullet_ekf_nmpc", {{"plant", "bullet"}, {"estimator", "ekf"}}},
        Case{"bullet_dry_mhe_nmpc", {{"plant", "bullet"}, {"soil", "dry"}}},
        Case{"bullet_mud_4wd_mhe_nmpc",
             {{"plant", "bullet"}, {"soil", "mud"}, {"vehicle.four_wheel_drive", "true"}}},
        Case{"bullet_mhe_pure_pursuit", {{"plant", "bullet"}, {"controller", "pure_pursuit"}}},
        Case{"bullet_mhe_stanley", {{"plant", "bullet"}, {"controller", "stanley"}}}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace ft
