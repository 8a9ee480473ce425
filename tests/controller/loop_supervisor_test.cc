// The loop's health checks (controller/loop_supervisor.h): silent on a tractor that follows the
// reference with noisy sensors, and each check trips on its own condition, at its limit.
#include "controller/loop_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace ft {
namespace {

constexpr double kTs = 0.2;

/// A tractor on the reference with sensors whose readings change every sample.
struct Stream {
  const Reference& ref;
  Measurement y;
  Estimate e;
  Command cmd{1.5, 0.0, false};

  void at(double t, int k) {
    const ReferencePoint r = ref.at(t);
    const double wiggle = 1e-3 * std::sin(0.7 * k);  // every reading differs from the last
    y = Measurement{};
    y.t_s = t;
    y.gps_W_m = Eigen::Vector2d(r.x_m + wiggle, r.y_m - wiggle);
    y.gps_valid = true;
    y.delta_rad = 0.01 + wiggle;
    y.u1_mps = 1.5 + wiggle;
    y.u2_radps = wiggle;
    y.gps_stamp_s = y.delta_stamp_s = y.u1_stamp_s = y.u2_stamp_s = t;
    e = Estimate{};
    e.x << r.x_m, r.y_m, r.heading_rad, 0.0;
  }
};

/// Runs the supervisor over `seconds`, with `fault` applied to each sample; returns the reason and
/// the time of the first stop (NaN if none).
std::pair<SafeStopReason, double> run(const LoopSupervisorOptions& o, double seconds,
                                      const std::function<void(Stream&, double)>& fault) {
  const Reference ref = Reference::paperPattern();
  LoopSupervisor sup(o, ref);
  Stream s{ref, {}, {}};
  for (int k = 0; k * kTs <= seconds + 1e-9; ++k) {
    const double t = k * kTs;
    s.at(t, k);
    fault(s, t);
    const SafeStopReason r = sup.check(s.y, s.e, s.cmd, t);
    if (r != SafeStopReason::kNone) {
      EXPECT_FALSE(sup.detail().empty());
      return {r, t};
    }
  }
  return {SafeStopReason::kNone, std::nan("")};
}

TEST(LoopSupervisor, SilentOnATractorThatFollowsTheReference) {
  const auto [reason, t] = run({}, 150.0, [](Stream&, double) {});
  EXPECT_EQ(reason, SafeStopReason::kNone) << t;
}

TEST(LoopSupervisor, GpsLostPastItsLimit) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t >= 20.0) s.y.gps_valid = false;
  });
  EXPECT_EQ(reason, SafeStopReason::kGpsLost);
  EXPECT_NEAR(t, 30.0, 0.2 + 1e-9);
}

TEST(LoopSupervisor, AGpsDropoutShorterThanTheLimitIsNoStop) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t >= 20.0 && t < 29.0) s.y.gps_valid = false;
  });
  EXPECT_EQ(reason, SafeStopReason::kNone) << t;
}

TEST(LoopSupervisor, FrozenPotentiometer) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t >= 20.0) s.y.delta_rad = 0.05;
  });
  EXPECT_EQ(reason, SafeStopReason::kSensorFrozen);
  EXPECT_NEAR(t, 23.0, 1e-9);
}

TEST(LoopSupervisor, NonFiniteReadingsCountAsFrozen) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t >= 20.0) s.y.u1_mps = std::nan("");
  });
  EXPECT_EQ(reason, SafeStopReason::kSensorFrozen);
  EXPECT_NEAR(t, 23.0 - kTs, 1e-9);  // the last finite reading was at 19.8 s
}

TEST(LoopSupervisor, ANoiselessSensorIsNeverCalledFrozen) {
  LoopSupervisorOptions o;
  o.delta_noisy = false;
  const auto [reason, t] = run(o, 60.0, [](Stream& s, double) { s.y.delta_rad = 0.0; });
  EXPECT_EQ(reason, SafeStopReason::kNone) << t;
}

TEST(LoopSupervisor, StaleTimeStamp) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t >= 20.0) s.y.u2_stamp_s = 20.0;
  });
  EXPECT_EQ(reason, SafeStopReason::kSensorStale);
  EXPECT_NEAR(t, 21.0, 1e-9);
}

TEST(LoopSupervisor, DivergenceBeyondItsDistance) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t >= 30.0) s.e.x(Ix::x) += 10.5;
  });
  EXPECT_EQ(reason, SafeStopReason::kDivergence);
  EXPECT_NEAR(t, 30.0, 1e-9);
}

TEST(LoopSupervisor, ALargeStartOffsetThatClosesIsAnApproachNotADivergence) {
  const auto [reason, t] = run({}, 60.0, [](Stream& s, double t) {
    if (t < 12.0) s.e.x(Ix::x) += 15.0 * (1.0 - t / 12.0);
  });
  EXPECT_EQ(reason, SafeStopReason::kNone) << t;
}

TEST(LoopSupervisor, LeavingTheField) {
  LoopSupervisorOptions o;
  o.divergence_m = 0.0;
  const auto [reason, t] = run(o, 60.0, [](Stream& s, double t) {
    if (t >= 40.0) s.e.x(Ix::y) = -40.0;  // the turns reach down to y = -6 m
  });
  EXPECT_EQ(reason, SafeStopReason::kLeftField);
  EXPECT_NEAR(t, 40.0, 1e-9);
}

/// The antenna held at the reference's point at t_hold, its fixes still noisy; the estimate there.
void holdAt(Stream& s, double t_hold) {
  const ReferencePoint r = s.ref.at(t_hold);
  const double w = s.y.u2_radps;  // the sample's wiggle
  s.y.gps_W_m = Eigen::Vector2d(r.x_m + w, r.y_m - w);
  s.e.x.head<2>() = Eigen::Vector2d(r.x_m, r.y_m);
}

TEST(LoopSupervisor, ATractorThatDoesNotMoveWhileCommanded) {
  LoopSupervisorOptions o;
  o.divergence_m = 0.0;  // the reference runs away from a stalled tractor
  const auto [reason, t] = run(o, 60.0, [](Stream& s, double t) {
    if (t >= 20.0) holdAt(s, 20.0);
  });
  EXPECT_EQ(reason, SafeStopReason::kStalled);
  EXPECT_NEAR(t, 30.0, 1e-9);
}

TEST(LoopSupervisor, StandingStillUncommandedIsNoStall) {
  LoopSupervisorOptions o;
  o.divergence_m = 0.0;
  const auto [reason, t] = run(o, 60.0, [](Stream& s, double) {
    s.cmd.u1_mps = 0.0;
    holdAt(s, 0.0);
  });
  EXPECT_EQ(reason, SafeStopReason::kNone) << t;
}

}  // namespace
}  // namespace ft
