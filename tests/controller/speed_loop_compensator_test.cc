#include "controller/speed_loop_compensator.h"

#include <gtest/gtest.h>

#include <memory>

namespace ft {
namespace {

/// A controller that asks for a fixed wheel speed (or brakes) and counts its calls.
class FixedSpeed final : public Controller {
 public:
  explicit FixedSpeed(double u1, int* prepares) : u1_(u1), prepares_(prepares) {}
  std::string name() const override { return "fixed"; }
  Command feedback(const Estimate&, double) override {
    Command c;
    c.u1_mps = u1_;
    c.u2_radps = 0.1;
    c.brake = brake;
    return c;
  }
  void prepare(double) override { ++*prepares_; }
  bool brake = false;

 private:
  double u1_;
  int* prepares_;
};

SpeedLoopCompensatorOptions options(double kp, double ki) {
  SpeedLoopCompensatorOptions o;
  o.gain = kp;
  o.integral_gain_1ps = ki;
  o.max_mps = 0.5;
  o.sample_period_s = 0.2;
  o.speed_min_mps = 0.0;
  o.speed_max_mps = 2.0;
  return o;
}

Estimate realized(double u1_hat) {
  Estimate e;
  e.u1_hat_mps = u1_hat;
  return e;
}

// The first command passes unchanged (no interval has been missed yet); then the command grows by
// k_p times the miss of the interval just ended, plus k_i times the misses' integral.
TEST(SpeedLoopCompensator, AddsGainTimesTheLastIntervalsMissAndItsIntegral) {
  int prepares = 0;
  SpeedLoopCompensator c(std::make_unique<FixedSpeed>(1.5, &prepares), options(2.0, 1.0));
  EXPECT_DOUBLE_EQ(c.feedback(realized(1.3), 0.0).u1_mps, 1.5);
  // Miss 0.2 m/s: 2 * 0.2 + 1 * (0.2 * 0.2) = 0.44.
  EXPECT_NEAR(c.feedback(realized(1.3), 0.2).u1_mps, 1.5 + 0.44, 1e-12);
  // Miss -0.1 m/s (overspeed): 2 * -0.1 + 1 * (0.04 - 0.02) = -0.18.
  EXPECT_NEAR(c.feedback(realized(1.6), 0.4).u1_mps, 1.5 - 0.18, 1e-12);
  EXPECT_NEAR(c.lastCorrection_mps(), -0.18, 1e-12);
  c.prepare(0.6);
  EXPECT_EQ(prepares, 1);
  EXPECT_EQ(c.name(), "fixed");
}

// The correction is bounded by max_mps and the command by the speed bounds.
TEST(SpeedLoopCompensator, CorrectionAndCommandStayWithinTheirBounds) {
  int prepares = 0;
  SpeedLoopCompensator c(std::make_unique<FixedSpeed>(1.8, &prepares), options(10.0, 0.0));
  c.feedback(realized(0.0), 0.0);
  const Command cmd = c.feedback(realized(0.0), 0.2);  // miss 1.8 m/s: 18 m/s wanted
  EXPECT_DOUBLE_EQ(c.lastCorrection_mps(), 0.5);
  EXPECT_DOUBLE_EQ(cmd.u1_mps, 2.0);
  const Command down = c.feedback(realized(5.0), 0.4);  // overspeed 3.2 m/s
  EXPECT_DOUBLE_EQ(c.lastCorrection_mps(), -0.5);
  EXPECT_DOUBLE_EQ(down.u1_mps, 1.3);
}

// A brake command passes unchanged and resets the loop: the next command starts afresh.
TEST(SpeedLoopCompensator, BrakePassesUnchangedAndResets) {
  int prepares = 0;
  auto inner = std::make_unique<FixedSpeed>(1.5, &prepares);
  FixedSpeed* raw = inner.get();
  SpeedLoopCompensator c(std::move(inner), options(2.0, 1.0));
  c.feedback(realized(1.0), 0.0);
  EXPECT_GT(c.feedback(realized(1.0), 0.2).u1_mps, 1.5);
  raw->brake = true;
  const Command b = c.feedback(realized(1.0), 0.4);
  EXPECT_TRUE(b.brake);
  EXPECT_DOUBLE_EQ(b.u1_mps, 1.5);
  EXPECT_DOUBLE_EQ(c.lastCorrection_mps(), 0.0);
  raw->brake = false;
  EXPECT_DOUBLE_EQ(c.feedback(realized(1.0), 0.6).u1_mps, 1.5);
}

// An estimate that is not valid passes the command unchanged.
TEST(SpeedLoopCompensator, InvalidEstimatePassesTheCommandUnchanged) {
  int prepares = 0;
  SpeedLoopCompensator c(std::make_unique<FixedSpeed>(1.5, &prepares), options(2.0, 0.0));
  c.feedback(realized(1.0), 0.0);
  Estimate e = realized(1.0);
  e.valid = false;
  EXPECT_DOUBLE_EQ(c.feedback(e, 0.2).u1_mps, 1.5);
}

}  // namespace
}  // namespace ft
