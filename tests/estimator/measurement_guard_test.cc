// The guard around every estimator (estimator/measurement_guard.h): finite measurements pass
// untouched; non-finite readings never reach the estimator; a non-finite estimate never leaves;
// a fix that jumps is held out until it jumps back.
#include "estimator/measurement_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ft {
namespace {

/// Records what it was given and returns a programmable estimate.
class Probe final : public Estimator {
 public:
  Measurement seen;
  Estimate next;
  std::string name() const override { return "probe"; }
  Estimate estimate(const Measurement& y) override {
    seen = y;
    return next;
  }
  void prepare(const Command&) override {}
};

Measurement reading(double k) {
  Measurement y;
  y.gps_W_m = Eigen::Vector2d(1.0 + k, 2.0 + k);
  y.delta_rad = 0.1 + k;
  y.u1_mps = 1.5 + k;
  y.u2_radps = 0.01 + k;
  return y;
}

TEST(MeasurementGuard, FiniteMeasurementsPassUntouched) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe));
  p.next.x << 1, 2, 3, 4;
  const Measurement y = reading(0.5);
  const Estimate e = guard.estimate(y);
  EXPECT_EQ(p.seen.gps_W_m, y.gps_W_m);
  EXPECT_TRUE(p.seen.gps_valid);
  EXPECT_EQ(p.seen.delta_rad, y.delta_rad);
  EXPECT_EQ(p.seen.u1_mps, y.u1_mps);
  EXPECT_EQ(p.seen.u2_radps, y.u2_radps);
  EXPECT_EQ(e.x, p.next.x);
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(guard.health().rejected_readings, 0);
  EXPECT_EQ(guard.name(), "probe");
}

TEST(MeasurementGuard, NonFiniteReadingsBecomeTheLastFiniteOnesAndANanFixIsInvalid) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe));
  const Measurement good = reading(0.0);
  guard.estimate(good);
  Measurement bad = reading(1.0);
  bad.gps_W_m.x() = std::nan("");
  bad.delta_rad = std::numeric_limits<double>::infinity();
  bad.u1_mps = std::nan("");
  bad.u2_radps = -std::numeric_limits<double>::infinity();
  guard.estimate(bad);
  EXPECT_FALSE(p.seen.gps_valid);
  EXPECT_EQ(p.seen.gps_W_m, good.gps_W_m);
  EXPECT_EQ(p.seen.delta_rad, good.delta_rad);
  EXPECT_EQ(p.seen.u1_mps, good.u1_mps);
  EXPECT_EQ(p.seen.u2_radps, good.u2_radps);
  EXPECT_EQ(guard.health().rejected_readings, 4);
}

TEST(MeasurementGuard, ANonFiniteEstimateIsTheLastFiniteOneMarkedInvalid) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe));
  p.next.x << 1, 2, 3, 4;
  guard.estimate(reading(0.0));
  p.next.x(2) = std::nan("");
  const Estimate e = guard.estimate(reading(0.1));
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(e.x.allFinite());
  EXPECT_EQ(e.x(2), 3.0);
}

TEST(MeasurementGuard, ANonFiniteImuSampleIsMarkedInvalidAndZeroed) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe));
  Measurement y = reading(0.0);
  y.imu_valid = true;
  y.gyro_B_radps << 0.01, 0.02, 0.03;
  y.accel_B_mps2 << 0.1, 0.2, 9.8;
  guard.estimate(y);
  EXPECT_TRUE(p.seen.imu_valid);
  EXPECT_EQ(p.seen.gyro_B_radps, y.gyro_B_radps);
  EXPECT_EQ(guard.health().rejected_readings, 0);
  y.gyro_B_radps.y() = std::numeric_limits<double>::infinity();
  guard.estimate(y);
  EXPECT_FALSE(p.seen.imu_valid);
  EXPECT_TRUE(p.seen.gyro_B_radps.isZero());
  EXPECT_TRUE(p.seen.accel_B_mps2.isZero());
  EXPECT_EQ(guard.health().rejected_readings, 1);
}

// The jump gate. The tractor drives east at 2 m/s (Ts 0.2 s) and the probe's estimate is the
// truth: the rear axle at (2 t, 0), heading 0, so the antenna is at (2 t - 0.4, 0).
constexpr double kSpeed_mps = 2.0;
constexpr double kTs_s = 0.2;

GpsGateOptions gate() {
  GpsGateOptions o;
  o.step_m = 1.0;
  o.max_hold_s = 10.0;
  o.antenna_offset_m = 0.4;
  return o;
}

/// One sample at t: the fix at the antenna plus `offset`, valid or not; returns whether the
/// estimator saw it as a valid fix.
bool feed(MeasurementGuard& guard, Probe& p, double t, const Eigen::Vector2d& offset,
          bool valid = true) {
  Measurement y;
  y.t_s = t;
  y.gps_W_m = Eigen::Vector2d(kSpeed_mps * t - 0.4, 0.0) + offset;
  y.gps_valid = valid;
  y.u1_mps = kSpeed_mps;
  guard.estimate(y);
  p.next.x << kSpeed_mps * t, 0.0, 0.0, 0.0;
  p.next.valid = true;
  if (p.seen.gps_valid) {
    EXPECT_EQ(p.seen.gps_W_m, y.gps_W_m) << "t = " << t;
  }
  return p.seen.gps_valid;
}

/// A small deterministic wobble, like the antenna's sway and the receiver's noise (centimetres).
Eigen::Vector2d wobble(int k) { return 0.03 * Eigen::Vector2d(std::sin(1.3 * k), std::cos(0.7 * k)); }

TEST(MeasurementGuard, JumpGatePassesEveryFixOfARunWithoutJumps) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe), gate());
  int held = 0;
  for (int k = 0; k < 1000; ++k) held += feed(guard, p, k * kTs_s, wobble(k)) ? 0 : 1;
  EXPECT_EQ(held, 0);
}

TEST(MeasurementGuard, JumpGateHoldsOutAMultipathJumpUntilItJumpsBack) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe), gate());
  const Eigen::Vector2d jump(1.5, -2.5);  // from t = 4 s to t = 6 s
  for (int k = 0; k < 60; ++k) {
    const double t = k * kTs_s;
    const bool in_jump = k >= 20 && k < 30;
    const bool seen = feed(guard, p, t, wobble(k) + (in_jump ? jump : Eigen::Vector2d::Zero()));
    EXPECT_EQ(seen, !in_jump) << "t = " << t;
    EXPECT_EQ(guard.health().gps_fix_gated, in_jump) << "t = " << t;
  }
}

TEST(MeasurementGuard, JumpGateBelievesTheFixesAgainAfterItsLongestHold) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe), gate());
  const Eigen::Vector2d jump(0.0, 3.0);  // from t = 2 s on, for good
  int held = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = k * kTs_s;
    const bool seen = feed(guard, p, t, k >= 10 ? jump : Eigen::Vector2d::Zero());
    if (!seen) ++held;
    if (t > 12.0 + 1e-9) {
      EXPECT_TRUE(seen) << "t = " << t;
    }
  }
  EXPECT_EQ(held, 51);  // t = 2.0 to 12.0 s: the hold of gps_gate.max_hold_s = 10 s
}

/// A jump from t = 2 s until sample `jump_end` and a dropout from t = 3 to 5 s: the estimator
/// must see exactly the fixes before the jump and those after its end (or the dropout's).
void expectJumpThroughDropout(const Eigen::Vector2d& jump, int jump_end) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe), gate());
  for (int k = 0; k < 50; ++k) {
    const double t = k * kTs_s;
    const bool dropout = k >= 15 && k < 25;
    const bool seen =
        feed(guard, p, t, k >= 10 && k < jump_end ? jump : Eigen::Vector2d::Zero(), !dropout);
    EXPECT_EQ(seen, k < 10 || k >= std::max(jump_end, 25)) << "t = " << t;
  }
}

TEST(MeasurementGuard, JumpGateTakesTheFixesBackWhenTheJumpEndsInADropout) {
  expectJumpThroughDropout(Eigen::Vector2d(-4.0, 0.0), 20);  // the jump ends at 4 s
}

TEST(MeasurementGuard, JumpGateKeepsHoldingAJumpThatOutlastsADropout) {
  expectJumpThroughDropout(Eigen::Vector2d(0.0, 4.0), 35);  // the jump ends at 7 s
}

TEST(MeasurementGuard, JumpGateOffPassesAJump) {
  auto probe = std::make_unique<Probe>();
  Probe& p = *probe;
  MeasurementGuard guard(std::move(probe));  // gps_gate.step_m = 0
  for (int k = 0; k < 30; ++k) {
    EXPECT_TRUE(feed(guard, p, k * kTs_s, k >= 10 ? Eigen::Vector2d(0, 5) : Eigen::Vector2d::Zero()));
  }
}

}  // namespace
}  // namespace ft
