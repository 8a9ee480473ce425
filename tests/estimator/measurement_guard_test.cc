// The guard around every estimator (estimator/measurement_guard.h): finite measurements pass
// untouched; non-finite readings never reach the estimator; a non-finite estimate never leaves.
#include "estimator/measurement_guard.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ft
