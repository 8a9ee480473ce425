// The health of a run (experiments/health.h) on records made up along the paper pattern: a
// tractor on the reference is healthy; one whose wheels run at their bound while it falls behind
// is traction-limited for exactly that stretch and says so; safe stops and the recovery after a
// fault are reported as recorded.
#include "experiments/health.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace ft {
namespace {

constexpr double kTs = 0.2;

/// A record of `seconds`: the tractor at arc length progress(t) on the reference, commanded
/// command(t) of wheel speed.
std::vector<SampleRecord> record(const Reference& ref, double seconds,
                                 const std::function<double(double)>& progress,
                                 const std::function<double(double)>& command) {
  std::vector<SampleRecord> out;
  for (int k = 0; k * kTs <= seconds + 1e-9; ++k) {
    SampleRecord r;
    r.t_s = k * kTs;
    const ReferencePoint p = ref.atS(progress(r.t_s));
    r.truth.x = StateVec(p.x_m, p.y_m, p.heading_rad, 0.0);
    r.estimate.x = r.truth.x;
    r.command.u1_mps = command(r.t_s);
    out.push_back(r);
  }
  return out;
}

RunHealth healthOf(const Reference& ref, const std::vector<SampleRecord>& rec,
                   const HealthOptions& o = HealthOptions{}) {
  const RunMetrics m = computeMetrics(rec, ref, MetricsOptions{});
  return computeHealth(rec, m.derived, ref, o);
}

TEST(Health, ATractorOnTheReferenceIsHealthy) {
  const Reference ref = Reference::paperPattern();
  const double v = ref.at(0.0).speed_mps;
  const RunHealth h =
      healthOf(ref, record(
                        ref, 100.0, [&](double t) { return v * t; }, [&](double) { return v; }));
  EXPECT_TRUE(h.reference_speed_held);
  EXPECT_EQ(h.speed_limited_s, 0.0);
  EXPECT_EQ(h.longest_traction_limited.duration_s, 0.0);
  EXPECT_LT(h.worst_lag_m, 1e-6);
  EXPECT_TRUE(h.safe_stops.empty());
  EXPECT_EQ(h.nonfinite_values, 0);
  EXPECT_EQ(h.verdict.rfind("healthy", 0), 0u) << h.verdict;
}

TEST(Health, WheelsAtTheirBoundWhileFallingBehindAreTractionLimited) {
  const Reference ref = Reference::paperPattern();
  const double v = ref.at(0.0).speed_mps;  // 1.5 m/s
  // From 30 s to 40 s the tractor makes half the reference's speed with the command at 2 m/s,
  // then keeps pace again, 7.5 m behind.
  auto progress = [&](double t) {
    return t <= 30.0 ? v * t : t <= 40.0 ? v * 30.0 + 0.5 * v * (t - 30.0) : v * (t - 5.0);
  };
  auto command = [&](double t) { return t > 30.0 + 1e-9 && t <= 40.0 + 1e-9 ? 2.0 : v; };
  const RunHealth h = healthOf(ref, record(ref, 100.0, progress, command));
  EXPECT_FALSE(h.reference_speed_held);
  EXPECT_NEAR(h.speed_limited_s, 10.0, 1e-9);
  EXPECT_NEAR(h.traction_limited_s, 10.0, 1e-9);
  EXPECT_NEAR(h.longest_traction_limited.duration_s, 10.0, 1e-9);
  EXPECT_NEAR(h.longest_traction_limited.t_start_s, 30.2, 1e-9);
  EXPECT_NEAR(h.longest_traction_limited.t_end_s, 40.0, 1e-9);
  EXPECT_NEAR(h.worst_lag_m, 7.5, 0.05);  // along the tangent, on a bulging strip
  EXPECT_NE(h.verdict.find("could not be held for 10.0 s"), std::string::npos) << h.verdict;
  EXPECT_NE(h.verdict.find("t = 30.2–40.0 s"), std::string::npos) << h.verdict;
}

TEST(Health, AStretchShorterThanTheHoldLimitStillHoldsTheSpeed) {
  const Reference ref = Reference::paperPattern();
  const double v = ref.at(0.0).speed_mps;
  auto progress = [&](double t) {
    return t <= 30.0 ? v * t : t <= 32.0 ? v * 30.0 + 0.5 * v * (t - 30.0) : v * (t - 1.0);
  };
  auto command = [&](double t) { return t > 30.0 + 1e-9 && t <= 32.0 + 1e-9 ? 2.0 : v; };
  const RunHealth h = healthOf(ref, record(ref, 100.0, progress, command));
  EXPECT_NEAR(h.longest_traction_limited.duration_s, 2.0, 1e-9);
  EXPECT_TRUE(h.reference_speed_held);
}

TEST(Health, ASafeStopIsReportedWithItsReasonAndEndsTheHealthyVerdict) {
  const Reference ref = Reference::paperPattern();
  const double v = ref.at(0.0).speed_mps;
  std::vector<SampleRecord> rec = record(
      ref, 60.0, [&](double t) { return v * t; }, [&](double) { return v; });
  for (SampleRecord& r : rec) {
    if (r.t_s >= 40.0 - 1e-9) r.safe_stop = SafeStopReason::kGpsLost;
  }
  const RunHealth h = healthOf(ref, rec);
  ASSERT_EQ(h.safe_stops.size(), 1u);
  EXPECT_EQ(h.safe_stops[0].reason, SafeStopReason::kGpsLost);
  EXPECT_NEAR(h.safe_stops[0].t_s, 40.0, 1e-9);
  EXPECT_NE(h.verdict.find("safe stop at t = 40.0 s: gps_lost"), std::string::npos) << h.verdict;
  EXPECT_EQ(h.verdict.find("healthy"), std::string::npos) << h.verdict;
}

TEST(Health, RecoveryIsTheTimeFromTheFaultsEndToAnErrorBelowTheLimit) {
  const Reference ref = Reference::paperPattern();
  const double v = ref.at(0.0).speed_mps;
  // 1 m behind from 30 s until 55 s, on the reference again after.
  auto progress = [&](double t) { return t >= 30.0 && t < 55.0 ? v * t - 1.0 : v * t; };
  HealthOptions o;
  o.fault_end_s = 50.0;
  const RunHealth h = healthOf(ref, record(ref, 100.0, progress, [&](double) { return v; }), o);
  EXPECT_EQ(h.recovery.status, Recovery::Status::kRecovered);
  EXPECT_NEAR(h.recovery.time_s, 5.0, 1e-9);
  o.recovery_window_s = 4.0;
  const RunHealth late = healthOf(ref, record(ref, 100.0, progress, [&](double) { return v; }), o);
  EXPECT_EQ(late.recovery.status, Recovery::Status::kNotRecovered);
  o.persistent_fault = true;
  const RunHealth persistent =
      healthOf(ref, record(ref, 100.0, progress, [&](double) { return v; }), o);
  EXPECT_EQ(persistent.recovery.status, Recovery::Status::kPersistent);
}

TEST(Health, AReferenceRestartIsExplainedWithWhenAndHowFarItJumped) {
  const Reference plain = Reference::paperPattern();
  const Reference ref = plain.restartedAt(40.0);
  const double v = plain.at(0.0).speed_mps;
  // The tractor went on along the path; the reference went back to its start at 40 s.
  const RunHealth h = healthOf(ref, record(
                                        ref, 60.0, [&](double t) { return v * t; },
                                        [&](double) { return v; }));
  const ReferencePoint before = plain.at(40.0), start = plain.points().front();
  EXPECT_EQ(h.reference_restart_s, 40.0);
  EXPECT_NEAR(h.reference_restart_jump_m,
              std::hypot(before.x_m - start.x_m, before.y_m - start.y_m), 1e-6);
  EXPECT_GT(h.reference_restart_jump_m, 10.0);
  EXPECT_NE(h.verdict.find("the reference restarted at t = 40.0 s, jumping"), std::string::npos)
      << h.verdict;
  // A restart after the run's end is none.
  const RunHealth later = healthOf(plain.restartedAt(90.0),
                                   record(
                                       plain, 60.0, [&](double t) { return v * t; },
                                       [&](double) { return v; }));
  EXPECT_TRUE(std::isnan(later.reference_restart_s));
  EXPECT_EQ(later.verdict.find("restarted"), std::string::npos) << later.verdict;
}

TEST(Health, NonFiniteCommandsAreCounted) {
  const Reference ref = Reference::paperPattern();
  const double v = ref.at(0.0).speed_mps;
  std::vector<SampleRecord> rec = record(
      ref, 30.0, [&](double t) { return v * t; }, [&](double) { return v; });
  rec[50].command.u2_radps = std::nan("");
  rec[60].truth.mu = std::nan("");  // undefined by design: not counted
  const RunHealth h = healthOf(ref, rec);
  EXPECT_EQ(h.nonfinite_values, 1);
  EXPECT_EQ(h.verdict.find("healthy"), std::string::npos) << h.verdict;
}

}  // namespace
}  // namespace ft
